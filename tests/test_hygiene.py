"""Names and texts: kernel argument names are the conventions' names, docstrings carry reasons
and not performance history or tracker references, and test messages name no machine's paths."""
from __future__ import annotations

import ast
import re

import pytest

from harness import KERNELS, ROOT

from screwgen.derivations import conventions


def test_every_argument_name_is_a_convention():
    unknown = sorted({f"{a.name} ({k.name})" for k in KERNELS for a in k.inputs + k.outputs
                      if a.name not in conventions.ARGUMENT_NAMES})
    assert not unknown, f"kernel argument names missing from conventions.ARGUMENT_NAMES: {unknown}"


def test_every_convention_is_used():
    used = {a.name for k in KERNELS for a in k.inputs + k.outputs}
    assert not set(conventions.ARGUMENT_NAMES) - used, set(conventions.ARGUMENT_NAMES) - used


# Performance history (measured numbers, "N operations become M", speed ratios) and tracker
# references; the numbers belong in BENCHMARKS.md.
HISTORY = re.compile(r"\b\d+(\.\d+)?\s*(ns|µs|us|ms)\b(?!\w)|\b\d+(\.\d+)?\s*[x×]\s*(faster|slower|the speed|its time)"
                     r"|\b\d+ operations become\b|\bgave \d+\b|\bissues? \d+|(?<![\w&])#\d+\b")
DOC_FILES = sorted((ROOT / "codegen").rglob("*.py")) + [
    ROOT / "derivations" / f"{m}.py" for m in ("so3", "se3", "twist", "wrench", "conventions", "parameterisations")]


def docstrings(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node)
            if doc:
                yield getattr(node, "name", path.stem), doc


@pytest.mark.parametrize("path", DOC_FILES, ids=[str(p.relative_to(ROOT)) for p in DOC_FILES])
def test_no_performance_history_in_docstrings(path):
    found = [f"{name}: {m.group(0)!r}" for name, doc in docstrings(path) for m in HISTORY.finditer(doc)]
    assert not found, f"{path.relative_to(ROOT)}: {found}"


def test_the_history_pattern_finds_history():
    for text in ("84 operations become 69", "went from 0.7× to 1.2× the speed", "takes 3.6 us",
                 "see issue 8", "fixed in #12", "ṗ − (ṘRᵀ)p gave 78"):
        assert HISTORY.search(text), text
    for text in ("eq. 4.8", "a/2 − b/2 (three operations)", "θ² = 10⁻⁸", "x*x"):
        assert not HISTORY.search(text), text


ABSOLUTE = re.compile(r"(?<![\w.~])/(work|home|tmp|root|Users|mnt|opt|srv)/")


def test_no_machine_paths_in_tests():
    found = []
    for path in sorted((ROOT / "tests").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and ABSOLUTE.search(node.value):
                found.append(f"{path.name}:{node.lineno}: {node.value!r}")
    found = [f for f in found if not f.startswith("test_hygiene.py:")]
    assert not found, found
