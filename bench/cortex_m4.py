"""Generated float kernels on an emulated Cortex-M4 (QEMU's ``mps2-an386``, which has the M4's
single-precision FPU), compared with the same program on the host; instructions per call and flash.

One driver program is generated for a generated tree ``DIR/c/NAME.{h,c}`` and a list of kernels.
For each kernel it holds a few input sets (random valid arguments from ``bench.inputs``, rounded to
float and written as exact hexadecimal float literals, so both builds read the same bits) and:

- prints the float kernel's outputs on every set as bit patterns; on the host it also prints the
  double kernel's outputs on the same inputs (the float results' reference);
- on the M4 only, counts instructions: the SysTick counter under ``-icount shift=0`` (one guest
  instruction = one nanosecond of virtual time, SysTick ticks at the 25 MHz processor clock, so one tick
  per 40 instructions, calibrated at run time on a loop of known length). A loop calls the kernel
  CALLS times through a volatile function pointer, and the same loop calling an empty function of
  the same signature is subtracted and its one instruction (``bx lr``) added back: the figure is
  the instructions executed inside the kernel, its return and libm calls included, per call, at a
  resolution of 2 x 40 / CALLS. These are instructions, not cycles: QEMU does not model the M4's
  pipeline (a VDIV.F32 takes 14 cycles on silicon, 1 here).

The M4 build is ``arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16``
with newlib's libm and a startup and linker script of our own (bench/m4/); output goes through
semihosting (SYS_WRITE0), the exit status through SYS_EXIT. The host build is ``cc`` with the same
C flags. Both use ``-std=c99``, under which GCC does not contract a*b + c into an FMA, so the two
differ only by their libm (newlib's sinf/cosf/atan2f/sqrtf vs glibc's).

Flash per kernel: the size of ``PREFIX_k_f`` in the driver's ELF (``nm --size-sort -S``), and what
one kernel adds to a minimal firmware (a program calling only that kernel, with ``--gc-sections``,
minus the same program calling nothing): the latter includes the libm functions it pulls in.

Any generated tree, e.g. a robot's (``screwgen robot ... --name arm --out DIR``)::

    run = build_and_run(DIR, "arm", kernels, prefix="arm", firmware="all")
    errors(run)      # per kernel: M4 vs host and vs the double kernel, in float ulps
    markdown(run)    # the BENCHMARKS.md table
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import inputs

HERE = Path(__file__).resolve().parent
RUNTIME = HERE / "m4"
ROOT = HERE.parent
QEMU = "qemu-system-arm"
BOARD = "mps2-an386"
ARM_CC = "arm-none-eabi-gcc"
ARM_NM = "arm-none-eabi-nm"
ARM_SIZE = "arm-none-eabi-size"
HOST_CC = os.environ.get("CC", "cc")
M4_FLAGS = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-ffunction-sections", "-fdata-sections"]
M4_LINK = ["-nostartfiles", "--specs=nosys.specs", "-Wl,--gc-sections", f"-T{RUNTIME / 'mps2_an386.ld'}"]
SETS = 8  # input sets per kernel by default, a power of two (the timing loop indexes them with a mask)
CALLS = 2048  # calls per instruction count
TICKS_WRAPPED = 0xFFFFFFFF  # m4_platform.h: SysTick, 24 bits, went through 0 during a measurement
EMPTY_INSTRUCTIONS = 1  # the empty function subtracted is one `bx lr`, which a kernel's return also costs
QEMU_TIMEOUT = 120
PACKAGES = {QEMU: "qemu-system-arm", ARM_CC: "gcc-arm-none-eabi libnewlib-arm-none-eabi",
            ARM_NM: "binutils-arm-none-eabi", ARM_SIZE: "binutils-arm-none-eabi", HOST_CC: "gcc"}


def missing_tools() -> list[str]:
    """The programs this needs that are not on PATH, each with its Debian package."""
    return [f"{t} (apt-get install {PACKAGES[t]})" for t in (QEMU, ARM_CC, ARM_NM, ARM_SIZE, HOST_CC)
            if shutil.which(t) is None]


@dataclass
class M4Run:
    """The outputs of both builds, the instruction counts and the flash of one driver."""

    kernels: list
    prefix: str
    sets: int
    inputs: dict[str, list[np.ndarray]]  # kernel -> per input (SETS, size) float32
    m4: dict[str, list[np.ndarray]]  # kernel -> per output (SETS, size) float32
    host: dict[str, list[np.ndarray]]
    host_double: dict[str, list[np.ndarray]]  # float64
    instructions: dict[str, float]
    instructions_per_tick: float
    function_bytes: dict[str, int]
    firmware_bytes: dict[str, int] = field(default_factory=dict)  # the kernels named by firmware=


# -- the driver -------------------------------------------------------------------------------
def _f32(x: float) -> str:
    return float(x).hex() + "f"


def _table(ctype: str, name: str, rows: np.ndarray) -> str:
    body = ", ".join("{" + ", ".join(_f32(v) for v in r) + "}" for r in rows)
    return f"static const {ctype} {name}[SETS][{rows.shape[1]}] = {{{body}}};"


def driver_source(kernels, prefix: str, header: str, data: dict[str, list[np.ndarray]]) -> str:
    """The generated driver: per kernel its input tables and a function printing its outputs and
    counting its instructions; bench_main() calls them in turn. ``data[k]`` holds, per input of
    kernel k, an array (sets, size) of float32, the number of sets a power of 2."""
    sets = next(iter(data.values()))[0].shape[0]
    if sets & (sets - 1):
        raise ValueError(f"cortex_m4: the number of input sets must be a power of 2, not {sets}")
    L = ["/* Generated by bench/cortex_m4.py: every float kernel on fixed inputs, and its instruction",
         "   count where the platform has a counter. Do not edit. */",
         '#include "m4_platform.h"', f'#include "{header}"', "",
         f"#define SETS {sets}", f"#define CALLS {CALLS}u", ""]
    for k in kernels:
        L += _kernel_part(k, prefix, data[k.name])
    L += ["", "int bench_main(void) {", "  emit_calibration();"]
    L += [f"  run_{k.name}();" for k in kernels]
    L += ['  emit("done\\n");', "  return 0;", "}"]
    return "\n".join(L) + "\n"


def _kernel_part(k, prefix: str, rows: list[np.ndarray]) -> list[str]:
    """Kernel k's tables, its empty twin, its timing loop and run_k()."""
    n, fn = k.name, f"{prefix}_{k.name}"
    ins = [f"in_{n}_{i}" for i in range(len(k.inputs))]
    outs = [f"out_{n}_{i}" for i in range(len(k.outputs))]
    L = [_table("float", name, r) for name, r in zip(ins, rows)]
    L += [f"static float {name}[{a.shape.size}];" for name, a in zip(outs, k.outputs)]
    params = _params(k)
    L.append(f"typedef void (*fn_{n})({', '.join(params)});")
    L.append(f"static void empty_{n}({', '.join(params)}) {{ "
             + " ".join(f"(void){p.split('*')[-1]};" for p in params) + " }")
    args_j = ", ".join([f"{x}[j]" for x in ins] + outs)
    # a volatile pointer: the compiler can neither inline the call nor hoist it out of the loop
    L.append(f"static uint32_t loop_{n}(fn_{n} volatile f) {{ ticks_start();"
             f" for (uint32_t i = 0; i < CALLS; i++) {{ uint32_t j = i & (SETS - 1); f({args_j}); }}"
             " return ticks_elapsed(); }")
    L += [f"static void run_{n}(void) {{", "  for (int j = 0; j < SETS; j++) {",
          f"    {fn}_f({args_j});", f'    emit("f {n} "); emit_u32((uint32_t)j);']
    L += [f"    for (int e = 0; e < {a.shape.size}; e++) emit_f32_bits({name}[e]);" for name, a in zip(outs, k.outputs)]
    L += ['    emit("\\n");', "#ifdef M4_HOST", *_double_on_host(k, fn, ins), "#endif", "  }",
          "  if (timing_available()) {",
          f"    uint32_t t = loop_{n}({fn}_f), t0 = loop_{n}(empty_{n});",
          f'    emit("t {n} "); emit_u32(t); emit_u32(t0); emit("\\n");', "  }", "}"]
    return L


