"""The stress demonstration generator (sparta_bt.stress), its Script additions and the shipped sets."""

import filecmp
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from sparta_bt import stress
from sparta_bt.demo import Demonstration, load_dir, read_csv, write_csv
from sparta_bt.events import WORLD
from sparta_bt.features import similarity
from sparta_bt.synthetic import Script

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "tasks" / "stress"
SEEDS = {name: stress.BASE_SEED + 100 * i for i, name in enumerate(stress.SCENARIOS)}


@pytest.fixture(scope="module")
def sets():
    """Every scenario with its default switches, as shipped (8 demonstrations, the shipped seeds)."""
    return {name: f(SEEDS[name], 8) for name, f in stress.SCENARIOS.items()}


def static_objects(d, exclude=()):
    return [o for o, m in zip(d.names, d.manipulator) if not m and o not in exclude]


def max_jump(d, objects) -> float:
    """The largest position change between consecutive visible frames of any of ``objects``."""
    out = 0.0
    for o in objects:
        i = d.index(o)
        P = d.poses[d.visible[:, i], i, :3, 3]
        if len(P) > 1:
            out = max(out, float(np.linalg.norm(np.diff(P, axis=0), axis=1).max()))
    return out


def check_labels(d):
    """Labels in strict time order; every grasp released later; merges and splits in pairs; all let go at the end."""
    ts = [e.t for e in d.events]
    assert np.all(np.diff(ts) > 0) and d.t[0] <= ts[0] and ts[-1] <= d.t[-1]  # no two on one frame
    held: dict[str, set] = {}
    for e in d.events:
        if e.type == "add" and e.to != WORLD:
            for o in e.objects:
                assert not held.get(o), f"{o} grasped while held"
                held[o] = {e.to}
        elif e.type == "add":
            for o in e.objects:
                assert len(held.get(o, ())) == 1, f"{o} released while held by {held.get(o)}"
                held[o] = set()
        elif e.type == "merge":
            objs = [o for o, h in held.items() if len(h) == 1 and h <= e.manipulators]
            assert objs, "merge without an object held by one of the two hands"
            held[objs[0]] = set(e.manipulators)
        else:
            objs = [o for o, h in held.items() if h == set(e.manipulators)]
            assert objs, "split of hands that hold nothing together"
            held[objs[0]] = {next(iter(e.manipulators))}  # one of them keeps it
    assert not any(held.values()), f"still held at the end: {held}"


# --------------------------------------------------------------------------------------
# every scenario


@pytest.mark.parametrize("name", list(stress.SCENARIOS))
def test_scenario_builds_valid_labelled_demonstrations(sets, name, tmp_path):
    demos = sets[name]
    assert len(demos) == 8 and isinstance(demos, stress.StressDemos)
    assert sorted({d.rate for d in demos}) == pytest.approx([20, 30, 60], rel=1e-6)
    for k, d in enumerate(demos):
        assert isinstance(d, Demonstration) and d.events
        assert 6.0 <= d.duration <= 15.0
        assert set(d.manipulators) == set(stress.HANDS)
        assert 1 <= len(demos.info["takes"][k]["distractors"]) <= 3
        check_labels(d)
    d = demos[0]
    write_csv(d, tmp_path / "d.csv", decimals=stress.DECIMALS)
    back = read_csv(tmp_path / "d.csv")
    assert back.names == d.names and [e.to_dict() for e in back.events] == [e.to_dict() for e in d.events]
    assert np.allclose(back.poses[back.visible], d.poses[d.visible], atol=1e-4)  # 5 decimals


def test_demonstration_k_depends_on_seed_and_k_only():
    a, b = stress.interleaved(7300, 2), stress.interleaved(7300, 3)
    assert all(x.equals(y, atol=0) for x, y in zip(a, b))
    assert not stress.interleaved(7301, 1)[0].equals(a[0])


# --------------------------------------------------------------------------------------
# a. two hands


