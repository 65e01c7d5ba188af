"""Names and texts: kernel argument names are the conventions' names, the docstrings and comments of
codegen/, derivations/ (claims included) and bench/ carry reasons, not history or tracker
references, and test messages name no machine's paths."""
from __future__ import annotations

import ast
import io
import re
import tokenize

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


# Performance history (measured numbers, "N operations become M", speed ratios), history ("X used
# to Y"; not "is used to") and tracker references; the numbers belong in BENCHMARKS.md, the history
# in the commit log.
HISTORY = re.compile(r"\b\d+(\.\d+)?\s*(ns|µs|us|ms)\b(?!\w)|\b\d+(\.\d+)?\s*[x×]\s*(faster|slower|the speed|its time)"
                     r"|\b\d+ operations become\b|\bgave \d+\b|\bissues? \d+|(?<![\w&])#\d+\b|\bthe issue'?s?\b"
                     r"|(?<!\bis )(?<!\bare )(?<!\bbe )(?<!\bbeing )(?<!\bwas )(?<!\bwere )\bused to\b")
#: the package's code, the math and its claims, and the benchmarks: their docstrings and comments
DOC_FILES = sorted(p for folder in ("codegen", "derivations", "bench") for p in (ROOT / folder).rglob("*.py")
                   if "__pycache__" not in p.parts)


def texts(path):
    """(where, text) of every docstring and comment of the file at ``path``."""
    source = path.read_text(encoding="utf-8")
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node)
            if doc:
                yield getattr(node, "name", path.stem), doc
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.COMMENT:
            yield f"line {tok.start[0]}", tok.string


@pytest.mark.parametrize("path", DOC_FILES, ids=[str(p.relative_to(ROOT)) for p in DOC_FILES])
def test_no_history_in_docstrings_or_comments(path):
    found = [f"{where}: {m.group(0)!r}" for where, text in texts(path) for m in HISTORY.finditer(text)]
    assert not found, f"{path.relative_to(ROOT)}: {found}"


def test_the_history_pattern_finds_history():
    for text in ("84 operations become 69", "went from 0.7× to 1.2× the speed", "takes 3.6 us",
                 "see issue 8", "fixed in #12", "ṗ − (ṘRᵀ)p gave 78", "the issue's targets",
                 "the build used to want one c/*.c"):
        assert HISTORY.search(text), text
    for text in ("eq. 4.8", "a/2 − b/2 (three operations)", "θ² = 10⁻⁸", "x*x", "the matrix is used to change frames",
                 "symbols are used to name entries"):
        assert not HISTORY.search(text), text


def test_comments_are_read_too(tmp_path):
    path = tmp_path / "m.py"
    path.write_text('"""A module."""\nx = 1  # 3 ms before the fix\n\n\ndef f():\n    """f."""\n    # see #7\n')
    assert [(where, m.group(0)) for where, text in texts(path) for m in HISTORY.finditer(text)] == [
        ("line 2", "3 ms"), ("line 7", "#7")]


ABSOLUTE = re.compile(r"(?<![\w.~])/(work|home|tmp|root|Users|mnt|opt|srv)/")


def test_no_machine_paths_in_tests():
    found = []
    for path in sorted((ROOT / "tests").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and ABSOLUTE.search(node.value):
                found.append(f"{path.name}:{node.lineno}: {node.value!r}")
    found = [f for f in found if not f.startswith("test_hygiene.py:")]
    assert not found, found
