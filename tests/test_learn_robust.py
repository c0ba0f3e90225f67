"""The learner on data it was not tuned on: each stress phenomenon, on seeds the shipped sets do not use.

The stress generator (``sparta_bt.stress``) switches each phenomenon on by itself; the
seeds here (20000 + ...) are not those of ``tasks/stress``, so nothing below can pass by
having been tuned to the shipped recordings.
"""

from pathlib import Path

import numpy as np
import pytest

from sparta_bt import learn, metrics, stress
from sparta_bt.evaluate import reference_names
from sparta_bt.events import Event
from sparta_bt.learn.clean import glitch_frames
from sparta_bt.learn.graphs import graph_events
from sparta_bt.skeleton import TaskSkeleton
from sparta_bt.synthetic import Script
from sparta_bt.task import load_any_task

ROOT = Path(__file__).resolve().parents[1]
SETS = ROOT / "tasks" / "stress"
SEED = 20000


def reference(name):
    return load_any_task(SETS / f"{name}.yaml")


@pytest.fixture(scope="module")
def sparta():
    return learn.create("sparta")


def segment_all(learner, demos, skip=()):
    out = []
    for k, d in enumerate(demos):
        if k in skip:
            continue
        gen = learner.segment(d)
        out.append((d, gen, metrics.eds(d.events, gen), metrics.sd(d.events, gen)))
    return out


def test_two_hands_moving_alike_never_merge(sparta):
    """Both hands carry at once (in half the demonstrations with identical motion), the idle hand drifts."""
    demos = stress.two_hands(SEED, 6)
    for d, gen, _, _ in segment_all(sparta, demos):
        assert not [e for e in gen if e.type in ("merge", "split")], (d.source, [str(e) for e in gen])
        grasps = {next(iter(e.objects)): e.to for e in gen if e.type == "add" and e.to != "world"}
        assert grasps == {"cup": "left_hand", "bowl": "right_hand"}, [str(e) for e in gen]  # the right hand each
        releases = [e for e in gen if e.type == "add" and e.to == "world"]
        assert sorted(len(e.objects) for e in releases) == [1, 1]  # two hands letting go: two Adds


def test_a_real_merge_still_merges(sparta):
    """A handover: the second hand takes the box while the first still holds it."""
    rows = segment_all(sparta, stress.handover(SEED + 1, 6))
    assert np.mean([r[2] for r in rows]) == 1.0, [[str(e) for e in r[1]] for r in rows if not r[2]]
    assert all(abs(r[3]) < 1e-9 for r in rows)


def test_glitches_dropouts_and_brushes_leave_a_plain_pick_and_place(sparta):
    demos = stress.glitchy(SEED + 2, 6)
    rows = segment_all(sparta, demos)
    assert [r[2] for r in rows] == [1] * len(rows), [[str(e) for e in r[1]] for r in rows]
    assert np.mean([r[3] for r in rows]) <= 0.1


def test_glitch_frames_are_found_and_motion_is_not_one():
    s = Script(rate=30, noise_pos=0.002, seed=5, glitches=1.0)
    s.add("block", [0.5, 0.0, 0.8]).add_hand("right_hand", [0.3, -0.3, 1.0])
    s.move("right_hand", [0.5, 0.0, 0.85], 0.5).grasp("right_hand", "block")
    s.move("right_hand", [0.9, 0.3, 1.1], 0.4)  # fast: about 1.5 m/s
    s.release("right_hand").move("right_hand", [0.3, -0.3, 1.0], 1.0).wait(3.0)
    d = s.demonstration()
    g = glitch_frames(d)
    injected = {(o, f + k) for o, f, n, size in s.defects["glitches"] for k in range(n)}
    assert injected, "the script injected no glitch"
    found = {(d.names[o], int(f)) for f, o in zip(*np.nonzero(g))}
    assert injected <= found  # every injected frame is hidden
    assert len(found - injected) <= 1  # and (almost) nothing else


def test_flicker_is_debounced():
    """A release and regrasp 2 frames apart is no event; a real release after a long hold is one."""
    d = Script(rate=30).add("o", [0, 0, 0]).add_hand("h", [0, 0, 0.1]).wait(4.0).demonstration(labels=False)

    class E:
        def __init__(self, i, j, a, b):
            self.i, self.j, self.start, self.end = i, j, a, b

    edges = [E(0, 1, 10, 50), E(0, 1, 53, 100)]
    _, raw = graph_events(d, edges)
    _, debounced = graph_events(d, edges, min_frames=8)
    assert len(raw) == 4 and [str(e).split(" @")[0] for e in debounced] == ["add(o -> h)", "add(o -> world)"]


