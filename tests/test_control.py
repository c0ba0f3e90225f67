import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sparta_bt import geometry
from sparta_bt.control.likelihood import (
    AttachedObject,
    Goal,
    Term,
    residuals_and_jacobian,
    so3_left_jacobian_inv,
    so3_log,
)
from sparta_bt.control.qp import ControllerConfig, LikelihoodQP, solvers
from sparta_bt.control.skills import Skills, world_goal
from sparta_bt.control.smoothing import Tracker, retime
from sparta_bt.robot import load_robot
from sparta_bt.synthetic import pose

ROBOT = load_robot("pr2")
JOINTS = ["torso_lift_joint", *ROBOT.groups["right_arm"]]
CHAIN = ROBOT.chain(JOINTS, "r_gripper_tool_frame")
HOME = ROBOT.home_vector(JOINTS)
FAST_SIM = ControllerConfig(velocity_scale={"torso_lift_joint": 5.0})


def random_cov(rng, pos=(0.002, 0.02), rot=(1.0, 10.0)):
    R = Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
    s = np.r_[rng.uniform(*pos, 3), np.radians(rng.uniform(*rot, 3))]
    cov = np.zeros((6, 6))
    cov[:3, :3] = R @ np.diag(s[:3] ** 2) @ R.T
    cov[3:, 3:] = R @ np.diag(s[3:] ** 2) @ R.T
    return cov


def test_log_map_and_its_jacobian():
    rng = np.random.default_rng(0)
    for _ in range(50):
        phi = Rotation.random(random_state=int(rng.integers(1 << 31))).as_rotvec() * rng.uniform(0.01, 0.95)
        R = Rotation.from_rotvec(phi).as_matrix()
        assert np.allclose(so3_log(R), phi, atol=1e-10)
        d = rng.normal(size=3) * 1e-6
        moved = so3_log(Rotation.from_rotvec(d).as_matrix() @ R)  # a left perturbation
        assert np.allclose((moved - phi), so3_left_jacobian_inv(phi) @ d, atol=1e-10)


def test_likelihood_jacobian_against_finite_differences():
    rng = np.random.default_rng(1)
    obj = AttachedObject(
        CHAIN, base=pose([0.2, 0.05, 0], [0, 0, 0.3]), tool_T_o=pose([0.03, 0.01, -0.02], [0.2, -0.1, 0.3])
    )
    refs = {"a": pose([0.8, 0.1, 0.7], [0, 0, 1.0]), "b": pose([0.5, -0.3, 0.75], [0.3, 0.2, -2.0])}
    for _ in range(10):
        goal = Goal(
            [
                Term("a", rng.normal(size=6) * 0.5, random_cov(rng)),
                Term("b", rng.normal(size=6) * 0.5, random_cov(rng), inverse=True),
            ]
        )
        q = HOME + rng.normal(size=8) * 0.3
        r, J, To = residuals_and_jacobian(goal, obj, q, refs)
        assert np.allclose(r, goal.residuals(To, refs))
        eps = 1e-7
        Jn = np.stack(
            [
                (goal.residuals(obj.pose(q + e), refs) - goal.residuals(obj.pose(q - e), refs)) / (2 * eps)
                for e in np.eye(8) * eps
            ],
            axis=1,
        )
        assert np.abs(J - Jn).max() < 1e-5 * max(1.0, np.abs(J).max())
        assert np.isclose(goal.nll(To, refs), 0.5 * r @ r + goal.const)


def reachable_goals(n, seed=0):
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(CHAIN.soft_lower), CHAIN.soft_lower, -np.pi)
    hi = np.where(np.isfinite(CHAIN.soft_upper), CHAIN.soft_upper, np.pi)
    out = []
    while len(out) < n:
        q = rng.uniform(lo, hi)
        T = CHAIN.fk(q)
        if 0.3 < T[0, 3] < 0.8 and -0.6 < T[1, 3] < 0.3 and 0.75 < T[2, 3] < 1.3:  # the table workspace
            out.append(Goal([Term("base", geometry.to_6d(T), random_cov(rng))]))
    return out


def test_200_random_reachable_goals():
    ctl = LikelihoodQP(CHAIN, FAST_SIM)
    obj = AttachedObject(CHAIN)
    reached, dt = 0, FAST_SIM.dt
    for goal in reachable_goals(200):
        res = ctl.run(HOME, goal, obj, {"base": np.eye(4)})
        reached += res.success and res.pos_err <= 0.01 and res.rot_err <= np.radians(3)
        path = res.path
        assert np.all(path >= CHAIN.soft_lower - 1e-9) and np.all(path <= CHAIN.soft_upper + 1e-9)
        assert np.all(np.abs(np.diff(path, axis=0)) / dt <= ctl.v_max + 1e-9)
    assert reached / 200 >= 0.95, reached


