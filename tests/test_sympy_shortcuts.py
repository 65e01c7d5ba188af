"""The generator's shortcuts past SymPy's slow paths give SymPy's own answers: the Float hash
computed once, a number's sign read off its value, a product's precedence, the printers' dispatch
and doprint, and steps.live's index kept across kernels. Each is compared with what SymPy (or the
plain definition) gives, on the chapter's and a robot's lowered code and on the cases each
shortcut hands back to SymPy."""
from __future__ import annotations

import random

import pytest
import sympy as sp
from sympy.printing.codeprinter import CodePrinter
from sympy.printing.precedence import precedence

from screwgen.codegen.backends.c import function_model
from screwgen.codegen.backends.c.printer import ScrewgenC99Printer
from screwgen.codegen.backends.numpy.printer import ScrewgenNumPyPrinter
from screwgen.codegen.chapter import chapter_kernels
from screwgen.codegen.lowering import _float_hash, lower
from screwgen.codegen.lowering import order
from screwgen.derivations.steps import Steps, free_symbols, live

x, y = sp.symbols("x y", real=True)
SYMPY_FLOAT_HASH = _float_hash.__defaults__[0]


def _floats():
    rng = random.Random(7)
    values = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1.7976931348623157e308, 0.1, 1 / 3]
    values += [rng.uniform(-10, 10) for _ in range(50)] + [rng.uniform(-1, 1) * 10.0 ** rng.randint(-300, 300)
                                                           for _ in range(50)]
    return [sp.Float(v) for v in values] + [sp.Float("0.1", 30), sp.Float("-2.5", 50)]


def test_float_hash_is_sympys():
    for f in _floats():
        h = SYMPY_FLOAT_HASH(f)
        assert hash(f) == h and hash(f) == h  # computed, then kept
        assert hash(sp.Float(f)) == h
    assert {sp.Float(1.5): 1}[sp.Float(1.5)] == 1


def test_negative_number_is_sympys():
    numbers = _floats() + [sp.Rational(-1, 3), sp.Rational(2, 7), sp.Integer(-2), sp.S.Zero, sp.S.NegativeOne,
                           sp.S.Half, sp.oo, -sp.oo, sp.zoo, sp.nan, sp.pi]
    for c in numbers:
        assert order.negative_number(c) is bool(c.is_extended_negative), c
        assert order.negative(c) is c.could_extract_minus_sign(), c
    for t in [-2 * x, 2 * x, -x, sp.Float(-1.5) * x * y, x ** 2, -x ** 2, sp.sin(x), x - y, -x - y]:
        assert order.negative(t) == t.could_extract_minus_sign(), t


def _lowered():
    ks = chapter_kernels()
    return [lower(k) for k in ks]


@pytest.fixture(scope="module")
def lowered():
    return _lowered()


def _nodes(lows):
    for low in lows:
        for _, e in low.temps:
            yield from sp.preorder_traversal(e)
        for _, es in low.outputs:
            for e in es:
                yield from sp.preorder_traversal(e)


def test_precedence_is_sympys(lowered):
    seen = 0
    for e in _nodes(lowered):
        assert order._precedence(e) == precedence(e), e
        seen += 1
    assert seen > 1000


def _sympys(printer):
    """``printer`` with SymPy's own dispatch and doprint (the mixin's shortcuts bypassed)."""
    class Plain(type(printer)):
        def _print(self, expr, **kwargs):
            return super(order.Spelling, self)._print(expr, **kwargs)

        def doprint(self, expr, assign_to=None):
            return CodePrinter.doprint(self, expr, assign_to)

        def _operand(self, e, level, right):
            saved = order._precedence
            order._precedence = precedence
            try:
                return super()._operand(e, level, right)
            finally:
                order._precedence = saved

    plain = object.__new__(Plain)
    plain.__dict__.update({k: v for k, v in printer.__dict__.items() if k != "_atoms"})
    return plain


@pytest.mark.parametrize("which", ["c double", "c float", "numpy"])
def test_printers_print_as_sympys_dispatch(lowered, which):
    for low in lowered:
        model = function_model(low, "sg_o")
        names = {e: f"{p}[{i}]" for e, p, i in model.entries}
        names.update((s, s.name) for s, _ in model.temps)
        fast = (ScrewgenNumPyPrinter(names) if which == "numpy"
                else ScrewgenC99Printer(names, which == "c float"))
        plain = _sympys(fast)
        for _, e in model.temps:
            assert fast.doprint(e) == plain.doprint(e)
        for st in model.stores:
            if not st.value.is_Integer:
                assert fast.doprint(st.value) == plain.doprint(st.value)


def test_doprint_hands_back_what_sympy_rewrites():
    names = {x: "x", y: "y"}
    f = sp.Function("f")
    cases = [sp.re(sp.UnevaluatedExpr(x)) + y, sp.Float("2.50"), x * sp.Float("2.50"), f(x) + y,
             sp.Float(1e300) * x]
    for pr in (ScrewgenC99Printer(names), ScrewgenC99Printer(names, True), ScrewgenNumPyPrinter(names)):
        plain = _sympys(pr)
        for e in cases:
            try:
                expected = plain.doprint(e)
            except Exception as err:  # the same refusal
                with pytest.raises(type(err)):
                    pr.doprint(e)
                continue
            assert pr.doprint(e) == expected, e


def _live_reference(definitions, roots):
    index = {s: i for i, (s, _) in enumerate(definitions)}
    need: set = set()
    stack = [s for r in roots for s in free_symbols(r) if s in index]
    while stack:
        s = stack.pop()
        if s in need:
            continue
        need.add(s)
        stack.extend(v for v in free_symbols(definitions[index[s]][1]) if v in index and v not in need)
    return tuple(d for d in definitions if d[0] in need)


def test_live_across_records_and_lengths():
    rng = random.Random(11)
    a, b = Steps("sg_a"), Steps("sg_b")
    syms = {id(a): [x, y], id(b): [x, y]}
    snapshots = []
    for _ in range(60):
        s = rng.choice([a, b])
        pool = syms[id(s)]
        e = rng.choice(pool) * rng.choice(pool) + rng.choice(pool) + rng.randint(1, 9)
        pool.append(s.bind(e))
        snapshots.append((s, s.definitions))
    order_ = snapshots + list(reversed(snapshots)) + rng.sample(snapshots, len(snapshots))
    for s, defs in order_:
        roots = [syms[id(s)][k] for k in rng.sample(range(len(syms[id(s)])), 3)]
        assert live(defs, roots) == _live_reference(defs, roots)
        assert live(list(defs), roots) == _live_reference(defs, roots)
