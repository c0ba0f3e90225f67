"""A fast numpy kinematic chain: forward kinematics and the geometric Jacobian of one frame.

Built once from the robot model for a tuple of joints (a group, possibly with the torso) and
a tip frame. Fixed joints on the way are folded into constant transforms; joints of the path
that are not in the chain's joints hold fixed values (``fixed``, default 0 or the home pose);
mimic joints follow their source. Everything is expressed in the robot's base frame.
With Pinocchio installed (``pip install sparta-bt[fast]``) ``fk`` and ``fk_jacobian`` run
through it (:mod:`.pinocchio_chain`, some 20x faster); ``engine="numpy"`` keeps this module's
own, the reference the Pinocchio path is tested against.

    chain = robot.chain(["torso_lift_joint", *robot.groups["right_arm"]], "r_gripper_tool_frame")
    T = chain.fk(q)              # 4x4
    J = chain.jacobian(q)        # 6 x n: rows vx, vy, vz, wx, wy, wz
"""

from __future__ import annotations

import math

import numpy as np

_I3 = np.eye(3)


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


class KinematicChain:
    """Forward kinematics and the Jacobian of frame ``tip`` over ``joints`` (names) of a robot model.

    Joints on the path that are not in ``joints`` hold their ``fixed`` values (default the
    model's home pose, else 0); limits are the model's, in chain order. ``engine`` is
    ``"auto"`` (Pinocchio where it is installed and can express the chain), ``"numpy"`` or
    ``"pinocchio"`` (an error where it cannot).
    """

    def __init__(self, model, joints, tip: str, fixed: dict | None = None, engine: str = "auto"):
        self.model = model
        self.joints = tuple(joints)
        self.tip = tip
        self.n = len(self.joints)
        index = {n: k for k, n in enumerate(self.joints)}
        fixed = {**model.home, **(fixed or {})}
        path = model.path_to(tip)
        on_path = {j.name for j in path} | {j.mimic[0] for j in path if j.mimic is not None}
        missing = [n for n in self.joints if n not in on_path]
        if missing:
            raise ValueError(f"joint {missing[0]!r} is not on the path from {model.base_link!r} to {tip!r}")
        # segments: (constant 4x4 before the joint, kind, axis, K, K2, q index, multiplier, offset)
        self.segments = []
        pending = np.eye(4)
        for j in path:
            pending = pending @ j.origin
            if not j.movable:
                continue
            src, mult, off = j.name, 1.0, 0.0
            if j.mimic is not None:
                src, mult, off = j.mimic
            K = _skew(j.axis)
            seg = [pending, j.type, j.axis, K, K @ K, index.get(src), mult, off, fixed.get(src, 0.0)]
            self.segments.append(seg)
            pending = np.eye(4)
        self.tail = pending
        self._fast = [
            (
                seg[0][:3, :3].copy(),
                seg[0][:3, 3].copy(),
                seg[1] == "prismatic",
                seg[0][:3, :3] @ seg[2],
                seg[0][:3, :3] @ seg[3],
                seg[0][:3, :3] @ seg[4],
                seg[5],
                seg[6],
                seg[7],
                seg[8],
            )
            for seg in self.segments
        ]
        self._cols = [(seg[5], seg[6], seg[1] == "prismatic") for seg in self.segments]
        self._tail_R, self._tail_t = pending[:3, :3].copy(), pending[:3, 3].copy()
        self.lower, self.upper = model.limits(self.joints, soft=False)
        self.soft_lower, self.soft_upper = model.limits(self.joints, soft=True)
        self.velocity = model.velocity_limits(self.joints)
        self.continuous = np.array([model.joints[n].type == "continuous" for n in self.joints])
        if engine not in ("auto", "numpy", "pinocchio"):
            raise ValueError(f"engine {engine!r}: expected auto, numpy or pinocchio")
        self.engine = None
        if engine != "numpy":
            from . import pinocchio_chain

            self.engine = pinocchio_chain.build(self)
            if self.engine is None and engine == "pinocchio":
                raise ValueError(f"the chain to {tip!r} cannot run on Pinocchio (not installed, or mimic joints)")
        if self.engine is not None:
            self.fk, self.fk_jacobian = self.engine.fk, self.engine.fk_jacobian  # type: ignore[method-assign]

    def _motion(self, seg, qv):
        _, kind, axis, K, K2, *_ = seg
        M = np.eye(4)
        if kind == "prismatic":
            M[:3, 3] = axis * qv
        else:
            M[:3, :3] += np.sin(qv) * K + (1.0 - np.cos(qv)) * K2
        return M

    def _value(self, seg, q):
        k, mult, off, default = seg[5], seg[6], seg[7], seg[8]
        return mult * (q[k] if k is not None else default) + off

    def fk(self, q) -> np.ndarray:
        """The tip's pose (4x4) in the base frame."""
        T = np.eye(4)
        for seg in self.segments:
            T = T @ seg[0] @ self._motion(seg, self._value(seg, q))
        return T @ self.tail

    def fk_jacobian(self, q) -> tuple[np.ndarray, np.ndarray]:
        """The tip's pose and its 6 x n geometric Jacobian (linear rows first) in the base frame."""
        R = np.eye(3)
        p = np.zeros(3)
        m = len(self.segments)
        A = np.empty((m, 3))
        O = np.empty((m, 3))
        for i, (Ro, to, prismatic, Ra, RoK, RoK2, k, mult, off, default) in enumerate(self._fast):
            p = p + R @ to
            a = R @ Ra  # joint axis in the base frame
            A[i] = a
            O[i] = p
            qv = mult * (q[k] if k is not None else default) + off
            if prismatic:
                p = p + a * qv
                R = R @ Ro
            else:  # R Ro Rot(axis, qv), Rodrigues folded into Ro
                R = R @ (Ro + math.sin(qv) * RoK + (1.0 - math.cos(qv)) * RoK2)
        p = p + R @ self._tail_t
        R = R @ self._tail_R
        J = np.zeros((6, self.n))
        D = p - O
        lin = np.empty_like(A)  # A x D, row-wise (np.cross costs more than the rest of this loop)
        lin[:, 0] = A[:, 1] * D[:, 2] - A[:, 2] * D[:, 1]
        lin[:, 1] = A[:, 2] * D[:, 0] - A[:, 0] * D[:, 2]
        lin[:, 2] = A[:, 0] * D[:, 1] - A[:, 1] * D[:, 0]
        for i, (k, mult, prismatic) in enumerate(self._cols):
            if k is None:
                continue
            if prismatic:
                J[:3, k] += mult * A[i]
            else:
                J[:3, k] += mult * lin[i]
                J[3:, k] += mult * A[i]
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = p
        return T, J

    def jacobian(self, q) -> np.ndarray:
        """The tip's 6 x n geometric Jacobian (linear rows first) in the base frame."""
        return self.fk_jacobian(q)[1]

    def fk_batch(self, Q) -> np.ndarray:
        """Tip poses ``(N, 4, 4)`` for configurations ``(N, n)``."""
        Q = np.atleast_2d(np.asarray(Q, float))
        N = len(Q)
        T = np.broadcast_to(np.eye(4), (N, 4, 4)).copy()
        for seg in self.segments:
            k, mult, off, default = seg[5], seg[6], seg[7], seg[8]
            qv = mult * (Q[:, k] if k is not None else np.full(N, default)) + off
            M = np.broadcast_to(np.eye(4), (N, 4, 4)).copy()
            if seg[1] == "prismatic":
                M[:, :3, 3] = qv[:, None] * seg[2]
            else:
                M[:, :3, :3] += np.sin(qv)[:, None, None] * seg[3] + (1 - np.cos(qv))[:, None, None] * seg[4]
            T = T @ seg[0] @ M
        return T @ self.tail

    def clip(self, q, soft: bool = True) -> np.ndarray:
        """``q`` clipped into the joint limits, the soft ones unless ``soft`` is False."""
        lo, hi = (self.soft_lower, self.soft_upper) if soft else (self.lower, self.upper)
        return np.clip(q, lo, hi)


