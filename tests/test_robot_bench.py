"""bench/robot.py: the CasADi chains it measures against (the careful one, the baseline, and the
naive one) are the same kinematics as Pinocchio's and Modern Robotics', and its table states the
targets of bench/targets.py."""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from robot_support import PinocchioOracle, random_q, robot_file
from screwgen.codegen.robots import robot as rb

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


#: the bench's frames and, beside them, frames through a mimic joint (Panda's right finger, Talos's
#: fingertip) and a frame of Talos's other arm
CHAINS = br.ROBOTS + (("Panda", "panda_description/urdf/panda.urdf", "panda_rightfinger"),
                      ("Talos", "talos_data/robots/talos_full_v2.urdf", "gripper_left_fingertip_3_link"),
                      ("Talos", "talos_data/robots/talos_full_v2.urdf", "arm_right_7_link"))


@pytest.mark.parametrize("label, rel, frame", CHAINS)
@pytest.mark.parametrize("build", [br.careful_function, br.naive_function])
def test_the_casadi_chains_match_pinocchio(build, label, rel, frame):
    """H, J_s, J_b of both CasADi chains against Pinocchio (1e-9 where the reader snapped UR5's and
    Talos's near-quarter-turn origins, as tests/test_robot_pinocchio.py)."""
    tol = 1e-12 if label == "Panda" else 1e-9
    robot = rb.read(robot_file(rel))
    f = build(robot, frame, "k")
    oracle = PinocchioOracle(robot_file(rel), robot)
    for q in random_q(robot, 4, seed=3):
        H, J_s, J_b = (np.array(x) for x in f(q))
        H_p, Js_p, Jb_p = oracle.jacobians(q, frame)
        np.testing.assert_allclose(H, H_p, atol=tol)
        np.testing.assert_allclose(J_s, Js_p, atol=tol)
        np.testing.assert_allclose(J_b, Jb_p, atol=tol)
    # the outputs are dense and cse'd: no structural zero is left for the C to skip
    assert all(f.sparsity_out(i).is_dense() for i in range(3))


@pytest.mark.parametrize("case", ["odd_space", "ur5_space"])
def test_the_careful_chain_of_helical_and_prismatic_screws_matches_modern_robotics(tmp_path, case):
    """A product-of-exponentials chain with a helical axis, a scaled rotation axis and a scaled
    prismatic axis (tests/test_robot_poe.py's): the careful chain's translation of a helical joint
    and its prismatic columns against Modern Robotics."""
    from test_robot_poe import CASES, _mr

    src = tmp_path / "robot.json"
    src.write_text(json.dumps(CASES[case]))
    robot = rb.read(src)
    f = br.careful_function(robot, CASES[case]["frame"], "k")
    for q in np.random.default_rng(2).uniform(-np.pi, np.pi, (4, robot.n)):
        for got, want in zip(f(q), _mr(CASES[case], q)):
            np.testing.assert_allclose(np.array(got), want, atol=1e-12)


@pytest.mark.parametrize("label, rel, frame", br.ROBOTS)
def test_the_careful_chain_is_the_cheaper_casadi_chain(label, rel, frame, tmp_path):
    """The baseline is the better of the two chains a CasADi user writes, and it folds what a careful
    user's SX folds: Rodrigues of an axis-aligned axis is the elementary rotation (no 1 − (1 − c))."""
    robot = rb.read(robot_file(rel))
    careful, naive = (br.casadi_arithmetic(g(robot, frame, "k")) for g in (br.careful_function, br.naive_function))
    assert careful < 0.5 * naive
    th = ca.SX.sym("th")
    one = tmp_path / "one.urdf"
    one.write_text('<robot name="one"><link name="a"/><link name="b"/><joint name="j" type="continuous">'
                   '<parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>')
    R = ca.densify(br.careful_function(rb.read(one), "b", "k")(th)[0])
    assert str(R[2, 2]) == "1" and str(R[0, 0]) == "cos(th)"


def _row(**kw):
    m = {"ops": 300, "cas_ops": 400, "naive_ops": 900, "errors": {"sg_d": 1e-16, "cas_d": 0.0},
         "ns": {"sg_d": 80.0, "cas_d": 120.0, "sg_f": 60.0, "cas_f": 100.0, "pin_d": 200.0},
         "ir": {"sg_d": 1500.0, "cas_d": 1400.0, "pin_d": 3750.0}, "naive_ir": 3000.0, "libm_ir": 1000.0}
    m.update(kw)
    case = type("Case", (), {"label": "UR5", "frame": "tip", "joints": 6, "robot": type("R", (), {"n": 6})})()
    return case, m


