"""From events and an object match to a task skeleton (SparTa IV-D).

1. Every event is translated into matched (global) objects; objects outside the match are
   dropped from it.
2. The activated set A_T: objects added to a manipulator graph in more than alpha_A of the
   demonstrations. Other objects are removed from every Add's G' and from manipulator
   graphs (Adds left empty disappear).
3. The template (the paper's E^-) by consensus: demonstrations' Add events are compared
   as multisets of (objects, receiving graph) (order is left to step 7). A demonstration
   may be the template only if, for more than alpha_A of the others, it has at least
   alpha_A of their Adds; among those, the one with the fewest events is the template (the
   paper's rule), so one that failed (few or no events) is not taken for the task; before
   that, the one that missed the fewest Adds most demonstrations show (:meth:`Extractor.
   _missed`: its objects end up displaced there anyway, so its segmentation lost them).
   With three or more demonstrations, one that has no more than alpha_A of the
   template's Adds is set aside: it disagrees with the rest (a failed recording or
   segmentation), and the skeleton is fitted without it (:func:`fit_skeleton` matches
   objects again without it and reports it).
4. For every Add in E^-, in order, the candidate events of every other demonstration:
   same G' and same receiving graph H_m for a manipulator Add; same G' and an overlapping
   world graph for an Add to the world (``H_W,i ∩ H_W,j ≠ ∅``). A record of the objects
   currently held filters the G' of world Adds, and an event serves one step at most.
   Merge and Split are commutative in the matching (objects are matched by Adds alone).
   Beyond the paper, they become steps too (a robot with two arms executes them): a Merge
   is a step whose ``to`` is the hand that joins (the one that held nothing), with goals of
   the held objects relative to it; a Split is a step whose ``to`` is the hand that lets go
   (the one whose pose relative to the objects changes most in the second after the event),
   with goals of the objects relative to the world objects, as for a placement. Their
   candidates are the other demonstrations' events of the same type and hands.
5. Among the combinations of candidates (one per demonstration), the one whose relative-
   pose distributions (l_T_o and o_T_l for l in H, o in G') have the lowest average
   entropy probability is chosen: over all combinations' distributions, the mean and
   spread of the entropies give each distribution a z-score, clamped to <= 0, and its
   normal CDF; the combination with the lowest mean CDF wins (it holds the most
   distinctly low-entropy relations). Beyond ``max_combinations`` the combination is found
   by coordinate descent on the mean entropy instead.
   The relative poses of a placement (an Add to the world) are taken at its *goal frame*
   (:func:`goal_frames`), not at the event's: the middle of the span up to the
   demonstration's next event, over which the objects rest where they were set down. The
   release's own frame lies where the segmentation's tolerance ends, while the hand still
   lowers the object: a goal taken there was off towards the approach by about twice the
   tracking noise, the same way in every demonstration. A grasp keeps its frame.
6. The step keeps, per moved object, the references whose entropy is at most the mean over
   its references; with ``minimize`` a world step keeps only the lowest-entropy reference.
   A step seen in no more than alpha_A of the demonstrations is dropped (when there are
   several demonstrations).
7. Beyond the paper, waypoints: between a grasp step and the next step of its objects, a
   phase where the held objects dwell (their pose speed ``v + REACH * w`` under
   :data:`DWELL_FRACTION` of its 95th percentile over the held interval, measured over and
   lasting at least ``dwell`` seconds (that many frames at the demonstration's rate), and
   under that fraction of the motions on either side, away from the interval's ends: not the rest after the grasp
   or before the release) becomes a waypoint step when it recurs in more than alpha_A of
   the demonstrations. The template's dwells (or, if it has another number than most, the
   dwells of a demonstration with the median number) are matched in order with the other
   demonstrations' by the same entropy scoring as step 5, over the world objects; the
   step keeps the goal relative to the lowest-entropy reference and the median dwell time,
   unless that goal's position spread exceeds DWELL_FRACTION of the distance the held
   objects travel (pauses that recur in time but not in place).
8. Partial order: two steps are free when some demonstration shows them in the other
   order than another does (by the frames of the events chosen for them). Template ranges
   spanned by free pairs form blocks; a block's steps fall into chains (steps that are not
   free of each other, or move a shared object, in template order), and a block of two or
   more chains becomes an ``unordered`` group of the skeleton: its chains may run in any
   order, or at once. Every two steps in different chains were seen in both orders.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections import Counter
from dataclasses import dataclass

import numpy as np
from scipy.stats import norm

from .. import geometry
from ..events import WORLD
from ..skeleton import RelativePoseGoal, SkeletonObject, Step, TaskSkeleton
from .matching import match_objects

REACH = 0.1  # m: a turn of 1 rad/s counts, in a held object's pose speed, as 0.1 m/s
DWELL_FRACTION = 0.1  # a held object dwells while its pose speed is under this fraction of its 95th percentile


@dataclass(frozen=True)
class GEvent:
    """An event in matched-object ids (ints); ``to`` is an id or WORLD."""

    type: str
    objects: frozenset
    to: object
    manipulators: frozenset
    graph: frozenset
    demo: int
    frame: int
    at: int | None = None  # the frame its goals' poses come from (:func:`goal_frames`; None: ``frame``)

    @property
    def goal_frame(self) -> int:
        """The frame whose poses the event's goals use."""
        return self.frame if self.at is None else self.at


