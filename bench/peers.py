"""screwgen's generated C beside the C++ that SymForce and wrenfold generate for the same four SE(3)
kernels (se3_compose, se3_inverse, se3_act, se3_adjoint): operation counts and ns/call.

The peers are not dependencies of screwgen (SymForce pins its own SymPy; screwgen pins 1.14.0
exactly), so they live in a separate virtual environment whose interpreter is given by
``SCREWGEN_PEERS_PYTHON`` (default ``.venv-peers/bin/python``); ``setup_command()`` says how to
create it. This module runs under screwgen's own interpreter; the peers' generators run in that
one, as the script bench/peers_gen.py. Without it (or without Eigen's headers, which both peers'
C++ needs, or without a C++ compiler) the section says so and is skipped.

What is generated. Each peer gets the same formulation as ours, in its own symbolic API: plain
matrices, not SymForce's quaternion ``Pose3``, so that the arguments are the same numbers as
screwgen's: H a 4x4 whose last row is never read (R = H[:3, :3], p = H[:3, 3]), a point a 3-vector;
compose = [[Ra Rb, Ra pb + pa], [0, 1]], inverse = [[Rᵀ, -Rᵀ p], [0, 1]], act = R p + t,
Adjoint = [[R, 0], [p̃ R, R]] (twist angular first). SymForce: ``Codegen.function`` with
``CppConfig(use_maps_for_outputs=True)`` (outputs as ``Eigen::Map`` arguments); wrenfold:
``transpile`` with default optimisation parameters and ``CppGenerator(CppMatrixTypeBehavior.Eigen)``.

Operation counts, two per generator:

- *reported*: what the generator itself prints in the emitted code after its CSE (screwgen:
  ``Operations after CSE`` = ``lower(k).op_count``; SymForce: ``// Total ops``, SymPy-style
  ``count_ops`` of its CSE'd expressions; wrenfold: ``// total:`` of its operation counts);
- *emitted*: one rule applied to all three emitted sources (bench/op_counter.py): screwgen's own
  ``count_ops`` rule applied to printed code, so for screwgen it must equal the reported count (it
  does for every straight-line kernel of screwgen.c; the counter does not parse ternaries, which
  these four kernels do not have).

Timing follows bench/c_kernels.py: ONE executable; a C driver with, per kernel, a pool of POOL
random valid input sets (row-major for screwgen, column-major for the peers, whose Eigen matrices
are column-major), a compiler barrier after every call, outputs read into a volatile sink;
screwgen.c (C, ``cc``), each peer's wrapper (C++, ``c++``: one ``extern "C"`` function per kernel
over the generated template, instantiated for double and inlined into it with
``__attribute__((flatten))``, so the driver's call runs the generated code and not a forwarding
call) and the driver are separate translation units with the same flags, no LTO. Per kernel the three implementations alternate run by run
(order rotated), timed as bench/c_kernels.py's docstring says (CPU time of the thread, RUNS
rounds of short runs over every kernel, the median). Before timing, each implementation runs on
input set 0 and is compared with screwgen's NumPy kernel (the peers' outputs transposed back).

The wrappers hand the peers' functions the driver's arrays as ``Eigen::Matrix`` references
(``reinterpret_cast`` of a 64-byte-aligned column-major array: the same layout, no copy), because
both generators take ``const Eigen::Matrix<double, r, c>&`` inputs and copying into such a matrix
would time the copy, not the generated code. SymForce writes through an ``Eigen::Map`` of the
output array, wrenfold through a reinterpreted ``Eigen::Matrix&``.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from . import inputs
# as the C table: literals, errors, runs, the driver's main() and reading its output
from .c_kernels import (RUN_NS, RUNS, _array, method, _rel_err, _run, driver_main, dumped_outputs, numpy_reference, row_major,
                        steady, timed_runs)
from .op_counter import emitted_ops, function_body
from .targets import TARGETS

ROOT = Path(__file__).resolve().parents[1]
KERNELS = ("se3_compose", "se3_inverse", "se3_act", "se3_adjoint")
SYMFORCE_VERSION = "0.12.0"
WRENFOLD_VERSION = "0.5.3"
DEFAULT_PEERS_PYTHON = ROOT / ".venv-peers" / "bin" / "python"
CC = os.environ.get("CC", "cc")
CXX = os.environ.get("CXX", "c++")
CFLAGS = ["-O2"]  # the same plain flags for every translation unit, as in bench/c_kernels.py
POOL = 8
IMPLS = ("sg", "sf", "wf")
LABELS = {"sg": "screwgen", "sf": "SymForce", "wf": "wrenfold"}
GEN_TIMEOUT = 180


def setup_command() -> str:
    """Shell commands (run from the repository root) that create the peers' environment."""
    return (f"python3 -m venv .venv-peers && .venv-peers/bin/python -m pip install "
            f"symforce=={SYMFORCE_VERSION} wrenfold=={WRENFOLD_VERSION}\n"
            "apt-get install -y libeigen3-dev   # Eigen's headers: both peers emit C++ over Eigen")


