r"""Claims of the exponential, logarithm and Jacobians of SO(3) and SE(3).

Two parameterisations, both exact (decisive) and both free of square roots:

*Axis–angle* (exp and log claims): a rotation vector ω = θ n with a unit axis n (reduced modulo
n·n − 1), θ a free positive symbol, and c = cos θ, s = sin θ as symbols reduced modulo c² + s² − 1.
θ, cos θ and sin θ are algebraically independent apart from c² + s² = 1, so an identity between
functions of θ built from them holds iff it holds in Q(θ)[c, s, n]/(c² + s² − 1, n·n − 1): the
Gröbner remainder decides it. Half-angle identities use (sin θ/2, cos θ/2) symbols the same way.
The log claims take the logs as the kernels assemble them, one regime (one choice of every branch)
at a time, and compute the branch in the field of fractions of these symbols (:func:`_branch`).

*Generic ω, half-angle tangent* (Jacobian claims): ω = w a generic vector,
x = θ² = w·w, and τ = tan(θ/2)/θ a free symbol; then (t = θτ = tan(θ/2), the rational
parameterisation of the circle) sin θ = 2θτ/(1 + xτ²), cos θ = (1 − xτ²)/(1 + xτ²), and every
coefficient (A, B, C, D, their x-derivatives, E1, E2) becomes a rational function of x and τ alone
(:func:`_wt` substitutes, and checks that no odd power of θ is left): e.g. A = 2τ/(1 + xτ²),
B = 2τ²/(1 + xτ²), D = (2τ − 1)/(2xτ). An identity that holds as a rational function of the
independent symbols (w, τ) holds in particular at τ = tan(θ/2)/θ, for every ω ≠ 0: no constraint
is left. Both sides are multiplied by the same power of the coefficients' common denominator
:data:`DEN` (≠ 0), which makes them exact polynomials; they are built in a polynomial ring
(:func:`_at` substitutes the coefficients there, sparse exact arithmetic as in ``ck.prod``) and
compared exactly (:func:`_equal`): no Gröbner basis, no fraction to cancel, no expansion of SymPy
products. The quaternion and generic-matrix claims clear their denominators (|q|², det J) alike.

Derivatives are taken by the chain rule through x = θ² with the coefficient derivatives of the
closed forms (``sympy.diff``), so no square root is ever differentiated.
"""
from __future__ import annotations

import sympy as sp
from sympy.polys.fields import field
from sympy.polys.matrices import DomainMatrix

from .. import jacobians as jac
from .. import lie_coefficients as lc
from .. import parameterisations as pz
from .. import screw, se3, so3, so3_exp, twist
from .. import se3_exp
from . import checker as ck, claim
from .polynomials import Polynomials

Matrix = sp.Matrix

th = sp.Symbol("theta", positive=True)
c, s = sp.symbols("c s", real=True)
ch, sh = sp.symbols("c_h s_h", real=True)  # cos(θ/2), sin(θ/2)
n = pz.vector("n")
GENS = (c, s, *n)
CONSTRAINTS = (c**2 + s**2 - 1, n.dot(n) - 1)

# closed forms of the coefficients in θ, c, s (lie_coefficients' table, trigonometric functions replaced)
_TRIG = {sp.sin(th): s, sp.cos(th): c}


def _cs(e):
    return sp.sympify(e).subs(_TRIG)


A_ = _cs(lc.COEFFICIENTS["A"].closed)
B_ = _cs(lc.COEFFICIENTS["B"].closed)
C_ = _cs(lc.COEFFICIENTS["C"].closed)
D_ = _cs(lc.COEFFICIENTS["D"].closed)
# 2 d/dx = d/dθ / θ, taken on the closed forms, then sin, cos replaced
dA_ = _cs(sp.diff(lc.COEFFICIENTS["A"].closed, th) / (2 * th))
dB_ = _cs(sp.diff(lc.COEFFICIENTS["B"].closed, th) / (2 * th))
dC_ = _cs(sp.diff(lc.COEFFICIENTS["C"].closed, th) / (2 * th))
E1_ = _cs(lc.COEFFICIENTS["E1"].closed)
E2_ = _cs(lc.COEFFICIENTS["E2"].closed)


# --- generic ω = w, τ = tan(θ/2)/θ (module docstring) -------------------------------------------

tau = sp.Symbol("tau", positive=True)
W = pz.vector("w")
_X = sp.Symbol("x", positive=True)


def _wt(e):
    """A function of θ, c = cos θ, s = sin θ as a rational function of x = w·w and τ: sin θ and
    cos θ by the half-angle tangent t = θτ, then θ² = x (an odd power of θ left over is an error)."""
    q = 1 + th**2 * tau**2
    e = sp.cancel(sp.sympify(e).subs({s: 2 * th * tau / q, c: (1 - th**2 * tau**2) / q}))
    e = sp.factor(e.subs(th, sp.sqrt(_X)))
    if e.has(th) or any(isinstance(a, sp.Pow) and a.exp.is_Rational and not a.exp.is_Integer
                        for a in sp.preorder_traversal(e)):
        raise ValueError(f"not a function of θ²: {e}")
    return e.subs(_X, W.dot(W))


A_w, B_w, C_w, D_w = (_wt(e) for e in (A_, B_, C_, D_))
dA_w, dB_w, dC_w, E1_w, E2_w = (_wt(e) for e in (dA_, dB_, dC_, E1_, E2_))


#: The common denominator of the coefficients in (w, τ): Δ · coefficient is a polynomial.
DEN = sp.lcm([sp.denom(sp.together(e)) for e in (A_w, B_w, C_w, D_w, dA_w, dB_w, dC_w, E1_w, E2_w)])


_V, _D = pz.vector("v"), pz.vector("d", 6)
#: The polynomial ring of the Jacobian proofs: generic ω = w, τ, v, δ, common scale DEN.
_POLY = Polynomials(tuple(W) + (tau,) + tuple(_V) + tuple(_D), DEN)
_dm, _at, _scaled, _hat = _POLY.matrix, _POLY.at, _POLY.scaled, _POLY.hat
_equal = ck.require_equal_polynomials


def _zero(x, what, extra=(), gens=()):
    ck.require_zero_modulo(x, list(CONSTRAINTS) + list(extra), list(GENS) + list(gens), what)


def _directional(expr: Matrix, w: Matrix, delta: Matrix, coeffs) -> Matrix:
    """d/dε expr(w + ε δ) at ε = 0, where ``coeffs`` maps a coefficient symbol to its derivative
    symbol with respect to x = w·w (chain rule: d coeff = coeff' · 2 w·δ)."""
    out = sp.zeros(*expr.shape)
    wd = w.dot(delta)
    for wi, di in zip(w, delta):
        out += expr.diff(wi) * di
    for k, dk in coeffs.items():
        out += expr.diff(k) * dk * 2 * wd
    return out


