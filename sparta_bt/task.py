"""Task files: the scene, the robot, the demonstrations, the learner and what success means.

A task file (``tasks/NAME.yaml``) is read into a :class:`Task`; every error names the file,
the line and what was expected (an unknown object in a predicate, a negative size, an
unknown shape...). The schema, field by field, is in ``docs/tasks.md``.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

SHAPES = ("box", "cylinder", "sphere", "compound")
PREDICATES = {"on": 2, "inside": 2, "near": 3, "upright": 1}


class TaskError(ValueError):
    """A task file that cannot be used: file, line and reason."""

    def __init__(self, path, line: int | None, reason: str):
        self.path, self.line, self.reason = str(path), line, reason
        super().__init__(f"{path}:{line}: {reason}" if line else f"{path}: {reason}")


class _Map(dict):
    """A mapping that remembers the line of each key (``lines``) and its own (``line``)."""

    line: int = 0
    lines: dict


class _List(list):
    line: int = 0


class _Loader(yaml.SafeLoader):
    """YAML with line numbers, where only true/false are booleans (``on: plate`` stays a key)."""


_Loader.yaml_implicit_resolvers = {k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:bool"]
                                   for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                              list("tTfF"))


def _map(loader, node):
    m = _Map()
    m.line = node.start_mark.line + 1
    m.lines = {}
    for k, v in node.value:
        key = loader.construct_object(k, deep=True)
        m[key] = loader.construct_object(v, deep=True)
        m.lines[key] = k.start_mark.line + 1
    return m


def _seq(loader, node):
    s = _List(loader.construct_object(v, deep=True) for v in node.value)
    s.line = node.start_mark.line + 1
    s.item_lines = [v.start_mark.line + 1 for v in node.value]
    return s


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _map)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _seq)


@dataclass
class Part:
    shape: str
    size: tuple[float, ...]      # box: (x, y, z) full extents; cylinder: (radius, height); sphere: (radius,)
    offset: np.ndarray           # 4x4 part pose in the object frame


@dataclass
class SceneObject:
    name: str
    cls: str
    parts: list[Part]
    mass: float
    colour: tuple[float, float, float, float]
    pose: np.ndarray             # 4x4 initial pose (world)
    random: dict                 # x, y (m), yaw (rad): uniform half-ranges
    grasp: dict                  # how a hand holds it: offset (xyz in object frame), approach axis
    distractor: bool = False
    features: tuple = ()         # the object's feature vector (as in demonstrations' sidecars); () = from its name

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
    name: str
    args: tuple
    line: int

    def __str__(self):
        return f"{self.name}({', '.join(map(str, self.args))})"


@dataclass
class Task:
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
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    @property
    def demo_dir(self) -> Path:
        return (self.path.parent / self.demos["dir"]).resolve()

    def load_demos(self):
        from .demo import load_dir

        return load_dir(self.demo_dir)


def _pose(xyz, rpy) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    T[:3, 3] = xyz
    return T


class _Reader:
    def __init__(self, path: Path):
        self.path = path

    def fail(self, where, reason):
        line = where if isinstance(where, int) else getattr(where, "line", None)
        raise TaskError(self.path, line, reason)

    def line_of(self, m, key):
        return getattr(m, "lines", {}).get(key, getattr(m, "line", None))

    def need(self, m, key, kind, what):
        if not isinstance(m, dict) or key not in m:
            self.fail(m, f"missing field '{key}' ({what})")
        v = m[key]
        if kind is not None and not isinstance(v, kind):
            self.fail(self.line_of(m, key), f"field '{key}': expected {what}, got {v!r}")
        return v

    def numbers(self, m, key, n, what, positive=False):
        v = m[key]
        line = self.line_of(m, key)
        if not isinstance(v, list) or (n is not None and len(v) != n) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            self.fail(line, f"field '{key}': expected {what}, got {v!r}")
        if positive and any(x <= 0 for x in v):
            self.fail(line, f"field '{key}': sizes must be positive, got {v!r}")
        return [float(x) for x in v]


def _parts(r: _Reader, o) -> list[Part]:
    shape = r.need(o, "shape", str, f"one of {', '.join(SHAPES)}")
    if shape not in SHAPES:
        r.fail(r.line_of(o, "shape"), f"unknown shape {shape!r}; expected one of {', '.join(SHAPES)}")
    if shape == "compound":
        parts = r.need(o, "parts", list, "a list of box / cylinder / sphere parts")
        out = []
        for p in parts:
            if not isinstance(p, dict):
                r.fail(parts, "each part is a mapping with shape, size and offset")
            sub = _parts(r, p)
            if any(s.shape == "compound" for s in sub):
                r.fail(p, "a compound part cannot itself be compound")
            out += sub
        return out
    n = {"box": 3, "cylinder": 2, "sphere": 1}[shape]
    r.need(o, "size", list, f"{n} positive numbers for a {shape}")
    size = r.numbers(o, "size", n, f"{n} positive numbers for a {shape}", positive=True)
    half = {"box": lambda s: s[2] / 2, "cylinder": lambda s: s[1] / 2, "sphere": lambda s: s[0]}[shape](size)
    off = o.get("offset", [0, 0, half])  # by default a shape stands on the object's origin
    if not isinstance(off, list) or len(off) not in (3, 6):
        r.fail(r.line_of(o, "offset"), "field 'offset': expected [x, y, z] or [x, y, z, roll, pitch, yaw]")
    off = [float(v) for v in off] + [0.0] * (6 - len(off))
    return [Part(shape, tuple(size), _pose(off[:3], off[3:]))]


def _predicate(r: _Reader, text, line, names) -> Predicate:
    m = re.fullmatch(r"\s*(\w+)\s*\(([^)]*)\)\s*", str(text))
    if not m:
        r.fail(line, f"success predicate {text!r}: expected NAME(args), e.g. on(toast, plate)")
    name, args = m.group(1), [a.strip() for a in m.group(2).split(",") if a.strip()]
    if name not in PREDICATES:
        r.fail(line, f"unknown predicate {name!r}; expected one of {', '.join(PREDICATES)}")
    if len(args) != PREDICATES[name]:
        r.fail(line, f"{name} takes {PREDICATES[name]} arguments, got {len(args)}")
    objs = args[:2] if name != "upright" else args[:1]
    for a in objs:
        if a not in names:
            r.fail(line, f"predicate {text!r}: unknown object {a!r}; the scene has {', '.join(sorted(names))}")
    if name == "near":
        try:
            d = float(args[2])
        except ValueError:
            r.fail(line, f"near(a, b, d): d must be a distance in metres, got {args[2]!r}")
        if d <= 0:
            r.fail(line, "near(a, b, d): d must be positive")
        return Predicate(name, (args[0], args[1], d), line)
    return Predicate(name, tuple(objs), line)


def _read_yaml(path: Path, what: str = "task file"):
    """The YAML of ``path`` (with line numbers), or a located :class:`TaskError`."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise TaskError(path, None, f"no such {what}") from None
    except UnicodeDecodeError as exc:
        raise TaskError(path, None, f"not UTF-8 text (byte {exc.start})") from None
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise TaskError(path, mark.line + 1 if mark else None, f"malformed YAML: {getattr(exc, 'problem', exc)}") from None


