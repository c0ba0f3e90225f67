"""The skills the tree's nodes run: phase plans for a grasp and a placement, and their runner.

A skill is a list of :class:`Phase`: motions (a goal for an object on the arm, reached by
maximising its likelihood) and actions (a gripper command, a check) with a wait.
:class:`SkillRun` executes one, one control tick per :meth:`SkillRun.tick`, on an
:class:`Arm` (the skills' view of one arm of the robot: its chain, its QP controller and its
command :class:`~.smoothing.Stream`). It knows nothing of behaviour trees; a node parses its
ports, builds the plan (:func:`grasp_plan`, :func:`place_plan`) and ticks the run.

Each motion phase runs in one of three modes; a run's mode (:data:`MODES`, a node port) is
one of them for every phase, or ``smooth``: each phase its own (``Phase.mode``):

- ``online`` (the default): each tick the QP, at the measured joint positions and the
  reference poses sensed at that tick, gives the velocity that removes the residual over
  :data:`ONLINE_HORIZON` seconds, and the stream follows it within the acceleration and
  jerk limits. The command may lead the joints by up to :data:`RESYNC` in free motion (so
  that a joint that sags under a load is still driven to the goal) and by
  :data:`CONTACT_LEAD` while lowering an object onto its support (``Phase.contact``) and
  while an action waits; beyond, the stream restarts from where the joints are, so that what
  resists the motion is not pushed harder (a gripper closing on a plate's rim does not press
  it into the table; a knife lowered onto the mat is not dragged over it). The phase ends where the likelihood anneals,
  or, guarded (``Phase.guarded``: the approach to a grasp), as soon as its NLL has risen
  :data:`PUSHED` above the best it reached, the references' own motion since the phase began
  costs as much, and the goal admits the pose (:func:`plausible`): the fingers met the object
  and pushing on would shove or tip it (a knife 1 cm thick rolls onto its edge under fingertips
  that land on its top). An arm held off by something else goes on. It follows a reference that moves
  while the arm moves (the object the fingers close in on, another arm's hand) and is
  compliant in contact; it is what the success rates in docs/evaluation.md are measured with.
- ``plan``: when the phase starts, the likelihood QP is iterated from the commanded state
  until it anneals (the reference poses as they are then) and toppra times the path within
  the joints' velocity and acceleration limits and the tool's (:func:`~.smoothing.retime`);
  each tick the stream follows the trajectory's next sample (its velocity, plus the
  position error over :data:`PLAN_TRACKING`), so ruckig adds the jerk limit where toppra's
  acceleration steps. Time-optimal up to that, and on the path the QP found, for a free
  motion to a target that stands still; ``smooth`` uses it for the pre-grasp, lift, carry
  and retreat. It is slower than ``online`` in practice (each planned phase ends at rest;
  an online via phase ends on the move) and toppra finds no timing for some paths; the
  figures are in docs/evaluation.md.
- ``direct``: each tick the QP at the measured joint positions gives the Gauss-Newton step
  that removes the residual in one tick, and the joints are commanded one tick of it ahead
  of where they are. The command's velocity jumps from tick to tick (no acceleration or
  jerk limit): kept for comparison, and for backends that smooth commands themselves.

Planned and online motion, and the braking while an action waits, go through the arm's
stream (ruckig), which continues from wherever the last command left the joints, so the
joints' velocity, acceleration and jerk limits hold at every tick, across phases and nodes;
a motion phase that starts with the stream at rest starts it from the measured joints
(contact may hold them off the last command). Each
motion phase's commands are reported to ``Arm.log`` as one ``motion`` record (its mode and
every commanded position, velocity and acceleration; ``hold`` for the braking while an
action waits), which the run's trace keeps.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
from scipy.spatial.transform import Rotation
from scipy.stats import chi2

from .. import geometry
from ..backend import SOMETHING, positions
from .likelihood import AttachedObject, Goal, Term
from .qp import LikelihoodQP, goal_errors
from .smoothing import Stream, Trajectory, retime

VIA_COV = np.diag([1e-4] * 3 + [np.radians(5.0) ** 2] * 3)  # 1 cm, 5 degrees
MODES = ("direct", "smooth", "plan", "online")
ONLINE_HORIZON = 0.3  # s: online, the QP removes the residual over this time
RESYNC = 0.05  # rad (m): a command this far from the measured joints restarts from them
SLIP = 0.03  # m: an object the robot cannot name stays held while within this of where the grasp had it
CONTACT_LEAD = 0.01  # rad (m): the same, lowering onto a support and while an action waits
PLAN_TRACKING = 0.1  # s: plan mode streams a timed trajectory's velocity plus its position error over this time
SETTLED = 1e-3  # rad (m): a planned phase ends when the command is this close to its end (or 1 s after it)
PLAUSIBLE = 0.999  # a pose whose squared whitened residual is within this quantile of chi-square is one the goal admits
GRASP_OFFSET = 0.10  # m behind the grasp, along the approach axis, where the approach starts
RETREAT = 0.08  # m the tool backs off along its approach axis after a release
PUSHED = 2.0  # nats: a guarded phase ends once its NLL is this far above its best by the references' motion


def traj_dt(traj: Trajectory) -> float:
    """The sample period of a timed trajectory."""
    return float(traj.t[1] - traj.t[0]) if len(traj.t) > 1 else 1.0


def best_pose(goal: Goal, refs: dict, iterations: int = 20) -> np.ndarray:
    """The object pose (4x4) the goal's product of Gaussians likes best, the references where they are
    (Gauss-Newton on the object's world pose, from the most certain term's mean)."""
    T = implied_pose(goal, refs)
    for _ in range(iterations):
        r, J = goal.residuals_and_twist_jacobian(T, refs)
        step = -np.linalg.lstsq(J, r, rcond=None)[0]
        T = T.copy()
        T[:3, 3] += step[:3]
        T[:3, :3] = Rotation.from_rotvec(step[3:]).as_matrix() @ T[:3, :3]
        if np.linalg.norm(step) < 1e-9:
            break
    return T


def plausible(goal: Goal, T_o: np.ndarray, refs: dict) -> tuple[bool, float, float]:
    """Whether the goal admits the object pose ``T_o``, and its distance (m, rad) from the pose the goal
    likes best (:func:`best_pose`): admitted within the goal's spread there (its NLL above the best one by
    no more than the :data:`PLAUSIBLE` quantile of chi-square with 6 degrees of freedom), or within 3 cm
    and 15 degrees of it. References that disagree (a scene unlike the demonstrations) shift the best
    pose; they do not make every pose implausible."""
    best = best_pose(goal, refs)
    r, r0 = goal.residuals(T_o, refs), goal.residuals(best, refs)
    pe = float(np.linalg.norm(T_o[:3, 3] - best[:3, 3]))
    re = float(np.linalg.norm(geometry.rotation_log(best[:3, :3].T @ T_o[:3, :3])))
    within = float(r @ r - r0 @ r0) <= float(chi2.ppf(PLAUSIBLE, 6))
    return (within or (pe <= 0.03 and re <= np.radians(15))), pe, re


_WORLD = np.eye(4)  # the world frame's pose, read-only, shared by every tick's references
_WORLD.flags.writeable = False


def world_goal(T: np.ndarray, cov=VIA_COV) -> Goal:
    """A via-point: one Gaussian on the moved object's world pose ``T`` (4x4), tangent covariance ``cov``."""
    return Goal([Term("world", geometry.to_6d(T), cov)])


