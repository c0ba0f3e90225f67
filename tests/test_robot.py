import pickle
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import ROOT, SHARED

from sparta_bt.control.likelihood import AttachedObject
from sparta_bt.robot import load_robot
from sparta_bt.robot.model import RobotConfigError
from sparta_bt.synthetic import pose

ROBOT = load_robot("pr2")
JOINTS = ["torso_lift_joint", *ROBOT.groups["right_arm"], *ROBOT.groups["left_arm"]]
ARM_LINKS = (
    ["r_gripper_tool_frame", "l_gripper_tool_frame"]
    + [ROBOT.joints[j].child for j in ROBOT.groups["right_arm"] + ROBOT.groups["left_arm"]]
    + ["r_gripper_palm_link", "l_gripper_palm_link"]
)
REFERENCE = SHARED / "reference" / "pr2" / "pr2.urdf"
FIXTURE = ROOT / "tests" / "fixtures" / "pr2_fk.npz"


def random_configs(n, seed=0):
    rng = np.random.default_rng(seed)
    lo, hi = ROBOT.limits(JOINTS, soft=False)
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    return rng.uniform(lo, hi, (n, len(JOINTS)))


def chain_for(link):
    side = "l" if link.startswith("l_") else "r"
    group = ROBOT.groups["left_arm" if side == "l" else "right_arm"]
    path = {j.name for j in ROBOT.path_to(link)}
    return ROBOT.chain(["torso_lift_joint", *[j for j in group if j in path]], link)


def ours(q, link):
    c = chain_for(link)
    return c.fk(np.array([q[JOINTS.index(j)] for j in c.joints]))


def poses_from_reference(Q) -> np.ndarray:
    """Poses ``(len(Q), len(ARM_LINKS), 4, 4)`` from the official URDF, through yourdfpy."""
    import yourdfpy

    ref = yourdfpy.URDF.load(
        str(REFERENCE), load_meshes=False, build_collision_scene_graph=False, load_collision_meshes=False
    )
    poses = np.zeros((len(Q), len(ARM_LINKS), 4, 4))
    for n, q in enumerate(Q):
        ref.update_cfg(dict(zip(JOINTS, q)))
        for k, link in enumerate(ARM_LINKS):
            poses[n, k] = ref.get_transform(link, "base_footprint")
    return poses


def reference_poses():
    if REFERENCE.exists():
        Q = random_configs(100)
        return Q, poses_from_reference(Q), "reference URDF"
    z = np.load(FIXTURE)
    assert list(z["joints"]) == JOINTS and list(z["links"]) == ARM_LINKS
    return z["q"], z["poses"], "stored fixture"


def test_forward_kinematics_matches_the_official_pr2():
    Q, poses, source = reference_poses()
    worst = 0.0
    for n, q in enumerate(Q):
        for k, link in enumerate(ARM_LINKS):
            worst = max(worst, np.abs(ours(q, link) - poses[n, k]).max())
    assert worst < 1e-9, (source, worst)


@pytest.mark.skipif(not REFERENCE.exists(), reason="official PR2 description not found")
def test_stored_fixture_is_current():
    z = np.load(FIXTURE)
    Q, poses, _ = reference_poses()
    assert np.allclose(z["q"], Q) and np.allclose(z["poses"], poses, atol=1e-12)


