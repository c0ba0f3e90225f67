"""The task skeleton: what a learner learned, as steps with Gaussian relative-pose goals.

A :class:`TaskSkeleton` lists the task's objects (name, role, features) and its steps, in
one order the demonstrations showed; ``unordered`` groups say which runs of steps may
come in another order: each group is a tuple of *chains* (step indices, each chain in
order) that may run in any order relative to each other, or at the same time. A :class:`Step` says which objects change membership (``objects``), into which graph
(``to``: a manipulator, or ``"world"``), and, per moved object and reference object, a
:class:`RelativePoseGoal`: a normal distribution over the relative pose ``l_T_o`` of the
moved object o in the frame of the reference l, and one over its inverse ``o_T_l``.

Gaussians on poses live in the tangent space at their mean: for a pose X and a mean M the
residual is ``r = (p_X - p_M, log(R_M^T R_X))`` (position in the reference frame, rotation
vector of the rotation error in the mean's frame), and ``r ~ N(0, cov)``. The mean is stored
in 6D form (xyz, rotation vector). Skeletons are written as YAML with a ``format_version``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from scipy.spatial.transform import Rotation

from . import geometry
from .files import LocatedError, atomic_write, brief, finite, line_of, load_yaml

FORMAT_VERSION = 1
LOG_2PI = float(np.log(2 * np.pi))


COV_RANGE = (1e-12, 1e4)  # eigenvalues of a goal covariance (m^2, rad^2) a controller can use
MEAN_BOUND = 100.0  # metres, of a goal's mean position


class SkeletonFormatError(LocatedError):
    """A skeleton file that cannot be read: names the file, the line, the field and what was expected."""

    def __init__(self, path, where: str, reason: str, line: int | None = None):
        super().__init__(path, line, f"{where}: {reason}")
        self.where, self.reason = where, reason


def residuals(poses, mean6) -> np.ndarray:
    """Tangent-space residuals ``(..., 6)`` of poses ``(..., 4, 4)`` about a 6D mean."""
    M = geometry.from_6d(mean6)
    poses = np.asarray(poses, float)
    dp = poses[..., :3, 3] - M[:3, 3]
    dR = np.einsum("ji,...jk->...ik", M[:3, :3], poses[..., :3, :3])
    return np.concatenate([dp, geometry.rotation_log(dR)], axis=-1)


def mean_pose(poses) -> np.ndarray:
    """6D mean of poses ``(N, 4, 4)``: mean position, chordal mean rotation."""
    poses = np.asarray(poses, float)
    rot = Rotation.from_matrix(poses[:, :3, :3]).mean()
    return np.concatenate([poses[:, :3, 3].mean(axis=0), rot.as_rotvec()])


def fit_gaussian(poses, floor=(1e-5, 1e-4)) -> tuple[np.ndarray, np.ndarray]:
    """Mean (6D) and tangent covariance (6x6) of poses, plus a diagonal floor (m^2, rad^2).

    With N samples the covariance has rank at most N - 1; the floor keeps it positive
    definite and stands for the precision a goal needs no more than.
    """
    mean = mean_pose(poses)
    r = residuals(poses, mean)
    cov = (r.T @ r) / max(len(r) - 1, 1) if len(r) > 1 else np.zeros((6, 6))
    cov = cov + np.diag([floor[0]] * 3 + [floor[1]] * 3)
    return mean, 0.5 * (cov + cov.T)


def fit_gaussians(poses, floor=(1e-5, 1e-4)) -> tuple[np.ndarray, np.ndarray]:
    """:func:`fit_gaussian` of S sets of N poses ``(S, N, 4, 4)`` at once: means ``(S, 6)``, covariances ``(S, 6, 6)``.

    The same model and steps, in batched numpy (:mod:`~sparta_bt.geometry`'s ports of
    scipy's rotation formulas, and scipy's quaternion mean: the leading eigenvector of
    sum q q^T), which saves a ``Rotation`` per step and set; the results agree with
    :func:`fit_gaussian` to rounding (``tests/test_skeleton_fit.py``).
    """
    poses = np.asarray(poses, float)
    S, N = poses.shape[:2]
    R = poses[..., :3, :3]
    pos = poses[..., :3, 3].mean(axis=1)
    q = geometry.quaternion_numpy(R) if np.isfinite(R).all() else None
    if q is None:  # not finite, or not rotations: one set at a time, as scipy has it
        fits = [fit_gaussian(p, floor) for p in poses]
        return np.array([f[0] for f in fits]).reshape(S, 6), np.array([f[1] for f in fits]).reshape(S, 6, 6)
    _, v = np.linalg.eigh(np.einsum("sni,snj->sij", q, q))
    mean = np.concatenate([pos, geometry.rotvec_from_quaternion(v[..., -1])], axis=-1)
    M = geometry.matrix_from_rotvec_numpy(mean[:, 3:])
    dR = np.einsum("sji,snjk->snik", M, R)
    r = np.concatenate([poses[..., :3, 3] - pos[:, None], geometry.rotation_log_numpy(dR)], axis=-1)
    cov = np.einsum("sni,snj->sij", r, r) / max(N - 1, 1) if N > 1 else np.zeros((S, 6, 6))
    cov = cov + np.diag([floor[0]] * 3 + [floor[1]] * 3)
    return mean, 0.5 * (cov + np.swapaxes(cov, -1, -2))


def entropy(cov) -> float:
    """Differential entropy of a normal with covariance ``cov``."""
    d = cov.shape[0]
    return float(0.5 * (d * (1 + LOG_2PI) + np.linalg.slogdet(cov)[1]))


@dataclass(frozen=True)
class RelativePoseGoal:
    """N(l_T_o; mean, cov) and N(o_T_l; inv_mean, inv_cov) for moved object o and reference l."""

    object: str
    reference: str
    mean: np.ndarray
    cov: np.ndarray
    inv_mean: np.ndarray
    inv_cov: np.ndarray
    entropy: float = 0.0

    @classmethod
    def fit(cls, obj: str, ref: str, rel_poses, floor=(1e-5, 1e-4)) -> "RelativePoseGoal":
        """From samples ``(N, 4, 4)`` of l_T_o."""
        mean, cov = fit_gaussian(rel_poses, floor)
        imean, icov = fit_gaussian(geometry.inverse(rel_poses), floor)
        return cls(obj, ref, mean, cov, imean, icov, 0.5 * (entropy(cov) + entropy(icov)))

    @classmethod
    def fit_many(cls, pairs, rel_poses, floor=(1e-5, 1e-4)) -> list["RelativePoseGoal"]:
        """:meth:`fit` of several goals at once: ``pairs`` lists ``(object, reference)`` names, ``rel_poses``
        ``(S, N, 4, 4)`` their samples (:func:`fit_gaussians`)."""
        if not len(pairs):
            return []
        rel_poses = np.asarray(rel_poses, float)
        means, covs = fit_gaussians(rel_poses, floor)
        imeans, icovs = fit_gaussians(geometry.inverse(rel_poses), floor)
        h, ih = (0.5 * (6 * (1 + LOG_2PI) + np.linalg.slogdet(c)[1]) for c in (covs, icovs))  # entropy() of each
        return [
            cls(o, ref, means[k], covs[k], imeans[k], icovs[k], 0.5 * (float(h[k]) + float(ih[k])))
            for k, (o, ref) in enumerate(pairs)
        ]

    def nll(self, rel_pose) -> np.ndarray | float:
        """Negative log-likelihood of l_T_o ``(..., 4, 4)`` under both Gaussians (product); ``(...)``."""
        rel_pose = np.asarray(rel_pose, float)
        total: np.ndarray | float = 0.0
        for mean, cov, X in (
            (self.mean, self.cov, rel_pose),
            (self.inv_mean, self.inv_cov, geometry.inverse(rel_pose)),
        ):
            r = residuals(X, mean)
            sol = np.linalg.solve(cov, r[..., None])[..., 0]
            total = total + 0.5 * (np.sum(r * sol, axis=-1) + np.linalg.slogdet(cov)[1] + 6 * LOG_2PI)
        return total

    def to_dict(self) -> dict:
        """The goal's YAML form: names, means as 6D lists, covariances as nested lists, entropy (nats)."""
        return {
            "object": self.object,
            "reference": self.reference,
            "mean": [float(v) for v in self.mean],
            "cov": np.asarray(self.cov).tolist(),
            "inv_mean": [float(v) for v in self.inv_mean],
            "inv_cov": np.asarray(self.inv_cov).tolist(),
            "entropy": float(self.entropy),
        }


