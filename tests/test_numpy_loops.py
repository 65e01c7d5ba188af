"""screwgen.numpy's compiled loops (numpy/_loops.c over the generated C) against pure NumPy and
against the C kernels called through ctypes: dtypes, memory layouts, misuse of the extension,
a stale build, and the build itself.

The values of every kernel on every sample set are checked in both paths by test_backends.py
(the ``numpy_path`` fixture); here are the things only the compiled path can get wrong.
"""
from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import sysconfig
import warnings
from pathlib import Path

import numpy as np
import pytest

import screwgen.numpy as sg
from harness import (BY_NAME, GENERATED, KERNEL_IDS, KERNELS, RTOL_FLOAT, as_tuple, assert_close,
                     assert_outputs_close)
from screwgen.codegen.backends.numpy import build
from screwgen.codegen.support.samples import samples, stack

by_kernel = pytest.mark.parametrize("k", KERNELS, ids=KERNEL_IDS)


@pytest.fixture
def pure():
    """A callable running kernel ``name`` in pure NumPy, whatever mode the test is in."""
    def call(name, *args):
        with sg.use_compiled_loops(False):
            return getattr(sg, name)(*args)
    return call


def test_the_compiled_loops_are_built_and_in_use():
    assert sg._BUILT is not None, "generated/numpy/_loops is not built: run `make`"
    assert sg.compiled_loops(), "SCREWGEN_PURE_NUMPY is set, or the build is stale"
    assert sg._BUILT.DIGEST == sg._DIGEST


def test_switching_paths_for_good_and_for_a_block():
    try:
        sg.use_compiled_loops(False)
        assert not sg.compiled_loops()
        with sg.use_compiled_loops():
            assert sg.compiled_loops()
            with sg.use_compiled_loops(False):
                assert not sg.compiled_loops()
            assert sg.compiled_loops()
        assert not sg.compiled_loops()
    finally:
        sg.use_compiled_loops()
    assert sg.compiled_loops()


@by_kernel
def test_compiled_double_and_float_are_the_c_kernels(k, call_c):
    """float64 runs sg_k and float32 runs sg_k_f (the ctypes build of the same source)."""
    batch = stack(samples(k, "random", n=5, seed=3))
    assert_outputs_close(k, getattr(sg, k.name)(*batch), call_c(k, *batch), rtol=1e-15,
                         what="compiled float64 vs C double")
    b32 = tuple(x.astype(np.float32) for x in batch)
    got = as_tuple(getattr(sg, k.name)(*b32))
    assert all(g.dtype == np.float32 for g in got), [g.dtype for g in got]
    ref = as_tuple(call_c(k, *b32, single=True))
    for a, g, r in zip(k.outputs, got, ref):
        assert_close(g.astype(np.float64), r, 1e-6, scale=max(1.0, float(np.abs(r).max())),
                     what=f"{k.name}.{a.name} compiled float32 vs C float")


@by_kernel
def test_compiled_float32_agrees_with_pure_numpy_float32(k, pure):
    batch = tuple(x.astype(np.float32) for x in stack(samples(k, "random", n=5, seed=4)))
    got, ref = as_tuple(getattr(sg, k.name)(*batch)), as_tuple(pure(k.name, *batch))
    for a, g, r in zip(k.outputs, got, ref):
        assert g.dtype == r.dtype == np.float32
        scale = max(1.0, float(np.abs(r).max()), *(float(np.abs(x).max()) for x in batch))
        assert_close(g.astype(np.float64), r.astype(np.float64), RTOL_FLOAT, scale=scale,
                     what=f"{k.name}.{a.name} float32")


def _H(n, seed=5):
    (batch,) = [stack(samples(BY_NAME["se3_compose"], "random", n=n, seed=seed))]
    return batch


LAYOUTS = {
    "strided rows": lambda A: np.concatenate([A, A])[::2],
    "Fortran order": lambda A: np.asfortranarray(A),
    "transposed copy, viewed back": lambda A: np.ascontiguousarray(A.transpose(0, 2, 1)).transpose(0, 2, 1),
    "big-endian": lambda A: A.astype(">f8"),
    "unaligned": lambda A: np.frombuffer(b"\0" + A.tobytes(), dtype=np.float64, offset=1).reshape(A.shape),
    "read-only": lambda A: _read_only(A),
    "int64": lambda A: np.round(A * 4).astype(np.int64),
    "float16": lambda A: A.astype(np.float16),
}


def _read_only(A):
    A = A.copy()
    A.flags.writeable = False
    return A


