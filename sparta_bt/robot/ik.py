"""Inverse kinematics on a numpy chain: damped least squares within joint limits.

Used for reachability checks and as a seed for planning; the controller proper is the
likelihood QP in ``sparta_bt.control``.
"""

from __future__ import annotations

import numpy as np

from .. import geometry


def pose_error(T, target) -> np.ndarray:
    """(position error, rotation vector of R_target R^T) as a 6-vector in the base frame."""
    dp = target[:3, 3] - T[:3, 3]
    dr = geometry.rotation_log(target[:3, :3] @ T[:3, :3].T)
    return np.concatenate([dp, dr])


def solve(
    chain,
    target: np.ndarray,
    q0=None,
    iters: int = 200,
    damping: float = 1e-3,
    restarts: int = 8,
    tol_pos: float = 1e-3,
    tol_rot: float = np.radians(0.5),
    seed: int = 0,
    rot_weight: float = 0.3,
):
    """Joint values reaching ``target`` (4x4, base frame): ``(q, ok, pos_err_m, rot_err_rad)``.

    Starts from ``q0`` (default the home pose), then from random configurations; keeps the
    best. Joint values stay within the soft limits.
    """
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(chain.soft_lower), chain.soft_lower, -np.pi)
    hi = np.where(np.isfinite(chain.soft_upper), chain.soft_upper, np.pi)
    starts = [chain.model.home_vector(chain.joints) if q0 is None else np.asarray(q0, float)]
    starts += [rng.uniform(lo, hi) for _ in range(restarts)]
    W = np.diag([1, 1, 1, rot_weight, rot_weight, rot_weight])
    best: tuple | None = None
    for q in starts:
        q = np.clip(q, lo, hi)
        for _ in range(iters):
            T, J = chain.fk_jacobian(q)
            e = pose_error(T, target)
            if np.linalg.norm(e[:3]) < tol_pos and np.linalg.norm(e[3:]) < tol_rot:
                break
            Jw, ew = W @ J, W @ e
            dq = Jw.T @ np.linalg.solve(Jw @ Jw.T + damping * np.eye(6), ew)
            step = np.max(np.abs(dq))
            q = np.clip(q + dq * min(1.0, 0.4 / max(step, 1e-12)), lo, hi)
        e = pose_error(chain.fk(q), target)
        cand = (np.linalg.norm(e[:3]), np.linalg.norm(e[3:]), q)
        if best is None or cand[0] + 0.1 * cand[1] < best[0] + 0.1 * best[1]:
            best = cand
        if best[0] < tol_pos and best[1] < tol_rot:
            break
    assert best is not None  # starts is never empty
    pe, re, q = best
    return q, bool(pe < tol_pos * 5 and re < tol_rot * 5), float(pe), float(re)