@dataclass(frozen=True)
class Step:
    """``objects`` join graph ``to`` (a manipulator or ``"world"``), with goals per reference.

    ``type`` is ``add`` (that), ``merge`` (hand ``to`` joins the grasp of ``objects``, which
    another hand holds; goals relative to ``to``), ``split`` (hand ``to`` lets go of
    ``objects`` while the other hand holds on; goals relative to world objects) or
    ``waypoint`` (hand ``to`` holds ``objects`` still for ``dwell`` seconds where the goal,
    relative to a world object, puts them; they stay in the hand).
    """

    objects: tuple[str, ...]
    to: str
    goals: tuple[RelativePoseGoal, ...] = ()
    support: int = 0  # how many demonstrations showed this step
    type: str = "add"
    dwell: float = 0.0  # a waypoint: the seconds the demonstrations rested there (median)

    @property
    def references(self) -> tuple[str, ...]:
        """The step's reference objects, once each, in the order of its goals."""
        return tuple(dict.fromkeys(g.reference for g in self.goals))

    def to_dict(self) -> dict:
        """The step's YAML form (goals included)."""
        out = {
            "type": self.type,
            "objects": list(self.objects),
            "to": self.to,
            "support": self.support,
            "goals": [g.to_dict() for g in self.goals],
        }
        if self.type == "waypoint":
            out["dwell"] = self.dwell
        return out

    def describe(self) -> str:
        """One line for people, e.g. ``grasp cup with right_hand relative to plate``."""
        what = ", ".join(self.objects)
        if self.type == "merge":
            verb = f"{self.to} joins the grasp of {what}"
        elif self.type == "split":
            verb = f"{self.to} lets go of {what}"
        elif self.type == "waypoint":
            verb = f"hold {what} still for {self.dwell:.1f} s"
        else:
            verb = f"place {what}" if self.to == "world" else f"grasp {what} with {self.to}"
        refs = f" relative to {', '.join(self.references)}" if self.references else ""
        return verb + refs