@pytest.mark.parametrize("kernel", ["se3_compose", "se3_inverse"])  # two arguments, and one
@pytest.mark.parametrize("n", [7, 1], ids=["batch of 7", "one pose"])
@pytest.mark.parametrize("layout", LAYOUTS, ids=list(LAYOUTS))
def test_any_memory_layout_and_dtype_gives_the_pure_numpy_result(layout, n, kernel, pure):
    A, B = _H(7)
    Ax = LAYOUTS[layout](A)
    if n == 1:
        Ax, B = Ax[3], B[3]
    args = (Ax, B) if kernel == "se3_compose" else (Ax,)
    got, ref = getattr(sg, kernel)(*args), pure(kernel, *args)
    assert got.dtype == ref.dtype and got.shape == ref.shape == ((7,) if n == 7 else ()) + (4, 4)
    assert got.dtype.isnative, got.dtype
    tol = 1e-2 if layout == "float16" else 1e-15  # float16 runs in pure NumPy on both sides
    assert_close(got.astype(np.float64), ref.astype(np.float64), tol, what=layout)


def test_a_big_endian_argument_runs_in_the_compiled_loops(monkeypatch):
    A, _ = _H(3)
    monkeypatch.setattr(sg, "_block_se3_inverse", None)  # the pure-NumPy path would call it
    out = sg.se3_inverse(A.astype(">f8"))
    assert out.dtype == np.float64 and out.dtype.isnative
    assert_close(out, sg.se3_inverse(A), 0.0)


def test_broadcast_rows_are_not_copied_and_give_the_loop_result(pure):
    A, B = _H(6)
    n, _, dtype, (a, b) = sg._prepare("se3_compose", (("H_a", A[0], (4, 4), 16), ("H_b", B, (4, 4), 16)))
    ra = sg._rows(a, dtype)
    assert n == 6 and ra.shape == (6, 16) and ra.strides[0] == 0 and np.shares_memory(ra, A)
    for a, b in ((A[0], B), (A, B[0]), (A[:1], B), (A[:, None], B[None, :])):
        got, ref = sg.se3_compose(a, b), pure("se3_compose", a, b)
        assert got.shape == ref.shape
        assert_close(got, ref, 1e-15, what=f"{np.shape(a)} x {np.shape(b)}")


def test_mixed_float32_and_float64_computes_in_float64(call_c):
    A, B = _H(3)
    got = sg.se3_compose(A.astype(np.float32), B)
    assert got.dtype == np.float64
    assert_close(got, call_c(BY_NAME["se3_compose"], A.astype(np.float32).astype(np.float64), B), 1e-15)


def test_empty_batch_and_one_pose():
    A, B = _H(2)
    assert sg.se3_compose(A[:0], B[:0]).shape == (0, 4, 4)
    one = sg.se3_compose(A[0], B[0])
    assert one.shape == (4, 4)
    assert_close(one, A[0] @ B[0], 1e-15)


@by_kernel
def test_the_one_sample_fast_path_equals_the_batched_path(k):
    (x,) = samples(k, "random", n=1, seed=6)
    one = as_tuple(getattr(sg, k.name)(*x))
    batched = as_tuple(getattr(sg, k.name)(*[np.asarray(v)[None] for v in x]))
    for a, o, b in zip(k.outputs, one, batched):
        assert np.shape(o) == a.shape.numpy_shape, (a.name, np.shape(o))
        assert np.array_equal(o, b[0]), a.name


def test_plain_single_poses_take_the_fast_path(monkeypatch):
    def no_prepare(*args):
        raise AssertionError("_prepare called")
    monkeypatch.setattr(sg, "_prepare", no_prepare)
    A, B = _H(1)
    assert_close(sg.se3_compose(A[0], B[0]), A[0] @ B[0], 1e-15)
    for other in (A[0].T, A[0].astype(np.float32), A[:1], A[0].tolist()):  # not plain: prepared
        with pytest.raises(AssertionError, match="_prepare called"):
            sg.se3_compose(other, B[0])


def test_results_do_not_alias_inputs():
    A, B = _H(4)
    A0 = A.copy()
    out = sg.se3_compose(A, B)
    out[:] = 0
    assert (A == A0).all()


# --------------------------------------------------------------------------------------------
# the extension called directly: every bad call is refused before anything is written
# --------------------------------------------------------------------------------------------

def _out(n=3, dtype=np.float64):
    return np.full((n, 16), -7.0, dtype)


