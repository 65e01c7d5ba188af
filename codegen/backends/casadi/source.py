"""The Python source that builds a kernel's ``casadi.Function`` over SX from its lowered expressions.

Each node of the lowered code becomes one CasADi operation, grouped as the lowering associated it
(:mod:`screwgen.codegen.lowering.order`): a binary sum ``a + b`` or ``a - b``, a binary product
``a * b``, ``a / b`` or ``-a``, 1/x, square roots ``sqrt``, Piecewise nested ``if_else``, Min/Max
a NaN-keeping ``if_else`` (never ``fmin``/``fmax``), numbers ``SX`` constants. So the Function
performs the C's and NumPy's operations in their order. A node used more than once is built
once, into a local ``_nK`` (CasADi's SX does not merge equal nodes; sharing keeps the graph as
small as the lowering made it); a node used once is written inline.
"""
from __future__ import annotations

import math

from dataclasses import dataclass

import sympy as sp

from ...lowering.order import is_neg, is_reciprocal
from ...lowering import Lowered
from ..base import name

#: SymPy functions and the CasADi functions they become
FUNCS = {
    sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.asin: "asin", sp.acos: "acos", sp.atan: "atan",
    sp.exp: "exp", sp.log: "log", sp.sinh: "sinh", sp.cosh: "cosh", sp.tanh: "tanh", sp.Abs: "fabs",
    sp.sign: "sign", sp.floor: "floor", sp.ceiling: "ceil",
}
_RELATIONS = {sp.StrictLessThan: "<", sp.LessThan: "<=", sp.StrictGreaterThan: ">", sp.GreaterThan: ">=",
              sp.Equality: "==", sp.Unequality: "!="}
_FOLDS = {sp.And: "logic_and", sp.Or: "logic_or"}
CA = "_casadi"
#: the most terms or factors one line of the generated source folds (Python compiles a chain of
#: binary operators recursively; a few thousand exceed its limit)
FOLD = 256
#: code nested deeper than this (in parentheses) goes into a local: Python's parser refuses 200
NEST = 100


def _nesting(code: str) -> int:
    """The deepest nesting of parentheses in ``code`` (at most its count of them)."""
    if code.count("(") <= NEST:
        return code.count("(")
    depth = deepest = 0
    for ch in code:
        if ch == "(":
            depth += 1
            deepest = max(deepest, depth)
        elif ch == ")":
            depth -= 1
    return deepest


@dataclass(frozen=True)
class CasadiSource:
    name: str
    inputs: tuple[tuple[str, int, int], ...]  # (name, rows, cols)
    entries: tuple[tuple[str, str, int, int], ...]  # (local, input, row, col), the entries read
    lines: tuple[str, ...]  # locals and temporaries, in order
    outputs: tuple[tuple[str, int, int, tuple[tuple[int, int, str], ...]], ...]  # name, rows, cols, entries


def _signed_pair(e: sp.Add) -> tuple:
    """A binary sum's operands, a negated one second (spelled as a subtraction)."""
    a, b = e.args
    return (b, a) if is_neg(a) and not is_neg(b) else (a, b)


def _quotient_pair(e: sp.Mul) -> tuple:
    """A binary product's operands, a reciprocal second (spelled as a division)."""
    a, b = e.args
    return (b, a) if is_reciprocal(a) and not is_reciprocal(b) else (a, b)


def _children(e) -> list:
    """The SymPy sub-expressions that ``e``'s CasADi call is built from, in order."""
    if isinstance(e, sp.Symbol) or e.is_Number or e.is_NumberSymbol or e is sp.true or e is sp.false:
        return []
    if isinstance(e, sp.Pow):
        b, x = e.args
        if x.is_Integer or x in (sp.Rational(1, 2), -sp.Rational(1, 2)):
            return [b]
        return [b, x]
    if isinstance(e, sp.Add) and len(e.args) == 2:
        a, b = _signed_pair(e)
        return [a, b.args[1] if is_neg(b) else b]
    if isinstance(e, sp.Mul) and len(e.args) == 2:
        if e.args[0] is sp.S.NegativeOne:
            return [e.args[1]]
        a, b = _quotient_pair(e)
        return [a, b.args[0] if is_reciprocal(b) else b]
    if isinstance(e, sp.Piecewise):
        out = [e.args[-1].expr]
        for ex, c in reversed(e.args[:-1]):
            out += [c, ex]
        return out
    return list(e.args)


