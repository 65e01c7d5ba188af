r"""The scalar coefficients of exp, log and their Jacobians, and how to evaluate them in floating point.

With θ = ‖ω‖ and x = θ² = ω·ω, Cayley–Hamilton for so(3) (ω̃³ = −θ² ω̃, claim ``exp:so3:cayley-hamilton``)
folds every power series in ω̃ onto I, ω̃, ω̃²; the coefficients are even functions of θ, i.e. functions
of x, with removable singularities at θ = 0:

===========  ======================================  ==================================================
name         closed form                              where
===========  ======================================  ==================================================
``S``        sin(θ/2) / (θ/2)                         half-angle sinc: A = S cos(θ/2), B = S²/2
``A``        sin θ / θ                                Rodrigues, exp(ω̃) = I + A ω̃ + B ω̃²
``B``        (1 − cos θ) / θ²                         Rodrigues; V = J_l = I + B ω̃ + C ω̃²
``C``        (θ − sin θ) / θ³                         V matrix of SE(3), SO(3) Jacobians
``D``        1/θ² − (1 + cos θ) / (2 θ sin θ)          J_l⁻¹ = V⁻¹ = I − ½ ω̃ + D ω̃²  (Jacobian inverse)
``E1``       2 dB/dx = (A − 2B)/θ²                   SE(3) Jacobian block Q (directional derivative of J_l)
``E2``       2 dC/dx = (B − 3C)/θ²                   SE(3) Jacobian block Q
``F``        asin(σ/2) / σ,  σ = 2 sin θ             log: ω = F(σ) · vee(R − Rᵀ), i.e. θ/(2 sin θ)
===========  ======================================  ==================================================

Floating point (the kernels). S, A, B and F do not cancel, and the kernels evaluate them branch-free
(the guarded angle below makes the closed form exact to rounding down to θ = 0; see
:func:`.so3_exp.exp_coefficients`, :func:`.so3_exp.log_parts`). C, D, E1 and E2 cancel, and are a
``Piecewise`` (:func:`value`): below a switch ``x < x_s`` its Taylor
polynomial in x, derived here from the closed form with ``sympy.series`` (never typed in), and above it a
closed form written to be accurate (the *main* form, given by the derivation that uses it). The number
of terms N is the smallest for which the truncation error at the switch is below half the unit roundoff
of double, relative to the value:

    2 |a_N| x_s^N  ≤  2⁻⁵⁴ |a_0|            (error bound of the alternating/geometric tail;
                                             claim ``series:truncation`` checks it exactly, with the
                                             ratio |a_{k+1}| x_s / |a_k| ≤ ½ for the next terms)

so the series branch is as accurate as a correctly rounded evaluation of the function, and the switch
is placed where the main form is accurate. Two switches are used:

* ``SMALL`` (x < 10⁻⁸, θ < 10⁻⁴; N = 2 terms, truncation ≤ 2e-18 relative): the main forms are
  accurate above it in the sense that matters, the error of the *term* they multiply: a coefficient
  whose closed form cancels (C, D, E1) has absolute error ≈ ε/θ² and multiplies a matrix of size θ²
  (ω̃², or (ω·v) ω̃), so the term is off by ≈ ε (one ulp of the output scale); and CasADi's derivative
  of it, off by ≈ ε/θ⁴ against terms of size θ³, by ≈ ε/θ ≤ 1e-12 there.
* ``WIDE`` (x < 4, θ < 2; N = 11 terms): C and E2 in the SE(3) Jacobian block Q multiply terms of size θ|v| only,
  where the cancellation of (θ − sin θ) would cost ≈ 2ε|v|/θ; their series is used up to θ = 2, where the
  closed form has lost less than a factor 10.

Guards. NumPy (np.select) and CasADi (if_else) evaluate *both* branches, so the main form must be finite
even where it is not selected, and CasADi's derivative of it too: every division is by a quantity
bounded away from 0 by ``Max(·, GUARD)`` and every square root is of ``Max(·, GUARD)`` (derivative
finite), never of something that can be 0. ``GUARD`` = 10⁻³⁶ is a normal number in float as well as
double and its square root (10⁻¹⁸) is far below any rounding of θ, so where a main form *is* selected
(x ≥ x_s ≫ GUARD) the guard changes nothing. Conditions compare squared norms (no square root) and put
the general formula in the default branch, so NaN input falls through to it and stays NaN.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy as sp

theta = sp.Symbol("theta", positive=True)
#: σ = ‖vee(R − Rᵀ)‖ = 2 sin θ, the variable of the log coefficient F.
sigma = sp.Symbol("sigma", positive=True)

#: The unit roundoff of IEEE double, 2⁻⁵³ (half an ulp of 1).
UNIT_ROUNDOFF = sp.Rational(1, 2**53)
#: Lower bound under every guarded division and square root (see the module docstring).
GUARD = sp.Rational(1, 10**36)
#: Switches in x = θ² (or σ² for F).
SMALL = sp.Rational(1, 10**8)
WIDE = sp.Integer(4)

_h = theta / 2


@dataclass(frozen=True)
class Coefficient:
    """A scalar coefficient: its closed form in ``var`` (θ or σ, even in it), and its switch in var²."""

    name: str
    closed: sp.Expr
    var: sp.Symbol
    switch: sp.Rational
    doc: str

    def __repr__(self) -> str:
        return f"Coefficient({self.name})"


def _coefficients() -> dict[str, Coefficient]:
    t = theta
    A = sp.sin(t) / t
    B = (1 - sp.cos(t)) / t**2
    C = (t - sp.sin(t)) / t**3
    cs = [
        Coefficient("S", sp.sin(_h) / _h, t, SMALL, "half-angle sinc sin(θ/2)/(θ/2)"),
        Coefficient("A", A, t, SMALL, "sin θ / θ"),
        Coefficient("B", B, t, SMALL, "(1 − cos θ)/θ²"),
        Coefficient("C", C, t, SMALL, "(θ − sin θ)/θ³"),
        Coefficient("C_wide", C, t, WIDE, "(θ − sin θ)/θ³, series up to θ = 2 (SE(3) Jacobian block)"),
        Coefficient("D", 1 / t**2 - (1 + sp.cos(t)) / (2 * t * sp.sin(t)), t, SMALL,
                    "1/θ² − (1 + cos θ)/(2θ sin θ), the Jacobian inverse coefficient"),
        # d/dx = d/dθ / (2θ): E1 = 2 dB/dx, E2 = 2 dC/dx (the chain rule of x = θ², kept unsimplified)
        Coefficient("E1", sp.diff(B, t) / t, t, SMALL, "2 dB/dx = (A − 2B)/θ²"),
        Coefficient("E2", sp.diff(C, t) / t, t, WIDE, "2 dC/dx = (B − 3C)/θ²"),
        Coefficient("F", sp.asin(sigma / 2) / sigma, sigma, SMALL,
                    "asin(σ/2)/σ = θ/(2 sin θ) with σ = 2 sin θ (log)"),
    ]
    return {c.name: c for c in cs}


COEFFICIENTS = _coefficients()


def taylor(name: str, n: int) -> tuple[sp.Rational, ...]:
    """The first ``n`` Taylor coefficients a_0 … a_{n−1} of coefficient ``name`` in powers of
    x = var², from ``sympy.series`` of the closed form (odd powers are checked to vanish).

    One series serves every request up to a block of terms (10, 20, 40, …): :func:`n_terms` and the
    claims ask for 1, 2, … terms, and a longer series has the same leading coefficients."""
    block = 10
    while block < n:
        block *= 2
    return _taylor(name, block)[:n]


@functools.lru_cache(maxsize=None)
def _taylor(name: str, n: int) -> tuple[sp.Rational, ...]:
    c = COEFFICIENTS[name]
    s = sp.series(c.closed, c.var, 0, 2 * n).removeO()
    p = sp.Poly(s, c.var)
    coeffs = []
    for k in range(2 * n):
        a = p.coeff_monomial(c.var**k)
        if k % 2:
            if a != 0:
                raise ValueError(f"coefficient {name} is not even in {c.var}")
        else:
            coeffs.append(sp.Rational(a))
    return tuple(coeffs)


def truncation_bound(name: str, n: int) -> sp.Rational:
    """2 |a_N| x_s^N: a bound on the error of the N-term polynomial for x < x_s (module docstring)."""
    a = taylor(name, n + 1)
    return 2 * abs(a[n]) * COEFFICIENTS[name].switch ** n


@functools.lru_cache(maxsize=None)
def n_terms(name: str) -> int:
    """The fewest terms whose truncation error at the switch is ≤ 2⁻⁵⁴ |a_0|."""
    a0 = abs(taylor(name, 1)[0])
    for n in range(1, 40):
        if truncation_bound(name, n) <= UNIT_ROUNDOFF / 2 * a0:
            return n
    raise ValueError(f"coefficient {name}: no series below 40 terms")  # pragma: no cover


def polynomial(name: str, x: sp.Expr) -> sp.Expr:
    """The truncated series in Horner form, a_0 + x (a_1 + x (a_2 + …)): N−1 multiplications."""
    a = taylor(name, n_terms(name))
    p = a[-1]
    for ak in reversed(a[:-1]):
        p = ak + x * p
    return p


def small(name: str, x: sp.Expr):
    """The condition under which coefficient ``name`` takes its series branch: x < x_s."""
    return sp.StrictLessThan(x, COEFFICIENTS[name].switch)


def value(name: str, x: sp.Expr, main: sp.Expr) -> sp.Expr:
    """The coefficient for floating point: its series for x < x_s, else ``main`` (a closed form
    written by the caller to be accurate and guarded)."""
    return sp.Piecewise((polynomial(name, x), small(name, x)), (main, True))


def guarded(x: sp.Expr) -> sp.Expr:
    """Max(x, GUARD): a divisor or square-root argument that is never 0 in either branch. Every
    backend prints Max so that a NaN x stays NaN (a compare-and-select whose default is x, NumPy's
    ``maximum``), never as C's or CasADi's ``fmax``, which return GUARD for a NaN x."""
    return sp.Max(x, GUARD)


# Main (closed) forms of the coefficients in terms of an angle expression, as the kernels use them.
# They equal the closed forms above (claim ``series:main-forms``), but are written so as to be
# accurate in floating point: the half angle avoids the cancellation of 1 − cos θ, and D uses tan(θ/2)
# because 1 + cos θ and sin θ both vanish at θ = π where D itself is finite (1/π²).

def main_S(th: sp.Expr) -> sp.Expr:
    h = th / 2
    return sp.sin(h) / h


def main_D(th: sp.Expr, x: sp.Expr) -> sp.Expr:
    """D = (1 − (θ/2) cot(θ/2)) / θ² with x = θ² (guarded by the caller)."""
    h = th / 2
    return (1 - h / sp.tan(h)) / x


__all__ = ["theta", "sigma", "UNIT_ROUNDOFF", "GUARD", "SMALL", "WIDE", "Coefficient", "COEFFICIENTS",
           "taylor", "truncation_bound", "n_terms", "polynomial", "small", "value", "guarded",
           "main_S", "main_D"]