MISUSE = {
    "too few arguments": (lambda A, B, O: (3, A, B), TypeError, r"se3_compose takes 4 arguments"),
    "negative rows": (lambda A, B, O: (-1, A, B, O), ValueError, r"se3_compose: negative row count"),
    "rows as a float": (lambda A, B, O: (3.0, A, B, O), TypeError, r"cannot be interpreted as an integer"),
    "wrong size": (lambda A, B, O: (3, A[:, :12], B, O), ValueError, r"se3_compose: argument H_a: needs \(rows, size\)"),
    "1-D buffer": (lambda A, B, O: (3, A.reshape(-1), B, O), ValueError, r"argument H_a: needs a 2-D \(rows, size\) buffer, got ndim and bytes \(1, 384\)"),
    "int64 buffer": (lambda A, B, O: (3, A.astype(np.int64), B, O), ValueError, r"argument H_a: format must be 'd' or 'f', got 'l'"),
    "mixed formats": (lambda A, B, O: (3, A, B.astype(np.float32), O), ValueError, r"argument H_b: format 'f' differs from 'd'"),
    "one row of the wrong size": (lambda A, B, O: (1, A[0, :12].copy(), B[:1], O[:1]), ValueError, r"argument H_a: needs a 2-D \(rows, size\) buffer, got ndim and bytes \(1, 96\)"),
    "one row, not contiguous": (lambda A, B, O: (1, A[:1].reshape(4, 4).T, B[:1], O[:1]), ValueError, r"argument H_a: needs \(rows, size\)"),
    "too few rows": (lambda A, B, O: (3, A[:2], B, O), ValueError, r"argument H_a: needs n rows"),
    "strided elements": (lambda A, B, O: (3, np.repeat(A, 2, axis=1)[:, ::2], B, O), ValueError, r"argument H_a: rows must be contiguous"),
    "output too short": (lambda A, B, O: (3, A, B, O[:1]), ValueError, r"argument H: needs n rows"),
    "output strided": (lambda A, B, O: (3, A, B, np.full((6, 16), -7.0)[::2]), ValueError, r"argument H: an output must be C-contiguous"),
    "unaligned input": (lambda A, B, O: (3, np.frombuffer(b"\0" + A.tobytes(), np.float64, offset=1).reshape(3, 16), B, O), ValueError, r"argument H_a: (format must be 'd' or 'f', got '=d'|must be aligned)"),
    "output rows overlap": (lambda A, B, O: (3, A, B, np.lib.stride_tricks.as_strided(O[0], (3, 16), (0, 8))), ValueError, r"argument H: an output must be C-contiguous"),
    "output read-only": (lambda A, B, O: (3, A, B, _read_only(O)), ValueError, r"read-only"),
    "not a buffer": (lambda A, B, O: (3, A.tolist(), B, O), TypeError, r"bytes-like object is required"),
}


@pytest.mark.parametrize("case", MISUSE, ids=list(MISUSE))
def test_the_extension_refuses_bad_buffers_without_writing(case):
    make, exc, msg = MISUSE[case]
    A, B = (x.reshape(3, 16) for x in _H(3))
    O = _out()
    args = make(A, B, O)
    with pytest.raises(exc, match=msg):
        sg._BUILT.se3_compose(*args)
    outs = [a for a in args[3:] if isinstance(a, np.ndarray)] or [O]
    for o in outs:
        assert (o == -7.0).all(), f"{case}: the output was written"


def test_the_extension_takes_rows_in_any_order_of_memory():
    A, B = (x.reshape(3, 16) for x in _H(3))
    O = _out()
    sg._BUILT.se3_compose(3, A[::-1], B, O)  # a negative row stride
    assert_close(O.reshape(3, 4, 4), sg.se3_compose(A[::-1].reshape(3, 4, 4), B.reshape(3, 4, 4)), 0.0)


def test_the_extension_accepts_what_the_module_passes():
    A, B = (x.reshape(3, 16) for x in _H(3))
    O = _out()
    assert sg._BUILT.se3_compose(3, A, B, O) is None
    assert_close(O.reshape(3, 4, 4), sg.se3_compose(A.reshape(3, 4, 4), B.reshape(3, 4, 4)), 0.0)
    O1 = _out(3)
    sg._BUILT.se3_compose(3, A[:1], B, O1)  # one input row repeated
    assert_close(O1.reshape(3, 4, 4), sg.se3_compose(A[0].reshape(4, 4), B.reshape(3, 4, 4)), 0.0)


# --------------------------------------------------------------------------------------------
# a stale build is refused; the environment switch; the build
# --------------------------------------------------------------------------------------------

def _copy_package(tmp_path, digest=None) -> Path:
    pkg = tmp_path / "sgcopy"
    pkg.mkdir()
    src = (GENERATED / "numpy" / "__init__.py").read_text()
    if digest is not None:
        assert f'_DIGEST = "{sg._DIGEST}"' in src
        src = src.replace(f'_DIGEST = "{sg._DIGEST}"', f'_DIGEST = "{digest}"')
    (pkg / "__init__.py").write_text(src)
    shutil.copy2(build.extension_path(GENERATED), pkg)
    return pkg