def load_task(path) -> Task:
    """Read and validate a task file."""
    path = Path(path)
    raw = _read_yaml(path)
    r = _Reader(path)
    if not isinstance(raw, dict):
        r.fail(1, "expected a mapping with name, table, objects, robot, demos, learner, success")
    name = r.need(raw, "name", str, "the task's name")
    table = r.need(raw, "table", dict, "a mapping with size [x, y, height] and center [x, y]")
    r.need(table, "size", list, "[x, y, height] in metres")
    tsize = r.numbers(table, "size", 3, "[x, y, height] in metres", positive=True)
    tcenter = r.numbers(table, "center", 2, "[x, y] in metres") if "center" in table else [0.8, 0.0]
    table_d = {"size": tsize, "center": tcenter, "height": tsize[2]}
    objs_raw = r.need(raw, "objects", list, "a list of objects")
    objects, names = [], set()
    for o in objs_raw:
        if not isinstance(o, dict):
            r.fail(objs_raw, "each object is a mapping")
        oname = r.need(o, "name", str, "the object's name")
        if oname in names:
            r.fail(r.line_of(o, "name"), f"object {oname!r} is defined twice")
        names.add(oname)
        parts = _parts(r, o)
        mass = o.get("mass", 0.2)
        if not isinstance(mass, (int, float)) or mass <= 0:
            r.fail(r.line_of(o, "mass"), f"field 'mass': expected a positive mass in kg, got {mass!r}")
        colour = o.get("colour", [0.6, 0.6, 0.6, 1.0])
        if not isinstance(colour, list) or len(colour) not in (3, 4):
            r.fail(r.line_of(o, "colour"), "field 'colour': expected [r, g, b] or [r, g, b, a] in 0..1")
        colour = tuple(float(c) for c in colour) + ((1.0,) if len(colour) == 3 else ())
        pose = r.need(o, "pose", dict, "a mapping with xyz (z may be 'table') and rpy")
        xyz = pose.get("xyz")
        if not isinstance(xyz, list) or len(xyz) != 3:
            r.fail(r.line_of(pose, "xyz"), "field 'xyz': expected [x, y, z] with z a number or 'table'")
        z = table_d["height"] if xyz[2] == "table" else xyz[2]
        if not all(isinstance(v, (int, float)) for v in (xyz[0], xyz[1], z)):
            r.fail(r.line_of(pose, "xyz"), f"field 'xyz': expected numbers (z may be 'table'), got {xyz!r}")
        rpy = pose.get("rpy", [0, 0, 0])
        rnd = o.get("random", {}) or {}
        if not isinstance(rnd, dict) or any(k not in ("x", "y", "yaw") for k in rnd):
            r.fail(r.line_of(o, "random"), "field 'random': expected a mapping of x, y (m) and yaw (rad) half-ranges")
        if any(not isinstance(v, (int, float)) or v < 0 for v in rnd.values()):
            r.fail(r.line_of(o, "random"), "field 'random': half-ranges must be non-negative numbers")
        grasp = o.get("grasp", {}) or {}
        feats = o.get("features", []) or []
        if not isinstance(feats, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                  and np.isfinite(v) for v in feats):
            r.fail(r.line_of(o, "features"), "field 'features': expected a list of finite numbers")
        objects.append(SceneObject(oname, str(o.get("class", oname)), parts, float(mass), colour,
                                   _pose([float(xyz[0]), float(xyz[1]), float(z)], [float(v) for v in rpy]),
                                   {k: float(v) for k, v in rnd.items()}, dict(grasp), bool(o.get("distractor", False)),
                                   tuple(float(v) for v in feats)))
    robot = raw.get("robot", {}) or {}
    if "config" in robot and not (path.parent / robot["config"]).exists():
        r.fail(r.line_of(robot, "config"), f"robot config {robot['config']!r} not found next to the task file")
    demos = r.need(raw, "demos", dict, "a mapping with dir, count, seed")
    demos = {"dir": demos.get("dir", f"{name}/demos"), "count": int(demos.get("count", 8)),
             "seed": int(demos.get("seed", 0)), "rate": float(demos.get("rate", 30.0)),
             "noise_pos": float(demos.get("noise_pos", 0.002)), "noise_rot_deg": float(demos.get("noise_rot_deg", 1.0)),
             "occlusions": float(demos.get("occlusions", 0.5)), "distractor_pick": float(demos.get("distractor_pick", 0.3))}
    script = raw.get("script", []) or []
    for k, step in enumerate(script):
        _check_step(r, step, names, script)
    learner = raw.get("learner", {}) or {}
    lname = str(learner.get("name", "sparta"))
    lparams = dict(learner.get("params", {}) or {})
    success = []
    succ = raw.get("success", []) or []
    for k, text in enumerate(succ):
        success.append(_predicate(r, text, succ.item_lines[k] if hasattr(succ, "item_lines") else None, names))
    reference = raw.get("reference")
    if reference is not None:
        reference = _reference(r, reference, names)
    limit = raw.get("time_limit", 120)
    if not isinstance(limit, (int, float)) or limit <= 0:
        r.fail(r.line_of(raw, "time_limit"), "field 'time_limit': expected a positive number of seconds")
    return Task(path, name, str(raw.get("description", "")), table_d, objects, dict(robot), demos, list(script),
                lname, lparams, success, reference, float(limit), raw)


