"""The constants of the generated C's own sine and cosine (runtime.c): π/2 split for the Cody–Waite
reduction, and the minimax polynomials on the reduced interval |r| ≤ π/4, in double and float.

    python -m screwgen.codegen.backends.c.minimax      # prints the C constants runtime.c holds

Not run by the generator: runtime.c is static text. tests/test_c_sincos.py checks its π/2 parts
against :func:`pio2_parts`, its polynomial degrees against :data:`FORMATS` and the printed
coefficients' error against mpmath; this script's output is what runtime.c holds.

With z = r², the kernels are

    sin r = r + r³ P(z),          P ≈ (sin √z − √z) / z^(3/2)
    cos r = 1 − z/2 + z² Q(z),    Q ≈ (cos √z − 1 + z/2) / z²

P and Q are fitted by the Remez exchange algorithm (mpmath, 40 digits) for the least maximum
*relative* error of sin r and cos r over z ∈ [0, Z], Z = (π/4 (1 + 2⁻²⁰))² (the reduction's rounded
quotient may land a hair past π/4). The coefficients are then rounded to the target precision one
at a time, lowest degree first, each time refitting the higher ones to what the rounded lower ones
left (the low coefficients weigh most, so their rounding error is absorbed by the others rather
than added to theirs). The figure each fit reports is the maximum relative error of the rounded
polynomial, evaluated exactly, over a dense grid.

π/2 = C1 + C2 + C3 + C4: C1, C2, C3 carry ``split_bits`` significant bits each (so n Ck is exact for
|n| ≤ 2^(p − split_bits), p the precision's 53 or 24: below it n has few enough bits, at it n is a
power of two), C4 is the rest rounded to p bits.
"""
from __future__ import annotations

import mpmath as mp

DPS = 40
#: per precision: significant bits, bits of each exact part of π/2, degree of P, degree of Q
FORMATS = {
    "double": {"bits": 53, "split_bits": 33, "deg_p": 5, "deg_q": 5},
    "float": {"bits": 24, "split_bits": 14, "deg_p": 2, "deg_q": 2},
}


def _z_max():
    return (mp.pi / 4 * (1 + mp.mpf(2) ** -20)) ** 2


def _sin_part(z):
    """(sin √z − √z) / z^(3/2) as its Taylor series (exact to the working precision on [0, 1])."""
    return mp.fsum((-1) ** k * z ** (k - 1) / mp.factorial(2 * k + 1) for k in range(1, 30))


def _cos_part(z):
    """(cos √z − 1 + z/2) / z² as its Taylor series."""
    return mp.fsum((-1) ** k * z ** (k - 2) / mp.factorial(2 * k) for k in range(2, 30))


def round_to(x, bits: int):
    """x rounded to ``bits`` significant bits (round to nearest, ties to even)."""
    if x == 0:
        return mp.mpf(0)
    m, e = mp.frexp(x)  # x = m 2^e, 0.5 <= |m| < 1
    q = m * mp.mpf(2) ** bits
    n = mp.nint(q)
    if abs(q - mp.floor(q) - mp.mpf(0.5)) == 0 and int(n) % 2:  # a tie: to even
        n -= mp.sign(q)
    return mp.ldexp(n, e - bits)


def chop(x, bits: int):
    """x truncated toward zero to ``bits`` significant bits."""
    m, e = mp.frexp(x)
    return mp.ldexp(mp.floor(m * mp.mpf(2) ** bits), e - bits)


def pio2_parts(bits: int, split_bits: int):
    """π/2 = C1 + C2 + C3 + C4 (+ a remainder below C4's last bit): three parts of ``split_bits``
    significant bits (truncated, so each part and the remainder after it are positive), the fourth
    rounded to ``bits``."""
    with mp.workdps(100):  # C4's last bit is about 2^-156
        rest, parts = mp.pi / 2, []
        for _ in range(3):
            c = chop(rest, split_bits)
            parts.append(c)
            rest -= c
        parts.append(round_to(rest, bits))
        return parts


def remez(R, W, powers, a, b, iters: int = 40):
    """Coefficients c_j of p(z) = Σ c_j z^powers[j] minimising max |W(z) (p(z) − R(z))| on [a, b]
    (the Remez exchange: solve for equal alternating errors on len(powers) + 1 points, move the
    points to the error's extrema, repeat), and that maximum."""
    n = len(powers) + 1
    xs = [(a + b) / 2 - (b - a) / 2 * mp.cos(mp.pi * i / (n - 1)) for i in range(n)]
    coeffs = None
    for _ in range(iters):
        A, rhs = mp.matrix(n, n), mp.matrix(n, 1)
        for i, x in enumerate(xs):
            wi = W(x)
            for j, pw in enumerate(powers):
                A[i, j] = wi * x ** pw
            A[i, n - 1] = (-1) ** i
            rhs[i] = wi * R(x)
        sol = mp.lu_solve(A, rhs)
        coeffs = [sol[j] for j in range(n - 1)]

        def err(x):
            return W(x) * (mp.fsum(c * x ** pw for c, pw in zip(coeffs, powers)) - R(x))
        new = _extrema(err, a, b, n)
        if new is None:
            break
        xs = new
        e = [abs(err(x)) for x in xs]
        if max(e) - min(e) < max(e) * mp.mpf(10) ** -6:  # equioscillation: p is the minimax one
            break
    return coeffs, max(abs(err(x)) for x in xs)


