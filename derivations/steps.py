r"""Derivations as a sequence of small steps: intermediate results bound to new symbols.

A recursion over a kinematic tree computes each link's pose from its parent's, each joint's axis in
the root frame from its link's pose, and so on. Written out as one expression, the tip's pose has a
depth proportional to the chain's length, and every pass over it (CSE, rewrites, printing) pays for
the whole chain again at each link: generation time grew like n^5. A hand-written recursion, or
CasADi's SX graph, names each intermediate result once. :class:`Steps` does the same for a
derivation: ``steps.bind(H)`` returns H with every entry that is not an atom replaced by a new
symbol, and records the definition ``symbol = entry``. Later steps and the outputs are written in
those symbols, so no expression is ever deeper than one step of the recursion, whatever the depth
of the chain.

    steps = Steps()
    H = steps.bind(product(H_parent, L))       # entries sg_s0 … sg_s11; 0, 1 stay constants
    return steps.result(H, J)                  # outputs in step symbols, with their definitions

Atoms (symbols, numbers, and so the zeros and ones of a pose) are never bound: a product with a
zero still folds to zero in the next step, so the sparsity of a chain is kept. The kernel registry
carries the definitions with the outputs (``Symbolic.steps``) and the lowering turns them into
temporaries, dropping those no output needs.

Claims want plain expressions: :class:`Inline` is a ``Steps`` whose ``bind`` returns its argument,
so the same derivation, given ``Inline()``, builds the expression whole (small chains only);
:meth:`Steps.inline` (or :func:`inline`) substitutes the definitions back into a result.

Step symbols are named ``{prefix}{i}``. The prefix starts with ``sg_``, which generated code
reserves (no kernel argument can be called that), and the lowering renames every step it keeps, so
the names only need to be distinct within one kernel: one ``Steps`` per set of kernels that share
intermediate results.
"""
from __future__ import annotations

import itertools
import operator
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import sympy as sp

Definitions = tuple[tuple[sp.Symbol, sp.Expr], ...]


@dataclass(frozen=True)
class Stepped:
    """A derivation's result in step symbols: ``values`` (one per output, as the derivation
    returns them) and the ordered ``definitions`` (symbol, expression) they are written in; each
    definition uses only inputs and the symbols defined before it."""

    values: tuple
    definitions: Definitions


class Steps:
    """An ordered record of definitions ``symbol = expression`` (module docstring)."""

    def __init__(self, prefix: str = "sg_s"):
        if not prefix.startswith("sg_") or not prefix.isidentifier():
            raise ValueError(f"step prefix {prefix!r}: an identifier starting with 'sg_' (reserved in generated code)")
        self.prefix = prefix
        self._defs: list[tuple[sp.Symbol, sp.Expr]] = []
        self._index: dict[sp.Symbol, int] = {}

    def __len__(self) -> int:
        return len(self._defs)

    @property
    def definitions(self) -> Definitions:
        return tuple(self._defs)

    def bind(self, value):
        """``value`` (an expression, or a matrix entry by entry) with each entry that is not an
        atom replaced by a new symbol defined as that entry. Atoms are returned as they are."""
        if isinstance(value, sp.MatrixBase):
            return sp.Matrix(value.rows, value.cols, [self._bind(e) for e in value])
        return self._bind(sp.sympify(value))

    def _bind(self, e: sp.Expr) -> sp.Expr:
        if e.is_Atom:
            return e
        s = sp.Symbol(f"{self.prefix}{len(self._defs)}", real=True)
        self._index[s] = len(self._defs)
        self._defs.append((s, e))
        return s

    def result(self, *values) -> Stepped:
        """The outputs ``values`` (one per kernel output) with the definitions so far."""
        return Stepped(tuple(values), self.definitions)

    def inline(self, value):
        """``value`` with every step symbol replaced by its definition, recursively: a plain
        expression (or matrix) in the inputs alone."""
        return inline(value, self._defs)


class Inline(Steps):
    """Steps that are not taken: ``bind`` returns its argument, so a derivation builds its
    result as one expression (for claims, on small chains); ``result`` returns the values."""

    def __init__(self):
        super().__init__("sg_inline")

    def bind(self, value):
        return value

    def result(self, *values):
        return values[0] if len(values) == 1 else tuple(values)


def free_symbols(e: sp.Expr) -> set:
    """The symbols of ``e``, each distinct subexpression visited once, without recursion."""
    out: set = set()
    seen: set = set()
    stack = [e]
    while stack:
        x = stack.pop()
        if x.is_Symbol:
            out.add(x)
        elif not x.is_Atom and x not in seen:
            seen.add(x)
            stack.extend(x.args)
    return out


def live(definitions: Sequence[tuple[sp.Symbol, sp.Expr]], roots: Iterable[sp.Expr]) -> Definitions:
    """The definitions that ``roots`` need, directly or through other definitions, in their order."""
    index = _positions(definitions)
    n = len(definitions)
    need: dict = {}  # symbol -> position
    stack = [s for r in roots for s in free_symbols(r)]
    while stack:
        s = stack.pop()
        i = index.get(s)
        if i is None or i >= n or s in need:
            continue
        need[s] = i
        stack.extend(x for x in free_symbols(definitions[i][1]) if x not in need)
    return tuple(definitions[i] for i in sorted(need.values()))


#: the definitions last indexed and their index (symbol -> position)
_indexed: list = [(), {}]


def _positions(definitions: Sequence[tuple[sp.Symbol, sp.Expr]]) -> dict:
    """Symbol -> position in ``definitions``, valid for positions below ``len(definitions)``. The
    kernels of one :class:`Steps` pass its record at successive lengths (the same definition
    objects), so the index of the longest one seen serves every shorter one and is extended for a
    longer one, instead of indexing the whole record once per kernel."""
    known, index = _indexed
    common = sum(1 for _ in itertools.takewhile(bool, map(operator.is_, definitions, known)))
    if common < min(len(definitions), len(known)):  # another record: index it anew
        known, index, common = (), {}, 0
    if len(definitions) > len(known):
        for i in range(common, len(definitions)):
            index[definitions[i][0]] = i
        _indexed[:] = [tuple(definitions), index]
    return index


def inline(value, definitions: Sequence[tuple[sp.Symbol, sp.Expr]]):
    """``value`` (an expression, a matrix, or a tuple of them) with the step symbols of
    ``definitions`` replaced by what they stand for, in the inputs alone."""
    if isinstance(value, tuple):
        return tuple(inline(v, definitions) for v in value)
    roots = list(value) if isinstance(value, sp.MatrixBase) else [sp.sympify(value)]
    full: dict = {}
    for s, e in live(definitions, roots):
        full[s] = e.xreplace(full)
    if isinstance(value, sp.MatrixBase):
        return value.xreplace(full) if full else sp.Matrix(value)
    return roots[0].xreplace(full)


__all__ = ["Steps", "Inline", "Stepped", "inline", "live", "free_symbols"]
