"""SimBackend: the :class:`~sparta_bt.backend.Backend` protocol on the PyBullet world of a task.

:func:`make_sim` is the one way a simulated robot is built, for the executive and for a
simulated robot side of the bridge (``sparta-bt bridge serve --sim``) alike::

    backend = make_sim(task, robot, seed=7)      # the scene of seed 7, settled
    backend.command(names, positions=q); backend.step()
"""

from __future__ import annotations

import numpy as np

from ..task import Task, sample_layout
from .world import World

SETTLE_S = 0.3  # simulated seconds the scene settles before the run starts
SEAT_S = 0.3  # seconds an object settles in the fingers after they take hold, before slips count
CATCH_UP_S = 0.1  # realtime: a lag longer than this is let go of rather than caught up


def make_sim(
    task: Task,
    robot,
    seed: int = 0,
    gui: bool = False,
    control_dt: float = 1.0 / 60.0,
    hold: bool = False,
    arms=None,
) -> SimBackend:
    """A settled simulation of ``task`` with ``robot``, its objects where seed ``seed`` puts them.

    ``gui`` opens PyBullet's window, and the simulation then keeps to real time (it never runs ahead of the wall
    clock, so what the window shows is the robot's own pace); ``hold`` keeps that window open after
    :meth:`SimBackend.close` until the user closes it (or presses Ctrl-C). With ``arms`` (names), only these arms
    move; the others hold their home pose (:class:`World`)."""
    poses = sample_layout(task, np.random.default_rng(seed))
    world = World(task, gui=gui, robot=robot, initial_poses=poses, arms=arms)
    try:
        world.settle(SETTLE_S)
    except BaseException:
        world.close()
        raise
    return SimBackend(world, control_dt, realtime=gui, hold=hold and gui)


class SimBackend:
    """A PyBullet :class:`~sparta_bt.sim.world.World` advanced in control periods of ``control_dt`` seconds."""

    def __init__(self, world: World, control_dt: float = 1.0 / 60.0, realtime: bool = False, hold: bool = False):
        self.world = world
        self.control_dt = control_dt
        self.realtime = realtime
        self.hold = hold
        self.behind_s = 0.0  # realtime: how far the simulation fell behind the wall clock, in all (s)
        self._wall0: float | None = None
        self._finished = False
        self.substeps = max(1, int(round(control_dt / world.dt)))
        self._t = 0.0
        self.closing: set[str] = set()
        self.grasped_at: dict[str, float] = {}  # side -> when its fingers took hold of an object

    def joint_state(self) -> dict[str, float]:
        """Joint positions of the simulated robot by name."""
        return self.world.joint_state()[0]

    def joint_velocities(self) -> dict[str, float]:
        """Joint velocities of the simulated robot by name."""
        return self.world.joint_state()[1]

    def velocity_limits(self) -> dict[str, float]:
        """The URDF's velocity limits, times the robot YAML's ``sim_velocity_scale`` (a faster simulated torso)."""
        m = self.world.model
        return {n: m.joints[n].velocity * m.sim_velocity_scale.get(n, 1.0) for n in self.joint_state() if n in m.joints}

    def object_poses(self) -> dict[str, np.ndarray]:
        """World poses (4x4) of every task object (the simulation sees them all)."""
        return self.world.object_poses()

    def base_pose(self) -> np.ndarray:
        """The robot base's world pose (4x4)."""
        return self.world.base_pose

    def command(self, joint_names, positions=None, velocities=None) -> None:
        """Position targets for the named joints (velocities are integrated over one period)."""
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
        if side not in self.world.attached:  # holding already: the fingers stay where they hold it
            self.world.set_joint_targets({j: g.closed for j in [g.joint, *g.mimics]})
        self.closing.add(side)
        return None

    def holding(self, side: str) -> str | None:
        """The object attached to ``side``'s fingers, if any."""
        held = self.world.attached.get(side)
        return held[1] if held else None

    def time(self) -> float:
        """Simulated seconds since the backend was made."""
        return self._t

    def step(self) -> None:
        """Advance the physics one control period; attach what closing fingers now hold, drop what slipped out.

        An object pulled harder than the fingers' friction holds slides in the hand (the
        grasp constraint yields): while it is still between the fingers they hold it where it
        slid to; once it has left them, it is dropped and :meth:`holding` says so.
        """
        self.world.step(self.substeps)
        self._t += self.control_dt
        if self.realtime:
            self._keep_pace()
        for side in list(self.world.attached):
            if self._t - self.grasped_at.get(side, -1.0) < SEAT_S:
                self.world.reseat(side)  # the object settles between the stalled fingers
            elif self.world.slipped(side):
                arm, _ = self.world.gripper_of(side)
                obj = self.world.drop(side)
                if obj is not None and self.world.between_fingers(side) == obj:
                    self.world.attach(side, arm.tool_frame, obj)  # it slid, and the fingers hold it where it is now
                else:
                    self.closing.discard(side)  # it left the fingers: they close on nothing now, until the next close
        for side in list(self.closing):
            if side not in self.world.attached:
                obj = self.world.between_fingers(side)
                if obj is not None:
                    self.world.take_hold(side, obj)
                    self.grasped_at[side] = self._t

    def _keep_pace(self) -> None:
        """Wait until the wall clock catches up with the simulated time (a window shows the robot's own pace)."""
        import time

        now = time.perf_counter()
        if self._wall0 is None:
            self._wall0 = now - self._t
        ahead = self._t - (now - self._wall0)
        if ahead > 0:
            time.sleep(ahead)
        elif ahead < -CATCH_UP_S:  # fell behind: go on at the pace from here, not fast-forward to catch up
            self.behind_s += -ahead
            self._wall0 = now - self._t

    def status(self, text: str) -> None:
        """The window's status line (nothing headless)."""
        self.world.status(text)

    def finish(self, text: str) -> None:
        """The run ended as it should (not by an error or an interrupt): show ``text`` as the window's last status,
        and let :meth:`close` hold the window if asked to."""
        self.world.status(text)
        self._finished = True

    def reconnect(self, wait: float) -> bool:
        """A simulation is never lost, so there is nothing to reconnect to."""
        return False

    def camera(self, width: int = 640, height: int = 480):
        """The scene's default camera (:meth:`World.camera`)."""
        return self.world.camera(width, height)

    def render(self, camera=None, caption: list[str] | None = None, labels: bool = True) -> np.ndarray:
        """The scene as it is now, an RGB image (PyBullet's software renderer, no shadows: it is twice as fast)."""
        return self.world.render(camera, labels=labels, caption=caption, shadow=False)

    def close(self) -> None:
        """Disconnect the simulation; with ``hold`` and after a run that :meth:`finish` ed, first wait until the user
        closes the window (or presses Ctrl-C). A run ended by an error or an interrupt never waits."""
        import sys

        try:
            if self.hold and self._finished and self.world.window_open():
                print("the window stays open: close it (or press Ctrl-C) to end", file=sys.stderr, flush=True)
                self.world.hold_window()
        finally:
            self.world.close()
