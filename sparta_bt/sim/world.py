"""The PyBullet world of a task: table, objects, the PR2 and (for demonstrations) free hands.

``World(task)`` builds the scene in a private, headless PyBullet client; ``gui=True`` adds a
window onto it, drawn in a process of its own (:mod:`.viewer`: drawing never slows the physics).
Objects are rigid bodies with their task shapes (compounds become multi-shape bodies); the
table and the floor are static. The physics steps as ``physics`` says (:mod:`.physics`: 1/240 s
steps; the demonstrations keep the friction model they were recorded with).

**The PR2 holds its pose.** The URDF's efforts (30 Nm at the shoulder) cannot hold the arm
under gravity: the real robot carries a spring counterbalance. The world emulates it: every
joint runs PyBullet's (implicit, stable) position controller towards its target, with a
force limit of the URDF effort *plus* the gravity torque that joint must hold in the
current configuration (|g(q)|, PyBullet's inverse dynamics at zero velocity and
acceleration, taken once per control period). The counterbalance is thus not taken out of the
URDF's effort: what the motors have for motion is exactly that effort. ``set_joint_targets``
sets the targets.

**Only the joints that skills drive move.** The simulation loads the URDF with every other
joint fixed (the PR2's casters and wheels, head, laser tilt and gripper motor screws) and
PyBullet merges the links that fixed joints carry into their parents (:func:`sim_urdf`): 23
joints instead of 45, 23 links instead of 87, and a physics step of the PR2 costs a fifth of
what it did (docs/performance.md). Frames of merged links (the tool frames) are their
parent's pose times the fixed joints' offsets (:meth:`World.link_pose`).

**Grasping never happens through thin air.** ``close_gripper`` closes the fingers and
attaches an object by a fixed constraint only if that object is between the fingers: within
``grasp_margin`` (default 5 mm) of both finger tips, or touching them. ``open_gripper``
releases it.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .. import geometry
from . import camera as _camera
from .camera import Camera
from .physics import ROBOT, Physics


@contextlib.contextmanager
def _quiet():
    """Silence PyBullet's C-level prints (URDF warnings on stdout, its build banner on stderr)."""
    import ctypes
    import sys

    libc = ctypes.CDLL(None)
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
        yield
    finally:
        libc.fflush(None)
        for fd, copy in zip((1, 2), saved):
            os.dup2(copy, fd)
            os.close(copy)


def servo_gain(dt: float) -> float:
    """PyBullet's position gain for a joint servo stepped every ``dt`` seconds.

    The gain is per step: each step the joint's target speed is gain x error / dt, so a servo closes that part of its
    error per step. The gain given here closes the same part per second at any step, the part PyBullet's usual gain
    of 0.2 closes at 1/240 s steps: 1 - 0.8^(240 dt) (0.36 at 1/120 s; with 0.2 there, a joint lagged its target
    twice as long in time).
    """
    return 1.0 - 0.8 ** (dt * 240.0)


def driven_joints(model, arms=None) -> set[str]:
    """The joints a skill or the bridge commands: each arm's chain to its tool frame (the torso
    included) and each gripper's joint and mimics; with ``arms`` (names), those of these arms only."""
    used = [a for name, a in model.arms.items() if arms is None or name in arms]
    joints = {j.name for arm in used for j in model.path_to(arm.tool_frame) if j.movable}
    for arm in used:
        g = model.grippers[arm.gripper]
        joints |= {g.joint, *g.mimics}
    return joints


def idle_joints(model, arms=None) -> dict[str, float]:
    """The joints of the arms outside ``arms`` (none when ``arms`` is None), each at the position it holds: the arm's
    home, its gripper open."""
    idle = driven_joints(model) - driven_joints(model, arms)
    home = {**model.home}
    for g in model.grippers.values():
        home.update({j: g.open for j in [g.joint, *g.mimics]})
    return {j: float(home.get(j, 0.0)) for j in sorted(idle)}


def _origin_at(joint, held: dict[str, float]) -> np.ndarray:
    """``joint``'s origin (4x4), moved by the position ``held`` fixes it at (:func:`idle_joints`), if any."""
    q = held.get(joint.name, 0.0)
    return joint.origin if q == 0.0 else joint.origin @ _joint_motion(joint, q)


def _joint_motion(joint, q: float) -> np.ndarray:
    """The motion (4x4, in the joint's frame) of a revolute or prismatic ``joint`` at position ``q``."""
    T = np.eye(4)
    axis = np.asarray(joint.axis, float) / np.linalg.norm(joint.axis)
    if joint.type == "prismatic":
        T[:3, 3] = axis * q
    else:
        T[:3, :3] = geometry.from_6d(np.r_[0.0, 0.0, 0.0, axis * q])[:3, :3]
    return T


