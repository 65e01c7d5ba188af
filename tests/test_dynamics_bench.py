"""bench/dynamics_sx.py's baselines are right: every recursion written by hand in CasADi SX (what the
dynamics kernels are timed against: RNEA, CRBA, the bias torque, the Coriolis matrix by Pinocchio's
algorithm, forward dynamics by ABA and by CRBA + LTDL, J̇q̇) gives Pinocchio's values on random states,
on the model screwgen's kernels use (the lumped links, not regrouped)."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from robot_support import random_q, robot_file
from test_dynamics_kernels import GRAVITIES, DynamicsOracle, _close

from screwgen.codegen.robots import robot
from screwgen.codegen.robots import dynamics

from bench import dynamics_sx
from bench.op_counts import casadi_arithmetic

#: URDF, the J̇q̇ frame: a 6-joint arm, a 9-joint arm with a mimic finger (no ABA), a 7-joint arm
CASES = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "panda": ("panda_description/urdf/panda.urdf", "panda_hand"),
    "talos_arm": ("talos_data/robots/talos_left_arm.urdf", "gripper_left_fingertip_3_link"),
}
ROLES = ("inverse_dynamics", "mass_matrix", "coriolis_matrix", "bias_acceleration")


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request):
    rel, frame = CASES[request.param]
    src = robot_file(rel)
    rb = robot.read(src)
    tree, rides = dynamics.tree_of(rb, regroup=False)
    k, H = rides[rb.link_index(frame)]
    model = dynamics_sx.Model(tree)
    fns = dynamics_sx.functions(model, {r: r for r in ROLES}, frame=(k, H))
    fns["bias_torque"] = dynamics_sx.bias_function(model, "bias_torque")
    n = rb.n
    q, qd, tau, g = ca.SX.sym("q", n), ca.SX.sym("q_dot", n), ca.SX.sym("tau", n), ca.SX.sym("g", 3)
    ways = {"CRBA + LTDL": dynamics_sx.crba_forward}
    if dynamics_sx.one_body_per_coordinate(model):
        ways["ABA"] = dynamics_sx.aba
    forward = {w: ca.Function("forward", [q, qd, tau, g], [f(model, q, qd, tau, g)]) for w, f in ways.items()}
    return rb, DynamicsOracle(src, rb), frame, fns, forward


def _arr(x) -> np.ndarray:
    return np.array(x, dtype=float)


def test_hand_written_sx_is_pinocchios(case):
    rb, oracle, frame, fns, forward = case
    rng = np.random.default_rng(11)
    for i, q in enumerate(random_q(rb, 4, seed=3)):
        v, a, tau = (rng.uniform(-2, 2, rb.n) for _ in range(3))
        g = GRAVITIES[i % len(GRAVITIES)]
        _close(_arr(fns["inverse_dynamics"](q, v, a, g)).ravel(), oracle.rnea(q, v, a, g), "RNEA")
        _close(_arr(fns["bias_torque"](q, v, g)).ravel(), oracle.bias(q, v, g), "bias torque")
        _close(_arr(fns["mass_matrix"](q)), oracle.mass(q), "CRBA")
        _close(_arr(fns["coriolis_matrix"](q, v)), oracle.coriolis(q, v), "Coriolis (computeCoriolisMatrix's algorithm)")
        for way, f in forward.items():
            _close(_arr(f(q, v, tau, g)).ravel(), oracle.forward(q, v, tau, g), f"forward dynamics ({way})")
        As, Ab, acc = oracle.bias_acceleration(q, v, frame)
        got = fns["bias_acceleration"](q, v)
        for x, ref, what in zip(got, (As, Ab, acc), ("J̇_s q̇", "J̇_b q̇", "classical acceleration")):
            _close(_arr(x).ravel(), ref, what)


def test_the_expert_picks_the_cheaper_forward_dynamics(case):
    rb, oracle, frame, fns, forward = case
    model = dynamics_sx.Model(dynamics.tree_of(rb, regroup=False)[0])
    f, way, ops = dynamics_sx.forward_function(model, "forward_dynamics")
    assert set(ops) == set(forward)
    assert ops[way] == min(ops.values()) == casadi_arithmetic(f)


def _table_case():
    from types import SimpleNamespace

    from bench import dynamics_kernels as dk
    names = {r: r for r in dk.ROLES}
    case = SimpleNamespace(label="panda", names=names, robot=SimpleNamespace(n=8), forward_way="CRBA + LTDL",
                           forward_ops={"CRBA + LTDL": 2173}, generation_s=1.0)
    m = {"ops": {n: 100 for n in names}, "cas_ops": {n: 200 for n in names},
         "ir": {n: {"sg_d": 1000.0, "cas_d": 2000.0, "pin_d": 4500.0} for n in names},
         "ns": {n: {"sg_d": 100.0, "cas_d": 200.0, "pin_d": 600.0, "sg_f": 90.0, "cas_f": 190.0} for n in names},
         "errors": {n: {"sg_d": 1e-15, "cas_d": 1e-15, "pin_d": 0.0, "sg_f": 1e-7} for n in names},
         "noise": "100 of 100 rounds kept, interquartile range ≤ 3% of the median (coriolis_matrix pin_d)",
         "bytes": {n: 34230 for n in names}}
    return case, m


def test_the_table_gives_pinocchio_by_instructions_beside_the_ns_bar():
    from bench import dynamics_kernels as dk
    case, m = _table_case()
    m["ns"]["coriolis_matrix"]["pin_d"] = 420.0  # 4.2x by ns, 4.5x by instructions
    text = dk.markdown([(case, m)])
    head = [c.strip() for c in next(line for line in text.splitlines() if line.startswith("| robot")).split("|")[1:-1]]
    rows = {c[1]: c for c in ([x.strip() for x in line.split("|")[1:-1]] for line in text.splitlines()
                              if line.startswith("| panda"))}
    col = {h: i for i, h in enumerate(head)}
    assert rows["mass_matrix"][col["Pinocchio / sg: Ir"]] == "4.5"
    assert rows["mass_matrix"][col["Pinocchio / sg: ns (≥ 5)"]] == "6.0 PASS"
    assert rows["coriolis_matrix"][col["Pinocchio / sg: ns (≥ 5)"]] == "4.2 **FAIL**"
    assert rows["coriolis_matrix"][col["sg code bytes"]] == "34230"
    assert "panda: 100 of 100 rounds kept, interquartile range ≤ 3% of the median (coriolis_matrix pin_d)." in text
    assert "CLOCK_THREAD_CPUTIME_ID" in text
