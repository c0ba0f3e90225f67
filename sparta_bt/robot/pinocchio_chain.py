"""A chain's forward kinematics and Jacobian through Pinocchio, when it is installed.

:class:`~.chain.KinematicChain` builds its segments from the robot model (loaded through
yourdfpy); this module turns them into a Pinocchio model of one branch (each joint at the
constant placement before it, about its axis, the tip as a frame after the last) and
evaluates it in C++: FK and the 6 x n Jacobian in a few microseconds instead of tens. The
numpy chain stays the reference it is tested against (``tests/test_robot.py``) and the
fallback where Pinocchio is not installed (``pip install sparta-bt[fast]``) or the chain has
mimic joints.
"""

from __future__ import annotations

import numpy as np


def available() -> bool:
    """Whether Pinocchio can be imported."""
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return False
    return True


class PinocchioChain:
    """FK and Jacobian of a chain's tip by Pinocchio: ``segments`` are ``(placement 4x4, prismatic, axis, column)``
    per joint, ``tail`` the tip's pose after the last joint, ``n`` the chain's joints (:func:`build` makes one)."""

    def __init__(self, segments, tail, n: int):
        import pinocchio as pin

        self.args = (segments, tail, n)
        self.pin = pin
        m = pin.Model()
        parent, cols = 0, list[int]()
        for M, prismatic, axis, k in segments:
            jm = pin.JointModelPrismaticUnaligned(axis) if prismatic else pin.JointModelRevoluteUnaligned(axis)
            parent = m.addJoint(parent, jm, pin.SE3(M[:3, :3].copy(), M[:3, 3].copy()), f"joint{len(cols)}")
            m.appendBodyToJoint(parent, pin.Inertia.Zero(), pin.SE3.Identity())
            cols.append(k)
        self.frame = m.addFrame(
            pin.Frame("tip", parent, 0, pin.SE3(tail[:3, :3].copy(), tail[:3, 3].copy()), pin.FrameType.OP_FRAME)
        )
        self.model, self.data = m, m.createData()
        self.cols = np.array(cols, int)
        self.n = n
        self.identity = bool(np.array_equal(self.cols, np.arange(self.n)))

    def __reduce__(self):
        return PinocchioChain, self.args  # Pinocchio's objects do not pickle: a copy builds its own

    def _q(self, q):
        q = np.asarray(q, float)
        return q if self.identity else q[self.cols]

    def fk(self, q) -> np.ndarray:
        """The tip's pose (4x4) in the base frame."""
        pin = self.pin
        pin.forwardKinematics(self.model, self.data, self._q(q))
        return pin.updateFramePlacement(self.model, self.data, self.frame).homogeneous

    def fk_jacobian(self, q) -> tuple[np.ndarray, np.ndarray]:
        """The tip's pose and its 6 x n geometric Jacobian (linear rows first) in the base frame."""
        pin = self.pin
        Jp = pin.computeFrameJacobian(self.model, self.data, self._q(q), self.frame, pin.LOCAL_WORLD_ALIGNED)
        T = pin.updateFramePlacement(self.model, self.data, self.frame).homogeneous
        if self.identity:
            return T, Jp
        J = np.zeros((6, self.n))
        J[:, self.cols] = Jp
        return T, J

    def placed(self, base, tip_T_o) -> "PlacedChain":
        """This chain with its base at ``base`` (4x4, in the world) and a frame o at ``tip_T_o`` (4x4) in the tip's."""
        return PlacedChain(self, base, tip_T_o)


class PlacedChain:
    """A :class:`PinocchioChain` placed in the world, carrying a frame o on its tip: called with ``q``, it gives o's
    world pose and the world Jacobians (linear rows first, of the frames' origins) of o and of the tip, in one pass.

    The placement is folded into a copy of the model (the base into the first joint's placement, o as a frame on
    the last joint), so the world frame is Pinocchio's own and nothing is multiplied in numpy afterwards.
    """

    def __init__(self, chain: PinocchioChain, base, tip_T_o):
        pin = chain.pin
        self.pin, self.chain = pin, chain
        m = chain.model.copy()
        base, tip_T_o = np.asarray(base, float), np.asarray(tip_T_o, float)
        m.jointPlacements[1] = pin.SE3(base[:3, :3].copy(), base[:3, 3].copy()) * m.jointPlacements[1]
        tip = m.frames[chain.frame]
        o = tip.placement * pin.SE3(tip_T_o[:3, :3].copy(), tip_T_o[:3, 3].copy())
        self.o = m.addFrame(pin.Frame("o", tip.parentJoint, chain.frame, o, pin.FrameType.OP_FRAME))
        self.model, self.data = m, m.createData()
        self.args = (chain, base.copy(), tip_T_o.copy())

    def __reduce__(self):
        return PlacedChain, self.args  # as the chain's: a copy places its own model

    def __call__(self, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(T_o, J_o, J_tip)``: o's world pose (4x4) and the 6 x n world Jacobians of o and of the tip."""
        pin, m, d, c = self.pin, self.model, self.data, self.chain
        pin.computeJointJacobians(m, d, c._q(q))
        Jo = pin.getFrameJacobian(m, d, self.o, pin.LOCAL_WORLD_ALIGNED)
        Jt = pin.getFrameJacobian(m, d, c.frame, pin.LOCAL_WORLD_ALIGNED)
        To = pin.updateFramePlacement(m, d, self.o).homogeneous
        if c.identity:
            return To, Jo, Jt
        Jo2, Jt2 = np.zeros((6, c.n)), np.zeros((6, c.n))
        Jo2[:, c.cols], Jt2[:, c.cols] = Jo, Jt
        return To, Jo2, Jt2


def build(chain) -> PinocchioChain | None:
    """A :class:`PinocchioChain` for ``chain``, or None: Pinocchio is not installed, or a joint of the chain moves
    other than one-to-one with a joint of its own (a mimic, a joint of the path held fixed is folded in)."""
    if not available():
        return None
    segments, pending, seen = [], np.eye(4), set()
    for M0, kind, axis, K, K2, k, mult, off, default in chain.segments:
        prismatic = kind == "prismatic"
        if k is None:  # held at a fixed value: a constant motion, folded into the next placement
            qv = mult * default + off
            motion = np.eye(4)
            if prismatic:
                motion[:3, 3] = axis * qv
            else:
                motion[:3, :3] += np.sin(qv) * K + (1.0 - np.cos(qv)) * K2
            pending = pending @ M0 @ motion
            continue
        if mult != 1.0 or off != 0.0 or k in seen:
            return None
        seen.add(k)
        segments.append((pending @ M0, prismatic, axis, k))
        pending = np.eye(4)
    if not seen or len(seen) != chain.n or not np.allclose(pending, np.eye(4)):
        return None  # a chain with no joint of its own, or one ending in a held joint: not worth it
    return PinocchioChain(segments, chain.tail.copy(), chain.n)
