"""bench/dynamics.py's baseline is right: the barycentric recursion written by hand in CasADi SX (what
the gravity kernels are timed against) gives Pinocchio's torques, with and without payload; and the
bench's Pinocchio coordinates map our q as the oracle's do."""
from __future__ import annotations

import numpy as np
import pytest

import gravity_support as gs
from robot_support import random_q, robot_file

from bench import dynamics


@pytest.mark.parametrize("label,rel,payload", dynamics.ROBOTS)
def test_hand_written_casadi_is_pinocchios(tmp_path, label, rel, payload):
    path = robot_file(rel)
    mech = gs.load(path)
    ref = gs.PinocchioGravity(gs.snapped_urdf(path, tmp_path), mech, payload=payload)
    plain = dynamics.hand_written(mech, None, "gravity_torque")
    loaded = dynamics.hand_written(mech, payload, "gravity_torque_payload")
    rng = np.random.default_rng(5)
    for q in random_q(mech, 4, seed=2):
        g = rng.normal(size=3) * 5
        mp, cp = 1.7, rng.normal(size=3) * 0.05
        assert gs.relative_error(np.array(plain(q, g)).ravel(), ref.tau(q, g)) < 1e-12
        assert gs.relative_error(np.array(loaded(q, g, mp, cp)).ravel(), ref.tau(q, g, mp, cp)) < 1e-12


def test_the_baseline_is_a_recursion_not_ad():
    """One cross product per joint: its SX graph has no more multiplications than a small multiple of
    the joints (AD or a generic RNEA with v = a = 0 would have several times more)."""
    mech = gs.load(robot_file(dynamics.ROBOTS[0][1]))
    f = dynamics.hand_written(mech, None, "gravity_torque")
    from bench.op_counts import casadi_arithmetic
    assert casadi_arithmetic(f) < 20 * mech.n
