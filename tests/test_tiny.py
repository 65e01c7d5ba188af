"""Tiny but finite inputs, and floating-point exceptions on valid input.

* screw_axis / wrench_axis for |ω| (|F|) from just above the smallest normal number up to 1e200
  (float: 1e-37 … 1e30), and pure translations / torques with tiny or huge v (τ), against the
  formulas evaluated in mpmath at 50 digits, in every backend; CasADi's derivatives finite there.
* Every kernel on every valid sample set raises none of FE_DIVBYZERO, FE_INVALID, FE_OVERFLOW in
  C (double and float): a guard that keeps an unselected branch finite must also keep it quiet.
  (Underflow and inexact are the ordinary results of rounding and are not checked.)
* exp and the Jacobians are defined while θ² = w·w is finite (|w| < 1.3e154 in double, 1.8e19 in
  float): below that bound the result is a finite rotation, above it every entry is NaN (never a
  finite wrong number).
"""
from __future__ import annotations

import ctypes
import shutil
import subprocess

import casadi as ca
import mpmath
import numpy as np
import pytest

from harness import BY_NAME, KERNEL_IDS, KERNELS, WAYS, as_tuple, casadi_function
from screwgen.codegen.support.samples import SAMPLE_SETS, samples

AXES = ("screw_axis", "wrench_axis")
TINY_DOUBLE = (2.3e-308, 1e-200, 1.6e-162, 3e-158, 7.1e-155, 1e-150, 1e200)
TINY_FLOAT = (1.2e-38, 1e-30, 2.8e-23, 1e-21, 5.0e-20, 1e-18, 1e30)


def _split(name, X):
    """(u, m) of screw_axis (T = (ω, v)) or wrench_axis (W = (τ, F): u = F, m = τ)."""
    return (X[:3], X[3:]) if name == "screw_axis" else (X[3:], X[:3])


def _join(name, u, m):
    return np.concatenate([u, m] if name == "screw_axis" else [m, u])


def reference(name, X):
    """Point, direction, pitch from the formulas of Thm 1 / Thm 2 in mpmath (50 digits)."""
    with mpmath.workdps(50):
        u, m = (mpmath.matrix([mpmath.mpf(float(x)) for x in y]) for y in _split(name, X))
        uu = sum(x * x for x in u)
        if uu == 0:
            mm = mpmath.sqrt(sum(x * x for x in m))
            d = [x / mm for x in m] if mm else [0, 0, 0]
            return np.zeros(3), np.array([float(x) for x in d]), (np.inf if mm else 0.0)
        cross = [u[1] * m[2] - u[2] * m[1], u[2] * m[0] - u[0] * m[2], u[0] * m[1] - u[1] * m[0]]
        r = [x / uu for x in cross]
        d = [x / mpmath.sqrt(uu) for x in u]
        lam = sum(a * b for a, b in zip(u, m)) / uu
        return (np.array([float(x) for x in r]), np.array([float(x) for x in d]), float(lam))


def _cases(name, sizes, rng):
    out = []
    for s in sizes:
        u = rng.normal(size=3)
        out.append(_join(name, s * u / np.linalg.norm(u), rng.normal(size=3)))
        out.append(_join(name, np.array([s, 0.0, 0.0]), rng.normal(size=3)))  # one entry only
        out.append(_join(name, np.zeros(3), s * rng.normal(size=3)))  # pure translation / torque
    out.append(np.zeros(6))
    return out


def _assert_matches(name, got, X, rtol, what):
    ref = reference(name, X)
    for o, g, r in zip(("point", "direction", "pitch"), as_tuple(got), ref):
        g, r = np.asarray(g, float), np.asarray(r, float)
        assert np.array_equal(np.isinf(g), np.isinf(r)) and np.all(g[np.isinf(g)] == r[np.isinf(r)]), \
            f"{name} {what}: {o} = {g}, expected {r} at {X}"
        fin = np.isfinite(r)
        assert np.all(np.isfinite(g[fin])), f"{name} {what}: {o} = {g}, expected {r} at {X}"
        scale = max(float(np.max(np.abs(r[fin]), initial=0.0)), 1e-300)
        err = float(np.max(np.abs(g[fin] - r[fin]), initial=0.0))
        assert err <= rtol * scale, f"{name} {what}: {o} = {g}, expected {r} (error {err:.3g}) at {X}"


@pytest.mark.parametrize("name", AXES)
def test_axis_of_tiny_and_huge_vectors_in_every_backend(name):
    k = BY_NAME[name]
    rng = np.random.default_rng(5)
    doubles, floats = _cases(name, TINY_DOUBLE, rng), _cases(name, TINY_FLOAT, rng)
    for way in WAYS:
        for X in floats if way.single else doubles:
            if way.single:
                X = X.astype(np.float32).astype(np.float64)
            _assert_matches(name, way.call(k, X), X, 3e-6 if way.single else 1e-14, way.label)


