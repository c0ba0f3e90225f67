"""Figures a person would rather look at than read: demonstrations, segmentations and evaluations.

Each figure has a ``*_figure`` function that returns the matplotlib ``Figure`` (for tests and
notebooks) and a ``plot_*`` function that writes it to a file. Event labels are placed in
rows so that no two overlap (:func:`stagger`); legends go beside the axes, in as many
columns as their entries need.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

DPI = 110
SPEED_WINDOW_S = 0.5  # the default smoothing window of the demonstration plot's speeds
MATCHED, MISSED, EXTRA, LABELLED = "0.15", "tab:red", "tab:orange", "tab:purple"


def pyplot():
    """matplotlib's ``pyplot`` on the non-interactive Agg backend (imported only when a figure is made)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig, out) -> Path:
    """Write ``fig`` to ``out`` (its folder made if needed), close it and return the path."""
    plt = pyplot()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=DPI)
    plt.close(fig)
    return out


def speeds(demo, window_s: float = SPEED_WINDOW_S) -> np.ndarray:
    """Per-object linear speed ``(T, O)`` in m/s, from positions smoothed over a centred window of ``window_s``.

    At each frame the speed is the norm of the slope of a least-squares line through the
    object's visible positions within ``window_s / 2`` seconds either side (a first-order
    Savitzky-Golay derivative that takes the frames' own timestamps, so uneven rates are
    fine). Hidden frames are left out of every window; a frame that is hidden itself, or
    whose window holds fewer than 3 visible frames or spans less than a quarter of the
    window, is NaN (next to a gap or an end the window is one-sided). ``window_s = 0`` gives the raw frame-to-frame speed.
    """
    T, O = demo.visible.shape
    v = np.full((T, O), np.nan)
    if T < 2:
        return v
    t = np.asarray(demo.t, float)
    if window_s <= 0:
        pos = demo.poses[..., :3, 3]
        d = np.linalg.norm(np.diff(pos, axis=0), axis=-1) / np.diff(t)[:, None]
        v[1:] = np.where(demo.visible[1:] & demo.visible[:-1], d, np.nan)
        return v
    h = window_s / 2
    lo = np.searchsorted(t, t - h, side="left")
    hi = np.searchsorted(t, t + h, side="right")
    tc = t - t.mean()
    for o in range(O):
        w = demo.visible[:, o].astype(float)
        x = np.where(demo.visible[:, o, None], demo.poses[:, o, :3, 3], 0.0)

        def window_sum(a):
            c = np.concatenate([np.zeros((1,) + a.shape[1:]), np.cumsum(a, axis=0)])
            return c[hi] - c[lo]

        n = window_sum(w)
        st = window_sum(w * tc)
        stt = window_sum(w * tc**2)
        sx = window_sum(x)
        stx = window_sum(x * tc[:, None])
        den = n * stt - st**2
        # the visible frames' time span in each window (first and last visible frame)
        idx = np.where(demo.visible[:, o], np.arange(T), -1)
        last = np.maximum.accumulate(idx)
        first = np.where(demo.visible[:, o], np.arange(T), T)
        first = np.minimum.accumulate(first[::-1])[::-1]
        f0 = first[np.minimum(lo, T - 1)]
        f1 = last[np.maximum(hi - 1, 0)]
        span = np.where((f0 < T) & (f1 >= 0) & (f1 >= f0), t[np.clip(f1, 0, T - 1)] - t[np.clip(f0, 0, T - 1)], 0.0)
        ok = demo.visible[:, o] & (n >= 3) & (span >= h / 2) & (den > 1e-12)
        with np.errstate(invalid="ignore", divide="ignore"):
            slope = (n[:, None] * stx - st[:, None] * sx) / den[:, None]
        v[:, o] = np.where(ok, np.linalg.norm(slope, axis=1), np.nan)
    return v


def _spans(mask: np.ndarray):
    """(start, stop) index pairs of the runs of True in a 1-D mask."""
    m = np.concatenate([[False], mask, [False]]).astype(int)
    d = np.diff(m)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def event_label(ev) -> str:
    """An event as a short label: ``add(cup -> right_hand)``, without its time."""
    return str(ev).split(" @")[0]


# Labels in rows


LABEL_PT = 6.5  # font size of event labels
ROW_PT = 9.0  # height of one row of labels
GAP_PX = 4.0  # least horizontal gap between two labels of one row