# --- exp of SO(3) ---------------------------------------------------------------------------------

@claim("exp:so3:cayley-hamilton", r"$\tilde\omega^3 = -\theta^2\tilde\omega$, $\theta^2 = \omega\cdot\omega$, "
       r"so $\tilde\omega^{2k+1} = (-\theta^2)^k\tilde\omega$, $\tilde\omega^{2k+2} = (-\theta^2)^k\tilde\omega^2$",
       method=r"Generic $\omega$: the polynomial entries of $\tilde\omega^3 + (\omega\cdot\omega)\tilde\omega$ "
              r"expand to 0 (the powers follow by induction).")
def so3_cayley_hamilton():
    w = pz.vector("w")
    W = so3.hat(w)
    ck.require_zero(W**3 + w.dot(w) * W, "ω̃³ + θ²ω̃")


@claim("exp:so3:rodrigues",
       r"$\exp(\tilde\omega) = \sum_k \tilde\omega^k/k! = I + \frac{\sin\theta}{\theta}\tilde\omega "
       r"+ \frac{1-\cos\theta}{\theta^2}\tilde\omega^2$",
       method=r"$R(\varphi)$ = `rodrigues`$(\varphi n, \sin\varphi/\varphi, (1 - \cos\varphi)/\varphi^2)$ "
              r"solves $\frac{dR}{d\varphi} = \tilde n R$, $R(0) = I$ (the defining ODE of $\exp(\varphi\tilde "
              r"n)$, whose solution is unique), modulo $n\cdot n - 1$ and $S^2 + C^2 - 1$; and the expanded "
              r"form $(1 - B\theta^2) I + A\tilde\omega + B\,\omega\omega^\top$ equals $I + A\tilde\omega + "
              r"B\tilde\omega^2$ for symbolic $A$, $B$.")
def so3_rodrigues():
    phi = sp.Symbol("phi", positive=True)
    S, Cc = sp.symbols("S C", real=True)
    R = so3_exp.exp(phi * n, lc.Given(A=sp.sin(phi) / phi, B=(1 - sp.cos(phi)) / phi**2))
    dR = R.diff(phi)
    trig = {sp.sin(phi): S, sp.cos(phi): Cc}
    ck.require_zero_modulo((dR - so3.hat(n) * R).subs(trig), [n.dot(n) - 1, S**2 + Cc**2 - 1],
                           [S, Cc, *n], "dR/dφ − ñR")
    a, b = sp.symbols("a b", real=True)
    w = pz.vector("w")
    ck.require_equal(so3_exp.exp(w, lc.Given(A=a, B=b)), sp.eye(3) + a * so3.hat(w) + b * so3.hat(w)**2,
                     "expanded Rodrigues")
    ck.require_equal(so3_exp.exp(sp.zeros(3, 1), lc.Given(A=a, B=b)), sp.eye(3), "R(0) = I")


# --- series and floating-point forms of the coefficients -------------------------------------------

def _known_series(name: str, k: int) -> sp.Rational:
    """The k-th coefficient (in x = θ²) from the matrix-exponential series folded by Cayley–Hamilton
    (A, B, C, S, E1, E2), from cot's Bernoulli series (D) or asin's binomial series (F)."""
    f = sp.factorial
    if name == "A":
        return sp.Integer(-1)**k / f(2 * k + 1)
    if name == "B":
        return sp.Integer(-1)**k / f(2 * k + 2)
    if name in ("C", "C_wide"):
        return sp.Integer(-1)**k / f(2 * k + 3)
    if name == "S":
        return sp.Integer(-1)**k / (4**k * f(2 * k + 1))
    if name == "E1":   # 2 d/dx Σ (−x)^j/(2j+2)!
        return 2 * (k + 1) * sp.Integer(-1)**(k + 1) / f(2 * k + 4)
    if name == "E2":
        return 2 * (k + 1) * sp.Integer(-1)**(k + 1) / f(2 * k + 5)
    if name == "D":    # (1 − h cot h)/θ², h cot h = Σ (−4)^j B_2j h^2j/(2j)!
        j = k + 1
        return -sp.Integer(-4)**j * sp.bernoulli(2 * j) / f(2 * j) / 4**j
    if name == "P":    # atan t = Σ (−1)^j t^(2j+1)/(2j+1)
        return sp.Integer(-1)**k / (2 * k + 1)
    raise KeyError(name)


@claim("series:limits",
       r"the Taylor coefficients of $\frac{\sin\theta}{\theta}, \frac{1-\cos\theta}{\theta^2}, "
       r"\frac{\theta-\sin\theta}{\theta^3}, \frac{1}{\theta^2}-\frac{1+\cos\theta}{2\theta\sin\theta}, "
       r"\frac{\theta}{2\sin\theta}$, … used by the kernels are those of the matrix-exponential series, "
       r"and the constant terms are the limits of the closed forms at 0",
       method=r"`sympy.series` of each closed form (how the kernels get them) against the independent formulas "
              r"(Cayley–Hamilton folding of $\sum_k \tilde\omega^k/k!$, Bernoulli numbers for $\cot$, the "
              r"binomial series of $\arcsin$), term by term; $a_0$ against `sympy.limit`.", budget=2.0)
def series_limits():
    for name, coef in lc.COEFFICIENTS.items():
        N = max(lc.n_terms(name), 3)
        got = lc.taylor(name, N)
        ck.require_equal(Matrix(got), Matrix([_known_series(name, k) for k in range(N)]), f"{name} series")
        ck.require_equal(got[0], sp.limit(coef.closed, coef.var, 0), f"{name} limit")


@claim("series:truncation",
       r"below its switch $x_s$ each series, truncated after $N$ terms, is within $2^{-54}|a_0|$ "
       r"of its function",
       method=r"Exact rationals: $2|a_N| x_s^N \le 2^{-54}|a_0|$, and the ratios $|a_{k+1}| x_s/|a_k| \le "
              r"\tfrac12$ for the next six terms, so the tail is below twice its first term (the ratios "
              r"decrease: the factorial coefficients' exactly, $D$'s and $F$'s towards $x_s/(2\pi)^2$ and "
              r"$x_s/4$).", budget=2.0)
def series_truncation():
    for name, coef in lc.COEFFICIENTS.items():
        N = lc.n_terms(name)
        a = lc.taylor(name, N + 7)
        ck.require(bool(lc.truncation_bound(name, N) <= lc.UNIT_ROUNDOFF / 2 * abs(a[0])), f"{name} bound")
        ck.require(all(bool(abs(a[k + 1]) * coef.switch <= abs(a[k]) / 2) for k in range(N, N + 6)),
                   f"{name} tail ratio")


