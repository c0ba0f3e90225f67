"""Segment one demonstration into manipulation graphs and events (SparTa IV-A and IV-B).

The pipeline, per demonstration:

1. f(T) per object (position and unwrapped rotation vector, or position only) and the
   windowed MVN mutual information of every object pair (:mod:`.mi`); no pairs of two
   manipulators.
2. Edges. A run of frames with MI >= alpha_MI collects the pair's distances Z; once
   |Z| > alpha_Z, a connectivity model N(distance; mu, sigma) is fitted to Z (sigma at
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
   >= alpha_rest). Only runs of at least two frames outside the distribution count as
   motion, since a per-frame test at p = alpha_rest is bound to fail somewhere in a long
   rest. The manipulator itself is not
   tested: after a release the hand may linger and then leave, and it is the object that
   defines the effective end of the manipulation.
   An object-object edge starts no earlier than a hand's release of either object when
   its MI onset comes after that release (an object set down on another joins it when the
   hand lets go, not in the last frames of the placement).
6. Two hands join only through what they hold (:func:`_resolve_hands`): a hand's edge to
   an object that another hand holds counts only when the hand is as near the object as
   this recording's hands are to what they hold alone (at most twice the largest such
   distance model mean), and an object-object edge does not join two objects held by two
   different hands. Hands that merely move alike (both carrying something, an idle hand
   drifting) would otherwise make Merge / Split pairs.
7. G_t for every frame from the active edges, sparsified into G_s: the frames where some
   manipulator's subgraph H_m changes; a membership change undone within alpha_w frames
   (one MI window, the shortest span the MI can resolve) is no change (debounced per node,
   :func:`sparta_bt.learn.graphs.graph_events`).
8. Events between consecutive G_s (:mod:`sparta_bt.learn.graphs`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.stats import chi2

from sparta_bt.events import Event
from sparta_bt.learn.graphs import graph_events, manipulated

from . import mi as mi_mod


MOVING_RUN = 2  # frames in a row outside the resting distribution that count as motion


@dataclass(frozen=True)
class SegmentParams:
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
    i: int
    j: int
    start: int      # a': after back-propagation
    onset: int      # a: first frame with MI >= alpha_MI
    raw_end: int    # b: last frame with p_e >= alpha_e
    end: int        # b': after pruning (== raw_end for object-object edges)
    mu: float
    sigma: float


@dataclass
class Segmentation:
    """Everything segmentation found in one demonstration (what ``sparta-bt segment`` draws)."""

    demo: object
    pairs: np.ndarray            # (P, 2) object indices
    mi: np.ndarray               # (T, P)
    floor: np.ndarray            # (O, d)
    edges: list[Edge]
    resting: np.ndarray          # (T, O) bool
    alpha_MI: float = 0.18
    steps: list[tuple[int, dict]] = field(default_factory=list)   # G_s: (first frame, {manipulator: members})
    events: list[Event] = field(default_factory=list)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    m = np.concatenate([[False], mask, [False]]).astype(np.int8)
    d = np.diff(m)
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist()))


def _fit(z: np.ndarray, min_std: float) -> tuple[float, float]:
    z = z[np.isfinite(z)]
    return float(z.mean()), float(max(z.std(ddof=1) if len(z) > 1 else 0.0, min_std))


def _pe(dist: np.ndarray, mu: float, sigma: float) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return np.exp(-0.5 * ((dist - mu) / sigma) ** 2)


def _extend(dist, s, mu, sigma, alpha_e) -> int:
    """Last visible frame from s on that fits the model before the first visible one that does not."""
    pe = _pe(dist[s:], mu, sigma)
    vis = np.isfinite(dist[s:])
    fails = np.flatnonzero(vis & (pe < alpha_e))
    stop = fails[0] if len(fails) else len(pe)
    ok = np.flatnonzero(vis[:stop])
    return s + int(ok[-1]) if len(ok) else s


def _back(dist, s, lo, mu, sigma, alpha_e) -> int:
    """Move the start back from s while visible and fitting, never to lo or before."""
    if s <= lo + 1:
        return s
    seg = dist[lo + 1 : s]
    ok = np.isfinite(seg) & (_pe(seg, mu, sigma) >= alpha_e)
    bad = np.flatnonzero(~ok)
    return lo + 1 + (int(bad[-1]) + 1 if len(bad) else 0)


def smooth(dist: np.ndarray, w: int) -> np.ndarray:
    """Mean of the visible distances in a centred window of ``w`` frames (NaN where hidden)."""
    ok = np.isfinite(dist)
    kernel = np.ones(w)
    num = np.convolve(np.where(ok, dist, 0.0), kernel, mode="same")
    cnt = np.convolve(ok.astype(float), kernel, mode="same")
    return np.where(ok, num / np.maximum(cnt, 1.0), np.nan)


def pair_edges(mi_p, dist, i, j, prm: SegmentParams, scored=None) -> list[Edge]:
    """The edges of one object pair from its MI signal and its distances (NaN where hidden).

    The connectivity model is fitted to the per-frame distances ``dist`` of Z and scores
    ``scored``, the distances averaged over a centred window (the windowed observation of
    the paper's p_e, centred so that it neither lags nor leads), by default ``dist`` itself.
    """
    z_dist = dist
    dist = dist if scored is None else scored
    hi = mi_p >= prm.alpha_MI
    runs = _runs(hi)
    edges: list[Edge] = []
    prev_end = -1
    k = 0
    while k < len(runs):
        s, e = runs[k]
        k += 1
        if s <= prev_end or (e - s) <= prm.alpha_Z:
            continue
        z = [z_dist[s:e]]
        mu, sigma = _fit(z[0], prm.min_edge_std)
        b = _extend(dist, s, mu, sigma, prm.alpha_e)
        while k < len(runs) and runs[k][0] <= b:   # later high-MI runs inside the edge refine it
            z.append(z_dist[runs[k][0]:runs[k][1]])
            k += 1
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


def _split_edge(e: Edge, drop: np.ndarray, min_frames: int) -> list[Edge]:
    """The parts of edge ``e`` outside the frames ``drop`` (bool over the whole demo), each >= min_frames long."""
    keep = np.zeros(len(drop), bool)
    keep[e.start : e.end + 1] = True
    keep &= ~drop
    out = []
    for a, b in _runs(keep):
        if b - a >= min_frames:
            out.append(Edge(e.i, e.j, a, max(a, e.onset), b - 1, b - 1, e.mu, e.sigma))
    return out


def _resolve_hands(edges: list[Edge], manip: np.ndarray, T: int, min_frames: int) -> list[Edge]:
    """Join two hands' graphs only through what they hold (see the module docstring, step 6).

    - A manipulator-object edge while another manipulator also holds the object (a
      would-be Merge) is kept only if the hand is near the object the way this
      recording's hands are near what they hold: its distance model's mean is at most
      twice the largest mean of the manipulator-object edges that hold an object alone for
      at least ``min_frames`` frames. A hand that merely moves like an object carried by the
      other hand, from afar, does not hold it.
    - An object-object edge does not join two objects while each is held by a different
      manipulator and neither by both: moving alike in two hands is not being joined.
    """
    O = len(manip)
    hm = [e for e in edges if manip[e.i] != manip[e.j]]
    holders = np.zeros((T, O), np.int64)
    bit = {m: np.int64(1) << b for b, m in enumerate(np.flatnonzero(manip))}
    for e in hm:
        m, o = (e.i, e.j) if manip[e.i] else (e.j, e.i)
        holders[e.start : e.end + 1, o] |= bit[m]

    def alone(e):
        m, o = (e.i, e.j) if manip[e.i] else (e.j, e.i)
        span = holders[e.start : e.end + 1, o]
        return int(np.sum(span == bit[m]))

    solo = [e.mu for e in hm if alone(e) >= min_frames]
    reach = 2.0 * max(solo) if solo else np.inf
    out: list[Edge] = []
    for e in edges:
        if manip[e.i] == manip[e.j]:
            continue
        m, o = (e.i, e.j) if manip[e.i] else (e.j, e.i)
        shared = (holders[:, o] & ~bit[m]) != 0
        if e.mu > reach and shared[e.start : e.end + 1].any():
            out += _split_edge(e, shared, min_frames)
        else:
            out.append(e)
    holders[:] = 0
    for e in out:
        m, o = (e.i, e.j) if manip[e.i] else (e.j, e.i)
        holders[e.start : e.end + 1, o] |= bit[m]
    for e in edges:
        if manip[e.i] or manip[e.j]:
            continue
        hi, hj = holders[:, e.i], holders[:, e.j]
        apart = (hi != 0) & (hj != 0) & ((hi & hj) == 0)
        if apart[e.start : e.end + 1].any():
            out += _split_edge(e, apart, min_frames)
        else:
            out.append(e)
    return out


def segment(demo, prm: SegmentParams = SegmentParams()) -> Segmentation:
    """Segment ``demo`` into edges, G_s and events (see the module docstring)."""
    T, O = demo.visible.shape
    manip = np.asarray(demo.manipulator)
    x, mask = mi_mod.features(demo, prm.positions_only)
    floor = mi_mod.noise_floor(x, mask, prm.floor_scale, (prm.min_floor_pos, prm.min_floor_rot))
    iu, ju = np.triu_indices(O, 1)
    keep = ~(manip[iu] & manip[ju])
    pairs = np.stack([iu[keep], ju[keep]], axis=1)
    mi = mi_mod.windowed_mi(x, mask, floor, prm.alpha_w, pairs, threshold=prm.alpha_MI)
    pos = x[..., :3]
    edges: list[Edge] = []
    for p in np.flatnonzero((mi >= prm.alpha_MI).any(axis=0)):
        i, j = pairs[p]
        both = mask[:, i] & mask[:, j]
        dist = np.where(both, np.linalg.norm(pos[:, i] - pos[:, j], axis=-1), np.nan)
        edges += pair_edges(mi[:, p], dist, int(i), int(j), prm, smooth(dist, prm.alpha_w))

    held = manipulated(edges, manip, T)
    resting = mask & ~held & ~manip[None, :]
    rest_var = mi_mod.noise_variance(x, resting)
    d = x.shape[-1]
    sig2 = np.maximum(rest_var, np.where(np.arange(d) < 3, prm.min_floor_pos, prm.min_floor_rot))
    limit = chi2.isf(prm.alpha_rest, d)
    for e in edges:
        if manip[e.i] == manip[e.j]:
            continue
        o = e.j if manip[e.i] else e.i
        seg = slice(e.start, e.raw_end + 1)
        tail = np.flatnonzero(mask[seg, o])[-prm.alpha_w:] + e.start
        if not len(tail):
            continue
        ref = np.median(x[tail, o], axis=0)          # the final pose, robust to one noisy frame
        dev = np.sum((x[seg, o] - ref) ** 2 / sig2[o], axis=-1)
        moving = ~(mask[seg, o] & (dev <= limit))
        runs = [(a, b) for a, b in _runs(moving) if b - a >= MOVING_RUN]
        e.end = e.start + runs[-1][1] - 1 if runs else e.start

    _after_releases(edges, manip)
    edges = _resolve_hands(edges, manip, T, prm.alpha_w)
    seg_ = Segmentation(demo, pairs, mi, floor, edges, resting, alpha_MI=prm.alpha_MI)
    seg_.steps, seg_.events = graph_events(demo, edges, min_frames=prm.alpha_w)
    return seg_