def peers_python() -> Path:
    return Path(os.environ.get("SCREWGEN_PEERS_PYTHON", str(DEFAULT_PEERS_PYTHON)))


def eigen_cflags() -> list[str] | None:
    """Include flags for Eigen (``EIGEN_INCLUDE``, else pkg-config, else the usual places)."""
    env = os.environ.get("EIGEN_INCLUDE")
    cands = [env] if env else []
    if not env and shutil.which("pkg-config"):
        p = subprocess.run(["pkg-config", "--cflags-only-I", "eigen3"], check=False, capture_output=True,
                           text=True)
        if p.returncode == 0:
            cands += [f[2:] for f in p.stdout.split() if f.startswith("-I")]
    if not env:
        cands += ["/usr/include/eigen3", "/usr/local/include/eigen3"]
    for c in cands:
        if c and (Path(c) / "Eigen" / "Core").is_file():
            return [f"-I{c}"]
    return None


def unavailable() -> str | None:
    """Why the section cannot run here, or None."""
    py = peers_python()
    if not (py.is_file() and os.access(py, os.X_OK)):
        return (f"the peers' interpreter `{py}` does not exist (set `SCREWGEN_PEERS_PYTHON`, or create "
                "it with the commands below)")
    if shutil.which(CXX) is None:
        return f"no C++ compiler (`{CXX}`; set `CXX`)"
    if shutil.which(CC) is None:
        return f"no C compiler (`{CC}`; set `CC`)"
    if eigen_cflags() is None:
        return "Eigen's headers were not found (install `libeigen3-dev`, or set `EIGEN_INCLUDE`)"
    return None


# -- code generation in the peers' interpreter (bench/peers_gen.py) -------------------------------

_SF_FUNC = {"se3_compose": "SfSe3Compose", "se3_inverse": "SfSe3Inverse", "se3_act": "SfSe3Act",
            "se3_adjoint": "SfSe3Adjoint"}


