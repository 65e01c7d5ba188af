"""The inline header (generated/c/screwgen_inline.h): screwgen.h with the cheap kernels (no call,
few operations) defined as static inline functions. Strict C99 and C++; bitwise the library's
results; a loop calling one compiles to no call; either include order compiles; the M4 builds it."""
from __future__ import annotations

import re

import numpy as np
import pytest

from harness import C_SOURCE, KERNELS
from test_c_strict import M4, STRICT, _c_double, _c_float, run, tool

from screwgen.codegen.support.samples import samples

INLINE = C_SOURCE.parent / "screwgen_inline.h"


def inline_kernels() -> list:
    text = INLINE.read_text()
    names = re.findall(r"^/\* sg_(\w+), sg_\w+_f \(inline\)$", text, re.M)
    return [k for k in KERNELS if k.name in names]


def test_the_cheap_chapter_kernels_are_inline():
    names = {k.name for k in inline_kernels()}
    assert {"se3_compose", "se3_inverse", "se3_act", "se3_adjoint", "so3_hat", "so3_vee", "se3_hat", "se3_vee",
            "twist_transform", "wrench_transform"} <= names
    assert not names & {"so3_exp", "se3_exp", "so3_log", "se3_log", "screw_axis"}  # they call sqrt, trig, atan2
    header = (C_SOURCE.parent / "screwgen.h").read_text()
    text = INLINE.read_text()
    for k in KERNELS:  # every kernel is there, inline or declared, with the library's signature
        for suffix in ("", "_f"):
            proto = re.search(rf"^(void sg_{k.name}{suffix}\(.*\));$", header, re.M).group(1)
            assert (f"static inline {proto}\n{{" in text) == (k.name in {i.name for i in inline_kernels()}) or \
                f"{proto};" in text, k.name


def _caller(kernels, inputs, header: str, tag: str) -> str:
    """A translation unit that includes ``header`` and defines run_TAG(), which calls every kernel
    in both precisions on fixed inputs and returns their outputs, as doubles, through ``out``."""
    L = [f'#include "{header}"', ""]
    body, n = [], 0
    for k in kernels:
        for single in (False, True):
            ct, lit, sfx = ("float", _c_float, "_f") if single else ("double", _c_double, "")
            fn = f"sg_{k.name}{sfx}"
            args = []
            for a, x in zip(k.inputs, inputs[k.name]):
                L.append(f"static const {ct} {tag}_{fn}_{a.name}[{a.shape.size}] = "
                         f"{{{', '.join(lit(v) for v in np.asarray(x).reshape(-1))}}};")
                args.append(f"{tag}_{fn}_{a.name}")
            outs = [f"o{i}" for i in range(len(k.outputs))]
            decl = " ".join(f"{ct} o{i}[{a.shape.size}];" for i, a in enumerate(k.outputs))
            copy = " ".join(f"for (i = 0; i < {a.shape.size}; ++i) out[n++] = (double)o{j}[i];"
                            for j, a in enumerate(k.outputs))
            body.append(f"    {{ {decl} int i; {fn}({', '.join(args + outs)}); {copy} }}")
            n += sum(a.shape.size for a in k.outputs)
    L += [f"int run_{tag}(double *out);", f"int run_{tag}(double *out)", "{", "    int n = 0;", *body, "    return n;", "}"]
    return "\n".join(L) + "\n", n


MAIN = r"""
#include <stdio.h>
#include <string.h>
int run_inline(double *out);
int run_lib(double *out);
static double a[20000], b[20000];
int main(void)
{
    int n = run_inline(a), m = run_lib(b), i;
    if (n != m) { printf("counts %d %d\n", n, m); return 1; }
    for (i = 0; i < n; ++i)
        if (memcmp(&a[i], &b[i], sizeof a[i]) != 0) { printf("entry %d: %.17g %.17g\n", i, a[i], b[i]); return 1; }
    printf("same %d\n", n);
    return 0;
}
"""


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_inline_kernels_compile_strictly_and_equal_the_library_bit_for_bit(cc, tmp_path):
    """Without contraction of a*b + c into an FMA (clang contracts within an expression by default,
    and may then fold an inlined call on constants differently from the library's code), the inline
    kernels give the library's bits."""
    ks = inline_kernels()
    inputs = {k.name: samples(k, "random", n=1, seed=5)[0] for k in ks}
    src_i, n = _caller(ks, inputs, "screwgen_inline.h", "inline")
    src_l, _ = _caller(ks, inputs, "screwgen.h", "lib")
    (tmp_path / "a.c").write_text(src_i)
    (tmp_path / "b.c").write_text(src_l)
    (tmp_path / "main.c").write_text(MAIN)
    exe = tmp_path / "same"
    run([tool(cc), *STRICT, "-O2", "-ffp-contract=off", "-I", C_SOURCE.parent, tmp_path / "a.c", tmp_path / "b.c", tmp_path / "main.c",
         C_SOURCE, "-o", exe, "-lm"])
    assert run([exe]).stdout.strip() == f"same {n}"


def test_a_loop_over_an_inline_kernel_calls_nothing(tmp_path):
    tu = tmp_path / "loop.c"
    tu.write_text('#include "screwgen_inline.h"\n'
                  "void chain(const double (*H)[16], int n, double out[16]);\n"
                  "void chain(const double (*H)[16], int n, double out[16])\n"
                  "{ int i; sg_se3_from_rp((const double[9]){1, 0, 0, 0, 1, 0, 0, 0, 1}, (const double[3]){0, 0, 0}, out);\n"
                  "  for (i = 0; i < n; ++i) sg_se3_compose(out, H[i], out); }\n")
    obj = tmp_path / "loop.o"
    run([tool("gcc"), *STRICT, "-O2", "-I", C_SOURCE.parent, "-c", tu, "-o", obj])
    undefined = run([tool("nm"), "-u", obj]).stdout
    assert "sg_" not in undefined, undefined


@pytest.mark.parametrize("first, second", [("screwgen_inline.h", "screwgen.h"), ("screwgen.h", "screwgen_inline.h")])
def test_either_header_first_compiles(first, second, tmp_path):
    tu = tmp_path / "both.c"
    tu.write_text(f'#include "{first}"\n#include "{second}"\n'
                  "void f(const double H[16], double Hi[16]);\nvoid f(const double H[16], double Hi[16]) { sg_se3_inverse(H, Hi); }\n")
    run([tool("gcc"), *STRICT, "-O2", "-I", C_SOURCE.parent, "-c", tu, "-o", tmp_path / "both.o"])


def test_inline_header_is_valid_cxx_and_builds_for_the_m4(tmp_path):
    cxx = tmp_path / "inline.cpp"
    cxx.write_text('#include "screwgen_inline.h"\nint main() { double H[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};'
                   " double Hi[16]; sg_se3_inverse(H, Hi); return Hi[0] == 1.0 ? 0 : 1; }\n")
    run([tool("clang"), "-x", "c++", "-std=c++11", "-Wall", "-Wextra", "-pedantic", "-Werror", "-I", C_SOURCE.parent,
         "-c", cxx, "-o", tmp_path / "inline_cpp.o"])
    tu = tmp_path / "m4.c"
    tu.write_text('#include "screwgen_inline.h"\nvoid g(const float H[16], const float p[3], float q[3]);\n'
                  "void g(const float H[16], const float p[3], float q[3]) { sg_se3_act_f(H, p, q); }\n")
    run([tool("arm-none-eabi-gcc"), *STRICT, *M4, "-O2", "-I", C_SOURCE.parent, "-c", tu, "-o", tmp_path / "m4.o"])
