"""Behaviour-tree nodes: Grasp, Place, Split (two arms), Hold, and the conditions IsHolding and AtGoal.

Nodes are py_trees behaviours with ports (:class:`TypedNode`), so that py_trees' own
BehaviorTree.CPP XML parser builds them from a file; each port is declared by its type
(:mod:`sparta_bt.tree.ports`), which reads its value. Grasp and Place are thin: they read
their ports, build the skill's phases (:mod:`sparta_bt.control.skills`) when they start and
tick its :class:`~sparta_bt.control.skills.SkillRun` once per ``update()``: SUCCESS when the
skill's checks pass, FAILURE with the reason in ``feedback_message`` (a timeout in simulated
seconds, an unsolvable QP, a pose the goal does not admit, an object not grasped). The
``mode`` port chooses how the motion is commanded (direct, smooth, plan, online). Nodes
know nothing of PyBullet.

Goals are ports, the whole learned goal as editable numbers: ``mean`` (x y z rx ry rz),
``sd`` (six standard deviations) and ``correlation`` (the 15 above the diagonal) of
``reference_T_object`` for Place, of ``object_T_hand`` for Grasp (the demonstrated hand
frame relative to the object); Place's ``terms`` the step's other references, each as
``reference: mean | sd | correlations``; ``inverse`` adds each term's Gaussian over the
inverse relative pose, derived from it. Editing the XML changes what the robot does.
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
from ..backend import Backend, positions
from ..control import skills
from ..control.likelihood import Goal, Term
from ..control.qp import ControllerConfig, LikelihoodQP
from ..control.smoothing import Stream
from ..files import LocatedError, brief
from ..robot import ChainUnion, RobotModel
from .ports import (
    ARM,
    BOOL,
    CORRELATIONS,
    OBJECT,
    OBJECTS,
    POSE,
    SECONDS,
    SPREADS,
    TERMS,
    TEXT,
    TOLERANCE,
    Choice,
    Port,
    PortError,
    Vector,
    correlation_matrix,
    port,
    read,
    unknown_object,
)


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
        """The value of port ``name``, parsed by the port's declared type.

        A value that is not of the port's type (one a ``{key}`` found on the blackboard: a file's own values are
        checked when it is read), or an object the scene does not have, is a :class:`NodeError`: the run stops
        with it, as BT.CPP's tick throws."""
        info = self.PORTS[name]
        try:
            text = read(self, name)
            value = info.parse(text, f"port {name!r}")
        except PortError as exc:
            raise NodeError(None, None, f"tree node {short_name(self.name)!r}: {exc}") from None
        objects = getattr(getattr(self, "context", None), "objects", None)
        if objects is not None and (obj := unknown_object(info, text, objects)) is not None:
            raise NodeError(
                None, None, f"tree node {short_name(self.name)!r}: port {name!r}: unknown object {brief(obj)}"
            )
        return value


class NodeError(LocatedError):
    """A port a node cannot use when it runs (a ``{key}``'s value of another type, an object not in the scene)."""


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
    log: Callable[[dict], None] | None = None  # where the skills report their motion records (the trace)
    grips: dict = field(default_factory=dict)  # (arm, object) -> its pose in the tool frame when grasped (skills.holds)
    _chains: dict = field(default_factory=dict)
    _controllers: dict = field(default_factory=dict)
    _arms: dict = field(default_factory=dict)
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
            chain = self.chain(arm)
            self._controllers[arm] = LikelihoodQP(
                chain, self.config, base=self.backend.base_pose(), a_max=self.robot.acceleration_limits(chain.joints)
            )
        return self._controllers[arm]

    def arm(self, arm: str) -> skills.Arm:
        """The skills' view of ``arm`` (one per arm, made on first use, so its command stream lives on)."""
        if arm not in self._arms:
            ctl = self.controller(arm)
            joints = ctl.chain.joints
            stream = Stream(
                len(joints),
                self.config.dt,
                ctl.v_max,
                self.robot.acceleration_limits(joints),
                self.robot.jerk_limits(joints),
            )
            stream.reset(np.full(len(joints), np.nan))  # synced to the measured joints on first use
            self._arms[arm] = skills.Arm(
                arm, self.backend, ctl, stream, self.hand_in_tool, self.heights, self.log, grips=self.grips
            )
        return self._arms[arm]

    def both(self, holder: str, other: str) -> skills.Arm:
        """Two arms as one, for a carry with both: one chain over both arms and the torso, its primary
        tool ``holder``'s (made on first use, like :meth:`arm`)."""
        key = f"{holder}+{other}"
        if key not in self._arms:
            union = ChainUnion([self.chain(holder), self.chain(other)])
            ctl = LikelihoodQP(
                union, self.config, base=self.backend.base_pose(), a_max=self.robot.acceleration_limits(union.joints)
            )
            stream = Stream(
                union.n,
                self.config.dt,
                ctl.v_max,
                self.robot.acceleration_limits(union.joints),
                self.robot.jerk_limits(union.joints),
            )
            stream.reset(np.full(union.n, np.nan))
            self._arms[key] = skills.Arm(
                key, self.backend, ctl, stream, self.hand_in_tool, self.heights, self.log, grips=self.grips
            )
        return self._arms[key]

    def q(self, arm: str) -> np.ndarray:
        """The joint positions of ``arm``'s chain (:class:`~sparta_bt.backend.BackendLost` if one is not measured)."""
        return positions(self.backend, self.chain(arm).joints)

    def refs(self) -> dict:
        """The world poses a goal may refer to: ``world`` and every object."""
        return {"world": np.eye(4), **self.backend.object_poses()}

    def tool_pose(self, arm: str) -> np.ndarray:
        """The world pose of ``arm``'s tool frame."""
        return self.backend.base_pose() @ self.chain(arm).fk(self.q(arm))


