"""From a kernel's symbolic outputs to straight-line code: CSE once, shared by every backend.

The emitters print the same list of temporaries and the same output expressions, so the C, NumPy
and CasADi kernels are the same computation, and the operation count quoted in each C comment is
the count of what is printed.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .registry import Argument, Kernel


@dataclass(frozen=True)
class Lowered:
    kernel: Kernel
    inputs: tuple[tuple[Argument, sp.Matrix], ...]
    temps: tuple[tuple[sp.Symbol, sp.Expr], ...]
    # each output: its argument and its row-major entries after CSE
    outputs: tuple[tuple[Argument, tuple[sp.Expr, ...]], ...]
    op_count: int

    @property
    def used_inputs(self) -> set[sp.Symbol]:
        free = set()
        for _, e in self.temps:
            free |= e.free_symbols
        for _, es in self.outputs:
            for e in es:
                free |= e.free_symbols
        temps = {s for s, _ in self.temps}
        return free - temps


def lower(k: Kernel) -> Lowered:
    sym = k.symbolic()
    flat: list[sp.Expr] = []
    for _, m in sym.outputs:
        flat.extend(list(m))
    temps_gen = sp.numbered_symbols("sg_t", real=True)
    # order="none" keeps the outputs' own structure; CSE then only shares what really repeats.
    replacements, reduced = sp.cse(flat, symbols=temps_gen, order="none")
    temps = []
    for s, e in replacements:
        temps.append((s, e))
    outs = []
    pos = 0
    for a, m in sym.outputs:
        n = len(m)
        outs.append((a, tuple(reduced[pos:pos + n])))
        pos += n
    ops = sum(count_ops(e) for _, e in temps) + sum(count_ops(e) for _, es in outs for e in es)
    return Lowered(k, sym.inputs, tuple(temps), tuple(outs), ops)


def count_ops(e: sp.Expr) -> int:
    """Floating-point operations as the printers emit them: + - * / and a function call each 1;
    x**n for an integer n > 0 is n-1 multiplications, for n < 0 one more (the division); sqrt 1;
    a comparison, a logical operator and each branch of a Piecewise 1. A negation folded into
    a subtraction is free; a leading negation costs 1."""
    if e.is_Atom:
        return 0
    if isinstance(e, sp.Add):
        terms = e.args
        n = len(terms) - 1 + (1 if all(t.could_extract_minus_sign() for t in terms) else 0)
        return n + sum(count_ops(-t if t.could_extract_minus_sign() else t) for t in terms)
    if isinstance(e, sp.Mul):
        coeff, rest = e.as_coeff_Mul()
        num, den = [], []
        for f in sp.Mul.make_args(rest):
            if isinstance(f, sp.Pow) and f.exp.is_Rational and f.exp < 0:
                den.append(f.base ** (-f.exp))
            else:
                num.append(f)
        if abs(coeff) != 1:
            num.append(abs(coeff))
        n = max(len(num) - 1, 0) + sum(count_ops(f) for f in num)
        if den:
            n += len(den) + sum(count_ops(f) for f in den)  # one division, len-1 multiplications
        if coeff == -1:
            n += 1
        return n
    if isinstance(e, sp.Pow):
        b, x = e.args
        if x.is_Integer:
            return count_ops(b) + abs(int(x)) - 1 + (1 if x < 0 else 0)
        if x == sp.Rational(1, 2):
            return count_ops(b) + 1
        if x == -sp.Rational(1, 2):
            return count_ops(b) + 2
        return count_ops(b) + count_ops(x) + 1
    if isinstance(e, sp.Piecewise):
        return sum(count_ops(ex) + count_ops(c) for ex, c in e.args) + len(e.args) - 1
    # a function call, a relation or a logical operator
    return 1 + sum(count_ops(a) for a in e.args)
