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
from sparta_bt.control.skills import world_goal
from sparta_bt.control.smoothing import Stream, retime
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


def test_retimed_paths_respect_velocity_acceleration_and_jerk_limits():
    ctl = LikelihoodQP(CHAIN, FAST_SIM)
    dt = 1 / 60
    for seed in (5, 6, 7):
        goal = reachable_goals(1, seed=seed)[0]
        res = ctl.run(HOME, goal, AttachedObject(CHAIN), {"base": np.eye(4)})
        a_max, j_max = np.full(8, 3.0), np.full(8, 100.0)
        traj = retime(res.path, ctl.v_max, a_max, dt=dt, j_max=j_max)
        assert np.all(np.abs(traj.qd) <= ctl.v_max * 1.001 + 1e-9)
        assert np.all(np.abs(traj.qdd) <= a_max * 1.001 + 1e-9)
        assert np.all(np.abs(np.diff(traj.qdd, axis=0)) / dt <= j_max * 1.01)
        assert np.allclose(traj.q[0], res.path[0], atol=1e-6) and np.allclose(traj.q[-1], res.path[-1], atol=1e-6)
        assert np.allclose(traj.qd[[0, -1]], 0.0, atol=1e-6)
        slow = retime(res.path, ctl.v_max, a_max, dt=dt, j_max=j_max, slowdown=lambda t: 2.0)
        assert slow.duration == pytest.approx(2.0 * traj.duration, rel=0.02)


def test_the_stream_keeps_to_its_limits_whatever_it_is_asked():
    rng = np.random.default_rng(3)
    v, a, j, dt = np.full(8, 1.0), np.full(8, 3.0), np.full(8, 100.0), 1 / 60
    s = Stream(8, dt, v, a, j)
    s.reset(HOME)
    prev = (s.q.copy(), s.qd.copy(), s.qdd.copy())
    for k in range(600):
        target = rng.normal(size=8) * 3.0 if k < 400 else np.zeros(8)  # wild targets, then a stop
        q, qd = s.track(target)
        assert np.all(np.abs(qd) <= v + 1e-9) and np.all(np.abs(s.qdd) <= a + 1e-9)
        assert np.all(np.abs(s.qdd - prev[2]) / dt <= j * (1 + 1e-6))
        assert np.allclose(q - prev[0], 0.5 * (qd + prev[1]) * dt, atol=1e-3)  # positions follow the velocities
        prev = (q.copy(), qd.copy(), s.qdd.copy())
    assert s.at_rest


def test_standing_still_is_always_within_the_bounds():
    ctl = LikelihoodQP(CHAIN, FAST_SIM, a_max=np.full(8, 3.0))
    for q in (CHAIN.soft_upper + 0.01, CHAIN.soft_lower - 0.01, HOME):
        q = np.where(np.isfinite(q), q, 0.0)
        lb, ub = ctl.bounds(q)
        assert np.all(lb <= 0.0) and np.all(ub >= 0.0)
    # near a limit, a joint may only move as fast as it can still stop before the limit
    q = HOME.copy()
    q[4] = CHAIN.soft_upper[4] - 0.01
    assert ctl.bounds(q)[1][4] == pytest.approx(np.sqrt(2 * 3.0 * 0.01))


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


class KinematicBackend:
    """A backend whose joints are exactly where they were commanded (for the skill runner alone)."""

    control_dt = 1 / 60

    def __init__(self, objects):
        self.q = dict(zip(JOINTS, HOME))
        self.objects, self.t, self.commands = objects, 0.0, 0

    def joint_state(self):
        return dict(self.q)

    def velocity_limits(self):
        return {n: np.inf for n in JOINTS}

    def object_poses(self):
        return {k: v.copy() for k, v in self.objects.items()}

    def base_pose(self):
        return np.eye(4)

    def command(self, names, positions=None, velocities=None):
        self.q.update(zip(names, positions))
        self.commands += 1

    def time(self):
        return self.t


