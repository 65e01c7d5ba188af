"""The backend interface: a backend written from outside codegen/ renders, registers and reserves
names; added to the lists a real backend is on, it is generated, packaged, installed and tested by
the generic tests; a backend reads the files of the backends it requires and no others;
documentation facts are written once and worded per backend; the NumPy printer prints its own
module's name; the loops' digest is recomputed from the C, not parsed out of it."""
from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import screwgen.codegen.backends as backends
import screwgen.numpy as sg
from harness import GENERATED, KERNELS, ROOT, assert_outputs_close
from screwgen.codegen import Vec3, kernel
from screwgen.codegen.backends import BACKENDS, Backend, kernel_doc
from screwgen.codegen.backends.c import doc_lines as c_doc_lines
from screwgen.codegen.backends.c.model import function_model
from screwgen.codegen.backends.c.printer import ascii_text
from screwgen.codegen.backends.numpy import build
from screwgen.codegen.backends.numpy.loops import NumPyLoopsBackend
from screwgen.codegen.backends.numpy.printer import ScrewgenNumPyPrinter
from screwgen.codegen.lowering import lower
from screwgen.codegen.output.generate import CHAPTER_TARGET, Target, chapter_kernels, render
from screwgen.codegen.support.samples import samples, stack

# A backend as a user would write one, in the three files of a backend's folder (codegen/backends/
# README.md): each kernel a NumPy function of its lowered expressions over whole arrays; with its
# printer's module "jax.numpy" it is a JAX backend. It imports screwgen's interface by absolute
# names, so it works from outside the package too.
TOY_FILES = {
    "__init__.py": '''"""The toy backend: ``toy/__init__.py``, each kernel a NumPy function of its lowered
expressions over whole arrays (no compiled path, no shape checks)."""
from __future__ import annotations

from pathlib import Path

from screwgen.codegen.backends import Backend
from screwgen.codegen.backends.base import environment
from screwgen.codegen.backends.docs import kernel_doc
from screwgen.codegen.backends.python_text import PYTHON_GROUPS, docstring_text, py_function

from .printer import ToyPrinter

_HERE = Path(__file__).parent


class ToyBackend(Backend):
    name = "toy"
    reserved_groups = PYTHON_GROUPS + (("the toy's own", frozenset({"banana", "numpy"})),)
    reserved_prefixes = ("sg_",)  # the lowering's temporaries, the module's locals

    def render(self, lowered, target, files):
        functions = [py_function(low, ToyPrinter, tuple(kernel_doc(low).facts())) for low in lowered]
        text = environment(_HERE).get_template("module.py.j2").render(
            banner=docstring_text(target.banner), functions=functions)
        return {"toy/__init__.py": text.encode()}
''',
    "printer.py": '''"""The toy's printer: NumPy's, printing its own module's name (a JAX printer's is "jax.numpy")."""
from screwgen.codegen.backends.numpy.printer import ScrewgenNumPyPrinter


class ToyPrinter(ScrewgenNumPyPrinter):
    _module = "numpy"
''',
    "templates/module.py.j2": '''"""{{ banner }}

Toy kernels: NumPy functions of the lowered expressions over whole arrays, broadcasting over
leading axes.
"""
import numpy

__all__ = [{% for fn in functions %}"{{ fn.name }}"{{ ", " if not loop.last }}{% endfor %}]
{% for fn in functions %}


def {{ fn.name }}({% for name, shape, size in fn.inputs %}{{ name }}{{ ", " if not loop.last }}{% endfor %}):
    """{{ fn.summary }}
{% for line in fn.doc %}

    {{ line }}{% endfor %}
    """
{% for name, shape, size in fn.inputs %}
    {{ name }} = numpy.asarray({{ name }}, dtype=float)
    {{ name }} = {{ name }}.reshape({{ name }}.shape[:{{ name }}.ndim - {{ shape | length }}] + ({{ size }},))
{% endfor %}
    sg_batch = numpy.broadcast_shapes({% for name, shape, size in fn.inputs %}{{ name }}.shape[:-1], {% endfor %})
{% for local, arg, idx in fn.loads %}
    {{ local }} = {{ arg }}[..., {{ idx }}]
{% endfor %}
    with numpy.errstate(all="ignore"):  # both sides of a branch are evaluated
{% for name, expr in fn.temps %}
        {{ name }} = {{ expr }}
{% endfor %}
{% for name, shape, size in fn.outputs %}
        sg_out_{{ name }} = numpy.stack([{% for out, idx, expr in fn.stores if out == name %}numpy.broadcast_to({{ expr }}, sg_batch), {% endfor %}], axis=-1).reshape(sg_batch + {{ shape }})
{% endfor %}
    return {% for name, shape, size in fn.outputs %}sg_out_{{ name }}{{ ", " if not loop.last }}{% endfor %}

{% endfor %}
''',
}