def implied_pose(goal: Goal, refs: dict) -> np.ndarray:
    """The object's world pose at the mean of the goal's most certain direct term."""
    direct = [t for t in goal.terms if not t.inverse] or goal.terms
    t = min(direct, key=lambda t: t.logdet)
    T = refs[t.reference] @ t.M
    return refs[t.reference] @ geometry.inverse(t.M) if t.inverse else T


@dataclass
class Phase:
    """One part of a skill: a motion of ``obj()`` to ``goal()``, or an ``action`` and a ``wait`` (s).

    An action returns a failure reason, or None. A motion with ``via`` ends within ``tol``
    (m, rad) of its goal; one without ends where the likelihood anneals, and fails there
    unless the goal admits the pose (:func:`plausible`); a ``guarded`` one also ends, admitted, where
    moving on makes its likelihood worse by moving the references (:data:`PUSHED`). ``freeze`` holds the reference
    poses of the phase's start (do not chase an object the motion bumps); ``mode`` is the
    phase's own (see the module docstring).
    """

    name: str
    goal: Callable[[], Goal] | None = None
    obj: Callable[[], AttachedObject] | None = None
    action: Callable[[], str | None] | None = None
    wait: float = 0.0
    tol: tuple = (0.02, np.radians(10.0))
    via: bool = True
    freeze: bool = False
    mode: str = "plan"
    contact: bool = False  # it ends pressing the object on a support (online: the command leads by CONTACT_LEAD)
    guarded: bool = False  # online: it ends where moving on pushes the references (the goal admitting the pose)