@pytest.mark.parametrize("mode", ["plan", "online", "smooth", "direct"])
def test_a_skill_run_sends_nothing_once_a_joint_of_its_chain_is_not_measured(mode):
    """An elbow encoder fails 0.2 s into a planned (or online, smoothed, direct) motion: the next tick
    raises a BackendLost that names the joint and sends no command (a planned motion read no joints, and kept
    commanding the chain for the rest of its phase)."""
    from sparta_bt.backend import BackendLost
    from sparta_bt.control.skills import Arm, Phase, SkillRun

    box = CHAIN.fk(HOME + np.r_[0.0, 0.2, 0.1, -0.1, 0.2, 0.0, 0.1, 0.0])
    backend = KinematicBackend({"box": box})
    dt = backend.control_dt
    ctl = LikelihoodQP(CHAIN, ControllerConfig(dt=dt), a_max=np.full(8, 3.0))
    stream = Stream(8, dt, ctl.v_max, np.full(8, 3.0), np.full(8, 100.0))
    stream.reset(np.full(8, np.nan))
    arm = Arm("right", backend, ctl, stream, np.eye(4))
    T_above = box.copy()
    T_above[2, 3] += 0.3
    run = SkillRun(arm, [Phase("above", goal=lambda: world_goal(T_above), obj=arm.tool)], mode=mode, timeout=30.0)
    for _ in range(12):
        assert run.tick()[0] == "running"
        backend.t += dt
    assert backend.commands > 0
    lost = CHAIN.joints[3]
    del backend.q[lost]
    sent = backend.commands
    with pytest.raises(BackendLost, match=f"joint {lost} is not measured"):
        run.tick()
    assert backend.commands == sent


@pytest.mark.parametrize("mode", ["plan", "online", "smooth", "direct"])
def test_a_skill_run_moves_within_the_limits_in_every_mode(mode):
    from sparta_bt.control.skills import Arm, Phase, SkillRun

    box = CHAIN.fk(HOME + np.r_[0.0, 0.2, 0.1, -0.1, 0.2, 0.0, 0.1, 0.0])
    backend = KinematicBackend({"box": box})
    dt = backend.control_dt
    ctl = LikelihoodQP(CHAIN, ControllerConfig(dt=dt, velocity_scale={"torso_lift_joint": 5.0}), a_max=np.full(8, 3.0))
    stream = Stream(8, dt, ctl.v_max, np.full(8, 3.0), np.full(8, 100.0))
    stream.reset(np.full(8, np.nan))
    records = []
    arm = Arm("right", backend, ctl, stream, np.eye(4), log=records.append)
    tool = arm.tool()
    T_above = box.copy()
    T_above[2, 3] += 0.1
    phases = [
        Phase("above", goal=lambda: world_goal(T_above), obj=lambda: tool),  # plan by default
        Phase("wait", action=lambda: None, wait=0.2),
        Phase(
            "onto the box",
            goal=lambda: Goal([Term("box", np.zeros(6), np.eye(6) * 1e-5)]),
            obj=lambda: tool,
            via=False,
            mode="online",
        ),
    ]
    run = SkillRun(arm, phases, mode=mode, timeout=30.0, label="test")
    status = "running"
    while status == "running":
        status, message = run.tick()
        backend.t += dt
    assert status == "success", message
    assert np.linalg.norm(CHAIN.fk(arm.q())[:3, 3] - box[:3, 3]) < 0.01
    expected = {
        "plan": ["plan", "hold", "plan"],
        "online": ["online", "hold", "online"],
        "smooth": ["plan", "hold", "online"],
        "direct": ["direct", "direct"],  # a direct command stands still while an action waits: nothing to brake
    }
    assert [r["mode"] for r in records] == expected[mode]
    assert [r["phase"] for r in records] == (
        ["above", "onto the box"] if mode == "direct" else ["above", "wait", "onto the box"]
    )
    assert sum(len(r["q"]) for r in records) == backend.commands  # every command is in a record
    if mode == "direct":
        return  # a Gauss-Newton step every tick: no acceleration limit to check
    qd = np.vstack([r["qd"] for r in records])
    qdd = np.vstack([r["qdd"] for r in records])
    assert np.all(np.abs(qd) <= ctl.v_max * 1.001 + 1e-6) and np.all(np.abs(qdd) <= 3.0 * 1.001)
    for r in records:
        j = np.abs(np.diff(np.array(r["qdd"]), axis=0)) / dt
        assert np.all(j <= 100.0 * 1.02 + 1e-3)


def test_an_inverted_term_is_the_gaussian_of_the_inverse_pose():
    """To first order: against the Gaussian fitted to the inverted samples of a tight one."""
    from sparta_bt.skeleton import RelativePoseGoal

    rng = np.random.default_rng(4)
    for _ in range(5):
        mean = pose(rng.normal(size=3) * 0.3, rng.normal(size=3))
        cov = random_cov(rng, pos=(0.001, 0.004), rot=(0.5, 2.0))
        L = np.linalg.cholesky(cov)
        samples = np.array([mean @ geometry.from_6d(np.r_[0, 0, 0, 0, 0, 0]) for _ in range(1)])
        r = rng.normal(size=(4000, 6)) @ L.T
        samples = np.array(
            [
                np.block(
                    [
                        [mean[:3, :3] @ Rotation.from_rotvec(x[3:]).as_matrix(), (mean[:3, 3] + x[:3])[:, None]],
                        [np.zeros((1, 3)), np.ones((1, 1))],
                    ]
                )
                for x in r
            ]
        )
        fitted = RelativePoseGoal.fit("o", "l", samples, floor=(0.0, 0.0))
        inv = Term("l", fitted.mean, fitted.cov).inverted()
        assert inv.inverse and np.allclose(inv.mean, fitted.inv_mean, atol=1e-3)
        assert np.allclose(inv.cov, fitted.inv_cov, atol=0.05 * np.abs(fitted.inv_cov).max())


