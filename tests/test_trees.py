"""Behaviour trees: compilation, BT.CPP v4 XML round trips, located errors, edits that change a run."""

import json
import re
import xml.etree.ElementTree as ET

import pytest
from conftest import ROOT

from sparta_bt import learn
from sparta_bt.robot import load_robot
from sparta_bt.run import run_task
from sparta_bt.task import load_task
from sparta_bt.tree import xml as tx
from sparta_bt.tree.compile import compile_skeleton
from sparta_bt.tree.nodes import NODE_TYPES

TASK = load_task(ROOT / "tasks" / "stack.yaml")
ROBOT = load_robot(TASK.path.parent / TASK.robot["config"])
OBJECTS = {o.name for o in TASK.objects}


@pytest.fixture(scope="module")
def skeleton():
    return learn.create("sparta").fit(TASK.load_demos())


@pytest.fixture(scope="module")
def tree_text(skeleton):
    return compile_skeleton(skeleton, ROBOT, TASK.name)


def test_btcpp_v4_structure(tree_text):
    root = ET.fromstring(tree_text)
    assert root.tag == "root" and root.get("BTCPP_format") == "4" and root.get("main_tree_to_execute") == "stack"
    (bt,) = root.findall("BehaviorTree")
    assert bt.get("ID") == "stack"
    model = root.find("TreeNodesModel")
    declared = {el.get("ID"): {p.get("name") for p in el} for el in model}
    used = {el.tag for el in bt.iter()} - {"BehaviorTree", "Sequence", "RetryUntilSuccessful"}
    assert used <= set(declared) and set(declared) == set(NODE_TYPES)
    for name, cls in NODE_TYPES.items():
        assert declared[name] == set(cls.INPUT_PORTS)
    assert [el.get("name") for el in bt.iter("Grasp")] == [
        "Grasp green_block with right arm",
        "Grasp blue_block with right arm",
    ]


def test_round_trip_through_py_trees_is_exact(tmp_path, tree_text):
    p = tx.save(tree_text, tmp_path / "tree.xml")
    root = tx.load(p, OBJECTS)
    assert tx.to_xml(root, "stack") == tree_text


def edit(text, old, new, count=1):
    assert old in text, old
    return text.replace(old, new, count)


@pytest.mark.parametrize(
    "change,message",
    [
        (lambda t: edit(t, "<Grasp ", "<Grab "), "unknown node type <Grab>"),
        (lambda t: re.sub(r' arm="right"', "", t, count=1), "missing port 'arm'"),
        (lambda t: re.sub(r'mean="[^"]*"', 'mean="0 0 0.1"', t, count=1), "port 'mean': expected 6 finite numbers"),
        (lambda t: re.sub(r'sd="[^"]*"', 'sd="0.01 0.01 0.01 0.1 0.1 -0.1"', t, count=1), "must lie in 1e-06..1000"),
        (lambda t: edit(t, 'arm="right"', 'arm="middle"'), "expected right or left"),
        (lambda t: edit(t, 'reference="red_block"', 'reference="purple_block"'), "unknown object 'purple_block'"),
        (lambda t: edit(t, 'object="blue_block"', 'object="bleu_block"'), "unknown object 'bleu_block'"),
        (lambda t: edit(t, 'timeout="40"', 'colour="40"'), "unknown port 'colour'"),
        (lambda t: edit(t, "</Hold>", "</Hld>"), "malformed XML"),
    ],
)
def test_a_broken_edit_is_located(tmp_path, tree_text, change, message):
    broken = change(tree_text)
    # the line the error must name: the first line where the files differ
    line = next(k for k, (a, b) in enumerate(zip(tree_text.splitlines(), broken.splitlines()), 1) if a != b)
    p = tmp_path / "tree.xml"
    p.write_text(broken)
    with pytest.raises(tx.TreeFileError) as err:
        tx.load(p, OBJECTS)
    assert message in str(err.value)
    assert err.value.line in (line, line + 1), (err.value, line)  # expat reports a bad end tag where it ends
    assert str(err.value).startswith(f"{p}:")


