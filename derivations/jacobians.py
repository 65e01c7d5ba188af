r"""Jacobians of exp on SO(3) and SE(3), their inverses, and the Jacobians of compose and act.

Convention (Pinocchio, manif; DESIGN): the *right* Jacobian J_r of exp satisfies, to first order in δ,

    exp((w + δ)~) = exp(w̃) exp((J_r(w) δ)~),      and the left one  exp((w + δ)~) = exp((J_l(w) δ)~) exp(w̃).

SO(3) (claims ``jac:so3:right-definition``, ``jac:so3:left-right``, ``jac:so3:inverse``):

    J_l(w) = I + B w̃ + C w̃²  (= V),     J_r(w) = J_l(−w) = I − B w̃ + C w̃²,     J_l = R J_r,
    J_l⁻¹  = I − ½ w̃ + D w̃²,            J_r⁻¹ = I + ½ w̃ + D w̃²,

with B, C, D of :mod:`.lie_coefficients`. In every one the cancelling coefficient (C, D) multiplies w̃²,
so its absolute error ε/θ² costs ε in the result; below θ = 0.2 it is its series (one Piecewise,
which also keeps CasADi's first and second derivatives exact there).

SE(3), T = (ω, v) (claims ``jac:se3:right-definition``, ``jac:se3:inverse``):

    J_l(T) = [[J_l(ω), 0], [Q(ω, v), J_l(ω)]],    J_r(T) = J_l(−T),
    J_l(T)⁻¹ = [[J_l(ω)⁻¹, 0], [−J_l(ω)⁻¹ Q J_l(ω)⁻¹, J_l(ω)⁻¹]],

where Q(ω, v) = Σ_{n,m} ω̃ⁿ ṽ ω̃ᵐ/(n+m+2)! is the derivative of J_l(ω) in the direction v:

    Q = B ṽ + C (ω̃ ṽ + ṽ ω̃) + (ω·v) (E1 ω̃ + E2 ω̃²),   E1 = 2 dB/dx,  E2 = 2 dC/dx,  x = θ².

Here C multiplies ω̃ṽ (size θ‖v‖, not θ²) and E2 multiplies (ω·v) ω̃² (size θ³‖v‖ against E2's error
≈ ε/θ⁴), so the cancellation of θ − sin θ would cost ≈ ε‖v‖/θ: both take their series up to θ = 2
(11 terms, ``WIDE`` in :mod:`.lie_coefficients`), beyond which the closed forms lose < 10×.
E1 = (A − 2B)/θ² has error ε/θ² against a term of size θ²‖v‖: series below θ = 0.2 (``NEAR``).
Every kernel function takes its coefficients as a parameter (:mod:`.lie_coefficients`).

Compose and act (claims ``jac:compose``, ``jac:act``), from the definition F(H exp(δ̃)) = F(H) exp((Jδ)~):

    d(H1 H2)/dH1 = Ad_{H2⁻¹},   d(H1 H2)/dH2 = I₆,   d(H p)/dH = [−R p̃, R],   d(H p)/dp = R.
"""
from __future__ import annotations

import sympy as sp

from . import lie_coefficients as lc
from . import se3, so3, so3_exp
from .se3_exp import split
from . import types as t

Matrix = sp.Matrix


# --- SO(3) ---------------------------------------------------------------------------------------

def so3_left(w: Matrix, B, C) -> Matrix:
    """J_l(w) = I + B w̃ + C w̃² (= V)."""
    return so3_exp.quadratic(w, B, C)


def so3_right(w: Matrix, B, C) -> Matrix:
    """J_r(w) = J_l(−w) = I − B w̃ + C w̃²."""
    return so3_exp.quadratic(w, -B, C)


def so3_left_inverse(w: Matrix, D) -> Matrix:
    """J_l(w)⁻¹ = I − ½ w̃ + D w̃²."""
    return so3_exp.quadratic(w, -sp.Rational(1, 2), D)


def so3_right_inverse(w: Matrix, D) -> Matrix:
    """J_r(w)⁻¹ = I + ½ w̃ + D w̃²."""
    return so3_exp.quadratic(w, sp.Rational(1, 2), D)


def so3_left_jacobian(w: t.Angular, coefficients=lc.FLOATING) -> t.Mat3:
    """exp((w + δ)~) = exp((J_l δ)~) exp(w̃) to first order."""
    x = w.dot(w)
    return so3_left(w, coefficients.B(x), coefficients.C(x))


def so3_right_jacobian(w: t.Angular, coefficients=lc.FLOATING) -> t.Mat3:
    """exp((w + δ)~) = exp(w̃) exp((J_r δ)~) to first order."""
    x = w.dot(w)
    return so3_right(w, coefficients.B(x), coefficients.C(x))


def so3_left_jacobian_inverse(w: t.Angular, coefficients=lc.FLOATING) -> t.Mat3:
    """The inverse of the left Jacobian of SO(3) (finite for ‖w‖ < 2π)."""
    return so3_left_inverse(w, coefficients.D(w.dot(w)))