class _Skill(TypedNode, py_trees.behaviour.Behaviour):
    """A node that runs a skill (:mod:`sparta_bt.control.skills`): it reads its ports and ticks the skill's run."""

    def __init__(self, name: str, **kwargs):
        super().__init__(name=name, **kwargs)
        self.context: Context | None = None
        self.run: skills.SkillRun | None = None

    def setup(self, **kwargs):
        """Take the shared :class:`Context` (``tree.setup(context=...)``)."""
        self.context = kwargs.get("context", self.context)

    @property
    def ctx(self) -> Context:
        """The shared context (RuntimeError before ``tree.setup(context=...)``)."""
        if self.context is None:
            raise RuntimeError(f"{self.name}: no context; call tree.setup(context=...)")
        return self.context

    def plan(self, arm: skills.Arm) -> list[skills.Phase]:
        """The skill's phases, for the world as it is when the node starts."""
        raise NotImplementedError

    def skill_arm(self) -> skills.Arm:
        """The arm the skill moves: the ``arm`` port's."""
        return self.ctx.arm(self.port("arm"))

    def initialise(self) -> None:
        """Plan the skill's phases and start its run."""
        ctx = self.ctx
        self.arm = self.port("arm")
        arm = self.skill_arm()
        self.run = skills.SkillRun(arm, self.plan(arm), self.port("mode"), self.port("timeout"), short_name(self.name))
        self.feedback_message = self.run.message
        ctx.blackboard.active_step = f"{self.port('step')}: {short_name(self.name)}"

    def update(self) -> Status:
        """One control tick of the skill."""
        assert self.run is not None
        status, message = self.run.tick()
        if status == "failure":
            self.feedback_message = f"{self.name}: {message}"
            return Status.FAILURE
        self.feedback_message = message
        return Status.SUCCESS if status == "success" else Status.RUNNING

    def terminate(self, new_status):
        """Record the outcome under ``/results``; a halted skill reports its motion so far."""
        if self.run is not None:
            self.run.stop()
            self.run.arm.releasing = False
            if self.context is not None and "arm" in self.PORTS:
                self.context.arm(self.port("arm")).releasing = False
        if self.context is not None and new_status in (Status.SUCCESS, Status.FAILURE):
            results = dict(self.context.blackboard.results)
            results[node_path(self.name)] = {
                "status": new_status.name.lower(),
                "t": self.context.backend.time(),
                "reason": self.feedback_message if new_status == Status.FAILURE else "",
            }
            self.context.blackboard.results = results


def short_name(name: str) -> str:
    """A node's name without the prefix py_trees' parser gives it."""
    return name.rsplit(".", 1)[-1]


def node_path(name: str) -> str:
    """A node's unique path in its tree, ``root / parent / node`` (py_trees' parser joins the names with dots)."""
    return " / ".join(name.split("."))


_COMMON = {
    "object": port(OBJECT, "the object to move"),
    "arm": port(ARM, "right or left"),
    "mean": port(POSE, "goal mean: x y z rx ry rz"),
    "sd": port(SPREADS, "goal standard deviations (6)"),
    "correlation": port(CORRELATIONS, "the goal's correlations above the diagonal (15; none if empty)", ""),
    "inverse": port(BOOL, "also the goal's Gaussian over the inverse relative pose (derived)", "false"),
    "step": port(TEXT, "skeleton step", default="-"),
    "timeout": port(SECONDS, "seconds", default="40"),
    "mode": port(
        Choice(skills.MODES),
        "motion: online (QP every tick through ruckig), direct (QP step every tick, unsmoothed), "
        "smooth (each phase plan or online) or plan (QP path, toppra)",
        "online",
    ),
}


