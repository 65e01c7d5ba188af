"""Conversions between screwgen's conventions and those of Pinocchio, manif, jaxlie, SymForce
and Featherstone's spatial vectors (docs/conventions.md compares them; Modern Robotics uses
screwgen's own and needs none).

screwgen: a twist is ``T = (ω, v)``, angular first (Prop. 5), a wrench ``W = (τ, F)`` (Prop. 6);
``H_i^j = [[R, p], [0, 1]]`` maps coordinates in Ψi to Ψj (eq. 4.4); ``Ad_H = [[R, 0], [p̃R, R]]``
(eq. 4.8); Jacobians of exp/log are right Jacobians; storage is row-major. The others put the
linear part first, so their 6-vectors are screwgen's with the halves swapped, their 6×6 matrices
``P M P`` and their 6×n Jacobians ``P J``, with ``P = [[0, I], [I, 0]]`` (its own inverse).

NumPy only (no SymPy, no CasADi, no Pinocchio import): every function takes array-likes with any
leading batch shape and returns new float64 arrays; a wrong trailing shape raises ValueError
naming the function and the argument.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "P6", "swap_halves", "to_linear_first", "from_linear_first", "swap_blocks", "swap_rows",
    "to_pinocchio_motion", "from_pinocchio_motion", "to_pinocchio_force", "from_pinocchio_force",
    "rotation_to_quaternion_wxyz", "rotation_from_quaternion_wxyz",
    "se3_to_xyz_quat_xyzw", "se3_from_xyz_quat_xyzw", "se3_to_wxyz_xyz", "se3_from_wxyz_xyz",
    "se3_to_symforce", "se3_from_symforce", "se3_to_plucker", "se3_from_plucker",
]

#: The permutation between (ω, v) and (v, ω) order: ``P6 @ T`` swaps a twist's halves.
P6 = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])
P6.flags.writeable = False


def _array(fn: str, arg: str, x, shape: tuple[int | None, ...]) -> np.ndarray:
    """x as float64 with the trailing ``shape`` (None: any length)."""
    a = np.asarray(getattr(x, "vector", x), dtype=np.float64)  # a Pinocchio Motion/Force too
    tail = a.shape[a.ndim - len(shape):] if a.ndim >= len(shape) else None
    if tail is None or any(s is not None and t != s for t, s in zip(tail, shape)):
        want = "(..., " + ", ".join("n" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"screwgen.conventions.{fn}: {arg} must have shape {want}, got {a.shape}")
    return a


def swap_halves(x) -> np.ndarray:
    """(a, b) -> (b, a) on the last axis of length 6: (ω, v) <-> (v, ω), (τ, F) <-> (F, τ)."""
    a = _array("swap_halves", "x", x, (6,))
    return np.concatenate([a[..., 3:], a[..., :3]], axis=-1)


def to_linear_first(x) -> np.ndarray:
    """screwgen's twist (ω, v) or wrench (τ, F) in the linear-first order of Pinocchio, manif
    and jaxlie: (v, ω) or (F, τ)."""
    return swap_halves(x)


def from_linear_first(x) -> np.ndarray:
    """A linear-first 6-vector (v, ω) or (F, τ) in screwgen's order (ω, v) or (τ, F)."""
    return swap_halves(x)


def swap_blocks(M) -> np.ndarray:
    """``P M P`` for a 6×6 matrix (Adjoint, ad, a Jacobian of exp/log or of a group operation):
    screwgen's (ω, v) blocks <-> the linear-first blocks, in either direction."""
    a = _array("swap_blocks", "M", M, (6, 6))
    return np.concatenate([np.concatenate([a[..., 3:, 3:], a[..., 3:, :3]], axis=-1),
                           np.concatenate([a[..., :3, 3:], a[..., :3, :3]], axis=-1)], axis=-2)


def swap_rows(J) -> np.ndarray:
    """``P J`` for a 6×n Jacobian whose columns are twists (a robot's J_s, J_b): Pinocchio's
    ``computeFrameJacobian`` rows (v, ω) <-> screwgen's (ω, v)."""
    a = _array("swap_rows", "J", J, (6, None))
    return np.concatenate([a[..., 3:, :], a[..., :3, :]], axis=-2)


def to_pinocchio_motion(T) -> np.ndarray:
    """screwgen's twist (ω, v) as the vector of a ``pin.Motion`` (linear, angular):
    ``pin.Motion(to_pinocchio_motion(T))``."""
    return swap_halves(_array("to_pinocchio_motion", "T", T, (6,)))


def from_pinocchio_motion(m) -> np.ndarray:
    """A ``pin.Motion`` (or its 6-vector, linear first) as screwgen's twist (ω, v)."""
    return swap_halves(_array("from_pinocchio_motion", "m", m, (6,)))


def to_pinocchio_force(W) -> np.ndarray:
    """screwgen's wrench (τ, F) as the vector of a ``pin.Force`` (linear, angular):
    ``pin.Force(to_pinocchio_force(W))``."""
    return swap_halves(_array("to_pinocchio_force", "W", W, (6,)))


def from_pinocchio_force(f) -> np.ndarray:
    """A ``pin.Force`` (or its 6-vector, force first) as screwgen's wrench (τ, F)."""
    return swap_halves(_array("from_pinocchio_force", "f", f, (6,)))


