"""Independent oracles: Pinocchio and Modern Robotics compute the same maps their own way.

Conventions bridged here, once:

- Pinocchio's spatial vectors are LINEAR-first: ``pin.Motion(v, ω).vector == (v, ω)``,
  ``pin.Force(F, τ).vector == (F, τ)``, and ``SE3.action`` is the 6x6 Adjoint in that order,
  [[R, p̃R], [0, R]]. Ours is angular-first (ω, v), (τ, F): the permutation P swapping the two
  3-blocks converts, Ad_ours = P · action · P.
- Modern Robotics is angular-first like us: ``Adjoint(T) = [[R, 0], [p̃R, R]]``, twists (ω, v).
- Wrenches: ``wrench_transform(H_i_j, W_j)`` returns W_i = Ad_{H_i^j}ᵀ W_j (eq. 4.10), i.e. it
  takes a wrench from frame j to frame i. With M = pin.SE3(H_i_j) that is Pinocchio's
  ``M.actInv(f_j)`` (= ``M.inverse().act(f_j)``, the dual action of H_j^i): in matrices,
  Ad_Mᵀ (ours) = P · M.actionᵀ · P = P · M.inverse().dualAction · P, since the dual action is the
  inverse transpose of the action. Checked numerically (test_wrench_transform_is_pinocchio_act_inv).
"""
from __future__ import annotations

import modern_robotics as mr
import numpy as np
import pinocchio as pin
import pytest

from harness import BY_NAME, DOUBLE_WAYS, as_tuple, assert_close, call_numpy, poses, vectors
from screwgen.codegen.support.samples import SAMPLE_SETS

K = BY_NAME
P = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])  # (v, ω) <-> (ω, v)

sets = pytest.mark.parametrize("set_name", SAMPLE_SETS)


@pytest.fixture(params=DOUBLE_WAYS, ids=[w.label for w in DOUBLE_WAYS])
def backend(request):
    """Each oracle is checked against every backend's double kernels (harness.CALLERS)."""
    return lambda name, *xs: request.param.call(K[name], *xs)


def _scale(H):
    return max(1.0, float(np.abs(H).max()))


@sets
def test_inverse_compose_act_match_pinocchio_and_mr(set_name, backend):
    A_list, B_list = poses(set_name, seed=1), poses(set_name, seed=2)
    points = vectors(set_name, 3, seed=3)
    for A, B, p in zip(A_list, B_list, points):
        MA, MB = pin.SE3(A), pin.SE3(B)
        s = _scale(A) * _scale(B)
        assert_close(backend("se3_inverse", A), MA.inverse().homogeneous, scale=s, what="inverse vs pin")
        assert_close(backend("se3_inverse", A), mr.TransInv(A), scale=s, what="inverse vs mr")
        assert_close(backend("se3_compose", A, B), (MA * MB).homogeneous, scale=s, what="compose vs pin")
        assert_close(backend("se3_act", A, p), MA.act(p), scale=s * max(1, np.abs(p).max()),
                     what="act vs pin")
        assert_close(backend("se3_from_rp", A[:3, :3], A[:3, 3]),
                     mr.RpToTrans(A[:3, :3], A[:3, 3]), what="from_rp vs mr")


@sets
def test_adjoint_matches_mr_and_permuted_pinocchio_action(set_name, backend):
    for H in poses(set_name, seed=4):
        Ad = backend("se3_adjoint", H)
        assert_close(Ad, mr.Adjoint(H), scale=_scale(H), what="Ad vs mr.Adjoint")
        assert_close(Ad, P @ pin.SE3(H).action @ P, scale=_scale(H), what="Ad vs P pin.action P")


@sets
def test_twist_transform_is_pinocchio_motion_action(set_name, backend):
    for H, T in zip(poses(set_name, seed=5), vectors(set_name, 6, seed=6)):
        m = pin.SE3(H).act(pin.Motion(T[3:], T[:3]))  # Motion(linear, angular)
        expected = np.concatenate([m.angular, m.linear])
        assert_close(backend("twist_transform", H, T), expected, scale=_scale(H) * max(1, np.abs(T).max()),
                     what="twist_transform vs pin")
        assert_close(backend("twist_transform", H, T), mr.Adjoint(H) @ T,
                     scale=_scale(H) * max(1, np.abs(T).max()), what="twist_transform vs mr")


