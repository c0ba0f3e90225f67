"""From a task skeleton to a behaviour tree (as BehaviorTree.CPP v4 XML).

A memory Sequence over the task's steps. A step that adds objects to a demonstrated hand
becomes a ``Grasp`` with the arm that stands in for that hand (``demo_hands`` of the robot
YAML); the next step that returns those objects to the world becomes a ``Place`` under a
``Hold``. Each grasp-and-place pair sits in a ``Retry`` (a drop or a failed grasp starts
the pair again, ``retries`` times) and its nodes carry simulated-time limits. When several
objects join a hand together (a plate with a toast on it), the robot grasps the one
furthest along the hand's approach axis (the support) and the others ride on it (the
Hold's ``riders``, which it checks).

Nothing is dropped silently: a step the robot cannot execute is a :class:`CompileError`
naming it (a two-hand step, a hand no arm stands in for, a grasp on a busy arm, a release
of what no step grasped, a grasp never put down, objects put down together that were not
grasped together).

Goal ports: Grasp takes the mean and spreads of ``object_T_hand`` from the step's goal
relative to the hand; Place those of ``reference_T_object`` for the step's most certain
reference object (lowest entropy). Spreads are the square roots of the covariance's
diagonal. With ``whole_goal`` the nodes carry the whole learned goal: the correlations
too (with the spreads they give the covariance back), in Place's ``terms`` every other
world object the step keeps a goal to, and ``inverse="true"`` (each term's Gaussian over
the inverse pose, derived from it).
"""

from __future__ import annotations

import numpy as np

from ..files import LocatedError
from .xml import TreeNode, document, element, write


class CompileError(LocatedError):
    """A skeleton that cannot become a tree for this robot: ``skeleton file: step N: reason``."""


def _grouped(skeleton, blocks: list[tuple[int, str, TreeNode]]) -> list[TreeNode]:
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
        for b_last, arm, _ in members:
            arms_of.setdefault(chain_of[b_last][1], set()).add(arm)
        first, end = min(k for c in g for k in c) + 1, max(k for c in g for k in c) + 1
        one_arm_each = (
            all(len(a) == 1 for a in arms_of.values())
            and len({next(iter(a)) for a in arms_of.values()}) == len(arms_of) > 1
        )
        if one_arm_each:
            body = []
            for c, arms in arms_of.items():
                label = f"{next(iter(arms)).capitalize()} arm: steps " + ", ".join(str(k + 1) for k in c)
                body.append(element("Sequence", label, [b[2] for b in members if chain_of[b[0]][1] == c], memory=True))
            out.append(element("Parallel", f"Steps {first}-{end} at once", body))
        else:
            out.append(element("Sequence", f"Steps {first}-{end} in any order", [b[2] for b in members], memory=True))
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
    world reference in ``terms``, the inverse terms); without, the most certain term's mean and
    spreads, which is what the shipped success rates are measured with (docs/evaluation.md).
    """
    source = getattr(skeleton, "path", None) or "<skeleton>"
    roles = {o.name: o.role for o in skeleton.objects}
    held: dict[str, tuple[str, str, int]] = {}  # object -> (arm, primary object, step index)
    blocks: list[tuple[int, str, TreeNode]] = []  # (index of the block's last step, arm, node)
    pending: dict[str, TreeNode] = {}  # arm -> its Grasp
    for i, step in enumerate(skeleton.steps, 1):
        if step.type != "add":
            raise CompileError(
                source, None, f"step {i}: a {step.type} step (two hands on one object) has no robot skill to run it"
            )
        if step.to != "world":
            arm = robot.demo_hands.get(step.to)
            if arm is None:
                raise CompileError(
                    source, None, f"step {i}: no robot arm stands in for {step.to!r} (demo_hands in the robot YAML)"
                )
            if arm in pending:
                busy = next(o for o, (a, _, _) in held.items() if a == arm)
                raise CompileError(
                    source,
                    None,
                    f"step {i}: the {arm} arm still holds {busy} from step {held[busy][2]}; "
                    "a grasp needs a free arm (put it down first, or use the other hand)",
                )
            goals = [g for g in step.goals if g.reference == step.to and g.object in step.objects]
            if not goals:
                raise CompileError(
                    source, None, f"step {i}: no goal of {', '.join(step.objects)} relative to {step.to}"
                )
            g = max(goals, key=lambda g: g.mean[2])  # furthest along the hand's approach: the support
            obj = g.object
            pending[arm] = element(
                "Grasp",
                f"Grasp {obj} with {arm} arm",
                object=obj,
                arm=arm,
                mean=g.inv_mean,
                sd=_sd(g.inv_cov),
                **_whole(whole_goal, g.inv_cov),
                step=i,
                timeout=timeout,
            )
            for o in step.objects:
                held[o] = (arm, obj, i)
            continue
        carried = [held[o] for o in step.objects if o in held]
        if not carried:
            raise CompileError(
                source, None, f"step {i}: puts down {', '.join(step.objects)}, which no earlier step grasps"
            )
        if len(set(carried)) > 1 or len(carried) < len(step.objects):
            raise CompileError(
                source, None, f"step {i}: puts down {', '.join(step.objects)} at once, which were not grasped together"
            )
        arm, obj, gi = carried[0]
        goals = [g for g in step.goals if g.object == obj and roles.get(g.reference) != "manipulator"]
        if not goals:
            raise CompileError(source, None, f"step {i}: no goal of {obj} relative to a world object")
        g, *others = sorted(goals, key=lambda g: g.entropy)
        place = element(
            "Place",
            f"Place {obj} with {arm} arm",
            object=obj,
            arm=arm,
            mean=g.mean,
            sd=_sd(g.cov),
            **_whole(whole_goal, g.cov, [(o.reference, o.mean, _sd(o.cov), _correlations(o.cov)) for o in others]),
            step=i,
            timeout=timeout,
            reference=g.reference,
        )
        riders = [o for o in step.objects if o != obj and held.get(o, (None, None, None))[:2] == (arm, obj)]
        hold = element("Hold", f"Hold {obj} in {arm} arm", [place], object=obj, arm=arm, riders=" ".join(riders))
        move = element("Sequence", f"Move {obj} (steps {gi}-{i})", [pending.pop(arm), hold], memory=True)
        blocks.append((i - 1, arm, element("Retry", f"Steps {gi}-{i}: {obj}", [move], num_failures=retries + 1)))
        for o in step.objects:
            held.pop(o, None)
    if held:
        o = min(held, key=lambda o: held[o][2])
        raise CompileError(source, None, f"step {held[o][2]}: grasps {o}, which no later step puts down")
    return write(document(name, element("Sequence", name, _grouped(skeleton, blocks), memory=True)))
