"""Batched SE(3): homogeneous 4x4 matrices, (xyz, quaternion xyzw) pairs and 6D vectors.

The 6D form is the one the SparTa method fits its Gaussians on: ``(x, y, z, rx, ry, rz)``
where ``(rx, ry, rz)`` is the rotation vector, the logarithm of the rotation matrix.
Every function accepts any number of leading batch dimensions (``(..., 4, 4)``,
``(..., 3)`` + ``(..., 4)``, ``(..., 6)``) and returns arrays with the same leading shape.
Batches of rotations go through :class:`scipy.spatial.transform.Rotation`, which handles
rotations close to pi (where the rotation vector's direction flips) and makes a matrix that
is not quite orthogonal orthogonal first; :func:`rotation_log_numpy` is scipy's logarithm in
numpy, for large batches. One pose, one matrix or one vector (what a control tick asks for)
takes scipy's formulas in plain floats, with scipy's values bit for bit; a matrix that is not
orthogonal to scipy's tolerance, not finite or not a rotation goes to scipy (which fixes or
refuses it).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = [
    "from_xyz_quat",
    "to_xyz_quat",
    "from_6d",
    "to_6d",
    "inverse",
    "compose",
    "relative",
    "rotation_log",
    "rotation_log_numpy",
    "rotation_log_between",
    "norm3",
    "quaternion_numpy",
    "rotvec_from_quaternion",
    "matrix_from_rotvec_numpy",
]


def _rotations(matrices: np.ndarray) -> Rotation:
    return Rotation.from_matrix(np.asarray(matrices, dtype=float).reshape(-1, 3, 3))


def _assemble(rot: np.ndarray, xyz: np.ndarray, lead: tuple[int, ...]) -> np.ndarray:
    out = np.zeros(lead + (4, 4))
    out[..., :3, :3] = rot.reshape(lead + (3, 3))
    out[..., :3, 3] = xyz.reshape(lead + (3,))
    out[..., 3, 3] = 1.0
    return out


def from_xyz_quat(xyz, quat) -> np.ndarray:
    """Poses ``(..., 4, 4)`` from positions ``(..., 3)`` and quaternions ``(..., 4)`` (x, y, z, w).

    Quaternions are normalised; validating that they were unit to begin with is the
    caller's job (the demonstration reader does it with a line number). One pose (what the
    simulation asks for every object, every tick) takes scipy's formula in plain floats,
    bit for bit what scipy gives, in a tenth of the time a ``Rotation`` takes.
    """
    if type(quat) is tuple and len(quat) == 4 and type(quat[0]) is float or len(quat) == 4 and np.ndim(quat) == 1:
        x, y, z, w = (float(v) for v in quat)
        n = math.sqrt(x * x + y * y + z * z + w * w)
        return _pose_of(x / n, y / n, z / n, w / n, *(float(v) for v in xyz))
    xyz = np.asarray(xyz, dtype=float)
    quat = np.asarray(quat, dtype=float)
    lead = quat.shape[:-1]
    rot = Rotation.from_quat(quat.reshape(-1, 4)).as_matrix()
    return _assemble(rot, xyz, lead)


def _pose_of(x: float, y: float, z: float, w: float, px: float, py: float, pz: float) -> np.ndarray:
    """The pose of the unit quaternion (x, y, z, w) and position p, by scipy's matrix formula in plain floats."""
    x2, y2, z2, w2 = x * x, y * y, z * z, w * w
    xy, zw, xz, yw, yz, xw = x * y, z * w, x * z, y * w, y * z, x * w
    return np.array(
        [
            [x2 - y2 - z2 + w2, 2 * (xy - zw), 2 * (xz + yw), px],
            [2 * (xy + zw), -x2 + y2 - z2 + w2, 2 * (yz - xw), py],
            [2 * (xz - yw), 2 * (yz + xw), -x2 - y2 + z2 + w2, pz],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def to_xyz_quat(poses) -> tuple[np.ndarray, np.ndarray]:
    """Positions ``(..., 3)`` and unit quaternions ``(..., 4)`` (x, y, z, w, with w >= 0)."""
    poses = np.asarray(poses, dtype=float)
    one = _quat_of(poses[:3, :3]) if poses.shape == (4, 4) else None
    if one is not None:
        quat = np.array(one)
        if quat[3] == 0.0:  # canonical: the first non-zero component positive
            quat *= np.sign(quat[np.flatnonzero(quat)[0]])
        return poses[:3, 3].copy(), quat
    lead = poses.shape[:-2]
    quat = _rotations(poses[..., :3, :3]).as_quat(canonical=True).reshape(lead + (4,))
    return poses[..., :3, 3].copy(), quat


def rotation_log(rotations) -> np.ndarray:
    """Rotation vectors ``(..., 3)`` (axis times angle, angle in [0, pi]) of ``(..., 3, 3)`` matrices.

    One matrix (what a control tick asks for) takes :func:`_quat_of` and scipy's series in
    plain floats; batches go through scipy, which also makes non-orthogonal input orthogonal.
    """
    rotations = np.asarray(rotations, dtype=float)
    quat = _quat_of(rotations) if rotations.shape == (3, 3) else None
    if quat is not None:
        x, y, z, w = quat
        s = math.sqrt(x * x + y * y + z * z)
        angle = 2.0 * math.atan2(s, w)
        a2 = angle * angle
        scale = 2.0 + a2 / 12.0 + 7.0 * a2 * a2 / 2880.0 if angle <= 1e-3 else angle / math.sin(angle / 2.0)
        return np.array([scale * x, scale * y, scale * z])
    lead = rotations.shape[:-2]
    return _rotations(rotations).as_rotvec().reshape(lead + (3,))


def _quat_of(m: np.ndarray) -> tuple[float, float, float, float] | None:
    """The unit quaternion (x, y, z, w), w >= 0, of one rotation matrix, in plain floats; None for a matrix that
    scipy would first make orthogonal or refuse (not orthogonal to its tolerance, not finite, a reflection).

    Shepperd's method, as scipy uses it: the first largest of the diagonal and the trace picks
    the component computed from it, which keeps every division well conditioned (near pi too).
    """
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = rows = m.tolist()
    for r in range(3):  # scipy's test: R R^T is the identity to atol 1e-12 (and rtol 1e-5 on the diagonal)
        a = rows[r]
        for c in range(r, 3):
            b = rows[c]
            g = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
            if not (abs(g - 1.0) <= 1e-12 + 1e-5 if r == c else abs(g) <= 1e-12):
                return None  # also NaN
    det = m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20) + m02 * (m10 * m21 - m11 * m20)
    if not det > 0.0:
        return None
    trace = m00 + m11 + m22
    pick = max(range(4), key=(m00, m11, m22, trace).__getitem__)  # the first largest, as numpy's argmax
    if pick == 3:
        x, y, z, w = m21 - m12, m02 - m20, m10 - m01, 1.0 + trace
    elif pick == 0:
        x, y, z, w = 1.0 - trace + 2.0 * m00, m10 + m01, m20 + m02, m21 - m12
    elif pick == 1:
        x, y, z, w = m10 + m01, 1.0 - trace + 2.0 * m11, m21 + m12, m02 - m20
    else:
        x, y, z, w = m20 + m02, m21 + m12, 1.0 - trace + 2.0 * m22, m10 - m01
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if w < 0.0:
        n = -n
    return x / n, y / n, z / n, w / n


def rotation_log_numpy(rotations) -> np.ndarray:
    """:func:`rotation_log` by scipy's ``Rotation.from_matrix(...).as_rotvec()`` algorithm, in numpy.

    For large batches (the learner's tens of thousands of frames), where it takes a third
    of the time a ``Rotation`` takes; for a few matrices a ``Rotation`` has less overhead.
    The same steps as scipy: a matrix whose Gram matrix ``R R^T`` is not the identity to
    ``atol=1e-12`` (and ``rtol=1e-5``) is first replaced by its nearest rotation ``U V^T``
    (SVD); the quaternion comes from the column of Markley's 4x4 matrix picked by the
    largest of the diagonal and the trace, normalised and made canonical (w >= 0); the
    rotation vector is ``2 atan2(|v|, w) / sin(angle / 2) * v``, with scipy's Taylor series
    below 1e-3 rad. Near pi the largest diagonal entry picks the column, which keeps the
    axis accurate there. Results match scipy's to a few units in the last place
    (``tests/test_geometry.py`` compares them, near 0 and near pi too). Matrices with a
    non-positive determinant or non-finite entries go to scipy (which refuses them).
    """
    rotations = np.asarray(rotations, dtype=float)
    lead = rotations.shape[:-2]
    m = rotations.reshape(-1, 9)
    if not len(m) or not np.isfinite(m).all():
        return _rotations(rotations).as_rotvec().reshape(lead + (3,))
    q = quaternion_numpy(rotations)
    if q is None:
        return _rotations(rotations).as_rotvec().reshape(lead + (3,))  # raises scipy's error
    return rotvec_from_quaternion(q)


def norm3(v, keepdims: bool = False) -> np.ndarray:
    """``np.linalg.norm(v, axis=-1)`` of 3-vectors ``(..., 3)``, the same values (the three squares summed in
    order), in about a fifth of its time: a reduction over an axis of three costs more than the sums."""
    v = np.asarray(v, dtype=float)
    out = np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1] + v[..., 2] * v[..., 2])
    return out[..., None] if keepdims else out