@sets
def test_wrench_transform_is_pinocchio_act_inv(set_name, backend):
    """W_i = wrench_transform(H_i_j, W_j) == pin.SE3(H_i_j).actInv(Force(F_j, τ_j)), and
    == pin.SE3(H_j_i).act(...) (the dual action of the inverse); also Ad_{H_i^j}ᵀ W_j via MR."""
    for H, W in zip(poses(set_name, seed=7), vectors(set_name, 6, seed=8)):
        M = pin.SE3(H)
        f_j = pin.Force(W[3:], W[:3])  # Force(linear F, angular τ)
        s = _scale(H) * max(1, np.abs(W).max())
        got = backend("wrench_transform", H, W)
        f_i = M.actInv(f_j)
        assert_close(got, np.concatenate([f_i.angular, f_i.linear]), scale=s, what="vs pin actInv")
        f_i2 = M.inverse().act(f_j)
        assert_close(got, np.concatenate([f_i2.angular, f_i2.linear]), scale=s, what="vs pin inverse().act")
        assert_close(got, P @ M.inverse().dualAction @ P @ W, scale=s, what="vs pin dualAction of H_j^i")
        assert_close(got, mr.Adjoint(H).T @ W, scale=s, what="vs mr Adjoint^T")
        # and the direction matters: the other way round is a different map for a generic pose
        if set_name == "random":
            f_wrong = M.act(f_j)
            assert np.abs(got - np.concatenate([f_wrong.angular, f_wrong.linear])).max() > 1e-3


@sets
def test_power_is_pinocchio_force_dot_motion(set_name, backend):
    for W, T in zip(vectors(set_name, 6, seed=9), vectors(set_name, 6, seed=10)):
        expected = pin.Force(W[3:], W[:3]).dot(pin.Motion(T[3:], T[:3]))
        assert_close(backend("power", W, T), expected,
                     scale=max(1, np.abs(W).max() * np.abs(T).max()), what="power vs pin")


@sets
def test_hat_vee_match_mr_and_pinocchio(set_name, backend):
    for w, T in zip(vectors(set_name, 3, seed=11), vectors(set_name, 6, seed=12)):
        assert_close(backend("so3_hat", w), mr.VecToso3(w), rtol=0.0, what="so3_hat vs mr")
        assert_close(backend("so3_hat", w), pin.skew(w), rtol=0.0, what="so3_hat vs pin")
        assert_close(backend("so3_vee", mr.VecToso3(w)), mr.so3ToVec(mr.VecToso3(w)), rtol=0.0)
        assert_close(backend("so3_vee", pin.skew(w)), pin.unSkew(pin.skew(w)), rtol=0.0)
        assert_close(backend("se3_hat", T), mr.VecTose3(T), rtol=0.0, what="se3_hat vs mr")
        assert_close(backend("se3_vee", mr.VecTose3(T)), mr.se3ToVec(mr.VecTose3(T)), rtol=0.0)


def _central_difference(f, h):
    return (f(h) - f(-h)) / (2 * h)


@sets
def test_twists_of_a_pinocchio_motion(set_name, backend):
    """H(t) = H0 exp6(t V_b) (Pinocchio's exponential): at t = 0 the body twist is V_b and the
    spatial twist is H0.act(V_b). Ḣ by a central difference (error O(h²))."""
    h = 1e-5
    for H0, V in zip(poses(set_name, seed=13), vectors("random", 6, seed=14)):
        M0, Vb = pin.SE3(H0), pin.Motion(V[3:], V[:3])
        H_dot = _central_difference(lambda t: (M0 * pin.exp6(Vb * t)).homogeneous, h)
        tol = 1e-8 * _scale(H0) * max(1, np.abs(V).max())
        body = backend("twist_body", H0, H_dot)
        assert_close(body, V, rtol=1.0, scale=tol, what="twist_body vs exp6 motion")
        Vs = M0.act(Vb)
        assert_close(backend("twist_spatial", H0, H_dot), np.concatenate([Vs.angular, Vs.linear]),
                     rtol=1.0, scale=tol, what="twist_spatial vs H0.act(V_b)")
        # Modern Robotics on the same motion: V_s = se3ToVec(Ḣ H⁻¹)
        Vs_mr = mr.se3ToVec(H_dot @ mr.TransInv(H0))
        assert_close(backend("twist_spatial", H0, H_dot), Vs_mr, rtol=1.0, scale=tol)


