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
    if len(seen) != chain.n or not np.allclose(pending, np.eye(4)):
        return None  # a chain with no joint of its own, or one ending in a held joint: not worth it
    return PinocchioChain(segments, chain.tail.copy(), chain.n)