LEFT = ROBOT.chain(["torso_lift_joint", *ROBOT.groups["left_arm"]], "l_gripper_tool_frame")


def test_a_chain_union_is_its_chains_over_one_joint_vector():
    from sparta_bt.robot import ChainUnion

    both = ChainUnion([LEFT, CHAIN])
    assert both.n == 15 and both.joints[:8] == LEFT.joints and both.joints[8:] == CHAIN.joints[1:]
    rng = np.random.default_rng(2)
    q = ROBOT.home_vector(both.joints) + rng.normal(size=15) * 0.2
    for k, chain in enumerate((LEFT, CHAIN)):
        T, J = both.frame(k).fk_jacobian(q)
        assert np.allclose(T, chain.fk(q[both.index[k]]))
        eps = 1e-6  # the Jacobian against finite differences, over every joint of the union
        for j in range(15):
            dq = np.zeros(15)
            dq[j] = eps
            T2 = both.frame(k).fk(q + dq)
            assert np.allclose((T2[:3, 3] - T[:3, 3]) / eps, J[:3, j], atol=1e-4)
            assert np.allclose(so3_log(T2[:3, :3] @ T[:3, :3].T) / eps, J[3:, j], atol=1e-4)
        other = [c for c in range(15) if c not in both.index[k]]
        assert not J[:, other].any()  # a tool does not move with the other arm's joints
    assert both.velocity[0] == CHAIN.velocity[0] and both.soft_lower[8] == CHAIN.soft_lower[1]


class TwoHandBackend(KinematicBackend):
    """A kinematic backend for both arms whose ``box`` is welded to the left tool while the left gripper is closed."""

    def __init__(self, box_in_left, union):
        super().__init__({})
        self.union = union
        self.q = dict(zip(union.joints, ROBOT.home_vector(union.joints)))
        self.box_in_left = box_in_left
        self.opened: list = []

    def object_poses(self):
        q = np.array([self.q[n] for n in self.union.joints])
        return {"box": self.union.fk(q) @ self.box_in_left}

    def gripper(self, side, action):
        self.opened.append((side, action))

    def holding(self, side):
        return None if (side, "open") in self.opened else "box"


def test_two_arms_carry_an_object_rigid_between_their_tools():
    """The carry a Split runs: one QP over both arms and the torso moves the object to its goal while the
    leaving tool keeps its grasp on it; then that tool alone lets go and backs off."""
    from sparta_bt.control.skills import Arm, SkillRun, two_arm_carry_plan
    from sparta_bt.robot import ChainUnion

    union = ChainUnion([LEFT, CHAIN])
    box_in_left = geometry.from_6d(np.r_[0.08, 0.0, 0.0, 0.0, 0.0, 0.0])
    backend = TwoHandBackend(box_in_left, union)
    dt = backend.control_dt
    ctl = LikelihoodQP(union, ControllerConfig(dt=dt, velocity_scale={"torso_lift_joint": 5.0}), a_max=np.full(15, 3.0))
    stream = Stream(15, dt, ctl.v_max, np.full(15, 3.0), np.full(15, 100.0))
    stream.reset(np.full(15, np.nan))
    both = Arm("left+right", backend, ctl, stream, np.eye(4))
    leaving = Arm(
        "right",
        backend,
        LikelihoodQP(CHAIN),
        Stream(8, dt, ctl.v_max[:8], np.full(8, 3.0), np.full(8, 100.0)),
        np.eye(4),
    )

    def grip():  # where the right tool is on the box
        q = np.array([backend.q[n] for n in union.joints])
        return geometry.relative(union.fk(q) @ box_in_left, union.frame(1).fk(q))

    start_grip = grip()
    box0 = backend.object_poses()["box"]
    target = box0.copy()
    target[:3, 3] += [0.05, -0.06, 0.04]
    goal = Goal([Term("world", geometry.to_6d(target), np.diag([1e-6] * 3 + [1e-4] * 3))])
    run = SkillRun(both, two_arm_carry_plan(both, "box", "world", goal, leaving), timeout=30.0)
    status, worst = "running", 0.0
    while status == "running":
        status, message = run.tick()
        backend.t += dt
        if ("right", "open") not in backend.opened:
            d = geometry.relative(start_grip, grip())
            worst = max(worst, float(np.linalg.norm(d[:3, 3])))
    assert status == "success", message
    box = backend.object_poses()["box"]
    assert np.linalg.norm(box[:3, 3] - target[:3, 3]) < 0.01
    assert worst < 0.004  # the right hand stayed where it held the box, within 4 mm, all the way
    assert backend.opened == [("right", "open")]
    assert np.linalg.norm(geometry.relative(start_grip, grip())[:3, 3]) > 0.05  # then it backed off


