"""Task files, the PyBullet world and the scripted demonstrator."""

import numpy as np
import pytest
from conftest import ROOT

from sparta_bt.robot.ik import solve
from sparta_bt.task import TaskError, load_task

TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
NAMES = [p.stem for p in TASKS]


def test_the_shipped_tasks():
    assert set(NAMES) == {"toast", "stack", "set_table", "tray_carry", "bimanual_box", "handover", "pour", "two_arms"}


@pytest.mark.parametrize("path", TASKS, ids=NAMES)
def test_every_task_loads_and_its_demonstrations_agree_with_their_labels(path):
    task = load_task(path)
    demos = task.load_demos()
    assert 8 <= len(demos) <= 10
    for d in demos:
        assert d.events, d.source
        for k, ev in enumerate(d.events):
            if ev.type != "add" or ev.to == "world":
                continue
            # the next release of these objects, or a split of this hand from another, closes the grasp interval
            end = next(
                e.t
                for e in d.events[k + 1 :]
                if (e.type == "add" and e.objects == ev.objects and e.to == "world")
                or (e.type == "split" and ev.to in e.manipulators)
            )
            inside = (d.t > ev.t + 0.2) & (d.t < end - 0.2)
            h = d.index(ev.to)
            for name in ev.objects:
                o = d.index(name)
                ok = inside & d.visible[:, h] & d.visible[:, o]
                dist = np.linalg.norm(d.poses[ok, h, :3, 3] - d.poses[ok, o, :3, 3], axis=1)
                moved = np.linalg.norm(d.poses[ok, o, :3, 3] - d.poses[ok, o, :3, 3][0], axis=1).max()
                assert moved > 0.05, (d.source, str(ev))  # it really moved
                # ... with the hand (noise ~2 mm); an object riding on the grasped one may slide a little
                assert np.ptp(dist) < 0.05, (d.source, str(ev))


@pytest.mark.parametrize("name", NAMES)
def test_demonstrations_regenerate_bit_identically(tmp_path, name):
    from sparta_bt.sim.demonstrator import generate

    task = load_task(ROOT / "tasks" / f"{name}.yaml")
    (new,) = generate(task, 1, task.demos["seed"], tmp_path)
    shipped = task.demo_dir / "demo_00.csv"
    assert new.read_bytes() == shipped.read_bytes()
    assert (tmp_path / "demo_00.events.yaml").read_bytes() == (task.demo_dir / "demo_00.events.yaml").read_bytes()


def _top_grasp(task, obj, pose):
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("y", np.pi / 2).as_matrix()  # the tool's approach axis (+x) points down
    off = obj.grasp.get("offset", [0, 0, 0])
    T[:3, 3] = pose[:3, 3] + [off[0], off[1], obj.height + off[2] - 0.01]
    return T


@pytest.mark.parametrize("path", [p for p in TASKS if p.stem != "bimanual_box"], ids=lambda p: p.stem)
def test_the_pr2_reaches_every_grasp_over_the_randomisation_range(path):
    from sparta_bt.robot import load_robot

    task = load_task(path)
    robot = load_robot(task.path.parent / task.robot["config"])
    bx, by, byaw = task.robot["base"]
    base = np.eye(4)
    base[:2, 3] = bx, by
    grasped = {(s.get("grasp") or s.get("pick_place"), s.get("hand", "right_hand")) for s in _flat(task.script)}
    for name, hand in grasped:
        if name is None:
            continue
        arm = robot.arms[robot.demo_hands[hand]]
        chain = robot.chain(["torso_lift_joint", *robot.groups[arm.group]], arm.tool_frame)
        obj = task.object(name)
        for sx in (-1, 0, 1):
            for sy in (-1, 0, 1):
                pose = obj.pose.copy()
                pose[0, 3] += sx * obj.random.get("x", 0.0)
                pose[1, 3] += sy * obj.random.get("y", 0.0)
                target = np.linalg.inv(base) @ _top_grasp(task, obj, pose)
                q, ok, pe, re = solve(chain, target)
                assert ok, (task.name, name, sx, sy, pe, np.degrees(re))
                assert np.all(q >= chain.lower - 1e-9) and np.all(q <= chain.upper + 1e-9)


def _flat(script):
    for s in script:
        if "unordered" in s:
            for g in s["unordered"]:
                yield from _flat(g)
        else:
            yield s


