"""The C99 backend: a printer (double and float) and the jinja2 templates c/screwgen.{h,c}.

Only the few ``_print_*`` methods that strict, embeddable C needs are overridden:
integer powers become products (``x*x``, never ``pow``), irrational constants become literals
(``M_PI`` is not C99), infinity is ``HUGE_VAL``/``HUGE_VALF`` of the right type (-Wdouble-promotion),
Piecewise is a one-line conditional, and input entries print as array reads ``H[5]``.
"""
from __future__ import annotations

import unicodedata
from dataclasses import dataclass

import sympy as sp
from sympy.codegen.ast import float32, real
from sympy.printing.c import C99CodePrinter

from .association import BalancedSums
from .lowering import Lowered


class ScrewgenC99Printer(BalancedSums, C99CodePrinter):
    """C99 printer for one precision; ``names`` maps each symbol to the C expression for it."""

    def __init__(self, names: dict[sp.Symbol, str], single: bool = False):
        settings = {"math_macros": {}}
        if single:
            settings["type_aliases"] = {real: float32}
        super().__init__(settings)
        self.names = names
        self.single = single

    # -- leaves -----------------------------------------------------------------------------
    def _print_Symbol(self, expr):
        try:
            return self.names[expr]
        except KeyError:
            raise ValueError(f"symbol {expr} has no C name") from None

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

    def _print_Piecewise(self, expr):
        if expr.args[-1].cond != True:  # noqa: E712 (SymPy's true)
            raise ValueError("a Piecewise needs a final 'True' branch to be printed as C")
        out = self._print(expr.args[-1].expr)
        for e, c in reversed(expr.args[:-1]):
            out = f"(({self._print(c)}) ? ({self._print(e)}) : ({out}))"
        return out


@dataclass(frozen=True)
class CFunction:
    """One kernel in one precision, ready for the template."""

    name: str
    ctype: str
    params: str  # the parameter list
    temps: tuple[tuple[str, str, str], ...]  # (C type, name, expression)
    stores: tuple[tuple[str, str], ...]  # (target, expression); outputs computed first, stored last
    unused: tuple[str, ...]
    lines_doc: tuple[str, ...]


def c_functions(low: Lowered, prefix: str) -> list[CFunction]:
    k = low.kernel
    fns = []
    for single in (False, True):
        ctype = "float" if single else "double"
        names: dict[sp.Symbol, str] = {}
        for a, m in low.inputs:
            for idx, e in enumerate(m):
                if isinstance(e, sp.Symbol):
                    names[e] = f"{a.name}[{idx}]"  # a scalar input is a pointer to one number too
        for s, _ in low.temps:
            names[s] = str(s)
        pr = ScrewgenC99Printer(names, single)
        temps = tuple(("int" if isinstance(e, sp.logic.boolalg.Boolean) else ctype, str(s), pr.doprint(e))
                      for s, e in low.temps)
        outs_local = []
        stores = []
        n = 0
        for a, es in low.outputs:
            for idx, e in enumerate(es):
                target = f"{a.name}[{idx}]" if not a.shape.scalar else f"{a.name}[0]"
                if e.is_number:
                    stores.append((target, _int_literal(int(e), single) if e.is_Integer
                                   else pr.doprint(e)))
                else:
                    local = f"sg_o{n}"
                    n += 1
                    outs_local.append((ctype, local, pr.doprint(e)))
                    stores.append((target, local))
        arg_of = {e: a.name for a, m in low.inputs for e in m if isinstance(e, sp.Symbol)}
        used = {arg_of[s] for s in low.used_inputs}
        unused = tuple(a.name for a, _ in low.inputs if a.name not in used)
        params = ", ".join(
            [f"const {ctype} {a.name}[{a.shape.size}]" for a, _ in low.inputs]
            + [f"{ctype} {a.name}[{a.shape.size}]" for a, _ in low.outputs])
        fname = f"{prefix}_{k.name}" + ("_f" if single else "")
        fns.append(CFunction(fname, ctype, params, temps + tuple(outs_local), tuple(stores), unused,
                             tuple(ascii_text(line) for line in doc_lines(low))))
    return fns


def _int_literal(v: int, single: bool) -> str:
    return f"{v}.0F" if single else f"{v}.0"


def shape_text(a) -> str:
    s = a.shape
    if s.scalar:
        return "scalar"
    if s.vector:
        return f"{s.rows}-vector"
    text = f"{s.rows}x{s.cols} row-major"
    if s.fixed:
        text += f", last row fixed ({' '.join(str(v) for _, _, v in s.fixed)})"
    return text


_ASCII = {"ω": "w", "τ": "tau", "λ": "lambda", "θ": "theta", "π": "pi", "Ψ": "Psi", "ε": "eps",
          "δ": "delta", "ᵀ": "^T", "⁻¹": "^-1", "×": "cross", "·": ".", "–": "-", "—": "-", "−": "-", "⊗": "(x)", "→": "->",
          "≤": "<=", "≥": ">=", "≠": "!=", "‖": "|", "⊥": " perp ", "∈": " in ", "²": "^2", "³": "^3"}


def ascii_text(text: str) -> str:
    """Text for a C comment: one line of printable 7-bit ASCII (some embedded toolchains still
    choke on UTF-8) (some embedded toolchains still choke on UTF-8):
    Greek letters are spelled out, a tilde or dot over a letter written after it (w̃ -> w~, Ṙ -> R_dot)."""
    text = " ".join(text.splitlines())
    for u, a in _ASCII.items():
        text = text.replace(u, a)
    text = unicodedata.normalize("NFKD", text).replace("\u0303", "~").replace("\u0307", "_dot")
    text = "".join(ch if 32 <= ord(ch) < 127 else ("" if unicodedata.combining(ch) else "?") for ch in text)
    # user text must not end the comment it is printed in
    return text.replace("*/", "* /").replace("/*", "/ *")


def doc_lines(low: Lowered) -> tuple[str, ...]:
    k = low.kernel
    lines = [k.summary] if k.summary else []
    if k.equation:
        lines.append(f"Chapter: {k.equation}.")
    if k.claims:
        lines.append(f"Rests on claims: {', '.join(k.claims)}.")
    lines.append(f"Operations after CSE: {low.op_count}.")
    for a, _ in low.inputs:
        lines.append(f"in  {a.name}: {shape_text(a)}" + (" (fixed entries not read)" if a.shape.fixed else ""))
    for a, _ in low.outputs:
        lines.append(f"out {a.name}: {shape_text(a)}")
    lines.append("Outputs may alias inputs: every input is read before any output is written.")
    return tuple(lines)
