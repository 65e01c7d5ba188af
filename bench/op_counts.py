"""Operations after CSE: ours (``lower(k).op_count``) beside CasADi's for the same Function.

CasADi's number is the count of arithmetic instructions in the SX Function's algorithm: every
instruction except OP_INPUT / OP_OUTPUT / OP_CONST / OP_PARAMETER (reading an input, writing an
output, loading a constant). ``f.n_instructions()`` includes those, and is shown too.
"""
from __future__ import annotations

import casadi as ca

from screwgen.codegen.lowering import Lowered

#: The chapter's operation-count targets.
TARGETS = {"se3_compose": 63, "se3_inverse": 18, "se3_act": 18, "se3_adjoint": 27}

_NOT_ARITHMETIC = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER}


def casadi_arithmetic(f: ca.Function) -> int:
    return sum(1 for k in range(f.n_instructions()) if f.instruction_id(k) not in _NOT_ARITHMETIC)


def measure(lows: list[Lowered], casadi_functions: dict[str, ca.Function]) -> list[dict]:
    rows = []
    for low in lows:
        name = low.kernel.name
        f = casadi_functions[name]
        target = TARGETS.get(name)
        rows.append({"kernel": name, "ours": low.op_count, "casadi": casadi_arithmetic(f),
                     "casadi_instr": f.n_instructions(), "target": target,
                     "pass": None if target is None else low.op_count <= target})
    return rows


def markdown(rows: list[dict]) -> str:
    from .report import table
    out = [[r["kernel"], r["ours"], r["casadi"], r["casadi_instr"],
            "" if r["target"] is None else f"≤ {r['target']}",
            "" if r["pass"] is None else ("PASS" if r["pass"] else "FAIL")] for r in rows]
    return table(["kernel", "ours (after CSE)", "CasADi arithmetic", "CasADi n_instructions", "target", ""], out)
