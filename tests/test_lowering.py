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
from screwgen.codegen.sharing import share_pairs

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
from screwgen.codegen.sharing import share_pairs
a, b, c, d, x, y = sp.symbols("a b c d x y", real=True)
exprs = [a*b*c + x - d*y, a*b*d + y + d*x, c*d*a*b - x - y, -a*b - c*d + x*y]
print(share_pairs((), exprs))
"""


def test_sharing_does_not_depend_on_hashing():
    """Ties between pairs are broken by a fixed order, never by set or dict order."""
    outs = set()
    for seed in ("0", "1", "12345"):
        r = subprocess.run([sys.executable, "-c", _SHARE_SCRIPT], capture_output=True, text=True,
                           timeout=120, env=dict(os.environ, PYTHONHASHSEED=seed))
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
