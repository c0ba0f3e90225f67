"""Timing: toppra retiming of planned joint paths, ruckig jerk-limited online tracking.

- :func:`retime` turns a joint-space path (for example the QP iterated into a path in plan
  mode) into a time-optimal trajectory under joint velocity and acceleration limits
  (toppra, constant-acceleration parametrisation), sampled at the control period. toppra
  holds the limits at its gridpoints; where the sampled trajectory exceeds them in between
  (a few per cent on curved paths), the limits are tightened by that ratio and the path is
  timed again, so the returned samples respect the limits.
- :class:`Tracker` follows a moving target (the QP's next state in online mode) with
  ruckig, one state-to-state update per control tick, jerk-limited. ruckig's community
  edition computes trajectories through intermediate waypoints with a cloud service; this
  module never asks for intermediate waypoints, so nothing leaves the machine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Trajectory:
    """A timed joint trajectory: times ``t`` (s) and, per sample, positions, velocities and accelerations."""

    t: np.ndarray  # (N,)
    q: np.ndarray  # (N, n)
    qd: np.ndarray
    qdd: np.ndarray

    @property
    def duration(self) -> float:
        """The time (s) of the last sample, 0 for an empty trajectory."""
        return float(self.t[-1]) if len(self.t) else 0.0


def _thin(path: np.ndarray, max_points: int) -> np.ndarray:
    """At most ``max_points`` waypoints, evenly spaced along the path's arc length, ends kept."""
    d = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    keep = np.concatenate([[True], np.diff(d) > 1e-9])
    path, d = path[keep], d[keep]
    if len(path) <= max_points:
        return path
    idx = np.unique(np.searchsorted(d, np.linspace(0, d[-1], max_points)).clip(0, len(path) - 1))
    return path[idx]


def retime(path, v_max, a_max, dt: float = 0.01, max_points: int = 40) -> Trajectory:
    """A time-optimal trajectory through ``path`` (N, n) within the limits, sampled every ``dt``."""
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    ta.setup_logging("WARNING")
    path = _thin(np.asarray(path, float), max_points)
    n = path.shape[1]
    if len(path) < 2:
        return Trajectory(np.zeros(1), path[:1], np.zeros((1, n)), np.zeros((1, n)))
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    spline = ta.SplineInterpolator(s / s[-1], path)
    v0, a0 = np.asarray(v_max, float), np.asarray(a_max, float)
    v, a = v0.copy(), a0.copy()
    for _ in range(4):  # toppra holds the limits at its gridpoints; tighten until they hold in between too
        inst = algo.TOPPRA(
            [constraint.JointVelocityConstraint(np.c_[-v, v]), constraint.JointAccelerationConstraint(np.c_[-a, a])],
            spline,
            parametrizer="ParametrizeConstAccel",
        )
        traj = inst.compute_trajectory(0.0, 0.0)
        if traj is None:
            raise RuntimeError("toppra found no feasible timing for this path")
        ts = np.arange(0.0, traj.duration + dt, dt)
        ts[-1] = min(ts[-1], traj.duration)
        out = Trajectory(ts, traj(ts), traj(ts, 1), traj(ts, 2))
        over_v = np.max(np.abs(out.qd) / v0)
        over_a = np.max(np.abs(out.qdd) / a0)
        if over_v <= 1.0 and over_a <= 1.0:
            return out
        v, a = v / max(over_v, 1.0) * 0.98, a / max(over_a, 1.0) * 0.98
    raise RuntimeError("toppra's timing keeps exceeding the limits between gridpoints")


class Tracker:
    """ruckig, state to state: each ``update(target)`` moves one control period towards the target."""

    def __init__(self, n: int, dt: float, v_max, a_max, j_max):
        from ruckig import InputParameter, OutputParameter, Ruckig

        self.otg = Ruckig(n, dt)
        self.inp, self.out = InputParameter(n), OutputParameter(n)
        self.inp.max_velocity = list(np.asarray(v_max, float))
        self.inp.max_acceleration = list(np.asarray(a_max, float))
        self.inp.max_jerk = list(np.asarray(j_max, float))
        self.n = n

    def reset(self, q, qd=None, qdd=None):
        """Set the current state: positions ``q`` and velocities, accelerations (zero when not given)."""
        self.inp.current_position = list(np.asarray(q, float))
        self.inp.current_velocity = list(np.zeros(self.n) if qd is None else qd)
        self.inp.current_acceleration = list(np.zeros(self.n) if qdd is None else qdd)

    def update(self, target_q, target_qd=None):
        """The next (position, velocity, acceleration) towards the target; raises on a ruckig error."""
        from ruckig import Result

        self.inp.target_position = list(np.asarray(target_q, float))
        self.inp.target_velocity = list(np.zeros(self.n) if target_qd is None else target_qd)
        res = self.otg.update(self.inp, self.out)
        if res not in (Result.Working, Result.Finished):
            raise RuntimeError(f"ruckig could not track the target: {res}")
        self.out.pass_to_input(self.inp)
        return np.array(self.out.new_position), np.array(self.out.new_velocity), np.array(self.out.new_acceleration)