@pytest.mark.parametrize(
    "edit,line,message",
    [
        ("  - on(toast, plat)", None, "unknown object 'plat'"),
        ("    size: [0.10, -0.03, 0.14]", None, "(all positive)"),
        ("    shape: blob", None, "unknown shape 'blob'"),
        ("  - below(toast, plate)", None, "unknown predicate 'below'"),
    ],
)
def test_task_errors_are_located(tmp_path, edit, line, message):
    robot_cfg = str(ROOT / "robots" / "pr2" / "pr2.yaml")
    src = (ROOT / "tasks" / "toast.yaml").read_text().replace("../robots/pr2/pr2.yaml", robot_cfg).splitlines()
    key = edit.strip().split(":")[0].split("(")[0]
    targets = {
        "- on": "  - on(toast, plate)",
        "size": "    size: [0.10, 0.03, 0.14]",
        "shape": "    shape: box",
        "- below": "  - on(toast, plate)",
    }
    old = targets[key]
    k = src.index(old)
    src[k] = edit
    p = tmp_path / "t.yaml"
    p.write_text("\n".join(src) + "\n")
    with pytest.raises(TaskError) as err:
        load_task(p)
    assert err.value.line == k + 1 and message in str(err.value)
    assert str(err.value).startswith(f"{p}:{k + 1}:")


def test_world_holds_the_arm_and_grasps_only_between_the_fingers():
    from sparta_bt.sim.world import World

    task = load_task(ROOT / "tasks" / "stack.yaml")
    with World(task) as w:
        q0, _ = w.joint_state()
        w.settle(1.0)
        q1, _ = w.joint_state()
        arm = [n for n in w.model.groups["right_arm"] + w.model.groups["left_arm"]]
        assert max(abs(q1[n] - q0[n]) for n in arm) < 0.01  # no sag under gravity
        assert w.close_gripper("right") is None  # nothing between the fingers: no attachment
        assert "right" not in w.attached
        w.open_gripper("right")
        w.settle(0.3)
        # put a block between the open fingers and close on it
        T = w.link_pose("r_gripper_tool_frame")
        body = w.bodies["green_block"]
        xyz, quat = __import__("sparta_bt.geometry", fromlist=["x"]).to_xyz_quat(T)
        w.p.resetBasePositionAndOrientation(body, xyz.tolist(), quat.tolist(), **w.kw)
        w.p.changeDynamics(body, -1, mass=0.0, **w.kw)  # keep it there while the fingers close
        assert w.between_fingers("right", margin=0.02) == "green_block"
        assert w.close_gripper("right", margin=0.02) == "green_block"
        assert w.open_gripper("right") == "green_block"


def test_render_image():
    from sparta_bt.sim.world import World

    with World(load_task(ROOT / "tasks" / "toast.yaml")) as w:
        img = w.render(w.camera(160, 120))
    assert img.shape == (120, 160, 3) and img.std() > 10


@pytest.mark.parametrize("name", ["toast", "stack", "set_table"])
def test_structural_accuracy_from_five_shipped_demonstrations(name):
    from sparta_bt import learn
    from sparta_bt.metrics import structural_accuracy

    task = load_task(ROOT / "tasks" / f"{name}.yaml")
    demos = task.load_demos()
    for start in (0, 3):
        sk = learn.create("sparta").fit(demos[start : start + 5])
        assert structural_accuracy(sk, task.reference) == 1, [s.describe() for s in sk.steps]


def test_a_false_predicate_says_what_was_measured():
    """The reason a run gives when its tree succeeded but the scene is not right: the numbers the predicate saw."""
    from sparta_bt import predicates

    task = load_task(ROOT / "tasks" / "stack.yaml")
    red = np.eye(4)
    green = np.eye(4)
    green[:3, 3] = [0.05, 0.0, 0.06]  # 5 cm off the red block's centre, resting on its top
    blue = green.copy()
    blue[2, 3] = 0.2  # 8 cm above the green block's top
    poses = {"red_block": red, "green_block": green, "blue_block": blue}
    (on_red, on_green) = task.success
    assert not predicates.holds(on_red, task, poses) and not predicates.holds(on_green, task, poses)
    assert predicates.explain(on_red, task, poses) == (
        "green_block's centre is 5.0 cm from red_block's (within 4.2); "
        "its bottom +0.0 cm from red_block's top (between red_block's base and +3.0)"
    )
    assert "its bottom +8.0 cm from green_block's top" in predicates.explain(on_green, task, poses)


