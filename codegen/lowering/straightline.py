"""Straight-line code as the lowering hands it on: definitions in dependency order, no aliases, and
no expression deeper than :data:`MAX_DEPTH`.

Everything after the lowering walks expressions recursively: SymPy's CSE, its printers, the
CasADi source printer, Python's own compiler for the generated modules. So the lowering
guarantees a bound on the depth of every temporary and output (:func:`split_deep`): a deeper
expression, which a derivation not written in steps can give (a user's kernel nesting a function
300 times, a product of 300 exponentials), is cut into temporaries of at most that depth. The
walks here are iterative, so they run on expressions of any depth.

The bound is far above what the chapter's kernels reach (31 before CSE), so their code is never
cut, and low enough that a printer's recursion (a few frames per level) stays well inside
Python's default limit.
"""
from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence

import sympy as sp

#: The deepest expression handed to CSE and the printers (levels of nested operations).
MAX_DEPTH = 64
#: A step read once is written into its reader only while it is at most this deep (a chain of
#: steps each read once would otherwise become one expression as deep as the chain).
INLINE_DEPTH = 12

_key = sp.default_sort_key


def height(e: sp.Expr, memo: dict | None = None) -> int:
    """Levels of nested operations in ``e`` (an atom: 0), without recursion."""
    memo = {} if memo is None else memo
    stack = [e]
    while stack:
        x = stack[-1]
        if x in memo:
            stack.pop()
            continue
        if x.is_Atom or not x.args:
            memo[x] = 0
            stack.pop()
            continue
        pending = [a for a in x.args if a not in memo]
        if pending:
            stack.extend(pending)
            continue
        stack.pop()
        memo[x] = 1 + max(memo[a] for a in x.args)
    return memo[e]


def split_deep(definitions: Sequence[tuple[sp.Symbol, sp.Expr]], exprs: Sequence[sp.Expr],
               max_depth: int = MAX_DEPTH, prefix: str = "sg_d", keep: bool = False):
    """(definitions, exprs) with every subexpression that would make an expression deeper than
    ``max_depth`` made a temporary of its own (named ``prefix0``, ``prefix1``, …), defined just
    before its first user. Returns the inputs themselves (the same objects) when nothing is that
    deep. ``keep``: sums and products around a cut keep their form as it is (an unevaluated
    c·(a + b) is not distributed again), as code already lowered needs."""
    memo: dict = {}
    fresh = sp.numbered_symbols(prefix, real=True)
    for _ in range(8):  # a rebuilt sum or product can re-associate (2·(a + b) → 2a + 2b): cut again
        if all(height(r, memo) <= max_depth for r in [e for _, e in definitions] + list(exprs)):
            return definitions, exprs
        definitions, exprs = _cut(definitions, exprs, max_depth, fresh, memo, keep)
    raise ValueError(f"an expression could not be cut to depth {max_depth}")


def _rebuilt(x: sp.Expr, args: list, keep: bool) -> sp.Expr:
    if keep:  # unevaluated: code already lowered keeps its sums', products' and powers' form
        try:
            return x.func(*args, evaluate=False)
        except TypeError:
            pass
    return x.func(*args)


def _cut(definitions, exprs, max_depth, fresh, memo, keep):
    new: dict = {}  # subexpression -> (rebuilt, its height after the cuts)
    cut: dict = {}  # subexpression -> the temporary that holds it
    pending_defs: list = []

    def rebuild(root: sp.Expr) -> sp.Expr:
        stack = [root]
        while stack:
            x = stack[-1]
            if x in new:
                stack.pop()
                continue
            if x.is_Atom or not x.args:
                new[x] = (x, 0)
                stack.pop()
                continue
            todo = [a for a in x.args if a not in new]
            if todo:
                stack.extend(todo)
                continue
            stack.pop()
            args = []
            for a in x.args:
                r, h = new[a]
                if h >= max_depth:  # this child would make x too deep: it becomes a temporary
                    s = cut.get(a)
                    if s is None:
                        s = cut[a] = next(fresh)
                        pending_defs.append((s, r))
                    r, h = s, 0
                args.append(r)
            rebuilt = _rebuilt(x, args, keep) if any(r is not a for r, a in zip(args, x.args)) else x
            new[x] = (rebuilt, height(rebuilt, memo))
        return new[root][0]

    out_defs: list = []
    for s, e in definitions:
        r = rebuild(e)
        out_defs.extend(pending_defs)
        pending_defs.clear()
        out_defs.append((s, r))
    out_exprs = [rebuild(e) for e in exprs]
    out_defs.extend(pending_defs)
    return tuple(out_defs), out_exprs


