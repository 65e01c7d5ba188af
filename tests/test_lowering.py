"""Lowering: CSE, undistributed factors and pair sharing give fewer operations and the same values."""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from harness import KERNEL_IDS, KERNELS
from screwgen.codegen.lowering import count_ops, cse, lower
from screwgen.codegen.lowering.sharing import share_pairs

a, b, c, d, x, y = sp.symbols("a b c d x y", real=True)


def _inline(temps, outs):
    sub = {}
    for s, e in temps:
        sub[s] = e.xreplace(sub)
    return [o.xreplace(sub) for o in outs]


def test_a_product_inside_products_is_shared():
    exprs = [2 * a * b * x * y - c, 2 * a * b * x * y + c, 2 * a * b * d]
    ops, temps, outs = cse(exprs)
    plain = sum(count_ops(e) for e in exprs)
    assert ops <= 8 < plain, (ops, temps, outs)  # 2ab (2), 2ab·x·y (2), ±c (2), ·d (1) = 7 or 8
    assert [sp.expand(e) for e in _inline(temps, outs)] == [sp.expand(e) for e in exprs]


def test_a_sum_used_negated_and_plain_is_shared():
    exprs = [-a * x - b * y - c * d + d, a * x + b * y + c * d]
    temps, outs = share_pairs((), exprs)
    ops = sum(count_ops(e) for _, e in temps) + sum(count_ops(e) for e in outs)
    assert ops == 6, (temps, outs)  # three products and two additions, once; then one subtraction (was 11)
    assert [sp.expand(e) for e in _inline(temps, outs)] == [sp.expand(e) for e in exprs]


def test_sharing_never_rewrites_what_occurs_once():
    exprs = [a * b + c, x * y - d]
    temps, outs = share_pairs((), exprs)
    assert temps == () and outs == exprs


_SHARE_SCRIPT = """
import sympy as sp
from screwgen.codegen.lowering.sharing import share_pairs
a, b, c, d, x, y = sp.symbols("a b c d x y", real=True)
exprs = [a*b*c + x - d*y, a*b*d + y + d*x, c*d*a*b - x - y, -a*b - c*d + x*y]
print(share_pairs((), exprs))
"""


def test_sharing_does_not_depend_on_hashing():
    """Ties between pairs are broken by a fixed order, never by set or dict order."""
    outs = set()
    for seed in ("0", "1", "12345"):
        r = subprocess.run([sys.executable, "-c", _SHARE_SCRIPT], capture_output=True, text=True,
                           env=dict(os.environ, PYTHONHASHSEED=seed))
        assert r.returncode == 0, r.stderr
        outs.add(r.stdout)
    assert len(outs) == 1, outs


@pytest.mark.parametrize("k", KERNELS, ids=KERNEL_IDS)
def test_lowered_code_is_the_kernels_expression(k):
    """Temporaries substituted back, every output equals the derivation's, at random points
    (exact expansion of the exp/log kernels' trigonometric outputs would be slow)."""
    low = lower(k)
    sym = k.symbolic()
    got = _inline(low.temps, [e for _, es in low.outputs for e in es])
    want = [e for _, m in sym.outputs for e in m]
    args = sorted({s for e in want + got for s in e.free_symbols}, key=str)
    f_got, f_want = sp.lambdify(args, got, "mpmath"), sp.lambdify(args, want, "mpmath")
    rng = np.random.default_rng(1)
    import mpmath
    with mpmath.workdps(40):
        for _ in range(3):
            vals = [mpmath.mpf(float(v)) for v in rng.uniform(-1.5, 1.5, len(args))]
            for i, (g, w) in enumerate(zip(f_got(*vals), f_want(*vals))):
                assert abs(g - w) <= mpmath.mpf(10) ** -30 * max(1, abs(w)), (k.name, i, g, w)


# --- series: plain Horner in the temporary that holds x ------------------------------------------

def _code(low):
    """Every printed expression of a lowered kernel: (the temporary it defines or None, expression)."""
    return list(low.temps) + [(None, e) for _, es in low.outputs for e in es]


