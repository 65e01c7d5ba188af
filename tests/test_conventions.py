"""screwgen.conventions against Pinocchio: each conversion turns screwgen's result into the
other library's for the same object (twists, wrenches, Adjoint, ad, Jacobians of exp/log and of
a chain, log, storage of SE(3) with quaternions, Featherstone's Plücker transforms)."""
from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

import screwgen.conventions as cv
import screwgen.numpy as sg
from harness import ROOT, assert_close, poses, vectors
from screwgen.codegen.support.samples import SAMPLE_SETS, hat3

sets = pytest.mark.parametrize("set_name", SAMPLE_SETS)


def scale(*xs) -> float:
    return max([1.0] + [float(np.abs(x).max()) for x in xs])


@sets
def test_twist_transform_is_pinocchio_act_in_the_other_order(set_name):
    for H, T in zip(poses(set_name, seed=1), vectors(set_name, 6, seed=2)):
        m = pin.SE3(H).act(pin.Motion(cv.to_pinocchio_motion(T)))
        assert_close(sg.twist_transform(H, T), cv.from_pinocchio_motion(m), scale=scale(H) * scale(T))


@sets
def test_wrench_transform_is_pinocchio_act_inv(set_name):
    for H, W in zip(poses(set_name, seed=3), vectors(set_name, 6, seed=4)):
        M, f = pin.SE3(H), pin.Force(cv.to_pinocchio_force(W))
        assert_close(sg.wrench_transform(H, W), cv.from_pinocchio_force(M.actInv(f)), scale=scale(H) * scale(W))
        if set_name == "random":  # and not act: the direction matters
            assert not np.allclose(sg.wrench_transform(H, W), cv.from_pinocchio_force(M.act(f)))


@sets
def test_adjoint_and_ad_are_pinocchio_action_matrices_with_blocks_swapped(set_name):
    for H, T in zip(poses(set_name, seed=5), vectors(set_name, 6, seed=6)):
        assert_close(sg.se3_adjoint(H), cv.swap_blocks(pin.SE3(H).toActionMatrix()), scale=scale(H) ** 2)
        assert_close(cv.swap_blocks(sg.se3_adjoint(H)), pin.SE3(H).action, scale=scale(H) ** 2)
        assert_close(sg.se3_ad(T), cv.swap_blocks(pin.Motion(cv.to_pinocchio_motion(T)).action), scale=scale(T))


@sets
def test_log_and_right_jacobians_are_pinocchios_with_blocks_swapped(set_name):
    for H in poses(set_name, seed=7):
        T = sg.se3_log(H)
        assert_close(T, cv.from_pinocchio_motion(pin.log6(pin.SE3(H))), rtol=1e-9, scale=scale(H))
        m = pin.Motion(cv.to_pinocchio_motion(T))
        assert_close(sg.se3_right_jacobian(T), cv.swap_blocks(pin.Jexp6(m)), rtol=1e-9, scale=scale(T))
        # J_l(T) = J_r(−T): a left Jacobian is Pinocchio's right one at −T
        assert_close(sg.se3_left_jacobian(T), cv.swap_blocks(pin.Jexp6(-m)), rtol=1e-9, scale=scale(T))


def test_a_chain_jacobian_in_pinocchio_rows_gives_screwgen_twists():
    model = pin.buildSampleModelManipulator()
    data = model.createData()
    rng = np.random.default_rng(8)
    q, v = pin.randomConfiguration(model), rng.standard_normal(model.nv)
    pin.computeJointJacobians(model, data, q)
    pin.forwardKinematics(model, data, q, v)
    for jid in range(1, model.njoints):
        J_b = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL)  # rows (v, ω)
        T_b = cv.from_pinocchio_motion(data.v[jid])  # the body twist, H⁻¹Ḣ
        assert np.abs(T_b).max() > 0.1
        assert_close(cv.swap_rows(J_b) @ v, T_b, scale=scale(J_b) * scale(v))
        # WORLD: the spatial twist ḢH⁻¹, screwgen's twist_transform of the body twist
        J_s = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.WORLD)
        T_s = sg.twist_transform(data.oMi[jid].homogeneous, T_b)
        assert_close(cv.swap_rows(J_s) @ v, T_s, scale=scale(J_s) * scale(v))


@sets
def test_se3_storage_as_pinocchio_xyzquat_and_back(set_name):
    for H in poses(set_name, seed=9):
        ours, theirs = cv.se3_to_xyz_quat_xyzw(H), pin.SE3ToXYZQUAT(pin.SE3(H))
        sign = 1.0 if np.dot(ours[3:], theirs[3:]) >= 0 else -1.0  # q and −q are one rotation
        assert_close(ours[:3], theirs[:3], scale=scale(H))
        assert_close(ours[3:], sign * theirs[3:], rtol=1e-9)
        assert ours[6] >= 0
        assert_close(cv.se3_from_xyz_quat_xyzw(theirs), H, scale=scale(H))
        assert_close(pin.XYZQUATToSE3(ours).homogeneous, H, scale=scale(H))


