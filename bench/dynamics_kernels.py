"""Robot dynamics kernels (``screwgen robot ... --dynamics``): inverse dynamics, the mass matrix, the
bias torque, the Coriolis matrix, forward dynamics and a frame's J̇q̇, per robot in one executable
(bench/c_kernels.py's Build): screwgen's generated C (double and float), CasADi's C and Pinocchio's
C++ (bench/dynamics_pinocchio.py), after a check of every variant against Pinocchio's Python.

CasADi's C is, for every kernel, the recursions a careful user writes by hand in SX over the same
model (bench/dynamics_sx.py: Featherstone's RNEA and CRBA, the velocity recursion for J̇q̇, the bias
torque as that RNEA at q̈ = 0, the Coriolis matrix by Pinocchio's computeCoriolisMatrix algorithm,
forward dynamics by the articulated-body algorithm or CRBA + RNEA + an unrolled LTDL solve, whichever
has fewer operations), through ``casadi.cse``. The model
the SX is written over is the physical one: the lumped links' own inertias, not screwgen's regrouped
base parameters (bench/dynamics_sx.py).

Instructions per ns fall with a kernel's code size (the table's *sg code bytes*), and that is the
machine's front end, not the timing: a kernel is straight-line code run once per call, so each call
streams all of it through the core's instruction cache and op cache. A kernel larger than the
instruction cache (Panda's Coriolis matrix at -O2 on a core with 32 KiB: callgrind's cache model,
``--cache-sim=yes``, counts its misses per call in the hundreds, its float version's, just under
32 KiB, and the smaller kernels' near none) runs fewer instructions per ns than the others; neither
denormals (FTZ and DAZ change nothing), nor the pool, nor the statement schedule is the cause.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from screwgen.codegen.lowering import lower
from screwgen.codegen.output.generate import render
from screwgen.codegen.robots import robot as rb
from screwgen.codegen.robots import dynamics, kernels as robot_kernels
from screwgen.codegen.robots.target import command, target

from . import c_kernels, dynamics_pinocchio, dynamics_sx
from .c_kernels import code_bytes
from .op_counts import casadi_arithmetic
from .report import table
from .robot import ROBOT_DATA, pinocchio_coordinates
from .targets import (DYNAMICS_CASADI_RATIO as CASADI_RATIO, DYNAMICS_GENERATION_S, DYNAMICS_OPS_TARGETS as OPS_TARGETS,
                      DYNAMICS_PIN_SPEEDUP as PIN_FACTOR, DYNAMICS_SX_RATIO as SX_RATIO)

#: (label, URDF in example-robot-data, frame of the J̇q̇ kernel)
ROBOTS = (
    ("ur5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("panda", "panda_description/urdf/panda.urdf", "panda_hand"),
    ("talos_left_arm", "talos_data/robots/talos_left_arm.urdf", "gripper_left_fingertip_3_link"),
)
ROLES = ("inverse_dynamics", "mass_matrix", "bias_torque", "coriolis_matrix", "forward_dynamics", "bias_acceleration")


def featherstone_rnea(n: int) -> int:
    """RBDA table 10.1: (93n − 108) multiplications + (81n − 100) additions."""
    return 93 * n - 108 + 81 * n - 100


def featherstone_aba(n: int) -> int:
    """RBDA table 10.1: (224n − 327) multiplications + (205n − 248) additions."""
    return 224 * n - 327 + 205 * n - 248


class DynamicsCase:
    """One robot: its dynamics kernels lowered, the CasADi Functions, the compiled build."""

    def __init__(self, label: str, urdf: Path, frame: str, workdir: Path, pinocchio: bool = True):
        self.label, self.urdf, self.frame, self.workdir = label, Path(urdf), frame, Path(workdir)
        t0 = time.process_time()
        self.robot = rb.read(urdf)
        _, ids = robot_kernels.kernels(self.robot, [frame])
        ident = ids[frame]
        ks = {k.name: k for k in dynamics.kernels(self.robot, ids, robot_kernels.joint_vector(self.robot))}
        self.names = {"inverse_dynamics": "inverse_dynamics", "mass_matrix": "mass_matrix",
                      "bias_torque": "bias_torque", "coriolis_matrix": "coriolis_matrix",
                      "forward_dynamics": "forward_dynamics", "bias_acceleration": f"{ident}_bias_acceleration"}
        self.kernels = [ks[self.names[r]] for r in ROLES]
        self.lows = [lower(k) for k in self.kernels]
        self.generation_s = time.process_time() - t0
        self.target = target(self.robot, ids, command(urdf, self.robot, ids))
        tree, rides = dynamics.tree_of(self.robot, regroup=False)
        k, H = rides[self.robot.link_index(frame)]
        model = dynamics_sx.Model(tree)
        sx = dynamics_sx.functions(model, {r: self.names[r] for r in ("inverse_dynamics", "mass_matrix", "coriolis_matrix",
                                                                       "bias_acceleration")}, frame=(k, H))
        self.casadi = {self.names[r]: f for r, f in sx.items()}
        self.casadi["bias_torque"] = dynamics_sx.bias_function(model, "bias_torque")
        self.casadi["forward_dynamics"], self.forward_way, self.forward_ops = dynamics_sx.forward_function(
            model, "forward_dynamics")
        self.c_files = {r: d for r, d in render(self.kernels, self.target, self.lows).items() if r.startswith("c/")}
        self.pool = c_kernels.Build.draw_pool(self.lows)
        extra = None
        if pinocchio:
            extra = dynamics_pinocchio.variant(
                self.robot, self.urdf, {self.names[r]: r for r in ROLES}, self.pool,
                {low.kernel.name: tuple(a.name for a, _ in low.inputs) for low in self.lows}, self.workdir, frame)
        self.build = c_kernels.Build(self.lows, self.casadi, self.c_files, self.workdir, name=self.target.name,
                                     prefix=self.target.prefix, reference=self._reference, extra=extra)
        self.build.compile()

    def _reference(self, low, pool) -> np.ndarray:
        """Pinocchio's Python on input set 0, in screwgen's coordinates and layout."""
        import pinocchio as pin
        model = pin.buildModelFromUrdf(str(self.urdf))
        data = model.createData()
        A, config = pinocchio_coordinates(self.robot, model)
        args = {a.name: v[0].reshape(-1) for (a, _), v in zip(low.inputs, pool)}
        q = config(args["q"])
        v = A @ args["q_dot"] if "q_dot" in args else None
        if "g" in args:
            model.gravity.linear = args["g"]
        role = next(r for r, n in self.names.items() if n == low.kernel.name)
        if role == "inverse_dynamics":
            out = [A.T @ pin.rnea(model, data, q, v, A @ args["q_ddot"])]
        elif role == "bias_torque":
            out = [A.T @ pin.nonLinearEffects(model, data, q, v)]
        elif role == "coriolis_matrix":
            out = [A.T @ pin.computeCoriolisMatrix(model, data, q, v) @ A]
        elif role in ("mass_matrix", "forward_dynamics"):
            M = pin.crba(model, data, q)
            M = A.T @ (np.triu(M) + np.triu(M, 1).T) @ A
            if role == "mass_matrix":
                out = [M]
            else:
                out = [np.linalg.solve(M, args["tau"] - A.T @ pin.nonLinearEffects(model, data, q, v))]
        else:
            pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
            pin.updateFramePlacements(model, data)
            fid = model.getFrameId(self.frame)

            def wv(m):
                return np.r_[m.angular, m.linear]

            out = [wv(pin.getFrameAcceleration(model, data, fid, pin.WORLD)),
                   wv(pin.getFrameAcceleration(model, data, fid, pin.LOCAL)),
                   pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear]
        return np.concatenate([np.asarray(o, dtype=float).reshape(-1) for o in out])

    def measure(self) -> dict:
        names = [low.kernel.name for low in self.lows]
        return {"ops": {low.kernel.name: low.op_count for low in self.lows},
                "cas_ops": {n: casadi_arithmetic(self.casadi[n]) for n in names},
                "errors": self.build.verify(), "ns": self.build.time(), "noise": c_kernels.noise(self.build.samples),
                "ir": self.build.callgrind(names), "bytes": code_bytes(self.build, names)}


def verdict(ok: bool) -> str:
    return "PASS" if ok else "**FAIL**"


def markdown(rows: list[tuple[DynamicsCase, dict]]) -> str:
    head = ["robot", "kernel", "ops", "CasADi ops", "ops / CasADi", "target", "Ir sg / CasADi / Pinocchio",
            "Ir sg / CasADi (≤ 0.85)", "ns sg / CasADi / Pinocchio", "ns sg / CasADi (≤ 0.85)",
            "Pinocchio / sg: Ir", "Pinocchio / sg: ns (≥ 5)", "sg code bytes", "ns float sg / CasADi", "max rel. err. sg / CasADi / Pinocchio (float sg)"]
    body = []
    for case, m in rows:
        targets = dict(zip(("inverse_dynamics", "mass_matrix", "bias_acceleration"), OPS_TARGETS[case.label]))
        for role in ROLES:
            n = case.names[role]
            ops, cops = m["ops"][n], m["cas_ops"][n]
            ir, ns, err = (m["ir"] or {}).get(n, {}), m["ns"][n], m["errors"][n]
            t = targets.get(role)
            ops_txt = f"{ops / cops:.2f} {verdict(ops <= SX_RATIO * cops)}"
            tgt = "" if t is None else f"≤ {t} {verdict(ops <= t)}"
            if role == "forward_dynamics":
                tgt = f"Featherstone's ABA: {featherstone_aba(case.robot.n)} ops"
            elif role == "inverse_dynamics":
                tgt += f" (Featherstone: {featherstone_rnea(case.robot.n)})"
            irs = " / ".join("" if ir.get(v) is None else f"{ir[v]:.0f}" for v in ("sg_d", "cas_d", "pin_d"))
            ir_r = "" if not {"sg_d", "cas_d"} <= ir.keys() else \
                f"{ir['sg_d'] / ir['cas_d']:.2f} {verdict(ir['sg_d'] <= CASADI_RATIO * ir['cas_d'])}"
            nss = " / ".join("" if ns.get(v) is None else f"{ns[v]:.1f}" for v in ("sg_d", "cas_d", "pin_d"))
            ns_r = f"{ns['sg_d'] / ns['cas_d']:.2f} {verdict(ns['sg_d'] <= CASADI_RATIO * ns['cas_d'])}"
            pin = "" if "pin_d" not in ns else f"{ns['pin_d'] / ns['sg_d']:.1f} {verdict(ns['pin_d'] >= PIN_FACTOR * ns['sg_d'])}"
            pin_ir = "" if not {"sg_d", "pin_d"} <= ir.keys() else f"{ir['pin_d'] / ir['sg_d']:.1f}"
            errs = " / ".join(f"{err[v]:.0e}" for v in ("sg_d", "cas_d", "pin_d") if v in err) + f" ({err['sg_f']:.0e})"
            body.append([case.label, n, ops, cops, ops_txt, tgt, irs, ir_r, nss, ns_r, pin_ir, pin,
                         m.get("bytes", {}).get(n, ""),
                         f"{ns['sg_f']:.1f} / {ns['cas_f']:.1f}", errs])
    gen = ", ".join(f"{c.label} {c.generation_s:.1f} s" for c, _ in rows)
    fd_ways = "; ".join(f"{c.label}: {c.forward_way} (" + ", ".join(f"{w} {o}" for w, o in c.forward_ops.items())
                        + " ops)" for c, _ in rows)
    return ("Dynamics kernels, double unless marked, one executable per robot: screwgen's generated C, CasADi's C "
            "(the recursions written by hand in SX: RNEA, CRBA, the bias torque, Pinocchio's Coriolis algorithm, "
            f"forward dynamics by {fd_ways}, and J̇q̇) and Pinocchio's C++ "
            "(header only, `-O2 -DNDEBUG`: rnea, crba with its lower triangle filled, nonLinearEffects, "
            "computeCoriolisMatrix, aba (Panda: crba + nonLinearEffects reduced to its mimic coordinates and "
            "an LDLᵀ solve), frame accelerations after forwardKinematics(q, v, 0)). *ops*: arithmetic after "
            "CSE; *Ir*: callgrind instructions per call; "
            f"{c_kernels.method()}. *Pinocchio / sg* by instructions and by ns side by side: the bar (≥ 5) is "
            "on ns, and Pinocchio's C++ runs fewer instructions per ns than the straight-line C, so the two "
            "differ. *sg code bytes*: the double kernel's machine code (`nm -S`); straight-line code runs once per "
            "call, so a kernel beyond the core's 32 KiB instruction cache and its op cache runs fewer instructions per "
            "ns (bench/dynamics_kernels.py). Every variant was first checked on one input set "
            "against Pinocchio's Python (*max rel. err.*; UR5's URDF writes π/2 as 1.57079632679, which screwgen "
            f"snaps: 1e-11 there). CPU time to derive and lower the six kernels: {gen}.{spread_note(rows)}\n\n"
            + table(head, body))


def spread_note(rows) -> str:
    """One sentence: per build, the rounds kept and the largest interquartile range of the runs."""
    parts = [f"{c.label}: {m['noise']}" for c, m in rows if m.get("noise")]
    return (f" Timing, per executable (a round is left out when the machine ran it more than "
            f"{c_kernels.STEADY - 1:.0%} slower than its fastest tenth of rounds): " + "; ".join(parts) + ".") if parts else ""


#: the 7-DoF arms whose float kernels run on the emulated Cortex-M4, and their J̇q̇ frames
M4_ROBOTS = (
    ("panda", "panda_description/urdf/panda.urdf", "panda_hand"),
    ("talos_left_arm", "talos_data/robots/talos_left_arm.urdf", "gripper_left_fingertip_3_link"),
)
#: the kernels a torque controller runs every tick, summed
M4_TICK = ("gravity_torque", "inverse_dynamics", "mass_matrix", "bias_acceleration")


def m4_markdown(workdir: Path) -> str:
    """Each arm's float dynamics kernels on QEMU's Cortex-M4 (bench/cortex_m4.py): instructions per
    call and flash each, and the sum g + RNEA + M + J̇q̇ of a controller's tick."""
    from . import cortex_m4

    missing = cortex_m4.missing_tools()
    if missing:
        return "Skipped: missing " + ", ".join(missing) + "."
    return "\n\n".join(_m4_robot(workdir, *r) for r in M4_ROBOTS)