def group_problem(groups, n_steps: int, first: int = 0) -> str | None:
    """What is wrong with unordered ``groups`` of step numbers counted from ``first``, or None.

    Each group holds two or more chains; each chain lists step numbers in increasing order;
    a group's chains cover a run of consecutive steps, each once; groups do not overlap.
    """
    spans = []
    for gi, g in enumerate(groups):
        where = f"group {gi + 1}"
        if not isinstance(g, (list, tuple)) or len(g) < 2 or not all(isinstance(c, (list, tuple)) and c for c in g):
            return f"{where}: expected a list of two or more chains, each a list of step numbers"
        flat = [k for c in g for k in c]
        if not all(isinstance(k, int) and not isinstance(k, bool) and first <= k < n_steps + first for k in flat):
            return f"{where}: expected step numbers {first}..{n_steps + first - 1}, got {flat}"
        if sorted(flat) != list(range(min(flat), max(flat) + 1)):
            return f"{where}: the chains must cover a run of consecutive steps, each once"
        if any(list(c) != sorted(set(c)) for c in g):
            return f"{where}: each chain lists its steps in order (a grasp before its release)"
        spans.append((min(flat), max(flat)))
    spans.sort()
    if any(b[0] <= a[1] for a, b in zip(spans, spans[1:])):
        return "groups must not overlap"
    return None


@dataclass(frozen=True)
class SkeletonObject:
    """An object of the skeleton: its name, its role (``"manipulator"`` or ``"object"``), its mean features."""

    name: str
    role: str  # "manipulator" or "object"
    features: tuple[float, ...] = ()