def _double_on_host(k, fn: str, ins: list[str]) -> list[str]:
    """Host only: the double kernel on input set j, widened from the float tables, printed."""
    L = ["    {"]
    for i, (name, a) in enumerate(zip(ins, k.inputs)):
        L.append(f"      double x{i}[{a.shape.size}];")
        L.append(f"      for (int e = 0; e < {a.shape.size}; e++) x{i}[e] = (double){name}[j][e];")
    L += [f"      double y{i}[{a.shape.size}];" for i, a in enumerate(k.outputs)]
    L.append(f"      {fn}({', '.join([f'x{i}' for i in range(len(ins))] + [f'y{i}' for i in range(len(k.outputs))])});")
    L.append(f'      emit("d {k.name} "); emit_u32((uint32_t)j);')
    L += [f"      for (int e = 0; e < {a.shape.size}; e++) emit_f64(y{i}[e]);" for i, a in enumerate(k.outputs)]
    return L + ['      emit("\\n");', "    }"]


def _params(k) -> list[str]:
    """The float kernel's parameters, named a0.. (inputs) and r0.. (outputs)."""
    return [f"const float *a{i}" for i in range(len(k.inputs))] + [f"float *r{i}" for i in range(len(k.outputs))]


# -- building and running ---------------------------------------------------------------------
def _run(cmd, cwd: Path, timeout: float = 300) -> str:
    p = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-4000:]}")
    return p.stdout


