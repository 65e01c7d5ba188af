"""The eight chapter kernels most users call (se3_compose, se3_inverse, se3_act, se3_adjoint,
so3_exp, se3_exp, so3_log, se3_log) beside every peer that has them, in callgrind instructions per
call, every translation unit built with ``-O2 -march=x86-64-v3`` (bench/explog.py's flags):

- CasADi's C of the same Functions, from bench/c_kernels.py's Build (all eight);
- Pinocchio's C++ ``exp3``, ``log3``, ``exp6``, ``log6`` from bench/explog.py (its standard pool);
- SymForce's and wrenfold's C++ of the four SE(3) kernels, from bench/peers.py's generators and
  wrappers (the peers' environment; without it their columns are empty and the section says why).

Every variant's outputs on input set 0 are compared with screwgen's NumPy kernel before a count is
reported. The verdict per kernel: screwgen's count against the best peer's, at most 5 % above it;
so3_exp and se3_exp also against bench/targets.py's instruction targets.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import explog, inputs, peers
from .c_kernels import CALLGRIND_CALLS, Build, _rel_err, _run, callgrind_inclusive, dumped_outputs, numpy_reference, \
    row_major
from .report import table
from .targets import INSTRUCTION_TARGETS

SE3 = peers.KERNELS  # compose, inverse, act, adjoint
KERNELS = SE3 + ("so3_exp", "se3_exp", "so3_log", "se3_log")
CFLAGS = explog.CFLAGS
#: screwgen may be this much above the best peer and still PASS
SLACK = 1.05
PEERS = (("cas_d", "CasADi"), ("pin_d", "Pinocchio"), ("sf", "SymForce"), ("wf", "wrenfold"))
TOLERANCE = 1e-12
NO_SLP = ["-fno-tree-slp-vectorize"]


def _peer_counts(lows, c_files: dict, workdir: Path) -> tuple[dict, dict, str | None]:
    """SymForce's and wrenfold's counts of the SE(3) kernels (kernel -> {"sf", "wf", "sg"}), their
    errors, and why they are missing (None when measured)."""
    why = peers.unavailable()
    if why is not None:
        return {}, {}, why
    workdir.mkdir(parents=True, exist_ok=True)
    for rel, data in c_files.items():
        (workdir / Path(rel).name).write_bytes(data)
    lows = sorted((low for low in lows if low.kernel.name in SE3), key=lambda low: SE3.index(low.kernel.name))
    meta = peers.generate(workdir)
    rng = np.random.default_rng(20250)
    pool = {low.kernel.name: inputs.batches(low.kernel, peers.POOL, rng) for low in lows}
    exe = peers._build(workdir, lows, pool, Path(meta["gen_dir"]).name, cflags=CFLAGS)
    got = dumped_outputs(_run([str(exe), "dump"], workdir))
    errors = {}
    for low in lows:
        n, ref = low.kernel.name, numpy_reference(low, pool[low.kernel.name])
        errors[n] = {w: _rel_err(got[(n, w)] if w == "sg" else row_major(got[(n, w)], low), ref) for w in peers.IMPLS}
    incl = callgrind_inclusive([str(exe), "cg", str(CALLGRIND_CALLS), *SE3], workdir, "peers")
    if incl is None:
        return {}, errors, "valgrind is not installed"
    counts = {n: {w: incl[fn] / CALLGRIND_CALLS for w, fn in (("sg", f"sg_{n}"), ("sf", f"peer_sf_{n}"),
                                                              ("wf", f"peer_wf_{n}")) if fn in incl} for n in SE3}
    return counts, errors, None


def measure(lows, casadi_functions: dict, c_files: dict, workdir: Path) -> dict:
    """Per kernel: instructions per call of screwgen and each peer, and every variant's error."""
    workdir = Path(workdir)
    [ex] = explog.measure(lows, casadi_functions, c_files, workdir / "explog", pool_names=("standard",),
                          timing=False)
    se3_lows = [low for low in lows if low.kernel.name in SE3]
    build = Build(se3_lows, {low.kernel.name: casadi_functions[low.kernel.name] for low in se3_lows}, c_files,
                  workdir / "casadi", cflags=CFLAGS)
    build.compile()
    cas_errors = build.verify()
    cas = build.callgrind(list(SE3)) or {}
    # the same C without gcc's straight-line vectoriser: how much of a count is its shuffling of the
    # row-major 4x4 (a column of R is every fourth number)
    plain = Build(se3_lows, {low.kernel.name: casadi_functions[low.kernel.name] for low in se3_lows}, c_files,
                  workdir / "no_slp", cflags=CFLAGS + NO_SLP)
    plain.compile()
    no_slp = plain.callgrind(list(SE3)) or {}
    sfwf, sfwf_errors, why = _peer_counts(lows, c_files, workdir / "peers")
    ir, errors = {}, {}
    for n in KERNELS:
        if n in SE3:
            ir[n] = {"sg": cas.get(n, {}).get("sg_d"), "sg_no_slp": no_slp.get(n, {}).get("sg_d"),
                     "cas_d": cas.get(n, {}).get("cas_d"),
                     "sf": sfwf.get(n, {}).get("sf"), "wf": sfwf.get(n, {}).get("wf")}
            errors[n] = {"cas_d": cas_errors[n]["cas_d"], "sg": cas_errors[n]["sg_d"],
                         **{w: e for w, e in sfwf_errors.get(n, {}).items() if w != "sg"}}
        else:
            c = (ex["ir"] or {}).get(n, {})
            ir[n] = {"sg": c.get("sg_d"), "cas_d": c.get("cas_d"), "pin_d": c.get("pin_d")}
            e = ex["errors"][n]
            errors[n] = {"sg": e["sg_d"], "cas_d": e["cas_d"], "pin_d": max(e["pin_d"], e.get("pin_d all", 0.0))}
    return {"ir": ir, "errors": errors, "peers_missing": why, "ops": {low.kernel.name: low.op_count for low in lows}}


