"""Section 4.2: homogeneous transformations SE(3) (eqs. 4.3–4.5, Prop. 3)."""
from __future__ import annotations

import sympy as sp

from . import so3

Matrix = sp.Matrix


def rotation(H: Matrix) -> Matrix:
    return H[:3, :3]


def translation(H: Matrix) -> Matrix:
    return H[:3, 3]


def from_rp(R: Matrix, p: Matrix) -> Matrix:
    """H = [[R, p], [0, 1]] (eq. 4.4)."""
    H = sp.eye(4)
    H[:3, :3] = R
    H[:3, 3] = p
    return H


def compose(H_a: Matrix, H_b: Matrix) -> Matrix:
    """The chain rule H_n^1 = H_2^1 H_3^2 … (eq. 4.5): one link, H_a H_b."""
    return H_a * H_b


def inverse(H: Matrix) -> Matrix:
    """H_j^i = (H_i^j)⁻¹ = [[Rᵀ, −Rᵀ p], [0, 1]], the block formula after Prop. 3."""
    R, p = rotation(H), translation(H)
    return from_rp(R.T, -R.T * p)


def act(H: Matrix, p: Matrix) -> Matrix:
    """p^j = R_i^j p^i + o_i^j, i.e. P^j = H_i^j P^i on the 3 meaningful rows (eq. 4.4)."""
    return rotation(H) * p + translation(H)


def hat(T: Matrix) -> Matrix:
    """T̃ = [[ω̃, v], [0, 0]] ∈ se(3) (eq. 4.6, 4.7), with T = (ω, v) (Prop. 5)."""
    M = sp.zeros(4, 4)
    M[:3, :3] = so3.hat(T[:3, 0])
    M[:3, 3] = T[3:, 0]
    return M


def vee(M: Matrix) -> Matrix:
    """T = (ω, v) from T̃ (inverse of :func:`hat`; ω from the skew part as in :func:`so3.vee`)."""
    return sp.Matrix.vstack(so3.vee(M[:3, :3]), M[:3, 3])