@dataclass
class Arm:
    """One arm as the skills see it: the backend, the arm's chain and QP, and its command stream."""

    name: str
    backend: Any  # a sparta_bt.backend.Backend
    controller: LikelihoodQP
    stream: Stream
    hand_in_tool: np.ndarray
    heights: dict = field(default_factory=dict)  # object -> height of its top above its origin (m)
    log: Callable[[dict], None] | None = None
    releasing: bool = False  # a Place has opened the fingers on purpose
    grips: dict = field(default_factory=dict)  # (side, object) -> its pose in the tool frame when grasped (shared)

    @property
    def chain(self):
        """The chain the arm's QP moves: the torso and the arm's joints to its tool frame."""
        return self.controller.chain

    def q(self) -> np.ndarray:
        """The measured positions of the chain's joints (:class:`~sparta_bt.backend.BackendLost` if one is not)."""
        return positions(self.backend, self.chain.joints)

    def refs(self) -> dict:
        """The world poses a goal may refer to: ``world`` and every object."""
        return {"world": _WORLD, **self.backend.object_poses()}

    def tool_pose(self) -> np.ndarray:
        """The world pose of the tool frame (measured)."""
        return self.backend.base_pose() @ self.chain.fk(self.q())

    def tool(self, tool_T_o: np.ndarray | None = None) -> AttachedObject:
        """The tool frame, or an object held at ``tool_T_o`` in it, as a thing the QP moves."""
        return AttachedObject(self.chain, self.backend.base_pose(), tool_T_o)

    def sync(self) -> None:
        """Restart the stream from the measured joints if the command is far from them (first use, a reconnect)."""
        q = self.q()
        if not np.all(np.isfinite(self.stream.q)) or np.max(np.abs(self.stream.q - q)) > RESYNC:
            self.stream.reset(q)

    def send(self, qd_target) -> None:
        """One command: the stream's next state towards the velocities ``qd_target``; never for a chain with a joint
        the robot does not measure now (:class:`~sparta_bt.backend.BackendLost`: a planned motion reads no joints)."""
        positions(self.backend, self.chain.joints)
        q, qd = self.stream.track(qd_target)
        self.backend.command(self.chain.joints, positions=q, velocities=qd)


