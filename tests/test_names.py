"""Names and annotations refused by the registry and the backends, and why: the registry refuses
what is not an identifier when a kernel is declared; the backends refuse what they reserve when a
generation renders with them; the chapter's C names are refused where files are written."""
from __future__ import annotations

import ctypes
import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness import GENERATED
from screwgen.codegen import SE3, Scalar, Vec3, kernel, validate_identifier
from screwgen.codegen.files.fsio import write_tree
from screwgen.codegen.output.generate import Target, generate, render

TARGET = Target("mine", "sg", "the tests")


@pytest.mark.parametrize("bad", ["x; system(\"rm -rf /\")", "int", "double", "return", "class", "2x", "a b",
                                 "sg_private", "_hidden", "x-y", "π", "while", "restrict", "numpy"])
def test_kernel_rejects_bad_kernel_names(bad):
    with pytest.raises(ValueError, match="identifier|reserved"):
        @kernel(bad, outputs=("y",))
        def f(p: Vec3) -> Vec3:
            return p
        render([f], TARGET)


@pytest.mark.parametrize("bad", ["y; exit(1)", "float", "const", "y z", "def"])
def test_kernel_rejects_bad_output_names(bad):
    with pytest.raises(ValueError, match="identifier|reserved"):
        @kernel(outputs=(bad,))
        def good_name(p: Vec3) -> Vec3:
            return p
        render([good_name], TARGET)


def test_kernel_rejects_bad_argument_names():
    ns: dict = {}
    exec("def f(H: SE3, static: Vec3) -> Vec3:\n    return static\n", {"SE3": SE3, "Vec3": Vec3}, ns)
    with pytest.raises(ValueError, match=r"argument 'static' is reserved in generated code \(c: a C keyword\)"):
        render([kernel("ok_name")(ns["f"])], TARGET)


def test_the_registry_refuses_only_what_is_not_an_identifier():
    """Reserved words depend on the backends a generation renders with: declared, then refused
    when rendering, naming the backend."""
    k = _declare(name="int")
    assert k.name == "int"
    with pytest.raises(ValueError, match=r"kernel name 'int' is reserved in generated code \(c: a C keyword\)"):
        render([k], TARGET)
    with pytest.raises(ValueError, match="kernel name 'in t' is not a valid identifier"):
        kernel("in t", outputs=("y",))(k.func)
    # what picks names for the default backends (a robot reader) asks them
    from screwgen.codegen.backends import check_identifier
    assert check_identifier("tool_pose", "frame") == "tool_pose"
    with pytest.raises(ValueError, match=r"frame 'sg_x_pose' is reserved in generated code \(c: names starting"):
        check_identifier("sg_x_pose", "frame")


def test_kernel_rejects_bad_annotations():
    with pytest.raises(ValueError, match="shape annotation"):
        @kernel(outputs=("y",))
        def no_annotation(p) -> Vec3:
            return p

    with pytest.raises(ValueError, match="shape annotation"):
        @kernel(outputs=("y",))
        def wrong_annotation(p: int) -> Vec3:
            return p

    with pytest.raises(ValueError, match="return annotation"):
        @kernel(outputs=("y",))
        def no_return(p: Vec3):
            return p

    with pytest.raises(ValueError, match="return annotation"):
        @kernel(outputs=("y",))
        def bad_return(p: Vec3) -> list:
            return p

    with pytest.raises(ValueError, match="output shape"):
        @kernel(outputs=("y", "z"))
        def count_mismatch(p: Vec3) -> Vec3:
            return p

    with pytest.raises(ValueError, match="distinct"):
        @kernel(outputs=("p",))
        def same_names(p: Vec3) -> Vec3:
            return p


def test_declared_shapes_are_checked_against_the_derivation():
    @kernel(outputs=("y",))
    def wrong_shape(p: Vec3) -> Scalar:
        return p

    with pytest.raises(ValueError, match="wrong_shape.*output y"):
        wrong_shape.symbolic()

    @kernel(outputs=("H",))
    def not_rigid(p: Vec3) -> SE3:
        import sympy as sp
        return sp.Matrix(4, 4, lambda i, j: p[0])

    with pytest.raises(ValueError, match="fixes it"):
        not_rigid.symbolic()


