"""``python -m bench``: run every benchmark, print the markdown and write BENCHMARKS.md.

    python -m bench                 # everything (a few minutes at most)
    python -m bench --out FILE      # write elsewhere
    python -m bench --skip numpy    # skip sections: ops, forms, c, callgrind, peers, numpy, memory, pinocchio, regen, accuracy

If a module ``bench.accuracy`` exists and has ``main()`` or ``report()`` returning markdown, its
section is appended (it is looked for at run time, so it can be added independently).
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _log(msg: str) -> None:
    print(f"[bench] {msg}", file=sys.stderr, flush=True)


def _section(title: str, fn) -> str:
    """Run one section; a failure is reported in its place instead of losing the others."""
    t0 = time.perf_counter()
    _log(f"{title} ...")
    try:
        body = fn()
    except Exception:  # noqa: BLE001 - a benchmark failure is a result to report
        body = "**This section failed:**\n\n```\n" + traceback.format_exc()[-3000:] + "```"
    _log(f"{title}: {time.perf_counter() - t0:.1f} s")
    return f"## {title}\n\n{body}\n"


def accuracy_section() -> str | None:
    if importlib.util.find_spec("bench.accuracy") is None:
        return None
    mod = importlib.import_module("bench.accuracy")
    fn = getattr(mod, "main", None) or getattr(mod, "report", None)
    if fn is None:
        return None
    out = fn()
    return out if isinstance(out, str) else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "BENCHMARKS.md"))
    ap.add_argument("--skip", action="append", default=[],
                    choices=["ops", "forms", "c", "callgrind", "peers", "numpy", "memory", "pinocchio", "regen", "accuracy"])
    args = ap.parse_args(argv)
    t_start = time.perf_counter()

    from screwgen.codegen import casadi_backend
    from screwgen.codegen.generate import CHAPTER_TARGET, chapter_kernels, render
    from screwgen.codegen.lowering import lower

    from . import c_kernels, numpy_batch, op_counts, peers, pinocchio_ref, regen, report

    kernels = chapter_kernels()
    lows = [lower(k) for k in kernels]
    files = render(kernels, CHAPTER_TARGET, lows)
    # The same Functions as screwgen.casadi.<k> (the .casadi files are these, serialised), built
    # from this run's kernels so a kernel not yet regenerated into generated/ is still covered.
    funcs = {low.kernel.name: casadi_backend.casadi_function(low) for low in lows}
    stale = sorted(rel for rel, data in files.items()
                   if not (ROOT / "generated" / rel).is_file() or (ROOT / "generated" / rel).read_bytes() != data)
    m = report.machine()

    sections: list[str] = []
    if "ops" not in args.skip:
        sections.append(_section("Operation counts after CSE", lambda: (
            "Ours is `lower(k).op_count` (+ − × ÷, calls, comparisons, as printed in the C comments). "
            "CasADi's is the number of arithmetic instructions in the algorithm of the same SX "
            "`casadi.Function` (all instructions except input, output and constant loads); "
            "`n_instructions()` counts those too and is shown for completeness.\n\n"
            + op_counts.markdown(op_counts.measure(lows, funcs)))))

    if "forms" not in args.skip:
        from . import forms
        sections.append(_section("Forms", forms.section))

    build = None
    if not ({"c", "callgrind"} <= set(args.skip)):
        tmp = tempfile.TemporaryDirectory(prefix="screwgen-bench-")
        build = c_kernels.Build(lows, funcs, {r: d for r, d in files.items() if r.startswith("c/")}, Path(tmp.name))

        def c_section():
            build.compile()
            errors = build.verify()
            t = build.time()
            return c_markdown(lows, t, errors)

        def c_markdown(lows, t, errors):
            rows, bad = [], []
            for low in lows:
                n = low.kernel.name
                e = errors[n]
                tol = {"sg_d": 1e-12, "cas_d": 1e-12, "sg_f": 1e-4, "cas_f": 1e-4}
                if any(e[v] > tol[v] for v in e):
                    bad.append(n)
                r = t[n]
                rows.append([n, low.op_count, f"{r['sg_d']:.2f}", f"{r['cas_d']:.2f}", f"{r['cas_d'] / r['sg_d']:.2f}",
                             f"{r['sg_f']:.2f}", f"{r['cas_f']:.2f}", f"{r['cas_f'] / r['sg_f']:.2f}",
                             f"{max(e['cas_d'], e['sg_d']):.0e} / {max(e['cas_f'], e['sg_f']):.0e}"])
            rows.append(["**geometric mean**", "", "", "", _gmean([t[n]["cas_d"] / t[n]["sg_d"] for n in t]),
                         "", "", _gmean([t[n]["cas_f"] / t[n]["sg_f"] for n in t]), ""])
            note = ("Before timing, each variant was run on one input set and compared with "
                    "screwgen's NumPy kernel (CasADi's column-major output transposed back): "
                    + ("all agree (double ≤ 1e-12, float ≤ 1e-4 relative)." if not bad else
                       f"**MISMATCH** in {', '.join(bad)}."))
            return ("ns per call, median of {runs} runs of ≈{ms:.0f} ms each; the four variants of a kernel "
                    "alternate run by run in one process. *ratio* = CasADi / screwgen (> 1: screwgen is faster). "
                    "Includes the call itself (CasADi's `(arg, res, iw, w, mem)` convention vs plain pointers).\n\n"
                    .format(runs=c_kernels.RUNS, ms=c_kernels.RUN_NS / 1e6)
                    + report.table(["kernel", "ops", "sg double", "CasADi double", "ratio", "sg float",
                                    "CasADi float", "ratio", "max rel. err. d / f"], rows)
                    + "\n\n" + note)

        if "c" not in args.skip:
            sections.append(_section("Generated C vs CasADi's C code generator (ns/call)", c_section))
        if "callgrind" not in args.skip:
            def cg_section():
                if not build.exe.exists():
                    build.compile()
                res = build.callgrind([low.kernel.name for low in lows])
                if res is None:
                    return "valgrind is not installed: skipped."
                rows = []
                for low in lows:
                    r = res[low.kernel.name]
                    rows.append([low.kernel.name, low.op_count, _f(r.get("sg_d")), _f(r.get("cas_d")),
                                 _ratio(r.get("cas_d"), r.get("sg_d")), _f(r.get("sg_f")), _f(r.get("cas_f")),
                                 _ratio(r.get("cas_f"), r.get("sg_f"))])
                rows.append(["**geometric mean**", "", "", "", _gmean([r["cas_d"] / r["sg_d"] for r in res.values() if {"cas_d", "sg_d"} <= r.keys()]),
                             "", "", _gmean([r["cas_f"] / r["sg_f"] for r in res.values() if {"cas_f", "sg_f"} <= r.keys()])])
                return (f"Instructions executed per call (callgrind `Ir`, inclusive, over {c_kernels.CALLGRIND_CALLS} "
                        "calls of the same build): deterministic, unlike the timings. *ratio* = CasADi / screwgen.\n\n"
                        + report.table(["kernel", "ops", "sg double", "CasADi double", "ratio", "sg float",
                                        "CasADi float", "ratio"], rows))
            sections.append(_section("Instruction counts (callgrind)", cg_section))

    if "peers" not in args.skip:
        sections.append(_section("SymForce and wrenfold: the same SE(3) kernels", peers.report))

    if "numpy" not in args.skip:
        def np_section():
            rows = numpy_batch.measure()
            return (f"N = {numpy_batch.N:,} rigid transforms, (N, 4, 4) float64; median of {numpy_batch.RUNS} "
                    "interleaved runs; every candidate is checked to match screwgen's result first. "
                    "`sg.*` runs in screwgen.numpy's compiled loops over the generated C (float64: "
                    "`sg_k`); *pure NumPy* is the same module with `use_compiled_loops(False)`, "
                    "what runs where no C compiler built the loops.\n\n"
                    + numpy_batch.compose_verdict(rows) + "\n\n" + numpy_batch.markdown(rows)
                    + "\n\nOne pose per call, where Python's call overhead is what is measured:\n\n"
                    + numpy_batch.single_markdown(numpy_batch.single_call()))
        sections.append(_section("NumPy batched throughput", np_section))
    if "memory" not in args.skip:
        from . import memory
        sections.append(_section("NumPy broadcasting: peak memory", memory.main))

    if "pinocchio" not in args.skip:
        def pin_section():
            rows = pinocchio_ref.measure()
            if rows is None:
                return "Pinocchio is not installed: skipped."
            return ("Python-level single calls, for reference only: these measure binding and call overhead, not "
                    "arithmetic, and are not comparable to the C table. Pinocchio's C++ is not benchmarked (no "
                    f"headers here). Median of {pinocchio_ref.REPEAT} `timeit` repeats of ≈20 ms.\n\n" + pinocchio_ref.markdown(rows))
        sections.append(_section("Pinocchio (Python bindings) vs screwgen from Python", pin_section))

    if "regen" not in args.skip:
        sections.append(_section("Regenerating every kernel", lambda: (
            f"`render(chapter_kernels(), CHAPTER_TARGET)` in memory, each in a fresh interpreter, median of "
            f"{regen.RUNS}.\n\n" + regen.markdown(regen.measure()))))

    if "accuracy" not in args.skip:
        acc = None
        try:
            acc = accuracy_section()
        except Exception:  # noqa: BLE001
            acc = "**bench.accuracy failed:**\n\n```\n" + traceback.format_exc()[-3000:] + "```"
        if acc is not None:
            sections.append(acc.rstrip() + "\n" if acc.lstrip().startswith("#") else f"## Accuracy\n\n{acc}\n")

    total = time.perf_counter() - t_start
    header = [
        "# screwgen benchmarks",
        "",
        "Machine-dependent: written by `make bench` (`python -m bench`), committed by hand; not part of generated/.",
        "",
        f"- Machine: {m['cpu']}, `nproc` = {m['nproc']}, {m['os']} (shared and noisy: trust medians, ratios and "
        "callgrind counts over absolute ns)",
        f"- Compiler: `{m['cc']}`, flags `{' '.join(c_kernels.CFLAGS)}` for every translation unit (screwgen.c, "
        "CasADi's generated C, the driver); separate objects, no LTO, linked into one executable",
        f"- Python {m['python']}, NumPy {m['numpy']}, SymPy {m['sympy']}, CasADi {m['casadi']}",
        f"- C timing: `clock_gettime(CLOCK_MONOTONIC)`, {c_kernels.POOL} random valid input sets per kernel (SE3 "
        f"arguments are real rigid transforms), compiler barrier after every call, median of {c_kernels.RUNS} runs",
        f"- NumPy: N = {numpy_batch.N:,}, median of {numpy_batch.RUNS} interleaved runs",
        f"- Kernels: {len(kernels)} (every kernel of `chapter_kernels()`); whole benchmark took {total:.0f} s",
    ]
    if stale:
        header.append(f"- Note: generated/ is not up to date with the kernel declarations ({', '.join(stale)} "
                      "differ); the benchmark used freshly rendered code. Run `make generate`.")
    text = "\n".join(header) + "\n\n" + "\n".join(sections)
    print(text)
    Path(args.out).write_text(text)
    _log(f"wrote {args.out} in {total:.0f} s")
    return 0


def _gmean(xs) -> str:
    import math
    return f"**{math.exp(sum(math.log(x) for x in xs) / len(xs)):.2f}**" if xs else ""


def _f(x):
    return "" if x is None else f"{x:.0f}"


def _ratio(a, b):
    return "" if a is None or b is None or b == 0 else f"{a / b:.2f}"


if __name__ == "__main__":
    sys.exit(main())
