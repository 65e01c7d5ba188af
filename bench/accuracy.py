"""Accuracy of the exp/log/Jacobian kernels against a 50-digit mpmath reference.

    python -m bench.accuracy        # the shipped kernels: C double and float, NumPy, CasADi

The reference is the *closed form* of each kernel (sin θ/θ, (1 − cos θ)/θ², ... — never the series)
evaluated with mpmath at ≥ 50 significant digits (more for tiny θ, where the closed forms cancel),
at the exact binary value of the double inputs. For the logarithms the inputs are made from an
exact tangent ω: R = round(exp(ω)) and the reference is ω itself (near θ = π also the other
logarithm ω − 2π n, whichever is nearer: at π both are logarithms).

Error: max |out − ref| over the entries of an output, in ulp of the output's scale
(ulp(max(1, max |ref|)), i.e. relative to the largest entry, and 2⁻⁵² for an O(1) output); the near-π
column also gives the absolute error. Samples: identity, θ ∈ {1e-12, 1e-10, 1e-8, 1e-6, 1e-4}
(small), random θ ∈ (0, π), and θ ∈ {π − 1e-6, π − 1e-9, π − 1e-12, π} (near π).

Backends: :func:`run` takes a dict ``name -> callable(kernel_name, *inputs)`` returning the kernel's
outputs (NumPy arrays shaped like the NumPy backend's: (n,) vectors, (r, c) matrices, a tuple for
several outputs), :func:`generated_backends` gives the shipped ones (C double and float through
:mod:`screwgen.codegen.support.cbridge`, ``screwgen.numpy``, ``screwgen.casadi``).

A ``float`` backend gets float-rounded inputs and is compared with the float-rounded truth at those
inputs, in float ulps (goal ≤ 8); doubles: goal ≤ 4 ulp away from π, ≤ 1e-10 absolute within 1e-6 of π.
"""
from __future__ import annotations

import functools
import inspect
import math
import tempfile
from pathlib import Path

import mpmath as mp
import numpy as np
import sympy as sp

from screwgen.codegen.chapter import kernels_explog as ke
from screwgen.derivations import jacobians as jac
from screwgen.derivations import lie_coefficients as lc
from screwgen.derivations import se3_exp

DPS = 50
SMALL = [1e-12, 1e-10, 1e-8, 1e-6, 1e-4]
NEAR_PI = [math.pi - 1e-6, math.pi - 1e-9, math.pi - 1e-12, math.pi]
CATEGORIES = ("identity", "small", "random", "near π")


# --- the reference: closed forms in mpmath ------------------------------------------------------------



def _ref_exprs(name: str, ins):
    """The closed-form expression of kernel ``name`` on its input matrices (no series, no guards):
    its kernel function with the closed-form coefficients."""
    a = ins
    k = getattr(ke, name)
    if "coefficients" in inspect.signature(k.func).parameters:
        return [k.func(a[0], coefficients=lc.CLOSED)]
    if name == "se3_ad":
        return [se3_exp.ad(a[0])]
    if name == "se3_compose_jacobians":
        return list(jac.compose_jacobians(*a))
    if name == "se3_act_jacobians":
        return list(jac.act_jacobians(*a))
    raise KeyError(name)


@functools.lru_cache(maxsize=None)
def reference(name: str):
    """mpmath callable on the kernel's input arrays (as mp matrices) -> list of mp matrices."""
    k = getattr(ke, name)
    ins = [m for _, m in k.input_symbols()]
    syms = [s for m in ins for s in m if isinstance(s, sp.Symbol)]
    f = sp.lambdify(syms, [sp.Matrix(e) for e in _ref_exprs(name, ins)], modules="mpmath")
    return k, f


def _dps_for(th: float) -> int:
    """Digits enough that the closed forms (which cancel like θ⁴ at worst: E2) keep 50."""
    return DPS + 10 + (int(-4 * math.log10(th)) if 0 < th < 1 else 0)


def ref_eval(name: str, inputs):
    k, f = reference(name)
    th = 0.0
    for a, x in zip(k.inputs, inputs):
        if a.shape.kind in ("angular", "twist"):
            th = float(np.linalg.norm(np.asarray(x, float)[:3]))
    flat = []
    for a, x in zip(k.inputs, inputs):
        x = np.asarray(x, float)
        if a.shape.name == "SE3":
            x = x[:3, :]
        flat += [mp.mpf(float(v)) for v in x.ravel()]
    with mp.workdps(_dps_for(th if th > 0 else 1e-40)):
        if th == 0 and k.inputs[0].shape.kind in ("angular", "twist"):
            flat[0] += mp.mpf("1e-40")  # the closed forms are 0/0 at 0: their limit, to 1e-40
        outs = f(*flat)
        return [np.array([[float(v) for v in row] for row in o.tolist()]) for o in outs]