def _import(pkg: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, pkg / "__init__.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    try:
        spec.loader.exec_module(mod)
    finally:
        del sys.modules[name]
    return mod


def test_a_build_of_other_generated_code_is_refused_with_a_warning(tmp_path):
    pkg = _copy_package(tmp_path, digest="0123456789abcdef")
    with pytest.warns(RuntimeWarning, match=r"built from other generated code; using pure NumPy"):
        mod = _import(pkg, "sgcopy_stale")
    assert not mod.compiled_loops()
    mod.use_compiled_loops(True)
    assert not mod.compiled_loops()  # nothing to switch to
    A, B = _H(3)
    assert_close(mod.se3_compose(A, B), sg.se3_compose(A, B), 1e-15)


def test_a_current_copy_loads_its_loops_without_warning(tmp_path):
    pkg = _copy_package(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mod = _import(pkg, "sgcopy_current")
    assert mod.compiled_loops()


def test_without_a_build_the_module_is_pure_numpy_and_silent(tmp_path):
    pkg = _copy_package(tmp_path)
    for so in pkg.glob("_loops*"):
        so.unlink()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mod = _import(pkg, "sgcopy_unbuilt")
    assert not mod.compiled_loops()
    A, B = _H(3)
    assert_close(mod.se3_compose(A, B), sg.se3_compose(A, B), 1e-15)


@pytest.mark.parametrize("value,compiled", [("1", False), ("0", True), ("", True)])
def test_SCREWGEN_PURE_NUMPY_selects_pure_numpy(value, compiled):
    env = dict(os.environ, SCREWGEN_PURE_NUMPY=value)
    r = subprocess.run([sys.executable, "-c", "import screwgen.numpy as sg; print(sg.compiled_loops())"],
                       env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == str(compiled)


def _tree_copy(tmp_path) -> Path:
    tree = tmp_path / "tree"
    shutil.copytree(GENERATED / "c", tree / "c")
    (tree / "numpy").mkdir()
    for name in ("__init__.py", "_loops.c"):
        shutil.copy2(GENERATED / "numpy" / name, tree / "numpy" / name)
    return tree


def test_build_is_skipped_when_current_and_redone_when_a_source_changes(tmp_path):
    tree = _tree_copy(tmp_path)
    so, built = build.build_loops(tree)
    assert built and so.is_file() and build.is_current(tree)
    assert build.build_loops(tree) == (so, False)
    os.utime(tree / "c" / "screwgen.c")  # a newer source
    assert not build.is_current(tree)
    assert build.build_loops(tree)[1]
    so.write_bytes(b"an extension of other sources, newer than these")  # a newer build, other digest
    assert not build.is_current(tree)
    assert build.build_loops(tree)[1] and build.is_current(tree)


def test_a_failed_build_keeps_the_previous_extension(tmp_path):
    tree = _tree_copy(tmp_path)
    so, _ = build.build_loops(tree)
    before = so.read_bytes()
    src = tree / "numpy" / "_loops.c"
    src.write_text(src.read_text() + "\nthis is not C;\n")
    with pytest.raises(RuntimeError, match=r"building .*_loops.* failed"):
        build.build_loops(tree)
    assert so.read_bytes() == before
    assert not [p for p in (tree / "numpy").iterdir() if p.name.startswith(".build-")], "temporaries left"


def test_build_of_a_folder_that_is_not_a_tree_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"is not a generated tree"):
        build.build_loops(tmp_path)


def test_setup_py_builds_the_extension_as_screwgen_codegen_build_does():
    """pip's build (setup.py) and make's (build.py) must not drift apart."""
    text = (GENERATED.parent / "setup.py").read_text()  # the source tree, also under a wheel install
    assert f"extra_compile_args={list(build.COMPILE_ARGS)!r}".replace("'", '"') in text
    assert f'"screwgen.numpy.{build.LOOPS_MODULE}"' in text
    assert '"generated/numpy/_loops.c", "generated/c/screwgen.c"' in text


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_the_loops_source_compiles_warning_free(cc, tmp_path):
    """Our code under -Wall -Wextra -Werror; Python's own headers are system headers."""
    if shutil.which(cc) is None:
        pytest.fail(f"{cc} is not installed (.ci/run installs it)")
    inc = sysconfig.get_paths()["include"]
    cmd = [cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Wshadow", "-Wstrict-prototypes", "-Werror",
           "-fPIC", "-isystem", inc, "-I", str(GENERATED / "c"), "-c", str(GENERATED / "numpy" / "_loops.c"),
           "-o", str(tmp_path / "loops.o")]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, " ".join(cmd) + "\n" + r.stderr
