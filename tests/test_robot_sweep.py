"""Every URDF of example-robot-data, as a new user would try it: it generates, and the generated
pose and Jacobians of its longest chain's tip agree with Pinocchio; or it is refused for the reason
listed here, in one line.

Each robot's ``F_jacobians`` kernel is generated in memory (lowered, its C and NumPy modules
rendered), and the NumPy module evaluated in pure NumPy (the C and CasADi of the same lowered code
are checked against it on UR5, Panda and Talos in tests/test_robot_pinocchio.py)."""
from __future__ import annotations

import sys

import numpy as np
import pytest

from robot_support import ROBOTS, PinocchioOracle, load_module, random_q

from screwgen.codegen.backends import CBackend, NumPyBackend
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import robot

URDFS = sorted(p.relative_to(ROBOTS).as_posix() for p in ROBOTS.rglob("*.urdf"))

#: What is refused, and why (the start of the one-line error).
REFUSED = {
    "alex_description/urdf/alex_psyonic_hands.urdf":
        "alex_psyonic_hands.urdf: joint Left_index_q2 <mimic>: mimics 'index_q1', which is not a joint of the robot",
    "hector_description/robots/quadrotor_base.urdf": "robot hector: no movable joints (every joint is fixed)",
    "iris_description/robots/iris_simple.urdf": "robot iris: no movable joints (every joint is fixed)",
    "ur_description/urdf/ur3.urdf": "ur3.urdf: no <robot name> (urdfdom requires one",
}
#: The models differ where a URDF writes a quarter turn to 11 digits (cos = 4.9e-12) and screwgen
#: takes it as exact (the documented snapping): up to 1e-9 over a humanoid's reach.
TOLERANCE = 1e-9


def test_the_package_holds_what_this_sweep_expects():
    assert len(URDFS) >= 60 and set(REFUSED) <= set(URDFS), URDFS


def longest_tip(rb) -> str:
    """The tip with the most coordinates on its chain (the first in tree order among equals)."""
    def moving(i):
        return sum(j.coordinate is not None for j in rb.chain_to(i))

    return max(rb.tips(), key=lambda ln: moving(rb.link_index(ln)))


def _module(files: dict[str, bytes], tmp_path, tag: str):
    for rel, data in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_bytes(data)
    mod = load_module(tag, tmp_path / "numpy" / "__init__.py")
    del sys.modules[tag]
    assert not mod.compiled_loops()  # pure NumPy: nothing was built
    return mod


@pytest.mark.parametrize("rel", URDFS)
def test_every_example_robot_generates_and_agrees_with_pinocchio_or_is_refused_saying_why(rel, tmp_path, capfd):
    src = ROBOTS / rel
    try:
        rb = robot.read(src)
        frame = longest_tip(rb)
        ks, target, rb = robot.from_mechanism(rb, [frame], src)
    except ValueError as e:
        assert rel in REFUSED, f"{rel} refused: {e}"
        assert str(e).startswith(REFUSED[rel]) and "\n" not in str(e), str(e)
        return
    assert rel not in REFUSED, f"{rel} generates, but the sweep expects: {REFUSED[rel]}"
    ident = dict(target.constants)["FRAMES"][frame]
    k = next(k for k in ks if k.name == f"{ident}_jacobians")
    files = gen.render([k], target, backends=(CBackend(), NumPyBackend()))
    mod = _module(files, tmp_path, f"sweep_{rb.name}_{abs(hash(rel))}")
    oracle = PinocchioOracle(src, rb)
    Q = random_q(rb, 3, seed=11)
    H, J_s, J_b = getattr(mod, k.name)(Q)
    for i, q in enumerate(Q):
        want = oracle.jacobians(q, frame)
        for got, ref, what in ((H[i], want[0], "H"), (J_s[i], want[1], "J_s"), (J_b[i], want[2], "J_b")):
            err = np.max(np.abs(got - ref)) if got.size else 0.0
            assert np.all(np.isfinite(got)) and err <= TOLERANCE, f"{rel} {frame} {what}: {err:.3g}"
    capfd.readouterr()