def inline_single_use(definitions: Sequence[tuple[sp.Symbol, sp.Expr]], exprs: Sequence[sp.Expr]):
    """(definitions, exprs) with each definition that is read in one place only written into its
    reader instead: a temporary read once shares nothing, and inside its reader CSE, the rewrites
    and pair sharing see the whole expression (a hand-written recursion would not name it either).
    A place is a distinct subexpression: one that occurs twice is computed once, by CSE. Only
    definitions at most :data:`INLINE_DEPTH` deep (after their own readings are written in) are
    written into their readers. Returns the inputs themselves when no definition is read once."""
    uses: Counter = Counter()
    seen: set = set()
    for root in [e for _, e in definitions] + list(exprs):
        if root.is_Symbol:
            uses[root] += 1
        stack = [root]
        while stack:
            x = stack.pop()
            if x.is_Atom or x in seen:
                continue
            seen.add(x)
            for a in x.args:
                if a.is_Symbol:
                    uses[a] += 1
                else:
                    stack.append(a)
    once = {s for s, _ in definitions if uses[s] == 1}
    if not once:
        return definitions, exprs
    sub: dict = {}
    kept = []
    memo: dict = {}
    for s, e in definitions:  # a definition reads only those before it: one pass substitutes all
        e = e.xreplace(sub) if sub else e
        if s in once and height(e, memo) <= INLINE_DEPTH:
            sub[s] = e
        else:
            kept.append((s, e))
    if not sub:
        return definitions, exprs
    return tuple(kept), [e.xreplace(sub) for e in exprs]


def tree_cse(exprs: Sequence[sp.Expr], symbols: Iterable[sp.Symbol]):
    """Common subexpressions of ``exprs`` made temporaries, SymPy's ``tree_cse`` without its
    optimisations pass and without recursion: a subexpression reached twice (a repeated one's own
    parts are not counted again) becomes the next of ``symbols``. Returns (replacements in
    dependency order, reduced expressions), as ``sympy.cse`` does.

    SymPy's ``cse`` also runs ``opt_cse`` first, which shares parts of sums and products; on code
    written as steps that is :func:`~screwgen.codegen.lowering.sharing.share_pairs`'s job, and ``opt_cse``
    was the dearest part of CSE there."""
    repeated: set = set()
    seen: set = set()
    names: set = set()
    stack = list(exprs)
    while stack:
        x = stack.pop()
        if x.is_Atom:
            if x.is_Symbol:
                names.add(x.name)
            continue
        if x in seen:
            repeated.add(x)
            continue
        seen.add(x)
        stack.extend(x.args)
    fresh = (t for t in symbols if t.name not in names)
    done: dict = {}
    replacements: list = []
    reduced = []
    for root in exprs:
        stack = [root]
        while stack:  # post-order, arguments left to right: the temporaries in SymPy's order
            x = stack[-1]
            if x in done:
                stack.pop()
                continue
            if x.is_Atom or not x.args:
                done[x] = x
                stack.pop()
                continue
            todo = [a for a in x.args if a not in done]
            if todo:
                stack.extend(reversed(todo))
                continue
            stack.pop()
            args = [done[a] for a in x.args]
            new = x.func(*args) if any(a is not b for a, b in zip(args, x.args)) else x
            if x in repeated:
                t = next(fresh)
                replacements.append((t, new))
                new = t
            done[x] = new
        reduced.append(done[root])
    return replacements, reduced


def dependency_order(defs: dict, order: Iterable[sp.Symbol]) -> tuple[tuple[sp.Symbol, sp.Expr], ...]:
    """The definitions ``defs`` (symbol -> expression) listed so that each comes after the
    definitions it uses: in ``order``, each preceded by those of its dependencies not yet listed
    (depth first, in sort-key order). Definitions not reached from ``order`` are left out."""
    placed: list = []
    seen: set = set()
    for root in order:
        if root in seen or root not in defs:
            continue
        seen.add(root)
        stack = [(root, iter(sorted(defs[root].free_symbols, key=_key)))]
        while stack:
            x, deps = stack[-1]
            for f in deps:
                if f not in seen and f in defs:
                    seen.add(f)
                    stack.append((f, iter(sorted(defs[f].free_symbols, key=_key))))
                    break
            else:
                stack.pop()
                placed.append(x)
    return tuple((x, defs[x]) for x in placed)


def _negated_atom(e: sp.Expr) -> bool:
    return e.is_Mul and len(e.args) == 2 and e.args[0] is sp.S.NegativeOne and e.args[1].is_Atom


def substitute_aliases(temps: Sequence[tuple[sp.Symbol, sp.Expr]], exprs: Sequence[sp.Expr]):
    """(temps, exprs) without the temporaries defined as a bare symbol or number, or as −x for a
    symbol x (CSE names a −x that repeats, an operation that a sum reading x saves by subtracting):
    their users read what they stand for instead."""
    alias: dict = {}
    kept = []
    for s, e in temps:
        e = e.xreplace(alias) if alias else e
        if e.is_Symbol or e.is_Number or _negated_atom(e):
            alias[s] = e
        else:
            kept.append((s, e))
    if not alias:
        return tuple(temps), list(exprs)
    return tuple(kept), [e.xreplace(alias) for e in exprs]


def rename(temps: Sequence[tuple[sp.Symbol, sp.Expr]], exprs: Sequence[sp.Expr], name: str = "sg_t"):
    """The temporaries renamed ``name0``, ``name1``, … in their order, and their users with them."""
    names = dict(zip((s for s, _ in temps), sp.numbered_symbols(name, real=True)))
    return tuple((names[s], e.xreplace(names)) for s, e in temps), [e.xreplace(names) for e in exprs]
