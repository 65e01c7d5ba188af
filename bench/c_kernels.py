"""ns/call of the generated C (double and float) beside CasADi's own C code generator for the same
Function, from ONE pure-C benchmark executable; and callgrind instructions per call.

The driver is generated per run: for each kernel a pool of POOL random valid input sets (rigid
transforms for SE3), stored row-major for screwgen and column-major for CasADi. A timed run calls
one implementation ``iters`` times over the pool, with a compiler barrier after every call and the
outputs read into a volatile sink; the implementations live in other translation units (no LTO),
so no call can be inlined or hoisted. CasADi's work arrays come from the generated ``<name>_work``;
its float code is its own ``casadi_real=float`` generation.

How a time is measured (TIMING_C, the one method of every C section: this one, the chapter peers,
exp/log, trig, the inline header, the robot, gravity and dynamics tables), so that a busy machine
gets the figures, and the verdicts, of a quiet one:

- the clock is the CPU time of the driver's thread (``CLOCK_THREAD_CPUTIME_ID``), not wall time:
  while the thread is preempted by another process (the machine's other jobs) its clock stops;
  the clock's own cost (the median of 31 back-to-back readings) is taken off every run;
- a run is short, about RUN_NS of CPU time (``iters``, a multiple of POOL, calibrated per variant),
  and starts with POOL untimed calls, so the code and its inputs are back in the caches after the
  other variants' runs;
- RUNS rounds, each timing every variant of every kernel once (within a kernel the variants'
  order rotates round by round), in PASSES runs of the driver PAUSE_S apart: a slow spell of the
  machine lands on all variants alike, not on one kernel's runs, and on few rounds;
- the rounds in which the whole machine ran slow are left out (:func:`steady_rounds`: what the
  thread's CPU time still counts, a host that shares the core or slows its clock, slows every
  variant for seconds at a time);
- the figure is the median over the rounds kept of ns per call, and a ratio is the ratio of two
  such medians from the same rounds. A run that a context switch or an interrupt hit (its caches
  refilled) is an outlier the median ignores; :func:`spread` gives the runs' interquartile range
  relative to the median, the table's note its largest and the rounds kept.

Each build is first checked numerically: the four variants on input set 0, against each other
(CasADi's output transposed back from column-major) and against screwgen's NumPy kernel.
"""
from __future__ import annotations

import os
import re
import shutil
import statistics
import subprocess
import time
from pathlib import Path
from typing import NamedTuple

import casadi as ca
import numpy as np

from screwgen.codegen.lowering import Lowered

from . import inputs
from .report import gmean, table

CC = os.environ.get("CC", "cc")
CFLAGS = ["-O2"]  # the same plain flags for every translation unit: portable and reproducible
RUNS = 100  # rounds: each times every variant of every kernel once
PASSES = 5  # the rounds in this many runs of the driver, PAUSE_S apart
PAUSE_S = 1.0
POOL = 8
RUN_NS = 2e5  # CPU ns of one timed run
VARIANTS = ("sg_d", "cas_d", "sg_f", "cas_f")
CALLGRIND_CALLS = 1000


def _lit(x: float) -> str:
    if np.isinf(x):
        return "HUGE_VAL" if x > 0 else "-HUGE_VAL"
    return repr(float(x))


def _array(values) -> str:
    return "{" + ", ".join(_lit(v) for v in values) + "}"


class ExtraVariant(NamedTuple):
    """One more variant, from another translation unit ``source`` in the build folder compiled with
    ``compile`` (a command without -c/-o) and the executable linked by ``link`` with ``libs``. Per kernel k it
    defines (C linkage) ``setup_V_k(void)``, ``run_V_k(long iters)`` (as the others: over the
    pool, a barrier after every call), ``dump_V_k(void)`` (prints ``out k V`` and the outputs on
    input set 0 in screwgen's layout) and ``V_k``, one call, for callgrind."""

    variant: str
    source: str
    compile: list
    link: list
    libs: list


def _float_casadi(f: ca.Function) -> ca.Function:
    """The same expression graph under the name ``<name>_f`` (generated with casadi_real=float)."""
    sx = f.sx_in()
    return ca.Function(f.name() + "_f", sx, f.call(sx), f.name_in(), f.name_out())


