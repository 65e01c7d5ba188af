"""Expressions of any depth: the lowering's walks do not recurse, it cuts what is deeper than
MAX_DEPTH into temporaries, and a user's module with very deep expressions generates and runs in
every backend."""
from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from screwgen.codegen.lowering import count_ops, cse, undistribute
from screwgen.codegen.lowering.straightline import MAX_DEPTH, height, split_deep

a, b, c, x = sp.symbols("a b c x", real=True)
DEEP = 3000  # levels: far beyond Python's recursion limit of 1000 frames


def _nested(n: int) -> sp.Expr:
    """(((x·a + 1/2)·a + 1/2)·a …) − b: 2n levels (b joins the last sum), n multiplications and
    n + 1 additions."""
    e = x
    for _ in range(n):
        e = sp.Mul(e, a) + sp.Rational(1, 2)
    return e - b


def _inline(temps, outs):
    sub = {}
    for s, e in temps:
        sub[s] = e.xreplace(sub)
    return [o.xreplace(sub) for o in outs]


def test_walks_before_the_cut_do_not_recurse_on_depth():
    """What the lowering runs on a derivation's expressions before they are cut (SymPy's CSE, sort
    keys and printers only ever see the pieces)."""
    e = _nested(DEEP)
    assert height(e) == 2 * DEEP
    assert count_ops(e) == 2 * DEEP + 1
    assert undistribute(e) is e  # no rational factor common to a sum's terms
    # (deep expressions are compared by their counts: SymPy's == recurses too)
    f = e / 3 + c / 3  # a·(…)/3 + 1/6 − b/3 + c/3: 1/3 shared by three terms
    assert count_ops(undistribute(f)) == count_ops(f) - 2 == 2 * DEEP + 3


def test_deep_expressions_are_cut_into_temporaries_of_bounded_depth():
    e = _nested(DEEP)
    defs, (out,) = split_deep((), [e])
    memo: dict = {}
    assert len(defs) >= 2 * DEEP // MAX_DEPTH
    assert max(height(d, memo) for _, d in defs) <= MAX_DEPTH and height(out, memo) <= MAX_DEPTH
    # written back (step by step, as a tiny chain allows), the same expression
    small = _nested(100)
    defs, (out,) = split_deep((), [small])
    assert _inline(defs, [out]) == [small]
    # shallow code is handed on as it is: the same objects
    exprs = [a * b + c, sp.sin(x)]
    assert split_deep((), exprs) == ((), exprs)


def test_the_lowering_of_a_deep_expression_is_its_value():
    e = _nested(DEEP)
    ops, temps, outs = cse([e, 2 * e])
    assert ops <= 2 * DEEP + 8  # 2e = 2a·(…) + 1 − 2b shares the inner sum
    memo: dict = {}
    assert max(height(t, memo) for _, t in temps) <= MAX_DEPTH + 1
    vals = {a: 0.5, b: 0.25, x: 0.75}
    for s, t in temps:
        vals[s] = float(t.xreplace({k: sp.Float(v) for k, v in vals.items() if k in t.free_symbols}))
    want = 0.75
    for _ in range(DEEP):
        want = want * 0.5 + 0.5
    want -= 0.25
    got = [float(o.xreplace({k: sp.Float(v) for k, v in vals.items() if k in o.free_symbols})) for o in outs]
    assert got == pytest.approx([want, 2 * want], rel=1e-12)


DEEP_MODULE = '''\
"""Deep kernels: a recursion written out (no steps), {n} levels each."""
import sympy as sp

from screwgen.codegen import Scalar, Vec3, kernel

N = {n}


@kernel(outputs=("y",))
def nested_sin(x: Scalar) -> Scalar:
    """y = sin(y)/2 + x, N times, from y = x."""
    y = x
    for _ in range(N):
        y = sp.sin(y) / 2 + x
    return y


@kernel(outputs=("y",))
def thirds(c: Vec3) -> Scalar:
    """y = y c0/3 + c1/3 + 1/5, N times, from y = c2 (1/3 shared by two terms: the lowering
    writes (y c0 + c1)/3, one level deeper per step than SymPy stores it)."""
    y = c[2]
    for _ in range(N):
        y = y * c[0] / 3 + c[1] / 3 + sp.Rational(1, 5)
    return y


@kernel(outputs=("p",))
def horner(x: Scalar, c: Vec3) -> Scalar:
    """p = (p c0 + c1) c2 - x, N times, from p = x."""
    p = x
    for _ in range(N):
        p = (p * c[0] + c[1]) * c[2] - x
    return p


@kernel(outputs=("s",))
def wide_sum(c: Vec3) -> Scalar:
    """A sum of 4N products (one line of CasADi source would not compile)."""
    return sp.Add(*[c[k % 3] * c[(k + 1) % 3] * sp.Rational(k + 1, 7) for k in range(4 * N)])
'''


