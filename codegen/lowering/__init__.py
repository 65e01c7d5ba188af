"""From a kernel's symbolic outputs to straight-line code: CSE once, shared by every backend.

The emitters print the same list of temporaries and the same output expressions, so the C, NumPy
and CasADi kernels are the same computation, and the operation count quoted in each C comment is
the count of what is printed.
"""
from __future__ import annotations

import functools
import weakref
from dataclasses import dataclass

import sympy as sp

from screwgen.derivations.steps import live

from ..model.registry import Argument, Kernel
from . import order, straightline
from .sharing import share_pairs


def _float_hash(self: sp.Float, _hash=sp.Float.__hash__) -> int:
    """SymPy's hash of a Float, computed once per Float: SymPy recomputes it (a conversion of the
    multiprecision value to a double) on every dict or set lookup, a tenth of a robot's generation.
    The value is SymPy's own, so every dict and set holds what it held, in the same order."""
    h = self._mhash
    if h is None:
        h = self._mhash = _hash(self)
    return h


sp.Float.__hash__ = _float_hash


@dataclass(frozen=True)
class Lowered:
    kernel: Kernel
    inputs: tuple[tuple[Argument, sp.Matrix], ...]
    temps: tuple[tuple[sp.Symbol, sp.Expr], ...]
    # each output: its argument and its row-major entries after CSE
    outputs: tuple[tuple[Argument, tuple[sp.Expr, ...]], ...]
    op_count: int

    @functools.cached_property  # a Lowered is immutable; the C model asks once per input entry
    def used_inputs(self) -> frozenset[sp.Symbol]:
        free = set()
        for _, e in self.temps:
            free |= e.free_symbols
        for _, es in self.outputs:
            for e in es:
                free |= e.free_symbols
        temps = {s for s, _ in self.temps}
        return frozenset(free - temps)


_LOWERED: weakref.WeakKeyDictionary[Kernel, Lowered] = weakref.WeakKeyDictionary()


def lower(k: Kernel) -> Lowered:
    """``k`` as straight-line code; computed once per kernel object (a Lowered is immutable)."""
    low = _LOWERED.get(k)
    if low is None:
        low = _LOWERED[k] = _lower(k)
    return low


def _lower(k: Kernel) -> Lowered:
    sym = k.symbolic()
    ops, temps, reduced = cse([e for _, m in sym.outputs for e in m], sym.steps)
    # the order of evaluation, decided here for every backend: each sum and product a binary node
    temps, reduced = order.associate(temps, reduced)
    # no temporary or output deeper than MAX_DEPTH (the same code, the same objects, when none is)
    cut, reduced = straightline.split_deep(temps, reduced, keep=True)
    if cut is not temps:
        names = dict(zip((s for s, _ in cut), sp.numbered_symbols("sg_t", real=True)))
        temps, reduced = order.associate(cut, reduced, names)
    if _ops(temps, reduced) != ops:
        raise AssertionError(f"kernel {k.name!r}: the association changed the operation count")
    outs = []
    pos = 0
    for a, m in sym.outputs:
        n = len(m)
        outs.append((a, tuple(reduced[pos:pos + n])))
        pos += n
    return Lowered(k, sym.inputs, temps, tuple(outs), ops)


