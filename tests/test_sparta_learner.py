import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scenes import TOAST_REFERENCE, toast, two_hand_carry
from sparta_learner import SpartaLearner, mi, segment

from sparta_bt import learn
from sparta_bt.demo import Demonstration
from sparta_bt.features import NameFeatures, class_name, similarity
from sparta_bt.learn.matching import k_assignment, match_objects, total_cost
from sparta_bt.metrics import eds, sd, structural_accuracy
from sparta_bt.skeleton import TaskSkeleton
from sparta_bt.synthetic import Script


def noisy_carry(seed=0):
    rng = np.random.default_rng(seed)
    s = Script(noise_pos=0.002, noise_rot=np.deg2rad(1), seed=seed)
    for k in range(5):
        s.add(f"static_{k}", rng.uniform(-0.5, 0.5, 3))
    s.add("carried", [0.5, 0, 0.8]).add_hand("hand", [0.5, 0, 0.85]).grasp("hand", "carried")
    for _ in range(10):
        s.move("hand", rng.uniform(-0.5, 0.5, 3) + [0, 0, 1], rng.uniform(0.6, 1.5))
    return s.demonstration()


def test_mi_rises_for_co_moving_objects_and_stays_near_zero_for_static_ones():
    d = noisy_carry()
    x, mask = mi.features(d)
    floor = mi.noise_floor(x, mask)
    O = d.n_objects
    pairs = [(k, O - 1) for k in range(5)] + [(0, 1), (2, 3), (O - 2, O - 1)]
    m = mi.windowed_mi(x, mask, floor, 8, pairs)[7:]
    static_hand, static_static, carried = m[:, :5], m[:, 5:7], m[:, 7]
    assert np.percentile(static_hand, 99) < 0.18 and np.percentile(static_static, 99) < 0.18
    # high while the pair moves; it dips only where the hand turns round (speed ~ 0 in the window)
    assert np.median(carried) > 1.0 and np.mean(carried > 0.18) > 0.8


def test_without_the_floor_static_pairs_look_informative():
    d = noisy_carry()
    x, mask = mi.features(d)
    m = mi.windowed_mi(x, mask, np.full((d.n_objects, 6), 1e-12), 8, [(0, 1), (2, 3)])[7:]
    assert np.median(m) > 0.18  # the reason for the floor (docs: plugins/sparta_learner/mi.py)


def test_fast_mi_equals_the_per_window_definition():
    d = noisy_carry(1).resample(15)
    x, mask = mi.features(d)
    mask = mask.copy()
    mask[20:25, 2] = False
    floor = mi.noise_floor(x, mask)
    pairs = [(0, 1), (2, 6), (5, 6)]
    fast = mi.windowed_mi(x, mask, floor, 8, pairs)
    slow = mi.windowed_mi_naive(x, mask, floor, 8, pairs)
    assert np.allclose(fast, slow, atol=1e-8)
    assert (fast[20:32, 1] == 0).all()  # undefined while a window is not fully visible
    # the pruning bound never hides an MI above the threshold
    pruned = mi.windowed_mi(x, mask, floor, 8, pairs, threshold=0.18)
    assert np.array_equal(pruned >= 0.18, slow >= 0.18)


def test_mi_pruning_keeps_exactly_the_windows_of_the_exact_bounds():
    """The cheap prescreen is never below the exact bound, so pruning computes exactly the windows
    that bound and the direction bound keep (with and without dropouts, with the floor at its minimum too)."""
    d = noisy_carry(2)
    x, mask = mi.features(d)
    mask = mask.copy()
    mask[40:60, 1] = False
    O = d.n_objects
    iu, ju = np.triu_indices(O, 1)
    more = []
    for floor in (mi.noise_floor(x, mask), mi.noise_floor(x, mask, floor_scale=0.0)):
        cov, full = mi.window_stats(x, mask, 8)
        bound = mi.mi_bound(cov, floor, iu, ju)
        packed, _ = mi.window_stats_packed(x, mask, 8)
        sp = mi.spectra(packed, floor)
        assert np.all(mi._prescreen(sp, iu, ju) >= bound)
        K, P = bound.shape
        k, p = np.repeat(np.arange(K), P), np.tile(np.arange(P), K)
        direction = mi.direction_bound(x, floor, 8, sp, k, iu[p], ju[p]).reshape(K, P)
        assert np.isfinite(direction).any()  # (inf: no member loud)
        every = mi.windowed_mi(x, mask, floor, 8, np.stack([iu, ju], 1))
        pruned = mi.windowed_mi(x, mask, floor, 8, np.stack([iu, ju], 1), threshold=0.18)
        kept = np.zeros_like(every, bool)
        margin = 1 + mi.BOUND_MARGIN
        kept[7:] = full[:, iu] & full[:, ju] & (bound * margin >= 0.18) & (direction * margin >= 0.18)
        assert np.array_equal(pruned, np.where(kept, every, 0.0))
        more.append((kept[7:] != (full[:, iu] & full[:, ju] & (bound * margin >= 0.18))).sum())
    assert more[0] > 0  # it prunes windows that the exact bound keeps (at the minimum floor every MI is high)


