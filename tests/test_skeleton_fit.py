"""The batched goal fits (fit_gaussians, RelativePoseGoal.fit_many) against the one-set reference."""

import numpy as np
from scipy.spatial.transform import Rotation

from sparta_bt import geometry
from sparta_bt.skeleton import RelativePoseGoal, fit_gaussian, fit_gaussians


def _sets(S: int, N: int, spread: float, seed: int) -> np.ndarray:
    """S sets of N poses around random orientations (some near pi), rotated by ``spread`` rad at most."""
    rng = np.random.default_rng(seed)
    base = Rotation.random(S, random_state=seed).as_matrix()
    axes = rng.normal(size=(S // 2, 3))
    base[: S // 2] = Rotation.from_rotvec(
        axes / np.linalg.norm(axes, axis=1, keepdims=True) * (np.pi - 1e-4)
    ).as_matrix()
    P = np.tile(np.eye(4), (S, N, 1, 1))
    noise = Rotation.from_rotvec(rng.normal(0, spread, (S * N, 3))).as_matrix().reshape(S, N, 3, 3)
    P[..., :3, :3] = base[:, None] @ noise
    P[..., :3, 3] = rng.normal(size=(S, N, 3))
    return P


def test_fit_gaussians_is_fit_gaussian_for_each_set():
    for N, spread in ((1, 0.1), (2, 0.1), (8, 0.1), (8, 1e-5), (8, 0.0)):
        P = _sets(40, N, spread, seed=N)
        means, covs = fit_gaussians(P, (1e-5, 1e-4))
        for k in range(len(P)):
            mean, cov = fit_gaussian(P[k], (1e-5, 1e-4))
            # the mean rotation vector is the same rotation (its sign at pi too) to rounding
            assert np.allclose(means[k], mean, rtol=0, atol=1e-12)
            assert np.allclose(covs[k], cov, rtol=1e-9, atol=1e-15)


def test_fit_many_is_fit():
    P = _sets(6, 8, 0.05, seed=9)
    pairs = [(f"o{k}", f"l{k}") for k in range(len(P))]
    for goal, (o, ref), rel in zip(RelativePoseGoal.fit_many(pairs, P), pairs, P):
        want = RelativePoseGoal.fit(o, ref, rel)
        assert (goal.object, goal.reference) == (o, ref)
        for a, b in ((goal.mean, want.mean), (goal.inv_mean, want.inv_mean)):
            assert np.allclose(a, b, rtol=0, atol=1e-12)
        for a, b in ((goal.cov, want.cov), (goal.inv_cov, want.inv_cov)):
            assert np.allclose(a, b, rtol=1e-9, atol=1e-15)
        assert abs(goal.entropy - want.entropy) < 1e-9
    assert RelativePoseGoal.fit_many([], np.zeros((0, 8, 4, 4))) == []


def test_quaternion_and_rotvec_ports_match_scipy():
    R = np.concatenate([Rotation.random(500, random_state=4).as_matrix(), np.eye(3)[None]])
    q = geometry.quaternion_numpy(R)
    want = Rotation.from_matrix(R).as_quat()
    assert np.allclose(np.abs(np.sum(q * want, axis=1)), 1.0, atol=1e-14)  # the same rotation, either sign
    assert np.abs(geometry.rotvec_from_quaternion(-q) - Rotation.from_matrix(R).as_rotvec()).max() <= 1e-14
    rng = np.random.default_rng(2)
    axes = rng.normal(size=(300, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    v = np.concatenate([axes * rng.uniform(0, np.pi, (300, 1)), axes[:20] * 1e-6, axes[:20] * np.pi, np.zeros((1, 3))])
    assert np.abs(geometry.matrix_from_rotvec_numpy(v) - Rotation.from_rotvec(v).as_matrix()).max() <= 1e-15
    assert geometry.quaternion_numpy(np.diag([1.0, 1.0, -1.0])[None]) is None  # a reflection: not a rotation