def so3_right_jacobian_inverse(w: t.Angular, coefficients=lc.FLOATING) -> t.Mat3:
    """The inverse of the right Jacobian of SO(3) (finite for ‖w‖ < 2π)."""
    return so3_right_inverse(w, coefficients.D(w.dot(w)))


# --- SE(3) ---------------------------------------------------------------------------------------

def Q_block(w: Matrix, v: Matrix, B, C, E1, E2) -> Matrix:
    """Q(ω, v) = B ṽ + C (ω̃ṽ + ṽω̃) + (ω·v)(E1 ω̃ + E2 ω̃²), the lower-left block of J_l(T)."""
    W, Vh = so3.hat(w), so3.hat(v)
    wv = w.dot(v)
    return B * Vh + C * (W * Vh + Vh * W) + wv * (E1 * W + E2 * (w * w.T - w.dot(w) * sp.eye(3)))


def block_lower(J: Matrix, Q: Matrix) -> Matrix:
    """[[J, 0], [Q, J]] (6×6, (ω, v) order)."""
    M = sp.zeros(6, 6)
    M[:3, :3] = J
    M[3:, 3:] = J
    M[3:, :3] = Q
    return M


def se3_left(T: Matrix, B, C, E1, E2) -> Matrix:
    """J_l(T) = [[J_l(ω), 0], [Q(ω, v), J_l(ω)]]."""
    w, v = split(T)
    return block_lower(so3_left(w, B, C), Q_block(w, v, B, C, E1, E2))


def se3_left_inverse(T: Matrix, B, C, E1, E2, D) -> Matrix:
    """J_l(T)⁻¹ = [[J⁻¹, 0], [−J⁻¹ Q J⁻¹, J⁻¹]] with J = J_l(ω) (block inverse of a lower
    block-triangular matrix), J⁻¹ = I − ½ ω̃ + D ω̃²."""
    w, v = split(T)
    Ji = so3_left_inverse(w, D)
    Q = Q_block(w, v, B, C, E1, E2)
    return block_lower(Ji, -(Ji * Q) * Ji)


def _se3_coefficients(T: Matrix, co):
    """(B, C, E1, E2) of the SE(3) Jacobian: C and E2 with the WIDE series (θ < 2)."""
    x = split(T)[0].dot(split(T)[0])
    return co.B(x), co.C_wide(x), co.E1(x), co.E2(x)


def se3_left_jacobian(T: t.Twist, coefficients=lc.FLOATING) -> t.Mat6:
    """exp((T + δ)~) = exp((J_l δ)~) exp(T̃) to first order."""
    return se3_left(T, *_se3_coefficients(T, coefficients))


def se3_right_jacobian(T: t.Twist, coefficients=lc.FLOATING) -> t.Mat6:
    """exp((T + δ)~) = exp(T̃) exp((J_r δ)~) to first order.

    J_r(T) = J_l(−T)."""
    return se3_left(-T, *_se3_coefficients(T, coefficients))


def se3_left_jacobian_inverse(T: t.Twist, coefficients=lc.FLOATING) -> t.Mat6:
    """The inverse of the left Jacobian of SE(3) (finite for ‖ω‖ < 2π)."""
    w, _ = split(T)
    return se3_left_inverse(T, *_se3_coefficients(T, coefficients), coefficients.D(w.dot(w)))


def se3_right_jacobian_inverse(T: t.Twist, coefficients=lc.FLOATING) -> t.Mat6:
    """The inverse of the right Jacobian of SE(3) (finite for ‖ω‖ < 2π).

    J_r(T)⁻¹ = J_l(−T)⁻¹."""
    w, _ = split(T)
    return se3_left_inverse(-T, *_se3_coefficients(T, coefficients), coefficients.D(w.dot(w)))


# --- compose and act -----------------------------------------------------------------------------

def compose_jacobians(H1: t.SE3, H2: t.SE3) -> tuple[t.Mat6, t.Mat6]:
    """Right Jacobians of H1 H2 with respect to H1 and H2.

    H1 exp(δ̃) H2 = H1 H2 exp((Ad_{H2⁻¹} δ)~) and H1 H2 exp(δ̃).

    Ad_{H2⁻¹} in closed form, [[Rᵀ, 0], [−Rᵀp̃, Rᵀ]]: for a rotation (−Rᵀp)~ Rᵀ = −Rᵀ p̃, 27
    operations where the Adjoint of the block inverse takes 45. The claim ``jac:compose`` proves
    this matrix, not the route to it."""
    Rt, p = se3.rotation(H2).T, se3.translation(H2)
    J = sp.zeros(6, 6)
    J[:3, :3] = Rt
    J[3:, 3:] = Rt
    J[3:, :3] = -Rt * so3.hat(p)
    return J, sp.eye(6)


def act_jacobians(H: t.SE3, p: t.Vec3) -> tuple[t.Mat3x6, t.Mat3]:
    """Jacobians of H p with respect to H (right) and p.

    Of f(H, p) = R p + o: f(H exp(δ̃), p) = f + R(ω × p + v) = f + [−R p̃, R] δ; ∂f/∂p = R."""
    R = se3.rotation(H)
    return sp.Matrix.hstack(-R * so3.hat(p), R), R