def _sources(c_dir: Path, name: str) -> tuple[Path, Path]:
    c_dir = Path(c_dir).resolve()
    src, hdr = c_dir / "c" / f"{name}.c", c_dir / "c" / f"{name}.h"
    for f in (src, hdr):
        if not f.is_file():
            raise ValueError(f"cortex_m4: generated tree {c_dir} has no c/{f.name}")
    return src, hdr


def draw_inputs(kernels, sets: int = SETS, seed: int = 20261215) -> dict[str, list[np.ndarray]]:
    """``sets`` valid input sets per kernel, rounded to float32; per input an array (sets, size)."""
    rng = np.random.default_rng(seed)
    return {k.name: [b.reshape(sets, -1).astype(np.float32) for b in inputs.batches(k, sets, rng)]
            for k in kernels}


def build_and_run(gen_dir, name: str, kernels, prefix: str = "sg", workdir=None, sets: int = SETS,
                  seed: int = 20261215, firmware=()) -> M4Run:
    """Build the driver for the float kernels ``kernels`` of ``gen_dir/c/name.{h,c}`` for the M4
    and the host, run both, and parse their outputs; ``firmware`` names the kernels whose
    firmware footprint to measure as well (``"all"``: every one)."""
    if not kernels:
        raise ValueError("cortex_m4: no kernels given")
    src, hdr = _sources(gen_dir, name)
    missing = missing_tools()
    if missing:
        raise RuntimeError("cortex_m4: missing " + ", ".join(missing))
    with tempfile.TemporaryDirectory(prefix="screwgen-m4-") as tmp:
        wd = Path(workdir) if workdir is not None else Path(tmp)
        wd.mkdir(parents=True, exist_ok=True)
        data = draw_inputs(kernels, sets, seed)
        (wd / "driver.c").write_text(driver_source(kernels, prefix, hdr.name, data))
        inc = [f"-I{RUNTIME}", f"-I{hdr.parent}"]
        m4_cc, host_cc = [ARM_CC, *M4_FLAGS, *CFLAGS, *inc], [HOST_CC, *CFLAGS, "-DM4_HOST", *inc]
        # the two builds of the kernels take most of the time: side by side
        _run_all([[*m4_cc, "-c", src, "-o", wd / "kernels_m4.o"], [*host_cc, "-c", src, "-o", wd / "kernels_host.o"]], wd)
        elf, host = wd / "driver.elf", wd / "driver_host"
        common = [RUNTIME / "bench_io.c", wd / "driver.c"]
        _run_all([[*m4_cc, *M4_LINK, RUNTIME / "m4_runtime.c", *common, wd / "kernels_m4.o", "-lm", "-o", elf],
                  [*host_cc, RUNTIME / "host_runtime.c", *common, wd / "kernels_host.o", "-lm", "-o", host]], wd)
        m4_text = run_qemu(elf, wd)
        host_text = _run([host], wd)
        fbytes = function_sizes(elf, [f"{prefix}_{k.name}_f" for k in kernels])
        chosen = [k for k in kernels if firmware == "all" or k.name in firmware]
        footprints = _footprint(wd / "kernels_m4.o", hdr, prefix, chosen, wd) if chosen else {}
    m4 = parse(m4_text, kernels)
    hst = parse(host_text, kernels)
    cal = [int(x) for x in m4_text.split("calibration", 1)[1].split("\n", 1)[0].split()]
    per_tick = 2 * (cal[2] - cal[0]) / (cal[3] - cal[1])
    wrapped = [n for n, ts in m4["t"].items() if TICKS_WRAPPED in ts]
    if wrapped:
        raise RuntimeError(f"cortex_m4: the tick counter wrapped for {', '.join(wrapped)}: lower CALLS")
    instr = {n: per_tick * (t - t0) / CALLS + EMPTY_INSTRUCTIONS for n, (t, t0) in m4["t"].items()}
    return M4Run(kernels=list(kernels), prefix=prefix, sets=sets, inputs=data, m4=m4["f"], host=hst["f"],
                 host_double=hst["d"], instructions=instr, instructions_per_tick=per_tick,
                 function_bytes={k.name: fbytes[f"{prefix}_{k.name}_f"] for k in kernels},
                 firmware_bytes=footprints)


