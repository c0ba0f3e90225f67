"""The negative log-likelihood of a step's goal and its Jacobian with respect to robot joints.

A goal is a product over reference objects l of N(f(l_T_o); mu_l, Sigma_l), and, for the
inverse terms of the SparTa skeleton, N(f(o_T_l); mu'_l, Sigma'_l), where o is the moved
object. Residuals live in the tangent space at the mean (``sparta_bt.skeleton``):
``r = (p - p_mu, log(R_mu^T R))``. Whitened by the Cholesky factor of each covariance,
the NLL is ``1/2 ||r_w||^2`` plus a constant, and a Gauss-Newton step needs ``r_w`` and its
Jacobian.

The moved object o is rigidly attached to the tool frame of the moving chain (o is the tool
frame itself while approaching a grasp): ``T_o = T_base . T_tool(q) . tool_T_o``. Its twist
in the world is ``(v_o, w) = (v - [p_o - p_tool]x w, w)`` from the tool's twist
``(v, w) = J(q) qdot``. For ``X = l_T_o`` the rotation error ``E = R_mu^T R_X`` moves by a
left perturbation ``R_mu^T R_l^T w``, so ``d log(E) = J_l^-1(log E) R_mu^T R_l^T w`` with
the inverse left Jacobian of SO(3) (:func:`so3_left_jacobian_inv`); the inverse term
``o_T_l`` follows the same way. Tests hold both against finite differences.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .. import geometry


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def so3_left_jacobian_inv(phi: np.ndarray) -> np.ndarray:
    """J_l^-1(phi): maps a left perturbation of R = exp(phi) to the change of phi.

    ``I - K/2 + c K^2`` with ``K = [phi]x``, ``K^2 = phi phi^T - |phi|^2 I`` and
    ``c = (1 - (th/2) cot(th/2)) / th^2`` (1/12 near zero), in floats: a control tick needs
    one per goal term, and numpy's small-array calls cost more than the arithmetic.
    """
    x, y, z = phi.tolist()
    t2 = x * x + y * y + z * z
    if t2 < 1e-12:
        c = 1.0 / 12.0
    else:
        half = 0.5 * math.sqrt(t2)
        c = (1.0 - half / math.tan(half)) / t2
    d = 1.0 - c * t2
    return np.array(
        (
            *(d + c * x * x, 0.5 * z + c * x * y, -0.5 * y + c * x * z),
            *(-0.5 * z + c * x * y, d + c * y * y, 0.5 * x + c * y * z),
            *(0.5 * y + c * x * z, -0.5 * x + c * y * z, d + c * z * z),
        )
    ).reshape(3, 3)


def so3_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector of one rotation matrix (fast path for control, in floats; scipy's near pi)."""
    (a, b, c), (d, e, f), (g, h, i) = R.tolist()
    cos = 0.5 * (a + e + i - 1.0)
    if cos > 1.0 - 1e-10:
        s = 0.5
    elif cos < -0.99:
        return geometry.rotation_log(R)
    else:
        th = math.acos(cos)
        s = 0.5 * th / math.sin(th)
    return np.array((s * (h - f), s * (c - g), s * (d - b)))


@functools.lru_cache(maxsize=1024)
def _whitening(cov: bytes, shape: tuple[int, ...]) -> tuple[np.ndarray, float]:
    """``L^-1`` (read-only) and the normalising constant for a covariance given as its bytes and shape: the same
    few covariances (a skeleton's, a via-point's) come back every control tick, so each is factored once."""
    c = np.frombuffer(cov, float).reshape(shape)
    L = np.linalg.cholesky(0.5 * (c + c.T))
    Linv = np.linalg.inv(L)
    Linv.flags.writeable = False
    return Linv, float(np.sum(np.log(np.diag(L))) + 3 * np.log(2 * np.pi))


@dataclass
class Term:
    """One Gaussian of the goal: the relative pose of the object to reference ``l`` (or its inverse)."""

    reference: str
    mean: np.ndarray  # 6D (xyz, rotation vector)
    cov: np.ndarray  # 6x6 tangent covariance
    inverse: bool = False  # True: the Gaussian is over o_T_l

    def __post_init__(self):
        self.mean = np.asarray(self.mean, float)
        self.cov = np.asarray(self.cov, float)
        self.M = geometry.from_6d(self.mean)
        self.RmT, self.pm = self.M[:3, :3].T.copy(), self.M[:3, 3].copy()
        self.Linv, self.const = _whitening(self.cov.tobytes(), self.cov.shape)

    @functools.cached_property
    def logdet(self) -> float:
        """``log det`` of the covariance: how uncertain the term is (computed once)."""
        return float(np.linalg.slogdet(self.cov)[1])

    def inverted(self) -> "Term":
        """The same Gaussian seen from the other side: over the inverse relative pose, to first order.

        With ``X = M exp`` of a residual ``r = (dp, phi)``, the residual of ``X^-1`` about
        ``M^-1`` is ``A r``, ``A = [[-R^T, -[R^T p]x], [0, -R]]`` (R, p of the mean), so its
        covariance is ``A cov A^T``.
        """
        R, p = self.M[:3, :3], self.M[:3, 3]
        A = np.zeros((6, 6))
        A[:3, :3] = -R.T
        A[:3, 3:] = -_skew(R.T @ p)
        A[3:, 3:] = -R
        return Term(self.reference, geometry.to_6d(geometry.inverse(self.M)), A @ self.cov @ A.T, not self.inverse)


