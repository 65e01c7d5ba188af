"""bench/robot.py: the naive CasADi chain it times against is the same kinematics as Pinocchio's,
and its table states the targets of bench/targets.py."""
from __future__ import annotations

import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from robot_support import PinocchioOracle, random_q, robot_file
from screwgen.codegen import robot as rb

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import robot as br  # noqa: E402


def expm(X):
    """The matrix exponential by its Taylor series (converged far below 1e-14 for |X| < 4)."""
    out, term = np.eye(4), np.eye(4)
    for k in range(1, 60):
        term = term @ X / k
        out = out + term
    return out


def _hat(xi):
    w, v = xi[:3], xi[3:]
    X = np.zeros((4, 4))
    X[:3, :3] = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    X[:3, 3] = v
    return X


@pytest.mark.parametrize("xi", [[0, 0, 1, 0, 0, 0], [0.6, 0, 0.8, 0.1, -0.3, 0.2], [0, 0, 0, 0, 0.6, 0.8]])
def test_joint_exp_is_the_matrix_exponential(xi):
    xi = np.array(xi, float)
    th = ca.SX.sym("th")
    f = ca.Function("e", [th], [ca.densify(br.joint_exp(xi, th))])
    for t in (0.0, 0.7, -2.9):
        np.testing.assert_allclose(np.array(f(t)), expm(_hat(xi) * t), atol=1e-14)


@pytest.mark.parametrize("label, rel, frame", br.ROBOTS[:2])
def test_the_naive_chain_matches_pinocchio(label, rel, frame):
    """UR5 and Panda (through its mimic finger): H, J_s, J_b against Pinocchio (1e-9 where the
    reader snapped UR5's near-quarter-turn origins, as tests/test_robot_pinocchio.py)."""
    tol = 1e-9 if label == "UR5" else 1e-12
    robot = rb.read(robot_file(rel))
    f = br.naive_function(robot, frame, "k")
    oracle = PinocchioOracle(robot_file(rel), robot)
    for q in random_q(robot, 4, seed=3):
        H, J_s, J_b = (np.array(x) for x in f(q))
        H_p, Js_p, Jb_p = oracle.jacobians(q, frame)
        np.testing.assert_allclose(H, H_p, atol=tol)
        np.testing.assert_allclose(J_s, Js_p, atol=tol)
        np.testing.assert_allclose(J_b, Jb_p, atol=tol)
    # the outputs are dense and cse'd: no structural zero is left for the C to skip
    assert all(f.sparsity_out(i).is_dense() for i in range(3))


def _row(**kw):
    m = {"ops": 300, "cas_ops": 400, "errors": {"sg_d": 1e-16, "cas_d": 0.0},
         "ns": {"sg_d": 80.0, "cas_d": 120.0, "sg_f": 60.0, "cas_f": 100.0, "pin_d": 200.0},
         "ir": {"sg_d": 1500.0, "cas_d": 1400.0}, "libm_ir": 1000.0}
    m.update(kw)
    case = type("Case", (), {"label": "toy", "frame": "tip", "joints": 6, "robot": type("R", (), {"n": 6})})()
    return case, m


def test_the_table_says_pass_and_fail_per_target():
    text = br.markdown([_row()])
    row = next(ln for ln in text.splitlines() if ln.startswith("| toy"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[5] == "0.75 PASS"  # 300 / 400 ≤ 0.8
    assert cells[9] == "**FAIL**"  # 1500 instructions > CasADi's 1400
    assert cells[13] == "1.50 PASS"  # ns: CasADi / ours
    assert cells[14] == "2.5 **FAIL**"  # Pinocchio only 2.5x slower than ours
    assert cells[16] == "67%"  # libm's 1000 of our 1500 instructions
    assert "0.90 **FAIL**" in br.markdown([_row(ops=360)])


def test_one_executable_runs_both_and_they_agree(tmp_path):
    """UR5's build: screwgen's ur5_* C (name and prefix not the chapter's) and CasADi's C, checked
    against the naive chain in double; the Ir counts come from the kernels' own functions."""
    label, rel, frame = br.ROBOTS[0]
    case = br.RobotCase(label, robot_file(rel), frame, tmp_path, pinocchio=False)  # g++ on Pinocchio: 40 s
    n = case.low.kernel.name
    assert n == "tool0_jacobians" and (tmp_path / "ur5.c").is_file()
    e = case.build.verify()[n]
    assert e["sg_d"] <= 1e-12 and e["cas_d"] <= 1e-12 and e["sg_f"] <= 1e-5 and e["cas_f"] <= 1e-5
    assert case.low.op_count < br.casadi_arithmetic(case.casadi)
    cg = case.build.callgrind([n])
    if cg is not None:
        assert set(cg[n]) == {"sg_d", "cas_d", "sg_f", "cas_f"}
        assert case.libm_ir() == 0  # its six (sin, cos) pairs are the C runtime's sincos, not libm's


@pytest.mark.parametrize("label, rel, frame", br.ROBOTS)
def test_pinocchio_configuration_and_columns_are_the_oracles(label, rel, frame):
    """The C++ variant's q table and column map: the same as the test oracle's (mimic joints
    expanded, continuous joints as cos/sin)."""
    import pinocchio as pin
    robot = rb.read(robot_file(rel))
    oracle = PinocchioOracle(robot_file(rel), robot)
    A, config = br.pinocchio_coordinates(robot, pin.buildModelFromUrdf(str(robot_file(rel))))
    assert A.shape == (oracle.model.nv, robot.n)
    for q in random_q(robot, 3, seed=5):
        np.testing.assert_allclose(config(q), oracle.config(q), atol=1e-15)
        # column k of Pinocchio's velocity Jacobian, mapped to our coordinates
        J = np.arange(6 * oracle.model.nv, dtype=float).reshape(6, -1)
        np.testing.assert_allclose(J @ A, oracle._per_coordinate(J), atol=1e-12)