HANDS = ("right_hand", "left_hand")


def _reference(r: _Reader, steps, names) -> list:
    """Reference steps; ``{unordered: [[steps], [steps]]}`` admits the groups in any order."""
    out = []
    for k, step in enumerate(steps):
        line = steps.item_lines[k] if hasattr(steps, "item_lines") else None
        if isinstance(step, dict) and "unordered" in step:
            groups = step["unordered"]
            if not isinstance(groups, list) or not all(isinstance(g, list) for g in groups):
                r.fail(line, "'unordered' takes a list of step lists")
            out.append({"unordered": [_reference(r, g, names) for g in groups]})
            continue
        if not isinstance(step, dict) or "objects" not in step or "to" not in step:
            r.fail(line, "each reference step needs 'objects' and 'to'")
        for o in list(step["objects"]) + list(step.get("reference", []) or []) + [step["to"]]:
            if o not in names and o not in HANDS and o != "world":
                r.fail(line, f"reference step names unknown object {o!r}")
        out.append({"objects": list(step["objects"]), "to": step["to"], "reference": list(step.get("reference", []) or [])})
    return out


def _check_step(r: _Reader, step, names, script):
    line = getattr(step, "line", None)
    if not isinstance(step, dict):
        r.fail(getattr(script, "line", None), "each script step is a mapping such as {grasp: toast, hand: right_hand}")
    if "unordered" in step:
        groups = step["unordered"]
        if not isinstance(groups, list) or not all(isinstance(g, list) for g in groups):
            r.fail(line, "'unordered' takes a list of step lists, performed in a random order")
        for g in groups:
            for s in g:
                _check_step(r, s, names, script)
        return
    kinds = [k for k in ("grasp", "place", "pick_place", "tilt", "wait") if k in step]
    if len(kinds) != 1:
        r.fail(line, "a step has exactly one of grasp, place, pick_place, tilt, wait")
    kind = kinds[0]
    if kind == "wait":
        return
    obj = step[kind]
    if obj not in names:
        r.fail(line, f"{kind}: unknown object {obj!r}; the scene has {', '.join(sorted(names))}")
    hands = step.get("hand", "right_hand")
    for h in hands if isinstance(hands, list) else [hands]:
        if h not in HANDS:
            r.fail(line, f"hand: expected {' or '.join(HANDS)}, got {h!r}")
    if kind in ("place", "pick_place"):
        rel = [k for k in ("on", "inside", "at") if k in step]
        if len(rel) != 1:
            r.fail(line, f"{kind} needs one target: on: OBJECT, inside: OBJECT or at: {{relative_to: OBJECT, xyz: [...]}}")
        target = step[rel[0]] if rel[0] != "at" else (step["at"] or {}).get("relative_to")
        if target not in names and target != "table":
            r.fail(line, f"{kind}: unknown target object {target!r}")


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
        return (self.path.parent / self.demos["dir"]).resolve()

    def load_demos(self):
        from .demo import load_dir

        return load_dir(self.demo_dir)


