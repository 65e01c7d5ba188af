"""The sections of BENCHMARKS.md, in order: each a name (for ``--skip``), a title and a function
``run(ctx) -> markdown`` (ctx: bench.context.Context). A new section is one entry here plus its
module."""
from __future__ import annotations

import sys
import time
import traceback
from typing import Callable, NamedTuple

from . import (c_kernels, chapter_peers, claims, cortex_m4, dynamics, explog, forms, hardening, memory, numpy_batch,
               op_counts, peers, pinocchio_ref, regen, robot, scale, trig)


class Section(NamedTuple):
    name: str
    title: str
    run: Callable[[object], str]


def accuracy(ctx) -> str:
    from . import accuracy as acc  # imported here: it needs mpmath, and a failure is this section's
    return acc.main()


SECTIONS: tuple[Section, ...] = (
    Section("ops", "Operation counts after CSE", op_counts.section),
    Section("forms", "Forms", forms.section),
    Section("c", "Generated C vs CasADi's C code generator (ns/call)", c_kernels.section),
    Section("callgrind", "Instruction counts (callgrind)", c_kernels.callgrind_section),
    Section("inline", "The inline header: a call through screwgen.h vs the kernel inlined from screwgen_inline.h",
            c_kernels.inline_section),
    Section("explog", "exp and log: instructions per call beside CasADi's C and Pinocchio's C++ "
            "(-O2 -march=x86-64-v3)", explog.section),
    Section("chapter", "The eight chapter kernels beside every peer: instructions per call (-O2 -march=x86-64-v3)",
            chapter_peers.section),
    Section("trig", "sin and cos: the C runtime's sincos beside libm's (accuracy, instructions, latency and "
            "throughput, the Cortex-M4)", trig.section),
    Section("peers", "SymForce and wrenfold: the same SE(3) kernels", peers.section),
    Section("numpy", "NumPy batched throughput", numpy_batch.section),
    Section("memory", "NumPy broadcasting: peak memory", memory.section),
    Section("pinocchio", "Pinocchio (Python bindings) vs screwgen from Python", pinocchio_ref.section),
    Section("regen", "Regenerating every kernel", regen.section),
    Section("claims", "Proving the claims: make check on one core and on all, each claim against its budget",
            claims.section),
    Section("robot", "Robot chains: pose + J_s + J_b, screwgen's C vs CasADi's C (a careful SX chain, cse'd) and Pinocchio's C++",
            robot.section),
    Section("robot-cs-tick", "Robot kernels from (cos, sin) inputs, and one call per control tick", robot.cs_tick_section),
    Section("scale", "Robot generation against the chain's depth: CPU time, memory, operations, C compile time",
            scale.section),
    Section("dynamics", "Robot dynamics: the gravity torque, screwgen's C vs CasADi's C (the barycentric recursion "
            "by hand in SX, cse'd) and Pinocchio's C++", dynamics.section),
    Section("m4", "Cortex-M4 on an emulator: instructions per call, flash, float results vs the host",
            cortex_m4.section),
    Section("accuracy", "Accuracy", accuracy),
    Section("hardening", "Hardening: cases tried and failures, derivative errors near θ = 0", hardening.section),
)


def log(msg: str) -> None:
    print(f"[bench] {msg}", file=sys.stderr, flush=True)


def render(section: Section, ctx) -> str:
    """``## title`` and the section's markdown; a failure is reported in its place instead of
    losing the other sections."""
    t0 = time.perf_counter()
    log(f"{section.title} ...")
    try:
        body = section.run(ctx)
    except Exception:  # noqa: BLE001 - a benchmark failure is a result to report
        body = "**This section failed:**\n\n```\n" + traceback.format_exc()[-3000:] + "```"
    log(f"{section.title}: {time.perf_counter() - t0:.1f} s")
    return f"## {section.title}\n\n{body.strip()}\n"
