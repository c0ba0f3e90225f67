"""The Backend protocol: everything a behaviour-tree node may ask of a robot and its scene.

The same tree runs on :class:`sparta_bt.sim.backend.SimBackend` (PyBullet) and on a bridge
to a physical robot; nodes never import a simulator.
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Backend(Protocol):
    def joint_state(self) -> dict[str, float]:
        """Joint positions by name."""

    def object_poses(self) -> dict[str, np.ndarray]:
        """World poses (4x4) of the tracked objects by name."""

    def base_pose(self) -> np.ndarray:
        """The robot base's world pose (4x4)."""

    def command(self, joint_names, positions=None, velocities=None) -> None:
        """Joint position (or velocity) targets for the named joints, for this control period."""

    def gripper(self, side: str, action: str) -> str | None:
        """``"open"`` or ``"close"`` the gripper of arm ``side``; returns the object now held (or released)."""

    def holding(self, side: str) -> str | None:
        """The object held by arm ``side``, if any."""

    def time(self) -> float:
        """Seconds since the start of the run (simulated or wall-clock)."""

    def step(self) -> None:
        """Advance one control period."""