class SkillRun:
    """Runs a skill's phases on ``arm``, one control tick per :meth:`tick`; ``mode`` overrides the phases' own."""

    def __init__(self, arm: Arm, phases: list[Phase], mode: str = "online", timeout: float = 40.0, label: str = ""):
        if mode not in MODES:
            raise ValueError(f"mode {mode!r}: expected one of {', '.join(MODES)}")
        self.arm, self.phases, self.mode, self.timeout, self.label = arm, phases, mode, timeout, label
        self.k = 0
        self.started = arm.backend.time()
        self.wait_until: float | None = None
        self.active: dict | None = None  # the motion phase under way: its mode, plan, history, record
        self.message = phases[0].name if phases else ""
        arm.sync()

    @property
    def phase(self) -> str:
        """The name of the phase under way."""
        return self.phases[min(self.k, len(self.phases) - 1)].name if self.phases else ""

    def tick(self) -> tuple[str, str]:
        """``("running" | "success" | "failure", message)`` after this tick's command."""
        now = self.arm.backend.time()
        if now - self.started > self.timeout:
            return self._fail(f"timed out after {self.timeout:.0f} s in phase '{self.phase}'")
        while self.k < len(self.phases):
            ph = self.phases[self.k]
            self.message = ph.name
            if ph.action is None:
                return self._move(ph)
            if self.wait_until is None:
                res = ph.action()
                if isinstance(res, str):
                    return self._fail(res)
                self.wait_until = now + ph.wait
            if now < self.wait_until:
                if self.mode != "direct":  # brake to rest while waiting (a direct command already stands still)
                    if self.active is None:
                        self.active = self._state(ph, "hold")
                        q = self.arm.q()
                        if np.max(np.abs(self.arm.stream.q - q)) > CONTACT_LEAD:  # push on nothing while waiting
                            self.arm.stream.reset(q, self.arm.stream.qd, self.arm.stream.qdd)
                    self.arm.send(np.zeros(self.arm.chain.n))
                    self._note(self.active["record"])
                return "running", self.message
            self._end_phase()
            self.wait_until = None
            self.k += 1
        return "success", "done"

    def stop(self) -> None:
        """End the phase under way (a halt or a failure): its motion record is reported."""
        self._end_phase()

    def _fail(self, reason: str) -> tuple[str, str]:
        self._end_phase()
        return "failure", reason

    def _end_phase(self) -> None:
        a, self.active = self.active, None
        if a is not None and a["record"]["q"] and self.arm.log is not None:
            self.arm.log(a["record"])

    def _note(self, record: dict) -> None:
        """Add this tick's command to ``record``."""
        s = self.arm.stream
        record["q"].append([round(float(v), 6) for v in s.q])
        record["qd"].append([round(float(v), 6) for v in s.qd])
        record["qdd"].append([round(float(v), 5) for v in s.qdd])

    def _state(self, ph: Phase, mode: str, refs: dict | None = None) -> dict:
        """A phase under way in ``mode`` (``hold``: an action's wait), with its empty motion record."""
        return {
            "mode": mode,
            "refs": refs if ph.freeze else None,
            "start": refs,  # the reference poses where the phase started
            "ticks": 0,
            "history": [],
            "record": {
                "event": "motion",
                "t": round(self.arm.backend.time(), 4),
                "node": self.label,
                "arm": self.arm.name,
                "phase": ph.name,
                "mode": mode,
                "dt": self.arm.stream.dt,
                "joints": list(self.arm.chain.joints),
                "q": [],
                "qd": [],
                "qdd": [],
            },
        }

    def _start(self, ph: Phase) -> dict | str:
        """The state of motion phase ``ph`` as it starts (its plan in plan mode), or a failure reason."""
        mode = ph.mode if self.mode == "smooth" else self.mode
        refs = self.arm.refs()
        a = self._state(ph, mode, refs)
        if self.arm.stream.at_rest:  # start from where the joints are (contact may hold them off the command)
            self.arm.stream.reset(self.arm.q())
        if mode == "plan":
            assert ph.goal is not None and ph.obj is not None
            ctl = self.arm.controller
            res = ctl.run(self.arm.stream.q, ph.goal(), ph.obj(), refs)
            if res.reason.startswith("the QP has no solution"):
                return f"phase '{ph.name}': {res.reason}"
            s = self.arm.stream
            try:
                a["plan"] = (
                    retime(res.path, s.v_max, s.a_max, s.dt, slowdown=self._tool_limits)
                    if len(res.path) > 1
                    else Trajectory(np.zeros(1), res.path[:1], np.zeros((1, ctl.chain.n)), np.zeros((1, ctl.chain.n)))
                )
            except RuntimeError as exc:
                return f"phase '{ph.name}': {exc}"
        return a

    def _tool_limits(self, traj: Trajectory) -> float:
        """How much ``traj`` must be slowed down for the tool to keep to the controller's speed limits (per
        axis, as in the QP) and its linear acceleration limit."""
        cfg, chain = self.arm.controller.cfg, self.arm.chain
        v = np.array([chain.fk_jacobian(q)[1] @ qd for q, qd in zip(traj.q, traj.qd)])
        over = max(np.max(np.abs(v[:, :3])) / cfg.tool_linear_speed, np.max(np.abs(v[:, 3:])) / cfg.tool_angular_speed)
        if len(v) > 1:
            acc = np.max(np.linalg.norm(np.diff(v[:, :3], axis=0), axis=1)) / traj_dt(traj)
            over = max(over, float(np.sqrt(acc / cfg.tool_linear_acceleration)))
        return float(over)

    def _refs(self, a: dict) -> dict:
        """The reference poses for this tick: as sensed, or as they were when a frozen phase started."""
        live = self.arm.refs()
        return {**live, **{k: v for k, v in a["refs"].items() if k in live}} if a["refs"] else live

    def _move(self, ph: Phase) -> tuple[str, str]:
        if self.active is None:
            a = self._start(ph)
            if isinstance(a, str):
                return self._fail(a)
            self.active = a
        a = self.active
        arm, s = self.arm, self.arm.stream
        goal = None
        if a["mode"] == "plan":
            traj = a["plan"]
            i = min(a["ticks"] + 1, len(traj.t) - 1)
            arm.send(traj.qd[i] + (traj.q[i] - s.q) / PLAN_TRACKING)  # ruckig keeps the jerk limit
            settled = np.max(np.abs(traj.q[-1] - s.q)) < SETTLED and np.max(np.abs(s.qd)) < SETTLED / PLAN_TRACKING
            finished = i >= len(traj.t) - 1 and (settled or a["ticks"] - i > 1.0 / s.dt)
        else:  # direct or online: the QP at the measured joints, every tick, until the likelihood anneals
            assert ph.goal is not None and ph.obj is not None
            direct = a["mode"] == "direct"
            q = arm.q()
            goal = ph.goal()  # once a tick: a via-point's goal is made afresh from the references
            qdot, nll, To = arm.controller.tick(
                q, goal, ph.obj(), self._refs(a), horizon=None if direct else ONLINE_HORIZON, braking=not direct
            )
            if qdot is None:
                return self._fail(f"phase '{ph.name}': the QP has no solution")
            if direct:
                dt = arm.controller.cfg.dt
                s.reset(q + qdot * dt, qdot, (qdot - s.qd) / dt)
                arm.backend.command(arm.chain.joints, positions=s.q, velocities=qdot)
            else:
                lead = CONTACT_LEAD if ph.contact else RESYNC  # pressing on a support (the lowering): push less
                if np.max(np.abs(s.q - q)) > lead:  # what resists the motion is not pushed harder than this
                    s.reset(q, s.qd, s.qdd)
                arm.send(qdot)
            h = a["history"]
            h.append(nll)
            w = arm.controller.cfg.anneal_window
            finished = len(h) > w and h[-w - 1] - h[-1] < arm.controller.cfg.anneal_tol
            if not finished and ph.guarded and nll > min(h) + PUSHED:
                # worse by what the references' own motion since the start costs: the motion pushes what it met
                pushed = nll - goal.nll(To, a["start"]) > PUSHED
                finished = pushed and plausible(goal, To, self._refs(a))[0]
        a["ticks"] += 1
        self._note(a["record"])
        assert ph.goal is not None and ph.obj is not None
        if not finished and ph.via and a["mode"] != "plan":
            To = ph.obj().pose(arm.q())
            assert goal is not None
            pe, re = goal_errors(goal, To, arm.refs())
            finished = pe <= ph.tol[0] and re <= ph.tol[1]
        if not finished:
            return "running", self.message
        if not ph.via:
            ok, pe, re = plausible(ph.goal(), ph.obj().pose(arm.q()), self._refs(a))
            if not ok:
                return self._fail(
                    f"phase '{ph.name}': the likelihood annealed {pe * 100:.1f} cm and "
                    f"{np.degrees(re):.0f} deg from the goal's best pose, outside the goal's spread "
                    "(out of reach or blocked?)"
                )
        self._end_phase()
        self.k += 1
        return "running", self.message


