"""Evaluation runs: learners on sets of labelled demonstrations, tabulated (``sparta-bt eval``).

For every demonstration with labels: EDS, SD and the event counts of each learner's
segmentation. For a set with a reference skeleton (a task file's ``reference:``), the
structural accuracy of skeletons fitted on random training subsets of 2 to 8
demonstrations, and the held-out log-likelihood of the remaining demonstrations under them
(the protocol of the SparTa paper's Figs. 3-4). Results are plain dicts, written as JSON by
the CLI (documented in ``docs/formats.md``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from . import geometry, learn, metrics
from .events import WORLD
from .features import similarity
from .learn.extraction import goal_frames


@dataclass
class DemoSet:
    """A named set of demonstrations, with a reference skeleton when a task file gives one."""

    name: str
    demos: list
    reference: list | None = None
    learner_params: dict = field(default_factory=dict)
    features: dict = field(default_factory=dict)  # reference name -> feature vector (names by features)
    learner: str = "sparta"
    corrupted: list = field(default_factory=list)  # file names of recordings known to be broken


def reference_names(skeleton, features: dict) -> dict:
    """Skeleton object name -> reference name, by feature similarity (manipulators keep theirs)."""
    if not features:
        return {}
    names = list(features)
    objs = [o for o in skeleton.objects if o.role != "manipulator"]
    F = np.array([features[n] for n in names])
    if not objs or any(len(o.features) != F.shape[1] for o in objs):
        return {}
    cost = -np.log(similarity(np.array([o.features for o in objs]), F))
    rows, cols = linear_sum_assignment(cost)
    return {objs[r].name: names[c] for r, c in zip(rows, cols)}


def segmentation_rows(demo_set: DemoSet, learner_name: str, learner) -> list[dict]:
    """One row per labelled demonstration of the set: EDS, SD and event counts of ``learner``'s segmentation.

    Rows of recordings the set lists as corrupted are marked ``corrupted``.
    """
    rows = []
    bad = set(demo_set.corrupted)
    for d in demo_set.demos:
        if not d.events:
            continue
        gen = learner.segment(d)
        row = {
            "set": demo_set.name,
            "file": str(d.source),
            "learner": learner_name,
            "eds": metrics.eds(d.events, gen),
            "sd": metrics.sd(d.events, gen),
            "events_generated": len(gen),
            "events_labelled": len(d.events),
        }
        if Path(str(d.source)).name in bad:
            row["corrupted"] = True  # its labels say what was done, not what the data shows
        rows.append(row)
    return rows


def _object_map(skeleton, demo) -> dict[str, int]:
    """Skeleton object name -> object index in ``demo`` (by features, manipulators to manipulators)."""
    if not skeleton.objects:
        return {}
    fs = np.array([o.features for o in skeleton.objects])
    if fs.shape[1] != demo.features.shape[1]:
        return {o.name: demo.names.index(o.name) for o in skeleton.objects if o.name in demo.names}
    cost = -np.log(similarity(fs, demo.features))
    role = np.array([o.role == "manipulator" for o in skeleton.objects])
    cost = cost + 1e6 * (role[:, None] != np.asarray(demo.manipulator)[None, :])
    rows, cols = linear_sum_assignment(cost)
    return {skeleton.objects[r].name: int(c) for r, c in zip(rows, cols) if cost[r, c] < 1e5}


def heldout_loglik(skeleton, demo, learner) -> float | None:
    """Mean log-likelihood of ``demo``'s relative poses at its matching events under the skeleton's goals.

    Each skeleton step is matched, in order, to the first later event of the demonstration's
    own segmentation with the same moved objects and receiving graph; goals are evaluated
    at that event's goal frame, as the learner takes them (:func:`~sparta_bt.learn.extraction.goal_frames`).
    None when no step can be matched.
    """
    omap = _object_map(skeleton, demo)
    if not omap:
        return None
    inv = {v: k for k, v in omap.items()}
    found = learner.segment(demo)
    events = [
        dataclasses.replace(e, frame=f) for e, f in zip(found, goal_frames(found, demo.n_frames)) if f is not None
    ]
    logs, pos = [], 0
    for step in skeleton.steps:
        want = (frozenset(step.objects), step.to)
        for k in range(pos, len(events)):
            e = events[k]
            objs = frozenset(inv.get(demo.index(o)) for o in e.objects)
            to = WORLD if e.to == WORLD else inv.get(demo.index(e.to))
            if (objs, to) == want:
                pos = k + 1
                for g in step.goals:
                    if g.object not in omap or g.reference not in omap:
                        continue
                    f = e.frame
                    o, l = omap[g.object], omap[g.reference]
                    if demo.visible[f, o] and demo.visible[f, l]:
                        rel = geometry.relative(demo.poses[f, l], demo.poses[f, o])
                        logs.append(-float(g.nll(rel)))
                break
    return float(np.mean(logs)) if logs else None


def model_rows(
    demo_set: DemoSet,
    learner_name: str,
    params: dict,
    sizes=range(2, 9),
    repeats: int = 10,
    seed: int = 0,
    progress=None,
) -> dict:
    """Structural accuracy and held-out log-likelihood by training-set size."""
    rng = np.random.default_rng(seed)
    N = len(demo_set.demos)
    sa, ll, po, aside = {}, {}, {}, {}
    groups = sum(1 for r in (demo_set.reference or ()) if "unordered" in r)
    for n in sizes:
        if n > N:
            break
        accs, lls, orders, asides = [], [], [], []
        for _ in range(repeats):
            idx = rng.choice(N, size=n, replace=False)
            learner = learn.create(learner_name, **params)
            sk = learner.fit([demo_set.demos[i] for i in idx])
            asides.append(len(sk.report.get("set_aside", ())))
            if demo_set.reference is not None:
                acc = metrics.structural_accuracy(sk, demo_set.reference, names=reference_names(sk, demo_set.features))
                accs.append(acc)
                if groups:
                    orders.append(
                        metrics.partial_order_recovered(
                            sk, demo_set.reference, names=reference_names(sk, demo_set.features)
                        )
                    )
            held = [demo_set.demos[i] for i in range(N) if i not in set(idx)]
            vals = [v for v in (heldout_loglik(sk, d, learner) for d in held) if v is not None]
            if vals:
                lls.append(float(np.mean(vals)))
            if progress:
                progress(1)
        if accs:
            sa[n] = float(np.mean(accs))
        if orders:
            po[n] = float(np.mean(orders))
        if lls:
            ll[n] = float(np.mean(lls))
        aside[n] = float(np.mean(asides))
    out = {
        "task": demo_set.name,
        "learner": learner_name,
        "structural_accuracy_by_n": sa,
        "heldout_loglik_by_n": ll,
        "set_aside_by_n": aside,
    }
    if po:
        out["partial_order_by_n"] = po
    return out


def evaluate_set(job) -> tuple[list[dict], dict | None]:
    """One ``(demo_set, learner_name, params, sizes, repeats, models)`` job of ``sparta-bt eval``: the
    segmentation rows, and the model rows when the set has a reference (or ``models``). A module-level
    function, so that it runs in a worker process or on a Dask cluster (:mod:`sparta_bt.run.pool`)."""
    demo_set, name, params, sizes, repeats, models = job
    rows = segmentation_rows(demo_set, name, learn.create(name, **params))
    if demo_set.reference is None and not models:
        return rows, None
    return rows, model_rows(demo_set, name, params, sizes=sizes, repeats=repeats)


def summary(rows: list[dict]) -> list[dict]:
    """Mean EDS / SD per (set, learner); recordings marked corrupted are left out of the means."""
    out: dict[tuple, list] = {}
    for r in rows:
        if r.get("corrupted"):
            continue
        out.setdefault((r["set"], r["learner"]), []).append(r)
    return [
        {
            "set": s,
            "learner": l,
            "demos": len(rs),
            "eds": float(np.mean([r["eds"] for r in rs])),
            "sd": float(np.mean([r["sd"] for r in rs])),
        }
        for (s, l), rs in out.items()
    ]


def plot(summ: list[dict], models: list[dict], out) -> Path:
    """Draw the evaluation (:func:`sparta_bt.plots.eval_figure`: EDS and SD per set and learner from the
    summary rows ``summ`` and, with ``models``, structural accuracy and held-out log-likelihood by the
    number of training demonstrations) to ``out``, which is returned."""
    from .plots import eval_figure, save

    return save(eval_figure(summ, models), out)
