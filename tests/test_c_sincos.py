"""The generated C's own sine and cosine (codegen/backends/c/runtime.c: Cody–Waite reduction by π/2 in
four parts, minimax polynomials on |r| ≤ π/4, the quadrant's sign and swap) against long-double
sinl/cosl (double) and double sin/cos (float): within 1 ulp over the whole range, its ends, the
doubles and floats nearest multiples of π/2 and their neighbours; exactly libm's on zeros (sign included), subnormals, and where libm is used (beyond the range,
infinities, NaN). Claims trig:sincos:quadrants and
trig:sincos:reduction prove the identities; this checks their floating-point evaluation, the
constants, and the float build's single precision.

The functions are the ones printed into generated/c/screwgen.c (static there): the test compiles
that file with a few exported wrappers appended, as a user's compiler sees it, once with the
strict flags (ISO C: no contraction of a*b + c into an FMA) and once with FMA contraction.
"""
from __future__ import annotations

import ctypes
import re
import subprocess

import mpmath as mp
import numpy as np
import pytest

from harness import C_SOURCE, ROOT
from test_c_strict import M4, STRICT, run, tool

from screwgen.codegen.backends.c import minimax, runtime_sections
from screwgen.derivations import claims as C

RUNTIME = ROOT / "codegen" / "backends" / "c" / "runtime.c"
MAX = float.fromhex("0x1.921fb54442d18p+20")  # the double range: |x| <= 2^20 pi/2
MAXF = np.float32(float.fromhex("0x1.921fb4p+10"))  # the float range: |x| <= 2^10 pi/2
BOUND = 1.0  # ulp, double and float

WRAPPERS = r"""
void test_sincos(const double *x, double *s, double *c, long n)
{ for (long i = 0; i < n; i++) { sg__sincos_t r = sg__sincos(x[i]); s[i] = r.s; c[i] = r.c; } }
void test_libm(const double *x, double *s, double *c, long n)
{ for (long i = 0; i < n; i++) { s[i] = sin(x[i]); c[i] = cos(x[i]); } }
void test_sincosf(const float *x, float *s, float *c, long n)
{ for (long i = 0; i < n; i++) { sg__sincosf_t r = sg__sincosf(x[i]); s[i] = r.s; c[i] = r.c; } }
void test_libmf(const float *x, float *s, float *c, long n)
{ for (long i = 0; i < n; i++) { s[i] = sinf(x[i]); c[i] = cosf(x[i]); } }
"""


def _has_fma() -> bool:
    try:
        return " fma " in open("/proc/cpuinfo").read().replace("\n", " ")
    except OSError:
        return False


#: ISO C (no contraction), and with FMA contraction where this CPU has FMA
BUILDS = {"iso": ["-ffp-contract=off"], "contracted": ["-ffp-contract=fast"] + (["-mfma"] if _has_fma() else [])}


