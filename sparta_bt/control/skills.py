"""Skills that tree nodes call: approach a grasp, lift-transport-lower a placement, retreat.

Each skill is a short sequence of goals, each run through the likelihood QP
(:class:`~.qp.LikelihoodQP`); in plan mode the ticks are integrated into a joint path that
:func:`~.smoothing.retime` times with toppra. Via-points (the pre-grasp, the lift, the
point above the placement) are tight Gaussians on the moved object's world pose; the last
phase of a skill is the step's own goal, so the skill ends where its likelihood anneals.

- ``approach``: the tool frame to ``offset`` behind the grasp pose along the tool's
  approach axis (+x), then in along that axis to the grasp goal.
- ``place``: lift the held object by ``lift``, carry it to ``lift`` above the placement the
  goal's most certain term implies, then lower it to maximise the goal's likelihood.
- ``retreat``: the tool back along its approach axis by ``distance``.

Plan mode is the skills above plus :func:`execute` (stream the retimed trajectory to a
command callback); online mode is :class:`OnlineController` (QP every tick, ruckig
tracking of its next state, so moving references are followed as they move).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import geometry
from .likelihood import AttachedObject, Goal, Term
from .qp import LikelihoodQP, StepResult
from .smoothing import Trajectory, retime

VIA_COV = np.diag([1e-4] * 3 + [np.radians(5.0) ** 2] * 3)  # 1 cm, 5 degrees


@dataclass
class SkillResult:
    """How a skill ended: ``success`` and ``reason``, the joint ``path`` ``(N, n)``, each phase's
    :class:`~.qp.StepResult` and, when retimed and successful, the timed ``trajectory``."""

    success: bool
    reason: str
    path: np.ndarray
    phases: list[StepResult] = field(default_factory=list)
    trajectory: Trajectory | None = None


def world_goal(T: np.ndarray, cov=VIA_COV) -> Goal:
    """A via-point: one Gaussian on the moved object's world pose ``T`` (4x4), tangent covariance ``cov``."""
    return Goal([Term("world", geometry.to_6d(T), cov)])


def implied_pose(goal: Goal, refs: dict) -> np.ndarray:
    """The object's world pose at the mean of the goal's most certain direct term."""
    direct = [t for t in goal.terms if not t.inverse] or goal.terms
    t = min(direct, key=lambda t: np.linalg.slogdet(t.cov)[1])
    T = refs[t.reference] @ t.M
    return geometry.inverse(T) if t.inverse else T


class Skills:
    """Approach, place and retreat in plan mode on one controller (see the module docstring).

    ``a_max`` are the joint acceleration limits for retiming (default 2 per joint); without
    ``retime_paths`` the skills return untimed joint paths.
    """

    def __init__(self, controller: LikelihoodQP, a_max=None, retime_paths: bool = True):
        self.ctl = controller
        n = controller.chain.n
        self.a_max = np.full(n, 2.0) if a_max is None else np.asarray(a_max, float)
        self.retime_paths = retime_paths

    def _run(self, q, phases, obj: AttachedObject, refs) -> SkillResult:
        refs = {"world": np.eye(4), **refs}
        results, path = [], [np.asarray(q, float)[None]]
        for goal in phases:
            res = self.ctl.run(path[-1][-1], goal, obj, refs)
            results.append(res)
            path.append(res.path[1:])
            if not res.success:
                return SkillResult(False, res.reason, np.vstack(path), results)
        full = np.vstack(path)
        traj = (
            retime(full, self.ctl.v_max, self.a_max, self.ctl.cfg.dt) if self.retime_paths and len(full) > 1 else None
        )
        return SkillResult(True, "done", full, results, traj)

    def approach(self, q, grasp: Goal, tool: AttachedObject, refs, offset: float = 0.10) -> SkillResult:
        """Move the tool to ``offset`` (m) behind the grasp along its approach axis (+x), then in to the grasp goal."""
        refs_w = {"world": np.eye(4), **refs}
        T = implied_pose(grasp, refs_w)
        pre = T.copy()
        pre[:3, 3] -= offset * T[:3, 0]  # back along the approach axis
        return self._run(q, [world_goal(pre), grasp], tool, refs)

    def place(self, q, goal: Goal, held: AttachedObject, refs, lift: float = 0.10) -> SkillResult:
        """Lift the held object by ``lift`` (m), carry it to ``lift`` above the placement, lower it onto the goal."""
        refs_w = {"world": np.eye(4), **refs}
        now = held.pose(q)
        up = now.copy()
        up[2, 3] += lift
        target = implied_pose(goal, refs_w)
        above = target.copy()
        above[2, 3] += lift
        return self._run(q, [world_goal(up), world_goal(above), goal], held, refs)

    def retreat(self, q, tool: AttachedObject, distance: float = 0.10) -> SkillResult:
        """Move the tool back along its approach axis by ``distance`` (m)."""
        T = tool.pose(q)
        back = T.copy()
        back[:3, 3] -= distance * T[:3, 0]
        return self._run(q, [world_goal(back)], tool, {})


def execute(trajectory: Trajectory, command) -> None:
    """Plan mode: stream a retimed trajectory's positions and velocities to ``command(q, qd)``."""
    for q, qd in zip(trajectory.q, trajectory.qd):
        command(q, qd)


class OnlineController:
    """Online mode: every control tick, the QP's next state becomes ruckig's target.

    The QP reads the reference objects' current poses at every tick, so a moving reference
    moves the target (replanning is continuous); ruckig turns the sequence of targets into
    jerk-limited motion at the control rate. ``tick`` returns the command for this period and
    whether the goal's likelihood has annealed.
    """

    def __init__(self, controller: LikelihoodQP, a_max=None, j_max=None, lookahead: int = 5):
        from .smoothing import Tracker

        n = controller.chain.n
        self.ctl = controller
        self.tracker = Tracker(
            n,
            controller.cfg.dt,
            controller.v_max,
            np.full(n, 2.0) if a_max is None else a_max,
            np.full(n, 30.0) if j_max is None else j_max,
        )
        self.lookahead = lookahead
        self.history: list[float] = []

    def reset(self, q):
        """Start from joint positions ``q`` at rest, forgetting the likelihood history."""
        self.tracker.reset(q)
        self.q = np.asarray(q, float).copy()
        self.history = []

    def tick(self, goal: Goal, obj: AttachedObject, refs: dict):
        """``(q, qd, annealed)`` for this control period; raises if the QP has no solution."""
        refs = {"world": np.eye(4), **refs}
        qdot, nll, _ = self.ctl.tick(self.q, goal, obj, refs)
        if qdot is None:
            raise RuntimeError("the QP has no solution (limits cannot all be met)")
        lo, hi = self.ctl.lo, self.ctl.hi
        target = np.clip(
            self.q + qdot * self.ctl.cfg.dt * self.lookahead,
            np.where(np.isfinite(lo), lo, -np.inf),
            np.where(np.isfinite(hi), hi, np.inf),
        )
        q, qd, _ = self.tracker.update(target)
        self.q = q
        self.history.append(nll)
        w = self.ctl.cfg.anneal_window
        annealed = (
            len(self.history) > w
            and self.history[-w - 1] - self.history[-1] < self.ctl.cfg.anneal_tol
            and float(np.max(np.abs(qd))) < 1e-2
        )  # a steady lag behind a moving target is not the end
        return q, qd, annealed
