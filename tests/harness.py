"""The test harness: the kernel registry, valid sample inputs, and one caller per backend.

Everything here is generic over the registry (``chapter_kernels()``), so a kernel added to
``codegen/kernels*.py`` is compiled, called and compared without touching the tests.

    call_c(k, *inputs, single=False)   the generated C (ctypes on a shared library built once)
    call_numpy(k, *inputs)             screwgen.numpy (numpy_paths: compiled loops and pure NumPy)
    call_casadi(k, *inputs)            screwgen.casadi, numbers in
    call_sympy(k, *inputs)             the kernel's own SymPy expressions, evaluated in mpmath

All take and return NumPy arrays shaped like the NumPy backend's: a leading batch shape, then the
argument's trailing shape ((), (n,) or (r, c)); several outputs come back as a tuple.

Samples (``samples(k, name)``, :mod:`screwgen.codegen.samples`) are *valid* inputs for the kernel,
drawn by each argument's type: rigid transforms for SE3, rotations for SO3, the rate of a motion
through the argument a rate is declared the rate of (Ṙ = ω̃R, Ḣ = T̃H), skew matrices for so3/se3.
"""
from __future__ import annotations

import functools
from pathlib import Path

import mpmath
import numpy as np
import sympy as sp

from screwgen.codegen import cbridge
from screwgen.codegen import samples as sampling
from screwgen.codegen.chapter import chapter_kernels
from screwgen.codegen.registry import Argument, Kernel

ROOT = Path(__file__).resolve().parents[1]
GENERATED = ROOT / "generated"
C_SOURCE = GENERATED / "c" / "screwgen.c"

KERNELS: list[Kernel] = chapter_kernels()
BY_NAME: dict[str, Kernel] = {k.name: k for k in KERNELS}
KERNEL_IDS = [k.name for k in KERNELS]

# Tolerances relative to the scale of the values compared (see assert_close).
RTOL_DOUBLE = 1e-12
RTOL_FLOAT = 1e-5


# --------------------------------------------------------------------------------------------
# assertions
# --------------------------------------------------------------------------------------------

def assert_close(actual, expected, rtol=RTOL_DOUBLE, scale=None, what="", allow_nan=False):
    """|actual - expected| <= rtol * scale entrywise, scale = max(1, max|expected|) unless given.

    Fails on any NaN (in either array) unless ``allow_nan``, and then only when the NaNs are in
    the same places; infinities must match exactly (same place, same sign)."""
    a = np.asarray(actual, dtype=np.float64)
    e = np.asarray(expected, dtype=np.float64)
    assert a.shape == e.shape, f"{what}: shape {a.shape} != expected {e.shape}"
    na, ne = np.isnan(a), np.isnan(e)
    if not allow_nan:
        assert not na.any(), f"{what}: NaN in actual {a}"
        assert not ne.any(), f"{what}: NaN in expected {e}"
    else:
        assert (na == ne).all(), f"{what}: NaN pattern differs:\n{a}\n{e}"
    ia, ie = np.isinf(a), np.isinf(e)
    assert (ia == ie).all() and (a[ia] == e[ie]).all(), f"{what}: infinities differ:\n{a}\n{e}"
    fin = np.isfinite(e) & np.isfinite(a)
    if scale is None:
        scale = max(1.0, float(np.max(np.abs(e[fin]), initial=0.0)))
    err = float(np.max(np.abs(a[fin] - e[fin]), initial=0.0))
    assert err <= rtol * scale, (f"{what}: max error {err:.3e} > {rtol:.1e} * scale {scale:.3e}\n"
                                 f"actual\n{a}\nexpected\n{e}")


def as_tuple(out) -> tuple:
    return out if isinstance(out, tuple) else (out,)


def assert_outputs_close(k: Kernel, actual, expected, rtol=RTOL_DOUBLE, what="", scale=None):
    actual, expected = as_tuple(actual), as_tuple(expected)
    assert len(actual) == len(expected) == len(k.outputs), what
    for arg, a, e in zip(k.outputs, actual, expected):
        assert_close(a, e, rtol, scale=scale, what=f"{k.name}.{arg.name} {what}")


# --------------------------------------------------------------------------------------------
# samples: screwgen.codegen.samples, keyed by each argument's type (shared with bench/inputs.py)
# --------------------------------------------------------------------------------------------

