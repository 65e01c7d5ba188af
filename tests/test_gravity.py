"""derivations/gravity.py on numbers: τ_g, U, c and J_c of the barycentric recursion against Pinocchio
and iDynTree (each with its own URDF parser) on hand-made URDFs of every inertial case, several g
(a wall- and a ceiling-mounted arm too), a payload against Pinocchio's appended body, and arms of
example-robot-data; the properties τ_g = ∂U/∂q and linearity in the payload on numbers."""
from __future__ import annotations

import numpy as np
import pytest

import gravity_support as gs
from robot_support import random_q, robot_file

#: gravity vectors in the root frame: floor, wall, ceiling, tilted, and a generic one
GRAVITY = (np.array([0.0, 0.0, -9.81]), np.array([9.81, 0.0, 0.0]), np.array([0.0, 0.0, 9.81]),
           np.array([0.0, -3.4, -9.2]), np.array([1.3, -2.1, 4.4]))
TOL = 1e-12
ARMS = (("ur_description/urdf/ur5_robot.urdf", "tool0"), ("panda_description/urdf/panda.urdf", "panda_hand"),
        ("talos_data/robots/talos_left_arm.urdf", "arm_left_7_link"))


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    d = tmp_path_factory.mktemp("gravity")
    out = {}
    for case in gs.HAND_MADE:
        p = d / f"{case}.urdf"
        p.write_text(gs.hand_made(case))
        mech = gs.load(p)
        out[case] = (p, mech, gs.Derived(mech))
    return out


def _qs(mech, k=6, seed=0):
    return random_q(mech, k, seed)


@pytest.mark.parametrize("engine", ["pinocchio", "idyntree"])
@pytest.mark.parametrize("case", gs.HAND_MADE)
def test_hand_made_against_both_engines(cases, case, engine):
    path, mech, ours = cases[case]
    ref = gs.PinocchioGravity(path, mech) if engine == "pinocchio" else gs.IDynTreeGravity(path, mech)
    scale = ours.mass * 9.81  # U's terms are m g·x with |x| < 1 m here
    for q in _qs(mech):
        for g in GRAVITY:
            assert gs.relative_error(ours.tau(q, g), ref.tau(q, g)) < TOL, (q, g)
            assert abs(ours.U(q, g) - ref.U(q, g)) < TOL * scale, (q, g)
        c, J = ours.com(q)
        c_ref, J_ref = ref.com(q)
        assert gs.relative_error(c, c_ref) < TOL and gs.relative_error(J, J_ref) < TOL


def test_total_mass_is_the_moving_links(cases):
    """The published mass is that of the moving links: Pinocchio's joints 1..n, not the root's group."""
    for case, (path, mech, ours) in cases.items():
        assert ours.mass == pytest.approx(gs.PinocchioGravity(path, mech).mass(), rel=1e-15), case
    path, mech, ours = cases["fixed_child"]
    assert ours.mass < sum(i.mass for i in mech.inertials if i is not None)


@pytest.mark.parametrize("case", gs.HAND_MADE)
def test_every_frame_choice_agrees(cases, case):
    """Each joint's torque computed after its motion, before it, or in the cheaper: the same numbers."""
    path, mech, ours = cases[case]
    pre, post = (gs.Derived(mech, frames=f, only=("gravity_torque",)) for f in ("pre", "post"))
    for q in _qs(mech, 3):
        g = GRAVITY[4]
        ref = ours.tau(q, g)
        assert gs.relative_error(pre.tau(q, g), ref) < 1e-14 and gs.relative_error(post.tau(q, g), ref) < 1e-14


@pytest.mark.parametrize("case,frame", [("rotated", "l4"), ("fixed_child", "tool"), ("fixed_chain", "f2"),
                                        ("kinds", "l4"), ("massless", "l2")])
def test_payload_against_an_appended_body(cases, case, frame):
    """A point mass m_p at c_p in the axes of a link (a moving one, or one fixed to it): Pinocchio with
    the body appended to that link's joint; m_p = 0 gives the payload-free torques; the torques are
    affine in (m_p, m_p c_p)."""
    path, mech, _ = cases[case]
    ours = gs.Derived(mech, payload=frame, only=("gravity_torque_payload", "potential_energy_payload"))
    plain = cases[case][2]
    ref = gs.PinocchioGravity(path, mech, payload=frame)
    rng = np.random.default_rng(3)
    for q in _qs(mech, 4):
        g = GRAVITY[int(rng.integers(len(GRAVITY)))]
        mp, cp = float(rng.uniform(0.1, 3)), rng.normal(size=3) * 0.1
        assert gs.relative_error(ours.tau(q, g, mp, cp), ref.tau(q, g, mp, cp)) < TOL
        assert abs(ours.U(q, g, mp, cp) - ref.U(q, g, mp, cp)) < TOL * (ours.tau(q, g).size + mp) * 9.81
        assert gs.relative_error(ours.tau(q, g, 0.0, cp), plain.tau(q, g)) < 1e-15
        # affine in (m_p, h = m_p c_p): τ(2 m_p, c_p) − τ(m_p, c_p) = τ(m_p, c_p) − τ(0)
        t0, t1, t2 = ours.tau(q, g, 0.0, cp), ours.tau(q, g, mp, cp), ours.tau(q, g, 2 * mp, cp)
        assert gs.relative_error(t2 - t1, t1 - t0) < 1e-12


def test_torque_is_the_gradient_of_the_potential(cases):
    """τ_g = ∂U/∂q by central differences (a numeric property; the proof is gravity:gradient)."""
    path, mech, ours = cases["kinds"]
    h = 1e-6
    for q in _qs(mech, 3):
        g = GRAVITY[3]
        grad = np.array([(ours.U(q + h * e, g) - ours.U(q - h * e, g)) / (2 * h) for e in np.eye(mech.n)])
        np.testing.assert_allclose(ours.tau(q, g), grad, rtol=1e-7, atol=1e-8)
        # τ_g = −M J_cᵀ g
        _, J = ours.com(q)
        np.testing.assert_allclose(ours.tau(q, g), -ours.mass * J.T @ g, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("rel,frame", ARMS)
def test_arms_against_pinocchio(tmp_path, rel, frame):
    """UR5, Panda (a mimic finger), Talos's left arm: τ_g, U, c, J_c, with and without payload."""
    path = robot_file(rel)
    mech = gs.load(path)
    snapped = gs.snapped_urdf(path, tmp_path)
    ours, ref = gs.Derived(mech, payload=frame), gs.PinocchioGravity(snapped, mech, payload=frame)
    for q in random_q(mech, 5, seed=7):
        for g in GRAVITY[:4]:
            assert gs.relative_error(ours.tau(q, g), ref.tau(q, g)) < TOL
            assert gs.relative_error(ours.tau(q, g, 1.2, (0.01, -0.02, 0.05)),
                                     ref.tau(q, g, 1.2, (0.01, -0.02, 0.05))) < TOL
            assert abs(ours.U(q, g) - ref.U(q, g)) < TOL * ours.mass * 9.81
        c, J = ours.com(q)
        c_ref, J_ref = ref.com(q)
        assert gs.relative_error(c, c_ref) < TOL and gs.relative_error(J, J_ref) < TOL
