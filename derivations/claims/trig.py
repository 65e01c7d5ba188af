r"""Claims of the generated C's own sine and cosine (the C runtime's sincos, double and float).

The runtime writes x = n π/2 + r with n the integer nearest 2x/π, computes sin r and cos r by
polynomials on |r| ≤ π/4, and rebuilds sin x and cos x from them with the quadrant's sign and swap.
The claims prove the identities that rebuilding and the reduction rest on; the polynomials'
accuracy and the rounding of each step are measured (tests/test_c_sincos.py), not proven.
"""
from __future__ import annotations

import sympy as sp

from . import checker as ck, claim

#: the runtime's quadrant table: (A_n, B_n) = QUADRANT[n mod 4]
QUADRANT = ((1, 0), (0, 1), (-1, 0), (0, -1))


def quadrant_formulas():
    """(q, A, B) for q = n mod 4: sin x = A sin r + B cos r, cos x = A cos r − B sin r, as the
    runtime takes A and B from its table."""
    return tuple((q, *QUADRANT[q]) for q in range(4))


@claim("trig:sincos:quadrants",
       r"For $x = n\frac\pi2 + r$ with $n$ an integer, $\sin x = A_n \sin r + B_n \cos r$ and "
       r"$\cos x = A_n \cos r - B_n \sin r$, where $(A_n, B_n) = Q_{n \bmod 4}$, "
       r"$Q = ((1, 0), (0, 1), (-1, 0), (0, -1))$: the quadrant's sign and swap in the generated C's sincos "
       r"(double and float)",
       method=r"For each residue $q$ of $n = 4m + q$ ($m$ an integer symbol), `sympy.expand_trig` of "
              r"$\sin(r + n\pi/2)$ and $\cos(r + n\pi/2)$ (SymPy drops the period $2\pi m$) equals the "
              r"formula with the table's $A$, $B$; and the table is $A_n = \cos(n\pi/2)$, "
              r"$B_n = \sin(n\pi/2)$ on each residue. The C takes $n \bmod 4$ as the unsigned "
              r"conversion of $n$ masked by 3, which is the residue for negative $n$ too (unsigned "
              r"arithmetic is modulo a power of two, a multiple of 4).")
def trig_sincos_quadrants():
    r = sp.Symbol("r", real=True)
    m = sp.Symbol("m", integer=True)
    for q, A, B in quadrant_formulas():
        n = 4 * m + q
        ck.require_equal(sp.expand_trig(sp.sin(r + n * sp.pi / 2)), A * sp.sin(r) + B * sp.cos(r), f"sin, n ≡ {q}")
        ck.require_equal(sp.expand_trig(sp.cos(r + n * sp.pi / 2)), A * sp.cos(r) - B * sp.sin(r), f"cos, n ≡ {q}")
        ck.require_equal(sp.cos(n * sp.pi / 2), A, f"A = cos(nπ/2), n ≡ {q}")
        ck.require_equal(sp.sin(n * sp.pi / 2), B, f"B = sin(nπ/2), n ≡ {q}")


@claim("trig:sincos:reduction",
       r"With $n$ the integer nearest $2x/\pi$, $r = x - n\frac\pi2$ has $|r| \le \frac\pi4$; and with "
       r"$\frac\pi2 = C_1 + C_2 + C_3 + C_4 + \delta$, the generated C's "
       r"$a = x - nC_1$, $t = t_2 + t_3 - t_l$ ($t_k = nC_k$), $h = a - t + \varepsilon$, "
       r"$l = -(((h - a) + t) + t_l + nC_4)$ give $h + l = r + n\delta$ for every rounding error "
       r"$\varepsilon$ of $h$: the reduction's case split (the polynomials' interval) and its "
       r"bookkeeping",
       method=r"$r = \frac\pi2 (2x/\pi - n)$ identically, and $|2x/\pi - n| \le \frac12$ by the choice of $n$. "
              r"The sum $h + l$ is expanded with $h$'s rounding error $\varepsilon$ a free symbol: it "
              r"cancels, leaving $x - n(C_1 + C_2 + C_3 + C_4)$. That the steps the C takes as exact are "
              r"exact ($nC_1, nC_2, nC_3$ for $|n| \le 2^{20}$ in double and $2^{10}$ in float, whose "
              r"parts have 33 and 14 significant bits; $a$; $(h - a) + t$; $t_l$), that $\delta$ is "
              r"small enough, the signs of zeros, and the range check that sends every other $x$ "
              r"($|x|$ beyond the range, infinities, NaN) to libm are measured (tests/test_c_sincos.py), "
              r"not proven.")
def trig_sincos_reduction():
    x = sp.Symbol("x", real=True)
    n = sp.Symbol("n", integer=True)
    r = x - n * sp.pi / 2
    ck.require_equal(r, sp.pi / 2 * (2 * x / sp.pi - n), "r = (π/2)(2x/π − n)")
    c1, c2, c3, c4, delta, eps = sp.symbols("C1 C2 C3 C4 delta epsilon", real=True)
    t2, t3 = n * c2, n * c3
    t = t2 + t3 + sp.Symbol("rho", real=True)  # t rounds t2 + t3; t_l = (t2 + t3) − t recovers what it dropped
    tl = (t2 + t3) - t
    a = x - n * c1
    h = a - t + eps
    lo = -(((h - a) + t) + tl + n * c4)
    ck.require_equal(sp.expand(h + lo), sp.expand(x - n * (c1 + c2 + c3 + c4)), "h + l = x − n(C1 + C2 + C3 + C4)")
    ck.require_equal(sp.expand(x - n * (c1 + c2 + c3 + c4)), sp.expand(r.subs(sp.pi, 2 * (c1 + c2 + c3 + c4 + delta)) + n * delta),
                     "x − n(C1 + ... + C4) = r + nδ")