def sim_urdf(model, arms=None) -> Path:
    """``model``'s URDF with every movable joint outside :func:`driven_joints` fixed, as the simulation loads it.

    With ``arms``, the other arms' joints are fixed too, each where :func:`idle_joints` holds it (its origin moved
    by that position): such an arm is part of the torso, and the physics pays for the arms that move only.
    Written once per distinct text under the temporary folder (atomically: parallel workers share it),
    with mesh file names made absolute (the visual meshes lie beside the model's URDF).
    """
    keep, held = driven_joints(model, arms), idle_joints(model, arms)
    tree = ET.parse(model.urdf_path)
    for mesh in tree.getroot().iter("mesh"):
        name = mesh.get("filename", "")
        if name and "://" not in name and not Path(name).is_absolute():
            mesh.set("filename", str((Path(model.urdf_path).parent / name).resolve()))
    for j in tree.getroot().iter("joint"):
        if j.get("type") in ("revolute", "continuous", "prismatic") and j.get("name") not in keep:
            name = j.get("name", "")
            if held.get(name, 0.0) != 0.0:
                T = _origin_at(model.joints[name], held)
                origin = j.find("origin")
                if origin is None:
                    origin = ET.SubElement(j, "origin")
                origin.set("xyz", " ".join(repr(float(v)) for v in T[:3, 3]))
                origin.set("rpy", " ".join(repr(float(v)) for v in _rpy(T[:3, :3])))
            j.set("type", "fixed")
            for child in [c for c in j if c.tag in ("axis", "limit", "mimic", "safety_controller", "calibration")]:
                j.remove(child)
    text = ET.tostring(tree.getroot(), encoding="unicode")
    path = Path(tempfile.gettempdir()) / f"sparta-bt-sim-{hashlib.sha1(text.encode()).hexdigest()[:16]}.urdf"
    if not path.exists():
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".urdf")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    return path