# --- samples --------------------------------------------------------------------------------------

def _axis(rng):
    n = rng.normal(size=3)
    return n / np.linalg.norm(n)


def angles(category, rng, count=6):
    if category == "identity":
        return [0.0]
    if category == "small":
        return SMALL
    if category == "random":
        return list(rng.uniform(0.0, math.pi, size=count))
    return NEAR_PI


def _mp_exp(T):
    """exp of an exact tangent in mpmath (closed form), as a double 4×4 and the exact p."""
    with mp.workdps(_dps_for(float(np.linalg.norm(T[:3])) or 1.0)):
        return _mp_exp_at(T)


def _mp_exp_at(T):
    w = [mp.mpf(float(x)) for x in T[:3]]
    v = [mp.mpf(float(x)) for x in T[3:]]
    th = mp.sqrt(sum(x * x for x in w))
    W = mp.matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if th == 0:
        A, B, C = mp.mpf(1), mp.mpf(1) / 2, mp.mpf(1) / 6
    else:
        A, B, C = mp.sin(th) / th, (1 - mp.cos(th)) / th**2, (th - mp.sin(th)) / th**3
    R = mp.eye(3) + A * W + B * W * W
    p = (mp.eye(3) + B * W + C * W * W) * mp.matrix(v)
    H = np.eye(4)
    H[:3, :3] = [[float(R[i, j]) for j in range(3)] for i in range(3)]
    H[:3, 3] = [float(p[i]) for i in range(3)]
    return H, p, th


def _other_log(T, p, th):
    """The second logarithm near π: ω' = ω − 2π n, v' = V(ω')⁻¹ p (50 digits)."""
    with mp.workdps(DPS + 10):
        return _other_log_at(T, p, th)


def _other_log_at(T, p, th):
    w = [mp.mpf(float(x)) for x in T[:3]]
    n = [x / th for x in w]
    w2 = [x - 2 * mp.pi * y for x, y in zip(w, n)]
    t2 = 2 * mp.pi - th
    W = mp.matrix([[0, -w2[2], w2[1]], [w2[2], 0, -w2[0]], [-w2[1], w2[0], 0]])
    D = 1 / t2**2 - (1 + mp.cos(t2)) / (2 * t2 * mp.sin(t2))
    v2 = (mp.eye(3) - W / 2 + D * W * W) * p
    return np.array([float(x) for x in w2] + [float(v2[i]) for i in range(3)])


def cases(name: str, category: str, rng):
    """(inputs, reference outputs (list of candidate lists)) for one kernel and one category."""
    k = getattr(ke, name)
    shapes = [a.shape.kind for a in k.inputs]
    out = []
    for th in angles(category, rng):
        w = th * _axis(rng)
        T = np.r_[w, rng.normal(size=3)]
        if name in ("so3_log", "se3_log"):
            H, p, tmp = _mp_exp(T)
            if name == "so3_log":
                refs = [[T[:3]]] + ([[_other_log(T, p, tmp)[:3]]] if th > 3 else [])
                out.append(([H[:3, :3]], refs))
            else:
                refs = [[T]] + ([[_other_log(T, p, tmp)]] if th > 3 else [])
                out.append(([H], refs))
            continue
        if shapes == ["angular"]:
            ins = [w]
        elif shapes == ["twist"]:
            ins = [T]
        elif shapes == ["pose", "pose"]:
            ins = [_mp_exp(T)[0], _mp_exp(np.r_[th * _axis(rng), rng.normal(size=3)])[0]]
        elif shapes == ["pose", "vector"]:
            ins = [_mp_exp(T)[0], rng.normal(size=3)]
        else:
            raise KeyError(shapes)
        out.append((ins, None))
    return out


# --- backends -------------------------------------------------------------------------------------

# --- measurement ----------------------------------------------------------------------------------

def _err(out, ref, eps):
    out = np.asarray(out, np.float64).reshape(ref.shape)
    if not np.all(np.isfinite(out)):
        return math.inf, math.inf
    scale = max(1.0, float(np.max(np.abs(ref))))
    ulp = 2.0 ** (math.floor(math.log2(scale))) * eps
    a = float(np.max(np.abs(out - ref)))
    return a / ulp, a


