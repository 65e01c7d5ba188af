"""bench/regen.py times what `make` regenerates: every chapter kernel rendered to the files that
generated/ holds, in a fresh interpreter (the bench's times are in BENCHMARKS.md, not checked)."""
from __future__ import annotations

import sys
from pathlib import Path

from harness import GENERATED, KERNELS

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import regen  # noqa: E402


def test_a_run_renders_every_chapter_kernel_into_generated_files_in_a_fresh_interpreter():
    r = regen.measure(runs=1)
    assert r["kernels"] == len(KERNELS)
    assert r["files"] and all((GENERATED / f).is_file() for f in r["files"]), r["files"]
    assert {"c/screwgen.c", "c/screwgen.h", "numpy/__init__.py", "casadi/__init__.py"} <= set(r["files"])
    row = regen.markdown(r).splitlines()[-1]
    assert row.startswith(f"| {len(KERNELS)} | {len(r['files'])} | ")