def is_set_file(raw) -> bool:
    """A YAML mapping without a scene (no ``table`` / ``objects``) is a demonstration-set file."""
    return isinstance(raw, dict) and "table" not in raw and "objects" not in raw


def load_any_task(path):
    """A :class:`Task` or, for a file without a scene, a :class:`DemoSetFile`."""
    path = Path(path)
    raw = _read_yaml(path)
    return load_set(path, raw) if is_set_file(raw) else load_task(path)


def load_set(path, raw=None) -> DemoSetFile:
    """Read and validate a demonstration-set file (see :class:`DemoSetFile`)."""
    path = Path(path)
    if raw is None:
        raw = _read_yaml(path, "demonstration-set file")
    r = _Reader(path)
    if not isinstance(raw, dict):
        r.fail(1, "expected a mapping with name, demos and reference")
    name = r.need(raw, "name", str, "the set's name")
    demos = r.need(raw, "demos", dict, "a mapping with dir")
    if not isinstance(demos.get("dir"), str):
        r.fail(r.line_of(raw, "demos"), "field 'demos': expected a mapping with dir (a folder next to this file)")
    learner = raw.get("learner", {}) or {}
    if not isinstance(learner, dict):
        r.fail(r.line_of(raw, "learner"), "field 'learner': expected a mapping with name and params")
    feats = raw.get("features", {}) or {}
    if not isinstance(feats, dict) or not all(
            isinstance(v, list) and v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
            for v in feats.values()):
        r.fail(r.line_of(raw, "features"), "field 'features': expected a mapping of object name -> list of numbers")
    if feats and (len({len(v) for v in feats.values()}) != 1
                  or not all(np.isfinite(x) for v in feats.values() for x in v)):
        r.fail(r.line_of(raw, "features"), "field 'features': every vector needs the same length and finite numbers")
    corrupted = raw.get("corrupted", []) or []
    if not isinstance(corrupted, list) or not all(isinstance(c, str) for c in corrupted):
        r.fail(r.line_of(raw, "corrupted"), "field 'corrupted': expected a list of demonstration file names")
    out = DemoSetFile(path, name, str(raw.get("description", "")), dict(demos), str(learner.get("name", "sparta")),
                      dict(learner.get("params", {}) or {}), None, {k: [float(x) for x in v] for k, v in feats.items()},
                      list(corrupted), raw)
    if raw.get("reference") is not None:
        if feats:
            names = set(feats)
        else:
            names = set()
            for d in out.load_demos():
                names |= set(d.names)
        out.reference = _reference(r, raw["reference"], names)
    return out