def _text_width_px(fig, text: str, size: float) -> float:
    from matplotlib.font_manager import FontProperties

    w, _, _ = fig.canvas.get_renderer().get_text_width_height_descent(text, FontProperties(size=size), ismath=False)
    return float(w)


def label_rows(fig, ax, xs, texts, size: float = LABEL_PT) -> tuple[list[int], list[str]]:
    """Row (0 at the axis' bottom) and alignment of each label at data x ``xs`` so that no two overlap.

    Labels go left-aligned just right of their x (right-aligned where they would run past
    the axis' right end), each into the lowest row where it keeps :data:`GAP_PX` from the
    labels already there. Measured in pixels on the figure as it is laid out now.
    """
    x0, x1 = ax.get_xlim()
    box = ax.get_window_extent()
    scale = box.width / (x1 - x0) if x1 > x0 else 1.0
    ends: list[float] = []  # per row: the right end of its last label, in pixels
    rows, aligns = [0] * len(xs), ["left"] * len(xs)
    for k in sorted(range(len(xs)), key=lambda k: xs[k]):
        px = (xs[k] - x0) * scale
        w = _text_width_px(fig, texts[k], size) + 2 * GAP_PX
        a, b = px, px + w
        if b > box.width:
            a, b, aligns[k] = px - w, px, "right"
        for r, end in enumerate(ends):
            if a >= end:
                rows[k], ends[r] = r, b
                break
        else:
            rows[k] = len(ends)
            ends.append(b)
    return rows, aligns


def stagger(ax, xs, texts, rows, aligns, colors, base_pt: float = 2.0, size: float = LABEL_PT) -> list:
    """Draw labels at data x ``xs`` in their ``rows`` (from :func:`label_rows`), ``ROW_PT`` apart upward
    from ``base_pt`` above the axis' bottom; the Text artists."""
    out = []
    for x, s, r, a, c in zip(xs, texts, rows, aligns, colors):
        out.append(
            ax.annotate(
                s,
                (x, 0.0),
                xycoords=("data", "axes fraction"),
                xytext=(GAP_PX * 0.75 * (1 if a == "left" else -1), base_pt + r * ROW_PT),
                textcoords="offset points",
                ha=a,
                va="bottom",
                fontsize=size,
                color=c,
                annotation_clip=False,
                bbox={"boxstyle": "square,pad=0.05", "fc": "white", "ec": "none", "alpha": 0.85},
            )
        )
    return out


def _strip(ax) -> None:
    """An axis that only holds event marks and labels: no y ticks, no frame but its bottom line."""
    ax.set_yticks([])
    for side in ("top", "left", "right"):
        ax.spines[side].set_visible(False)
    ax.tick_params(axis="x", which="both", bottom=False, labelbottom=False)


def _rows_height_in(n_rows: int, base_pt: float = 2.0) -> float:
    return (base_pt + max(n_rows, 1) * ROW_PT + 3.0) / 72.0


def _fit_strips(fig, strips) -> None:
    """Size the figure so each label strip ``(ax, xs, texts, gridspec row)`` holds its rows of labels:
    lay out, count the rows, grow or shrink the strips (and the figure by as much) and lay out again;
    the x scale does not change with the height."""
    gs = strips[0][0].get_subplotspec().get_gridspec()
    ratios = list(gs.get_height_ratios() or [1.0] * gs.nrows)
    for _ in range(6):
        fig.tight_layout()
        grow = 0.0
        for ax, xs, texts, row in strips:
            rows, _ = label_rows(fig, ax, xs, texts)
            want = _rows_height_in(max(rows, default=0) + 1)
            have = ax.get_window_extent().height / fig.dpi
            if abs(have - want) > 0.5 / fig.dpi:
                ratios[row] *= want / have
                grow += want - have
        if grow == 0.0:
            break
        gs.set_height_ratios(ratios)
        fig.set_figheight(fig.get_figheight() + grow)