def measure(name, backend, precision="double", seed=0):
    """{category: (max ulp, max abs)} for one kernel on one backend."""
    eps = 2.0**-52 if precision == "double" else 2.0**-23
    rnd = (lambda x: np.asarray(x, np.float64)) if precision == "double" else \
        (lambda x: np.asarray(np.asarray(x, np.float32), np.float64))
    rng = np.random.default_rng(seed)
    res = {}
    for cat in CATEGORIES:
        worst_u, worst_a = 0.0, 0.0
        for ins, refs in cases(name, cat, rng):
            ins = [rnd(x) for x in ins]
            if refs is None:
                refs = [ref_eval(name, ins)]
            else:
                refs = [[np.asarray(r, float).reshape(-1, 1) for r in cand] for cand in refs]
            got = backend(name, *ins)
            got = list(got) if isinstance(got, tuple) else [got]
            best_u, best_a = math.inf, math.inf
            for cand in refs:
                u_a = [_err(g, rnd(r) if precision == "float" else r, eps) for g, r in zip(got, cand)]
                u, a = max(x[0] for x in u_a), max(x[1] for x in u_a)
                if u < best_u:
                    best_u, best_a = u, a
            worst_u, worst_a = max(worst_u, best_u), max(worst_a, best_a)
        res[cat] = (worst_u, worst_a)
    return res


def run(backends: dict, precision: dict | None = None, kernels=None) -> str:
    """The markdown table of max errors (ulp of the output scale) per kernel and backend."""
    precision = precision or {}
    names = kernels or [k.name for k in _kernels()]
    lines = ["| kernel | backend | identity | θ ∈ [1e-12, 1e-4] | random | θ ∈ [π − 1e-6, π] | abs. near π |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    for name in names:
        for bname, fn in backends.items():
            r = measure(name, fn, precision.get(bname, "double"))
            cells = [f"{r[c][0]:.2f}" for c in CATEGORIES]
            lines.append(f"| `{name}` | {bname} | " + " | ".join(cells) + f" | {r['near π'][1]:.1e} |")
    return "\n".join(lines)


def _kernels():
    from screwgen.codegen.model.registry import kernels_of
    return kernels_of(ke)


def generated_backends(workdir: str | Path) -> tuple[dict, dict]:
    """The shipped kernels: C double and float (generated/c compiled here), screwgen.numpy (its
    compiled loops, and pure NumPy) and screwgen.casadi, as ``name -> callable(kernel_name,
    *inputs)``, and their precisions."""
    import casadi as ca

    import screwgen.casadi as sgc
    import screwgen.numpy as sgn
    from screwgen.codegen.support.cbridge import CLibrary

    root = Path(__file__).resolve().parents[1]
    ks = {k.name: k for k in _kernels()}
    lib = CLibrary.build(root / "generated" / "c" / "screwgen.c", list(ks.values()), workdir)

    def casadi(name, *ins):
        f = getattr(sgc, name)
        outs = f(*[ca.DM(np.asarray(x).reshape(a.shape.rows, a.shape.cols)) for x, a in zip(ins, ks[name].inputs)])
        outs = outs if isinstance(outs, tuple) else (outs,)
        res = [np.asarray(o.full()).reshape(a.shape.numpy_shape) for o, a in zip(outs, ks[name].outputs)]
        return res[0] if len(res) == 1 else tuple(res)

    def numpy_pure(name, *ins):
        with sgn.use_compiled_loops(False):
            return getattr(sgn, name)(*ins)

    backends = {
        "C double": lambda name, *ins: lib.call(ks[name], *ins),
        "C float": lambda name, *ins: lib.call(ks[name], *ins, single=True),
        "NumPy": lambda name, *ins: getattr(sgn, name)(*ins),  # the compiled loops
        "NumPy, pure": numpy_pure,
        "CasADi": casadi,
    }
    return backends, {"C float": "float"}


def main() -> str:
    """The accuracy section of BENCHMARKS.md: every exp/log/Jacobian kernel in every backend."""
    with tempfile.TemporaryDirectory() as d:
        backends, precision = generated_backends(d)
        table = run(backends, precision)
    return ("Max error in ulp of the output's scale against a ≥ 50-digit mpmath evaluation of the "
            "closed forms (module docstring of `bench/accuracy.py`); C float in float ulps against "
            "the float-rounded truth at float-rounded inputs. Goals: ≤ 4 ulp in double away from π, "
            "≤ 1e-10 absolute within 1e-6 of π, ≤ 8 float ulps.\n\n" + table)


if __name__ == "__main__":
    print(main())