def test_interleaved_steps_become_an_unordered_group(sparta):
    demos = stress.interleaved(SEED + 3, 8)
    sk = sparta.fit(demos)
    ref = reference("interleaved").reference
    assert metrics.structural_accuracy(sk, ref) == 1
    assert metrics.partial_order_recovered(sk, ref) == 1
    assert len(sk.unordered) == 1 and len(sk.unordered[0]) == 2
    chains = [{sk.steps[k].objects[0] for k in c} for c in sk.unordered[0]]
    assert sorted(map(sorted, chains)) == [["fork"], ["knife"]]
    again = TaskSkeleton.from_dict(__import__("yaml").safe_load(sk.to_yaml()))
    assert again.unordered == sk.unordered and again.report == sk.report


def test_structural_accuracy_of_partial_orders():
    from sparta_bt.skeleton import Step

    a, b = Step(("a",), "h"), Step(("a",), "world")
    c, d = Step(("c",), "h"), Step(("c",), "world")
    ref = [
        {
            "unordered": [
                [{"objects": ["a"], "to": "h"}, {"objects": ["a"], "to": "world"}],
                [{"objects": ["c"], "to": "h"}, {"objects": ["c"], "to": "world"}],
            ]
        }
    ]
    fixed = [
        {"objects": ["a"], "to": "h"},
        {"objects": ["a"], "to": "world"},
        {"objects": ["c"], "to": "h"},
        {"objects": ["c"], "to": "world"},
    ]

    def sk(steps, groups=()):
        return TaskSkeleton((), tuple(steps), unordered=groups)

    assert metrics.structural_accuracy(sk([a, c, b, d]), ref) == 1  # one interleaving, flat
    assert metrics.partial_order_recovered(sk([a, c, b, d]), ref) == 0  # ... but not every order
    grouped = sk([a, b, c, d], (((0, 1), (2, 3)),))
    assert metrics.structural_accuracy(grouped, ref) == metrics.partial_order_recovered(grouped, ref) == 1
    assert metrics.structural_accuracy(grouped, fixed) == 0  # freedom the task does not have
    assert metrics.structural_accuracy(sk([a, b, c, d]), fixed) == 1
    assert metrics.structural_accuracy(sk([b, a, c, d]), fixed) == 0


def test_one_failed_recording_is_set_aside_and_changes_nothing(sparta):
    demos = stress.one_failed(SEED + 4, 8)
    bad = demos.info["corrupted"][0]
    clean = [d for k, d in enumerate(demos) if k != bad]
    with_bad, without = sparta.fit(demos), sparta.fit(clean)
    assert [a["demo"] for a in with_bad.report["set_aside"]] == [f"demonstration {bad}"]
    assert "disagrees" in with_bad.report["set_aside"][0]["reason"]
    assert [s.describe() for s in with_bad.steps] == [s.describe() for s in without.steps]
    for s, t in zip(with_bad.steps, without.steps):
        for g, h in zip(s.goals, t.goals):
            np.testing.assert_allclose(g.mean, h.mean, atol=1e-9)
            np.testing.assert_allclose(g.cov, h.cov, atol=1e-9)
    assert metrics.structural_accuracy(with_bad, reference("one_failed").reference) == 1