def rotation_to_quaternion_wxyz(R) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w ≥ 0, of a rotation matrix: R = R(q) for
    ``rotation_from_quaternion_wxyz``. Shepperd's choice of the largest of 4w², 4x², 4y², 4z²
    keeps it accurate near θ = π. At θ = π exactly (w = 0) the component largest in magnitude is
    positive."""
    a = _array("rotation_to_quaternion_wxyz", "R", R, (3, 3))
    m = [[a[..., i, j] for j in range(3)] for i in range(3)]
    t = m[0][0] + m[1][1] + m[2][2]
    # 4 q_k² for k = w, x, y, z; and 4 q_k q_l off the diagonal of that outer product
    d = np.stack([1 + t, 1 + m[0][0] - m[1][1] - m[2][2], 1 - m[0][0] + m[1][1] - m[2][2],
                  1 - m[0][0] - m[1][1] + m[2][2]], axis=-1)
    wx, wy, wz = m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]
    xy, xz, yz = m[0][1] + m[1][0], m[0][2] + m[2][0], m[1][2] + m[2][1]
    rows = np.stack([np.stack([d[..., 0], wx, wy, wz], -1), np.stack([wx, d[..., 1], xy, xz], -1),
                     np.stack([wy, xy, d[..., 2], yz], -1), np.stack([wz, xz, yz, d[..., 3]], -1)], -2)
    k = np.argmax(d, axis=-1)[..., None, None]
    row = np.take_along_axis(rows, np.broadcast_to(k, rows.shape[:-2] + (1, 4)), axis=-2)[..., 0, :]
    q = row / (2 * np.sqrt(np.take_along_axis(d, k[..., 0], axis=-1)))  # row = 4 q_k q
    return np.where(q[..., :1] < 0, -q, q)


def rotation_from_quaternion_wxyz(q) -> np.ndarray:
    """The rotation matrix of a quaternion (w, x, y, z); q is divided by its norm (q ≠ 0)."""
    a = _array("rotation_from_quaternion_wxyz", "q", q, (4,))
    w, x, y, z = (a[..., i] for i in range(4))
    n = w * w + x * x + y * y + z * z
    if np.any(n == 0):
        raise ValueError("screwgen.conventions.rotation_from_quaternion_wxyz: q must not be zero")
    s = 2 / n
    return np.stack([np.stack([1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)], -1),
                     np.stack([s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)], -1),
                     np.stack([s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)], -1)], -2)


def _se3(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    H = np.zeros(np.broadcast_shapes(R.shape[:-2], p.shape[:-1]) + (4, 4))
    H[..., :3, :3] = R
    H[..., :3, 3] = p
    H[..., 3, 3] = 1.0
    return H


def se3_to_xyz_quat_xyzw(H) -> np.ndarray:
    """H as (x, y, z, qx, qy, qz, qw): Pinocchio's ``SE3ToXYZQUAT``, manif's ``SE3.coeffs()``,
    a ROS Pose. The quaternion has qw ≥ 0."""
    a = _array("se3_to_xyz_quat_xyzw", "H", H, (4, 4))
    q = rotation_to_quaternion_wxyz(a[..., :3, :3])
    return np.concatenate([a[..., :3, 3], q[..., 1:], q[..., :1]], axis=-1)


def se3_from_xyz_quat_xyzw(v) -> np.ndarray:
    """H from (x, y, z, qx, qy, qz, qw) (Pinocchio's ``XYZQUATToSE3``, manif's coeffs)."""
    a = _array("se3_from_xyz_quat_xyzw", "v", v, (7,))
    return _se3(rotation_from_quaternion_wxyz(np.concatenate([a[..., 6:], a[..., 3:6]], -1)), a[..., :3])


def se3_to_wxyz_xyz(H) -> np.ndarray:
    """H as (qw, qx, qy, qz, x, y, z): jaxlie's ``SE3.wxyz_xyz``. qw ≥ 0."""
    a = _array("se3_to_wxyz_xyz", "H", H, (4, 4))
    return np.concatenate([rotation_to_quaternion_wxyz(a[..., :3, :3]), a[..., :3, 3]], axis=-1)


def se3_from_wxyz_xyz(v) -> np.ndarray:
    """H from jaxlie's (qw, qx, qy, qz, x, y, z)."""
    a = _array("se3_from_wxyz_xyz", "v", v, (7,))
    return _se3(rotation_from_quaternion_wxyz(a[..., :4]), a[..., 4:])


def se3_to_symforce(H) -> np.ndarray:
    """H as SymForce's ``Pose3`` storage (qx, qy, qz, qw, x, y, z). qw ≥ 0."""
    a = _array("se3_to_symforce", "H", H, (4, 4))
    q = rotation_to_quaternion_wxyz(a[..., :3, :3])
    return np.concatenate([q[..., 1:], q[..., :1], a[..., :3, 3]], axis=-1)


def se3_from_symforce(v) -> np.ndarray:
    """H from SymForce's ``Pose3`` storage (qx, qy, qz, qw, x, y, z)."""
    a = _array("se3_from_symforce", "v", v, (7,))
    return _se3(rotation_from_quaternion_wxyz(np.concatenate([a[..., 3:4], a[..., :3]], -1)), a[..., 4:])


def se3_to_plucker(H) -> tuple[np.ndarray, np.ndarray]:
    """Featherstone's (E, r) of ``^B X_A`` for H = H_A^B: E = R (A to B coordinates) and r = −Rᵀp,
    the origin of B in A's coordinates. ``^B X_A = [[E, 0], [−E r̃, E]] = Ad_H``, the same matrix
    as screwgen's ``se3_adjoint(H)`` in the same (ω, v) order."""
    a = _array("se3_to_plucker", "H", H, (4, 4))
    E = a[..., :3, :3].copy()
    return E, -np.einsum("...ji,...j->...i", E, a[..., :3, 3])


def se3_from_plucker(E, r) -> np.ndarray:
    """H_A^B from Featherstone's (E, r): R = E, p = −E r."""
    e = _array("se3_from_plucker", "E", E, (3, 3))
    v = _array("se3_from_plucker", "r", r, (3,))
    return _se3(e, -np.einsum("...ij,...j->...i", e, v))
