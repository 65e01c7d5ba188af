"""The NumPy backend: a printer, the template numpy/__init__.py and its compiled loops numpy/_loops.c.

Kernels broadcast over any leading batch shape. float64 and float32 batches go to the compiled
loops, a CPython extension that applies the generated C kernels row by row over the arrays'
buffers: one pass over memory, where NumPy needs one per operation (pure NumPy cannot reach
``np.matmul`` on batched compose; the loops take about 0.65x its time).

The pure-NumPy path, for other dtypes or where nothing was compiled, evaluates the same CSE'd
expressions in blocks of rows: each block is turned component-major (one contiguous array per
matrix entry) so every operation of the straight-line code runs on contiguous, cache-resident data.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from .association import BalancedSums
from .lowering import Lowered


class ScrewgenNumPyPrinter(BalancedSums, NumPyPrinter):
    """NumPy printer; ``names`` maps each symbol to the Python expression for it."""

    def __init__(self, names: dict[sp.Symbol, str]):
        super().__init__({"fully_qualified_modules": True, "inline": True, "allow_unknown_functions": False})
        self.names = names

    def _print_Symbol(self, expr):
        try:
            return self.names[expr]
        except KeyError:
            raise ValueError(f"symbol {expr} has no NumPy name") from None

    def _print_Pow(self, expr, rational=False):
        b, e = expr.args
        if e.is_Integer and 1 < e <= 4:
            base = self.parenthesize(b, 100)
            return "(" + "*".join([base] * int(e)) + ")"
        if e.is_Integer and -4 <= e < 0:
            base = self.parenthesize(b, 100)
            return "(1.0/(" + "*".join([base] * int(-e)) + "))"
        return super()._print_Pow(expr, rational=rational)

    def _print_Max(self, expr):
        # SymPy's default is functools.reduce(numpy.maximum, [...]), and the module has no functools
        return self._fold("numpy.maximum", expr.args)

    def _print_Min(self, expr):
        return self._fold("numpy.minimum", expr.args)

    def _fold(self, fn, args):
        out = self._print(args[-1])
        for a in reversed(args[:-1]):
            out = f"{fn}({self._print(a)}, {out})"
        return out

    def _print_Piecewise(self, expr):
        if expr.args[-1].cond != True:  # noqa: E712
            raise ValueError("a Piecewise needs a final 'True' branch")
        out = self._print(expr.args[-1].expr)
        for e, c in reversed(expr.args[:-1]):
            out = f"numpy.where({self._print(c)}, {self._print(e)}, {out})"
        return out


@dataclass(frozen=True)
class PyFunction:
    name: str
    summary: str
    doc: tuple[str, ...]
    inputs: tuple[tuple[str, tuple[int, ...], int], ...]  # name, trailing shape, flat size
    outputs: tuple[tuple[str, tuple[int, ...], int], ...]
    loads: tuple[tuple[str, str, int], ...]  # (local, argument, flat index) read per block
    temps: tuple[tuple[str, str], ...]
    stores: tuple[tuple[str, int, str], ...]  # (output, flat index, expression)
    guarded: bool  # has branches whose discarded side may divide by zero


def docstring_text(text: str) -> str:
    """User text for a line of a generated docstring: no line breaks, quotes or backslashes that
    could end the string or escape out of it."""
    text = " ".join(text.splitlines())
    return text.replace("\\", "\\\\").replace('"', '\\"')


def py_function(low: Lowered, doc_lines) -> PyFunction:
    k = low.kernel
    names: dict[sp.Symbol, str] = {}
    loads = []
    used = low.used_inputs
    for a, m in low.inputs:
        for idx, e in enumerate(m):
            if isinstance(e, sp.Symbol):
                local = str(e)
                names[e] = local
                if e in used:
                    loads.append((local, a.name, idx))
    for s, _ in low.temps:
        names[s] = str(s)
    pr = ScrewgenNumPyPrinter(names)
    temps = tuple((str(s), pr.doprint(e)) for s, e in low.temps)
    stores = []
    guarded = False
    for a, es in low.outputs:
        for idx, e in enumerate(es):
            stores.append((a.name, idx, pr.doprint(e)))
    for e in [e for _, e in low.temps] + [e for _, es in low.outputs for e in es]:
        if e.has(sp.Piecewise):
            guarded = True
    return PyFunction(
        k.name, docstring_text(k.summary), tuple(docstring_text(line) for line in doc_lines),
        tuple((a.name, a.shape.numpy_shape, a.shape.size) for a, _ in low.inputs),
        tuple((a.name, a.shape.numpy_shape, a.shape.size) for a, _ in low.outputs),
        tuple(loads), temps, tuple(stores), guarded)


#: The compiled batch loops' extension module, next to the generated numpy/__init__.py.
LOOPS_MODULE = "_loops"


@dataclass(frozen=True)
class LoopArg:
    name: str
    size: int
    out: bool


@dataclass(frozen=True)
class LoopFunction:
    """One kernel of the compiled batch loops: ``prefix_k`` / ``prefix_k_f`` applied over rows."""

    name: str
    c_name: str
    args: tuple[LoopArg, ...]  # inputs, then outputs

    @property
    def n_in(self) -> int:
        return sum(not a.out for a in self.args)

    @property
    def n_out(self) -> int:
        return sum(a.out for a in self.args)


def loop_functions(lows: list[Lowered], prefix: str) -> list[LoopFunction]:
    return [LoopFunction(low.kernel.name, f"{prefix}_{low.kernel.name}",
                         tuple(LoopArg(a.name, a.shape.size, False) for a, _ in low.inputs)
                         + tuple(LoopArg(a.name, a.shape.size, True) for a, _ in low.outputs))
            for low in lows]
