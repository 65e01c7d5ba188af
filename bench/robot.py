"""Robot chains: pose + J_s + J_b of one frame (the ``FRAME_jacobians`` kernel, eq. 4.8) for a
6-DoF arm, a 7-DoF arm with a mimic finger and a humanoid, screwgen's generated C beside CasADi's C
for the same chain built in SX as a careful user builds it, and Pinocchio's C++, in one executable
per robot (bench/c_kernels.py's Build, Pinocchio as its extra variant).

The careful chain (:func:`careful_function`, the baseline): one pass from the root, the fixed
joints' constant transforms multiplied together (in double) before the product; per movable joint
its frame's pose (R_i, p_i), the geometric column S_i = (R_i a_i, p_i × R_i a_i + R_i v_i) of its
unit screw (a_i, v_i), times a mimic's multiplier, and its motion by Rodrigues
R = c I + s [a]× + (1 − c) a aᵀ (CasADi folds the zeros and ones of an axis-aligned a: the
elementary rotation); J_b = Ad_{H⁻¹} J_s column by column, (Rᵀ ω, Rᵀ (v + ω × p)); the constants
the mechanism's, so snapped as screwgen snaps them; then ``casadi.cse``. The naive chain
(:func:`naive_function`, a second column): per-joint 4×4 transforms multiplied out and the
Jacobians by ``ca.jacobian`` of H. Its double evaluation is the reference every build is checked
against (it shares no construction with the others).
"""
from __future__ import annotations

import re
import sysconfig
from pathlib import Path

import casadi as ca
import numpy as np

from screwgen.codegen.lowering import lower
from screwgen.codegen.output.generate import render
from screwgen.codegen.robots import robot as rb

from . import c_kernels
from .op_counter import function_body
from .op_counts import casadi_arithmetic
from .report import table
from .targets import ROBOT_IR_RATIO, ROBOT_OPS, ROBOT_OPS_RATIO, ROBOT_SPEEDUP