def verdict(sg: float | None, best: float | None) -> str:
    if sg is None or best is None:
        return ""
    return f"{'PASS' if sg <= SLACK * best else '**FAIL**'} ({sg / best:.2f})"


def markdown(res: dict) -> str:
    rows, bad = [], []
    for n in KERNELS:
        c = res["ir"][n]
        present = {w: c[w] for w, _ in PEERS if c.get(w) is not None}
        best = min(present, key=present.get) if present else None
        target = ""
        if n in INSTRUCTION_TARGETS and c.get("sg") is not None:
            target = f"≤ {INSTRUCTION_TARGETS[n]}: {'PASS' if c['sg'] <= INSTRUCTION_TARGETS[n] else '**FAIL**'}"
        rows.append([n, res["ops"][n], "" if c.get("sg") is None else f"{c['sg']:.0f}",
                     "" if c.get("sg_no_slp") is None else f"{c['sg_no_slp']:.0f}",
                     *["" if c.get(w) is None else f"{c[w]:.0f}" for w, _ in PEERS],
                     "" if best is None else dict(PEERS)[best], verdict(c.get("sg"), present.get(best)), target])
        bad += [f"{n} {w}" for w, e in res["errors"][n].items() if not e <= TOLERANCE]
    missing = res["peers_missing"]
    note = ("" if missing is None else
            f"\n\nSymForce and wrenfold were not measured here: {missing}. To measure them:\n\n```sh\n"
            f"{peers.setup_command()}\n```")
    return ("Instructions per call (callgrind `Ir`, inclusive, over "
            f"{CALLGRIND_CALLS} calls cycling through each pool) of the eight kernels a controller calls most, "
            f"every translation unit built with `{' '.join(CFLAGS)}`. Peers: CasADi's C of the same Functions "
            "(all eight), Pinocchio's C++ `exp3`/`exp6`/`log3`/`log6` (bench/explog.py's standard pool; its "
            "SE(3) products are Eigen expressions on `SE3` objects, not compared here), SymForce's and "
            "wrenfold's C++ of the four SE(3) kernels (bench/peers.py's formulation and wrappers; their "
            "generators have no matrix log in this formulation). *verdict*: screwgen at most "
            f"{SLACK - 1:.0%} above the best peer (ratio screwgen / best). The column `{' '.join(NO_SLP)}`: "
            "screwgen's C built without gcc's straight-line vectoriser, which packs pairs of rows of H into "
            "vector registers; in the row-major 4×4 a column of R is every fourth number, so the packing "
            "costs shuffles (the peers' wrappers receive Eigen's column-major copies, whose columns are "
            "contiguous). The SE(3) kernels' C is one expression per output entry, each sum associated "
            "once by the lowering: nothing in it chooses the vectoriser's packing, so where its shuffles "
            "cost more than they save (se3_act) the floor is the layout's, and a compiler flag of the "
            "user's, not the printed C, moves it.\n\n"
            + table(["kernel", "ops", "screwgen", f"screwgen `{' '.join(NO_SLP)}`", *[label for _, label in PEERS], "best peer", "verdict",
                     "target"], rows)
            + "\n\nBefore any count: " + ("every variant agrees with screwgen's NumPy kernel (≤ 1e-12 relative)."
                                          if not bad else "**MISMATCH**: " + ", ".join(bad) + ".")
            + note)


def section(ctx) -> str:
    c_files = {r: d for r, d in ctx.files.items() if r.startswith("c/")}
    return markdown(measure(ctx.lows, ctx.casadi_functions, c_files, ctx.workdir / "chapter"))