class _Printer:
    def __init__(self, names: dict[sp.Symbol, str], uses: dict):
        self.names = names
        self.uses = uses
        self.done: dict = {}  # expression -> its code (a local's name when shared)
        self.lines: list[str] = []

    def __call__(self, e) -> str:
        if e in self.done:
            return self.done[e]
        code = self._code(e)
        if (self.uses.get(e, 0) > 1 or _nesting(code) > NEST) and not isinstance(e, sp.Symbol):
            local = f"_n{len(self.lines)}"
            self.lines.append(f"{local} = {code}")
            code = local
        self.done[e] = code
        return code

    def _code(self, e) -> str:
        if isinstance(e, sp.Symbol):
            return self.names[e]
        if e is sp.true:  # a singleton
            return f"{CA}.SX(1)"
        if e is sp.false:
            return f"{CA}.SX(0)"
        if e.is_Number or e.is_NumberSymbol:
            if e is sp.oo:
                return f"{CA}.SX({CA}.inf)"
            if e is -sp.oo:
                return f"{CA}.SX(-{CA}.inf)"
            x = float(e) if not e.is_Integer or abs(e.p) < 2**1024 else math.copysign(math.inf, e.p)
            return f"{CA}.SX({x!r})" if math.isfinite(x) else f"{CA}.SX({'-' if x < 0 else ''}{CA}.inf)"
        if isinstance(e, sp.Add) and len(e.args) == 2:  # the lowering's binary nodes
            a, b = _signed_pair(e)
            if is_neg(b):
                return f"({self(a)} - {self(b.args[1])})"
            return f"({self(a)} + {self(b)})"
        if isinstance(e, sp.Mul) and len(e.args) == 2:
            if e.args[0] is sp.S.NegativeOne:
                return f"(-{self(e.args[1])})"
            a, b = _quotient_pair(e)
            if is_reciprocal(b):
                return f"({self(a)} / {self(b.args[0])})"
            return f"({self(a)} * {self(b)})"
        if isinstance(e, (sp.Add, sp.Mul)):  # a constant subexpression, as SymPy holds it
            op = " + " if isinstance(e, sp.Add) else " * "
            args = [self(a) for a in e.args]
            code = "(" + op.join(args[:FOLD]) + ")"  # Python folds left
            for i in range(FOLD, len(args), FOLD):
                # a longer fold goes on from a local: the same left fold, the same SX graph, but
                # no Python expression nests deeper than Python's compiler recurses
                code = "(" + op.join([self._named(code)] + args[i:i + FOLD]) + ")"
            return code
        if isinstance(e, sp.Pow):
            b, x = e.args
            cb = self(b)
            if x.is_Integer:
                n = int(x)
                if n == -1:
                    return f"(1 / {cb})"
                if n < 0:
                    return f"(1 / {CA}.constpow({cb}, {-n}))"
                return f"_square({cb})" if n == 2 else f"{CA}.constpow({cb}, {n})"
            if x == sp.Rational(1, 2):
                return f"{CA}.sqrt({cb})"
            if x == -sp.Rational(1, 2):
                return f"(1 / {CA}.sqrt({cb}))"
            return f"{CA}.power({cb}, {self(x)})"
        if isinstance(e, sp.Piecewise):
            out = self(e.args[-1].expr)
            for ex, c in reversed(e.args[:-1]):
                cond = self(c)
                out = f"{CA}.if_else({cond}, {self(ex)}, {out})"
            return out
        if isinstance(e, sp.atan2):
            return f"{CA}.atan2({self(e.args[0])}, {self(e.args[1])})"
        if isinstance(e, (sp.Max, sp.Min)):
            return self._nan_select(e)
        for cls, fn in _FOLDS.items():
            if isinstance(e, cls):
                out = self(e.args[0])
                for a in e.args[1:]:
                    out = f"{CA}.{fn}({out}, {self(a)})"
                return out
        for cls, op in _RELATIONS.items():
            if isinstance(e, cls):
                return f"({self(e.lhs)} {op} {self(e.rhs)})"
        if isinstance(e, sp.Not):
            return f"{CA}.logic_not({self(e.args[0])})"
        fn = FUNCS.get(e.func)
        if fn is not None:
            return f"{CA}.{fn}(" + ", ".join(self(a) for a in e.args) + ")"
        raise ValueError(f"no CasADi translation for {e.func.__name__}")


    def _named(self, code: str) -> str:
        """``code`` as a local (so that writing it twice does not build it twice)."""
        if code.isidentifier():
            return code
        local = f"_n{len(self.lines)}"
        self.lines.append(f"{local} = {code}")
        return local

    def _nan_select(self, e) -> str:
        """Max or Min as if_else, never fmax/fmin: a NaN argument is returned, not dropped
        (fmax(NaN, c) is c). Against a number c, ``if_else(x < c, c, x)`` keeps a NaN x. Between
        two expressions, ``if_else(a < b, b, if_else(b <= a, a, a + b))``: both comparisons are
        false only when one side is NaN, and then a + b is NaN (a test ``b != b`` would not do:
        CasADi simplifies a node compared with itself to false)."""
        less, not_more = ("<", "<=") if isinstance(e, sp.Max) else (">", ">=")
        nums = [a for a in e.args if a.is_number]
        rest = [a for a in e.args if not a.is_number]
        out = self._named(self(rest[0]) if rest else self(nums.pop()))
        for b in rest[1:]:
            cb = self._named(self(b))
            out = self._named(f"{CA}.if_else({out} {less} {cb}, {cb}, "
                              f"{CA}.if_else({cb} {not_more} {out}, {out}, ({out} + {cb})))")
        for c in nums:
            cc = self(c)
            out = f"{CA}.if_else({out} {less} {cc}, {cc}, {out})"
        return out


