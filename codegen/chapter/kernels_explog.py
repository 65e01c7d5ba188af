"""Exponential, logarithm, small adjoint and Jacobians of SO(3) and SE(3) (DESIGN, second table).

Registered like :mod:`.kernels`: each kernel is its derivation function as it is (signature and
summary there). Tangent vectors in (ω, v) order; right Jacobians in the Pinocchio/manif convention
F(H exp(δ̃)) = F(H) exp((J δ)~). The math, its floating-point treatment (branches, series, guards)
and the error bounds are in :mod:`screwgen.derivations.lie_coefficients`, :mod:`.so3_exp`,
:mod:`.se3_exp` and :mod:`.jacobians`; the claims are in :mod:`screwgen.derivations.claims.explog`.
"""
from __future__ import annotations

from screwgen.derivations import jacobians, se3_exp as se3_exp_module, so3_exp as so3_exp_module

from ..model.registry import kernel

_SERIES = ("series:limits", "series:truncation", "series:main-forms")

so3_exp = kernel("so3_exp", outputs=("R",),
                 equation="Rodrigues (exp of eq. 4.6's rotation block, Cayley–Hamilton)",
                 claims=("exp:so3:cayley-hamilton", "exp:so3:rodrigues", "series:main-forms"))(
    so3_exp_module.exp)
so3_log = kernel("so3_log", outputs=("w",),
                 equation="log of Rodrigues, ‖w‖ ≤ π (atan2; axis from R + Rᵀ near π)",
                 claims=("log:so3:inverse", "exp:so3:rodrigues", "series:main-forms", "log:atan2:quadrants"))(
    so3_exp_module.log)
se3_exp = kernel("se3_exp", outputs=("H",), equation="exp of eq. 4.6: [[exp(ω̃), V v], [0, 1]]",
                 claims=("exp:se3:closed-form", "exp:so3:rodrigues") + _SERIES)(se3_exp_module.exp)
se3_log = kernel("se3_log", outputs=("T",), equation="log of eq. 4.6: (log R, V⁻¹ p), ‖ω‖ ≤ π",
                 claims=("log:se3:inverse", "log:so3:inverse", "log:atan2:quadrants") + _SERIES)(se3_exp_module.log)
se3_ad = kernel("se3_ad", outputs=("ad",), equation="ad_T = [[ω̃, 0], [ṽ, ω̃]] (derivative of eq. 4.8)",
                claims=("ad:se3",))(se3_exp_module.ad)

so3_left_jacobian = kernel("so3_left_jacobian", outputs=("J",), equation="J_l(w) = I + B w̃ + C w̃²",
                           claims=("jac:so3:right-definition", "jac:so3:left-right") + _SERIES)(
    jacobians.so3_left_jacobian)
so3_right_jacobian = kernel("so3_right_jacobian", outputs=("J",), equation="J_r(w) = I − B w̃ + C w̃²",
                            claims=("jac:so3:right-definition",) + _SERIES)(jacobians.so3_right_jacobian)
so3_left_jacobian_inverse = kernel("so3_left_jacobian_inverse", outputs=("J_inv",),
                                   equation="J_l(w)⁻¹ = I − ½ w̃ + D w̃²",
                                   claims=("jac:so3:inverse", "jac:so3:left-right") + _SERIES)(
    jacobians.so3_left_jacobian_inverse)
so3_right_jacobian_inverse = kernel("so3_right_jacobian_inverse", outputs=("J_inv",),
                                    equation="J_r(w)⁻¹ = I + ½ w̃ + D w̃²",
                                    claims=("jac:so3:inverse",) + _SERIES)(
    jacobians.so3_right_jacobian_inverse)
se3_left_jacobian = kernel("se3_left_jacobian", outputs=("J",),
                           equation="J_l(T) = [[J_l(ω), 0], [Q, J_l(ω)]]",
                           claims=("jac:se3:right-definition", "jac:se3:left-right") + _SERIES)(
    jacobians.se3_left_jacobian)
se3_right_jacobian = kernel("se3_right_jacobian", outputs=("J",), equation="J_r(T) = J_l(−T)",
                            claims=("jac:se3:right-definition",) + _SERIES)(jacobians.se3_right_jacobian)
se3_left_jacobian_inverse = kernel("se3_left_jacobian_inverse", outputs=("J_inv",),
                                   equation="J_l(T)⁻¹ = [[J⁻¹, 0], [−J⁻¹QJ⁻¹, J⁻¹]]",
                                   claims=("jac:se3:inverse", "jac:so3:inverse") + _SERIES)(
    jacobians.se3_left_jacobian_inverse)
se3_right_jacobian_inverse = kernel("se3_right_jacobian_inverse", outputs=("J_inv",),
                                    equation="J_r(T)⁻¹ = J_l(−T)⁻¹",
                                    claims=("jac:se3:inverse", "jac:so3:inverse") + _SERIES)(
    jacobians.se3_right_jacobian_inverse)
se3_compose_jacobians = kernel("se3_compose_jacobians", outputs=("J_H1", "J_H2"),
                               equation="eq:4.5 differentiated: Ad_{H2⁻¹}, I",
                               claims=("jac:compose",))(jacobians.compose_jacobians)
se3_act_jacobians = kernel("se3_act_jacobians", outputs=("J_H", "J_p"),
                           equation="eq:4.4 differentiated: [−R p̃, R], R",
                           claims=("jac:act",))(jacobians.act_jacobians)
