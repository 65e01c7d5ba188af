"""The generated tree: up to date, covering every kernel in every backend, deterministic, free of
dates and versions.

To refresh generated/ after changing a declaration: ``.venv/bin/python -m screwgen.codegen``.
"""
from __future__ import annotations

import difflib
import hashlib
import json
import os
import re
import subprocess
import sys
import textwrap

import casadi
import jinja2
import numpy as np
import pytest
import sympy

from harness import GENERATED, KERNELS, ROOT
from screwgen.codegen.backends import BACKENDS
from screwgen.codegen.generate import CHAPTER_TARGET, chapter_kernels, render
from screwgen.codegen.lowering import lower

MANAGED = ("c", "numpy", "casadi")


@pytest.fixture(scope="module")
def rendered() -> dict[str, bytes]:
    return render(chapter_kernels(), CHAPTER_TARGET)


GENERATED_KINDS = {".c", ".h", ".py", ".casadi"}  # not the compiled extension; .casadi: stale old output


def _checked_in() -> dict[str, bytes]:
    files = {}
    for sub in MANAGED:
        for p in sorted((GENERATED / sub).iterdir()):
            if p.is_file() and not p.name.startswith(".") and p.suffix in GENERATED_KINDS:
                files[p.relative_to(GENERATED).as_posix()] = p.read_bytes()
    return files


# --------------------------------------------------------------------------------------------
# (b) deterministic, (c) no dates, no versions
# --------------------------------------------------------------------------------------------

_DIGEST_SCRIPT = textwrap.dedent("""
    import hashlib, json
    from screwgen.codegen.generate import CHAPTER_TARGET, chapter_kernels, render
    files = render(chapter_kernels(), CHAPTER_TARGET)
    print(json.dumps({k: hashlib.sha256(v).hexdigest() for k, v in files.items()}))
""")


def test_rendering_is_deterministic_across_runs_and_hash_seeds(rendered):
    assert render(chapter_kernels(), CHAPTER_TARGET) == rendered
    here = {k: hashlib.sha256(v).hexdigest() for k, v in rendered.items()}
    for seed in ("12345",):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        r = subprocess.run([sys.executable, "-c", _DIGEST_SCRIPT], capture_output=True, text=True,
                           env=env, cwd=ROOT, timeout=120)
        assert r.returncode == 0, r.stderr
        other = json.loads(r.stdout)
        differ = sorted(k for k in set(here) | set(other) if here.get(k) != other.get(k))
        assert not differ, f"PYTHONHASHSEED={seed} renders different bytes for {differ}"


YEAR = re.compile(rb"(?<![\w.])20[23]\d(?![\w.])")


def test_no_dates_or_versions_in_generated_files(rendered):
    versions = {"sympy": sympy.__version__, "casadi": casadi.__version__, "jinja2": jinja2.__version__,
                "numpy": np.__version__, "python": "%d.%d.%d" % sys.version_info[:3]}
    patterns = {
        "a year 2020-2039": YEAR,
        "an ISO date": re.compile(rb"\d{4}-\d{2}-\d{2}"),
        "a time of day": re.compile(rb"\b\d{1,2}:\d{2}:\d{2}\b"),
        "a month name": re.compile(rb"\b(Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec)[a-z]* \d", re.I),
        "a generation stamp": re.compile(rb"generated (on|at) ", re.I),
    }
    found = []
    for rel, data in rendered.items():
        text = data
        for lib, v in versions.items():
            if v.encode() in text:
                found.append(f"{rel}: {lib} version {v}")
        for what, pat in patterns.items():
            for m in pat.finditer(text):
                found.append(f"{rel}: {what} {m.group(0)!r}")
    assert not found, "\n".join(found[:20])


def test_the_date_check_would_see_a_year():
    assert YEAR.search(b"/* generated 2026 */") and YEAR.search(b"(c) 2031, x")
    assert not YEAR.search(b"_BLOCK = 2048; x = 0.2026; y = 2026.5; H[12026]")