def _legend_beside(ax, handles=None, labels=None, title=None, fontsize: float = 7, per_column: int = 18):
    """A legend to the right of ``ax``, in as many columns as ``per_column`` entries each need."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    ncol = max(1, -(-len(handles) // per_column))
    return ax.legend(
        handles,
        labels,
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        borderaxespad=0.0,
        fontsize=fontsize,
        ncol=ncol,
        title=title,
        title_fontsize=fontsize,
        frameon=False,
    )


# The demonstration


def demo_figure(demo, window_s: float = SPEED_WINDOW_S):
    """Labelled events (top strip), smoothed speed of every object over time, visibility per object.

    The legend beside the speeds names every object, in columns of 18.
    """
    plt = pyplot()
    O = demo.n_objects
    t1 = demo.t[-1] if demo.n_frames > 1 else demo.t[0] + 1
    timed = [e for e in demo.events if e.t is not None and demo.t[0] <= e.t <= t1]  # outside: counted, not drawn
    outside = sum(e.t is not None for e in demo.events) - len(timed)
    vis_in = max(0.9, 0.2 * O)
    fixed_in = 3.4 + vis_in + 0.9
    fig, (axe, ax, axv) = plt.subplots(
        3,
        1,
        figsize=(11, fixed_in + _rows_height_in(1)),
        sharex=True,
        dpi=DPI,
        gridspec_kw={"height_ratios": [_rows_height_in(1), 3.4, vis_in]},
    )
    v = speeds(demo, window_s)
    import matplotlib as mpl

    cmap = mpl.colormaps["tab10" if O <= 10 else "tab20"]
    for i, name in enumerate(demo.names):
        m = bool(demo.manipulator[i])
        ls = "--" if m else ("-", "-.", ":")[(i // cmap.N) % 3]  # beyond the map's colours, another line style
        ax.plot(demo.t, v[:, i], lw=1.5 if m else 0.9, ls=ls, color=cmap(i % cmap.N), label=name)
    smooth = f"smoothed over {window_s:g} s" if window_s > 0 else "frame to frame, unsmoothed"
    ax.set_ylabel(f"speed [m/s]\n({smooth})", fontsize=8)
    ax.set_ylim(bottom=0)
    _legend_beside(ax, title="objects (dashed: manipulators)")
    axe.set_title(Path(demo.source).name if demo.source else "demonstration")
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
    axv.set_xlabel("time [s]  (bars: visible, blue a manipulator; grey: hidden; purple lines: labelled events)")
    _strip(axe)
    axe.set_ylabel("labels", fontsize=7, rotation=0, ha="right", va="center")
    for ev in timed:
        for a in (axe, ax, axv):
            a.axvline(ev.t, color=LABELLED, lw=0.8, alpha=0.7)
    if not timed:
        axe.text(0.5, 0.5, "no labelled events", ha="center", va="center", fontsize=7, transform=axe.transAxes)
    if outside:
        axe.text(
            1.0,
            1.0,
            f"{outside} label(s) outside the recording's time span",
            ha="right",
            va="bottom",
            fontsize=7,
            color="tab:red",
            transform=axe.transAxes,
        )
    ax.set_xlim(demo.t[0], t1)
    xs = [float(e.t) for e in timed]
    texts = [event_label(e) for e in timed]
    if timed:
        _fit_strips(fig, [(axe, xs, texts, 0)])
    else:
        fig.tight_layout()
    rows, aligns = label_rows(fig, axe, xs, texts)
    stagger(axe, xs, texts, rows, aligns, [LABELLED] * len(xs))
    return fig


def plot_demo(demo, out, window_s: float = SPEED_WINDOW_S) -> Path:
    """Write :func:`demo_figure` of ``demo`` to ``out``; the path."""
    return save(demo_figure(demo, window_s), out)


# The segmentation


def _event_lane(ax, events, colors, markers, title: str):
    """One lane of event marks: a marker per event at the lane's bottom, its label staggered above."""
    _strip(ax)
    ax.set_ylim(0, 1)
    for e, c, m in zip(events, colors, markers):
        ax.axvline(e.t, color=c, lw=0.8, alpha=0.8)
        ax.plot([e.t], [0.0], marker=m, color=c, ms=7, clip_on=False, ls="none", zorder=3)
    ax.set_ylabel(title, fontsize=8, rotation=0, ha="right", va="center")


