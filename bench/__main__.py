"""``python -m bench``: run every benchmark section, print the markdown and write BENCHMARKS.md.

    python -m bench                 # everything (a few minutes at most)
    python -m bench --out FILE      # write elsewhere
    python -m bench --skip numpy    # skip a section (repeatable); the names are in bench/sections.py
    python -m bench --only claims   # run only this section (repeatable); prints it, writes no file
                                    # unless --out is given (BENCHMARKS.md keeps every section)
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import c_kernels, explog, numpy_batch, report
from .context import ROOT, Context
from .sections import SECTIONS, log, render


def header(ctx: Context, seconds: float) -> str:
    """How and where the numbers were measured."""
    m = report.machine()
    lines = [
        "# screwgen benchmarks",
        "",
        "Machine-dependent: written by `make bench` (`python -m bench`), committed by hand; not part of generated/.",
        "",
        f"- Machine: {m['cpu']}, `nproc` = {m['nproc']}, {m['os']} (shared and noisy: trust medians, ratios and "
        "callgrind counts over absolute ns)",
        f"- Compiler: `{m['cc']}`, flags `{' '.join(c_kernels.CFLAGS)}` for every translation unit (screwgen.c, "
        "CasADi's generated C, the driver); separate objects, no LTO, linked into one executable (the exp and log "
        f"section has its own flags, `{' '.join(explog.CFLAGS)}`, for every translation unit, Pinocchio's C++ included)",
        f"- Python {m['python']}, NumPy {m['numpy']}, SymPy {m['sympy']}, CasADi {m['casadi']}",
        f"- C timing: `clock_gettime(CLOCK_MONOTONIC)`, {c_kernels.POOL} random valid input sets per kernel (SE3 "
        f"arguments are real rigid transforms), compiler barrier after every call, median of {c_kernels.RUNS} runs",
        f"- NumPy: N = {numpy_batch.N:,}, median of {numpy_batch.RUNS} interleaved runs",
        f"- Kernels: {len(ctx.kernels)} (every kernel of `chapter_kernels()`); whole benchmark took {seconds:.0f} s",
    ]
    if ctx.stale:
        lines.append(f"- Note: generated/ is not up to date with the kernel declarations ({', '.join(ctx.stale)} "
                     "differ); the benchmark used freshly rendered code. Run `make generate`.")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench", description=__doc__.splitlines()[0])
    names = [s.name for s in SECTIONS]
    ap.add_argument("--out", default=None, help="the file to write (default BENCHMARKS.md; none with --only)")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--skip", action="append", default=[], choices=names, help="leave a section out")
    group.add_argument("--only", action="append", default=[], choices=names, help="run only this section")
    args = ap.parse_args(argv)
    out = args.out if args.out is not None or args.only else str(ROOT / "BENCHMARKS.md")
    t0 = time.perf_counter()
    with Context() as ctx:
        chosen = [s for s in SECTIONS if (s.name in args.only if args.only else s.name not in args.skip)]
        body = [render(s, ctx) for s in chosen]
        text = header(ctx, time.perf_counter() - t0) + "\n\n" + "\n".join(body)
    print(text)
    if out is not None:
        Path(out).write_text(text)
        log(f"wrote {out} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