def _reference(x: float, cv: list[float], n: int) -> tuple[float, float, float, float]:
    y = x
    for _ in range(n):
        y = math.sin(y) / 2 + x
    t = cv[2]
    for _ in range(n):
        t = (t * cv[0] + cv[1]) / 3 + 0.2
    p = x
    for _ in range(n):
        p = (p * cv[0] + cv[1]) * cv[2] - x
    s = math.fsum(cv[k % 3] * cv[(k + 1) % 3] * (k + 1) / 7 for k in range(4 * n))
    return y, p, s, t


def _load(name: str, init: Path):
    spec = importlib.util.spec_from_file_location(name, init, submodule_search_locations=[str(init.parent)])
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def test_a_user_module_with_very_deep_expressions_generates_and_runs(tmp_path):
    """1000 levels of nesting in each kernel (beyond Python's recursion limit when walked
    recursively), through ``screwgen generate``: C double and float (the compiled loops), NumPy
    and CasADi agree with the recursion evaluated in Python."""
    n = 1000
    (tmp_path / "deep.py").write_text(DEEP_MODULE.format(n=n))
    exe = Path(sys.executable).parent / "screwgen"
    r = subprocess.run([str(exe), "generate", "deep.py", "--out", "out"], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "compiled loops built" in r.stdout, r.stdout + r.stderr
    out = tmp_path / "out"
    npm = _load("deep_user_np", out / "numpy" / "__init__.py")
    cam = _load("deep_user_ca", out / "casadi" / "__init__.py")
    rng = np.random.default_rng(3)
    xs = rng.uniform(-1, 1, 8)
    cs = rng.uniform(0.4, 0.9, (8, 3))
    want = np.array([_reference(float(xv), list(cv), n) for xv, cv in zip(xs, cs)])
    got_np = [npm.nested_sin(xs), npm.horner(xs, cs), npm.wide_sum(cs), npm.thirds(cs)]
    for k in range(4):
        np.testing.assert_allclose(got_np[k], want[:, k], rtol=1e-12, atol=1e-14)
    x32, c32 = xs.astype(np.float32), cs.astype(np.float32)
    f32 = [npm.nested_sin(x32), npm.horner(x32, c32), npm.wide_sum(c32), npm.thirds(c32)]
    for k in range(4):
        assert f32[k].dtype == np.float32
        np.testing.assert_allclose(f32[k], want[:, k], rtol=2e-4, atol=2e-4)
    for i in range(3):
        got = [float(cam.nested_sin(xs[i])), float(cam.horner(xs[i], cs[i])), float(cam.wide_sum(cs[i])),
               float(cam.thirds(cs[i]))]
        np.testing.assert_allclose(got, want[i], rtol=1e-12, atol=1e-14)
    # the C is what the loops run; every temporary of bounded depth, so the files stay readable
    text = (out / "c" / "deep.c").read_text()
    assert "sg_t" in text and max(line.count("(") for line in text.splitlines()) < 4 * MAX_DEPTH


def _planar_poe(n: int) -> dict:
    """n revolute joints about z through (0.01 i, 0.02 sin i, 0) and a tool 0.1 above the last."""
    S = [[0, 0, 1, 0.02 * math.sin(i), -0.01 * i, 0] for i in range(n)]
    return {"name": f"planar{n}", "frame": "tool", "joints": [f"j{i}" for i in range(n)],
            "M": [[1, 0, 0, 0.01 * n], [0, 1, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]], "S": S}


def test_a_300_joint_chain_generates_and_agrees_with_modern_robotics(tmp_path):
    """A product of 300 exponentials (each link's pose nested in the next, 600 levels written out):
    generated through ``screwgen robot`` with every kernel, NumPy and CasADi agree with Modern
    Robotics' FKinSpace and JacobianSpace."""
    import json

    import modern_robotics as mr

    n = 300
    desc = _planar_poe(n)
    (tmp_path / "chain.json").write_text(json.dumps(desc))
    exe = Path(sys.executable).parent / "screwgen"
    r = subprocess.run([str(exe), "robot", "chain.json", "--out", "out", "--no-build"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    out = tmp_path / "out"
    npm = _load("planar300_np", out / "numpy" / "__init__.py")
    cam = _load("planar300_ca", out / "casadi" / "__init__.py")
    rng = np.random.default_rng(5)
    Q = rng.uniform(-0.3, 0.3, (3, n))
    S = np.array(desc["S"], float).T
    M = np.array(desc["M"], float)
    for q in Q:
        H = mr.FKinSpace(M, S, q)
        J_s = mr.JacobianSpace(S, q)
        J_b = mr.Adjoint(mr.TransInv(H)) @ J_s
        np.testing.assert_allclose(npm.fk(q)[0], H, atol=1e-12)
        for got in (npm.tool_jacobians(q), [np.array(m) for m in cam.tool_jacobians(q)]):
            np.testing.assert_allclose(got[0], H, atol=1e-12)
            np.testing.assert_allclose(got[1], J_s, atol=1e-12)
            np.testing.assert_allclose(got[2], J_b, atol=1e-12)
        q_dot = rng.normal(size=n)
        T_s, T_b = npm.tool_twists(q, q_dot)
        np.testing.assert_allclose(T_s, J_s @ q_dot, atol=1e-11)
        np.testing.assert_allclose(T_b, J_b @ q_dot, atol=1e-11)