def segmentation_figure(seg, labelled=None, max_pairs: int = 8):
    """The view of the SparTa paper's Fig. 3, with the labels it is judged against.

    Top, two lanes on the segmentation's time axis: the labelled events (``labelled``,
    default the demonstration's own labels) and the generated ones, paired as EDS pairs
    them (:func:`sparta_bt.metrics.event_matching`): paired events in black, a labelled
    event with no generated match in red (a cross), a generated event with no labelled
    match in orange (a triangle). Below: one row per object pair that formed an edge (or,
    failing that, the pairs with the highest MI), with the MI signal, the alpha_MI
    threshold, the edge spans (back-propagated start to pruned end, the pruned-away tail
    hatched), generated events as vertical lines; and each object's resting frames.
    """
    from matplotlib.lines import Line2D

    from .metrics import event_matching

    plt = pyplot()
    demo = seg.demo
    t = demo.t
    labelled = list(demo.events if labelled is None else labelled)
    generated = list(seg.events)
    pairing = event_matching(labelled, generated)
    paired = {j for j in pairing if j is not None}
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
    objs = [o for o in range(demo.n_objects) if not demo.manipulator[o]]
    rest_in = max(0.8, 0.16 * len(objs))
    fixed_in = 1.5 * rows + rest_in + 1.0
    lane = _rows_height_in(1)
    fig, axes = plt.subplots(
        rows + 3,
        1,
        figsize=(11, fixed_in + 2 * lane),
        sharex=True,
        squeeze=False,
        dpi=DPI,
        gridspec_kw={"height_ratios": [lane, lane] + [1.5] * rows + [rest_in]},
    )
    axes = axes[:, 0]
    ax_lab, ax_gen, mi_axes, ax_rest = axes[0], axes[1], axes[2:-1], axes[-1]
    thr = getattr(seg, "alpha_MI", None)
    for ax, key in zip(mi_axes, order):
        ax.plot(t, seg.mi[:, index[key]], lw=0.9, color="tab:blue")
        if thr is not None:
            ax.axhline(thr, color="0.5", lw=0.6, ls="--")
        for e in by_pair.get(key, []):
            ax.axvspan(t[e.start], t[e.end], color="tab:green", alpha=0.25)
            if e.raw_end > e.end:
                ax.axvspan(t[e.end], t[e.raw_end], facecolor="none", edgecolor="tab:red", hatch="///", lw=0)
        ax.set_ylabel(f"{demo.names[key[0]]}\n{demo.names[key[1]]}", fontsize=7, rotation=0, ha="right", va="center")
    if not order:
        mi_axes[0].text(0.5, 0.5, "no pair reached the MI threshold", ha="center", transform=mi_axes[0].transAxes)
    for k, o in enumerate(objs):
        for a, b in _spans(seg.resting[:, o]):
            ax_rest.broken_barh([(t[a], t[b - 1] - t[a] + 1e-3)], (k - 0.4, 0.8), color="0.7")
    ax_rest.set_yticks(range(len(objs)))
    ax_rest.set_yticklabels([demo.names[o] for o in objs], fontsize=6)
    ax_rest.set_ylabel("resting", fontsize=8)
    ax_rest.set_xlabel("time [s]  (green: edges; hatched: pruned tail; grey: resting; vertical lines: events)")
    # the labelled lane: a label without a time sits at its generated match's, else it is only counted
    timed: list = []
    for e, j in zip(labelled, pairing):
        if e.t is not None:
            if t[0] <= e.t <= t[-1]:  # a label outside the recording is counted, not drawn
                timed.append((e, j))
        elif j is not None:
            timed.append((_at(e, generated[j].t), j))
    untimed = len(labelled) - len(timed)
    _event_lane(
        ax_lab,
        [e for e, _ in timed],
        [MATCHED if j is not None else MISSED for _, j in timed],
        ["o" if j is not None else "X" for _, j in timed],
        "labelled",
    )
    gcol = [MATCHED if j in paired else EXTRA for j in range(len(generated))]
    _event_lane(ax_gen, generated, gcol, ["o" if j in paired else "^" for j in range(len(generated))], "generated")
    for e, c in zip(generated, gcol):
        for a in (*mi_axes, ax_rest):
            a.axvline(e.t, color=c, lw=0.7, alpha=0.6)
    for e, j in timed:
        if j is None:
            for a in (*mi_axes, ax_rest):
                a.axvline(e.t, color=MISSED, lw=0.8, ls="--", alpha=0.8)
    missed = sum(1 for j in pairing if j is None)
    from .metrics import eds, sd

    score = f"EDS {eds(labelled, generated)}, SD {sd(labelled, generated):+.2f}; " if labelled else "no labels; "
    name = Path(demo.source).name if demo.source else "demonstration"
    fig.suptitle(
        f"{name}: {score}{len(labelled) - missed}/{len(labelled)} labelled events found, "
        f"{len(generated) - len(paired)} generated without a label"
        + (f" ({untimed} labels without a time or outside the recording not drawn)" if untimed else ""),
        fontsize=10,
    )
    handles = [
        Line2D([], [], color=MATCHED, marker="o", ls="none", label="paired (as EDS pairs them)"),
        Line2D([], [], color=MISSED, marker="X", ls="none", label="labelled, not generated (a miss)"),
        Line2D([], [], color=EXTRA, marker="^", ls="none", label="generated, not labelled (extra)"),
    ]
    ax_lab.legend(
        handles=handles,
        loc="lower right",
        bbox_to_anchor=(1.0, 1.0),
        ncol=3,
        fontsize=7,
        frameon=False,
        borderaxespad=0,
    )
    ax_rest.set_xlim(t[0], t[-1] if len(t) > 1 else t[0] + 1)
    strips = [
        (ax_lab, [float(e.t) for e, _ in timed], [event_label(e) for e, _ in timed], 0),
        (ax_gen, [float(e.t) for e in generated], [event_label(e) for e in generated], 1),
    ]
    _fit_strips(fig, strips)
    for (ax, xs, texts, _), colors in zip(
        strips, ([MATCHED if j is not None else MISSED for _, j in timed], gcol), strict=True
    ):
        r, a = label_rows(fig, ax, xs, texts)
        stagger(ax, xs, texts, r, a, colors)
    return fig


