import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from sparta_bt import geometry as g

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
quats = arrays(float, (5, 4), elements=st.floats(-1, 1, allow_nan=False)).filter(
    lambda q: np.all(np.linalg.norm(q, axis=1) > 0.1)
)
xyzs = arrays(float, (5, 3), elements=finite)


@given(xyzs, quats)
def test_xyz_quat_round_trip(xyz, q):
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    T = g.from_xyz_quat(xyz, q)
    xyz2, q2 = g.to_xyz_quat(T)
    assert np.allclose(xyz2, xyz, atol=1e-9)
    # q and -q are the same rotation
    assert np.allclose(np.abs(np.sum(q * q2, axis=1)), 1.0, atol=1e-9)
    assert np.allclose(g.from_xyz_quat(xyz2, q2), T, atol=1e-9)


@given(xyzs, arrays(float, (5, 3), elements=st.floats(-1, 1, allow_nan=False)), st.floats(0, np.pi - 1e-6))
def test_6d_round_trip(xyz, axes, angle):
    axes = axes + np.array([1e-3, 0, 0])
    rv = axes / np.linalg.norm(axes, axis=1, keepdims=True) * angle
    v = np.concatenate([xyz, rv], axis=1)
    T = g.from_6d(v)
    assert np.allclose(g.to_6d(T), v, atol=1e-9)
    assert np.allclose(g.from_6d(g.to_6d(T)), T, atol=1e-9)


@given(
    arrays(float, (3,), elements=st.floats(-1, 1, allow_nan=False)).filter(lambda a: np.linalg.norm(a) > 0.1),
    st.floats(-1e-7, 1e-7),
)
def test_rotations_near_pi(axis, eps):
    axis = axis / np.linalg.norm(axis)
    R = Rotation.from_rotvec(axis * (np.pi + eps)).as_matrix()
    T = np.eye(4)
    T[:3, :3] = R
    v = g.to_6d(T)
    assert np.linalg.norm(v[3:]) <= np.pi + 1e-12
    assert np.allclose(g.from_6d(v), T, atol=1e-9)  # +axis*pi and -axis*pi are the same rotation
    assert np.allclose(abs(np.dot(v[3:] / np.linalg.norm(v[3:]), axis)), 1.0, atol=1e-6)


@settings(max_examples=50)
@given(xyzs, quats, xyzs, quats)
def test_inverse_compose_relative(xa, qa, xb, qb):
    A, B = g.from_xyz_quat(xa, qa), g.from_xyz_quat(xb, qb)
    assert np.allclose(g.compose(A, g.inverse(A)), np.eye(4), atol=1e-9)
    aTb = g.relative(A, B)
    assert np.allclose(g.compose(A, aTb), B, atol=1e-9)
    assert np.allclose(g.relative(B, A), g.inverse(aTb), atol=1e-9)


def test_batch_shapes():
    T = np.broadcast_to(np.eye(4), (2, 3, 4, 4))
    assert g.to_6d(T).shape == (2, 3, 6)
    assert g.from_6d(np.zeros((2, 3, 6))).shape == (2, 3, 4, 4)
    xyz, q = g.to_xyz_quat(T)
    assert xyz.shape == (2, 3, 3) and q.shape == (2, 3, 4)
    assert np.allclose(q[..., 3], 1.0)


def test_one_pose_from_xyz_quat_is_scipys_bit_for_bit():
    """The one-pose fast path gives exactly what scipy gives (demonstrations regenerate bit-identically)."""
    rng = np.random.default_rng(11)
    for q, x in zip(rng.normal(size=(500, 4)), rng.normal(size=(500, 3))):
        T = g.from_xyz_quat(tuple(x), tuple(q))
        assert np.array_equal(T[:3, :3], Rotation.from_quat(q).as_matrix()) and np.array_equal(T[:3, 3], x)
    assert np.array_equal(g.from_xyz_quat(x[None], q[None])[0], T)


