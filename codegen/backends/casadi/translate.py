"""SymPy to CasADi: each lowered kernel becomes one ``casadi.Function`` over SX.

Inputs and outputs keep their names and shapes (a vector is n x 1, a scalar 1 x 1, a matrix r x c);
the Function is serialised to ``casadi/<kernel>.casadi`` and ``casadi/__init__.py`` loads them by
kernel name. The expression graph is built from the same CSE temporaries as the C and NumPy code.
"""
from __future__ import annotations

import os
import tempfile

import casadi as ca
import sympy as sp

from ...lowering import Lowered

_FUNCS = {
    sp.sin: ca.sin, sp.cos: ca.cos, sp.tan: ca.tan, sp.asin: ca.asin, sp.acos: ca.acos,
    sp.atan: ca.atan, sp.exp: ca.exp, sp.log: ca.log, sp.sinh: ca.sinh, sp.cosh: ca.cosh,
    sp.tanh: ca.tanh, sp.Abs: ca.fabs, sp.sign: ca.sign, sp.floor: ca.floor, sp.ceiling: ca.ceil,
}


class ToCasadi:
    """Translate SymPy expressions to CasADi SX over a symbol table."""

    def __init__(self, table: dict[sp.Symbol, ca.SX]):
        self.table = table
        self.cache: dict[sp.Basic, ca.SX] = {}

    def __call__(self, e: sp.Basic):
        if e in self.cache:
            return self.cache[e]
        r = self._convert(e)
        self.cache[e] = r
        return r

    def _convert(self, e):
        if isinstance(e, sp.Symbol):
            return self.table[e]
        if e is sp.true or e == sp.true:
            return ca.SX(1)
        if e is sp.false:
            return ca.SX(0)
        if e.is_Number or e.is_NumberSymbol:
            if e is sp.oo:
                return ca.SX(ca.inf)
            if e is -sp.oo:
                return ca.SX(-ca.inf)
            return ca.SX(float(e))
        if isinstance(e, sp.Add):
            out = self(e.args[0])
            for a in e.args[1:]:
                out = out + self(a)
            return out
        if isinstance(e, sp.Mul):
            out = self(e.args[0])
            for a in e.args[1:]:
                out = out * self(a)
            return out
        if isinstance(e, sp.Pow):
            b, x = e.args
            cb = self(b)
            if x.is_Integer:
                n = int(x)
                if n == -1:
                    return 1 / cb
                if n < 0:
                    return 1 / ca.constpow(cb, -n)
                return cb * cb if n == 2 else ca.constpow(cb, n)
            if x == sp.Rational(1, 2):
                return ca.sqrt(cb)
            if x == -sp.Rational(1, 2):
                return 1 / ca.sqrt(cb)
            return ca.power(cb, self(x))
        if isinstance(e, sp.Piecewise):
            out = self(e.args[-1].expr)
            for ex, c in reversed(e.args[:-1]):
                out = ca.if_else(self(c), self(ex), out)
            return out
        if isinstance(e, sp.atan2):
            return ca.atan2(self(e.args[0]), self(e.args[1]))
        if isinstance(e, sp.Min):
            return _fold(ca.fmin, [self(a) for a in e.args])
        if isinstance(e, sp.Max):
            return _fold(ca.fmax, [self(a) for a in e.args])
        if isinstance(e, sp.StrictLessThan):
            return self(e.lhs) < self(e.rhs)
        if isinstance(e, sp.LessThan):
            return self(e.lhs) <= self(e.rhs)
        if isinstance(e, sp.StrictGreaterThan):
            return self(e.lhs) > self(e.rhs)
        if isinstance(e, sp.GreaterThan):
            return self(e.lhs) >= self(e.rhs)
        if isinstance(e, sp.Equality):
            return self(e.lhs) == self(e.rhs)
        if isinstance(e, sp.Unequality):
            return self(e.lhs) != self(e.rhs)
        if isinstance(e, sp.And):
            return _fold(ca.logic_and, [self(a) for a in e.args])
        if isinstance(e, sp.Or):
            return _fold(ca.logic_or, [self(a) for a in e.args])
        if isinstance(e, sp.Not):
            return ca.logic_not(self(e.args[0]))
        f = _FUNCS.get(e.func)
        if f is not None:
            return f(*[self(a) for a in e.args])
        raise ValueError(f"no CasADi translation for {e.func.__name__}")


def _fold(op, xs):
    out = xs[0]
    for x in xs[1:]:
        out = op(out, x)
    return out


def casadi_function(low: Lowered) -> ca.Function:
    k = low.kernel
    table: dict[sp.Symbol, ca.SX] = {}
    ins = []
    for a, m in low.inputs:
        s = a.shape
        X = ca.SX.sym(a.name, s.rows, s.cols)
        for i in range(s.rows):
            for j in range(s.cols):
                e = m[i, j]
                if isinstance(e, sp.Symbol):
                    table[e] = X[i, j]
        ins.append(X)
    conv = ToCasadi(table)
    for sym, e in low.temps:
        table[sym] = conv(e)
    outs = []
    for a, es in low.outputs:
        s = a.shape
        Y = ca.SX.zeros(s.rows, s.cols)  # dense: numbers out are plain dense matrices
        for idx, e in enumerate(es):
            Y[idx // s.cols, idx % s.cols] = conv(e)
        outs.append(Y)
    return ca.Function(k.name, ins, outs, [a.name for a, _ in low.inputs], [a.name for a, _ in low.outputs])


def saved_bytes(f: ca.Function) -> bytes:
    """The bytes ``f.save`` writes (loadable with ``casadi.Function.load``), so the caller can write
    them atomically with the rest of the tree."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "f.casadi")
        f.save(path)
        with open(path, "rb") as fh:
            return fh.read()
