"""SimBackend: the Backend protocol on the PyBullet world of a task."""
from __future__ import annotations

import numpy as np

from .world import World


class SimBackend:
    def __init__(self, world: World, control_dt: float = 1.0 / 60.0):
        self.world = world
        self.control_dt = control_dt
        self.substeps = max(1, int(round(control_dt / world.dt)))
        self._t = 0.0
        self.closing: set[str] = set()

    def joint_state(self) -> dict[str, float]:
        return self.world.joint_state()[0]

    def object_poses(self) -> dict[str, np.ndarray]:
        return self.world.object_poses()

    def base_pose(self) -> np.ndarray:
        return self.world.base_pose

    def command(self, joint_names, positions=None, velocities=None) -> None:
        if positions is None:
            q = self.joint_state()
            positions = [q[n] + v * self.control_dt for n, v in zip(joint_names, velocities)]
        self.world.set_joint_targets(dict(zip(joint_names, positions)))

    def gripper(self, side: str, action: str) -> str | None:
        """Start opening (releasing what is held, returned) or closing the gripper of ``side``.

        While a gripper closes, every control period checks whether an object is between its
        fingers (within 5 mm of both tips, or touching them) and attaches it then: an object
        is only ever grasped by fingers that reach it.
        """
        if action == "open":
            self.closing.discard(side)
            return self.world.open_gripper(side)
        if action != "close":
            raise ValueError(f"gripper action {action!r}: expected 'open' or 'close'")
        _, g = self.world.gripper_of(side)
        self.world.set_joint_targets({j: g.closed for j in [g.joint, *g.mimics]})
        self.closing.add(side)
        return None

    def holding(self, side: str) -> str | None:
        held = self.world.attached.get(side)
        return held[1] if held else None

    def time(self) -> float:
        return self._t

    def step(self) -> None:
        self.world.step(self.substeps)
        self._t += self.control_dt
        for side in list(self.closing):
            if side not in self.world.attached:
                obj = self.world.between_fingers(side)
                if obj is not None:
                    arm, _ = self.world.gripper_of(side)
                    self.world.attach(side, arm.tool_frame, obj)
