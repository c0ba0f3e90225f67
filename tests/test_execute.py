"""Executing what was learned: a Hold that senses a drop, a Place that checks where the object rests.

Each test injects the failure into a real simulated run (a backend wrapped around
``make_sim``) and reads what the tree did from the run's trace.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import ROOT

from sparta_bt import learn
from sparta_bt.robot import load_robot
from sparta_bt.run import read_motion, run_task
from sparta_bt.sim.backend import make_sim
from sparta_bt.task import load_task


def _skeleton(task):
    return learn.create(task.learner, **task.learner_params).fit(task.load_demos())


class Injecting:
    """A simulated backend that calls ``inject(sim)`` after every control period."""

    def __init__(self, sim, inject):
        self.sim, self.inject = sim, inject
        self.control_dt = sim.control_dt

    def __getattr__(self, name):
        return getattr(self.sim, name)

    def step(self):
        self.sim.step()
        self.inject(self.sim)


def _run(tmp_path, task_file, inject, seed):
    task = load_task(ROOT / "tasks" / task_file)
    sim = make_sim(task, load_robot(task.robot_config), seed=seed)
    try:
        report = run_task(task, skeleton=_skeleton(task), backend=Injecting(sim, inject), out_dir=tmp_path)
    finally:
        sim.close()
    trace = [json.loads(line) for line in (tmp_path / "trace.jsonl").read_text().splitlines()]
    return report, trace


def _statuses(trace, prefix):
    return [(r["status"], r["message"] or "") for r in trace if r.get("node", "").startswith(prefix)]


def test_a_drop_mid_carry_fails_the_hold_and_the_retry_recovers(tmp_path):
    """The held block turns heavy while it is carried: its weight six times what the grasp holds (at three times,
    the fingers' pyramid friction let it slide 8-10 mm, short of a slip, before it touched the table 5 cm below)."""
    state = {"done": False, "start": None}

    def heavier(sim):
        w = sim.world
        body = w.bodies["green_block"]
        z = w.object_pose("green_block")[2, 3]
        if state["start"] is None:
            state["start"] = z
        if not state["done"] and sim.holding("right") == "green_block" and z > state["start"] + 0.05:
            state["mass"] = w.p.getDynamicsInfo(body, -1, **w.kw)[0]
            _, g = w.gripper_of("right")
            w.p.changeDynamics(body, -1, mass=6 * g.holding_force / 9.81, **w.kw)
            state["done"] = True
        elif state["done"] and "mass" in state and sim.holding("right") is None:
            w.p.changeDynamics(body, -1, mass=state.pop("mass"), **w.kw)  # on the table, it is a block again

    report, trace = _run(tmp_path, "stack.yaml", heavier, seed=3)
    assert state["done"] and "mass" not in state, "the block was never made heavy, or never dropped"
    holds = _statuses(trace, "Hold green_block")
    assert any(s == "FAILURE" and m.endswith("Hold green_block in right arm: green_block dropped") for s, m in holds)
    grasps = [s for s, _ in _statuses(trace, "Grasp green_block")]
    assert grasps.count("SUCCESS") == 2  # grasped again by the Retry
    assert report.success, report.reason


def test_a_placement_that_misses_fails_place_and_the_retry_places_again(tmp_path):
    """Just after the first release the block is moved 12 cm aside: Place must see it and fail."""
    state = {"released": None, "moved": False}

    def nudge(sim):
        w = sim.world
        if state["released"] is None and not state["moved"] and sim.holding("right") is None:
            if "green_block" in state.get("held", ()):
                state["released"] = sim.time()
        if sim.holding("right") is not None:
            state["held"] = {sim.holding("right")}
        if state["released"] is not None and not state["moved"] and sim.time() > state["released"] + 0.1:
            T = w.object_pose("green_block")
            xyz = T[:3, 3] + np.array([0.0, -0.12, 0.0])
            xyz[2] = w.task.table["height"] + 0.03
            q = w.p.getBasePositionAndOrientation(w.bodies["green_block"], **w.kw)[1]
            w.p.resetBasePositionAndOrientation(w.bodies["green_block"], xyz.tolist(), q, **w.kw)
            state["moved"] = True

    report, trace = _run(tmp_path, "stack.yaml", nudge, seed=3)
    assert state["moved"]
    places = _statuses(trace, "Place green_block")
    fails = [m for s, m in places if s == "FAILURE"]
    assert len(fails) == 1 and "outside the goal's spread" in fails[0] and "green_block rests" in fails[0]
    assert [s for s, _ in places].count("SUCCESS") == 1  # placed again, after the Retry
    assert report.success, report.reason


def test_a_rider_that_falls_off_fails_the_hold(tmp_path):
    """The cup riding on the carried tray is knocked off it mid-carry."""
    state = {"knocked": False}

    def knock(sim):
        w = sim.world
        tray = w.object_pose("tray")
        if not state["knocked"] and sim.holding("right") == "tray" and tray[2, 3] > w.task.table["height"] + 0.08:
            xyz = tray[:3, 3] + np.array([0.0, 0.25, 0.0])
            q = w.p.getBasePositionAndOrientation(w.bodies["cup"], **w.kw)[1]
            w.p.resetBasePositionAndOrientation(w.bodies["cup"], xyz.tolist(), q, **w.kw)
            state["knocked"] = True

    report, trace = _run(tmp_path, "tray_carry.yaml", knock, seed=3)
    assert state["knocked"]
    holds = [m for s, m in _statuses(trace, "Hold tray") if s == "FAILURE"]
    assert holds and "cup fell off tray" in holds[0]
    assert not report.success


def test_a_grasp_approach_stops_where_pushing_on_would_tip_the_object(tmp_path):
    """set_table, seed 5004: the knife (1 cm thick) lies near the edge of the right arm's reach, and the learned
    grasp puts the hand frame lower than the PR2's fingertips can go: they land on the knife's top. An
    approach that pressed on rolled the knife about its long axis (15 degrees and more), its likelihood
    annealed outside the goal's spread and the grasp failed on all three tries. The approach ends where
    pushing on makes the likelihood worse by moving the knife, the goal admitting the pose there."""
    state = {"tilt": 0.0, "grasped": False}

    def watch(sim):
        if sim.holding("right") == "knife":
            state["grasped"] = True
        if not state["grasped"]:  # until the knife is first in the hand
            up = sim.world.object_pose("knife")[2, 2]
            state["tilt"] = max(state["tilt"], float(np.degrees(np.arccos(np.clip(up, -1.0, 1.0)))))

    report, trace = _run(tmp_path, "set_table.yaml", watch, seed=5004)
    grasps = [(s, m) for s, m in _statuses(trace, "Grasp knife") if s in ("SUCCESS", "FAILURE")]
    assert [s for s, _ in grasps] == ["SUCCESS"], grasps  # the first try
    assert state["tilt"] < 10.0, f"the approach tipped the knife by {state['tilt']:.1f} deg"
    assert report.success, report.reason


def test_a_grasp_approach_held_off_by_something_else_goes_on(tmp_path):
    """toast, seed 5015: as the hand comes down to the plate's rim the forearm meets the toast on the plate and
    the likelihood gets worse, but the plate stays where it was (1 mm, 0.2 degrees). The approach goes on to
    the rim; an approach that stopped at the first rise closed 3 mm above it, on nothing, and the next grasp
    lost the plate in the lift."""
    report, trace = _run(tmp_path, "toast.yaml", lambda sim: None, seed=5015)
    grasps = [s for s, _ in _statuses(trace, "Grasp plate") if s in ("SUCCESS", "FAILURE")]
    assert grasps == ["SUCCESS"], grasps
    assert report.success, report.reason


@pytest.mark.parametrize("task_file", ["toast.yaml", "tray_carry.yaml"])
def test_objects_grasped_together_ride_on_the_support(task_file):
    from sparta_bt.run import bind_to_scene
    from sparta_bt.tree.compile import compile_skeleton

    task = load_task(ROOT / "tasks" / task_file)
    text = compile_skeleton(bind_to_scene(_skeleton(task), task), load_robot(task.robot_config), task.name)
    riders = {
        h.split('object="')[1].split('"')[0]: h.split('riders="')[1].split('"')[0]
        for h in text.splitlines()
        if "<Hold " in h
    }
    expected = {"toast.yaml": {"toast": "", "plate": "toast"}, "tray_carry.yaml": {"tray": "cup"}}[task_file]
    assert riders == expected


def assert_motion_within_limits(motion, task):
    """Every command of the run, arm by arm and tick by tick, within the robot's velocity, acceleration and
    jerk limits, from one phase to the next as well; at rest wherever the commands pause."""
    robot = load_robot(task.robot_config)
    records = read_motion(motion)
    assert {r["mode"] for r in records} <= {"plan", "online", "hold"}  # smoothed, all of them
    by_arm: dict = {}
    for r in records:
        by_arm.setdefault(r["arm"], []).append(r)
    for arm, recs in by_arm.items():
        joints = recs[0]["joints"]
        v = robot.velocity_limits(joints) * np.array([robot.sim_velocity_scale.get(n, 1.0) for n in joints])
        a, j = robot.acceleration_limits(joints), robot.jerk_limits(joints)
        prev = None
        for r in sorted(recs, key=lambda r: r["t"]):
            dt = r["dt"]
            qd, qdd = np.array(r["qd"]), np.array(r["qdd"])
            where = f"{arm} arm, {r['node']}: {r['phase']} ({r['mode']}) at {r['t']} s"
            assert np.all(np.abs(qd) <= v * 1.001 + 1e-6), where
            assert np.all(np.abs(qdd) <= a * 1.001 + 1e-4), where
            assert np.all(np.abs(np.diff(qd, axis=0)) / dt <= a * 1.01 + 1e-3), where
            assert np.all(np.abs(np.diff(qdd, axis=0)) / dt <= j * 1.01 + 1e-2), where
            if prev is not None and abs(r["t"] - (prev["t"] + len(prev["q"]) * dt)) < dt / 2:  # the next tick
                assert np.all(np.abs(qd[0] - prev["qd"][-1]) / dt <= a * 1.01 + 1e-3), where
                assert np.all(np.abs(qdd[0] - np.array(prev["qdd"][-1])) / dt <= j * 1.01 + 1e-2), where
            elif prev is not None:  # the commands paused: only ever at rest
                assert np.max(np.abs(prev["qd"][-1])) < 0.02 and np.max(np.abs(qd[0])) < 0.05, where
            prev = r


def test_a_toast_run_keeps_to_the_limits_at_every_tick(tmp_path):
    """The compiled tree as it is (every Grasp and Place in the default ``online`` mode): every command of a
    whole toast run, from its ``motion.jsonl``, within the PR2's velocity, acceleration and jerk limits,
    each phase's mode in the trace."""
    from sparta_bt.run import learn_task
    from sparta_bt.tree.compile import compile_skeleton

    task = load_task(ROOT / "tasks" / "toast.yaml")
    skeleton = learn_task(task)
    text = compile_skeleton(skeleton, load_robot(task.robot_config), task.name)
    tree = tmp_path / "tree.xml"
    assert text.count('mode="online"') == 6  # three grasps, three placements
    tree.write_text(text)
    report = run_task(task, skeleton=skeleton, tree_file=tree, out_dir=tmp_path / "run", seed=5001)
    assert report.success, report.reason
    modes = {json.loads(line)["mode"] for line in (tmp_path / "run" / "motion.jsonl").read_text().splitlines()}
    assert modes == {"online", "hold"}
    assert_motion_within_limits(tmp_path / "run" / "motion.jsonl", task)


class Unmeasured(Injecting):
    """A simulated backend whose robot stops measuring the joints ``lost(t)`` names (failed encoders):
    they are absent from its joint state, as a robot side leaves them out."""

    def __init__(self, sim, lost):
        super().__init__(sim, lambda sim: None)
        self.lost = lost

    def joint_state(self):
        gone = self.lost(self.sim.time())
        return {n: v for n, v in self.sim.joint_state().items() if n not in gone}


def test_a_joint_the_run_does_not_use_may_go_unmeasured_and_one_it_does_halts_the_run_naming_it(tmp_path):
    """The left arm's encoders fail from the start of a toast run (a right-arm task): the run succeeds. The right
    elbow's fails 3 s in: the run halts there with one line that names the joint (it used to end in a KeyError)."""
    task = load_task(ROOT / "tasks" / "toast.yaml")
    skeleton = _skeleton(task)
    left = {n for n in ("l_shoulder_pan_joint", "l_elbow_flex_joint", "l_wrist_roll_joint")}
    for name, lost in (("left", lambda t: left), ("elbow", lambda t: {"r_elbow_flex_joint"} if t > 3.0 else set())):
        sim = make_sim(task, load_robot(task.robot_config), seed=0)
        try:
            report = run_task(task, skeleton=skeleton, backend=Unmeasured(sim, lost), out_dir=tmp_path / name)
        finally:
            sim.close()
        trace = [json.loads(line) for line in (tmp_path / name / "trace.jsonl").read_text().splitlines()]
        halted = [r for r in trace if r.get("event") == "halted"]
        if name == "left":
            assert report.success and not halted, report.reason
        else:
            message = "joint r_elbow_flex_joint is not measured: the robot reports no position for it"
            assert not report.success and report.reason == f"halted: {message}"
            assert [r["message"] for r in halted] == [message] and 3.0 < halted[0]["t"] < 3.1
            # the phase under way when the run halted wrote its commands too, up to the halt
            records = read_motion(tmp_path / name / "motion.jsonl")
            last = max(r["t"] + (len(r["q"]) - 1) * r["dt"] for r in records)
            assert halted[0]["t"] - 0.05 < last <= halted[0]["t"] + 1e-6, (last, halted[0]["t"])


def test_a_run_out_of_time_writes_the_motion_under_way_and_halts_its_nodes(tmp_path):
    """A toast run whose time limit ends it mid-task: the motion phase under way is in motion.jsonl up to the last
    tick, and the trace ends with the running nodes halted (INVALID), as BehaviorTree.CPP's haltTree leaves them."""
    task = load_task(ROOT / "tasks" / "toast.yaml")
    task.time_limit = 4.0
    report = run_task(task, skeleton=_skeleton(task), out_dir=tmp_path, seed=0)
    assert not report.success and report.reason == "time limit of 4 s reached" and report.tree_status == "running"
    records = read_motion(tmp_path / "motion.jsonl")
    last = max(r["t"] + (len(r["q"]) - 1) * r["dt"] for r in records)
    assert 3.9 < last <= report.sim_time_s + 1e-6, (last, report.sim_time_s)
    trace = [json.loads(line) for line in (tmp_path / "trace.jsonl").read_text().splitlines()]
    final: dict = {}
    for r in trace:
        final[r["node"]] = r["status"]
    assert "RUNNING" not in final.values(), final