def _footprint(obj: Path, hdr: Path, prefix: str, kernels, wd: Path) -> dict[str, int]:
    """Flash (text + data bytes) each float kernel adds to a minimal firmware, libm included."""
    def size(function: str) -> int:
        # the function's address into a volatile: linked, never called; the baseline stores
        # bench_main's address instead, so the two programs differ by the kernel alone
        (wd / "one.c").write_text(f'#include "{hdr.name}"\n#include "m4_platform.h"\n'
                                  "static volatile uintptr_t keep;\n"
                                  f"int bench_main(void) {{ keep = (uintptr_t){function}; return 0; }}\n")
        elf = wd / "one.elf"
        _run([ARM_CC, *M4_FLAGS, *CFLAGS, f"-I{RUNTIME}", f"-I{hdr.parent}", *M4_LINK,
              RUNTIME / "m4_runtime.c", wd / "one.c", obj, "-lm", "-o", elf], wd)
        text, data = _run([ARM_SIZE, elf], wd).splitlines()[1].split()[:2]
        return int(text) + int(data)

    base = size("bench_main")
    return {k.name: size(f"{prefix}_{k.name}_f") - base for k in kernels}


def _run_all(cmds, cwd: Path) -> None:
    """Run commands concurrently; raise with the first failure's output."""
    procs = [(cmd, subprocess.Popen([str(c) for c in cmd], cwd=cwd, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True)) for cmd in cmds]
    done = [(cmd, p, *p.communicate()) for cmd, p in procs]
    for cmd, p, out, err in done:
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n{out[-2000:]}\n{err[-4000:]}")


def run_qemu(elf: Path, wd: Path) -> str:
    """Run ``elf`` on the emulated board; semihosting output goes to a file, returned as text."""
    out = wd / "semihosting.txt"
    out.unlink(missing_ok=True)
    cmd = [QEMU, "-M", BOARD, "-nographic", "-monitor", "none", "-serial", "none",
           "-chardev", f"file,id=sh0,path={out}", "-semihosting-config", "enable=on,target=native,chardev=sh0",
           "-icount", "shift=0", "-kernel", elf]
    p = subprocess.run([str(c) for c in cmd], cwd=wd, capture_output=True, text=True, timeout=QEMU_TIMEOUT)
    text = out.read_text() if out.exists() else ""
    if p.returncode != 0 or not text.rstrip().endswith("done"):
        raise RuntimeError(f"{QEMU} exited with {p.returncode}; its output ends with:\n{text[-1500:]}\n{p.stderr[-1500:]}")
    return text