def test_one_matrix_log_and_quaternion_are_scipys():
    """The one-matrix fast paths of ``rotation_log`` and ``to_xyz_quat`` agree with scipy's batch path: random
    rotations, angles near 0 (the series) and near pi (where the rotation vector may flip to -v)."""
    rng = np.random.default_rng(3)
    mats = list(Rotation.random(3000, random_state=4).as_matrix())
    for angle in (0.0, 1e-12, 1e-6, 5e-4, 1e-3, 2e-3, 1.0, np.pi - 1e-3, np.pi - 1e-9, np.pi):
        for axis in [*np.eye(3), *rng.normal(size=(10, 3))]:
            mats.append(Rotation.from_rotvec(angle * axis / np.linalg.norm(axis)).as_matrix())
    batch_log, batch_q = g.rotation_log(np.array(mats)), g.to_xyz_quat(_poses(mats))[1]
    for R, ref, qref in zip(mats, batch_log, batch_q):
        got = g.rotation_log(R)
        assert got.shape == (3,)
        near_pi = np.linalg.norm(ref) > np.pi - 1e-6
        assert np.allclose(got, ref, atol=1e-12) or (near_pi and np.allclose(got, -ref, atol=1e-12))
        q = g.to_xyz_quat(_poses([R])[0])[1]
        assert np.allclose(q, qref, atol=1e-12) or (abs(qref[3]) < 1e-9 and np.allclose(q, -qref, atol=1e-12))
        assert q[3] >= 0.0


def _poses(mats) -> np.ndarray:
    T = np.broadcast_to(np.eye(4), (len(mats), 4, 4)).copy()
    T[:, :3, :3] = mats
    return T


def test_one_pose_from_6d_and_inverse_are_the_batch_paths_bit_for_bit():
    """``from_6d`` and ``inverse`` of one pose (plain floats) give what their batch paths give."""
    rng = np.random.default_rng(5)
    for scale in (0.0, 1e-9, 1e-5, 5e-4, 1e-3, 0.3, 1.0, 3.0):
        for v in np.concatenate([rng.normal(size=(40, 3)), scale * rng.normal(size=(40, 3))], axis=1):
            T = g.from_6d(v)
            assert np.array_equal(T, g.from_6d(v[None])[0])
            assert np.array_equal(g.inverse(T), g.inverse(T[None])[0])
            assert np.allclose(g.inverse(T) @ T, np.eye(4), atol=1e-12)