def _rpy(R: np.ndarray) -> np.ndarray:
    """A URDF origin's roll, pitch and yaw (about the fixed x, y and z axes, in that order) of rotation ``R``."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(R).as_euler("xyz")


def _pb():
    with _quiet():
        import pybullet

    return pybullet


class World:
    """The PyBullet scene of ``task`` in a private client: table, objects, the robot (``robot`` or the task's), hands.

    ``initial_poses`` (4x4 by object) replaces the task file's poses; ``with_robot=False`` leaves the robot out (for
    demonstrations); ``hands`` names the free hands to add; ``physics`` is how it steps (default
    :data:`~.physics.ROBOT`); ``arms`` (names) are the arms that move, the others hold their home
    pose as fixed joints (:func:`sim_urdf`; None: every arm moves). ``seed`` is not used.
    """

    def __init__(
        self,
        task,
        gui: bool = False,
        robot=None,
        physics: Physics | None = None,
        arms=None,
        seed: int | None = None,
        hands: tuple[str, ...] = (),
        with_robot: bool = True,
        initial_poses: dict | None = None,
        connection: str = "direct",
    ):
        self.p = p = _pb()
        self.task = task
        self.physics = physics = physics or ROBOT
        self.arms = None if arms is None else tuple(sorted(arms))
        self.dt = physics.dt
        self.window = connection == "window"
        if self.window:  # a viewer's process: its output goes to a log that says why a window failed
            self.cid = p.connect(p.GUI)
        else:
            with _quiet():
                self.cid = p.connect(p.DIRECT)
        self.kw = {"physicsClientId": self.cid}
        self._status_id = -1
        self.status_text = ""
        self.viewer = None
        if self.window:
            p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 0, **self.kw)  # no redraw per body while building
        p.setGravity(0, 0, -9.81, **self.kw)
        p.setTimeStep(physics.dt, **self.kw)
        p.setPhysicsEngineParameter(
            numSolverIterations=physics.solver_iterations, enableConeFriction=int(physics.cone_friction), **self.kw
        )
        self._contact_distance()
        self.t = 0.0
        self._poses: dict[str, np.ndarray] | None = None  # object_poses() since the last step
        self._joints: tuple[dict, dict] | None = None  # joint_state() since the last step or reset
        floor = p.createCollisionShape(p.GEOM_PLANE, **self.kw)
        self.floor = p.createMultiBody(0, floor, **self._body_kw())
        tx, ty, th = task.table["size"]
        cx, cy = task.table["center"]
        self.table = self._box_body([tx, ty, 0.04], [cx, cy, th - 0.02], 0.0, (0.62, 0.48, 0.33, 1))
        for sx in (-1, 1):
            for sy in (-1, 1):
                self._box_body(
                    [0.05, 0.05, th - 0.04],
                    [cx + sx * (tx / 2 - 0.05), cy + sy * (ty / 2 - 0.05), (th - 0.04) / 2],
                    0.0,
                    (0.5, 0.38, 0.26, 1),
                )
        self.bodies: dict[str, int] = {}
        poses = initial_poses or {o.name: o.pose for o in task.objects}
        for o in task.objects:
            self.bodies[o.name] = self._object(o, poses[o.name])
        self.beads = {o.name: self._fill(o, poses[o.name]) for o in task.objects if o.contents}
        self.robot = None
        self.hands: dict[str, int] = {}
        self.hand_constraints: dict[str, int] = {}
        self.attached: dict[str, tuple[int, str]] = {}  # side -> (constraint, object)
        self.grips: dict[str, np.ndarray] = {}  # side -> the object's pose in the tool frame when grasped
        if with_robot:
            self._add_robot(robot)
        for h in hands:
            self._add_hand(h)
        if self.window:
            self._open_window()
        elif gui:
            from .viewer import Viewer

            try:
                self.viewer = Viewer(
                    task,
                    robot=self.model if self.robot is not None else None,
                    poses=poses,
                    hands=hands,
                    with_robot=with_robot,
                    arms=self.arms,
                )
            except BaseException:
                self.close()
                raise

    # ---- building ---------------------------------------------------------------------------
    def _body_kw(self) -> dict:
        """The keywords of ``createMultiBody`` for one of the scene's single bodies (:attr:`Physics.rigid_bodies`)."""
        return {"useMaximalCoordinates": int(self.physics.rigid_bodies), **self.kw}

    def _box_body(self, size, pos, mass, colour):
        p = self.p
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[s / 2 for s in size], **self.kw)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[s / 2 for s in size], rgbaColor=colour, **self.kw)
        return p.createMultiBody(mass, col, vis, basePosition=pos, **self._body_kw())

    def _object(self, o, pose) -> int:
        p = self.p
        shapes: list[tuple] = []  # (geometry type, size keywords, offset xyz, offset quaternion)
        for part in o.parts:
            xyz, q = geometry.to_xyz_quat(part.offset)
            if part.shape == "box":
                kw = {"halfExtents": [s / 2 for s in part.size]}
                g = p.GEOM_BOX
            elif part.shape == "cylinder":
                kw = {"radius": part.size[0], "height": part.size[1]}
                g = p.GEOM_CYLINDER
            else:
                kw = {"radius": part.size[0]}
                g = p.GEOM_SPHERE
            shapes.append((g, kw, xyz, q))
        if len(shapes) == 1:
            g, kw, xyz, q = shapes[0]
            ckw = dict(kw)
            if g == p.GEOM_CYLINDER:
                ckw = {"radius": kw["radius"], "height": kw["height"]}
            col = p.createCollisionShape(
                g, collisionFramePosition=xyz.tolist(), collisionFrameOrientation=q.tolist(), **ckw, **self.kw
            )
            vkw = {"length": kw["height"], "radius": kw["radius"]} if g == p.GEOM_CYLINDER else kw
            vis = p.createVisualShape(
                g,
                visualFramePosition=xyz.tolist(),
                visualFrameOrientation=q.tolist(),
                rgbaColor=o.colour,
                **vkw,
                **self.kw,
            )
        else:
            types = [s[0] for s in shapes]
            half = [s[1].get("halfExtents", [0, 0, 0]) for s in shapes]
            radii = [s[1].get("radius", 0.0) for s in shapes]
            lengths = [s[1].get("height", 0.0) for s in shapes]
            pos = [s[2].tolist() for s in shapes]
            orn = [s[3].tolist() for s in shapes]
            col = p.createCollisionShapeArray(
                types,
                radii=radii,
                halfExtents=half,
                lengths=lengths,
                collisionFramePositions=pos,
                collisionFrameOrientations=orn,
                **self.kw,
            )
            vis = p.createVisualShapeArray(
                types,
                radii=radii,
                halfExtents=half,
                lengths=lengths,
                visualFramePositions=pos,
                visualFrameOrientations=orn,
                rgbaColors=[o.colour] * len(types),
                **self.kw,
            )
        xyz, q = geometry.to_xyz_quat(pose)
        body = p.createMultiBody(
            o.mass,
            col,
            vis,
            basePosition=(xyz + [0, 0, 1e-3]).tolist(),
            baseOrientation=q.tolist(),
            **self._body_kw(),
        )
        shapes = [part.shape for part in o.parts]
        rolling = 0.001 if self.physics.rolls(shapes) else 0.0
        spinning = 0.001 if self.physics.spins(shapes) else 0.0
        p.changeDynamics(body, -1, lateralFriction=0.9, rollingFriction=rolling, spinningFriction=spinning, **self.kw)
        return body

    def _fill(self, o, pose) -> list[int]:
        """The beads ``o`` holds at the start (its ``contents``): spheres stacked in rings of three about its
        axis, from its floor up (they settle in the first steps)."""
        p, c = self.p, o.contents
        r = float(c["radius"])
        col = p.createCollisionShape(p.GEOM_SPHERE, radius=r, **self.kw)
        vis = p.createVisualShape(p.GEOM_SPHERE, radius=r, rgbaColor=(0.85, 0.55, 0.1, 1), **self.kw)
        half = {"box": lambda s: s[2] / 2, "cylinder": lambda s: s[1] / 2, "sphere": lambda s: s[0]}
        floor = min(pt.offset[2, 3] + half[pt.shape](pt.size) for pt in o.parts)  # the top of its lowest part
        beads = []
        for k in range(int(c["count"])):
            layer, a = divmod(k, 3)
            local = [1.2 * r * np.cos(2 * np.pi * a / 3 + layer), 1.2 * r * np.sin(2 * np.pi * a / 3 + layer)]
            xyz = pose @ np.array([*local, floor + r * (1.1 + 2.1 * layer), 1.0])
            b = p.createMultiBody(float(c["mass"]), col, vis, basePosition=xyz[:3].tolist(), **self._body_kw())
            p.changeDynamics(b, -1, lateralFriction=0.4, rollingFriction=0.0005, restitution=0.0, **self.kw)
            beads.append(b)
        return beads

    def _add_robot(self, robot):
        from ..robot import load_robot

        p = self.p
        self.model = robot or load_robot(self.task.robot_config)
        base = self.task.robot.get("base", [0.0, 0.0, 0.0])
        with _quiet():
            self.robot = p.loadURDF(
                str(sim_urdf(self.model, self.arms)),
                basePosition=[base[0], base[1], 0.0],
                baseOrientation=p.getQuaternionFromEuler([0, 0, base[2] if len(base) > 2 else 0.0]),
                useFixedBase=True,
                flags=p.URDF_USE_INERTIA_FROM_FILE | p.URDF_MERGE_FIXED_LINKS,
                **self.kw,
            )
        n = p.getNumJoints(self.robot, **self.kw)
        self.joint_index, self.link_index = {}, {}
        for i in range(n):
            info = p.getJointInfo(self.robot, i, **self.kw)
            self.joint_index[info[1].decode()] = i
            self.link_index[info[12].decode()] = i
        # every URDF link: the simulated link it is part of (-1: the base) and its frame in that link's frame
        self.frames: dict[str, tuple[int, np.ndarray]] = {}
        held = idle_joints(self.model, self.arms)
        for link in self.model.links:
            offset, at = np.eye(4), link
            while at not in self.link_index and at in self.model.parent_joint:
                j = self.model.parent_joint[at]
                offset, at = _origin_at(j, held) @ offset, j.parent
            self.frames[link] = (self.link_index.get(at, -1), offset)
        self.movable = [i for i in range(n) if p.getJointInfo(self.robot, i, **self.kw)[2] != p.JOINT_FIXED]
        self.movable_names = [p.getJointInfo(self.robot, i, **self.kw)[1].decode() for i in self.movable]
        # torque mode: switch the default velocity motors off
        p.setJointMotorControlArray(
            self.robot, self.movable, p.VELOCITY_CONTROL, forces=[0.0] * len(self.movable), **self.kw
        )
        self.targets = np.zeros(len(self.movable))
        home = {**self.model.home}
        for g in self.model.grippers.values():
            for j in [g.joint, *g.mimics]:
                home[j] = g.open
        self.reset_joints(home)
        # the base link's frame: PyBullet reports the base's centre of mass, which merging moved
        com = geometry.from_xyz_quat(*p.getBasePositionAndOrientation(self.robot, **self.kw))
        info = p.getDynamicsInfo(self.robot, -1, **self.kw)
        self.base_pose = com @ geometry.inverse(geometry.from_xyz_quat(info[3], info[4]))
        self.effort = np.array(
            [self.model.joints[nm].effort if nm in self.model.joints else 30.0 for nm in self.movable_names]
        )
        self.effort = np.where(np.isfinite(self.effort), self.effort, 100.0)

    def _add_hand(self, name):
        p = self.p
        colour = (0.95, 0.75, 0.6, 1) if name.startswith("right") else (0.9, 0.7, 0.55, 1)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[0.02, 0.04, 0.015], rgbaColor=colour, **self.kw)
        # the collision shape gives the hand an inertia, without which its constraint cannot turn it;
        # it collides with nothing (a person's hand only holds)
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.02, 0.04, 0.015], **self.kw)
        body = p.createMultiBody(
            0.5, col, vis, basePosition=[0, -0.6 if name.startswith("right") else 0.6, 1.2], **self.kw
        )  # a multibody in any physics: PyBullet fixes no rigid body to the world by a constraint
        p.setCollisionFilterGroupMask(body, -1, 0, 0, **self.kw)
        c = p.createConstraint(
            body,
            -1,
            -1,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            [0, 0, 0],
            [0, -0.6 if name.startswith("right") else 0.6, 1.2],
            **self.kw,
        )
        p.changeConstraint(c, maxForce=2000, **self.kw)
        self.hands[name] = body
        self.hand_constraints[name] = c

    # ---- robot --------------------------------------------------------------------------------
    def reset_joints(self, values: dict):
        """Teleport the named joints to ``values`` (rad or m) at rest, as their targets; unknown names are ignored."""
        p = self.p
        self._joints = None
        for name, v in values.items():
            if name in self.joint_index:
                p.resetJointState(self.robot, self.joint_index[name], float(v), 0.0, **self.kw)
                k = self.movable_names.index(name)
                self.targets[k] = float(v)

    def set_joint_targets(self, values: dict):
        """Set the positions (rad or m) that the joint controllers drive the named joints towards."""
        for name, v in values.items():
            self.targets[self.movable_names.index(name)] = float(v)

    def joint_state(self) -> tuple[dict, dict]:
        """Positions and velocities of the robot's movable joints, as two dicts by joint name (read from PyBullet
        once per :meth:`step` or reset)."""
        if self._joints is None:
            states = self.p.getJointStates(self.robot, self.movable, **self.kw) if self.movable else []
            q = {n: s[0] for n, s in zip(self.movable_names, states)}
            v = {n: s[1] for n, s in zip(self.movable_names, states)}
            self._joints = q, v
        return dict(self._joints[0]), dict(self._joints[1])

    def _drive_joints(self):
        """Set each movable joint's servo for the steps to come: its target, and a force limit of its
        effort plus the gravity torque it bears where it is now (so that it reaches its effort
        carrying the arm's weight)."""
        p, n = self.p, len(self.movable)
        if not n:  # every arm fixed: nothing to drive
            return
        q = [s[0] for s in p.getJointStates(self.robot, self.movable, **self.kw)]
        zero = [0.0] * n
        g = np.abs(p.calculateInverseDynamics(self.robot, q, zero, zero, **self.kw))
        p.setJointMotorControlArray(
            self.robot,
            self.movable,
            p.POSITION_CONTROL,
            targetPositions=self.targets.tolist(),
            forces=(self.effort + g).tolist(),
            positionGains=[servo_gain(self.dt)] * n,
            velocityGains=[1.0] * n,
            **self.kw,
        )

    def link_pose(self, link: str) -> np.ndarray:
        """The world pose (4x4) of the robot's link ``link`` (a URDF link, merged into another or not)."""
        index, offset = self.frames[link]
        if index < 0:
            return self.base_pose @ offset
        s = self.p.getLinkState(self.robot, index, computeForwardKinematics=True, **self.kw)
        return geometry.from_xyz_quat(s[4], s[5]) @ offset

    def _link_com(self, link: str) -> tuple[int, np.ndarray]:
        """The simulated link that ``link`` is part of and the world pose of its centre of mass (constraints' frame)."""
        index, _ = self.frames[link]
        if index < 0:
            return index, geometry.from_xyz_quat(*self.p.getBasePositionAndOrientation(self.robot, **self.kw))
        s = self.p.getLinkState(self.robot, index, computeForwardKinematics=True, **self.kw)
        return index, geometry.from_xyz_quat(s[0], s[1])

    # ---- grippers ----------------------------------------------------------------------------
    def gripper_of(self, side):
        """The arm ``side`` and its gripper, from the robot model."""
        arm = self.model.arms[side]
        return arm, self.model.grippers[arm.gripper]

    def between_fingers(self, side: str, margin: float = 0.005) -> str | None:
        """The object between the fingers of ``side``'s gripper (within ``margin`` of both tips)."""
        p = self.p
        _, g = self.gripper_of(side)
        tips = [self.frames[f][0] for f in g.fingers]
        for name, body in self.bodies.items():
            if all(p.getClosestPoints(self.robot, body, margin, linkIndexA=t, **self.kw) for t in tips):
                return name
        return None

    def close_gripper(self, side: str, margin: float = 0.005) -> str | None:
        """Close the fingers; attach and return the object between them, if there is one."""
        _, g = self.gripper_of(side)
        obj = self.between_fingers(side, margin)
        if side in self.attached:  # already holding: the fingers stay on it (they pass through what they hold)
            return self.attached[side][1]
        if obj is not None:
            self.take_hold(side, obj)
        else:
            self.set_joint_targets({j: g.closed for j in [g.joint, *g.mimics]})
        return obj

    def take_hold(self, side: str, obj: str) -> None:
        """The closing fingers of ``side`` take hold of ``obj``: it is attached (:meth:`attach`), and the fingers
        stall on it where they are, as a real gripper's do."""
        arm, g = self.gripper_of(side)
        self.attach(side, arm.tool_frame, obj)
        q = self.joint_state()[0]
        self.set_joint_targets({j: q[j] for j in [g.joint, *g.mimics]})

    def attach(self, side, frame, obj):
        """Weld ``obj`` to ``side``'s tool frame where it is now (callers check it is between the fingers).

        The weld is the grasp: it holds no more than the fingers' friction (``holding_force``).
        While it holds, the fingers and ``obj`` do not collide: their contacts would be a second
        grasp, pressing against the first inside one rigid chain, a conflict PyBullet's solver
        never settles (it then runs every iteration over the robot's rows, every step)."""
        p = self.p
        T_tool = self.link_pose(frame)
        T_obj = self.object_pose(obj)
        rel = geometry.relative(T_tool, T_obj)
        index, T_com = self._link_com(frame)  # a constraint's parent frame is given in the link's centre of mass
        xyz, q = geometry.to_xyz_quat(geometry.relative(T_com, T_obj))
        c = p.createConstraint(
            self.robot,
            index,
            self.bodies[obj],
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            xyz.tolist(),
            [0, 0, 0],
            q.tolist(),
            [0, 0, 0, 1],
            **self.kw,
        )
        _, g = self.gripper_of(side)
        p.changeConstraint(c, maxForce=g.holding_force, **self.kw)  # more pulls the object out of the fingers
        self._fingers_touch(side, obj, False)
        self.attached[side] = (c, obj)
        self.grips[side] = rel

    def _fingers_touch(self, side: str, obj: str, touch: bool) -> None:
        """Let the links that ``side``'s gripper joints move collide with ``obj``, or not."""
        _, g = self.gripper_of(side)
        for j in (g.joint, *g.mimics):
            self.p.setCollisionFilterPair(self.robot, self.bodies[obj], self.joint_index[j], -1, int(touch), **self.kw)

    def slipped(self, side: str, distance: float = 0.015, angle: float = np.radians(15.0)) -> bool:
        """Whether what ``side`` holds has slid in the fingers by more than ``distance`` (m) or turned by ``angle`` (rad).

        The grasp is a constraint no stronger than the fingers' friction, so a pull beyond
        it (a collision, a load too heavy) moves the object in the hand: this is how a drop
        is sensed, from the object's pose relative to the tool frame.
        """
        held = self.attached.get(side)
        if held is None:
            return False
        arm, _ = self.gripper_of(side)
        tool, obj, grip = self.link_pose(arm.tool_frame), self.object_poses()[held[1]], self.grips[side]
        # where the fingers are on the object (the tool's origin in the object's frame), now and when grasped:
        # a pivot about the grasp moves a large object's centre, not this
        slide = obj[:3, :3].T.dot(tool[:3, 3] - obj[:3, 3]) + grip[:3, :3].T.dot(grip[:3, 3])
        # the turn of the object in the hand since: the angle of grip^-1 tool^-1 obj, from its trace
        cos = 0.5 * (float((tool[:3, :3].dot(grip[:3, :3]) * obj[:3, :3]).sum()) - 1.0)
        return bool(np.linalg.norm(slide) > distance or math.acos(min(1.0, max(-1.0, cos))) > angle)

    def reseat(self, side: str) -> None:
        """Take the held object's pose in the fingers as it is now as the grasp (while it settles)."""
        held = self.attached.get(side)
        if held is not None:
            arm, _ = self.gripper_of(side)
            self.grips[side] = geometry.relative(self.link_pose(arm.tool_frame), self.object_pose(held[1]))

    def drop(self, side: str) -> str | None:
        """The grasp of ``side`` is lost (the fingers stay as they are): the object is free; its name."""
        held = self.attached.pop(side, None)
        self.grips.pop(side, None)
        if held is None:
            return None
        self.p.removeConstraint(held[0], **self.kw)
        self._fingers_touch(side, held[1], True)
        return held[1]

    def open_gripper(self, side: str) -> str | None:
        """Open the fingers and release what they held (its name, or None)."""
        _, g = self.gripper_of(side)
        self.set_joint_targets({j: g.open for j in [g.joint, *g.mimics]})
        return self.drop(side)

    # ---- hands (demonstrations) -------------------------------------------------------------
    def move_hand(self, name: str, pose: np.ndarray):
        """Drive the hand ``name`` towards ``pose`` (4x4) through its constraint; it gets there over the next steps."""
        xyz, q = geometry.to_xyz_quat(pose)
        self.p.changeConstraint(self.hand_constraints[name], xyz.tolist(), q.tolist(), maxForce=2000, **self.kw)

    def teleport_hand(self, name: str, pose: np.ndarray):
        """Put the hand ``name`` at ``pose`` (4x4) at once, and hold it there."""
        xyz, q = geometry.to_xyz_quat(pose)
        self.p.resetBasePositionAndOrientation(self.hands[name], xyz.tolist(), q.tolist(), **self.kw)
        self.move_hand(name, pose)

    def hand_attach(self, hand: str, obj: str) -> int:
        """Fix ``obj`` to ``hand`` where both are now; returns the constraint's id, for :meth:`hand_release`."""
        p = self.p
        rel = geometry.relative(self.hand_pose(hand), self.object_pose(obj))
        xyz, q = geometry.to_xyz_quat(rel)
        c = p.createConstraint(
            self.hands[hand],
            -1,
            self.bodies[obj],
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            xyz.tolist(),
            [0, 0, 0],
            q.tolist(),
            [0, 0, 0, 1],
            **self.kw,
        )
        p.changeConstraint(c, maxForce=500, **self.kw)
        return c

    def hand_release(self, constraint: int):
        """Remove a grip made by :meth:`hand_attach` (its constraint id)."""
        self.p.removeConstraint(constraint, **self.kw)

    def hand_pose(self, name) -> np.ndarray:
        """The world pose (4x4) of the hand ``name``."""
        return geometry.from_xyz_quat(*self.p.getBasePositionAndOrientation(self.hands[name], **self.kw))

    # ---- state ---------------------------------------------------------------------------------
    def object_pose(self, name: str) -> np.ndarray:
        """The world pose (4x4) of the object ``name``."""
        return geometry.from_xyz_quat(*self.p.getBasePositionAndOrientation(self.bodies[name], **self.kw))

    def object_poses(self) -> dict[str, np.ndarray]:
        """The world poses (4x4, read-only) of all objects, by name, and of each container's beads (``cup:bead0``, ...).

        Read from PyBullet once per :meth:`step`: a control period asks for them several times (the tree's
        blackboard, each skill's references, the slip check), and nothing else moves an object between steps.
        """
        if self._poses is None:
            poses = {n: self.object_pose(n) for n in self.bodies}
            for name, beads in self.beads.items():
                for k, b in enumerate(beads):
                    poses[f"{name}:bead{k}"] = geometry.from_xyz_quat(
                        *self.p.getBasePositionAndOrientation(b, **self.kw)
                    )
            for T in poses.values():
                T.flags.writeable = False
            self._poses = poses
        return dict(self._poses)

    def step(self, n: int = 1):
        """Advance the physics ``n`` steps of ``dt`` seconds, the robot's joint servos set once for them
        (a control period's targets, as a robot's joint controllers hold them between commands)."""
        self._poses = self._joints = None
        self._contact_distance()
        if self.robot is not None:
            self._drive_joints()
        for _ in range(n):
            self.p.stepSimulation(**self.kw)
            self.t += self.dt
        if self.viewer is not None and self.viewer.due(self.t):
            self._show()

    def _contact_distance(self) -> None:
        """Set this world's contact distance: PyBullet keeps one for every client of the process, so each world sets
        its own before it builds or steps (a demonstration recorded beside a robot's world keeps its physics)."""
        self.p.setPhysicsEngineParameter(contactBreakingThreshold=self.physics.contact_breaking, **self.kw)

    def settle(self, seconds: float = 0.5):
        """Run the physics for ``seconds`` simulated seconds (whole steps), e.g. to let objects come to rest."""
        self.step(int(round(seconds / self.dt)))

    # ---- the window (connection="window": this client is PyBullet's window, as a viewer's is) ----
    def _open_window(self) -> None:
        """The GUI as a viewer: PyBullet's side panels, camera previews and shadows off (shadows make every call
        into a windowed PyBullet wait for a redraw: 20 times slower under a software GL), the camera on the
        workspace, each object's name over it."""
        p = self.p
        with _quiet():  # the GL driver's banner
            for flag in (
                p.COV_ENABLE_GUI,
                p.COV_ENABLE_SHADOWS,
                p.COV_ENABLE_RGB_BUFFER_PREVIEW,
                p.COV_ENABLE_DEPTH_BUFFER_PREVIEW,
                p.COV_ENABLE_SEGMENTATION_MARK_PREVIEW,
            ):
                p.configureDebugVisualizer(flag, 0, **self.kw)
            width, height, _, proj = p.getDebugVisualizerCamera(**self.kw)[:4]
            fov = float(np.degrees(2 * np.arctan(1.0 / proj[5]))) if proj[5] > 0 else 45.0
            self.window_camera = cam = self.camera(width or 1024, height or 768, fov=fov)
            # the viewer's yaw is measured from the world's -y axis (yaw 0 looks along +y), its pitch below the horizon
            p.resetDebugVisualizerCamera(cam.distance, cam.azimuth + 90.0, -cam.elevation, list(cam.target), **self.kw)
            p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 1, **self.kw)
            for name, body in self.bodies.items():
                p.addUserDebugText(
                    name,
                    [0, 0, 0.07],
                    textColorRGB=[0.05, 0.05, 0.05],
                    textSize=1.3,
                    parentObjectUniqueId=body,
                    **self.kw,
                )

    def status(self, text: str) -> None:
        """Show ``text`` as the window's status line, at the top left of the view (nothing without a window)."""
        self.status_text = text
        if self.viewer is not None:
            self._show()
            return
        if not self.window or self.cid is None:
            return
        cam = self.window_camera
        at = cam.ray_point(0.04 * cam.width, 0.06 * cam.height, 1.0)
        self._status_id = self.p.addUserDebugText(
            text,
            at.tolist(),
            textColorRGB=[0.05, 0.05, 0.3],
            textSize=1.2,
            replaceItemUniqueId=self._status_id,
            **self.kw,
        )

    def window_open(self) -> bool:
        """Whether the GUI window is still open (False without one, or once the user closed it)."""
        if self.viewer is not None:
            return self.viewer.open()
        if not self.window or self.cid is None:
            return False
        return bool(self.p.getConnectionInfo(**self.kw)["isConnected"])

    def _show(self) -> None:
        """Send the viewer the scene as it is now."""
        p, kw = self.p, self.kw
        q = None
        if self.robot is not None:
            q = [s[0] for s in p.getJointStates(self.robot, self.movable, **kw)]
        bodies = {n: p.getBasePositionAndOrientation(b, **kw) for n, b in {**self.bodies, **self.hands}.items()}
        beads = {n: [p.getBasePositionAndOrientation(b, **kw) for b in bs] for n, bs in self.beads.items()}
        assert self.viewer is not None
        self.viewer.show(self.t, {"q": q, "bodies": bodies, "beads": beads, "status": self.status_text})

    def hold_window(self) -> None:
        """Wait until the user closes the viewer's window (nothing without one)."""
        if self.viewer is not None and self.viewer.open():
            self.viewer.hold()

    def camera(self, width: int = 800, height: int = 600, fov: float = 45.0) -> Camera:
        """The task's default :class:`~sparta_bt.sim.camera.Camera` (table and robot in the picture)."""
        points: list[tuple[float, float, float]] = []
        if self.robot is not None:
            p = self.p
            for i in range(-1, p.getNumJoints(self.robot, **self.kw)):
                lo, hi = p.getAABB(self.robot, i, **self.kw)
                points += [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
        return Camera.for_task(self.task, width=width, height=height, robot_points=points, fov=fov)

    def render(
        self, camera: Camera | None = None, labels: bool = True, caption: list[str] | None = None, shadow: bool = True
    ) -> np.ndarray:
        """An RGB image ``(height, width, 3)`` of the scene through PyBullet's TinyRenderer, seen by ``camera`` (the
        task's default when None), each object's name beside it unless ``labels`` is False, ``caption`` lines on top."""
        p = self.p
        camera = camera or self.camera()
        _, _, rgb, _, _ = p.getCameraImage(
            camera.width,
            camera.height,
            camera.view_matrix().T.ravel().tolist(),
            camera.projection_matrix().T.ravel().tolist(),
            renderer=p.ER_TINY_RENDERER,
            shadow=int(shadow),
            lightDirection=[0.4, 0.6, 1.0],
            flags=p.ER_NO_SEGMENTATION_MASK,
            **self.kw,
        )
        image = np.reshape(np.asarray(rgb, dtype=np.uint8), (camera.height, camera.width, 4))[:, :, :3]
        if labels:
            points = {n: self.object_pose(n)[:3, 3] for n in self.bodies}
            for n, b in self.hands.items():
                points[n] = np.asarray(self.p.getBasePositionAndOrientation(b, **self.kw)[0])
            image = _camera.label(image, camera, points)
        if caption:
            image = _camera.caption(image, caption)
        return image

    def save_image(self, path, **kw) -> Path:
        """Write :meth:`render`'s image (``kw`` passed on) to ``path`` (PNG or JPEG), creating its folder."""
        from PIL import Image

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(self.render(**kw)).save(path)
        return path

    def close(self):
        """Disconnect the PyBullet client (a second call does nothing)."""
        if self.viewer is not None:
            self.viewer.close()
            self.viewer = None
        if self.cid is not None:
            with _quiet():  # a window's threads say goodbye on stdout
                self.p.disconnect(**self.kw)
            self.cid = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
