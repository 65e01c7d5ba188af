"""``python -m bench``: run every benchmark section, print the markdown and write BENCHMARKS.md.

    python -m bench                 # everything (a few minutes at most)
    python -m bench --out FILE      # write elsewhere
    python -m bench --skip numpy    # skip a section (repeatable); the names are in bench/sections.py
    python -m bench --only claims   # run only this section (repeatable); prints it, writes no file
                                    # unless --out is given (BENCHMARKS.md keeps every section)
    python -m bench --only dynamics --update
                                    # replace that section in BENCHMARKS.md (or --out), keep the rest;
                                    # the section says the commit it was measured at
"""
from __future__ import annotations

import argparse
import re
import subprocess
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
        f"- C timing: `clock_gettime(CLOCK_THREAD_CPUTIME_ID)` (the driver thread's CPU time), {c_kernels.POOL} random "
        "valid input sets per kernel (SE3 arguments are real rigid transforms), compiler barrier after every call, "
        f"the median of {c_kernels.RUNS} rounds, each one run of ≈{c_kernels.RUN_NS / 1e3:.0f} µs of every variant "
        "of every kernel (bench/c_kernels.py)",
        f"- NumPy: N = {numpy_batch.N:,}, median of {numpy_batch.RUNS} interleaved runs",
        f"- Kernels: {len(ctx.kernels)} (every kernel of `chapter_kernels()`); whole benchmark took {seconds:.0f} s",
    ]
    if ctx.stale:
        lines.append(f"- Note: generated/ is not up to date with the kernel declarations ({', '.join(ctx.stale)} "
                     "differ); the benchmark used freshly rendered code. Run `make generate`.")
    return "\n".join(lines)


def commit() -> str:
    """The checkout's commit, and whether its tree differs from it (what a section was measured at)."""
    def git(*args):
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    sha = git("rev-parse", "--short", "HEAD")
    if not sha:
        return "a tree outside git"
    return sha + (" plus uncommitted changes" if git("status", "--porcelain", "--untracked-files=no") else "")


def splice(text: str, blocks: dict[str, str], at: str) -> str:
    """``text`` (a BENCHMARKS.md) with the sections named in ``blocks`` (name -> rendered ``## title``
    block) put in place of their old ones, each saying it was measured at ``at``. A section is found by
    its title; one whose title changed is the single unknown block between its neighbours in
    SECTIONS' order, and a new one goes where that order puts it."""
    parts = re.split(r"(?m)^(?=## )", text)
    head, found = parts[0], parts[1:]
    title_of = {s.name: s.title for s in SECTIONS}
    titles = set(title_of.values())
    order = [s.name for s in SECTIONS]

    def heading(block: str) -> str:
        return block.split("\n", 1)[0][3:]

    for name, block in blocks.items():
        title, body = block.split("\n", 1)
        new = f"{title}\n\n_Measured at commit {at}, apart from the rest of this file._\n{body.rstrip()}\n\n"
        before = {title_of[n] for n in order[:order.index(name)]}
        after = {title_of[n] for n in order[order.index(name) + 1:]}
        same = [i for i, b in enumerate(found) if heading(b) == title_of[name]]
        if same:
            found[same[0]] = new
            continue
        lo = max((i + 1 for i, b in enumerate(found) if heading(b) in before), default=0)
        hi = min((i for i, b in enumerate(found) if heading(b) in after), default=len(found))
        unknown = [i for i in range(lo, hi) if heading(found[i]) not in titles]
        if len(unknown) == 1:
            found[unknown[0]] = new
        else:
            found.insert(hi, new)
    return head + "".join(found)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench", description=__doc__.splitlines()[0])
    names = [s.name for s in SECTIONS]
    ap.add_argument("--out", default=None, help="the file to write (default BENCHMARKS.md; none with --only)")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--skip", action="append", default=[], choices=names, help="leave a section out")
    group.add_argument("--only", action="append", default=[], choices=names, help="run only this section")
    ap.add_argument("--update", action="store_true",
                    help="with --only: replace those sections in BENCHMARKS.md (or --out) and keep the others")
    args = ap.parse_args(argv)
    if args.update and not args.only:
        ap.error("--update needs --only: it replaces the sections run, in a file that keeps the others")
    default = str(ROOT / "BENCHMARKS.md")
    out = args.out if args.out is not None or (args.only and not args.update) else default
    if args.update and not Path(out).is_file():
        ap.error(f"--update: {out} does not exist (a whole `python -m bench` writes it)")
    t0 = time.perf_counter()
    with Context() as ctx:
        chosen = [s for s in SECTIONS if (s.name in args.only if args.only else s.name not in args.skip)]
        body = [render(s, ctx) for s in chosen]
        text = header(ctx, time.perf_counter() - t0) + "\n\n" + "\n".join(body)
    print(text)
    if args.update:
        path = Path(out)
        path.write_text(splice(path.read_text(), {s.name: b for s, b in zip(chosen, body)}, commit()))
    elif out is not None:
        Path(out).write_text(text)
        log(f"wrote {out} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