@pytest.mark.skipif(not REFERENCE.exists(), reason="official PR2 description not found")
def test_every_joint_keeps_the_official_figures():
    import yourdfpy

    ref = yourdfpy.URDF.load(
        str(REFERENCE), load_meshes=False, build_collision_scene_graph=False, load_collision_meshes=False
    )
    ours_urdf = yourdfpy.URDF.load(
        str(ROBOT.urdf_path), load_meshes=False, build_collision_scene_graph=False, load_collision_meshes=False
    )
    assert set(ref.joint_map) == set(ours_urdf.joint_map)
    for name, j in ref.joint_map.items():
        o = ours_urdf.joint_map[name]
        assert (o.type, o.parent, o.child) == (j.type, j.parent, j.child)
        assert np.allclose(np.eye(4) if o.origin is None else o.origin, np.eye(4) if j.origin is None else j.origin)
        if j.axis is not None:
            assert np.allclose(o.axis, j.axis)
        if j.limit is not None:
            for f in ("lower", "upper", "velocity", "effort"):
                assert getattr(o.limit, f) == getattr(j.limit, f), (name, f)
        assert (o.mimic is None) == (j.mimic is None)
        if j.mimic is not None:
            assert (o.mimic.joint, o.mimic.multiplier, o.mimic.offset) == (
                j.mimic.joint,
                j.mimic.multiplier,
                j.mimic.offset,
            )
    for name, link in ref.link_map.items():
        if link.inertial is not None:
            mine = ours_urdf.link_map[name].inertial
            assert np.isclose(mine.mass, link.inertial.mass) and np.allclose(mine.inertia, link.inertial.inertia)
    # collision geometry is primitive; what is drawn is the derived visual meshes, shipped beside the URDF
    text = ET.parse(ROBOT.urdf_path).getroot()
    assert not text.findall(".//collision//mesh")
    meshes = {m.get("filename") for m in text.findall(".//visual//mesh")}
    assert len(meshes) >= 15 and all((ROBOT.urdf_path.parent / m).is_file() for m in meshes)
    assert (ROBOT.urdf_path.parent / "meshes" / "LICENSE").read_text().count("BSD") >= 1


def test_jacobian_matches_pybullet():
    import pybullet as p

    cid = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(ROBOT.urdf_path), useFixedBase=True, physicsClientId=cid)
        info = [p.getJointInfo(body, i, physicsClientId=cid) for i in range(p.getNumJoints(body, physicsClientId=cid))]
        movable = [i for i, inf in enumerate(info) if inf[2] != p.JOINT_FIXED]
        name_of = {i: info[i][1].decode() for i in range(len(info))}
        link_index = {info[i][12].decode(): i for i in range(len(info))}
        rng = np.random.default_rng(3)
        for side, group in (("r", "right_arm"), ("l", "left_arm")):
            chain = ROBOT.chain(["torso_lift_joint", *ROBOT.groups[group]], f"{side}_gripper_tool_frame")
            for _ in range(10):
                q = chain.clip(ROBOT.home_vector(chain.joints) + rng.uniform(-0.7, 0.7, chain.n), soft=False)
                values = {**ROBOT.home, **dict(zip(chain.joints, q))}
                q_all = [values.get(name_of[i], 0.0) for i in movable]
                jt, jr = p.calculateJacobian(
                    body,
                    link_index[f"{side}_gripper_tool_frame"],
                    [0, 0, 0],
                    q_all,
                    [0.0] * len(movable),
                    [0.0] * len(movable),
                    physicsClientId=cid,
                )
                cols = [movable.index(next(i for i in movable if name_of[i] == j)) for j in chain.joints]
                Jp = np.vstack([np.array(jt)[:, cols], np.array(jr)[:, cols]])
                assert np.abs(chain.jacobian(q) - Jp).max() < 1e-6
    finally:
        p.disconnect(cid)


def test_limits_and_continuous_joints():
    c = ROBOT.chain("right_arm", "r_gripper_tool_frame")
    assert c.continuous.tolist() == [False, False, False, False, True, False, True]
    assert np.isinf(c.lower[4]) and np.isinf(c.upper[6])
    assert np.all(c.soft_lower[~c.continuous] > c.lower[~c.continuous])
    assert ROBOT.joints["torso_lift_joint"].velocity == pytest.approx(0.013)
    q = np.full(7, 100.0)
    assert np.all(np.isfinite(c.clip(q)[~c.continuous]))


