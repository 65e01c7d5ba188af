r"""Exponential and logarithm of SO(3): Rodrigues' formula and its inverse on ‖ω‖ ≤ π.

exp. The series exp(ω̃) = Σ ω̃ᵏ/k! folds, with ω̃³ = −θ² ω̃ (Cayley–Hamilton, θ = ‖ω‖), onto

    exp(ω̃) = I + A ω̃ + B ω̃²,   A = Σ (−θ²)ᵏ/(2k+1)! = sin θ/θ,   B = Σ (−θ²)ᵏ/(2k+2)! = (1 − cos θ)/θ²

(Rodrigues; claims ``exp:so3:cayley-hamilton``, ``exp:so3:rodrigues``: the closed form solves
dR/ds = ω̃ R, R(0) = I, whose unique solution is exp(s ω̃)). With ω̃² = ω ωᵀ − θ² I it is
R = (1 − Bθ²) I + A ω̃ + B ω ωᵀ, which is how it is evaluated (products B ωᵢ ωⱼ shared).
Domain: θ² = ω·ω must be finite, ‖ω‖ < 1.3e154 in double (1.8e19 in float); beyond, every entry is
NaN, never a finite wrong rotation (an angle that large has no digits left modulo 2π anyway). The
same holds for se3_exp and the Jacobians, which share these coefficients.

log. For R = exp(θ n̂), 0 ≤ θ ≤ π, ‖n‖ = 1 (claim ``log:so3:inverse``):

    s = vee(R − Rᵀ) = 2 sin θ n,   c = tr R − 1 = 2 cos θ,   θ = atan2(‖s‖, c),

and three regimes, chosen per kernel by exact comparisons:

* c ≥ 0 (θ ≤ π/2): ω = F s with F = θ/‖s‖ = θ/(2 sin θ) = atan2(‖s‖, c)/‖s‖ (guarded ‖s‖), its
  series P(‖s‖²/c²)/c below θ = 0.1 (:mod:`.lie_coefficients`, for exact derivatives at s = 0). The error is
  ≈ ε θ/sin θ ≤ ε π/2.
* c < 0 (θ > π/2, up to and at π): the skew part vanishes as θ → π and loses the axis, so the axis
  comes from the symmetric part, R + Rᵀ − c I = 2(1 − cos θ) n nᵀ: its column u with the largest
  diagonal (the largest R_kk, where n_k² ≥ 1/3) is 2(1 − cos θ) n_k n, so n = ± u/‖u‖ with the sign of
  u·s (= 4(1 − cos θ) sin θ n_k). At θ = π exactly s = 0 and either sign is a logarithm.
  1 − cos θ ≥ 1 here, so nothing is ill-conditioned: the error is a few ε.

θ = atan2(‖s‖, c) rather than acos((tr R − 1)/2): acos loses half the digits near θ = π (and near 0),
atan2 of the two well-determined quantities does not. Branches, not a branch-free formula: the
skew-part formula is singular at π and the symmetric-part formula at 0, so no single formula covers
[0, π]; the branches are exact comparisons (c < 0, R_kk ≥ R_jj, s_k < 0) and every branch is finite
for every finite input (divisors and square roots guarded, :func:`.lie_coefficients.guarded`).
"""
from __future__ import annotations

import sympy as sp

from . import lie_coefficients as lc
from .so3 import hat
from . import types as t

Matrix = sp.Matrix


def quadratic(w: Matrix, b, c, x=None) -> Matrix:
    """I + b w̃ + c w̃², expanded with w̃² = w wᵀ − x I (x = w·w) so that the products c wᵢ wⱼ are
    shared between the entries (i, j) and (j, i). The common shape of exp, V and every Jacobian."""
    if x is None:
        x = w.dot(w)
    W = hat(w)
    d = 1 - c * x
    return sp.Matrix(3, 3, lambda i, j: (d if i == j else 0) + b * W[i, j] + c * w[i] * w[j])


def rodrigues(w: Matrix, A, B, x=None) -> Matrix:
    """exp(w̃) = I + A w̃ + B w̃² for given coefficients A = sin θ/θ, B = (1 − cos θ)/θ²
    (eq. 4.6's rotation block integrated: Rodrigues via Cayley–Hamilton)."""
    return quadratic(w, A, B, x)


def exp(w: t.Angular, coefficients=lc.FLOATING) -> t.SO3:
    """R = exp(w̃) = I + (sin θ/θ) w̃ + ((1 − cos θ)/θ²) w̃², with A, B of ``coefficients`` at x = w·w.

    Defined for ‖w‖ < 1.3e154 (θ² finite; NaN beyond). The kernels' A, B are their series below
    θ = 0.2 and the half-angle forms above (:class:`.lie_coefficients.Floating`)."""
    x = w.dot(w)
    return rodrigues(w, coefficients.A(x), coefficients.B(x), x)


