"""The test harness: the kernel registry, and the one map from each backend to the ways its
generated code is called (:data:`CALLERS`), which every test comparing the backends iterates.

Everything here is generic over the registry (``chapter_kernels()``), so a kernel added to
``codegen/chapter/kernels*.py`` is compiled, called and compared without touching the tests; a backend
added to :data:`CALLERS` (one line) is compared with SymPy and the other backends by every test
that iterates it.

    CALLERS["c"]        C double and float (ctypes on generated/c/screwgen.c, compiled once)
    CALLERS["numpy"]    screwgen.numpy through its compiled loops and in pure NumPy
    CALLERS["casadi"]   screwgen.casadi, numbers in
    call_sympy(k, *inputs)   the kernel's own SymPy expressions, evaluated in mpmath (the reference)

All take and return NumPy arrays shaped like the NumPy backend's: a leading batch shape, then the
argument's trailing shape ((), (n,) or (r, c)); several outputs come back as a tuple. Valid sample
inputs are :func:`screwgen.codegen.support.samples.samples` (drawn by each argument's type).
"""
from __future__ import annotations

import atexit
import functools
import importlib
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import mpmath
import numpy as np
import sympy as sp

from screwgen.codegen.chapter import chapter_kernels
from screwgen.codegen.model.registry import Argument, Kernel
from screwgen.codegen.support import samples as sampling
from screwgen.codegen.support.cbridge import CLibrary, batched, compile_shared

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
# the backends' callers
# --------------------------------------------------------------------------------------------

@functools.cache
def c_library() -> CLibrary:
    """generated/c/screwgen.c built with ``cc -O2 -shared -fPIC -std=c99``, once per process."""
    if shutil.which("cc") is None:
        raise RuntimeError("no C compiler `cc` on PATH: install gcc (apt-get install gcc)")
    tmp = Path(tempfile.mkdtemp(prefix="screwgen-clib-"))
    atexit.register(shutil.rmtree, tmp, True)
    return CLibrary(compile_shared(C_SOURCE, tmp / "libscrewgen.so"), KERNELS)


def call_c(k: Kernel, *inputs, single: bool = False):
    """sg_k (or sg_k_f, inputs rounded to float) on the inputs."""
    return c_library().call(k, *inputs, single=single)


def call_numpy(k: Kernel, *inputs):
    import screwgen.numpy as sg
    return getattr(sg, k.name)(*inputs)


def call_numpy_path(k: Kernel, *inputs, compiled: bool):
    """screwgen.numpy's kernel through its compiled loops, or in pure NumPy."""
    import screwgen.numpy as sg
    assert sg._BUILT is not None or not compiled, "screwgen.numpy's compiled loops are not built: run `make`"
    with sg.use_compiled_loops(compiled):
        return getattr(sg, k.name)(*inputs)


def numpy_paths(k: Kernel, *inputs) -> list[tuple[str, object]]:
    """The NumPy kernel's result in its compiled loops and in pure NumPy: [(path, result), ...]."""
    return [(w.label, w.call(k, *inputs)) for w in CALLERS["numpy"] if not w.single]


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

    return batched(k, inputs, one)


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

    return batched(k, inputs, one)


def module_caller(name: str) -> Callable:
    """call(k, *inputs) -> the generated module ``name``'s kernel ``k`` on the inputs (a module with
    the NumPy module's calling convention: arrays in, broadcast, arrays out)."""
    def call(k: Kernel, *inputs):
        return getattr(importlib.import_module(name), k.name)(*inputs)
    return call


def _float32(call: Callable) -> Callable:
    """``call`` on the inputs as float32 (the kernel's float version where it has one)."""
    return lambda k, *inputs: call(k, *[np.asarray(x, dtype=np.float32) for x in inputs])


@dataclass(frozen=True)
class Way:
    """One way a backend's generated code runs: a label for messages, whether it computes in float
    (inputs rounded to float; compare with float tolerances), and call(k, *inputs) -> outputs."""

    label: str
    single: bool
    call: Callable


def _numpy(compiled: bool) -> Callable:
    return functools.partial(call_numpy_path, compiled=compiled)


#: backend name (as in screwgen.codegen.backends.BACKENDS) -> the ways its generated code runs.
#: Every test comparing the backends iterates it (:data:`WAYS`), so a backend added here is
#: checked by all of them. The "numpy loops" backend runs as the NumPy module's compiled path.
CALLERS: dict[str, tuple[Way, ...]] = {
    "c": (Way("C double", False, call_c), Way("C float", True, functools.partial(call_c, single=True))),
    "numpy": (Way("NumPy compiled", False, _numpy(True)), Way("NumPy pure", False, _numpy(False)),
              Way("NumPy compiled float32", True, _float32(_numpy(True))),
              Way("NumPy pure float32", True, _float32(_numpy(False)))),
    "casadi": (Way("CasADi", False, call_casadi),),
}
#: backends that another's caller runs
RUN_BY = {"numpy loops": "numpy"}
#: every way of every backend, in the order of CALLERS
WAYS: tuple[Way, ...] = tuple(w for ways in CALLERS.values() for w in ways)
#: the ways that compute in double
DOUBLE_WAYS: tuple[Way, ...] = tuple(w for w in WAYS if not w.single)


def poses(set_name: str, n: int = 4, seed: int = 0) -> list[np.ndarray]:
    """Rigid transforms from a sample set (4x4, last row 0 0 0 1)."""
    rng = np.random.default_rng([seed, sampling.SAMPLE_SETS.index(set_name), 7])
    return [sampling.pose(rng, set_name, i) for i in range(n)]


def vectors(set_name: str, size: int, n: int = 4, seed: int = 0) -> list[np.ndarray]:
    """Generic vectors (twists, wrenches, points) from a sample set."""
    rng = np.random.default_rng([seed, sampling.SAMPLE_SETS.index(set_name), 11 + size])
    return [sampling.vector(rng, size, set_name) for _ in range(n)]
