"""The lowering owns the order of evaluation (screwgen.codegen.lowering.order): every sum and product
of the lowered code is a binary node, and the printers only spell it. So C double, NumPy (pure)
and CasADi perform the same floating-point operations in the same order and give bitwise-identical
results, wherever they call the same libm: here on every chapter kernel and a robot's (UR5).

- C is built with ``-ffp-contract=off``: with contraction allowed (GCC's default outside the ISO
  modes, clang's ``on``), a target with FMA (x86-64-v3, Cortex-M4F in float) may fuse a·b + c into
  one rounding, which the other backends do not; ``-std=c99`` alone already implies it for GCC.
- C is rendered with libm's sin and cos (the C backend's ``libm_sincos``): its own runtime sincos
  is a different implementation (accurate, not bitwise glibc's). atan2 in double is always the
  runtime's own (through atan), so C is left out for the kernels that call atan2.
- CasADi: a selected −0 comes out +0 (its SX if_else is a sum of two if_else_zero), so its
  zeros are compared without their sign.
- NumPy's float64 sin, cos, arccos, arctan2 and sqrt are glibc's on this machine (checked first:
  NumPy dispatches some to its own SIMD code on other CPUs); CasADi's SX calls the C library's.

And ``count_ops`` counts that form: the operators of the printed C, counted by bench's op counter,
are the lowering's count, for every chapter and robot kernel.
"""
from __future__ import annotations

import functools
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from harness import ROOT
from robot_support import load_module, robot_file

from screwgen.codegen.backends.c import CBackend
from screwgen.codegen.backends.casadi import CasadiBackend
from screwgen.codegen.backends.casadi.translate import casadi_function
from screwgen.codegen.backends.numpy import NumPyBackend
from screwgen.codegen.chapter import chapter_kernels
from screwgen.codegen.lowering import lower
from screwgen.codegen.lowering.order import binary, is_reciprocal
from screwgen.codegen.output.generate import CHAPTER_TARGET, render
from screwgen.codegen.robots import robot
from screwgen.codegen.support import samples
from screwgen.codegen.support.cbridge import CLibrary

if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))
from bench.op_counter import emitted_ops  # noqa: E402

#: samples per kernel: every sample set, this many from each (a few hundred in all)
PER_SET = 24


def _robot():
    ks, target, _ = robot.load(robot_file("ur_description/urdf/ur5_robot.urdf"), ["tool0"])
    return ks, target


@functools.cache
def built(which: str, tmp: str):
    """(kernels, lowered, the C library, the NumPy module) of the chapter or the robot, rendered
    here with libm's sin and cos in C, the C compiled with -ffp-contract=off."""
    ks, target = (chapter_kernels(), CHAPTER_TARGET) if which == "chapter" else _robot()
    lows = [lower(k) for k in ks]
    files = render(ks, target, lows, backends=(CBackend(frozenset(k.name for k in ks)), NumPyBackend(),
                                               CasadiBackend()))
    out = Path(tmp) / which
    for rel, data in files.items():
        (out / rel).parent.mkdir(parents=True, exist_ok=True)
        (out / rel).write_bytes(data)
    cc = shutil.which("cc")
    assert cc, "no C compiler `cc` on PATH: install gcc (apt-get install gcc)"
    so = out / "lib.so"
    src = out / "c" / f"{target.name}.c"
    subprocess.run([cc, "-O2", "-std=c99", "-ffp-contract=off", "-shared", "-fPIC", "-I", str(src.parent),
                    "-o", str(so), str(src), "-lm"], check=True, capture_output=True)
    mod = load_module(f"order_{which}_np", out / "numpy" / "__init__.py")
    return ks, lows, CLibrary(so, ks, target.prefix), mod


@pytest.fixture(scope="module")
def tmp(tmp_path_factory):
    return str(tmp_path_factory.mktemp("order"))


def _calls(low) -> set[str]:
    exprs = [e for _, e in low.temps] + [e for _, es in low.outputs for e in es]
    return {type(f).__name__ for e in exprs for f in sp.preorder_traversal(e) if not f.is_Atom}


def _inputs(k):
    return [samples.draw(k.inputs, rng, s, i) for s in samples.SAMPLE_SETS
            for rng in [np.random.default_rng([7, samples.SAMPLE_SETS.index(s), sum(map(ord, k.name))])]
            for i in range(PER_SET)]