class ChainUnion:
    """Several chains over one joint vector (each joint once, in the order the chains name them):
    two arms that share the torso, moved by one QP.

    It behaves as the chain of its ``primary`` chain's tip (``fk``, ``fk_jacobian``; the Jacobian
    has a column for every joint of the union, zero where the tip does not depend on it);
    :meth:`frame` is the same union seen from another chain's tip.

        both = ChainUnion([left, right])
        T, J = both.frame(1).fk_jacobian(q)   # the right tool frame, 6 x 15
    """

    def __init__(self, chains, primary: int = 0):
        self.chains = tuple(chains)
        joints: list[str] = []
        for c in self.chains:
            joints += [j for j in c.joints if j not in joints]
        self.joints = tuple(joints)
        self.n = len(joints)
        self.primary = primary
        self.tip = self.chains[primary].tip
        self.index = [np.array([joints.index(j) for j in c.joints]) for c in self.chains]

        def union(name: str) -> np.ndarray:
            values = {j: v for c in self.chains for j, v in zip(c.joints, getattr(c, name))}
            return np.array([values[j] for j in joints])

        self.lower, self.upper = union("lower"), union("upper")
        self.soft_lower, self.soft_upper = union("soft_lower"), union("soft_upper")
        self.velocity, self.continuous = union("velocity"), union("continuous")

    def frame(self, k: int) -> "ChainUnion":
        """The union seen from chain ``k``'s tip."""
        return ChainUnion(self.chains, k)

    def fk(self, q) -> np.ndarray:
        """The primary tip's pose (4x4) in the base frame."""
        q = np.asarray(q, float)
        return self.chains[self.primary].fk(q[self.index[self.primary]])

    def fk_jacobian(self, q) -> tuple[np.ndarray, np.ndarray]:
        """The primary tip's pose and its 6 x n Jacobian over the union's joints."""
        q = np.asarray(q, float)
        k = self.primary
        T, Jk = self.chains[k].fk_jacobian(q[self.index[k]])
        J = np.zeros((6, self.n))
        J[:, self.index[k]] = Jk
        return T, J

    def jacobian(self, q) -> np.ndarray:
        """The primary tip's 6 x n Jacobian over the union's joints."""
        return self.fk_jacobian(q)[1]

    def clip(self, q, soft: bool = True) -> np.ndarray:
        """``q`` clipped into the joint limits, the soft ones unless ``soft`` is False."""
        lo, hi = (self.soft_lower, self.soft_upper) if soft else (self.lower, self.upper)
        return np.clip(q, lo, hi)