hat3, hat6, rodrigues, quat_to_rot, rp, unit = (
    sampling.hat3, sampling.hat6, sampling.rodrigues, sampling.quat_to_rot, sampling.rp, sampling.unit)
SAMPLE_SETS = sampling.SAMPLE_SETS
samples = sampling.samples
stack = sampling.stack


# --------------------------------------------------------------------------------------------
# C (screwgen.codegen.cbridge), and the batching the per-sample callers share
# --------------------------------------------------------------------------------------------

compile_shared = cbridge.compile_shared
CLibrary = cbridge.CLibrary
_batched = cbridge.batched


# --------------------------------------------------------------------------------------------
# NumPy, CasADi, SymPy
# --------------------------------------------------------------------------------------------

def call_numpy(k: Kernel, *inputs):
    import screwgen.numpy as sg
    return getattr(sg, k.name)(*inputs)


def numpy_paths(k: Kernel, *inputs) -> list[tuple[str, object]]:
    """The NumPy kernel's result in its compiled loops and in pure NumPy: [(path, result), ...]."""
    import screwgen.numpy as sg
    assert sg._BUILT is not None, "screwgen.numpy's compiled loops are not built: run `make`"
    out = []
    for path in ("compiled", "pure"):
        with sg.use_compiled_loops(path == "compiled"):
            out.append((f"NumPy {path}", getattr(sg, k.name)(*inputs)))
    return out


def casadi_function(k: Kernel):
    import screwgen.casadi as sgc
    return getattr(sgc, k.name)


def casadi_to_numpy(value, a: Argument) -> np.ndarray:
    m = np.array(value, dtype=np.float64)  # a DM: rows x cols
    assert m.shape == (a.shape.rows, a.shape.cols), (a.name, m.shape)
    return m.reshape(a.shape.numpy_shape)


def call_casadi(k: Kernel, *inputs):
    import casadi as ca
    f = casadi_function(k)

    def one(xs):
        dms = [ca.DM(np.asarray(x, dtype=np.float64).reshape(a.shape.rows, a.shape.cols))
               for a, x in zip(k.inputs, xs)]
        res = f(*dms)
        res = res if isinstance(res, (tuple, list)) else (res,)
        return [casadi_to_numpy(r, a) for r, a in zip(res, k.outputs)]

    return _batched(k, inputs, one)


@functools.lru_cache(maxsize=None)
def _sympy_lambda(k: Kernel):
    """The kernel's symbolic outputs (no CSE: the expressions as derived) as one mpmath lambda.
    Cached by the kernel object itself: another kernel of the same name is another function."""
    sym = k.symbolic()
    args = []
    for a, m in sym.inputs:
        args.extend(e for e in m if isinstance(e, sp.Symbol))
    exprs = [e for _, m in sym.outputs for e in m]
    return args, sp.lambdify(args, exprs, modules="mpmath")


def call_sympy(k: Kernel, *inputs, dps: int = 40):
    """Evaluate ``k.symbolic()`` at the inputs, in mpmath with ``dps`` digits (Piecewise included)."""
    _, fn = _sympy_lambda(k)
    sym = k.symbolic()

    def one(xs):
        flat = []
        for (a, m), x in zip(sym.inputs, xs):
            xv = np.asarray(x, dtype=np.float64).reshape(-1)
            flat.extend(mpmath.mpf(float(xv[i])) for i, e in enumerate(m) if isinstance(e, sp.Symbol))
        with mpmath.workdps(dps):
            vals = fn(*flat)
            vals = [float(v) for v in vals]
        res, pos = [], 0
        for a in k.outputs:
            n = a.shape.size
            res.append(np.array(vals[pos:pos + n]).reshape(a.shape.numpy_shape))
            pos += n
        return res

    return _batched(k, inputs, one)


def poses(set_name: str, n: int = 4, seed: int = 0) -> list[np.ndarray]:
    """Rigid transforms from a sample set (4x4, last row 0 0 0 1)."""
    rng = np.random.default_rng([seed, SAMPLE_SETS.index(set_name), 7])
    return [sampling.pose(rng, set_name, i) for i in range(n)]


def vectors(set_name: str, size: int, n: int = 4, seed: int = 0) -> list[np.ndarray]:
    """Generic vectors (twists, wrenches, points) from a sample set."""
    rng = np.random.default_rng([seed, SAMPLE_SETS.index(set_name), 11 + size])
    return [sampling.vector(rng, size, set_name) for _ in range(n)]