@pytest.mark.parametrize("name", AXES)
def test_casadi_derivatives_of_the_axis_are_finite(name):
    """d(point, direction, pitch)/dX finite for small, ordinary and huge ω and at ω = 0 (where the
    pitch jumps to +∞ and its derivative within the branch, 0, is what CasADi returns). The
    derivative of the point is ≈ |v|/|ω|², itself beyond the largest double for |ω| < 1e-154."""
    k = BY_NAME[name]
    f = casadi_function(k)
    X = ca.SX.sym("X", 6)
    J = ca.Function("J", [X], [ca.jacobian(ca.vertcat(*[ca.vec(o) for o in as_tuple(f(X))]), X)])
    for Xv in _cases(name, (1e-150, 1e-100, 1e-8, 1.0, 1e100, 1e200), np.random.default_rng(6)):
        d = np.array(J(Xv))
        assert np.all(np.isfinite(d)), f"{name}: non-finite CasADi derivative at {Xv}:\n{d}"


# --------------------------------------------------------------------------------------------
# floating-point exception flags
# --------------------------------------------------------------------------------------------

_FENV = r"""
#include <fenv.h>
#define WATCHED (FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW)
void fe_clear(void) { feclearexcept(FE_ALL_EXCEPT); }
int fe_raised(void) { return fetestexcept(WATCHED); }
int fe_divbyzero(void) { return FE_DIVBYZERO; }
int fe_invalid(void) { return FE_INVALID; }
int fe_overflow(void) { return FE_OVERFLOW; }
"""


@pytest.fixture(scope="module")
def fenv(tmp_path_factory):
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` on PATH")
    d = tmp_path_factory.mktemp("fenv")
    (d / "fenv.c").write_text(_FENV)
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-o", str(d / "libfenv.so"), str(d / "fenv.c"), "-lm"],
                   check=True)
    lib = ctypes.CDLL(str(d / "libfenv.so"))
    lib.fe_raised.restype = ctypes.c_int
    return lib


def _flag_names(lib, flags):
    return [n for n in ("divbyzero", "invalid", "overflow") if flags & getattr(lib, f"fe_{n}")()]


def _raised(lib, c_library, k, inputs, single):
    dt = np.float32 if single else np.float64
    ins = [np.ascontiguousarray(x, dtype=dt).reshape(-1) for x in inputs]
    outs = [np.zeros(a.shape.size, dtype=dt) for a in k.outputs]
    lib.fe_clear()
    c_library.call_raw(k, ins + outs, single)
    return lib.fe_raised()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("k", KERNELS, ids=KERNEL_IDS)
def test_no_floating_point_exception_on_valid_input(k, single, fenv, c_library):
    cases = [(s, x) for s in SAMPLE_SETS for x in samples(k, s)]
    if k.name in AXES:
        sizes = TINY_FLOAT if single else TINY_DOUBLE
        cases += [("tiny", (X,)) for X in _cases(k.name, sizes, np.random.default_rng(7))]
    for set_name, inputs in cases:
        flags = _raised(fenv, c_library, k, inputs, single)
        assert not flags, (f"{k.name} ({'float' if single else 'double'}, {set_name}): raised "
                           f"{_flag_names(fenv, flags)} on valid input {inputs}")


def test_the_flag_check_sees_a_division_by_zero(fenv, c_library):
    """The check itself: so3_exp of a w whose θ² overflows raises FE_OVERFLOW."""
    flags = _raised(fenv, c_library, BY_NAME["so3_exp"], (np.array([1e200, 0.0, 0.0]),), False)
    assert "overflow" in _flag_names(fenv, flags)


# --------------------------------------------------------------------------------------------
# exp's domain: θ² finite
# --------------------------------------------------------------------------------------------

EXP_LIKE = ("so3_exp", "se3_exp", "so3_left_jacobian", "so3_right_jacobian", "se3_left_jacobian",
            "se3_right_jacobian")


@pytest.mark.parametrize("name", EXP_LIKE)
def test_exp_is_finite_while_theta_squared_is_and_nan_beyond(name, call_c):
    k = BY_NAME[name]
    n = k.inputs[0].shape.size
    axis = np.array([0.48, -0.6, 0.64])
    for single, inside, outside in ((False, (1e100, 1e150, 1.3e154), (1.4e154, 1e200, 1e300)),
                                    (True, (1e10, 1e18, 1.8e19), (1.9e19, 1e30))):
        for th in inside + outside:
            x = np.zeros(n)
            x[:3] = th * axis
            x[3:] = 1.0
            with np.errstate(over="ignore", invalid="ignore"):  # θ² overflows outside the domain
                outs = [(w.label, np.asarray(o)) for w in WAYS if w.single == single
                        for o in as_tuple(w.call(k, x))]
            for label, o in outs:
                if th in inside:
                    assert np.all(np.isfinite(o)), f"{name} ({label}) at |w| = {th:g}: {o}"
                else:
                    assert np.all(np.isnan(o[..., :3, :3] if o.ndim >= 2 else o)), f"{name} ({label}) at |w| = {th:g}: {o}"
            if name == "so3_exp" and th in inside:
                R = np.asarray(as_tuple(call_c(k, x, single=single))[0])
                tol = 1e-6 if single else 1e-14
                assert np.allclose(R @ R.T, np.eye(3), atol=tol), f"{name} at |w| = {th:g}: not a rotation"
