"""Section 4.3, wrenches: power (Prop. 6) and the change of frame (eq. 4.10)."""
from __future__ import annotations

import sympy as sp

from . import se3, so3, twist
from . import types as t

Matrix = sp.Matrix


def power(W: t.Wrench, T: t.Twist) -> t.Scalar:
    """P = W T = τ·ω + F·v.

    W and T expressed in the same frame (after Prop. 6); W as a row or a 6-vector."""
    return (W.T * T)[0, 0] if W.shape[1] == 1 else (W * T)[0, 0]


def wrench_transform(H_i_j: Matrix, W_j: Matrix) -> Matrix:
    """W^i ᵀ = Ad_{H_i^j}ᵀ W^j ᵀ (eq. 4.10); W given and returned as a 6-vector (τ, F)."""
    Wc = W_j if W_j.shape[1] == 1 else W_j.T
    return twist.adjoint(H_i_j).T * Wc


def wrench_transform_blockwise(H_i_j: t.SE3, W_j: t.Wrench) -> t.Wrench:
    """W^i = (Ad_{H_i^j}ᵀ W^jᵀ)ᵀ.

    Eq. 4.10 multiplied out, τ^i = Rᵀ(τ^j − p × F^j), F^i = Rᵀ F^j: far fewer operations than the
    6x6 product (counts in BENCHMARKS.md, "Forms"); the claim ``wrench:transform-blockwise``
    proves it equal to Ad_Hᵀ Wᵀ."""
    Wc = W_j if W_j.shape[1] == 1 else W_j.T
    R, p = se3.rotation(H_i_j), se3.translation(H_i_j)
    tau, F = Wc[:3, 0], Wc[3:, 0]
    return sp.Matrix.vstack(R.T * (tau - so3.hat(p) * F), R.T * F)