def _main(e):
    """The main (default) branch of a kernel coefficient, at x = θ² ≥ x_s > GUARD, where
    Max(θ², GUARD) = θ², then θ/2's sine and cosine as (s_h, c_h)."""
    e = e.replace(lambda z: isinstance(z, sp.Piecewise), lambda z: z.args[-1].expr)
    e = e.replace(lambda z: isinstance(z, sp.Max), lambda z: th**2)
    e = e.subs({sp.tan(th / 2): sh / ch}).subs({sp.sin(th / 2): sh, sp.cos(th / 2): ch})
    return e


_HALF = {s: 2 * sh * ch, c: ch**2 - sh**2}


@claim("series:main-forms",
       r"the kernels' closed forms $A = S\cos\frac\theta2$, $B = S^2/2$ ($S = \sin\frac\theta2/\frac\theta2$), "
       r"$C = (1-A)/\theta^2$, $D = (1 - \frac\theta2\cot\frac\theta2)/\theta^2$, $E_1 = (A-2B)/\theta^2$, "
       r"$E_2 = (B-3C)/\theta^2$ equal the coefficients' definitions, and so do the log's "
       r"$\theta/\|s\| = P(\|s\|^2/c^2)/c$ and $\cot\frac\theta2 = (2+c)/\|s\| = \|s\|/(2-c)$",
       method=r"The default branches of the very coefficient expressions the kernels are built from "
              r"(`lie_coefficients.FLOATING`, as every kernel function uses them) at $x = \theta^2$, "
              r"against the closed forms with $\sin\theta = 2 s_h c_h$, $\cos\theta = c_h^2 - s_h^2$, modulo "
              r"$s_h^2 + c_h^2 - 1$.")
def series_main_forms():
    x = th**2
    co = lc.FLOATING
    pairs = [("A", co.A(x), A_), ("B", co.B(x), B_), ("C", co.C(x), C_), ("C_wide", co.C_wide(x), C_),
             ("E1", co.E1(x), E1_), ("E2", co.E2(x), E2_), ("D", co.D(x), D_)]
    for what, got, want in pairs:
        ck.require_zero_modulo(_main(got) - want.subs(_HALF), [sh**2 + ch**2 - 1], [sh, ch], what)
    # the log's θ/‖s‖: main form atan2(√y, c)/√y, and for c > 0 its series form P(y/c²)/c
    y, cp = sp.symbols("y c_p", positive=True)
    P = lc.COEFFICIENTS["P"]
    log_F = co.F(y, cp)
    main = log_F.args[-1].expr.replace(lambda z: isinstance(z, sp.Max), lambda z: y)  # y ≥ x_s c² > GUARD
    ck.require_equal(main, sp.atan2(sp.sqrt(y), cp) / sp.sqrt(y), "F main form")
    ck.require_equal(P.closed.subs(P.var, sp.sqrt(y) / cp) / cp, sp.atan2(sp.sqrt(y), cp) / sp.sqrt(y),
                     "F = P(y/c²)/c")
    # se3_log's cot(θ/2) without tan (se3_exp.cot_half): with ‖s‖ = 2 sin θ, c = 2 cos θ,
    # (2 + c)/‖s‖ and ‖s‖/(2 − c) are cot(θ/2) = c_h/s_h (cross-multiplied)
    sig, cc = 4 * sh * ch, 2 * (ch**2 - sh**2)
    for what, num, den in (("(2 + c)/‖s‖", 2 + cc, sig), ("‖s‖/(2 − c)", sig, 2 - cc)):
        ck.require_zero_modulo(num * sh - den * ch, [sh**2 + ch**2 - 1], [sh, ch], f"cot(θ/2) = {what}")
    # se3_log takes D's series where c = 2 cos θ > NEAR_COS: cos θ > 1961/2000 > cos(1/5) (the
    # alternating series bounds cos z ≤ 1 − z²/2 + z⁴/24), so θ < 1/5, within D's switch θ² < 1/25
    z = sp.sqrt(lc.COEFFICIENTS["D"].switch)
    ck.require(bool(se3_exp.NEAR_COS / 2 > 1 - z**2 / 2 + z**4 / 24) and z == sp.Rational(1, 5),
               "c > NEAR_COS implies θ² < x_s")


def atan2_quadrants():
    """(region, its base point, the formula the generated C's atan2 uses there) for claim
    log:atan2:quadrants: x, y real symbols; each region an open half-plane or quadrant."""
    x, y = sp.symbols("x y", real=True)
    half = sp.pi / 2
    return x, y, (
        ("x > 0", (1, 0), sp.atan(y / x)),
        ("x < 0, y > 0", (-1, 1), sp.pi - sp.atan(y / -x)),
        ("x < 0, y < 0", (-1, -1), -sp.pi - sp.atan(y / -x)),
        ("y > 0", (0, 1), half - sp.atan(x / y)),
        ("y < 0", (0, -1), -half - sp.atan(x / y)),
    )


@claim("log:atan2:quadrants",
       r"$\operatorname{atan2}(y, x) = \arctan\frac{y}{|x|}$ for $x > 0$, "
       r"$\operatorname{sgn}(y)\,\pi - \arctan\frac{y}{|x|}$ for $x < 0 \ne y$, and "
       r"$\operatorname{sgn}(y)\,\frac\pi2 - \arctan\frac{x}{y}$ for $y \ne 0$: the generated C's atan2 in "
       r"double, which calls $\arctan$ of a quotient of magnitude $\le 1$ ($|y| \le |x|$: the first two; "
       r"else the third)",
       method=r"On each region (the half-planes $x > 0$, $y > 0$, $y < 0$ and the quadrants $x < 0$, "
              r"$y \gtrless 0$: open and connected) both sides are smooth; `sympy.diff` gives equal "
              r"gradients ($\partial_x = -y/(x^2+y^2)$, $\partial_y = x/(x^2+y^2)$), and the two sides "
              r"agree exactly at one point of the region ($(1, 0)$, $(-1, \pm1)$, $(0, \pm1)$), so they "
              r"agree on all of it. On the boundary $y = \pm0$, $x < 0$ the C takes IEEE's "
              r"$\operatorname{atan2}(\pm0, x) = \pm\pi$ from the sign of zero, and leaves $0/0$ and "
              r"$\infty/\infty$ to libm; those and the rounding (within 1.5 ulp) are tested "
              r"(tests/test_c_atan2.py), not proven.")
def log_atan2_quadrants():
    x, y, regions = atan2_quadrants()
    for where, (x0, y0), f in regions:
        for v in (x, y):
            ck.require_equal(sp.diff(f, v), sp.diff(sp.atan2(y, x), v), f"∂{v} on {where}")
        ck.require_equal(f.subs({x: x0, y: y0}), sp.atan2(y0, x0), f"value at ({x0}, {y0}) on {where}")


# --- log of SO(3) ----------------------------------------------------------------------------------

