"""The test harness: the kernel registry, valid sample inputs, and one caller per backend.

Everything here is generic over the registry (``chapter_kernels()``), so a kernel added to
``codegen/kernels*.py`` is compiled, called and compared without touching the tests.

    call_c(k, *inputs, single=False)   the generated C (ctypes on a shared library built once)
    call_numpy(k, *inputs)             screwgen.numpy (numpy_paths: compiled loops and pure NumPy)
    call_casadi(k, *inputs)            screwgen.casadi, numbers in
    call_sympy(k, *inputs)             the kernel's own SymPy expressions, evaluated in mpmath

All take and return NumPy arrays shaped like the NumPy backend's: a leading batch shape, then the
argument's trailing shape ((), (n,) or (r, c)); several outputs come back as a tuple.

Samples (``samples(k, name)``) are *valid* inputs for the kernel: rigid transforms for SE3
arguments, rotations for rotation arguments, rates consistent with a motion (Ṙ = ω̃R, Ḣ = T̃H)
for ``*_dot`` arguments, skew matrices where a kernel reads an element of so(3) or se(3).
"""
from __future__ import annotations

import functools
import math
from pathlib import Path

import mpmath
import numpy as np
import sympy as sp

from screwgen.codegen import cbridge
from screwgen.codegen.generate import chapter_kernels
from screwgen.codegen.registry import Argument, Kernel

ROOT = Path(__file__).resolve().parents[1]
GENERATED = ROOT / "generated"
C_SOURCE = GENERATED / "c" / "screwgen.c"

KERNELS: list[Kernel] = chapter_kernels()
BY_NAME: dict[str, Kernel] = {k.name: k for k in KERNELS}
KERNEL_IDS = [k.name for k in KERNELS]

SAMPLE_SETS = ("identity", "near_identity", "random", "large_translation",
               "theta_pi", "theta_pi_minus", "theta_pi_plus")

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
# math used to build samples (independent of screwgen)
# --------------------------------------------------------------------------------------------

def hat3(w):
    w = np.asarray(w, dtype=float)
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def hat6(T):
    M = np.zeros((4, 4))
    M[:3, :3] = hat3(T[:3])
    M[:3, 3] = T[3:]
    return M


def rodrigues(axis, angle) -> np.ndarray:
    """Rotation by ``angle`` about the unit ``axis``."""
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    K = hat3(u)
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def quat_to_rot(q) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def rp(R, p) -> np.ndarray:
    H = np.eye(4)
    H[:3, :3] = R
    H[:3, 3] = p
    return H


def unit(rng) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


# --------------------------------------------------------------------------------------------
# samples
# --------------------------------------------------------------------------------------------

_ANGLE = {"identity": 0.0, "near_identity": 1e-8, "theta_pi": math.pi,
          "theta_pi_minus": math.pi - 1e-9, "theta_pi_plus": math.pi + 1e-9}


def _rotation(rng, set_name, i):
    if set_name in ("random", "large_translation"):
        return quat_to_rot(rng.normal(size=4))
    if set_name == "identity":
        return np.eye(3)
    if set_name == "theta_pi" and i < 3:  # exact rotations by pi about a coordinate axis
        R = -np.eye(3)
        R[i, i] = 1.0
        return R
    return rodrigues(unit(rng), _ANGLE[set_name])


def _translation_scale(set_name):
    return {"identity": 0.0, "near_identity": 1e-8, "large_translation": 1e3}.get(set_name, 1.0)


def _vector(rng, n, set_name, angular=False):
    """A generic vector (point, twist, wrench) for the sample set; ``angular``: a rotation vector,
    which "large translations" leave at ordinary size (its kernels' domain is |w| < 2 pi)."""
    if set_name == "identity":
        return np.zeros(n)
    if set_name == "near_identity":
        return 1e-8 * rng.normal(size=n)
    if set_name == "random":
        return rng.normal(size=n)
    if set_name == "large_translation":
        v = rng.normal(size=n)
        if angular:
            pass
        elif n == 6:
            v[3:] *= 1e3  # the linear part of a twist / the force of a wrench... both large
        else:
            v *= 1e3
        return v
    # theta = pi (and +- 1e-9): a rotation vector of that length, a twist whose angular part is
    angle = _ANGLE[set_name]
    if n == 3:
        return unit(rng) * angle
    if n == 6:
        return np.concatenate([unit(rng) * angle, rng.normal(size=3)])
    return rng.normal(size=n)


def _velocity(rng, set_name):
    """A twist (w, v) for the rates: zero at the identity, tiny near it, large v with large p."""
    if set_name == "identity":
        return np.zeros(6)
    if set_name == "near_identity":
        return 1e-8 * rng.normal(size=6)
    T = rng.normal(size=6)
    if set_name == "large_translation":
        T[3:] *= 1e3
    return T