@sets
def test_angular_velocity_of_a_pinocchio_rotation(set_name, backend):
    """R(t) = R0 exp3(t w_b): body angular velocity w_b, spatial R0 w_b."""
    h = 1e-5
    for H0, w in zip(poses(set_name, seed=15), vectors("random", 3, seed=16)):
        R0 = H0[:3, :3]
        R_dot = _central_difference(lambda t: R0 @ pin.exp3(w * t), h)
        assert_close(backend("angular_velocity_body", R0, R_dot), w, rtol=1.0, scale=1e-8 * max(1, abs(w).max()))
        assert_close(backend("angular_velocity_spatial", R0, R_dot), R0 @ w, rtol=1.0,
                     scale=1e-8 * max(1, abs(w).max()))


@sets
def test_rotation_from_axes_matches_pinocchio_frames(set_name, backend):
    """Frames Ψi, Ψj with orientations R_i^c, R_j^c in a common frame: their unit axes are the
    columns of R_i^c, so the rows of axes_i = (R_i^c)ᵀ; then R_i^j = (R_j^c)ᵀ R_i^c = R_c^j R_i^c."""
    for Hi, Hj in zip(poses(set_name, seed=17), poses("random", seed=18)):
        Mi, Mj = pin.SE3(Hi), pin.SE3(Hj)
        expected = (Mj.inverse() * Mi).rotation
        assert_close(backend("rotation_from_axes", Hi[:3, :3].T, Hj[:3, :3].T), expected,
                     what="R_i^j vs pin")


def _mr_screw_twist(point, direction, pitch, magnitude):
    if np.isinf(pitch):
        return np.concatenate([np.zeros(3), magnitude * direction])
    return magnitude * mr.ScrewToAxis(point, direction, pitch)


@sets
def test_screw_axis_rebuilds_the_twist_with_mr_screw_to_axis(set_name, backend):
    """MR's ScrewToAxis(q, s, h) = (s, q × s + h s): scaled by |ω| it must give back T (Thm 1)."""
    for T in vectors(set_name, 6, seed=19):
        point, direction, pitch = as_tuple(backend("screw_axis", T))
        w = np.linalg.norm(T[:3])
        if w == 0:
            assert set_name == "identity"  # the zero twist: zeros, pitch 0
            assert (point == 0).all() and (direction == 0).all() and pitch == 0
            continue
        rebuilt = _mr_screw_twist(point, direction, float(pitch), w)
        assert_close(rebuilt, T, rtol=1e-12, scale=np.abs(T).max(),
                     what="screw axis vs mr.ScrewToAxis")


@sets
def test_wrench_axis_rebuilds_the_wrench_with_mr_screw_to_axis(set_name, backend):
    """Poinsot: W = (r × F + λF, F), the screw of (F, τ) with the blocks swapped."""
    for W in vectors(set_name, 6, seed=20):
        point, direction, pitch = as_tuple(backend("wrench_axis", W))
        f = np.linalg.norm(W[3:])
        if f == 0:
            assert set_name == "identity"
            assert (point == 0).all() and (direction == 0).all() and pitch == 0
            continue
        S = _mr_screw_twist(point, direction, float(pitch), f)  # (F, τ)
        assert_close(np.concatenate([S[3:], S[:3]]), W, rtol=1e-12,
                     scale=np.abs(W).max(), what="wrench axis vs mr")
