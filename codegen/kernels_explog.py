"""Exponential, logarithm, small adjoint and Jacobians of SO(3) and SE(3) (DESIGN, second table).

Tangent vectors in (ω, v) order; right Jacobians in the Pinocchio/manif convention
F(H exp(δ̃)) = F(H) exp((J δ)~). The math, its floating-point treatment (branches, series, guards)
and the error bounds are in :mod:`screwgen.derivations.lie_coefficients`, :mod:`.so3_exp`,
:mod:`.se3_exp` and :mod:`.jacobians`; the claims are in
:mod:`screwgen.derivations.claims.explog`.
"""
from __future__ import annotations

from screwgen.derivations import jacobians
from screwgen.derivations import se3_exp as se3_exp_module
from screwgen.derivations import so3_exp as so3_exp_module

from .registry import kernel
from .types import SE3, Mat3, Mat3x6, Mat6, Vec3, Vec6

_SERIES = ("series:limits", "series:truncation", "series:main-forms")


@kernel(outputs=("R",), equation="Rodrigues (exp of eq. 4.6's rotation block, Cayley–Hamilton)",
        claims=("exp:so3:cayley-hamilton", "exp:so3:rodrigues", "series:main-forms"))
def so3_exp(w: Vec3) -> Mat3:
    """R = exp(w̃) = I + (sin θ/θ) w̃ + ((1 − cos θ)/θ²) w̃², branch-free (half-angle sinc)."""
    return so3_exp_module.exp(w)


@kernel(outputs=("w",), equation="log of Rodrigues, ‖w‖ ≤ π (atan2; axis from R + Rᵀ near π)",
        claims=("log:so3:inverse", "exp:so3:rodrigues", "series:main-forms"))
def so3_log(R: Mat3) -> Vec3:
    """w with exp(w̃) = R and ‖w‖ ≤ π, accurate up to and at θ = π."""
    return so3_exp_module.log(R)


@kernel(outputs=("H",), equation="exp of eq. 4.6: [[exp(ω̃), V v], [0, 1]]",
        claims=("exp:se3:closed-form", "exp:so3:rodrigues") + _SERIES)
def se3_exp(T: Vec6) -> SE3:
    """H = exp(T̃) with T = (ω, v)."""
    return se3_exp_module.exp(T)


@kernel(outputs=("T",), equation="log of eq. 4.6: (log R, V⁻¹ p), ‖ω‖ ≤ π",
        claims=("log:se3:inverse", "log:so3:inverse", "jac:so3:inverse", "log:se3:screw") + _SERIES)
def se3_log(H: SE3) -> Vec6:
    """T = (ω, v) with exp(T̃) = H and ‖ω‖ ≤ π, accurate up to and at θ = π."""
    return se3_exp_module.log(H)


@kernel(outputs=("ad",), equation="ad_T = [[ω̃, 0], [ṽ, ω̃]] (derivative of eq. 4.8)",
        claims=("ad:se3",))
def se3_ad(T: Vec6) -> Mat6:
    """The small adjoint: ad_T X = [T̃, X̃]∨."""
    return se3_exp_module.ad(T)


@kernel(outputs=("J",), equation="J_l(w) = I + B w̃ + C w̃²",
        claims=("jac:so3:right-definition", "jac:so3:left-right") + _SERIES)
def so3_left_jacobian(w: Vec3) -> Mat3:
    """exp((w + δ)~) = exp((J_l δ)~) exp(w̃) to first order."""
    return jacobians.so3_left_jacobian(w)


@kernel(outputs=("J",), equation="J_r(w) = I − B w̃ + C w̃²",
        claims=("jac:so3:right-definition",) + _SERIES)
def so3_right_jacobian(w: Vec3) -> Mat3:
    """exp((w + δ)~) = exp(w̃) exp((J_r δ)~) to first order."""
    return jacobians.so3_right_jacobian(w)


@kernel(outputs=("J_inv",), equation="J_l(w)⁻¹ = I − ½ w̃ + D w̃²",
        claims=("jac:so3:inverse", "jac:so3:left-right") + _SERIES)
def so3_left_jacobian_inverse(w: Vec3) -> Mat3:
    """The inverse of the left Jacobian of SO(3) (finite for ‖w‖ < 2π)."""
    return jacobians.so3_left_jacobian_inverse(w)


@kernel(outputs=("J_inv",), equation="J_r(w)⁻¹ = I + ½ w̃ + D w̃²",
        claims=("jac:so3:inverse",) + _SERIES)
def so3_right_jacobian_inverse(w: Vec3) -> Mat3:
    """The inverse of the right Jacobian of SO(3) (finite for ‖w‖ < 2π)."""
    return jacobians.so3_right_jacobian_inverse(w)


@kernel(outputs=("J",), equation="J_l(T) = [[J_l(ω), 0], [Q, J_l(ω)]]",
        claims=("jac:se3:right-definition", "jac:se3:left-right") + _SERIES)
def se3_left_jacobian(T: Vec6) -> Mat6:
    """exp((T + δ)~) = exp((J_l δ)~) exp(T̃) to first order."""
    return jacobians.se3_left_jacobian(T)


@kernel(outputs=("J",), equation="J_r(T) = J_l(−T)",
        claims=("jac:se3:right-definition",) + _SERIES)
def se3_right_jacobian(T: Vec6) -> Mat6:
    """exp((T + δ)~) = exp(T̃) exp((J_r δ)~) to first order."""
    return jacobians.se3_right_jacobian(T)


@kernel(outputs=("J_inv",), equation="J_l(T)⁻¹ = [[J⁻¹, 0], [−J⁻¹QJ⁻¹, J⁻¹]]",
        claims=("jac:se3:inverse", "jac:so3:inverse") + _SERIES)
def se3_left_jacobian_inverse(T: Vec6) -> Mat6:
    """The inverse of the left Jacobian of SE(3) (finite for ‖ω‖ < 2π)."""
    return jacobians.se3_left_jacobian_inverse(T)


@kernel(outputs=("J_inv",), equation="J_r(T)⁻¹ = J_l(−T)⁻¹",
        claims=("jac:se3:inverse", "jac:so3:inverse") + _SERIES)
def se3_right_jacobian_inverse(T: Vec6) -> Mat6:
    """The inverse of the right Jacobian of SE(3) (finite for ‖ω‖ < 2π)."""
    return jacobians.se3_right_jacobian_inverse(T)


@kernel(outputs=("J_H1", "J_H2"), equation="eq:4.5 differentiated: Ad_{H2⁻¹}, I",
        claims=("jac:compose",))
def se3_compose_jacobians(H1: SE3, H2: SE3) -> tuple[Mat6, Mat6]:
    """Right Jacobians of H1 H2 with respect to H1 and H2."""
    return jacobians.compose_jacobians(H1, H2)


@kernel(outputs=("J_H", "J_p"), equation="eq:4.4 differentiated: [−R p̃, R], R",
        claims=("jac:act",))
def se3_act_jacobians(H: SE3, p: Vec3) -> tuple[Mat3x6, Mat3]:
    """Jacobians of H p with respect to H (right) and p."""
    return jacobians.act_jacobians(H, p)