# How an argument is drawn when its shape alone does not say: (kernel, argument) -> role.
ROLE_TABLE = {
    ("rotation_from_axes", "axes_i"): "rotation",
    ("rotation_from_axes", "axes_j"): "rotation",
    ("so3_vee", "W"): "skew3",
}


def role(k: Kernel, a: Argument) -> str:
    """What kind of value argument ``a`` of ``k`` must be, from its Shape name (and the table)."""
    if (k.name, a.name) in ROLE_TABLE:
        return ROLE_TABLE[(k.name, a.name)]
    s = a.shape
    if s.name == "SE3":
        return "pose"
    if s.name == "SE3Rate" or (a.name.endswith("_dot") and (s.rows, s.cols) in ((3, 3), (4, 4))):
        return "rate"
    if s.name == "SO3" or (s.name == "Mat3" and a.name.startswith("R")):
        return "rotation"
    if s.name == "se3":
        return "skew6"
    if s.scalar:
        return "scalar"
    if s.vector and s.rows == 3 and a.name.startswith("w"):
        return "angular"
    if s.vector:
        return "vector"
    return "matrix"


def _draw(k: Kernel, rng, set_name: str, i: int) -> tuple[np.ndarray, ...]:
    values: dict[str, np.ndarray] = {}
    out = []
    for a in k.inputs:
        r = role(k, a)
        s = a.shape
        if r == "pose":
            v = rp(_rotation(rng, set_name, i), _translation_scale(set_name) * rng.normal(size=3))
        elif r == "rotation":
            v = _rotation(rng, set_name, i)
        elif r == "rate":
            base_name = a.name[:-4] if a.name.endswith("_dot") else None
            if base_name not in values:
                raise AssertionError(f"{k.name}.{a.name}: a rate needs the argument it is the rate of "
                                     "declared before it (add it to ROLE_TABLE)")
            base = values[base_name]
            T = _velocity(rng, set_name)
            v = hat3(T[:3]) @ base if base.shape == (3, 3) else hat6(T) @ base
        elif r == "skew3":
            v = hat3(_vector(rng, 3, set_name))
        elif r == "skew6":
            v = hat6(_vector(rng, 6, set_name))
        elif r == "scalar":
            v = np.array(float(_vector(rng, 1, set_name)[0]) if set_name != "identity" else 1.0)
        elif r in ("vector", "angular"):
            v = _vector(rng, s.rows, set_name, angular=(r == "angular"))
        else:
            v = rng.normal(size=(s.rows, s.cols))
            for fi, fj, fv in s.fixed:
                v[fi, fj] = fv
        v = np.asarray(v, dtype=np.float64).reshape(s.numpy_shape)
        values[a.name] = v
        out.append(v)
    return tuple(out)


def samples(k: Kernel, set_name: str, n: int | None = None, seed: int = 0) -> list[tuple[np.ndarray, ...]]:
    """Valid inputs for ``k`` from one sample set (deterministic for a given seed)."""
    if n is None:
        n = {"identity": 1, "random": 8}.get(set_name, 4)
    rng = np.random.default_rng([seed, SAMPLE_SETS.index(set_name), sum(map(ord, k.name))])
    return [_draw(k, rng, set_name, i) for i in range(n)]


def stack(sample_list: list[tuple[np.ndarray, ...]]) -> tuple[np.ndarray, ...]:
    """A list of input tuples as one batch (leading axis)."""
    return tuple(np.stack(col) for col in zip(*sample_list))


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
def _sympy_lambda(name: str):
    """The kernel's symbolic outputs (no CSE: the expressions as derived) as one mpmath lambda."""
    k = BY_NAME[name] if name in BY_NAME else _EXTRA[name]
    sym = k.symbolic()
    args = []
    for a, m in sym.inputs:
        args.extend(e for e in m if isinstance(e, sp.Symbol))
    exprs = [e for _, m in sym.outputs for e in m]
    return args, sp.lambdify(args, exprs, modules="mpmath")


_EXTRA: dict[str, Kernel] = {}


def call_sympy(k: Kernel, *inputs, dps: int = 40):
    """Evaluate ``k.symbolic()`` at the inputs, in mpmath with ``dps`` digits (Piecewise included)."""
    if k.name not in BY_NAME or BY_NAME[k.name] is not k:
        _EXTRA[k.name] = k
    _, fn = _sympy_lambda(k.name)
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
    return [rp(_rotation(rng, set_name, i), _translation_scale(set_name) * rng.normal(size=3))
            for i in range(n)]


def vectors(set_name: str, size: int, n: int = 4, seed: int = 0) -> list[np.ndarray]:
    """Generic vectors (twists, wrenches, points) from a sample set."""
    rng = np.random.default_rng([seed, SAMPLE_SETS.index(set_name), 11 + size])
    return [_vector(rng, size, set_name) for _ in range(n)]
