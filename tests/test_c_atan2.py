"""The generated C's own atan2 in double (codegen/backends/c/runtime.c: atan of a quotient of magnitude
≤ 1 plus the quadrant's multiple of π/2) against long-double atan2 (a reference 2^-11 ulp of a
double away) and libm's own atan2: within 1.5 ulp of the exact angle everywhere, and exactly
libm's on zeros, infinities and NaN. The float kernels call atan2f. Claim log:atan2:quadrants proves the
identities; this checks their floating-point evaluation.

The functions are the ones printed into generated/c/screwgen.c (static there): the test compiles
that file with a few exported wrappers appended, exactly as a user's compiler sees it.
"""
from __future__ import annotations

import ctypes
import itertools
import subprocess

import numpy as np
import pytest

from harness import C_SOURCE
from test_c_strict import STRICT, tool

WRAPPERS = r"""
void test_atan2(const double *y, const double *x, double *out, long n)
{ for (long i = 0; i < n; i++) out[i] = sg__atan2(y[i], x[i]); }
void test_libm_atan2(const double *y, const double *x, double *out, long n)
{ for (long i = 0; i < n; i++) out[i] = atan2(y[i], x[i]); }
"""


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    d = tmp_path_factory.mktemp("atan2")
    src = d / "atan2_test.c"
    src.write_text(C_SOURCE.read_text() + WRAPPERS)
    so = d / "atan2_test.so"
    # the flags of a careful user (the strict set, -O2); the test's wrappers need no prototypes
    flags = [f for f in STRICT if f != "-Werror"] + ["-O2", "-fPIC", "-shared", f"-I{C_SOURCE.parent}",
                                                   "-Wno-missing-prototypes"]
    r = subprocess.run([tool("gcc"), *flags, str(src), "-o", str(so), "-lm"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return ctypes.CDLL(str(so))


def call(lib, name: str, y: np.ndarray, x: np.ndarray) -> np.ndarray:
    y, x = np.ascontiguousarray(y), np.ascontiguousarray(x)
    out = np.empty_like(y)
    ptr = ctypes.POINTER(ctypes.c_double)
    getattr(lib, name)(y.ctypes.data_as(ptr), x.ctypes.data_as(ptr), out.ctypes.data_as(ptr), ctypes.c_long(y.size))
    return out


def ulps(got: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """|got − ref| in units of the last place of ``ref`` rounded to double (ref is more precise)."""
    r = ref.astype(np.float64)
    spacing = np.spacing(np.abs(r)).astype(np.longdouble)
    return (np.abs(got.astype(np.longdouble) - ref) / spacing).astype(float)


def points(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Random (y, x) in every octant, magnitudes over many decades, ratios near the branch edges
    (|y| = |x|, |y| ≈ |x|) and near the axes."""
    rng = np.random.default_rng(seed)
    mag = 10.0 ** rng.uniform(-150, 150, n)
    ang = rng.uniform(-np.pi, np.pi, n)
    y, x = mag * np.sin(ang), mag * np.cos(ang)
    k = n // 4  # a quarter on the diagonals |y| = |x|, an ulp off them and further
    x[:k] = y[:k] * rng.choice([-1.0, 1.0], k) * (1 + rng.choice([0.0, 2.220446049250313e-16, -1.1102230246251565e-16, 1e-7, -1e-7], k))
    k2 = n // 8  # and next to the axes: tiny y over x, tiny x over y
    y[k:k + k2] = x[k:k + k2] * 10.0 ** rng.uniform(-12, -1, k2) * rng.choice([-1.0, 1.0], k2)
    x[k + k2:k + 2 * k2] = y[k + k2:k + 2 * k2] * 10.0 ** rng.uniform(-12, -1, k2) * rng.choice([-1.0, 1.0], k2)
    return y, x


def test_within_one_and_a_half_ulp_of_the_exact_angle(lib):
    """The bound of runtime.c's comment: the quotient's rounding (through atan's condition number,
    at most 1), atan's and the final subtraction's."""
    y, x = points(200_000, seed=7)
    ref = np.arctan2(y.astype(np.longdouble), x.astype(np.longdouble))
    got = call(lib, "test_atan2", y, x)
    assert np.all(np.isfinite(got))
    err = ulps(got, ref)
    libm = ulps(call(lib, "test_libm_atan2", y, x), ref)
    worst = int(np.argmax(err))
    assert err.max() <= 1.5, (f"{err.max():.3f} ulp at atan2({y[worst]!r}, {x[worst]!r}) "
                              f"(libm's atan2 there: {libm[worst]:.3f} ulp)")
    assert np.mean(err) < 0.5  # most results are the correctly rounded one's neighbourhood, not the bound


SPECIAL = [0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 0.5, -0.5, 1.0, -1.0, 3.0, -3.0, 1e300, -1e300,
           np.inf, -np.inf, np.nan]


def test_special_values_are_libm_atan2s(lib):
    """Zeros of both signs, subnormals, infinities and NaN in every combination: the same value as
    libm's atan2, the sign of a zero included (atan2(±0, −0) = ±π, atan2(±0, +0) = ±0)."""
    pairs = np.array(list(itertools.product(SPECIAL, SPECIAL)), dtype=np.float64)
    y, x = pairs[:, 0].copy(), pairs[:, 1].copy()
    got, want = call(lib, "test_atan2", y, x), call(lib, "test_libm_atan2", y, x)
    for yi, xi, g, w in zip(y, x, got, want):
        if np.isnan(w):
            assert np.isnan(g), f"atan2({yi!r}, {xi!r}) = {g!r}, libm: nan"
            continue
        exact_case = yi == 0 or xi == 0 or np.isinf(yi) or np.isinf(xi)
        if exact_case:
            assert g == w and np.signbit(g) == np.signbit(w), f"atan2({yi!r}, {xi!r}) = {g!r}, libm: {w!r}"
        else:
            ref = np.arctan2(np.longdouble(yi), np.longdouble(xi))
            assert ulps(np.array([g]), np.array([ref]))[0] <= 1.5, f"atan2({yi!r}, {xi!r}) = {g!r}"


def test_quadrant_constants_are_pi_split_in_two():
    """The literals in runtime.c are the double nearest π (π/2) and the double nearest the rest."""
    import re

    import mpmath

    from screwgen.codegen.backends.c import _HERE

    text = (_HERE / "runtime.c").read_text()
    mpmath.mp.dps = 60
    consts = [float(c) for c in re.findall(r"copysign\(\s*(-?[0-9.]+(?:e-?[0-9]+)?)", text)]
    pi_hi, pi_lo, half_hi, half_lo = consts
    for hi, lo, exact in ((pi_hi, pi_lo, mpmath.pi), (half_hi, half_lo, mpmath.pi / 2)):
        assert hi == float(exact)
        assert lo == float(exact - mpmath.mpf(hi))
