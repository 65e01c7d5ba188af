"""Exact first and second derivatives of the exp, log and Jacobian kernels, through CasADi, near θ = 0.

CasADi's ``jacobian`` and ``hessian`` of each kernel, at θ ∈ {0, 1e-17, 1e-12, 1e-8, 1e-4, 1, π − 1e-6},
against a high-precision reference: the kernel function assembled with its scalar coefficients
(A, B, C, D, E1, E2 of x = θ², and the log's θ/‖s‖ = F(y, c)) left as unknown functions, differentiated
exactly by SymPy with the chain rule, and evaluated in mpmath at 40 digits with the coefficients' own
derivatives computed from their closed forms (mpmath, or their exact Taylor series where the closed
forms are 0/0). A guarded closed form that cancels (its derivative off by ≈ ε/θ⁴) or a guard that
hides the dependence on x at θ = 0 fails here; relative error ≤ 1e-8 of the largest entry.
"""
from __future__ import annotations

import functools
import inspect
import math

import casadi as ca
import mpmath
import numpy as np
import pytest
import sympy as sp

from harness import BY_NAME, KERNELS, casadi_function
from screwgen.derivations import lie_coefficients as lc

THETAS = (0.0, 1e-17, 1e-12, 1e-8, 1e-4, 1.0, math.pi - 1e-6)
RTOL = 1e-8
DPS = 40

#: The kernels assembled from scalar coefficients: their functions take ``coefficients``.
KERNEL_FUNCTIONS = {k.name: k.func for k in KERNELS if "coefficients" in inspect.signature(k.func).parameters}


# --------------------------------------------------------------------------------------------
# the reference: the kernel function with its coefficients as unknowns, in second-order
# forward-mode arithmetic (value, gradient, Hessian); the coefficients' derivatives in mpmath
# --------------------------------------------------------------------------------------------

class Jet:
    """A number with its gradient and Hessian with respect to the n inputs (exact arithmetic rules)."""

    __slots__ = ("v", "g", "h")

    def __init__(self, v, g, h):
        self.v, self.g, self.h = v, g, h

    @staticmethod
    def const(c, n):
        return Jet(float(c), np.zeros(n), np.zeros((n, n)))

    def _lift(self, o):
        return o if isinstance(o, Jet) else Jet.const(o, len(self.g))

    def chain(self, f0, f1, f2):
        """f(self) from f, f', f'' at self.v."""
        return Jet(f0, f1 * self.g, f1 * self.h + f2 * np.outer(self.g, self.g))

    def __add__(self, o):
        o = self._lift(o)
        return Jet(self.v + o.v, self.g + o.g, self.h + o.h)

    __radd__ = __add__

    def __neg__(self):
        return Jet(-self.v, -self.g, -self.h)

    def __sub__(self, o):
        return self + (-self._lift(o))

    def __rsub__(self, o):
        return self._lift(o) - self

    def __mul__(self, o):
        o = self._lift(o)
        return Jet(self.v * o.v, self.v * o.g + o.v * self.g,
                   self.v * o.h + o.v * self.h + np.outer(self.g, o.g) + np.outer(o.g, self.g))

    __rmul__ = __mul__

    def reciprocal(self):
        v = self.v
        return self.chain(1 / v, -1 / v**2, 2 / v**3)

    def __truediv__(self, o):
        return self * self._lift(o).reciprocal()

    def __rtruediv__(self, o):
        return self._lift(o) * self.reciprocal()

    def __pow__(self, e):
        e = float(e)
        v = self.v
        return self.chain(v**e, e * v**(e - 1), e * (e - 1) * v**(e - 2))

    def _cmp(self, o):
        return self.v, (o.v if isinstance(o, Jet) else o)

    def __lt__(self, o): a, b = self._cmp(o); return a < b
    def __le__(self, o): a, b = self._cmp(o); return a <= b
    def __gt__(self, o): a, b = self._cmp(o); return a > b
    def __ge__(self, o): a, b = self._cmp(o); return a >= b
    def __eq__(self, o): a, b = self._cmp(o); return a == b
    __hash__ = None


def _sqrt(a):
    r = math.sqrt(a.v)
    return a.chain(r, 1 / (2 * r), -1 / (4 * r**3))


def _sin(a):
    return a.chain(math.sin(a.v), math.cos(a.v), -math.sin(a.v))


def _cos(a):
    return a.chain(math.cos(a.v), -math.sin(a.v), -math.cos(a.v))


