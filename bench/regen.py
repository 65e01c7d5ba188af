"""Time to regenerate every kernel: ``render(chapter_kernels(), CHAPTER_TARGET)`` in memory, in a
fresh interpreter each time (so no cache helps), median of RUNS. Reported: the whole subprocess
(interpreter start, imports, derivation, CSE, all three emitters) and the part after imports.

    python -m bench.regen           # the markdown section alone
    python -m bench.regen --once    # one regeneration in this process, as JSON (what each run is)
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = 3
TARGET_S = 10.0


def once() -> dict:
    """One regeneration in this process (the child's side of :func:`measure`): seconds spent
    importing the generator, CasADi and SymPy, then rendering; the kernels and the files rendered."""
    t0 = time.perf_counter()
    import casadi  # noqa: F401  (timed with the imports: the CasADi emitter needs it)
    import sympy  # noqa: F401

    from screwgen.codegen.output.generate import CHAPTER_TARGET, chapter_kernels, render
    t1 = time.perf_counter()
    ks = chapter_kernels()
    files = render(ks, CHAPTER_TARGET)
    t2 = time.perf_counter()
    return {"imports": t1 - t0, "render": t2 - t1, "kernels": len(ks), "files": sorted(files)}


def measure(runs: int = RUNS) -> dict:
    """:func:`once` in `runs` fresh interpreters: medians, and the counts of the last."""
    walls, renders, imports = [], [], []
    info = {}
    for _ in range(runs):
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-m", "bench.regen", "--once"], cwd=ROOT,
                           capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - t0)
        info = json.loads(p.stdout.strip().splitlines()[-1])
        renders.append(info["render"])
        imports.append(info["imports"])
    wall = statistics.median(walls)
    return {"wall": wall, "render": statistics.median(renders), "imports": statistics.median(imports),
            "kernels": info["kernels"], "files": info["files"], "target": TARGET_S, "pass": wall <= TARGET_S}


def section(ctx=None) -> str:
    return (f"`render(chapter_kernels(), CHAPTER_TARGET)` in memory, each in a fresh interpreter, median of "
            f"{RUNS}.\n\n" + markdown(measure()))


def markdown(r: dict) -> str:
    from .report import table
    return table(["kernels", "files", "whole subprocess (s)", "imports (s)", "derive + CSE + emit (s)", "target", ""],
                 [[r["kernels"], len(r["files"]), f"{r['wall']:.2f}", f"{r['imports']:.2f}", f"{r['render']:.2f}",
                   f"≤ {r['target']:.0f} s", "PASS" if r["pass"] else "FAIL"]])


if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python -m bench.regen", description=__doc__.splitlines()[0])
    ap.add_argument("--once", action="store_true", help="regenerate once in this process and print JSON")
    args = ap.parse_args()
    print(json.dumps(once()) if args.once else section())
