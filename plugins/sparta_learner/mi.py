"""Windowed multivariate-normal mutual information between object trajectories (SparTa IV-A).

For objects i and j and a window of ``w`` frames ending at t, fit normals to the window's
samples of f(T) (position and rotation vector, or position only) and take

    MI(i, j)_t = 1/2 log( det(S_i) det(S_j) / det(S_ij) ),

where S_ij is the joint covariance. MI is defined only where both objects are visible in
every frame of the window; elsewhere it is 0.

**Observation-noise floor.** A window of 8 samples barely determines a 6x6 (or 12x12 joint)
covariance, and a static object's covariance is nearly singular, so the plain estimate is
large even for unrelated static objects. Every covariance is therefore regularised with a
per-object floor: ``S + diag(floor_i)`` for each object's block. The floor is estimated from
the data as ``floor_scale`` times each object's observation-noise variance (from the median
absolute second difference of its trajectory, a robust estimate that motion at the
recording's rate hardly disturbs), and never below ``min_floor``. With this floor the MI of
unrelated static objects is near 0 while a carried object and its hand stay far above
alpha_MI (``tests/test_mi.py`` measures both on noisy trajectories).

**Exact pruning.** Under the floor, MI(i, j) <= 1/2 log det(I + D_i^-1 S_i) <=
d/2 log(1 + tr(D_i^-1 S_i) / d) (the conditional covariance of i given j is at least its
floor D_i). Windows where this bound is below the threshold for either object cannot reach
it, so only the others are computed (``threshold``); pass ``threshold=None`` to compute MI
for every visible window. :func:`windowed_mi_naive` is the straightforward per-window
implementation the benchmark compares against.
"""
from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.spatial.transform import Rotation

POS_MIN_FLOOR = 1e-6   # m^2: (1 mm)^2
ROT_MIN_FLOOR = 1e-4   # rad^2: (0.57 deg)^2
FLOOR_SCALE = 10.0