def holds(arm: Arm, side: str, obj: str) -> bool:
    """Whether arm ``side`` holds ``obj``, seen through ``arm`` (its view, or a union whose primary tool is ``side``'s).

    The backend may name what the fingers hold; a real gripper only senses that it holds
    something (:data:`~sparta_bt.backend.SOMETHING`): then it is ``obj`` while the fingers are
    within :data:`SLIP` of where the grasp had them on ``obj`` (or ``obj`` is out of sight). The
    fingers' place on the object is compared, not the object's centre, which a small turn in
    the hand moves far on a large object.
    """
    held = arm.backend.holding(side)
    if held == obj:
        return True
    if held != SOMETHING:
        return False
    grip, poses = arm.grips.get((side, obj)), arm.backend.object_poses()
    if grip is None or obj not in poses:
        return grip is not None
    fingers_on_obj = geometry.relative(poses[obj], arm.tool_pose())[:3, 3]
    return float(np.linalg.norm(fingers_on_obj - geometry.inverse(grip)[:3, 3])) <= SLIP


def forget_grips(arm: Arm, side: str) -> None:
    """The fingers of ``side`` opened: they hold nothing they grasped before."""
    for key in [k for k in arm.grips if k[0] == side]:
        del arm.grips[key]


def grasp_plan(arm: Arm, obj: str, goal: Goal) -> list[Phase]:
    """Open, to :data:`GRASP_OFFSET` behind the grasp along the approach axis (plan), in to the grasp
    (online: the object may move as the fingers reach it; guarded: it stops where the fingers would
    push the object on), close, check that the fingers hold ``obj``.

    ``goal`` is over the pose of the demonstrated hand frame (``Arm.hand_in_tool``) relative to ``obj``.
    """
    hand, tool = arm.tool(arm.hand_in_tool), arm.tool()

    def pregrasp():
        T = implied_pose(goal, arm.refs()) @ geometry.inverse(arm.hand_in_tool)  # the tool at the grasp
        T[:3, 3] -= GRASP_OFFSET * T[:3, 0]
        return world_goal(T)

    def open_():
        forget_grips(arm, arm.name)
        arm.backend.gripper(arm.name, "open")

    def close():
        arm.backend.gripper(arm.name, "close")

    def check():
        refs = arm.refs()
        # closed on something where the hand is at obj's grasp (the goal admits it): that is obj
        if arm.backend.holding(arm.name) == SOMETHING and obj in refs and plausible(goal, hand.pose(arm.q()), refs)[0]:
            arm.grips[(arm.name, obj)] = geometry.relative(arm.tool_pose(), refs[obj])
        if not holds(arm, arm.name, obj):
            return f"nothing between the fingers after closing ({obj} not grasped)"
        return None

    return [
        Phase("open the gripper", action=open_, wait=0.3),
        # the approach along the approach axis starts turned as the grasp is: the fingers come in
        # straight instead of turning over the table or against the object (a fork, a baton)
        Phase("pre-grasp", goal=pregrasp, obj=lambda: tool, tol=(0.01, np.radians(3.0))),
        Phase("in to the grasp", goal=lambda: goal, obj=lambda: hand, via=False, mode="online", guarded=True),
        Phase("close the gripper", action=close, wait=0.6),
        Phase("check the grasp", action=check),
    ]