@sets
def test_jaxlie_and_symforce_storage_is_the_same_quaternion_reordered(set_name):
    for H in poses(set_name, seed=10):
        x, y, z, qx, qy, qz, qw = cv.se3_to_xyz_quat_xyzw(H)
        q = pin.Quaternion(H[:3, :3]).coeffs()  # Eigen's order: x, y, z, w
        assert_close(pin.Quaternion(np.array([qx, qy, qz, qw])).matrix(), H[:3, :3], rtol=1e-9)
        assert abs(abs(np.dot(q, [qx, qy, qz, qw])) - 1) < 1e-9
        np.testing.assert_array_equal(cv.se3_to_wxyz_xyz(H), [qw, qx, qy, qz, x, y, z])
        np.testing.assert_array_equal(cv.se3_to_symforce(H), [qx, qy, qz, qw, x, y, z])
        assert_close(cv.se3_from_wxyz_xyz(cv.se3_to_wxyz_xyz(H)), H, scale=scale(H))
        assert_close(cv.se3_from_symforce(cv.se3_to_symforce(H)), H, scale=scale(H))


def test_quaternion_round_trip_in_a_batch_and_at_pi():
    angles = np.array([0.0, 1e-8, 1.0, np.pi - 1e-9, np.pi, np.pi])
    axes = np.array([[0, 0, 1], [1, 0, 0], [1, 2, 3], [0, 1, 1], [1, 0, 0], [-1, -2, 2]], float)
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    R = np.array([pin.exp3(a * n) for a, n in zip(angles, axes)])
    q = cv.rotation_to_quaternion_wxyz(R.reshape(2, 3, 3, 3))
    assert q.shape == (2, 3, 4)
    q = q.reshape(6, 4)
    assert_close(np.linalg.norm(q, axis=1), np.ones(6))
    assert_close(cv.rotation_from_quaternion_wxyz(q), R)
    assert_close(q[:, 0], np.cos(angles / 2), rtol=1e-9)
    # an unnormalised quaternion is the same rotation
    assert_close(cv.rotation_from_quaternion_wxyz(3 * q), R)


@sets
def test_featherstone_plucker_transform_is_the_adjoint(set_name):
    """^B X_A = [[E, 0], [−E r̃, E]] built from its own definition equals se3_adjoint(H_A^B), and
    (E, r) are the rotation from A to B coordinates and B's origin in A (Pinocchio's A_M_B)."""
    for H in poses(set_name, seed=11):
        E, r = cv.se3_to_plucker(H)
        X = np.block([[E, np.zeros((3, 3))], [-E @ hat3(r), E]])
        assert_close(sg.se3_adjoint(H), X, scale=scale(H) ** 2)
        A_M_B = pin.SE3(E.T, r)  # frame B seen from A
        assert_close(A_M_B.inverse().homogeneous, H, scale=scale(H))
        assert_close(cv.se3_from_plucker(E, r), H, scale=scale(H))


def test_swaps_are_their_own_inverse_and_match_the_permutation():
    rng = np.random.default_rng(12)
    x, M, J = rng.standard_normal((5, 6)), rng.standard_normal((5, 6, 6)), rng.standard_normal((6, 4))
    np.testing.assert_array_equal(cv.swap_halves(x), x @ cv.P6.T)
    np.testing.assert_array_equal(cv.from_linear_first(cv.to_linear_first(x)), x)
    np.testing.assert_array_equal(cv.swap_blocks(M), cv.P6 @ M @ cv.P6)
    np.testing.assert_array_equal(cv.swap_rows(J), cv.P6 @ J)


@pytest.mark.parametrize("fn, arg, bad", [
    (cv.swap_halves, "x", np.zeros(5)), (cv.swap_blocks, "M", np.zeros((6, 5))),
    (cv.swap_rows, "J", np.zeros((5, 6))), (cv.se3_to_wxyz_xyz, "H", np.zeros((3, 4))),
    (cv.se3_from_xyz_quat_xyzw, "v", np.zeros(6)), (cv.rotation_to_quaternion_wxyz, "R", np.zeros(9)),
])
def test_a_wrong_shape_names_the_function_and_the_argument(fn, arg, bad):
    with pytest.raises(ValueError, match=rf"screwgen\.conventions\.{fn.__name__}: {arg} must have shape"):
        fn(bad)


def test_a_zero_quaternion_is_refused():
    with pytest.raises(ValueError, match="q must not be zero"):
        cv.rotation_from_quaternion_wxyz([0, 0, 0, 0])


def test_importing_it_needs_neither_sympy_nor_casadi():
    code = "import sys, screwgen.conventions, screwgen.numpy; print(sorted({'sympy', 'casadi'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_conventions_page_example_runs():
    page = (ROOT / "docs" / "conventions.md").read_text()
    (block,) = re.findall(r"```python\n(.*?)```", page, re.S)
    exec(block, {})