def _redistributed(low):
    """The places where a number is multiplied into each term of a sum that a temporary holds
    (c·t0 + c·t1 + c·t2 with T = t0 + t1 + t2), or that sum is recomputed whole (c·(t0 + t1 + t2)),
    instead of one product c·T."""
    sums = [(s, e) for s, e in low.temps if isinstance(e, sp.Add)]
    found = []
    for owner, expr in _code(low):
        for sub in sp.preorder_traversal(expr):
            for s, total in sums:
                if s == owner:
                    continue
                if isinstance(sub, sp.Add):
                    terms = set(sub.args)
                    for c in {t.as_coeff_Mul()[0] for t in sub.args}:
                        if c.is_Rational and abs(c) != 1 and all(c * u in terms for u in total.args):
                            found.append((owner, s, c, sub))
                if isinstance(sub, sp.Mul) and sub.as_coeff_Mul()[1] in (total, -total):
                    found.append((owner, s, sub))
    return found


@pytest.mark.parametrize("k", KERNELS, ids=KERNEL_IDS)
def test_no_number_is_distributed_over_a_sum_a_temporary_holds(k):
    """SymPy stores c·(t0 + t1 + t2) as c·t0 + c·t1 + c·t2; the lowering must print c·T when a
    temporary T holds the sum (the innermost Horner step of every series, x = ω·ω)."""
    assert _redistributed(lower(k)) == []


def test_the_check_finds_a_distributed_number():
    """The check above can fail: on hand-made code with the distribution left in."""
    t0, t1, t2, t3, t4 = sp.symbols("sg_t0:5", real=True)
    temps = ((t0, a * a), (t1, b * b), (t2, t0 + t1), (t3, 2 + sp.Rational(1, 7) * t0 + sp.Rational(1, 7) * t1),
             (t4, sp.Mul(3, t0 + t1, evaluate=False)))
    low = type("L", (), {"temps": temps, "outputs": ((None, (t2 * t3 * t4,)),)})()
    assert [f[0] for f in _redistributed(low)] == [t3, t4]


def _horner_factors(e):
    """The polynomial factors of degree ≥ 4 in a Piecewise branch: the series (no other branch of
    a kernel is a polynomial of that degree)."""
    out = []
    for f in sp.Mul.make_args(e):
        syms = sorted(f.free_symbols, key=str)
        if syms and not f.is_Symbol and f.is_polynomial(*syms) and sp.Poly(f, *syms).total_degree() >= 4:
            out.append(f)
    return out


def _evaluated(e):
    """``e`` rebuilt bottom up with SymPy's evaluation (the binary nodes flattened again)."""
    if e.is_Atom:
        return e
    return e.func(*[_evaluated(a) for a in e.args])


def test_every_series_is_plain_horner_in_one_temporary():
    """Each series branch of every chapter kernel, as lowered (so as C, NumPy and CasADi print
    it), is exactly ``polynomial(name, T)``: a_0 + T (a_1 + T (… + a_{N−1} T)) in the one
    temporary T that holds x, so its floating-point evaluation is the plain Horner scheme's; and
    every coefficient's series occurs in some kernel."""
    from screwgen.derivations.lie_coefficients import COEFFICIENTS, polynomial
    seen = set()
    for k in KERNELS:
        low = lower(k)
        for _, expr in _code(low):
            for pw in expr.atoms(sp.Piecewise):
                # the lowered form is binary (screwgen.codegen.lowering.order): read back as SymPy's
                # sums and products, whose two-term sums a + T·(…) it cannot associate otherwise
                for f in _horner_factors(_evaluated(pw.args[0].expr)):
                    (T,) = f.free_symbols if len(f.free_symbols) == 1 else (None,)
                    names = [n for n in COEFFICIENTS if T is not None and f == polynomial(n, T)]
                    assert names, (k.name, f)
                    seen.update(names)
    assert seen == set(COEFFICIENTS), set(COEFFICIENTS) - seen