def test_a_two_arm_step_anneals_on_its_goal_not_on_the_strain_between_the_tools():
    """The coupling that keeps the other tool on a held object steers the QP, but the tick's NLL (what a step
    anneals on) is the goal's alone: two arms moving a rigid object strain the coupling, and a lowering judged on
    that strain stopped centimetres short while it still moved towards its goal."""
    from sparta_bt.control.likelihood import HeldBetween
    from sparta_bt.robot import ChainUnion

    union = ChainUnion([LEFT, CHAIN])
    q = np.r_[HOME[0], ROBOT.home_vector(LEFT.joints)[1:], HOME[1:]]
    TA, TB = union.fk(q), union.frame(1).fk(q)
    strained = geometry.relative(TA, TB) @ pose([0.004, 0.0, 0.0], [0.0, 0.03, 0.0])  # 4 mm and 1.7 deg off
    held = HeldBetween(union, np.eye(4), geometry.from_6d(np.r_[0.08, 0, 0, 0, 0, 0]), 1, strained)
    refs = {"world": np.eye(4)}
    target = held.pose(q)
    target[:3, 3] += [0.05, -0.06, 0.04]
    goal = Goal([Term("world", geometry.to_6d(target), np.diag([1e-4] * 3 + [1e-3] * 3))])
    ctl = LikelihoodQP(union, ControllerConfig(velocity_scale={"torso_lift_joint": 5.0}))
    qdot, nll, To = ctl.tick(q, goal, held, refs)
    rc = held.coupling(q)[0]
    assert qdot is not None and np.linalg.norm(rc) > 30.0  # the coupling is strained, and steers the QP
    assert nll == pytest.approx(goal.nll(To, refs), rel=1e-12)


def test_an_object_the_robot_cannot_name_is_held_while_it_stays_where_the_grasp_had_it():
    """A real gripper senses a grip, not what it grips (``SOMETHING``): the executive names it when the hand closed
    at that object's grasp, and a Hold sees it dropped once the fingers slid more than SLIP on it, or opened."""
    import types

    from sparta_bt.backend import SOMETHING
    from sparta_bt.control import skills
    from sparta_bt.control.likelihood import Goal, Term

    q = CHAIN.clip(ROBOT.home_vector(CHAIN.joints))
    tool = CHAIN.fk(q)
    state = {"held": SOMETHING, "plate": tool @ geometry.from_6d([0.05, 0, 0, 0, 0, 0])}
    backend = types.SimpleNamespace(
        holding=lambda side: state["held"],
        object_poses=lambda: {"plate": state["plate"]},
        base_pose=lambda: np.eye(4),
        joint_state=lambda: dict(zip(CHAIN.joints, q)),
        gripper=lambda side, action: None,
    )
    arm = skills.Arm("right", backend, types.SimpleNamespace(chain=CHAIN), None, np.eye(4))
    at_grasp = Goal([Term("plate", geometry.to_6d(geometry.relative(state["plate"], tool)), np.eye(6) * 1e-4)])
    assert not skills.holds(arm, "right", "plate")  # something, but nothing was grasped: not named
    plan = skills.grasp_plan(arm, "plate", at_grasp)
    open_, check = plan[0].action, plan[-1].action
    far = state["plate"]
    state["plate"] = far @ geometry.from_6d([0.3, 0, 0, 0, 0, 0])  # closed on something, 30 cm from the plate's grasp
    assert "not grasped" in check()
    state["plate"] = far
    assert check() is None and skills.holds(arm, "right", "plate")  # at the plate's grasp: it is the plate
    assert not skills.holds(arm, "right", "toast")
    state["plate"] = far @ geometry.from_6d([0, 0, 0, 0, 0, 0.3])  # turned 17 deg about its centre, 5 cm away
    assert skills.holds(arm, "right", "plate")  # the fingers are still where they held it
    state["plate"] = far @ geometry.from_6d([0.0, 0.02, 0, 0, 0, 0])
    assert skills.holds(arm, "right", "plate")  # slid 2 cm: still in the hand
    state["plate"] = far @ geometry.from_6d([0.0, 0.04, 0, 0, 0, 0])
    assert not skills.holds(arm, "right", "plate")  # 4 cm from where the grasp had it: dropped
    state["plate"] = far
    open_()
    assert not skills.holds(arm, "right", "plate")  # opened: what it grasped is forgotten
    state["held"] = None
    assert "not grasped" in check()
