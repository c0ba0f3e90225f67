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
   paper's rule), so one that failed (few or no events) is not taken for the task. (By
   counts alone, a demonstration that lost exactly half of its events cannot be told from
   a minimal one beside demonstrations with an extra, optional pick; it may be taken.)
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
6. The step keeps, per moved object, the references whose entropy is at most the mean over
   its references; with ``minimize`` a world step keeps only the lowest-entropy reference.
   A step seen in no more than alpha_A of the demonstrations is dropped (when there are
   several demonstrations).
7. Partial order: two steps are free when some demonstration shows them in the other
   order than another does (by the frames of the events chosen for them). Template ranges
   spanned by free pairs form blocks; a block's steps fall into chains (steps that are not
   free of each other, or move a shared object, in template order), and a block of two or
   more chains becomes an ``unordered`` group of the skeleton: its chains may run in any
   order, or at once. Every two steps in different chains were seen in both orders.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections import Counter
from dataclasses import dataclass

import numpy as np
from scipy.stats import norm

from .. import geometry
from ..events import WORLD
from ..skeleton import RelativePoseGoal, SkeletonObject, Step, TaskSkeleton
from .matching import match_objects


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


def translate(events, demo, n: int, gid: dict) -> list[GEvent]:
    """Demonstration ``n``'s events in matched-object ids (step 1 of the module docstring).

    ``gid`` maps an object's index in ``demo`` to its matched id; objects outside the match
    are dropped from each event, an Add left without objects (or whose receiving graph is
    outside the match) is dropped, and a Merge or Split is kept only while both of its
    manipulators are matched.
    """
    out = []
    for e in events:
        objs = frozenset(gid[demo.index(o)] for o in e.objects if demo.index(o) in gid)
        graph = frozenset(gid[demo.index(o)] for o in e.graph if demo.index(o) in gid)
        if e.type == "add":
            to = WORLD if e.to == WORLD else gid.get(demo.index(e.to))
            if to is None or not objs:
                continue
            out.append(GEvent("add", objs, to, frozenset(), graph, n, e.frame))
        else:
            ms = frozenset(gid[demo.index(m)] for m in e.manipulators if demo.index(m) in gid)
            if len(ms) == 2:
                out.append(GEvent(e.type, frozenset(), None, ms, graph, n, e.frame))
    return out


def _pose_at(demo, frame: int, o: int):
    """The pose of object o at frame, or at the nearest frame where it is visible.

    Tracking drops out; an object that rests (a placement's reference, typically) is
    where it was last seen, so the nearest visible frame stands in however far it is.
    """
    vis = np.flatnonzero(demo.visible[:, o])
    if not len(vis):
        return None
    return demo.poses[int(vis[np.argmin(np.abs(vis - frame))]), o]


def batch_entropy(rel: np.ndarray, floor) -> np.ndarray:
    """Entropies ``(L,)`` of the tangent Gaussians of L sets of N poses ``(L, N, 4, 4)``.

    The same model as :func:`sparta_bt.skeleton.fit_gaussian` (mean position, chordal mean
    rotation, residual covariance plus the floor), vectorised over the L sets.
    """
    L, N = rel.shape[:2]
    pos = rel[..., :3, 3]
    dp = pos - pos.mean(axis=1, keepdims=True)
    U, _, Vt = np.linalg.svd(rel[..., :3, :3].sum(axis=1))  # chordal mean: project the sum onto SO(3)
    D = np.ones((L, 3))
    D[:, 2] = np.sign(np.linalg.det(U @ Vt))
    Rm = U @ (D[:, :, None] * Vt)
    dR = np.einsum("lji,lnjk->lnik", Rm, rel[..., :3, :3])
    from scipy.spatial.transform import Rotation

    dr = Rotation.from_matrix(dR.reshape(-1, 3, 3)).as_rotvec().reshape(L, N, 3)
    r = np.concatenate([dp, dr], axis=-1)
    cov = np.einsum("lni,lnj->lij", r, r) / max(N - 1, 1) + np.diag([floor[0]] * 3 + [floor[1]] * 3)
    return 0.5 * (6 * (1 + np.log(2 * np.pi)) + np.linalg.slogdet(cov)[1])


