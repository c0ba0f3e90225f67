"""Bad input, generated: every file and argument ends in success or in one located error line.

Each test draws inputs with hypothesis (derandomised: the same inputs every run) from a valid
file of its kind, mutated field by field and byte by byte, and runs them through the
command line in this process (``sparta-bt check FILE`` for files, the real commands for
arguments). An input passes when the command succeeds, or fails with exit status 2 and one
``error:`` line that names the file; an exception out of ``main`` (a traceback) or a run
longer than 30 s (a hang) fails the test. Where the documentation forbids a value (a
negative size, NaN where a number is expected, an alias in a user file...), success is a
failure too: the value must be refused.

``pytest --fuzz-n N`` draws N inputs per test instead of the CI size; the totals are
printed at the end of the run (``fuzz:`` lines).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import re
import signal
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import ROOT
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sparta_bt import cli

FUZZ_N = int(os.environ.get("SPARTA_BT_FUZZ_N", "0") or 0)
TALLY: Counter = Counter()
HANG_S = 30


def n(ci: int) -> int:
    return FUZZ_N or ci


def fuzz(ci: int):
    return settings(
        max_examples=n(ci), deadline=None, derandomize=True, database=None, suppress_health_check=list(HealthCheck)
    )


class Hang(Exception):
    pass


def _alarm(signum, frame):
    raise Hang(f"no answer in {HANG_S} s")


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    """``sparta-bt ARGV`` in this process: (status, stdout, stderr); a hang raises :class:`Hang`."""
    out, err = io.StringIO(), io.StringIO()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(HANG_S)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = cli.main(argv)
            except SystemExit as exc:  # argparse: usage and one error line, status 2
                rc = exc.code if isinstance(exc.code, int) else 2
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    return rc, out.getvalue(), err.getvalue()


def judge(kind: str, rc: int, err: str, path=None, forbidden: bool = False, located: bool = False) -> str:
    """'ok' or 'refused'; an assertion error for anything else."""
    if rc == 0:
        assert not forbidden, f"a forbidden value was accepted silently (stderr: {err!r})"
        TALLY[kind, "ok"] += 1
        return "ok"
    lines = [ln for ln in err.splitlines() if ln.strip()]
    errors = [ln for ln in lines if ln.startswith("error:") or ": error: " in ln]
    assert rc == 2, f"status {rc}: {err[-2000:]}"
    assert len(errors) == 1 and "Traceback" not in err, f"expected one error line, got: {err[-2000:]}"
    assert len(errors[0]) < 600, f"an error line of {len(errors[0])} characters"
    if path is not None:
        assert str(path) in errors[0], f"the error does not name {path}: {errors[0]}"
        if located:
            assert re.search(re.escape(str(path)) + r":\d+:", errors[0]), f"no line number: {errors[0]}"
    assert "np.float64" not in errors[0] and "Error(" not in errors[0], errors[0]
    TALLY[kind, "refused"] += 1
    return "refused"


# ---- values -------------------------------------------------------------------------------

BAD_VALUES = [
    float("nan"),
    float("inf"),
    float("-inf"),
    -1,
    0,
    -1e-9,
    1e30,
    "abc",
    "",
    None,
    True,
    [],
    {},
    [1],
    [1, 2, 3, 4, 5, 6, 7],
    {"a": 1},
    "upright",
    "eight",
    2**63,
    -(2**63),
    0.5,
    3,
]


def is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _leaves(node, path=()):
    """(path, value) of every node of a parsed YAML document."""
    yield path, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, path + (i,))


def _set(doc, path, value):
    node = doc
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value


def _delete(doc, path):
    node = doc
    for k in path[:-1]:
        node = node[k]
    del node[path[-1]]


def field_mutation(data: st.DataObject, doc, delete: bool, forbids) -> bool:
    """Delete a node of ``doc`` or replace it by a bad value; whether ``forbids(path, value)`` says the docs forbid it."""
    target = data.draw(st.sampled_from([p for p, _ in _leaves(doc) if p]))
    if delete:
        _delete(doc, target)
        return False
    value = data.draw(st.sampled_from(BAD_VALUES))
    _set(doc, target, value)
    return forbids(target, value)


BOMB = "x: &a [0, 0, 0, 0, 0, 0, 0, 0, 0]\n" + "".join(
    f"x{k}: &a{k} [{', '.join(['*a' if k == 0 else f'*a{k - 1}'] * 9)}]\n" for k in range(9)
)


def text_mutation(data: st.DataObject, text: str) -> tuple[bytes, bool]:
    """(bytes, forbidden) of a text-level mutation of a valid UTF-8 file."""
    kind = data.draw(
        st.sampled_from(
            ["bomb", "alias", "deep", "latin1", "bom", "utf16", "truncate", "flip", "nul", "crlf", "tag", "tag"]
        )
    )
    lines = text.splitlines(keepends=True)
    if kind == "tag":  # values YAML itself cannot build, or should never build from a user file
        k = data.draw(st.integers(0, len(lines) - 1))
        m = re.match(r"^(\s*(?:- )?[\w]+:)\s*\S", lines[k])
        value = data.draw(
            st.sampled_from(
                [
                    "2001-13-45",
                    "!!int abc",
                    "!!float x",
                    "!!timestamp 2001-02-30",
                    "9" * 5000,
                    "!!python/object/apply:os.system [ls]",
                    "!!binary '???'",
                    "!!set {a, b}",
                    "!!omap [a: 1]",
                    "? [1, 2]\n  : x",
                ]
            )
        )
        if m:
            lines[k] = f"{m.group(1)} {value}\n"
        return "".join(lines).encode(), False
    if kind == "bomb":  # an alias bomb in front, one alias used in a field
        k = data.draw(st.integers(0, len(lines) - 1))
        ln = lines[k]
        m = re.match(r"^(\s*(?:- )?[\w]+:)\s*\S", ln)
        if m:
            lines[k] = f"{m.group(1)} *a8\n"
        return (BOMB + "".join(lines)).encode(), True
    if kind == "alias":
        return ("base: &b {x: 1}\nother: *b\n" + text).encode(), True
    if kind == "deep":
        depth = data.draw(st.sampled_from([100, 3000, 20000]))
        return (text + "deep: " + "[" * depth + "]" * depth + "\n").encode(), True
    if kind == "latin1":
        return text.replace("a", "\xe9", 1).encode("latin-1", errors="replace"), True
    if kind == "bom":
        return b"\xef\xbb\xbf" + text.encode(), False
    if kind == "utf16":
        return text.encode("utf-16"), False
    if kind == "truncate":
        raw = text.encode()
        return raw[: data.draw(st.integers(0, len(raw)))], False
    if kind == "flip":
        raw = bytearray(text.encode())
        for _ in range(data.draw(st.integers(1, 8))):
            raw[data.draw(st.integers(0, len(raw) - 1))] = data.draw(st.integers(0, 255))
        return bytes(raw), False
    if kind == "nul":
        return text.encode().replace(b"\n", b"\x00\n", 1), False
    return text.replace("\n", "\r\n").encode(), False


# ---- task files ---------------------------------------------------------------------------

TASK_TEXT = (
    (ROOT / "tasks" / "toast.yaml")
    .read_text()
    .replace("../robots/pr2/pr2.yaml", str(ROOT / "robots" / "pr2" / "pr2.yaml"))
)
TASK_DOC = yaml.safe_load(TASK_TEXT)
POSITIVE = [
    r"table/size/\d",
    r"objects/\d+/size/\d",
    r"objects/\d+/parts/\d+/size/\d",
    r"objects/\d+/mass",
    r"time_limit",
    r"demos/rate",
    r"demos/count",
]
FINITE = [
    r"table/center/\d",
    r"objects/\d+/pose/xyz/[01]",
    r"objects/\d+/pose/rpy/\d",
    r"objects/\d+/offset/\d",
    r"demos/noise_pos",
    r"demos/seed",
    r"robot/base/\d",
    r"objects/\d+/grasp/offset/\d",
]
UNIT = [r"objects/\d+/colour/\d", r"demos/occlusions", r"demos/distractor_pick"]


def task_forbidden(path: tuple, value) -> bool:
    """Whether docs/tasks.md forbids ``value`` at ``path`` (only the plain cases)."""
    where = "/".join(map(str, path))
    if any(re.fullmatch(p, where) for p in POSITIVE):
        return not is_number(value) or value <= 0
    if any(re.fullmatch(p, where) for p in FINITE):
        return not is_number(value)
    if any(re.fullmatch(p, where) for p in UNIT):
        return not is_number(value) or not 0 <= value <= 1
    if re.fullmatch(r"objects/\d+/(name|shape)|name", where):
        return not isinstance(value, str) or not value
    if re.fullmatch(r"success/\d+", where):
        return not isinstance(value, str)
    if re.fullmatch(r"objects/\d+/pose/xyz|table/size|objects/\d+/pose/rpy", where):
        return True  # a list replaced by a scalar, a mapping or a list of another length
    return False


def _dump(doc) -> str:
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, allow_unicode=True)


@fuzz(1300)
@given(data=st.data())
def test_task_files(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("task") / "task.yaml"
    kind = data.draw(st.sampled_from(["field", "field", "field", "delete", "text"]))
    forbidden = False
    located = False
    if kind == "text":
        raw, forbidden = text_mutation(data, TASK_TEXT)
    else:
        doc = json.loads(json.dumps(TASK_DOC))
        forbidden = located = field_mutation(data, doc, kind == "delete", task_forbidden)
        raw = _dump(doc).encode()
    path.write_bytes(raw)
    rc, out, err = run_cli(["check", str(path)])
    judge("task", rc, err, path, forbidden, located)


# ---- skeleton files -----------------------------------------------------------------------


def _skeleton():
    from sparta_bt.skeleton import RelativePoseGoal, SkeletonObject, Step, TaskSkeleton
    from sparta_bt.synthetic import pose

    rng = np.random.default_rng(0)
    rel = np.array([pose(rng.normal(0, 0.01, 3) + [0, 0, 0.05], rng.normal(0, 0.05, 3)) for _ in range(6)])
    grasp = RelativePoseGoal.fit("block", "right_hand", rel)
    place = RelativePoseGoal.fit("block", "mat", rel)
    objs = (
        SkeletonObject("right_hand", "manipulator"),
        SkeletonObject("block", "object", (0.1, 0.2)),
        SkeletonObject("mat", "object", (0.3, 0.4)),
    )
    return TaskSkeleton(
        objs,
        (Step(("block",), "right_hand", (grasp,), 6), Step(("block",), "world", (place,), 6)),
        "sparta",
        {"alpha_MI": 0.18},
        6,
    )


SKELETON = _skeleton()
SKELETON_TEXT = SKELETON.to_yaml()
SKELETON_DOC = yaml.safe_load(SKELETON_TEXT)


def skeleton_forbidden(path: tuple, value) -> bool:
    where = "/".join(map(str, path))
    if re.fullmatch(r"steps/\d+/goals/\d+/(mean|inv_mean)/\d", where):
        return not is_number(value)
    if re.fullmatch(r"steps/\d+/goals/\d+/(cov|inv_cov)/\d/\d", where):
        return not is_number(value)
    if re.fullmatch(r"steps/\d+/goals/\d+/(object|reference)|steps/\d+/to", where):
        return value not in ("block", "mat", "right_hand", "world") or (value == "world" and "goals" in where)
    if re.fullmatch(r"steps/\d+/support|n_demos", where):
        return not (isinstance(value, int) and not isinstance(value, bool) and value >= 0)
    if where == "format_version":
        return value != 1
    return False


@fuzz(900)
@given(data=st.data())
def test_skeleton_files(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("skeleton") / "skeleton.yaml"
    kind = data.draw(st.sampled_from(["field", "field", "field", "delete", "text", "cov"]))
    forbidden = located = False
    if kind == "text":
        raw, forbidden = text_mutation(data, SKELETON_TEXT)
    else:
        doc = json.loads(json.dumps(SKELETON_DOC))
        if kind == "cov":  # positive definite on paper, useless to a controller
            scale = data.draw(st.sampled_from([1e-300, 1e-20, 1e30, -1.0]))
            doc["steps"][0]["goals"][0]["cov"] = (np.eye(6) * scale).tolist()
            forbidden = located = True
        else:
            forbidden = located = field_mutation(data, doc, kind == "delete", skeleton_forbidden)
        raw = _dump(doc).encode()
    path.write_bytes(raw)
    rc, out, err = run_cli(["check", str(path)])
    judge("skeleton", rc, err, path, forbidden, located)


# ---- tree files ---------------------------------------------------------------------------


def _tree_text() -> str:
    from sparta_bt.robot import load_robot
    from sparta_bt.tree.compile import compile_skeleton

    robot = load_robot("pr2")
    return compile_skeleton(SKELETON.renamed({"right_hand": "right_hand"}), robot, "fuzz")


TREE_TEXT = _tree_text()
ATTR_VALUES = [
    "maybe",
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e-300",
    "",
    "abc",
    "1 2",
    "1e400",
    "3",
    "0.01 0.01 0.01 0.1 0.1 nan",
    "0.01 0.01 0.01 0.1 0.1 1e-300",
    "left",
    "world",
    "²",
    "7",
]


def tree_forbidden(attr: str, value: str) -> bool:
    def num(x):
        try:
            return float(x)
        except ValueError:
            return float("nan")

    if attr == "timeout":
        return not (math.isfinite(num(value)) and num(value) > 0)
    if attr in ("sd", "mean"):
        parts = value.split()
        vals = [num(x) for x in parts]
        return len(parts) != 6 or not all(math.isfinite(v) for v in vals) or (attr == "sd" and min(vals) <= 0)
    if attr == "arm":
        return value not in ("right", "left")
    if attr == "num_attempts":
        return not re.fullmatch(r"-?[0-9]{1,7}", value) or int(value) < -1
    return False


@fuzz(1000)
@given(data=st.data())
def test_tree_files(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("tree") / "tree.xml"
    kind = data.draw(
        st.sampled_from(["attr", "attr", "attr", "tag", "drop", "deep", "entities", "latin1", "truncate", "flip"])
    )
    text, forbidden = TREE_TEXT, False
    attrs = [(m.start(2), m.end(2), m.group(1)) for m in re.finditer(r'(\w+)="([^"]*)"', text)]
    if kind == "attr":
        start, end, attr = data.draw(st.sampled_from(attrs))
        value = data.draw(st.sampled_from(ATTR_VALUES))
        in_tree = start < text.index("</BehaviorTree>")
        forbidden = in_tree and tree_forbidden(attr, value)
        raw = (text[:start] + value + text[end:]).encode()
    elif kind == "tag":
        tags = [m.start(1) for m in re.finditer(r"<(\w+)", text)]
        k = data.draw(st.sampled_from(tags))
        raw = (text[:k] + "Q" + text[k:]).encode()  # an unknown node, or a mismatched closing tag
    elif kind == "drop":
        lines = text.splitlines(keepends=True)
        k = data.draw(st.integers(0, len(lines) - 1))
        raw = "".join(lines[:k] + lines[k + 1 :]).encode()
    elif kind == "deep":
        depth = data.draw(st.sampled_from([70, 3000]))
        inner = "<Sequence>" * depth + "</Sequence>" * depth
        raw = text.replace('<BehaviorTree ID="fuzz">', '<BehaviorTree ID="fuzz">' + inner, 1).encode()
        forbidden = True
    elif kind == "entities":
        bomb = (
            '<!DOCTYPE r [<!ENTITY a "aaaaaaaaaa">'
            + "".join(f'<!ENTITY a{k} "{"&a;" * 10 if k == 0 else f"&a{k - 1};" * 10}">' for k in range(9))
            + "]>"
        )
        raw = text.replace("?>", "?>" + bomb, 1).replace('name="', 'name="&a8;', 1).encode()
        forbidden = True
    elif kind == "latin1":  # valid: the file declares its encoding
        raw = (
            text.replace('encoding="UTF-8"', 'encoding="ISO-8859-1"')
            .replace('name="', 'name="caf\xe9 ', 1)
            .encode("latin-1")
        )
    elif kind == "truncate":
        k = data.draw(st.integers(0, len(text) - 1))
        raw = text.encode()[:k]
        forbidden = k < text.rindex("</root>") + len("</root>")
    else:
        b = bytearray(text.encode())
        for _ in range(data.draw(st.integers(1, 8))):
            b[data.draw(st.integers(0, len(b) - 1))] = data.draw(st.integers(0, 255))
        raw = bytes(b)
    path.write_bytes(raw)
    rc, out, err = run_cli(["check", str(path)])
    judge("tree", rc, err, path, forbidden)


# ---- demonstrations -----------------------------------------------------------------------


def _demo():
    from sparta_bt.synthetic import Script

    s = Script(seed=3)
    s.add("block", [0.5, 0.0, 0.75]).add("mat", [0.7, 0.2, 0.72]).add_hand("right_hand", [0.3, -0.3, 1.0])
    s.move("right_hand", [0.5, 0.0, 0.80], 0.5).grasp("right_hand", "block")
    s.move("right_hand", [0.7, 0.2, 0.80], 0.5).release("right_hand").move("right_hand", [0.4, -0.2, 1.0], 0.3)
    return s.demonstration()


DEMO = _demo()


def _demo_files(folder: Path):
    from sparta_bt.demo import write_csv

    path = folder / "demo.csv"
    write_csv(DEMO, path)
    return path


def events_forbidden(path: tuple, value) -> bool:
    where = "/".join(map(str, path))
    if re.fullmatch(r"events/\d+/type", where):
        return True  # every bad value is no event type
    if re.fullmatch(r"events/\d+/t", where):
        return value is not None and not (is_number(value) and value >= 0)
    return False


CELL_VALUES = ["nan", "inf", "-inf", "1e30", "abc", "", "2", "-0", "0x10", "1e-400", " 1", "１"]


@fuzz(1100)
@given(data=st.data())
def test_demonstration_csv(tmp_path_factory, data):
    folder = tmp_path_factory.mktemp("demo")
    path = _demo_files(folder)
    features, events = path.with_name("demo.features.csv"), path.with_name("demo.events.yaml")
    target = data.draw(st.sampled_from(["csv", "csv", "csv", "features", "events", "csv-text"]))
    forbidden, checked = False, path
    if target == "csv":
        lines = path.read_text().splitlines()
        header = lines[0].split(",")
        k = data.draw(st.integers(1, len(lines) - 1))
        row = lines[k].split(",")
        c = data.draw(st.integers(0, len(header) - 1))
        value = data.draw(st.sampled_from(CELL_VALUES))
        col, old = header[c], row[c]
        row[c] = value
        lines[k] = ",".join(row)
        visible = row[3] == "1" if col != "visible" else old == "1"

        def num(x):
            try:
                return float(x)
            except ValueError:
                return float("nan")

        if col in ("x", "y", "z", "qx", "qy", "qz", "qw") and visible:
            forbidden = (
                not math.isfinite(num(value))
                or (col in "xyz" and abs(num(value)) > 100)
                or (col.startswith("q") and value.strip() in ("2", "1e30"))
            )
        elif col in ("visible", "manipulator"):
            forbidden = value.strip() not in ("0", "1") or (col == "manipulator" and value.strip() != old)
        elif col == "t":
            forbidden = not math.isfinite(num(value))
        path.write_text("\n".join(lines) + "\n")
    elif target == "csv-text":
        raw, _ = text_mutation(data, path.read_text())
        path.write_bytes(raw)
    elif target == "features":
        lines = features.read_text().splitlines()
        k = data.draw(st.integers(1, len(lines) - 1))
        row = lines[k].split(",")
        c = data.draw(st.integers(1, len(row) - 1))
        value = data.draw(st.sampled_from(CELL_VALUES))
        row[c] = value
        try:
            forbidden = not math.isfinite(float(value))
        except ValueError:
            forbidden = True
        lines[k] = ",".join(row)
        features.write_text("\n".join(lines) + "\n")
    else:
        text = events.read_text()
        doc = yaml.safe_load(text)
        kind = data.draw(st.sampled_from(["field", "field", "text"]))
        if kind == "text":
            raw, forbidden = text_mutation(data, text)
            events.write_bytes(raw)
        else:
            forbidden = field_mutation(data, doc, False, events_forbidden)
            events.write_text(_dump(doc))
    rc, out, err = run_cli(["check", str(checked)])
    judge("demo-csv", rc, err, folder, forbidden)


@fuzz(500)
@given(data=st.data())
def test_demonstration_npz(tmp_path_factory, data):
    from sparta_bt.demo import write_npz

    folder = tmp_path_factory.mktemp("npz")
    path = folder / "demo.npz"
    write_npz(DEMO, path)
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    kind = data.draw(st.sampled_from(["scale", "far", "nan", "drop", "dtype", "events", "shape", "t", "bytes"]))
    forbidden = True
    vis = np.argwhere(arrays["visible"])
    f, o = vis[data.draw(st.integers(0, len(vis) - 1))]
    poses = arrays["poses"].copy()
    if kind == "scale":
        poses[f, o, :3, :3] *= data.draw(st.sampled_from([0.5, 2.0, -1.0, 0.0]))
        arrays["poses"] = poses
    elif kind == "far":
        poses[f, o, 2, 3] = data.draw(st.sampled_from([1e30, -1e9, 101.0]))
        arrays["poses"] = poses
    elif kind == "nan":
        poses[f, o, data.draw(st.integers(0, 3)), data.draw(st.integers(0, 3))] = np.nan
        arrays["poses"] = poses
    elif kind == "drop":
        del arrays[data.draw(st.sampled_from(sorted(arrays)))]
    elif kind == "dtype":
        key = data.draw(st.sampled_from(sorted(arrays)))
        arrays[key] = np.array([{"x": 1}], dtype=object) if data.draw(st.booleans()) else np.array(["x"])
    elif kind == "events":
        arrays["events"] = np.array(
            data.draw(st.sampled_from(['{"a":', "[" * 5000, "[1, 2]", '"x"', '[{"type": "fly"}]']))
        )
    elif kind == "shape":
        arrays["visible"] = arrays["visible"][:-1]
    elif kind == "t":
        t = arrays["t"].copy()
        t[data.draw(st.integers(1, len(t) - 1))] = data.draw(st.sampled_from([-1.0, np.nan, np.inf]))
        arrays["t"] = t
    if kind == "bytes":
        raw = bytearray(path.read_bytes())
        for _ in range(data.draw(st.integers(1, 16))):
            raw[data.draw(st.integers(0, len(raw) - 1))] ^= 0xFF
        path.write_bytes(bytes(raw))
        forbidden = False  # a flipped byte may land in padding
    else:
        with open(path, "wb") as fh:
            np.savez(fh, **arrays)
    rc, out, err = run_cli(["check", str(path)])
    judge("demo-npz", rc, err, path, forbidden)


# ---- command-line arguments -----------------------------------------------------------------

TASK = str(ROOT / "tasks" / "stack.yaml")


@pytest.fixture(scope="module")
def places(tmp_path_factory):
    base = tmp_path_factory.mktemp("places")
    (base / "a_file").write_text("x")
    (base / "a_dir").mkdir()
    for name in ("d.yaml", "d.json", "d.png"):  # folders where a file is expected
        (base / name).mkdir()
    demos = base / "demos"
    demos.mkdir()
    from sparta_bt.demo import write_csv

    write_csv(DEMO, demos / "demo_00.csv")
    return base


BAD_INTS = ["-1", "abc", "", "1.5", "1e3", "nan", str(2**64), "0x10", "--", "١"]
BAD_OUTPUTS = ["/sys/x{sfx}", "{file}/x{sfx}", "{base}/d{sfx}", "/proc/none/x{sfx}"]


def _arguments(data: st.DataObject, places: Path) -> list[str]:
    f, d = str(places / "a_file"), str(places / "a_dir")
    bad_out = data.draw(st.sampled_from(BAD_OUTPUTS))
    out = lambda sfx: bad_out.format(file=f, base=places, sfx=sfx)  # noqa: E731
    bad = data.draw(st.sampled_from(BAD_INTS))
    choice = data.draw(st.integers(0, 15))
    return [
        ["run", TASK, "--sim", "--seed", bad],
        ["eval-run", TASK, "--episodes", data.draw(st.sampled_from(["0", "-3"] + BAD_INTS))],
        [
            "sim",
            "show",
            TASK,
            "-o",
            str(places / "s.png"),
            "--width",
            data.draw(st.sampled_from(["0", "-5"] + BAD_INTS)),
        ],
        ["sim", "show", TASK, "-o", f"{places}/" + data.draw(st.sampled_from(["s.txt", "s", "s.png/", "d.png"]))],
        [
            "run",
            TASK,
            "--bridge",
            data.draw(
                st.sampled_from(
                    [
                        "tcp://127.0.0.1:notaport",
                        "tcp://127.0.0.1:70000",
                        "udp://x:1",
                        "tcp://",
                        "tcp://127.0.0.1:-1",
                        "",
                    ]
                )
            ),
        ],
        [
            "bridge",
            "serve",
            "--sim",
            TASK,
            "--port",
            data.draw(st.sampled_from(["70000", "65535", "0", "-1"] + BAD_INTS)),
        ],
        [
            "learn",
            TASK,
            "-o",
            str(places / "k.yaml"),
            "--set",
            data.draw(
                st.sampled_from(
                    [
                        "alpha_MI=abc",
                        "alpha_MI=.nan",
                        "alpha_w=2",
                        "nope=1",
                        "alpha_MI",
                        "=3",
                        "alpha_A=5",
                        "matching=zzz",
                        "alpha_w=[1]",
                        "n_jobs=0",
                    ]
                )
            ),
        ],
        ["learn", TASK, "-o", out(".yaml")],
        ["learn", TASK, "-o", str(places / data.draw(st.sampled_from(["k.txt", "k", "a_dir"])))],
        ["eval", TASK, "--json", out(".json")],
        ["eval", TASK, "--repeats", data.draw(st.sampled_from(["0"] + BAD_INTS))],
        ["run", TASK, "--sim", "-o", data.draw(st.sampled_from([f, "/sys/run", f + "/sub"]))],
        ["demos", "generate", TASK, "-o", str(places / "demos")],
        ["demos", "generate", TASK, "-n", data.draw(st.sampled_from(["0"] + BAD_INTS)), "-o", d],
        [
            "demos",
            "import",
            "boxed",
            str(places / "nothing"),
            "-o",
            d,
            "--rate",
            data.draw(st.sampled_from(["0", "-1", "nan", "inf", "abc"])),
        ],
        ["run", TASK, "--sim", "--resume-wait", data.draw(st.sampled_from(["-1", "nan", "inf", "abc"]))],
    ][choice]


@fuzz(300)
@given(data=st.data())
def test_arguments(places, data):
    argv = _arguments(data, places)
    rc, out, err = run_cli(argv)
    judge("arguments", rc, err, forbidden=True)