def _R():
    return so3_exp.exp(th * n, lc.Given(A=A_, B=B_))


class _Exact(lc.Closed):
    """The coefficients the log claims assemble the logs with: the closed forms (F = atan2(√y, c)/√y),
    and D in the θ and cot(θ/2) the SE(3) log passes (the kernels' main form, no guard, no series)."""

    def D(self, x, th=None, cot_half=None, near=None):
        return (1 - th / 2 * cot_half) / x


EXACT = _Exact()


def _stored(cond):
    """``cond`` as a Piecewise stores it (Piecewise canonicalises relational conditions)."""
    return sp.Piecewise((1, cond), (0, True)).args[0][1]


def _regimes(R):
    """The regimes of ``so3_exp.log`` at R = exp(θ ñ): (name, the truth value of each branch
    condition there, the square root the regime takes: ‖s‖ = 2 sin θ for c ≥ 0, ‖u‖ = 2(1 − cos θ)
    |n_k| = 2(1 − cos θ) σ n_k near π with σ = sign(s_k) = sign(n_k), Max(2 − c, 1) = 2 − c there)."""
    cc = so3_exp.cos_part(R)
    near = _stored(cc < 0)
    k0, k1 = _stored(sp.And(R[0, 0] >= R[1, 1], R[0, 0] >= R[2, 2])), _stored(R[1, 1] >= R[2, 2])
    neg = [_stored(R[i, j] < R[j, i]) for i, j in ((2, 1), (0, 2), (1, 0))]  # s_k < 0
    yield "c ≥ 0", {near: False}, 2 * s, {}
    unguard = {sp.Max(2 - cc, 1): 2 - cc}  # se3_exp.cot_half's for c < 0
    for k in range(3):
        for sg in (1, -1):
            truth = {near: True, k0: k == 0, k1: k == 1, **{ng: j == k and sg < 0 for j, ng in enumerate(neg)}}
            yield f"c < 0, k = {k}, sign {sg}", truth, 2 * (1 - c) * sg * n[k], unguard


def _selected(p, truth):
    """The branch of Piecewise ``p`` that the conditions' truth values select (the first true one)."""
    for e, cond in p.args:
        if cond == sp.true or truth.get(cond) is True:
            return e
        if truth.get(cond) is not False:
            raise ck.Undecided(f"the regime does not decide {cond}")
    raise ck.Undecided(f"no branch of {p} is selected")


_FIELD_GENS = (*GENS, th, *pz.vector("v"))
#: Rational functions of the log claims' symbols (sparse, kept cancelled)
_FIELD = field(_FIELD_GENS, sp.QQ)[0]
_GEN = dict(zip(_FIELD_GENS, _FIELD.gens))
# c² + s² − 1 and n·n − 1 have coprime leading monomials c², n0² (lex, c > s > n): a Gröbner basis
_BASIS = [_FIELD.from_expr(g).numer for g in CONSTRAINTS]


def _branch(x, truth, root, maxes, shared=None):
    """``x`` (an expression of so3_exp.log_parts(R)) in one regime of :func:`_regimes`, as exact
    rational functions (:data:`_FIELD`): every Piecewise replaced by the branch its conditions select
    (only selected branches are walked), the guards Max(e, GUARD) by e (inactive: e ≥ GUARD) and
    ``maxes`` by their values, every √· by the regime's root and atan2 by θ; returned with the
    radicands and the atan2 arguments so replaced (which the caller proves: radicand = root², atan2
    of (2 sin θ, 2 cos θ)). One pass over the distinct subexpressions, which the log's expressions
    share heavily (a walk of the tree, or SymPy's expansion of it, would be far longer). ``shared``
    (a dict, kept by the caller across the regimes of one expression) holds the values of the
    subexpressions that no regime changes (no Piecewise, Max, √· or atan2 inside): each is computed
    once, not once per regime."""
    bases, atans, memo = set(), set(), {}
    shared = {} if shared is None else shared
    root = _FIELD.from_expr(root)

    def walk(e):
        """(the value of e in this regime, whether the regime changes it)."""
        if e in shared:
            return shared[e], False
        if e in memo:
            return memo[e], True
        dependent = True
        if isinstance(e, sp.Piecewise):
            out = walk(_selected(e, truth))[0]
        elif e in maxes:
            out = walk(maxes[e])[0]
        elif isinstance(e, sp.Max):
            rest = [a for a in e.args if a != lc.GUARD]
            if len(rest) != 1:
                raise ck.Undecided(f"a Max that is not a guard: {e}")
            out = walk(rest[0])[0]
        elif isinstance(e, sp.Pow) and e.exp.is_Rational and e.exp.q == 2:
            bases.add(walk(e.base)[0])
            out = root**int(2 * e.exp)
        elif isinstance(e, sp.atan2):
            atans.add(tuple(walk(a)[0] for a in e.args))
            out = _GEN[th]
        elif isinstance(e, sp.Pow) and e.exp.is_Integer:
            base, dependent = walk(e.base)
            out = base**int(e.exp)
        elif isinstance(e, (sp.Add, sp.Mul)):
            parts = [walk(a) for a in e.args]
            dependent = any(d for _, d in parts)
            if isinstance(e, sp.Add):
                out = sum((v for v, _ in parts), _FIELD.zero)
            else:
                out = _FIELD.one
                for v, _ in parts:
                    out *= v
        elif e in _GEN:
            out, dependent = _GEN[e], False
        elif e.is_Rational:
            out, dependent = _FIELD.from_expr(e), False
        else:
            raise ck.Undecided(f"not a rational function of the claim's symbols: {e}")
        (memo if dependent else shared)[e] = out
        return out, dependent

    out = [walk(e)[0] for e in x] if isinstance(x, sp.MatrixBase) else [walk(x)[0]]
    return out, bases, atans


def _vanishes(xs, what):
    """Decide that each rational function in ``xs`` vanishes modulo the constraints: its (cancelled)
    numerator's remainder modulo the basis is 0."""
    for e in xs:
        r = e.numer.rem(_BASIS)
        ck.require(r == 0, f"{what}: remainder {r.as_expr()}, not 0" if r else what)


def _justify(bases, atans, root, what):
    """The substitutions of :func:`_branch` hold in the regime: each radicand is root², each atan2
    is of (2 sin θ, 2 cos θ)."""
    root = _FIELD.from_expr(root)
    _vanishes([b - root**2 for b in bases], f"{what}: radicand")
    _vanishes([y - 2 * _GEN[s] for y, _ in atans] + [x - 2 * _GEN[c] for _, x in atans], f"{what}: atan2")