def test_the_simulated_robot_has_the_driven_joints_only_and_its_frames_where_the_urdf_puts_them():
    """The simulation fixes the joints no skill drives and PyBullet merges fixed links; a merged frame (the tool
    frames), a kept link (the finger tips) and the base are where the model's kinematics puts them."""
    from sparta_bt.sim.world import World, driven_joints

    task = load_task(ROOT / "tasks" / "toast.yaml")
    rng = np.random.default_rng(5)
    with World(task) as w:
        assert set(w.movable_names) == driven_joints(w.model)
        assert {"torso_lift_joint", "r_wrist_roll_joint", "l_gripper_r_finger_tip_joint"} <= set(w.movable_names)
        assert not {"head_pan_joint", "fl_caster_rotation_joint"} & set(w.movable_names)
        assert np.allclose(w.base_pose[:3, 3], [*task.robot["base"][:2], 0.0], atol=1e-9)
        for side, group in (("r", "right_arm"), ("l", "left_arm")):
            fingers = [f"{side}_gripper_l_finger_joint", f"{side}_gripper_l_finger_tip_joint"]
            joints = ["torso_lift_joint", *w.model.groups[group], *fingers]
            q = w.model.home_vector(joints) + rng.uniform(-0.5, 0.5, len(joints))
            q[-2:] = [0.3, 0.3]
            w.reset_joints(dict(zip(joints, q)))
            for frame, n in (
                (f"{side}_gripper_tool_frame", 8),
                (f"{side}_gripper_palm_link", 8),
                (f"{side}_gripper_l_finger_tip_link", 10),
            ):
                T = w.base_pose @ w.model.chain(joints[:n], frame).fk(q[:n])
                assert np.allclose(w.link_pose(frame), T, atol=1e-6), frame


def test_the_robot_world_steps_as_its_physics_says_and_the_demonstrations_keep_theirs():
    """Rolling friction only on round objects (none on a box) in a robot's world; the demonstrations' world as the
    shipped demonstrations were recorded (rolling friction on every object)."""
    from sparta_bt.sim.physics import DEMONSTRATION, ROBOT, Physics
    from sparta_bt.sim.world import World

    toast = load_task(ROOT / "tasks" / "toast.yaml")
    with World(toast) as w:
        assert w.physics == ROBOT and w.dt == pytest.approx(1 / 240)
        info = {n: w.p.getDynamicsInfo(b, -1, **w.kw) for n, b in w.bodies.items()}
        rolling = {n: i[6] for n, i in info.items()}
        spinning = {n: i[7] for n, i in info.items()}
        assert all(v == 0.0 for v in rolling.values())  # no sphere in the scene
        assert spinning["toast"] == 0.0 and spinning["tray"] == 0.0  # boxes only
        assert spinning["plate"] == pytest.approx(0.001) and spinning["cup"] == pytest.approx(0.001)  # cylinders
    assert ROBOT.rolls(["box", "sphere"]) and not ROBOT.rolls(["cylinder"])
    with World(toast, with_robot=False, physics=DEMONSTRATION) as w:
        assert w.p.getDynamicsInfo(w.bodies["toast"], -1, **w.kw)[6:8] == pytest.approx((0.001, 0.001))
    # the objects are rigid bodies here, the hands (fixed to the world by a constraint) multibodies: a hand
    # still holds an object and carries it
    assert ROBOT.rigid_bodies and not DEMONSTRATION.rigid_bodies
    with World(toast, with_robot=False, hands=("right_hand",)) as w:
        start = w.object_pose("toast")
        w.teleport_hand("right_hand", start)
        w.hand_attach("right_hand", "toast")
        goal = start.copy()
        goal[:3, 3] += [0.0, 0.0, 0.2]
        w.move_hand("right_hand", goal)
        w.step(240)
        assert np.allclose(w.object_pose("toast")[:3, 3], goal[:3, 3], atol=0.01)
    with pytest.raises(ValueError, match="rolling_friction"):
        Physics(rolling_friction="boxes")
    with pytest.raises(ValueError, match="spinning_friction"):
        Physics(spinning_friction="boxes")
    with pytest.raises(ValueError, match="dt"):
        Physics(dt=0.0)
    with pytest.raises(ValueError, match="contact_breaking"):
        Physics(contact_breaking=0.0)


def test_each_world_steps_with_its_own_contact_distance():
    """PyBullet keeps the contact distance in one variable for the process: a robot's world and a
    demonstration's world stepped in turn each set theirs before stepping."""
    from unittest import mock

    import pybullet

    from sparta_bt.sim.physics import DEMONSTRATION, ROBOT
    from sparta_bt.sim.world import World

    toast = load_task(ROOT / "tasks" / "toast.yaml")
    with World(toast, arms={"right"}) as robot, World(toast, with_robot=False, physics=DEMONSTRATION) as demo:
        real = pybullet.setPhysicsEngineParameter
        for world, want in ((robot, ROBOT.contact_breaking), (demo, 0.02), (robot, 0.01)):
            with mock.patch.object(pybullet, "setPhysicsEngineParameter", wraps=real) as spy:
                world.step(4)
            assert spy.call_args_list == [mock.call(contactBreakingThreshold=want, physicsClientId=world.cid)]