def skew_part(R: Matrix) -> Matrix:
    """s = vee(R − Rᵀ) = 2 sin θ n for R = exp(θ n̂)."""
    return sp.Matrix([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])


def cos_part(R: Matrix) -> sp.Expr:
    """c = tr R − 1 = 2 cos θ."""
    return R[0, 0] + R[1, 1] + R[2, 2] - 1


def symmetric_part(R: Matrix) -> Matrix:
    """M = R + Rᵀ − c I = 2(1 − cos θ) n nᵀ (diagonal 2R_kk − c)."""
    c = cos_part(R)
    return sp.Matrix(3, 3, lambda i, j: (2 * R[i, i] - c) if i == j else R[i, j] + R[j, i])


def log_near_pi(th, c, u: Matrix, d, sign, guard=lambda e: e) -> Matrix:
    """θ sign(s_k) u/‖u‖ with u = M[:, k], d = M_kk: ‖u‖² = 4(1 − cos θ)² n_k² = (2 − c) M_kk (one
    product instead of three squares), and sign(n_k) = sign(s_k) for 0 < θ < π (at θ = π, s = 0 and
    either sign is a logarithm)."""
    return (sign * th / sp.sqrt(guard((2 - c) * d))) * u


def log_parts(R: Matrix, coefficients=lc.FLOATING):
    """(ω, θ, 2 sin θ) with exp(ω̃) = R, ‖ω‖ = θ ∈ [0, π] (module docstring); θ and 2 sin θ (as
    computed here, differentiable at π) are returned for the SE(3) log.

    F = θ/‖s‖ is ``coefficients.F(‖s‖², c)``: for the kernels atan2(σ, c)/σ with σ = √max(‖s‖², GUARD)
    (no cancellation in the value), and its series below θ = 0.1 so that its derivatives are exact
    too (:class:`.lie_coefficients.Floating`). For c < 0 the
    column k of M with the largest diagonal (largest R_kk, where n_k² ≥ 1/3) is used: u, M_kk and the
    sign of s_k are selected by one 3-way choice each, so the formula is evaluated once."""
    s, c, M = skew_part(R), cos_part(R), symmetric_part(R)
    y = s.dot(s)
    k0 = sp.And(R[0, 0] >= R[1, 1], R[0, 0] >= R[2, 2])
    k1 = R[1, 1] >= R[2, 2]

    def pick(e0, e1, e2):
        return sp.Piecewise((e0, k0), (e1, k1), (e2, True))

    u = sp.Matrix([pick(M[i, 0], M[i, 1], M[i, 2]) for i in range(3)])
    d = pick(M[0, 0], M[1, 1], M[2, 2])
    # sign(s_k) of the chosen k, s_k < 0 written R_ij < R_ji (s_k = R_ij − R_ji): exactly the same
    # test in floating point, and a comparison of two entries rather than of a difference that
    # SymPy would canonicalise to −s_k > 0 (CSE would then compute both s_k and −s_k); one 2-way
    # choice per k inside the 3-way one, so no conjunction of conditions is formed. Conditions are
    # on the inputs only (a comparison of a Piecewise would become an ITE that the printers need not
    # support).
    neg = [R[2, 1] < R[1, 2], R[0, 2] < R[2, 0], R[1, 0] < R[0, 1]]
    sign = pick(*(sp.Piecewise((-1, ng), (1, True)) for ng in neg))
    near_pi = c < 0
    # 2 sin θ = ‖s‖, and near π also sign(s_k) s·u/‖u‖: linear in s, so that θ = atan2(2 sin θ, c)
    # is differentiable at θ = π itself (‖s‖ is not, at s = 0): CasADi's derivative there is the
    # limit from θ < π about the axis sign(n_k) n, the one the kernel returns (claim log:so3:inverse)
    inv_u = log_near_pi(1, c, sp.Matrix([1]), d, 1, lc.guarded)[0]             # 1/‖u‖
    sig = sp.Piecewise((sign * s.dot(u) * inv_u, near_pi), (sp.sqrt(lc.guarded(y)), True))
    th = sp.atan2(sig, c)                                                       # atan2(2 sin θ, 2 cos θ)
    F = coefficients.F(y, c, th)  # used for c ≥ 0, where sig = √max(y, GUARD): θ computed once
    # both branches are a scalar times a vector, θ sign(s_k)/‖u‖ · u near π and F · s otherwise:
    # the choice is made on the scalar and on the vector, and the three products are shared
    g = sp.Piecewise((th * sign * inv_u, near_pi), (F, True))
    x = [sp.Piecewise((u[i], near_pi), (s[i], True)) for i in range(3)]
    w = sp.Matrix([g * x[i] for i in range(3)])
    return w, th, sig


def log(R: t.SO3, coefficients=lc.FLOATING) -> t.Angular:
    """w with exp(w̃) = R and ‖w‖ ≤ π, accurate up to and at θ = π.

    ω = log(R)∨ (module docstring)."""
    return log_parts(R, coefficients)[0]