def rotation_log_between(A, B) -> np.ndarray:
    """:func:`rotation_log_numpy` of ``A^T B``, for stacks of rotations ``(..., 3, 3)`` that broadcast.

    The products' nine entries are formed one at a time over the whole stack (three
    products and two sums each, from copies of the factors laid out entry by entry), which is
    what the quaternion step reads, rather than as matrices: for the learner's tens of
    thousands of frames that is about half the time of a matrix product and the logarithm of
    its result. The same values to rounding.
    """
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    lead = np.broadcast_shapes(A.shape[:-2], B.shape[:-2])
    At, Bt = (np.ascontiguousarray(np.moveaxis(M, (-2, -1), (0, 1))) for M in (A, B))  # entry by entry, each contiguous
    e = np.empty((9, *lead))
    for a in range(3):
        for b in range(3):
            out = e[3 * a + b]
            np.multiply(At[0, a], Bt[0, b], out=out)
            out += At[1, a] * Bt[1, b]
            out += At[2, a] * Bt[2, b]
    e = e.reshape(9, -1)
    q = _quaternion_entries(e) if e.shape[1] and np.isfinite(e).all() else None
    if q is None:  # not finite, empty or not a rotation: as scipy has them (or refuses them)
        return rotation_log_numpy(np.swapaxes(A, -1, -2) @ B)
    return rotvec_from_quaternion(q).reshape(lead + (3,))


