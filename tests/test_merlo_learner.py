import numpy as np
from scenes import toast, two_hand_carry

from sparta_bt import learn
from sparta_bt.metrics import eds


def test_registered_with_its_hyperparameters():
    assert "merlo" in learn.available()
    h = learn.hyperparameters("merlo")
    assert h["window"] == 40 and h["mi_threshold"] > 0


def test_histogram_mi_equals_the_definition():
    from merlo_learner import histogram_mi

    rng = np.random.default_rng(0)
    a = rng.integers(0, 4, 200)
    b = (a + rng.integers(0, 2, 200)) % 4
    ok = np.ones(200, bool)
    mi = histogram_mi(a, b, ok, 4, 40)
    t = 100
    wa, wb = a[t - 20 : t + 20], b[t - 20 : t + 20]
    pxy = np.histogram2d(wa, wb, bins=[np.arange(5) - 0.5] * 2)[0] / 40
    px, py = pxy.sum(1), pxy.sum(0)
    nz = pxy > 0
    ref = np.sum(pxy[nz] * np.log(pxy[nz] / np.outer(px, py)[nz]))
    assert np.isclose(mi[t], ref)
    independent = histogram_mi(a, rng.integers(0, 4, 200), ok, 4, 40)
    assert np.median(independent[20:-20]) < np.median(mi[20:-20])


def test_segments_clean_pick_and_place_and_a_two_hand_carry():
    learner = learn.create("merlo")
    d = toast(0, noise=0.0)
    assert eds(d.events, learner.segment(d)) == 1
    d2 = two_hand_carry(noise=0.0)
    types = [e.type for e in learner.segment(d2)]
    assert "merge" in types and "split" in types


def test_fit_returns_a_skeleton():
    sk = learn.create("merlo").fit([toast(s, noise=0.0) for s in range(3)])
    assert [s.to for s in sk.steps][:2] == ["right_hand", "world"]