def _moving_scene(rng, T, O, kind):
    """Samples ``(T, O, 6)`` of objects that move in ways the direction bound finds hard: along one
    direction, round a circle (two equal main directions), shaken in every direction for a while
    (no main direction at all), carried together (two loud windows with one motion), or a hand and
    an object that sways a little with it (a quiet partner whose own samples decide the bound)."""
    t = np.linspace(0, 4, T)[:, None]
    x = rng.normal(scale=0.003, size=(T, O, 6))
    if kind == "line":
        x[:, 0, :3] += t * [1.5, -1.0, 0.5]
    elif kind == "circle":
        x[:, 0, :2] += 0.2 * np.concatenate([np.cos(8 * t), np.sin(8 * t)], axis=1)
    elif kind == "shaken":  # a tenth of the frames: the noise estimate (a median) stays that of the rest
        x[T // 4 : T // 4 + T // 10, 0] += rng.normal(scale=0.2, size=(T // 10, 6))
    elif kind == "coupled":  # an object that sways a little with the hand, a little behind it (MI near the bound)
        x[:, 0, :3] += 0.2 * np.sin(6 * t) * [1.0, 0.5, -0.5]
        x[:, 1, :3] += 0.03 * np.sin(6 * t + 1.0) * [0.3, -1.0, 0.6]
    else:  # carried
        x[:, :2, :3] += (t * [1.5, -1.0, 0.5])[:, None] + 0.01 * np.sin(20 * t)[:, None]
    return x


@pytest.mark.parametrize("kind", ["line", "circle", "shaken", "carried", "coupled"])
def test_the_direction_bound_is_never_below_the_mi(kind):
    """On every window with a loud member, for hands that move along a line, round a circle, shaken in
    every direction, carrying an object (both members loud), or swaying an object a little, with and
    without the floor at its minimum;
    and with the floor, below the exact bound on most of them (what it is for)."""
    rng = np.random.default_rng(len(kind))
    x = _moving_scene(rng, 400, 6, kind)
    mask = np.ones(x.shape[:2], bool)
    iu, ju = np.triu_indices(x.shape[1], 1)
    for floor_scale in (10.0, 0.0):
        floor = mi.noise_floor(x, mask, floor_scale=floor_scale)
        packed, _ = mi.window_stats_packed(x, mask, 8)
        sp = mi.spectra(packed, floor)
        K, P = packed.shape[0], len(iu)
        k, p = np.repeat(np.arange(K), P), np.tile(np.arange(P), K)
        bound = mi.direction_bound(x, floor, 8, sp, k, iu[p], ju[p]).reshape(K, P)
        every = mi.windowed_mi(x, mask, floor, 8, np.stack([iu, ju], 1))[7:]
        loud = np.isfinite(bound)
        assert loud[:, :5].sum() >= 5 * K // 10 - 40  # the pairs of the hand, where it moves
        assert np.all(every[loud] <= bound[loud])
        if floor_scale:
            exact = mi.mi_bound(mi.unpack(packed, 6), floor, iu, ju)
            assert np.mean(bound[loud] < exact[loud]) > 0.8


def test_the_direction_bound_holds_for_any_direction():
    """tr(G_i G_j) <= F for random whitened windows and any unit vector v, near the main direction or
    far from it (where the cross term c and the spread off v, beta, carry the bound), with the
    partner's exact spectrum or the bounds a quiet window gets, and partners that move with i; and
    for a loud window of two directions and a partner along the first, v turned from one to the other."""
    rng = np.random.default_rng(7)
    w, d = 8, 6

    def whitened_gram(Y):
        return Y @ np.linalg.solve(np.eye(d) + Y.T @ Y, Y.T)

    def check(Yi, Yj, v, exact_partner=True):
        Gi, Gj = whitened_gram(Yi), whitened_gram(Yj)
        gi = np.linalg.eigvalsh(Gi)
        alpha = v @ Gi @ v
        c = np.linalg.norm(Gi @ v - alpha * v)
        M = Yj.T @ Yj
        lam = np.clip(np.linalg.eigvalsh(M), 0, None)
        if exact_partner:
            g1j, gtrj = lam[-1] / (1 + lam[-1]), np.sum(lam / (1 + lam))
        else:  # the bounds of a quiet window (spectra)
            f, tau = np.linalg.norm(M), np.trace(M)
            g1j, gtrj = f / (1 + f), d * tau / (d + tau)
        F = mi._trace_bound(alpha, c, gi[-1], gi[-2], np.sum((Yj.T @ v) ** 2), g1j, gtrj)
        return F - np.trace(Gi @ Gj)

    slack = []
    for trial in range(400):
        Yi = rng.normal(size=(w, d)) * rng.uniform(0.01, 3.0, size=d) ** 2
        Yj = rng.normal(size=(w, d)) * rng.uniform(0.01, 1.0, size=d) ** 2
        Yi, Yj = Yi - Yi.mean(axis=0), Yj - Yj.mean(axis=0)
        U = np.linalg.eigh(whitened_gram(Yi))[1]
        if trial % 5 == 0:  # the partner moves with i's main direction (a carried object): high MI
            Yj = np.outer(U[:, -1], rng.normal(size=d)) + 0.01 * Yj
        v = rng.normal(size=w) if trial % 2 else U[:, -1] + rng.normal(scale=0.3 * (trial % 7) / 7, size=w)
        slack.append(check(Yi, Yj, v / np.linalg.norm(v), exact_partner=bool(trial % 3)))
    # G_i = g1 s1 s1^T + g2 s2 s2^T, G_j = gj s1 s1^T, v = cos(t) s1 + sin(t) s2
    s12 = np.linalg.qr(np.column_stack([np.ones(w), rng.normal(size=(w, 2))]))[0][:, 1:]  # centred, orthonormal
    b = np.linalg.qr(rng.normal(size=(d, 3)))[0]
    for l1 in (10.0, 150.0):
        for l2 in (0.0, 0.1, 5.0, 50.0):
            for lj in (1.0, 400.0):
                Yi = np.sqrt(l1) * np.outer(s12[:, 0], b[:, 0]) + np.sqrt(l2) * np.outer(s12[:, 1], b[:, 1])
                Yj = np.sqrt(lj) * np.outer(s12[:, 0], b[:, 2])
                for t in np.linspace(0, np.pi / 2, 31):
                    slack.append(check(Yi, Yj, np.cos(t) * s12[:, 0] + np.sin(t) * s12[:, 1]))
    assert min(slack) >= -1e-12


@settings(max_examples=30, deadline=None, derandomize=True)
@given(
    seed=st.integers(0, 2**31),
    kinds=st.lists(st.sampled_from(["line", "circle", "shaken", "carried", "coupled"]), min_size=1, max_size=3),
    floor_scale=st.sampled_from([1.0, 3.0, 10.0, 30.0]),
    hidden=st.booleans(),
    positions_only=st.booleans(),
)
def test_pruning_never_changes_a_window_that_reaches_the_threshold(seed, kinds, floor_scale, hidden, positions_only):
    """Every bound at once, on generated scenes: several hands that move along lines, round circles,
    shaken or carrying, objects that turn, hidden stretches, floors from 1x to 30x the noise; the
    pruned MI has exactly the windows at or above alpha_MI of the MI of every window, with the same values."""
    rng = np.random.default_rng(seed)
    T, O = 240, 7
    x = sum(_moving_scene(rng, T, O, kind) for kind in kinds) / len(kinds)
    x[:, 3:, 3:] += np.cumsum(rng.normal(scale=0.02, size=(T, O - 3, 3)), axis=0)  # turning objects
    mask = np.ones((T, O), bool)
    if hidden:
        for o in rng.choice(O, 3, replace=False):
            a = int(rng.integers(0, T - 20))
            mask[a : a + int(rng.integers(1, 20)), o] = False
    if positions_only:
        x = x[..., :3]
    x = np.where(mask[..., None], x, 0.0)
    floor = mi.noise_floor(x, mask, floor_scale=floor_scale)
    pairs = np.stack(np.triu_indices(O, 1), axis=1)
    every = mi.windowed_mi(x, mask, floor, 8, pairs)
    pruned = mi.windowed_mi(x, mask, floor, 8, pairs, threshold=0.18)
    high = every >= 0.18
    assert np.array_equal(pruned >= 0.18, high)
    assert np.array_equal(pruned[high], every[high])


def test_the_prescreen_runs_only_where_one_member_is_hot():
    """A pair's prescreen is at most (rho_i lam_i + rho_j lam_j) / 4: ``windowed_mi`` evaluates it only for pairs
    with a member whose rho lam reaches HOT_SHARE of the threshold, and every pair-window the prescreen keeps has
    one (here thousands do, and nearly half the pair-windows have none)."""
    for seed in range(3):
        d = noisy_carry(6 + seed)
        x, mask = mi.features(d)
        floor = mi.noise_floor(x, mask)
        iu, ju = np.triu_indices(d.n_objects, 1)
        cov, _ = mi._window_stats_t(x, mask, 8)
        spt = mi._spectra_t(cov, floor)
        kept = ~(mi._prescreen_t(spt, iu, ju) * (1 + mi.BOUND_MARGIN) < 0.18)  # (P, K)
        rho, lam = mi._screen_terms(spt)
        hot = ~(rho * lam * (1 + 1e-6) < mi.HOT_SHARE * 0.18)
        either = hot[iu] | hot[ju]
        assert kept.sum() > 1000 and (~either).mean() > 0.4
        assert not np.any(kept & ~either)


def test_a_perfectly_still_object_is_pruned_from_every_pair():
    """An object that does not move at all in a window (a recording that repeats its pose, a BoxED object
    at rest) has MI 0 with anything there: the prescreen says 0 (for a pair of two still objects it was
    0 * inf, and every such window went to the exact bound)."""
    d = noisy_carry(4)
    x, mask = mi.features(d)
    x = x.copy()
    x[:, 2] = x[0, 2]  # object 2 never moves, not even by noise
    floor = mi.noise_floor(x, mask)
    O = d.n_objects
    iu, ju = np.triu_indices(O, 1)
    packed, _ = mi.window_stats_packed(x, mask, 8)
    assert np.all(packed[:, 2] == 0.0)
    screen = mi._prescreen(mi.spectra(packed, floor), iu, ju)
    still = (iu == 2) | (ju == 2)
    assert np.all(screen[:, still] == 0.0) and np.any(screen[:, ~still] > 0.18)
    every = mi.windowed_mi(x, mask, floor, 8, np.stack([iu, ju], 1))
    assert np.all(np.abs(every[:, still]) < 1e-9)  # what the exact MI says there too


def test_noise_variance_is_the_per_object_median():
    """Objects seen throughout share one median call; the others (hidden frames, too few) are done alone."""
    x, mask = mi.features(noisy_carry(3))
    mask = mask.copy()
    mask[10:30, 0] = False
    mask[3:, 2] = False  # too few second differences: 0
    got = mi.noise_variance(x, mask)
    dd = x[2:] - 2 * x[1:-1] + x[:-2]
    ok = mask[2:] & mask[1:-1] & mask[:-2]
    for o in range(x.shape[1]):
        want = (np.median(np.abs(dd[ok[:, o], o]), axis=0) / 0.6745) ** 2 / 6.0 if ok[:, o].sum() >= 3 else 0.0
        assert np.array_equal(got[o], np.broadcast_to(want, got[o].shape))


def _turning(rng, T, O, step):
    """Rotation vectors ``(T, O, 3)`` of random walks in rotation, ``step`` rad a frame (many cross pi)."""
    from scipy.spatial.transform import Rotation

    rv = np.empty((T, O, 3))
    for o in range(O):
        q = Rotation.from_rotvec(rng.normal(scale=2.0, size=3))
        for t in range(T):
            q = Rotation.from_rotvec(rng.normal(scale=step, size=3)) * q
            rv[t, o] = q.as_rotvec()
    return rv


@pytest.mark.parametrize("step", [0.02, 0.3, 1.5])
def test_unwrapping_in_whole_arrays_equals_the_frame_by_frame_loop(step, monkeypatch):
    """Bit for bit, with hidden stretches after which the object is seen again turned far (where
    the guess goes wrong), and with turns so fast that the passes give up and the loop finishes."""
    rng = np.random.default_rng(int(step * 100))
    finished = []
    loop = mi._unwrap_frames
    monkeypatch.setattr(mi, "_unwrap_frames", lambda *a: finished.append(a[-1]) or loop(*a))
    for trial in range(12):
        T, O = int(rng.integers(2, 300)), int(rng.integers(1, 4))
        rv = _turning(rng, T, O, step)
        mask = rng.random((T, O)) > (0.0, 0.1, 0.6)[trial % 3]
        if T > 40:
            mask[10:30] = False  # seen again after a while, turned far
        want = loop(rv, mask)
        assert np.array_equal(mi._unwrap(rv, mask), want)
        start = int(rng.integers(1, T + 1))
        assert np.array_equal(loop(rv, mask, want, start), want)  # the loop resumes from any frame
    if step > 1:
        assert finished  # the fallback ran, and agreed


def test_median_is_numpys():
    from sparta_bt.learn.stats import median, nanmedian

    rng = np.random.default_rng(4)
    for shape in [(1,), (2,), (7,), (3, 8), (4, 2, 9), (40, 1000)]:
        a = rng.normal(size=shape)
        assert np.array_equal(median(a), np.median(a, axis=-1))
        a[..., 0] = np.nan  # numpy's NaN answer
        assert np.array_equal(median(a), np.median(a, axis=-1), equal_nan=True)
    a = rng.normal(size=(5, 10))
    a[1, ::2] = np.nan
    a[2] = np.nan
    a[3, :4] = np.nan  # six finite values: the mean of the middle two
    want = [np.median(r[np.isfinite(r)]) if np.isfinite(r).any() else np.nan for r in a]
    assert np.array_equal(nanmedian(a), want, equal_nan=True)


def test_window_sums_and_the_window_covariance_of_a_long_rest():
    """Window sums by doubling, for every window length; and a resting object's window covariance, after it
    was carried off its trajectory's mean, to a few parts in 1e9 (differences of running sums over 6000
    frames gave a few parts in 1e6)."""
    rng = np.random.default_rng(5)
    v = rng.normal(size=(2, 3, 40))
    for w in range(1, 41):  # up to one window of the whole trajectory
        want = np.stack([v[..., t : t + w].sum(axis=-1) for t in range(40 - w + 1)], axis=-1)
        assert np.allclose(mi.window_sums(v, w), want, rtol=0, atol=1e-12)
    T = 6000
    x = np.zeros((T, 1, 3))
    x[T // 2 :, 0] = [1.0, -0.5, 0.3]
    x += rng.normal(scale=1e-4, size=x.shape)  # 0.1 mm of tracking noise
    cov, _ = mi.window_stats(x, np.ones((T, 1), bool), 8)
    ks = np.arange(T - 200, T - 7)
    want = np.stack([np.cov(x[k : k + 8, 0], rowvar=False) for k in ks])
    assert np.abs(cov[ks, 0] - want).max() < 1e-7 * np.abs(want).max()


def test_logdet_spd_equals_slogdet():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(50, 12, 9))
    A = A @ np.swapaxes(A, -1, -2) + 1e-3 * np.eye(12)
    assert np.allclose(mi.logdet_spd(A), np.linalg.slogdet(A)[1], rtol=0, atol=1e-10)
    singular = A.copy()
    singular[0] = 0.0  # not positive definite: the stack gets slogdet's answer
    assert np.array_equal(mi.logdet_spd(singular), np.linalg.slogdet(singular)[1])


def test_back_propagation_finds_the_grasp_onset_and_pruning_the_release():
    s = Script(noise_pos=0.002, noise_rot=np.deg2rad(1), seed=4)
    s.add("cup", [0.5, 0, 0.8]).add_hand("hand", [0.2, -0.3, 1.0]).wait(0.5)
    s.move("hand", [0.5, 0, 0.85], 1.0)
    arrived = s.t
    s.wait(0.8).grasp("hand", "cup")
    lift = s.t
    s.move("hand", [0.8, 0.2, 1.0], 1.0).move("hand", [0.8, 0.2, 0.85], 0.8)
    placed = s.t
    s.release("hand").wait(0.8)
    s.move("hand", [0.2, -0.3, 1.0], 1.0).wait(0.5)
    d = s.demonstration()
    seg = segment(d)
    (edge,) = seg.edges
    t = d.t
    assert t[edge.onset] > lift  # MI only sees the grasp once the cup moves
    assert abs(t[edge.start] - arrived) < 0.3  # back-propagation: the hand's arrival
    assert t[edge.raw_end] > placed + 0.7  # the distance model lasts while the hand lingers
    assert abs(t[edge.end] - placed) < 0.2  # pruning: where the cup came to rest
    assert [e.key() for e in seg.events] == [e.key() for e in d.events]


def _pick_place(rate: float, slow: float = 1.0) -> Demonstration:
    """One pick-and-place, 2 mm / 1 degree tracking noise, recorded at ``rate`` Hz, ``slow`` times slower than usual."""
    s = Script(rate=rate, noise_pos=0.002, noise_rot=np.deg2rad(1.0), seed=1)
    s.add("block", [0.5, -0.15, 0.77]).add("plate", [0.65, 0.1, 0.76]).add_hand("right_hand", [0.3, -0.38, 1.0])
    s.wait(0.5).move("right_hand", [0.5, -0.15, 0.82], slow).wait(0.3 * slow).grasp("right_hand", "block")
    s.wait(0.1 * slow).move("right_hand", [0.5, -0.15, 0.92], 0.5 * slow)
    s.move("right_hand", [0.65, 0.1, 0.94], 1.2 * slow).move("right_hand", [0.65, 0.1, 0.84], 0.55 * slow)
    s.wait(0.2 * slow).release("right_hand").wait(0.15 * slow).move("right_hand", [0.3, -0.38, 1.0], slow).wait(0.5)
    return s.demonstration()


@pytest.mark.parametrize("rate, slow, lost_before", [(30, 1, 0), (120, 1, 0), (240, 1, 1), (500, 1, 1), (120, 3, 1)])
def test_the_same_motion_recorded_at_any_rate_gives_the_same_events(rate, slow, lost_before):
    """alpha_w counts frames: at 240 Hz (or 120 Hz, shown slowly) eight frames held less motion than the noise
    floor and no event was found. What is recorded faster than max_rate (30 Hz) is resampled to it; the events
    come back in the recording's own frames and times."""
    d = _pick_place(rate, slow)
    gen = learn.create("sparta").segment(d)
    assert eds(d.events, gen) == 1 and sd(d.events, gen) == 0, [str(e) for e in gen]
    for e, want in zip(gen, d.events):
        assert e.t == d.t[e.frame] and abs(e.t - want.t) < 0.5 * slow, (str(e), str(want))
    if lost_before:  # without the resampling: nothing found, as before it
        assert not learn.create("sparta", max_rate=None).segment(d)
    sk = learn.create("sparta").fit([_pick_place(rate, slow), d])
    assert [(st.objects, st.to) for st in sk.steps] == [(("block",), "right_hand"), (("block",), "world")]


@pytest.mark.parametrize("noise_mm", [2.0, 0.5])
def test_an_object_turned_in_place_is_grasped_and_released(noise_mm):
    """A knob grasped, turned a quarter about the vertical and let go: neither its position nor the hand's moves,
    so the pair's test of moving together (positions only) refused every run of high MI and nothing was found.
    Turns count in it now: the knob turns with the hand and not in the hand's frame."""
    s = Script(rate=30, noise_pos=noise_mm / 1000, noise_rot=np.deg2rad(noise_mm / 2), seed=3)
    s.add("knob", [0.5, 0.0, 0.77]).add("panel", [0.5, 0.2, 0.77]).add_hand("right_hand", [0.3, -0.38, 1.0])
    s.wait(0.5).move("right_hand", [0.5, 0.0, 0.82], 1.0).wait(0.3).grasp("right_hand", "knob").wait(0.1)
    s.move("right_hand", [0.5, 0.0, 0.82], 1.5, rotvec=[0, 0, np.pi / 2])
    s.wait(0.2).release("right_hand").wait(0.15).move("right_hand", [0.3, -0.38, 1.0], 1.0).wait(0.5)
    d = s.demonstration()
    gen = segment(d).events
    assert eds(d.events, gen) == 1 and sd(d.events, gen) == 0, [str(e) for e in gen]


def test_merge_and_split_from_a_two_hand_carry():
    d = two_hand_carry()
    gen = segment(d).events
    assert [e.type for e in gen] == ["add", "merge", "split", "add"]
    assert eds(d.events, gen) == 1 and sd(d.events, gen) == 0


@pytest.mark.parametrize("kw", [{}, {"hide": True}, {"distractor": True}, {"noise": 0.004}])
def test_segmentation_of_noisy_toast_demonstrations(kw):
    scores = []
    for seed in range(6):
        d = toast(seed, **kw)
        gen = segment(d).events
        scores.append((eds(d.events, gen), sd(d.events, gen)))
    e, s = np.mean(scores, axis=0)
    assert e == 1.0 and -0.1 <= s <= 0.3


def test_k_assignment_vector():
    C = {
        (0, 1): np.array([[9, 6, 4], [4, 4, 6], [3, 9, 2]]),
        (0, 2): np.array([[8, 2, 9], [5, 0, 4], [8, 7, 4]]),
        (1, 2): np.array([[4, 0, 9], [9, 9, 6], [8, 9, 5]]),
    }
    assert total_cost(C, k_assignment(C, [3, 3, 3], "A")) == 44
    assert total_cost(C, k_assignment(C, [3, 3, 3], "exact")) == 38
    assert total_cost(C, k_assignment(C, [3, 3, 3], "local")) == 38


def test_k_assignment_unequal_partites_matches_the_smallest_set():
    rng = np.random.default_rng(0)
    sizes = [4, 3, 5]
    C = {(a, b): rng.uniform(0, 10, (sizes[a], sizes[b])) for a in range(3) for b in range(a + 1, 3)}
    for method in ("A", "local", "exact"):
        t = k_assignment(C, sizes, method)
        assert t.shape == (3, 3)
        for p in range(3):
            assert len(set(t[:, p])) == 3 and t[:, p].max() < sizes[p]
    assert total_cost(C, k_assignment(C, sizes, "local")) <= total_cost(C, k_assignment(C, sizes, "A")) + 1e-9
    assert total_cost(C, k_assignment(C, sizes, "exact")) <= total_cost(C, k_assignment(C, sizes, "local")) + 1e-9


def test_objects_are_matched_by_class_across_demonstrations():
    a = toast(0)
    b = toast(1)
    perm = [3, 1, 4, 0, 2]  # same objects, other order, other instance suffixes
    names = tuple(f"{a.names[i]}_{k + 1}" for k, i in enumerate(perm))
    b2 = Demonstration(names, b.manipulator[perm], b.t, b.poses[:, perm], b.visible[:, perm])
    phi = match_objects([a, b2])
    for row in phi:
        assert class_name(b2.names[row[1]]) == a.names[row[0]]


def test_features_from_names():
    f = NameFeatures()
    s = similarity(f(["cup_1", "cup", "plate", "cup_22"]), f(["cup_2"]))[:, 0]
    assert np.allclose(s[[0, 1, 3]], 1.0) and 0 < s[2] < 0.6
    assert np.array_equal(f(["toast"]), NameFeatures()(["toast"]))  # deterministic


@pytest.mark.parametrize("n", [2, 5, 8])
def test_structural_accuracy_on_toast(n):
    demos = [toast(s, distractor=s % 2 == 1, hide=s % 3 == 0) for s in range(n)]
    sk = SpartaLearner().fit(demos)
    assert structural_accuracy(sk, TOAST_REFERENCE) == 1
    assert structural_accuracy(SpartaLearner(minimize=True).fit(demos), TOAST_REFERENCE, strict=True) == 1


def test_skeleton_yaml_round_trip(tmp_path):
    sk = SpartaLearner().fit([toast(s) for s in range(3)])
    path = sk.save(tmp_path / "skeleton.yaml")
    back = TaskSkeleton.load(path)
    assert back.to_yaml() == sk.to_yaml()
    assert back.steps[1].goals[0].reference == "toaster"
    g = back.steps[1].goals[0]
    assert np.isfinite(g.nll(np.eye(4)))
    # written through libyaml where PyYAML has it: the text PyYAML's own emitter writes
    import yaml

    from sparta_bt.skeleton import _NoAliases

    class PurePython(yaml.SafeDumper):
        def ignore_aliases(self, data):
            return True

    for kind in (dict, list):
        PurePython.add_multi_representer(kind, _NoAliases.yaml_multi_representers[kind])
    pure = yaml.dump(sk.to_dict(), Dumper=PurePython, sort_keys=False, default_flow_style=None, width=120)
    assert sk.to_yaml() == pure


def test_registry_lists_the_learner_with_its_defaults():
    assert "sparta" in learn.available()
    h = learn.hyperparameters("sparta")
    assert (h["alpha_w"], h["alpha_Z"], h["alpha_MI"], h["alpha_e"], h["alpha_A"]) == (8, 3, 0.18, 0.1, 0.5)
    with pytest.raises(learn.registry.PluginError, match="alpha_q"):
        learn.create("sparta", alpha_q=1)


# ---- bad input: a valid (possibly empty) skeleton or a clear error, never a crash -------------


def test_one_demonstration():
    sk = SpartaLearner().fit([toast(0)])
    assert [s.to for s in sk.steps] == ["right_hand", "world", "right_hand", "world"]


def test_demonstrations_with_different_object_sets():
    a = toast(0)
    b = toast(1)
    keep = [0, 1, 2, 4]  # b has no cup
    b = Demonstration(tuple(b.names[i] for i in keep), b.manipulator[keep], b.t, b.poses[:, keep], b.visible[:, keep])
    sk = SpartaLearner().fit([a, b, toast(2)])
    assert structural_accuracy(sk, TOAST_REFERENCE) == 1


def test_an_object_never_visible():
    d = toast(0)
    vis = d.visible.copy()
    vis[:, d.index("cup")] = False
    d2 = Demonstration(d.names, d.manipulator, d.t, d.poses, vis)
    sk = SpartaLearner().fit([d2, toast(1)])
    assert len(sk.steps) == 4


def static_demo(move_hand: bool):
    s = Script(noise_pos=0.002, seed=1)
    s.add("a", [0, 0, 0.8]).add("b", [0.3, 0, 0.8]).add_hand("hand", [0, 0.5, 1])
    if move_hand:
        s.move("hand", [0.5, 0.5, 1.0], 2.0)
    s.wait(3.0)
    return s.demonstration()


@pytest.mark.parametrize("move_hand", [False, True])
def test_nothing_is_manipulated(move_hand):
    sk = SpartaLearner().fit([static_demo(move_hand), static_demo(move_hand)])
    assert sk.steps == ()
    assert TaskSkeleton.from_dict(sk.to_dict()).steps == ()


def test_too_short_and_invalid_settings():
    d = static_demo(False)
    short = Demonstration(d.names, d.manipulator, d.t[:3], d.poses[:3], d.visible[:3])
    assert SpartaLearner().fit([short]).steps == ()
    with pytest.raises(ValueError, match="at least one demonstration"):
        SpartaLearner().fit([])
    with pytest.raises(ValueError, match="alpha_w"):
        SpartaLearner(alpha_w=1).fit([d])


def test_an_edge_is_extended_and_propagated_back_as_a_scan_of_the_whole_recording_would():
    """``_extend`` and ``_back`` scan a growing stretch at a time; each returns the frame that one pass over
    the whole rest of the recording gives (random distances, hidden frames and starts, on either side of SCAN)."""
    from sparta_learner import segmentation as sg

    def extend_whole(dist, s, mu, sigma, a):
        fit, vis = sg._pe(dist[s:], mu, sigma) >= a, np.isfinite(dist[s:])
        fails = np.flatnonzero(vis & ~fit)
        ok = np.flatnonzero(vis[: fails[0] if len(fails) else len(vis)])
        return s + int(ok[-1]) if len(ok) else s

    def back_whole(dist, s, lo, mu, sigma, a):
        if s <= lo + 1:
            return s
        seg = dist[lo + 1 : s]
        bad = np.flatnonzero(~(np.isfinite(seg) & (sg._pe(seg, mu, sigma) >= a)))
        return lo + 1 + (int(bad[-1]) + 1 if len(bad) else 0)

    rng = np.random.default_rng(3)
    for _ in range(3000):
        T = int(rng.integers(1, 6 * sg.SCAN))
        dist = rng.normal(0.1, rng.choice([0.001, 0.005, 0.05]), T)
        dist[rng.random(T) < rng.choice([0.0, 0.05, 0.5])] = np.nan
        s = int(rng.integers(0, T))
        lo = int(rng.integers(-1, s + 2))
        assert sg._extend(dist, s, 0.1, 0.01, 0.1) == extend_whole(dist, s, 0.1, 0.01, 0.1)
        assert sg._back(dist, s, lo, 0.1, 0.01, 0.1) == back_whole(dist, s, lo, 0.1, 0.01, 0.1)