def _tan(a):
    t = math.tan(a.v)
    return a.chain(t, 1 + t * t, 2 * t * (1 + t * t))


def _atan2(y, x):
    """atan2 with its exact partial derivatives (−x… / r², …)."""
    n = len((y if isinstance(y, Jet) else x).g)
    y, x = (a if isinstance(a, Jet) else Jet.const(a, n) for a in (y, x))
    r2 = x.v**2 + y.v**2
    dy, dx = x.v / r2, -y.v / r2
    dyy, dxx, dxy = -2 * x.v * y.v / r2**2, 2 * x.v * y.v / r2**2, (y.v**2 - x.v**2) / r2**2
    g = dy * y.g + dx * x.g
    h = (dy * y.h + dx * x.h + dyy * np.outer(y.g, y.g) + dxx * np.outer(x.g, x.g)
         + dxy * (np.outer(x.g, y.g) + np.outer(y.g, x.g)))
    return Jet(math.atan2(y.v, x.v), g, h)


def _max(*xs):
    return max(xs, key=lambda a: a.v if isinstance(a, Jet) else a)


def _numbers_too(f, plain):
    """f for Jets, ``plain`` (math's) for numbers (a guard's constant branch)."""
    return lambda a: f(a) if isinstance(a, Jet) else plain(a)


_JET_FUNCS = {"sqrt": _numbers_too(_sqrt, math.sqrt), "sin": _numbers_too(_sin, math.sin),
              "cos": _numbers_too(_cos, math.cos), "tan": _numbers_too(_tan, math.tan),
              "atan2": _atan2, "Max": _max, "max": _max}


class Unknowns:
    """A coefficient provider whose coefficients are symbols, their arguments recorded, so that
    :func:`reference` can give each the value and derivatives of the exact function."""

    def __init__(self):
        self.args: dict[str, tuple] = {}

    def _f(self, name, *args):
        args = tuple(sp.sympify(a) for a in args)
        assert self.args.setdefault(name, args) == args, f"{name} called with two arguments"
        return sp.Symbol(f"coef_{name}", real=True)

    def A(self, x): return self._f("A", x)
    def B(self, x): return self._f("B", x)
    def C(self, x): return self._f("C", x)
    def C_wide(self, x): return self._f("C_wide", x)
    def D(self, x, th=None, cot_half=None, near=None):
        if cot_half is None:
            return self._f("D", x)
        # the kernel's main form from cot(θ/2) of the matrix (se3_log) is exact in its own right, and
        # differs from D(θ²) off SO(3): the reference follows the kernel's extension there
        return sp.Piecewise((self._f("D", x), x < lc.NEAR), ((1 - th / 2 * cot_half) / x, True))
    def E1(self, x): return self._f("E1", x)
    def E2(self, x): return self._f("E2", x)
    def F(self, y, c, th=None): return self._f("F", y, c)


@functools.lru_cache(maxsize=None)
def reference_functions(name: str):
    """The kernel function on symbolic inputs with unknown coefficients, lambdified for Jets."""
    k = BY_NAME[name]
    ins, mats = [], []
    for a in k.inputs:
        s = a.shape
        m = sp.Matrix(s.rows, s.cols, lambda i, j: sp.Symbol(f"{a.name}_{i}_{j}", real=True))
        for fi, fj, fv in s.fixed:
            m[fi, fj] = fv
        mats.append(m if s.cols > 1 else m[:, 0])
        ins += [e for e in m if isinstance(e, sp.Symbol)]
    unknowns = Unknowns()
    out = KERNEL_FUNCTIONS[name](*mats, coefficients=unknowns)
    outs = list(out)
    names = sorted(unknowns.args)
    coef_syms = [sp.Symbol(f"coef_{n}", real=True) for n in names]
    modules = [_JET_FUNCS, "math"]
    f = sp.lambdify(ins + coef_syms, outs, modules=modules)
    args = {n: sp.lambdify(ins, list(unknowns.args[n]), modules=modules) for n in names}
    return ins, names, args, f


# --- the coefficients' derivatives in high precision ---------------------------------------------

_CLOSED = {
    "A": lambda t: mpmath.sin(t) / t,
    "B": lambda t: (1 - mpmath.cos(t)) / t**2,
    "C": lambda t: (t - mpmath.sin(t)) / t**3,
    "D": lambda t: 1 / t**2 - (1 + mpmath.cos(t)) / (2 * t * mpmath.sin(t)),
}
_CLOSED["C_wide"] = _CLOSED["C"]
_DERIVED = {"E1": "B", "E2": "C"}  # E1 = 2 dB/dx, E2 = 2 dC/dx


