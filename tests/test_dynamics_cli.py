"""`screwgen robot --dynamics` from the command line: it implies --gravity, its banner regenerates the
files byte for byte (with and without --payload), the header says how the dynamics payload is given;
and on the hand-made inertial cases (rotated inertial origins, omitted origins, fixed children,
massless links, fixed chains, every joint kind with a mimic) the generated mass matrix and inverse
dynamics agree with a second engine, iDynTree (its own URDF parser and lumping), to 1e-12."""
from __future__ import annotations

import numpy as np
import pytest

import gravity_support as gs
from robot_support import assert_banner_regenerates, load_module, random_q

from screwgen.codegen import cli
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import robot

ARM = gs.hand_made("rotated")  # base -> l1 ... l4, every link with a rotated inertial
RTOL = 1e-12


@pytest.mark.parametrize("flags", [("--dynamics",), ("--dynamics", "--payload", "l4")])
def test_the_banner_regenerates_the_files(tmp_path, monkeypatch, flags):
    src = tmp_path / "src"
    src.mkdir()
    (src / "arm.urdf").write_text(ARM)
    out = tmp_path / "out"
    assert cli.main(["robot", str(src / "arm.urdf"), "--frame", "l4", *flags, "--out", str(out), "--no-build",
                     "--quiet"]) == 0
    cmd = assert_banner_regenerates(out, src, tmp_path / "fresh", monkeypatch)
    assert all(f in cmd.split() for f in flags) and "--gravity" not in cmd.split()
    header = next((out / "c").glob("*.h")).read_text()
    for name in ("gravity_torque", "inverse_dynamics", "mass_matrix", "bias_torque", "coriolis_matrix",
                 "forward_dynamics", "l4_bias_acceleration", "l4_inverse_dynamics"):
        assert f"_{name}(" in header, name  # --dynamics implies --gravity
    payload = "--payload" in flags
    assert ("_inverse_dynamics_payload(" in header) == payload
    assert ("take the payload as a rigid body" in header) == payload


class IDynTreeDynamics(gs.IDynTreeGravity):
    """iDynTree's fixed-base M and inverse dynamics (the root link fixed, its twist and acceleration
    zero), reduced to screwgen's coordinates by the mimic map A: M_q = Aᵀ M A, τ_q = Aᵀ τ(A q̇, A q̈)."""

    def state(self, q, v, g):
        idt = self.idt
        s = idt.VectorDynSize.FromPython(self.angles(np.asarray(q, dtype=float)))
        ds = idt.VectorDynSize.FromPython(self.A @ np.asarray(v, dtype=float))
        assert self.kd.setRobotState(idt.Transform.Identity(), s, idt.Twist.Zero(), ds,
                                     idt.Vector3.FromPython(np.asarray(g, dtype=float)))

    def mass(self, q):
        self.state(q, np.zeros(self.mech.n), np.zeros(3))
        M = self.idt.MatrixDynSize(6 + len(self.names), 6 + len(self.names))
        assert self.kd.getFreeFloatingMassMatrix(M)
        return self.A.T @ M.toNumPy()[6:, 6:] @ self.A

    def rnea(self, q, v, a, g):
        idt = self.idt
        self.state(q, v, g)
        tau = idt.FreeFloatingGeneralizedTorques(self.model)
        assert self.kd.inverseDynamics(idt.Vector6.FromPython(np.zeros(6)),
                                       idt.VectorDynSize.FromPython(self.A @ np.asarray(a, dtype=float)),
                                       idt.LinkWrenches(self.model), tau)
        return tau.jointTorques().toNumPy() @ self.A


@pytest.mark.parametrize("case", gs.HAND_MADE)
def test_hand_made_cases_match_idyntree(case, tmp_path):
    src = tmp_path / f"{case}.urdf"
    src.write_text(gs.hand_made(case))
    rb = robot.read(src)
    ks, target, rb = robot.load(src, [rb.links[-1]], dynamics=True)
    ks = [k for k in ks if k.name in ("mass_matrix", "inverse_dynamics")]
    out = tmp_path / "out"
    gen.generate(ks, out, target)  # pure NumPy (no loops built): the same expressions as every backend's
    arm = load_module(f"dyn_cli_{case}_{abs(hash(str(out)))}", out / "numpy" / "__init__.py")
    (tmp_path / "snapped").mkdir()
    oracle = IDynTreeDynamics(gs.snapped_urdf(src, tmp_path / "snapped"), rb)
    rng = np.random.default_rng(sum(map(ord, case)))
    for q in random_q(rb, 4, seed=int(rng.integers(1 << 30))):
        v, a, g = rng.uniform(-2, 2, rb.n), rng.uniform(-3, 3, rb.n), rng.uniform(-10, 10, 3)
        for got, ref, what in ((arm.mass_matrix(q), oracle.mass(q), "M"),
                               (arm.inverse_dynamics(q, v, a, g), oracle.rnea(q, v, a, g), "RNEA")):
            got, ref = np.asarray(got, float).reshape(np.shape(ref)), np.asarray(ref, float)
            err = float(np.max(np.abs(got - ref))) / max(1.0, float(np.max(np.abs(ref))))
            assert err <= RTOL, f"{case} {what}: relative error {err:.2e} against iDynTree"
