"""The figures: smoothed speeds, labels that never overlap, labelled and generated events with their misses,
and the evaluation's panels and colours (checked on the matplotlib Figures, not on pixels)."""

import itertools

import numpy as np
import pytest
from conftest import ROOT

from sparta_bt import plots
from sparta_bt.demo import Demonstration, load
from sparta_bt.events import Event

TRAY = ROOT / "tasks" / "tray_carry" / "demos"


def _demo(n_objects=3, T=200, rate=20.0, noise=0.003, seed=0, uneven=False):
    rng = np.random.default_rng(seed)
    t = np.arange(T) / rate
    if uneven:
        t = np.cumsum(rng.uniform(0.5, 1.5, T)) / rate
    poses = np.tile(np.eye(4), (T, n_objects, 1, 1))
    poses[:, :, :3, 3] = rng.normal(0, noise, (T, n_objects, 3))
    poses[:, 0, 0, 3] += 0.2 * t  # object 0 moves at 0.2 m/s along x; the others stay
    names = ["hand"] + [f"object_{i}" for i in range(1, n_objects)]
    manip = np.array([True] + [False] * (n_objects - 1))
    return Demonstration(tuple(names), manip, t, poses, np.ones((T, n_objects), bool))


def test_speeds_are_smoothed_in_seconds_and_robust_to_hidden_frames_and_uneven_times():
    d = _demo(uneven=True)
    raw = plots.speeds(d, window_s=0)
    v = plots.speeds(d)
    assert np.nanmedian(raw[:, 1:]) > 0.05  # frame-to-frame noise of a static object
    assert np.nanmedian(v[:, 1:]) < 0.02
    assert abs(np.nanmedian(v[:, 0]) - 0.2) < 0.02
    vis = np.ones(d.visible.shape, bool)
    vis[50:60, 1] = False
    vis[100:103, 0] = False
    h = plots.speeds(d.with_visible(vis))
    assert np.isnan(h[50:60, 1]).all() and np.isfinite(h[60:, 1]).all()
    assert np.isnan(h[100:103, 0]).all() and np.isfinite(h[103:, 0]).all()
    assert abs(np.nanmedian(h[:, 0]) - 0.2) < 0.02


def _label_boxes(fig, texts):
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    return [a.get_window_extent(r) for a in fig.findobj(lambda a: hasattr(a, "get_text")) if a.get_text() in texts]


def _overlaps(boxes):
    return [(a, b) for a, b in itertools.combinations(boxes, 2) if a.overlaps(b)]


def test_demo_plot_labels_never_overlap_and_every_object_is_in_the_legend(tmp_path):
    d = _demo(n_objects=30, T=400)
    names = d.names
    events = [  # twelve labels within two seconds, and two at the very end
        Event("add", {names[1 + k % 29]}, "hand" if k % 2 == 0 else "world", t=2.0 + 0.15 * k) for k in range(12)
    ] + [Event("add", {names[5]}, "hand", t=19.9), Event("add", {names[6]}, "world", t=19.94)]
    d = d.with_events(events)
    fig = plots.demo_figure(d)
    texts = {plots.event_label(e) for e in events}
    boxes = _label_boxes(fig, texts)
    assert len(boxes) == len(events)
    assert not _overlaps(boxes)
    fig_box = fig.bbox
    assert all(b.x0 >= fig_box.x0 - 1 and b.x1 <= fig_box.x1 + 1 for b in boxes)  # none runs off the figure
    (legend,) = [a.get_legend() for a in fig.axes if a.get_legend() is not None]
    assert [t.get_text() for t in legend.get_texts()] == list(names)
    assert "smoothed over 0.5 s" in fig.axes[1].get_ylabel()
    out = plots.plot_demo(d, tmp_path / "d.png")
    assert out.stat().st_size > 10_000


def test_segment_plot_shows_labelled_and_generated_events_and_marks_each_kind_of_miss():
    from sparta_bt import learn

    demo = load(TRAY / "demo_00.csv")
    seg = learn.create("sparta").segmentation(demo)
    assert [e.key() for e in seg.events] == [e.key() for e in demo.events]  # a clean case to break
    # one label nobody generated (a miss), and one generated event left unlabelled (an extra)
    invented = Event("add", {"clutter_1"}, "right_hand", t=2.0)
    labelled = [invented, demo.events[0]]
    fig = plots.segmentation_figure(seg, labelled=labelled)
    lanes = {a.get_ylabel(): a for a in fig.axes if a.get_ylabel() in ("labelled", "generated")}
    assert set(lanes) == {"labelled", "generated"}

    def marks(ax):
        return [
            (ln.get_xdata()[0], ln.get_color(), ln.get_marker()) for ln in ax.get_lines() if ln.get_marker() != "None"
        ]

    lab, gen = marks(lanes["labelled"]), marks(lanes["generated"])
    assert (2.0, plots.MISSED, "X") in lab
    assert (demo.events[0].t, plots.MATCHED, "o") in lab
    assert len(gen) == len(seg.events)
    assert [c for _, c, _ in gen] == [plots.MATCHED] + [plots.EXTRA] * (len(seg.events) - 1)
    assert {m for _, _, m in gen} == {"o", "^"}
    legend = lanes["labelled"].get_legend()
    assert any("miss" in t.get_text() for t in legend.get_texts())
    assert any("extra" in t.get_text() for t in legend.get_texts())
    texts = {plots.event_label(e) for e in [*labelled, *seg.events]}
    boxes = _label_boxes(fig, texts)
    assert len(boxes) == len(labelled) + len(seg.events)
    assert not _overlaps(boxes)
    assert "EDS 0" in fig._suptitle.get_text()