def test_two_hands_parallel_and_offset(sets):
    demos = sets["two_hands"]
    modes = [t["mode"] for t in demos.info["takes"]]
    assert modes.count("parallel") == 4 and modes.count("offset") == 4
    for d in demos:
        keys = [(next(iter(e.objects)), e.to) for e in d.events]
        assert sorted(keys) == sorted([("cup", "left_hand"), ("cup", WORLD), ("bowl", "right_hand"), ("bowl", WORLD)])
        assert {k[1] for k in keys[:2]} == {"left_hand", "right_hand"}  # both held at once
        assert d.events[0].t < d.events[1].t and d.events[2].t < d.events[3].t  # never on one frame
    # noiseless: in a parallel demonstration cup and bowl move by identical vectors
    clean = stress.two_hands(SEEDS["two_hands"], 8, noise=False)
    for d, mode in zip(clean, modes):
        dc = d.poses[:, d.index("cup"), :3, 3] - d.poses[0, d.index("cup"), :3, 3]
        db = d.poses[:, d.index("bowl"), :3, 3] - d.poses[0, d.index("bowl"), :3, 3]
        gap = np.abs(dc - db).max()
        assert (gap < 1e-9) if mode == "parallel" else (gap > 0.05)
    assert all(
        m == "offset"
        for m in (t["mode"] for t in stress.two_hands(SEEDS["two_hands"], 8, parallel=False).info["takes"])
    )


def test_idle_hands_drift_only_when_switched_on():
    seed = SEEDS["handover"]
    on, off = stress.handover(seed, 2, noise=False), stress.handover(seed, 2, noise=False, drift=False)
    for d_on, d_off in zip(on, off):
        first_grasp = d_on.events[0].t
        i = d_on.index("left_hand")
        before = d_on.t < first_grasp  # the left hand waits while the right picks the box
        P_on, P_off = d_on.poses[before, i, :3, 3], d_off.poses[before, i, :3, 3]
        assert np.ptp(P_off, axis=0).max() < 1e-12
        span = np.ptp(P_on, axis=0).max()
        assert 0.002 < span < 0.08
        speed = np.linalg.norm(np.diff(P_on, axis=0), axis=1).max() * d_on.rate
        assert speed < 1.3 * stress.DRIFT


# --------------------------------------------------------------------------------------
# b. glitches, dropouts, brush


def test_glitchy_switches_change_the_data(sets):
    seed, on = SEEDS["glitchy"], sets["glitchy"]
    no_glitch = stress.glitchy(seed, 8, glitches=False)
    jump_on = [max_jump(d, static_objects(d, ("block",))) for d in on]
    jump_off = [max_jump(d, static_objects(d, ("block",))) for d in no_glitch]
    # tracking noise of <= 3 mm alone stays below 2 cm between frames; glitches are 3-10 cm
    assert max(jump_off) < 0.02
    assert sum(j > 0.03 for j in jump_on) >= 4
    assert sum(t["glitches"] for t in on.info["takes"]) > 0.5 * sum(d.duration for d in on)
    # dropouts: short hidden spans, none without them
    assert all((~d.visible).any() for d in no_glitch)
    assert not any((~d.visible).any() for d in stress.glitchy(seed, 3, glitches=False, dropouts=False))
    for d in no_glitch:
        for i in range(d.n_objects):
            runs = np.diff(np.flatnonzero(np.diff(np.r_[1, d.visible[:, i].astype(int), 1]) != 0))[0::2]
            assert (runs <= 12).all()  # 2-6 frames, two may touch
    # the labels do not change with the defects
    assert all([e.to_dict() for e in a.events] == [e.to_dict() for e in b.events] for a, b in zip(on, no_glitch))


