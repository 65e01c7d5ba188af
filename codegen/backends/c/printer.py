"""The C99 printer, for double and float.

Only the few ``_print_*`` methods that strict, embeddable C needs are overridden:
integer powers become products (``x*x``, never ``pow``), irrational constants become literals
(``M_PI`` is not C99), infinity is ``HUGE_VAL``/``HUGE_VALF`` of the right type (-Wdouble-promotion),
Piecewise is a one-line conditional, atan2 in double calls the generated file's own
``prefix__atan2`` (through atan: ``runtime.c``), and input entries print as array reads ``H[5]``.
"""
from __future__ import annotations

import math
import unicodedata

import numpy as np
import sympy as sp
from sympy.codegen.ast import float32, real
from sympy.printing.c import C99CodePrinter

from ...lowering.order import Spelling
from ..base import NamedSymbols


_FLT_MAX = float(np.finfo(np.float32).max)
_FLT_TRUE_MIN = float(np.finfo(np.float32).smallest_subnormal)


class ScrewgenC99Printer(NamedSymbols, Spelling, C99CodePrinter):
    """C99 printer for one precision; ``names`` maps each symbol to the C expression for it."""

    def __init__(self, names: dict[sp.Symbol, str], single: bool = False, prefix: str = "sg"):
        settings = {"math_macros": {}}
        if single:
            settings["type_aliases"] = {real: float32}
        super().__init__(settings)
        self.names = names
        self.single = single
        self.prefix = prefix
        #: argument -> the local holding the runtime's sincos of it (c_function declares them)
        self.sincos: dict[sp.Expr, str] = {}
        #: condition -> sp.true/sp.false: the regimes of the enclosing branches (regimes.py); a
        #: select they decide prints as its arm
        self.decided: dict = {}

    # -- leaves -----------------------------------------------------------------------------
    def literal_kind(self):
        return self.single

    def _literal(self, value) -> str:
        digits = 9 if self.single else 17
        text = sp.Float(value, 30).evalf(digits)
        s = sp.printing.str.StrPrinter({"full_prec": False}).doprint(sp.Float(text, digits))
        if "." not in s and "e" not in s:
            s += ".0"
        return s + ("F" if self.single else "")

    def _print_NumberSymbol(self, expr):
        return self._literal(expr)

    _print_Pi = _print_NumberSymbol
    _print_Exp1 = _print_NumberSymbol
    _print_GoldenRatio = _print_NumberSymbol
    _print_EulerGamma = _print_NumberSymbol

    def _print_Rational(self, expr):
        # 1/3 prints as (1.0/3.0), folded by the compiler; a threshold such as 10^-36 reads
        # better as the decimal literal nearest to it
        if max(abs(expr.p), expr.q) >= 10**8:
            return self._literal(expr)
        return super()._print_Rational(expr)

    def _print_Integer(self, expr):
        # beyond 2^24 an integer is not exact in float and may not fit a C int (gcc truncates it, or
        # -Wconversion stops the float build): a floating literal of the kernel's type
        if abs(expr.p) > 2**24:
            return self._print_Float(sp.Float(float(expr.p) if abs(expr.p) < 2**1024 else math.inf, 17))
        return super()._print_Integer(expr)

    def _print_Float(self, expr):
        # a constant beyond the type's range is its infinity, one too small for it zero (the
        # compiler would refuse the literal or warn): what the arithmetic would give
        x = float(expr)
        if math.isinf(x) or (self.single and abs(x) > _FLT_MAX):
            return self._print_Infinity(expr) if x > 0 else self._print_NegativeInfinity(expr)
        if self.single and 0 < abs(x) < _FLT_TRUE_MIN / 2:
            return "-0.0F" if x < 0 else "0.0F"
        return super()._print_Float(expr)

    def _print_Infinity(self, expr):
        return "HUGE_VALF" if self.single else "HUGE_VAL"

    def _print_NegativeInfinity(self, expr):
        return "(-HUGE_VALF)" if self.single else "(-HUGE_VAL)"

    # -- operations -------------------------------------------------------------------------
    def _print_Pow(self, expr):
        b, e = expr.args
        if expr.is_number and not expr.is_Rational:
            return self._literal(expr)
        if e.is_Integer and e != 0:
            n = abs(int(e))
            base = self.parenthesize(b, 100)  # always parenthesised unless an atom
            prod = "*".join([base] * n)
            if e > 0:
                return f"({prod})" if n > 1 else prod
            one = "1.0F" if self.single else "1.0"
            return f"({one}/({prod}))" if n > 1 else f"({one}/{base})"
        sqrt = "sqrtf" if self.single else "sqrt"
        if e == sp.Rational(1, 2):
            return f"{sqrt}({self._print(b)})"
        if e == -sp.Rational(1, 2):
            one = "1.0F" if self.single else "1.0"
            return f"({one}/{sqrt}({self._print(b)}))"
        return super()._print_Pow(expr)

    def _print_atan2(self, expr):
        y, x = (self._print(a) for a in expr.args)
        return f"atan2f({y}, {x})" if self.single else f"{self.prefix}__atan2({y}, {x})"

    def _print_sin(self, expr):
        return self._trig(expr, "s", "sin")

    def _print_cos(self, expr):
        return self._trig(expr, "c", "cos")

    def _trig(self, expr, field: str, libm: str) -> str:
        local = self.sincos.get(expr.args[0])
        if local is not None:
            return f"{local}.{field}"
        return f"{libm}{'f' if self.single else ''}({self._print(expr.args[0])})"

    def _print_Max(self, expr):
        return self._nan_select(expr.args, "<")

    def _print_Min(self, expr):
        return self._nan_select(expr.args, ">")

    def _nan_select(self, args, op):
        """Max (op "<") or Min (">") as compare-and-select, never fmax/fmin: a NaN argument is
        returned, not dropped (``x < c ? c : x`` keeps a NaN x; fmax(NaN, c) is c)."""
        nums = [a for a in args if a.is_number]
        rest = [a for a in args if not a.is_number]
        out = self._print(rest[0]) if rest else self._print(nums.pop())
        for b in rest[1:]:
            b = self._print(b)
            out = f"((({out} {op} {b}) || ({b} != {b})) ? ({b}) : ({out}))"
        for c in nums:
            c = self._print(c)
            out = f"(({out} {op} {c}) ? ({c}) : ({out}))"
        return out

    def _print_Piecewise(self, expr):
        if expr.args[-1].cond != True:  # noqa: E712 (SymPy's true)
            raise ValueError("a Piecewise needs a final 'True' branch to be printed as C")
        args = []
        for e, c in expr.args:  # the conditions the enclosing regimes decide are left out
            value = c.xreplace(self.decided) if self.decided else c
            if value == False:  # noqa: E712
                continue
            args.append((e, c))
            if value == True:  # noqa: E712
                break
        if len(args) == 1:  # in parentheses, as the select's value was
            return f"({self._print(args[0][0])})"
        out = self._print(args[-1][0])
        for e, c in reversed(args[:-1]):
            out = f"(({self._print(c)}) ? ({self._print(e)}) : ({out}))"
        return out