def _bits(out, signed_zero: bool = True) -> list[np.ndarray]:
    """The outputs' bit patterns, flat per output; ``signed_zero`` False: −0 read as +0."""
    outs = out if isinstance(out, tuple) else (out,)
    return [np.ascontiguousarray(np.asarray(o, dtype=np.float64) + (-0.0 if signed_zero else 0.0)).reshape(-1).view(np.uint64)
            for o in outs]


_FUNCS = {sp.sin: np.sin, sp.cos: np.cos, sp.tan: np.tan, sp.asin: np.arcsin, sp.acos: np.arccos, sp.atan: np.arctan,
          sp.atan2: np.arctan2, sp.exp: np.exp, sp.log: np.log, sp.Abs: np.abs}
_RELATIONS = {sp.StrictLessThan: np.less, sp.LessThan: np.less_equal, sp.StrictGreaterThan: np.greater,
              sp.GreaterThan: np.greater_equal, sp.Equality: np.equal, sp.Unequality: np.not_equal}


class Interpreter:
    """The lowered code's meaning, node by node in float64 (NumPy arrays over the samples, each
    node one IEEE operation): the reference every backend is held to, bitwise."""

    def __init__(self, low, values: dict):
        self.env = {s: np.asarray(v, dtype=np.float64) for s, v in values.items()}
        for t, e in low.temps:
            self.env[t] = self.node(e)
        self.outputs = [[self.node(e) for e in es] for _, es in low.outputs]

    def node(self, e):
        if e in self.env:
            return self.env[e]
        if e.is_Number:
            return np.float64(float(e))
        if e.is_Add:
            a, b = e.args
            return self.node(a) + self.node(b)
        if e.is_Mul:
            a, b = e.args
            if a is sp.S.NegativeOne:
                return -self.node(b)
            if is_reciprocal(a) and not is_reciprocal(b):
                a, b = b, a
            if is_reciprocal(b):  # spelled a division
                return self.node(a) / self.node(b.args[0])
            return self.node(a) * self.node(b)
        if e.is_Pow:
            b, x = e.args
            if x is sp.S.NegativeOne:
                return 1.0 / self.node(b)
            if x == sp.S.Half:
                return np.sqrt(self.node(b))
            return np.power(self.node(b), self.node(x))
        if isinstance(e, sp.Piecewise):
            out = self.node(e.args[-1].expr)
            for ex, c in reversed(e.args[:-1]):
                out = np.where(self.node(c), self.node(ex), out)
            return out
        if isinstance(e, (sp.Max, sp.Min)):  # the printers' NaN-keeping selects; no NaN here
            f = np.maximum if isinstance(e, sp.Max) else np.minimum
            return f.reduce(np.broadcast_arrays(*[self.node(a) for a in e.args]))
        if isinstance(e, (sp.And, sp.Or)):
            f = np.logical_and if isinstance(e, sp.And) else np.logical_or
            return f.reduce(np.broadcast_arrays(*[self.node(a) for a in e.args]))
        if isinstance(e, sp.Not):
            return np.logical_not(self.node(e.args[0]))
        for cls, f in _RELATIONS.items():
            if isinstance(e, cls):
                return f(self.node(e.lhs), self.node(e.rhs))
        if e.func in _FUNCS:
            return _FUNCS[e.func](*[self.node(a) for a in e.args])
        raise TypeError(f"no interpretation of {e.func.__name__}")

    def result(self, k, n: int) -> tuple:
        return tuple(np.stack([np.broadcast_to(v, (n,)) for v in vs], axis=1).reshape((n,) + a.shape.numpy_shape)
                     for vs, a in zip(self.outputs, k.outputs))


def _values(low, batch) -> dict:
    """Each input symbol of ``low`` -> its samples."""
    out = {}
    for (a, m), x in zip(low.inputs, batch):
        flat = np.asarray(x, dtype=np.float64).reshape(len(x), -1)
        for i, sym in enumerate(m):
            if isinstance(sym, sp.Symbol):
                out[sym] = flat[:, i]
    return out


