"""Every URDF of example-robot-data with --gravity, as a new user would try it: its gravity_torque and
potential_energy agree with Pinocchio to 1e-12 (fixed base, random in-range q, several g), or it is
refused for the reason listed here, in one line, naming the link.

The two kernels are generated in memory (lowered, the C and NumPy files rendered, NumPy run in pure NumPy;
the C and CasADi of the same lowered code are checked against it in tests/test_gravity_robot.py).
Pinocchio reads a copy of the URDF whose near-quarter-turn angles are written as the nearest double
of k·π/2 (screwgen's reader takes them as exact), so that 1e-12 compares the gravity."""
from __future__ import annotations

import sys

import numpy as np
import pytest

import gravity_support as gs
from robot_support import ROBOTS, load_module, random_q
from test_robot_sweep import REFUSED as KINEMATICS_REFUSED

from screwgen.codegen.backends import CBackend, NumPyBackend
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import robot

URDFS = sorted(p.relative_to(ROBOTS).as_posix() for p in ROBOTS.rglob("*.urdf"))
_TRIANGLE = "the principal moments break the triangle inequality (I1 + I2 >= I3)"
_PSD = "the inertia tensor is not positive semidefinite"
#: Refused with --gravity (beyond what the kinematics refuse): a link whose inertia the kernels use
#: and no rigid body has (the root link's own and its fixed children's are unused, not checked).
NONPHYSICAL = {
    "allegro_hand_description/urdf/allegro_left_hand.urdf": ("link_11.0", _TRIANGLE),
    "allegro_hand_description/urdf/allegro_right_hand.urdf": ("link_3.0", _TRIANGLE),
    "hyq_description/robots/hyq_no_sensors.urdf": ("lf_foot", _TRIANGLE),
    "icub_description/robots/icub.urdf": ("l_ankle_2", _PSD),
    "icub_description/robots/icub_reduced.urdf": ("l_ankle_2", _PSD),
    "pr2_description/urdf/pr2.urdf": ("sensor_mount_link", _TRIANGLE),
    "romeo_description/urdf/romeo_laas_small.urdf": ("LShoulderYaw_link", _TRIANGLE),
    "romeo_description/urdf/romeo_small.urdf": ("RShoulderYawLink", _TRIANGLE),
}
TOL = 1e-12
GRAVITY = np.array([[0.0, 0.0, -9.81], [2.0, -3.0, -8.5]])


def test_the_package_holds_what_this_sweep_expects():
    assert len(URDFS) >= 60 and set(NONPHYSICAL) <= set(URDFS)


def _kernels_module(ks, target, tmp_path, tag):
    files = gen.render(ks, target, backends=[CBackend(), NumPyBackend()])
    for rel, data in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_bytes(data)
    mod = load_module(tag, tmp_path / "numpy" / "__init__.py")
    del sys.modules[tag]
    return mod


@pytest.mark.parametrize("rel", URDFS)
def test_every_example_robot_agrees_with_pinocchio_or_is_refused_saying_why(rel, tmp_path):
    src = ROBOTS / rel
    try:
        mech = robot.read(src)
        ks, target, _ = robot.from_mechanism(mech, [mech.tips()[0]], src, gravity=True)
    except robot.RobotError as e:
        if rel in KINEMATICS_REFUSED:  # refused before gravity, as tests/test_robot_sweep.py expects
            assert str(e).startswith(KINEMATICS_REFUSED[rel]), str(e)
            return
        assert rel in NONPHYSICAL, f"{rel} refused: {e}"
        link, rule = NONPHYSICAL[rel]
        assert f"link {link} <inertial>" in str(e) and rule in str(e) and "\n" not in str(e), str(e)
        return
    assert rel not in NONPHYSICAL and rel not in KINEMATICS_REFUSED, f"{rel} generates, but the sweep expects a refusal"
    ks = [k for k in ks if k.name in ("gravity_torque", "potential_energy")]
    mod = _kernels_module(ks, target, tmp_path, f"sweep_{mech.name}_{abs(hash(rel))}")
    ref = gs.PinocchioGravity(gs.snapped_urdf(src, tmp_path), mech)
    assert mod.MASS == pytest.approx(ref.mass(), rel=1e-14)
    Q = random_q(mech, 2, seed=len(rel))
    for q in Q:
        for g in GRAVITY:
            assert gs.relative_error(mod.gravity_torque(q, g), ref.tau(q, g)) < TOL, (q, g)
            assert abs(mod.potential_energy(q, g) - ref.U(q, g)) < TOL * max(ref.mass(), 1.0) * 10.0


@pytest.mark.parametrize("rel", ["pr2_description/urdf/pr2.urdf", "allegro_hand_description/urdf/allegro_left_hand.urdf"])
def test_a_refused_robot_generates_with_allow_nonphysical_inertia(rel, tmp_path):
    """--allow-nonphysical-inertia: the same torques as Pinocchio (which takes the inertials as they
    are), and the notes name every link."""
    src = ROBOTS / rel
    mech = robot.read(src)
    ks, target, _ = robot.from_mechanism(mech, [mech.tips()[0]], src, gravity=True, allow_nonphysical=True)
    noted = [n for n in target.notes if n.startswith("Nonphysical inertia generated anyway")]
    assert len(noted) == len(gs_violations(mech)) >= 1
    ks = [k for k in ks if k.name == "gravity_torque"]
    mod = _kernels_module(ks, target, tmp_path, f"allow_{mech.name}")
    ref = gs.PinocchioGravity(gs.snapped_urdf(src, tmp_path), mech)
    for q in random_q(mech, 2, seed=1):
        assert gs.relative_error(mod.gravity_torque(q, GRAVITY[1]), ref.tau(q, GRAVITY[1])) < TOL


def gs_violations(mech):
    from screwgen.codegen.robots import inertials

    return inertials.violations(mech)
