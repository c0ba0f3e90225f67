import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sparta_bt import demo as dm
from sparta_bt.events import Event
from sparta_bt.testing import random_demo

HEADER = "t,object,manipulator,visible,x,y,z,qx,qy,qz,qw"
GOOD = """# a comment
t,object,manipulator,visible,x,y,z,qx,qy,qz,qw
0.0,right_hand,1,1,0.41,-0.20,0.95,0,0,0,1
0.0,toast,0,1,0.55,0.10,0.78,0,0,0.3826834,0.9238795
0.1,right_hand,1,0,,,,,,,
0.1,toast,0,1,0.55,0.10,0.78,0,0,0.3826834,0.9238795
0.2,right_hand,1,1,0.50,0.05,0.80,0,0,0,1
0.2,toast,0,1,0.55,0.10,0.79,0,0,0.3826834,0.9238795
"""


def write(tmp_path, text, name="d.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_reads_the_exchange_format(tmp_path):
    d = dm.read_csv(write(tmp_path, GOOD))
    assert d.names == ("right_hand", "toast")
    assert d.manipulator.tolist() == [True, False]
    assert np.allclose(d.t, [0, 0.1, 0.2])
    assert d.visible.tolist() == [[True, True], [False, True], [True, True]]
    assert np.isnan(d.poses[1, 0]).all()
    assert np.allclose(d.poses[2, 0, :3, 3], [0.5, 0.05, 0.8])
    assert d.features.shape[0] == 2
    with pytest.raises(ValueError):
        d.t[0] = 5.0  # immutable


def test_missing_rows_mean_not_visible(tmp_path):
    text = "\n".join(GOOD.splitlines()[:-2]) + "\n0.2,toast,0,1,0.55,0.10,0.79,0,0,0,1\n"
    d = dm.read_csv(write(tmp_path, text))
    assert d.visible[2].tolist() == [False, True]


def test_csv_npz_csv_loses_nothing(tmp_path):
    demo = random_demo(5, 120, seed=3).with_events(
        [Event("add", {"object_1"}, "hand_0", t=1.0), Event("add", {"object_1"}, "world", t=2.5)]
    )
    dm.write_csv(demo, tmp_path / "a.csv")
    a = dm.read_csv(tmp_path / "a.csv")
    dm.write_npz(a, tmp_path / "b.npz")
    b = dm.read_npz(tmp_path / "b.npz")
    dm.write_csv(b, tmp_path / "c.csv")
    c = dm.read_csv(tmp_path / "c.csv")
    assert demo.equals(a, atol=1e-12) and a.equals(b, atol=0) and b.equals(c, atol=1e-12)
    ra = [ln.split(",") for ln in (tmp_path / "a.csv").read_text().splitlines()]
    rc = [ln.split(",") for ln in (tmp_path / "c.csv").read_text().splitlines()]
    assert [r[:4] for r in ra] == [r[:4] for r in rc]  # times, names, flags: identical text
    num = lambda rows: np.array([[float(v) if v else np.nan for v in r[4:]] for r in rows[1:]])
    assert np.allclose(num(ra), num(rc), atol=1e-12, equal_nan=True)  # poses: to float precision
    assert (tmp_path / "a.events.yaml").read_text() == (tmp_path / "c.events.yaml").read_text()
    assert [str(e) for e in c.events] == [str(e) for e in demo.events]


def test_sidecars(tmp_path):
    p = write(tmp_path, GOOD)
    (tmp_path / "d.features.csv").write_text("object,f0,f1\ntoast,1,0\nright_hand,0,1\n")
    (tmp_path / "d.events.yaml").write_text(
        "events:\n  - {type: add, objects: [toast], to: right_hand, t: 0.05}\n  - {type: add, objects: [toast], to: world}\n"
    )
    d = dm.read_csv(p)
    assert d.features.tolist() == [[0, 1], [1, 0]]
    assert [e.key() for e in d.events] == [
        ("add", frozenset({"toast"}), "right_hand"),
        ("add", frozenset({"toast"}), "world"),
    ]
    assert d.events[0].t == 0.05


@pytest.mark.parametrize(
    "sidecar,text,line,column",
    [
        ("features.csv", "object,f0\ntoast,1\nbread,2\n", 3, "object"),
        ("features.csv", "object,f0\ntoast,1\nright_hand,x\n", 3, "f0"),
        (
            "events.yaml",
            "events:\n  - {type: add, objects: [toast], to: right_hand}\n  - {type: add, objects: [jam], to: world}\n",
            3,
            None,
        ),
        ("events.yaml", "events:\n  - {type: grab, objects: [toast], to: right_hand}\n", 2, "type"),
        ("events.yaml", "events:\n  - {type: add, objects: [toast], to: left_hand}\n", 2, None),
        ("events.yaml", "events: [\n", 2, None),
    ],
)
def test_bad_sidecars_are_located(tmp_path, sidecar, text, line, column):
    p = write(tmp_path, GOOD)
    (tmp_path / f"d.{sidecar}").write_text(text)
    with pytest.raises(dm.DemoFormatError) as err:
        dm.read_csv(p)
    assert err.value.path.endswith(sidecar) and err.value.line == line and err.value.column == column


def corrupt(kind: str, rng) -> tuple[str, int | None, str | None]:
    """A corrupted copy of GOOD and the (line, column) the error must name."""
    lines = GOOD.splitlines()
    data = list(range(2, len(lines)))  # 0-based indices of data lines
    i = int(rng.choice(data))
    fields = lines[i].split(",")
    visible_rows = [k for k in data if lines[k].split(",")[3] == "1"]
    if kind == "missing_column":
        col = HEADER.split(",")[int(rng.integers(0, 11))]
        cols = HEADER.split(",")
        keep = [c != col for c in cols]
        lines = [lines[0]] + [",".join(f for f, k in zip(ln.split(","), keep) if k) for ln in lines[1:]]
        return "\n".join(lines), 2, col
    if kind == "non_numeric":
        i = int(rng.choice(visible_rows))
        fields = lines[i].split(",")
        c = int(rng.choice([0, 4, 5, 6, 7, 8, 9, 10]))
        fields[c] = str(rng.choice(["abc", "1.2.3", "", "--1", "0x"]))
        lines[i] = ",".join(fields)
        return "\n".join(lines), i + 1, HEADER.split(",")[c]
    if kind == "nan":
        i = int(rng.choice(visible_rows))
        fields = lines[i].split(",")
        c = int(rng.integers(4, 11))
        fields[c] = str(rng.choice(["nan", "inf", "-inf", "NaN"]))
        lines[i] = ",".join(fields)
        return "\n".join(lines), i + 1, HEADER.split(",")[c]
    if kind == "quaternion":
        i = int(rng.choice(visible_rows))
        fields = lines[i].split(",")
        s = float(rng.choice([0.5, 0.98, 1.01, 3.0, 0.0]))
        fields[7:11] = [repr(float(v) * s) for v in fields[7:11]]
        lines[i] = ",".join(fields)
        return "\n".join(lines), i + 1, "qx,qy,qz,qw"
    if kind == "flag_changes":
        i = int(rng.choice([4, 5, 6, 7]))
        fields = lines[i].split(",")
        fields[2] = "0" if fields[2] == "1" else "1"
        lines[i] = ",".join(fields)
        return "\n".join(lines), i + 1, "manipulator"
    if kind == "bad_flag":
        i = int(rng.choice(data))
        fields = lines[i].split(",")
        c = int(rng.choice([2, 3]))
        fields[c] = str(rng.choice(["2", "yes", "", "-1"]))
        lines[i] = ",".join(fields)
        return "\n".join(lines), i + 1, HEADER.split(",")[c]
    if kind == "time_backwards":
        i = int(rng.choice([4, 6]))
        fields = lines[i].split(",")
        fields[0] = "-0.5"
        lines[i] = ",".join(fields)
        return "\n".join(lines), i + 1, "t"
    if kind == "duplicate":
        i = int(rng.choice(data))
        lines.insert(i + 1, lines[i])
        return "\n".join(lines), i + 2, "object"
    if kind == "empty":
        return str(rng.choice(["", "\n\n", "# only a comment\n"])), 1, None
    if kind == "header_only":
        return "\n".join(lines[:2]), 2, None
    if kind == "ragged":
        i = int(rng.choice(data))
        fields = lines[i].split(",")
        lines[i] = ",".join(fields[: int(rng.integers(1, 10))])
        return "\n".join(lines), i + 1, None
    if kind == "bad_quote":
        i = int(rng.choice(data))
        lines[i] = lines[i].replace(",", ',"', 1)
        return "\n".join(lines), i + 1, None
    raise AssertionError(kind)


KINDS = [
    "missing_column",
    "non_numeric",
    "nan",
    "quaternion",
    "flag_changes",
    "bad_flag",
    "time_backwards",
    "duplicate",
    "empty",
    "header_only",
    "ragged",
    "bad_quote",
]


@settings(max_examples=240, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(KINDS), seed=st.integers(0, 2**32 - 1))
def test_fuzz_corrupted_csv_is_located(tmp_path, kind, seed):
    text, line, column = corrupt(kind, np.random.default_rng(seed))
    p = write(tmp_path, text)
    with pytest.raises(dm.DemoFormatError) as err:
        dm.read_csv(p, sidecars=False)
    e = err.value
    assert e.path == str(p)
    assert e.line == line, (kind, str(e))
    if column is not None:
        assert e.column == column, (kind, str(e))
    assert re.match(rf"{re.escape(str(p))}:\d+:", str(e))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_fuzz_random_byte_damage_never_escapes(tmp_path, data):
    raw = bytearray(GOOD.encode())
    for _ in range(data.draw(st.integers(1, 6))):
        op = data.draw(st.sampled_from(["flip", "delete", "insert", "truncate"]))
        pos = data.draw(st.integers(0, max(0, len(raw) - 1)))
        if op == "flip" and raw:
            raw[pos] = data.draw(st.integers(0, 255))
        elif op == "delete" and raw:
            del raw[pos]
        elif op == "insert":
            raw.insert(pos, data.draw(st.sampled_from(list(b',\n"x9.-\x00\xff'))))
        elif op == "truncate":
            del raw[pos:]
    p = tmp_path / "d.csv"
    p.write_bytes(bytes(raw))
    try:
        d = dm.read_csv(p, sidecars=False)
    except dm.DemoFormatError as e:
        assert e.path == str(p)
    else:
        assert isinstance(d, dm.Demonstration)


def test_quaternion_renormalised_within_tolerance(tmp_path):
    text = GOOD.replace("0,0,0.3826834,0.9238795", "0,0,0.3828,0.9241")  # norm ~1.0003
    d = dm.read_csv(write(tmp_path, text))
    R = d.poses[0, 1, :3, :3]
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)