def quaternion_numpy(rotations) -> np.ndarray | None:
    """Unit quaternions ``(..., 4)`` (x, y, z, w; either sign) of finite ``(..., 3, 3)`` matrices,
    by scipy's ``Rotation.from_matrix`` steps (see :func:`rotation_log_numpy`); None if some
    matrix has a non-positive determinant (which scipy refuses)."""
    rotations = np.asarray(rotations, dtype=float)
    lead = rotations.shape[:-2]
    q = _quaternion_entries(rotations.reshape(-1, 9).T.copy())
    return None if q is None else q.reshape(lead + (4,))


def _quaternion_entries(e: np.ndarray) -> np.ndarray | None:
    """:func:`quaternion_numpy` ``(n, 4)`` of matrices given by their nine entries ``e (9, n)``, row-major, each
    row contiguous (overwritten where a matrix is made orthogonal first)."""
    rows = (e[0:3], e[3:6], e[6:9])
    det = (
        rows[0][0] * (rows[1][1] * rows[2][2] - rows[1][2] * rows[2][1])
        - rows[0][1] * (rows[1][0] * rows[2][2] - rows[1][2] * rows[2][0])
        + rows[0][2] * (rows[1][0] * rows[2][1] - rows[1][1] * rows[2][0])
    )
    if (det <= 0).any():
        return None
    orthogonal = np.ones(e.shape[1], bool)
    for r in range(3):
        for c in range(r, 3):
            a, b = rows[r], rows[c]
            g = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
            orthogonal &= (np.abs(g - 1.0) <= 1e-12 + 1e-5) if r == c else (np.abs(g) <= 1e-12)
    if not orthogonal.all():
        bad = np.flatnonzero(~orthogonal)
        U, _, Vt = np.linalg.svd(e[:, bad].T.reshape(-1, 3, 3))
        e[:, bad] = (U @ Vt).reshape(-1, 9).T
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = e
    tr = m00 + m11 + m22
    x, y, z, w = m21 - m12, m02 - m20, m10 - m01, 1 + tr  # the trace's column, which most rotations take
    if np.isfinite(e).all():  # the first largest of (m00, m11, m22, tr), as argmax picks it, by comparisons
        rest = np.flatnonzero(~(tr > np.maximum(np.maximum(m00, m11), m22)))  # a diagonal entry is the largest
        if len(rest):
            n00, n01, n02, n10, n11, n12, n20, n21, n22 = e[:, rest]
            ntr = tr[rest]
            s01, s02, s12 = n10 + n01, n20 + n02, n21 + n12
            one = 1 - ntr
            cols = (
                (one + 2 * n00, s01, s02, x[rest]),
                (s01, one + 2 * n11, s12, y[rest]),
                (s02, s12, one + 2 * n22, z[rest]),
            )  # x, y, z, w of each diagonal entry's column
            first = n00 >= np.maximum(n11, n22)
            second = ~first & (n11 >= n22)
            x[rest], y[rest], z[rest], w[rest] = (
                np.where(first, c0, np.where(second, c1, c2)) for c0, c1, c2 in zip(*cols)
            )
    else:
        s01, s02, s12 = m10 + m01, m20 + m02, m21 + m12
        one = 1 - tr
        every = (
            (one + 2 * m00, s01, s02, x),
            (s01, one + 2 * m11, s12, y),
            (s02, s12, one + 2 * m22, z),
            (x, y, z, w),
        )  # x, y, z, w of each of the four columns
        pick = np.argmax(np.stack([m00, m11, m22, tr], axis=-1), axis=-1)
        x, y, z, w = (np.choose(pick, list(c)) for c in every)
    norm = np.sqrt(x * x + y * y + z * z + w * w)
    return np.stack([x / norm, y / norm, z / norm, w / norm], axis=-1)