def _m4_robot(workdir: Path, label: str, rel: str, frame: str) -> str:
    from screwgen.codegen.output import generate as gen

    from . import cortex_m4

    ks, tgt, robot = rb.load(ROBOT_DATA / rel, [frame], dynamics=True)
    ident = dict(tgt.constants)["FRAMES"][frame]
    names = {"gravity_torque": "gravity_torque", "inverse_dynamics": "inverse_dynamics", "mass_matrix": "mass_matrix",
             "bias_torque": "bias_torque", "coriolis_matrix": "coriolis_matrix", "forward_dynamics": "forward_dynamics",
             "bias_acceleration": f"{ident}_bias_acceleration"}
    chosen = [k for k in ks if k.name in names.values()]
    out = workdir / "m4" / label
    gen.generate(chosen, out, tgt)
    run = cortex_m4.build_and_run(out, tgt.name, chosen, tgt.prefix, workdir=out / "build", firmware="all")
    err = cortex_m4.errors(run)
    rows = []
    for role, n in names.items():
        if n not in run.instructions:
            continue
        rows.append([n, f"{run.instructions[n]:.0f}", run.firmware_bytes.get(n, ""), f"{err[n]['m4_host']:.2g}",
                     f"{err[n]['m4_double']:.2g}"])
    tick = [names[r] for r in M4_TICK if names[r] in run.instructions]
    rows.append([" + ".join(tick), f"{sum(run.instructions[n] for n in tick):.0f}",
                 sum(run.firmware_bytes.get(n, 0) for n in tick), "", ""])
    return (f"{robot.name} ({robot.n} coordinates, frame {frame}), float kernels on QEMU's `{cortex_m4.BOARD}` "
            "(Cortex-M4F), as bench/cortex_m4.py measures them: instructions per call, flash each kernel adds to a "
            "minimal firmware (the sum counts shared helpers once per kernel), and the largest difference from the "
            "host's float and double kernels in float ulps of each output's magnitude.\n\n"
            + table(["kernel", "M4 instructions/call", "flash bytes", "M4 vs host float (ulps)",
                     "M4 vs double (ulps)"], rows))