class Goal:
    """A product of relative-pose Gaussians for one moved object (from a skeleton step, or built)."""

    def __init__(self, terms: list[Term]):
        if not terms:
            raise ValueError("a goal needs at least one term")
        self.terms = terms
        self.const = sum(t.const for t in terms)

    @classmethod
    def from_step(cls, step, obj: str, inverse_terms: bool = True, exclude=()) -> "Goal":
        """The goal of skeleton ``step`` for moved object ``obj``: a term per relative-pose goal of it
        (references in ``exclude`` left out), most certain first.

        With ``inverse_terms`` each adds its Gaussian over o_T_l, derived from the direct one
        (:meth:`Term.inverted`), so that a goal moved by editing its direct term moves whole.
        """
        goals = sorted(
            (g for g in step.goals if g.object == obj and g.reference not in exclude), key=lambda g: g.entropy
        )
        terms = [Term(g.reference, g.mean, g.cov) for g in goals]
        return cls(terms).with_inverses() if inverse_terms else cls(terms)

    def with_inverses(self) -> "Goal":
        """This goal and, for each of its direct terms, the inverted term (:meth:`Term.inverted`)."""
        return Goal([*self.terms, *(t.inverted() for t in self.terms if not t.inverse)])

    def residuals(self, T_o: np.ndarray, refs: dict[str, np.ndarray]) -> np.ndarray:
        """Whitened residuals (6 per term) of the object pose ``T_o`` given reference poses."""
        out = []
        for t in self.terms:
            X = geometry.relative(refs[t.reference], T_o)
            if t.inverse:
                X = geometry.inverse(X)
            r = np.concatenate([X[:3, 3] - t.M[:3, 3], so3_log(t.M[:3, :3].T @ X[:3, :3])])
            out.append(t.Linv @ r)
        return np.concatenate(out)

    def nll(self, T_o, refs) -> float:
        """Negative log-likelihood of the object pose ``T_o`` (4x4) given the reference poses ``refs``."""
        r = self.residuals(T_o, refs)
        return float(0.5 * r @ r + self.const)

    def residuals_and_twist_jacobian(self, T_o, refs) -> tuple[np.ndarray, np.ndarray]:
        """Whitened residuals and their Jacobian with respect to the object's world twist (v_o, w).

        Written with ``ndarray.dot``, which on 3x3 and 6x6 arrays costs a third of ``@``'s call.
        """
        m = len(self.terms)
        r = np.empty(6 * m)
        J = np.empty((6 * m, 6))
        Ro, po = T_o[:3, :3], T_o[:3, 3]
        rk = np.empty(6)
        Bd, Bi = np.zeros((6, 6)), np.zeros((6, 6))  # a term's unwhitened Jacobian [[lin, x], [0, rot]], x = 0 in Bd
        for k, t in enumerate(self.terms):
            Tl = refs[t.reference]
            Rl, pl = Tl[:3, :3], Tl[:3, 3]
            if not t.inverse:
                RlT = Rl.T
                A = t.RmT.dot(RlT)
                phi = so3_log(A.dot(Ro))
                rk[:3] = RlT.dot(po - pl) - t.pm
                B = Bd
                B[:3, :3] = RlT
                B[3:, 3:] = so3_left_jacobian_inv(phi).dot(A)
            else:
                RoT = Ro.T
                A = t.RmT.dot(RoT)
                phi = so3_log(A.dot(Rl))
                d = pl - po
                rk[:3] = RoT.dot(d) - t.pm
                B = Bi
                B[:3, :3] = -RoT
                B[:3, 3:] = RoT.dot(_skew(d))
                B[3:, 3:] = -so3_left_jacobian_inv(phi).dot(A)
            rk[3:] = phi
            r[6 * k : 6 * k + 6] = t.Linv.dot(rk)
            J[6 * k : 6 * k + 6] = t.Linv.dot(B)
        return r, J