def rotvec_from_quaternion(quat) -> np.ndarray:
    """Rotation vectors ``(..., 3)`` of unit quaternions ``(..., 4)`` (x, y, z, w), as scipy's ``as_rotvec``:
    the canonical sign (w >= 0), ``2 atan2(|v|, w) / sin(angle / 2) * v``, a Taylor series below 1e-3 rad."""
    q = np.asarray(quat, dtype=float)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    flip = (w < 0) | ((w == 0) & ((x < 0) | ((x == 0) & ((y < 0) | ((y == 0) & (z < 0))))))
    sign = np.where(flip, -1.0, 1.0)
    x, y, z, w = x * sign, y * sign, z * sign, w * sign
    angle = 2 * np.arctan2(np.sqrt(x * x + y * y + z * z), w)
    a2 = angle * angle
    small = angle <= 1e-3
    scale = np.where(small, 2 + a2 / 12 + 7 * a2 * a2 / 2880, angle / np.sin(angle / 2 + small))
    return np.stack([scale * x, scale * y, scale * z], axis=-1)


def matrix_from_rotvec_numpy(rotvec) -> np.ndarray:
    """Rotation matrices ``(..., 3, 3)`` of rotation vectors ``(..., 3)``, by scipy's
    ``Rotation.from_rotvec(...).as_matrix()`` formulas (a Taylor series below 1e-3 rad)."""
    v = np.asarray(rotvec, dtype=float)
    angle = np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1] + v[..., 2] * v[..., 2])
    a2 = angle * angle
    small = angle <= 1e-3
    scale = np.where(small, 0.5 - a2 / 48 + a2 * a2 / 3840, np.sin(angle / 2) / np.where(small, 1.0, angle))
    x, y, z, w = scale * v[..., 0], scale * v[..., 1], scale * v[..., 2], np.cos(angle / 2)
    x2, y2, z2, w2 = x * x, y * y, z * z, w * w
    xy, zw, xz, yw, yz, xw = x * y, z * w, x * z, y * w, y * z, x * w
    out = np.stack(
        [
            x2 - y2 - z2 + w2, 2 * (xy - zw), 2 * (xz + yw),
            2 * (xy + zw), -x2 + y2 - z2 + w2, 2 * (yz - xw),
            2 * (xz - yw), 2 * (yz + xw), -x2 - y2 + z2 + w2,
        ],
        axis=-1,
    )  # fmt: skip
    return out.reshape(v.shape[:-1] + (3, 3))


POLAR_STEPS = 12  # Newton steps of nearest_rotation at most (a sum of rotations needs 4 to 7)