def _at(event, t: float):
    """``event`` at time ``t``."""
    from dataclasses import replace

    return replace(event, t=t)


def plot_segmentation(seg, out, labelled=None, max_pairs: int = 8) -> Path:
    """Write :func:`segmentation_figure` of ``seg`` to ``out``; the path."""
    return save(segmentation_figure(seg, labelled, max_pairs), out)


# The evaluation

LEARNER_STYLES = (("-", "o"), ("--", "s"), (":", "D"), ("-.", "^"), ((0, (5, 1, 1, 1)), "v"), ((0, (1, 1)), "P"))


def eval_styles(learners, tasks) -> tuple[dict, dict]:
    """The one mapping an evaluation figure uses in every panel: learner -> {color, ls, marker} and
    task -> color. Learners take dark colours, tasks those of tab10 (tab20 beyond 10 tasks), so
    the two never share one."""
    import matplotlib as mpl

    lpal = ["#222222", "#8b0000", "#00008b", "#006400", "#b8860b", "#4b0082"]  # none of tab10 / tab20
    lstyle = {}
    for k, name in enumerate(sorted(set(learners))):
        ls, marker = LEARNER_STYLES[k % len(LEARNER_STYLES)]
        lstyle[name] = {"color": lpal[k % len(lpal)], "ls": ls, "marker": marker}
    tasks = sorted(set(tasks))
    cmap = mpl.colormaps["tab20" if len(tasks) > 10 else "tab10"]
    n = cmap.N
    tcolor = {name: mpl.colors.to_hex(cmap(k % n)) for k, name in enumerate(tasks)}
    return lstyle, tcolor


def normalised_change(by_n: dict) -> dict:
    """Log-likelihood by n as the SparTa paper's Fig. 5 shows it: the change from the smallest n, divided
    by the overall change (max - min) within the run; all 0 when it does not change."""
    ns = sorted(by_n, key=int)
    if not ns:
        return {}
    vals = np.array([by_n[n] for n in ns], float)
    rng = float(vals.max() - vals.min())
    return {int(n): float((v - vals[0]) / rng) if rng > 0 else 0.0 for n, v in zip(ns, vals)}