class AttachedObject:
    """The moved object o on a chain: ``T_o = base . fk(q) . tool_T_o``, with its joint Jacobian.

    ``base`` and ``tool_T_o`` are fixed once it is made (a new placement is a new object): a chain that runs on
    Pinocchio then gives o's pose and both Jacobians from one placed model (:meth:`~sparta_bt.robot.pinocchio_chain.
    PinocchioChain.placed`), with no numpy after it.
    """

    def __init__(self, chain, base: np.ndarray | None = None, tool_T_o: np.ndarray | None = None):
        self.chain = chain
        self.base = np.eye(4) if base is None else np.array(base, float)
        self.tool_T_o = np.eye(4) if tool_T_o is None else np.array(tool_T_o, float)
        self.base.flags.writeable = self.tool_T_o.flags.writeable = False
        self._placed = None  # the chain's Pinocchio model placed at base, with o on its tip: made on first use

    def pose(self, q) -> np.ndarray:
        """World pose (4x4) of the object at joint positions ``q``."""
        return self.base @ self.chain.fk(q) @ self.tool_T_o

    def pose_and_jacobian(self, q, with_tool: bool = False):
        """World pose of o and the 6 x n Jacobian of its twist (v_o, w) in the world frame
        (and, with ``with_tool``, the tool frame's own world Jacobian)."""
        placed = self._placed
        if placed is None and getattr(self.chain, "engine", None) is not None:
            placed = self._placed = self.chain.engine.placed(self.base, self.tool_T_o)
        if placed is not None:
            To, Jo, Jtool = placed(q)
            return (To, Jo, Jtool) if with_tool else (To, Jo)
        T, J = self.chain.fk_jacobian(q)
        Jtool = (self.base[:3, :3] @ J.reshape(2, 3, -1)).reshape(J.shape)  # linear and angular rows rotated at once
        Tw = self.base @ T
        To = Tw @ self.tool_T_o
        Jo = Jtool.copy()
        d = To[:3, 3] - Tw[:3, 3]
        w = Jtool[3:]
        Jo[0] -= d[1] * w[2] - d[2] * w[1]  # v_o = v - d x w, row by row ([d]x @ w costs more)
        Jo[1] -= d[2] * w[0] - d[0] * w[2]
        Jo[2] -= d[0] * w[1] - d[1] * w[0]
        return (To, Jo, Jtool) if with_tool else (To, Jo)


class _TwoTips(AttachedObject):
    """A frame moved on a :class:`~sparta_bt.robot.chain.ChainUnion`, and the union's other tip
    ``frame``, which :meth:`coupling` keeps at :meth:`target` within ``sd`` (m, rad)."""

    def __init__(self, union, base, tool_T_o, frame: int, sd=(1e-4, 1e-3)):
        super().__init__(union, base, tool_T_o)
        self.other = union.frame(frame)
        self.w = np.array([1.0 / sd[0]] * 3 + [1.0 / sd[1]] * 3)

    def _world(self, chain, q) -> tuple[np.ndarray, np.ndarray]:
        T, J = chain.fk_jacobian(q)
        Rb = self.base[:3, :3]
        return self.base @ T, np.vstack([Rb @ J[:3], Rb @ J[3:]])

    def target(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Where the other tip must be (4x4, world) and the Jacobian of that frame's twist (6 x n)."""
        raise NotImplementedError

    def coupling(self, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Whitened residuals (6) of the other tip from its target, their joint Jacobian (6 x n) and the
        other tip's world Jacobian (6 x n, for its speed limit)."""
        TB, JB = self._world(self.other, q)
        T, Jt = self.target(q)
        e = np.concatenate([TB[:3, 3] - T[:3, 3], so3_log(TB[:3, :3] @ T[:3, :3].T)])
        return self.w * e, self.w[:, None] * (JB - Jt), JB


class HeldBetween(_TwoTips):
    """An object held by two tool frames of one :class:`~sparta_bt.robot.chain.ChainUnion`: it moves
    with the union's primary tip, and :meth:`coupling` keeps the other tip (``frame``) where it holds
    it, at ``primary_T_other`` (4x4) in the primary tool frame, within ``sd`` (m, rad)."""

    def __init__(self, union, base, tool_T_o, frame: int, primary_T_other, sd=(1e-4, 1e-3)):
        super().__init__(union, base, tool_T_o, frame, sd)
        self.primary_T_other = np.asarray(primary_T_other, float)

    def target(self, q) -> tuple[np.ndarray, np.ndarray]:
        """On the primary tool, at ``primary_T_other``: it moves with the primary tip."""
        TA, JA = self._world(self.chain, q)
        T = TA @ self.primary_T_other
        Jt = JA.copy()
        Jt[:3] -= _skew(T[:3, 3] - TA[:3, 3]) @ JA[3:]
        return T, Jt


class Pinned(_TwoTips):
    """A frame moved on a :class:`~sparta_bt.robot.chain.ChainUnion` while another tip (``frame``) is kept
    at its world pose ``T`` (4x4) within ``sd`` (m, rad): one hand backs off, the other holds still."""

    def __init__(self, union, base, tool_T_o, frame: int, T, sd=(1e-4, 1e-3)):
        super().__init__(union, base, tool_T_o, frame, sd)
        self.T = np.asarray(T, float)

    def target(self, q) -> tuple[np.ndarray, np.ndarray]:
        """``T``, which does not move."""
        return self.T, np.zeros((6, self.chain.n))


def residuals_and_jacobian(goal: Goal, obj: AttachedObject, q, refs, with_tool: bool = False):
    """Whitened residuals and their joint Jacobian for configuration ``q``; o's pose (and the tool Jacobian)."""
    To, Jo, Jtool = obj.pose_and_jacobian(q, with_tool=True)
    r, Jt = goal.residuals_and_twist_jacobian(To, refs)
    J = Jt.dot(Jo)
    return (r, J, To, Jtool) if with_tool else (r, J, To)
