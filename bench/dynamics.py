"""Robot dynamics: the gravity torque τ_g(q, g) (kernel ``gravity_torque``, and
``gravity_torque_payload`` with a point mass m_p at c_p on the tip frame) of UR5, Panda and Talos's
left arm, in one executable per robot: screwgen's generated C, CasADi's C of the best g(q) a CasADi
user writes by hand, and Pinocchio's C++ ``computeGeneralizedGravity`` (bench/c_kernels.py's Build,
Pinocchio as its extra variant).

The hand-written CasADi is the barycentric recursion in SX over the same model (the moving links,
fixed links lumped in; the same constants, so the same zeros), g an input: per joint, g rotated
down into the link's frame (g_k = R_Eᵀ R_Oᵀ g_parent), each subtree's mass M_k and first moment h_k
carried up (h_parent += R_O (R_E h_k + M_k p_E) + M_k p_O), and one cross product per joint,
τ_k = −X_k·(h_k × g_k, M_k g_k), in the link's frame, or for a joint without moving children in the
frame before its motion (where h is carried anyway, and g needs no rotation by the joint); Rodrigues'
R = I + s ω̃ + (1 − c) ω̃² with the axis a constant, so SX folds its zeros; then ``casadi.cse``. Not
AD, not a generic RNEA with v = a = 0. The payload adds m_p to the masses and m_p R c_p + m_p p to
the first moment of the link it rides on.

Pinocchio: the pin wheel's headers, header-only, ``-O2 -DNDEBUG``; ``model.gravity.linear`` set from
the input g, then ``computeGeneralizedGravity``; with a payload, the tip joint's inertia set to the
link's plus ``Inertia(m_p, placement · c_p, 0)`` before each call (what a Pinocchio user does when a
gripper picks a part up). Pinocchio loads a copy of the URDF with its near-quarter-turn angles
written as the nearest double of k·π/2 (screwgen's reader takes them as exact), so that every
variant agrees within 1e-12 before it is timed.
"""
from __future__ import annotations

import math
import re
import time
from pathlib import Path

import casadi as ca
import numpy as np
import sympy as sp

from screwgen.codegen.lowering import lower
from screwgen.codegen.output.generate import render
from screwgen.codegen.robots import robot as rb
from screwgen.codegen.robots import gravity as rg
from screwgen.codegen.robots.target import target
from screwgen.derivations import inertia

from . import c_kernels, dynamics_kernels
from .op_counts import casadi_arithmetic
from .report import table
from .targets import (GRAVITY_CASADI_RATIO as CASADI_TARGET, GRAVITY_GENERATION_S, GRAVITY_OPS_TARGETS as OPS_TARGET,
                      GRAVITY_PAYLOAD_OPS_TARGETS as PAYLOAD_OPS_TARGET, GRAVITY_PIN_SPEEDUP as PIN_TARGET)
from .robot import CMEEL, CXX, EIGEN, PIN_DEFINES, ROBOT_DATA, pinocchio_coordinates

