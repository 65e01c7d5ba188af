"""Section 4.2: homogeneous transformations SE(3) (eqs. 4.3–4.5, Prop. 3)."""
from __future__ import annotations

import sympy as sp

from . import so3
from . import types as t

Matrix = sp.Matrix


def rotation(H: Matrix) -> Matrix:
    return H[:3, :3]


def translation(H: Matrix) -> Matrix:
    return H[:3, 3]


def from_rp(R: t.SO3, p: t.Vec3) -> t.SE3:
    """H = [[R, p], [0, 1]].

    Eq. 4.4: R = R_i^j, p = o_i^j, the origin of Ψi in Ψj."""
    H = sp.eye(4)
    H[:3, :3] = R
    H[:3, 3] = p
    return H


def compose(H_a: t.SE3, H_b: t.SE3) -> t.SE3:
    """H_a H_b, one link of the chain rule.

    The chain rule H_n^1 = H_2^1 H_3^2 … (eq. 4.5): H_a = H_k^j, H_b = H_i^k give H_i^j."""
    return H_a * H_b


def inverse(H: t.SE3) -> t.SE3:
    """H⁻¹ = [[Rᵀ, −Rᵀp], [0, 1]].

    H_j^i = (H_i^j)⁻¹, the block formula after Prop. 3."""
    R, p = rotation(H), translation(H)
    return from_rp(R.T, -R.T * p)


def act(H: t.SE3, p: t.Vec3) -> t.Vec3:
    """p^j = R p^i + o (the point P^i = (p, 1) mapped by H).

    p^j = R_i^j p^i + o_i^j, i.e. P^j = H_i^j P^i on the 3 meaningful rows (eq. 4.4)."""
    return rotation(H) * p + translation(H)


def hat(T: t.Twist) -> t.se3:
    """T̃ = [[ω̃, v], [0, 0]].

    T̃ ∈ se(3) (eq. 4.6, 4.7), with T = (ω, v) (Prop. 5)."""
    M = sp.zeros(4, 4)
    M[:3, :3] = so3.hat(T[:3, 0])
    M[:3, 3] = T[3:, 0]
    return M


def vee(T_hat: t.se3) -> t.Twist:
    """T = (ω, v) from T̃.

    The inverse of :func:`hat` (eq. 4.6); ω from the skew part as in :func:`so3.vee`."""
    return sp.Matrix.vstack(so3.vee(T_hat[:3, :3]), T_hat[:3, 3])
