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


GENERATED_KINDS = {".c", ".h", ".py", ".casadi"}  # not the compiled extension built beside them


def _checked_in() -> dict[str, bytes]:
    files = {}
    for sub in MANAGED:
        for p in sorted((GENERATED / sub).iterdir()):
            if p.is_file() and not p.name.startswith(".") and p.suffix in GENERATED_KINDS:
                files[p.relative_to(GENERATED).as_posix()] = p.read_bytes()
    return files


def _decode_casadi(data: bytes) -> bytes:
    """CasADi's text serialisation writes each byte as two letters a..p, low nibble first."""
    s = data.decode("ascii")
    return bytes((ord(s[i]) - 97) | ((ord(s[i + 1]) - 97) << 4) for i in range(0, len(s) - 1, 2))


def test_checked_in_generated_tree_is_up_to_date(rendered):
    have = _checked_in()
    problems = []
    for rel in sorted(set(rendered) - set(have)):
        problems.append(f"missing from generated/: {rel}")
    for rel in sorted(set(have) - set(rendered)):
        problems.append(f"stale file in generated/ (no kernel produces it): {rel}")
    differing_casadi = []
    for rel in sorted(set(have) & set(rendered)):
        if have[rel] == rendered[rel]:
            continue
        if rel.endswith(".casadi"):
            differing_casadi.append(rel)
            continue
        diff = difflib.unified_diff(have[rel].decode().splitlines(), rendered[rel].decode().splitlines(),
                                    f"generated/{rel} (checked in)", f"generated/{rel} (regenerated)",
                                    lineterm="", n=2)
        problems.append("\n".join(list(diff)[:80]))
    if differing_casadi:
        problems.append("serialised CasADi functions differ: " + ", ".join(differing_casadi))
    assert not problems, ("generated/ is stale; run `.venv/bin/python -m screwgen.codegen`\n"
                          + "\n".join(problems))


def test_every_backend_renders_every_kernel(rendered):
    """Each backend, in turn, with what the earlier ones rendered: its files name every kernel, and
    together they are the tree that render() gives."""
    lows = [lower(k) for k in KERNELS]
    files: dict[str, bytes] = {}
    for b in BACKENDS:
        out = b.render(lows, CHAPTER_TARGET, dict(files))
        text = b"".join(out[rel] for rel in sorted(out))
        missing = [k.name for k in KERNELS  # as a word, or after a prefix_ in C
                   if not re.search(rb"(?<![A-Za-z0-9])%s(?![A-Za-z0-9])" % k.name.encode(), text)]
        assert out and not missing, f"backend {b.name} renders nothing for {missing}"
        assert not set(out) & set(files), f"backend {b.name} overwrites {set(out) & set(files)}"
        files.update(out)
    assert files == rendered


def test_every_registered_kernel_is_a_c_function_pair_and_a_numpy_function(rendered):
    header = rendered["c/screwgen.h"].decode()
    numpy_module = rendered["numpy/__init__.py"].decode()
    for k in KERNELS:
        assert re.search(rf"\bvoid sg_{k.name}\(", header), k.name
        assert re.search(rf"\bvoid sg_{k.name}_f\(", header), k.name
        assert re.search(rf"^def {k.name}\(", numpy_module, re.M), k.name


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
        text = _decode_casadi(data) if rel.endswith(".casadi") else data
        for lib, v in versions.items():
            if v.encode() in text:
                found.append(f"{rel}: {lib} version {v}")
        for what, pat in patterns.items():
            if not rel.endswith(".casadi"):  # binary payload: numbers are not text there
                for m in pat.finditer(text):
                    found.append(f"{rel}: {what} {m.group(0)!r}")
    assert not found, "\n".join(found[:20])


def test_the_date_check_would_see_a_year():
    assert YEAR.search(b"/* generated 2026 */") and YEAR.search(b"(c) 2031, x")
    assert not YEAR.search(b"_BLOCK = 2048; x = 0.2026; y = 2026.5; H[12026]")
