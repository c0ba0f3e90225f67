"""The likelihood QP: one control tick, and a step run until the likelihood anneals.

Every tick solves, with piqp by default (its dense solver set up once and updated every tick,
``solver="piqp-dense"``) or through qpsolvers with any installed backend by name
(``solver="piqp"``, ``"quadprog"``, ...; :func:`solvers` lists them),

    min_qdot  1/2 || r + J qdot dt ||^2 + lambda ||qdot||^2 + w_post || qdot - k (q_post - q) ||^2
    s.t.      max(-v_max, (q_lo - q) / dt) <= qdot <= min(v_max, (q_hi - q) / dt)
              -v_tool <= J_v qdot <= v_tool,   -w_tool <= J_w qdot <= w_tool   (per axis)

where r and J are the goal's whitened residuals and their joint Jacobian
(:mod:`.likelihood`): a damped Gauss-Newton step on the NLL that respects the joint
position limits (as velocity bounds over one tick), the joint velocity limits and a tool
speed limit. A step *anneals* when the NLL improved by less than ``anneal_tol`` over the
last ``anneal_window`` ticks; it then says whether the goal was reached (the moved object
within ``pos_tol`` / ``rot_tol`` of the mean of every term) or not, and why.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import qpsolvers

from .. import geometry
from .likelihood import AttachedObject, Goal, residuals_and_jacobian

FAST_PIQP = "piqp-dense"


def solvers() -> list[str]:
    """The selectable QP backends: every qpsolvers backend installed, and piqp's dense solver directly."""
    out = list(qpsolvers.available_solvers)
    if "piqp" in out:
        out.append(FAST_PIQP)
    return out


@dataclass
class ControllerConfig:
    """Settings of :class:`LikelihoodQP` (see the module docstring for the QP they enter).

    ``dt`` is the tick (s); ``damping`` the lambda on ||qdot||^2; ``posture_weight`` and
    ``posture_gain`` (1/s) pull towards a posture; ``solver`` is one of :func:`solvers`.
    A step anneals when its NLL improved by less than ``anneal_tol`` over ``anneal_window``
    ticks and stops after ``max_ticks`` in any case; it succeeded within ``pos_tol`` (m)
    and ``rot_tol`` (rad). ``velocity_scale`` scales joints' velocity limits by name.
    """

    dt: float = 0.01
    damping: float = 1e-4
    tool_linear_speed: float = 0.25  # m/s, per axis
    tool_angular_speed: float = 1.0  # rad/s, per axis
    tool_linear_acceleration: float = 1.5  # m/s^2, of a planned motion (what rides on a held object stays on)
    posture_weight: float = 0.0
    posture_gain: float = 1.0
    solver: str = FAST_PIQP  # piqp without qpsolvers' per-call conversion; any of solvers()
    anneal_window: int = 50
    anneal_tol: float = 1e-3
    pos_tol: float = 0.01
    rot_tol: float = float(np.radians(3.0))
    max_ticks: int = 3000
    velocity_scale: dict = field(default_factory=dict)  # per joint name, e.g. a faster torso in simulation


@dataclass
class StepResult:
    """How a step run by :meth:`LikelihoodQP.run` ended.

    ``success`` and ``reason`` (for the user) say whether the goal was reached; ``ticks`` run,
    the final ``nll``, the object's largest distance from the terms' means (``pos_err`` in m,
    ``rot_err`` in rad) and the joint ``path`` ``(ticks + 1, n)``.
    """

    success: bool
    reason: str
    ticks: int
    nll: float
    pos_err: float
    rot_err: float
    path: np.ndarray  # (ticks + 1, n) joint positions


def goal_errors(goal: Goal, T_o: np.ndarray, refs: dict) -> tuple[float, float]:
    """Largest position (m) and rotation (rad) distance of the object from the terms' means."""
    pe = re = 0.0
    for t in goal.terms:
        X = geometry.relative(refs[t.reference], T_o)
        if t.inverse:
            X = geometry.inverse(X)
        pe = max(pe, float(np.linalg.norm(X[:3, 3] - t.M[:3, 3])))
        re = max(re, float(np.linalg.norm(geometry.rotation_log(t.M[:3, :3].T @ X[:3, :3]))))
    return pe, re


