"""Task files: the scene, the robot, the demonstrations, the learner and what success means.

A task file (``tasks/NAME.yaml``) is read into a :class:`Task`; every error names the file,
the line and what was expected (an unknown object in a predicate, a negative size, an
unknown shape...). The schema, field by field, is in ``docs/tasks.md``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import NoReturn

import numpy as np

from ..demo import POSITION_BOUND
from ..files import LocatedError, brief, finite, line_of, load_yaml

SHAPES = ("box", "cylinder", "sphere", "compound")
PREDICATES = {"on": 2, "inside": 2, "near": 3, "upright": 1, "poured": 3}


class TaskError(LocatedError):
    """A task file that cannot be used: file, line and reason."""


@dataclass
class Part:
    """One primitive shape of an object: ``shape`` of ``size`` (metres), at ``offset`` in the object frame."""

    shape: str
    size: tuple[float, ...]  # box: (x, y, z) full extents; cylinder: (radius, height); sphere: (radius,)
    offset: np.ndarray  # 4x4 part pose in the object frame


@dataclass
class SceneObject:
    """An object of a task's scene: parts, mass (kg), colour (RGBA in 0..1), initial pose, how it varies and is held."""

    name: str
    cls: str
    parts: list[Part]
    mass: float
    colour: tuple[float, float, float, float]
    pose: np.ndarray  # 4x4 initial pose (world)
    random: dict  # x, y (m), yaw (rad): uniform half-ranges
    grasp: dict  # how a hand holds it: offset (xyz in object frame), approach axis
    distractor: bool = False
    features: tuple = ()  # the object's feature vector (as in demonstrations' sidecars); () = from its name
    contents: dict = field(default_factory=dict)  # count, radius (m), mass (kg): beads it holds at start

    @property
    def footprint(self) -> float:
        """Radius of the circle about the origin that covers the parts (from their corners)."""
        r = 0.0
        for p in self.parts:
            if p.shape == "box":
                hx, hy = p.size[0] / 2, p.size[1] / 2
                corners = np.array([[sx * hx, sy * hy, 0, 1] for sx in (-1, 1) for sy in (-1, 1)])
                r = max(r, float(np.linalg.norm((p.offset @ corners.T).T[:, :2], axis=1).max()))
            else:
                r = max(r, float(np.linalg.norm(p.offset[:2, 3])) + p.size[0])
        return r

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The corners (lowest, highest xyz in the object frame) of the box that covers the parts."""
        pts = []
        for p in self.parts:
            if p.shape == "box":
                h = np.array(p.size) / 2
            elif p.shape == "cylinder":
                h = np.array([p.size[0], p.size[0], p.size[1] / 2])
            else:
                h = np.full(3, p.size[0])
            corners = np.array(
                [[sx * h[0], sy * h[1], sz * h[2], 1] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
            )
            pts.append((p.offset @ corners.T).T[:, :3])
        allp = np.concatenate(pts)
        return allp.min(axis=0), allp.max(axis=0)

    @property
    def height(self) -> float:
        """Top of the object above its origin (origin at the bottom centre)."""
        top = 0.0
        for p in self.parts:
            z = p.offset[2, 3]
            h = {"box": lambda s: s[2] / 2, "cylinder": lambda s: s[1] / 2, "sphere": lambda s: s[0]}[p.shape](p.size)
            top = max(top, z + h)
        return top


@dataclass
class Predicate:
    """A success condition such as ``on(toast, plate)``: name, arguments (``near``'s distance in metres) and line."""

    name: str
    args: tuple
    line: int

    def __str__(self):
        return f"{self.name}({', '.join(map(str, self.args))})"


@dataclass
class Task:
    """A validated task file (see :func:`load_task`): the scene, robot, demonstrations, script, learner and success."""

    path: Path
    name: str
    description: str
    table: dict
    objects: list[SceneObject]
    robot: dict
    demos: dict
    script: list
    learner: str
    learner_params: dict
    success: list[Predicate]
    reference: list | None
    time_limit: float
    raw: dict = field(repr=False, default_factory=dict)

    def object(self, name: str) -> SceneObject:
        """The scene object ``name``; KeyError if the scene has none."""
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    @property
    def demo_dir(self) -> Path:
        """The demonstrations' folder (``demos.dir``, relative to the task file), as an absolute path."""
        return (self.path.parent / self.demos["dir"]).resolve()

    @property
    def robot_config(self) -> Path | str:
        """The robot description: a file next to the task, or the shipped PR2."""
        cfg = self.robot.get("config")
        return (self.path.parent / cfg) if cfg else "pr2"

    def load_demos(self):
        """The demonstrations in :attr:`demo_dir`, positions bounded by ``demos.max_position``."""
        from ..demo import load_dir

        return load_dir(self.demo_dir, max_position=self.demos["max_position"])


def _pose(xyz, rpy) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    T[:3, 3] = xyz
    return T


MAX_EXTENT = 100.0  # metres: no size or position in a task file is larger


class _Reader:
    """Field-by-field checks that fail with the file, the line and what was expected."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, where, reason) -> NoReturn:
        line = where if isinstance(where, int) or where is None else line_of(where)
        raise TaskError(self.path, line, reason)

    line_of = staticmethod(line_of)

    def need(self, m, key, kind, what):
        if not isinstance(m, dict) or key not in m:
            self.fail(m, f"missing field '{key}' ({what})")
        v = m[key]
        if kind is not None and not isinstance(v, kind):
            self.fail(line_of(m, key), f"field '{key}': expected {what}, got {brief(v)}")
        return v

    def mapping(self, m, key, what):
        v = m.get(key)
        if v is None:
            return {}
        if not isinstance(v, dict):
            self.fail(line_of(m, key), f"field '{key}': expected {what}, got {brief(v)}")
        return v

    def text(self, m, key, what, default=None):
        v = m.get(key, default)
        if not isinstance(v, str) or not v.strip():
            self.fail(line_of(m, key), f"field '{key}': expected {what}, got {brief(v)}")
        return v

    def number(self, m, key, what, default=None, lo=None, hi=None, positive=False, integer=False):
        """A finite number (``integer``: a whole one) within ``[lo, hi]`` (``positive``: > 0)."""
        if key not in m and default is not None:
            return default
        v = m.get(key)
        ok = (
            finite(v)
            and (not integer or float(v).is_integer())
            and (lo is None or v >= lo)
            and (hi is None or v <= hi)
            and (not positive or v > 0)
        )
        if not ok:
            self.fail(line_of(m, key), f"field '{key}': expected {what}, got {brief(v)}")
        return int(v) if integer else float(v)

    def numbers(self, m, key, n, what, positive=False, lo=None, hi=None):
        """A list of ``n`` (an int or a tuple of allowed lengths) finite numbers."""
        v = m[key]
        sizes = (n,) if isinstance(n, int) else n
        if (
            not isinstance(v, list)
            or (n is not None and len(v) not in sizes)
            or not all(finite(x) for x in v)
            or any(abs(x) > MAX_EXTENT for x in v)
        ):
            self.fail(line_of(m, key), f"field '{key}': expected {what}, got {brief(v)}")
        if positive and any(x <= 0 for x in v):
            self.fail(line_of(m, key), f"field '{key}': expected {what} (all positive), got {brief(v)}")
        if (lo is not None and any(x < lo for x in v)) or (hi is not None and any(x > hi for x in v)):
            self.fail(line_of(m, key), f"field '{key}': expected {what}, got {brief(v)}")
        return [float(x) for x in v]

    def flag(self, m, key, default=False):
        v = m.get(key, default)
        if not isinstance(v, bool):
            self.fail(line_of(m, key), f"field '{key}': expected true or false, got {brief(v)}")
        return v

    def only(self, m, keys, what):
        """Refuse a field ``m`` does not know (a typo silently ignored is a bug later)."""
        for k in m:
            if k not in keys:
                self.fail(line_of(m, k), f"unknown field {brief(k)} in {what}; expected {', '.join(keys)}")


def _parts(r: _Reader, o) -> list[Part]:
    shape = r.need(o, "shape", str, f"one of {', '.join(SHAPES)}")
    if shape not in SHAPES:
        r.fail(line_of(o, "shape"), f"unknown shape {brief(shape)}; expected one of {', '.join(SHAPES)}")
    if shape == "compound":
        parts = r.need(o, "parts", list, "a list of box / cylinder / sphere parts")
        if not parts:
            r.fail(line_of(o, "parts"), "field 'parts': expected at least one part")
        out = []
        for p in parts:
            if not isinstance(p, dict):
                r.fail(parts, "each part is a mapping with shape, size and offset")
            r.only(p, ("shape", "size", "offset"), "a part")
            if p.get("shape") == "compound":
                r.fail(p, "a compound part cannot itself be compound")
            out += _parts(r, p)
        return out
    n = {"box": 3, "cylinder": 2, "sphere": 1}[shape]
    r.need(o, "size", list, f"{n} positive numbers for a {shape}")
    size = r.numbers(o, "size", n, f"{n} positive numbers (metres) for a {shape}", positive=True)
    half = {"box": lambda s: s[2] / 2, "cylinder": lambda s: s[1] / 2, "sphere": lambda s: s[0]}[shape](size)
    off = r.numbers(o, "offset", (3, 6), "[x, y, z] or [x, y, z, roll, pitch, yaw]") if "offset" in o else [0, 0, half]
    off = list(off) + [0.0] * (6 - len(off))
    return [Part(shape, tuple(size), _pose(off[:3], off[3:]))]


def _predicate(r: _Reader, text, line, names) -> Predicate:
    if not isinstance(text, str):
        r.fail(line, f"success predicate {brief(text)}: expected text such as on(toast, plate)")
    m = re.fullmatch(r"\s*(\w+)\s*\(([^)]*)\)\s*", text)
    if not m:
        r.fail(line, f"success predicate {brief(text)}: expected NAME(args), e.g. on(toast, plate)")
    name, args = m.group(1), [a.strip() for a in m.group(2).split(",") if a.strip()]
    if name not in PREDICATES:
        r.fail(line, f"unknown predicate {brief(name)}; expected one of {', '.join(PREDICATES)}")
    if len(args) != PREDICATES[name]:
        r.fail(line, f"{name} takes {PREDICATES[name]} arguments, got {len(args)}")
    objs = args[:2] if name != "upright" else args[:1]
    for a in objs:
        if a not in names:
            r.fail(
                line, f"predicate {brief(text)}: unknown object {brief(a)}; the scene has {', '.join(sorted(names))}"
            )
    if name in ("near", "poured"):
        try:
            d = float(args[2])
        except ValueError:
            d = float("nan")
        if name == "near" and not (np.isfinite(d) and d > 0):
            r.fail(line, f"near(a, b, d): d must be a positive distance in metres, got {brief(args[2])}")
        if name == "poured" and not (np.isfinite(d) and 0 < d <= 1):
            r.fail(line, f"poured(a, b, f): f must be a fraction of a's contents in (0, 1], got {brief(args[2])}")
        return Predicate(name, (args[0], args[1], d), line)
    return Predicate(name, tuple(objs), line)


def _read_yaml(path: Path, what: str = "task file"):
    """The YAML of ``path`` (with line numbers), or a located :class:`TaskError`."""
    return load_yaml(path, what, TaskError)


OBJECT_FIELDS = (
    "name",
    "class",
    "shape",
    "size",
    "parts",
    "offset",
    "mass",
    "colour",
    "pose",
    "random",
    "grasp",
    "distractor",
    "features",
    "contents",
)
TASK_FIELDS = (
    "name",
    "description",
    "table",
    "robot",
    "objects",
    "demos",
    "script",
    "learner",
    "success",
    "reference",
    "time_limit",
)
HANDS = ("right_hand", "left_hand")


def _object(r: _Reader, o, objs_raw, names, table_height) -> SceneObject:
    if not isinstance(o, dict):
        r.fail(objs_raw, "each object is a mapping with name, shape, size and pose")
    r.only(o, OBJECT_FIELDS, "an object")
    oname = r.text(o, "name", "the object's name")
    if oname in names or oname in HANDS or oname in ("world", "table"):
        r.fail(line_of(o, "name"), f"object {brief(oname)} is defined twice or is a reserved name")
    names.add(oname)
    parts = _parts(r, o)
    mass = r.number(o, "mass", "a positive mass in kg", 0.2, positive=True, hi=1000.0)
    colour = (
        r.numbers(o, "colour", (3, 4), "[r, g, b] or [r, g, b, a] in 0..1", lo=0.0, hi=1.0)
        if "colour" in o
        else [0.6, 0.6, 0.6, 1.0]
    )
    colour = tuple(colour) + ((1.0,) if len(colour) == 3 else ())
    pose = r.need(o, "pose", dict, "a mapping with xyz (z may be 'table') and rpy")
    r.only(pose, ("xyz", "rpy"), "a pose")
    xyz = pose.get("xyz")
    if not isinstance(xyz, list) or len(xyz) != 3:
        r.fail(line_of(pose, "xyz"), f"field 'xyz': expected [x, y, z] with z a number or 'table', got {brief(xyz)}")
    z = table_height if xyz[2] == "table" else xyz[2]
    if not all(finite(v) and abs(v) <= MAX_EXTENT for v in (xyz[0], xyz[1], z)):
        r.fail(
            line_of(pose, "xyz"), f"field 'xyz': expected finite numbers in metres (z may be 'table'), got {brief(xyz)}"
        )
    rpy = r.numbers(pose, "rpy", 3, "[roll, pitch, yaw] in radians") if "rpy" in pose else [0.0, 0.0, 0.0]
    rnd = r.mapping(o, "random", "a mapping of x, y (m) and yaw (rad) half-ranges")
    r.only(rnd, ("x", "y", "yaw"), "'random'")
    rnd = {k: r.number(rnd, k, "a half-range >= 0", lo=0.0, hi=MAX_EXTENT) for k in rnd}
    grasp = r.mapping(o, "grasp", "a mapping with offset [x, y, z] (and half_width or hands for two hands)")
    r.only(grasp, ("offset", "half_width", "hands", "yaw"), "'grasp'")
    if "offset" in grasp:
        r.numbers(grasp, "offset", 3, "[x, y, z] in metres")
    if "yaw" in grasp:
        r.number(grasp, "yaw", "the hand's turn about the vertical for a grasp from above, in radians", lo=-7, hi=7)
    if "hands" in grasp:
        places = r.mapping(grasp, "hands", "a mapping of hand names to [x, y, z] top-grasp offsets")
        for hand in places:
            if hand not in HANDS:
                r.fail(
                    line_of(places, hand),
                    f"grasp.hands: unknown hand {brief(hand)}; expected one of {', '.join(HANDS)}",
                )
            r.numbers(places, hand, 3, "[x, y, z] in metres")
    if "half_width" in grasp:
        r.number(grasp, "half_width", "a positive half width in metres", positive=True, hi=MAX_EXTENT)
    feats = o.get("features", []) or []
    if not isinstance(feats, list) or not all(finite(v) for v in feats):
        r.fail(line_of(o, "features"), f"field 'features': expected a list of finite numbers, got {brief(feats)}")
    contents = r.mapping(o, "contents", "a mapping with count, radius (m) and mass (kg) of the beads it holds")
    r.only(contents, ("count", "radius", "mass"), "'contents'")
    if contents:
        contents = {
            "count": int(r.number(contents, "count", "a whole number of beads, 1 to 100", lo=1, hi=100, integer=True)),
            "radius": r.number(contents, "radius", "a bead radius in metres", 0.006, positive=True, hi=0.05),
            "mass": r.number(contents, "mass", "a bead mass in kg", 0.005, positive=True, hi=1.0),
        }
    cls = o.get("class", oname)
    if not isinstance(cls, str):
        r.fail(line_of(o, "class"), f"field 'class': expected text, got {brief(cls)}")
    return SceneObject(
        oname,
        cls,
        parts,
        mass,
        colour,
        _pose([float(xyz[0]), float(xyz[1]), float(z)], rpy),
        rnd,
        dict(grasp),
        r.flag(o, "distractor"),
        tuple(float(v) for v in feats),
        dict(contents),
    )


DEMOS_FIELDS = (
    "dir",
    "count",
    "seed",
    "rate",
    "noise_pos",
    "noise_rot_deg",
    "occlusions",
    "distractor_pick",
    "max_position",
)


def _demos(r: _Reader, raw, default_dir=None) -> dict:
    demos = r.need(raw, "demos", dict, "a mapping with dir, count, seed")
    r.only(demos, DEMOS_FIELDS, "'demos'")
    return {
        "dir": r.text(demos, "dir", "a folder next to this file", default_dir),
        "count": r.number(demos, "count", "a whole number of demonstrations >= 1", 8, lo=1, hi=10000, integer=True),
        "seed": r.number(demos, "seed", "a whole number >= 0", 0, lo=0, hi=2**32 - 1, integer=True),
        "rate": r.number(demos, "rate", "a rate in Hz, 1..10000", 30.0, lo=1.0, hi=10000.0),
        "noise_pos": r.number(demos, "noise_pos", "a standard deviation >= 0 in metres", 0.002, lo=0.0, hi=1.0),
        "noise_rot_deg": r.number(
            demos, "noise_rot_deg", "a standard deviation in degrees, 0..180", 1.0, lo=0.0, hi=180.0
        ),
        "occlusions": r.number(demos, "occlusions", "a probability in 0..1", 0.5, lo=0.0, hi=1.0),
        "distractor_pick": r.number(demos, "distractor_pick", "a probability in 0..1", 0.3, lo=0.0, hi=1.0),
        "max_position": r.number(
            demos, "max_position", "a positive bound in metres on |x|, |y|, |z|", POSITION_BOUND, positive=True
        ),
    }


def _learner(r: _Reader, raw) -> tuple[str, dict]:
    learner = r.mapping(raw, "learner", "a mapping with name and params")
    r.only(learner, ("name", "params"), "'learner'")
    name = r.text(learner, "name", "a learner plugin's name (sparta-bt learners)", "sparta")
    params = dict(r.mapping(learner, "params", "a mapping of hyperparameter -> value"))
    from .. import learn
    from ..registry import PluginError

    try:
        learn.check_params(name, params)
    except PluginError as exc:
        r.fail(line_of(learner, "params" if "params" in learner and "hyperparameter" in str(exc) else "name"), str(exc))
    return name, params


def load_task(path) -> Task:
    """Read and validate a task file."""
    path = Path(path)
    raw = _read_yaml(path)
    r = _Reader(path)
    if not isinstance(raw, dict):
        r.fail(1, "expected a mapping with name, table, objects, robot, demos, learner, success")
    r.only(raw, TASK_FIELDS, "a task file")
    name = r.text(raw, "name", "the task's name")
    if not re.fullmatch(r"[\w.-]+", name) or set(name) == {"."}:  # runs/NAME: not '.' or '..'
        r.fail(
            line_of(raw, "name"),
            f"field 'name': expected letters, digits, '_', '-' or '.' (not dots alone), got {brief(name)}",
        )
    table = r.need(raw, "table", dict, "a mapping with size [x, y, height] and center [x, y]")
    r.only(table, ("size", "center"), "'table'")
    r.need(table, "size", list, "[x, y, height] in metres")
    tsize = r.numbers(table, "size", 3, "[x, y, height] in metres", positive=True)
    tcenter = r.numbers(table, "center", 2, "[x, y] in metres") if "center" in table else [0.8, 0.0]
    table_d = {"size": tsize, "center": tcenter, "height": tsize[2]}
    objs_raw = r.need(raw, "objects", list, "a list of objects")
    names: set = set()
    objects = [_object(r, o, objs_raw, names, table_d["height"]) for o in objs_raw]
    robot = r.mapping(raw, "robot", "a mapping with config (a robot description file) and base [x, y, yaw]")
    r.only(robot, ("config", "base"), "'robot'")
    if "config" in robot:
        cfg = r.text(robot, "config", "a robot description (.yaml) next to the task file")
        if not (path.parent / cfg).is_file():
            r.fail(line_of(robot, "config"), f"robot config {brief(cfg)} not found next to the task file")
    if "base" in robot:
        r.numbers(robot, "base", (2, 3), "[x, y] or [x, y, yaw] (metres, radians)")
    demos = _demos(r, raw, f"{name}/demos")
    script = raw.get("script", []) or []
    if not isinstance(script, list):
        r.fail(line_of(raw, "script"), "field 'script': expected a list of steps")
    for step in script:
        _check_step(r, step, names, script)
    lname, lparams = _learner(r, raw)
    success = []
    succ = raw.get("success", []) or []
    if not isinstance(succ, list):
        r.fail(line_of(raw, "success"), "field 'success': expected a list of predicates such as on(toast, plate)")
    for k, text in enumerate(succ):
        success.append(_predicate(r, text, succ.item_lines[k] if hasattr(succ, "item_lines") else None, names))
    reference = raw.get("reference")
    if reference is not None:
        reference = _reference(r, reference, names, line_of(raw, "reference"))
    limit = r.number(raw, "time_limit", "a positive number of seconds", 120.0, positive=True, hi=1e6)
    description = raw.get("description", "")
    if not isinstance(description, str):
        r.fail(line_of(raw, "description"), f"field 'description': expected text, got {brief(description)}")
    return Task(
        path,
        name,
        description,
        table_d,
        objects,
        dict(robot),
        demos,
        list(script),
        lname,
        lparams,
        success,
        reference,
        limit,
        raw,
    )


def _reference(r: _Reader, steps, names, line=None) -> list:
    """Reference steps; ``{unordered: [[steps], [steps]]}`` admits the groups in any order."""
    if not isinstance(steps, list):
        r.fail(line, f"field 'reference': expected a list of steps, got {brief(steps)}")
    out = []
    for k, step in enumerate(steps):
        line = steps.item_lines[k] if hasattr(steps, "item_lines") else line
        if isinstance(step, dict) and "unordered" in step:
            groups = step["unordered"]
            if not isinstance(groups, list) or not all(isinstance(g, list) for g in groups):
                r.fail(line, "'unordered' takes a list of step lists")
            out.append({"unordered": [_reference(r, g, names, line) for g in groups]})
            continue
        if not isinstance(step, dict) or "objects" not in step or "to" not in step:
            r.fail(line, "each reference step needs 'objects' and 'to'")
        r.only(step, ("type", "objects", "to", "reference"), "a reference step")
        objs, refs, to = step["objects"], step.get("reference", []) or [], step["to"]
        kind = step.get("type", "add")
        if kind not in ("add", "merge", "split", "waypoint"):
            r.fail(line, f"a reference step's 'type' is add, merge, split or waypoint, got {brief(kind)}")
        if not isinstance(objs, list) or not objs or not isinstance(refs, list):
            r.fail(line, "a reference step's 'objects' and 'reference' are lists of object names")
        for o in list(objs) + list(refs) + [to]:
            if not isinstance(o, str) or (o not in names and o not in HANDS and o != "world"):
                r.fail(line, f"reference step names unknown object {brief(o)}")
        out.append({"objects": list(objs), "to": to, "reference": list(refs)})
        if kind != "add":
            out[-1]["type"] = kind
    return out


STEP_KINDS = ("grasp", "place", "pick_place", "carry", "release", "tilt", "wait")
STEP_FIELDS = STEP_KINDS + ("hand", "on", "inside", "at", "jitter", "offset", "keep_yaw", "over", "angle")


def _check_step(r: _Reader, step, names, script):
    line = getattr(step, "line", None)
    if not isinstance(step, dict):
        r.fail(getattr(script, "line", None), "each script step is a mapping such as {grasp: toast, hand: right_hand}")
    if "unordered" in step:
        groups = step["unordered"]
        if len(step) != 1 or not isinstance(groups, list) or not all(isinstance(g, list) for g in groups):
            r.fail(line, "'unordered' takes a list of step lists, performed in a random order")
        for g in groups:
            for s in g:
                _check_step(r, s, names, g)
        return
    r.only(step, STEP_FIELDS, "a script step")
    kinds = [k for k in STEP_KINDS if k in step]
    if len(kinds) != 1:
        r.fail(line, f"a step has exactly one of {', '.join(STEP_KINDS)}")
    kind = kinds[0]
    if kind == "wait":
        r.number(step, "wait", "seconds, 0..3600", lo=0.0, hi=3600.0)
        return
    obj = step[kind]
    if not isinstance(obj, str) or obj not in names:
        r.fail(line, f"{kind}: unknown object {brief(obj)}; the scene has {', '.join(sorted(names))}")
    hands = step.get("hand", "right_hand")
    if isinstance(hands, list) and not 1 <= len(hands) <= 2:
        r.fail(line, f"hand: expected one or two of {', '.join(HANDS)}")
    for h in hands if isinstance(hands, list) else [hands]:
        if not isinstance(h, str) or h not in HANDS:
            r.fail(line, f"hand: expected {' or '.join(HANDS)}, got {brief(h)}")
    if "jitter" in step:
        r.numbers(step, "jitter", 3, "[dx, dy, dyaw] half-ranges >= 0", lo=0.0)
    if "offset" in step:
        r.numbers(step, "offset", 2, "[x, y] in metres")
    if "angle" in step:
        r.number(step, "angle", "an angle in degrees, -360..360", lo=-360.0, hi=360.0)
    if "over" in step and step["over"] not in names:
        r.fail(line_of(step, "over"), f"over: unknown object {brief(step['over'])}")
    r.flag(step, "keep_yaw")
    if kind == "release" and isinstance(hands, list):
        r.fail(line, f"release: one hand lets go at a time; expected {' or '.join(HANDS)}")
    if kind in ("place", "pick_place", "carry"):
        rel = [k for k in ("on", "inside", "at") if k in step]
        if len(rel) != 1:
            r.fail(
                line, f"{kind} needs one target: on: OBJECT, inside: OBJECT or at: {{relative_to: OBJECT, xyz: [...]}}"
            )
        if rel[0] == "at":
            at = step["at"]
            if not isinstance(at, dict):
                r.fail(line_of(step, "at"), "at: expected {relative_to: OBJECT or table, xyz: [x, y, z], yaw: radians}")
            r.only(at, ("relative_to", "xyz", "yaw"), "'at'")
            target = at.get("relative_to")
            if "xyz" in at:
                r.numbers(at, "xyz", 3, "[x, y, z] in metres")
            if "yaw" in at:
                r.number(at, "yaw", "an angle in radians")
        else:
            target = step[rel[0]]
        if not isinstance(target, str) or (target not in names and target != "table"):
            r.fail(line, f"{kind}: unknown target object {brief(target)}")


@dataclass
class DemoSetFile:
    """A set of recorded demonstrations with a reference skeleton, without a scene.

    For recordings (stress sets, a user's own) that are evaluated but not executed:

        name: stress_interleaved
        demos: {dir: interleaved/demos}
        learner: {name: sparta, params: {}}        # optional
        reference: [...]                             # as in task files
        features: {cup: [0.1, ...], ...}             # optional: reference names by feature vector

    With ``features``, skeleton objects are mapped to the reference's names by feature
    similarity (for demonstrations whose object names are arbitrary).
    """

    path: Path
    name: str
    description: str
    demos: dict
    learner: str
    learner_params: dict
    reference: list | None
    features: dict
    corrupted: list = field(default_factory=list)
    raw: dict = field(repr=False, default_factory=dict)

    @property
    def demo_dir(self) -> Path:
        """The demonstrations' folder (``demos.dir``, relative to the set file), as an absolute path."""
        return (self.path.parent / self.demos["dir"]).resolve()

    def load_demos(self):
        """The demonstrations in :attr:`demo_dir`, positions bounded by ``demos.max_position``."""
        from ..demo import load_dir

        return load_dir(self.demo_dir, max_position=self.demos["max_position"])


def is_set_file(raw) -> bool:
    """A YAML mapping without a scene (no ``table`` / ``objects``) is a demonstration-set file."""
    return isinstance(raw, dict) and "table" not in raw and "objects" not in raw


def load_any_task(path):
    """A :class:`Task` or, for a file without a scene, a :class:`DemoSetFile`."""
    path = Path(path)
    raw = _read_yaml(path)
    return load_set(path, raw) if is_set_file(raw) else load_task(path)


SET_PROVENANCE = ("generator", "takes", "names", "corruption")  # how a set was made: kept, never read


def load_set(path, raw=None) -> DemoSetFile:
    """Read and validate a demonstration-set file (see :class:`DemoSetFile`)."""
    path = Path(path)
    if raw is None:
        raw = _read_yaml(path, "demonstration-set file")
    r = _Reader(path)
    if not isinstance(raw, dict):
        r.fail(1, "expected a mapping with name, demos and reference")
    r.only(
        raw,
        ("name", "description", "demos", "learner", "reference", "features", "corrupted") + SET_PROVENANCE,
        "a demonstration-set file",
    )
    name = r.text(raw, "name", "the set's name")
    r.need(raw, "demos", dict, "a mapping with dir (a folder next to this file)")
    if "dir" not in raw["demos"]:
        r.fail(line_of(raw, "demos"), "field 'demos': expected a mapping with dir (a folder next to this file)")
    demos = _demos(r, raw)
    lname, lparams = _learner(r, raw)
    feats = raw.get("features", {}) or {}
    if not isinstance(feats, dict) or not all(
        isinstance(v, list) and v and all(finite(x) for x in v) for v in feats.values()
    ):
        r.fail(
            line_of(raw, "features"), "field 'features': expected a mapping of object name -> list of finite numbers"
        )
    if feats and len({len(v) for v in feats.values()}) != 1:
        r.fail(line_of(raw, "features"), "field 'features': every vector needs the same length")
    if not isinstance(raw.get("generator", {}) or {}, dict):
        r.fail(line_of(raw, "generator"), "field 'generator': expected a mapping (how the set was made)")
    corrupted = raw.get("corrupted", []) or []
    if not isinstance(corrupted, list) or not all(isinstance(c, str) for c in corrupted):
        r.fail(line_of(raw, "corrupted"), "field 'corrupted': expected a list of demonstration file names")
    description = raw.get("description", "")
    if not isinstance(description, str):
        r.fail(line_of(raw, "description"), f"field 'description': expected text, got {brief(description)}")
    out = DemoSetFile(
        path,
        name,
        description,
        demos,
        lname,
        lparams,
        None,
        {str(k): [float(x) for x in v] for k, v in feats.items()},
        list(corrupted),
        raw,
    )
    if raw.get("reference") is not None:
        if feats:
            names = set(feats)
        else:
            names = set()
            for d in out.load_demos():
                names |= set(d.names)
        out.reference = _reference(r, raw["reference"], names, line_of(raw, "reference"))
    return out