@claim("log:so3:inverse",
       r"$\log(\exp(\tilde\omega)) = \omega$ for $\|\omega\| < \pi$, and at $\|\omega\| = \pi$ it is $\pm\omega$",
       method=r"`so3_log`'s function as assembled, `so3_exp.log`$(R)$ with closed-form coefficients "
              r"($F = \mathrm{atan2}(\sqrt y, c)/\sqrt y$), at $R = \exp(\theta\tilde n)$, walked regime by "
              r"regime ($c = \mathrm{tr}\,R - 1 \ge 0$; $c < 0$ with the largest $R_{kk}$, $k = 0, 1, 2$, and "
              r"$\sigma = \mathrm{sign}(s_k) = \pm 1$): each Piecewise replaced by the branch its conditions "
              r"select there (a condition the regime does not decide fails the proof). Modulo $c^2 + s^2 - 1$, "
              r"$n\cdot n - 1$: $s = (R - R^\top)^\vee = 2\sin\theta\, n$ and $R_{kk} = \cos\theta + (1 - "
              r"\cos\theta) n_k^2$ (largest $R_{kk}$ $\Leftrightarrow$ largest $n_k^2 \ge 1/3$; $\mathrm{sign}"
              r"(s_k) = \mathrm{sign}(n_k)$ for $0 < \theta < \pi$); each radicand is the square of the "
              r"regime's root, $\|s\| = 2\sin\theta \ge 0$, near $\pi$ $\|u\| = 2(1 - \cos\theta)\sigma n_k$ "
              r"($\|u\|^2 \ge 4/3$, so its guard is inactive); each atan2 is of $(2\sin\theta, 2\cos\theta)$, "
              r"so $\theta$ on $(0, \pi]$ (atan2's definition); then the branch is $\theta n$ (its numerator "
              r"in the field of fractions, reduced). At $\theta = \pi$, $R(\pi n) = R(-\pi n)$: the regime "
              r"$\sigma = 1$ of the axis with $n_k > 0$. The series branch of $F$ (below $\theta = 0.1$) is "
              r"series:main-forms'.", budget=2.0, uses=("series:main-forms",))
def log_so3_inverse():
    R = _R()
    S = so3_exp.skew_part(R)
    _zero(S - 2 * s * n, "vee(R − Rᵀ) − 2 sin θ n")
    for k in range(3):
        _zero(R[k, k] - c - (1 - c) * n[k]**2, f"R_{k}{k}")
    w = so3_exp.log(R, EXACT)
    shared = {}
    for what, truth, root, maxes in _regimes(R):
        wb, bases, atans = _branch(w, truth, root, maxes, shared)
        _justify(bases, atans, root, what)
        _vanishes([e - _FIELD.from_expr(th * x) for e, x in zip(wb, n)], what)
    Rpi = so3_exp.exp(sp.pi * n, lc.Given(A=0, B=2 / sp.pi**2))
    ck.require_equal(Rpi, so3_exp.exp(-sp.pi * n, lc.Given(A=0, B=2 / sp.pi**2)), "R(πn) = R(−πn)")


# --- exp and log of SE(3) --------------------------------------------------------------------------

@claim("exp:se3:closed-form",
       r"$\exp(\tilde T) = \begin{pmatrix} \exp(\tilde\omega) & V v \\ 0 & 1\end{pmatrix}$, "
       r"$V = I + \frac{1-\cos\theta}{\theta^2}\tilde\omega + \frac{\theta-\sin\theta}{\theta^3}\tilde\omega^2$",
       method=r"$H(\varphi)$ = `exp_closed`$((\varphi n, (\varphi/\theta) v))$ solves $\frac{dH}{d\varphi} = "
              r"(\tilde T/\theta) H$, $H(0) = I$ (the ODE of $\exp(s\tilde T)$ with $\varphi = s\theta$), "
              r"modulo $n\cdot n - 1$ and $S^2 + C^2 - 1$; and $V v = v + \omega \times (B v + C\,\omega \times"
              r" v)$.", budget=2.0)
def exp_se3_closed_form():
    phi = sp.Symbol("phi", positive=True)
    S, Cc = sp.symbols("S C", real=True)
    v = pz.vector("v")
    A = sp.sin(phi) / phi
    B = (1 - sp.cos(phi)) / phi**2
    C = (phi - sp.sin(phi)) / phi**3
    H = se3_exp.exp(Matrix.vstack(phi * n, phi / th * v), lc.Given(A=A, B=B, C=C))
    T = Matrix.vstack(th * n, v)
    trig = {sp.sin(phi): S, sp.cos(phi): Cc}
    ck.require_zero_modulo((th * H.diff(phi) - se3.hat(T) * H).subs(trig),
                           [n.dot(n) - 1, S**2 + Cc**2 - 1], [S, Cc, *n], "θ dH/dφ − T̃H")
    a, b, cc = sp.symbols("a b cc", real=True)
    w = pz.vector("w")
    W = so3.hat(w)
    ck.require_equal(se3_exp.V_times(w, v, b, cc), (sp.eye(3) + b * W + cc * W**2) * v, "V v")
    ck.require_equal(se3_exp.exp(Matrix.vstack(sp.zeros(3, 1), sp.zeros(3, 1)), lc.Given(A=a, B=b, C=cc)),
                     sp.eye(4), "H(0) = I")


@claim("log:se3:inverse", r"$\log(\exp(\tilde T)) = T$ for $\|\omega\| < \pi$",
       method=r"`se3_log`'s function as assembled, `se3_exp.log`$(H)$ at $H = \exp(\tilde T)$, $T = (\theta "
              r"n, v)$ (generic $v$), with closed-form coefficients ($D = (1 - \frac\theta2\cot\frac\theta2)"
              r"/\theta^2$ in the $\theta$ and $\cot\frac\theta2$ it passes, `se3_exp.cot_half`): its $\omega$ is "
              r"`so3_exp.log`$(R)$ (log:so3:inverse); its $v$ walked through the same regimes, with the same "
              r"checks of the radicands and atan2 arguments; the guards inactive (near $\pi$ $\max(2 - c, 1) = "
              r"2 - c$, $\|u\|^2 \ge 4/3$; for $c \ge 0$ $4\sin^2\theta \ge$ GUARD, $\theta > 10^{-18}$, far inside "
              r"the range $\theta < 0.198$ where the kernel's $D$ is its series); then the branch is $v$ modulo $c^2 + s^2 - 1$, $n\cdot n - 1$ (its "
              r"numerator in the field of fractions, reduced). $D$'s series branch is series:main-forms'.",
       budget=5.0, uses=("log:so3:inverse", "series:main-forms"))
def log_se3_inverse():
    v = pz.vector("v")
    H = se3_exp.exp(Matrix.vstack(th * n, v), lc.Given(A=A_, B=B_, C=C_))
    R = se3.rotation(H)
    ck.require_equal(R, _R(), "the rotation of exp(T̃) is log:so3:inverse's R")
    T, w = se3_exp.log(H, EXACT), so3_exp.log(R, EXACT)
    ck.require_equal(T[:3, 0], w, "ω = so3_log(R) (log:so3:inverse)")
    shared = {}
    for what, truth, root, maxes in _regimes(R):
        vb, bases, atans = _branch(T[3:, 0], truth, root, maxes, shared)
        _justify(bases, atans, root, what)
        _vanishes([e - _GEN[x] for e, x in zip(vb, v)], what)


