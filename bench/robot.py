"""Robot chains: pose + J_s + J_b of one frame (the ``FRAME_jacobians`` kernel, eq. 4.8) for a
6-DoF arm, a 7-DoF arm with a mimic finger and a humanoid, screwgen's generated C beside CasADi's C
for the same chain built naively in SX, in one executable per robot (bench/c_kernels.py's Build).

The naive chain is what a CasADi user writes: per joint on the way to the frame, its fixed origin
times the joint's exponential (Rodrigues for a revolute axis, a translation for a prismatic one,
θ = scale q + offset for a mimic joint), multiplied out from the root; the Jacobians by
``ca.jacobian`` of H, column k = (∂H/∂q_k H⁻¹)∨ for J_s and (H⁻¹ ∂H/∂q_k)∨ for J_b (eq. 4.8);
then ``casadi.cse``. Its double evaluation is the reference the build is checked against.
"""
from __future__ import annotations

import sysconfig
from pathlib import Path

import casadi as ca
import numpy as np

from screwgen.codegen import robot as rb
from screwgen.codegen.generate import render
from screwgen.codegen.lowering import lower

from . import c_kernels
from .op_counts import casadi_arithmetic
from .report import table

ROBOT_DATA = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
#: (label, URDF in example-robot-data, frame)
ROBOTS = (
    ("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("Panda", "panda_description/urdf/panda.urdf", "panda_rightfinger"),  # through the mimic finger joint
    ("Talos", "talos_data/robots/talos_full_v2.urdf", "gripper_left_fingertip_3_link"),
)
#: the issue's targets
OPS_TARGET = 0.8  # ours ≤ 0.8 × CasADi's cse'd count


def _dm(M) -> ca.DM:
    return ca.DM(np.array(M, dtype=float))


def joint_exp(axis: np.ndarray, th: ca.SX) -> ca.SX:
    """exp(ξ̂ θ) of a unit screw ξ = (ω, v) as a 4x4 SX: Rodrigues and its translation (eq. 4.5)."""
    w, v = axis[:3], axis[3:]
    H = ca.SX.eye(4)
    if np.any(w):
        W = _dm([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        W2 = W @ W
        s, c = ca.sin(th), ca.cos(th)
        H[:3, :3] = ca.SX.eye(3) + s * W + (1 - c) * W2
        H[:3, 3] = (th * ca.DM.eye(3) + (1 - c) * W + (th - s) * W2) @ _dm(v)
    else:
        H[:3, 3] = th * _dm(v)
    return H


def _vee(X: ca.SX) -> ca.SX:
    return ca.vertcat(X[2, 1], X[0, 2], X[1, 0], X[0, 3], X[1, 3], X[2, 3])


def naive_function(robot: rb.Robot, frame: str, name: str) -> ca.Function:
    """The chain root → ``frame`` in SX as a CasADi user writes it, outputs H, J_s, J_b, cse'd."""
    q = ca.SX.sym("q", robot.n)
    H = ca.SX.eye(4)
    for j in robot.chain_to(robot.link_index(frame)):
        H = H @ _dm(j.origin)
        if j.coordinate is not None:
            th = float(j.scale) * q[j.coordinate] + float(j.offset)
            H = H @ joint_exp(np.array(j.axis, dtype=float).reshape(-1), th)
    R, p = H[:3, :3], H[:3, 3]
    Hinv = ca.SX.eye(4)
    Hinv[:3, :3] = R.T
    Hinv[:3, 3] = -R.T @ p
    dH = ca.jacobian(ca.vec(H), q)  # column k: vec(∂H/∂q_k), column-major
    cols_s, cols_b = [], []
    for k in range(robot.n):
        Dk = ca.reshape(dH[:, k], 4, 4)
        cols_s.append(_vee(Dk @ Hinv))
        cols_b.append(_vee(Hinv @ Dk))
    # dense: screwgen's outputs are full arrays (SX.eye's structural zeros would otherwise be dropped)
    outs = ca.cse([ca.densify(X) for X in (H, ca.horzcat(*cols_s), ca.horzcat(*cols_b))])
    return ca.Function(name, [q], outs, ["q"], ["H", "J_s", "J_b"])


def naive_reference(f: ca.Function):
    """Build's ``reference``: the naive chain in double on input set 0, row-major, concatenated."""
    def reference(low, pool):
        outs = f(pool[0][0].reshape(-1))
        outs = outs if isinstance(outs, (list, tuple)) else [outs]
        return np.concatenate([np.asarray(o).reshape(-1) for o in outs])  # DM→ndarray is row-major
    return reference


class RobotCase:
    """One robot: its jacobians kernel lowered, the naive CasADi Function, the compiled build."""

    def __init__(self, label: str, urdf: Path, frame: str, workdir: Path):
        self.label, self.frame = label, frame
        ks, target, self.robot = rb.load(urdf, [frame])
        ident = dict(target.constants)["FRAMES"][frame]
        kernel = next(k for k in ks if k.name == f"{ident}_jacobians")
        self.low = lower(kernel)
        self.casadi = naive_function(self.robot, frame, kernel.name)
        self.joints = sum(1 for j in self.robot.chain_to(self.robot.link_index(frame)) if j.coordinate is not None)
        c_files = {r: d for r, d in render([kernel], target, [self.low]).items() if r.startswith("c/")}
        self.build = c_kernels.Build([self.low], {kernel.name: self.casadi}, c_files, workdir,
                                     name=target.name, prefix=target.prefix,
                                     reference=naive_reference(self.casadi))
        self.build.compile()

    def measure(self) -> dict:
        n = self.low.kernel.name
        errors = self.build.verify()[n]
        cg = self.build.callgrind([n])
        ns = self.build.time()[n]
        return {"ops": self.low.op_count, "cas_ops": casadi_arithmetic(self.casadi), "errors": errors,
                "ns": ns, "ir": None if cg is None else cg[n], "libm_ir": self._libm_ir() if cg else None}

    def _libm_ir(self) -> float:
        """Instructions per call inside libm's sin and cos (double): both implementations call them
        once per joint angle, so half of the run's total per call."""
        inc = self.build.inclusive
        total = sum(v for f, v in inc.items() if f.lstrip("_").split("_")[0] in ("sin", "cos", "sincos"))
        return total / 2 / c_kernels.CALLGRIND_CALLS


def verdict(ok: bool) -> str:
    return "PASS" if ok else "**FAIL**"


def markdown(rows: list[tuple[RobotCase, dict]]) -> str:
    body = []
    for case, m in rows:
        ir, ns = m["ir"] or {}, m["ns"]
        r_ops = m["ops"] / m["cas_ops"]
        floor = "" if not m["libm_ir"] or "sg_d" not in ir else f"{m['libm_ir'] / ir['sg_d']:.0%}"
        body.append([case.label, f"{case.robot.n} ({case.joints} on the chain)", case.frame,
                     m["ops"], m["cas_ops"], f"{r_ops:.2f} {verdict(r_ops <= OPS_TARGET)}",
                     f"{ir.get('sg_d', float('nan')):.0f}", f"{ir.get('cas_d', float('nan')):.0f}",
                     verdict(ir.get("sg_d", 1) <= ir.get("cas_d", 0)),
                     f"{ns['sg_d']:.1f}", f"{ns['cas_d']:.1f}",
                     f"{ns['cas_d'] / ns['sg_d']:.2f} {verdict(ns['sg_d'] <= ns['cas_d'])}",
                     f"{ns['sg_f']:.1f} / {ns['cas_f']:.1f}", floor,
                     f"{max(m['errors']['sg_d'], m['errors']['cas_d']):.0e}"])
    head = ["robot", "q", "frame", "ops", "CasADi cse'd ops", "ratio (≤ 0.8)", "Ir sg", "Ir CasADi", "Ir ≤",
            "ns sg", "ns CasADi", "CasADi/sg (≥ 1)", "ns float sg / CasADi", "libm sin+cos share", "max rel. err."]
    return ("Pose + J_s + J_b of one frame (kernel `FRAME_jacobians`), double unless marked, one executable per "
            "robot: screwgen's generated C vs CasADi's C of the same chain written naively in SX (product of "
            "per-joint 4x4 transforms, Jacobians from `ca.jacobian` of H) and passed through `casadi.cse`. "
            "*ops*: arithmetic after CSE (ours: the lowered kernel; CasADi's: its cse'd Function's arithmetic "
            "instructions). *Ir*: callgrind instructions per call. ns: median of "
            f"{c_kernels.RUNS} runs. *libm sin+cos share*: callgrind instructions inside libm's sin and cos per "
            "call over ours: the floor that no rearrangement of the arithmetic removes. Every variant was "
            "first checked on one input set against the naive chain evaluated by CasADi in double "
            "(*max rel. err.*). Pinocchio's C++ is not in this table yet.\n\n" + table(head, body))


def section(ctx) -> str:
    rows = []
    for label, rel, frame in ROBOTS:
        case = RobotCase(label, ROBOT_DATA / rel, frame, ctx.workdir / "robot" / label.lower())
        rows.append((case, case.measure()))
    return markdown(rows)