@dataclass(frozen=True)
class TaskSkeleton:
    """What a learner learned: the task's objects, its steps in one order shown, and which may reorder.

    ``learner`` and ``hyperparameters`` say how it was learned and ``n_demos`` from how
    many demonstrations; ``unordered`` holds the groups of chains (0-based step indices,
    see the module docstring) and ``report`` which demonstrations were used or set aside.
    """

    objects: tuple[SkeletonObject, ...]
    steps: tuple[Step, ...]
    learner: str = ""
    hyperparameters: dict = field(default_factory=dict)
    n_demos: int = 0
    unordered: tuple = ()  # ((chain, chain, ...), ...) of 0-based step indices
    report: dict = field(default_factory=dict, compare=False)  # demonstrations used / set aside

    def __post_init__(self):
        reason = group_problem(self.unordered, len(self.steps), first=0)
        if reason:
            raise ValueError(f"unordered {reason}")

    def object(self, name: str) -> SkeletonObject:
        """The skeleton object called ``name``; a KeyError if there is none."""
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(f"no object {name!r} in this skeleton")

    def to_dict(self) -> dict:
        """The skeleton's YAML form, with ``format_version``; unordered groups use 1-based step numbers."""
        return {
            "format_version": FORMAT_VERSION,
            "learner": self.learner,
            "hyperparameters": dict(self.hyperparameters),
            "n_demos": self.n_demos,
            "objects": [
                {"name": o.name, "role": o.role, "features": [float(v) for v in o.features]} for o in self.objects
            ],
            "steps": [s.to_dict() for s in self.steps],
            **({"unordered": [[[i + 1 for i in c] for c in g] for g in self.unordered]} if self.unordered else {}),
            **({"report": self.report} if self.report else {}),
        }

    def renamed(self, mapping: dict) -> "TaskSkeleton":
        """The same skeleton with objects renamed by ``mapping`` (names it lacks are kept)."""

        def m(n: str) -> str:
            return mapping.get(n, n)

        objects = tuple(SkeletonObject(m(o.name), o.role, o.features) for o in self.objects)
        steps = tuple(
            Step(
                tuple(m(o) for o in s.objects),
                s.to if s.to == "world" else m(s.to),
                tuple(
                    RelativePoseGoal(m(g.object), m(g.reference), g.mean, g.cov, g.inv_mean, g.inv_cov, g.entropy)
                    for g in s.goals
                ),
                s.support,
                s.type,
                s.dwell,
            )
            for s in self.steps
        )
        return TaskSkeleton(
            objects, steps, self.learner, dict(self.hyperparameters), self.n_demos, self.unordered, dict(self.report)
        )

    def bind(self, names, features) -> dict:
        """Skeleton object name -> scene object name, matched by features (Hungarian).

        ``names`` and ``features (O, F)`` describe the scene's objects. Manipulators stay as
        they are (the robot's arms stand in for them). When the feature vectors differ in
        length, objects are bound by equal names. A :class:`SkeletonFormatError` names the
        objects that cannot be bound.
        """
        from scipy.optimize import linear_sum_assignment

        from .features import MATCH_FLOOR, similarity

        objs = [o for o in self.objects if o.role != "manipulator"]
        names = list(names)
        feats = np.asarray(features, float).reshape(len(names), -1) if len(names) else np.zeros((0, 0))
        if objs and all(len(o.features) == feats.shape[1] for o in objs) and feats.shape[1] > 0:
            cost = -np.log(similarity(np.array([o.features for o in objs]), feats))
            # equal names settle ties of equal features (two cups of one class)
            cost = cost - 1e-6 * (np.array([o.name for o in objs])[:, None] == np.array(names)[None, :])
            rows, cols = linear_sum_assignment(cost)
            out = {objs[r].name: names[c] for r, c in zip(rows, cols)}
            weak = [
                f"{objs[r].name} -> {names[c]}" for r, c in zip(rows, cols) if cost[r, c] > -np.log(MATCH_FLOOR) + 1e-9
            ]
            if weak:
                raise SkeletonFormatError(
                    "<skeleton>",
                    "objects",
                    f"no scene object is like {', '.join(weak)} "
                    f"(feature similarity below {MATCH_FLOOR}); give the task's objects features "
                    "like the demonstrations'",
                )
        else:
            out = {o.name: o.name for o in objs if o.name in names}
        missing = [o.name for o in objs if o.name not in out]
        if missing:
            raise SkeletonFormatError(
                "<skeleton>",
                "objects",
                f"no scene object for {', '.join(missing)} (the scene has {len(names)} objects: {', '.join(names)})",
            )
        return out

    def structure(self) -> list:
        """Steps and unordered groups in order: a step, or ``{"unordered": [[step, ...], ...]}``."""
        starts = {min(i for c in g for i in c): g for g in self.unordered}
        out: list = []
        i = 0
        while i < len(self.steps):
            if i in starts:
                g = starts[i]
                out.append({"unordered": [[self.steps[k] for k in c] for c in g]})
                i = max(k for c in g for k in c) + 1
            else:
                out.append(self.steps[i])
                i += 1
        return out

    def to_yaml(self) -> str:
        """The skeleton as YAML text (no anchors or aliases), as :meth:`save` writes it."""
        return yaml.dump(self.to_dict(), Dumper=_NoAliases, sort_keys=False, default_flow_style=None, width=120)

    def save(self, path) -> Path:
        """Write the skeleton's YAML to ``path`` atomically; returns the path written (links resolved)."""
        return atomic_write(path, self.to_yaml())

    @classmethod
    def from_dict(cls, d: dict, path="<skeleton>") -> "TaskSkeleton":
        """A skeleton from its YAML form, every field checked (with its line when ``d`` came from a file)."""

        def fail(node, where, reason, key=None):
            raise SkeletonFormatError(path, where, reason, line_of(node, key))

        if not isinstance(d, dict):
            fail(d, "top level", "expected a mapping with format_version, objects and steps")
        v = d.get("format_version")
        if v is None:
            fail(d, "format_version", "missing")
        if not isinstance(v, int) or isinstance(v, bool) or not 1 <= v <= FORMAT_VERSION:
            fail(
                d,
                "format_version",
                f"{brief(v)} is not a version this sparta-bt reads (1..{FORMAT_VERSION})",
                "format_version",
            )
        raw_objects = d.get("objects", []) or []
        if not isinstance(raw_objects, list):
            fail(d, "objects", "expected a list of {name, role, features}", "objects")
        objects = []
        for i, o in enumerate(raw_objects):
            where = f"objects[{i}]"
            if not isinstance(o, dict) or not isinstance(o.get("name"), str) or not o["name"]:
                fail(o if isinstance(o, dict) else raw_objects, where, "expected a mapping with a name and a role")
            if o.get("role") not in ("manipulator", "object"):
                fail(o, f"{where}.role", f"expected manipulator or object, got {brief(o.get('role'))}", "role")
            feats = o.get("features", []) or []
            if not isinstance(feats, list) or not all(finite(x) for x in feats):
                fail(o, f"{where}.features", "expected a list of finite numbers", "features")
            objects.append(SkeletonObject(o["name"], o["role"], tuple(float(x) for x in feats)))
        names = [o.name for o in objects]
        if len(set(names)) != len(names):
            fail(d, "objects", "an object is listed twice", "objects")
        raw_steps = d.get("steps", []) or []
        if not isinstance(raw_steps, list):
            fail(d, "steps", "expected a list of steps", "steps")
        steps = [_step(st, f"steps[{i}]", set(names), fail) for i, st in enumerate(raw_steps)]
        raw_groups = d.get("unordered", []) or []
        reason = group_problem(raw_groups, len(steps), first=1)
        if reason:
            fail(d, "unordered", reason, "unordered")
        groups = [tuple(tuple(k - 1 for k in c) for c in g) for g in raw_groups]
        for key, kind, what in (
            ("report", dict, "a mapping"),
            ("hyperparameters", dict, "a mapping"),
            ("learner", str, "a learner's name"),
        ):
            if d.get(key) is not None and not isinstance(d[key], kind):
                fail(d, key, f"expected {what}, got {brief(d[key])}", key)
        n = d.get("n_demos", 0)
        if not isinstance(n, int) or isinstance(n, bool) or n < 0:
            fail(d, "n_demos", f"expected a whole number >= 0, got {brief(n)}", "n_demos")
        return cls(
            tuple(objects),
            tuple(steps),
            str(d.get("learner") or ""),
            dict(d.get("hyperparameters") or {}),
            n,
            tuple(groups),
            dict(d.get("report") or {}),
        )

    @classmethod
    def load(cls, path) -> "TaskSkeleton":
        """A skeleton from a YAML file; a :class:`SkeletonFormatError` says where it is wrong."""
        path = Path(path)
        return cls.from_dict(load_yaml(path, "skeleton file", _FileError), path)


