r"""Exponential and logarithm of SE(3), and the small adjoint ad_T. Twist order T = (ω, v) (Prop. 5).

exp. T̃ = [[ω̃, v], [0, 0]] (eq. 4.6) has T̃ᵏ = [[ω̃ᵏ, ω̃ᵏ⁻¹ v], [0, 0]], so the series of the matrix
exponential gives

    exp(T̃) = [[exp(ω̃), V v], [0, 1]],   V = Σ ω̃ᵏ/(k+1)! = I + B ω̃ + C ω̃²,
    B = (1 − cos θ)/θ²,  C = (θ − sin θ)/θ³      (Cayley–Hamilton again; claim ``exp:se3:closed-form``
                                                  proves it solves d/ds exp(sT̃) = T̃ exp(sT̃))

V is also the left Jacobian of SO(3). It is evaluated as V v = v + ω × (B v + C ω × v) (27 products
fewer than forming V). A and B come from the half-angle sinc (no cancellation)
and C = (1 − A)/θ² from A = sin θ/θ: the subtraction cancels, its absolute error ≈ ε/θ² multiplies
ω × (ω × v), of size θ²‖v‖, so the term is off by ≈ ε‖v‖; below θ = 0.2 A, B and C are their
series (:mod:`.lie_coefficients`: exact values, and exact derivatives for CasADi).

log. ω = log(R) (:func:`.so3_exp.log_parts`, accurate up to and at θ = π), then v = V⁻¹ p with

    V⁻¹ = I − ½ ω̃ + D ω̃²,   D = 1/θ² − (1 + cos θ)/(2θ sin θ) = (1 − (θ/2) cot(θ/2))/θ²

(claim ``jac:so3:inverse``: V V⁻¹ = I). D is evaluated from tan(θ/2): both 1 + cos θ and sin θ vanish
at θ = π, where D = 1/π² is finite, and θ itself is accurate there (atan2); near 0 D cancels like C
and takes its series below θ = 0.2. v = p + ω × (D ω × p − ½ p).
"""
from __future__ import annotations

import sympy as sp

from . import lie_coefficients as lc
from . import se3, so3, so3_exp
from . import types as t

Matrix = sp.Matrix


def split(T: Matrix):
    """(ω, v) of a twist T = (ω, v)."""
    return T[:3, 0], T[3:, 0]


def V_times(w: Matrix, v: Matrix, B, C) -> Matrix:
    """V(ω) v = (I + B ω̃ + C ω̃²) v = v + ω × (B v + C ω × v)."""
    return v + w.cross(B * v + C * w.cross(v))


def exp_closed(T: Matrix, A, B, C) -> Matrix:
    """exp(T̃) = [[I + A ω̃ + B ω̃², V v], [0, 1]] for given coefficients (the structure the kernel and
    the proofs share)."""
    w, v = split(T)
    return se3.from_rp(so3_exp.rodrigues(w, A, B), V_times(w, v, B, C))


def exp(T: t.Twist, coefficients=lc.FLOATING) -> t.SE3:
    """H = exp(T̃) with T = (ω, v).

    exp(T̃) ∈ SE(3) for ‖ω‖ < 1.3e154 (θ² finite, as :func:`.so3_exp.exp`; NaN beyond), with the
    coefficients A, B, C of ``coefficients`` at x = ω·ω."""
    w, _ = split(T)
    x = w.dot(w)
    co = coefficients
    return exp_closed(T, co.A(x), co.B(x), co.C(x))


def V_inverse_times(w: Matrix, p: Matrix, D) -> Matrix:
    """V(ω)⁻¹ p = (I − ½ ω̃ + D ω̃²) p = p + ω × (D ω × p − ½ p)."""
    return p + w.cross(D * w.cross(p) - p / 2)


def log(H: t.SE3, coefficients=lc.FLOATING) -> t.Twist:
    """T = (ω, v) with exp(T̃) = H and ‖ω‖ ≤ π, accurate up to and at θ = π.

    D of ``coefficients`` at θ² (from the θ of the rotation's log, accurate at π)."""
    R, p = se3.rotation(H), se3.translation(H)
    w, th, sig = so3_exp.log_parts(R, coefficients)
    c = so3_exp.cos_part(R)
    # θ < 0.2 as a condition on the input: c = 2 cos θ > 1.961 (θ < 0.1979), inside D's series
    D = coefficients.D(th**2, th, cot_half(c, sig), near=c > NEAR_COS)
    return sp.Matrix.vstack(w, V_inverse_times(w, p, D))


#: c = tr R − 1 above which θ < 0.1979 < 0.2, within D's series switch (lie_coefficients.NEAR).
NEAR_COS = sp.Rational(1961, 1000)


def cot_half(c: sp.Expr, sig: sp.Expr) -> sp.Expr:
    """cot(θ/2) from c = 2 cos θ and sig = 2 sin θ as the log computes them, no libm call:
    (1 + cos θ)/sin θ = (2 + c)/sig for c ≥ 0, and sin θ/(1 − cos θ) = sig/(2 − c) for c < 0, each
    where numerator and denominator are well-determined (2 + c ≥ 2, sig ≥ 0.39 where D's closed
    form is used; 2 − c > 2, sig with absolute error ε, 0 at θ = π as it should be). Guarded for the
    side not selected."""
    return sp.Piecewise((sig / sp.Max(2 - c, 1), c < 0), ((2 + c) / lc.guarded(sig), True))


def ad(T: t.Twist) -> t.Mat6:
    """The small adjoint: ad_T X = [T̃, X̃]∨.

    ad_T = [[ω̃, 0], [ṽ, ω̃]], the derivative of Ad_{exp(sT̃)} at s = 0."""
    w, v = split(T)
    M = sp.zeros(6, 6)
    M[:3, :3] = so3.hat(w)
    M[3:, 3:] = so3.hat(w)
    M[3:, :3] = so3.hat(v)
    return M