def unwrap_rotvec(rv: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Rotation vectors ``(T, O, 3)`` made continuous over time (axis*(angle + 2 pi k)).

    ``as_rotvec`` keeps angles in [0, pi], so a rotation crossing pi jumps from +pi*axis to
    -pi*axis; such a jump would look like motion. Each frame takes the equivalent vector
    closest to the previous visible one.
    """
    out = rv.copy()
    T = rv.shape[0]
    big = np.linalg.norm(rv, axis=-1) > 2.0   # only angles this close to pi can wrap
    objs = np.flatnonzero((big & mask).any(axis=0))
    if T < 2 or not len(objs):
        return out
    out[:, objs] = _unwrap(rv[:, objs], mask[:, objs])
    return out


def _unwrap(rv: np.ndarray, mask: np.ndarray) -> np.ndarray:
    out = rv.copy()
    T = rv.shape[0]
    last = out[0].copy()
    for t in range(1, T):
        v = out[t]
        ang = np.linalg.norm(v, axis=-1, keepdims=True)
        axis = np.where(ang > 1e-9, v / np.maximum(ang, 1e-12), 0.0)
        k = np.round((np.sum(axis * last, axis=-1, keepdims=True) - ang) / (2 * np.pi))
        cand = v + axis * (2 * np.pi * k)
        better = np.linalg.norm(cand - last, axis=-1) < np.linalg.norm(v - last, axis=-1)
        out[t] = np.where((better & mask[t])[:, None], cand, v)
        last = np.where(mask[t][:, None], out[t], last)
    return out


def features(demo, positions_only: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """f(T) per frame and object, ``(T, O, 3 or 6)``, zero where hidden; and the visibility mask."""
    mask = np.asarray(demo.visible)
    poses = np.where(mask[..., None, None], demo.poses, np.eye(4))
    pos = poses[..., :3, 3]
    if positions_only:
        return np.where(mask[..., None], pos, 0.0), mask
    T, O = mask.shape
    rv = Rotation.from_matrix(poses[..., :3, :3].reshape(-1, 3, 3)).as_rotvec().reshape(T, O, 3)
    rv = unwrap_rotvec(rv, mask)
    x = np.concatenate([pos, rv], axis=-1)
    return np.where(mask[..., None], x, 0.0), mask


def noise_variance(x: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Robust per-object, per-dimension observation-noise variance ``(O, d)``.

    For white noise of variance s^2, the second difference x[t+1] - 2 x[t] + x[t-1] has
    variance 6 s^2; its median absolute value / 0.6745 estimates its standard deviation.
    """
    T, O, d = x.shape
    if T < 3:
        return np.zeros((O, d))
    dd = x[2:] - 2 * x[1:-1] + x[:-2]
    ok = mask[2:] & mask[1:-1] & mask[:-2]
    out = np.zeros((O, d))
    for o in range(O):
        if ok[:, o].sum() >= 3:
            mad = np.median(np.abs(dd[ok[:, o], o]), axis=0)
            out[o] = (mad / 0.6745) ** 2 / 6.0
    return out


def noise_floor(x: np.ndarray, mask: np.ndarray, floor_scale: float = FLOOR_SCALE,
                min_floor: tuple[float, float] = (POS_MIN_FLOOR, ROT_MIN_FLOOR)) -> np.ndarray:
    """The per-object diagonal floor ``(O, d)`` added to window covariances (see module doc).

    Position dimensions share one value per object (the mean over x, y, z), as do rotation
    dimensions, so the floor does not depend on the orientation of the world frame.
    """
    var = noise_variance(x, mask)
    d = x.shape[-1]
    out = np.empty_like(var)
    out[:, :3] = np.maximum(min_floor[0], floor_scale * var[:, :3].mean(axis=1, keepdims=True))
    if d > 3:
        out[:, 3:] = np.maximum(min_floor[1], floor_scale * var[:, 3:].mean(axis=1, keepdims=True))
    return out


def window_stats(x: np.ndarray, mask: np.ndarray, w: int):
    """Centred windows, per-object covariances and whole-window visibility, for windows ending at t.

    Returns ``xc (T-w+1, O, w, d)``, ``cov (T-w+1, O, d, d)`` and ``full (T-w+1, O)``; row k
    is the window ending at frame ``k + w - 1``.
    """
    xw = np.moveaxis(sliding_window_view(x, w, axis=0), -1, -2)   # (K, O, w, d)
    full = sliding_window_view(mask, w, axis=0).all(axis=-1)      # (K, O)
    xc = xw - xw.mean(axis=2, keepdims=True)
    cov = np.einsum("kowi,kowj->koij", xc, xc) / (w - 1)
    return xc, cov, full


def windowed_mi(x, mask, floor, w: int, pairs, threshold: float | None = None) -> np.ndarray:
    """MI ``(T, P)`` for the object ``pairs`` (P, 2), 0 where undefined (or provably below threshold)."""
    T, O, d = x.shape
    pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
    out = np.zeros((T, len(pairs)))
    if T < w or not len(pairs):
        return out
    xc, cov, full = window_stats(x, mask, w)
    K = xc.shape[0]
    D = floor[None, :, :]                                            # (1, O, d)
    covf = cov + np.einsum("koi,ij->koij", np.broadcast_to(D, (K, O, d)), np.eye(d))
    ld_i = np.linalg.slogdet(covf)[1]                               # (K, O)
    i, j = pairs[:, 0], pairs[:, 1]
    cand = full[:, i] & full[:, j]
    if threshold is not None:
        bound = 0.5 * d * np.log1p(np.einsum("koii->ko", cov / D[..., None]) / d)   # (K, O)
        cand &= (bound[:, i] >= threshold) & (bound[:, j] >= threshold)
    k, p = np.nonzero(cand)
    if not len(k):
        return out
    a, b = xc[k, i[p]], xc[k, j[p]]                                  # (n, w, d)
    joint = np.concatenate([a, b], axis=-1)
    cj = np.einsum("nwi,nwj->nij", joint, joint) / (w - 1)
    cj += np.einsum("ni,ij->nij", np.concatenate([floor[i[p]], floor[j[p]]], axis=-1), np.eye(2 * d))
    mi = 0.5 * (ld_i[k, i[p]] + ld_i[k, j[p]] - np.linalg.slogdet(cj)[1])
    out[k + w - 1, p] = np.maximum(mi, 0.0)
    return out


def windowed_mi_naive(x, mask, floor, w: int, pairs) -> np.ndarray:
    """The same MI, window by window with ``np.cov`` and ``np.linalg.det`` (for reference)."""
    T, O, d = x.shape
    out = np.zeros((T, len(pairs)))
    for p, (i, j) in enumerate(pairs):
        for t in range(w - 1, T):
            s = slice(t - w + 1, t + 1)
            if not (mask[s, i].all() and mask[s, j].all()):
                continue
            joint = np.cov(np.concatenate([x[s, i], x[s, j]], axis=1), rowvar=False)
            joint += np.diag(np.concatenate([floor[i], floor[j]]))
            mi = 0.5 * np.log(np.linalg.det(joint[:d, :d]) * np.linalg.det(joint[d:, d:]) / np.linalg.det(joint))
            out[t, p] = max(mi, 0.0)
    return out