def test_brush_nudges_a_distractor_without_a_label():
    seed = SEEDS["glitchy"]
    clean = stress.glitchy(seed, 4, glitches=False, dropouts=False, noise=False)
    unbrushed = stress.glitchy(seed, 4, glitches=False, dropouts=False, noise=False, brush=False)
    hands = set()
    for d, t, d0 in zip(clean, clean.info["takes"], unbrushed):
        i = d.index(t["brushed"])
        moved = np.linalg.norm(d.poses[-1, i, :3, 3] - d.poses[0, i, :3, 3])
        assert 0.002 < moved < 0.01
        hand = d.poses[:, d.index(t["brush"]), :3, 3]
        assert np.linalg.norm(hand - d.poses[:, i, :3, 3], axis=1).min() < 0.07  # it passes close by
        assert all(t["brushed"] not in e.objects for e in d.events) and len(d.events) == 2
        i0 = d0.index(t["brushed"])
        assert np.ptp(d0.poses[:, i0, :3, 3], axis=0).max() < 1e-12
        hands.add(t["brush"])
    assert hands == {"left_hand", "right_hand"}


# --------------------------------------------------------------------------------------
# c. handover, d. interleaved


def test_handover_merges_and_splits(sets):
    for d in sets["handover"]:
        e = d.events
        assert [x.type for x in e] == ["add", "merge", "split", "add"]
        assert e[0].to == "right_hand" and e[3].to == WORLD and e[0].objects == e[3].objects == {"box"}
        assert e[1].manipulators == e[2].manipulators == {"left_hand", "right_hand"}
        assert e[1].t < e[2].t


def test_interleaved_orders_vary(sets):
    orders = [t["order"] for t in sets["interleaved"].info["takes"]]
    assert len(set(orders)) == 6  # all six, the set has 8
    overlapping = [
        o.split().index("Rf") > o.split().index("Gk") and o.split().index("Rk") > o.split().index("Gf") for o in orders
    ]
    assert any(overlapping) and not all(overlapping)
    assert {o.split()[0] for o in orders} == {"Gf", "Gk"}
    for d, o in zip(sets["interleaved"], orders):
        code = {
            ("fork", "left_hand"): "Gf",
            ("fork", WORLD): "Rf",
            ("knife", "right_hand"): "Gk",
            ("knife", WORLD): "Rk",
        }
        assert " ".join(code[(next(iter(e.objects)), e.to)] for e in d.events) == o
        assert min(np.diff([e.t for e in d.events])) >= 0.3
    plain = stress.interleaved(SEEDS["interleaved"], 3, interleave=False)
    assert {t["order"] for t in plain.info["takes"]} == {"Gf Rf Gk Rk"}


# --------------------------------------------------------------------------------------
# e. renamed, f. one failed


def test_renamed_names_differ_and_features_identify(sets):
    demos = sets["renamed"]
    ident = demos.info["features"]
    name_sets = [frozenset(n for n in d.names if n not in stress.HANDS) for d in demos]
    assert len(set(name_sets)) == len(demos)
    assert len({d.names for d in demos}) == len(demos)  # column order shuffled too
    for d, m in zip(demos, demos.info["names"]):
        assert {"left_hand", "right_hand"} <= set(d.names) and m["left_hand"] == "left_hand"
        assert {m[c] for c in ("cup_blue", "cup_red", "cup_green")} == {"cup_1", "cup_2", "cup_3"}
        assert d.events[0].objects == {m["cup_blue"]} and d.events[2].objects == {m["spoon"]}
        ids = list(m)
        F = np.array([ident[i] for i in ids])
        S = similarity(np.array([d.features[d.index(m[i])] for i in ids]), F)
        assert np.diag(S).min() > 0.97 and (S - 2 * np.eye(len(ids))).max() < 0.5
        # identity recovered from features alone, against every identity
        allF = np.array(list(ident.values()))
        rows, cols = linear_sum_assignment(-similarity(d.features, allF))
        assert {d.names[r]: list(ident)[c] for r, c in zip(rows, cols)} == {v: k for k, v in m.items()}
    plain = stress.renamed(SEEDS["renamed"], 2, rename=False, features=False)
    assert all("cup_blue" in d.names and d.features.shape[1] != stress.FEATURE_DIM for d in plain)
    assert plain.info["features"] is None