ROBOT_DATA = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
#: (label, URDF in example-robot-data, frame)
ROBOTS = (
    ("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("Panda", "panda_description/urdf/panda.urdf", "panda_hand"),  # q has the finger, its mimic off the chain
    ("Talos", "talos_data/robots/talos_full_v2.urdf", "gripper_left_base_link"),
)


def _dm(M) -> ca.DM:
    return ca.DM(np.array(M, dtype=float))


def _skew(w) -> ca.DM:
    return _dm([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def joint_exp(axis: np.ndarray, th: ca.SX) -> ca.SX:
    """exp(ξ̂ θ) of a unit screw ξ = (ω, v) as a 4x4 SX: Rodrigues and its translation (eq. 4.5)."""
    w, v = axis[:3], axis[3:]
    H = ca.SX.eye(4)
    if np.any(w):
        W = _skew(w)
        W2 = W @ W
        s, c = ca.sin(th), ca.cos(th)
        H[:3, :3] = ca.SX.eye(3) + s * W + (1 - c) * W2
        H[:3, 3] = (th * ca.DM.eye(3) + (1 - c) * W + (th - s) * W2) @ _dm(v)
    else:
        H[:3, 3] = th * _dm(v)
    return H


def _vee(X: ca.SX) -> ca.SX:
    return ca.vertcat(X[2, 1], X[0, 2], X[1, 0], X[0, 3], X[1, 3], X[2, 3])


def _outputs(name: str, q: ca.SX, H: ca.SX, J_s: ca.SX, J_b: ca.SX) -> ca.Function:
    # dense: screwgen's outputs are full arrays (SX.eye's structural zeros would otherwise be dropped)
    outs = ca.cse([ca.densify(X) for X in (H, J_s, J_b)])
    return ca.Function(name, [q], outs, ["q"], ["H", "J_s", "J_b"])


def careful_function(robot: rb.Robot, frame: str, name: str) -> ca.Function:
    """The chain root → ``frame`` in SX as a careful CasADi user writes it (module docstring):
    outputs H, J_s, J_b, cse'd."""
    q = ca.SX.sym("q", robot.n)
    R, p = ca.SX.eye(3), ca.SX.zeros(3, 1)
    C = np.eye(4)  # the constant transform since the last movable joint, not yet applied
    cols = [ca.SX.zeros(6, 1) for _ in range(robot.n)]
    for j in robot.chain_to(robot.link_index(frame)):
        C = C @ np.array(j.origin, dtype=float)
        if j.coordinate is None:
            continue
        R, p = R @ _dm(C[:3, :3]), p + R @ _dm(C[:3, 3])  # the joint's frame
        C = np.eye(4)
        X = np.array(j.axis, dtype=float).reshape(-1)
        a, v = X[:3], X[3:]
        th = float(j.scale) * q[j.coordinate] + float(j.offset)
        z, u = R @ _dm(a), R @ _dm(v)
        cols[j.coordinate] += float(j.scale) * ca.vertcat(z, ca.cross(p, z) + u)
        if np.any(a):  # revolute (helical when v has a part along a)
            c, s = ca.cos(th), ca.sin(th)
            if np.any(v):
                W = _skew(a)
                p = p + R @ ((th * ca.DM.eye(3) + (1 - c) * W + (th - s) * (W @ W)) @ _dm(v))
            R = R @ (c * ca.SX.eye(3) + s * _skew(a) + (1 - c) * _dm(np.outer(a, a)))
        else:  # prismatic
            p = p + th * u
    R, p = R @ _dm(C[:3, :3]), p + R @ _dm(C[:3, 3])
    H = ca.SX.eye(4)
    H[:3, :3], H[:3, 3] = R, p
    J_s = ca.horzcat(*cols)
    w, v = J_s[:3, :], J_s[3:, :]
    J_b = ca.vertcat(R.T @ w, R.T @ (v + ca.cross(w, ca.repmat(p, 1, robot.n))))
    return _outputs(name, q, H, J_s, J_b)


def naive_function(robot: rb.Robot, frame: str, name: str) -> ca.Function:
    """The chain root → ``frame`` in SX as a CasADi user writes it first: outputs H, J_s, J_b by
    ``ca.jacobian`` of H, cse'd."""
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
    return _outputs(name, q, H, ca.horzcat(*cols_s), ca.horzcat(*cols_b))


def naive_reference(f: ca.Function):
    """Build's ``reference``: a CasADi chain in double on input set 0, row-major, concatenated."""
    def reference(low, pool):
        outs = f(pool[0][0].reshape(-1))
        outs = outs if isinstance(outs, (list, tuple)) else [outs]
        return np.concatenate([np.asarray(o).reshape(-1) for o in outs])  # DM→ndarray is row-major
    return reference


# -- Pinocchio's C++ in the same executable ------------------------------------------------------
CMEEL = ROBOT_DATA.parents[2]  # site-packages/cmeel.prefix (the pin wheel's C++ side)
EIGEN = Path(ca.__file__).parent / "include" / "eigen3"  # the casadi wheel ships Eigen's headers
PIN_DEFINES = ["-DNDEBUG", "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
               "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]
CXX = ["g++", "-std=c++17"]
#: the flags of every translation unit of the robot builds (bench/explog.py's and bench/chapter_peers.py's)
CFLAGS = ["-O2", "-march=x86-64-v3"]
#: a second build of ours and the careful chain for the x86-64 baseline (no AVX, no FMA): its
#: instructions per call beside
PLAIN_CFLAGS = list(c_kernels.CFLAGS)


def pinocchio_coordinates(robot: rb.Robot, model) -> tuple[np.ndarray, callable]:
    """A (nv × n: Pinocchio's velocity columns from ours, mimic joints expanded) and q → Pinocchio's
    configuration (a continuous joint is (cos θ, sin θ)), matching joints by name."""
    byname = {j.name: j for j in robot.joints[1:] if j is not None and j.coordinate is not None}
    slots = []
    for i in range(1, model.njoints):
        name = model.names[i]
        if name not in byname:
            raise ValueError(f"bench robot {robot.name}: Pinocchio's joint {name} is not one of ours")
        slots.append((byname[name], model.joints[i].idx_q, model.joints[i].nq, model.joints[i].idx_v))
    A = np.zeros((model.nv, robot.n))
    for j, _, _, iv in slots:
        A[iv, j.coordinate] = float(j.scale)

    def config(q):
        out = np.zeros(model.nq)
        for j, iq, nq, _ in slots:
            t = float(j.scale) * q[j.coordinate] + float(j.offset)
            out[iq:iq + nq] = (np.cos(t), np.sin(t)) if nq == 2 else (t,)
        return out

    return A, config


_PIN_CPP = r"""// Generated by bench/robot.py: Pinocchio's frame pose and Jacobians, as a careful user calls them.
#include <cstdio>
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/serialization.hpp>
#define BARRIER() __asm__ __volatile__("" ::: "memory")
static const double qtab[@POOL@][@NQ@] = {@Q@};
static const double A[@NV@ * @N@] = {@A@};  // row-major nv x n
static pinocchio::Model model;
static pinocchio::Data *data;
static Eigen::VectorXd qs[@POOL@];
static pinocchio::Data::Matrix6x Js, Jb;
static pinocchio::FrameIndex fid;
static volatile double sink;
extern "C" void setup_pin_d_@K@(void) {
  model.loadFromText("@MODEL@");
  data = new pinocchio::Data(model);
  fid = model.getFrameId("@FRAME@", pinocchio::BODY);
  for (int j = 0; j < @POOL@; j++) qs[j] = Eigen::Map<const Eigen::VectorXd>(qtab[j], @NQ@);
  Js = pinocchio::Data::Matrix6x::Zero(6, model.nv);
  Jb = pinocchio::Data::Matrix6x::Zero(6, model.nv);
}
extern "C" __attribute__((noinline)) void pin_d_@K@(int j) {
@CALLS@
}
extern "C" void run_pin_d_@K@(long iters) {
  for (long i = 0; i < iters; i++) { pin_d_@K@((int)(i & (@POOL@ - 1))); BARRIER(); }
  sink = Js(0, 0) + Jb(0, 0) + data->oMf[fid].translation()[0];
}
static void print_ours(const pinocchio::Data::Matrix6x &J) {  // (v, w) per joint -> (w, v) per coordinate
  for (int r = 0; r < 6; r++)
    for (int c = 0; c < @N@; c++) {
      double x = 0;
      for (int k = 0; k < model.nv; k++) x += J((r + 3) % 6, k) * A[k * @N@ + c];
      printf(" %.17g", x);
    }
}
extern "C" void dump_pin_d_@K@(void) {
  pin_d_@K@(0);
  printf("out @K@ pin_d");
  Eigen::Matrix4d H = data->oMf[fid].toHomogeneousMatrix();
  for (int r = 0; r < 4; r++) for (int c = 0; c < 4; c++) printf(" %.17g", H(r, c));
  print_ours(Js);
  print_ours(Jb);
  printf("\n");
}
"""


#: Pinocchio's calls for H, J_s, J_b of one frame: one forward pass over the whole model and the
#: frame's two Jacobians read from it, when the model has at most twice the frame's support (an arm)
PIN_WHOLE = """  pinocchio::computeJointJacobians(model, *data, qs[j]);  // forwardKinematics included
  pinocchio::updateFramePlacement(model, *data, fid);
  pinocchio::getFrameJacobian(model, *data, fid, pinocchio::LOCAL, Jb);
  pinocchio::getFrameJacobian(model, *data, fid, pinocchio::WORLD, Js);"""
#: otherwise (a humanoid's arm) the frame's support only, two passes: a forward pass over it (its joints'
#: placements, J_s), the frame's placement, and the backward pass from the frame (J_b)
PIN_SUPPORT = """  pinocchio::computeFrameJacobian(model, *data, qs[j], fid, pinocchio::WORLD, Js);
  pinocchio::updateFramePlacement(model, *data, fid);
  pinocchio::computeFrameJacobian(model, *data, qs[j], fid, pinocchio::LOCAL, Jb);"""


def pinocchio_calls(model, frame: str) -> str:
    """:data:`PIN_WHOLE` or :data:`PIN_SUPPORT` for ``frame`` of the Pinocchio ``model``, whichever
    visits fewer joints (one pass over the model, or two over the frame's support)."""
    import pinocchio as pin
    joint = model.frames[model.getFrameId(frame, pin.BODY)].parentJoint
    return PIN_WHOLE if model.njoints - 1 <= 2 * (len(model.supports[joint]) - 1) else PIN_SUPPORT


def pinocchio_variant(robot: rb.Robot, urdf: Path, frame: str, kernel: str, pool_q: np.ndarray,
                      workdir: Path) -> c_kernels.ExtraVariant:
    """The C++ translation unit for Pinocchio's ``pin_d`` variant, its model saved as text."""
    import pinocchio as pin
    model = pin.buildModelFromUrdf(str(urdf))
    A, config = pinocchio_coordinates(robot, model)
    workdir.mkdir(parents=True, exist_ok=True)
    model.saveToText(str(workdir / "pin_model.txt"))
    rows = ", ".join(c_kernels._array(config(q)) for q in pool_q)
    src = (_PIN_CPP.replace("@POOL@", str(len(pool_q))).replace("@NQ@", str(model.nq))
           .replace("@NV@", str(model.nv)).replace("@N@", str(robot.n)).replace("@Q@", rows)
           .replace("@A@", ", ".join(map(repr, A.reshape(-1).tolist()))).replace("@K@", kernel)
           .replace("@MODEL@", str(workdir / "pin_model.txt")).replace("@FRAME@", frame)
           .replace("@CALLS@", pinocchio_calls(model, frame)))
    (workdir / "pin.cpp").write_text(src)
    lib = CMEEL / "lib"
    return c_kernels.ExtraVariant(
        "pin_d", "pin.cpp", [*CXX, *CFLAGS, *PIN_DEFINES, f"-isystem{CMEEL / 'include'}", f"-isystem{EIGEN}"],
        list(CXX), [f"-L{lib}", f"-Wl,-rpath,{lib}", "-lboost_serialization"])


class RobotCase:
    """One robot: its jacobians kernel lowered, the careful and the naive CasADi Functions, the
    compiled build of ours beside the careful chain (with Pinocchio's C++ as a fifth variant
    unless ``pinocchio`` is False), unless ``naive`` is False a second build beside the naive chain
    (for its instructions), and unless ``plain`` is False ours and the careful chain built with
    :data:`PLAIN_CFLAGS`."""

    def __init__(self, label: str, urdf: Path, frame: str, workdir: Path, pinocchio: bool = True,
                 naive: bool = True, plain: bool = True):
        self.label, self.frame, self.workdir = label, frame, Path(workdir)
        ks, self.target, self.robot = rb.load(urdf, [frame])
        ident = dict(self.target.constants)["FRAMES"][frame]
        kernel = next(k for k in ks if k.name == f"{ident}_jacobians")
        self.low = lower(kernel)
        self.casadi = careful_function(self.robot, frame, kernel.name)
        self.naive = naive_function(self.robot, frame, kernel.name)
        self.joints = sum(1 for j in self.robot.chain_to(self.robot.link_index(frame)) if j.coordinate is not None)
        self.c_files = {r: d for r, d in render([kernel], self.target, [self.low]).items() if r.startswith("c/")}
        pool = c_kernels.Build.draw_pool([self.low])[kernel.name]
        extra = pinocchio_variant(self.robot, urdf, frame, kernel.name, pool[0].reshape(len(pool[0]), -1),
                                  self.workdir) if pinocchio else None
        self.build = self._build(self.workdir, self.casadi, extra)
        self.naive_build = self._build(self.workdir / "naive", self.naive, None) if naive else None
        self.plain_build = self._build(self.workdir / "plain", self.casadi, None, PLAIN_CFLAGS) if plain else None

    def _build(self, wd: Path, casadi: ca.Function, extra, cflags=CFLAGS) -> c_kernels.Build:
        b = c_kernels.Build([self.low], {self.low.kernel.name: casadi}, self.c_files, wd,
                            name=self.target.name, prefix=self.target.prefix,
                            reference=naive_reference(self.naive), extra=extra, cflags=cflags)
        b.compile()
        return b

    def measure(self) -> dict:
        n = self.low.kernel.name
        errors = self.build.verify()[n]
        cg = self.build.callgrind([n])
        ns = self.build.time()[n]
        naive_ir = plain_ir = None
        if cg is not None and self.naive_build is not None:
            errors["naive_d"] = self.naive_build.verify()[n]["cas_d"]
            naive_ir = self.naive_build.callgrind([n])[n].get("cas_d")
        if cg is not None and self.plain_build is not None:
            plain_errors = self.plain_build.verify()[n]
            errors["plain"] = max(plain_errors["sg_d"], plain_errors["cas_d"])
            plain_ir = self.plain_build.callgrind([n])[n]
        return {"ops": self.low.op_count, "cas_ops": casadi_arithmetic(self.casadi),
                "naive_ops": casadi_arithmetic(self.naive), "errors": errors, "ns": ns,
                "ir": None if cg is None else cg[n], "naive_ir": naive_ir, "plain_ir": plain_ir,
                "libm_ir": self.libm_ir() if cg else None}

    def libm_ir(self) -> float:
        """Instructions per call of the careful chain inside libm's sin and cos (double; GCC merges
        each pair into sincos), from callgrind on the build beside the naive chain, where every
        libm call is CasADi's (ours calls the C runtime's own sincos): that build's libm total per
        sin/cos call in the naive chain's double and float sources (the float one calls the double
        sin and cos too, and both run), times the calls in the careful chain's double source (one
        per joint angle in all)."""
        n = self.low.kernel.name
        plain = self.naive_build
        if plain is None:
            plain = self._build(self.workdir / "libm", self.naive, None)
        if not hasattr(plain, "inclusive"):
            plain.callgrind([n])
        def calls(d: Path, variants: tuple[str, ...]) -> int:
            return sum(len(re.findall(r"\b(?:sin|cos)\(", function_body((d / f"{v}.c").read_text(), "casadi_f0")))
                       for v in variants)

        total = sum(v for f, v in plain.inclusive.items() if f.lstrip("_").split("_")[0] in ("sin", "cos", "sincos"))
        per_call = total / calls(plain.dir, ("cas_d", "cas_f"))
        return per_call * calls(self.build.dir, ("cas_d",)) / c_kernels.CALLGRIND_CALLS


def _plain(ir) -> list[str]:
    """The cells of the build with PLAIN_CFLAGS: ours / the careful chain's instructions, their ratio."""
    if not ir or ir.get("sg_d") is None or ir.get("cas_d") is None:
        return ["", ""]
    return [f"{ir['sg_d']:.0f} / {ir['cas_d']:.0f}", f"{ir['sg_d'] / ir['cas_d']:.2f}"]


def verdict(ok: bool) -> str:
    return "PASS" if ok else "**FAIL**"


def _ratio(a, b, target: float) -> str:
    """a / b with its verdict (a ≤ target × b), or "" when either is missing."""
    if a is None or b is None:
        return ""
    return f"{a / b:.2f} {verdict(a <= target * b)}"


def markdown(rows: list[tuple[RobotCase, dict]]) -> str:
    def fmt(x, spec=".0f"):
        return "" if x is None else format(x, spec)

    body = []
    for case, m in rows:
        ir, ns = m["ir"] or {}, m["ns"]
        sg, cas, pin = ir.get("sg_d"), ir.get("cas_d"), ir.get("pin_d")
        floor = "" if not m["libm_ir"] or cas is None else f"{m['libm_ir'] / cas:.0%}"
        issue = ROBOT_OPS.get(case.label)
        body.append([case.label, f"{case.robot.n} ({case.joints} on the chain)", case.frame,
                     m["ops"], m["cas_ops"], _ratio(m["ops"], m["cas_ops"], ROBOT_OPS_RATIO),
                     "" if issue is None else f"≤ {issue} {verdict(m['ops'] <= issue)}", m["naive_ops"],
                     fmt(sg), fmt(cas), _ratio(sg, cas, ROBOT_IR_RATIO), fmt(m["naive_ir"]), fmt(pin),
                     "" if sg is None or pin is None else f"{pin / sg:.1f} {verdict(pin >= ROBOT_SPEEDUP * sg)}",
                     f"{ns['sg_d']:.1f}", f"{ns['cas_d']:.1f}", fmt(ns.get("pin_d"), ".1f"),
                     f"{ns['cas_d'] / ns['sg_d']:.2f}",
                     "" if "pin_d" not in ns else f"{ns['pin_d'] / ns['sg_d']:.1f}",
                     f"{ns['sg_f']:.1f} / {ns['cas_f']:.1f}", floor,
                     " / ".join(f"{m['errors'][v]:.0e}" for v in ("sg_d", "cas_d", "naive_d", "pin_d")
                                if v in m["errors"]),
                     *_plain(m.get("plain_ir"))])
    head = ["robot", "q", "frame", "ops sg", "ops careful", "sg/careful (≤ 0.8)", "issue's target",
            "ops naive", "Ir sg", "Ir careful", "sg/careful (≤ 0.75)", "Ir naive", "Ir Pinocchio",
            "Pinocchio/sg (≥ 3)", "ns sg", "ns careful", "ns Pinocchio", "careful/sg", "Pinocchio/sg",
            "ns float sg / careful", "libm sincos share of Ir careful",
            "max rel. err. sg / careful / naive / Pinocchio", f"`{' '.join(PLAIN_CFLAGS)}`: Ir sg / careful",
            "sg/careful"]
    return ("Pose + J_s + J_b of one frame (kernel `FRAME_jacobians`), double unless marked, one executable per "
            f"robot, every translation unit built with `{' '.join(CFLAGS)}` (the chapter peers' flags; the last two "
            f"columns: ours and the careful chain again with `{' '.join(PLAIN_CFLAGS)}`, the x86-64 baseline without "
            "AVX and FMA): screwgen's generated C; CasADi's C of the same chain built in SX as a careful user builds it "
            "(*careful*: one pass from the root, fixed joints' constants multiplied together first, each joint's "
            "geometric column (R_i a_i, p_i × R_i a_i), its motion by Rodrigues c I + s [a]× + (1 − c) a aᵀ, "
            "J_b = Ad_{H⁻¹} J_s, the mechanism's snapped constants, `casadi.cse`) and, for operations and "
            "instructions, the first chain a CasADi user writes (*naive*: per-joint 4×4 transforms multiplied "
            "out, Jacobians by `ca.jacobian` of H, `casadi.cse`); Pinocchio's C++ (pin wheel headers, "
            f"header-only, `{' '.join(CFLAGS)} -DNDEBUG`; whichever visits fewer joints: one pass over the model, "
            "`computeJointJacobians`, `updateFramePlacement`, `getFrameJacobian` LOCAL and WORLD (UR5, Panda), "
            "or two over the frame's support, `computeFrameJacobian` WORLD, `updateFramePlacement`, "
            "`computeFrameJacobian` LOCAL (Talos)). *ops*: arithmetic after CSE (ours: the "
            "lowered kernel; CasADi's: its cse'd Function's arithmetic instructions); *issue's target*: the "
            "issue's absolute numbers, 0.8 × its own careful chain (373 / 487 / 620, with Rodrigues as "
            "I + s W + (1 − c) W², which CasADi does not fold). *Ir*: callgrind instructions per call. "
            f"{c_kernels.method()}. *libm sincos share*: callgrind instructions "
            "inside libm's sincos per call of the careful chain (GCC merges each sin/cos pair) over its total; ours "
            "computes its sines and cosines with the generated file's own sincos (no libm call). Every variant was "
            "first checked on one input set against the naive chain evaluated by CasADi in double (*max rel. "
            "err.*; Pinocchio's 1e-11 where the URDF reader snapped near-quarter-turn origins).\n\n"
            + table(head, body))


def section(ctx) -> str:
    rows = []
    for label, rel, frame in ROBOTS:
        case = RobotCase(label, ROBOT_DATA / rel, frame, ctx.workdir / "robot" / label.lower())
        rows.append((case, case.measure()))
    return markdown(rows)


# -- (cos, sin) inputs and one call per tick ----------------------------------------------------
#: (label, URDF, frames): a frame of an arm; a hand and its two fingers; a humanoid's two grippers
TICK_ROBOTS = (
    ("UR5", "ur_description/urdf/ur5_robot.urdf", ("tool0",)),
    ("Panda", "panda_description/urdf/panda.urdf", ("panda_hand", "panda_leftfinger", "panda_rightfinger")),
    ("Talos", "talos_data/robots/talos_full_v2.urdf", ("gripper_left_base_link", "gripper_right_base_link")),
)


class TickCase:
    """One robot's kernels for the frames: each frame's jacobians and their ``_cs`` variants,
    ``cos_sin``, ``tick`` and ``tick_cs``, in one build (CasADi's C of the same kernels beside
    them, the build's check: screwgen's C against it in double)."""

    def __init__(self, label: str, urdf: Path, frames, workdir: Path):
        from screwgen.codegen.backends.casadi.translate import casadi_function

        self.label, self.frames = label, tuple(frames)
        ks, self.target, self.robot = rb.load(urdf, list(frames), tick=True, cs=True)
        ids = dict(self.target.constants)["FRAMES"]
        self.jac = [f"{ids[f]}_jacobians" for f in frames]
        wanted = self.jac + [n + "_cs" for n in self.jac] + ["cos_sin", "tick", "tick_cs"]
        by = {k.name: k for k in ks}
        self.lows = {n: lower(by[n]) for n in wanted}
        lows = list(self.lows.values())
        c_files = {r: d for r, d in render([low.kernel for low in lows], self.target, lows).items()
                   if r.startswith("c/")}
        funcs = {n: casadi_function(low) for n, low in self.lows.items()}

        def reference(low, pool):
            outs = funcs[low.kernel.name](*[v[0].T.reshape(-1) for v in pool])
            outs = outs if isinstance(outs, (list, tuple)) else [outs]
            return np.concatenate([np.asarray(o).reshape(-1) for o in outs])

        # -fno-ipa-icf: a tick of one frame is that frame's jacobians, which gcc would fold into one
        # function, counting both kernels' calls in one function's instructions
        self.build = c_kernels.Build(lows, funcs, c_files, Path(workdir), name=self.target.name,
                                     prefix=self.target.prefix, reference=reference,
                                     cflags=CFLAGS + ["-fno-ipa-icf"])
        self.build.compile()

    def measure(self) -> dict:
        names = list(self.lows)
        errors = self.build.verify()
        return {"ops": {n: low.op_count for n, low in self.lows.items()}, "ns": self.build.time(),
                "ir": self.build.callgrind(names), "err": max(e["sg_d"] for e in errors.values())}


def cs_tick_markdown(rows: list[tuple[TickCase, dict]]) -> str:
    def ir(m, n):
        return None if m["ir"] is None else m["ir"][n].get("sg_d")

    def ns(m, n):
        return m["ns"][n]["sg_d"]

    def both(m, f, names):
        parts = [f(m, n) for n in names]
        return None if any(p is None for p in parts) else sum(parts)

    def fmt(x, spec=".0f"):
        return "" if x is None else format(x, spec)

    def ratio(a, b):
        return "" if a is None or b is None else f"{a / b:.2f}"

    cs_rows, tick_rows = [], []
    for case, m in rows:
        for n in case.jac[:1]:
            cs = n + "_cs"
            cs_rows.append([case.label, n, m["ops"][n], m["ops"][cs], m["ops"]["cos_sin"],
                            fmt(ir(m, n)), fmt(ir(m, cs)), fmt(ir(m, "cos_sin")),
                            ratio(both(m, ir, [cs, "cos_sin"]), ir(m, n)),
                            f"{ns(m, n):.1f}", f"{ns(m, cs):.1f}", f"{ns(m, 'cos_sin'):.1f}",
                            ratio(ns(m, cs) + ns(m, "cos_sin"), ns(m, n))])
        sep_ops, sep_ir, sep_ns = (sum(m["ops"][n] for n in case.jac), both(m, ir, case.jac),
                                   sum(ns(m, n) for n in case.jac))
        tick_rows.append([case.label, ", ".join(case.frames), sep_ops, m["ops"]["tick"], fmt(sep_ir),
                          fmt(ir(m, "tick")), ratio(ir(m, "tick"), sep_ir), f"{sep_ns:.1f}",
                          f"{ns(m, 'tick'):.1f}", ratio(ns(m, "tick"), sep_ns), m["ops"]["tick_cs"],
                          fmt(both(m, ir, ["tick_cs", "cos_sin"])), fmt(ir(m, "tick_cs")),
                          f"{m['err']:.0e}"])
    cs_head = ["robot", "kernel K", "ops K", "ops K_cs", "ops cos_sin", "Ir K", "Ir K_cs", "Ir cos_sin",
               "(K_cs + cos_sin) / K", "ns K", "ns K_cs", "ns cos_sin", "(K_cs + cos_sin) / K"]
    tick_head = ["robot", "frames", "ops, separate", "ops tick", "Ir, separate", "Ir tick", "tick / separate",
                 "ns, separate", "ns tick", "tick / separate", "ops tick_cs", "Ir tick_cs + cos_sin",
                 "Ir tick_cs", "max rel. err."]
    return (f"Screwgen's C only, double, one executable per robot (`{' '.join(CFLAGS)}`), callgrind instructions (*Ir*) and "
            f"{c_kernels.method('kernels')}. **(cos, sin) inputs**: a frame's "
            "`F_jacobians` (K) beside `F_jacobians_cs` (K_cs), which takes cs = (cos q_k, sin q_k | q_k), and "
            "`cos_sin`, the trig pass that computes cs from q: K_cs alone is what a controller pays that reads "
            "(cos, sin) from its encoders or shares one trig pass among its kernels, K_cs + cos_sin what one "
            "pays that computes them for this kernel only; cs gives the coordinates of every requested frame's chain "
            "(Talos: both arms and the torso, 16 of 32), so cos_sin serves all the frames' kernels.\n\n" + table(cs_head, cs_rows)
            + "\n\n**One call per tick**: `tick` (the pose, J_s and J_b of every frame, one call) beside the "
            "frames' `F_jacobians` called one after the other (*separate*: the sums of their operations, "
            "instructions and ns); `tick_cs` is its (cos, sin) variant. Every kernel was first checked on one "
            "input set against CasADi's evaluation of its own expressions (*max rel. err.*).\n\n"
            + table(tick_head, tick_rows))


def cs_tick_section(ctx) -> str:
    rows = []
    for label, rel, frames in TICK_ROBOTS:
        case = TickCase(label, ROBOT_DATA / rel, frames, ctx.workdir / "robot_tick" / label.lower())
        rows.append((case, case.measure()))
    return cs_tick_markdown(rows)