class Build:
    """The sources, the executable and the input pool of one benchmark build."""

    def __init__(self, lows: list[Lowered], casadi_functions: dict[str, ca.Function],
                 c_files: dict[str, bytes], workdir: Path, seed: int = 20240, name: str = "screwgen",
                 prefix: str = "sg", reference=None, extra=None, cflags=None, pool=None):
        """``c_files`` hold the generated ``name.{h,c}`` (functions ``prefix_k``); ``reference(low,
        pool)`` gives the outputs on input set 0 that verify() checks (default: screwgen's NumPy).
        ``extra``: more variants from another translation unit (an ExtraVariant). ``cflags``: the
        flags of every C translation unit and the link (default CFLAGS). ``pool``: the inputs, as
        draw_pool returns them (default: draw_pool with ``seed``)."""
        self.lows = lows
        self.extra = extra
        self.variants = VARIANTS + ((extra.variant,) if extra else ())
        self.name, self.prefix = name, prefix
        self.reference = reference or numpy_reference
        self.funcs = casadi_functions
        self.dir = Path(workdir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.exe = self.dir / "bench_driver"
        self.cflags = list(CFLAGS if cflags is None else cflags)
        self.pool = self.draw_pool(lows, seed) if pool is None else pool
        for rel, data in c_files.items():
            (self.dir / Path(rel).name).write_bytes(data)
        self._casadi_sources()
        (self.dir / "bench_driver.c").write_text(self._driver())

    @staticmethod
    def draw_pool(lows: list[Lowered], seed: int = 20240) -> dict[str, list[np.ndarray]]:
        """The input pool a build with this seed uses: per kernel, per input, (POOL, rows, cols)."""
        rng = np.random.default_rng(seed)
        return {low.kernel.name: inputs.batches(low.kernel, POOL, rng) for low in lows}

    def _casadi_sources(self):
        names = [low.kernel.name for low in self.lows]
        for stem, opts, fs in (("cas_d", {}, [self.funcs[n] for n in names]),
                               ("cas_f", {"casadi_real": "float"}, [_float_casadi(self.funcs[n]) for n in names])):
            cg = ca.CodeGenerator(stem + ".c", opts)
            for f in fs:
                cg.add(f)
            cg.generate(str(self.dir) + os.sep)

    def _driver(self) -> str:
        out = [
            "/* Generated by bench/c_kernels.py: screwgen's C vs CasADi's C, one process. */",
            "#define _POSIX_C_SOURCE 199309L",
            f'#include "{self.name}.h"',
            "#include <math.h>", "#include <stdio.h>", "#include <stdlib.h>", "#include <string.h>",
            "typedef long long int casadi_int;",
            f"#define POOL {POOL}",
            '#define BARRIER() __asm__ __volatile__("" ::: "memory")',
            "static volatile double sink;",
            "static void *work(casadi_int n, size_t sz) { return calloc((size_t)(n > 0 ? n : 1), sz); }",
            "typedef struct { const char *name; void (*setup)(void); "
            f"void (*run[{len(self.variants)}])(long); void (*dump)(void); }} bench_t;",
        ]
        for low in self.lows:
            out.append(self._kernel_block(low))
        out.append("static const bench_t benches[] = {")
        for low in self.lows:
            n = low.kernel.name
            runs = ", ".join(f"run_{v}_{n}" for v in self.variants)
            out.append(f'  {{"{n}", setup_{n}, {{{runs}}}, dump_{n}}},')
        out.append("};")
        out.append(driver_main(self.variants, RUNS, RUN_NS))
        return "\n".join(out) + "\n"

    def _kernel_block(self, low: Lowered) -> str:
        k = low.kernel
        n = k.name
        f = self.funcs[n]
        ins = [a for a, _ in low.inputs]
        outs = [a for a, _ in low.outputs]
        L = []
        sz_arg, sz_res = max(f.sz_arg(), len(ins)), max(f.sz_res(), len(outs))
        for t, ct in (("d", "double"), ("f", "float")):
            for i, (a, vals) in enumerate(zip(ins, self.pool[n])):
                rm = [_array(v.reshape(-1)) for v in vals]  # row-major
                cm = [_array(v.T.reshape(-1)) for v in vals]  # column-major
                L.append(f"static {ct} {n}_{t}_in{i}[POOL][{a.shape.size}] = {{{', '.join(rm)}}};")
                L.append(f"static {ct} {n}_{t}_cin{i}[POOL][{a.shape.size}] = {{{', '.join(cm)}}};")
            for i, a in enumerate(outs):
                L.append(f"static {ct} {n}_{t}_out{i}[{a.shape.size}];")
                L.append(f"static {ct} {n}_{t}_cout{i}[{a.shape.size}];")
            suffix = "" if t == "d" else "_f"
            cname = n + suffix
            L.append(f"int {cname}(const {ct}** arg, {ct}** res, casadi_int* iw, {ct}* w, int mem);")
            L.append(f"int {cname}_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);")
            L.append(f"static const {ct} *{n}_{t}_arg[POOL][{sz_arg}];")
            L.append(f"static {ct} *{n}_{t}_res[{sz_res}];")
            L.append(f"static casadi_int *{n}_{t}_iw; static {ct} *{n}_{t}_w;")
            call_args = ", ".join([f"{n}_{t}_in{i}[j]" for i in range(len(ins))] + [f"{n}_{t}_out{i}" for i in range(len(outs))])
            sink = " + ".join(f"{n}_{t}_out{i}[0]" for i in range(len(outs)))
            csink = " + ".join(f"{n}_{t}_cout{i}[0]" for i in range(len(outs)))
            L.append(f"static void run_sg_{t}_{n}(long iters) {{ for (long i = 0; i < iters; i++) {{"
                     f" long j = i & (POOL - 1); {self.prefix}_{n}{suffix}({call_args}); BARRIER(); }} sink = {sink}; }}")
            L.append(f"static void run_cas_{t}_{n}(long iters) {{ for (long i = 0; i < iters; i++) {{"
                     f" {cname}({n}_{t}_arg[i & (POOL - 1)], {n}_{t}_res, {n}_{t}_iw, {n}_{t}_w, 0); BARRIER(); }}"
                     f" sink = {csink}; }}")
        # setup: CasADi's work arrays from <name>_work, the arg/res pointer tables
        S = [f"static void setup_{n}(void) {{", "  casadi_int na, nr, ni, nw;"]
        if self.extra:
            v = self.extra.variant
            L.append(f"void run_{v}_{n}(long iters); void dump_{v}_{n}(void); void setup_{v}_{n}(void);")
            S.append(f"  setup_{v}_{n}();")
        for t, ct, suffix in (("d", "double", ""), ("f", "float", "_f")):
            S.append(f"  {n}{suffix}_work(&na, &nr, &ni, &nw);")
            S.append(f'  if (na > {sz_arg} || nr > {sz_res}) {{ fprintf(stderr, "{n}: arg/res too small\\n"); exit(2); }}')
            S.append(f"  {n}_{t}_iw = work(ni, sizeof(casadi_int)); {n}_{t}_w = work(nw, sizeof({ct}));")
            S.append("  for (int j = 0; j < POOL; j++) {")
            for i in range(len(ins)):
                S.append(f"    {n}_{t}_arg[j][{i}] = {n}_{t}_cin{i}[j];")
            S.append("  }")
            for i in range(len(outs)):
                S.append(f"  {n}_{t}_res[{i}] = {n}_{t}_cout{i};")
        S.append("}")
        L.extend(S)
        # dump: every variant once on input set 0, outputs in their native layout
        D = [f"static void dump_{n}(void) {{"]
        if self.extra:  # it prints its own line, in screwgen's layout
            D.append(f"  dump_{self.extra.variant}_{n}();")
        for v in VARIANTS:
            impl, t = v.split("_")
            D.append(f"  run_{impl}_{t}_{n}(1);")
            D.append(f'  printf("out {n} {v}");')
            pre = "out" if impl == "sg" else "cout"
            for i, a in enumerate(outs):
                D.append(f'  for (int e = 0; e < {a.shape.size}; e++) printf(" %.17g", (double){n}_{t}_{pre}{i}[e]);')
            D.append('  printf("\\n");')
        D.append("}")
        L.extend(D)
        return "\n".join(L)

    def compile(self):
        srcs = [f"{self.name}.c", "cas_d.c", "cas_f.c", "bench_driver.c"]
        objs = []
        for s in srcs:
            o = s[:-2] + ".o"
            _run([CC, *self.cflags, "-c", s, "-o", o], self.dir)
            objs.append(o)
        if self.extra:
            _run([*self.extra.compile, "-c", self.extra.source, "-o", "extra.o"], self.dir)
            objs.append("extra.o")
        link, libs = (self.extra.link, self.extra.libs) if self.extra else ([CC], [])
        _run([*link, *self.cflags, *objs, "-o", self.exe.name, *libs, "-lm"], self.dir)

    # -- running -----------------------------------------------------------------------------
    def verify(self) -> dict[str, dict[str, float]]:
        """Max relative error of each variant on input set 0 against screwgen's NumPy kernel."""
        got = dumped_outputs(_run([str(self.exe), "dump"], self.dir))
        errors = {}
        for low in self.lows:
            n = low.kernel.name
            ref = self.reference(low, self.pool[n])
            errors[n] = {v: _rel_err(got[(n, v)] if not v.startswith("cas") else row_major(got[(n, v)], low), ref)
                         for v in self.variants}
        return errors

    def time(self) -> dict[str, dict[str, float]]:
        """Median ns/call per kernel and variant (the module docstring's method); the runs' samples
        stay in ``self.samples`` ((kernel, variant) -> ns per call, round by round)."""
        self.samples = timed_runs([str(self.exe)], self.dir)
        return medians(self.samples)

    def callgrind(self, names: list[str]) -> dict[str, dict[str, float]] | None:
        """Instructions per call (callgrind Ir, inclusive) per kernel and variant; None without valgrind."""
        if shutil.which("valgrind") is None or shutil.which("callgrind_annotate") is None:
            return None
        incl = callgrind_inclusive([str(self.exe), "cg", str(CALLGRIND_CALLS), *names], self.dir)
        self.inclusive = incl  # every function's inclusive Ir over the run (bench/robot.py reads libm's)
        res = {}
        for n in names:
            res[n] = {}
            p = self.prefix
            extra = ((self.extra.variant, f"{self.extra.variant}_{n}"),) if self.extra else ()
            for v, fn in (("sg_d", f"{p}_{n}"), ("cas_d", n), ("sg_f", f"{p}_{n}_f"), ("cas_f", f"{n}_f"), *extra):
                if fn in incl:
                    res[n][v] = incl[fn] / CALLGRIND_CALLS
        return res


def code_bytes(build: "Build", names: list[str]) -> dict[str, int]:
    """kernel -> bytes of screwgen's double function in the build's object (``nm -S``; {} without nm)."""
    if shutil.which("nm") is None:
        return {}
    sizes = {}
    for line in _run(["nm", "-S", f"{build.name}.o"], build.dir).splitlines():
        p = line.split()
        if len(p) == 4 and p[2] in "Tt":
            sizes[p[3]] = int(p[1], 16)
    return {n: sizes[f"{build.prefix}_{n}"] for n in names if f"{build.prefix}_{n}" in sizes}


def callgrind_inclusive(cmd: list[str], cwd: Path, tag: str = "out") -> dict[str, int] | None:
    """Every function's inclusive instruction count (callgrind Ir) over a run of ``cmd``; None
    without valgrind."""
    if shutil.which("valgrind") is None or shutil.which("callgrind_annotate") is None:
        return None
    out = Path(cwd) / f"callgrind.{tag}"
    _run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", *cmd], cwd)
    text = _run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(out)], cwd)
    incl: dict[str, int] = {}
    for line in text.splitlines():
        m = re.match(r"^\s*([\d,]+)\s+(?:\([^)]*\)\s+)?\S*?:?(\w+)(?:\s|$)", line)
        if m:
            # a function inlined from several source files has a line per file: the total is the largest
            incl[m.group(2)] = max(incl.get(m.group(2), 0), int(m.group(1).replace(",", "")))
    return incl