def test_one_failed_corrupts_exactly_one(sets):
    demos = sets["one_failed"]
    (k,) = demos.info["corrupted"]
    how = demos.info["corruption"]
    for j, d in enumerate(demos):
        assert len(d.events) == 4 and [next(iter(e.objects)) for e in d.events] == ["block", "block", "lid", "lid"]
        idx = [d.index("block"), d.index("lid")]
        hidden = 1 - d.visible[:, idx].mean()
        frozen = all(np.ptp(d.poses[:, i, :3, 3], axis=0).max() == 0 for i in idx)
        if j == k:
            assert (hidden > 0.5) if how == "hidden" else (frozen and hidden == 0)
        else:
            assert hidden == 0 and not frozen
    for how in ("hidden", "frozen"):
        d = stress.one_failed(SEEDS["one_failed"], 2, corrupted=1, corruption=how)[1]
        i = d.index("lid")
        assert (d.visible[:, i].mean() < 0.5) if how == "hidden" else (np.ptp(d.poses[:, i, :3, 3], axis=0).max() == 0)
    assert stress.one_failed(SEEDS["one_failed"], 2, corrupt=False).info["corrupted"] == []


# --------------------------------------------------------------------------------------
# the Script additions


def scene(**kw):
    s = Script(noise_pos=0.002, noise_rot=0.01, seed=5, **kw)
    s.add("cup", [0.5, 0.0, 0.8]).add("book", [0.45, 0.3, 0.78])
    return s.add_hand("left_hand", [0.3, 0.4, 1.0]).add_hand("right_hand", [0.3, -0.4, 1.0], [0, 0, 0.4])


def test_move_many_and_parallel_do_what_move_does_bit_for_bit():
    a = scene().move("right_hand", [0.5, 0, 0.85], 1.0, rotvec=[0, 0.2, 1.0]).grasp("right_hand", "cup")
    a.move("right_hand", [0.7, 0.1, 0.95], 1.3).release("right_hand")
    b = scene().move_many({"right_hand": ([0.5, 0, 0.85], [0, 0.2, 1.0])}, 1.0).grasp("right_hand", "cup")
    b.move_many({"right_hand": [0.7, 0.1, 0.95]}, 1.3).release("right_hand")
    c = scene().parallel(
        {
            "right_hand": [
                ("move", ([0.5, 0, 0.85], [0, 0.2, 1.0]), 1.0),
                ("grasp", "cup"),
                ("move", [0.7, 0.1, 0.95], 1.3),
                ("release",),
            ]
        }
    )
    da, db, dc = a.demonstration(), b.demonstration(), c.demonstration()
    assert np.array_equal(da.poses, db.poses) and np.array_equal(da.poses, dc.poses)
    assert [e.to_dict() for e in da.events] == [e.to_dict() for e in dc.events]
    # two hands at once, each carrying what it holds
    s = Script(seed=1)
    s.add("cup", [0.5, 0, 0.8]).add_hand("left_hand", [0.5, 0, 0.85]).add_hand("right_hand", [0.3, -0.4, 1.0])
    s.grasp("left_hand", "cup").move_many({"left_hand": [0.6, 0.2, 0.95], "right_hand": [0.4, -0.3, 0.9]}, 1.0)
    assert np.allclose(s.current["cup"][:3, 3], [0.6, 0.2, 0.9]) and np.allclose(
        s.current["right_hand"][:3, 3], [0.4, -0.3, 0.9]
    )