@claim("log:se3:screw",
       r"the screw axis (point, direction) and pitch of $\log H$ (Thm 1) are those of the displacement "
       r"$H$ (Chasles): $H$ rotates by $\theta$ about that axis and slides by $\lambda\theta$ along it",
       method=r"$T = (\theta n, \theta\, r \times n + \lambda\theta n)$ with $r \perp n$ (Thm 1's form of every"
              r" twist with $\omega \ne 0$): `screw_axis`$(T) = (r, n, \lambda)$ (general branch), and $H = "
              r"\exp(\tilde T)$ maps $r$ to $r + \lambda\theta n$ and $n$ to $n$, modulo $n\cdot n - 1$, "
              r"$r\cdot n$, $c^2 + s^2 - 1$; with $\log\circ\exp = \mathrm{id}$ (log:se3:inverse) the screw of "
              r"`se3_log`$(H)$ is $H$'s own.", uses=("log:se3:inverse",))
def log_se3_screw():
    r = pz.vector("r")
    lam = sp.Symbol("lambda", real=True)
    w = th * n
    v = th * r.cross(n) + lam * th * n
    T = Matrix.vstack(w, v)
    point, direction, pitch = (screw.nonzero_case(e, w) for e in screw.screw_axis(T))
    # the kernel's ‖ω‖ is t √q with t = max |ω_i| > 0, q = Σ (ω_i/t)² = θ²/t² (n·n = 1): √q = θ/t
    t = sp.Max(*(sp.Abs(x) for x in w))
    direction = direction.subs(sp.sqrt(sum((x / t)**2 for x in w)), th / t)
    extra = [r.dot(n)]
    _zero(point - r, "point", extra, r)
    _zero(direction - n, "direction", extra, r)
    _zero(pitch - lam, "pitch", extra, r)
    H = se3_exp.exp(T, lc.Given(A=A_, B=B_, C=C_))
    _zero(se3.act(H, r) - (r + lam * th * n), "H r − (r + λθn)", extra, r)
    _zero(se3.rotation(H) * n - n, "R n − n", extra, r)


@claim("ad:se3", r"$\mathrm{ad}_T = \begin{pmatrix}\tilde\omega & 0\\ \tilde v & \tilde\omega\end{pmatrix}$: "
       r"$\mathrm{ad}_T X = (\tilde T\tilde X - \tilde X\tilde T)^\vee$, and "
       r"$\frac{d}{ds}\mathrm{Ad}_{\exp(s\tilde T)}\big|_{s=0} = \mathrm{ad}_T$",
       method=r"Generic $T$, $X$: the commutator's vee minus $\mathrm{ad}_T X$ expands to 0; $\mathrm{Ad}$ of "
              r"$H(s) = (I + s\tilde\omega, s v)$ to first order (exp's first term) differentiated at 0.")
def ad_se3():
    T, X = pz.vector("T", 6), pz.vector("X", 6)
    A, Bh = se3.hat(T), se3.hat(X)
    ck.require_equal(se3_exp.ad(T) * X, se3.vee(A * Bh - Bh * A), "ad_T X")
    sym = sp.Symbol("s", real=True)
    H = se3.from_rp(sp.eye(3) + sym * so3.hat(T[:3, 0]), sym * T[3:, 0])
    ck.require_equal(twist.adjoint(H).diff(sym).subs(sym, 0), se3_exp.ad(T), "d Ad/ds")


# --- Jacobians of SO(3) ---------------------------------------------------------------------------

def _so3_derivative(delta):
    """(R, dR[δ]) at a generic ω = w from the chain rule through x = ω·ω, both times DEN, as
    exact polynomials in (w, τ, δ)."""
    a, b, a1, b1 = sp.symbols("a b a1 b1", real=True)
    R = so3_exp.exp(W, lc.Given(A=a, B=b))
    dR = _directional(R, W, delta, {a: a1, b: b1})
    sub = {a: A_w, b: B_w, a1: dA_w, b1: dB_w}
    return _at(R, sub), _at(dR, sub)


_b, _cc, _e1, _e2 = sp.symbols("b cc e1 e2", real=True)
_JAC = {_b: B_w, _cc: C_w, _e1: E1_w, _e2: E2_w}
#: The Jacobian kernel functions are assembled with these symbols (then substituted by _JAC).
_SO3J = lc.Given(B=_b, C=_cc)
_SE3J = lc.Given(B=_b, C_wide=_cc, E1=_e1, E2=_e2)


@claim("jac:so3:right-definition",
       r"$\exp((\omega+\delta)^\wedge) = \exp(\tilde\omega)\exp((J_r\delta)^\wedge) = "
       r"\exp((J_l\delta)^\wedge)\exp(\tilde\omega) + O(\delta^2)$ with $J_r = I - B\tilde\omega + C\tilde\omega^2$, "
       r"$J_l = I + B\tilde\omega + C\tilde\omega^2$",
       method=r"Generic $\omega$, $\tau = \tan(\theta/2)/\theta$: $R^\top dR[\delta] = (J_r\delta)^\wedge$ and "
              r"$dR[\delta] R^\top = (J_l\delta)^\wedge$ as exact polynomials in $(\omega, \tau, \delta)$ (both"
              r" sides times the square of the coefficients' common denominator); $dR[\delta]$ by the chain "
              r"rule with $A'(x)$, $B'(x)$ from `sympy.diff` of the closed forms.")
def jac_so3_definition():
    delta = _D[:3, 0]
    R, dR = _so3_derivative(delta)
    Jr = _at(jac.so3_right_jacobian(W, _SO3J) * delta, _JAC)
    Jl = _at(jac.so3_left_jacobian(W, _SO3J) * delta, _JAC)
    _equal(R.transpose() * dR, _scaled(_hat(Jr)), "Rᵀ dR − (J_r δ)~")
    _equal(dR * R.transpose(), _scaled(_hat(Jl)), "dR Rᵀ − (J_l δ)~")


@claim("jac:so3:left-right", r"$J_l(\omega) = R\,J_r(\omega)$ and $J_l(-\omega) = J_r(\omega)$",
       method=r"Generic $\omega$, $\tau = \tan(\theta/2)/\theta$: $J_l = R J_r$ as a polynomial identity in "
              r"$(\omega, \tau)$ (both sides times the square of the coefficients' common denominator); "
              r"$J_l(-\omega) = J_r(\omega)$ for symbolic coefficients.")