def cse(flat: list[sp.Expr], steps: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()
        ) -> tuple[int, tuple[tuple[sp.Symbol, sp.Expr], ...], list[sp.Expr]]:
    """CSE done two ways and the cheaper kept: on the expressions as SymPy stores them, and after
    :func:`undistribute` (sums with a common rational factor kept whole). Neither wins everywhere:
    ½(a − b) shares better whole, 2ab + 2ac better distributed. Then pairs of factors and terms
    that still repeat are shared (:func:`~screwgen.codegen.lowering.sharing.share_pairs`), if that is
    cheaper. Returns (operations, temporaries, reduced expressions).

    ``steps`` are the definitions the expressions are written in (a derivation built as steps,
    :mod:`screwgen.derivations.steps`): those the expressions need become temporaries, shared by
    CSE with everything else (a step read once is written into its reader), and the others are
    dropped. Expressions deeper than
    :data:`~screwgen.codegen.lowering.straightline.MAX_DEPTH` are cut into temporaries first, so that no
    temporary or output is deeper."""
    defs, flat = straightline.split_deep(*straightline.inline_single_use(live(steps, flat), flat))
    best = None
    memo: dict = {}
    undistributed = [undistribute(e, memo) for e in flat]
    undistributed_defs = tuple((s, undistribute(e, memo)) for s, e in defs)
    for d, inputs in ((defs, flat), (undistributed_defs, undistributed)):
        if best is not None and all(u is e for u, e in zip(undistributed, flat)) and all(
                u[1] is e[1] for u, e in zip(undistributed_defs, defs)):
            break  # nothing to undistribute (a robot's Float coefficients): the same CSE again
        temps, reduced = _cse(d, inputs)
        temps = tuple((s, undistribute(e)) for s, e in temps)
        reduced = [undistribute(e) for e in reduced]
        ops = _ops(temps, reduced)
        if best is None or ops < best[0]:
            best = (ops, temps, reduced)
    # then the parts of products and sums that CSE does not share (screwgen.codegen.lowering.sharing)
    temps, reduced = share_pairs(best[1], best[2])
    temps = tuple((s, undistribute(e)) for s, e in temps)
    reduced = [undistribute(e) for e in reduced]
    ops = _ops(temps, reduced)
    if ops < best[0]:
        return ops, temps, reduced
    if defs:  # the steps' and CSE's temporaries, renamed in order as share_pairs renames its own
        # (a rename rebuilds, and SymPy distributes a number over a sum again: undistribute after)
        temps, reduced = straightline.rename(best[1], best[2])
        return best[0], tuple((s, undistribute(e)) for s, e in temps), [undistribute(e) for e in reduced]
    return best


def _cse(defs, flat):
    """CSE of the definitions and expressions together: (temporaries, reduced expressions), the
    definitions among the temporaries in dependency order (still named as the steps and CSE named
    them). Code without definitions goes through SymPy's ``cse``; code in steps through
    :func:`~screwgen.codegen.lowering.straightline.tree_cse`."""
    temps_gen = sp.numbered_symbols("sg_t", real=True)
    if not defs:
        # order="none" keeps the outputs' own structure; CSE then only shares what really repeats.
        replacements, reduced = sp.cse(list(flat), symbols=temps_gen, order="none")
        return tuple(replacements), reduced
    replacements, reduced = straightline.tree_cse([e for _, e in defs] + list(flat), temps_gen)
    merged = dict(replacements)
    merged.update((s, e) for (s, _), e in zip(defs, reduced))
    temps = straightline.dependency_order(merged, [s for s, _ in defs] + [s for s, _ in replacements])
    return straightline.substitute_aliases(temps, reduced[len(defs):])


def _ops(temps, reduced) -> int:
    return sum(count_ops(e) for _, e in temps) + sum(count_ops(e) for e in reduced)


def undistribute(e: sp.Expr, _memo: dict | None = None) -> sp.Expr:
    """Undo SymPy's automatic distribution of a rational factor over a sum: ½(a − b) is stored as
    a/2 − b/2 (three operations), printed here as (a − b)/2 (two). Only a coefficient common to
    every term is pulled out, so the value is unchanged and so, up to rounding, is the evaluation.
    Each distinct subexpression is visited once (a robot chain repeats its subtrees many times),
    bottom up without recursion."""
    if e.is_Atom:
        return e
    memo = {} if _memo is None else _memo
    stack = [e]
    while stack:
        x = stack[-1]
        if x in memo:
            stack.pop()
            continue
        todo = [a for a in x.args if not a.is_Atom and a not in memo]
        if todo:
            stack.extend(todo)
            continue
        stack.pop()
        args = [a if a.is_Atom else memo[a] for a in x.args]
        out = x.func(*args) if any(a is not b for a, b in zip(args, x.args)) else x
        if isinstance(out, sp.Add):
            out = _factor_common(out)
        memo[x] = out
    return memo[e]