def place_plan(arm: Arm, obj: str, reference: str, goal: Goal) -> list[Phase]:
    """Lift, carry to above the placement, lower onto it (online), release, retreat, check the placement.

    The lift clears by 4 cm the tops of objects standing within 15 cm of ``obj`` (so a toast
    comes out of a toaster's slot before it moves sideways) and the point above the
    placement; the carry ends 10 cm above the placement (or 4 cm above the top of
    ``reference``); the lowering holds the reference poses of its start. After the retreat
    ``obj`` must rest where the goal admits it, else the skill fails with the distance (so a
    Retry places it again).
    """
    tool = arm.tool()
    held = arm.tool(geometry.relative(arm.tool_pose(), arm.refs()[obj]))
    retreat: dict = {}

    def release():
        arm.releasing = True
        forget_grips(arm, arm.name)
        arm.backend.gripper(arm.name, "open")

    def back():
        if "goal" not in retreat:  # fixed where the retreat starts
            T = arm.tool_pose()
            T[:3, 3] -= RETREAT * T[:3, 0]
            retreat["goal"] = world_goal(T)
        return retreat["goal"]

    def placed():
        refs = arm.refs()
        if obj not in refs:
            return f"{obj} is out of sight after the release"
        ok, pe, re = plausible(goal, refs[obj], refs)
        if not ok:
            return (
                f"{obj} rests {pe * 100:.1f} cm and {np.degrees(re):.0f} deg from the goal's best pose "
                f"relative to {reference}, outside the goal's spread"
            )
        return None

    refs = arm.refs()
    there = plausible(goal, refs[obj], refs)[0]  # already put there (by two arms): only let go
    return [
        *([] if there else carry_phases(arm, obj, reference, goal, held)),
        Phase("release", action=release, wait=0.4),
        Phase("retreat", goal=back, obj=lambda: tool),
        Phase("check the placement", action=placed),
    ]