def jac_so3_left_right():
    a = sp.Symbol("a", real=True)
    R = _at(so3_exp.exp(W, lc.Given(A=a, B=_b)), {a: A_w, _b: B_w})
    Jl, Jr = jac.so3_left_jacobian(W, _SO3J), jac.so3_right_jacobian(W, _SO3J)
    _equal(_scaled(_at(Jl, _JAC)), R * _at(Jr, _JAC), "J_l − R J_r")
    b, cc = sp.symbols("b cc", real=True)
    wg = pz.vector("w")
    bc = lc.Given(B=b, C=cc)
    ck.require_equal(jac.so3_left_jacobian(-wg, bc), jac.so3_right_jacobian(wg, bc), "J_l(−ω) − J_r(ω)")


@claim("jac:so3:inverse",
       r"$J_l^{-1} = I - \tfrac12\tilde\omega + D\tilde\omega^2$, $J_r^{-1} = I + \tfrac12\tilde\omega + D\tilde\omega^2$, "
       r"$D = \frac{1}{\theta^2} - \frac{1+\cos\theta}{2\theta\sin\theta}$",
       method=r"Generic $\omega$, $\tau = \tan(\theta/2)/\theta$: $J_l J_l^{-1} = I$ and $J_r J_r^{-1} = I$ as "
              r"polynomial identities in $(\omega, \tau)$ (closed forms $B$, $C$, $D$; both sides times the "
              r"square of their common denominator).")
def jac_so3_inverse():
    d = sp.Symbol("D", real=True)
    I2 = _scaled(_dm(sp.eye(3)), 2)
    Jli, Jri = (f(W, lc.Given(D=d)) for f in (jac.so3_left_jacobian_inverse, jac.so3_right_jacobian_inverse))
    _equal(_at(jac.so3_left_jacobian(W, _SO3J), _JAC) * _at(Jli, {d: D_w}), I2, "J_l J_l⁻¹ − I")
    _equal(_at(jac.so3_right_jacobian(W, _SO3J), _JAC) * _at(Jri, {d: D_w}), I2, "J_r J_r⁻¹ − I")


# --- Jacobians of SE(3) ---------------------------------------------------------------------------

@claim("jac:se3:right-definition",
       r"$\exp((T+\delta)^\wedge) = \exp(\tilde T)\exp((J_r(T)\delta)^\wedge) + O(\delta^2)$ with "
       r"$J_r(T) = J_l(-T)$, $J_l(T) = \begin{pmatrix} J_l(\omega) & 0 \\ Q(\omega, v) & J_l(\omega)\end{pmatrix}$, "
       r"$Q = B\tilde v + C(\tilde\omega\tilde v + \tilde v\tilde\omega) + (\omega\cdot v)(E_1\tilde\omega + E_2\tilde\omega^2)$",
       method=r"$H$ = `exp_closed`$(T) = \begin{pmatrix} R & Vv \\ 0 & 1\end{pmatrix}$ with coefficients as "
              r"functions of $x = \omega\cdot\omega$: the rotation blocks of $H^{-1} dH[\delta]$ and "
              r"$dH[\delta] H^{-1}$ are jac:so3:right-definition; the translation blocks $R^\top dp = "
              r"(J_r\delta)_v$ and $dp = (J_l(\omega)\delta_\omega)^\wedge p + (J_l\delta)_v$ hold as exact "
              r"polynomials in generic $(\omega, v, \delta)$ and $\tau = \tan(\theta/2)/\theta$, times the "
              r"square of the coefficients' common denominator (chain rule, $B'$, $C'$ from `sympy.diff` of the"
              r" closed forms).",
       budget=2.0, uses=("jac:so3:right-definition",))
def jac_se3_definition():
    v, delta = _V, _D
    dw, dv = delta[:3, 0], delta[3:, 0]
    a, b, cc, b1, c1 = sp.symbols("a b cc b1 c1", real=True)
    # H = [[R, p], [0, 1]], p = V(ω) v: H⁻¹ dH = [[Rᵀ dR, Rᵀ dp], 0] and dH H⁻¹ = [[dR Rᵀ, dp − dR Rᵀ p], 0];
    # the rotation blocks are jac:so3:right-definition (Rᵀ dR = (J_r(ω) δω)~, dR Rᵀ = (J_l(ω) δω)~)
    p = se3_exp.V_times(W, v, b, cc)
    dp = _directional(p, W, dw, {b: b1, cc: c1})
    for vi, di in zip(v, dv):
        dp += p.diff(vi) * di
    sub = {b: B_w, cc: C_w, b1: dB_w, c1: dC_w}
    p, dp = _at(p, sub), _at(dp, sub)                       # DEN p, DEN dp
    R = _at(so3_exp.exp(W, lc.Given(A=a, B=b)), {a: A_w, b: B_w})  # DEN R
    T = Matrix.vstack(W, v)
    Jr, Jl = jac.se3_right_jacobian(T, _SE3J), jac.se3_left_jacobian(T, _SE3J)
    ck.require_equal(Jr[:3, :], Matrix.hstack(jac.so3_right_jacobian(W, _SO3J), sp.zeros(3)), "J_r rotation rows")
    ck.require_equal(Jl[:3, :], Matrix.hstack(jac.so3_left_jacobian(W, _SO3J), sp.zeros(3)), "J_l rotation rows")
    _equal(R.transpose() * dp, _scaled(_at(Jr[3:, :] * delta, _JAC)), "Rᵀ dp − (J_r δ)_v")
    dRRt = _hat(_at(jac.so3_left_jacobian(W, _SO3J) * dw, _JAC))   # DEN (J_l(ω) δω)~
    _equal(_scaled(dp), dRRt * p + _scaled(_at(Jl[3:, :] * delta, _JAC)), "dp − dR Rᵀ p − (J_l δ)_v")


@claim("jac:se3:left-right",
       r"$J_l(T) = \mathrm{Ad}_{\exp\tilde T}\,J_r(T)$ and $J_l(-T) = J_r(T)$",
       method=r"jac:se3:right-definition gives $(J_l\delta)^\wedge = dH\,H^{-1} = H (H^{-1} dH) H^{-1} = H "
              r"(J_r\delta)^\wedge H^{-1}$; the decisive step $H\tilde X H^{-1} = (\mathrm{Ad}_H X)^\wedge$ is "
              r"checked for a rigid $H = (R(q), p)$ of an unnormalised quaternion and a generic $X$ (exact "
              r"polynomials, both sides times $|q|^4$); $J_l(-T) = J_r(T)$ for symbolic coefficients (the "
              r"blocks of $J_l(-T)$ are those of $J_r$, $Q(-\omega, -v)$ its lower-left block).",
       uses=("jac:se3:right-definition",))