def _factor_common(e: sp.Add) -> sp.Add | sp.Mul:
    """``e`` with each rational coefficient c (|c| ≠ 1) that two or more of its terms share pulled
    out of them: c·a + c·b + d → c·(a + b) + d. When the shared terms are all negative, −c is
    pulled out, so that the sum left is the one SymPy distributed the number over: a series'
    innermost Horner step a_{N−2} + a_{N−1} x with x = ω·ω is stored as a_{N−2} + a_{N−1}·w0² +
    a_{N−1}·w1² + a_{N−1}·w2², and becomes a_{N−2} + a_{N−1}·(w0² + w1² + w2²), whose sum CSE
    then shares with the temporary that holds x (plain Horner in x). When every term shares c
    (½(a − b)), the positive c is pulled out, as always."""
    groups: dict[sp.Rational, list[sp.Expr]] = {}
    for t in e.args:
        c = t.as_coeff_Mul()[0]
        if c.is_Rational and c != 0 and abs(c) != 1:
            groups.setdefault(abs(c), []).append(t)
    if len(groups) == 1:
        (c, ts), = groups.items()
        if len(ts) == len(e.args):
            return sp.Mul(c, sp.Add(*[t / c for t in ts]), evaluate=False)
    rest = list(e.args)
    factored = []
    for c, ts in groups.items():
        if len(ts) < 2:
            continue
        if all(order.negative(t) for t in ts):
            c = -c
        factored.append(sp.Mul(c, sp.Add(*[t / c for t in ts]), evaluate=False))
        for t in ts:
            rest.remove(t)
    if not factored:
        return e
    # an Add keeps an unevaluated c·(sum) term as it is (Add.flatten re-creates it unevaluated)
    return sp.Add(*rest, *factored)


@functools.lru_cache(maxsize=1 << 16)
def count_ops(e: sp.Expr) -> int:
    """Floating-point operations as the printers emit them: + - * / and a function call each 1;
    x**n for an integer n > 0 is n-1 multiplications, for n < 0 one more (the division); sqrt 1;
    a comparison, a logical operator and each branch of a Piecewise 1. A negation folded into
    a subtraction is free; a leading negation costs 1. A subexpression that occurs twice is
    counted twice (it is printed twice); each distinct one is analysed once, without recursion."""
    if e.is_Atom:
        return 0
    memo: dict = {}
    plans: dict = {}
    stack = [e]
    while stack:
        x = stack[-1]
        if x in memo:
            stack.pop()
            continue
        plan = plans.get(x)
        if plan is None:
            plan = plans[x] = _plan(x)
        todo = [c for c in plan[1] if not c.is_Atom and c not in memo]
        if todo:
            stack.extend(todo)
            continue
        stack.pop()
        own, parts = plan
        memo[x] = own + sum(0 if c.is_Atom else memo[c] for c in parts)
    return memo[e]


def _plan(e: sp.Expr) -> tuple[int, list]:
    """(operations of ``e``'s own node, the subexpressions whose operations add to them)."""
    if isinstance(e, sp.Add):
        terms = e.args
        neg = [order.negative(t) for t in terms]
        n = len(terms) - 1 + (1 if all(neg) else 0)
        # a negative term costs what its negation costs (the sign folds into a subtraction): the
        # same factors, less the leading negation of a coefficient −1
        n -= sum(1 for t, m in zip(terms, neg) if m and t.is_Mul and t.args[0] == -1)
        return n, list(terms)
    if isinstance(e, sp.Mul):
        coeff, rest = e.as_coeff_Mul()
        num, den = [], []
        n = 0
        for f in sp.Mul.make_args(rest):
            if isinstance(f, sp.Pow) and f.exp.is_Rational and f.exp < 0:
                # the denominator's factor b**k, counted as _plan counts it, without building it
                k = -f.exp
                n += int(k) - 1 if k.is_Integer else 1
                den.append(f.base)
            else:
                num.append(f)
        if abs(coeff) != 1:
            num.append(coeff)  # a number: one operand, no operations of its own
        n += max(len(num) - 1, 0)
        if den:
            n += len(den)  # one division, len-1 multiplications
        if coeff == -1:
            n += 1
        return n, num + den
    if isinstance(e, sp.Pow):
        b, x = e.args
        if x.is_Integer:
            return abs(int(x)) - 1 + (1 if x < 0 else 0), [b]
        if x == sp.Rational(1, 2):
            return 1, [b]
        if x == -sp.Rational(1, 2):
            return 2, [b]
        return 1, [b, x]
    if isinstance(e, sp.Piecewise):
        return len(e.args) - 1, [part for ex, c in e.args for part in (ex, c)]
    # a function call, a relation or a logical operator
    return 1, list(e.args)