def lift_height(arm: Arm, obj: str, start: np.ndarray, refs: dict) -> float:
    """How high (world z) ``obj``, at ``start``, is lifted: 10 cm up, and 4 cm above the tops of the
    objects standing within 15 cm of it (so a toast comes out of a toaster's slot first)."""
    around = [
        refs[n][2, 3] + h
        for n, h in arm.heights.items()
        if n != obj and n in refs and np.linalg.norm(refs[n][:2, 3] - start[:2, 3]) < 0.15
    ]
    return max([start[2, 3] + 0.10] + [top + 0.04 for top in around])


def carry_phases(
    arm: Arm, obj: str, reference: str, goal: Goal, held: AttachedObject, contact: bool = True
) -> list[Phase]:
    """Lift ``obj`` (moved as ``held``), carry it to above the placement ``goal``, lower it there (online).

    The lift clears by 4 cm the tops of objects standing within 15 cm of ``obj`` (so a toast
    comes out of a toaster's slot before it moves sideways) and the point above the
    placement; the carry ends 10 cm above the placement (or 4 cm above the top of
    ``reference``); the lowering holds the reference poses of its start and, with ``contact``,
    ends pressing the object on its support (``Phase.contact``).
    """
    refs0 = arm.refs()
    start = held.pose(arm.q())

    def above_pose():
        """10 cm above the placement, and at least 4 cm above the reference's top."""
        refs = arm.refs()
        T = implied_pose(goal, refs)
        top = refs[reference][2, 3] + arm.heights.get(reference, 0.0) if reference in refs else T[2, 3]
        T[2, 3] += max(0.10, top + 0.04 - T[2, 3])
        return T

    lift_z = max(lift_height(arm, obj, start, refs0), above_pose()[2, 3])
    lifted: dict = {}

    def lift():  # straight up from where the lift starts (after a turn back), fixed then
        if "goal" not in lifted:
            T = held.pose(arm.q())
            T[2, 3] = max(lift_z, T[2, 3])
            lifted["goal"] = world_goal(T)
        return lifted["goal"]

    turned = geometry.rotation_log(start[:3, :3].T @ implied_pose(goal, refs0)[:3, :3])
    upright = []
    if np.linalg.norm(turned) > np.radians(30.0):  # held turned (after a pour): turn it back where it is first
        tool = AttachedObject(held.chain, held.base)  # the tool frame of the chain that carries it

        def back():  # the tool where it is, turned as the placement will have it
            T = tool.pose(arm.q())
            T[:3, :3] = (implied_pose(goal, arm.refs()) @ geometry.inverse(held.tool_T_o))[:3, :3]
            return world_goal(T)

        upright = [Phase("turn back", goal=back, obj=lambda: tool, tol=(0.01, np.radians(8.0)), mode="online")]
    return [
        *upright,
        Phase("lift", goal=lift, obj=lambda: held),
        Phase("carry", goal=lambda: world_goal(above_pose()), obj=lambda: held, tol=(0.004, np.radians(4.0))),
        Phase("lower", goal=lambda: goal, obj=lambda: held, via=False, freeze=True, mode="online", contact=contact),
    ]