class _NoAliases(getattr(yaml, "CSafeDumper", yaml.SafeDumper)):  # type: ignore[misc]
    """Writes every value out (skeleton files are read without anchors and aliases); through libyaml where PyYAML
    has it (the same text, a third of the time: every run writes its skeleton)."""

    def ignore_aliases(self, data):
        return True


_NoAliases.add_multi_representer(dict, yaml.representer.SafeRepresenter.represent_dict)  # as read, with lines
_NoAliases.add_multi_representer(list, yaml.representer.SafeRepresenter.represent_list)


def _FileError(path, line, reason):
    return SkeletonFormatError(path, "file", reason, line)


def _step(s, where, names, fail) -> Step:
    """One step of a skeleton file, every field checked."""
    if not isinstance(s, dict):
        fail(s, where, "expected a mapping with objects, to and goals")
    objs = s.get("objects")
    if not isinstance(objs, list) or not objs or not all(isinstance(o, str) for o in objs):
        fail(s, f"{where}.objects", "expected a list of object names", "objects")
    for o in objs:
        if o not in names:
            fail(s, f"{where}.objects", f"unknown object {brief(o)}", "objects")
    to = s.get("to")
    if not isinstance(to, str) or (to != "world" and to not in names):
        fail(s, f"{where}.to", f"expected 'world' or an object of the skeleton, got {brief(to)}", "to")
    support = s.get("support", 0)
    if not isinstance(support, int) or isinstance(support, bool) or support < 0:
        fail(s, f"{where}.support", f"expected a whole number >= 0, got {brief(support)}", "support")
    kind = s.get("type", "add")
    if kind not in ("add", "merge", "split", "waypoint"):
        fail(s, f"{where}.type", f"expected add, merge, split or waypoint, got {brief(kind)}", "type")
    dwell = s.get("dwell", 0.0)
    if not finite(dwell) or not 0 <= dwell <= 3600:
        fail(s, f"{where}.dwell", f"expected seconds between 0 and 3600, got {brief(dwell)}", "dwell")
    raw_goals = s.get("goals", []) or []
    if not isinstance(raw_goals, list):
        fail(s, f"{where}.goals", "expected a list of goals", "goals")
    goals = []
    for j, g in enumerate(raw_goals):
        gw = f"{where}.goals[{j}]"
        if not isinstance(g, dict):
            fail(raw_goals, gw, "expected a mapping with object, reference, mean, cov, inv_mean, inv_cov")
        for k in ("object", "reference"):
            if not isinstance(g.get(k), str) or g[k] not in names:
                fail(g, f"{gw}.{k}", f"unknown object {brief(g.get(k))}", k)
        arr = {}
        for k, n in (("mean", 6), ("cov", 6), ("inv_mean", 6), ("inv_cov", 6)):
            v = g.get(k)
            ok = (
                isinstance(v, list)
                and len(v) == n
                and (
                    all(finite(x) for x in v)
                    if k.endswith("mean")
                    else all(isinstance(r, list) and len(r) == 6 and all(finite(x) for x in r) for r in v)
                )
            )
            if not ok:
                shape = "6 finite numbers" if k.endswith("mean") else "6 rows of 6 finite numbers"
                fail(g, f"{gw}.{k}", f"expected {shape}", k)
            arr[k] = np.array(v, float)
        for k in ("mean", "inv_mean"):
            if np.abs(arr[k][:3]).max() > MEAN_BOUND or np.linalg.norm(arr[k][3:]) > np.pi + 1e-6:
                fail(
                    g,
                    f"{gw}.{k}",
                    f"expected a position within {MEAN_BOUND:g} m and a rotation vector of norm <= pi",
                    k,
                )
        for k in ("cov", "inv_cov"):
            c = arr[k]
            if np.abs(c - c.T).max() > 1e-9 * max(1.0, np.abs(c).max()):
                fail(g, f"{gw}.{k}", "expected a symmetric covariance", k)
            eig = np.linalg.eigvalsh(c)
            if eig.min() < COV_RANGE[0] or eig.max() > COV_RANGE[1]:
                fail(
                    g,
                    f"{gw}.{k}",
                    f"expected a positive definite covariance with eigenvalues in "
                    f"{COV_RANGE[0]:g}..{COV_RANGE[1]:g} (got {eig.min():.3g}..{eig.max():.3g})",
                    k,
                )
        ent = g.get("entropy", 0.0)
        if not finite(ent):
            fail(g, f"{gw}.entropy", f"expected a finite number, got {brief(ent)}", "entropy")
        goals.append(
            RelativePoseGoal(
                g["object"], g["reference"], arr["mean"], arr["cov"], arr["inv_mean"], arr["inv_cov"], float(ent)
            )
        )
    return Step(tuple(objs), to, tuple(goals), support, kind, float(dwell))
