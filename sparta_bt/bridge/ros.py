"""The robot-side adapter for a physical PR2 through ROS 1 (rospy is imported only here).

Joint states come in on ``joint_states``; arm and torso commands go out as one-point
``trajectory_msgs/JointTrajectory`` messages to the PR2's arm controllers and its torso
controller; gripper commands as ``pr2_controllers_msgs/Pr2GripperCommand``; object poses
come from a marker tracker as ``geometry_msgs/PoseStamped`` whose ``header.frame_id`` names
the object (a pose older than ``stale_s`` is reported as not valid).

Holding is sensed from the gripper: after a close, an arm holds something while its
gripper joint (``r_gripper_joint``: the gap between the fingers, m) stays open more than
:data:`MIN_GAP` and pushes with more than :data:`MIN_EFFORT`; what it holds is the tracked
object nearest its tool frame (within :data:`REACH`). Fingers closed on nothing, or an
object that slipped out, read as holding nothing. Topic names are configurable. Tested against a fake
rospy (``tests/test_bridge.py``); see docs/bridge.md for what has and has not been tried on
hardware.
"""

from __future__ import annotations

import time

import numpy as np

TOPICS = {
    "joint_states": "/joint_states",
    "objects": "/sparta_bt/object_poses",
    "arms": {"right": "/r_arm_controller/command", "left": "/l_arm_controller/command"},
    "torso": "/torso_controller/command",
    "grippers": {"right": "/r_gripper_controller/command", "left": "/l_gripper_controller/command"},
}
GAP_JOINTS = {"right": "r_gripper_joint", "left": "l_gripper_joint"}  # the gap between the fingers, m
MIN_GAP = 0.003  # m: fingers closer than this hold nothing
MIN_EFFORT = 5.0  # N: a gripper that pushes less than this has nothing to push against
REACH = 0.10  # m from the tool frame within which a tracked object can be the one held