def test_the_table_says_pass_and_fail_per_target():
    def cells(text):
        row = next(ln for ln in text.splitlines() if ln.startswith("| UR5"))
        return [c.strip() for c in row.strip("|").split("|")]

    c = cells(br.markdown([_row()]))
    assert c[5] == "0.75 PASS"  # 300 / 400 ≤ 0.8
    assert c[6] == "≤ 298 **FAIL**"  # the absolute target for UR5
    assert c[10] == "1.07 **FAIL**"  # 1500 instructions > 0.75 × CasADi's 1400
    assert c[13] == "2.5 **FAIL**"  # Pinocchio only 2.5x more instructions than ours
    assert c[17] == "1.50"  # ns: careful CasADi / ours
    assert c[20] == "71%"  # libm's 1000 of the careful chain's 1400 instructions
    c = cells(br.markdown([_row(ops=360, ir={"sg_d": 1000.0, "cas_d": 1400.0, "pin_d": 3000.0})]))
    assert (c[5], c[10], c[13]) == ("0.90 **FAIL**", "0.71 PASS", "3.0 PASS")
    assert cells(br.markdown([_row(ops=298)]))[6] == "≤ 298 PASS"


def test_one_executable_runs_both_and_they_agree(tmp_path):
    """UR5's build: screwgen's ur5_* C (name and prefix not the chapter's) and the careful chain's C,
    checked against the naive chain in double; the naive chain's build beside it; the Ir counts come
    from the kernels' own functions."""
    label, rel, frame = br.ROBOTS[0]
    case = br.RobotCase(label, robot_file(rel), frame, tmp_path, pinocchio=False)  # g++ on Pinocchio: 40 s
    n = case.low.kernel.name
    assert n == "tool0_jacobians" and (tmp_path / "ur5.c").is_file()
    e = case.build.verify()[n]
    assert e["sg_d"] <= 1e-12 and e["cas_d"] <= 1e-12 and e["sg_f"] <= 1e-5 and e["cas_f"] <= 1e-5
    assert case.naive_build.verify()[n]["cas_d"] <= 1e-12
    assert br.casadi_arithmetic(case.casadi) < br.casadi_arithmetic(case.naive)
    cg = case.build.callgrind([n])
    if cg is not None:
        assert set(cg[n]) == {"sg_d", "cas_d", "sg_f", "cas_f"}
        assert 0 < case.libm_ir() < cg[n]["cas_d"]  # the careful chain's six libm sincos, inside its count
        body = br.function_body((tmp_path / "ur5.c").read_text(), f"ur5_{n}")
        assert "ur5__sincos(" in body and not re.search(r"\b(?:sin|cos)\(", body)  # ours: the C runtime's


def test_pinocchio_calls_visit_the_fewer_joints():
    """One pass over the model for an arm, two over the frame's support on a humanoid."""
    import pinocchio as pin
    calls = {label: br.pinocchio_calls(pin.buildModelFromUrdf(str(robot_file(rel))), frame)
             for label, rel, frame in br.ROBOTS}
    assert calls == {"UR5": br.PIN_WHOLE, "Panda": br.PIN_WHOLE, "Talos": br.PIN_SUPPORT}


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


def test_the_cs_and_tick_build_runs_every_kernel_and_they_agree(tmp_path):
    """UR5's kernels for the (cos, sin) and tick section in one build, each checked against CasADi's
    evaluation of its own expressions; the table reads the instructions and ns of each."""
    label, rel, frames = br.TICK_ROBOTS[0]
    case = br.TickCase(label, robot_file(rel), frames, tmp_path)
    assert set(case.lows) == {"tool0_jacobians", "tool0_jacobians_cs", "cos_sin", "tick", "tick_cs"}
    errors = case.build.verify()
    assert all(e["sg_d"] <= 1e-12 and e["sg_f"] <= 1e-5 for e in errors.values()), errors
    ops = {n: low.op_count for n, low in case.lows.items()}
    m = {"ops": ops, "err": 1e-16, "ir": {n: {"sg_d": 100.0 + i} for i, n in enumerate(ops)},
         "ns": {n: {"sg_d": 10.0 + i} for i, n in enumerate(ops)}}
    text = br.cs_tick_markdown([(case, m)])
    cs_row = next(ln for ln in text.splitlines() if ln.startswith("| UR5 | tool0_jacobians"))
    cells = [c.strip() for c in cs_row.strip("|").split("|")]
    assert cells[5:9] == ["100", "101", "102", f"{(101 + 102) / 100:.2f}"]
    tick_row = next(ln for ln in text.splitlines() if ln.startswith("| UR5 | tool0 |"))
    cells = [c.strip() for c in tick_row.strip("|").split("|")]
    assert cells[2:7] == [str(ops["tool0_jacobians"]), str(ops["tick"]), "100", "103", "1.03"]
