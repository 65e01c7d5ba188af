r"""The scalar coefficients of exp, log and their Jacobians, and how to evaluate them in floating point.

With θ = ‖ω‖ and x = θ² = ω·ω, Cayley–Hamilton for so(3) (ω̃³ = −θ² ω̃, claim ``exp:so3:cayley-hamilton``)
folds every power series in ω̃ onto I, ω̃, ω̃²; the coefficients are even functions of θ, i.e. functions
of x, with removable singularities at θ = 0:

===========  ======================================  ==================================================
name         closed form                              where
===========  ======================================  ==================================================
``A``        sin θ / θ                                Rodrigues, exp(ω̃) = I + A ω̃ + B ω̃²
``B``        (1 − cos θ) / θ²                         Rodrigues; V = J_l = I + B ω̃ + C ω̃²
``C``        (θ − sin θ) / θ³                         V matrix of SE(3), SO(3) Jacobians
``D``        1/θ² − (1 + cos θ) / (2 θ sin θ)          J_l⁻¹ = V⁻¹ = I − ½ ω̃ + D ω̃²  (Jacobian inverse)
``E1``       2 dB/dx = (A − 2B)/θ²                   SE(3) Jacobian block Q (directional derivative of J_l)
``E2``       2 dC/dx = (B − 3C)/θ²                   SE(3) Jacobian block Q
``P``        atan(t) / t,  t² = u = tan²θ             log: θ/‖s‖ = F(y, c) = P(y/c²)/c, y = ‖s‖², c = 2cos θ
===========  ======================================  ==================================================

Floating point (the kernels). Every coefficient is one :func:`floating` Piecewise: below a switch
``x < x_s`` its Taylor polynomial in x, derived here from the closed form with ``sympy.series`` (never
typed in), and above it a closed form written to be accurate (the *main* forms below: half angles,
no 1 − cos θ). The number of terms N is the smallest for which the truncation error at the switch is
below half the unit roundoff of double, relative to the value:

    2 |a_N| x_s^N  ≤  2⁻⁵⁴ |a_0|            (error bound of the alternating/geometric tail;
                                             claim ``series:truncation`` checks it exactly, with the
                                             ratio |a_{k+1}| x_s / |a_k| ≤ ½ for the next terms)

so the series branch is as accurate as a correctly rounded evaluation, and so are its first and
second derivatives (a polynomial differentiates exactly; the series is in x itself, not in a guarded
x, so that CasADi's derivatives at θ = 0 are the series'). The switch is where the main forms'
*derivatives* are accurate: automatic differentiation of a closed form that cancels like 1/θᵖ loses
≈ ε/θ^(p+4) in its second derivative, so A, B (p = 0) and C, D, E1 (p = 2) switch at

* ``NEAR`` (x < 1/25, θ < 0.2; N = 6 terms): second derivatives of the main forms within ≈ 1e-12
  above it (tests/test_derivatives.py checks CasADi's Jacobians and Hessians against a
  high-precision reference at θ = 0 … π − 10⁻⁶);
* ``WIDE`` (x < 4, θ < 2; N = 11 terms): C and E2 in the SE(3) Jacobian block Q multiply terms of
  size θ|v| only, where the cancellation of (θ − sin θ) would cost ≈ 2ε|v|/θ in the value itself;
* ``ATAN`` (u = tan²θ < 1/100, θ < 0.1; N = 8 terms) for the log's θ/‖s‖ = atan2(√y, c)/√y, whose
  derivatives cancel at s = 0 in the same way.

Guards. NumPy (np.select) and CasADi (if_else) evaluate *both* branches, so the main form must be finite
even where it is not selected, and CasADi's derivative of it too: every division is by a quantity
bounded away from 0 by ``Max(·, GUARD)`` and every square root is of ``Max(·, GUARD)`` (derivative
finite), never of something that can be 0. ``GUARD`` = 10⁻³⁶ is a normal number in float as well as
double and its square root (10⁻¹⁸) is far below any rounding of θ, so where a main form *is* selected
(x ≥ x_s ≫ GUARD) the guard changes nothing. Max is printed as a compare-and-select that keeps a NaN
(never C's fmax); conditions compare squared norms (no square root) and put the general formula in
the default branch, so NaN input falls through to it and stays NaN.

Kernel functions take their coefficients as a parameter (:class:`Floating`, the default, for the
kernels; :class:`Closed` for references; :class:`Given` for the proofs, which assemble the very
kernel functions with the closed forms of their own parameterisation).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy as sp

theta = sp.Symbol("theta", positive=True)
#: t = tan θ = ‖s‖/c, the variable of the log coefficient P.
tangent = sp.Symbol("t", positive=True)

#: The unit roundoff of IEEE double, 2⁻⁵³ (half an ulp of 1).
UNIT_ROUNDOFF = sp.Rational(1, 2**53)
#: Lower bound under every guarded division and square root (see the module docstring).
GUARD = sp.Rational(1, 10**36)
#: Switches in x = θ² (or u = tan²θ for P).
NEAR = sp.Rational(1, 25)
WIDE = sp.Integer(4)
ATAN = sp.Rational(1, 100)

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
        Coefficient("A", A, t, NEAR, "sin θ / θ"),
        Coefficient("B", B, t, NEAR, "(1 − cos θ)/θ²"),
        Coefficient("C", C, t, NEAR, "(θ − sin θ)/θ³"),
        Coefficient("C_wide", C, t, WIDE, "(θ − sin θ)/θ³, series up to θ = 2 (SE(3) Jacobian block)"),
        Coefficient("D", 1 / t**2 - (1 + sp.cos(t)) / (2 * t * sp.sin(t)), t, NEAR,
                    "1/θ² − (1 + cos θ)/(2θ sin θ), the Jacobian inverse coefficient"),
        # d/dx = d/dθ / (2θ): E1 = 2 dB/dx, E2 = 2 dC/dx (the chain rule of x = θ², kept unsimplified)
        Coefficient("E1", sp.diff(B, t) / t, t, NEAR, "2 dB/dx = (A − 2B)/θ²"),
        Coefficient("E2", sp.diff(C, t) / t, t, WIDE, "2 dC/dx = (B − 3C)/θ²"),
        Coefficient("P", sp.atan(tangent) / tangent, tangent, ATAN,
                    "atan(t)/t with t² = u = tan²θ (log: θ/‖s‖ = P(‖s‖²/c²)/c for c > 0)"),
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


def floating(name: str, x: sp.Expr, main: sp.Expr, near=None) -> sp.Expr:
    """The one guarded coefficient form: its series (in x itself, not in a guarded x, so that
    derivatives at x = 0 are the series') for x < x_s, else ``main``, a closed form written by the
    caller to be accurate (and guarded where it divides). ``near``: a condition on the inputs that
    implies x < x_s, where x itself is not one (a condition on a Piecewise cannot be printed)."""
    return sp.Piecewise((polynomial(name, x), small(name, x) if near is None else near), (main, True))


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


# --- coefficient providers: what a kernel function is assembled with ------------------------------

class Floating:
    """The kernels' coefficients (the default of every kernel function): each a :func:`floating`
    Piecewise, its series below the switch and an accurate, guarded main form above. ``x`` = θ²;
    the log's ``F(y, c)`` = θ/‖s‖ with y = ‖s‖² = 4 sin²θ, c = 2 cos θ (used for c ≥ 0)."""

    def _main(self, x):
        xg = guarded(x)
        th = sp.sqrt(xg)
        S = main_S(th)
        A = S * sp.cos(th / 2)
        B = S**2 / 2
        return xg, th, A, B

    def A(self, x):
        return floating("A", x, self._main(x)[2])

    def B(self, x):
        return floating("B", x, self._main(x)[3])

    def _C_main(self, x):
        xg, _, A, _ = self._main(x)
        return (1 - A) / xg

    def C(self, x):
        return floating("C", x, self._C_main(x))

    def C_wide(self, x):
        return floating("C_wide", x, self._C_main(x))

    def D(self, x, th=None, cot_half=None, near=None):
        """D at x = θ²; ``th`` = θ if at hand, ``cot_half`` = cot(θ/2) if at hand (then no tan),
        ``near`` as for :func:`floating`."""
        xg = guarded(x)
        th = sp.sqrt(xg) if th is None else th
        main = main_D(th, xg) if cot_half is None else (1 - th / 2 * cot_half) / xg
        return floating("D", x, main, near)

    def E1(self, x):
        xg, _, A, B = self._main(x)
        return floating("E1", x, (A - 2 * B) / xg)

    def E2(self, x):
        xg, _, _, B = self._main(x)
        return floating("E2", x, (B - 3 * self._C_main(x)) / xg)

    def F(self, y, c, th=None):
        """θ/‖s‖ = atan2(√y, c)/√y (``th``: that θ, if the caller has it, so that it is computed
        once); below y < c²/100 (θ < 0.1, c > 0) its series P(y/c²)/c, so that its derivatives at
        s = 0 are exact (atan2(√y, c)/√y cancels in them)."""
        sig = sp.sqrt(guarded(y))
        # where the series is selected tan²θ < 1/100, so c = 2 cos θ > 1.99: Max(c, 1) changes
        # nothing there and keeps the unselected side finite (for c ≤ 0 as well)
        ci = 1 / sp.Max(c, 1)
        series = polynomial("P", y * ci**2) * ci
        main = (sp.atan2(sig, c) if th is None else th) / sig
        return sp.Piecewise((series, sp.StrictLessThan(y, ATAN * c**2)), (main, True))


class Closed:
    """The coefficients' closed forms in θ = √x (no series, no guard): the reference that accuracy
    checks and high-precision evaluations use."""

    def A(self, x):
        return COEFFICIENTS["A"].closed.subs(theta, sp.sqrt(x))

    def B(self, x):
        return COEFFICIENTS["B"].closed.subs(theta, sp.sqrt(x))

    def C(self, x):
        return COEFFICIENTS["C"].closed.subs(theta, sp.sqrt(x))

    C_wide = C

    def D(self, x, th=None, cot_half=None, near=None):
        return COEFFICIENTS["D"].closed.subs(theta, sp.sqrt(x) if th is None else th)

    def E1(self, x):
        return COEFFICIENTS["E1"].closed.subs(theta, sp.sqrt(x))

    def E2(self, x):
        return COEFFICIENTS["E2"].closed.subs(theta, sp.sqrt(x))

    def F(self, y, c, th=None):
        return sp.atan2(sp.sqrt(y), c) / sp.sqrt(y)


class Given:
    """Coefficients given as expressions (``Given(A=a, B=b)``), whatever their argument: the
    claims assemble a kernel function with symbols or closed forms of their own parameterisation."""

    def __init__(self, **values):
        self.values = values

    def __getattr__(self, name):
        values = self.__dict__.get("values", {})
        if name not in values:
            raise AttributeError(f"coefficient {name} not given")
        return lambda *args, **kwargs: values[name]

    C_wide = property(lambda self: self.__getattr__("C_wide") if "C_wide" in self.values
                      else self.__getattr__("C"))


#: The kernels' default.
FLOATING = Floating()
CLOSED = Closed()


__all__ = ["theta", "tangent", "UNIT_ROUNDOFF", "GUARD", "NEAR", "WIDE", "ATAN", "Coefficient",
           "COEFFICIENTS", "taylor", "truncation_bound", "n_terms", "polynomial", "small", "floating",
           "guarded", "main_S", "main_D", "Floating", "Closed", "Given", "FLOATING", "CLOSED"]