def run(tmp_path, name, text, skeleton, seed=3):
    p = tx.save(text, tmp_path / f"{name}.xml")
    report = run_task(TASK, seed=seed, skeleton=skeleton, tree_file=p, out_dir=tmp_path / name)
    trace = [json.loads(x) for x in (tmp_path / name / "trace.jsonl").read_text().splitlines() if x]
    return report, trace


def grasp_order(trace):
    return [r["node"] for r in trace if r["type"] == "Grasp" and r["status"] == "RUNNING"]


@pytest.fixture(scope="module")
def baseline(tmp_path_factory, tree_text, skeleton):
    d = tmp_path_factory.mktemp("runs")
    return d, run(d, "as_compiled", tree_text, skeleton)


def test_the_compiled_tree_stacks_the_blocks(baseline):
    _, (report, trace) = baseline
    assert report.success, report
    assert all(report.predicates.values())
    assert grasp_order(trace) == ["Grasp green_block with right arm", "Grasp blue_block with right arm"]
    assert [s["status"] for s in report.steps] == ["success", "success"]
    assert set(report.to_dict()) >= {"task", "seed", "success", "predicates", "steps", "sim_time_s", "wall_time_s"}


def _blocks(text):
    start = text.index("      <RetryUntilSuccessful")
    end = text.index("    </Sequence>\n  </BehaviorTree>")
    body = text[start:end]
    parts = body.split("      <RetryUntilSuccessful")[1:]
    return text[:start], ["      <RetryUntilSuccessful" + p for p in parts], text[end:]


def test_swapping_two_steps_swaps_what_the_robot_does(baseline, tree_text, skeleton):
    d, _ = baseline
    head, (a, b), tail = _blocks(tree_text)
    report, trace = run(d, "swapped", head + b + a + tail, skeleton)
    assert grasp_order(trace)[0] == "Grasp blue_block with right arm"


def test_changing_a_goal_mean_moves_the_placement(baseline, tree_text, skeleton):
    d, (base_report, _) = baseline
    m = re.search(r'(<Place name="Place green_block[^>]*mean=")([^"]*)"', tree_text)
    mean = [float(v) for v in m.group(2).split()]
    mean[1] += 0.15  # 15 cm to the side of the red block
    edited = tree_text.replace(m.group(0), m.group(1) + " ".join(f"{v:.6g}" for v in mean) + '"')
    report, _ = run(d, "moved", edited, skeleton)
    assert base_report.predicates["on(green_block, red_block)"]
    assert not report.predicates["on(green_block, red_block)"]


def test_deleting_a_node_removes_its_step(baseline, tree_text, skeleton):
    d, _ = baseline
    head, (a, b), tail = _blocks(tree_text)
    report, trace = run(d, "deleted", head + a + tail, skeleton)
    assert grasp_order(trace) == ["Grasp green_block with right arm"]
    assert not report.predicates["on(blue_block, green_block)"]
    assert len(report.steps) == 1


def test_two_arms_run_an_unordered_group_at_once(tmp_path):
    """Demonstrations in either order -> an unordered group -> a Parallel -> both arms move together."""
    import json

    task = load_task(ROOT / "tasks" / "two_arms.yaml")
    result = run_task(task, seed=11, out_dir=tmp_path)
    assert result.success, result
    text = (tmp_path / "tree.xml").read_text()
    assert "<Parallel" in text
    rows = [json.loads(line) for line in (tmp_path / "trace.jsonl").read_text().splitlines()]

    def span(node):
        ts = [r["t"] for r in rows if r["node"] == node and r["status"] in ("RUNNING", "SUCCESS")]
        return min(ts), max(ts)

    left, right = span("Place green_block with left arm"), span("Place red_block with right arm")
    assert min(left[1], right[1]) - max(left[0], right[0]) > 1.0  # the two placements overlap in time