def nearest_rotation(M) -> np.ndarray:
    """The rotations nearest to matrices ``M (..., 3, 3)`` in the Frobenius norm (``U diag(1, 1, det) V^T`` of
    each one's SVD), such as the chordal mean of rotations from their sum.

    Where det M > 0 this is M's orthogonal polar factor, found by Newton's iteration
    X <- (g X + (g X)^-T) / 2 with g = |det X|^(-1/3) (Higham's scaling), entry by entry over
    the whole stack (X^-T is the cofactor matrix over the determinant): 5 to 7 steps reach
    rounding, several times faster than a LAPACK SVD per 3 x 3 matrix. A matrix not done in
    :data:`POLAR_STEPS` steps, or whose determinant is not positive (the nearest rotation is
    then not the polar factor), takes the SVD.
    """
    M = np.asarray(M, dtype=float)
    lead = M.shape[:-2]
    flat = M.reshape(-1, 3, 3)
    X = np.empty_like(flat)
    e = [[flat[:, r, c].copy() for c in range(3)] for r in range(3)]  # the entries, each contiguous
    ok = np.isfinite(flat).all(axis=(1, 2))
    done = np.zeros(len(flat), bool)
    for _ in range(POLAR_STEPS):  # (a zero determinant divides by zero here, and leaves by the SVD)
        cof = [
            [
                e[(r + 1) % 3][(c + 1) % 3] * e[(r + 2) % 3][(c + 2) % 3]
                - e[(r + 1) % 3][(c + 2) % 3] * e[(r + 2) % 3][(c + 1) % 3]
                for c in range(3)
            ]
            for r in range(3)
        ]
        det = e[0][0] * cof[0][0] + e[0][1] * cof[0][1] + e[0][2] * cof[0][2]
        ok &= det > 0  # and it stays positive: each step is X's polar factor times a positive definite matrix
        change = np.zeros(len(flat))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            g = np.cbrt(1.0 / det)
            h = 0.5 / (g * det)
            for r in range(3):
                for c in range(3):
                    z = 0.5 * g * e[r][c] + h * cof[r][c]
                    np.maximum(change, np.abs(z - e[r][c]), out=change)
                    e[r][c] = z
        done = change <= 1e-15
        if (done | ~ok).all():
            break
    for r in range(3):
        for c in range(3):
            X[:, r, c] = e[r][c]
    ok &= done
    if not ok.all():
        U, _, Vt = np.linalg.svd(flat[~ok])
        D = np.ones((len(U), 3))
        D[:, 2] = np.sign(np.linalg.det(U @ Vt))
        X[~ok] = U @ (D[:, :, None] * Vt)
    return X.reshape(lead + (3, 3))


def to_6d(poses) -> np.ndarray:
    """The 6D form ``(x, y, z, rx, ry, rz)`` of poses ``(..., 4, 4)``."""
    poses = np.asarray(poses, dtype=float)
    return np.concatenate([poses[..., :3, 3], rotation_log(poses[..., :3, :3])], axis=-1)


def from_6d(vectors) -> np.ndarray:
    """Poses ``(..., 4, 4)`` from 6D vectors ``(..., 6)`` (position, rotation vector)."""
    vectors = np.asarray(vectors, dtype=float)
    if vectors.shape == (6,):  # one pose: scipy's formula (via the quaternion) in plain floats
        px, py, pz, rx, ry, rz = vectors.tolist()
        angle = math.sqrt(rx * rx + ry * ry + rz * rz)
        a2 = angle * angle
        scale = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0 if angle <= 1e-3 else math.sin(angle / 2.0) / angle
        return _pose_of(scale * rx, scale * ry, scale * rz, math.cos(angle / 2.0), px, py, pz)
    lead = vectors.shape[:-1]
    rot = Rotation.from_rotvec(vectors.reshape(-1, 6)[:, 3:]).as_matrix()
    return _assemble(rot, vectors[..., :3], lead)


def inverse(poses) -> np.ndarray:
    """Inverse of rigid transforms ``(..., 4, 4)``: ``[R^T, -R^T p]``."""
    poses = np.asarray(poses, dtype=float)
    if poses.shape == (4, 4):
        out = np.eye(4)
        out[:3, :3] = rt = poses[:3, :3].T
        out[:3, 3] = -np.einsum("ij,j->i", rt, poses[:3, 3])  # the batch path's sum, bit for bit
        return out
    rt = np.swapaxes(poses[..., :3, :3], -1, -2)
    out = np.zeros_like(poses)
    out[..., :3, :3] = rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", rt, poses[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def compose(a, b) -> np.ndarray:
    """``a @ b`` for batches of transforms (broadcasting over leading dimensions)."""
    return np.matmul(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


def relative(a, b) -> np.ndarray:
    """``a_T_b = inverse(w_T_a) @ w_T_b``: the pose of frame b expressed in frame a."""
    return compose(inverse(a), b)
