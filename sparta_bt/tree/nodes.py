"""Behaviour-tree nodes: Grasp, Place, Hold, and the conditions IsHolding and AtGoal.

Nodes are py_trees behaviours with ports (:class:`TypedNode`), so that py_trees' own
BehaviorTree.CPP XML parser builds them from a file; each port is declared by its type
(:mod:`sparta_bt.tree.ports`), which reads its value. Each ``update()``
does one control tick: it reads the robot state and object poses from the
:class:`~sparta_bt.backend.Backend`, solves the likelihood QP for the current phase and
commands the arm's joints. A phase ends when its likelihood anneals; a node returns
SUCCESS when its post-condition holds and FAILURE, with the reason in ``feedback_message``,
on a timeout (simulated seconds), an unsolvable QP or a dropped object. Nodes know nothing
of PyBullet.

Goals are ports: ``mean`` (x y z rx ry rz) and ``sd`` (six standard deviations) of
``reference_T_object`` for Place, of ``object_T_hand`` for Grasp (the demonstrated hand
frame relative to the object), so that editing the XML changes what the robot does.
The shared :class:`Context` reaches every node through ``tree.setup(context=...)``; the
blackboard carries the object poses (``/objects``, refreshed every tick by the executive),
the active step (``/active_step``) and each node's outcome (``/results``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar

import numpy as np
import py_trees
from py_trees.common import Status
from py_trees.ports import PortsMixin

from .. import geometry
from ..backend import Backend
from ..control.likelihood import AttachedObject, Goal, Term
from ..control.qp import ControllerConfig, LikelihoodQP, goal_errors
from ..control.skills import VIA_COV, world_goal
from ..robot import RobotModel
from .ports import ARM, BOOL, COUNT, OBJECT, OBJECTS, POSE, SECONDS, SPREADS, TEXT, TOLERANCE, Port, Vector, port

PLAUSIBLE = 22.46  # chi-square(6) at 0.999: a pose this close to the mean is one the goal admits


def _plausible(residuals: np.ndarray, position_error: float, rotation_error: float) -> bool:
    """A pose the goal admits: within its spread (chi-square 0.999), or within 3 cm and 15 degrees of its mean."""
    return float(residuals @ residuals) <= PLAUSIBLE or (position_error <= 0.03 and rotation_error <= np.radians(15))


def parse_vector(text: str, n: int, what: str) -> np.ndarray:
    """``n`` finite numbers from ``text`` (:class:`~sparta_bt.tree.ports.PortError` naming ``what`` if not)."""
    return Vector(n).parse(text, what)


def format_vector(v) -> str:
    """Numbers as a port writes them: six significant digits, separated by spaces."""
    return POSE.format(v)


class TypedNode(PortsMixin):
    """A sparta-bt node: its ports declared in ``PORTS`` by type, read as typed values with :meth:`port`.

    ``PORTS`` (name -> :class:`~sparta_bt.tree.ports.Port`) also becomes py_trees'
    ``INPUT_PORTS``, which hold the text of the file; ``MODEL_KIND`` is the node's element
    in a ``<TreeNodesModel>``.
    """

    PORTS: ClassVar[dict[str, Port]]
    MODEL_KIND: ClassVar[str] = "Action"

    def __init_subclass__(cls, **kwargs: Any) -> None:
        if "PORTS" in vars(cls):
            cls.INPUT_PORTS = dict(cls.PORTS)
            cls.OUTPUT_PORTS = {}
        super().__init_subclass__(**kwargs)

    def port(self, name: str) -> Any:
        """The value of port ``name``, parsed by the port's declared type."""
        return self.PORTS[name].parse(self.get_input(name), f"{self.name}: {name}")