def test_port_types_read_and_write_the_text_of_a_file():
    from sparta_bt.tree import ports

    assert ports.POSE.parse("0 0 0.1, 0 0 1").tolist() == [0, 0, 0.1, 0, 0, 1]
    assert ports.POSE.format([0.1234567, 0, 0, 0, 0, 2]) == "0.123457 0 0 0 0 2"
    assert ports.SECONDS.format(40.0) == "40" and ports.SECONDS.parse("12.5") == 12.5
    assert ports.BOOL.parse("false") is False and ports.BOOL.format(True) == "true"
    for kind, text, message in [
        (ports.POSE, "1 2", "port 'mean': expected 6 finite numbers, got '1 2'"),
        (ports.SPREADS, "1 1 1 1 1 0", "port 'mean': standard deviations must lie in 1e-06..1000"),
        (ports.SECONDS, "nan", "port 'mean': expected seconds in 0.001..1e+06, got 'nan'"),
        (ports.ARM, "middle", "port 'mean': expected right or left, got 'middle'"),
    ]:
        with pytest.raises(ports.PortError, match=re.escape(message)):
            kind.parse(text, "port 'mean'")
    with pytest.raises(ports.PortError, match="memory 'maybe': expected true or false"):
        ports.BOOL.parse("maybe", "memory")
    from sparta_bt.tree import standard

    assert standard.ATTEMPTS.parse("3") == 3 and standard.ATTEMPTS.parse("-1") == -1
    with pytest.raises(ports.PortError, match=r"num_attempts: expected a whole number >= -1"):
        standard.ATTEMPTS.parse("-2", "num_attempts")


def test_the_model_declares_what_the_nodes_declare():
    model = tx.nodes_model()
    assert [el.attrs["ID"] for el in model.children] == list(NODE_TYPES)
    for el in model.children:
        assert [p.attrs["name"] for p in el.children] == list(NODE_TYPES[el.attrs["ID"]].INPUT_PORTS)
    assert tx.node_models()[0] == "  <TreeNodesModel>"


def test_a_skeleton_the_robot_cannot_do_is_a_located_error(skeleton):
    from sparta_bt.files import LocatedError
    from sparta_bt.tree.compile import CompileError

    class NoHands:
        demo_hands: dict = {}

    with pytest.raises(CompileError) as err:
        compile_skeleton(skeleton, NoHands(), "stack")
    assert isinstance(err.value, LocatedError) and err.value.path == "<skeleton>" and err.value.line is None
    assert err.value.reason.startswith("step 1: no robot arm stands in for")
    assert str(err.value) == f"<skeleton>: {err.value.reason}"


def _steps(skeleton, *picks, **changes):
    """The stack skeleton with its steps picked (1-based) and changed: a skeleton a learner could not make."""
    import dataclasses

    steps = [skeleton.steps[k - 1] for k in picks]
    for k, fields in changes.items():
        i = int(k.removeprefix("step"))
        steps[i - 1] = dataclasses.replace(steps[i - 1], **fields)
    return dataclasses.replace(skeleton, steps=tuple(steps), unordered=())


@pytest.mark.parametrize(
    "picks, changes, message",
    [
        ((2, 3, 4), {}, "step 1: puts down green_block, which no earlier step grasps"),
        ((1, 2, 3), {}, "step 3: grasps blue_block, which no later step puts down"),
        ((1, 3, 2, 4), {}, "step 2: the right arm still holds green_block from step 1; a grasp needs a free arm"),
        ((1, 2), {"step1": {"type": "merge"}}, "step 1: a hand joins the grasp of green_block, which no earlier step"),
        (
            (1, 2),
            {"step2": {"type": "split", "to": "right_hand"}},
            "step 2: right_hand lets go of green_block, which it",
        ),
        (
            (1, 2),
            {"step2": {"type": "merge", "to": "left_hand"}},
            "step 2: no goal of green_block relative to left_hand",
        ),
        ((1, 2), {"step2": {"objects": ("green_block", "blue_block")}}, "step 2: puts down green_block, blue_block at"),
        ((1, 2), {"step1": {"type": "waypoint"}}, "step 1: moves green_block, which no earlier step grasps"),
    ],
)
def test_the_compiler_refuses_what_it_cannot_execute(skeleton, picks, changes, message):
    from sparta_bt.tree.compile import CompileError

    with pytest.raises(CompileError, match=re.escape(message)):
        compile_skeleton(_steps(skeleton, *picks, **changes), ROBOT, "stack")