def literal(x: float, single: bool) -> str:
    """A finite or infinite float as a C literal of the type: the shortest decimal that reads back
    as the same double (or float, suffix F), ±HUGE_VAL(F) for ±inf and beyond float's range."""
    if single:
        with np.errstate(over="ignore"):
            f = np.float32(x)
        text, huge, suffix = str(f), "HUGE_VALF", "F"
        x = float(f)
    else:
        text, huge, suffix = repr(float(x)), "HUGE_VAL", ""
    if math.isinf(x):
        return huge if x > 0 else f"(-{huge})"
    if "." not in text and "e" not in text:
        text += ".0"
    return text + suffix


_ASCII = {"ω": "w", "τ": "tau", "λ": "lambda", "θ": "theta", "π": "pi", "Ψ": "Psi", "ε": "eps",
          "δ": "delta", "ᵀ": "^T", "⁻¹": "^-1", "×": "cross", "·": ".", "–": "-", "—": "-", "−": "-", "⊗": "(x)", "→": "->",
          "≤": "<=", "≥": ">=", "≠": "!=", "‖": "|", "⊥": " perp ", "∈": " in ", "²": "^2", "³": "^3"}


def ascii_text(text: str) -> str:
    """Text for a C comment: one line of printable 7-bit ASCII (some embedded toolchains still
    choke on UTF-8):
    Greek letters are spelled out, a tilde or dot over a letter written after it (w̃ -> w~, Ṙ -> R_dot)."""
    text = " ".join(text.splitlines())
    for u, a in _ASCII.items():
        text = text.replace(u, a)
    text = unicodedata.normalize("NFKD", text).replace("\u0303", "~").replace("\u0307", "_dot")
    text = "".join(ch if 32 <= ord(ch) < 127 else ("" if unicodedata.combining(ch) else "?") for ch in text)
    # user text must not end the comment it is printed in
    return text.replace("*/", "* /").replace("/*", "/ *")
