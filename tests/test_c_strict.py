"""The generated C is strict, self-contained C99: gcc and clang with every warning an error, a
separate translation unit calling every function through the header, and a Cortex-M4 build whose
only outside references are <math.h> functions and the compiler's runtime helpers.

A missing compiler fails the test with the package to install (CI installs gcc, clang,
gcc-arm-none-eabi and libnewlib-arm-none-eabi); nothing here is skipped.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from harness import C_SOURCE, KERNELS, as_tuple, assert_close, call_numpy
from screwgen.codegen.support.samples import samples

STRICT = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wconversion", "-Wdouble-promotion"]
M4 = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]
PACKAGES = {"gcc": "gcc", "clang": "clang", "arm-none-eabi-gcc": "gcc-arm-none-eabi (and libnewlib-arm-none-eabi)",
            "arm-none-eabi-nm": "binutils-arm-none-eabi", "arm-none-eabi-objdump": "binutils-arm-none-eabi",
            "nm": "binutils"}

#: <math.h> functions (double and float forms) a kernel may call, plus glibc's sincos.
_MATH = ("sqrt sin cos tan asin acos atan atan2 exp expm1 log log1p fabs floor ceil fmin fmax hypot "
         "pow copysign sinh cosh tanh cbrt fma sincos").split()
MATH_FUNCTIONS = frozenset(_MATH + [f + "f" for f in _MATH])


def tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        pytest.fail(f"`{name}` is not installed: apt-get install {PACKAGES.get(name, name)}")
    return path


def run(cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout}\n{r.stderr}"
    return r


def undefined_symbols(nm: str, obj: Path) -> set[str]:
    return {line.split()[-1] for line in run([tool(nm), "-u", obj]).stdout.splitlines() if line.strip()}


def assert_only_libm_and_runtime(symbols: set[str], what: str):
    bad = sorted(s for s in symbols if s not in MATH_FUNCTIONS and not s.startswith("__aeabi_"))
    assert not bad, f"{what} references {bad}: only <math.h> and compiler runtime helpers are allowed"


# --------------------------------------------------------------------------------------------
# the library itself
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("opt", ["-O0", "-O2"])
@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_generated_c_compiles_strictly(cc, opt, tmp_path):
    obj = tmp_path / "screwgen.o"
    run([tool(cc), *STRICT, opt, "-c", C_SOURCE, "-o", obj])
    assert_only_libm_and_runtime(undefined_symbols("nm", obj), f"{cc} {opt} object")


def test_header_alone_is_valid_c99_and_cxx(tmp_path):
    """The header compiles on its own, in C and in C++ (extern "C")."""
    tu = tmp_path / "only_header.c"
    tu.write_text('#include "screwgen.h"\nint sg_test_dummy;\n')
    run([tool("gcc"), *STRICT, "-I", C_SOURCE.parent, "-c", tu, "-o", tmp_path / "h.o"])
    cxx = tmp_path / "only_header.cpp"
    cxx.write_text('#include "screwgen.h"\nint main() { return 0; }\n')
    run([tool("clang"), "-x", "c++", "-std=c++11", "-Wall", "-Wextra", "-pedantic", "-Werror",
         "-I", C_SOURCE.parent, "-c", cxx, "-o", tmp_path / "hpp.o"])


def test_header_declares_exactly_the_functions_the_source_defines():
    header = (C_SOURCE.parent / "screwgen.h").read_text()
    source = C_SOURCE.read_text()
    declared = re.findall(r"^void (sg_\w+)\((.*)\);$", header, re.M)
    defined = re.findall(r"^void (sg_\w+)\((.*)\)$", source, re.M)
    assert declared == defined
    expected = [n for k in KERNELS for n in (f"sg_{k.name}", f"sg_{k.name}_f")]
    assert [d[0] for d in declared] == expected
    for k in KERNELS:
        for name, params in declared:
            if name in (f"sg_{k.name}", f"sg_{k.name}_f"):
                ct = "float" if name.endswith("_f") else "double"
                want = [f"const {ct} {a.name}[{a.shape.size}]" for a in k.inputs] + \
                       [f"{ct} {a.name}[{a.shape.size}]" for a in k.outputs]
                assert params.split(", ") == want, name


# --------------------------------------------------------------------------------------------
# a separate translation unit through the header
# --------------------------------------------------------------------------------------------

def _c_float(x: float) -> str:
    v = float(np.float32(x))
    s = f"{v:.9g}"
    if not any(c in s for c in ".e"):
        s += ".0"
    return s + "F"


def _c_double(x: float) -> str:
    s = f"{float(x):.17g}"
    if not any(c in s for c in ".en"):
        s += ".0"
    return s


def caller_tu(inputs: dict[str, tuple[np.ndarray, ...]]) -> str:
    """A C file that calls every sg_k and sg_k_f on the given inputs and prints the outputs
    (printing only with -DSG_PRINT, so the embedded build needs no stdio)."""
    lines = ['#include "screwgen.h"', "", "#ifdef SG_PRINT", "#include <stdio.h>", "#endif", "",
             "volatile double sg_sink;", ""]
    body = []
    for k in KERNELS:
        for single in (False, True):
            ct, lit, sfx = ("float", _c_float, "_f") if single else ("double", _c_double, "")
            fn = f"sg_{k.name}{sfx}"
            args = []
            for a, x in zip(k.inputs, inputs[k.name]):
                var = f"{fn}_in_{a.name}"
                vals = ", ".join(lit(v) for v in np.asarray(x).reshape(-1))
                lines.append(f"static const {ct} {var}[{a.shape.size}] = {{{vals}}};")
                args.append(var)
            for a in k.outputs:
                var = f"{fn}_out_{a.name}"
                lines.append(f"static {ct} {var}[{a.shape.size}];")
                args.append(var)
            body.append(f"    {fn}({', '.join(args)});")
            for a in k.outputs:
                var = f"{fn}_out_{a.name}"
                body.append(f"    for (i = 0; i < {a.shape.size}; ++i) {{")
                body.append(f"        sg_sink = (double){var}[i];")
                body.append("#ifdef SG_PRINT")
                body.append(f'        printf("{fn} {a.name} %d %.17g\\n", i, (double){var}[i]);')
                body.append("#endif")
                body.append("    }")
    lines += ["", "int main(void)", "{", "    int i;"] + body + ["    return 0;", "}", ""]
    return "\n".join(lines)


@pytest.fixture(scope="module")
def tu_inputs():
    return {k.name: samples(k, "random", n=1, seed=9)[0] for k in KERNELS}


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_separate_translation_unit_calls_every_function(cc, tmp_path, tu_inputs):
    """Compiled and linked with the strict flags, run, and its printed outputs equal NumPy's."""
    tu = tmp_path / "call_all.c"
    tu.write_text(caller_tu(tu_inputs))
    exe = tmp_path / "call_all"
    run([tool(cc), *STRICT, "-O2", "-DSG_PRINT", "-I", C_SOURCE.parent, tu, C_SOURCE, "-o", exe, "-lm"])
    out = run([exe]).stdout
    got: dict[tuple[str, str], dict[int, float]] = {}
    for line in out.splitlines():
        fn, arg, i, v = line.split()
        got.setdefault((fn, arg), {})[int(i)] = float(v)
    for k in KERNELS:
        ref = as_tuple(call_numpy(k, *tu_inputs[k.name]))
        ref_f = as_tuple(call_numpy(k, *[x.astype(np.float32).astype(np.float64) for x in tu_inputs[k.name]]))
        for a, r, rf in zip(k.outputs, ref, ref_f):
            for fn, want, rtol in ((f"sg_{k.name}", r, 1e-12), (f"sg_{k.name}_f", rf, 1e-5)):
                vals = got[(fn, a.name)]
                assert sorted(vals) == list(range(a.shape.size)), (fn, a.name)
                arr = np.array([vals[i] for i in range(a.shape.size)]).reshape(a.shape.numpy_shape)
                scale = max(1.0, float(np.abs(want[np.isfinite(want)]).max(initial=0.0)),
                            *[float(np.abs(x).max()) for x in tu_inputs[k.name]])
                assert_close(arr, want, rtol=rtol, scale=scale, what=f"{fn}.{a.name} via the header")