def eval_figure(summ: list[dict], models: list[dict]):
    """The evaluation in the layout of the SparTa paper's Figs. 4-5, one colour per learner and per task.

    Top: EDS and SD per set, a bar per learner (the learner's colour; the set's name in its
    task colour). With ``models``: structural accuracy and held-out log-likelihood (the
    normalised change, :func:`normalised_change`) by the number of training
    demonstrations, a line per task and learner (the task's colour, the learner's line
    style and marker). Lines at the same value are spread a little apart (by at most
    +-0.03 in y and +-0.2 in n) so none hides another. The colours are :func:`eval_styles`'.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = pyplot()
    sets = sorted({r["set"] for r in summ} | {m["task"] for m in models})
    lrn = sorted({r["learner"] for r in summ} | {m["learner"] for m in models})
    lstyle, tcolor = eval_styles(lrn, sets)
    ncols = 2 if models else 1
    fig, axes = plt.subplots(2 if models else 1, 2, figsize=(13, 7.6 if models else 3.9), dpi=DPI, squeeze=False)
    w = 0.8 / max(len(lrn), 1)
    for k, name in enumerate(lrn):
        vals = {r["set"]: r for r in summ if r["learner"] == name}
        x = np.arange(len(sets)) + (k - (len(lrn) - 1) / 2) * w
        st = lstyle[name]
        for ax, key in ((axes[0, 0], "eds"), (axes[0, 1], "sd")):
            have = np.array([s in vals for s in sets], bool)
            ax.bar(
                x[have],
                [vals[s][key] for s in sets if s in vals],
                w,
                color=st["color"],
                edgecolor=st["color"],  # a bar of height 0 still shows as a line
                lw=1.0,
                alpha=0.85,
                label=name,
            )
    titles = ("event detection success (EDS)", "segmentation divergence (SD; 0 is ideal)")
    for ax, title in zip(axes[0], titles):
        ax.set_xticks(np.arange(len(sets)))
        ax.set_xticklabels(sets, rotation=30, ha="right", fontsize=7)
        for lab in ax.get_xticklabels():
            lab.set_color(tcolor[lab.get_text()])
        ax.set_title(title, fontsize=9)
    axes[0, 0].set_ylim(0, 1.05)
    axes[0, 1].axhline(0, color="0.4", lw=0.6)
    lines = [(m, key) for key in ("structural_accuracy_by_n", "heldout_loglik_by_n") for m in models if m.get(key)]
    if models:
        ltitles = {
            "structural_accuracy_by_n": "structural accuracy by training demonstrations",
            "heldout_loglik_by_n": "held-out log-likelihood of the step goals\n(change from the smallest n / overall change)",
        }
        for ax, key in zip(axes[1], ltitles):
            mine = [m for m, k in lines if k == key]
            K = len(mine)
            dy = min(0.012, 0.06 / max(K, 1))
            dx = min(0.06, 0.4 / max(K, 1))
            for r, m in enumerate(sorted(mine, key=lambda m: (m["task"], m["learner"]))):
                by_n = m[key] if key == "structural_accuracy_by_n" else normalised_change(m[key])
                ns = np.array(sorted(map(int, by_n)), float)
                ys = np.array([by_n[n] if n in by_n else by_n[str(n)] for n in ns.astype(int)], float)
                off = r - (K - 1) / 2
                st = lstyle[m["learner"]]
                ax.plot(
                    ns + off * dx,
                    ys + off * dy,
                    color=tcolor[m["task"]],
                    ls=st["ls"],
                    marker=st["marker"],
                    ms=4,
                    lw=1.2,
                    mfc="white",
                    mec=tcolor[m["task"]],
                    label=f"{m['task']} ({m['learner']})",
                )
            ax.set_title(ltitles[key], fontsize=9)
            ax.set_xlabel("training demonstrations n  (lines at one value offset slightly)", fontsize=8)
            ax.set_ylim(*((-0.08, 1.08) if key == "structural_accuracy_by_n" else (-1.1, 1.1)))
            if not mine:
                ax.text(0.5, 0.5, "not computed for these sets", ha="center", va="center", transform=ax.transAxes)
    lh: list = [Patch(color=lstyle[n]["color"], label=n) for n in lrn]
    lh += [
        Line2D([], [], color="0.3", ls=lstyle[n]["ls"], marker=lstyle[n]["marker"], mfc="white", label=f"{n} (lines)")
        for n in lrn
    ]
    _legend_beside(axes[0, ncols - 1], lh, [h.get_label() for h in lh], title="learners", per_column=12)
    if models:
        th = [Line2D([], [], color=tcolor[s], lw=2.5, label=s) for s in sets if any(m["task"] == s for m in models)]
        _legend_beside(axes[1, ncols - 1], th, [h.get_label() for h in th], title="tasks", per_column=14)
    fig.tight_layout()
    return fig