@dataclass
class Context:
    """What every node shares: the backend, the robot, its arms' chains and controllers."""

    backend: Backend
    robot: RobotModel
    objects: set
    hand_in_tool: np.ndarray
    config: ControllerConfig = field(default_factory=ControllerConfig)
    heights: dict = field(default_factory=dict)  # object name -> height of its top above its origin
    footprints: dict = field(default_factory=dict)  # object name -> radius of its footprint (m)
    releasing: dict = field(default_factory=dict)
    _chains: dict = field(default_factory=dict)
    _controllers: dict = field(default_factory=dict)
    _bb: Any = None

    @property
    def blackboard(self):
        """``/objects`` (world poses, refreshed every tick), ``/active_step`` and ``/results`` (node -> outcome)."""
        if self._bb is None:
            bb = py_trees.blackboard.Client(name="sparta-bt")
            for key in ("objects", "active_step", "results"):
                bb.register_key(key=key, access=py_trees.common.Access.WRITE)
            bb.objects, bb.active_step, bb.results = {}, "", {}
            self._bb = bb
        return self._bb

    def publish_poses(self) -> None:
        """Write the objects' world poses to the blackboard (once a tick)."""
        self.blackboard.objects = self.backend.object_poses()

    def chain(self, arm: str):
        """The kinematic chain of ``arm``: the torso lift joint and the arm's joints to its tool frame."""
        if arm not in self._chains:
            a = self.robot.arms[arm]
            self._chains[arm] = self.robot.chain(["torso_lift_joint", *self.robot.groups[a.group]], a.tool_frame)
        return self._chains[arm]

    def controller(self, arm: str) -> LikelihoodQP:
        """The likelihood QP that moves ``arm`` (one per arm, made on first use)."""
        if arm not in self._controllers:
            self._controllers[arm] = LikelihoodQP(self.chain(arm), self.config, base=self.backend.base_pose())
        return self._controllers[arm]

    def q(self, arm: str) -> np.ndarray:
        """The joint positions of ``arm``'s chain."""
        js = self.backend.joint_state()
        return np.array([js[n] for n in self.chain(arm).joints])

    def refs(self) -> dict:
        """The world poses a goal may refer to: ``world`` and every object."""
        return {"world": np.eye(4), **self.backend.object_poses()}

    def tool_pose(self, arm: str) -> np.ndarray:
        """The world pose of ``arm``'s tool frame."""
        return self.backend.base_pose() @ self.chain(arm).fk(self.q(arm))


@dataclass
class Phase:
    """One part of a skill: a motion to a goal, or an action (a gripper command, a check) and a wait."""

    name: str
    goal: Callable[[], Goal] | None = None  # for a motion
    obj: Callable[[], AttachedObject] | None = None  # what the motion moves to the goal
    action: Callable[[], str | None] | None = None  # a gripper command, or a check (a failure reason)
    wait: float = 0.0  # seconds to wait after the action
    tol: tuple = (0.02, np.radians(10.0))
    via: bool = True  # via-points end when within tolerance, not only on annealing
    freeze: bool = False  # hold the reference poses of the phase's start (do not chase a bumped object)


