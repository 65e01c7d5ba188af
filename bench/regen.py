"""Time to regenerate every kernel: ``render(chapter_kernels(), CHAPTER_TARGET)`` in memory, in a
fresh interpreter each time (so no cache helps), median of RUNS. Reported: the whole subprocess
(interpreter start, imports, derivation, CSE, all three emitters) and the part after imports.
"""
from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time

RUNS = 3
TARGET_S = 10.0

_SCRIPT = r"""
import json, time
t0 = time.perf_counter()
from screwgen.codegen.generate import render, chapter_kernels, CHAPTER_TARGET
import casadi, sympy
t1 = time.perf_counter()
ks = chapter_kernels()
files = render(ks, CHAPTER_TARGET)
t2 = time.perf_counter()
print(json.dumps({"imports": t1 - t0, "render": t2 - t1, "kernels": len(ks), "files": len(files)}))
"""


def measure(runs: int = RUNS) -> dict:
    walls, renders, imports = [], [], []
    info = {}
    for _ in range(runs):
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-c", _SCRIPT], capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - t0)
        info = json.loads(p.stdout.strip().splitlines()[-1])
        renders.append(info["render"])
        imports.append(info["imports"])
    wall = statistics.median(walls)
    return {"wall": wall, "render": statistics.median(renders), "imports": statistics.median(imports),
            "kernels": info["kernels"], "files": info["files"], "target": TARGET_S, "pass": wall <= TARGET_S}


def section(ctx) -> str:
    return (f"`render(chapter_kernels(), CHAPTER_TARGET)` in memory, each in a fresh interpreter, median of "
            f"{RUNS}.\n\n" + markdown(measure()))


def markdown(r: dict) -> str:
    from .report import table
    return table(["kernels", "files", "whole subprocess (s)", "imports (s)", "derive + CSE + emit (s)", "target", ""],
                 [[r["kernels"], r["files"], f"{r['wall']:.2f}", f"{r['imports']:.2f}", f"{r['render']:.2f}",
                   f"≤ {r['target']:.0f} s", "PASS" if r["pass"] else "FAIL"]])