def generate(workdir: Path) -> dict:
    """Run the peers' code generators in their interpreter; returns versions and the sources."""
    gen_dir = workdir / "peers_gen"
    if gen_dir.exists():
        shutil.rmtree(gen_dir)
    gen_dir.mkdir(parents=True)
    script = Path(__file__).resolve().parent / "peers_gen.py"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    p = subprocess.run([str(peers_python()), str(script), str(gen_dir)], check=False, cwd=workdir,
                       capture_output=True, text=True, timeout=GEN_TIMEOUT, env=env)
    if p.returncode != 0:
        raise RuntimeError(f"peer code generation failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-4000:]}")
    line = [ln for ln in p.stdout.splitlines() if ln.startswith("PEERS_JSON ")]
    if not line:
        raise RuntimeError(f"peer code generation printed no result:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    meta = json.loads(line[-1][len("PEERS_JSON "):])
    meta["sf_src"] = {k: (gen_dir / "sf" / f"sf_{k}.h").read_text() for k in KERNELS}
    meta["wf_src"] = (gen_dir / "wf" / "wf_kernels.h").read_text()
    meta["gen_dir"] = str(gen_dir)
    return meta


def _reported_sf(src: str) -> int:
    m = re.search(r"//\s*Total ops:\s*(\d+)", src)
    return int(m.group(1)) if m else -1


def _reported_wf(src: str, name: str) -> int:
    m = re.search(r"//\s*total:\s*(\d+)", function_body(src, name))
    return int(m.group(1)) if m else -1


def _wf_breakdown(src: str, name: str) -> dict[str, int]:
    """wrenfold's per-kind counts (``// add: 9``, ``// multiply: 18``, ``// negate: 3``, ...)."""
    body = function_body(src, name)
    head = body.split("Operation counts:", 1)[-1].split("total:", 1)[0]
    return {k: int(v) for k, v in re.findall(r"//\s*(\w+):\s*(\d+)", head)}


def reported_sg(doc: str, name: str) -> int:
    """The count screwgen states in kernel ``name``'s doc comment (``/* sg_k, sg_k_f ...
    Operations after CSE: N``) in ``doc``, the header and source text; -1 if there is none."""
    m = re.search(rf"/\* sg_{name}\b[^\n]*\n(?:(?!\*/).)*?Operations after CSE: (\d+)", doc, re.DOTALL)
    return int(m.group(1)) if m else -1


# -- the benchmark executable ---------------------------------------------------------------------
def _kernel_lows():
    from screwgen.codegen.lowering import lower
    from screwgen.codegen.output.generate import chapter_kernels
    ks = {k.name: k for k in chapter_kernels()}
    return [lower(ks[n]) for n in KERNELS]


def _wrappers(lows, which: str) -> str:
    L = [f"// Generated by bench/peers.py: extern \"C\" entry points over {LABELS[which]}'s generated C++.",
         "#include <Eigen/Core>"]
    if which == "sf":
        L += [f'#include "sf/sf_{n}.h"' for n in KERNELS]
    else:
        L.append('#include "wf/wf_kernels.h"')
    L.append('extern "C" {')
    for low in lows:
        n = low.kernel.name
        ins = [a for a, _ in low.inputs]
        outs = [a for a, _ in low.outputs]
        params = [f"const double *{a.name}" for a in ins] + [f"double *{a.name}" for a in outs]
        cin = [f"*reinterpret_cast<const Eigen::Matrix<double, {a.shape.rows}, {a.shape.cols}> *>({a.name})"
               for a in ins]
        if which == "sf":
            cout = [f"Eigen::Map<Eigen::Matrix<double, {a.shape.rows}, {a.shape.cols}>>({a.name})" for a in outs]
            call = f"sym::{_SF_FUNC[n]}<double>"
        else:
            cout = [f"*reinterpret_cast<Eigen::Matrix<double, {a.shape.rows}, {a.shape.cols}> *>({a.name})"
                    for a in outs]
            call = f"wfgen::{n}<double>"
        # flatten: the generated template is inlined into the entry point, so a call from the driver
        # runs the generated code itself, not a wrapper calling it (GCC -O2 would not always inline it)
        L.append(f"__attribute__((flatten)) void peer_{which}_{n}({', '.join(params)}) "
                 f"{{ {call}({', '.join(cin + cout)}); }}")
    L.append("}")
    return "\n".join(L) + "\n"


def _driver(lows, pool) -> str:
    out = [
        "/* Generated by bench/peers.py: screwgen's C vs SymForce's and wrenfold's C++, one process. */",
        "#define _POSIX_C_SOURCE 199309L",
        '#include "screwgen.h"',
        "#include <stdio.h>", "#include <stdlib.h>", "#include <string.h>", "#include <time.h>",
        f"#define POOL {POOL}",
        "#define ALIGNED __attribute__((aligned(64)))",
        '#define BARRIER() __asm__ __volatile__("" ::: "memory")',
        "static volatile double sink;",
        "typedef struct { const char *name; void (*setup)(void); void (*run[3])(long); void (*dump)(void); } bench_t;",
        "static void no_setup(void) {}",
    ]
    for low in lows:
        n = low.kernel.name
        ins = [a for a, _ in low.inputs]
        outs = [a for a, _ in low.outputs]
        for i, (a, vals) in enumerate(zip(ins, pool[n])):
            rm = [_array(v.reshape(-1)) for v in vals]      # row-major (screwgen)
            cm = [_array(v.T.reshape(-1)) for v in vals]    # column-major (Eigen)
            out.append(f"static ALIGNED double {n}_in{i}[POOL][{a.shape.size}] = {{{', '.join(rm)}}};")
            out.append(f"static ALIGNED double {n}_cin{i}[POOL][{a.shape.size}] = {{{', '.join(cm)}}};")
        for w in IMPLS:
            for i, a in enumerate(outs):
                out.append(f"static ALIGNED double {n}_{w}_out{i}[{a.shape.size}];")
        proto = ", ".join([f"const double *{a.name}" for a in ins] + [f"double *{a.name}" for a in outs])
        for w in ("sf", "wf"):
            out.append(f"void peer_{w}_{n}({proto});")
        for w in IMPLS:
            fn = f"sg_{n}" if w == "sg" else f"peer_{w}_{n}"
            src = "in" if w == "sg" else "cin"
            args = ", ".join([f"{n}_{src}{i}[j]" for i in range(len(ins))] + [f"{n}_{w}_out{i}" for i in range(len(outs))])
            sink = " + ".join(f"{n}_{w}_out{i}[0]" for i in range(len(outs)))
            out.append(f"static void run_{w}_{n}(long iters) {{ for (long i = 0; i < iters; i++) {{"
                       f" long j = i & (POOL - 1); {fn}({args}); BARRIER(); }} sink = {sink}; }}")
        D = [f"static void dump_{n}(void) {{"]
        for w in IMPLS:
            D.append(f"  run_{w}_{n}(1);")
            D.append(f'  printf("out {n} {w}");')
            for i, a in enumerate(outs):
                D.append(f'  for (int e = 0; e < {a.shape.size}; e++) printf(" %.17g", {n}_{w}_out{i}[e]);')
            D.append('  printf("\\n");')
        D.append("}")
        out.extend(D)
    out.append("static const bench_t benches[] = {")
    for low in lows:
        n = low.kernel.name
        out.append(f'  {{"{n}", no_setup, {{run_sg_{n}, run_sf_{n}, run_wf_{n}}}, dump_{n}}},')
    out.append("};")
    out.append(driver_main(IMPLS, RUNS, RUN_NS))
    return "\n".join(out) + "\n"


def _build(workdir: Path, lows, pool, gen_dir: str, cflags=CFLAGS) -> Path:
    """The one executable: screwgen.c, both peers' wrappers and the driver, separately compiled
    with ``cflags`` (bench/chapter_peers.py builds it with -march=x86-64-v3 too)."""
    for w in ("sf", "wf"):
        (workdir / f"{w}_wrap.cpp").write_text(_wrappers(lows, w))
    (workdir / "peers_driver.c").write_text(_driver(lows, pool))
    eig = eigen_cflags() or []
    _run([CC, *cflags, "-c", "screwgen.c", "-o", "screwgen.o"], workdir)
    _run([CC, *cflags, "-c", "peers_driver.c", "-o", "peers_driver.o"], workdir)
    for w in ("sf", "wf"):
        _run([CXX, *cflags, *eig, f"-I{gen_dir}", "-c", f"{w}_wrap.cpp", "-o", f"{w}_wrap.o"], workdir)
    exe = workdir / "peers_driver"
    _run([CXX, *cflags, "screwgen.o", "sf_wrap.o", "wf_wrap.o", "peers_driver.o", "-o", exe.name, "-lm"], workdir)
    return exe


def _first_line(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.splitlines()[0]
    except (OSError, subprocess.CalledProcessError, IndexError):
        return "unknown"


def measure(workdir, lows=None, c_files: dict[str, bytes] | None = None, seed: int = 20250) -> list[dict]:
    """One row per kernel (op counts, ns/call, errors); a single ``{"skipped": reason}`` row when
    the peers' environment is not there. ``c_files`` are screwgen's ``c/screwgen.{c,h}`` (default:
    generated/c)."""
    why = unavailable()
    if why is not None:
        return [{"skipped": why}]
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    lows = [low for low in (lows or _kernel_lows()) if low.kernel.name in KERNELS]
    lows.sort(key=lambda low: KERNELS.index(low.kernel.name))
    if [low.kernel.name for low in lows] != list(KERNELS):
        raise RuntimeError(f"expected the kernels {KERNELS}")
    if c_files is None:
        c_files = {f"c/{f}": (ROOT / "generated" / "c" / f).read_bytes() for f in ("screwgen.c", "screwgen.h")}
    for rel, data in c_files.items():
        (workdir / Path(rel).name).write_bytes(data)
    sg_src = (workdir / "screwgen.c").read_text()
    sg_doc = (workdir / "screwgen.h").read_text() + sg_src  # the doc comments are in the header

    meta = generate(workdir)
    rng = np.random.default_rng(seed)
    pool = {low.kernel.name: inputs.batches(low.kernel, POOL, rng) for low in lows}
    exe = _build(workdir, lows, pool, Path(meta["gen_dir"]).name)
    eig = eigen_cflags() or []
    got = dumped_outputs(_run([str(exe), "dump"], workdir))
    samples = steady(timed_runs([str(exe)], workdir))

    versions = {"symforce": meta["symforce"], "wrenfold": meta["wrenfold"], "peers_sympy": meta["sympy"],
                "symbolic_api": meta["symbolic_api"], "cc": _first_line([CC, "--version"]),
                "cxx": _first_line([CXX, "--version"]), "eigen": " ".join(eig)}
    rows = []
    for low in lows:
        n = low.kernel.name
        ref = numpy_reference(low, pool[n])  # the numerical check: input set 0 vs screwgen's NumPy kernel
        err, exact = {}, {}
        for w in IMPLS:
            vals = got[(n, w)] if w == "sg" else row_major(got[(n, w)], low)
            err[w] = _rel_err(vals, ref)
            exact[w] = bool(np.array_equal(vals, got[(n, "sg")]))
        sf_src = meta["sf_src"][n]
        rows.append({
            "kernel": n, "target": TARGETS[n],
            "ops": {"sg": low.op_count, "sf": _reported_sf(sf_src), "wf": _reported_wf(meta["wf_src"], n)},
            "ops_sg_header": reported_sg(sg_doc, n),
            "ops_sf_api": meta["sf_total_ops"][n],
            "wf_breakdown": _wf_breakdown(meta["wf_src"], n),
            "emitted": {"sg": emitted_ops(sg_src, f"sg_{n}"), "sf": emitted_ops(sf_src, _SF_FUNC[n]),
                        "wf": emitted_ops(meta["wf_src"], n)},
            "ns": {w: statistics.median(samples[(n, w)]) for w in IMPLS},
            "ns_min": {w: min(samples[(n, w)]) for w in IMPLS},
            "err": err, "same_as_sg_c": exact, "versions": versions,
        })
    return rows


def markdown(rows: list[dict]) -> str:
    from .report import table
    if not rows or "skipped" in rows[0]:
        why = rows[0]["skipped"] if rows else "nothing was measured"
        return (f"Skipped: {why}. To run this section, create the peers' environment (from the repository "
                f"root) and re-run `python -m bench`:\n\n```sh\n{setup_command()}\n```")
    v = rows[0]["versions"]
    ops_rows, t_rows = [], []
    for r in rows:
        o, e = r["ops"], r["emitted"]
        ops_rows.append([r["kernel"], f"≤ {r['target']}",
                         *[f"{o[w]} / {e[w]}" for w in IMPLS],
                         " ".join(f"{LABELS[w]} {'PASS' if o[w] <= r['target'] else 'FAIL'}" for w in IMPLS)])
        ns = r["ns"]
        t_rows.append([r["kernel"], *[f"{ns[w]:.2f}" for w in IMPLS],
                       f"{ns['sf'] / ns['sg']:.2f}", f"{ns['wf'] / ns['sg']:.2f}",
                       f"{max(r['err'].values()):.0e}",
                       ", ".join(f"{LABELS[w]} {'yes' if r['same_as_sg_c'][w] else 'no'}" for w in ("sf", "wf"))])
    def gmean(w):
        import math
        return math.exp(sum(math.log(r["ns"][w] / r["ns"]["sg"]) for r in rows) / len(rows))
    t_rows.append(["**geometric mean**", "", "", "", f"**{gmean('sf'):.2f}**", f"**{gmean('wf'):.2f}**", "", ""])
    bad = [r["kernel"] for r in rows if max(r["err"].values()) > 1e-12]
    over = [f"{LABELS[w]} {r['kernel']} {r['ops'][w]}" + (
            " (" + ", ".join(f"{k} {c}" for k, c in r["wf_breakdown"].items()) + ")" if w == "wf" else "")
            for r in rows for w in ("sf", "wf") if r["ops"][w] > r["target"]]
    sg_consistent = all(r["emitted"]["sg"] == r["ops"]["sg"] == r["ops_sg_header"] for r in rows)
    sf_consistent = all(r["ops"]["sf"] == r["ops_sf_api"] for r in rows)
    return "\n".join([
        f"SymForce {v['symforce']} (symbolic API: {v['symbolic_api']}, SymPy {v['peers_sympy']} in its own "
        f"environment) and wrenfold {v['wrenfold']}, generating C++ over Eigen for the same formulation as "
        "screwgen's (plain 4×4 H whose last row is not read, 3-vector p; not SymForce's quaternion `Pose3`). "
        "C compiler `" + v["cc"] + "`, C++ compiler `" + v["cxx"] + "`, `" + " ".join(CFLAGS) + "` for every "
        "translation unit, no LTO, one executable.",
        "",
        "**Operations after CSE**, *reported / emitted*: *reported* is each generator's own figure "
        "(screwgen `Operations after CSE`; SymForce `// Total ops`; wrenfold `// total:`); *emitted* is one "
        "rule for all three sources, screwgen's `count_ops` applied to the printed assignments: each binary "
        "`+ - * /`, math call and negation 1, except that the leading negation of a sum with a positive "
        "term is free (`-a*b + c*d` is a subtraction)"
        + (" (equal to screwgen's own count for every kernel)." if sg_consistent else
           " (**differs from screwgen's own count somewhere: check `emitted_ops`**).")
        + ("" if sf_consistent else " SymForce's comment and its `total_ops()` disagree."),
        "",
        table(["kernel", "target", "screwgen", "SymForce", "wrenfold", "target met (reported)"], ops_rows),
        "",
        ("Above the target (so not \"the floor they all reach\" for this formulation): " + "; ".join(over)
         + ". wrenfold computes each negated translation component once as its own temporary "
         "and adds products, where screwgen and SymForce print subtractions."
         if over else "Every peer meets the targets."),
        "",
        (f"**ns per call**; {method('three implementations')}, in one process over a pool of {POOL} random rigid transforms (column-major "
        "copies for the peers). *ratio* = peer / screwgen (> 1: screwgen is faster). Each peer function is "
        "reached through a one-line `extern \"C\"` wrapper in its own C++ translation unit, into which the "
        "generated template is inlined; inputs are passed as `Eigen::Matrix` references onto the driver's "
        "arrays (no copy)."),
        "",
        table(["kernel", "screwgen", "SymForce", "wrenfold", "SymForce / sg", "wrenfold / sg",
               "max rel. err.", "bitwise equal to screwgen's C"], t_rows),
        "",
        "Before timing, every implementation ran on input set 0 and was compared with screwgen's NumPy "
        "kernel (peers' column-major outputs transposed back): "
        + ("all agree (≤ 1e-12 relative)." if not bad else f"**MISMATCH** in {', '.join(bad)}."),
    ])


def section(ctx) -> str:
    return markdown(measure(ctx.workdir / "peers"))


def report(workdir=None) -> str:
    """The section's markdown, measured in ``workdir`` (default: a temporary folder)."""
    if workdir is not None:
        return markdown(measure(workdir))
    with tempfile.TemporaryDirectory(prefix="screwgen-peers-") as tmp:
        return markdown(measure(tmp))


if __name__ == "__main__":
    print(report(sys.argv[1] if len(sys.argv) > 1 else None))