def _count_uses(roots) -> dict:
    """How often each node is used: once per parent, whose own children count once however often
    the parent is used."""
    uses: dict = {}
    stack = list(reversed(roots))
    while stack:
        e = stack.pop()
        uses[e] = uses.get(e, 0) + 1
        if uses[e] == 1:
            stack.extend(reversed(_children(e)))
    return uses


def casadi_source(low: Lowered) -> CasadiSource:
    names: dict[sp.Symbol, str] = {}
    entries = []
    used = low.used_inputs
    for a, m in low.inputs:
        for i in range(a.shape.rows):
            for j in range(a.shape.cols):
                e = m[i, j]
                if isinstance(e, sp.Symbol):
                    names[e] = str(e)
                    if e in used:
                        entries.append((str(e), a.name, i, j))
    roots = [e for _, e in low.temps] + [e for _, es in low.outputs for e in es]
    pr = _Printer(names, _count_uses(roots))
    for s, e in low.temps:
        code = pr(e)
        names[s] = name(s)
        pr.lines.append(f"{names[s]} = {code}")
    outs = []
    for a, es in low.outputs:
        cols = a.shape.cols
        outs.append((a.name, a.shape.rows, cols, tuple((idx // cols, idx % cols, pr(e)) for idx, e in enumerate(es))))
    return CasadiSource(low.kernel.name, tuple((a.name, a.shape.rows, a.shape.cols) for a, _ in low.inputs),
                        tuple(entries), tuple(pr.lines), tuple(outs))
