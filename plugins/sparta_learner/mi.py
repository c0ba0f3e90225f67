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
alpha_MI (``tests/test_sparta_learner.py`` measures both on noisy trajectories).

**Exact pruning.** :func:`mi_bound` bounds the floored MI of a pair from each object's
own window statistics (how far its sample covariance rises above its floor), and
:func:`direction_bound` bounds it again where one of the two moves, from how much of the
other's spread lies along the direction of that motion. Windows where a bound is below the
threshold cannot reach it, so only the others are computed (``threshold``); pass
``threshold=None`` to compute MI for every visible window. :func:`windowed_mi_naive` is the straightforward per-window
implementation the benchmark compares against.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from sparta_bt.geometry import norm3, rotation_log_between
from sparta_bt.learn.stats import median

POS_MIN_FLOOR = 1e-6  # m^2: (1 mm)^2
ROT_MIN_FLOOR = 1e-4  # rad^2: (0.57 deg)^2
FLOOR_SCALE = 10.0


def unwrap_rotvec(rv: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Rotation vectors ``(T, O, 3)`` made continuous over time (axis*(angle + 2 pi k)).

    ``as_rotvec`` keeps angles in [0, pi], so a rotation crossing pi jumps from +pi*axis to
    -pi*axis; such a jump would look like motion. Each frame takes the equivalent vector
    closest to the previous visible one.
    """
    out = rv.copy()
    T = rv.shape[0]
    big = norm3(rv) > 2.0  # only angles this close to pi can wrap
    objs = np.flatnonzero((big & mask).any(axis=0))
    if T < 2 or not len(objs):
        return out
    out[:, objs] = _unwrap(rv[:, objs], mask[:, objs])
    return out


UNWRAP_SWEEPS = 8  # whole-trajectory passes of _unwrap before it finishes frame by frame (the BoxED scenes need 3)


def _unwrap(rv: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """:func:`_unwrap_frames`, the same values, in a few passes over the whole trajectory.

    Each frame's choice depends on the previous visible frame's: a recurrence that a loop
    over frames computes one frame at a time, with a few numpy calls per frame (most of the
    learner's time on long recordings of objects that turn). Here a guess solves the
    recurrence in whole arrays, taking each rotation vector to lie on the previous visible
    one's axis or its opposite (:class:`_Branches`). A pass then recomputes every frame's
    choice from the frame it follows, with the loop's own step (:func:`_choice`).
    If no frame changes, every frame is what the loop makes of the frame before it, and
    that has one solution: the loop's. Otherwise the first changed frame is now right (the
    frames before it were), and the guess starts again from it: a guess goes wrong only
    where the axis turns far between two visible frames (an object seen again after a
    while), so there are few passes. After ``UNWRAP_SWEEPS`` the loop finishes the rest.
    """
    T = rv.shape[0]
    br = _Branches(rv, mask)
    out = br.guess(rv.copy(), 0)
    for _ in range(UNWRAP_SWEEPS):
        new = _unwrap_step(rv, mask, out[br.prev, br.cols])
        changed = np.flatnonzero((new.view(np.int64) != out.view(np.int64)).any(axis=(1, 2)))  # bits: -0.0, NaN
        if not len(changed):
            return out
        t = int(changed[0])
        out[t] = new[t]
        if t + 1 < T:
            out = br.guess(out, t)
    return _unwrap_frames(rv, mask, out, t + 1)


class _Branches:
    """The guess of :func:`_unwrap`: frame t's vector is ``axis_t (ang_t + 2 pi k_t)``.

    With the previous visible frame's on the same axis or the opposite one (``s_t = +-1``),
    the loop's choice is ``k_t = s_t k_prev + round((s_t ang_prev - ang_t) / 2 pi)``: a linear
    recurrence, solved with a running product of the signs and a running sum.
    """

    def __init__(self, rv, mask):
        T, O = mask.shape
        counts = mask.copy()
        counts[0] = True  # the loop starts from frame 0, seen or not
        at = np.where(counts, np.arange(T)[:, None], 0)
        self.last = np.maximum.accumulate(at, axis=0)  # the latest frame each frame's choice carries on from
        self.prev = np.zeros_like(at)
        self.prev[1:] = self.last[:-1]  # the frame whose choice frame t follows
        self.cols = np.arange(O)
        self.rv, self.mask = rv, mask
        self.ang = norm3(rv, keepdims=True)
        self.axis = np.where(self.ang > 1e-9, rv / np.maximum(self.ang, 1e-12), 0.0)
        a_prev, ang_prev = self.axis[self.prev, self.cols], self.ang[self.prev, self.cols][..., 0]
        self.s = np.where(np.sum(self.axis * a_prev, axis=-1) < 0, -1.0, 1.0)
        self.j = np.round((self.s * ang_prev - self.ang[..., 0]) / (2 * np.pi))
        self.s[~mask], self.j[~mask] = 1.0, 0.0  # a hidden frame keeps the branch for the next visible one

    def guess(self, out: np.ndarray, t0: int) -> np.ndarray:
        """``out`` with the frames after ``t0`` guessed, carrying on from the branch of frame ``t0``'s choice."""
        q = self.last[t0]  # per object, the frame that choice is
        v, a = self.rv[q, self.cols], self.axis[q, self.cols]
        k0 = np.round(np.sum((out[q, self.cols] - v) * a, axis=-1) / (2 * np.pi))
        s, j = self.s[t0:].copy(), self.j[t0:].copy()
        s[0], j[0] = 1.0, k0
        S = np.cumprod(s, axis=0)
        k = (S * np.cumsum(S * j, axis=0))[1:]
        rv, axis, mask = self.rv[t0 + 1 :], self.axis[t0 + 1 :], self.mask[t0 + 1 :]
        out[t0 + 1 :] = np.where((mask & (k != 0))[..., None], rv + axis * (2 * np.pi * k)[..., None], rv)
        return out


def _choice(v: np.ndarray, seen: np.ndarray, last: np.ndarray) -> np.ndarray:
    """Each vector of ``v`` ``(..., 3)`` as it is unwrapped after ``last``: the equivalent vector
    ``axis (angle + 2 pi k)`` closest to it, where ``seen``; ``v`` itself elsewhere. The one step of
    the loop (:func:`_unwrap_frames`) and of every pass over whole arrays (:func:`_unwrap_step`)."""
    ang = norm3(v, keepdims=True)
    axis = np.where(ang > 1e-9, v / np.maximum(ang, 1e-12), 0.0)
    k = np.round((np.sum(axis * last, axis=-1, keepdims=True) - ang) / (2 * np.pi))
    cand = v + axis * (2 * np.pi * k)
    better = norm3(cand - last) < norm3(v - last)
    return np.where((better & seen)[..., None], cand, v)


def _unwrap_step(rv, mask, last) -> np.ndarray:
    """Every frame's choice given ``last`` ``(T, O, 3)``, the vector each one follows (frame 0 as it is)."""
    out = _choice(rv, mask, last)
    out[0] = rv[0]
    return out


def _unwrap_frames(rv: np.ndarray, mask: np.ndarray, out: np.ndarray | None = None, start: int = 1) -> np.ndarray:
    """The unwrapping, frame by frame: each frame takes the equivalent vector closest to the
    previous visible one. From frame ``start`` on, where ``out`` holds the frames before it."""
    out = rv.copy() if out is None else out.copy()
    T = rv.shape[0]
    start = max(start, 1)
    seen = mask[1:start][::-1]  # the last visible frame before start, else frame 0
    last = out[0].copy()
    for o in range(rv.shape[1]):
        hit = np.flatnonzero(seen[:, o])
        if len(hit):
            last[o] = out[start - 1 - hit[0], o]
    for t in range(start, T):
        out[t] = _choice(rv[t], mask[t], last)
        last = np.where(mask[t][:, None], out[t], last)
    return out


def features(demo, positions_only: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """f(T) per frame and object, ``(T, O, 3 or 6)``, zero where hidden; and the visibility mask.

    The rotation part is the rotation vector of each object's orientation relative to its
    first observed orientation, ``log(R_0^T R_t)``: the same rotation vector chart as
    ``log(R_t)`` up to a fixed rotation of the object's frames, but centred on where the
    object starts, so that resting objects sit far from the chart's cut at pi and the
    window statistics do not depend on how the world frame happens to be oriented.
    """
    mask = np.asarray(demo.visible)
    poses = demo.poses if mask.all() else np.where(mask[..., None, None], demo.poses, np.eye(4))
    pos = poses[..., :3, 3]
    if positions_only:
        return np.where(mask[..., None], pos, 0.0), mask
    T, O = mask.shape
    first = np.argmax(mask, axis=0)  # each object's first visible frame
    R0 = poses[first, np.arange(O), :3, :3]  # (O, 3, 3)
    rv = rotation_log_between(R0, poses[..., :3, :3])  # log(R_0^T R_t), (T, O, 3)
    rv = unwrap_rotvec(rv, mask)
    x = np.empty((T, O, 6))
    x[..., :3], x[..., 3:] = pos, rv
    if not mask.all():
        x[~mask] = 0.0
    return x, mask


def second_differences(x: np.ndarray) -> np.ndarray:
    """|x[t+1] - 2 x[t] + x[t-1]| ``(O, d, T - 2)`` of ``x (T, O, d)``, frames last (each median runs along them)."""
    xt = np.ascontiguousarray(x.transpose(1, 2, 0))
    return np.abs(xt[..., 2:] - 2 * xt[..., 1:-1] + xt[..., :-2])


def noise_variance(x: np.ndarray, mask: np.ndarray, dd: np.ndarray | None = None) -> np.ndarray:
    """Robust per-object, per-dimension observation-noise variance ``(O, d)``.

    For white noise of variance s^2, the second difference x[t+1] - 2 x[t] + x[t-1] has
    variance 6 s^2; its median absolute value / 0.6745 estimates its standard deviation.
    ``dd`` is :func:`second_differences` of ``x``, where the caller has it already (for
    another ``mask``).
    """
    T, O, d = x.shape
    if T < 3:
        return np.zeros((O, d))
    dd = second_differences(x) if dd is None else dd
    ok = mask[2:] & mask[1:-1] & mask[:-2]
    out = np.zeros((O, d))
    seen = ok.all(axis=0)
    whole = np.flatnonzero(seen)  # objects seen throughout: one median for all of them
    if len(whole) and T - 2 >= 3:
        out[whole] = (median(dd[whole]) / 0.6745) ** 2 / 6.0
    some = np.flatnonzero(~seen & (ok.sum(axis=0) >= 3))
    if len(some):
        out[some] = (_median_where(dd[some], ok[:, some].T) / 0.6745) ** 2 / 6.0
    return out


def _median_where(a: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """The median of each row of ``a (m, d, n)`` over the entries ``ok (m, n)`` marks (each row has some), by one partition.

    The entries left out become -inf and +inf, as many -inf as put every row's median (or the
    upper of its two middle entries) at position n // 2; one partition there finds them all,
    and the lower middle entry is the largest before it. The same values as
    :func:`~sparta_bt.learn.stats.median` of each row's marked entries.
    """
    n = a.shape[-1]
    n_in = ok.sum(axis=1)
    out_ = ~ok
    low = out_ & (np.cumsum(out_, axis=1) <= (n // 2 - n_in // 2)[:, None])
    a = np.where(low[:, None], -np.inf, np.where(ok[:, None], a, np.inf))
    part = np.partition(a, n // 2, axis=-1)
    hi = part[..., n // 2]
    if not (n_in % 2 == 0).any():
        return hi.copy()
    lo = part[..., : n // 2].max(axis=-1)
    return np.where((n_in % 2 == 1)[:, None], hi, (lo + hi) / 2)


def noise_floor(
    x: np.ndarray,
    mask: np.ndarray,
    floor_scale: float = FLOOR_SCALE,
    min_floor: tuple[float, float] = (POS_MIN_FLOOR, ROT_MIN_FLOOR),
    var: np.ndarray | None = None,
) -> np.ndarray:
    """The per-object diagonal floor ``(O, d)`` added to window covariances (see module doc).

    Position dimensions share one value per object (the mean over x, y, z), as do rotation
    dimensions, so the floor does not depend on the orientation of the world frame.
    ``var`` is :func:`noise_variance` of ``x`` and ``mask``, where the caller has it already.
    """
    var = noise_variance(x, mask) if var is None else var
    d = x.shape[-1]
    out = np.empty_like(var)
    out[:, :3] = np.maximum(min_floor[0], floor_scale * var[:, :3].mean(axis=1, keepdims=True))
    if d > 3:
        out[:, 3:] = np.maximum(min_floor[1], floor_scale * var[:, 3:].mean(axis=1, keepdims=True))
    return out


OBJECT_CHUNK = 4  # objects whose window sums _window_stats_t computes at once


def window_stats_packed(x: np.ndarray, mask: np.ndarray, w: int):
    """Per-object window covariances, packed, and whole-window visibility, for windows ending at t.

    Returns ``cov (T-w+1, O, n)``, the ``n = d (d + 1) / 2`` entries of each sample
    covariance (1/(w-1)) on and above the diagonal, in the order of :func:`packing` (the
    diagonal first), and ``full (T-w+1, O)``; row k is the window ending at frame ``k + w - 1``. Computed
    from the window sums of x and of the products x_a x_b (x centred per object first, which
    keeps the sums' cancellation small; :func:`window_sums`); a covariance is symmetric, so the entries
    below the diagonal would only repeat these. ``cov`` is a view of :func:`_window_stats_t`'s.
    """
    cov, full = _window_stats_t(x, mask, w)
    return cov.transpose(2, 0, 1), full


def window_sums(v: np.ndarray, w: int) -> np.ndarray:
    """The sums of ``w`` consecutive entries along the last axis, ``(..., T - w + 1)``.

    By doubling: sums of 1, 2, 4, ... entries, each from two of the one before, then one
    block for each binary digit of ``w``: about log2(w) additions per entry, each over
    entries of one window only. (Differences of running sums over the whole trajectory cost
    about as much, but their rounding grows with the trajectory: a resting object's window
    variance, from sums of squares thousands of frames long, was off by a few parts in 1e6.)
    """
    K = v.shape[-1] - w + 1
    out = np.zeros(v.shape[:-1] + (K,))
    at, block, size = 0, v, 1
    while size <= w:
        if w & size:  # this binary digit of w: the block of `size` entries starting `at` into the window
            out += block[..., at : at + K]
            at += size
        if 2 * size <= w:
            block = block[..., : block.shape[-1] - size] + block[..., size:]
        size *= 2
    return out


def _window_stats_t(x: np.ndarray, mask: np.ndarray, w: int):
    """:func:`window_stats_packed` with time last: ``cov (O, n, T-w+1)``, and ``full (T-w+1, O)``.

    Every sum runs along contiguous frames.
    """
    T, O, d = x.shape
    a, _ = packing(d)
    n = len(a)
    xm = x - (x.sum(axis=0) / np.maximum(mask.sum(axis=0), 1)[:, None])[None]
    if not mask.all():
        xm[~mask] = 0.0
    full = _all_in_windows(mask, w)
    K = max(T - w + 1, 0)
    if not K:
        return np.empty((O, n, 0)), full
    xt = xm.transpose(1, 2, 0)  # (O, d, T)
    cov = np.empty((O, n, K))
    sums = np.empty((OBJECT_CHUNK, d + n, T))  # x, then the products in packed order, per object, over time
    for o in range(0, O, OBJECT_CHUNK):  # a few objects at a time: the sums stay in the cache
        m = min(OBJECT_CHUNK, O - o)
        s, c = sums[:m], cov[o : o + m]
        s[:, :d] = xt[o : o + m]
        _packed_products(s[:, :d], s[:, d:])
        ws = window_sums(s, w)
        _packed_products(ws[:, :d], c)
        c /= w
        np.subtract(ws[:, d:], c, out=c)
        c /= w - 1
    return cov, full


def _all_in_windows(mask: np.ndarray, w: int) -> np.ndarray:
    """``(T - w + 1, O)``: whether every frame of the window of ``w`` frames starting at each is set in ``mask (T, O)``."""
    if len(mask) < w:
        return np.zeros((0, mask.shape[1]), bool)
    seen = np.zeros((len(mask) + 1, mask.shape[1]), np.int64)
    np.cumsum(mask, axis=0, out=seen[1:])
    return seen[w:] - seen[:-w] == w


def _packed_products(v: np.ndarray, out: np.ndarray) -> None:
    """``out[:, q] = v[:, a_q] * v[:, b_q]`` for the packed entries q (:func:`packing`) of ``v (O, d, T)``."""
    d = v.shape[1]
    np.multiply(v, v, out=out[:, :d])
    at = d
    for r in range(d - 1):  # the entries above the diagonal, row by row
        np.multiply(v[:, r : r + 1], v[:, r + 1 :], out=out[:, at : at + d - 1 - r])
        at += d - 1 - r


def packing(d: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and column of each entry of a packed symmetric ``d x d`` matrix: the diagonal first,
    then the entries above it in the order of ``np.triu_indices(d, 1)``."""
    iu, ju = np.triu_indices(d, 1)
    return np.concatenate([np.arange(d), iu]), np.concatenate([np.arange(d), ju])


def unpack(packed: np.ndarray, d: int) -> np.ndarray:
    """Symmetric ``(..., d, d)`` matrices from their packed entries (:func:`packing`)."""
    a, b = packing(d)
    where = np.empty((d, d), int)
    where[a, b] = where[b, a] = np.arange(len(a))
    return np.take(packed, where, axis=-1)


def window_stats(x: np.ndarray, mask: np.ndarray, w: int):
    """Per-object window covariances and whole-window visibility, for windows ending at t.

    Returns ``cov (T-w+1, O, d, d)`` (sample covariances, 1/(w-1)) and ``full (T-w+1, O)``;
    row k is the window ending at frame ``k + w - 1`` (:func:`window_stats_packed`, unpacked).
    """
    cov, full = window_stats_packed(x, mask, w)
    return unpack(cov, x.shape[-1]), full


def logdet_spd(A: np.ndarray) -> np.ndarray:
    """``log det`` of a stack ``(n, m, m)`` of symmetric positive definite matrices, by Cholesky.

    Twice the sum of the logs of the factor's diagonal: for thousands of small matrices
    ``np.linalg.cholesky`` is faster than ``np.linalg.slogdet`` (an LU per matrix). If some
    matrix is not positive definite in floating point (only without a noise floor), the
    stack gets ``slogdet``'s log |det|.
    """
    try:
        L = np.linalg.cholesky(A)
    except np.linalg.LinAlgError:
        return np.linalg.slogdet(A)[1]
    return 2.0 * np.sum(np.log(np.diagonal(L, axis1=-2, axis2=-1)), axis=-1)


def logdet_ldl(L: np.ndarray, m: int) -> np.ndarray:
    """``log det`` of symmetric positive definite ``m x m`` matrices, stacked last, by LDL^T; overwrites ``L``.

    ``L (m (m + 1) / 2, n)`` holds each matrix's entries on and below the diagonal, row by
    row (row r's entries 0..r start at ``r (r + 1) / 2``). Each step is one array operation
    over the whole stack, which for thousands of small matrices is several times faster
    than a LAPACK call per matrix (:func:`logdet_spd`); the two agree to rounding. A matrix
    with a pivot that is not positive (not positive definite in floating point: only
    without a noise floor) gets NaN.
    """
    at = [r * (r + 1) // 2 for r in range(m)]  # where each row starts
    piv = np.empty((m, L.shape[-1]))
    piv[0] = L[0]
    for c in range(m - 1):
        col = L[[at[q] + c for q in range(c + 1, m)]]  # column c below the diagonal
        lc = col / piv[c]  # its multipliers
        for r in range(c + 1, m):
            L[at[r] + c + 1 : at[r] + r + 1] -= lc[r - c - 1] * col[: r - c]
        piv[c + 1] = L[at[c + 1] + c + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((piv > 0).all(axis=0), np.log(piv).sum(axis=0), np.nan)


# relative: a bound this close below the threshold counts as reaching it. The bounds come from window
# covariances made of window sums, whose rounding grows with an object's distance from its mean position
# over the recording (parts in 1e6 for an object metres from it under a 1 mm floor)
BOUND_MARGIN = 1e-4


def windowed_mi(x, mask, floor, w: int, pairs, threshold: float | None = None) -> np.ndarray:
    """MI ``(T, P)`` for the object ``pairs`` (P, 2), 0 where undefined (or provably below threshold).

    With a threshold, a pair's window is computed only where :func:`mi_bound` and
    :func:`direction_bound` (exact bounds) reach it, to ``BOUND_MARGIN``; each is evaluated
    only where the one before it does, after the cheaper :func:`_prescreen`, which is never
    below the first.
    """
    T, O, d = x.shape
    pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
    out = np.zeros((T, len(pairs)))
    if T < w or not len(pairs):
        return out
    cov, full = _window_stats_t(x, mask, w)  # (O, n, K), time last
    xc = np.ascontiguousarray(x)
    K = cov.shape[-1]
    i, j = pairs[:, 0], pairs[:, 1]
    seen = np.ascontiguousarray(full.T)  # (O, K)
    cand = seen[i] & seen[j]  # (P, K)
    if threshold is not None:

        def reaches(bound):  # NaN (degenerate input) too
            return ~(bound * (1 + BOUND_MARGIN) < threshold)

        spt = _spectra_t(cov, floor)
        rho, lam = _screen_terms(spt)
        # the prescreen is at most (s_i + s_j) / 4 with s = rho lam: a pair neither of whose members reaches
        # HOT_SHARE of the threshold cannot reach it (nor the prescreen, which is evaluated for the others only)
        hot = ~(rho * lam * (1 + 1e-6) < HOT_SHARE * threshold)  # NaN too
        cand &= hot[i] | hot[j]
        p, k = np.nonzero(cand)
        keep = reaches(_screen(rho, lam, i[p], j[p], k))
        p, k = p[keep], k[keep]
        sp = {key: v.T for key, v in spt.items()}
        keep = reaches(pair_bound(sp, k, i[p], j[p]))
        k, p = k[keep], p[keep]
        keep = reaches(direction_bound(xc, floor, w, sp, k, i[p], j[p]))
        k, p = k[keep], p[keep]
    else:
        p, k = np.nonzero(cand)
    if not len(k):
        return out
    need = np.zeros((K, O), bool)  # the object-windows of the pairs computed
    need[k, i[p]] = need[k, j[p]] = True
    kk, oo = np.nonzero(need)
    r, c = np.tril_indices(d)  # logdet_ldl's layout: on and below the diagonal, row by row
    where = np.empty((d, d), int)  # packing's index of each entry
    pa, pb = packing(d)
    where[pa, pb] = where[pb, pa] = np.arange(len(pa))
    covf = cov.transpose(1, 0, 2)[where[r, c][:, None], oo[None, :], kk[None, :]]  # (d (d + 1) / 2, m)
    covf[np.flatnonzero(r == c)] += floor[oo].T  # S + diag(floor)
    ld_i = np.zeros((K, O))
    ld_i[kk, oo] = ld = logdet_ldl(covf, d)
    if not np.isfinite(ld).all():  # some not positive definite in floating point: as logdet_spd has them
        packed = cov[oo, :, kk]
        packed[:, :d] += floor[oo]
        ld_i[kk, oo] = logdet_spd(unpack(packed, d))
    row = np.zeros((K, O), int)
    row[kk, oo] = np.arange(len(kk))
    ri, rj = row[k, i[p]], row[k, j[p]]
    # The joint log-determinant by the determinant lemma: with Y = X_c D^-1/2 / sqrt(w - 1) the
    # whitened samples (w x d) of an object-window, S + D = D^1/2 (I + Y^T Y) D^1/2 and
    # det(I_2d + Y_ij^T Y_ij) = det(I_w + Y_i Y_i^T + Y_j Y_j^T): a w x w matrix per pair from
    # each object-window's Gram matrix, computed once, instead of a 2d x 2d covariance.
    xt = np.ascontiguousarray(x.transpose(2, 0, 1))  # (d, T, O)
    y = xt[:, kk[None, :] + np.arange(w)[:, None], oo[None, :]]  # (d, w, m): each object-window's samples
    y -= y.mean(axis=1, keepdims=True)  # centred
    y /= np.sqrt(floor[oo].T * (w - 1))[:, None, :]  # Y
    at = [s * (s + 1) // 2 for s in range(w)]
    gram = np.empty((w * (w + 1) // 2, len(kk)))  # Y Y^T on and below the diagonal, row by row
    for s in range(w):
        gram[at[s] : at[s] + s + 1] = np.einsum("dm,dtm->tm", y[:, s], y[:, : s + 1])
    cj = np.take(gram, ri, axis=1)
    cj += np.take(gram, rj, axis=1)
    cj[[a + s for s, a in enumerate(at)]] += 1.0  # I + G_i + G_j
    ld_floor = np.log(floor).sum(axis=-1)  # log det D per object
    ldj = ld_floor[i[p]] + ld_floor[j[p]] + logdet_ldl(cj, w)
    if not np.isfinite(ldj).all():  # not positive definite in floating point (only without a floor)
        ldj = _joint_logdet(x, floor, w, kk, oo, ri, rj, i[p], j[p])
    mi = 0.5 * (ld_i[k, i[p]] + ld_i[k, j[p]] - ldj)
    out[k + w - 1, p] = np.maximum(mi, 0.0)
    return out


POWER_STEPS = 6  # power-iteration steps towards a loud window's main direction (any direction keeps the bound)


def direction_bound(x, floor, w: int, sp: dict, k, i, j) -> np.ndarray:
    """An upper bound ``(n,)`` on the floored MI of pairs ``(i, j)`` in windows ``k`` that have a loud member
    (not quiet, :func:`spectra`); ``inf`` for the others. ``x (T, O, d)`` are the samples, ``sp`` is :func:`spectra`.

    :func:`mi_bound` lets a loud window's main direction line up with its partner's: a hand that
    moves (g1 near 1) and a resting object whose noise happens to have its largest spread
    g1_j get about -1/2 log(1 - g1_j), above alpha_MI. Their true MI is far lower: the object's
    noise is spread over every direction of the window, and little of it lies along the one in
    which the hand moves. Here that direction is measured. In the window's sample space R^w,
    with G = Z Z^T (:func:`mi_bound`) and any unit vector v (a few power-iteration steps
    towards the loud member's main direction, so that G_i v is nearly alpha v):

        tr(G_i G_j) = alpha a + 2 v^T G_i Q G_j v + tr(Q G_i Q G_j),  Q = I - v v^T,

    with alpha = v^T G_i v, a = v^T G_j v and c = |Q G_i v|. The middle term is at most
    2 c sqrt(g1_j a) (Cauchy-Schwarz); |Q G_i Q| <= beta = g2_i + (g1_i - alpha) (for x
    orthogonal to v, x^T G_i x <= g2_i + (g1_i - g2_i)(x.u1)^2, and (x.u1)^2 <= 1 - (v.u1)^2
    <= (g1_i - alpha) / (g1_i - g2_i) for the main eigenvector u1), so the last term is at most
    beta tr(Q G_j Q) = beta (tr G_j - a). Together: (alpha - beta) a + 2 c sqrt(g1_j a) + beta tr G_j,
    which grows with a where alpha >= beta. And a <= min(v^T Y_j Y_j^T v, g1_j, tr G_j), as
    G_j = Y_j (I + Y_j^T Y_j)^-1 Y_j^T <= Y_j Y_j^T: the partner's own whitened samples along v. So

        F = max(alpha - beta, 0) a + 2 c sqrt(g1_j a) + beta tr G_j >= sum_k rho_k^2

    every rho_k^2 is at most r = min(g1_i g1_j, F), and the MI at most that of floor(F / r)
    values at r plus the remainder (as in :func:`mi_bound`). A pair of two loud windows takes
    the lower of its two bounds. A relative margin of 1e-9 covers the rounding of its own sums
    (:data:`BOUND_MARGIN` that of the window sums).
    """
    k, i, j = np.asarray(k), np.asarray(i), np.asarray(j)
    out = np.full(len(k), np.inf)
    ex = sp["exact"]
    loud_i, loud_j = ex[k, i], ex[k, j]
    at = np.concatenate([np.flatnonzero(loud_i), np.flatnonzero(loud_j)])  # entries, by their loud member
    if not len(at):
        return out
    a_of = np.concatenate([i[loud_i], j[loud_j]])  # the loud member
    b_of = np.concatenate([j[loud_i], i[loud_j]])  # its partner
    kk = k[at]
    T, O, d = x.shape
    rows = (x / np.sqrt(floor * (w - 1))).reshape(T * O, d)  # the samples whitened by the floor, D^-1/2 x / sqrt(w - 1)
    key = kk * O + a_of
    seen = np.zeros(T * O, bool)
    seen[key] = True
    inv = np.cumsum(seen)[key] - 1  # each loud object-window once: its samples, direction and spectrum
    ku, ou = np.divmod(np.flatnonzero(seen), O)
    # time last from here on (d, ..., u): every operation runs over the windows, in plain numpy loops
    # that two threads run side by side (a LAPACK call per 6 x 6 matrix would contend for BLAS's lock)
    y = np.take(rows, (ku[:, None] + np.arange(w)) * O + ou[:, None], axis=0)
    y = np.ascontiguousarray(y.transpose(2, 1, 0))  # (d, w, u)
    y -= y.mean(axis=1, keepdims=True)  # Y
    M = (y[:, None] * y[None, :]).sum(axis=2)  # (d, d, u): Y^T Y
    m = M[:, np.argmax(np.diagonal(M, axis1=0, axis2=1), axis=1), np.arange(len(ku))]  # the largest column
    for _ in range(POWER_STEPS):
        m = (M * m[None]).sum(axis=1)
        m /= np.linalg.norm(m, axis=0)
    v = (y * m[:, None]).sum(axis=0)
    v /= np.linalg.norm(v, axis=0)  # (w, u), unit
    z = _solve_shifted(M, (y * v[None]).sum(axis=1))  # (I + Y^T Y)^-1 Y^T v
    gv = (y * z[:, None]).sum(axis=0)  # G_i v
    alpha = np.sum(v * gv, axis=0)
    c = np.linalg.norm(gv - alpha * v, axis=0)
    g1 = sp["g1"][ku, ou]
    # the partners' samples along v: v is orthogonal to 1 (Y is centred), so after taking off the
    # rounding of its mean it meets each window's samples as it meets them centred
    vc = (v - v.mean(axis=0)).T
    xb = np.take(rows, (kk[:, None] + np.arange(w)) * O + b_of[:, None], axis=0)  # (n, w, d)
    e = np.sum(np.einsum("ntd,nt->nd", xb, vc[inv]) ** 2, axis=1)  # |Y_j^T v|^2
    g1b, gtrb = sp["g1"][kk, b_of], sp["gtr"][kk, b_of]
    F = _trace_bound(alpha[inv], c[inv], g1[inv], sp["g2"][ku, ou][inv], e, g1b, gtrb)
    r = np.clip(np.minimum(g1[inv] * g1b, F), 1e-300, 1 - 1e-12)
    n = np.floor(F / r)
    rest = np.clip(F - n * r, 0.0, 1 - 1e-12)
    np.minimum.at(out, at, -0.5 * (n * np.log1p(-r) + np.log1p(-rest)) * (1 + 1e-9))
    return out


def _trace_bound(alpha, c, g1, g2, e, g1j, gtrj):
    """F of :func:`direction_bound`, never below tr(G_i G_j): ``alpha = v^T G_i v`` and ``c = |Q G_i v|`` for
    the unit vector v, ``g1 >= g2`` at least G_i's two largest eigenvalues, ``e = |Y_j^T v|^2``, and ``g1j`` and
    ``gtrj`` at least G_j's largest eigenvalue and its trace."""
    beta = g2 + np.maximum(g1 - alpha, 0.0)  # at least |Q G_i Q|
    a = np.minimum(np.minimum(e, g1j), gtrj)  # at least v^T G_j v
    return np.maximum(alpha - beta, 0.0) * a + 2 * c * np.sqrt(g1j * a) + beta * gtrj


def _solve_shifted(M: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(I + M)^-1 b`` for symmetric positive semidefinite ``M (d, d, u)`` and ``b (d, u)``, stacked last.

    Gaussian elimination without pivoting, each step over the whole stack: I + M has every
    eigenvalue at least 1, so its pivots are too, and the elimination is stable.
    """
    d = M.shape[0]
    A = M + np.eye(d)[:, :, None]
    b = b.copy()
    for c in range(d - 1):
        f = A[c + 1 :, c] / A[c, c]
        A[c + 1 :, c + 1 :] -= f[:, None] * A[c, c + 1 :][None]
        b[c + 1 :] -= f * b[c]
    z = np.empty_like(b)
    for c in range(d - 1, -1, -1):
        z[c] = (b[c] - np.sum(A[c, c + 1 :] * z[c + 1 :], axis=0)) / A[c, c]
    return z


def _joint_logdet(x, floor, w: int, kk, oo, ri, rj, i, j) -> np.ndarray:
    """The pairs' joint log-determinants from their 2d x 2d floored covariances (:func:`logdet_spd`), for
    the object-windows ``(kk, oo)`` and pairs of rows ``(ri, rj)`` of objects ``(i, j)`` (:func:`windowed_mi`)."""
    d = x.shape[-1]
    xw = np.moveaxis(sliding_window_view(x, w, axis=0), -1, -2)  # (K, O, w, d), a view
    xc = xw[kk, oo]
    xc = xc - xc.mean(axis=1, keepdims=True)
    xt = np.ascontiguousarray(np.swapaxes(xc, -1, -2))  # (m, d, w)
    jt = xt[np.stack([ri, rj], axis=1)].reshape(len(ri), 2 * d, w)
    cj = np.matmul(jt, np.swapaxes(jt, -1, -2)) / (w - 1)
    cj.reshape(len(ri), -1)[:, :: 2 * d + 1] += np.concatenate([floor[i], floor[j]], axis=-1)
    return logdet_spd(cj)


QUIET_TRACE = 1.0  # tr(D^-1/2 S D^-1/2) at or below which an object-window counts as quiet


def mi_bound(cov: np.ndarray, floor: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """An upper bound ``(K, P)`` on the floored MI of pairs (i, j), from per-object statistics only.

    ``cov (K, O, d, d)`` are the window covariances (:func:`window_stats`). In whitened
    coordinates the joint covariance is [[I, Q], [Q^T, I]] with
    Q = Z_i^T Z_j, Z = X_c Sigma^-1/2 / sqrt(w - 1), and MI = -1/2 sum_k log(1 - rho_k^2) over
    the singular values rho_k of Q. The eigenvalues of Z Z^T are g = l / (1 + l) for the
    eigenvalues l of M = D^-1/2 S D^-1/2 (S the sample covariance, D the floor), so
    rho_k^2 <= g1_i g1_j =: r and, by von Neumann's trace inequality,
    sum_k rho_k^2 = tr(Z_i Z_i^T Z_j Z_j^T) <= sum_k g_k,i g_k,j <= g1_i g1_j + g2_i (tr G_j - g1_j) =: F
    (either way round). -log(1 - x) is convex, so the MI is at most that of floor(F / r)
    values at r plus the remainder in one more.

    Eigenvalues are computed only for object-windows that are not quiet (tr M > QUIET_TRACE);
    for quiet ones l1 <= ||M||_F, l2 <= ||M||_F / sqrt 2 and tr G <= d tau / (d + tau)
    (concavity, tau = tr M), and a pair with a quiet member uses the exact spectrum of the
    other (or, if both are quiet, g1_i tr G_j). Every step keeps the bound above the MI.
    The per-object part is :func:`spectra`, the per-pair part :func:`pair_bound`.
    """
    a, b = packing(cov.shape[-1])
    sp = spectra(cov[..., a, b], floor)
    K = cov.shape[0]
    return pair_bound(sp, np.arange(K)[:, None], np.asarray(i)[None, :], np.asarray(j)[None, :])


def spectra(cov: np.ndarray, floor: np.ndarray) -> dict:
    """The per-object-window part of :func:`mi_bound`, from packed covariances ``(K, O, n)``.

    Arrays ``(K, O)``: ``g1`` and ``g2`` (the two largest g = l / (1 + l), or their bounds
    for a quiet window), ``gtr`` (tr G, or its bound), ``tail`` (tr G - g1 where exact, else
    0) and ``exact`` (not quiet).
    """
    return {key: v.T for key, v in _spectra_t(cov.transpose(1, 2, 0), floor).items()}


def _spectra_t(cov: np.ndarray, floor: np.ndarray) -> dict:
    """:func:`spectra` with time last: of ``cov (O, n, K)``, arrays ``(O, K)``."""
    d = floor.shape[-1]
    a, b = packing(d)
    Mn = cov / np.sqrt(floor[:, a] * floor[:, b])[:, :, None]  # D^-1/2 S D^-1/2, packed: the diagonal first
    tau = Mn[:, :d].sum(axis=1)
    exact = tau > QUIET_TRACE
    loud = Mn.transpose(0, 2, 1)[exact]  # the packed M of the windows that are not quiet
    sq = np.multiply(Mn, Mn, out=Mn)  # Mn is not needed after this
    f = np.sqrt(sq[:, :d].sum(axis=1) + 2 * sq[:, d:].sum(axis=1))  # ||M||_F
    l1, l2 = f.copy(), f / np.sqrt(2.0)
    gtr = d * tau / (d + tau)
    if exact.any():
        lam = np.clip(np.linalg.eigvalsh(unpack(loud, d)), 0.0, None)  # ascending
        l1[exact], l2[exact] = lam[:, -1], lam[:, -2]
        gtr[exact] = np.sum(lam / (1 + lam), axis=-1)
    g1, g2 = l1 / (1 + l1), l2 / (1 + l2)
    tail = np.where(exact, np.clip(gtr - g1, 0.0, None), 0.0)  # sum of g_k, k >= 2 (used where exact)
    return {"g1": g1, "g2": g2, "gtr": gtr, "tail": tail, "exact": exact}


def pair_bound(sp: dict, k, i, j) -> np.ndarray:
    """:func:`mi_bound` of the pairs ``(i, j)`` in windows ``k`` (index arrays that broadcast), from :func:`spectra`."""
    g1i, g1j, g2i, g2j = sp["g1"][k, i], sp["g1"][k, j], sp["g2"][k, i], sp["g2"][k, j]
    gtri, gtrj, ei, ej = sp["gtr"][k, i], sp["gtr"][k, j], sp["exact"][k, i], sp["exact"][k, j]
    r = np.minimum(g1i * g1j, 1 - 1e-12)
    Fi = np.where(ej, r + g2i * sp["tail"][k, j], g1i * gtrj)
    Fj = np.where(ei, r + g2j * sp["tail"][k, i], g1j * gtri)
    F = np.minimum(np.minimum(Fi, Fj), np.minimum(g1i * gtrj, g1j * gtri))
    m = np.floor(F / np.maximum(r, 1e-300))
    rest = np.clip(F - m * r, 0.0, 1 - 1e-12)
    return -0.5 * (m * np.log1p(-r) + np.log1p(-rest))


def _prescreen(sp: dict, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """A bound ``(K, P)`` that is never below :func:`pair_bound`, cheaper to evaluate on every window.

    With rho = tr G / g1 and lambda = -log(1 - g1^2) per object-window: the bound is at most
    (F / r) * (-1/2 log(1 - r)) (convexity, every term at most r), F / r <= min(rho_i, rho_j)
    (F <= g1_i tr G_j and g1_j tr G_i), and -log(1 - g1_i g1_j) <= (lambda_i + lambda_j) / 2
    ((1 - ab)^2 >= (1 - a^2)(1 - b^2)). A relative margin of 1e-9 covers rounding. An
    object-window with g1 = 0 is perfectly still (M = 0, so every g is 0): the pair's
    covariance factorises, its MI is 0, and rho = 0 says so.
    """
    return _prescreen_t({key: v.T for key, v in sp.items()}, i, j).T


def _prescreen_t(sp: dict, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """:func:`_prescreen` with time last: of arrays ``(O, K)``, ``(P, K)``."""
    rho, lam = _screen_terms(sp)
    return _screen(rho, lam, i[:, None], j[:, None], np.arange(rho.shape[1])[None, :])


# a pair's prescreen is at most (rho_i lam_i + rho_j lam_j) / 4 (as min(a, b) (c + d) <= a c + b d); a pair
# can reach the threshold only where one member's rho lam reaches twice it, less the margins of both bounds
HOT_SHARE = 2.0 / ((1 + 1e-9) * (1 + BOUND_MARGIN))


def _screen_terms(sp: dict) -> tuple[np.ndarray, np.ndarray]:
    """rho and lambda of :func:`_prescreen` per object-window, of :func:`_spectra_t`'s arrays ``(O, K)``."""
    g1 = sp["g1"]
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = np.where(g1 > 0, sp["gtr"] / g1, 0.0)  # g1 = 0: still, and so MI 0 with anything
        lam = -np.log1p(-np.minimum(g1 * g1, 1.0))
    return rho, lam


def _screen(rho, lam, i, j, k) -> np.ndarray:
    """:func:`_prescreen` of the pairs ``(i, j)`` in windows ``k`` (index arrays that broadcast), from
    :func:`_screen_terms`."""
    with np.errstate(invalid="ignore"):
        screen = np.minimum(rho[i, k], rho[j, k])  # 0.25 min(rho_i, rho_j) (lam_i + lam_j), in place
        screen *= 0.25
        both = lam[i, k]
        both += lam[j, k]
        screen *= both
    screen[np.isnan(screen)] = np.inf  # 0 * inf (a partner's g1 rounded to 1): keep the window
    screen *= 1 + 1e-9
    return screen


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