@functools.lru_cache(maxsize=None)
def _series(name: str, n: int = 14):
    """Exact Taylor coefficients in x = θ² of a closed form (SymPy series in θ)."""
    t = sp.Symbol("t", positive=True)
    closed = {"A": sp.sin(t) / t, "B": (1 - sp.cos(t)) / t**2, "C": (t - sp.sin(t)) / t**3,
              "D": 1 / t**2 - (1 + sp.cos(t)) / (2 * t * sp.sin(t))}[name]
    s = sp.series(closed, t, 0, 2 * n).removeO()
    return [sp.Rational(s.coeff(t, 2 * i)) for i in range(n)]


def _x_derivative(name: str, x, order: int):
    """d^order/dx^order of coefficient ``name`` at x = θ² ≥ 0."""
    if name in _DERIVED:
        return 2 * _x_derivative(_DERIVED[name], x, order + 1)
    base = "C" if name == "C_wide" else name
    if x < mpmath.mpf("1e-2"):
        a = _series(base)
        return sum(mpmath.mpf(a[i].p) / a[i].q * math.prod(range(i - order + 1, i + 1)) * x**(i - order)
                   for i in range(order, len(a)))
    return mpmath.diff(lambda z: _CLOSED[base](mpmath.sqrt(z)), x, order)


def _F_derivative(y, c, i: int, j: int):
    """∂^i_y ∂^j_c of F(y, c) = atan2(√y, c)/√y."""
    if c > 0 and y < c**2 / 4:  # its series Σ (−1)^k y^k / ((2k + 1) c^(2k+1)), term by term
        def ff(a, m):  # the falling factorial a (a − 1) … (a − m + 1)
            return math.prod(range(a - m + 1, a + 1)) if m else 1
        return sum((-1)**k / mpmath.mpf(2 * k + 1) * ff(k, i) * y**(k - i)
                   * ff(-2 * k - 1, j) * c**(-2 * k - 1 - j) for k in range(i, 50))
    return mpmath.diff(lambda a, b: mpmath.atan2(mpmath.sqrt(a), b) / mpmath.sqrt(a), (y, c), (i, j))


def _coefficient(name: str, args):
    """The coefficient ``name`` at its arguments (Jets): value and derivatives of the exact function."""
    if name == "F":
        y, c = args
        with mpmath.workdps(DPS):
            d = {(i, j): float(_F_derivative(mpmath.mpf(y.v), mpmath.mpf(c.v), i, j))
                 for i in range(3) for j in range(3) if i + j <= 2}
        g = d[1, 0] * y.g + d[0, 1] * c.g
        h = (d[1, 0] * y.h + d[0, 1] * c.h + d[2, 0] * np.outer(y.g, y.g) + d[0, 2] * np.outer(c.g, c.g)
             + d[1, 1] * (np.outer(y.g, c.g) + np.outer(c.g, y.g)))
        return Jet(d[0, 0], g, h)
    (x,) = args
    with mpmath.workdps(DPS):
        xv = mpmath.mpf(max(x.v, 0.0))
        return x.chain(*(float(_x_derivative(name, xv, k)) for k in range(3)))


def reference(name: str, inputs):
    """(value, Jacobian, Hessian) of kernel ``name`` at the flat inputs, in float64."""
    ins, names, args, f = reference_functions(name)
    n = len(ins)
    xs = []
    for i, v in enumerate(inputs):
        x = Jet.const(v, n)
        x.g[i] = 1.0
        xs.append(x)
    coefs = [_coefficient(c, [a if isinstance(a, Jet) else Jet.const(a, n) for a in args[c](*xs)])
             for c in names]
    outs = [o if isinstance(o, Jet) else Jet.const(o, n) for o in f(*xs, *coefs)]
    return (np.array([o.v for o in outs]), np.array([o.g for o in outs]), np.array([o.h for o in outs]))