# What adding the toy to screwgen takes besides its folder: one line in each list a backend is on,
# file -> [(the text after which, the text added)]; an extra (its runtime dependency), had it one,
# in pyproject.toml's optional dependencies and constraints.txt.
TOY_EDITS = {
    "codegen/backends/__init__.py": [
        ("from .numpy.loops import NumPyLoopsBackend\n", "from .toy import ToyBackend\n"),
        ("NumPyBackend(), CasadiBackend()", ", ToyBackend()"),
    ],
    "setup.py": [('         "screwgen.conventions": "conventions",\n', '         "screwgen.toy": "generated/toy",\n')],
    "tests/harness.py": [('    "casadi": (Way("CasADi", False, call_casadi),),\n',
                          '    "toy": (Way("toy", False, module_caller("screwgen.toy")),),\n')],
}


def write_toy(folder: Path) -> Path:
    for rel, text in TOY_FILES.items():
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text(text)
    return folder


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    """The toy backend imported from a folder outside screwgen, as a package of its own."""
    d = write_toy(tmp_path_factory.mktemp("outside") / "toy_backend")
    spec = importlib.util.spec_from_file_location("toy_backend", d / "__init__.py",
                                                  submodule_search_locations=[str(d)])
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    yield mod.ToyBackend()
    del sys.modules[spec.name]


@pytest.fixture(scope="module")
def chapter_files():
    return render(chapter_kernels(), CHAPTER_TARGET)


def _load(source: bytes, name: str):
    mod = type(sys)(name)
    exec(compile(source, name, "exec"), vars(mod))
    return mod


def test_a_backend_from_outside_codegen_renders_every_chapter_kernel(toy, chapter_files):
    files = render(chapter_kernels(), CHAPTER_TARGET, backends=BACKENDS + (toy,))
    assert {rel: v for rel, v in files.items() if not rel.startswith("toy/")} == chapter_files
    assert files["toy/__init__.py"].startswith(f'"""{CHAPTER_TARGET.banner}'.encode())
    mod = _load(files["toy/__init__.py"], "toy_module")
    for k in KERNELS:
        batch = stack(samples(k, "random", n=3, seed=7))
        assert_outputs_close(k, getattr(mod, k.name)(*batch), getattr(sg, k.name)(*batch), rtol=1e-13,
                             what="toy backend")
        one = [x[0] for x in batch]
        assert_outputs_close(k, getattr(mod, k.name)(*one), getattr(sg, k.name)(*one), rtol=1e-13,
                             what="toy backend, one sample")


def test_a_registered_backend_renders_by_default_and_its_names_are_checked_when_rendering(toy, monkeypatch):
    monkeypatch.setattr(backends, "BACKENDS", BACKENDS)  # restored after the test
    backends.register(toy)
    with pytest.raises(ValueError, match="already registered"):
        backends.register(toy)
    small = [k for k in KERNELS if k.name == "se3_act"]
    assert "toy/__init__.py" in render(small, CHAPTER_TARGET)

    @kernel(outputs=("y",))
    def peel(banana: Vec3) -> Vec3:  # declared: the registry checks that names are identifiers
        return banana
    with pytest.raises(ValueError, match=r"argument 'banana' is reserved in generated code \(toy: the toy's own\)"):
        render([peel], Target("peels", "pl", "the tests"))


def test_a_name_a_backend_reserves_is_refused_when_rendering_with_it(toy):
    @kernel(outputs=("banana",))
    def peel(p: Vec3) -> Vec3:
        return p
    target = Target("peels", "pl", "the tests")
    render([peel], target)  # the built-in backends do not mind
    with pytest.raises(ValueError, match=r"output 'banana' is reserved in generated code \(toy: the toy's own\)"):
        render([peel], target, backends=BACKENDS + (toy,))


# --------------------------------------------------------------------------------------------
# a backend reads the files of the backends it requires, and no others
# --------------------------------------------------------------------------------------------

class Reader(Backend):
    """Renders the names of the files it is given (which it cannot change)."""

    def __init__(self, name, requires=()):
        self.name, self.requires = name, tuple(requires)

    def render(self, lowered, target, files):
        with pytest.raises(TypeError):
            files["x"] = b""
        return {f"{self.name}.txt": "\n".join(sorted(files)).encode()}


def test_a_backend_is_given_the_files_of_the_backends_it_requires_and_no_others():
    small = [k for k in KERNELS if k.name == "se3_act"]
    files = render(small, CHAPTER_TARGET, backends=BACKENDS + (Reader("none"), Reader("c_only", ["c"]),
                                                               Reader("two", ["casadi", "none"])))
    assert files["none.txt"] == b""
    assert files["c_only.txt"] == b"c/screwgen.c\nc/screwgen.h\nc/screwgen_inline.h"
    assert files["two.txt"] == b"casadi/__init__.py\nnone.txt"
    assert {b.name: b.requires for b in BACKENDS} == {"c": (), "numpy loops": ("c",), "numpy": ("c",), "casadi": ()}