class RosAdapter:
    """The server's robot for a physical PR2 through ROS 1: the torso and both arms' joints, within their soft limits.

    Subscribes to joint states and object poses, publishes arm trajectories and gripper commands (topics:
    :data:`TOPICS`, overridden by ``topics``); ``rate`` Hz is the control rate, ``stale_s`` seconds how old an object
    pose may be and still count as seen.
    """

    def __init__(
        self,
        robot,
        topics: dict | None = None,
        rate: float = 50.0,
        stale_s: float = 0.5,
        node: str = "sparta_bt_bridge",
    ):
        import rospy
        from geometry_msgs.msg import PoseStamped
        from pr2_controllers_msgs.msg import Pr2GripperCommand
        from sensor_msgs.msg import JointState
        from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

        self.rospy, self.JointTrajectory, self.Point, self.Gripper = (
            rospy,
            JointTrajectory,
            JointTrajectoryPoint,
            Pr2GripperCommand,
        )
        self.robot = robot
        self.topics = {**TOPICS, **(topics or {})}
        self.dt = 1.0 / rate
        self.stale_s = stale_s
        self.arm_joints = {side: list(robot.groups[arm.group]) for side, arm in robot.arms.items()}
        self.names = ["torso_lift_joint"] + [n for side in self.arm_joints for n in self.arm_joints[side]]
        self.lower, self.upper = robot.limits(self.names, soft=True)
        self.velocity = robot.velocity_limits(self.names)
        self.q = {n: 0.0 for n in self.names}
        self.qd = {n: 0.0 for n in self.names}
        self.poses: dict[str, tuple[np.ndarray, float]] = {}
        self.closed = {side: False for side in robot.arms}  # the last gripper command was close
        self.gap: dict[str, tuple[float, float]] = {}  # side -> (finger gap m, effort N) from joint states
        self.chains = {
            side: robot.chain(["torso_lift_joint", *robot.groups[arm.group]], arm.tool_frame)
            for side, arm in robot.arms.items()
        }
        self.stopped = False
        rospy.init_node(node, anonymous=True, disable_signals=True)
        rospy.Subscriber(self.topics["joint_states"], JointState, self._joints)
        rospy.Subscriber(self.topics["objects"], PoseStamped, self._object)
        self.arm_pub = {s: rospy.Publisher(t, JointTrajectory, queue_size=1) for s, t in self.topics["arms"].items()}
        self.torso_pub = rospy.Publisher(self.topics["torso"], JointTrajectory, queue_size=1)
        self.grip_pub = {
            s: rospy.Publisher(t, Pr2GripperCommand, queue_size=1) for s, t in self.topics["grippers"].items()
        }
        self.rate = rospy.Rate(rate)

    def _joints(self, msg):
        efforts = list(getattr(msg, "effort", None) or [0.0] * len(msg.name))
        gaps = {j: side for side, j in GAP_JOINTS.items()}
        for n, p, v, e in zip(msg.name, msg.position, msg.velocity or [0.0] * len(msg.name), efforts):
            if n in self.q:
                self.q[n], self.qd[n] = float(p), float(v)
            if n in gaps:
                self.gap[gaps[n]] = (float(p), float(e))

    def holding(self, side: str, objects: dict) -> str | None:
        """What arm ``side`` holds, sensed from its gripper (see the module docstring), among the valid ``objects``."""
        gap, effort = self.gap.get(side, (0.0, 0.0))
        if not self.closed[side] or gap < MIN_GAP or abs(effort) < MIN_EFFORT:
            return None
        chain = self.chains[side]
        tool = chain.fk(np.array([self.q[j] for j in chain.joints]))[:3, 3]
        near = {
            n: float(np.linalg.norm(np.array(o["pose"]).reshape(4, 4)[:3, 3] - tool))
            for n, o in objects.items()
            if o["valid"]
        }
        best = min(near, key=near.__getitem__, default=None)
        return best if best is not None and near[best] <= REACH else None

    def _object(self, msg):
        from scipy.spatial.transform import Rotation

        p, o = msg.pose.position, msg.pose.orientation
        T = np.eye(4)
        T[:3, :3] = Rotation.from_quat([o.x, o.y, o.z, o.w]).as_matrix()
        T[:3, 3] = [p.x, p.y, p.z]
        self.poses[msg.header.frame_id] = (T, time.time())

    def describe(self) -> dict:
        """Joint names with their soft position limits and velocity limits (``None``: unbounded), for ``describe``."""
        f = lambda a: [float(x) if np.isfinite(x) else None for x in a]  # noqa: E731
        return {"names": self.names, "lower": f(self.lower), "upper": f(self.upper), "velocity": f(self.velocity)}

    def base(self) -> list:
        """The base's world pose as 16 floats, row-major: the identity (the base frame is the world frame)."""
        return [float(x) for x in np.eye(4).reshape(-1)]

    def state(self) -> dict:
        """The latest joint positions and velocities, what each arm holds (sensed from its gripper), the tracked
        object poses and the wall-clock time as ``sim_time``.
        """
        now = time.time()
        objects = {
            n: {"pose": [float(x) for x in T.reshape(-1)], "stamp": stamp, "valid": now - stamp < self.stale_s}
            for n, (T, stamp) in self.poses.items()
        }
        held = {side: self.holding(side, objects) for side in self.closed}
        return {"q": dict(self.q), "qd": dict(self.qd), "held": held, "objects": objects, "sim_time": now}

    def apply(self, names, positions):
        """Send each arm with a named joint, and the torso if named, a one-point trajectory to ``positions``.

        Each is reached in two control periods; an arm's other joints keep their current positions.
        """
        self.stopped = False
        target = dict(zip(names, positions))
        if "torso_lift_joint" in target:
            msg = self.JointTrajectory()
            msg.joint_names = ["torso_lift_joint"]
            pt = self.Point()
            pt.positions = [float(target["torso_lift_joint"])]
            pt.time_from_start = self.rospy.Duration(2 * self.dt)
            msg.points = [pt]
            self.torso_pub.publish(msg)
        for side, joints in self.arm_joints.items():
            if not any(j in target for j in joints):
                continue
            msg = self.JointTrajectory()
            msg.joint_names = joints
            pt = self.Point()
            pt.positions = [float(target.get(j, self.q[j])) for j in joints]
            pt.time_from_start = self.rospy.Duration(2 * self.dt)
            msg.points = [pt]
            self.arm_pub[side].publish(msg)

    def gripper(self, side, action):
        """Open (to 8 cm) or close the gripper of arm ``side`` (``action``: open or close), with at most 50 N."""
        self.closed[side] = action == "close"
        msg = self.Gripper()
        msg.position = 0.08 if action == "open" else 0.0
        msg.max_effort = 50.0
        self.grip_pub[side].publish(msg)

    def stop(self):
        """Hold the arms where they are now (commands their current positions)."""
        self.apply(self.names, [self.q[n] for n in self.names])
        self.stopped = True

    def step(self):
        """Sleep until the next control period."""
        self.rate.sleep()