# -- reading a driver's output (this one's and bench/peers.py's) ---------------------------------
def dumped_outputs(text: str) -> dict[tuple[str, str], np.ndarray]:
    """``out KERNEL VARIANT v...`` lines of a ``dump`` run: (kernel, variant) -> values."""
    return {(p[1], p[2]): np.array([float(x) for x in p[3:]])
            for p in map(str.split, text.splitlines()) if p and p[0] == "out"}


def timed_samples(text: str) -> dict[tuple[str, str], list[float]]:
    """``time KERNEL VARIANT RUN NS`` lines of a ``time`` run: (kernel, variant) -> ns per call, run by run."""
    samples: dict[tuple[str, str], list[float]] = {}
    for p in map(str.split, text.splitlines()):
        if p and p[0] == "time":
            samples.setdefault((p[1], p[2]), []).append(float(p[4]))
    return samples


def timed_runs(cmd: list[str], cwd: Path) -> dict[tuple[str, str], list[float]]:
    """A driver's ``time ROUNDS`` output, RUNS rounds in PASSES runs of ``cmd`` PAUSE_S apart (so a
    spell of a slow machine covers fewer of them), read by :func:`timed_samples`, round after round."""
    samples: dict[tuple[str, str], list[float]] = {}
    for p in range(PASSES):
        if p:
            time.sleep(PAUSE_S)
        for k, xs in timed_samples(_run([*cmd, "time", str(RUNS // PASSES)], cwd)).items():
            samples.setdefault(k, []).extend(xs)
    return samples


def method(what: str = "variants") -> str:
    """The timing method in a caption's words: ``what`` alternate within a round."""
    return (f"ns: CPU time of the driver's thread (`CLOCK_THREAD_CPUTIME_ID`: time the machine's other jobs take "
            f"is not counted), the median of {RUNS} rounds ({PASSES} runs of the driver {PAUSE_S:.0f} s apart), each "
            f"one run of ≈{RUN_NS / 1e3:.0f} µs of every kernel's {what} in turn, over the rounds the machine ran at "
            f"its usual pace (bench/c_kernels.py)")


#: a round counts when the machine ran it at most this much slower than in its fastest rounds
STEADY = 1.1


def steady_rounds(samples: dict[tuple[str, str], list[float]]) -> list[int]:
    """The rounds in which the machine ran at its usual speed. A round's pace is the median, over
    every kernel and variant, of its run's time over that variant's median: a spell in which the
    whole machine is slower (another virtual machine on the host, a clock slowed down: what the
    thread's CPU time still counts) slows every variant of the rounds it covers, for seconds at a
    time. The rounds kept are those at most STEADY times the pace of the fastest tenth of the rounds;
    all of them on a machine that kept its speed."""
    cells = [(xs, statistics.median(xs)) for xs in samples.values() if xs]
    n = max((len(xs) for xs, _ in cells), default=0)
    pace = []
    for r in range(n):
        slow = [xs[r] / m for xs, m in cells if r < len(xs) and m > 0]
        pace.append(statistics.median(slow) if slow else 1.0)
    if not pace:
        return []
    fast = sorted(pace)[(n - 1) // 10]
    return [r for r in range(n) if pace[r] <= STEADY * fast]


def steady(samples: dict[tuple[str, str], list[float]]) -> dict[tuple[str, str], list[float]]:
    """The samples of the :func:`steady_rounds` only."""
    keep = steady_rounds(samples)
    return {k: [xs[r] for r in keep if r < len(xs)] for k, xs in samples.items()}


def medians(samples: dict[tuple[str, str], list[float]]) -> dict[str, dict[str, float]]:
    """kernel -> variant -> the median of its runs' ns per call over the :func:`steady_rounds`."""
    res: dict[str, dict[str, float]] = {}
    for (n, v), xs in steady(samples).items():
        res.setdefault(n, {})[v] = statistics.median(xs)
    return res


def spread(xs: list[float]) -> float:
    """The runs' interquartile range over their median (0.1: the middle half of the runs within
    10 % of the median's size)."""
    if len(xs) < 2:
        return 0.0
    q1, _, q3 = statistics.quantiles(xs, n=4, method="inclusive")
    return (q3 - q1) / statistics.median(xs)


def noise(samples: dict[tuple[str, str], list[float]]) -> str:
    """The rounds kept and the largest :func:`spread` over them, in a few words ("" without samples)."""
    s, worst = largest_spread(samples)
    if worst is None:
        return ""
    kept, total = len(steady_rounds(samples)), max(len(xs) for xs in samples.values())
    return f"{kept} of {total} rounds kept, interquartile range ≤ {s:.0%} of the median ({' '.join(worst)})"


def spread_sentence(samples: dict[tuple[str, str], list[float]]) -> str:
    """The table's note on noise: :func:`noise` as a sentence ("" without samples)."""
    words = noise(samples)
    return f" Timing: {words} (a round is left out when the machine ran it more than {STEADY - 1:.0%} slower " \
        "than its fastest tenth of rounds)." if words else ""


def largest_spread(samples: dict[tuple[str, str], list[float]]) -> tuple[float, tuple[str, str] | None]:
    """The largest :func:`spread` over the steady rounds of the samples' variants, and which
    (kernel, variant) it is."""
    kept = steady(samples)
    worst = max(kept, key=lambda k: spread(kept[k]), default=None)
    return (0.0, None) if worst is None else (spread(kept[worst]), worst)


def row_major(vals: np.ndarray, low: Lowered) -> np.ndarray:
    """Column-major outputs (CasADi's, Eigen's) back to screwgen's row-major, output by output."""
    parts, pos = [], 0
    for a, _ in low.outputs:
        s = a.shape
        parts.append(vals[pos:pos + s.size].reshape(s.cols, s.rows).T.reshape(-1))
        pos += s.size
    return np.concatenate(parts)


def numpy_reference(low: Lowered, pool: list[np.ndarray]) -> np.ndarray:
    """screwgen's NumPy kernel on input set 0 of ``pool``, every output flattened, concatenated."""
    import screwgen.numpy as sg
    args = [inputs.numpy_shaped(a, v[:1])[0] for (a, _), v in zip(low.inputs, pool)]
    ref = getattr(sg, low.kernel.name)(*args)
    return np.concatenate([np.asarray(r, dtype=float).reshape(-1) for r in (ref if isinstance(ref, tuple) else (ref,))])


# -- the two sections ---------------------------------------------------------------------------
#: Largest relative error against screwgen's NumPy kernel that counts as agreeing, per variant.
TOLERANCE = {"sg_d": 1e-12, "cas_d": 1e-12, "sg_f": 1e-4, "cas_f": 1e-4}
HEADER = ["kernel", "ops", "sg double", "CasADi double", "ratio", "sg float", "CasADi float", "ratio"]


def section(ctx) -> str:
    """ns/call of every kernel, four variants, after a numerical check of the build."""
    build = ctx.c_build
    errors = build.verify()
    return timing_markdown(ctx.lows, build.time(), errors) + spread_sentence(build.samples)


def timing_markdown(lows: list[Lowered], t: dict, errors: dict) -> str:
    rows = []
    for low in lows:
        n, e, r = low.kernel.name, errors[low.kernel.name], t[low.kernel.name]
        rows.append([n, low.op_count, f"{r['sg_d']:.2f}", f"{r['cas_d']:.2f}", f"{r['cas_d'] / r['sg_d']:.2f}",
                     f"{r['sg_f']:.2f}", f"{r['cas_f']:.2f}", f"{r['cas_f'] / r['sg_f']:.2f}",
                     f"{max(e['cas_d'], e['sg_d']):.0e} / {max(e['cas_f'], e['sg_f']):.0e}"])
    rows.append(["**geometric mean**", "", "", "", gmean([r["cas_d"] / r["sg_d"] for r in t.values()]),
                 "", "", gmean([r["cas_f"] / r["sg_f"] for r in t.values()]), ""])
    bad = [n for n, e in errors.items() if any(e[v] > TOLERANCE[v] for v in e)]
    note = ("Before timing, each variant was run on one input set and compared with "
            "screwgen's NumPy kernel (CasADi's column-major output transposed back): "
            + ("all agree (double ≤ 1e-12, float ≤ 1e-4 relative)." if not bad else
               f"**MISMATCH** in {', '.join(bad)}."))
    return (f"ns per call; {method('four variants')}, one process. *ratio* = CasADi / screwgen (> 1: screwgen is faster). "
            "Includes the call itself (CasADi's `(arg, res, iw, w, mem)` convention vs plain pointers).\n\n"
            + table(HEADER + ["max rel. err. d / f"], rows) + "\n\n" + note)


def callgrind_section(ctx) -> str:
    res = ctx.c_build.callgrind([low.kernel.name for low in ctx.lows])
    if res is None:
        return "valgrind is not installed: skipped."
    return callgrind_markdown(ctx.lows, res)


def callgrind_markdown(lows: list[Lowered], res: dict) -> str:
    def count(x):
        return "" if x is None else f"{x:.0f}"

    def ratio(a, b):
        return "" if a is None or b is None or b == 0 else f"{a / b:.2f}"

    rows = []
    for low in lows:
        r = res[low.kernel.name]
        rows.append([low.kernel.name, low.op_count, count(r.get("sg_d")), count(r.get("cas_d")),
                     ratio(r.get("cas_d"), r.get("sg_d")), count(r.get("sg_f")), count(r.get("cas_f")),
                     ratio(r.get("cas_f"), r.get("sg_f"))])
    both = {t: [r[f"cas_{t}"] / r[f"sg_{t}"] for r in res.values() if {f"cas_{t}", f"sg_{t}"} <= r.keys()]
            for t in "df"}
    rows.append(["**geometric mean**", "", "", "", gmean(both["d"]), "", "", gmean(both["f"])])
    return (f"Instructions executed per call (callgrind `Ir`, inclusive, over {CALLGRIND_CALLS} "
            "calls of the same build): deterministic, unlike the timings. *ratio* = CasADi / screwgen.\n\n"
            + table(HEADER, rows))


def _rel_err(a: np.ndarray, b: np.ndarray) -> float:
    if a.shape != b.shape:
        return float("inf")
    same = (a == b) | (np.isnan(a) & np.isnan(b))
    with np.errstate(invalid="ignore", over="ignore"):
        e = np.abs(a - b) / np.maximum(1.0, np.abs(b))
    e = np.where(same, 0.0, e)
    return float(np.max(e)) if e.size else 0.0


def _run(cmd: list[str], cwd: Path) -> str:
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-4000:]}")
    return p.stdout + p.stderr


#: The timing core every C driver of the bench includes (after ``#define POOL`` and <stdio.h>): the
#: method of the module docstring. A driver lists its timed loops as cells (name, variant, group,
#: loop; the cells of a group adjacent, their order rotated round by round) and calls time_cells();
#: each run prints ``time NAME VARIANT ROUND NS_PER_CALL``.
TIMING_C = r"""
/* -- timing (bench/c_kernels.py): CPU time of this thread, many short runs, interleaved -- */
#include <time.h>
typedef struct { const char *name, *variant; int group; void (*run)(long); long iters; } timed_t;
static double cpu_ns(void) { struct timespec t; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); return 1e9 * (double)t.tv_sec + (double)t.tv_nsec; }
static double clock_cost;  /* one cpu_ns() reading, taken off every run */
static double cpu_run(void (*run)(long), long iters) {
  run(POOL);  /* untimed: the code and the pool back in the caches after the other cells' runs */
  double t0 = cpu_ns();
  run(iters);
  return cpu_ns() - t0 - clock_cost;
}
static double median_of(double *x, int n) {
  for (int i = 1; i < n; i++) for (int j = i; j > 0 && x[j - 1] > x[j]; j--) { double t = x[j]; x[j] = x[j - 1]; x[j - 1] = t; }
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}
static void time_cells(timed_t *cell, int n, int runs, double run_ns) {
  double d[31];
  for (int i = 0; i < 31; i++) { double t0 = cpu_ns(); d[i] = cpu_ns() - t0; }
  clock_cost = median_of(d, 31);
  for (int c = 0; c < n; c++) {  /* iters: a multiple of POOL, one run about run_ns of CPU time */
    long iters = POOL;
    double t;
    while ((t = cpu_run(cell[c].run, iters)) < 0.25 * run_ns) iters *= 2;
    iters = (long)((double)iters * run_ns / (t > 0 ? t : 1) / POOL + 0.5) * POOL;
    cell[c].iters = iters > POOL ? iters : POOL;
  }
  for (int r = 0; r < runs; r++)
    for (int g = 0; g < n;) {  /* a group's cells, in an order rotated round by round */
      int m = 1;
      while (g + m < n && cell[g + m].group == cell[g].group) m++;
      for (int v = 0; v < m; v++) {
        timed_t *c = &cell[g + (v + r) % m];
        printf("time %s %s %d %.4f\n", c->name, c->variant, r, cpu_run(c->run, c->iters) / (double)c->iters);
      }
      g += m;
    }
}
"""

_MAIN = r"""
#define NBENCH ((int)(sizeof benches / sizeof benches[0]))
static const char *variants[@NV@] = {@VARIANTS@};
@TIMING@
static int find(const char *name) { for (int b = 0; b < NBENCH; b++) if (!strcmp(benches[b].name, name)) return b; return -1; }
int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "time";
  for (int b = 0; b < NBENCH; b++) benches[b].setup();
  if (!strcmp(mode, "dump")) { for (int b = 0; b < NBENCH; b++) benches[b].dump(); return 0; }
  if (!strcmp(mode, "cg")) {  /* cg CALLS kernel...: every variant CALLS times, for callgrind */
    long calls = argc > 2 ? atol(argv[2]) : 1000;
    for (int a = 3; a < argc; a++) { int b = find(argv[a]); if (b < 0) return 3; for (int v = 0; v < @NV@; v++) benches[b].run[v](calls); }
    return 0;
  }
  static timed_t cells[NBENCH * @NV@];
  for (int b = 0; b < NBENCH; b++)
    for (int v = 0; v < @NV@; v++) cells[b * @NV@ + v] = (timed_t){benches[b].name, variants[v], b, benches[b].run[v], 0};
  time_cells(cells, NBENCH * @NV@, argc > 2 ? atoi(argv[2]) : @RUNS@, @RUN_NS@);
  return 0;
}
"""


def driver_main(variants, runs: int = None, run_ns: float = None) -> str:
    """The driver's main() and the timing core: ``dump`` prints every variant's outputs, ``cg CALLS
    kernel...`` runs each variant CALLS times (for callgrind), and ``time [ROUNDS]`` (the default)
    times every kernel's variants by time_cells (ROUNDS, default RUNS, rounds over all kernels,
    RUN_NS of CPU time per run). Expects
    ``benches``, a ``bench_t`` array of {name, setup, run[], dump}, and POOL."""
    runs = RUNS if runs is None else runs
    run_ns = RUN_NS if run_ns is None else run_ns
    return (_MAIN.replace("@NV@", str(len(variants))).replace("@VARIANTS@", ", ".join(f'"{v}"' for v in variants))
            .replace("@TIMING@", TIMING_C).replace("@RUNS@", str(runs)).replace("@RUN_NS@", repr(run_ns)))


# -- the inline header: a call through screwgen.h vs the same kernel inlined from screwgen_inline.h ---
#: kernel -> (the state it updates in place, the call with STATE and IN for the pool's set j)
INLINE_CHAINS = {
    "se3_compose": (16, "sg_se3_compose(STATE, IN, STATE)"),   # H <- H H_j: a chain of poses
    "se3_inverse": (16, "sg_se3_inverse(STATE, STATE)"),       # H <- H^-1
    "se3_act": (3, "sg_se3_act(IN, STATE, STATE)"),            # p <- H_j p
    "twist_transform": (6, "sg_twist_transform(IN, STATE, STATE)"),  # T <- Ad_{H_j} T
}
INLINE_CFLAGS = ["-O2", "-march=x86-64-v3"]


def _inline_driver(lows, pool, header: str, tag: str) -> str:
    """A translation unit including ``header``: per kernel a loop ``loop_TAG_k(iters)`` that updates
    a state in place through the kernel (each call needs the previous one's result, so none can be
    skipped or hoisted; in-place use is part of every kernel's contract), and ``dump_TAG_k``."""
    L = [f'#include "{header}"', "#include <stdio.h>", "#include <string.h>", f"#define POOL {POOL}"]
    for low in lows:
        n = low.kernel.name
        size, call = INLINE_CHAINS[n]
        a = low.inputs[0][0]
        L.append(f"static const double {tag}_{n}_in[POOL][{a.shape.size}] = "
                 f"{{{', '.join(_array(v.reshape(-1)) for v in pool[n][0])}}};")
        L.append(f"static double {tag}_{n}_state[{size}];")
        body = call.replace("STATE", "s").replace("IN", f"{tag}_{n}_in[i & (POOL - 1)]")
        L.append(f"void loop_{tag}_{n}(long iters);")
        L.append(f"void loop_{tag}_{n}(long iters) {{ double s[{size}]; memcpy(s, {tag}_{n}_in[1], sizeof s);"
                 f" for (long i = 0; i < iters; i++) {{ {body}; }} memcpy({tag}_{n}_state, s, sizeof s); }}")
        L.append(f"void dump_{tag}_{n}(void);")
        L.append(f"void dump_{tag}_{n}(void) {{ loop_{tag}_{n}(POOL); printf(\"out {n} {tag}\");"
                 f" for (int e = 0; e < {size}; e++) printf(\" %.17g\", {tag}_{n}_state[e]); printf(\"\\n\"); }}")
    return "\n".join(L) + "\n"


def inline_measure(lows, c_files: dict[str, bytes], workdir: Path, cflags=INLINE_CFLAGS) -> dict:
    """Per kernel of INLINE_KERNELS: callgrind instructions and median ns per call of the loop that
    calls it through screwgen.h (``call``) and inlined from screwgen_inline.h (``inline``), and
    whether the two give the same outputs; every translation unit built with ``cflags``."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for rel, data in c_files.items():
        (workdir / Path(rel).name).write_bytes(data)
    lows = [low for low in lows if low.kernel.name in INLINE_CHAINS]
    pool = Build.draw_pool(lows, seed=20261223)
    (workdir / "inl.c").write_text(_inline_driver(lows, pool, "screwgen_inline.h", "inline"))
    (workdir / "lib.c").write_text(_inline_driver(lows, pool, "screwgen.h", "call"))
    names = [low.kernel.name for low in lows]
    main = ["#define _POSIX_C_SOURCE 199309L", "#include <stdio.h>", "#include <stdlib.h>", "#include <string.h>",
            f"#define POOL {POOL}", TIMING_C]
    for n in names:
        main.append(f"void loop_inline_{n}(long); void loop_call_{n}(long); void dump_inline_{n}(void); void dump_call_{n}(void);")
    main.append("typedef void (*loop_t)(long);")
    main.append("static const struct { const char *name; loop_t f[2]; void (*d[2])(void); } ks[] = {"
                + ", ".join(f'{{"{n}", {{loop_call_{n}, loop_inline_{n}}}, {{dump_call_{n}, dump_inline_{n}}}}}' for n in names) + "};")
    main.append(r"""
int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "time";
  int nk = (int)(sizeof ks / sizeof ks[0]);
  if (!strcmp(mode, "dump")) { for (int k = 0; k < nk; k++) { ks[k].d[0](); ks[k].d[1](); } return 0; }
  if (!strcmp(mode, "cg")) { long c = atol(argv[2]); for (int k = 0; k < nk; k++) { ks[k].f[0](c); ks[k].f[1](c); } return 0; }
  static timed_t cells[2 * (sizeof ks / sizeof ks[0])];
  for (int k = 0; k < nk; k++) {
    cells[2 * k] = (timed_t){ks[k].name, "call", k, ks[k].f[0], 0};
    cells[2 * k + 1] = (timed_t){ks[k].name, "inline", k, ks[k].f[1], 0};
  }
  time_cells(cells, 2 * nk, argc > 2 ? atoi(argv[2]) : @RUNS@, @RUN_NS@);
  return 0;
}""".replace("@RUNS@", str(RUNS)).replace("@RUN_NS@", repr(RUN_NS)))
    (workdir / "inline_main.c").write_text("\n".join(main) + "\n")
    objs = []
    for s in ("screwgen.c", "inl.c", "lib.c", "inline_main.c"):
        _run([CC, *cflags, "-c", s, "-o", s[:-2] + ".o"], workdir)
        objs.append(s[:-2] + ".o")
    _run([CC, *cflags, *objs, "-o", "inline_bench", "-lm"], workdir)
    exe = workdir / "inline_bench"
    out = dumped_outputs(_run([str(exe), "dump"], workdir))
    same = {n: float(np.max(np.abs(out[(n, "inline")] - out[(n, "call")]) / np.maximum(1, np.abs(out[(n, "call")]))))
            for n in names}
    ns = steady(timed_runs([str(exe)], workdir))
    incl = callgrind_inclusive([str(exe), "cg", str(CALLGRIND_CALLS)], workdir, "inline")
    ir = None if incl is None else {(n, v): incl[f"loop_{v}_{n}"] / CALLGRIND_CALLS for n in names
                                    for v in ("call", "inline") if f"loop_{v}_{n}" in incl}
    return {"names": names, "same": same, "ns": {k: statistics.median(v) for k, v in ns.items()}, "ir": ir,
            "ops": {low.kernel.name: low.op_count for low in lows}, "cflags": list(cflags)}


def inline_markdown(res: dict) -> str:
    rows = []
    ir, ns = res["ir"] or {}, res["ns"]
    for n in res["names"]:
        def c(v):
            return f"{ir[(n, v)]:.0f}" if (n, v) in ir else ""
        rows.append([n, res["ops"][n], c("call"), c("inline"), f"{ns[(n, 'call')]:.2f}", f"{ns[(n, 'inline')]:.2f}",
                     f"{ns[(n, 'call')] / ns[(n, 'inline')]:.2f}", f"{res['same'][n]:.0e}"])
    return ("A user's loop that updates a state in place through a kernel (H ← H H_j, H ← H⁻¹, p ← H_j p, "
            f"T ← Ad_(H_j) T over a pool of {POOL} random rigid transforms: each call needs the previous one's result), "
            "once through `screwgen.h` (a call into screwgen.c, another translation unit) and once with the kernel "
            f"inlined from `screwgen_inline.h`; every translation unit `{' '.join(res['cflags'])}`. Instructions per "
            f"iteration (callgrind, the loop's own included) and ns per iteration ({method('two builds')}); "
            "*max rel. diff.*: the two final states (FMA contraction may round an inlined kernel differently).\n\n"
            + table(["kernel", "ops", "instr. (call)", "instr. (inline)", "ns (call)", "ns (inline)", "call / inline",
                     "max rel. diff."], rows))


#: the second build of the inline section: gcc's straight-line vectoriser off, which packs pairs of
#: rows of the row-major 4x4 into vector registers at the cost of shuffles
NO_SLP = ["-fno-tree-slp-vectorize"]


def inline_section(ctx) -> str:
    c_files = {r: d for r, d in ctx.files.items() if r.startswith("c/")}
    both = inline_markdown(inline_measure(ctx.lows, c_files, ctx.workdir / "inline"))
    plain = inline_markdown(inline_measure(ctx.lows, c_files, ctx.workdir / "inline_no_slp", INLINE_CFLAGS + NO_SLP))
    return (both + f"\n\nThe same two builds with `{' '.join(INLINE_CFLAGS + NO_SLP)}` (gcc's straight-line "
            "vectoriser off: it packs pairs of rows of the row-major 4×4 into vector registers, and a column of "
            "R is every fourth number, so the packing costs shuffles):\n\n" + plain.split("\n\n", 1)[1])