def _rotvec_cases(rng) -> np.ndarray:
    """Rotation matrices at random, near 0 and near pi (both sides of scipy's 1e-3 rad switch), and
    not quite orthogonal (as read from a CSV with few decimals)."""
    axes = rng.normal(size=(400, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = [0.0, 1e-12, 1e-7, 1e-3 * (1 - 1e-9), 1e-3 * (1 + 1e-9), 0.5, 2.0, np.pi - 1e-3, np.pi - 1e-7, np.pi]
    near = [Rotation.from_rotvec(axes * a).as_matrix() for a in angles]
    axis_aligned = Rotation.from_rotvec(
        np.repeat(np.eye(3), 4, axis=0) * np.tile([0.1, 1.0, np.pi - 1e-9, np.pi], 3)[:, None]
    )
    R = Rotation.random(2000, random_state=3).as_matrix()
    return np.concatenate(
        [*near, axis_aligned.as_matrix(), R, np.round(R, 5), R + rng.normal(0, 1e-7, R.shape), np.eye(3)[None]]
    )


def test_rotation_log_numpy_matches_scipy():
    """The numpy logarithm gives scipy's rotation vectors (to 1e-14 rad) at random, near 0, near pi, and for
    matrices that need scipy's orthogonalisation; shapes as :func:`rotation_log`."""
    R = _rotvec_cases(np.random.default_rng(5))
    want = Rotation.from_matrix(R).as_rotvec()
    got = g.rotation_log_numpy(R)
    assert np.abs(got - want).max() <= 1e-14
    near_pi = np.linalg.norm(want, axis=1) > np.pi - 1e-6  # +axis*pi and -axis*pi: scipy's sign, not the other
    assert near_pi.sum() > 100 and np.abs(got[near_pi] - want[near_pi]).max() <= 1e-14
    assert g.rotation_log_numpy(R[:12].reshape(2, 2, 3, 3, 3)).shape == (2, 2, 3, 3)
    assert np.array_equal(g.rotation_log_numpy(R[:6].reshape(2, 3, 3, 3)), g.rotation_log_numpy(R[:6]).reshape(2, 3, 3))


def test_rotation_log_numpy_refuses_what_scipy_refuses():
    bad = np.stack([np.eye(3), np.diag([1.0, 1.0, -1.0])])
    with pytest.raises(ValueError, match="determinant"):
        g.rotation_log_numpy(bad)
    assert g.rotation_log_numpy(np.zeros((0, 3, 3))).shape == (0, 3)


def test_one_matrix_paths_give_scipys_answer_on_ties_and_imperfect_matrices():
    """Quarter turns (the trace ties a diagonal entry), matrices a little off orthogonal (scipy makes them
    orthogonal first) and reflections (scipy refuses them) get exactly what scipy's batch path gives."""
    rng = np.random.default_rng(8)
    quarter = [Rotation.from_rotvec(a * np.pi / 2 * np.eye(3)[k]).as_matrix() for k in range(3) for a in (-1, 1, 2)]
    noisy = [R + 1e-9 * rng.normal(size=(3, 3)) for R in Rotation.random(50, random_state=9).as_matrix()]
    near_pi = [Rotation.from_rotvec((np.pi - 1e-10) * np.eye(3)[0]).as_matrix() + 1e-9 * rng.normal(size=(3, 3))]
    for R in quarter + noisy + near_pi:
        assert np.array_equal(g.rotation_log(R), g.rotation_log(R[None])[0])
        assert np.array_equal(g.to_xyz_quat(_poses([R])[0])[1], g.to_xyz_quat(_poses([R]))[1][0])
    for bad in (np.diag([1.0, 1.0, -1.0]), np.full((3, 3), np.nan)):
        with pytest.raises(ValueError), np.errstate(invalid="ignore"):
            g.rotation_log(bad[None])
        with pytest.raises(ValueError), np.errstate(invalid="ignore"):
            g.rotation_log(bad)


def test_the_nearest_rotation_is_the_svd_projection():
    """``nearest_rotation`` (Newton's polar iteration where det > 0, the SVD elsewhere) gives U diag(1, 1, det) V^T:
    for sums of rotations from tight to scattered, random matrices of either sign of determinant, a singular one
    and stacked shapes."""

    def by_svd(M):
        U, _, Vt = np.linalg.svd(M)
        D = np.ones(U.shape[:-1])
        D[..., 2] = np.sign(np.linalg.det(U @ Vt))
        return U @ (D[..., :, None] * Vt)

    rng = np.random.default_rng(0)
    R0 = Rotation.random(500, random_state=1).as_matrix()
    for spread in (0.0, 0.01, 0.5, 3.0):
        turns = [Rotation.from_rotvec(rng.normal(scale=spread, size=(500, 3))).as_matrix() for _ in range(8)]
        M = sum(R0 @ T for T in turns)
        assert np.abs(g.nearest_rotation(M) - by_svd(M)).max() < 1e-13
    M = rng.standard_normal((4, 50, 3, 3))
    assert (np.linalg.det(M) < 0).any()
    R = g.nearest_rotation(M)
    assert R.shape == M.shape and np.abs(R - by_svd(M)).max() < 1e-13
    assert np.allclose(np.linalg.det(R), 1.0)
    assert np.allclose(g.nearest_rotation(np.diag([1.0, 1.0, 0.0])[None]), np.eye(3))
    assert g.nearest_rotation(np.zeros((0, 3, 3))).shape == (0, 3, 3)
