"""A PR2 stand-in on ROS 1: a PyBullet world of a task behind the PR2 controllers' topics.

For tests and for users without a robot: ``sparta-bt bridge pr2-standin TASK.yaml`` runs a
rospy node that behaves, towards :class:`~.ros.RosAdapter`, as the PR2's controller
interfaces do:

- ``/joint_states`` (``sensor_msgs/JointState``) once per simulated control period: the
  torso's and both arms' joints, and each gripper's ``r_gripper_joint`` / ``l_gripper_joint``
  as the PR2 reports it: the gap between the fingertips (m) and the motor's effort (N),
  which pushes at the commanded ``max_effort`` while the fingers are stopped on something;
- ``JointTrajectory`` on ``/r_arm_controller/command``, ``/l_arm_controller/command`` and
  ``/torso_controller/command``, followed as the PR2's trajectory controllers follow a
  trajectory stamped zero: from where the joints are, straight to each point by its
  ``time_from_start``, no faster than the simulation's velocity limits (the torso four times
  the real one's, ``sim_velocity_scale``, as in every sparta-bt simulation; ``real_speed``:
  the URDF's); a new trajectory replaces the old one;
- ``pr2_controllers_msgs/Pr2GripperCommand`` on ``/r_gripper_controller/command`` and
  ``/l_gripper_controller/command``: a position under 1 cm closes the fingers, a larger one
  opens them (the simulation grasps only what is between the fingers);
- every object's pose as ``geometry_msgs/PoseStamped`` on ``/sparta_bt/object_poses`` in
  the robot's base frame, ``header.frame_id`` the object's name, as a tracker would.

The clock is the wall clock: the stand-in runs in real time, as the robot does.
"""

from __future__ import annotations

import threading
import time

import numpy as np

from .. import geometry
from .ros import GAP_JOINTS, TOPICS, gripper_message