def test_an_arm_the_tree_does_not_name_holds_its_home_pose_as_part_of_the_torso():
    """A run whose tree names the right arm only simulates that arm's joints; the left arm's links are where the
    model puts them at home (fixed there, not at the URDF's zero), and they still collide."""
    from sparta_bt.sim.world import World

    task = load_task(ROOT / "tasks" / "toast.yaml")
    with World(task) as every, World(task, arms={"right"}) as right:
        assert not any(n.startswith("l_") for n in right.movable_names)
        assert set(right.movable_names) == {n for n in every.movable_names if not n.startswith("l_")}
        for frame in ("l_gripper_tool_frame", "l_gripper_l_finger_tip_link", "l_elbow_flex_link"):
            assert np.allclose(right.link_pose(frame), every.link_pose(frame), atol=1e-9), frame
        left = right.frames["l_gripper_l_finger_tip_link"][0]
        assert right.p.getCollisionShapeData(right.robot, left, **right.kw)  # a merged link keeps its shape


def test_the_fingers_do_not_collide_with_what_they_hold():
    """While the grasp's weld holds an object, the fingers pass through it (their contacts would be a
    second grasp fighting the first); once it is dropped they collide with it again."""
    from sparta_bt import geometry
    from sparta_bt.sim.world import World

    task = load_task(ROOT / "tasks" / "toast.yaml")
    with World(task, arms={"right"}) as w:
        arm, g = w.gripper_of("right")
        fingers = {w.joint_index[j] for j in (g.joint, *g.mimics)}
        tip = w.link_pose(g.fingers[0])
        T = w.object_pose("toast")
        T[:3, 3] = tip[:3, 3]  # the toast through a fingertip
        xyz, q = geometry.to_xyz_quat(T)
        w.p.resetBasePositionAndOrientation(w.bodies["toast"], xyz.tolist(), q.tolist(), **w.kw)
        w.p.changeDynamics(w.bodies["toast"], -1, mass=0.0, **w.kw)  # it stays where it is put

        def touching():
            w.step()
            contacts = w.p.getContactPoints(w.robot, w.bodies["toast"], **w.kw)
            return {c[3] for c in contacts} & fingers

        assert touching()
        w.attach("right", arm.tool_frame, "toast")
        assert not touching()
        held = w.targets.copy()
        assert w.close_gripper("right") == "toast"  # closing again on what they hold: they stay where they are
        assert np.array_equal(w.targets, held)
        from sparta_bt.sim.backend import SimBackend

        SimBackend(w).gripper("right", "close")  # a close command (the bridge's, a node's) while holding: the same
        assert np.array_equal(w.targets, held)
        assert w.drop("right") == "toast"
        assert touching()


def test_the_arms_a_tree_names():
    from sparta_bt.tree.xml import arms_used

    def tree(*ports):
        nodes = "".join(f'<Grasp name="g{k}" object="toast" {p} mean="0 0 0 0 0 0"/>' for k, p in enumerate(ports))
        return f'<root BTCPP_format="4"><BehaviorTree ID="t"><Sequence>{nodes}</Sequence></BehaviorTree></root>'

    assert arms_used(tree('arm="right"')) == {"right"}
    assert arms_used(tree('arm="right"', 'arm="left"')) == {"right", "left"}
    assert arms_used(tree('arm="right"', 'arm="{which}"')) is None  # known only as the tree runs
    assert arms_used(tree()) == set()  # none named: a run then simulates every arm (prepare)
    split = '<root BTCPP_format="4"><BehaviorTree ID="t"><Split name="s" object="box" arm="left" with="right"/>'
    assert arms_used(split + "</BehaviorTree></root>") == {"left", "right"}


def test_a_joint_servo_answers_in_the_same_time_whatever_the_physics_step():
    """PyBullet's position gain is per step: the world scales it with the step, so a joint's step response over
    0.1 s is the same at 1/120 s and 1/240 s steps (with the gain fixed, the coarser step lags: 0.122 rad after 50 ms
    instead of 0.141)."""
    from sparta_bt.sim.physics import Physics
    from sparta_bt.sim.world import World

    task = load_task(ROOT / "tasks" / "toast.yaml")
    reached = {}
    for dt in (1 / 120, 1 / 240):
        with World(task, physics=Physics(dt=dt)) as w:
            q0 = w.joint_state()[0]["r_elbow_flex_joint"]
            w.set_joint_targets({"r_elbow_flex_joint": q0 + 0.2})
            trail = []
            for _ in range(round(0.1 / dt)):
                w.step()
                trail.append(w.joint_state()[0]["r_elbow_flex_joint"] - q0)
            reached[dt] = trail[round(0.05 / dt) - 1], trail[-1]
    (early_120, end_120), (early_240, end_240) = reached[1 / 120], reached[1 / 240]
    assert end_120 == pytest.approx(0.2, abs=0.02) and end_240 == pytest.approx(0.2, abs=0.02)
    assert early_120 == pytest.approx(early_240, abs=0.01)  # after 50 ms: the same part of the step, in time
