"""The Makefile's steps run only when their inputs changed: a second `make` runs nothing.

Run on a copy of the tree whose `.venv/bin/python` is a stand-in that records how it was called,
so the test sees which steps ran without regenerating or proving anything, and leaves the tree
under test alone.
"""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from harness import ROOT

GENERATE = "-m screwgen.codegen"
PROVE = "-m screwgen.codegen.report.claims_report --out generated/report"


@pytest.fixture
def tree(tmp_path) -> Path:
    if shutil.which("make") is None:
        pytest.fail("`make` is not installed: apt-get install make")
    ignore = shutil.ignore_patterns("__pycache__", "*.so", ".build-*")
    for d in ("derivations", "codegen", "generated"):
        shutil.copytree(ROOT / d, tmp_path / d, ignore=ignore)
    for f in ("Makefile", "pyproject.toml", "setup.py", "constraints.txt"):
        shutil.copy2(ROOT / f, tmp_path / f)
    bin_ = tmp_path / ".venv" / "bin"
    bin_.mkdir(parents=True)
    (bin_ / "python").write_text('#!/bin/sh\necho "$*" >> "$(dirname "$0")/../calls"\n')
    (bin_ / "python").chmod(0o755)
    (tmp_path / ".venv" / ".installed").touch()  # newer than pyproject.toml, setup.py, the lock
    return tmp_path


def make(tree: Path, *args: str) -> tuple[list[str], str]:
    """The stand-in's calls during one `make`, and make's output."""
    calls = tree / ".venv" / "calls"
    before = calls.read_text().splitlines() if calls.exists() else []
    out = subprocess.run(["make", "-C", str(tree), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    after = calls.read_text().splitlines() if calls.exists() else []
    return after[len(before):], out.stdout


def test_second_make_runs_nothing(tree):
    calls, _ = make(tree)
    assert calls == [GENERATE, PROVE]  # a fresh venv: both steps
    calls, out = make(tree)
    assert calls == [], calls  # no Python at all: only the digests, whatever the machine's speed
    assert "generated/ is current" in out and "claims are proven" in out


def test_a_failed_proof_run_is_not_recorded_as_proven(tree):
    """`make check` that fails (a claim failed: the report command exits 1) fails make, and the
    next `make` proves again instead of calling the claims proven."""
    stub = tree / ".venv" / "bin" / "python"
    make(tree)
    (tree / "derivations" / "claims" / "extra.py").write_text('"""more"""\n')
    ok = stub.read_text()
    stub.write_text(ok + 'case "$*" in *screwgen.codegen.report.claims_report*) exit 1;; esac\n')
    out = subprocess.run(["make", "-C", str(tree)], capture_output=True, text=True)
    assert out.returncode != 0
    stub.write_text(ok)
    assert make(tree)[0] == [PROVE]


def append(path: Path, text: str) -> None:
    with open(path, "a") as f:
        f.write(text)


def test_each_change_reruns_exactly_the_steps_that_depend_on_it(tree):
    """One sequence (each `make` costs a fraction of a second): what changed -> what ran."""
    stub = tree / ".venv" / "bin" / "python"
    codegen_file = sorted((tree / "codegen").glob("*.py"))[0]
    derivation = sorted((tree / "derivations").glob("*.py"))[0]
    make(tree)
    steps = [
        ("touch a source and pyproject.toml (older .installed: reinstalls)",
         lambda: [codegen_file.touch(), (tree / "pyproject.toml").touch(),
                  (tree / ".venv" / ".installed").touch()], []),
        ("edit generated/c by hand", lambda: append(tree / "generated" / "c" / "screwgen.h", "/* */\n"), [GENERATE]),
        ("edit the report", lambda: (tree / "generated" / "report" / "claims.md").write_text("stale\n"), [PROVE]),
        ("edit a derivation", lambda: append(derivation, "\n# an edit\n"), [GENERATE, PROVE]),
        ("edit a non-Python input (a template)",
         lambda: append(sorted((tree / "codegen").rglob("*.j2"))[0], "{# an edit #}\n"), [GENERATE, PROVE]),
        ("add a claims module", lambda: (tree / "derivations" / "claims" / "extra.py").write_text('"""more"""\n'),
         [GENERATE, PROVE]),
        ("nothing", lambda: None, []),
    ]
    for what, change, expected in steps:
        change()
        assert make(tree)[0] == expected, what
    # `make check` proves, always, and never regenerates
    assert make(tree, "check")[0] == [PROVE]
    assert make(tree, "check")[0] == [PROVE]
    # a changed lock: a new venv (the stand-in creates it too), then both steps
    append(tree / "constraints.txt", "# a comment\n")
    calls = make(tree, f"PY={stub}")[0]
    assert calls[0] == "-m venv .venv" and "-c constraints.txt -e .[test]" in calls[2]
    assert calls[3:] == [GENERATE, PROVE]