class _Skill(TypedNode, py_trees.behaviour.Behaviour):
    """A node that runs a list of phases, one control tick per update."""

    def __init__(self, name: str, **kwargs):
        super().__init__(name=name, **kwargs)
        self.context: Context | None = None

    def setup(self, **kwargs):
        """Take the shared :class:`Context` (``tree.setup(context=...)``)."""
        self.context = kwargs.get("context", self.context)

    @property
    def ctx(self) -> Context:
        """The shared context (RuntimeError before ``tree.setup(context=...)``)."""
        if self.context is None:
            raise RuntimeError(f"{self.name}: no context; call tree.setup(context=...)")
        return self.context

    def phases(self) -> list[Phase]:
        """The skill's phases, in order, for the world as it is when the node starts."""
        raise NotImplementedError

    def initialise(self) -> None:
        """Plan the phases and start the clock."""
        ctx = self.ctx
        self.arm = self.port("arm")
        self.plan = self.phases()
        self.k = 0
        self.ticks = 0
        self.history: list[float] = []
        self.started = ctx.backend.time()
        self.wait_until: float | None = None
        self.frozen: dict | None = None
        self.feedback_message = self.plan[0].name if self.plan else ""
        ctx.blackboard.active_step = f"{self.port('step')}: {self.name.rsplit('.', 1)[-1]}"

    def fail(self, reason: str) -> Status:
        """FAILURE, with ``reason`` as the feedback message."""
        self.feedback_message = f"{self.name}: {reason}"
        return Status.FAILURE

    def terminate(self, new_status):
        """Record the outcome under ``/results``."""
        if self.context is not None and new_status in (Status.SUCCESS, Status.FAILURE):
            results = dict(self.context.blackboard.results)
            results[self.name.rsplit(".", 1)[-1]] = {
                "status": new_status.name.lower(),
                "t": self.context.backend.time(),
                "reason": self.feedback_message if new_status == Status.FAILURE else "",
            }
            self.context.blackboard.results = results

    def update(self) -> Status:
        """One control tick of the current phase."""
        ctx = self.ctx
        if ctx.backend.time() - self.started > self.port("timeout"):
            return self.fail(f"timed out after {self.port('timeout'):.0f} s in phase '{self.plan[self.k].name}'")
        while self.k < len(self.plan):
            ph = self.plan[self.k]
            self.feedback_message = ph.name
            if ph.action is not None:
                if self.wait_until is None:
                    res = ph.action()
                    if isinstance(res, str):
                        return self.fail(res)
                    self.wait_until = ctx.backend.time() + ph.wait
                if ctx.backend.time() < self.wait_until:
                    return Status.RUNNING
                self.wait_until = None
                self.k += 1
                continue
            return self._move(ph)
        return Status.SUCCESS

    def _move(self, ph: Phase) -> Status:
        ctx = self.ctx
        assert ph.goal is not None and ph.obj is not None
        ctl = ctx.controller(self.arm)
        chain = ctl.chain
        q = ctx.q(self.arm)
        if ph.freeze:
            if self.frozen is None:
                self.frozen = ctx.refs()
            refs = {**ctx.refs(), **{k: v for k, v in self.frozen.items() if k != self.port("object")}}
        else:
            refs = ctx.refs()
        goal, obj = ph.goal(), ph.obj()
        qdot, nll, To = ctl.tick(q, goal, obj, refs)
        if qdot is None:
            return self.fail(f"phase '{ph.name}': the QP has no solution")
        ctx.backend.command(chain.joints, positions=q + qdot * ctl.cfg.dt)
        self.history.append(nll)
        self.ticks += 1
        pe, re = goal_errors(goal, To, refs)
        w = ctl.cfg.anneal_window
        annealed = len(self.history) > w and self.history[-w - 1] - self.history[-1] < ctl.cfg.anneal_tol
        if (ph.via and pe <= ph.tol[0] and re <= ph.tol[1]) or annealed:
            if not ph.via and not _plausible(goal.residuals(To, refs), pe, re):
                return self.fail(
                    f"phase '{ph.name}': the likelihood annealed {pe * 100:.1f} cm and "
                    f"{np.degrees(re):.0f} deg from the goal mean, outside the goal's spread "
                    "(out of reach or blocked?)"
                )
            self.k += 1
            self.history = []
            self.frozen = None
        return Status.RUNNING


_COMMON = {
    "object": port(OBJECT, "the object to move"),
    "arm": port(ARM, "right or left"),
    "mean": port(POSE, "goal mean: x y z rx ry rz"),
    "sd": port(SPREADS, "goal standard deviations (6)"),
    "step": port(TEXT, "skeleton step", default="-"),
    "timeout": port(SECONDS, "seconds", default="40"),
}


def _goal(reference: str, mean: np.ndarray, sd: np.ndarray) -> Goal:
    return Goal([Term(reference, mean, np.diag(sd**2))])


class Grasp(_Skill):
    """Grasp ``object`` with ``arm``: pre-grasp, in along the approach axis, close the gripper."""

    PORTS = dict(_COMMON)

    def phases(self):
        """Open, pre-grasp 10 cm back along the approach axis, in to the grasp, close, check."""
        ctx = self.ctx
        obj_name = self.port("object")
        goal = _goal(obj_name, self.port("mean"), self.port("sd"))
        chain = ctx.chain(self.arm)
        hand = AttachedObject(chain, ctx.backend.base_pose(), ctx.hand_in_tool)
        tool = AttachedObject(chain, ctx.backend.base_pose())

        def pregrasp():
            T = ctx.refs()[obj_name] @ goal.terms[0].M @ geometry.inverse(ctx.hand_in_tool)  # the tool at the grasp
            T[:3, 3] -= 0.10 * T[:3, 0]
            return world_goal(T, VIA_COV)

        def open_():
            ctx.backend.gripper(self.arm, "open")

        def close():
            ctx.backend.gripper(self.arm, "close")

        def check():
            held = ctx.backend.holding(self.arm)
            if held != obj_name:
                return f"nothing between the fingers after closing ({obj_name} not grasped)"

        return [
            Phase("open the gripper", action=open_, wait=0.3),
            Phase("pre-grasp", goal=pregrasp, obj=lambda: tool),
            Phase("in to the grasp", goal=lambda: goal, obj=lambda: hand, via=False),
            Phase("close the gripper", action=close, wait=0.6),
            Phase("check the grasp", action=check),
        ]