def test_argument_names_cannot_alias_each_others_entries():
    """BUG (registry._symbol_matrix): entry i of a vector p is the symbol ``p_i``, so a second
    argument named ``p_0`` is *the same SymPy symbol* and the derivation silently conflates them
    (here p[0] - p_0 became 0). The declaration must either be refused or keep them apart."""
    try:
        @kernel(outputs=("y",))
        def difference(p: Vec3, p_0: Scalar) -> Scalar:
            return p[0] - p_0
    except ValueError:
        return  # refusing the declaration is a fix
    (_, y), = difference.symbolic().outputs
    assert y[0, 0] != 0, "p[0] and the argument p_0 are the same symbol"


# --------------------------------------------------------------------------------------------
# names that pass as identifiers but would break a backend's output: refused, naming the backend
# --------------------------------------------------------------------------------------------

def _declare(name="k", arg="p", out="y", doc="A kernel."):
    ns: dict = {}
    exec(f"def {name}({arg}: Vec3) -> Vec3:\n    return {arg}\n", {"Vec3": Vec3}, ns)
    ns[name].__doc__ = doc
    return kernel(outputs=(out,))(ns[name])


@pytest.mark.parametrize("name,backend,why", [
    ("type", "numpy", "builtin"), ("range", "numpy", "builtin"), ("min", "numpy", "builtin"),
    ("load", "casadi", "CasADi module"), ("DIGEST", "numpy loops", "loops' own"),
])
def test_a_kernel_named_like_what_a_python_module_uses_is_refused(name, backend, why):
    with pytest.raises(ValueError, match=rf"kernel name {name!r} is reserved in generated code \({backend}: .*{why}"):
        render([_declare(name=name)], TARGET)


@pytest.mark.parametrize("arg,backend,why", [
    ("M_PI", "c", "math.h"), ("isnan", "c", "math.h"), ("NULL", "c", "stddef"), ("INT_MAX", "c", "limits"),
    ("FLT_EPSILON", "c", "float.h"), ("uint8_t", "c", "stdint"), ("linux", "c", "predefine"),
    ("unix", "c", "predefine"), ("i386", "c", "predefine"), ("EOF", "numpy loops", "stdio"),
    ("ERANGE", "numpy loops", "errno"), ("Py_None", "numpy loops", "CPython"), ("PyObject", "numpy loops", "CPython"),
])
def test_an_argument_named_like_a_c_or_python_h_macro_is_refused_without_asking_a_compiler(arg, backend, why,
                                                                                          monkeypatch):
    from screwgen.codegen.backends.c import reserved
    monkeypatch.setattr(reserved, "toolchain_macros", lambda python: frozenset())  # the fixed lists alone
    with pytest.raises(ValueError, match=rf"argument {arg!r} is reserved in generated code \({backend}: .*{why}"):
        render([_declare(arg=arg)], TARGET)


def test_an_argument_named_like_a_macro_of_this_toolchain_is_refused_when_rendering():
    """CLOCK_REALTIME is on no fixed list; <Python.h> brings it (through <time.h>) on glibc."""
    from screwgen.codegen.backends.c.reserved import toolchain_macros
    assert "CLOCK_REALTIME" in toolchain_macros(True)
    k = _declare(arg="CLOCK_REALTIME")
    with pytest.raises(ValueError, match=r"argument 'CLOCK_REALTIME' is reserved .*numpy loops: a macro of the C compiler"):
        render([k], TARGET)


def test_every_builtin_the_generated_python_modules_use_is_reserved():
    import ast
    import builtins

    from screwgen.codegen.backends import BACKENDS, reserved_by
    for rel in ("numpy/__init__.py", "casadi/__init__.py"):
        tree = ast.parse((GENERATED / rel).read_text())
        used = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} & set(dir(builtins))
        assert {"type", "range", "min"} <= used or rel != "numpy/__init__.py"
        assert not [n for n in used if reserved_by(n, BACKENDS) is None], rel


def test_two_kernels_giving_one_c_function_are_refused():
    foo, foo_f = _declare(name="foo"), _declare(name="foo_f")
    with pytest.raises(ValueError, match=r"kernels 'foo' and 'foo_f' both give the C function sg_foo_f"):
        render([foo, foo_f], TARGET)