#: (label, URDF, frame, payload link, its CPU-second target) of the whole family's generation
GENERATION = (
    ("Panda (7-DoF arm and its fingers)", "panda_description/urdf/panda.urdf", "panda_hand", "panda_hand",
     DYNAMICS_GENERATION_S),
    ("Talos's left arm (a humanoid's 7-DoF arm chain)", "talos_data/robots/talos_left_arm.urdf",
     "gripper_left_fingertip_3_link", "arm_left_7_link", DYNAMICS_GENERATION_S),
)


def generation_time(rel: str, frame: str, payload: str, out: Path) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of ``screwgen robot URDF --frame F --dynamics --payload P --out
    OUT --no-build`` in a child process (its user + system time): kinematics, gravity and dynamics
    kernels with their payload variants, derived, lowered and written in C, NumPy and CasADi."""
    import resource
    import subprocess
    import sys

    exe = Path(sys.executable).with_name("screwgen")
    cmd = [str(exe), "robot", str(ROBOT_DATA / rel), "--frame", frame, "--dynamics", "--payload", payload,
           "--out", str(out), "--no-build", "--quiet"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime, wall


def generation_markdown(workdir: Path) -> str:
    rows = []
    for i, (label, rel, frame, payload, budget) in enumerate(GENERATION):
        cpu, wall = generation_time(rel, frame, payload, workdir / f"family{i}")
        rows.append([label, f"{cpu:.1f}", f"{wall:.1f}", f"≤ {budget:.0f} {verdict(cpu <= budget)}"])
    return ("Generation of the whole family, `screwgen robot URDF --frame F --dynamics --payload P --no-build` "
            "(the kinematics, gravity and dynamics kernels with their payload variants, in C, NumPy and CasADi), "
            "in a child process:\n\n" + table(["robot", "CPU s", "wall s", "budget"], rows))


def section(ctx) -> str:
    rows = []
    for label, rel, frame in ROBOTS:
        case = DynamicsCase(label, ROBOT_DATA / rel, frame, ctx.workdir / "dynamics" / label)
        rows.append((case, case.measure()))
    return (markdown(rows) + "\n\n" + m4_markdown(ctx.workdir / "dynamics") + "\n\n"
            + generation_markdown(ctx.workdir / "dynamics"))


__all__ = ["ROBOTS", "DynamicsCase", "featherstone_rnea", "featherstone_aba", "markdown", "section"]