def test_goal_ports_read_and_write_terms_and_correlations():
    import numpy as np

    from sparta_bt.tree import ports

    terms = (("plate", np.r_[0.1, 0, 0.02, 0, 0, 1.0], np.full(6, 0.01), np.r_[0.5, np.zeros(14)]),)
    text = ports.TERMS.format(terms)
    assert text == "plate: 0.1 0 0.02 0 0 1 | 0.01 0.01 0.01 0.01 0.01 0.01 | 0.5" + " 0" * 14
    ((ref, mean, sd, corr),) = ports.TERMS.parse(text)
    assert ref == "plate" and np.allclose(mean, terms[0][1]) and np.allclose(corr, terms[0][3])
    assert ports.TERMS.parse("") == () and ports.TERMS.names(text + "; cup: 0 0 0 0 0 0 | 1 1 1 1 1 1") == [
        "plate",
        "cup",
    ]
    assert ports.CORRELATIONS.parse("").tolist() == [0.0] * 15
    for kind, text, message in [
        (
            ports.TERMS,
            "plate 0 0 0 0 0 0",
            "terms, term 1: expected 'reference: mean (6) | sd (6) | correlations (15)'",
        ),
        (ports.TERMS, "plate: 0 0 0 | 1 1 1 1 1 1", "terms, term 1, mean: expected 6 finite numbers"),
        (ports.TERMS, "a: 0 0 0 0 0 0 | 1 1 1 1 1 1; b: 0 0 0 0 0 0 | 1 1 1 1 1 -1", "terms, term 2, sd: standard dev"),
        (ports.CORRELATIONS, "0.9 0.9" + " 0" * 3 + " -0.9" + " 0" * 9, "positive-definite"),
        (ports.CORRELATIONS, "1" + " 0" * 14, "positive-definite"),
    ]:
        with pytest.raises(ports.PortError, match=re.escape(message)):
            kind.parse(text, "terms")


def test_every_term_of_the_learned_goal_reaches_the_qp(tmp_path):
    """The compiled tree carries each Place's whole goal (every world reference the step keeps, full
    covariances) and each Grasp's; the node builds from its ports the goal Goal.from_step gives, inverse
    terms included, and the QP's residuals have six rows for each of them."""
    import numpy as np

    from sparta_bt.control.likelihood import AttachedObject, Goal, residuals_and_jacobian
    from sparta_bt.control.qp import ControllerConfig, LikelihoodQP
    from sparta_bt.tree.nodes import Grasp, Place, node_goal

    toast = load_task(ROOT / "tasks" / "toast.yaml")
    skel = learn.create(toast.learner, **toast.learner_params).fit(toast.load_demos())
    path = tmp_path / "tree.xml"
    path.write_text(compile_skeleton(skel, load_robot(toast.robot_config), toast.name, whole_goal=True))
    root = tx.load(path, {o.name for o in toast.objects})
    hands = {"right_hand", "left_hand"}
    seen = 0
    for node in root.iterate():
        if not isinstance(node, (Grasp, Place)):
            continue
        step = skel.steps[int(node.port("step")) - 1]
        obj = node.port("object")
        if isinstance(node, Place):
            ref = node.port("reference")
            expected = Goal.from_step(step, obj, exclude=hands)
            assert len(expected.terms) == 2 * len(
                [g for g in step.goals if g.object == obj and g.reference not in hands]
            )
        else:
            ref = obj
            g = next(g for g in step.goals if g.object == obj and g.reference in hands)
            from sparta_bt.control.likelihood import Term

            expected = Goal([Term(obj, g.inv_mean, g.inv_cov)]).with_inverses()
        goal = node_goal(node, ref)
        assert [(t.reference, t.inverse) for t in goal.terms] == [(t.reference, t.inverse) for t in expected.terms]
        for t, e in zip(goal.terms, expected.terms):
            assert np.allclose(t.mean, e.mean, atol=1e-5)
            assert np.allclose(t.cov, e.cov, rtol=1e-4, atol=1e-5 * np.abs(e.cov).max())  # six digits in the file
        chain = ROBOT.chain(["torso_lift_joint", *ROBOT.groups["right_arm"]], "r_gripper_tool_frame")
        refs = {"world": np.eye(4), **{o.name: np.eye(4) for o in toast.objects}}
        for o, T in zip(toast.objects, np.linspace(0, 1, len(toast.objects))):
            refs[o.name] = np.eye(4)
            refs[o.name][:3, 3] = [0.6 + 0.1 * T, -0.2 + 0.3 * T, 0.75]
        r, J, _ = residuals_and_jacobian(goal, AttachedObject(chain), ROBOT.home_vector(chain.joints), refs)
        assert r.shape == (6 * len(goal.terms),) and J.shape == (6 * len(goal.terms), chain.n)
        qdot, _, _ = LikelihoodQP(chain, ControllerConfig()).tick(
            ROBOT.home_vector(chain.joints), goal, AttachedObject(chain), refs
        )
        assert qdot is not None
        seen += 1
    assert seen == 6


