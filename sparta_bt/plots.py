"""Figures a person would rather look at than read: demonstrations over time."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def pyplot():
    """matplotlib's ``pyplot`` on the non-interactive Agg backend (imported only when a figure is made)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def speeds(demo) -> np.ndarray:
    """Per-object linear speed ``(T, O)`` in m/s; NaN where a frame or its predecessor is hidden."""
    pos = demo.poses[..., :3, 3]
    v = np.full(demo.visible.shape, np.nan)
    if demo.n_frames > 1:
        d = np.linalg.norm(np.diff(pos, axis=0), axis=-1) / np.diff(demo.t)[:, None]
        ok = demo.visible[1:] & demo.visible[:-1]
        v[1:] = np.where(ok, d, np.nan)
    return v


def _spans(mask: np.ndarray):
    """(start, stop) index pairs of the runs of True in a 1-D mask."""
    m = np.concatenate([[False], mask, [False]]).astype(int)
    d = np.diff(m)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def plot_demo(demo, out) -> Path:
    """Speed of every object over time (top), visibility per object (bottom), labels as marks."""
    plt = pyplot()
    out = Path(out)
    O = demo.n_objects
    fig, (ax, axv) = plt.subplots(
        2, 1, figsize=(11, 4 + 0.22 * O), sharex=True, gridspec_kw={"height_ratios": [2, max(1, O * 0.12)]}
    )
    v = speeds(demo)
    for i, name in enumerate(demo.names):
        ax.plot(
            demo.t, v[:, i], lw=1.6 if demo.manipulator[i] else 0.9, ls="--" if demo.manipulator[i] else "-", label=name
        )
    ax.set_ylabel("speed [m/s]")
    ax.set_title(Path(demo.source).name if demo.source else "demonstration")
    if O <= 14:
        ax.legend(fontsize=7, ncol=2, loc="upper right")
    for i in range(O):
        for a, b in _spans(~demo.visible[:, i]):
            t0 = demo.t[a]
            t1 = demo.t[b] if b < demo.n_frames else demo.t[-1]
            axv.broken_barh([(t0, max(t1 - t0, 1e-3))], (i - 0.4, 0.8), color="0.8")
        for a, b in _spans(demo.visible[:, i]):
            t1 = demo.t[b - 1]
            axv.broken_barh(
                [(demo.t[a], max(t1 - demo.t[a], 1e-3))],
                (i - 0.4, 0.8),
                color="tab:blue" if demo.manipulator[i] else "tab:green",
            )
    axv.set_yticks(range(O))
    axv.set_yticklabels(demo.names, fontsize=7)
    axv.set_ylim(-0.6, O - 0.4)
    axv.invert_yaxis()
    axv.set_xlabel("time [s]  (bars: visible; grey: hidden; red marks: labelled events)")
    for ev in demo.events:
        if ev.t is None:
            continue
        for a in (ax, axv):
            a.axvline(ev.t, color="tab:red", lw=0.8, alpha=0.7)
        ax.annotate(
            str(ev).split(" @")[0],
            (ev.t, 1.0),
            xycoords=("data", "axes fraction"),
            rotation=90,
            fontsize=6,
            va="top",
            ha="right",
            color="tab:red",
        )
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_segmentation(seg, out, max_pairs: int = 8) -> Path:
    """The view of the SparTa paper's Fig. 3: MI per pair over time, edges, rest and events.

    One row per object pair that formed an edge (or, failing that, the pairs with the highest
    MI), with the MI signal, the alpha_MI threshold, the edge spans (back-propagated start to
    pruned end, the pruned-away tail hatched); below, each object's resting frames; events
    as vertical marks.
    """
    plt = pyplot()
    out = Path(out)
    demo = seg.demo
    t = demo.t
    by_pair: dict[tuple[int, ...], list] = {}
    for e in seg.edges:
        by_pair.setdefault((e.i, e.j), []).append(e)
    order = list(by_pair)
    if len(order) < max_pairs and seg.mi.size:
        for p in np.argsort(-seg.mi.max(axis=0)):
            key = tuple(int(v) for v in seg.pairs[p])
            if key not in by_pair and len(order) < max_pairs:
                order.append(key)
    order = order[:max_pairs]
    index = {tuple(int(v) for v in pr): k for k, pr in enumerate(seg.pairs)}
    rows = max(1, len(order))
    fig, axes = plt.subplots(rows + 1, 1, figsize=(11, 1.5 * rows + 2.5), sharex=True, squeeze=False)
    axes = axes[:, 0]
    thr = getattr(seg, "alpha_MI", None)
    for ax, key in zip(axes, order):
        ax.plot(t, seg.mi[:, index[key]], lw=0.9, color="tab:blue")
        if thr is not None:
            ax.axhline(thr, color="0.5", lw=0.6, ls="--")
        for e in by_pair.get(key, []):
            ax.axvspan(t[e.start], t[e.end], color="tab:green", alpha=0.25)
            if e.raw_end > e.end:
                ax.axvspan(t[e.end], t[e.raw_end], facecolor="none", edgecolor="tab:red", hatch="///", lw=0)
        ax.set_ylabel(f"{demo.names[key[0]]}\n{demo.names[key[1]]}", fontsize=7, rotation=0, ha="right", va="center")
    if not order:
        axes[0].text(0.5, 0.5, "no pair reached the MI threshold", ha="center", transform=axes[0].transAxes)
    ax = axes[-1]
    objs = [o for o in range(demo.n_objects) if not demo.manipulator[o]]
    for k, o in enumerate(objs):
        for a, b in _spans(seg.resting[:, o]):
            ax.broken_barh([(t[a], t[b - 1] - t[a] + 1e-3)], (k - 0.4, 0.8), color="0.7")
    ax.set_yticks(range(len(objs)))
    ax.set_yticklabels([demo.names[o] for o in objs], fontsize=6)
    ax.set_ylabel("resting", fontsize=8)
    ax.set_xlabel("time [s]  (green: edges; hatched: pruned tail; grey: resting; red lines: events)")
    for ev in seg.events:
        for a in axes:
            a.axvline(ev.t, color="tab:red", lw=0.7, alpha=0.6)
        if len(seg.events) <= 16:
            axes[0].annotate(
                str(ev).split(" @")[0],
                (ev.t, 1.0),
                xycoords=("data", "axes fraction"),
                rotation=90,
                fontsize=6,
                va="top",
                ha="right",
                color="tab:red",
            )
    axes[0].set_title(f"{Path(demo.source).name if demo.source else 'demonstration'}: mutual information per pair")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