def parse(text: str, kernels) -> dict[str, dict]:
    """``f`` float outputs (bits), ``d`` double outputs, ``t`` tick counts, per kernel."""
    sizes = {k.name: [a.shape.size for a in k.outputs] for k in kernels}
    rows: dict[str, dict[str, list]] = {"f": {}, "d": {}, "t": {}}
    for line in text.splitlines():
        parts = line.split()
        if not parts or parts[0] not in rows:
            continue
        kind, n, vals = parts[0], parts[1], parts[2:]
        if kind == "t":
            rows["t"][n] = (int(vals[0]), int(vals[1]))
        elif kind == "f":
            rows["f"].setdefault(n, []).append(np.array([int(v, 16) for v in vals[1:]], np.uint32).view(np.float32))
        else:
            rows["d"].setdefault(n, []).append(np.array([float(v) for v in vals[1:]]))
    out: dict[str, dict] = {"t": rows["t"], "f": {}, "d": {}}
    for kind in ("f", "d"):
        for n, sets in rows[kind].items():
            flat = np.stack(sets)
            cuts = np.cumsum(sizes[n])[:-1]
            out[kind][n] = np.split(flat, cuts, axis=1)
    return out


def function_sizes(elf: Path, names: list[str]) -> dict[str, int]:
    """Bytes of each function in ``elf`` (``nm -S``; Thumb literal pools are inside)."""
    text = _run([ARM_NM, "--size-sort", "-S", elf], elf.parent)
    sizes = {}
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 4:
            sizes[parts[3]] = int(parts[1], 16)
    missing = [n for n in names if n not in sizes]
    if missing:
        raise RuntimeError(f"cortex_m4: {elf.name} has no {', '.join(missing)}")
    return {n: sizes[n] for n in names}


# -- comparing --------------------------------------------------------------------------------
def ulp_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Number of float32 values between a and b (0 if equal, both NaN or ±0; inf if one is NaN)."""
    a, b = np.asarray(a, np.float32), np.asarray(b, np.float32)

    def ordered(x):
        i = x.view(np.int32).astype(np.int64)
        return np.where(i < 0, -(i & 0x7FFFFFFF), i)

    d = np.abs(ordered(a) - ordered(b)).astype(float)
    na, nb = np.isnan(a), np.isnan(b)
    return np.where(na & nb, 0.0, np.where(na | nb, np.inf, d))


def scaled_ulps(a: np.ndarray, b: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """|a - b| in float ulps of the output's magnitude: the spacing of float32 at max |ref| over
    each row (an output argument on one input set), so an entry that cancels to near zero is
    judged at the scale of the array it belongs to."""
    a64, b64 = np.asarray(a, float), np.asarray(b, float)
    scale = np.max(np.abs(np.asarray(ref, float)), axis=-1, keepdims=True)
    spacing = np.spacing(np.maximum(scale, np.finfo(np.float32).tiny).astype(np.float32)).astype(float)
    with np.errstate(invalid="ignore"):
        return np.where(a64 == b64, 0.0, np.abs(a64 - b64) / spacing)


def errors(run: M4Run) -> dict[str, dict[str, float]]:
    """Per kernel, the largest: M4 vs host float (raw and scaled ulps), and each float result vs
    the host's double kernel (scaled ulps)."""
    res = {}
    for k in run.kernels:
        n = k.name
        m4, host, dbl = run.m4[n], run.host[n], run.host_double[n]
        res[n] = {
            "raw": max(float(ulp_distance(x, y).max()) for x, y in zip(m4, host)),
            "m4_host": max(float(scaled_ulps(x, y, y).max()) for x, y in zip(m4, host)),
            "m4_double": max(float(scaled_ulps(x, d, d).max()) for x, d in zip(m4, dbl)),
            "host_double": max(float(scaled_ulps(y, d, d).max()) for y, d in zip(host, dbl)),
            "bitwise": all(np.array_equal(x.view(np.uint32), y.view(np.uint32)) for x, y in zip(m4, host)),
        }
    return res