def test_two_hand_steps_compile_to_two_arm_nodes():
    """bimanual_box: the left grasps, the right joins (a Grasp under the left's Hold), both carry and the
    right lets go (a Split under the right's Hold), the left places. The handover (the right grasps, the
    left joins, the right lets go) has overlapping holds: the right's Hold ends where the left's begins."""
    from sparta_bt.demo import load_dir

    box = load_task(ROOT / "tasks" / "bimanual_box.yaml")
    skel = learn.create(box.learner, **box.learner_params).fit(box.load_demos())
    assert [s.type for s in skel.steps] == ["add", "merge", "split", "add"]
    root = ET.fromstring(compile_skeleton(skel, ROBOT, "box"))
    move = root.find(".//RetryUntilSuccessful/Sequence")
    assert [c.tag for c in move] == ["Grasp", "Hold"] and move[0].get("arm") == "left"
    inner = move[1].find("Sequence")
    assert [(c.tag, c.get("arm")) for c in inner] == [("Grasp", "right"), ("Hold", "right"), ("Place", "left")]
    split = inner[1].find("Split")
    assert split.get("arm") == "right" and split.get("with") == "left" and split.get("reference") == "board"

    demos = load_dir(ROOT / "tasks" / "stress" / "handover" / "demos")
    skel = learn.create("sparta").fit(demos)
    assert [(s.type, s.to) for s in skel.steps] == [
        ("add", "right_hand"),
        ("merge", "left_hand"),
        ("split", "right_hand"),
        ("add", "world"),
    ]
    move = ET.fromstring(compile_skeleton(skel, ROBOT, "handover")).find(".//RetryUntilSuccessful/Sequence")
    assert [(c.tag, c.get("arm")) for c in move] == [("Grasp", "right"), ("Hold", "right"), ("Hold", "left")]
    assert [c.tag for c in move[1].find("Sequence")] == ["Grasp", "Hold"]
    assert move[2].find("Place").get("arm") == "left"


def test_time_nodes_count_the_backends_time():
    """Delay, Timeout and Sleep measure the backend's (simulated) seconds, not the wall clock."""
    import py_trees
    from py_trees.common import Status

    class Clock:
        t = 0.0

        def time(self):
            return self.t

    class Context:
        backend = Clock()

    text = (
        '<root BTCPP_format="4" main_tree_to_execute="m"><BehaviorTree ID="m"><Sequence>'
        '<Delay delay_msec="500"><AlwaysSuccess name="after the delay"/></Delay>'
        '<Fallback><Timeout msec="300"><Sleep name="too long" msec="1000"/></Timeout>'
        '<Sleep name="short" msec="200"/></Fallback></Sequence></BehaviorTree></root>'
    )
    root = tx.loads(text)
    ctx = Context()
    for node in root.iterate():
        node.setup(context=ctx)
    statuses = []
    for k in range(40):
        ctx.backend.t = k * 0.05
        root.tick_once()
        statuses.append((round(ctx.backend.t, 2), root.status))
        if root.status != Status.RUNNING:
            break
    done = {tx.short_name(n.name): n.status for n in root.iterate()}
    # the delay ends at 0.5 s, the timeout at 0.5 + 0.3 s, the short sleep 0.2 s later
    assert statuses[-1] == (1.0, Status.SUCCESS) and all(s == Status.RUNNING for _, s in statuses[:-1])
    assert done["too long"] == Status.INVALID and done["short"] == Status.SUCCESS
    assert isinstance(root, py_trees.composites.Sequence)
