"""Every example-robot-data description that screwgen reads and Pinocchio loads (arms, hands,
humanoids and legged robots, each on a fixed base: relative to its root link): the inverse dynamics,
the mass matrix and the bias torque of the model screwgen builds from the URDF (its moving links,
the fixed ones lumped in, the base parameters regrouped), evaluated on numbers through the very
derivations the kernels are generated from, against Pinocchio's rnea, crba and nonLinearEffects on
a random in-limit state and gravity. The generated kernels themselves are checked in
tests/test_dynamics_kernels.py on four of them; generating every one would take minutes each."""
from __future__ import annotations

import zlib

import numpy as np
import pytest
import sympy as sp

from robot_support import ROBOTS, random_q
from test_dynamics_kernels import DynamicsOracle, _close
from test_robot_sweep import REFUSED

from screwgen.codegen.robots import robot
from screwgen.codegen.robots import dynamics
from screwgen.derivations import crba, rnea

#: every URDF screwgen reads (tests/test_robot_sweep.py checks the refusals of the others)
URDFS = sorted(p.relative_to(ROBOTS).as_posix() for p in ROBOTS.rglob("*.urdf")
               if p.relative_to(ROBOTS).as_posix() not in REFUSED)


def _col(x) -> sp.Matrix:
    return sp.Matrix([sp.Float(float(e), 17) for e in x])


@pytest.mark.parametrize("rel", URDFS)
def test_dynamics_from_the_urdf_match_pinocchio(rel, seed=0):
    src = ROBOTS / rel
    rb = robot.read(src)
    oracle = DynamicsOracle(src, rb)
    tree, _ = dynamics.tree_of(rb)
    rng = np.random.default_rng(zlib.crc32(rel.encode()) + seed)
    n = rb.n
    q = random_q(rb, 1, seed=int(rng.integers(1 << 30)))[0]
    v, a = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
    g = rng.uniform(-10, 10, 3)
    joints = tree.motions(_col(q))
    tau = np.array(rnea.inverse_dynamics(tree, joints, _col(v), _col(a), _col(g)), dtype=float).ravel()
    M = np.array(crba.mass_matrix(tree, joints).tolist(), dtype=float)
    h = np.array(rnea.inverse_dynamics(tree, joints, _col(v), None, _col(g)), dtype=float).ravel()
    _close(tau, oracle.rnea(q, v, a, g), f"{rel} rnea")
    _close(M, oracle.mass(q), f"{rel} crba")
    _close(h, oracle.bias(q, v, g), f"{rel} nonLinearEffects")