def waypoint_plan(arm: Arm, obj: str, goal: Goal, dwell: float) -> list[Phase]:
    """Lift the held ``obj``, carry it upright to where the tool will be at the waypoint ``goal``, turn it into
    the goal's pose there and hold it still for ``dwell`` seconds; it stays in the hand.

    The lift is a placement's (:func:`carry_phases`); the carry keeps the object's orientation,
    so that what it holds is not spilled on the way (the turn is about the tool, where the
    fingers hold it: a cup pours over a bowl, not beside it). The turn ends where the
    likelihood anneals and fails unless the goal admits the pose (:func:`plausible`).
    """
    tool = arm.tool()
    tool_T_o = geometry.relative(arm.tool_pose(), arm.refs()[obj])
    held = arm.tool(tool_T_o)
    refs0 = arm.refs()
    start = held.pose(arm.q())

    def carried():  # the tool where the turn leaves it, turned as it is now
        T = best_pose(goal, arm.refs()) @ geometry.inverse(tool_T_o)
        T[:3, :3] = arm.tool_pose()[:3, :3]
        return world_goal(T)

    lifted = start.copy()
    lifted[2, 3] = lift_height(arm, obj, start, refs0)

    def still():
        return None

    return [
        Phase("lift", goal=lambda: world_goal(lifted), obj=lambda: held),
        Phase("carry", goal=carried, obj=lambda: tool, tol=(0.01, np.radians(8.0))),
        Phase("turn", goal=lambda: goal, obj=lambda: held, via=False, mode="online"),
        Phase("dwell", action=still, wait=dwell),
    ]


def two_arm_carry_plan(both: Arm, obj: str, reference: str, goal: Goal, leaving: Arm) -> list[Phase]:
    """Carry ``obj``, held by two arms, to the ``goal`` where one of them, ``leaving``, lets go.

    ``both`` is the two arms as one: its chain a :class:`~sparta_bt.robot.chain.ChainUnion` of
    the arm that holds on (the primary) and of ``leaving``, so that one QP moves both arms and
    the torso. The object moves with the primary tool and the QP keeps the leaving tool where it
    holds the object (:class:`~.likelihood.HeldBetween`): lift, carry and lower as a one-arm
    placement does (:func:`carry_phases`); then ``leaving`` opens and backs off
    :data:`RETREAT` along its approach axis while the other arm holds on, and the object must
    still be in that hand.
    """
    from .likelihood import HeldBetween, Pinned

    union = both.chain
    q = both.q()
    base = both.backend.base_pose()
    TA = base @ union.fk(q)
    TB = base @ union.frame(1).fk(q)
    held = HeldBetween(union, base, geometry.relative(TA, both.refs()[obj]), 1, geometry.relative(TA, TB))
    holder = both.name.split("+")[0]
    retreat: dict = {}

    def release():
        leaving.releasing = True
        forget_grips(leaving, leaving.name)
        both.backend.gripper(leaving.name, "open")

    def still_held():
        if not holds(both, holder, obj):
            return f"{obj} is not in the {holder} hand after the {leaving.name} hand let go"
        return None

    def backing_off():  # the leaving tool moves; the holding one stays where it is (they share the torso)
        if "tool" not in retreat:
            q = both.q()
            T = base @ union.frame(1).fk(q)
            T[:3, 3] -= RETREAT * T[:3, 0]
            retreat["goal"] = world_goal(T)
            retreat["tool"] = Pinned(union.frame(1), base, None, 0, base @ union.fk(q))
        return retreat["tool"]

    return [
        *carry_phases(both, obj, reference, goal, held, contact=False),  # a handover lets go in the air
        Phase(f"{leaving.name} lets go", action=release, wait=0.4),
        Phase(f"{leaving.name} backs off", goal=lambda: (backing_off(), retreat["goal"])[1], obj=backing_off),
        Phase("check the other hand holds on", action=still_held),
    ]