def test_event_matching_is_what_eds_judges():
    from sparta_bt.metrics import eds, event_matching

    a = lambda o, to: Event("add", {o}, to)
    lab = [a("x", "h"), a("x", "world"), a("y", "h")]
    assert event_matching(lab, [a("x", "h"), a("z", "h"), a("x", "world"), a("y", "h")]) == [0, 2, 3]
    # a miss does not hide the later labels that were found (the in-order pairing with the most pairs)
    assert event_matching(lab, [a("z", "h"), a("x", "world"), a("y", "h")]) == [None, 1, 2]
    rng = np.random.default_rng(1)
    pool = [a("x", "h"), a("x", "world"), a("y", "h"), a("y", "world")]
    for _ in range(300):
        L = [pool[k] for k in rng.integers(0, 4, rng.integers(1, 5))]
        G = [pool[k] for k in rng.integers(0, 4, rng.integers(0, 7))]
        m = event_matching(L, G)
        assert eds(L, G) == int(None not in m)
        got = [j for j in m if j is not None]
        assert got == sorted(set(got))  # in order, each generated event used once
        assert all(L[i].key() == G[j].key() for i, j in enumerate(m) if j is not None)


def _models():
    summ, models = [], []
    for task, learner in itertools.product(("stack", "pour", "toast"), ("sparta", "merlo")):
        summ.append({"set": task, "learner": learner, "demos": 8, "eds": 1.0, "sd": 0.0})
        models.append(
            {
                "task": task,
                "learner": learner,
                "structural_accuracy_by_n": {str(n): 1.0 for n in range(2, 9)},  # all at 1.0: none may hide another
                "heldout_loglik_by_n": {str(n): -50.0 + 5 * n + (task == "pour") for n in range(2, 8)},
                "set_aside_by_n": {},
            }
        )
    return summ, models


def test_eval_plot_has_the_likelihood_panel_and_one_colour_per_learner_and_per_task(tmp_path):
    from matplotlib.colors import to_hex

    summ, models = _models()
    fig = plots.eval_figure(summ, models)
    lstyle, tcolor = plots.eval_styles(["sparta", "merlo"], ["stack", "pour", "toast"])
    assert not set(tcolor.values()) & {s["color"] for s in lstyle.values()}
    panels = {a.get_title().split(" (")[0].split("\n")[0]: a for a in fig.axes if a.get_title()}
    assert {
        "event detection success",
        "segmentation divergence",
        "structural accuracy by training demonstrations",
        "held-out log-likelihood of the step goals",
    } <= set(panels)
    for title in ("event detection success", "segmentation divergence"):
        ax = panels[title]
        for bars in ax.containers:
            assert {to_hex(p.get_facecolor()) for p in bars} == {lstyle[bars.get_label()]["color"]}
        assert {lab.get_text(): lab.get_color() for lab in ax.get_xticklabels()} == tcolor
    for title in ("structural accuracy by training demonstrations", "held-out log-likelihood of the step goals"):
        lines = panels[title].get_lines()
        assert len(lines) == len(models)
        for ln in lines:
            task, learner = ln.get_label()[:-1].split(" (")
            assert to_hex(ln.get_color()) == tcolor[task]
            assert (ln.get_linestyle(), ln.get_marker()) == (
                plt_ls(lstyle[learner]["ls"]),
                lstyle[learner]["marker"],
            )
        ys = [tuple(np.round(ln.get_ydata(), 6)) for ln in lines]
        assert len(set(ys)) == len(ys)  # equal values are drawn apart
    sa = panels["structural accuracy by training demonstrations"].get_lines()
    assert all(abs(y - 1.0) <= 0.03 for ln in sa for y in ln.get_ydata())
    ll = panels["held-out log-likelihood of the step goals"].get_lines()
    assert all(abs(ln.get_ydata()[0]) <= 0.03 and abs(ln.get_ydata()[-1] - 1.0) <= 0.03 for ln in ll)
    from sparta_bt.evaluate import plot

    assert plot(summ, models, tmp_path / "e.png").stat().st_size > 10_000


def plt_ls(ls):
    from matplotlib.lines import Line2D

    return Line2D([], [], ls=ls).get_linestyle()


@pytest.mark.parametrize("values", [{"2": -3.0, "3": -1.0, "4": -2.0}, {"2": 4.0, "3": 4.0}, {}])
def test_normalised_likelihood_change(values):
    got = plots.normalised_change(values)
    if not values:
        assert got == {}
        return
    assert got[2] == 0.0
    assert all(-1.0 <= v <= 1.0 for v in got.values())
    if len(set(values.values())) > 1:
        assert max(got.values()) - min(got.values()) == pytest.approx(1.0)