# --------------------------------------------------------------------------------------------
# Cortex-M4
# --------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def m4_object(tmp_path_factory):
    obj = tmp_path_factory.mktemp("m4") / "screwgen.o"
    run([tool("arm-none-eabi-gcc"), *STRICT, *M4, "-O2", "-c", C_SOURCE, "-o", obj])
    return obj


def test_cortex_m4_object_needs_only_libm_and_runtime_helpers(m4_object):
    syms = undefined_symbols("arm-none-eabi-nm", m4_object)
    assert_only_libm_and_runtime(syms, "the Cortex-M4 object")
    for forbidden in ("malloc", "free", "calloc", "realloc", "printf", "puts", "abort", "exit", "memcpy"):
        assert forbidden not in syms


def test_cortex_m4_float_kernels_use_no_double_arithmetic(m4_object):
    """The M4's FPU is single precision: sg_k_f must not call soft-double helpers or double libm."""
    dis = run([tool("arm-none-eabi-objdump"), "-dr", m4_object]).stdout
    functions = re.split(r"\n(?=[0-9a-f]+ <)", dis)
    checked = 0
    for block in functions:
        m = re.match(r"[0-9a-f]+ <(sg_\w+_f)>:", block)
        if not m:
            continue
        checked += 1
        calls = set(re.findall(r"R_ARM_THM_(?:CALL|JUMP\d+)\s+([\w.]+)", block))
        double = sorted(c for c in calls if c.startswith("__aeabi_d") or (c in MATH_FUNCTIONS and not c.endswith("f")))
        assert not double, f"{m.group(1)} calls double-precision {double}"
    assert checked == len(KERNELS)


def test_cortex_m4_program_links_with_newlib(tmp_path, tu_inputs):
    """A whole firmware-style program (no stdio) links against newlib's libm with nosys.specs."""
    tu = tmp_path / "call_all.c"
    tu.write_text(caller_tu(tu_inputs))
    elf = tmp_path / "call_all.elf"
    run([tool("arm-none-eabi-gcc"), *STRICT, *M4, "-O2", "-I", C_SOURCE.parent, "-specs=nosys.specs",
         tu, C_SOURCE, "-o", elf, "-lm"])
    syms = run([tool("arm-none-eabi-nm"), elf]).stdout
    for k in KERNELS:
        assert re.search(rf" T sg_{k.name}_f$", syms, re.M), k.name
