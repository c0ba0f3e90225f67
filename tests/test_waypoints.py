"""Waypoints while holding (beyond the paper's Add steps), the beads of a pour, and tasks that are not hollow."""

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import ROOT

from sparta_bt import learn, predicates
from sparta_bt.robot import load_robot
from sparta_bt.run import learn_task, run_task
from sparta_bt.skeleton import SkeletonFormatError, TaskSkeleton
from sparta_bt.stress import waypoint
from sparta_bt.task import TaskError, load_task
from sparta_bt.tree.compile import compile_skeleton

TASKS = sorted(p.name for p in (ROOT / "tasks").glob("*.yaml"))


def _kinds(skeleton):
    return [(s.type, s.to, s.goals[0].reference if s.type == "waypoint" else None) for s in skeleton.steps]


def test_pour_learns_grasp_waypoint_over_the_bowl_place():
    sk = learn_task(load_task(ROOT / "tasks" / "pour.yaml"))
    assert _kinds(sk) == [("add", "right_hand", None), ("waypoint", "right_hand", "bowl"), ("add", "world", None)]
    wp = sk.steps[1]
    tilt = np.degrees(np.linalg.norm(wp.goals[0].mean[3:]))
    assert wp.objects == ("cup",) and 80 < tilt < 130, tilt  # held tipped over the bowl
    assert 0.4 <= wp.dwell <= 1.5


@pytest.mark.parametrize("name", ["toast", "stack", "set_table", "tray_carry", "bimanual_box", "handover"])
def test_no_false_waypoints(name):
    sk = learn_task(load_task(ROOT / "tasks" / f"{name}.yaml"))
    assert "waypoint" not in [s.type for s in sk.steps]


def test_waypoints_recur_in_place_not_only_in_time():
    """The stress scenario: the cup held still tipped over the bowl is a waypoint relative to the bowl;
    held still upright at a different place in each demonstration, it is none."""
    for seed in (20, 21, 22):
        found = learn.create("sparta").fit(list(waypoint(seed, 8, recur=True)))
        assert [k for k in _kinds(found) if k[0] == "waypoint"] == [("waypoint", "right_hand", "bowl")], seed
        wandering = learn.create("sparta").fit(list(waypoint(seed, 8, recur=False)))
        assert [s.type for s in wandering.steps] == ["add", "add"], seed
    off = learn.create("sparta", waypoints=False).fit(list(waypoint(20, 8, recur=True)))
    assert [s.type for s in off.steps] == ["add", "add"]  # the paper's skeleton


def test_a_waypoint_step_round_trips_and_a_bad_dwell_is_located(tmp_path):
    sk = learn_task(load_task(ROOT / "tasks" / "pour.yaml"))
    sk.save(tmp_path / "sk.yaml")
    back = TaskSkeleton.load(tmp_path / "sk.yaml")
    assert back.steps[1].type == "waypoint" and back.steps[1].dwell == sk.steps[1].dwell
    text = (tmp_path / "sk.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace(f"dwell: {sk.steps[1].dwell}", "dwell: -1"))
    with pytest.raises(SkeletonFormatError, match=r"steps\[1\]\.dwell: expected seconds between 0 and 3600"):
        TaskSkeleton.load(bad)


def test_a_waypoint_compiles_to_a_move_to_under_the_hold():
    task = load_task(ROOT / "tasks" / "pour.yaml")
    text = compile_skeleton(learn_task(task), load_robot(task.robot_config), "pour")
    move = ET.fromstring(text).find(".//RetryUntilSuccessful/Sequence")
    assert [c.tag for c in move] == ["Grasp", "Hold"]
    inner = move[1].find("Sequence")
    assert [c.tag for c in inner] == ["MoveTo", "Place"]
    to = inner[0]
    assert to.get("reference") == "bowl" and float(to.get("dwell")) > 0.3 and to.get("arm") == "right"
    assert inner[1].get("reference") == "coaster"


def test_poured_counts_the_beads_inside_the_other_object():
    task = load_task(ROOT / "tasks" / "pour.yaml")
    pred = next(p for p in task.success if p.name == "poured")
    bowl = np.eye(4)
    bowl[:3, 3] = [0.8, 0.0, 0.72]
    poses = {o.name: np.eye(4) for o in task.objects} | {"bowl": bowl}

    def with_beads(n_in, n_out):
        beads = {}
        for k in range(n_in + n_out):
            T = np.eye(4)
            T[:3, 3] = bowl[:3, 3] + ([0.02, -0.03, 0.02] if k < n_in else [0.12, 0.0, 0.0])  # out: beside its wall
            beads[f"cup:bead{k}"] = T
        return poses | beads

    assert predicates.holds(pred, task, with_beads(8, 2))
    assert not predicates.holds(pred, task, with_beads(7, 3))
    assert predicates.explain(pred, task, with_beads(7, 3)) == "7 of cup's 10 beads are in bowl (at least 80% must be)"
    assert not predicates.holds(pred, task, poses)  # nobody tracks beads (a real robot)
    assert "no bead of cup is tracked" in predicates.explain(pred, task, poses)


def test_a_bad_contents_or_fraction_is_located(tmp_path):
    text = (ROOT / "tasks" / "pour.yaml").read_text().replace("../robots", str(ROOT / "robots"))
    for old, new, message in [
        ("poured(cup, bowl, 0.8)", "poured(cup, bowl, 1.5)", "poured(a, b, f): f must be a fraction"),
        ("count: 10,", "count: 2.5,", "field 'count': expected a whole number of beads"),
        ("count: 10,", "count: 10, colour: red,", "unknown field 'colour' in 'contents'"),
    ]:
        bad = tmp_path / "pour.yaml"
        bad.write_text(text.replace(old, new))
        with pytest.raises(TaskError, match=re.escape(message)) as err:
            load_task(bad)
        assert err.value.line is not None


@pytest.mark.parametrize("name", TASKS)
def test_no_shipped_task_is_hollow(name, tmp_path):
    """A task's success predicates are not all true in the initial scene of any of 10 seeds, and the task
    run with an empty tree is not achieved."""
    from sparta_bt.sim.backend import make_sim

    task = load_task(ROOT / "tasks" / name)
    robot = load_robot(task.robot_config)
    for seed in range(10):
        sim = make_sim(task, robot, seed=seed)
        try:
            held = predicates.evaluate(task, sim.object_poses())
        finally:
            sim.close()
        assert not all(held.values()), (seed, held)
    empty = tmp_path / "tree.xml"
    empty.write_text(
        '<root BTCPP_format="4" main_tree_to_execute="empty">'
        '<BehaviorTree ID="empty"><AlwaysSuccess name="nothing"/></BehaviorTree></root>'
    )
    report = run_task(task, tree_file=empty, out_dir=tmp_path / "run", seed=5000)
    assert report.tree_status == "success" and not report.success, report.reason


def test_the_robot_pours_the_beads_into_the_bowl(tmp_path):
    task = load_task(ROOT / "tasks" / "pour.yaml")
    report = run_task(task, out_dir=tmp_path, seed=5000)
    assert report.success, report.reason
    assert report.predicates == {"poured(cup, bowl, 0.8)": True, "on(cup, coaster)": True, "upright(cup)": True}