def _three_placements(k: int, lost: bool) -> Script:
    """Block onto plate, cup onto coaster, bowl onto mat; with ``lost``, the block's marker is lost while carried."""
    r = np.random.default_rng(SEED + k)
    s = Script(rate=30, noise_pos=0.002, noise_rot=np.deg2rad(1.0), seed=SEED + k)
    for name, xyz in [("block", [0.5, -0.15, 0.77]), ("plate", [0.65, 0.1, 0.76]), ("cup", [0.45, 0.25, 0.8])]:
        s.add(name, np.add(xyz, [*r.uniform(-0.03, 0.03, 2), 0.0]))
    for name, xyz in [("coaster", [0.75, -0.2, 0.755]), ("bowl", [0.35, 0.0, 0.78]), ("mat", [0.85, 0.05, 0.752])]:
        s.add(name, np.add(xyz, [*r.uniform(-0.03, 0.03, 2), 0.0]))
    s.add_hand("right_hand", [0.3, -0.38, 1.0]).wait(0.5)
    for obj, ref, dz in [("block", "plate", 0.03), ("cup", "coaster", 0.045), ("bowl", "mat", 0.04)]:
        o, g = s.current[obj][:3, 3], s.current[ref][:3, 3] + [0, 0, dz]
        s.move("right_hand", o + [0, 0, 0.05], 1.0).wait(0.3).grasp("right_hand", obj).wait(0.1)
        s.move("right_hand", o + [0, 0, 0.15], 0.5).move("right_hand", g + [0, 0, 0.15], 1.2)
        s.move("right_hand", g + [0, 0, 0.05], 0.55).wait(0.2).release("right_hand").wait(0.15)
        s.move("right_hand", g + [0, 0, 0.13], 0.45)
    s.wait(0.5)
    if lost:
        s.hide("block", s.labels[0].t + 0.3, s.labels[1].t - 0.2)
    return s


def test_a_recording_that_missed_one_step_is_not_the_template(sparta):
    """Five recordings; in one the block's marker is lost while it is carried, so it has the fewest events
    (4 of 6). As the template (the paper's E^-, the fewest events) it dropped the block's two steps, which the
    other four show. The block ends on the plate in that recording too, so its segmentation missed the steps (not
    so a distractor that some recordings move and others leave: tasks/handover keeps its template)."""
    demos = [_three_placements(k, lost=k == 1).demonstration() for k in range(5)]
    assert [len(sparta.segment(d)) for d in demos] == [6, 4, 6, 6, 6]
    sk = sparta.fit(demos)
    assert [(s.objects, s.to) for s in sk.steps] == [
        (("block",), "right_hand"),
        (("block",), "world"),
        (("cup",), "right_hand"),
        (("cup",), "world"),
        (("bowl",), "right_hand"),
        (("bowl",), "world"),
    ]
    assert sk.report["template"] != "demonstration 1"
    goals = {g.reference: g for g in sk.steps[1].goals if g.object == "block"}
    assert "plate" in goals and abs(goals["plate"].mean[2] - 0.03) < 0.015, [g.reference for g in sk.steps[1].goals]


def test_more_demonstrations_never_make_the_skeleton_worse(sparta):
    for name in ("one_failed", "two_hands"):
        ref = reference(name).reference
        for seed in (SEED + 5, SEED + 15):
            demos = stress.SCENARIOS[name](seed, 8)
            by_n = [metrics.structural_accuracy(sparta.fit(demos[:n]), ref) for n in (3, 5, 8)]
            assert by_n == [1, 1, 1], (name, seed, by_n)


def test_renaming_every_object_changes_nothing_but_the_names(sparta):
    demos = stress.glitchy(SEED + 6, 6, glitches=False, dropouts=False)
    rng = np.random.default_rng(3)
    renamed, maps = [], []
    for d in demos:
        new = [n if m else f"obj_{rng.integers(1 << 30):08x}" for n, m in zip(d.names, d.manipulator)]
        renamed.append(d.renamed(new))  # features stay: they carry the identity
        maps.append(dict(zip(d.names, new)))
    a, b = sparta.fit(demos), sparta.fit(renamed)
    assert a.report["template"] == b.report["template"]
    k = int(a.report["template"].split()[-1])  # "demonstration K" (made in memory)
    back = b.renamed({v: n for n, v in maps[k].items()})
    assert [s.describe() for s in back.steps] == [s.describe() for s in a.steps]
    assert len(a.steps) == 2
    for s, t in zip(back.steps, a.steps):
        for g, h in zip(s.goals, t.goals):
            assert (g.object, g.reference) == (h.object, h.reference)
            np.testing.assert_allclose(g.mean, h.mean, atol=1e-9)


def test_identity_from_the_features_sidecar(sparta):
    """Cups named cup_1..cup_3 in shuffled order, other names random: the features decide."""
    t = reference("renamed")
    demos = stress.renamed(SEED + 7, 6)
    sk = sparta.fit(demos)
    names = reference_names(sk, t.features)
    assert metrics.structural_accuracy(sk, t.reference, names=names) == 1
    assert len({d.names for d in demos}) == len(demos)  # every demonstration names them otherwise


