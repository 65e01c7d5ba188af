"""derivations.chain.product against SymPy's own ``A * B``: the very same entries (srepr, so Float
digits and the structure of every sum too), on the shapes a chain multiplies and on the cases where
the order of the terms matters (floating-point like terms, a stored 0.0)."""
from __future__ import annotations

import random

import pytest
import sympy as sp

from screwgen.derivations.chain import product

x, y, z = sp.symbols("x y z", real=True)


def _entry(rng: random.Random) -> sp.Expr:
    pick = rng.random()
    if pick < 0.3:
        return sp.Integer(0)
    if pick < 0.4:
        return sp.Integer(rng.choice([1, -1, 2]))
    if pick < 0.5:
        return sp.Rational(rng.randint(-5, 5), rng.randint(1, 4))
    if pick < 0.65:
        return sp.Float(rng.uniform(-1, 1), 17)
    if pick < 0.8:
        return rng.choice([sp.sin(x), sp.cos(y), x * y])
    return rng.choice([x, y, z]) * sp.Float(rng.choice([0.1, 0.2, 0.3]), 17) + rng.choice([0, 1, x])


def _same(A, B):
    got, want = product(A, B), A * B
    assert got.shape == want.shape
    assert [sp.srepr(e) for e in got] == [sp.srepr(e) for e in want]


@pytest.mark.parametrize("shape", [(4, 4, 4), (3, 3, 1), (3, 3, 3), (6, 8, 1), (2, 5, 3)])
@pytest.mark.parametrize("seed", range(12))
def test_the_entries_are_sympys(shape, seed):
    rng = random.Random(seed)
    m, n, o = shape
    _same(sp.Matrix(m, n, lambda i, j: _entry(rng)), sp.Matrix(n, o, lambda i, j: _entry(rng)))


def test_floating_point_like_terms_are_summed_in_sympys_order():
    """0.1 x + 0.2 x + 0.3 x: the coefficient's rounding depends on the order of the sum."""
    A = sp.Matrix([[sp.Float(0.1, 17), sp.Float(0.2, 17), sp.Float(0.3, 17)]])
    B = sp.Matrix([x, x, x])
    _same(A, B)
    _same(B.T, sp.Matrix([sp.Float(0.7, 17), sp.Float(1e-17, 17), sp.Float(-0.7, 17)]))


def test_a_sum_that_is_zero_is_not_stored():
    A = sp.Matrix([[sp.Float(0.5, 17), sp.Float(-0.5, 17)], [x, -x]])
    _same(A, sp.Matrix([[1, 0], [1, 0]]))
    _same(sp.Matrix([[sp.Float(0.0), x]]), sp.Matrix([y, z]))  # a stored 0.0 times y
    _same(sp.Matrix([[sp.Float(0.0)]]), sp.Matrix([[1]]))  # a stored 0.0 (0.0 != 0 in SymPy) times 1


@pytest.mark.parametrize("seed", range(6))
def test_more_than_eight_inner_terms(seed):
    """Beyond 8 inner terms SymPy's order of k is a hash table's: a vector of distinct symbols A
    does not contain (J_s q̇) makes it irrelevant, anything else is left to SymPy."""
    rng = random.Random(seed)
    n = 32
    A = sp.Matrix(6, n, lambda i, j: _entry(rng) if rng.random() < 0.3 else 0)
    q_dot = sp.Matrix(sp.symbols(f"qd0:{n}", real=True))
    _same(A, q_dot)
    _same(A, sp.Matrix(n, 1, lambda i, j: _entry(rng)))  # not symbols: SymPy's own product
    _same(A.subs(x, q_dot[3]), q_dot)  # A contains an entry of B: SymPy's own product
