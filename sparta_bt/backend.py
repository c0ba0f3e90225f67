"""The Backend protocol: everything the run and its tree may ask of a robot and its scene.

The same tree runs on :class:`sparta_bt.sim.backend.SimBackend` (PyBullet) and on
:class:`sparta_bt.bridge.client.BridgeBackend` (a robot-side server: simulated, or the PR2
through ROS). Nodes and the run are typed against :class:`Backend` and never import a
simulator or a socket; a backend that can no longer be driven raises :class:`BackendLost`.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

SOMETHING = ""
"""What :meth:`Backend.holding` says when the fingers hold an object the robot cannot name: a real
gripper senses that it closed on something, not what (the executive names it: it knows what it
grasped and sees where that is, :func:`sparta_bt.control.skills.holds`)."""


class BackendLost(RuntimeError):
    """The backend can no longer be driven, so the run halts at once (no more commands).

    ``recoverable`` says whether waiting may bring it back (a robot side that stopped
    answering may return; one that another client took over will not): the run then calls
    :meth:`Backend.reconnect` and goes on where it stopped. One raised during a tick
    (:func:`positions`) halts the run for good.
    """

    recoverable = False


@runtime_checkable
class Backend(Protocol):
    """A robot and its scene, advanced one control period at a time by :meth:`step`."""

    control_dt: float
    """The control period in seconds: the tree is ticked once per period."""

    def joint_state(self) -> dict[str, float]:
        """Joint positions by name (rad, or m for prismatic joints); a joint the robot does not measure
        now (a failed encoder) is absent (:func:`positions` of the joints a node needs says so)."""

    def joint_velocities(self) -> dict[str, float]:
        """Joint velocities by name (rad/s or m/s)."""

    def velocity_limits(self) -> dict[str, float]:
        """The robot's joint velocity limits by name (rad/s or m/s; inf where it has none): the executive
        plans no joint faster than this, and a robot side clips what is faster."""

    def object_poses(self) -> dict[str, np.ndarray]:
        """World poses (4x4) of the tracked objects by name; an object out of sight is absent."""

    def base_pose(self) -> np.ndarray:
        """The robot base's world pose (4x4)."""

    def command(self, joint_names, positions=None, velocities=None) -> None:
        """Joint position (or velocity) targets for the named joints, for this control period."""

    def gripper(self, side: str, action: str) -> str | None:
        """``"open"`` or ``"close"`` the gripper of arm ``side``; returns the object released, if known."""

    def holding(self, side: str) -> str | None:
        """The object held by arm ``side``, :data:`SOMETHING` for an object it cannot name, or ``None``."""

    def time(self) -> float:
        """Seconds since the start of the run (simulated or wall-clock)."""

    def step(self) -> None:
        """Advance one control period; a :class:`BackendLost` when the backend is gone."""

    def reconnect(self, wait: float) -> bool:
        """Try for up to ``wait`` seconds to reach a lost backend again; whether it is back."""

    def close(self) -> None:
        """Release what the backend holds (a simulator, sockets); the backend is unusable after."""


def positions(backend: Backend, names) -> np.ndarray:
    """The measured positions of the joints ``names``, or :class:`BackendLost` naming one the robot does not
    measure now: the run halts (a joint it does not use, such as the head's, may be unmeasured)."""
    js = backend.joint_state()
    q = np.array([js.get(n, np.nan) for n in names], dtype=float)
    if not np.isfinite(q).all():
        name = list(names)[int(np.flatnonzero(~np.isfinite(q))[0])]
        if name not in backend.velocity_limits():  # not a lost encoder: a robot description that does not match
            raise BackendLost(f"joint {name} is not a joint of this robot: the robot's description has no such joint")
        raise BackendLost(f"joint {name} is not measured: the robot reports no position for it")
    return q
