"""Section 4.1: rotations SO(3), the hat map, angular velocity (eqs. 4.1, 4.2, Table 4.1)."""
from __future__ import annotations

import sympy as sp

from . import types as t

Matrix = sp.Matrix


def hat(w: t.Angular) -> t.so3:
    """The skew-symmetric matrix w̃ of w, with w̃ x = w × x.

    The ∧ of Table 4.1."""
    return sp.Matrix([[0, -w[2], w[1]],
                      [w[2], 0, -w[0]],
                      [-w[1], w[0], 0]])


def vee(W: t.so3) -> t.Angular:
    """w from w̃ (the vee of the skew part of W).

    The inverse of :func:`hat` on so(3) (the ∨ of Table 4.1), extended to any 3x3 matrix as the vee
    of its skew part ½(W − Wᵀ): the nearest element of so(3), so a numerically perturbed ṘRᵀ still
    gives the best ω."""
    h = sp.Rational(1, 2)
    return sp.Matrix([h * (W[2, 1] - W[1, 2]), h * (W[0, 2] - W[2, 0]), h * (W[1, 0] - W[0, 1])])


def rotation_from_axes(axes_i: t.SO3, axes_j: t.SO3) -> t.SO3:
    """R_i^j from the inner products of the frames' unit axes (rows, in a common frame).

    Eq. 4.1: entry (r, c) is ⟨ê_c of Ψi, ê_r of Ψj⟩. ``axes_i`` and ``axes_j`` hold the unit axes
    x̂, ŷ, ẑ of Ψi and of Ψj as rows, all expressed in one common frame Ψc (each is then a rotation,
    R_c^i and R_c^j); R_i^j = axes_j · axes_iᵀ."""
    return sp.Matrix(3, 3, lambda r, c: sum(axes_i[c, k] * axes_j[r, k] for k in range(3)))


def angular_velocity_spatial(R: t.SO3, R_dot: t.Rate("R")) -> t.Angular:
    """w_i^{j,j} from Ṙ Rᵀ.

    w̃_i^{j,j} = Ṙ_i^j (R_i^j)ᵀ (eq. 4.2, Prop. 2, Table 4.1 first row)."""
    return vee(R_dot * R.T)


def angular_velocity_body(R: t.SO3, R_dot: t.Rate("R")) -> t.Angular:
    """w_i^{i,j} from Rᵀ Ṙ.

    w̃_i^{i,j} = (R_i^j)ᵀ Ṙ_i^j (Prop. 2, Table 4.1 second row)."""
    return vee(R.T * R_dot)


def change_frame_angular_velocity(R_i_j: Matrix, w_i_jj: Matrix) -> Matrix:
    """w_i^{i,j} = R_j^i w_i^{j,j} = (R_i^j)ᵀ w_i^{j,j} (the change of frame below Prop. 2)."""
    return R_i_j.T * w_i_jj