class Place(_Skill):
    """Place the held ``object`` relative to ``reference``: lift, carry, lower, release, retreat.

    The lift clears by 4 cm the tops of objects standing within 15 cm of the object (so a
    toast comes out of a toaster's slot before it moves sideways) and the point above the
    placement; the carry ends 10 cm above the placement (or 4 cm above the reference's top)
    and the lowering holds the reference poses of its start.
    """

    PORTS = {**_COMMON, "reference": port(OBJECT, "the object the goal is relative to")}

    def phases(self):
        """Lift, carry to above the placement, lower, release, retreat."""
        ctx = self.ctx
        obj_name, ref = self.port("object"), self.port("reference")
        goal = _goal(ref, self.port("mean"), self.port("sd"))
        chain = ctx.chain(self.arm)
        base = ctx.backend.base_pose()
        tool = AttachedObject(chain, base)
        T_tool = ctx.tool_pose(self.arm)
        held = AttachedObject(chain, base, geometry.relative(T_tool, ctx.refs()[obj_name]))
        start = held.pose(ctx.q(self.arm))

        def above_pose():
            """10 cm above the placement, and at least 4 cm above the reference's top."""
            refs = ctx.refs()
            T = refs[ref] @ goal.terms[0].M
            top = refs[ref][2, 3] + ctx.heights.get(ref, 0.0) if ref in refs else T[2, 3]
            T[2, 3] += max(0.10, top + 0.04 - T[2, 3])
            return T

        clearance = above_pose()[2, 3]
        refs0 = ctx.refs()
        around = [
            refs0[n][2, 3] + h
            for n, h in ctx.heights.items()  # tops of what stands around it (a toaster's slot)
            if n != obj_name and n in refs0 and np.linalg.norm(refs0[n][:2, 3] - start[:2, 3]) < 0.15
        ]
        lift_z = max([start[2, 3] + 0.10, clearance] + [top + 0.04 for top in around])

        def lifted():
            T = start.copy()
            T[2, 3] = lift_z
            return world_goal(T, VIA_COV)

        def above():
            return world_goal(above_pose(), VIA_COV)

        def release():
            ctx.releasing[self.arm] = True
            ctx.backend.gripper(self.arm, "open")

        def retreat():
            T = ctx.tool_pose(self.arm)
            T[:3, 3] -= 0.08 * T[:3, 0]
            return world_goal(T, VIA_COV)

        retreat_goal = {}

        def retreat_once():
            if "g" not in retreat_goal:
                retreat_goal["g"] = retreat()
            return retreat_goal["g"]

        def placed():
            """After the retreat, the object must rest where the goal admits it (else Retry places it again)."""
            refs = ctx.refs()
            if obj_name not in refs:
                return f"{obj_name} is out of sight after the release"
            r = goal.residuals(refs[obj_name], refs)
            pe, re = goal_errors(goal, refs[obj_name], refs)
            if not _plausible(r, pe, re):
                return (
                    f"{obj_name} rests {pe * 100:.1f} cm and {np.degrees(re):.0f} deg from the goal mean "
                    f"relative to {ref}, outside the goal's spread"
                )
            return None

        return [
            Phase("lift", goal=lifted, obj=lambda: held),
            Phase("carry", goal=above, obj=lambda: held, tol=(0.004, np.radians(4.0))),
            Phase("lower", goal=lambda: goal, obj=lambda: held, via=False, freeze=True),
            Phase("release", action=release, wait=0.4),
            Phase("retreat", goal=retreat_once, obj=lambda: tool),
            Phase("check the placement", action=placed),
        ]

    def terminate(self, new_status):
        """Record the outcome; the arm is no longer releasing."""
        super().terminate(new_status)
        if self.context is not None and getattr(self, "arm", None):
            self.context.releasing.pop(self.arm, None)


RIDER_TOLERANCE = 0.05  # m a rider may shift on a held object of unknown size before it counts as fallen off


