"""What the C language and its toolchains reserve: identifiers a kernel, argument or output must not
be, grouped by why (the error message names the group)."""
from __future__ import annotations

import functools
import shutil
import subprocess
import sysconfig
import tempfile
from pathlib import Path


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


def _with_suffixes(names: str, suffixes=("", "f", "l")) -> frozenset[str]:
    return frozenset(n + s for n in names.split() for s in suffixes)


KEYWORDS = _words("""
auto break case char const continue default do double else enum extern float for goto if inline
int long register restrict return short signed sizeof static struct switch typedef union unsigned
void volatile while _Bool _Complex _Imaginary
bool true false alignas alignof constexpr nullptr static_assert thread_local typeof typeof_unqual
""")  # C99, then C23's new keywords (C11's are _Reserved already)

_MATH_FUNCTIONS = """acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1
frexp ilogb ldexp log log10 log1p log2 logb modf scalbn scalbln cbrt fabs hypot pow sqrt erf erfc
lgamma tgamma ceil floor nearbyint rint lrint llrint round lround llround trunc fmod remainder
remquo copysign nan nextafter nexttoward fdim fmax fmin fma"""
_MATH_CONSTANTS = "M_E M_LOG2E M_LOG10E M_LN2 M_LN10 M_PI M_PI_2 M_PI_4 M_1_PI M_2_PI M_2_SQRTPI M_SQRT2 M_SQRT1_2"
MATH = (_with_suffixes(_MATH_FUNCTIONS) | _with_suffixes(_MATH_CONSTANTS, ("", "f", "l", "f32", "f64", "f128", "f32x", "f64x"))
        | _words("""
HUGE_VAL HUGE_VALF HUGE_VALL INFINITY NAN FP_INFINITE FP_NAN FP_NORMAL FP_SUBNORMAL FP_ZERO
FP_FAST_FMA FP_FAST_FMAF FP_FAST_FMAL FP_ILOGB0 FP_ILOGBNAN MATH_ERRNO MATH_ERREXCEPT
math_errhandling fpclassify isfinite isinf isnan isnormal signbit isgreater isgreaterequal isless
islessequal islessgreater isunordered float_t double_t MAXFLOAT HUGE
"""))

STDINT = _words("""
int8_t int16_t int32_t int64_t uint8_t uint16_t uint32_t uint64_t intptr_t uintptr_t intmax_t
uintmax_t size_t ptrdiff_t wchar_t max_align_t NULL offsetof
""") | frozenset(
    f"{u}INT{kind}{n}_{lim}" for u in ("", "U") for kind in ("", "_LEAST", "_FAST") for n in (8, 16, 32, 64)
    for lim in ("MIN", "MAX", "WIDTH")) | frozenset(
    f"{u}int{kind}{n}_t" for u in ("", "u") for kind in ("_least", "_fast") for n in (8, 16, 32, 64)) | _words("""
INT8_C INT16_C INT32_C INT64_C UINT8_C UINT16_C UINT32_C UINT64_C INTMAX_C UINTMAX_C INTMAX_MIN
INTMAX_MAX UINTMAX_MAX INTPTR_MIN INTPTR_MAX UINTPTR_MAX PTRDIFF_MIN PTRDIFF_MAX SIZE_MAX
SIG_ATOMIC_MIN SIG_ATOMIC_MAX WCHAR_MIN WCHAR_MAX WINT_MIN WINT_MAX
""")  # <stdint.h> and <stddef.h>

LIMITS_FLOAT = _words("""
CHAR_BIT SCHAR_MIN SCHAR_MAX UCHAR_MAX CHAR_MIN CHAR_MAX MB_LEN_MAX SHRT_MIN SHRT_MAX USHRT_MAX
INT_MIN INT_MAX UINT_MAX LONG_MIN LONG_MAX ULONG_MAX LLONG_MIN LLONG_MAX ULLONG_MAX
FLT_RADIX FLT_ROUNDS FLT_EVAL_METHOD DECIMAL_DIG
""") | frozenset(f"{t}_{m}" for t in ("FLT", "DBL", "LDBL") for m in (
    "MANT_DIG DIG MIN_EXP MIN_10_EXP MAX_EXP MAX_10_EXP MAX EPSILON MIN TRUE_MIN DECIMAL_DIG "
    "HAS_SUBNORM").split())  # <limits.h> and <float.h>

#: macros gcc and clang predefine in their default (GNU) modes, as setuptools compiles
PREDEFINED = _words("linux unix i386 i486 i586 i686 sun sparc mips vax hpux hppa")

#: what <Python.h> brings besides its own Py*/PY* names: <stdio.h>, <stdlib.h>, <string.h>, <errno.h>, <assert.h>
HOSTED = _words("""
EOF BUFSIZ FILENAME_MAX FOPEN_MAX L_tmpnam SEEK_CUR SEEK_END SEEK_SET TMP_MAX stdin stdout stderr
FILE fpos_t EXIT_SUCCESS EXIT_FAILURE RAND_MAX MB_CUR_MAX errno assert METH_VARARGS METH_KEYWORDS
METH_NOARGS METH_O METH_CLASS METH_STATIC METH_COEXIST METH_FASTCALL METH_METHOD
""")

#: C standard and POSIX header names: a target named like one (c/stdint.h) shadows it for every file
#: compiled with -I c/, as the compiled loops are
SYSTEM_HEADERS = _words("""
assert complex ctype errno fenv float inttypes iso646 limits locale math setjmp signal stdalign
stdarg stdatomic stdbool stddef stdint stdio stdlib stdnoreturn string tgmath threads time uchar
wchar wctype Python pyconfig aio alloca arpa cpio dirent dlfcn endian fcntl features fmtmsg fnmatch
ftw glob grp iconv langinfo libgen malloc memory monetary mqueue ndbm netdb nl_types poll pthread
pwd regex sched search semaphore spawn strings stropts syslog tar termios trace ulimit unistd utime
utmpx wordexp
""")


@functools.lru_cache(maxsize=None)
def toolchain_macros(python: bool) -> frozenset[str]:
    """The macros this machine's C compiler defines when it compiles the generated C (``python``:
    the compiled loops, with <Python.h>), without the _reserved ones; empty without a compiler."""
    cc = shutil.which("cc")
    if cc is None:
        return frozenset()
    with tempfile.TemporaryDirectory() as d:
        src = Path(d) / "probe.c"
        src.write_text("#include <Python.h>\n#include <stdint.h>\n#include <string.h>\n" if python
                       else "#include <math.h>\n")
        cmd = [cc, "-dM", "-E", str(src)] + (["-I", sysconfig.get_paths()["include"]] if python else [])
        r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return frozenset()
    names = (line.split()[1].split("(")[0] for line in r.stdout.splitlines() if line.startswith("#define "))
    return frozenset(n for n in names if not n.startswith("_"))