def test_run_time_binding_by_features():
    demos = stress.renamed(SEED + 8, 4)
    sk = learn.create("sparta").fit(demos)
    feats = reference("renamed").features
    scene = list(feats)
    bound = sk.bind(scene, np.array([feats[n] for n in scene]))
    k = int(sk.report["template"].split()[-1])  # the template's names are the skeleton's
    truth = {used: identity for identity, used in demos.info["names"][k].items()}
    assert bound == {o.name: truth[o.name] for o in sk.objects if o.role == "object"}
    with pytest.raises(Exception, match="no scene object"):
        sk.bind(["a"], np.zeros((1, 3)))
    with pytest.raises(Exception, match="no scene object is like"):  # nothing like them: refused, not guessed
        sk.bind(scene, -np.array([feats[n] for n in scene]))


def test_eval_scores_a_set_file(tmp_path):
    from sparta_bt.evaluate import DemoSet, model_rows

    t = reference("interleaved")
    ds = DemoSet(t.name, t.load_demos(), t.reference, {}, t.features)
    rows = model_rows(ds, "sparta", {}, sizes=[5, 8], repeats=2)
    assert rows["structural_accuracy_by_n"] == {5: 1.0, 8: 1.0}
    assert rows["partial_order_by_n"][8] == 1.0 and rows["set_aside_by_n"][8] == 0.0  # all six orders shown


def test_event_learner_params_come_from_the_signature():
    lrn = learn.create("merlo", window=30)
    assert lrn.get_params()["window"] == 30 and "alpha_A" in lrn.get_params()
    assert set(learn.hyperparameters("sparta")) == set(learn.create("sparta").get_params())
    with pytest.raises(ValueError, match="no hyperparameter"):
        learn.create("sparta").set_params(alpha_q=1)
    assert isinstance(learn.create("merlo"), learn.EventLearner)


def test_merge_event_api_unchanged():
    e = Event("merge", manipulators=frozenset(["a", "b"]))
    assert e.key() == ("merge", frozenset(["a", "b"]))


def test_a_skeleton_from_renamed_recordings_runs_on_the_scene_by_features():
    """The executive binds skeleton objects to the task's scene objects by their features."""
    from sparta_bt.run import bind_to_scene
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "stack.yaml")
    demos = task.load_demos()[:4]
    rng = np.random.default_rng(11)
    renamed = [
        d.renamed([n if m else f"thing_{rng.integers(1 << 20):05x}" for n, m in zip(d.names, d.manipulator)])
        for d in demos
    ]
    learned = learn.create("sparta").fit(renamed)
    assert not {o.name for o in learned.objects if o.role == "object"} & {o.name for o in task.objects}
    bound = bind_to_scene(learned, task)
    direct = learn.create("sparta").fit(demos)
    assert [s.describe() for s in bound.steps] == [s.describe() for s in direct.steps]


def test_an_unordered_group_on_two_arms_compiles_to_a_parallel(tmp_path):
    from sparta_bt.robot import load_robot
    from sparta_bt.tree import standard
    from sparta_bt.tree import xml as tree_xml
    from sparta_bt.tree.compile import compile_skeleton

    sk = learn.create("sparta").fit(stress.interleaved(SEED + 9, 6))
    text = compile_skeleton(sk, load_robot(ROOT / "robots" / "pr2" / "pr2.yaml"), "interleaved")
    assert '<Parallel name="Steps 1-4 at once" success_count="-1" failure_count="1">' in text
    path = tmp_path / "tree.xml"
    path.write_text(text)
    root = tree_xml.load(path)
    par = [n for n in root.iterate() if isinstance(n, standard.Parallel)]
    assert len(par) == 1 and par[0].port("success_count") == -1 and par[0].port("failure_count") == 1
    assert sorted(c.name.rsplit(".", 1)[-1].split(":")[0] for c in par[0].children) == ["Left arm", "Right arm"]
    assert tree_xml.to_xml(root, "interleaved") == text  # written back, byte for byte
    bad = text.replace('success_count="-1"', 'success_count="3"')  # two children
    path.write_text(bad)
    with pytest.raises(tree_xml.TreeFileError, match="success_count"):
        tree_xml.load(path)


