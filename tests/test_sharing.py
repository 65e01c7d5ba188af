"""Pair sharing with an index (codegen.sharing) against a full recount each round: the same
temporaries and outputs, symbol for symbol, on hand-made ties, random code and real kernels' CSE.

``_recount`` is the pass as it was first written (quadratic: every round counts every pair of all
the code and rewrites all of it); it is the reference the index must reproduce exactly, because the
generated files must not change by a byte."""
from __future__ import annotations

import functools
import random
from collections import Counter

import pytest
import sympy as sp

from harness import BY_NAME
from screwgen.codegen.lowering import sharing
from screwgen.codegen.lowering import undistribute
from screwgen.codegen.lowering.sharing import _PairIndex, _occurrences, _pairs, _rewrite, share_pairs

_key = sp.default_sort_key


@functools.lru_cache(maxsize=None)
def _ref_pairs(e):
    return _pairs(e)


def _recount(temps, outputs, name="sg_t"):
    """The reference: recount everything every round (the first implementation, verbatim)."""
    defs = dict(temps)
    order = [s for s, _ in temps]
    outs = list(outputs)
    fresh = sp.numbered_symbols("sg_share", real=True)
    while True:
        occ: list = []
        for e in list(defs.values()) + outs:
            _occurrences(e, occ)
        counts = Counter(p for e in occ for p in _ref_pairs(e))
        repeated = [p for p, c in counts.items() if c >= 2]
        if not repeated:
            break
        pair = min(repeated, key=lambda p: (-counts[p], p[0], _key(p[1]), _key(p[2])))
        s = next(fresh)
        defs = {k: _rewrite(v, pair, s) for k, v in defs.items()}
        outs = [_rewrite(o, pair, s) for o in outs]
        defs[s] = pair[1] * pair[2] if pair[0] == "mul" else pair[1] + pair[3] * pair[2]
        order.append(s)
        for k in [k for k, v in defs.items() if v.is_Symbol or v.is_Number]:
            v = defs.pop(k)
            defs = {kk: vv.xreplace({k: v}) for kk, vv in defs.items()}
            outs = [o.xreplace({k: v}) for o in outs]
    placed: list = []
    seen: set = set()

    def place(x):
        if x in seen or x not in defs:
            return
        seen.add(x)
        for f in sorted(defs[x].free_symbols, key=_key):
            place(f)
        placed.append(x)

    for x in order:
        place(x)
    names = dict(zip(placed, sp.numbered_symbols(name, real=True)))
    return tuple((names[x], defs[x].xreplace(names)) for x in placed), [o.xreplace(names) for o in outs]


def _same(temps, outs):
    got, want = share_pairs(temps, outs), _recount(temps, outs)
    assert got[0] == want[0]
    assert got[1] == want[1]
    assert [sp.srepr(e) for _, e in got[0]] == [sp.srepr(e) for _, e in want[0]]  # Float digits too
    return got


a, b, c, d, x, y, z = sp.symbols("a b c d x y z", real=True)


def test_a_sign_tie_is_broken_by_first_occurrence_as_a_recount_does():
    """a + b and a − b both twice: the same rank, the one met first in the code wins."""
    for exprs in ([x * (a + b), y * (a - b), z * (a + b), c * (a - b)],
                  [x * (a - b), y * (a + b), z * (a - b), c * (a + b)]):
        temps, outs = _same((), exprs)
        first = next(f for f in exprs[0].args if f.is_Add)  # the sum met first
        assert len(temps) == 2 and temps[0][1] == first


def test_an_alias_made_by_a_rewrite_is_substituted_away():
    """t0 = a·b is the pair itself: after the rewrite t0 is a bare symbol and disappears."""
    t0, t1 = sp.symbols("t0 t1", real=True)
    temps = ((t0, a * b), (t1, 2 * a * b * x))
    _same(temps, [t0 * c + a * b * d, t1 * y])


def _random_expr(rng: random.Random, syms, depth: int) -> sp.Expr:
    if depth == 0 or rng.random() < 0.2:
        return rng.choice(syms)
    n = rng.randint(2, 4)
    args = [_random_expr(rng, syms, depth - 1) for _ in range(n)]
    if rng.random() < 0.5:
        return sp.Mul(rng.choice([1, -1, 2, -3, sp.Rational(1, 2)]), *args)
    return sp.Add(*[rng.choice([1, -1, 1, 2]) * t for t in args])


@pytest.mark.parametrize("seed", range(40))
def test_random_code_is_shared_as_a_recount_shares_it(seed):
    rng = random.Random(seed)
    syms = list(sp.symbols("a b c d e f", real=True))
    temps = []
    for i in range(rng.randint(0, 6)):
        s = sp.Symbol(f"t{i}", real=True)
        temps.append((s, _random_expr(rng, syms + [t for t, _ in temps], 3)))
        syms.append(s)
    outs = [_random_expr(rng, syms, 3) for _ in range(rng.randint(1, 8))]
    _same(tuple(temps), outs)


@pytest.mark.parametrize("name", ["se3_exp", "se3_log", "se3_right_jacobian_inverse", "se3_compose_jacobians",
                                  "screw_axis", "so3_left_jacobian"])
def test_a_kernels_cse_is_shared_as_a_recount_shares_it(name):
    """Real straight-line code: the chapter kernel's CSE, both ways the lowering forms it."""
    flat = [e for _, m in BY_NAME[name].symbolic().outputs for e in m]
    for pre in (lambda e: e, undistribute):
        reps, reduced = sp.cse([pre(e) for e in flat], symbols=sp.numbered_symbols("sg_t", real=True),
                               order="none")
        _same(tuple((s, undistribute(e)) for s, e in reps), [undistribute(e) for e in reduced])


def test_the_index_counts_what_a_recount_counts():
    """After entries are set, changed and removed, every count, location and user is a recount's."""
    rng = random.Random(7)
    syms = list(sp.symbols("a b c d e", real=True))
    index = _PairIndex()
    live: dict = {}
    for step in range(60):
        key = (rng.randint(0, 1), rng.randint(0, 9))
        e = None if rng.random() < 0.2 else _random_expr(rng, syms, 3)
        index.set(key, e)
        if e is None:
            live.pop(key, None)
        else:
            live[key] = e
        want: Counter = Counter()
        where: dict = {}
        for k, v in live.items():
            occ: list = []
            _occurrences(v, occ)
            for node in occ:
                for p in _pairs(node):
                    want[p] += 1
                    where.setdefault(p, set()).add(k)
        assert +index.counts == want
        assert {p: ks for p, ks in index.where.items() if ks} == where
        for s in syms:
            assert index.users.get(s, set()) == {k for k, v in live.items() if v.has(s)}
        repeated = [p for p, n in want.items() if n >= 2]
        if repeated:
            best = min(-want[p] for p in repeated)
            assert -want[index.most_frequent()] == best
        else:
            assert index.most_frequent() is None


def test_pair_counts_are_shared_not_copied():
    """The cached count of an expression is never changed by the index (it is shared)."""
    e = a * b * c + a * b * d
    before = dict(sharing._pair_counts(e))
    index = _PairIndex()
    index.set((0, 0), e)
    index.set((0, 1), e)
    index.set((0, 0), None)
    assert dict(sharing._pair_counts(e)) == before