@pytest.fixture(scope="module", params=sorted(BUILDS))
def lib(request, tmp_path_factory):
    d = tmp_path_factory.mktemp(f"sincos-{request.param}")
    src = d / "sincos_test.c"
    src.write_text(C_SOURCE.read_text() + WRAPPERS)
    so = d / "sincos_test.so"
    flags = [f for f in STRICT if f != "-Werror"] + ["-O2", "-fPIC", "-shared", f"-I{C_SOURCE.parent}",
                                                   "-Wno-missing-prototypes", *BUILDS[request.param]]
    r = subprocess.run([tool("gcc"), *flags, str(src), "-o", str(so), "-lm"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return ctypes.CDLL(str(so))


def call(lib, name: str, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x = np.ascontiguousarray(x)
    s, c = np.empty_like(x), np.empty_like(x)
    ptr = ctypes.POINTER(ctypes.c_float if x.dtype == np.float32 else ctypes.c_double)
    getattr(lib, name)(x.ctypes.data_as(ptr), s.ctypes.data_as(ptr), c.ctypes.data_as(ptr), ctypes.c_long(x.size))
    return s, c


def ulps(got: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """|got − ref| in units of the last place of ``ref`` rounded to got's precision (ref is more
    precise: long double for double, double for float)."""
    r = ref.astype(got.dtype)
    spacing = np.spacing(np.abs(r)).astype(ref.dtype)
    return (np.abs(got.astype(ref.dtype) - ref) / spacing).astype(float)


def neighbours(x: np.ndarray, k: int) -> np.ndarray:
    """x and its k nearest representable neighbours on each side."""
    out, lo, hi = [x], x.copy(), x.copy()
    for _ in range(k):
        lo, hi = np.nextafter(lo, -np.inf), np.nextafter(hi, np.inf)
        out += [lo, hi]
    return np.concatenate(out)


def double_points(n: int, seed: int) -> np.ndarray:
    """Uniform over the range and over small ranges, log-uniform magnitudes down to 2^-1022, the
    doubles nearest k π/2 (k up to 2^20) and their neighbours, the range's end: both signs."""
    rng = np.random.default_rng(seed)
    k = rng.integers(1, 2**20 + 1, n // 8)
    near = (k.astype(np.longdouble) * (np.longdouble(np.pi) / 2 + np.longdouble(6.123233995736766036e-17))).astype(float)
    small = np.arange(1, 4096).astype(np.longdouble) * (np.pi / np.longdouble(2))
    x = np.concatenate([
        rng.uniform(-MAX, MAX, n // 4), rng.uniform(-8, 8, n // 4),
        2.0 ** rng.uniform(-1022, 4, n // 8),
        neighbours(near, 4), neighbours(small.astype(float), 8),
        neighbours(np.array([MAX]), 64), neighbours(np.array([np.pi / 4, 3 * np.pi / 4]), 64)])
    x = x[np.abs(x) <= MAX]
    return np.concatenate([x, -x])


def test_double_within_one_ulp_over_the_range(lib):
    x = double_points(400_000, seed=11)
    s, c = call(lib, "test_sincos", x)
    xl = x.astype(np.longdouble)
    es, ec = ulps(s, np.sin(xl)), ulps(c, np.cos(xl))
    assert es.max() <= BOUND and ec.max() <= BOUND, (
        f"sin {es.max():.3f} ulp at {x[es.argmax()]!r}, cos {ec.max():.3f} ulp at {x[ec.argmax()]!r}")
    assert es.mean() < 0.3 and ec.mean() < 0.3  # most results correctly rounded


def float_points(stride: int) -> np.ndarray:
    """Every ``stride``-th float in [2^-126, MAXF] (consecutive bit patterns), every float within 16
    of the floats nearest k π/2 (k up to 2^10), and the range's end: both signs."""
    lo, hi = np.float32(2.0**-126).view(np.uint32), MAXF.view(np.uint32)
    sweep = np.arange(lo, hi + 1, stride, dtype=np.uint32).view(np.float32)
    near = (np.arange(1, 2**10 + 1) * (np.pi / 2)).astype(np.float32)
    x = np.concatenate([sweep, neighbours(near, 16), neighbours(np.array([MAXF]), 64)])
    x = x[np.abs(x) <= MAXF]
    return np.concatenate([x, -x])


def test_float_within_one_ulp_over_the_range(lib):
    x = float_points(stride=797)
    s, c = call(lib, "test_sincosf", x)
    xd = x.astype(np.float64)
    es, ec = ulps(s, np.sin(xd)), ulps(c, np.cos(xd))
    assert es.max() <= BOUND and ec.max() <= BOUND, (
        f"sinf {es.max():.3f} ulp at {x[es.argmax()]!r}, cosf {ec.max():.3f} ulp at {x[ec.argmax()]!r}")


def special(dtype, big: float) -> np.ndarray:
    """Zeros, subnormals, the smallest normals, the range's end and past it, huge, infinities, NaN."""
    fi = np.finfo(dtype)
    v = np.array([0.0, fi.smallest_subnormal, 3 * fi.smallest_subnormal, fi.tiny / 2, fi.tiny,
                  np.nextafter(fi.tiny, dtype(1)), big, np.nextafter(dtype(big), dtype(np.inf)), 2 * big,
                  1e22, fi.max, np.inf, np.nan], dtype=dtype)
    return np.concatenate([v, -v])


@pytest.mark.parametrize("precision", ["double", "float"])
def test_special_values_are_libms_bit_for_bit(lib, precision):
    """Zeros (sign included), subnormals, past the range's end, huge, infinities and NaN: exactly
    libm's (the runtime hands |x| beyond the range, infinities and NaN to libm; it computes zeros and
    subnormals itself, sin x = x and cos x = 1 as libm's); at the range's end and the smallest
    normals, within an ulp of libm's."""
    dtype, name, big = (np.float64, "test_sincos", MAX) if precision == "double" else (np.float32, "test_sincosf", MAXF)
    bits = np.uint64 if dtype is np.float64 else np.uint32
    x = special(dtype, big)
    own = call(lib, name, x)
    ref = call(lib, "test_libm" if precision == "double" else "test_libmf", x)
    exact = (np.abs(x) < np.finfo(dtype).tiny) | ~(np.abs(x) <= big)
    for what, a, b in zip(("sin", "cos"), own, ref):
        assert np.array_equal(a[exact].view(bits), b[exact].view(bits)), (what, x[exact], a[exact], b[exact])
        assert np.all(np.abs(a[~exact] - b[~exact]) <= np.spacing(np.abs(b[~exact]))), (what, x[~exact], a[~exact], b[~exact])
    assert np.signbit(own[0][x == 0]).tolist() == np.signbit(x[x == 0]).tolist() == [False, True]  # sin(±0) = ±0


# -- the constants ---------------------------------------------------------------------------

def _array(text: str, name: str) -> list[float]:
    """The values of the C array ``name`` in ``text``, flattened (``{{1, 0}, ...}`` too)."""
    m = re.search(rf"static const (?:double|float) {name}(?:\[\d+\])+ = \{{(.*?)\}};", text, re.S)
    assert m, name
    vals = m.group(1).replace("{", " ").replace("}", " ").replace("\n", " ").split(",")
    return [float.fromhex(v.strip().rstrip("F")) if "0x" in v else float(v.strip().rstrip("F")) for v in vals]


@pytest.fixture(scope="module")
def sections():
    return runtime_sections(RUNTIME)


def _bits(x: float) -> int:
    """Significant bits of x (from its leading to its last nonzero bit)."""
    m, _ = mp.frexp(mp.mpf(x))
    n = 0
    while m != int(m):
        m *= 2
        n += 1
    return n


@pytest.mark.parametrize("precision, section, suffix, split, total", [
    ("double", "sincos", "", 33, 150), ("float", "sincosf", "f", 14, 66)])
def test_pi_over_2_parts_are_exact_enough(sections, precision, section, suffix, split, total):
    """The first three parts have ``split`` bits (n Ck exact for |n| up to the range), and the four
    sum to π/2 within 2^-total: the reduction error n δ stays far below the smallest |r| in range."""
    parts = _array(sections[section], f"sg__pio2{suffix}")
    assert [_bits(p) <= split for p in parts[:3]] == [True] * 3, [_bits(p) for p in parts]
    assert parts == [float(p) for p in minimax.pio2_parts(minimax.FORMATS[precision]["bits"], split)]
    with mp.workdps(80):
        err = abs(mp.fsum(mp.mpf(p) for p in parts) - mp.pi / 2)
        assert err < mp.mpf(2) ** -total, mp.log(err, 2)


@pytest.mark.parametrize("precision, section, suffix, sin_bound, cos_bound", [
    ("double", "sincos", "", 2.0**-57, 2.0**-60), ("float", "sincosf", "f", 2.0**-27, 2.0**-31)])
def test_polynomials_are_within_their_error(sections, precision, section, suffix, sin_bound, cos_bound):
    """The printed coefficients, evaluated exactly on |r| ≤ π/4: relative error of r + r³P(r²) against
    sin r and of 1 − r²/2 + r⁴Q(r²) against cos r, far below half an ulp."""
    P, Q = _array(sections[section], f"sg__sin_p{suffix}"), _array(sections[section], f"sg__cos_q{suffix}")
    assert len(P) == minimax.FORMATS[precision]["deg_p"] + 1 and len(Q) == minimax.FORMATS[precision]["deg_q"] + 1
    with mp.workdps(40):
        es = ec = mp.mpf(0)
        for i in range(1, 801):
            r = mp.pi / 4 * (1 + mp.mpf(2) ** -20) * i / 800
            z = r * r
            es = max(es, abs((r + r * z * mp.polyval([mp.mpf(c) for c in P[::-1]], z)) / mp.sin(r) - 1))
            ec = max(ec, abs((1 - z / 2 + z * z * mp.polyval([mp.mpf(c) for c in Q[::-1]], z)) / mp.cos(r) - 1))
        assert es < sin_bound and ec < cos_bound, (mp.log(es, 2), mp.log(ec, 2))


def test_the_quadrant_table_is_the_claims(sections):
    from screwgen.derivations.claims import trig
    flat = [float(v) for pair in trig.QUADRANT for v in pair]
    assert _array(sections["sincos"], "sg__quadrant") == flat
    assert _array(sections["sincosf"], "sg__quadrantf") == flat


@pytest.mark.parametrize("wrong", [((1, 0), (0, 1), (1, 0), (0, -1)), ((1, 0), (1, 0), (-1, 0), (0, -1)),
                                   ((0, 1), (-1, 0), (0, -1), (1, 0))], ids=["sign", "swap", "shift"])
def test_the_quadrant_claim_refutes_a_wrong_table(monkeypatch, wrong):
    from screwgen.derivations.claims import trig
    assert C.check(C.get("trig:sincos:quadrants")).status == C.PROVEN
    monkeypatch.setattr(trig, "QUADRANT", wrong)
    r = C.check(C.get("trig:sincos:quadrants"))
    assert r.status == C.FAILED and "Refuted" in r.error, r.error


# -- the float build is single precision on the Cortex-M4 ------------------------------------

def test_m4_float_sincos_uses_no_double_arithmetic(tmp_path):
    """The M4's FPU is single precision: the float runtime must not call soft-double helpers or
    double libm (saving s16-s31 as d8-d15 is not arithmetic)."""
    src = tmp_path / "sincosf.c"
    src.write_text(C_SOURCE.read_text() + "void test_m4(const float *x, float *s, float *c)\n"
                   "{ sg__sincosf_t r = sg__sincosf(*x); *s = r.s; *c = r.c; }\n")
    obj = tmp_path / "sincosf.o"
    run([tool("arm-none-eabi-gcc"), *STRICT, *M4, "-O2", "-Wno-missing-prototypes", f"-I{C_SOURCE.parent}", "-c", src, "-o", obj])
    dis = run([tool("arm-none-eabi-objdump"), "-dr", obj]).stdout
    blocks = {m.group(1): m.group(0) for m in re.finditer(r"^[0-9a-f]+ <(\w+)>:\n(?:.+\n?)*", dis, re.M)}
    mine = {n: b for n, b in blocks.items() if n in ("test_m4",) or n.startswith("sg__sincosf")}
    assert "test_m4" in mine, sorted(blocks)
    for name, body in mine.items():
        assert not re.search(r"__aeabi_d|\.f64|R_ARM_\w+\s+(sin|cos|sincos)$", body, re.M), (name, body)


# -- the bench's accuracy program ------------------------------------------------------------

def test_the_bench_accuracy_program_measures_what_it_says(tmp_path):
    """bench/trig.py's C program, on a small sample: every case there, the runtime's within 1 ulp,
    glibc's too, and the worst case it names is a point of its range."""
    import sys
    sys.path.insert(0, str(ROOT))
    from bench import trig
    acc = trig.accuracy(tmp_path, n=4096, stride=65537)
    cases = {f"{p}_{f}_{w}_{c}" for p, cs in (("double", ("uniform_range", "uniform_8", "log_uniform", "near_k_pi_2")),
                                               ("float", ("all",))) for c in cs for f in ("sin", "cos") for w in ("own", "libm")}
    assert set(acc) == cases
    for key, r in acc.items():
        assert r["n"] > 1000 and 0 <= r["mean"] <= r["max"] <= BOUND, (key, r)
        assert abs(r["at"]) <= (MAX if key.startswith("double") else float(MAXF)), (key, r)
