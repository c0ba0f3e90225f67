"""From a task skeleton to a behaviour tree (as BehaviorTree.CPP v4 XML).

A Sequence over the task's steps (BT.CPP's: it resumes its running child). A step that adds objects to a demonstrated hand
becomes a ``Grasp`` with the arm that stands in for that hand (``demo_hands`` of the robot
YAML); the next step that returns those objects to the world becomes a ``Place`` under a
``Hold``. Each grasp-and-place pair sits in a ``RetryUntilSuccessful`` (a drop or a failed
grasp starts the pair again, ``retries`` times) and its nodes carry simulated-time limits. When several
objects join a hand together (a plate with a toast on it), the robot grasps the one
furthest along the hand's approach axis (the support) and the others ride on it (the
Hold's ``riders``, which it checks).

Two hands: a merge step (a second hand joins the grasp) becomes a ``Grasp`` by the joining
arm; a split step (one of two hands lets go) a ``Split``: both arms carry the object to the
split's goal in one QP and the leaving arm lets go there. Each arm's ``Hold`` wraps the run
of nodes during which it holds the object (:func:`_held`).

Nothing is dropped silently: a step the robot cannot execute is a :class:`CompileError`
naming it (a hand no arm stands in for, a grasp on a busy arm, a release or a second hand on
what no step grasped, a split by a hand that does not hold the object with another, a
placement while two hands hold it, a grasp never put down, objects put down together that
were not grasped together).

Goal ports: Grasp takes the mean and spreads of ``object_T_hand`` from the step's goal
relative to the hand; Place those of ``reference_T_object`` for the step's most certain
reference object (lowest entropy). Spreads are the square roots of the covariance's
diagonal. With ``whole_goal`` the nodes carry the whole learned goal: the
correlations too (with the spreads they give the covariance back), in Place's ``terms``
every other world object the step keeps a goal to, and ``inverse="true"`` (each term's
Gaussian over the inverse pose, derived from it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..files import LocatedError
from .xml import TreeNode, document, element, write


class CompileError(LocatedError):
    """A skeleton that cannot become a tree for this robot: ``skeleton file: step N: reason``."""


def _grouped(skeleton, blocks: list[tuple[int, frozenset, TreeNode]]) -> list[TreeNode]:
    """Blocks in order; the blocks of an unordered group under one node named for it.

    The chains of a group may run in any order. When each chain uses an arm of its own, the
    chains run at once under a ``Parallel`` (every chain must succeed); otherwise they run
    one after the other under a ``Sequence``, in the order the skeleton lists them (one the
    demonstrations showed), which a user may change in the file.
    """
    chain_of = {}
    for g in getattr(skeleton, "unordered", ()):
        for c in g:
            for k in c:
                chain_of[k] = (g, c)
    out: list[TreeNode] = []
    done: set = set()
    for last, _, node in blocks:
        if last not in chain_of:
            out.append(node)
            continue
        g, _ = chain_of[last]
        if id(g) in done:
            continue
        done.add(id(g))
        members = [b for b in blocks if b[0] in chain_of and chain_of[b[0]][0] is g]
        arms_of: dict = {}
        for b_last, arms, _ in members:
            arms_of.setdefault(chain_of[b_last][1], set()).update(arms)
        first, end = min(k for c in g for k in c) + 1, max(k for c in g for k in c) + 1
        every = [a for arms in arms_of.values() for a in arms]
        one_arm_each = all(len(a) == 1 for a in arms_of.values()) and len(set(every)) == len(every) == len(arms_of) > 1
        if one_arm_each:
            body = []
            for c, arms in arms_of.items():
                label = f"{next(iter(arms)).capitalize()} arm: steps " + ", ".join(str(k + 1) for k in c)
                body.append(element("Sequence", label, [b[2] for b in members if chain_of[b[0]][1] == c]))
            out.append(element("Parallel", f"Steps {first}-{end} at once", body))
        else:
            out.append(element("Sequence", f"Steps {first}-{end} in any order", [b[2] for b in members]))
    return out


@dataclass
class _Move:
    """An object on its way from its grasp to its placement: the arms that hold it now and its nodes,
    each with the arms that hold the object while it runs."""

    obj: str
    first: int  # the grasp's step
    holders: list
    items: list = field(default_factory=list)  # (node, frozenset of holding arms)
    riders: list = field(default_factory=list)


def _held(items: list, move: _Move, outer: frozenset) -> list[TreeNode]:
    """``items`` under the Holds of the arms that hold the object while they run: each arm's Hold
    around the longest run of nodes during which it holds it (nested where runs nest)."""
    out: list[TreeNode] = []
    k = 0
    while k < len(items):
        node, holders = items[k]
        free = holders - outer
        if not free:
            out.append(node)
            k += 1
            continue

        def run(a, k=k):
            j = k
            while j < len(items) and a in items[j][1]:
                j += 1
            return j

        arm = max(sorted(free), key=run)
        j = run(arm)
        inner = _held(items[k:j], move, outer | {arm})
        child = inner[0] if len(inner) == 1 else element("Sequence", f"While {arm} arm holds {move.obj}", inner)
        riders = " ".join(move.riders) if not outer else ""
        out.append(element("Hold", f"Hold {move.obj} in {arm} arm", [child], object=move.obj, arm=arm, riders=riders))
        k = j
    return out


def _sd(cov) -> np.ndarray:
    return np.sqrt(np.clip(np.diag(np.asarray(cov)), 1e-10, None))


def _whole(whole: bool, cov, terms=None) -> dict:
    """The ports of the rest of a goal, when the tree carries whole goals."""
    if not whole:
        return {}
    out = {"correlation": _correlations(cov), "inverse": True}
    if terms is not None:
        out["terms"] = terms
    return out


def _correlations(cov) -> np.ndarray:
    """The 15 correlations above the diagonal of ``cov``, row by row."""
    sd = _sd(cov)
    C = np.asarray(cov) / sd[:, None] / sd[None, :]
    return np.clip(C[np.triu_indices(6, 1)], -0.999999, 0.999999)


def compile_skeleton(
    skeleton, robot, name: str, retries: int = 2, timeout: float = 40.0, whole_goal: bool = False
) -> str:
    """The XML text of the tree that executes ``skeleton`` with ``robot``.

    With ``whole_goal`` each node carries the step's whole learned goal (correlations, every
    world reference in ``terms``, the inverse terms); without (the default), the most certain
    term's mean and spreads only (docs/evaluation.md has the success rates of both).
    """
    source = getattr(skeleton, "path", None) or "<skeleton>"

    def refuse(i: int, reason: str):
        raise CompileError(source, None, f"step {i}: {reason}")

    roles = {o.name: o.role for o in skeleton.objects}
    moves: dict[str, _Move] = {}  # primary object -> the move under way
    of: dict[str, str] = {}  # object -> the primary object it moves with
    blocks: list[tuple[int, frozenset, TreeNode]] = []  # (index of the block's last step, its arms, node)

    def arm_for(i: int, hand: str) -> str:
        arm = robot.demo_hands.get(hand)
        if arm is None:
            refuse(i, f"no robot arm stands in for {hand!r} (demo_hands in the robot YAML)")
        busy = next((m for m in moves.values() if arm in m.holders), None)
        if busy is not None:
            refuse(
                i,
                f"the {arm} arm still holds {busy.obj} from step {busy.first}; "
                "a grasp needs a free arm (put it down first, or use the other hand)",
            )
        return arm

    def move_of(i: int, step, verb: str) -> _Move:
        carried = {of[o] for o in step.objects if o in of}
        if not carried:
            refuse(i, f"{verb} {', '.join(step.objects)}, which no earlier step grasps")
        if len(carried) > 1 or any(o not in of for o in step.objects):
            refuse(i, f"{verb} {', '.join(step.objects)} at once, which were not grasped together")
        return moves[next(iter(carried))]

    def world_goals(i: int, step, obj: str):
        goals = [g for g in step.goals if g.object == obj and roles.get(g.reference) != "manipulator"]
        if not goals:
            refuse(i, f"no goal of {obj} relative to a world object")
        g, *others = sorted(goals, key=lambda g: g.entropy)
        terms = [(o.reference, o.mean, _sd(o.cov), _correlations(o.cov)) for o in others]
        return dict(mean=g.mean, sd=_sd(g.cov), **_whole(whole_goal, g.cov, terms), reference=g.reference)

    def held_node(i: int, step, m: _Move, tag: str, label: str, **ports) -> None:
        """A one-arm node of ``tag`` (Place, MoveTo) on the object of move ``m``, its goal relative to world
        objects, added to the move's items."""
        arm = m.holders[0]
        node = element(
            tag, label, object=m.obj, arm=arm, **world_goals(i, step, m.obj), **ports, step=i, timeout=timeout
        )
        m.items.append((node, frozenset(m.holders)))

    def grasp_node(i: int, step, arm: str, hand: str, what: str) -> tuple[str, TreeNode]:
        goals = [g for g in step.goals if g.reference == hand and g.object in step.objects]
        if not goals:
            refuse(i, f"no goal of {', '.join(step.objects)} relative to {hand}")
        g = max(goals, key=lambda g: g.mean[2])  # furthest along the hand's approach: the support
        node = element(
            "Grasp",
            f"Grasp {g.object} with {arm} arm{what}",
            object=g.object,
            arm=arm,
            mean=g.inv_mean,
            sd=_sd(g.inv_cov),
            **_whole(whole_goal, g.inv_cov),
            step=i,
            timeout=timeout,
        )
        return g.object, node

    for i, step in enumerate(skeleton.steps, 1):
        if step.type == "merge":  # a second hand joins the grasp
            m = move_of(i, step, "a hand joins the grasp of")
            arm = arm_for(i, step.to)
            _, node = grasp_node(i, step, arm, step.to, f" (with the {m.holders[0]} arm)")
            m.items.append((node, frozenset(m.holders)))
            m.holders.append(arm)
        elif step.type == "split":  # one of two hands lets go where both carried the object
            m = move_of(i, step, "a hand lets go of")
            arm = robot.demo_hands.get(step.to)
            if arm not in m.holders or len(m.holders) != 2:
                refuse(i, f"{step.to} lets go of {m.obj}, which it does not hold together with another hand")
            other = next(a for a in m.holders if a != arm)
            node = element(
                "Split",
                f"Carry {m.obj} with both arms, {arm} lets go",
                object=m.obj,
                arm=arm,
                **{"with": other},
                **world_goals(i, step, m.obj),
                step=i,
                timeout=timeout,
            )
            m.items.append((node, frozenset(m.holders)))
            m.holders.remove(arm)
        elif step.type == "waypoint":  # the held object visits a pose and stays in the hand
            m = move_of(i, step, "moves")
            if len(m.holders) != 1:
                refuse(i, f"moves {m.obj} to a waypoint while {' and '.join(m.holders)} hold it")
            held_node(i, step, m, "MoveTo", f"Move {m.obj} with {m.holders[0]} arm to the waypoint", dwell=step.dwell)
        elif step.to != "world":
            arm = arm_for(i, step.to)
            obj, node = grasp_node(i, step, arm, step.to, "")
            moves[obj] = _Move(obj, i, [arm], [(node, frozenset())], riders=[o for o in step.objects if o != obj])
            for o in step.objects:
                of[o] = obj
        else:
            m = move_of(i, step, "puts down")
            if len(step.objects) < len(m.riders) + 1:
                refuse(i, f"puts down {', '.join(step.objects)} at once, which were not grasped together")
            if len(m.holders) != 1:
                refuse(i, f"puts down {m.obj} while {' and '.join(m.holders)} hold it (one must let go first)")
            held_node(i, step, m, "Place", f"Place {m.obj} with {m.holders[0]} arm")
            first, *rest = m.items
            body = [first[0], *_held(rest, m, frozenset())]
            label = f"Move {m.obj} (steps {m.first}-{i})"
            seq = element("Sequence", label, body)
            arms = frozenset(a for _, hs in m.items for a in hs)
            blocks.append(
                (
                    i - 1,
                    arms,
                    element("RetryUntilSuccessful", f"Steps {m.first}-{i}: {m.obj}", [seq], num_attempts=retries + 1),
                )
            )
            del moves[m.obj]
            for o in [o for o, p in of.items() if p == m.obj]:
                del of[o]
    if moves:
        m = min(moves.values(), key=lambda m: m.first)
        refuse(m.first, f"grasps {m.obj}, which no later step puts down")
    return write(document(name, element("Sequence", name, _grouped(skeleton, blocks))))
