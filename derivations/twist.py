"""Section 4.3, twists: definitions (eq. 4.7, Prop. 4, 5) and the Adjoint (eq. 4.8, 4.9)."""
from __future__ import annotations

import sympy as sp

from . import se3, so3
from . import types as t

Matrix = sp.Matrix


def twist_spatial(H: t.SE3, H_dot: t.Rate("H")) -> t.Twist:
    """T_i^{j,j} from Ḣ H⁻¹.

    T̃_i^{j,j} = Ḣ_i^j H_j^i (eq. 4.7), H_j^i by the block inverse. The block product
    [[Ṙ, ṗ], [0, 0]] [[Rᵀ, −Rᵀp], [0, 1]] = [[ṘRᵀ, ṗ − Ṙ(Rᵀp)], [0, 0]] is formed blockwise, its
    translation as Ṙ(Rᵀp): then only the off-diagonal entries of ṘRᵀ that ω reads are computed,
    and no sum is shared between a negated and a plain use, which CSE cannot see: fewer operations
    than the full product or ṗ − (ṘRᵀ)p (counts in BENCHMARKS.md, "Forms"). The matrix is the
    same, entry for entry."""
    R, p = se3.rotation(H), se3.translation(H)
    R_dot = H_dot[:3, :3]
    M = sp.zeros(4, 4)
    M[:3, :3] = R_dot * R.T
    M[:3, 3] = H_dot[:3, 3] - R_dot * (R.T * p)
    return se3.vee(M)


def twist_body(H: t.SE3, H_dot: t.Rate("H")) -> t.Twist:
    """T_i^{i,j} from H⁻¹ Ḣ.

    T̃_i^{i,j} = H_j^i Ḣ_i^j (eq. 4.7, second form)."""
    return se3.vee(se3.inverse(H) * H_dot)


def adjoint(H: t.SE3) -> t.Mat6:
    """Ad_H = [[R, 0], [p̃R, R]].

    Eq. 4.8 as corrected: the text prints p̃_j^k R_i^k."""
    R, p = se3.rotation(H), se3.translation(H)
    A = sp.zeros(6, 6)
    A[:3, :3] = R
    A[3:, 3:] = R
    A[3:, :3] = so3.hat(p) * R
    return A


def twist_transform(H: t.SE3, T: t.Twist) -> t.Twist:
    """Ad_H T: the twist expressed in another frame.

    T_i^{k,j} = Ad_{H_j^k} T_i^{j,j} (eq. 4.8), evaluated blockwise as (Rω, p × Rω + Rv): the
    blocks are Ad_H T multiplied out with Rω shared, far fewer operations than the 6x6 product
    (counts in BENCHMARKS.md, "Forms"); the claim ``twist:transform-blockwise`` proves the two
    forms equal."""
    R, p = se3.rotation(H), se3.translation(H)
    Rw = R * T[:3, 0]
    return sp.Matrix.vstack(Rw, so3.hat(p) * Rw + R * T[3:, 0])


def twist_transform_matrix(H_l_k: Matrix, T_tilde_l: Matrix) -> Matrix:
    """T̃_i^{k,j} = H_l^k T̃_i^{l,j} H_k^l (eq. 4.9 as corrected: the text prints H_l^l)."""
    return H_l_k * T_tilde_l * se3.inverse(H_l_k)
