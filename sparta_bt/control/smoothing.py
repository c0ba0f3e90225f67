"""Timing: toppra retiming of planned joint paths, ruckig jerk-limited online tracking.

- :func:`retime` turns a joint-space path (for example the QP iterated into a path in plan
  mode) into a time-optimal trajectory under joint velocity and acceleration limits
  (toppra, a cubic spline in time), sampled at the control period. toppra holds the limits
  at its gridpoints; where the sampled trajectory exceeds them in between (a few per cent
  on curved paths), the limits are tightened by that ratio and the path is timed again;
  finally the timing is slowed down uniformly as far as the velocity, acceleration and
  jerk limits need, so the returned samples respect all three.
- :class:`Stream` is the last stage of every command: ruckig's velocity interface, one
  update per control tick, turns the velocity a phase asks for (the QP's, or a retimed
  trajectory's with a correction towards it) into commands within the velocity,
  acceleration and jerk limits. ruckig's community edition computes trajectories through
  intermediate waypoints with a cloud service; this module never asks for waypoints, so
  nothing leaves the machine.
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


def retime(path, v_max, a_max, dt: float = 0.01, max_points: int = 40, j_max=None, slowdown=None) -> Trajectory:
    """A time-optimal trajectory through ``path`` (N, n) within the limits, sampled every ``dt``.

    toppra times the path under the velocity and acceleration limits (a cubic spline in time,
    so the acceleration is continuous); with ``j_max`` the timing is slowed down uniformly
    until the sampled jerk keeps to it too, and with ``slowdown`` (a trajectory -> the factor
    >= 1 its timing must be slowed down by, for limits of another space such as the tool's
    speed) by that factor too.
    """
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
            parametrizer="ParametrizeSpline",
        )
        traj = inst.compute_trajectory(0.0, 0.0)
        if traj is None:
            raise RuntimeError("toppra found no feasible timing for this path")
        out = _sample(traj, dt, 1.0)
        over_v = np.max(np.abs(out.qd) / v0)
        over_a = np.max(np.abs(out.qdd) / a0)
        if over_v <= 1.0 and over_a <= 1.0:
            break
        v, a = v / max(over_v, 1.0) * 0.98, a / max(over_a, 1.0) * 0.98
    f = max(1.0, over_v, float(np.sqrt(over_a)))  # still over between gridpoints: slow the whole timing down
    if j_max is not None:
        fine = _sample(traj, dt / 8, f)  # finer than the control period: the peak jerk, not a sample of it
        over_j = (
            np.max(np.abs(np.diff(fine.qdd, axis=0)) / (dt / 8) / np.asarray(j_max, float)) if len(fine.t) > 2 else 0.0
        )
        f *= max(1.0, float(over_j)) ** (1.0 / 3.0)
    if slowdown is not None:
        f *= max(1.0, float(slowdown(_sample(traj, dt, f))))
    return _sample(traj, dt, f * 1.001 if f > 1.0 else 1.0)


def _sample(traj, dt: float, f: float) -> Trajectory:
    """``traj`` slowed down by ``f`` (>= 1), sampled every ``dt``, its last sample at its end."""
    duration = traj.duration * f
    ts = np.arange(0.0, duration + dt, dt)
    ts[-1] = min(ts[-1], duration)
    return Trajectory(ts, traj(ts / f), traj(ts / f, 1) / f, traj(ts / f, 2) / f**2)


class Stream:
    """The commanded state of a chain, moved one control period at a time by ruckig within v, a and j limits.

    ``track(qd_target)`` is ruckig's velocity interface, one update per period, the joints
    phase-synchronised: they reach the target velocity together, as fast as the slowest
    allows within its acceleration and jerk limits (a joint more than ten times slower to
    accelerate than the fastest, the PR2's torso lift, goes on its own, so that it does not
    slow the arm down), so the command's velocity keeps the
    direction of the target's (the tool moves the way the QP asked, and two tools coupled by
    one QP stay together) and every command is continuous in position, velocity and
    acceleration whatever the phase asking for it wants. State: ``q``, ``qd``, ``qdd`` (the
    last command).
    """

    def __init__(self, n: int, dt: float, v_max, a_max, j_max):
        from ruckig import ControlInterface, InputParameter, OutputParameter, Ruckig, Synchronization

        self.dt, self.n = float(dt), n
        self.v_max = np.asarray(v_max, float)
        self.a_max = np.asarray(a_max, float)
        self.j_max = np.asarray(j_max, float)
        self.otg = Ruckig(n, dt)
        self.inp, self.out = InputParameter(n), OutputParameter(n)
        self.inp.control_interface = ControlInterface.Velocity
        # the joints move together (the tool keeps the QP's direction), but a joint far slower to
        # accelerate than the rest (the PR2's torso lift) on its own, so it does not slow them all down
        slow = self.a_max < 0.1 * float(np.max(self.a_max)) if n else np.zeros(0, bool)
        self.inp.synchronization = Synchronization.Phase
        if slow.any():
            self.inp.per_dof_synchronization = [Synchronization.No if s else Synchronization.Phase for s in slow]
        self.inp.max_velocity = list(self.v_max)
        self.inp.max_acceleration = list(self.a_max)
        self.inp.max_jerk = list(self.j_max)
        self.reset(np.zeros(n))

    def reset(self, q, qd=None, qdd=None) -> None:
        """Start from positions ``q``, at rest unless velocities ``qd`` and accelerations ``qdd`` are given."""
        self.q = np.asarray(q, float).copy()
        self.qd = np.zeros(self.n) if qd is None else np.asarray(qd, float).copy()
        self.qdd = np.zeros(self.n) if qdd is None else np.asarray(qdd, float).copy()
        self.inp.current_position = list(self.q)
        self.inp.current_velocity = list(self.qd)
        self.inp.current_acceleration = list(self.qdd)

    @property
    def at_rest(self) -> bool:
        """No joint moving faster than 1e-3 (rad/s or m/s), none accelerating faster than 1e-2."""
        return bool(np.max(np.abs(self.qd)) < 1e-3 and np.max(np.abs(self.qdd)) < 1e-2)

    def track(self, qd_target) -> tuple[np.ndarray, np.ndarray]:
        """The next command ``(q, qd)`` towards velocities ``qd_target`` (clipped to the velocity limits)."""
        from ruckig import Result

        # a state set from outside the limits (a direct command) is taken back within them first
        self.inp.current_velocity = list(np.clip(self.qd, -self.v_max, self.v_max))
        self.inp.current_acceleration = list(np.clip(self.qdd, -self.a_max, self.a_max))
        self.inp.target_velocity = list(np.clip(np.asarray(qd_target, float), -self.v_max, self.v_max))
        self.inp.target_acceleration = [0.0] * self.n
        res = self.otg.update(self.inp, self.out)
        if res not in (Result.Working, Result.Finished):
            raise RuntimeError(f"ruckig could not follow the velocity target: {res}")
        self.out.pass_to_input(self.inp)
        self.q = np.array(self.out.new_position)
        self.qd = np.array(self.out.new_velocity)
        self.qdd = np.array(self.out.new_acceleration)
        return self.q, self.qd