def jac_se3_left_right():
    q, o = pz.quaternion("q"), pz.vector("p")
    H = se3.from_rp(pz.rotation("q"), o)
    X = pz.vector("X", 6)
    # N = |q|² clears the denominators of H, H⁻¹ and Ad_H: both sides times N², exact polynomials
    N = sum(x**2 for x in q)
    ring = sp.QQ[tuple(q) + tuple(o) + tuple(X)]
    NH, NHi, NAdX = (_dm(ck.canon(N * M), ring) for M in (H, se3.inverse(H), twist.adjoint(H) * X))
    _equal(NH * _dm(se3.hat(X), ring) * NHi,
           _dm(se3.hat(NAdX.to_Matrix()), ring) * ring.from_sympy(sp.expand(N)), "H X̃ H⁻¹ − (Ad_H X)~")
    b, cc, e1, e2 = sp.symbols("b cc e1 e2", real=True)
    T = pz.vector("T", 6)
    w, v = T[:3, 0], T[3:, 0]
    Jr = jac.se3_right_jacobian(T, lc.Given(B=b, C_wide=cc, E1=e1, E2=e2))
    ck.require_equal(Jr[:3, :3], jac.so3_right_jacobian(w, lc.Given(B=b, C=cc)), "J_r(T) rotation block")
    ck.require_equal(Jr[3:, :3], jac.Q_block(-w, -v, b, cc, e1, e2), "J_r(T) lower-left block")


@claim("jac:se3:inverse",
       r"$J_l(T)^{-1} = \begin{pmatrix} J_l^{-1} & 0 \\ -J_l^{-1} Q J_l^{-1} & J_l^{-1}\end{pmatrix}$ "
       r"($J_l = J_l(\omega)$), $J_r(T)^{-1} = J_l(-T)^{-1}$",
       method=r"For a generic $3\times 3$ $J$ and $Q$, $\begin{pmatrix} J^{-1} & 0 \\ -J^{-1}QJ^{-1} & "
              r"J^{-1}\end{pmatrix}\begin{pmatrix} J & 0 \\ Q & J\end{pmatrix} = I$ by block algebra ($J^{-1} ="
              r" \mathrm{adj}\,J/\det J$, a rational identity: times $\det^2$ an exact polynomial one); with "
              r"$J_l(\omega) J_l(\omega)^{-1} = I$ (jac:so3:inverse) the kernels' blocks are that inverse.",
       uses=("jac:so3:inverse",))
def jac_se3_inverse():
    J = Matrix(3, 3, lambda i, j: sp.Symbol(f"j{i}{j}", real=True))
    Q = Matrix(3, 3, lambda i, j: sp.Symbol(f"q{i}{j}", real=True))
    # J⁻¹ = K/d with K = adj J, d = det J; times d², the kernels' block formula
    # [[J⁻¹, 0], [−(J⁻¹Q)J⁻¹, J⁻¹]] is [[dK, 0], [−(KQ)K, dK]] (block by block), exact polynomials
    K, d = J.adjugate(), ck.det(J)
    ring = sp.QQ[tuple(J) + tuple(Q)]
    dK, KQK = _dm(d * K, ring), _dm(K, ring) * _dm(Q, ring) * _dm(K, ring)
    top, bottom = dK.hstack(DomainMatrix.zeros((3, 3), ring)), (-KQK).hstack(dK)
    inv = top.vstack(bottom)
    _equal(inv * _dm(jac.block_lower(J, Q), ring), _dm(d**2 * sp.eye(6), ring), "block inverse")


@claim("jac:compose",
       r"$H_1 \exp(\tilde\delta) H_2 = H_1H_2\exp((\mathrm{Ad}_{H_2^{-1}}\delta)^\wedge)$, "
       r"$H_1 H_2\exp(\tilde\delta) = H_1 H_2 \exp((I\delta)^\wedge)$ to first order",
       method=r"$H_1$ generic (no orthogonality needed), $H_2 = (R(q), t)$ with an unnormalised quaternion: the"
              r" $\varepsilon$-derivatives at 0 of both sides, $H_1\tilde\delta H_2$ and $H_1 H_2 "
              r"(\mathrm{Ad}_{H_2^{-1}}\delta)^\wedge$, are equal as exact polynomials after multiplying both "
              r"by $|q|^4$ ($\frac{d}{d\varepsilon}\exp(\varepsilon\tilde\delta) = \tilde\delta$ at 0, the "
              r"series' first term).")
def jac_compose():
    H1 = se3.from_rp(Matrix(3, 3, lambda i, j: sp.Symbol(f"h{i}{j}", real=True)), pz.vector("p"))
    r = pz.quaternion("r")
    H2 = se3.from_rp(pz.rotation("r"), pz.vector("t"))
    delta = pz.vector("d", 6)
    J1, J2 = jac.compose_jacobians(H1, H2)
    # N = |r|² clears every denominator: N H2 and N J1 are polynomial matrices (ck.canon); both
    # sides times N², exact polynomials
    N = sum(x**2 for x in r)
    ring = sp.QQ[tuple(H1[:3, :]) + tuple(r) + tuple(H2[:3, 3]) + tuple(delta)]
    h1, h2, n = _dm(H1, ring), _dm(ck.canon(N * H2), ring), ring.from_sympy(sp.expand(N))
    dJ1 = se3.hat(ck.prod(ck.canon(N * J1), delta))       # N (J1 δ)~
    # d/dε of both sides at ε = 0: H1 δ̃ H2 = H1 H2 (J1 δ)~ and H1 H2 δ̃ = H1 H2 (J2 δ)~
    _equal(h1 * _dm(se3.hat(delta), ring) * h2 * n, h1 * h2 * _dm(dJ1, ring), "wrt H1")
    _equal(h1 * h2 * _dm(se3.hat(delta), ring), h1 * h2 * _dm(se3.hat(ck.prod(J2, delta)), ring), "wrt H2")


@claim("jac:act", r"$\frac{\partial (Hp)}{\partial H} = (-R\tilde p\ \ R)$ (right), "
       r"$\frac{\partial (Hp)}{\partial p} = R$",
       method=r"Generic $H$ (any $3\times 4$ block, no orthogonality needed): $H\tilde\delta\,(p, 1) - "
              r"(-R\tilde p\ \ R)\,\delta$ and $\partial(Rp + o)/\partial p - R$ expand to 0.")
def jac_act():
    H = se3.from_rp(Matrix(3, 3, lambda i, j: sp.Symbol(f"h{i}{j}", real=True)), pz.vector("o"))
    p = pz.vector("p")
    delta = pz.vector("d", 6)
    JH, Jp = jac.act_jacobians(H, p)
    ck.require_zero((H * se3.hat(delta) * Matrix.vstack(p, Matrix([1])))[:3, 0] - JH * delta, "wrt H")
    ck.require_zero(se3.act(H, p).jacobian(p) - Jp, "wrt p")
