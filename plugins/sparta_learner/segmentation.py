"""Segment one demonstration into manipulation graphs and events (SparTa IV-A and IV-B).

The pipeline, per demonstration:

1. f(T) per object (position and unwrapped rotation vector, or position only) and the
   windowed MVN mutual information of every object pair (:mod:`.mi`); no pairs of two
   manipulators.
2. Edges. A run of frames with MI >= alpha_MI collects the pair's distances Z; once
   |Z| > alpha_Z, and if the pair moved more together than apart over those frames (one
   object's position in the other's frame spreads less than their midpoint's path,
   :func:`together`), a connectivity model N(distance; mu, sigma) is fitted to Z (sigma at
   least ``min_edge_std``, so a perfectly rigid pair does not get a zero spread), and
   ``p_e = exp(-z^2 / 2)`` (the model's likelihood relative to its peak, in [0, 1]) scores
   every frame's windowed distance (the mean over a centred window of alpha_w frames). The edge runs from the first high-MI frame until ``p_e < alpha_e``; later
   high-MI runs inside it add to Z and refine the model. Hidden frames neither end nor
   extend an edge: it ends at the last visible frame that still fits the model.
3. Back-propagation: the edge's start moves back while both objects are visible and
   ``p_e >= alpha_e`` (the grasp closes before the object moves), never into the pair's
   previous edge.
4. Resting distributions: an object rests in the visible frames where no path of edges
   joins it to a manipulator; the observational noise of its resting frames (robust
   second-difference estimate) is its resting distribution.
5. Pruning: an edge between a manipulator and an object ends where the object came to
   rest: its end moves back while the object's pose stays within its resting distribution
   around its final pose (the median of its last alpha_w frames; chi-square p-value
   >= alpha_rest). Only runs of at least two visible frames outside the distribution
   count as motion, since a per-frame test at p = alpha_rest is bound to fail somewhere in
   a long rest. Frames where another hand that is near the object (step 6) holds it (by
   that edge's own first pruning) count as motion: it is being handed over, not resting. The manipulator itself is not
   tested: after a release the hand may linger and then leave, and it is the object that
   defines the effective end of the manipulation.
   An object-object edge starts no earlier than a hand's release of either object when
   its MI onset comes after that release (an object set down on another joins it when the
   hand lets go, not in the last frames of the placement).
6. Two hands join only through what they hold (:func:`_resolve_hands`): while two hands
   have edges to one object, one whose median distance to it is more than twice the
   other's does not hold it, and an object-object edge does not join two objects held by
   two different hands; what is left of such an edge without MI evidence of its own goes.
   Hands that merely move alike (both carrying something, an idle hand drifting) would
   otherwise make Merge / Split pairs and put objects into the wrong hand.
7. G_t for every frame from the active edges, sparsified into G_s: the frames where some
   manipulator's subgraph H_m changes; a membership change undone within alpha_w frames
   (one MI window, the shortest span the MI can resolve) is no change (debounced per node,
   :func:`sparta_bt.learn.graphs.graph_events`).
8. Events between consecutive G_s (:mod:`sparta_bt.learn.graphs`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
from scipy.stats import chi2

from sparta_bt.events import Event
from sparta_bt.geometry import norm3
from sparta_bt.learn.graphs import graph_events, manipulated
from sparta_bt.learn.stats import median

from . import mi as mi_mod

MOVING_RUN = 2  # frames in a row outside the resting distribution that count as motion


@dataclass(frozen=True)
class SegmentParams:
    """The segmentation's hyperparameters (see :class:`~sparta_learner.SpartaLearner` and the module doc).

    ``alpha_w`` (frames), ``alpha_Z`` (observations), ``alpha_MI`` (nats), ``alpha_e`` and
    ``alpha_rest`` (probabilities); the noise floor is ``floor_scale`` times the estimated
    noise variance, at least ``min_floor_pos`` (m^2) and ``min_floor_rot`` (rad^2);
    ``min_edge_std`` (m) is the smallest spread of a connectivity model.
    """

    alpha_w: int = 8
    alpha_Z: int = 3
    alpha_MI: float = 0.18
    alpha_e: float = 0.1
    alpha_rest: float = 0.01
    positions_only: bool = False
    floor_scale: float = mi_mod.FLOOR_SCALE
    min_floor_pos: float = mi_mod.POS_MIN_FLOOR
    min_floor_rot: float = mi_mod.ROT_MIN_FLOOR
    min_edge_std: float = 0.005


@dataclass
class Edge:
    """A connectivity edge between objects ``i`` and ``j`` (indices), its frames and its distance model.

    Frames: ``start`` (after back-propagation), ``onset`` (first with high MI), ``raw_end``
    (last that fits the model) and ``end`` (after pruning); ``mu`` and ``sigma`` (m) are the
    connectivity model N(distance; mu, sigma).
    """

    i: int
    j: int
    start: int  # a': after back-propagation
    onset: int  # a: first frame with MI >= alpha_MI
    raw_end: int  # b: last frame with p_e >= alpha_e
    end: int  # b': after pruning (== raw_end for object-object edges)
    mu: float
    sigma: float


@dataclass
class Segmentation:
    """Everything segmentation found in one demonstration (what ``sparta-bt segment`` draws)."""

    demo: object
    pairs: np.ndarray  # (P, 2) object indices
    mi: np.ndarray  # (T, P)
    floor: np.ndarray  # (O, d)
    edges: list[Edge]
    resting: np.ndarray  # (T, O) bool
    alpha_MI: float = 0.18
    steps: list[tuple[int, dict]] = field(default_factory=list)  # G_s: (first frame, {manipulator: members})
    events: list[Event] = field(default_factory=list)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """The runs ``(first, stop)`` of True in a bool array."""
    return _runs_of_columns(np.asarray(mask)[:, None])[0]


def _runs_of_columns(mask: np.ndarray) -> list[list[tuple[int, int]]]:
    """:func:`_runs` of each column of ``mask (T, C)``, from one difference over them all."""
    C = mask.shape[1]
    d = np.diff(np.concatenate([np.zeros((1, C), np.int8), mask.astype(np.int8), np.zeros((1, C), np.int8)]), axis=0)
    col, at = np.nonzero(d.T)  # column by column, in frame order
    up = d.T[col, at] == 1
    out: list[list[tuple[int, int]]] = [[] for _ in range(C)]
    for c, a, b in zip(col[up].tolist(), at[up].tolist(), at[~up].tolist()):  # a run's start and stop alternate
        out[c].append((a, b))
    return out


def _fit(z: np.ndarray, min_std: float) -> tuple[float, float]:
    z = z[np.isfinite(z)]
    return float(z.mean()), float(max(z.std(ddof=1) if len(z) > 1 else 0.0, min_std))


def _pe(dist: np.ndarray, mu: float, sigma: float) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return np.exp(-0.5 * ((dist - mu) / sigma) ** 2)


SCAN = 128  # frames: _extend and _back look at this many first, then twice as many at a time


def _extend(dist, s, mu, sigma, alpha_e) -> int:
    """Last visible frame from s on that fits the model before the first visible one that does not.

    Scanned forward a growing stretch at a time (an edge ends long before the recording does)."""
    last, at, size = s, s, SCAN
    while at < len(dist):
        seg = dist[at : at + size]
        vis = np.isfinite(seg)
        fails = np.flatnonzero(vis & (_pe(seg, mu, sigma) < alpha_e))
        ok = np.flatnonzero(vis[: fails[0]] if len(fails) else vis)
        if len(ok):
            last = at + int(ok[-1])
        if len(fails):
            break
        at, size = at + size, 2 * size
    return last


def _back(dist, s, lo, mu, sigma, alpha_e) -> int:
    """Move the start back from s while visible and fitting, never to lo or before.

    Scanned backward a growing stretch at a time, as :func:`_extend` scans forward."""
    stop, size = s, SCAN
    while stop > lo + 1:
        start = max(lo + 1, stop - size)
        seg = dist[start:stop]
        bad = np.flatnonzero(~(np.isfinite(seg) & (_pe(seg, mu, sigma) >= alpha_e)))
        if len(bad):
            return start + int(bad[-1]) + 1
        stop, size = start, 2 * size
    return min(s, lo + 1)


def smooth(dist: np.ndarray, w: int) -> np.ndarray:
    """Mean of the visible distances in a centred window of ``w`` frames (NaN where hidden)."""
    ok = np.isfinite(dist)
    kernel = np.ones(w)
    num = np.convolve(np.where(ok, dist, 0.0), kernel, mode="same")
    cnt = np.convolve(ok.astype(float), kernel, mode="same")
    return np.where(ok, num / np.maximum(cnt, 1.0), np.nan)


TURN_LENGTH = 0.1  # m: in together(), a turn of 1 rad counts as 0.1 m of motion


def together(poses, visible, runs, positions_only: bool = False) -> np.ndarray:
    """Whether each pair moved more together than apart over a run of its frames, ``(R,)`` bool.

    ``runs`` is ``(R, 4)``: objects i and j and the frames ``a..b-1`` (of high MI, where Z
    comes from); ``poses (T, O, 4, 4)`` and ``visible (T, O)`` are the demonstration's. Over
    the frames where both are seen, the spread of j's position in i's frame must be below
    the spread of the pair's midpoint's path (both RMS about their means): a carried object
    sits still in the hand's frame to millimetres while both travel centimetres; a hand
    walking away from an object that the other hand carries, or past it, moves in its frame
    as fast as the two move. High MI alone says only that both moved; without this test such
    a pair gets a connectivity model so wide (tens of centimetres) that its edge never ends.

    Turns count too (unless ``positions_only``), each radian as ``TURN_LENGTH``: j's RMS
    angle in i's frame from the run's middle frame against i's in the world. A knob turned
    in place moves neither its position nor the midpoint, but it turns with the hand and not
    in the hand's frame. A run with fewer than two frames where both are seen is together.
    Every run at once: a few array operations over all their frames.
    """
    runs = np.asarray(runs, dtype=int).reshape(-1, 4)
    R = len(runs)
    out = np.ones(R, bool)
    if not R:
        return out
    n = runs[:, 3] - runs[:, 2]
    rid = np.repeat(np.arange(R), n)
    f = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n) + np.repeat(runs[:, 2], n)
    i, j = runs[rid, 0], runs[rid, 1]
    seen = visible[f, i] & visible[f, j]
    rid, f, i, j = rid[seen], f[seen], i[seen], j[seen]
    count = np.bincount(rid, minlength=R)
    pi, pj = poses[f, i, :3, 3], poses[f, j, :3, 3]
    Ri = np.broadcast_to(np.eye(3), (len(f), 3, 3)) if positions_only else poses[f, i, :3, :3]
    per = np.maximum(count, 1)

    def spread2(v):  # per run: the mean squared distance from the run's mean
        mean = np.stack([np.bincount(rid, v[:, d], R) for d in range(3)], axis=1) / per[:, None]
        return np.bincount(rid, np.sum((v - mean[rid]) ** 2, axis=1), R) / per

    def turn2(Rs):  # per run: the mean squared angle from the run's middle frame
        mid = (np.cumsum(count) - count + count // 2)[rid]
        cos = 0.5 * (np.einsum("nij,nij->n", Rs[mid], Rs) - 1.0)  # tr(Rm^T R) = 1 + 2 cos(angle)
        return np.bincount(rid, np.arccos(np.clip(cos, -1.0, 1.0)) ** 2, R) / per

    apart = spread2(np.einsum("nji,nj->ni", Ri, pj - pi))
    moved = spread2(0.5 * (pi + pj))
    if not positions_only:
        apart += TURN_LENGTH**2 * turn2(np.einsum("nji,njk->nik", Ri, poses[f, j, :3, :3]))
        moved += TURN_LENGTH**2 * turn2(Ri)
    return np.where(count >= 2, apart < moved, True)


def pair_edges(mi_p, dist, i, j, prm: SegmentParams, scored=None, joint=None) -> list[Edge]:
    """The edges of one object pair from its MI signal and its distances (NaN where hidden).

    The connectivity model is fitted to the per-frame distances ``dist`` of Z and scores
    ``scored``, the distances averaged over a centred window (the windowed observation of
    the paper's p_e, centred so that it neither lags nor leads), by default ``dist`` itself.
    With ``joint``, a mapping from every run of high MI ``(a, b)`` (frames a..b-1), in order, to whether
    the pair moved more together than apart over it (:func:`together`), a run that did not
    forms no edge and refines none.
    """

    def apart(a, b):
        return joint is not None and not joint[(a, b)]

    z_dist = dist
    dist = dist if scored is None else scored
    runs = _runs(mi_p >= prm.alpha_MI) if joint is None else list(joint)
    edges: list[Edge] = []
    prev_end = -1
    k = 0
    while k < len(runs):
        s, e = runs[k]
        k += 1
        if s <= prev_end or (e - s) <= prm.alpha_Z:
            continue
        if apart(s, e):
            continue
        z = [z_dist[s:e]]
        mu, sigma = _fit(z[0], prm.min_edge_std)
        b = _extend(dist, s, mu, sigma, prm.alpha_e)
        while k < len(runs) and runs[k][0] <= b:  # later high-MI runs inside the edge refine it
            r0, r1 = runs[k]
            k += 1
            if apart(r0, r1):
                continue
            z.append(z_dist[r0:r1])
            mu, sigma = _fit(np.concatenate(z), prm.min_edge_std)
            b = max(b, _extend(dist, s, mu, sigma, prm.alpha_e))
        a = _back(dist, s, prev_end, mu, sigma, prm.alpha_e)
        edges.append(Edge(i, j, a, s, b, b, mu, sigma))
        prev_end = b
    return edges


def _after_releases(edges: list[Edge], manip: np.ndarray) -> None:
    """Start object-object edges no earlier than a hand's release of either object (in place).

    Back-propagation moves an object-object edge back to where the two objects first sat
    as they do now; for an object that a hand set down on another, that is the last frames
    of the placement, while the hand still held it. An edge whose MI onset comes after a
    manipulator edge of either object has ended starts only after that release: the object
    joins the world (and so the other object) when the hand lets go of it.
    """
    held = [e for e in edges if manip[e.i] != manip[e.j]]
    for e in edges:
        if manip[e.i] or manip[e.j]:
            continue
        for m in held:
            o = m.j if manip[m.i] else m.i
            if o in (e.i, e.j) and m.end < e.onset and m.end >= e.start:
                e.start = m.end + 1


def _split_edge(e: Edge, drop: np.ndarray, evidence: np.ndarray) -> list[Edge]:
    """The parts of edge ``e`` outside the frames ``drop`` that hold MI evidence of their own.

    ``drop`` and ``evidence`` (the pair's frames with MI >= alpha_MI) are bools over the
    whole demonstration. A part without a high-MI frame was only ever back-propagated
    from evidence that has been ruled out, so it goes too.
    """
    keep = np.zeros(len(drop), bool)
    keep[e.start : e.end + 1] = True
    keep &= ~drop
    out = []
    for a, b in _runs(keep):
        hits = np.flatnonzero(evidence[a:b])
        if len(hits):
            raw_end = e.raw_end if b - 1 == e.end else b - 1  # the hand's own end, where the part keeps it
            out.append(Edge(e.i, e.j, a, a + int(hits[0]), raw_end, b - 1, e.mu, e.sigma))
    return out


NEAR_RATIO = 2.0  # a second hand holds an object only if no more than this much farther than the first


def _near(d_this: np.ndarray, d_other: np.ndarray) -> bool:
    """Whether a hand at distances ``d_this`` from an object is near it the way another hand,
    at ``d_other`` over the same frames, is: median distance at most NEAR_RATIO times the other's."""
    a = np.median(d_this[np.isfinite(d_this)]) if np.isfinite(d_this).any() else np.nan
    b = np.median(d_other[np.isfinite(d_other)]) if np.isfinite(d_other).any() else np.nan
    return not (np.isfinite(a) and np.isfinite(b) and a > NEAR_RATIO * max(b, 1e-9))


def _resolve_hands(edges: list[Edge], manip: np.ndarray, T: int, evidence, distance, w: int = 1) -> list[Edge]:
    """Join two hands' graphs only through what they hold (see the module docstring, step 6).

    - Two hands' edges to one object at the same time (a would-be Merge): a hand whose
      median distance to the object over those frames is more than ``NEAR_RATIO`` times the
      other's does not hold the object in those frames. Two hands that both hold a box, or pass it on, are both near
      it; a hand that merely moves like the object carried by the other, from afar, is not.
    - An object-object edge does not join two objects while each is held by a different
      manipulator and neither by both: moving alike in two hands is not being joined; MI
      from windows (``w`` frames) that saw them so is no evidence for the edge either.

    Parts of an edge that lose their only MI evidence this way are dropped
    (:func:`_split_edge`); ``evidence(e)`` gives the pair's high-MI frames, ``distance(e)``
    its distances (NaN where hidden).
    """
    O = len(manip)
    hm = [e for e in edges if manip[e.i] != manip[e.j]]
    obj = {id(e): (e.j if manip[e.i] else e.i) for e in hm}
    out: list[Edge] = [e for e in edges if not manip[e.i] and not manip[e.j]]
    kept: list[Edge] = []
    for e in hm:
        o = obj[id(e)]
        drop = np.zeros(T, bool)
        for f in hm:
            if f is e or obj[id(f)] != o or f.end < e.start or f.start > e.end:
                continue
            lap = slice(max(e.start, f.start), min(e.end, f.end) + 1)
            if not _near(distance(e)[lap], distance(f)[lap]):
                drop[lap] = True
        kept += _split_edge(e, drop, evidence(e)) if drop.any() else [e]
    bit = {int(m): np.int64(1) << b for b, m in enumerate(np.flatnonzero(manip))}
    holders = np.zeros((T, O), np.int64)
    for e in kept:
        m, o = (e.i, e.j) if manip[e.i] else (e.j, e.i)
        holders[e.start : e.end + 1, o] |= bit[m]
    final: list[Edge] = list(kept)
    for e in out:
        hi, hj = holders[:, e.i], holders[:, e.j]
        apart = (hi != 0) & (hj != 0) & ((hi & hj) == 0)
        if not apart.any():
            final.append(e)
            continue
        # MI whose window saw the two apart in two hands is no evidence of a joint
        seen_apart = np.convolve(apart.astype(float), np.ones(w), mode="full")[:T] > 0
        ev = evidence(e) & ~seen_apart
        final += (
            _split_edge(e, apart, ev)
            if (apart[e.start : e.end + 1].any() or not ev[e.start : e.end + 1].all())
            else [e]
        )
    return final


@functools.lru_cache(maxsize=64)
def _chi2_isf(p: float, d: int) -> float:
    return float(chi2.isf(p, d))


def segment(demo, prm: SegmentParams = SegmentParams()) -> Segmentation:
    """Segment ``demo`` into edges, G_s and events (see the module docstring)."""
    T, O = demo.visible.shape
    manip = np.asarray(demo.manipulator)
    x, mask = mi_mod.features(demo, prm.positions_only)
    dd = mi_mod.second_differences(x)
    noise = mi_mod.noise_variance(x, mask, dd)
    floor = mi_mod.noise_floor(x, mask, prm.floor_scale, (prm.min_floor_pos, prm.min_floor_rot), var=noise)
    iu, ju = np.triu_indices(O, 1)
    keep = ~(manip[iu] & manip[ju])
    pairs = np.stack([iu[keep], ju[keep]], axis=1)
    mi = mi_mod.windowed_mi(x, mask, floor, prm.alpha_w, pairs, threshold=prm.alpha_MI)
    pos = x[..., :3]
    edges: list[Edge] = []
    high = mi >= prm.alpha_MI
    hp = np.flatnonzero(high.any(axis=0))  # the pairs with high MI somewhere, all at once
    I, J = pairs[hp, 0], pairs[hp, 1]
    both_all = mask[:, I] & mask[:, J]
    dist_all = np.where(both_all, norm3(pos[:, I] - pos[:, J]), np.nan)
    runs = _runs_of_columns(high[:, hp])
    every = [(*pairs[p], a, b) for p, rs in zip(hp, runs) for a, b in rs]
    joint = iter(together(demo.poses, mask, every, prm.positions_only).tolist())
    for q, p in enumerate(hp):
        i, j = pairs[p]
        dist = dist_all[:, q]
        moved = {r: next(joint) for r in runs[q]}
        edges += pair_edges(mi[:, p], dist, int(i), int(j), prm, smooth(dist, prm.alpha_w), moved)

    held = manipulated(edges, manip, T)
    resting = mask & ~held & ~manip[None, :]
    # the resting noise, never below the whole trajectory's robust estimate: an object that
    # rests only briefly (picked up at once, carried to the end) has too few resting frames
    # for its own estimate, which is then often far too small
    rest_var = np.maximum(mi_mod.noise_variance(x, resting, dd), noise)
    d = x.shape[-1]
    sig2 = np.maximum(rest_var, np.where(np.arange(d) < 3, prm.min_floor_pos, prm.min_floor_rot))
    limit = _chi2_isf(prm.alpha_rest, d)

    def distance(e):
        both = mask[:, e.i] & mask[:, e.j]
        return np.where(both, norm3(pos[:, e.i] - pos[:, e.j]), np.nan)

    hand_edges = [e for e in edges if manip[e.i] != manip[e.j]]
    moving_of = {}
    for e in hand_edges:
        o = e.j if manip[e.i] else e.i
        seg = slice(e.start, e.raw_end + 1)
        tail = np.flatnonzero(mask[seg, o])[-prm.alpha_w :] + e.start
        if not len(tail):
            continue
        ref = median(x[tail, o].T)  # the final pose, robust to one noisy frame
        dev = np.sum((x[seg, o] - ref) ** 2 / sig2[o], axis=-1)
        moving_of[id(e)] = mask[seg, o] & (dev > limit)  # hidden frames are not evidence of motion

    def prune(e, moving):
        runs = [(a, b) for a, b in _runs(moving) if b - a >= MOVING_RUN]
        return e.start + runs[-1][1] - 1 if runs else e.start

    first = {id(e): prune(e, moving_of[id(e)]) for e in hand_edges if id(e) in moving_of}
    for e in hand_edges:  # nor of rest while a near hand holds it
        if id(e) not in moving_of:
            continue
        o = e.j if manip[e.i] else e.i
        moving = moving_of[id(e)].copy()
        for f in hand_edges:
            if f is e or o not in (f.i, f.j):
                continue
            f_end = first.get(id(f), f.raw_end)
            lap = slice(max(f.start, e.start), min(f_end, e.raw_end) + 1)
            if lap.stop > lap.start and _near(distance(f)[lap], distance(e)[lap]):
                moving[lap.start - e.start : lap.stop - e.start] = True
        e.end = prune(e, moving)

    _after_releases(edges, manip)
    column = {(int(i), int(j)): p for p, (i, j) in enumerate(pairs)}
    edges = _resolve_hands(
        edges, manip, T, lambda e: high[:, column[(min(e.i, e.j), max(e.i, e.j))]], distance, prm.alpha_w
    )
    seg_ = Segmentation(demo, pairs, mi, floor, edges, resting, alpha_MI=prm.alpha_MI)
    seg_.steps, seg_.events = graph_events(demo, edges, min_frames=prm.alpha_w)
    return seg_