def covariance(sd, correlations) -> np.ndarray:
    """The covariance of standard deviations ``sd`` (6) and the 15 correlations above the diagonal."""
    sd = np.asarray(sd, float)
    return sd[:, None] * correlation_matrix(correlations) * sd[None, :]


def node_goal(node: TypedNode, reference: str) -> Goal:
    """The goal a Grasp or Place node's ports hold: the term of ``mean``, ``sd`` and ``correlation``
    relative to ``reference``, every term of ``terms`` (Place), and their inverses unless ``inverse`` is false."""
    terms = [Term(reference, node.port("mean"), covariance(node.port("sd"), node.port("correlation")))]
    if "terms" in node.PORTS:
        terms += [Term(ref, m, covariance(sd, c)) for ref, m, sd, c in node.port("terms")]
    goal = Goal(terms)
    return goal.with_inverses() if node.port("inverse") else goal


class Grasp(_Skill):
    """Grasp ``object`` with ``arm``: open, pre-grasp, in along the approach axis, close, check."""

    PORTS = dict(_COMMON)

    def plan(self, arm):
        """:func:`sparta_bt.control.skills.grasp_plan` for the goal of the ports."""
        obj = self.port("object")
        return skills.grasp_plan(arm, obj, node_goal(self, obj))


class Place(_Skill):
    """Place the held ``object`` relative to ``reference``: lift, carry, lower, release, retreat, check."""

    PORTS = {
        **_COMMON,
        "reference": port(OBJECT, "the object the goal is relative to"),
        "terms": port(TERMS, "more terms: 'reference: mean (6) | sd (6) | correlations (15)', separated by ;", ""),
    }

    def plan(self, arm):
        """:func:`sparta_bt.control.skills.place_plan` for the goal of the ports."""
        ref = self.port("reference")
        return skills.place_plan(arm, self.port("object"), ref, node_goal(self, ref))


class MoveTo(_Skill):
    """Move the held ``object`` to a waypoint relative to ``reference`` and hold it still there for ``dwell``
    seconds (a pour over a bowl); the object stays in the hand."""

    PORTS = {**Place.PORTS, "dwell": port(SECONDS, "seconds to hold still at the waypoint", default="0.5")}

    def plan(self, arm):
        """:func:`sparta_bt.control.skills.waypoint_plan` for the goal of the ports."""
        ref = self.port("reference")
        return skills.waypoint_plan(arm, self.port("object"), node_goal(self, ref), self.port("dwell"))


class Split(_Skill):
    """Carry ``object``, held by ``arm`` and ``with``, to the goal relative to ``reference``; there ``arm``
    lets go and backs off while ``with`` holds on (one QP over both arms and the torso keeps the
    object rigid between the two hands)."""

    PORTS = {**Place.PORTS, "arm": port(ARM, "the arm that lets go"), "with": port(ARM, "the arm that holds on")}

    def skill_arm(self) -> skills.Arm:
        """Both arms as one, the holding arm's tool first."""
        return self.ctx.both(self.port("with"), self.port("arm"))

    def plan(self, arm):
        """:func:`sparta_bt.control.skills.two_arm_carry_plan` for the goal of the ports."""
        ref = self.port("reference")
        leaving = self.ctx.arm(self.port("arm"))
        return skills.two_arm_carry_plan(arm, self.port("object"), ref, node_goal(self, ref), leaving)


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
        """Read the ports, and remember where each rider sits on the held object."""
        refs: dict = self.context.refs() if self.context is not None else {}
        self.arm, self.obj = self.port("arm"), self.port("object")
        obj = self.obj
        self.seats = {
            r: geometry.relative(refs[obj], refs[r]) for r in self.port("riders") if obj in refs and r in refs
        }

    def update(self):
        """The child's status; FAILURE if the object left the hand, or a rider fell off it, while the child runs."""
        ctx = self.context
        arm, obj = self.arm, self.obj
        if self.decorated.status != Status.RUNNING:  # the child finished (and may have let go on purpose)
            self.feedback_message = self.decorated.feedback_message
            return self.decorated.status
        if ctx.arm(arm).releasing:
            self.feedback_message = self.decorated.feedback_message
            return self.decorated.status
        if not skills.holds(ctx.arm(arm), arm, obj):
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
        arm = self.port("arm")
        return Status.SUCCESS if skills.holds(self.context.arm(arm), arm, self.port("object")) else Status.FAILURE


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


# sparta-bt's node types as a tree file names them (tag -> class, whose PORTS name its ports); BT.CPP's
# standard nodes are in .standard.
NODE_TYPES: dict[str, type[TypedNode]] = {
    "Grasp": Grasp,
    "Place": Place,
    "MoveTo": MoveTo,
    "Split": Split,
    "Hold": Hold,
    "IsHolding": IsHolding,
    "AtGoal": AtGoal,
}