class Pr2StandIn:
    """The stand-in's state: the simulation of ``task`` (seed ``seed``), the trajectories being followed;
    ``real_speed``: the URDF's velocity limits instead of the simulation's."""

    def __init__(self, task, seed: int = 0, topics: dict | None = None, real_speed: bool = False):
        import rospy
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import JointState
        from trajectory_msgs.msg import JointTrajectory

        from ..robot import load_robot
        from ..sim.backend import make_sim

        self.rospy, self.JointState, self.PoseStamped = rospy, JointState, PoseStamped
        self.robot = load_robot(task.robot_config)
        self.sim = make_sim(task, self.robot, seed)
        self.topics = {**TOPICS, **(topics or {})}
        self.joints = ["torso_lift_joint"] + [
            n for arm in self.robot.arms.values() for n in self.robot.groups[arm.group]
        ]
        if real_speed:
            self.vmax = dict(zip(self.joints, map(float, self.robot.velocity_limits(self.joints))))
        else:
            self.vmax = {n: self.sim.velocity_limits()[n] for n in self.joints}
        q = self.sim.joint_state()
        self.target = {n: q[n] for n in self.joints}
        self.segments: dict[str, tuple[float, float, float, float]] = {}  # joint -> (t0, q0, t1, q1)
        self.effort = {side: 0.0 for side in self.robot.arms}  # max_effort of the last close
        self.lock = threading.Lock()
        world = self.sim.world
        self.tips = {side: world.model.grippers[arm.gripper].fingers for side, arm in self.robot.arms.items()}
        self.closed_gap = {side: self._tip_distance(side, closed=True) for side in self.robot.arms}
        self.base_inv = geometry.inverse(self.sim.base_pose())
        rospy.init_node("pr2_standin", anonymous=True, disable_signals=True)
        self.js_pub = rospy.Publisher(self.topics["joint_states"], JointState, queue_size=10)
        self.pose_pub = rospy.Publisher(self.topics["objects"], PoseStamped, queue_size=50)
        arms = [(t, side) for side, t in self.topics["arms"].items()] + [(self.topics["torso"], "torso")]
        self.subs = [rospy.Subscriber(t, JointTrajectory, self._trajectory) for t, _ in arms]
        Gripper = gripper_message()
        self.subs += [
            rospy.Subscriber(t, Gripper, self._gripper, callback_args=side)
            for side, t in self.topics["grippers"].items()
        ]

    def _tip_distance(self, side: str, closed: bool = False) -> float:
        """The distance between the fingertip frames of ``side``'s gripper (as the model has them closed, or now)."""
        world = self.sim.world
        if closed:
            g = world.model.grippers[self.robot.arms[side].gripper]
            saved = world.joint_state()[0]
            world.reset_joints({j: g.closed for j in [g.joint, *g.mimics]})
            d = self._tip_distance(side)
            world.reset_joints({j: saved[j] for j in [g.joint, *g.mimics]})
            return d
        a, b = (world.link_pose(t)[:3, 3] for t in self.tips[side])
        return float(np.linalg.norm(a - b))

    def _trajectory(self, msg) -> None:
        """Follow the trajectory's last point from where the joints are now, reached at its time_from_start."""
        if not msg.points:
            return
        pt = msg.points[-1]
        now = time.monotonic()
        with self.lock:
            q = self.sim.joint_state()
            for n, goal in zip(msg.joint_names, pt.positions):
                if n not in self.target:
                    continue
                start = self._now(n, now, q[n])
                need = abs(goal - start) / self.vmax[n] if np.isfinite(self.vmax[n]) else 0.0
                self.segments[n] = (now, start, now + max(pt.time_from_start.to_sec(), need), float(goal))

    def _now(self, joint: str, now: float, measured: float) -> float:
        """Where the trajectory of ``joint`` commands it at ``now`` (the measured position if none)."""
        seg = self.segments.get(joint)
        if seg is None:
            return measured
        t0, q0, t1, q1 = seg
        return q1 if now >= t1 or t1 <= t0 else q0 + (q1 - q0) * (now - t0) / (t1 - t0)

    def _gripper(self, msg, side: str) -> None:
        with self.lock:
            if msg.position < 0.01:
                self.effort[side] = float(msg.max_effort)
                self.sim.gripper(side, "close")
            else:
                self.effort[side] = 0.0
                self.sim.gripper(side, "open")

    def tick(self) -> None:
        """One simulated control period: command the trajectories' positions now, step, publish the state."""
        now = time.monotonic()
        with self.lock:
            self.sim.command(self.joints, positions=[self._now(n, now, self.target[n]) for n in self.joints])
            self.sim.step()
            q, qd = self.sim.joint_state(), self.sim.joint_velocities()
            msg = self.JointState()
            msg.header.stamp = self.rospy.Time.now()
            msg.name = list(self.joints)
            msg.position = [q[n] for n in self.joints]
            msg.velocity = [qd[n] for n in self.joints]
            msg.effort = [0.0] * len(self.joints)
            for side, joint in GAP_JOINTS.items():
                if side not in self.robot.arms:
                    continue
                gap = max(0.0, self._tip_distance(side) - self.closed_gap[side])
                stalled = self.effort[side] > 0 and gap > 0.002  # closing, and stopped on something
                msg.name.append(joint)
                msg.position.append(gap)
                msg.velocity.append(0.0)
                msg.effort.append(-self.effort[side] if stalled else 0.0)
            poses = self.sim.object_poses()
        self.js_pub.publish(msg)
        for name, T in poses.items():
            xyz, quat = geometry.to_xyz_quat(self.base_inv @ T)
            p = self.PoseStamped()
            p.header.stamp, p.header.frame_id = msg.header.stamp, name
            p.pose.position.x, p.pose.position.y, p.pose.position.z = (float(v) for v in xyz)
            o = p.pose.orientation
            o.x, o.y, o.z, o.w = (float(v) for v in quat)
            self.pose_pub.publish(p)

    def serve(self, duration: float | None = None) -> None:
        """Tick in real time, one simulated control period per period, until ROS shuts down (or ``duration`` s)."""
        period, start = self.sim.control_dt, time.monotonic()
        nxt = start
        while not self.rospy.is_shutdown() and (duration is None or time.monotonic() - start < duration):
            self.tick()
            nxt += period
            delay = nxt - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            else:
                nxt = time.monotonic()