def test_a_prefix_and_kernel_giving_a_reserved_c_name_are_refused():
    with pytest.raises(ValueError, match=r"kernel 'PI': its C function M_PI is reserved \(c: a <math.h>"):
        render([_declare(name="PI")], Target("mine", "M", "the tests"))


def test_an_output_name_ending_in_a_newline_is_refused():
    with pytest.raises(ValueError, match="not a valid identifier"):
        _declare(out="y\n")
    with pytest.raises(ValueError, match="not a valid identifier"):
        validate_identifier("sg\n", "C prefix")


@pytest.mark.parametrize("name", ["screwgen", "Screwgen"])
def test_a_target_named_like_screwgens_own_header_is_refused(name, tmp_path):
    with pytest.raises(ValueError, match=r"target name .* is screwgen's own .*include guard SCREWGEN_H"):
        generate([_declare()], tmp_path / "out", Target(name, "my", "the tests"))
    assert not (tmp_path / "out").exists()
    render([_declare()], Target(name, "my", "the tests"))  # in memory: nothing is linked with anything


@pytest.mark.parametrize("name", ["Python", "stdint", "math", "string"])
def test_a_target_named_like_a_system_header_is_refused(name):
    with pytest.raises(ValueError, match=rf"c/{name}.h, which shadows the system header <{name}.h>"):
        render([_declare()], Target(name, "my", "the tests"))


def test_a_kernel_named_like_screwgens_own_needs_its_own_prefix_and_then_links_with_it(tmp_path):
    act = _declare(name="se3_act")
    with pytest.raises(ValueError, match=r"kernel 'se3_act' with prefix 'sg' .* multiple definition"):
        generate([act], tmp_path / "out", TARGET)
    assert not (tmp_path / "out").exists()
    write_tree(tmp_path, render([act], Target("mine", "my", "the tests")))
    so = tmp_path / "both.so"
    r = subprocess.run(["cc", "-std=c99", "-shared", "-fPIC", "-I", str(GENERATED / "c"), "-o", str(so),
                        str(GENERATED / "c" / "screwgen.c"), str(tmp_path / "c" / "mine.c"), "-lm"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lib = ctypes.CDLL(str(so))
    p, y = np.array([1.0, 2.0, 3.0]), np.zeros(3)
    dptr = ctypes.POINTER(ctypes.c_double)
    lib.my_se3_act.argtypes = [dptr, dptr]
    lib.my_se3_act(p.ctypes.data_as(dptr), y.ctypes.data_as(dptr))
    assert list(y) == [1.0, 2.0, 3.0] and hasattr(lib, "sg_se3_act")


def test_nul_and_control_characters_in_a_docstring_reach_no_generated_file_raw(tmp_path):
    k = _declare(name="odd", doc="Odd\x00 text\x1b[31m with \\ and \"\"\" in it.")
    write_tree(tmp_path, render([k], Target("odd", "od", "the tests")))
    for p in tmp_path.rglob("*"):
        if p.is_file():
            assert b"\x00" not in p.read_bytes() and b"\x1b" not in p.read_bytes(), p
    spec = importlib.util.spec_from_file_location("odd_numpy", tmp_path / "numpy" / "__init__.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # a NUL in its source was a SyntaxError
    assert mod.odd.__doc__.startswith('Odd\\x00 text\\x1b[31m with \\ and """ in it.')
    r = subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-c", "-o",
                        str(tmp_path / "odd.o"), str(tmp_path / "c" / "odd.c")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("args,message", [
    (["--name", "Python"], "shadows the system header <Python.h>"),
    (["--name", "screwgen"], "is screwgen's own"),
    (["--prefix", "M", "--name", "mine"], "its C function M_PI is reserved"),
])
def test_the_command_refuses_such_names_with_exit_2_and_writes_nothing(tmp_path, args, message):
    (tmp_path / "mod.py").write_text('from screwgen.codegen import kernel, Vec3\n\n\n'
                                     '@kernel(outputs=("y",))\ndef PI(p: Vec3) -> Vec3:\n    """p."""\n    return p\n')
    r = subprocess.run([str(Path(sys.executable).with_name("screwgen")), "generate", "mod.py", "--out", "out", *args],
                       cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.startswith("screwgen: error: ") and message in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()