def test_defects_and_drift_leave_the_noise_draws_alone():
    base = scene().move("right_hand", [0.5, 0, 0.85], 2.0).wait(3.0)
    d0 = base.demonstration()
    g = scene(glitches=2.0, dropouts=2.0).move("right_hand", [0.5, 0, 0.85], 2.0).wait(3.0)
    d1 = g.demonstration()
    assert g.defects["glitches"] and g.defects["dropouts"]
    touched = np.zeros(d0.visible.shape, bool)
    for o, f, n, _ in g.defects["glitches"]:
        touched[f : f + n, d0.index(o)] = True
    same = d1.visible & ~touched
    assert np.array_equal(d1.poses[same], d0.poses[same]) and (~d1.visible).sum() > 0
    # drift moves the idle empty hand only; the commanded one and the objects are as before
    dr = scene(drift=0.03).move("right_hand", [0.5, 0, 0.85], 2.0).wait(3.0).demonstration()
    for o in ("cup", "book", "right_hand"):
        assert np.array_equal(dr.poses[:, dr.index(o)], d0.poses[:, d0.index(o)])
    assert not np.array_equal(dr.poses[:, dr.index("left_hand")], d0.poses[:, d0.index("left_hand")])
    # a hand that holds something does not drift
    h = Script(seed=2, drift=0.05)
    h.add("cup", [0.5, 0, 0.8]).add_hand("left_hand", [0.5, 0, 0.85]).add_hand("right_hand", [0.3, -0.4, 1.0])
    h.grasp("left_hand", "cup").move("right_hand", [0.4, -0.2, 0.9], 3.0)
    assert np.ptp([f["left_hand"][:3, 3] for f in h.frames], axis=0).max() == 0


def test_brush_rejects_a_held_object():
    s = scene()
    s.move("right_hand", [0.5, 0, 0.85], 1.0).grasp("right_hand", "cup")
    with pytest.raises(ValueError, match="held"):
        s.brush("left_hand", "cup", 1.0)


# --------------------------------------------------------------------------------------
# the shipped sets


def test_shipped_sets_load_and_equal_a_fresh_regeneration(sets, tmp_path):
    files = sorted(SHIPPED.glob("*.yaml"))
    assert [f.stem for f in files] == sorted(stress.SCENARIOS)
    for f in files:
        meta = stress.read_set(f)
        name = meta["generator"]["scenario"]
        assert meta["name"] == f"stress_{name}" and meta["demos"]["seed"] == SEEDS[name]
        shipped = load_dir(f.parent / meta["demos"]["dir"])
        assert len(shipped) == meta["demos"]["count"] == 8
        assert all(d.events for d in shipped)
        assert meta["generator"]["switches"] == {}  # the fixture's sets are the defaults
        fresh = stress.write_set(name, tmp_path, meta["demos"]["seed"], meta["demos"]["count"], demos=sets[name])
        assert filecmp.cmp(fresh, f, shallow=False), f"{f.name} differs from a regeneration"
        a, b = f.parent / name / "demos", tmp_path / name / "demos"
        assert sorted(p.name for p in a.iterdir()) == sorted(p.name for p in b.iterdir())
        match, mismatch, errors = filecmp.cmpfiles(a, b, [p.name for p in a.iterdir()], shallow=False)
        assert not mismatch and not errors, f"{name}: {mismatch or errors} differ from a regeneration"
        for d, g in zip(shipped, sets[name]):
            assert d.names == g.names and [e.to_dict() for e in d.events] == [e.to_dict() for e in g.events]
        steps = _flat(meta["reference"])
        known = set(stress.IDENTITIES) if name == "renamed" else set(shipped[0].names)
        assert all(set(s["objects"]) | set(s["reference"]) | {s["to"]} <= known | {WORLD} for s in steps)
        if name == "one_failed":
            assert meta["corrupted"] == [stress.demo_name(k) for k in sets[name].info["corrupted"]]
        if name == "renamed":
            assert set(meta["features"]) == set(stress.IDENTITIES)
            assert meta["names"]["demo_00.csv"] == sets[name].info["names"][0]


def _flat(reference):
    out = []
    for s in reference:
        if "unordered" in s:
            for g in s["unordered"]:
                out += _flat(g)
        else:
            out.append(s)
    return out