def test_batch_fk_and_mimic_fingers():
    c = ROBOT.chain(["torso_lift_joint", *ROBOT.groups["right_arm"]], "r_gripper_tool_frame")
    Q = random_configs(5)[:, :8]
    assert np.allclose(c.fk_batch(Q), np.stack([c.fk(q) for q in Q]))
    g = ROBOT.grippers["right_gripper"]
    tip = ROBOT.chain([g.joint], "r_gripper_r_finger_tip_link", fixed={})
    a, b = tip.fk(np.array([0.0])), tip.fk(np.array([0.5]))
    assert not np.allclose(a, b)  # the right finger tip follows the left finger joint (mimic)


def test_bad_config_is_named(tmp_path):
    cfg = tmp_path / "r.yaml"
    cfg.write_text(f"urdf: {ROBOT.urdf_path}\ngroups:\n  arm: [no_such_joint]\n")
    with pytest.raises(RobotConfigError, match="groups.arm: unknown joint 'no_such_joint'"):
        load_robot(cfg)


def test_the_pinocchio_kinematics_are_the_numpy_chain_s():
    """With Pinocchio installed, chains run on it; FK and Jacobian equal the numpy chain's (the reference) to 1e-12,
    for the arms with and without the torso, a reversed joint order and a chain with a mimic (numpy only); so do
    the pose and Jacobians of an object held on the tip of a chain placed in the world."""
    pytest.importorskip("pinocchio")
    rng = np.random.default_rng(8)
    cases = [
        (["torso_lift_joint", *ROBOT.groups["right_arm"]], "r_gripper_tool_frame"),
        (list(ROBOT.groups["left_arm"]), "l_gripper_tool_frame"),
        (list(ROBOT.groups["right_arm"])[::-1], "r_gripper_tool_frame"),
        (["torso_lift_joint", *ROBOT.groups["right_arm"], "r_gripper_l_finger_joint"], "r_gripper_l_finger_tip_link"),
    ]
    for joints, tip in cases:
        fast, ref = ROBOT.chain(joints, tip), ROBOT.chain(joints, tip, engine="numpy")
        assert (fast.engine is not None) == (tip != "r_gripper_l_finger_tip_link")
        for _ in range(30):
            q = rng.uniform(-1.0, 1.0, len(joints))
            (T, J), (T0, J0) = fast.fk_jacobian(q), ref.fk_jacobian(q)
            assert np.allclose(T, T0, atol=1e-12) and np.allclose(J, J0, atol=1e-12)
            assert np.allclose(fast.fk(q), ref.fk(q), atol=1e-12)
        # an object held on the tip of a chain placed in the world: Pinocchio's placed model, numpy's products
        base, tool_T_o = (
            pose(rng.normal(size=3), rng.normal(size=3)),
            pose(rng.normal(size=3) * 0.1, rng.normal(size=3)),
        )
        on_fast, on_ref = AttachedObject(fast, base, tool_T_o), AttachedObject(ref, base, tool_T_o)
        for _ in range(10):
            q = rng.uniform(-1.0, 1.0, len(joints))
            for a, b in zip(on_fast.pose_and_jacobian(q, with_tool=True), on_ref.pose_and_jacobian(q, with_tool=True)):
                assert np.allclose(a, b, rtol=0, atol=1e-12)
            assert np.allclose(on_fast.pose(q), on_fast.pose_and_jacobian(q)[0], rtol=0, atol=1e-12)
        copied = pickle.loads(pickle.dumps(on_fast))  # a used object copies (to another process) with its placement
        q = rng.uniform(-1.0, 1.0, len(joints))
        for a, b in zip(copied.pose_and_jacobian(q, with_tool=True), on_ref.pose_and_jacobian(q, with_tool=True)):
            assert np.allclose(a, b, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="cannot run on Pinocchio"):
        ROBOT.chain(cases[-1][0], cases[-1][1], engine="pinocchio")
