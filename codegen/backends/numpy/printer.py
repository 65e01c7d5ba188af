"""The NumPy printer. It prints its own array module's name (``_module``, as SymPy's printers do),
so a printer for another NumPy-like module is a subclass that sets ``_module``:

    class JaxPrinter(ScrewgenNumPyPrinter):
        _module = "jax.numpy"
"""
from __future__ import annotations

import math

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from ...lowering.order import Spelling
from ..base import NamedSymbols


class ScrewgenNumPyPrinter(NamedSymbols, Spelling, NumPyPrinter):
    """NumPy printer; ``names`` maps each symbol to the Python expression for it."""

    _module = "numpy"

    def __init_subclass__(cls, **kwargs):
        # SymPy's tables of known functions and constants spell out "numpy."; a subclass's module
        # replaces it there too, unless the subclass brings its own tables
        super().__init_subclass__(**kwargs)
        for table in ("_kf", "_kc"):
            if table not in vars(cls):
                setattr(cls, table, {k: cls._module + v[len("numpy"):] if v.startswith("numpy.") else v
                                     for k, v in getattr(NumPyPrinter, table).items()})

    def __init__(self, names: dict[sp.Symbol, str]):
        super().__init__({"fully_qualified_modules": True, "inline": True, "allow_unknown_functions": False})
        self.names = names

    def _print_Integer(self, expr):
        # beyond 2^24 a floating literal, as in C: a Python float scalar takes the array's type
        # (NumPy's promotion rules), where a large Python int would not fit float32
        if abs(expr.p) > 2**24:
            x = float(expr.p) if abs(expr.p) < 2**1024 else math.inf
            return repr(x) if math.isfinite(x) else ("-" if x < 0 else "") + f"{self._module}.inf"
        return super()._print_Integer(expr)

    def _print_Float(self, expr):
        x = float(expr)  # beyond the largest double: its infinity, as the arithmetic would give
        return super()._print_Float(expr) if math.isfinite(x) else ("-" if x < 0 else "") + f"{self._module}.inf"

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
        return self._fold(f"{self._module}.maximum", expr.args)

    def _print_Min(self, expr):
        return self._fold(f"{self._module}.minimum", expr.args)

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
            out = f"{self._module}.where({self._print(c)}, {self._print(e)}, {out})"
        return out