def test_a_learned_group_admits_no_order_never_shown():
    """A, then B placed on A, always in that order; C sometimes first: C is free, B stays after A."""
    from sparta_bt.learn.extraction import partial_order
    from sparta_bt.skeleton import Step

    steps = [
        Step(("a",), "h"),
        Step(("a",), "world"),
        Step(("b",), "h"),
        Step(("b",), "world"),
        Step(("c",), "h"),
        Step(("c",), "world"),
    ]
    frames = [{0: 10, 1: 70}, {0: 20, 1: 80}, {0: 30, 1: 90}, {0: 40, 1: 100}, {0: 50, 1: 10}, {0: 60, 1: 20}]
    groups = partial_order(steps, frames)
    assert groups == (((0, 1, 2, 3), (4, 5)),)
    ref = [
        {
            "unordered": [
                [
                    {"objects": ["a"], "to": "h"},
                    {"objects": ["a"], "to": "world"},
                    {"objects": ["b"], "to": "h"},
                    {"objects": ["b"], "to": "world"},
                ],
                [{"objects": ["c"], "to": "h"}, {"objects": ["c"], "to": "world"}],
            ]
        }
    ]
    sk = TaskSkeleton((), tuple(steps), unordered=groups)
    assert metrics.structural_accuracy(sk, ref) == metrics.partial_order_recovered(sk, ref) == 1


def test_unordered_groups_are_checked_when_read():
    import yaml

    from sparta_bt.skeleton import SkeletonFormatError

    sk = learn.create("sparta").fit(stress.interleaved(SEED + 10, 5))
    d = yaml.safe_load(sk.to_yaml())
    for bad, why in (
        ([[[2, 1], [3, 4]]], "in order"),
        ([[[1, 3], [2, 5]]], "1..4"),
        ([[[1, 2]]], "two or more"),
        ([[[1, 3], [4]]], "consecutive"),
    ):
        d["unordered"] = bad
        with pytest.raises(SkeletonFormatError, match=why):
            TaskSkeleton.from_dict(d, "sk.yaml")
    with pytest.raises(ValueError, match="unordered group"):
        TaskSkeleton(sk.objects, sk.steps[:2], unordered=sk.unordered)


def test_structural_accuracy_does_not_list_orders():
    """Three chains of four steps (34,650 orders): decided on the precedence constraints at once."""
    import time

    from sparta_bt.skeleton import Step

    chains = [[Step((f"o{c}{k}",), "h") for k in range(4)] for c in range(3)]
    flat = [s for c in chains for s in c]
    sk = TaskSkeleton((), tuple(flat), unordered=((tuple(range(0, 4)), tuple(range(4, 8)), tuple(range(8, 12))),))
    ref = [{"unordered": [[{"objects": list(s.objects), "to": "h"} for s in c] for c in chains]}]
    t0 = time.perf_counter()
    assert metrics.structural_accuracy(sk, ref) == metrics.partial_order_recovered(sk, ref) == 1
    assert time.perf_counter() - t0 < 5.0


def test_chains_on_one_arm_run_in_a_sequence_and_parallel_ports_are_checked(tmp_path):
    from sparta_bt.robot import load_robot
    from sparta_bt.task import load_task
    from sparta_bt.tree import xml as tree_xml
    from sparta_bt.tree.compile import compile_skeleton

    task = load_task(ROOT / "tasks" / "set_table.yaml")
    sk = learn.create("sparta").fit(task.load_demos())
    assert sk.unordered
    text = compile_skeleton(sk, load_robot(ROOT / "robots" / "pr2" / "pr2.yaml"), "set_table")
    assert "in any order" in text and "<Parallel" not in text  # fork and knife share the right arm
    two = compile_skeleton(
        learn.create("sparta").fit(stress.interleaved(SEED + 11, 6)),
        load_robot(ROOT / "robots" / "pr2" / "pr2.yaml"),
        "interleaved",
    )
    for edit, why in (('failure_count="1"', 'failure_count="3"'), ('success_count="-1"', 'success_count="--1"')):
        path = tmp_path / "t.xml"
        path.write_text(two.replace(edit, why))
        with pytest.raises(tree_xml.TreeFileError, match=why.split("=")[0]):
            tree_xml.load(path)
