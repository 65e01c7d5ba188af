"""codegen/lowering/straightline.py: the iterative CSE against SymPy's, definitions read once written into
their reader, dependency order, aliases, and cuts that keep what the rewrites made."""
from __future__ import annotations

import random

import pytest
import sympy as sp
from sympy.simplify.cse_main import tree_cse as sympy_tree_cse

from screwgen.codegen.lowering import count_ops
from screwgen.codegen.lowering.straightline import (INLINE_DEPTH, dependency_order, height, inline_single_use,
                                           split_deep, substitute_aliases, tree_cse)

a, b, c, d, x, y = sp.symbols("a b c d x y", real=True)


def _random_expr(rng: random.Random, syms: list, depth: int) -> sp.Expr:
    if depth == 0 or rng.random() < 0.25:
        return rng.choice(syms + [sp.Integer(2), sp.Rational(1, 3), -sp.Integer(1)])
    kind = rng.random()
    if kind < 0.15:
        return rng.choice([sp.sin, sp.cos, sp.sqrt])(_random_expr(rng, syms, depth - 1))
    args = [_random_expr(rng, syms, depth - 1) for _ in range(rng.randint(2, 4))]
    return sp.Mul(*args) if kind < 0.55 else sp.Add(*args)


def _inline(temps, outs):
    sub = {}
    for s, e in temps:
        sub[s] = e.xreplace(sub)
    return [o.xreplace(sub) for o in outs]


@pytest.mark.parametrize("seed", range(30))
def test_tree_cse_is_sympys_without_its_optimisations(seed):
    """The same temporaries in the same order, and the same reduced expressions, as SymPy's own
    tree_cse with no opt_cse substitutions (what sympy.cse runs after opt_cse)."""
    rng = random.Random(seed)
    syms = [a, b, c, d, x, y]
    shared = [_random_expr(rng, syms, 3) for _ in range(3)]
    exprs = [_random_expr(rng, syms + shared, 4) for _ in range(rng.randint(1, 6))]
    want = sympy_tree_cse(exprs, sp.numbered_symbols("t"), {}, "none")
    got = tree_cse(exprs, sp.numbered_symbols("t"))
    assert got == (list(want[0]), list(want[1]))


def test_tree_cse_skips_names_the_expressions_use():
    t0 = sp.Symbol("t0")
    reps, outs = tree_cse([(a + b) * t0, (a + b) * c], sp.numbered_symbols("t"))
    assert reps == [(sp.Symbol("t1"), a + b)] and outs == [sp.Symbol("t1") * t0, sp.Symbol("t1") * c]


def test_a_definition_read_once_is_written_into_its_reader():
    s0, s1, s2 = sp.symbols("sg_s0 sg_s1 sg_s2", real=True)
    defs = ((s0, a * b), (s1, s0 + c), (s2, s1 * s1 + s0))
    # s0 is read by s1 and s2 (twice: kept); s1 once, in s1 * s1 = s1**2 (one place: written in);
    # s2 by the output
    got_defs, got = inline_single_use(defs, [s2 + d])
    assert got_defs == ((s0, a * b),)
    assert got == [(s0 + c) ** 2 + s0 + d]
    # a subexpression that occurs twice is one place: CSE computes it once
    e = sp.sin(s1) * x + sp.sin(s1) * y
    assert inline_single_use(((s1, a + b),), [e])[1] == [e.xreplace({s1: a + b})]
    # nothing read once: the very inputs back
    defs2 = ((s0, a * b),)
    outs2 = [s0 + c, s0 * d]
    assert inline_single_use(defs2, outs2) == (defs2, outs2)


def test_a_chain_of_definitions_read_once_stops_growing_at_inline_depth():
    syms = sp.symbols(f"sg_s0:{3 * INLINE_DEPTH}", real=True)
    defs = [(syms[0], sp.sin(a))]
    for i in range(1, len(syms)):
        defs.append((syms[i], sp.sin(syms[i - 1]) + b))
    got_defs, (out,) = inline_single_use(tuple(defs), [syms[-1] * c])
    memo: dict = {}
    assert 2 <= len(got_defs) < len(defs)
    assert max(height(e, memo) for _, e in got_defs) <= INLINE_DEPTH + 2
    assert _inline(got_defs, [out]) == _inline(tuple(defs), [syms[-1] * c])


def test_dependency_order_places_what_a_definition_reads_first():
    t0, t1, t2, t3 = sp.symbols("t0:4")
    defs = {t2: t0 + t1, t0: a * b, t1: t0 * c, t3: x + y}
    order = dependency_order(defs, [t2, t3])
    assert [s for s, _ in order] == [t0, t1, t2, t3]
    assert dependency_order(defs, [t1]) == ((t0, a * b), (t1, t0 * c))  # t2, t3 not reached


def test_aliases_and_negated_symbols_are_substituted():
    t0, t1, t2, t3 = sp.symbols("t0:4")
    temps = ((t0, a * b), (t1, t0), (t2, -c), (t3, t1 + t2 * d))
    kept, outs = substitute_aliases(temps, [t3 - t2, t1 * 2])
    assert kept == ((t0, a * b), (t3, t0 - c * d))
    assert outs == [t3 + c, 2 * t0]
    assert sum(count_ops(e) for _, e in kept) + sum(count_ops(e) for e in outs) == 1 + 2 + 1 + 1


def test_a_cut_after_the_rewrites_keeps_their_form():
    """An unevaluated c·(a + b) (the lowering's undistributed form) is not distributed again when a
    part of it is cut out: the operations stay those counted."""
    deep = a
    for _ in range(70):
        deep = sp.sin(deep)
    e = sp.Mul(sp.Rational(1, 3), sp.Add(deep, b), evaluate=False)
    defs, (out,) = split_deep((), [e], max_depth=40, keep=True)
    assert defs and isinstance(out, sp.Mul) and out.args[0] == sp.Rational(1, 3)
    assert sum(count_ops(t) for _, t in defs) + count_ops(out) == count_ops(e)
    memo: dict = {}
    assert max(height(t, memo) for _, t in defs) <= 40 and height(out, memo) <= 40
    # without keep, the rebuilt product is SymPy's: 1/3 distributed over the sum
    _, (plain,) = split_deep((), [e], max_depth=40)
    assert isinstance(plain, sp.Add)