def test_resample_holds_visibility_and_never_interpolates_across_gaps():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    poses = np.tile(np.eye(4), (4, 1, 1, 1))
    poses[:, 0, 0, 3] = [0.0, 1.0, 5.0, 3.0]
    visible = np.array([[True], [True], [False], [True]])
    d = dm.Demonstration(("box",), [False], t, poses, visible).resample(4.0)
    assert len(d.t) == 13 and np.allclose(d.t[-1], 3.0)
    x = d.poses[:, 0, 0, 3]
    assert np.allclose(x[:5], [0, 0.25, 0.5, 0.75, 1.0])  # interpolated inside the span
    assert np.allclose(x[5:8], 1.0)  # held at the end of the span
    assert not d.visible[8:12].any()  # hidden from 2.0 on (hold-last)
    assert d.visible[12] and np.isclose(x[12], 3.0)


def test_resample_slerps_rotations():
    from scipy.spatial.transform import Rotation

    poses = np.tile(np.eye(4), (2, 1, 1, 1))
    poses[1, 0, :3, :3] = Rotation.from_rotvec([0, 0, 1.0]).as_matrix()
    d = dm.Demonstration(("a",), [False], [0.0, 1.0], poses, np.ones((2, 1), bool)).resample(2.0)
    assert np.allclose(Rotation.from_matrix(d.poses[1, 0, :3, :3]).as_rotvec(), [0, 0, 0.5])