class LikelihoodQP:
    """Joint velocities that maximise a goal's likelihood, tick by tick, within the robot's limits.

    ``a_max`` (per joint), when given, bounds each joint's speed near a position limit to
    one from which it can still stop there.
    """

    def __init__(self, chain, config: ControllerConfig | None = None, base: np.ndarray | None = None, a_max=None):
        self.chain = chain
        self.a_max = None if a_max is None else np.asarray(a_max, float)
        self.cfg = config or ControllerConfig()
        self.base = np.eye(4) if base is None else base
        scale = np.array([self.cfg.velocity_scale.get(n, 1.0) for n in chain.joints])
        self.v_max = np.where(np.isfinite(chain.velocity), chain.velocity, 3.0) * scale
        self.lo = chain.soft_lower
        self.hi = chain.soft_upper
        # the limits with a missing one as -inf / +inf: q - lo and hi - q are then the room left, inf without a limit
        self._lo = np.where(np.isfinite(self.lo), self.lo, -np.inf)
        self._hi = np.where(np.isfinite(self.hi), self.hi, np.inf)
        self._neg_v_max = -self.v_max
        self._dense = None
        self._dense_shape: tuple = ()
        self._h: dict[int, np.ndarray] = {}
        self._d: dict[int, np.ndarray] = {}
        if self.cfg.solver != FAST_PIQP and self.cfg.solver not in qpsolvers.available_solvers:
            raise ValueError(f"QP solver {self.cfg.solver!r} is not installed (installed: {', '.join(solvers())})")

    def bounds(self, q, braking: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint-velocity bounds (rad/s or m/s) at ``q``: the velocity limits, and the
        position limits over one tick, or, with ``a_max``, the speed from which a joint still stops
        before its limit. Standing still is always allowed (a joint just past a soft limit is not
        forced back faster than the QP can also keep the tool's speed limit)."""
        dt = self.cfg.dt
        room_hi = self._hi - q
        lb = np.maximum(self._neg_v_max, (self._lo - q) / dt)  # -(q - lo) / dt
        ub = np.minimum(self.v_max, room_hi / dt)
        if self.a_max is not None and braking:
            lb = np.maximum(lb, -np.sqrt(2 * self.a_max * np.maximum(q - self._lo, 0)))
            ub = np.minimum(ub, np.sqrt(2 * self.a_max * np.maximum(room_hi, 0)))
        return np.minimum(lb, 0.0), np.maximum(ub, 0.0)

    def tick(
        self, q, goal: Goal, obj: AttachedObject, refs: dict, posture=None, horizon: float | None = None, braking=True
    ):
        """One tick: ``(qdot, nll, T_o)``; qdot is None when the QP has no solution.

        ``nll`` is the goal's negative log-likelihood at ``q``. An object held by two tools adds its coupling's
        residuals to the QP (the other tool stays where it holds the object), not to ``nll``: the coupling strains
        as the two arms move a rigid object between them, and a step must anneal on the goal, not on that strain.

        ``qdot`` would remove the residual in one tick (a Gauss-Newton step), or, with
        ``horizon`` (s), over that time: a gain of 1/horizon, for a command stream that
        cannot change velocity at once. ``braking`` (with ``a_max``) keeps each joint slow enough
        near a limit to stop there; a command that may change velocity at once does not need it.
        """
        cfg = self.cfg
        r, J, To, Jtool = residuals_and_jacobian(goal, obj, q, refs, with_tool=True)
        nll = 0.5 * float(r.dot(r)) + goal.const  # the goal's alone: what a step anneals on
        coupling = getattr(obj, "coupling", None)  # an object held by two tools: the other tool stays on it
        if coupling is not None:
            rc, Jc, Jtool2 = coupling(q)
            r, J, Jtool = np.concatenate([r, rc]), np.vstack([J, Jc]), np.vstack([Jtool, Jtool2])
        n = len(q)
        Js = max(cfg.dt, horizon or 0.0) * J  # (ndarray.dot below: on arrays this small it costs a third of @)
        P, c = Js.T.dot(Js), Js.T.dot(r)
        P += self._damping(n)
        if cfg.posture_weight and posture is not None:
            P.flat[:: n + 1] += 2 * cfg.posture_weight
            c -= 2 * cfg.posture_weight * cfg.posture_gain * (posture - q)
        G = np.concatenate([Jtool.T, -Jtool.T], axis=1).T  # [J_tool; -J_tool], in the column order piqp reads
        h = self._speed_limits(len(G))
        lb, ub = self.bounds(q, braking)
        if cfg.solver == FAST_PIQP:
            qdot = self._piqp(P, c, G, h, lb, ub)
        else:
            qdot = qpsolvers.solve_qp(P, c, G, h, lb=lb, ub=ub, solver=cfg.solver)
        return qdot, nll, To

    def _damping(self, n: int) -> np.ndarray:
        """``2 lambda I`` (n x n), made once per size: one addition instead of a strided one on the diagonal."""
        if n not in self._d:
            self._d[n] = 2 * self.cfg.damping * np.eye(n)
        return self._d[n]

    def _speed_limits(self, rows: int) -> np.ndarray:
        """The tool speed limits of ``rows`` rows of [J_tool; -J_tool] (linear, angular, per tool), made once per size."""
        if rows not in self._h:
            lin = np.tile(np.repeat([True, False], 3), rows // 6)
            self._h[rows] = np.where(lin, self.cfg.tool_linear_speed, self.cfg.tool_angular_speed)
        return self._h[rows]

    def _piqp(self, P, c, G, h, lb, ub):
        """piqp's dense solver called directly, set up once and updated every tick."""
        import piqp

        n = len(c)
        if self._dense is None or self._dense_shape != G.shape:  # set up again when the rows change (a coupling);
            # h, the speed limits, is the same for a shape: an update leaves it
            self._dense_shape = G.shape
            s = piqp.DenseSolver()
            s.settings.verbose = False
            s.setup(P, c, np.zeros((0, n)), np.zeros(0), G, np.full(len(h), -np.inf), h, lb, ub)
            self._dense = s
        else:
            self._dense.update(P=P.T, c=c, G=G, x_l=lb, x_u=ub)  # P.T: P is symmetric, and P.T in column order
        status = self._dense.solve()
        return self._dense.result.x.copy() if status == piqp.PIQP_SOLVED else None

    def run(self, q0, goal: Goal, obj: AttachedObject, refs: dict, posture=None) -> StepResult:
        """Tick (integrating qdot kinematically) until the likelihood anneals; never longer than max_ticks."""
        cfg = self.cfg
        q = np.asarray(q0, float).copy()
        path = [q.copy()]
        history: list[float] = []
        for k in range(cfg.max_ticks):
            qdot, nll, To = self.tick(q, goal, obj, refs, posture)
            if qdot is None:
                pe, re = goal_errors(goal, To, refs)
                return StepResult(
                    False, "the QP has no solution (limits cannot all be met)", k, nll, pe, re, np.array(path)
                )
            history.append(nll)
            q = q + qdot * cfg.dt
            path.append(q.copy())
            w = cfg.anneal_window
            if len(history) > w and history[-w - 1] - history[-1] < cfg.anneal_tol:
                break
        To = obj.pose(q)
        pe, re = goal_errors(goal, To, refs)
        nll = goal.nll(To, refs)
        ok = pe <= cfg.pos_tol and re <= cfg.rot_tol
        if ok:
            reason = "goal reached"
        elif len(history) >= cfg.max_ticks:
            reason = (
                f"no convergence in {cfg.max_ticks} ticks ({pe * 100:.1f} cm, {np.degrees(re):.1f} deg from the goal)"
            )
        else:
            reason = (
                f"the likelihood annealed {pe * 100:.1f} cm and {np.degrees(re):.1f} deg from the goal: "
                "out of reach or blocked by joint limits"
            )
        return StepResult(ok, reason, len(history), nll, pe, re, np.array(path))