def _extrema(g, a, b, n, grid: int = 600):
    """n alternating extrema of g on [a, b] (the ends included), refined by golden-section search;
    None when g does not alternate n times."""
    pts = [a + (b - a) * i / grid for i in range(grid + 1)]
    vals = [g(x) for x in pts]
    ext = [(pts[0], vals[0])]
    for i in range(1, grid):
        if (vals[i] - vals[i - 1]) * (vals[i + 1] - vals[i]) <= 0:
            lo, hi, s = pts[i - 1], pts[i + 1], mp.sign(vals[i])
            for _ in range(50):
                m1, m2 = lo + (hi - lo) * mp.mpf("0.381966011250105"), lo + (hi - lo) * mp.mpf("0.618033988749895")
                if s * g(m1) > s * g(m2):
                    hi = m2
                else:
                    lo = m1
            x = (lo + hi) / 2
            ext.append((x, g(x)))
    ext.append((pts[-1], vals[-1]))
    runs = []  # one extremum per run of equal sign: the largest
    for x, v in ext:
        if runs and mp.sign(v) == mp.sign(runs[-1][1]):
            if abs(v) > abs(runs[-1][1]):
                runs[-1] = (x, v)
        elif v != 0:
            runs.append((x, v))
    while len(runs) > n:  # drop the smaller end
        runs.pop(0 if abs(runs[0][1]) < abs(runs[-1][1]) else -1)
    return [x for x, _ in runs] if len(runs) == n else None


def fit(kind: str, fmt: str):
    """The rounded coefficients (lowest degree first, mpf holding the rounded values) of P (``kind``
    "sin") or Q ("cos") for ``fmt`` ("double" or "float"), and the maximum relative error of sin r
    or cos r that the rounded polynomial gives (exact arithmetic, dense grid)."""
    spec = FORMATS[fmt]
    Z = _z_max()
    if kind == "sin":
        part, deg = _sin_part, spec["deg_p"]

        def weight(z):  # relative error of sin r = r + r³ P: r³ δP / sin r
            return z * mp.sqrt(z) / mp.sin(mp.sqrt(z)) if z > 0 else mp.mpf(0)
    else:
        part, deg = _cos_part, spec["deg_q"]

        def weight(z):  # of cos r = 1 − z/2 + z² Q: z² δQ / cos r
            return z * z / mp.cos(mp.sqrt(z))
    fixed = []
    for k in range(deg + 1):
        def rest(z, k=k):  # what the rounded lower coefficients leave to the higher ones
            return part(z) - mp.fsum(c * z ** j for j, c in enumerate(fixed))
        coeffs, _ = remez(rest, weight, list(range(k, deg + 1)), Z * mp.mpf(10) ** -12, Z)
        fixed.append(round_to(coeffs[0], spec["bits"]))
    err = max(abs(weight(z) * (mp.fsum(c * z ** j for j, c in enumerate(fixed)) - part(z)))
              for z in (Z * i / 4000 for i in range(1, 4001)))
    return fixed, err


def literal(x, fmt: str) -> str:
    """x (already rounded to the format) as a C literal that reads back exactly."""
    if fmt == "double":
        return repr(float(x))  # shortest round-trip decimal of the double x is
    import numpy as np
    return f"{np.format_float_positional(np.float32(float(x)), unique=True, trim='0') if abs(x) >= 1e-4 else np.format_float_scientific(np.float32(float(x)), unique=True)}F"


def hex_literal(x, fmt: str) -> str:
    """x as a C99 hexadecimal literal (its significant bits visible)."""
    m, e = float(x).hex().split("p")
    return f"{m.rstrip('0').rstrip('.')}p{e}" + ("F" if fmt == "float" else "")


def constants(fmt: str) -> dict:
    """Everything runtime.c holds for ``fmt``: the parts of π/2, 2/π, the range, P, Q and their errors."""
    spec = FORMATS[fmt]
    bits, split = spec["bits"], spec["split_bits"]
    n_bits = bits - split  # |n| < 2^n_bits keeps n Ck exact
    P, ep = fit("sin", fmt)
    Q, eq = fit("cos", fmt)
    return {"pio2": pio2_parts(bits, split), "two_over_pi": round_to(2 / mp.pi, bits),
            "max": chop(mp.mpf(2) ** n_bits * mp.pi / 2, bits), "n_bits": n_bits,
            "P": P, "Q": Q, "err_p": ep, "err_q": eq}


def main() -> None:
    mp.mp.dps = DPS
    for fmt in ("double", "float"):
        c = constants(fmt)
        print(f"/* {fmt}: |n| <= 2^{c['n_bits']}, P error 2^{float(mp.log(c['err_p'], 2)):.1f}, "
              f"Q error 2^{float(mp.log(c['err_q'], 2)):.1f} (relative, of sin r and cos r) */")
        for i, x in enumerate(c["pio2"], 1):
            print(f"PIO2_{i} {hex_literal(x, fmt)}")
        print(f"TWO_OVER_PI {literal(c['two_over_pi'], fmt)}")
        print(f"MAX {hex_literal(c['max'], fmt)}")
        for name in ("P", "Q"):
            for i, x in enumerate(c[name]):
                print(f"{name}{i} {literal(x, fmt)}")


if __name__ == "__main__":
    main()