#: (label, URDF in example-robot-data, payload frame)
ROBOTS = (
    ("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("Panda", "panda_description/urdf/panda.urdf", "panda_hand"),  # the fingers: one coordinate and its mimic
    ("Talos left arm", "talos_data/robots/talos_left_arm.urdf", "arm_left_7_link"),
)
KERNELS = ("gravity_torque", "gravity_torque_payload")


def _f(x) -> float:
    return float(sp.Float(x)) if not isinstance(x, (int, float)) else float(x)


def _dm(M) -> ca.DM:
    return ca.DM(np.array([[_f(x) for x in row] for row in M.tolist()], dtype=float))


def _rotation(axis: np.ndarray, c, s) -> ca.SX:
    """Rodrigues about the unit axis (a constant): I + s ω̃ + (1 − c) ω̃²."""
    w = axis
    W = ca.DM([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return ca.DM.eye(3) + s * W + (1 - c) * (W @ W)


def hand_written(mech: rb.Robot, payload: str | None, name: str) -> ca.Function:
    """The barycentric recursion as a careful CasADi user writes it in SX (module docstring), cse'd."""
    tree, joints = inertia.of_mechanism(mech)
    n = tree.n
    q, g = ca.SX.sym("q", mech.n), ca.SX.sym("g", 3)
    ins, names = [q, g], ["q", "g"]
    mass = [_f(b.mass) for b in tree.bodies]
    h = [ca.DM(np.array([_f(x) for x in b.first_moment], dtype=float)) for b in tree.bodies]
    if payload is not None:
        m_p, c_p = ca.SX.sym("m_p"), ca.SX.sym("c_p", 3)
        ins += [m_p, c_p]
        names += ["m_p", "c_p"]
        k, H = tree.rides[mech.link_index(payload)]
        mass[k] = mass[k] + m_p
        h[k] = h[k] + m_p * (_dm(H[:3, :3]) @ c_p + _dm(H[:3, 3:]))
    # each joint's motion: R_E, p_E
    motion = []
    for j, X in zip(joints, tree.axes):
        th = _f(j.scale) * q[j.coordinate] + _f(j.offset)
        w = np.array([_f(x) for x in X[:3]])
        v = np.array([_f(x) for x in X[3:]])
        if np.any(w):
            motion.append((_rotation(w, ca.cos(th), ca.sin(th)), ca.DM.zeros(3, 1)))
        else:
            motion.append((ca.DM.eye(3), th * ca.DM(v)))
    children = [tree.children(k) for k in range(n)]
    # g down
    g_pre, g_post = [None] * n, [None] * n
    for k in range(n):
        gp = g if tree.parents[k] < 0 else g_post[tree.parents[k]]
        g_pre[k] = _dm(tree.origins[k][:3, :3]).T @ gp
        g_post[k] = motion[k][0].T @ g_pre[k]
    # mass and first moment up; one cross product per joint
    tau = [None] * n
    for k in reversed(range(n)):
        RE, pE = motion[k]
        h_pre = RE @ h[k] + mass[k] * pE
        X = np.array([_f(x) for x in tree.axes[k]])
        hk, gk = (h[k], g_post[k]) if children[k] else (h_pre, g_pre[k])
        tau[k] = -(ca.dot(ca.DM(X[:3]), ca.cross(hk, gk)) + mass[k] * ca.dot(ca.DM(X[3:]), gk))
        p = tree.parents[k]
        if p >= 0:
            h[p] = h[p] + _dm(tree.origins[k][:3, :3]) @ h_pre + mass[k] * _dm(tree.origins[k][:3, 3:])
            mass[p] = mass[p] + mass[k]
    out = ca.SX.zeros(mech.n)
    for j, t in zip(joints, tau):
        out[j.coordinate] += _f(j.scale) * t
    (out,) = ca.cse([ca.densify(out)])
    return ca.Function(name, ins, [out], names, ["tau_g"])


def snapped_urdf(path: Path, out_dir: Path) -> Path:
    """A copy of the URDF with each rpy angle within 1e-9 of k·π/2 written as the double nearest it."""
    def fix(m):
        vals = []
        for a in m.group(2).split():
            try:
                x = float(a)
            except ValueError:  # not a number: left as it is
                vals.append(a)
                continue
            k = round(x / (math.pi / 2))
            vals.append(repr(k * (math.pi / 2)) if abs(x - k * math.pi / 2) <= 1e-9 else a)
        return f'{m.group(1)}"{" ".join(vals)}"'

    out_dir.mkdir(parents=True, exist_ok=True)
    out = out_dir / path.name
    out.write_text(re.sub(r'(\brpy\s*=\s*)"([^"]*)"', fix, path.read_text()))
    return out


# -- Pinocchio ------------------------------------------------------------------------------------
_PIN_CPP = r"""// Generated by bench/dynamics.py: Pinocchio's computeGeneralizedGravity, as a user calls it.
#include <cstdio>
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/serialization.hpp>
#define BARRIER() __asm__ __volatile__("" ::: "memory")
static const double qtab[@POOL@][@NQ@] = {@Q@};
static const double gtab[@POOL@][3] = {@G@};
static const double mtab[@POOL@] = {@M@};
static const double ctab[@POOL@][3] = {@C@};
static const double A[@NV@ * @N@] = {@A@};  // row-major nv x n: tau = A^T tau_pin
static pinocchio::Model model, model_p;
static pinocchio::Data *data, *data_p;
static pinocchio::Inertia base;
static pinocchio::SE3 place;
static pinocchio::JointIndex pj;
static Eigen::VectorXd qs[@POOL@];
static volatile double sink;
static void setup(void) {
  static int done = 0;
  if (done) return;
  done = 1;
  model.loadFromText("@MODEL@");
  model_p = model;
  data = new pinocchio::Data(model);
  data_p = new pinocchio::Data(model_p);
  pinocchio::FrameIndex f = model.getFrameId("@FRAME@", pinocchio::BODY);
  pj = model.frames[f].parentJoint;
  place = model.frames[f].placement;
  base = model.inertias[pj];
  for (int j = 0; j < @POOL@; j++) qs[j] = Eigen::Map<const Eigen::VectorXd>(qtab[j], @NQ@);
}
extern "C" void setup_pin_d_gravity_torque(void) { setup(); }
extern "C" void setup_pin_d_gravity_torque_payload(void) { setup(); }
extern "C" __attribute__((noinline)) void pin_d_gravity_torque(int j) {
  model.gravity.linear(Eigen::Map<const Eigen::Vector3d>(gtab[j]));
  pinocchio::computeGeneralizedGravity(model, *data, qs[j]);
}
extern "C" __attribute__((noinline)) void pin_d_gravity_torque_payload(int j) {
  model_p.gravity.linear(Eigen::Map<const Eigen::Vector3d>(gtab[j]));
  const Eigen::Vector3d c = place.act(Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(ctab[j])));
  model_p.inertias[pj] = base + pinocchio::Inertia(mtab[j], c, Eigen::Matrix3d::Zero());
  pinocchio::computeGeneralizedGravity(model_p, *data_p, qs[j]);
}
extern "C" void run_pin_d_gravity_torque(long iters) {
  for (long i = 0; i < iters; i++) { pin_d_gravity_torque((int)(i & (@POOL@ - 1))); BARRIER(); }
  sink = data->g[0];
}
extern "C" void run_pin_d_gravity_torque_payload(long iters) {
  for (long i = 0; i < iters; i++) { pin_d_gravity_torque_payload((int)(i & (@POOL@ - 1))); BARRIER(); }
  sink = data_p->g[0];
}
static void print_ours(const Eigen::VectorXd &t) {
  for (int c = 0; c < @N@; c++) {
    double x = 0;
    for (int k = 0; k < model.nv; k++) x += t[k] * A[k * @N@ + c];
    printf(" %.17g", x);
  }
}
extern "C" void dump_pin_d_gravity_torque(void) {
  pin_d_gravity_torque(0);
  printf("out gravity_torque pin_d");
  print_ours(data->g);
  printf("\n");
}
extern "C" void dump_pin_d_gravity_torque_payload(void) {
  pin_d_gravity_torque_payload(0);
  printf("out gravity_torque_payload pin_d");
  print_ours(data_p->g);
  printf("\n");
}
"""


def _rows(xs) -> str:
    return ", ".join(c_kernels._array(np.ravel(x)) for x in xs)


class Case:
    """One robot: its gravity kernels lowered, the hand-written CasADi Functions, the compiled build
    with Pinocchio's C++ as its fifth variant."""

    def __init__(self, label: str, urdf: Path, payload: str, workdir: Path):
        import pinocchio as pin

        self.label, self.payload, self.workdir = label, payload, Path(workdir)
        self.mech = rb.read(urdf)
        t0 = time.process_time()
        ks = {k.name: k for k in rg.kernels(self.mech, payload)}
        self.kernels = [ks[k] for k in KERNELS]
        self.lows = [lower(k) for k in self.kernels]
        self.derive_s = time.process_time() - t0
        self.casadi = {k.name: hand_written(self.mech, payload if k.name.endswith("_payload") else None, k.name)
                       for k in self.kernels}
        tgt = target(self.mech, {})
        self.c_files = {r: d for r, d in render(self.kernels, tgt, self.lows).items() if r.startswith("c/")}
        self.pool = c_kernels.Build.draw_pool(self.lows)
        snapped = snapped_urdf(urdf, self.workdir / "urdf")
        self.model = pin.buildModelFromUrdf(str(snapped))
        self.A, self.config = pinocchio_coordinates(self.mech, self.model)
        extra = self._pinocchio()
        self.build = c_kernels.Build(self.lows, self.casadi, self.c_files, self.workdir, name=tgt.name,
                                     prefix=tgt.prefix, reference=self._reference, extra=extra, pool=self.pool)
        self.build.compile()

    def _pinocchio(self) -> c_kernels.ExtraVariant:
        pool = self.pool["gravity_torque_payload"]
        q, g, m, c = (pool[0].reshape(len(pool[0]), -1), pool[1].reshape(-1, 3), pool[2].reshape(-1),
                      pool[3].reshape(-1, 3))
        # both kernels' pools: the same q and g (draw_pool's generator draws per kernel; use the payload's)
        self.pool["gravity_torque"] = [pool[0], pool[1]]
        self.workdir.mkdir(parents=True, exist_ok=True)
        text = self.workdir / "pin_model.txt"
        self.model.saveToText(str(text))
        src = (_PIN_CPP.replace("@POOL@", str(len(q))).replace("@NQ@", str(self.model.nq))
               .replace("@NV@", str(self.model.nv)).replace("@N@", str(self.mech.n))
               .replace("@Q@", _rows(self.config(x) for x in q)).replace("@G@", _rows(g))
               .replace("@M@", ", ".join(map(repr, m.tolist()))).replace("@C@", _rows(c))
               .replace("@A@", ", ".join(map(repr, self.A.reshape(-1).tolist())))
               .replace("@MODEL@", str(text)).replace("@FRAME@", self.payload))
        (self.workdir / "pin.cpp").write_text(src)
        lib = CMEEL / "lib"
        return c_kernels.ExtraVariant(
            "pin_d", "pin.cpp", [*CXX, "-O2", *PIN_DEFINES, f"-isystem{CMEEL / 'include'}", f"-isystem{EIGEN}"],
            list(CXX), [f"-L{lib}", f"-Wl,-rpath,{lib}", "-lboost_serialization"])

    def _reference(self, low, pool) -> np.ndarray:
        """Pinocchio's Python bindings on input set 0 (the payload as a body appended to its joint)."""
        import pinocchio as pin

        q, g = pool[0][0].reshape(-1), pool[1][0].reshape(-1)
        model = self.model
        if low.kernel.name.endswith("_payload"):
            model = self.model.copy()
            f = model.frames[model.getFrameId(self.payload, pin.FrameType.BODY)]
            lever = f.placement.act(pool[3][0].reshape(-1))
            model.appendBodyToJoint(f.parentJoint, pin.Inertia(float(pool[2][0].reshape(-1)[0]), lever,
                                                               np.zeros((3, 3))), pin.SE3.Identity())
        model.gravity.linear = g
        return self.A.T @ pin.computeGeneralizedGravity(model, model.createData(), self.config(q))

    def measure(self) -> dict:
        names = [low.kernel.name for low in self.lows]
        errors = self.build.verify()
        cg = self.build.callgrind(names)
        ns = self.build.time()
        return {"ops": {low.kernel.name: low.op_count for low in self.lows},
                "cas_ops": {n: casadi_arithmetic(f) for n, f in self.casadi.items()},
                "errors": errors, "ns": ns, "noise": c_kernels.noise(self.build.samples), "ir": cg}


def verdict(ok: bool) -> str:
    return "PASS" if ok else "**FAIL**"


def markdown(rows: list[tuple[Case, dict]]) -> str:
    def fmt(x, spec=".0f"):
        return "" if x is None else format(x, spec)

    head = ["robot", "kernel", "q", "ops (target)", "CasADi ops", "Ir sg / CasADi / Pinocchio",
            "Ir sg/CasADi (≤ 0.85)", "ns sg / CasADi / Pinocchio", "ns sg/CasADi (≤ 0.85)", "Pinocchio/sg (≥ 7)",
            "float Ir sg / CasADi", "float ns sg / CasADi", "max rel. err. sg / CasADi / Pinocchio / float"]
    body = []
    for case, m in rows:
        for k in KERNELS:
            ops, cas = m["ops"][k], m["cas_ops"][k]
            target = (PAYLOAD_OPS_TARGET if k.endswith("_payload") else OPS_TARGET)[case.label]
            ir = (m["ir"] or {}).get(k, {})
            ns = m["ns"][k]
            e = m["errors"][k]
            r_ir = ir["sg_d"] / ir["cas_d"] if {"sg_d", "cas_d"} <= ir.keys() else None
            r_ns = ns["sg_d"] / ns["cas_d"]
            pin = ns["pin_d"] / ns["sg_d"]
            body.append([case.label, f"`{k}`", case.mech.n, f"{ops} ({target}) {verdict(ops <= target)}", cas,
                         " / ".join(fmt(ir.get(v)) for v in ("sg_d", "cas_d", "pin_d")),
                         "" if r_ir is None else f"{r_ir:.2f} {verdict(r_ir <= CASADI_TARGET)}",
                         " / ".join(f"{ns[v]:.1f}" for v in ("sg_d", "cas_d", "pin_d")),
                         f"{r_ns:.2f} {verdict(r_ns <= CASADI_TARGET)}", f"{pin:.1f} {verdict(pin >= PIN_TARGET)}",
                         " / ".join(fmt(ir.get(v)) for v in ("sg_f", "cas_f")),
                         f"{ns['sg_f']:.1f} / {ns['cas_f']:.1f}",
                         " / ".join(f"{e[v]:.0e}" for v in ("sg_d", "cas_d", "pin_d", "sg_f"))])
    return ("The gravity torque τ_g(q, g), g an input, double unless marked, one executable per robot: screwgen's "
            "generated C, CasADi's C of the barycentric recursion written by hand in SX (see bench/dynamics.py: "
            "g down, each subtree's mass and first moment up, one cross product per joint, the same constants; "
            "`casadi.cse`), and Pinocchio's C++ `computeGeneralizedGravity` (pin wheel headers, header-only, "
            "`-O2 -DNDEBUG`, `model.gravity` set from g each call). `_payload`: a point mass m_p at c_p in the "
            "axes of the tip frame, both inputs (Pinocchio: the tip joint's inertia updated before each call). "
            "*ops*: arithmetic after CSE (ours: the lowered kernel, as its C comment says; CasADi's: its cse'd "
            "Function's arithmetic instructions), sin and cos counted. *Ir*: callgrind instructions per call. "
            f"{c_kernels.method()}. Every variant was first checked on one "
            f"input set against Pinocchio's Python bindings (*max rel. err.*; float relative to double)."
            f"{dynamics_kernels.spread_note(rows)}\n\n" + table(head, body))


#: (label, URDF, frames, payload, CPU-time target in s): generating the gravity family with the
#: kinematics kernels, `screwgen robot ... --payload P --no-build` (which implies --gravity)
GENERATION = (
    ("Panda (7-DoF arm and its fingers)", "panda_description/urdf/panda.urdf", ("panda_hand",), "panda_hand",
     GRAVITY_GENERATION_S["arm"]),
    ("Talos (humanoid, 32 coordinates)", "talos_data/robots/talos_full_v2.urdf",
     ("gripper_left_fingertip_3_link", "gripper_right_fingertip_3_link"), "gripper_left_base_link",
     GRAVITY_GENERATION_S["humanoid"]),
)


def generation_time(rel: str, frames, payload: str, out: Path) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of ``screwgen robot URDF --frame F ... --payload P --out OUT
    --no-build`` in a child process (its user + system time, from the kernel's accounting)."""
    import resource
    import subprocess
    import sys

    exe = Path(sys.executable).with_name("screwgen")
    cmd = [str(exe), "robot", str(ROBOT_DATA / rel), *[a for f in frames for a in ("--frame", f)],
           "--payload", payload, "--out", str(out), "--no-build", "--quiet"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall


def generation_markdown(rows) -> str:
    body = [[label, ", ".join(frames), payload, f"{cpu:.1f}", f"{wall:.1f}", f"{target:.0f} {verdict(cpu <= target)}"]
            for (label, _, frames, payload, target), (cpu, wall) in rows]
    return ("Generating the gravity family with the kinematics kernels: `screwgen robot URDF --frame F ... "
            "--payload P --no-build` (fk, each frame's pose, Jacobians, twists and torques, gravity_torque, "
            "potential_energy, com and the payload variants; derived, lowered and written), CPU time of the "
            "child process (user + system).\n\n"
            + table(["robot", "frames", "payload", "CPU s", "wall s", "target CPU s"], body))


def section(ctx) -> str:
    rows = []
    for label, rel, payload in ROBOTS:
        case = Case(label, ROBOT_DATA / rel, payload, ctx.workdir / "dynamics" / label.lower().replace(" ", "_"))
        rows.append((case, case.measure()))
    gen = [(g, generation_time(g[1], g[2], g[3], ctx.workdir / "dynamics" / f"gen{i}")) for i, g in enumerate(GENERATION)]
    return markdown(rows) + "\n\n" + generation_markdown(gen) + "\n\n" + dynamics_kernels.section(ctx)
