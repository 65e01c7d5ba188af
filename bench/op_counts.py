"""Operations after CSE: ours (``lower(k).op_count``) beside CasADi's for the same Function.

CasADi's number is the count of arithmetic instructions in the SX Function's algorithm: every
instruction except OP_INPUT / OP_OUTPUT / OP_CONST / OP_PARAMETER (reading an input, writing an
output, loading a constant). ``f.n_instructions()`` includes those, and is shown too.
"""
from __future__ import annotations

import casadi as ca
import sympy as sp

from screwgen.codegen.lowering import Lowered, cse

from .targets import MAIN_BRANCH_TARGETS, TARGETS


def main_branch_ops(low: Lowered) -> int:
    """Operations of the general branch alone: every Piecewise replaced by its last (general)
    branch, then the same CSE as the kernel's."""
    flat = [e.replace(lambda z: isinstance(z, sp.Piecewise), lambda z: z.args[-1].expr)
            for _, m in low.kernel.symbolic().outputs for e in m]
    return cse(flat)[0]

_NOT_ARITHMETIC = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER}


def casadi_arithmetic(f: ca.Function) -> int:
    return sum(1 for k in range(f.n_instructions()) if f.instruction_id(k) not in _NOT_ARITHMETIC)


def measure(lows: list[Lowered], casadi_functions: dict[str, ca.Function]) -> list[dict]:
    rows = []
    for low in lows:
        name = low.kernel.name
        f = casadi_functions[name]
        target = TARGETS.get(name)
        main = main_branch_ops(low) if _has_branch(low) else None
        counted = main if name in MAIN_BRANCH_TARGETS else low.op_count
        rows.append({"kernel": name, "ours": low.op_count, "main": main, "casadi": casadi_arithmetic(f),
                     "casadi_instr": f.n_instructions(), "target": target,
                     "pass": None if target is None else counted <= target})
    return rows


def _has_branch(low: Lowered) -> bool:
    return any(e.has(sp.Piecewise) for _, m in low.kernel.symbolic().outputs for e in m)


def section(ctx) -> str:
    return ("Ours is `lower(k).op_count` (+ − × ÷, calls, comparisons, as printed in the C comments). "
            "CasADi's is the number of arithmetic instructions in the algorithm of the same SX "
            "`casadi.Function` (all instructions except input, output and constant loads); "
            "`n_instructions()` counts those too and is shown for completeness.\n\n"
            + markdown(measure(ctx.lows, ctx.casadi_functions)))


def markdown(rows: list[dict]) -> str:
    from .report import table
    out = [[r["kernel"], r["ours"], "" if r["main"] is None else r["main"], r["casadi"], r["casadi_instr"],
            "" if r["target"] is None else f"≤ {r['target']}" + (" (general branch)" if r["kernel"] in MAIN_BRANCH_TARGETS else ""),
            "" if r["pass"] is None else ("PASS" if r["pass"] else "FAIL")] for r in rows]
    return table(["kernel", "ours (after CSE, all branches)", "general branch", "CasADi arithmetic",
                  "CasADi n_instructions", "target", ""], out)