def test_a_backend_without_what_it_requires_is_a_clear_error(monkeypatch):
    small = [k for k in KERNELS if k.name == "se3_act"]
    with pytest.raises(ValueError, match=r"backend 'numpy loops' requires backend 'c' rendered before it "
                                         r"\(rendering 'numpy loops'\): add 'c' ahead of 'numpy loops'"):
        render(small, CHAPTER_TARGET, backends=[NumPyLoopsBackend()])
    c = [b for b in BACKENDS if b.name == "c"]
    with pytest.raises(ValueError, match="requires backend 'c' rendered before it"):
        render(small, CHAPTER_TARGET, backends=[NumPyLoopsBackend(), *c])  # after it is too late
    assert set(render(small, CHAPTER_TARGET, backends=[*c, NumPyLoopsBackend()])) == {
        "c/screwgen.h", "c/screwgen.c", "c/screwgen_inline.h", "numpy/_loops.c"}
    monkeypatch.setattr(backends, "BACKENDS", BACKENDS)
    with pytest.raises(ValueError, match=r"backend 'late' requires 'nobody', which no registered backend is"):
        backends.register(Reader("late", ["nobody"]))


# --------------------------------------------------------------------------------------------
# generated, packaged, installed and tested through the lists a real backend is on
# --------------------------------------------------------------------------------------------

def _run(cmd, cwd, env=None) -> str:
    r = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True,
                       env={**os.environ, **(env or {})})
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r.stdout


def _install(src: Path, site: Path, tmp: Path) -> Path:
    """Build the wheel of ``src`` (CC=false: without the optional compiled loops, which keeps this
    fast) and install it into ``site`` as pip installs screwgen; returns the wheel."""
    dist = tmp / f"dist-{site.name}"
    _run([sys.executable, "-m", "build", "--no-isolation", "--wheel", "--outdir", dist, src], tmp, {"CC": "false"})
    (wheel,) = dist.glob("*.whl")
    _run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-compile", "--target", site, wheel], tmp)
    return wheel


def _changes(src: Path) -> tuple[list[str], dict[str, int]]:
    """Files of ``src`` new against this tree, and the changed ones with the number of lines they
    gained (not generated/, which `make` writes, nor what a build leaves)."""
    new, changed = [], {}
    for p in sorted(src.rglob("*")):
        rel = p.relative_to(src).as_posix()
        if not p.is_file() or rel.startswith(("generated/", "build/")) or "__pycache__" in rel or ".egg-info/" in rel:
            continue
        mine = ROOT / rel
        if not mine.is_file():
            new.append(rel)
        elif mine.read_bytes() != p.read_bytes():
            changed[rel] = len(p.read_text().splitlines()) - len(mine.read_text().splitlines())
    return new, changed


def test_a_backend_added_like_a_real_one_is_generated_packaged_installed_and_tested(tmp_path):
    """The toy added to a copy of this tree as a built-in backend is, in the README's order: its
    three files in codegen/backends/toy/ and its line in BACKENDS; `python -m screwgen.codegen`
    (what `make` runs) writes generated/toy/; a line in setup.py ships it as screwgen.toy beside
    the toy's templates, and a line in the tests' callers has the generic cross-backend tests, run
    from the installed wheel, select it by name and pass."""
    from test_packaging import copy_tree

    src = copy_tree(tmp_path / "src")
    write_toy(src / "codegen" / "backends" / "toy")

    def edit(rel):
        text = (src / rel).read_text()
        for after, added in TOY_EDITS[rel]:
            assert text.count(after) == 1, f"{rel}: the text the toy's edit follows has moved: {after!r}"
            text = text.replace(after, after + added)
        (src / rel).write_text(text)

    edit("codegen/backends/__init__.py")
    site = tmp_path / "site"
    _install(src, site, tmp_path)
    said = _run([sys.executable, "-m", "screwgen.codegen", "--no-build"], src, {"PYTHONPATH": site})
    assert "added 1 (toy/__init__.py)" in said, said
    edit("setup.py")  # generated/toy exists now: setup.py maps it to screwgen.toy
    edit("tests/harness.py")
    new, changed = _changes(src)
    assert new == sorted(f"codegen/backends/toy/{rel}" for rel in TOY_FILES), new
    assert changed == {"codegen/backends/__init__.py": 1, "setup.py": 1, "tests/harness.py": 1}, changed
    site2 = tmp_path / "site2"
    wheel = _install(src, site2, tmp_path)
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
    assert {"screwgen/toy/__init__.py", "screwgen/codegen/backends/toy/__init__.py",
            "screwgen/codegen/backends/toy/printer.py",
            "screwgen/codegen/backends/toy/templates/module.py.j2"} <= names, sorted(names)
    assert (site2 / "screwgen" / "toy" / "__init__.py").read_bytes() == \
        (src / "generated" / "toy" / "__init__.py").read_bytes()

    # the cross-backend tests' toy cases of four kernels (se3_act, se3_act_jacobians, so3_exp,
    # screw_axis: plain, guarded, several outputs) on the random samples: against SymPy, NaN in,
    # fixed entries (4 + 4 + 2); the rest is the same loop over CALLERS, and every kernel of the
    # toy is compared with NumPy above
    out = _run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/test_backends.py", "-k",
                "toy and (se3_act or so3_exp or screw_axis) and (random or nan or fixed)"], src, {"PYTHONPATH": site2})
    assert re.search(r"\b10 passed, \d+ deselected in", out), out[-2000:]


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
