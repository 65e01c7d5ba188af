"""How the printers associate a sum: positive terms minus negative terms, each half a balanced tree.

C (and NumPy) evaluate ``a + b + c - d - e - f`` left to right: one dependency chain of five
additions, which a C compiler may not reassociate without -ffast-math. Printed as
``a + b + c - (d + e + f)``, with each group split in halves, the operation count is the same and
the chain about half as long, so the additions of a row of ṘRᵀ − (ṘRᵀ)ᵀ overlap (what that is
worth per kernel: BENCHMARKS.md, the C timings beside CasADi's). Both printers use it, so the C and
the NumPy kernels perform the same operations in the same order.
"""
from __future__ import annotations

import functools

import sympy as sp
from sympy.printing.precedence import PRECEDENCE


@functools.lru_cache(maxsize=1 << 16)
def _ordered_terms(expr: sp.Add, order: str | None) -> tuple[sp.Expr, ...]:
    return tuple(expr.as_ordered_terms(order=order))


class BalancedSums:
    """Printer mixin: ``_print_Add`` as (sum of positive terms) − (sum of negated negative terms)."""

    def _as_ordered_terms(self, expr, order=None):
        """SymPy's order of the terms, computed once per sum for every printer (C double and
        float, NumPy) and every time a sum is printed: ``as_ordered_terms`` builds each term's
        monomial over all the sum's symbols, the dearest step of printing a robot's kernels."""
        order = order or self.order
        if order in ("old", "none"):
            return super()._as_ordered_terms(expr, order=order)
        return list(_ordered_terms(expr, order))

    def _print_Add(self, expr, order=None):
        terms = self._as_ordered_terms(expr, order=order)
        if len(terms) <= 2:
            return super()._print_Add(expr, order=order)
        pos = [t for t in terms if not t.could_extract_minus_sign()]
        neg = [-t for t in terms if t.could_extract_minus_sign()]
        if not pos:
            return f"-({self._balanced(neg)})"
        if not neg:
            return self._balanced(pos)
        right = self._balanced(neg)
        return f"{self._balanced(pos)} - " + (f"({right})" if len(neg) > 1 else right)

    def _balanced(self, terms: list[sp.Expr]) -> str:
        if len(terms) == 1:
            return self.parenthesize(terms[0], PRECEDENCE["Add"])
        half = (len(terms) + 1) // 2
        right = self._balanced(terms[half:])
        # + is left-associative: the left half needs no parentheses, the right half does
        return f"{self._balanced(terms[:half])} + " + (f"({right})" if len(terms) - half > 1 else right)