def test_numpy_calls_glibc_here():
    x = np.random.default_rng(0).uniform(-10, 10, 10000)
    u = np.abs(x) / 10
    for f, g, v in ((np.sin, math.sin, x), (np.cos, math.cos, x), (np.arccos, math.acos, u),
                    (np.sqrt, math.sqrt, np.abs(x))):
        assert (f(v) == np.array([g(t) for t in v])).all(), f.__name__
    assert (np.arctan2(x, x[::-1]) == np.array([math.atan2(a, b) for a, b in zip(x, x[::-1])])).all()


@pytest.mark.parametrize("which", ["chapter", "robot"])
def test_lowered_code_is_binary(which, tmp):
    _, lows, _, _ = built(which, tmp)
    for low in lows:
        exprs = [e for _, e in low.temps] + [e for _, es in low.outputs for e in es]
        assert all(binary(e) for e in exprs), low.kernel.name


@pytest.mark.parametrize("which", ["chapter", "robot"])
def test_backends_bitwise_identical(which, tmp):
    """NumPy (pure) and C double compute the lowered code's operations exactly (bitwise, the
    sign of zeros included); CasADi too (built with its on-the-fly simplifications off)."""
    ks, lows, lib, mod = built(which, tmp)
    for k, low in zip(ks, lows):
        xs = _inputs(k)
        n = len(xs)
        batch = [np.stack(col) for col in zip(*xs)]
        with np.errstate(all="ignore"):  # a select's branch not taken may divide by zero
            want = Interpreter(low, _values(low, batch)).result(k, n)
        with mod.use_compiled_loops(False):
            got = {"NumPy pure": (getattr(mod, k.name)(*batch), want, True)}
        if "atan2" not in _calls(low):
            got["C double"] = (lib.call(k, *batch), want, True)
        f = casadi_function(low)
        rows = [f(*[np.asarray(v, dtype=np.float64).reshape(a.shape.rows, a.shape.cols) for a, v in zip(k.inputs, x)])
                for x in xs]
        rows = [r if isinstance(r, (tuple, list)) else (r,) for r in rows]
        cas = tuple(np.stack([np.array(r[i]).reshape(a.shape.numpy_shape) for r in rows])
                    for i, a in enumerate(k.outputs))
        # CasADi's SX if_else(c, a, b) is if_else_zero(c, a) + if_else_zero(!c, b): a selected −0
        # comes out +0, so its zeros are compared without their sign
        got["CasADi"] = (cas, want, False)
        for way, (out, ref, signed) in got.items():
            for a, x, y in zip(k.outputs, _bits(ref, signed), _bits(out, signed)):
                bad = np.flatnonzero(x != y)
                assert bad.size == 0, f"{k.name}: {way} differs from the lowered code's order in {a.name} at {bad.size} entries"


@pytest.mark.parametrize("which", ["chapter", "robot"])
def test_printed_c_counts_as_count_ops(which, tmp):
    ks, lows, _, _ = built(which, tmp)
    target = CHAPTER_TARGET if which == "chapter" else _robot()[1]
    src = (Path(tmp) / which / "c" / f"{target.name}.c").read_text()
    counted = 0
    for k, low in zip(ks, lows):
        if {"Max", "Min"} & _calls(low):
            continue  # a Max or Min counts 1 (a call); C spells it as a NaN-keeping compare and select
        counted += 1
        assert emitted_ops(src, f"{target.prefix}_{k.name}") == low.op_count, k.name
    assert counted >= len(ks) // 2


@pytest.mark.parametrize("which", ["chapter", "robot"])
def test_casadi_graph_is_the_lowered_form(which, tmp):
    """CasADi's Function performs the lowered code's operations, one instruction per node: its
    arithmetic instructions are ``count_ops`` of the code, for every kernel without a select (SX
    spells if_else as two if_else_zero, a not and a sum) and without an output expression written
    twice (C computes −t in each output it is stored in, the CasADi source builds it once)."""
    from bench.op_counts import casadi_arithmetic
    ks, lows, _, _ = built(which, tmp)
    counted = 0
    for k, low in zip(ks, lows):
        outs = [e for _, es in low.outputs for e in es if not e.is_Atom]
        if {"Piecewise", "Max", "Min"} & _calls(low) or len(set(outs)) < len(outs):
            continue
        counted += 1
        assert casadi_arithmetic(casadi_function(low)) == low.op_count, k.name
    assert counted >= len(ks) // 2