class Hold(TypedNode, py_trees.decorators.Decorator):
    """Keep ``object`` in ``arm``'s hand while the child runs: FAILURE if it drops (before the child releases it).

    The backend senses the grasp (in simulation, the object's pose in the fingers; on the
    robot, the gripper's aperture and effort). Each of ``riders`` (objects carried on the
    held one: a toast on a plate) must stay on it: within the held object's footprint radius
    of where it sat when the Hold began (:data:`RIDER_TOLERANCE` if the size is unknown);
    one that falls off fails the Hold too, so the Retry around it acts.
    """

    PORTS = {
        "object": _COMMON["object"],
        "arm": _COMMON["arm"],
        "riders": port(OBJECTS, "objects carried on the held one (space-separated)", default=""),
    }
    MODEL_KIND = "Decorator"

    def __init__(self, name: str, child, **kwargs):
        super().__init__(name=name, child=child, **kwargs)
        self.context = None

    def setup(self, **kwargs):
        """Take the shared :class:`Context` (``tree.setup(context=...)``)."""
        self.context = kwargs.get("context", self.context)

    def initialise(self) -> None:
        """Remember where each rider sits on the held object."""
        refs: dict = self.context.refs() if self.context is not None else {}
        obj = self.port("object")
        self.seats = {
            r: geometry.relative(refs[obj], refs[r]) for r in self.port("riders") if obj in refs and r in refs
        }

    def update(self):
        """The child's status; FAILURE if the object left the hand, or a rider fell off it, while the child runs."""
        ctx = self.context
        arm, obj = self.port("arm"), self.port("object")
        if self.decorated.status != Status.RUNNING:  # the child finished (and may have let go on purpose)
            self.feedback_message = self.decorated.feedback_message
            return self.decorated.status
        if ctx.releasing.get(arm):
            self.feedback_message = self.decorated.feedback_message
            return self.decorated.status
        if ctx.backend.holding(arm) != obj:
            self.feedback_message = f"{self.name}: {obj} dropped"
            return Status.FAILURE
        refs = ctx.refs()
        room = ctx.footprints.get(obj, RIDER_TOLERANCE)
        for rider, seat in self.seats.items():
            if obj in refs and rider in refs:
                moved = np.linalg.norm(geometry.relative(refs[obj], refs[rider])[:3, 3] - seat[:3, 3])
                if moved > room:
                    self.feedback_message = f"{self.name}: {rider} fell off {obj} ({moved * 100:.0f} cm)"
                    return Status.FAILURE
        self.feedback_message = self.decorated.feedback_message
        return self.decorated.status


class IsHolding(TypedNode, py_trees.behaviour.Behaviour):
    """SUCCESS while ``arm`` holds ``object``."""

    PORTS = {"object": _COMMON["object"], "arm": _COMMON["arm"]}
    MODEL_KIND = "Condition"

    def setup(self, **kwargs):
        """Take the shared :class:`Context` (``tree.setup(context=...)``)."""
        self.context = kwargs.get("context")

    def update(self):
        """SUCCESS if the arm holds the object, else FAILURE."""
        held = self.context.backend.holding(self.port("arm"))
        return Status.SUCCESS if held == self.port("object") else Status.FAILURE


class AtGoal(TypedNode, py_trees.behaviour.Behaviour):
    """SUCCESS when ``object`` is within ``tolerance`` (m) of the goal mean relative to ``reference``."""

    PORTS = {
        "object": _COMMON["object"],
        "reference": Place.PORTS["reference"],
        "mean": _COMMON["mean"],
        "tolerance": port(TOLERANCE, "metres", default="0.02"),
    }
    MODEL_KIND = "Condition"

    def setup(self, **kwargs):
        """Take the shared :class:`Context` (``tree.setup(context=...)``)."""
        self.context = kwargs.get("context")

    def update(self):
        """SUCCESS if the object is within the tolerance of the goal mean, else FAILURE."""
        refs = self.context.refs()
        obj, ref = self.port("object"), self.port("reference")
        M = geometry.from_6d(self.port("mean"))
        X = geometry.relative(refs[ref], refs[obj])
        ok = np.linalg.norm(X[:3, 3] - M[:3, 3]) <= self.port("tolerance")
        return Status.SUCCESS if ok else Status.FAILURE


# The names a tree file uses, here only: sparta-bt's node types (tag -> class, whose PORTS name its ports)
# and the control nodes py_trees' parser builds (tag -> ports).
NODE_TYPES: dict[str, type[TypedNode]] = {
    "Grasp": Grasp,
    "Place": Place,
    "Hold": Hold,
    "IsHolding": IsHolding,
    "AtGoal": AtGoal,
}
BUILTIN: dict[str, dict[str, Port]] = {
    "Sequence": {"memory": port(BOOL, default="true")},
    "Selector": {"memory": port(BOOL, default="true")},
    "Fallback": {"memory": port(BOOL, default="true")},
    "Retry": {"num_failures": port(COUNT)},
    "Parallel": {"success_count": port(TEXT, default="-1"), "failure_count": port(TEXT, default="1")},
}