def test_an_unreachable_goal_fails_with_a_reason_and_does_not_hang():
    ctl = LikelihoodQP(CHAIN, ControllerConfig(max_ticks=800))
    T = pose([2.5, -1.0, 1.0])
    res = ctl.run(HOME, world_goal(T), AttachedObject(CHAIN), {"world": np.eye(4)})
    assert not res.success and res.ticks <= 800
    assert "out of reach" in res.reason or "no convergence" in res.reason


def test_retimed_paths_and_tracking_respect_the_limits():
    ctl = LikelihoodQP(CHAIN, FAST_SIM)
    goal = reachable_goals(1, seed=5)[0]
    res = ctl.run(HOME, goal, AttachedObject(CHAIN), {"base": np.eye(4)})
    a_max = np.full(8, 1.5)
    traj = retime(res.path, ctl.v_max, a_max, dt=0.01)
    assert np.all(np.abs(traj.qd) <= ctl.v_max * 1.001 + 1e-9)
    assert np.all(np.abs(traj.qdd) <= a_max * 1.001 + 1e-9)
    assert np.allclose(traj.q[0], res.path[0], atol=1e-6) and np.allclose(traj.q[-1], res.path[-1], atol=1e-6)
    tr = Tracker(8, 0.01, ctl.v_max, a_max, np.full(8, 20.0))
    tr.reset(HOME)
    q = HOME
    prev_v = np.zeros(8)
    for _ in range(600):
        q, v, a = tr.update(res.path[-1])
        assert np.all(np.abs(v) <= ctl.v_max + 1e-6) and np.all(np.abs(a) <= a_max + 1e-6)
        prev_v = v
    assert np.allclose(q, res.path[-1], atol=1e-6) and np.allclose(prev_v, 0, atol=1e-9)


def test_approach_then_place_skills():
    ctl = LikelihoodQP(CHAIN, FAST_SIM)
    skills = Skills(ctl)
    tool = AttachedObject(CHAIN)
    grasp_T = CHAIN.fk(HOME + np.r_[0.05, 0.2, 0.1, -0.1, 0.2, 0.0, 0.1, 0.0])
    res = skills.approach(HOME, world_goal(grasp_T, np.eye(6) * 1e-5), tool, {})
    assert res.success and len(res.phases) == 2 and res.trajectory is not None
    q = res.path[-1]
    held = AttachedObject(CHAIN, tool_T_o=pose([0.05, 0, 0]))
    target = held.pose(q)
    target[:3, 3] += [0.0, 0.15, 0.0]
    res2 = skills.place(q, world_goal(target, np.eye(6) * 1e-5), held, {})
    assert res2.success and len(res2.phases) == 3
    assert np.linalg.norm(held.pose(res2.path[-1])[:3, 3] - target[:3, 3]) < 0.01
    lifted = max(held.pose(qq)[2, 3] for qq in res2.path[::10])
    assert lifted > target[2, 3] + 0.08
    assert skills.retreat(res2.path[-1], tool).success


def test_solver_choice():
    assert "piqp" in solvers() and "piqp-dense" in solvers()
    goal = reachable_goals(1, seed=9)[0]
    a = LikelihoodQP(CHAIN, ControllerConfig(solver="piqp")).tick(
        HOME, goal, AttachedObject(CHAIN), {"base": np.eye(4)}
    )[0]
    b = LikelihoodQP(CHAIN, ControllerConfig(solver="piqp-dense")).tick(
        HOME, goal, AttachedObject(CHAIN), {"base": np.eye(4)}
    )[0]
    assert np.allclose(a, b, atol=1e-6)
    with pytest.raises(ValueError, match="not installed"):
        LikelihoodQP(CHAIN, ControllerConfig(solver="no_such_solver"))


def test_online_mode_follows_a_moving_reference():
    from sparta_bt.control.skills import OnlineController

    ctl = LikelihoodQP(CHAIN, FAST_SIM)
    online = OnlineController(ctl, a_max=np.full(8, 1.5), j_max=np.full(8, 20.0))
    online.reset(HOME)
    box = CHAIN.fk(HOME + np.r_[0.0, 0.2, 0.1, -0.1, 0.2, 0.0, 0.1, 0.0])
    rel = np.eye(4)  # the tool should sit at the box's frame
    goal = Goal([Term("box", geometry.to_6d(rel), np.eye(6) * 1e-5)])
    tool = AttachedObject(CHAIN)
    prev_v = np.zeros(8)
    for k in range(1500):
        moving = box.copy()
        moving[1, 3] += 0.1 * min(k, 300) / 300  # the box slides 10 cm during the first 3 s
        q, v, annealed = online.tick(goal, tool, {"box": moving})
        assert np.all(np.abs(v) <= ctl.v_max + 1e-6)
        assert np.all(np.abs(v - prev_v) / ctl.cfg.dt <= 1.5 + 1e-6)  # acceleration-limited
        prev_v = v
        if annealed and k > 300:
            break
    assert np.linalg.norm(CHAIN.fk(q)[:3, 3] - moving[:3, 3]) < 0.01
