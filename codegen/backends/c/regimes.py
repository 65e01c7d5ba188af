"""A kernel's regimes: its data-dependent selects between costly arms as one branch per regime.

The lowered form selects with Piecewise: the logs choose the near-π formula or the general one and,
in the general one, the small-angle series or atan2 (eq. 4.5's inverse); the exps choose the series
or the closed form. Printed as ``c ? a : b`` on every use, both arms are computed and the compiler
branches on the same condition at every select (the logs compiled to 28 jumps, two mispredicted per
call on random rotations). Here a condition that selects between costly arms is a *regime*: the
condition is computed once and one ``if`` leads to a straight-line block in which every select on it
is resolved, so a block computes only what its regime uses. A select between cheap arms (the
near-π axis among three sums, a sign) stays a select, which the compiler can make branch-free.

Resolving a select by the value of its condition is the select's own meaning, so every block computes
bit for bit what the selects computed, NaN included (a comparison with NaN is false in C as in
SymPy's Piecewise order, and the same arm is taken). A regime implied by the regimes already taken
is resolved without a branch (θ near π is not θ near 0); only conditions on one value against a
constant are compared, and a comparison's falsity is not taken to bound the value (NaN compares
false with everything).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.core.relational import Relational

#: an arm with at least this many operations is costly (a call or a division always is)
COSTLY_OPS = 4


@dataclass(frozen=True)
class Block:
    """Items in order: a Temp (one temporary, with the enclosing regimes resolved) or a Branch."""

    items: tuple

    def branches(self) -> int:
        return sum(1 + i.then.branches() + i.orelse.branches() for i in self.items if isinstance(i, Branch))


@dataclass(frozen=True)
class Branch:
    """``if (cond) then else orelse``: both assign ``declared`` ((symbol, an expression of its type)),
    the values the two regimes compute differently, declared before the ``if``."""

    cond: sp.Basic  # a Boolean expression of model symbols
    declared: tuple
    then: Block
    orelse: Block


def _costly(e: sp.Basic) -> bool:
    """A call, a division or COSTLY_OPS operations; a select (Piecewise, Max, Min) costs its
    costliest arm, its comparisons nothing."""
    from ...lowering import count_ops
    for f in sp.preorder_traversal(e):
        if isinstance(f, sp.Function) and not isinstance(f, (sp.Max, sp.Min, sp.Piecewise)):
            return True
        if isinstance(f, sp.Pow) and not (f.exp.is_Integer and f.exp > 0):
            return True  # a division or a root
    return _ops(e) >= COSTLY_OPS


def _ops(e: sp.Basic) -> int:
    from ...lowering import count_ops
    if isinstance(e, sp.Piecewise):
        return max(_ops(arm) for arm, _ in e.args)
    if isinstance(e, (sp.Max, sp.Min)):
        return max(_ops(a) for a in e.args)
    if not e.args or not isinstance(e, sp.Expr):
        return 0
    selects = {f: sp.Dummy() for f in e.atoms(sp.Piecewise, sp.Max, sp.Min)}
    return count_ops(e.xreplace(selects)) + sum(_ops(f) for f in selects)


def _regime_conditions(e: sp.Basic) -> list[sp.Basic]:
    """Conditions of the selects in ``e`` that choose between costly arms, outermost first."""
    out = []
    for f in sp.preorder_traversal(e):
        if isinstance(f, sp.Piecewise) and any(_costly(arm) for arm, _ in f.args):
            out += [c for _, c in f.args if c is not sp.true and c != True]  # noqa: E712
    return out


# -- what the regimes taken so far imply ---------------------------------------------------------
def _interval(rel: Relational) -> tuple[sp.Basic, tuple] | None:
    """``x op c`` (either side) as (x, (lo, lo_closed, hi, hi_closed)): the values for which it is true."""
    lhs, rhs, op = rel.lhs, rel.rhs, rel.rel_op
    if lhs.is_number and not rhs.is_number:
        lhs, rhs, op = rhs, lhs, {"<": ">", ">": "<", "<=": ">=", ">=": "<="}.get(op, op)
    if not rhs.is_number or lhs.is_number or op not in ("<", ">", "<=", ">="):
        return None
    c = sp.nsimplify(rhs)
    inf = sp.oo
    return lhs, {"<": (-inf, False, c, False), "<=": (-inf, False, c, True),
                 ">": (c, False, inf, False), ">=": (c, True, inf, False)}[op]


def _complement(i):
    lo, loc, hi, hic = i
    return (hi, not hic, sp.oo, False) if lo == -sp.oo else (-sp.oo, False, lo, not loc)


def _subset(i, j) -> bool:
    lo, loc, hi, hic = i
    lo2, loc2, hi2, hic2 = j
    return bool((lo > lo2 or (lo == lo2 and (loc2 or not loc))) and (hi < hi2 or (hi == hi2 and (hic2 or not hic))))


def _disjoint(i, j) -> bool:
    lo, loc, hi, hic = i
    lo2, loc2, hi2, hic2 = j
    return bool(hi < lo2 or (hi == lo2 and not (hic and loc2)) or hi2 < lo or (hi2 == lo and not (hic2 and loc)))


def implied(cond: sp.Basic, taken: dict, definitions: dict) -> bool | None:
    """True or False if the regimes ``taken`` (condition -> bool) decide ``cond``, else None."""
    mine = _interval(definitions.get(cond, cond)) if isinstance(definitions.get(cond, cond), Relational) else None
    if mine is None:
        return None
    x, want = mine
    for c, value in taken.items():
        d = definitions.get(c, c)
        other = _interval(d) if isinstance(d, Relational) else None
        if other is None or other[0] != x:
            continue
        known = other[1]
        if value:
            if _subset(known, want):
                return True
            if _disjoint(known, want):
                return False
        elif _subset(want, known):  # cond true only where c is true, and c is false (or x NaN)
            return False
    return None


# -- the blocks ----------------------------------------------------------------------------------
def regimes(temps, outputs) -> Block:
    """The block of a kernel's temporaries ``temps`` ((symbol, expression), in order) that the
    symbols ``outputs`` (its stores' values) read."""
    temps = tuple(temps)
    definitions = {s: e for s, e in temps}
    return _block(temps, definitions, set(outputs), {}, frozenset(), frozenset())


def _decided(taken: dict) -> tuple:
    return tuple(sorted(((c, sp.true if v else sp.false) for c, v in taken.items()),
                        key=lambda cv: sp.default_sort_key(cv[0])))


def _resolve(e: sp.Basic, taken: dict) -> sp.Basic:
    return e.xreplace({c: sp.true if v else sp.false for c, v in taken.items()}) if taken else e


def _needed(temps, definitions, targets, taken, done=frozenset()) -> dict:
    """The temporaries ``targets`` read (themselves included) under ``taken``, symbol -> resolved
    expression, in order, without those in ``done``."""
    need = set(targets)
    resolved = {}
    for s, e in reversed(temps):
        if s in need and s not in done:
            r = _resolve(e, taken)
            resolved[s] = r
            need |= {f for f in r.free_symbols if f in definitions}
    return {s: resolved[s] for s, _ in temps if s in resolved}


def _block(temps, definitions, targets, taken, done, joined) -> Block:
    """The items that compute ``targets`` under the regimes ``taken``, given the temporaries
    ``done`` (computed in an enclosing block) and ``joined`` (declared there, assigned here)."""
    items: list = []
    while True:
        need = _needed(temps, definitions, targets, taken, done)
        cond = None
        for c in (c for e in need.values() for c in _regime_conditions(e)):
            value = implied(c, taken, definitions)
            if value is None:
                cond = c
                break
            taken = {**taken, c: value}
            break
        else:
            items += [Temp(s, definitions[s], s in joined, _decided(taken)) for s in need]
            return Block(tuple(items))
        if cond is None:
            continue  # a regime implied by those taken: resolved, look again
        then, orelse = ({**taken, cond: v} for v in (True, False))
        need_t = _needed(temps, definitions, targets, then, done)
        need_f = _needed(temps, definitions, targets, orelse, done)
        # before the branch: what the condition reads and what both regimes compute alike
        before = set(_needed(temps, definitions, {f for f in cond.free_symbols if f in definitions}, taken, done))
        before |= {s for s in need if _settled(s, need, need_t, need_f)}
        # in the branch: what the regimes compute differently; after it, what reads those alike
        differ = {s for s in (need_t.keys() | need_f.keys()) - before if need_t.get(s) != need_f.get(s)}
        after = {s for s in need_t.keys() & need_f.keys() - before - differ}
        read_after = set(targets).union(*(need_t[s].free_symbols for s in after))
        differ &= read_after  # the rest is computed inside its regime only, where it is read
        # what the branch computes anyway (the values that differ read it) is not computed again after it
        differ |= after & (_reads(differ, need_t) | _reads(differ, need_f))
        items += [Temp(s, definitions[s], s in joined, _decided(taken)) for s in need if s in before]
        done = done | before
        new = tuple(s for s, _ in temps if s in differ and s not in joined)
        items.append(Branch(cond, tuple((s, need_t[s]) for s in new),
                            _block(temps, definitions, differ, then, done, joined | set(new)),
                            _block(temps, definitions, differ, orelse, done, joined | set(new))))
        done = done | differ
        # the rest reads the same expressions in both regimes (its own regimes come next)


@dataclass(frozen=True)
class Temp:
    """A temporary as the model defines it, printed with the selects that ``decided`` settles
    resolved ((condition, value) pairs: the regimes of the enclosing branches). The expression is
    not rewritten: a resolved select prints as its arm in parentheses, so the arithmetic around it
    (its order, its roundings) is the same as with the select."""

    symbol: sp.Symbol
    expr: sp.Basic
    assign: bool  # declared in an enclosing block (a value the regimes compute differently)
    decided: tuple = ()

    def resolved(self) -> sp.Basic:
        return _resolve(self.expr, dict(self.decided))


def _reads(targets, need: dict) -> set:
    """Every temporary in ``need`` that ``targets`` read, directly or not (not themselves)."""
    out, stack = set(), [f for t in targets if t in need for f in need[t].free_symbols]
    while stack:
        x = stack.pop()
        if x in need and x not in out:
            out.add(x)
            stack += list(need[x].free_symbols)
    return out


def _settled(s, need, need_t, need_f) -> bool:
    """Whether ``s`` and everything it reads has the same expression in both regimes, with no
    regime left to resolve in it."""
    stack, seen = [s], set()
    while stack:
        x = stack.pop()
        if x in seen:
            continue
        seen.add(x)
        if not (x in need_t and x in need_f and need_t[x] == need[x] == need_f[x]) or _regime_conditions(need[x]):
            return False
        stack += [f for f in need[x].free_symbols if f in need]
    return True