# -- the bench section ------------------------------------------------------------------------
#: The kernels the section's table starts with; every other chapter kernel follows.
HEADLINE = ("se3_compose", "se3_inverse", "se3_act", "se3_adjoint", "so3_exp", "se3_log")


def markdown(run: M4Run, ops: dict[str, int] | None = None) -> str:
    from .report import table
    err = errors(run)
    order = sorted(run.kernels, key=lambda k: (HEADLINE.index(k.name) if k.name in HEADLINE else len(HEADLINE)))
    rows = []
    for k in order:
        n, e = k.name, err[k.name]
        rows.append([n, "" if ops is None else ops.get(n, ""), f"{run.instructions[n]:.0f}", run.function_bytes[n],
                     run.firmware_bytes.get(n, ""), "yes" if e["bitwise"] else "no",
                     f"{e['m4_host']:.2g}", f"{e['m4_double']:.2g}", f"{e['host_double']:.2g}"])
    worst = max(err.values(), key=lambda e: e["m4_host"])
    worst_name = next(n for n, e in err.items() if e is worst)
    bitwise = sum(e["bitwise"] for e in err.values())
    return (
        f"The float kernels (`{run.prefix}_k_f`) on QEMU's `{BOARD}` (Cortex-M4 with its FPU), built with "
        f"`{ARM_CC} {' '.join(M4_FLAGS)} {' '.join(CFLAGS[:2])}` and newlib's libm, and the same program built "
        f"for the host with `{HOST_CC}`; {run.sets} random valid input sets per kernel, the same float bits on "
        "both.\n\n"
        f"*instructions/call*: SysTick under `-icount shift=0` ({run.instructions_per_tick:.2f} instructions "
        f"per tick, calibrated on a loop of known length), {CALLS} calls through a volatile function pointer "
        "minus the same loop calling an empty function (`bx lr`, added back): instructions executed inside "
        "the kernel, its return and libm included (instructions, not cycles: a `vdiv.f32` counts 1, "
        "takes 14 cycles on silicon). *function bytes*: `nm -S` of the kernel (one that tail-calls another kernel is a few bytes); *firmware bytes*: "
        "what a program calling only that kernel adds over one calling nothing (`--gc-sections`, libm "
        "included). *M4 = host*: bitwise equal on every set; *M4 vs host*: the largest |M4 − host| in "
        "float ulps of the output's largest magnitude (an entry that cancels to near zero is judged at its "
        "array's scale: counted in its own ulps, a sign change around 0 would be 10⁹ of them); the last "
        "two columns compare each float result with the host's double kernel on the same inputs, in the "
        "same unit.\n\n"
        + table(["kernel", "ops", "instructions/call", "function bytes", "firmware bytes", "M4 = host",
                 "M4 vs host (ulps)", "M4 vs double", "host vs double"], rows)
        + f"\n\n{bitwise} of {len(err)} kernels give bitwise the same floats on the M4 as on the host; the "
        f"largest difference is {worst['m4_host']:.2g} ulps of the output's magnitude ({worst_name}). The "
        "builds differ only by libm (newlib vs glibc): a kernel that calls no libm function but the "
        "correctly rounded ones (sqrtf, fmaxf, ...) is bitwise equal, which tests/test_cortex_m4.py checks."
    )


def section(ctx) -> str:
    """The chapter's float kernels, as rendered in this run (the bench section)."""
    from screwgen.codegen.output.generate import CHAPTER_TARGET
    missing = missing_tools()
    if missing:
        return "Skipped: missing " + ", ".join(missing) + "."
    tree = ctx.workdir / "m4"
    for rel, data in ctx.files.items():
        if rel.startswith("c/"):
            (tree / rel).parent.mkdir(parents=True, exist_ok=True)
            (tree / rel).write_bytes(data)
    run = build_and_run(tree, CHAPTER_TARGET.name, ctx.kernels, CHAPTER_TARGET.prefix, workdir=tree / "build",
                        firmware="all")
    return markdown(run, {low.kernel.name: low.op_count for low in ctx.lows})
