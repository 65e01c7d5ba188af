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
from screwgen.codegen.lowering import lower
from screwgen.codegen.output.generate import CHAPTER_TARGET, chapter_kernels, render



@pytest.fixture(scope="module")
def rendered() -> dict[str, bytes]:
    return render(chapter_kernels(), CHAPTER_TARGET)


GENERATED_KINDS = {".c", ".h", ".py"}  # not the compiled extension built beside them


def _checked_in(folders) -> dict[str, bytes]:
    files = {}
    for sub in sorted(folders):
        for p in sorted((GENERATED / sub).iterdir()):
            if p.is_file() and not p.name.startswith(".") and p.suffix in GENERATED_KINDS:
                files[p.relative_to(GENERATED).as_posix()] = p.read_bytes()
    return files


# --------------------------------------------------------------------------------------------
# (a) current and complete
# --------------------------------------------------------------------------------------------

def test_checked_in_generated_tree_is_up_to_date(rendered):
    """generated/ holds exactly what the declarations render to, in every backend's folder."""
    have = _checked_in({rel.split("/")[0] for rel in rendered})
    problems = [f"missing from generated/: {rel}" for rel in sorted(set(rendered) - set(have))]
    problems += [f"stale file in generated/ (no kernel produces it): {rel}" for rel in sorted(set(have) - set(rendered))]
    for rel in sorted(set(have) & set(rendered)):
        if have[rel] != rendered[rel]:
            diff = difflib.unified_diff(have[rel].decode().splitlines(), rendered[rel].decode().splitlines(),
                                        f"generated/{rel} (checked in)", f"generated/{rel} (regenerated)",
                                        lineterm="", n=2)
            problems.append("\n".join(list(diff)[:80]))
    assert not problems, "generated/ is stale; run `.venv/bin/python -m screwgen.codegen`\n" + "\n".join(problems)


def test_every_backend_renders_every_kernel(rendered):
    """Each backend's files name every kernel (as a word, or after a prefix_ in C), and together
    they are the tree that render() gives."""
    lows = [lower(k) for k in KERNELS]
    files: dict[str, bytes] = {}
    by_backend: dict[str, dict[str, bytes]] = {}
    for b in BACKENDS:
        given = {rel: data for name in b.requires for rel, data in by_backend[name].items()}
        out = by_backend[b.name] = b.render(lows, CHAPTER_TARGET, given)
        text = b"".join(out[rel] for rel in sorted(out))
        missing = [k.name for k in KERNELS if not re.search(rb"(?<![A-Za-z0-9])%s(?![A-Za-z0-9])" % k.name.encode(), text)]
        assert out and not missing, f"backend {b.name} renders nothing for {missing}"
        assert not set(out) & set(files), f"backend {b.name} overwrites {set(out) & set(files)}"
        files.update(out)
    assert files == rendered


# --------------------------------------------------------------------------------------------
# (b) deterministic, (c) no dates, no versions
# --------------------------------------------------------------------------------------------

_DIGEST_SCRIPT = textwrap.dedent("""
    import hashlib, json
    from screwgen.codegen.output.generate import CHAPTER_TARGET, chapter_kernels, render
    files = render(chapter_kernels(), CHAPTER_TARGET)
    print(json.dumps({k: hashlib.sha256(v).hexdigest() for k, v in files.items()}))
""")


def test_rendering_is_deterministic_across_runs_and_hash_seeds(rendered):
    assert render(chapter_kernels(), CHAPTER_TARGET) == rendered
    here = {k: hashlib.sha256(v).hexdigest() for k, v in rendered.items()}
    for seed in ("12345",):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        r = subprocess.run([sys.executable, "-c", _DIGEST_SCRIPT], capture_output=True, text=True,
                           env=env, cwd=ROOT)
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