def test_load_dir_and_errors(tmp_path):
    write(tmp_path, GOOD, "b.csv")
    dm.write_npz(dm.read_csv(tmp_path / "b.csv"), tmp_path / "a.npz")
    (tmp_path / "b.features.csv").write_text("object,f0\ntoast,1\nright_hand,1\n")
    demos = dm.load_dir(tmp_path)
    assert [Path(d.source).name for d in demos] == ["a.npz", "b.csv"]
    with pytest.raises(dm.DemoFormatError):
        dm.load_dir(tmp_path / "nothing")
    (tmp_path / "x.npz").write_bytes(b"not a zip")
    with pytest.raises(dm.DemoFormatError, match="x.npz"):
        dm.read_npz(tmp_path / "x.npz")


def test_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    p = write(tmp_path, GOOD)
    d = dm.read_csv(p)
    monkeypatch.setattr(dm, "csv_text", lambda demo, decimals=None: (_ for _ in ()).throw(RuntimeError("disk full")))
    with pytest.raises(RuntimeError):
        dm.write_csv(d, p)
    assert p.read_text() == GOOD
    assert [f.name for f in tmp_path.iterdir()] == ["d.csv"]


@pytest.mark.parametrize("tag", ["!!pairs", "!!omap"])
def test_events_given_as_pairs_or_omap_are_a_located_error(tmp_path, tag):
    from sparta_bt.demo import DemoFormatError, read_events

    p = tmp_path / "events.yaml"
    p.write_text(f"events: {tag}\n- a: 1\n")
    with pytest.raises(DemoFormatError, match=rf"{p}:1: expected a mapping"):
        read_events(p, ["a"], [True])