class Extractor:
    """Steps 2-7 of the module docstring for one set of demonstrations and their object match.

    ``events`` holds one event list per demonstration and ``phi`` the matched object indices
    ``(G, N)`` (:func:`~sparta_bt.learn.matching.match_objects`); ``goal_floor`` is the
    (m^2, rad^2) variance floor of the goals. Building it translates the events and filters
    them to the activated objects; :meth:`run` extracts the skeleton.
    """

    def __init__(self, demos, events, phi, alpha_A=0.5, minimize=False, goal_floor=(1e-5, 1e-4), max_combinations=256):
        self.demos = demos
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
                    e = GEvent("add", objs, e.to, e.manipulators, graph, e.demo, e.frame)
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

    def _poses(self, e: GEvent) -> np.ndarray:
        """World poses ``(G, 4, 4)`` of every matched object at the event (NaN where not seen near it)."""
        key = (e.demo, e.frame)
        if key not in self._pose_cache:
            d = self.demos[e.demo]
            P = np.full((len(self.phi), 4, 4), np.nan)
            for g in range(len(self.phi)):
                T = _pose_at(d, e.frame, int(self.phi[g, e.demo]))
                if T is not None:
                    P[g] = T
            self._pose_cache[key] = P
        return self._pose_cache[key]

    def _entropies(self, combo, objs, refs=None) -> dict:
        """{(o, l): (entropy of l_T_o, entropy of o_T_l, samples)} for the combination, over the
        references its events share (or ``refs``)."""
        out: dict = {}
        refs = np.array(self._references(combo, objs) if refs is None else sorted(refs), dtype=int)
        if not len(refs):
            return out
        P = np.stack([self._poses(e) for e in combo])  # (N, G, 4, 4)
        inv_refs = geometry.inverse(P[:, refs])  # (N, L, 4, 4)
        for o in sorted(objs):
            rel = np.swapaxes(geometry.compose(inv_refs, P[:, o][:, None]), 0, 1)  # (L, N, 4, 4)
            ok = np.isfinite(rel).all(axis=(1, 2, 3))
            if not ok.any():
                continue
            rel = rel[ok]
            h1 = batch_entropy(rel, self.floor)
            h2 = batch_entropy(geometry.inverse(rel), self.floor)
            for k, l in enumerate(refs[ok]):
                out[(o, int(l))] = (float(h1[k]), float(h2[k]), rel[k])
        return out

    def _choose(self, e: GEvent, options: list[list[GEvent]], objs, refs=None):
        if not options:
            combos = [[e]]
        else:
            sizes = [len(o) for o in options]
            if np.prod(sizes, dtype=float) <= self.max_combinations:
                combos = [[e, *c] for c in itertools.product(*options)]
            else:
                return self._descend(e, options, objs, refs)
        ents = [self._entropies(c, objs, refs) for c in combos]
        pool = np.array([s for en in ents for v in en.values() for s in v[:2]])
        if len(combos) == 1 or len(pool) < 2:
            return combos[0], ents[0]
        mu, sd = pool.mean(), max(pool.std(), 1e-9)
        scores = [
            float(np.mean(norm.cdf(np.minimum(0.0, (np.array([s for v in en.values() for s in v[:2]]) - mu) / sd))))
            if en
            else np.inf
            for en in ents
        ]
        best = int(np.argmin(scores))
        return combos[best], ents[best]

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
        the template (the paper's E^-). Without any such demonstration,
        the one that shares most with the others is.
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
        if valid:
            tpl = min(valid, key=lambda n: (len(self.gevents[n]), -score[n], n))
        else:
            tpl = min(range(self.N), key=lambda n: (-score[n], len(self.gevents[n]), n)) if self.N else 0
        K = sizes[tpl] if self.N else 0
        cover = [1.0 if K == 0 else shared(n, tpl) / K for n in range(self.N)]
        return tpl, cover

    def _goals(self, ents: dict, objs, gname: dict, world: bool) -> list:
        """Each object's goals: the references whose entropy is at most the mean over its references
        (with ``minimize``, a world step keeps only the lowest)."""
        goals = []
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
            goals += [RelativePoseGoal.fit(gname[o], gname[l], rel, self.floor) for _, l, rel in cands]
        return goals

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
        """The Merge or Split step of template event ``e`` and its frames per demonstration, or None
        (seen in no more than alpha_A of the demonstrations, or its hands cannot be told apart)."""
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
            used[f.demo].add(self.gevents[f.demo].index(f))
        if hand is None:  # a Split: the hand that moves away from the objects lets go
            hand = max(pair, key=lambda m: sum(self._moved_apart(f, m, objs) for f in combo))
            refs = {g for g in range(len(self.phi)) if g not in self.gmanip and g not in objs}
        else:
            refs = {hand}
        ents = self._entropies(combo, objs, refs)
        goals = self._goals(ents, objs, gname, world=e.type == "split")
        if e.type == "merge":
            hands[hand] = set(objs)
        else:
            hands[hand] = set()
        names = tuple(sorted(gname[o] for o in objs))
        step = Step(names, gname[hand], tuple(goals), len(combo), type=e.type)
        return step, {f.demo: f.frame for f in combo}

    # -- 3-7 -------------------------------------------------------------------------------------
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
        steps, frames = [], []
        for e in self.gevents[nminus] if self.N else []:
            if e.type != "add":
                step = self._two_hand_step(e, nminus, used, hands, gname)
                if step is not None:
                    steps.append(step[0])
                    frames.append(step[1])
                continue
            objs = (e.objects & held) if e.to == WORLD else e.objects
            if not objs:
                continue
            options = []
            for n in range(self.N):
                if n == nminus:
                    continue
                opts = [f for j, f in enumerate(self.gevents[n]) if j not in used[n] and self._psi(e, f, objs, held)]
                if opts:
                    options.append(opts)
            support = 1 + len(options)
            if self.N > 1 and support / self.N <= self.alpha_A:
                continue
            combo, ents = self._choose(e, options, objs)
            for f in combo:
                used[f.demo].add(self.gevents[f.demo].index(f))
            goals = self._goals(ents, objs, gname, world=e.to == WORLD)
            to = WORLD if e.to == WORLD else gname[e.to]
            steps.append(Step(tuple(gname[o] for o in sorted(objs, key=lambda g: gname[g])), to, tuple(goals), support))
            frames.append({f.demo: f.frame for f in combo})
            if e.to == WORLD:
                held -= objs
                for m in hands:
                    hands[m] -= objs
            else:
                held |= objs
                hands.setdefault(e.to, set()).update(objs)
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

    def free(i, j):
        common = set(frames[i]) & set(frames[j])
        before = [frames[i][n] < frames[j][n] for n in common if frames[i][n] != frames[j][n]]
        return any(before) and not all(before)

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
) -> TaskSkeleton:
    """Match objects, pick the template by consensus, set aside what disagrees, extract.

    The skeleton's ``report`` lists the demonstrations used, the template, and each one set
    aside with the reason.
    """
    N = len(demos)
    phi = match_objects(demos, events, method=matching)
    ex = Extractor(demos, events, phi, alpha_A=alpha_A, minimize=minimize, goal_floor=goal_floor)
    tpl, cover = ex.consensus()
    K = sum(ex._adds(tpl).values()) if N else 0
    aside = [n for n in range(N) if N >= 3 and cover[n] <= alpha_A and n != tpl]
    keep = [n for n in range(N) if n not in aside]
    if aside:
        kd, ke = [demos[n] for n in keep], [events[n] for n in keep]
        ex = Extractor(
            kd, ke, match_objects(kd, ke, method=matching), alpha_A=alpha_A, minimize=minimize, goal_floor=goal_floor
        )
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