def goal_frames(events, n_frames: int) -> list[int | None]:
    """Per event of one demonstration (in order), the frame whose poses its goals use: for an Add to the world (a
    placement), the middle of the frames from it to the next event's (or the last frame), over which the objects
    rest where they were set down; for any other event, or one without a frame, None (its own frame).

    A grasp keeps its own frame: in the hand the object can shift once it is carried (a plate sagging under its
    load), and the grasp is how the hand took it."""
    frames = sorted({e.frame for e in events if e.frame is not None})
    out: list[int | None] = []
    for e in events:
        if e.type != "add" or e.to != WORLD or e.frame is None:
            out.append(None)
            continue
        k = int(np.searchsorted(frames, e.frame, side="right"))
        end = frames[k] if k < len(frames) else n_frames
        out.append((e.frame + end) // 2 if end - e.frame > 1 else e.frame)
    return out


def translate(events, demo, n: int, gid: dict) -> list[GEvent]:
    """Demonstration ``n``'s events in matched-object ids (step 1 of the module docstring).

    ``gid`` maps an object's index in ``demo`` to its matched id; objects outside the match
    are dropped from each event, an Add left without objects (or whose receiving graph is
    outside the match) is dropped, and a Merge or Split is kept only while both of its
    manipulators are matched.
    """
    index = {name: k for k, name in enumerate(demo.names)}  # a KeyError for a name the recording lacks

    def matched(names) -> frozenset:
        return frozenset(gid[index[o]] for o in names if index[o] in gid)

    out = []
    for e, at in zip(events, goal_frames(events, demo.n_frames)):
        objs, graph = matched(e.objects), matched(e.graph)
        if e.type == "add":
            to = WORLD if e.to == WORLD else gid.get(index[e.to])
            if to is None or not objs:
                continue
            out.append(GEvent("add", objs, to, frozenset(), graph, n, e.frame, at))
        else:
            ms = matched(e.manipulators)
            if len(ms) == 2:
                out.append(GEvent(e.type, frozenset(), None, ms, graph, n, e.frame))
    return out


def _pose_at(demo, frame: int, o: int):
    """The pose of object o at frame, or at the nearest frame where it is visible.

    Tracking drops out; an object that rests (a placement's reference, typically) is
    where it was last seen, so the nearest visible frame stands in however far it is.
    """
    if demo.visible[frame, o]:
        return demo.poses[frame, o]
    vis = np.flatnonzero(demo.visible[:, o])
    if not len(vis):
        return None
    return demo.poses[int(vis[np.argmin(np.abs(vis - frame))]), o]


def batch_entropies(rel: np.ndarray, floor) -> tuple[np.ndarray, np.ndarray]:
    """Entropies ``(L,)`` of the tangent Gaussians of L sets of N poses ``(L, N, 4, 4)``, and of the sets of their inverses.

    The same model as :func:`sparta_bt.skeleton.fit_gaussian` (mean position, chordal mean
    rotation, residual covariance plus the floor), vectorised over the L sets. The inverses'
    chordal mean is the transpose of the poses' and each of their residual rotations is a
    residual of the poses turned by the mean and negated (``log(Rm R^T) = -Rm log(Rm^T R)``),
    so one SVD and one logarithm serve both.
    """
    N = rel.shape[1]
    R, pos = rel[..., :3, :3], rel[..., :3, 3]
    Rm = geometry.nearest_rotation(R.sum(axis=1))  # chordal mean: project the sum onto SO(3)
    dr = geometry.rotation_log_between(Rm[:, None], R)  # log(Rm^T R), (L, N, 3)
    floor_ = np.diag([floor[0]] * 3 + [floor[1]] * 3)

    def entropy(p, r):
        x = np.concatenate([p - p.mean(axis=1, keepdims=True), r], axis=-1)
        cov = np.einsum("lni,lnj->lij", x, x) / max(N - 1, 1) + floor_
        return 0.5 * (6 * (1 + np.log(2 * np.pi)) + np.linalg.slogdet(cov)[1])

    inv_pos = -np.einsum("lnji,lnj->lni", R, pos)  # the inverses' positions, -R^T p
    return entropy(pos, dr), entropy(inv_pos, -np.einsum("lij,lnj->lni", Rm, dr))


class Extractor:
    """Steps 2-7 of the module docstring for one set of demonstrations and their object match.

    ``events`` holds one event list per demonstration and ``phi`` the matched object indices
    ``(G, N)`` (:func:`~sparta_bt.learn.matching.match_objects`); ``goal_floor`` is the
    (m^2, rad^2) variance floor of the goals. Building it translates the events and filters
    them to the activated objects; :meth:`run` extracts the skeleton.
    """

    def __init__(
        self,
        demos,
        events,
        phi,
        alpha_A=0.5,
        minimize=False,
        goal_floor=(1e-5, 1e-4),
        max_combinations=256,
        waypoints=True,
        dwell=0.4,
    ):
        self.demos = demos
        self.waypoints = waypoints
        self.dwell = float(dwell)
        self.N = len(demos)
        self.alpha_A = alpha_A
        self.minimize = minimize
        self.floor = goal_floor
        self.max_combinations = max_combinations
        self.phi = phi
        self.gid = [{int(phi[g, n]): g for g in range(len(phi))} for n in range(self.N)]
        self.gmanip = {g for g in range(len(phi)) if demos[0].manipulator[phi[g, 0]]}
        self.gevents = [translate(ev, d, n, self.gid[n]) for n, (ev, d) in enumerate(zip(events, demos))]
        self._pose_cache: dict = {}
        self._filter_activated()
        # each event's index in its demonstration's list (the first of equal ones, as list.index finds it), and
        # each demonstration's Adds by where they go, in order: the only events a template Add can be matched with
        self._index = [{} for _ in self.gevents]
        self._adds_to: list[dict] = [{} for _ in self.gevents]
        for at, to, evs in zip(self._index, self._adds_to, self.gevents):
            for j, e in enumerate(evs):
                at.setdefault(e, j)
                if e.type == "add":
                    to.setdefault(e.to, []).append((j, e))

    # -- 2. activated objects -----------------------------------------------------------------
    def _filter_activated(self):
        counts = Counter()
        for evs in self.gevents:
            counts.update({o for e in evs if e.type == "add" and e.to != WORLD for o in e.objects})
        self.activated = {o for o, c in counts.items() if c / self.N > self.alpha_A}
        keep = self.activated | self.gmanip
        out = []
        for evs in self.gevents:
            new = []
            for e in evs:
                if e.type == "add":
                    objs = e.objects & self.activated
                    if not objs:
                        continue
                    graph = e.graph if e.to == WORLD else (e.graph & keep)
                    e = GEvent("add", objs, e.to, e.manipulators, graph, e.demo, e.frame, e.at)
                new.append(e)
            out.append(new)
        self.gevents = out

    # -- 4. candidates ----------------------------------------------------------------------------
    @staticmethod
    def _psi(e: GEvent, f: GEvent, objs: frozenset, held: set) -> bool:
        if f.type != "add" or f.to != e.to:
            return False
        fobjs = f.objects & held if e.to == WORLD else f.objects
        if fobjs != objs:
            return False
        return bool(f.graph & e.graph) if e.to == WORLD else f.graph == e.graph

    def _references(self, combo: list[GEvent], objs) -> list:
        refs = None
        for e in combo:
            h = set(e.graph) - set(e.objects)
            refs = h if refs is None else refs & h
        return sorted(refs or ())

    def _poses(self, n: int, frame: int) -> np.ndarray:
        """World poses ``(G, 4, 4)`` of every matched object in demonstration ``n`` at ``frame`` (an event's),
        NaN where one is not seen near it."""
        key = (n, frame)
        if key not in self._pose_cache:
            d = self.demos[n]
            cols = self.phi[:, n].astype(int)
            seen = np.asarray(d.visible[frame, cols], bool)
            P = np.full((len(self.phi), 4, 4), np.nan)
            P[seen] = d.poses[frame, cols[seen]]
            for g in np.flatnonzero(~seen):  # not seen at the event: the nearest frame where it is
                T = _pose_at(d, frame, int(cols[g]))
                if T is not None:
                    P[g] = T
            self._pose_cache[key] = P
        return self._pose_cache[key]

    def _relative_poses(self, asks, refs=None) -> list[tuple[list, np.ndarray]]:
        """Per combination of ``asks`` ``[(combination, objects), ...]``, the pairs ``[(o, l), ...]`` and samples
        ``(S, N, 4, 4)`` of l_T_o for its objects o, over the references its events share (or ``refs``); pairs
        with an unseen sample are left out.

        The combinations of :meth:`_choose` are choices among a few events per demonstration:
        those with the same references, length and objects take their samples from one batch
        over the events they share.
        """
        combos = [combo for combo, _ in asks]
        groups: dict = {}
        for c, (combo, objs) in enumerate(asks):
            r = tuple(self._references(combo, objs) if refs is None else sorted(refs))
            groups.setdefault((r, len(combo), frozenset(objs)), []).append(c)
        out: list = [None] * len(combos)
        for (r, N, objs), members in groups.items():
            if not r:
                for c in members:
                    out[c] = ([], np.zeros((0, N, 4, 4)))
                continue
            R = np.array(r, dtype=int)
            events: dict = {}  # each event once, in order
            at = np.array(
                [[events.setdefault((e.demo, e.goal_frame), len(events)) for e in combos[c]] for c in members]
            )
            P = np.stack([self._poses(n, f) for n, f in events])  # (U, G, 4, 4)
            inv_refs = geometry.inverse(P[:, R])  # (U, L, 4, 4)
            objects = sorted(objs)
            # (M, objects x references, N, 4, 4): each combination's samples of every pair, objects first
            rel = np.stack([geometry.compose(inv_refs, P[:, o][:, None])[at].swapaxes(1, 2) for o in objects], axis=1)
            rel = rel.reshape(len(members), len(objects) * len(R), N, 4, 4)
            ok = np.isfinite(rel).all(axis=(2, 3, 4))  # (M, pairs)
            every = [(o, int(l)) for o in objects for l in R]
            for row, c in enumerate(members):
                if ok[row].all():
                    out[c] = (every, rel[row])
                else:
                    keep = np.flatnonzero(ok[row])
                    out[c] = ([every[q] for q in keep], rel[row][keep])
        return out

    def _entropy_sets(self, asks, refs=None) -> list[tuple[list, np.ndarray, np.ndarray, np.ndarray]]:
        """Per combination of ``asks`` ``[(combination, objects), ...]``: its pairs ``[(o, l), ...]``, their
        entropies of l_T_o and of o_T_l ``(S,)`` each, and their samples ``(S, N, 4, 4)``
        (:meth:`_relative_poses`); the entropies of all of them in one batch."""
        sets = self._relative_poses(asks, refs)
        none = np.zeros(0)
        out: list = [(keys, none, none, rel) for keys, rel in sets]
        by_size: dict = {}  # combinations of one size (all of them, in _choose) share a batch
        for c, (keys, rel) in enumerate(sets):
            if len(keys):
                by_size.setdefault(rel.shape[1], []).append(c)
        for group in by_size.values():
            h1, h2 = batch_entropies(np.concatenate([sets[c][1] for c in group]), self.floor)
            start = 0
            for c in group:
                keys, rels = sets[c]
                out[c] = (keys, h1[start : start + len(keys)], h2[start : start + len(keys)], rels)
                start += len(keys)
        return out

    @staticmethod
    def _as_dict(entropy_set) -> dict:
        """{(o, l): (entropy of l_T_o, entropy of o_T_l, samples)} of one of :meth:`_entropy_sets`."""
        keys, h1, h2, rels = entropy_set
        return {key: (float(h1[k]), float(h2[k]), rels[k]) for k, key in enumerate(keys)}

    def _entropies(self, combo, objs, refs=None) -> dict:
        """{(o, l): (entropy of l_T_o, entropy of o_T_l, samples)} for the combination, over the
        references its events share (or ``refs``)."""
        return self._as_dict(self._entropy_sets([(combo, objs)], refs)[0])

    def _choose(self, e: GEvent, options: list[list[GEvent]], objs, refs=None):
        if not options:
            combos = [[e]]
        else:
            sizes = [len(o) for o in options]
            if np.prod(sizes, dtype=float) <= self.max_combinations:
                combos = [[e, *c] for c in itertools.product(*options)]
            else:
                return self._descend(e, options, objs, refs)
        sets = self._entropy_sets([(c, objs) for c in combos], refs)
        values = [np.stack([h1, h2], axis=1).ravel() for _, h1, h2, _ in sets]  # each pair's two, in turn
        pool = np.concatenate(values)
        if len(combos) == 1 or len(pool) < 2:
            return combos[0], self._as_dict(sets[0])
        mu, sd = pool.mean(), max(pool.std(), 1e-9)
        cdf = norm.cdf(np.minimum(0.0, (pool - mu) / sd))  # every combination's at once
        ends = np.cumsum([len(v) for v in values])
        scores = [float(np.mean(cdf[b - len(v) : b])) if len(v) else np.inf for v, b in zip(values, ends)]
        best = int(np.argmin(scores))
        return combos[best], self._as_dict(sets[best])

    def _descend(self, e, options, objs, refs=None):
        choice = [o[0] for o in options]

        def score(ch):
            en = self._entropies([e, *ch], objs, refs)
            return np.mean([s for v in en.values() for s in v[:2]]) if en else np.inf

        best = score(choice)
        for _ in range(3):
            changed = False
            for i, opts in enumerate(options):
                for cand in opts:
                    trial = choice[:i] + [cand] + choice[i + 1 :]
                    sc = score(trial)
                    if sc < best - 1e-12:
                        best, choice, changed = sc, trial, True
            if not changed:
                break
        combo = [e, *choice]
        return combo, self._entropies(combo, objs, refs)

    # -- 3. the template by consensus -------------------------------------------------------------
    def _adds(self, n: int) -> Counter:
        return Counter((e.objects, e.to) for e in self.gevents[n] if e.type == "add")

    def consensus(self) -> tuple[int, list[float]]:
        """The template demonstration and, per demonstration, the fraction of the template's Adds it has.

        A demonstration can be the template when, for more than alpha_A of the others, it
        has at least alpha_A of their Adds; among those, the one with the fewest events is
        the template (the paper's E^-: a step that some demonstrations do without is not
        part of the task). Before that, the fewest *missed* Adds: an Add that more than
        alpha_A of all demonstrations show is missed by one that lacks it although its
        objects end up displaced there by at least half as much as where it is shown
        (:meth:`_missed`): that recording's segmentation lost a step it did (a tracker
        lost for one carry), and as the template it would drop the step. Without any
        valid demonstration, the one that shares most with the others is.
        """
        adds = [self._adds(n) for n in range(self.N)]
        sizes = [sum(a.values()) for a in adds]

        def shared(a, b):
            return sum((adds[a] & adds[b]).values())

        def has_most(a, b):  # a has at least alpha_A of b's Adds
            return sizes[b] == 0 or shared(a, b) / sizes[b] >= self.alpha_A

        others = max(self.N - 1, 1)
        valid = [
            n
            for n in range(self.N)
            if self.N == 1 or sum(has_most(n, m) for m in range(self.N) if m != n) / others > self.alpha_A
        ]
        score = [sum(shared(n, m) / max(sizes[n], sizes[m], 1) for m in range(self.N) if m != n) for n in range(self.N)]
        missed = self._missed(adds)
        if valid:
            tpl = min(valid, key=lambda n: (missed[n], len(self.gevents[n]), -score[n], n))
        else:
            tpl = min(range(self.N), key=lambda n: (-score[n], len(self.gevents[n]), n)) if self.N else 0
        K = sizes[tpl] if self.N else 0
        cover = [1.0 if K == 0 else shared(n, tpl) / K for n in range(self.N)]
        return tpl, cover

    def _missed(self, adds: list[Counter]) -> list[int]:
        """Per demonstration, the Adds that more than alpha_A of the demonstrations show and it lacks, although
        every object of the Add is displaced in it (first to last seen position) by at least half the median
        displacement of the demonstrations that show the Add."""
        seen = Counter(key for a in adds for key in a)
        common = [key for key, c in seen.items() if c / max(self.N, 1) > self.alpha_A]
        shift: dict = {}

        def displaced(n: int, g: int) -> float:
            if (n, g) not in shift:
                d, k = self.demos[n], int(self.phi[g, n])
                vis = np.flatnonzero(d.visible[:, k])
                shift[n, g] = (
                    float(np.linalg.norm(d.poses[vis[-1], k, :3, 3] - d.poses[vis[0], k, :3, 3])) if len(vis) else 0.0
                )
            return shift[n, g]

        out = [0] * self.N
        for key in common:
            shown = [n for n in range(self.N) if key in adds[n]]
            for n in range(self.N):
                if key not in adds[n] and all(
                    displaced(n, g) >= 0.5 * float(np.median([displaced(m, g) for m in shown])) > 0 for g in key[0]
                ):
                    out[n] += 1
        return out

    def _goals(self, ents: dict, objs, gname: dict, world: bool) -> list:
        """Each object's goals: the references whose entropy is at most the mean over its references
        (with ``minimize``, a world step keeps only the lowest)."""
        return self._fit_goals([self._goal_samples(ents, objs, gname, world)])[0]

    def _fit_goals(self, samples: list) -> list[list]:
        """The goals of each ``(pairs, samples)`` of :meth:`_goal_samples`, fitted in one batch per
        number of demonstrations (:meth:`~sparta_bt.skeleton.RelativePoseGoal.fit_many`)."""
        out: list[list] = [[] for _ in samples]
        by_size: dict = {}
        for k, (pairs, rels) in enumerate(samples):
            if pairs:
                by_size.setdefault(len(rels[0]), []).append(k)
        for group in by_size.values():
            pairs = [p for k in group for p in samples[k][0]]
            goals = RelativePoseGoal.fit_many(pairs, np.array([r for k in group for r in samples[k][1]]), self.floor)
            at = 0
            for k in group:
                out[k] = goals[at : at + len(samples[k][0])]
                at += len(samples[k][0])
        return out

    def _goal_samples(self, ents: dict, objs, gname: dict, world: bool) -> tuple[list, list]:
        """The ``(object, reference)`` names and samples ``(N, 4, 4)`` of the goals :meth:`_goals` fits."""
        pairs, rels = [], []
        for o in sorted(objs):
            cands = [(0.5 * (v[0] + v[1]), l, v[2]) for (oo, l), v in ents.items() if oo == o]
            if not cands:
                continue
            cands.sort(key=lambda c: c[0])
            if self.minimize and world:
                cands = cands[:1]
            else:
                mean_s = np.mean([c[0] for c in cands])
                cands = [c for c in cands if c[0] <= mean_s + 1e-12]
            pairs += [(gname[o], gname[l]) for _, l, _ in cands]
            rels += [rel for _, _, rel in cands]
        return pairs, rels

    def _moved_apart(self, e: GEvent, m: int, objs) -> float:
        """How far (m) hand ``m`` moves relative to ``objs`` in the second after event ``e``."""
        d = self.demos[e.demo]
        end = int(np.searchsorted(d.t, d.t[e.frame] + 1.0))
        end = min(max(end, e.frame + 1), len(d.t) - 1)
        out = 0.0
        for o in objs:
            a = [_pose_at(d, f, int(self.phi[m, e.demo])) for f in (e.frame, end)]
            b = [_pose_at(d, f, int(self.phi[o, e.demo])) for f in (e.frame, end)]
            if any(x is None for x in a + b):
                continue
            r0, r1 = (geometry.relative(b[k], a[k])[:3, 3] for k in (0, 1))
            out += float(np.linalg.norm(r1 - r0))
        return out

    def _two_hand_step(self, e: GEvent, nminus: int, used: list, hands: dict, gname: dict):
        """The Merge or Split step of template event ``e`` (its goals still to fit), its frames per
        demonstration and its goals' samples (:meth:`_goal_samples`), or None (seen in no more
        than alpha_A of the demonstrations, or its hands cannot be told apart)."""
        pair = sorted(e.manipulators)
        if e.type == "merge":
            empty = [m for m in pair if not hands.get(m)]
            full = [m for m in pair if hands.get(m)]
            if len(empty) != 1 or len(full) != 1:
                return None
            hand, objs = empty[0], frozenset(hands[full[0]])
        else:
            objs = frozenset(hands.get(pair[0], set()) & hands.get(pair[1], set()))
            if not objs:
                return None
            hand = None
        options = []
        for n in range(self.N):
            if n == nminus:
                continue
            opts = [
                f
                for j, f in enumerate(self.gevents[n])
                if j not in used[n] and f.type == e.type and f.manipulators == e.manipulators
            ]
            if opts:
                options.append(opts[:1])  # the first not yet used: Merges and Splits of one pair come in turn
        if self.N > 1 and (1 + len(options)) / self.N <= self.alpha_A:
            return None
        combo = [e, *[o[0] for o in options]]
        for f in combo:
            used[f.demo].add(self._index[f.demo][f])
        if hand is None:  # a Split: the hand that moves away from the objects lets go
            hand = max(pair, key=lambda m: sum(self._moved_apart(f, m, objs) for f in combo))
            refs = {g for g in range(len(self.phi)) if g not in self.gmanip and g not in objs}
        else:
            refs = {hand}
        ents = self._entropies(combo, objs, refs)
        goals = self._goal_samples(ents, objs, gname, world=e.type == "split")  # fitted with the others
        if e.type == "merge":
            hands[hand] = set(objs)
        else:
            hands[hand] = set()
        names = tuple(sorted(gname[o] for o in objs))
        step = Step(names, gname[hand], (), len(combo), type=e.type)
        return step, {f.demo: f.frame for f in combo}, goals

    # -- 7. waypoints ---------------------------------------------------------------------------
    def _dwells(self, n: int, objs, a: int, b: int) -> list[tuple[int, int]]:
        """The dwells ``(first, last)`` frame of held objects ``objs`` (ids) in demonstration ``n``
        strictly inside its held interval ``a..b`` (module docstring, 7)."""
        return self._dwells_many([(n, objs, a, b)])[0]

    def _dwells_many(self, asks) -> list[list[tuple[int, int]]]:
        """:meth:`_dwells` of each ``(n, objs, a, b)`` in ``asks``; the rotations of all of them in one batch."""
        parts, before, after = [], [], []
        for n, objs, a, b in asks:
            part = self._motion(n, objs, a, b)
            parts.append(part)
            for _, _, _, _, (R0, R1) in part[1] if part else ():
                before.append(R0)
                after.append(R1)
        if not before:
            return [[] for _ in asks]
        turns = geometry.norm3(geometry.rotation_log_between(np.concatenate(before), np.concatenate(after)))
        out: list[list[tuple[int, int]]] = []
        at = 0
        for (n, objs, a, b), part in zip(asks, parts):
            if part is None:
                out.append([])
                continue
            f, motions = part
            speed = np.zeros(len(f))
            for o, ok, v, dt, _ in motions:
                w = turns[at : at + len(dt)] / dt
                at += len(dt)
                u = np.where(ok, v + REACH * w, np.nan)  # unseen: neither moving nor at rest
                speed = np.fmax(speed, u) if o != min(objs) else u
            out.append(self._dwell_runs(n, objs, a, b, f, speed))
        return out

    def _motion(self, n: int, objs, a: int, b: int):
        """The frames ``f`` of ``a..b`` and, per held object, what its pose speed is made of over the
        shortest dwell around each: ``(o, seen, position speed, time, (rotation before, rotation after))``;
        None if ``a..b`` is too short for a dwell strictly inside it."""
        d = self.demos[n]
        frames = max(3, int(np.ceil(self.dwell * self._rate(n))))  # the shortest dwell, in this one's frames
        if b - a < 3 * frames:
            return None
        s = max(1, frames // 2)  # the speed over the shortest dwell (less noise than frame to frame)
        f = np.arange(a, b + 1)
        lo, hi = np.maximum(f - s, a), np.minimum(f + s, b)  # within a..b
        motions = []
        for o in objs:
            k = int(self.phi[o, n])
            ok = d.visible[lo, k] & d.visible[hi, k]  # a visible pose is finite (Demonstration checks it)
            P0, P1 = d.poses[lo, k], d.poses[hi, k]
            if not ok.all():
                P0[~ok] = P1[~ok] = np.eye(4)
            dt = np.maximum(d.t[hi] - d.t[lo], 1e-9)
            v = geometry.norm3(P1[:, :3, 3] - P0[:, :3, 3]) / dt
            motions.append((o, ok, v, dt, (P0[:, :3, :3], P1[:, :3, :3])))
        return f, motions

    def _dwell_runs(self, n: int, objs, a: int, b: int, f: np.ndarray, speed: np.ndarray) -> list[tuple[int, int]]:
        """The dwells in frames ``f`` (``a..b``) from the held objects' pose ``speed`` there (NaN: unseen)."""
        frames = max(3, int(np.ceil(self.dwell * self._rate(n))))
        seen = np.isfinite(speed)
        if seen.sum() < frames:
            return []
        rest = seen & (speed < DWELL_FRACTION * _percentile_95(speed[seen]))
        away = None  # how far the held objects are from the grasp and the release: only for a slow run
        out = []
        ends = np.flatnonzero(np.diff(np.concatenate([[0], rest.astype(np.int8), [0]])))  # each run's start, stop
        for start, i in zip(ends[::2].tolist(), ends[1::2].tolist()):
            if i - start < frames:
                continue
            mid, L = (start + i - 1) // 2, 2 * frames
            # slow beside the motions on either side (not the slow start of a slow motion), and
            # not the rest at the grasp or at the release
            before, after = speed[max(0, start - L) : start], speed[i : i + L]
            beside = min(np.fmax.reduce(before, initial=0.0), np.fmax.reduce(after, initial=0.0))  # unseen left out
            if speed[start:i].mean() < DWELL_FRACTION * beside:  # a run at rest is seen throughout
                away = self._away(n, objs, a, b, f) if away is None else away
                if away[mid] > DWELL_FRACTION * np.nanmax(away):
                    out.append((int(f[start]), int(f[i - 1])))
        return out

    def _away(self, n: int, objs, a: int, b: int, f: np.ndarray) -> np.ndarray:
        """How far (m, turns at ``REACH``) the held objects ``objs`` are in frames ``f`` from where they
        were at ``a`` (the grasp) and at ``b`` (the release), the nearer of the two."""
        d = self.demos[n]
        away = np.zeros(len(f))
        for o in objs:
            k = int(self.phi[o, n])
            T = d.poses[f, k]
            ends = np.stack([_pose_at(d, a, k), _pose_at(d, b, k)])
            Rt = np.nan_to_num(T[:, :3, :3]) + (~np.isfinite(T[:, :3, :3])) * np.eye(3)
            turn = geometry.norm3(geometry.rotation_log(np.einsum("eji,njk->enik", ends[:, :3, :3], Rt)))
            dist = geometry.norm3(T[None, :, :3, 3] - ends[:, None, :3, 3]) + REACH * turn  # (2, n)
            away = np.fmax(away, np.minimum(dist[0], dist[1]))
        return away

    def _waypoint_steps(self, steps, frames, gname) -> tuple[list, list]:
        """``steps`` and ``frames`` with the waypoint steps inserted after each grasp (module docstring, 7)."""
        world = {g for g in range(len(self.phi)) if g not in self.gmanip}
        ids = {v: k for k, v in gname.items()}
        held: dict = {}  # per grasp step: its objects, and the frames it holds them in each demonstration
        for i, step in enumerate(steps):
            if step.type != "add" or step.to == WORLD:
                continue
            objs = frozenset(ids[o] for o in step.objects)
            j = next((k for k in range(i + 1, len(steps)) if set(steps[k].objects) & set(step.objects)), None)
            if j is None:
                continue
            demos = sorted(set(frames[i]) & set(frames[j]))
            held[i] = objs, {n: (frames[i][n], self._held_until(n, objs, frames[i][n], frames[j][n])) for n in demos}
        asks = [(n, objs, *ab) for objs, ends in held.values() for n, ab in ends.items()]
        found = iter(self._dwells_many(asks))  # every grasp's in one batch
        out_s, out_f = [], []
        for i, step in enumerate(steps):
            out_s.append(step)
            out_f.append(frames[i])
            if i not in held:
                continue
            objs, ends = held[i]
            demos = list(ends)
            dwells = {n: next(found) for n in demos}
            travel = {n: self._travel(n, objs, *ends[n]) for n in demos}
            counts = sorted(len(v) for v in dwells.values())
            if not counts or counts[len(counts) // 2] == 0:
                continue
            median = counts[len(counts) // 2]
            lead = (
                self.nminus
                if len(dwells.get(self.nminus, ())) == median
                else next(n for n in demos if len(dwells[n]) == median)
            )
            refs = world - objs
            after = {n: -1 for n in demos}  # the last dwell used, per demonstration (they come in order)
            K = len(dwells[lead])
            for q, (first, last) in enumerate(dwells[lead]):
                e = GEvent("waypoint", objs, ids[step.to], frozenset(), frozenset(refs), lead, (first + last) // 2)
                options, spans = [], {lead: (first, last)}
                for n in demos:
                    if n == lead:
                        continue
                    # in order, leaving a dwell for each of the lead's later ones (a demonstration with
                    # fewer dwells than that offers them to the later ones)
                    room = len(dwells[n]) - (K - q)
                    opts = [
                        GEvent("waypoint", objs, e.to, frozenset(), e.graph, n, (a + b) // 2)
                        for k, (a, b) in enumerate(dwells[n])
                        if after[n] < k <= room
                    ]
                    if opts:
                        options.append(opts)
                if self.N > 1 and (1 + len(options)) / self.N <= self.alpha_A:
                    continue
                combo, ents = self._choose(e, options, objs, refs)
                for c in combo:
                    k = next(k for k, (a, b) in enumerate(dwells[c.demo]) if (a + b) // 2 == c.frame)
                    after[c.demo] = k
                    spans[c.demo] = dwells[c.demo][k]
                if not ents:
                    continue
                best = min(ents.items(), key=lambda kv: 0.5 * (kv[1][0] + kv[1][1]))
                (o, l), (_, _, rel) = best
                goal = RelativePoseGoal.fit(gname[o], gname[l], rel, self.floor)
                spread = float(np.sqrt(np.linalg.eigvalsh(goal.cov[:3, :3])[-1]))
                if spread > DWELL_FRACTION * np.median(list(travel.values())):
                    continue  # pauses that recur in time but not in place
                dwell = float(np.median([(b - a + 1) / self._rate(n) for n, (a, b) in spans.items()]))
                out_s.append(Step(step.objects, step.to, (goal,), len(combo), type="waypoint", dwell=round(dwell, 3)))
                out_f.append({c.demo: c.frame for c in combo})
        return out_s, out_f

    def _travel(self, n: int, objs, a: int, b: int) -> float:
        """How far (m) the held objects get from where they were grasped, in frames ``a..b``."""
        d, out = self.demos[n], 0.0
        for o in objs:
            k = int(self.phi[o, n])
            p = d.poses[a : b + 1, k, :3, 3][d.visible[a : b + 1, k]]
            if len(p):
                out = max(out, float(np.nanmax(geometry.norm3(p - p[0]))))
        return out

    def _held_until(self, n: int, objs, a: int, b: int) -> int:
        """The frame, at most ``b``, of demonstration ``n``'s first event after frame ``a`` that concerns the
        objects ``objs`` grasped there (their release, or a hand joining or leaving)."""
        for e in self.gevents[n]:
            if a < e.frame < b and (e.objects & objs or e.type != "add"):
                return e.frame
        return b

    def _rate(self, n: int) -> float:
        t = self.demos[n].t
        return float((len(t) - 1) / (t[-1] - t[0])) if len(t) > 1 and t[-1] > t[0] else 1.0

    # -- 3-8 -------------------------------------------------------------------------------------
    def run(self, learner_name="", hyper=None, template: int | None = None) -> TaskSkeleton:
        """The task skeleton (steps 3-7): the template's Adds with candidates, goals and partial order.

        ``template`` picks the template demonstration (default: :meth:`consensus`); it is kept
        in ``nminus``. ``learner_name`` and ``hyper`` are recorded in the skeleton.
        """
        nminus = (self.consensus()[0] if template is None else template) if self.N else 0
        self.nminus = nminus
        names = self.demos[nminus].names if self.N else ()
        gname = {g: names[int(self.phi[g, nminus])] for g in range(len(self.phi))}
        used: list[set[int]] = [set() for _ in range(self.N)]
        held: set = set()
        hands: dict = {m: set() for m in self.gmanip}  # manipulator -> the objects it holds
        steps, frames, samples = [], [], []  # the goals' samples, per step: fitted in one batch after the loop
        later: list = []  # (step, combination, objects, to the world) of the steps whose samples come after the loop
        for e in self.gevents[nminus] if self.N else []:
            if e.type != "add":
                step = self._two_hand_step(e, nminus, used, hands, gname)
                if step is not None:
                    steps.append(step[0])
                    frames.append(step[1])
                    samples.append(step[2])
                continue
            objs = (e.objects & held) if e.to == WORLD else e.objects
            if not objs:
                continue
            options = []
            for n in range(self.N):
                if n == nminus:
                    continue
                adds = self._adds_to[n].get(e.to, ())
                opts = [f for j, f in adds if j not in used[n] and self._psi(e, f, objs, held)]
                if opts:
                    options.append(opts)
            support = 1 + len(options)
            if self.N > 1 and support / self.N <= self.alpha_A:
                continue
            if all(len(o) == 1 for o in options):  # one combination: its entropies later, with the others'
                combo = [e, *(o[0] for o in options)]
                later.append((len(samples), combo, objs, e.to == WORLD))
                samples.append(None)
            else:
                combo, ents = self._choose(e, options, objs)
                samples.append(self._goal_samples(ents, objs, gname, world=e.to == WORLD))
            for f in combo:
                used[f.demo].add(self._index[f.demo][f])
            to = WORLD if e.to == WORLD else gname[e.to]
            steps.append(Step(tuple(gname[o] for o in sorted(objs, key=lambda g: gname[g])), to, (), support))
            frames.append({f.demo: f.frame for f in combo})
            if e.to == WORLD:
                held -= objs
                for m in hands:
                    hands[m] -= objs
            else:
                held |= objs
                hands.setdefault(e.to, set()).update(objs)
        for (at, _, objs, world), ents in zip(later, self._entropy_sets([(c, o) for _, c, o, _ in later])):
            samples[at] = self._goal_samples(self._as_dict(ents), objs, gname, world=world)
        steps = [dataclasses.replace(s, goals=tuple(g)) for s, g in zip(steps, self._fit_goals(samples))]
        if self.waypoints:
            steps, frames = self._waypoint_steps(steps, frames, gname)
        used_names = (
            {o for s in steps for o in s.objects}
            | {g.reference for s in steps for g in s.goals}
            | {s.to for s in steps if s.to != WORLD}
            | {gname[g] for g in self.gmanip}
        )
        objects = []
        for g in range(len(self.phi)):
            if gname[g] not in used_names:
                continue
            feats = np.mean([self.demos[n].features[self.phi[g, n]] for n in range(self.N)], axis=0)
            objects.append(
                SkeletonObject(
                    gname[g], "manipulator" if g in self.gmanip else "object", tuple(float(v) for v in feats)
                )
            )
        return TaskSkeleton(
            tuple(objects),
            tuple(steps),
            learner_name,
            dict(hyper or {}),
            self.N,
            unordered=partial_order(steps, frames),
        )


def _percentile_95(v: np.ndarray) -> float:
    """``np.percentile(v, 95)`` (its default linear method, the same float) without its overhead, for small ``v``."""
    v = np.sort(v)
    at = (len(v) - 1) * 0.95
    lo = math.floor(at)
    a, b = float(v[lo]), float(v[min(lo + 1, len(v) - 1)])
    g = at - lo
    return b - (b - a) * (1 - g) if g >= 0.5 else a + (b - a) * g


def partial_order(steps, frames) -> tuple:
    """Unordered groups ``((chain, chain, ...), ...)`` of step indices (see the module docstring, 7).

    Two steps are *free* when some demonstration shows them in the other order than
    another. Ranges of the template spanned by free pairs form blocks; within a block,
    steps that are not free of each other (always in one order, or moving a shared
    object) fall into one chain, in template order. So every pair of steps in different
    chains was seen in both orders, and the skeleton admits no order of two steps that the
    demonstrations never showed.
    """
    K = len(steps)
    shown = sorted({n for f in frames for n in f})
    F = np.zeros((K, len(shown)), np.int64)  # each step's frame per demonstration that shows it
    seen = np.zeros((K, len(shown)), bool)
    for i, f in enumerate(frames):
        for c, n in enumerate(shown):
            if n in f:
                F[i, c], seen[i, c] = f[n], True
    both = seen[:, None] & seen[None]
    # free: some demonstration shows i before j, and some other j before i
    free_of = (both & (F[:, None] < F[None])).any(axis=-1) & (both & (F[:, None] > F[None])).any(axis=-1)

    def free(i, j):
        return bool(free_of[i, j])

    spans = sorted([i, j] for i in range(K) for j in range(i + 1, K) if free(i, j))
    blocks: list[list[int]] = []
    for a, b in spans:
        if blocks and a <= blocks[-1][1]:
            blocks[-1][1] = max(blocks[-1][1], b)
        else:
            blocks.append([a, b])
    groups = []
    for a, b in blocks:
        idx = list(range(a, b + 1))
        chains: list[list[int]] = []
        for i in idx:
            linked = [
                c for c in chains if any(set(steps[i].objects) & set(steps[k].objects) or not free(i, k) for k in c)
            ]
            merged = sorted({k for c in linked for k in c} | {i})
            chains = [c for c in chains if c not in linked] + [merged]
        if len(chains) > 1:
            groups.append(tuple(tuple(c) for c in sorted(chains)))
    return tuple(groups)


def _label(demo, n: int) -> str:
    from pathlib import Path

    return Path(demo.source).name if getattr(demo, "source", None) else f"demonstration {n}"


def fit_skeleton(
    demos,
    events,
    alpha_A: float = 0.5,
    matching: str = "A",
    minimize: bool = False,
    goal_floor=(1e-5, 1e-4),
    learner: str = "",
    hyperparameters=None,
    waypoints: bool = True,
    dwell: float = 0.4,
) -> TaskSkeleton:
    """Match objects, pick the template by consensus, set aside what disagrees, extract.

    The skeleton's ``report`` lists the demonstrations used, the template, and each one set
    aside with the reason.
    """
    N = len(demos)
    phi = match_objects(demos, events, method=matching)
    opts = dict(alpha_A=alpha_A, minimize=minimize, goal_floor=goal_floor, waypoints=waypoints, dwell=dwell)
    ex = Extractor(demos, events, phi, **opts)
    tpl, cover = ex.consensus()
    K = sum(ex._adds(tpl).values()) if N else 0
    aside = [n for n in range(N) if N >= 3 and cover[n] <= alpha_A and n != tpl]
    keep = [n for n in range(N) if n not in aside]
    if aside:
        kd, ke = [demos[n] for n in keep], [events[n] for n in keep]
        ex = Extractor(kd, ke, match_objects(kd, ke, method=matching), **opts)
        tpl = keep.index(tpl)
    sk = ex.run(learner, hyperparameters, template=tpl)
    report = {
        "used": [_label(demos[n], n) for n in keep],
        "template": _label(demos[keep[tpl]], keep[tpl]) if N else None,
        "set_aside": [
            {
                "demo": _label(demos[n], n),
                "reason": f"its grasps and releases cover {cover[n]:.0%} of the consensus template's "
                f"{K} (at most alpha_A = {alpha_A:g}): it disagrees with the other demonstrations",
            }
            for n in aside
        ],
    }
    return dataclasses.replace(sk, report=report)