# --------------------------------------------------------------------------------------------
# CasADi, and the points
# --------------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def _casadi_derivative_function(name: str) -> ca.Function:
    """x -> (y, dy/dx, d²y_i/dx² row by row) over the kernel's free input entries (row-major)."""
    k = BY_NAME[name]
    f = casadi_function(k)
    syms, args, free = [], [], []
    for a in k.inputs:
        s = a.shape
        X = ca.SX.sym(a.name, s.rows, s.cols)
        fixed = {(fi, fj) for fi, fj, _ in s.fixed}
        Xf = ca.SX(X)
        for fi, fj, fv in s.fixed:
            Xf[fi, fj] = fv
        args.append(Xf)
        # row-major order of the free entries, as the reference's inputs
        free += [X[i, j] for i in range(s.rows) for j in range(s.cols) if (i, j) not in fixed]
        syms.append(X)
    x = ca.vertcat(*free)
    outs = f(*args)
    outs = outs if isinstance(outs, (tuple, list)) else [outs]
    y = ca.vertcat(*[ca.reshape(o.T, -1, 1) for o in outs])  # row-major, as the reference
    J = ca.jacobian(y, x)
    H = ca.vertcat(*[ca.reshape(ca.hessian(y[i], x)[0], 1, -1) for i in range(y.shape[0])])
    return ca.Function("g", [x], [y, J, H])


def casadi_derivatives(name: str, inputs):
    v, Jv, Hv = (np.array(m) for m in _casadi_derivative_function(name)(np.asarray(inputs, dtype=float)))
    n = Jv.shape[1]
    return v[:, 0], Jv, Hv.reshape(-1, n, n)


def _rotation(axis, th):
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    with mpmath.workdps(40):  # a rotation correctly rounded, even at θ = 1e-17
        Km = mpmath.matrix(K.tolist())
        R = mpmath.eye(3) + mpmath.sin(th) * Km + (1 - mpmath.cos(th)) * Km * Km
        return np.array([[float(R[i, j]) for j in range(3)] for i in range(3)])


def point(name: str, th: float) -> np.ndarray:
    rng = np.random.default_rng(int(th * 1e3) % 97)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    v = rng.normal(size=3)
    if name == "so3_log":
        return _rotation(axis, th).reshape(-1)
    if name == "se3_log":
        return np.concatenate([np.c_[_rotation(axis, th), v].reshape(-1)])
    w = th * axis
    return w if BY_NAME[name].inputs[0].shape.size == 3 else np.concatenate([w, v])


def _check(what, got, ref):
    scale = float(np.max(np.abs(ref)))
    err = float(np.max(np.abs(got - ref)))
    assert np.all(np.isfinite(got)), f"{what}: not finite"
    assert err <= RTOL * max(scale, 1e-300), f"{what}: max error {err:.3g} against scale {scale:.3g}"
    return err / max(scale, 1e-300)


@pytest.mark.parametrize("th", THETAS, ids=[f"{t:g}" for t in THETAS])
@pytest.mark.parametrize("name", sorted(KERNEL_FUNCTIONS))
def test_casadi_derivatives_match_the_high_precision_reference(name, th):
    x = point(name, th)
    v, J, H = casadi_derivatives(name, x)
    rv, rJ, rH = reference(name, x)
    _check(f"{name} at θ = {th:g}: value", v, rv)
    _check(f"{name} at θ = {th:g}: first derivatives", J, rJ)
    _check(f"{name} at θ = {th:g}: second derivatives", H, rH)


@pytest.mark.parametrize("name", ["so3_log", "se3_log"])
def test_log_jacobian_at_pi_is_the_limit_from_below(name):
    """At θ = π the log is ±π n (discontinuous): the kernel returns π n with n_k > 0 for the largest
    R_kk, and CasADi's Jacobian there is the limit θ → π⁻ about that same n (θ = atan2(2 sin θ, c)
    with 2 sin θ = sign(s_k) s·u/‖u‖, differentiable at s = 0), within 1e-6 of it at π − 1e-9."""
    rng = np.random.default_rng(3)
    for _ in range(3):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        n *= np.sign(n[np.argmax(np.abs(n))])
        p = rng.normal(size=3)
        at_pi = 2 * np.outer(n, n) - np.eye(3)
        below = _rotation(n, math.pi - 1e-9)
        xs = [R.reshape(-1) if name == "so3_log" else np.c_[R, p].reshape(-1) for R in (at_pi, below)]
        (v0, J0, _), (v1, J1, _) = (casadi_derivatives(name, x) for x in xs)
        assert np.allclose(v0[:3], math.pi * n, atol=1e-15), f"{name}: log at π is {v0[:3]}, not π n"
        err = float(np.max(np.abs(J0 - J1)))
        assert err <= 1e-6 * float(np.max(np.abs(J1))), f"{name}: Jacobian at π off its limit by {err:.3g}"
