"""The backend interface: a backend from outside codegen/ renders every kernel; documentation
facts are written once and worded per backend; the NumPy printer prints its own module's name;
the loops' digest is recomputed from the C, not parsed out of it."""
from __future__ import annotations

import importlib.util
import re

import numpy as np
import pytest
import sympy as sp

import screwgen.codegen.backends as backends
import screwgen.numpy as sg
from harness import GENERATED, KERNELS, assert_outputs_close, samples, stack
from screwgen.codegen import Vec3, build, kernel
from screwgen.codegen.backends import BACKENDS, kernel_doc
from screwgen.codegen.backends.c import doc_lines as c_doc_lines
from screwgen.codegen.backends.c.model import function_model
from screwgen.codegen.backends.c.printer import ascii_text
from screwgen.codegen.backends.numpy.printer import ScrewgenNumPyPrinter
from screwgen.codegen.generate import CHAPTER_TARGET, Target, chapter_kernels, render
from screwgen.codegen.lowering import lower

# A backend as a user would write one: it imports only the public interface, prints each kernel
# as a plain Python function over tuples with SymPy's own Python printer, and reserves a name.
TOY_BACKEND = '''
from sympy.printing.pycode import PythonCodePrinter

from screwgen.codegen.backends import Backend


class ToyBackend(Backend):
    name = "toy"
    reserved = frozenset({"banana"})
    reserved_why = "the toy's own"

    def render(self, lowered, target, files):
        assert f"c/{target.name}.h" in files  # the earlier backends' files are there to read
        pr = PythonCodePrinter({"fully_qualified_modules": True})
        lines = ["import math", ""]
        for low in lowered:
            k = low.kernel
            lines.append(f"def {k.name}({', '.join(a.name for a, _ in low.inputs)}):")
            for a, m in low.inputs:
                for i, e in enumerate(m):
                    if e.is_Symbol:
                        lines.append(f"    {e} = {a.name}[{i}]")
            for s, e in low.temps:
                lines.append(f"    {s} = {pr.doprint(e)}")
            outs = ", ".join("(" + "".join(pr.doprint(e) + ", " for e in es) + ")" for _, es in low.outputs)
            lines.append(f"    return ({outs},)")
            lines.append("")
        return {f"toy/{target.name}.py": "\\n".join(lines).encode()}
'''


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    d = tmp_path_factory.mktemp("toy")
    (d / "toy_backend.py").write_text(TOY_BACKEND)
    spec = importlib.util.spec_from_file_location("toy_backend", d / "toy_backend.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.ToyBackend()


@pytest.fixture(scope="module")
def chapter_files():
    return render(chapter_kernels(), CHAPTER_TARGET)


def _exec(source: bytes) -> dict:
    ns: dict = {}
    exec(compile(source, "toy", "exec"), ns)
    return ns


def test_a_backend_from_outside_codegen_renders_every_chapter_kernel(toy, chapter_files):
    files = render(chapter_kernels(), CHAPTER_TARGET, backends=BACKENDS + (toy,))
    assert {rel: v for rel, v in files.items() if not rel.startswith("toy/")} == chapter_files
    ns = _exec(files["toy/screwgen.py"])
    for k in KERNELS:
        (inputs,) = samples(k, "random", n=1, seed=7)
        got = ns[k.name](*[tuple(x.reshape(-1)) for x in inputs])
        got = tuple(np.array(g).reshape(a.shape.numpy_shape) for g, a in zip(got, k.outputs))
        assert_outputs_close(k, got, getattr(sg, k.name)(*inputs), rtol=1e-13, what="toy backend")


def test_a_registered_backend_renders_by_default_and_its_names_are_checked(toy, monkeypatch):
    monkeypatch.setattr(backends, "BACKENDS", BACKENDS)  # restored after the test
    backends.register(toy)
    with pytest.raises(ValueError, match="already registered"):
        backends.register(toy)
    small = [k for k in KERNELS if k.name == "se3_act"]
    assert "toy/screwgen.py" in render(small, CHAPTER_TARGET)

    with pytest.raises(ValueError, match=r"argument 'banana' is reserved in generated code \(toy: the toy's own\)"):
        @kernel(outputs=("y",))
        def peel(banana: Vec3) -> Vec3:  # declared while the toy is registered: refused at once
            return banana


def test_a_name_a_backend_reserves_is_refused_when_rendering_with_it(toy):
    @kernel(outputs=("banana",))
    def peel(p: Vec3) -> Vec3:
        return p
    target = Target("peels", "pl", "the tests")
    render([peel], target)  # the built-in backends do not mind
    with pytest.raises(ValueError, match=r"output 'banana' is reserved in generated code \(toy: the toy's own\)"):
        render([peel], target, backends=BACKENDS + (toy,))


# --------------------------------------------------------------------------------------------
# documentation facts once, worded per backend
# --------------------------------------------------------------------------------------------

def test_the_c_doc_comment_is_once_per_kernel_in_the_header_above_both_prototypes(chapter_files):
    header = chapter_files["c/screwgen.h"].decode()
    source = chapter_files["c/screwgen.c"].decode()
    assert header.count("Operations after CSE") == len(KERNELS)
    assert "Operations after CSE" not in source and "alias inputs:" not in source
    for k in KERNELS:
        low = lower(k)
        doc = "\n".join(f" *   {line}" for line in c_doc_lines(function_model(low, "sg_o")))
        block = f"/* sg_{k.name}, sg_{k.name}_f\n{doc}\n */\nvoid sg_{k.name}("
        assert block in header, k.name
        assert re.search(rf"^void sg_{k.name}\(.*\);\nvoid sg_{k.name}_f\(", header, re.M), k.name
        assert f"/* sg_{k.name}: documented in screwgen.h. */\nvoid sg_{k.name}(" in source
        assert f"/* sg_{k.name}_f: documented in screwgen.h. */\nvoid sg_{k.name}_f(" in source


def test_each_backend_words_the_same_facts(chapter_files):
    """The facts (chapter, claims, op count, shapes) appear in C's comment and NumPy's docstring;
    C says what aliasing allows, NumPy that results are new arrays."""
    header = chapter_files["c/screwgen.h"].decode()
    assert "Outputs may alias inputs" in header
    for k in KERNELS:
        doc = getattr(sg, k.name).__doc__
        facts = kernel_doc(lower(k)).facts()
        assert f"Operations after CSE: {lower(k).op_count}." in facts
        for line in facts:
            assert f"\n    {line}\n" in doc, (k.name, line)
            assert f" *   {ascii_text(line)}\n" in header, (k.name, line)
        assert "alias" not in doc and "Returns new arrays; the inputs are never written." in doc, k.name


def test_numpy_results_are_new_arrays_as_their_docstrings_say():
    k = next(k for k in KERNELS if k.name == "se3_inverse")
    (H,) = stack(samples(k, "random", n=3, seed=8))
    for one in (H[0], H):
        before = one.copy()
        out = sg.se3_inverse(one)
        assert not np.shares_memory(out, one) and np.array_equal(one, before)


# --------------------------------------------------------------------------------------------
# printers and the C model
# --------------------------------------------------------------------------------------------

class JaxLikePrinter(ScrewgenNumPyPrinter):
    _module = "jax.numpy"


def test_a_numpy_like_printer_is_a_subclass_that_prints_its_own_module():
    """No ``numpy.`` is left over when the module is another: every chapter kernel's code."""
    for k in KERNELS:
        low = lower(k)
        names = {s: str(s) for s in low.used_inputs | {s for s, _ in low.temps}}
        text = "\n".join(JaxLikePrinter(names).doprint(e) for e in
                         [e for _, e in low.temps] + [e for _, es in low.outputs for e in es])
        assert not re.search(r"(?<!jax\.)numpy\.", text), (k.name, text[:300])
    x = sp.Symbol("x", real=True)
    assert JaxLikePrinter({x: "x"}).doprint(sp.Max(sp.sin(x), sp.sqrt(x))) == "jax.numpy.maximum(jax.numpy.sin(x), jax.numpy.sqrt(x))"
    assert ScrewgenNumPyPrinter({x: "x"}).doprint(sp.Max(sp.sin(x), sp.sqrt(x))) == "numpy.maximum(numpy.sin(x), numpy.sqrt(x))"


def test_the_c_function_model_holds_structure_not_c_text():
    low = lower(next(k for k in KERNELS if k.name == "se3_act"))
    m = function_model(low, "o")
    assert [(p.name, p.size, p.output) for p in m.params] == [("H", 16, False), ("p", 3, False), ("p_j", 3, True)]
    assert all(isinstance(e, sp.Basic) for _, e in m.temps)
    assert [(s.output, s.index) for s in m.stores] == [("p_j", 0), ("p_j", 1), ("p_j", 2)]
    assert all(isinstance(s.value, sp.Symbol) and str(s.value).startswith("o") for s in m.stores)


# --------------------------------------------------------------------------------------------
# the loops' digest
# --------------------------------------------------------------------------------------------

def test_the_digest_is_recomputed_from_the_c_with_the_loops_backend_function(tmp_path):
    loops_source = (GENERATED / "numpy" / "_loops.c").read_text()
    d = build.digest(GENERATED)
    assert f'sg__digest[] = "{d}";' in loops_source and sg._DIGEST == d
    tree = tmp_path / "tree"
    (tree / "c").mkdir(parents=True)
    (tree / "numpy").mkdir()
    for rel in ("c/screwgen.h", "numpy/_loops.c"):
        (tree / rel).write_bytes((GENERATED / rel).read_bytes())
    (tree / "c" / "screwgen.c").write_bytes((GENERATED / "c" / "screwgen.c").read_bytes() + b"\n")
    assert build.digest(tree) != d  # other C, another digest, though the loops source is the same


def test_generated_c_has_no_template_leftovers(chapter_files):
    for rel, data in chapter_files.items():
        if rel.endswith((".c", ".h", ".py")):
            assert b"{{" not in data and b"{%" not in data and b"-- runtime --" not in data, rel
