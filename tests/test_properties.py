"""Properties that read like the math, on hypothesis-drawn poses, twists and wrenches.

Rotations come from unit quaternions (four bounded floats, normalised), translations are bounded.
The kernels are the NumPy ones (checked equal to C and CasADi in test_backends.py); the
degenerate screw cases are checked on all three backends.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import screwgen.numpy as sg
from harness import BY_NAME, WAYS, as_tuple, assert_close
from screwgen.codegen.support.samples import hat3, quat_to_rot, rodrigues, rp

SETTINGS = settings(max_examples=40, deadline=None)

finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)
quaternions = st.tuples(finite, finite, finite, finite).filter(lambda q: sum(x * x for x in q) > 1e-2)
rotations = quaternions.map(quat_to_rot)
# no subnormals: ½x underflows for them, which is IEEE arithmetic, not a kernel property
translations = st.tuples(*[st.floats(-10.0, 10.0, allow_subnormal=False)] * 3).map(np.array)
poses = st.builds(rp, rotations, translations)
vec3 = st.tuples(*[st.floats(-5.0, 5.0, allow_subnormal=False)] * 3).map(np.array)
vec6 = st.tuples(*[st.floats(-5.0, 5.0, allow_subnormal=False)] * 6).map(np.array)
nonzero3 = vec3.filter(lambda v: np.linalg.norm(v) > 1e-3)

I4, I6 = np.eye(4), np.eye(6)


def assert_in_SE3(H, what=""):
    R = H[:3, :3]
    assert_close(R.T @ R, np.eye(3), rtol=1e-12, what=f"{what}: RᵀR = I")
    assert_close(np.linalg.det(R), 1.0, rtol=1e-12, what=f"{what}: det R = 1")
    assert list(H[3]) == [0.0, 0.0, 0.0, 1.0], f"{what}: last row {H[3]}"


def scale(*Hs):
    return max(1.0, *[float(np.abs(H).max()) for H in Hs])


# --------------------------------------------------------------------------------------------
# group axioms
# --------------------------------------------------------------------------------------------

@SETTINGS
@given(rotations, rotations, rotations)
def test_SO3_group_axioms(Ra, Rb, Rc):
    """SO(3) as the rotations of SE(3) (p = 0) and through eq. 4.1 (R_i^j from frame axes)."""
    A, B, C = (sg.se3_from_rp(R, np.zeros(3)) for R in (Ra, Rb, Rc))
    AB = sg.se3_compose(A, B)
    assert_in_SE3(AB, "closure")
    assert (AB[:3, 3] == 0).all()
    assert_close(sg.se3_compose(AB, C), sg.se3_compose(A, sg.se3_compose(B, C)), what="associativity")
    assert_close(sg.se3_compose(A, I4), A, rtol=0.0, what="A I = A")
    assert_close(sg.se3_inverse(A)[:3, :3], Ra.T, rtol=0.0, what="R⁻¹ = Rᵀ")
    assert_close(sg.se3_compose(A, sg.se3_inverse(A)), I4, what="A A⁻¹ = I")
    # eq. 4.1 with the axes of Ψi, Ψj (rows) in a common frame: R_i^j = R_c^j R_i^c, a rotation
    Rij = sg.rotation_from_axes(Ra.T, Rb.T)
    assert_in_SE3(sg.se3_from_rp(Rij, np.zeros(3)), "rotation_from_axes")
    assert_close(Rij, Rb.T @ Ra, what="R_i^j = R_c^j R_i^c")


@SETTINGS
@given(poses, poses, poses)
def test_SE3_group_axioms(A, B, C):
    s = scale(A, B, C) ** 2
    AB = sg.se3_compose(A, B)
    assert_in_SE3(AB, "closure")
    assert_close(sg.se3_compose(AB, C), sg.se3_compose(A, sg.se3_compose(B, C)), scale=s * scale(C),
                 what="(AB)C = A(BC)")
    assert_close(sg.se3_compose(I4, A), A, rtol=0.0, what="I A = A")
    assert_close(sg.se3_compose(A, I4), A, rtol=0.0, what="A I = A")
    assert_in_SE3(sg.se3_inverse(A), "inverse in SE(3)")
    assert_close(sg.se3_compose(A, sg.se3_inverse(A)), I4, scale=s, what="A A⁻¹ = I")
    assert_close(sg.se3_compose(sg.se3_inverse(A), A), I4, scale=s, what="A⁻¹ A = I")
    assert_close(sg.se3_inverse(sg.se3_inverse(A)), A, scale=s, what="(A⁻¹)⁻¹ = A")
    assert_close(sg.se3_inverse(AB), sg.se3_compose(sg.se3_inverse(B), sg.se3_inverse(A)), scale=s,
                 what="(AB)⁻¹ = B⁻¹A⁻¹")


@SETTINGS
@given(poses, poses, vec3)
def test_act_is_a_group_action(A, B, p):
    s = scale(A, B) ** 2 * max(1, np.abs(p).max())
    assert_close(sg.se3_act(sg.se3_compose(A, B), p), sg.se3_act(A, sg.se3_act(B, p)), scale=s,
                 what="(AB)·p = A·(B·p)")
    assert_close(sg.se3_act(sg.se3_inverse(A), sg.se3_act(A, p)), p, scale=s, what="A⁻¹·(A·p) = p")
    assert_close(sg.se3_act(A, p), (A @ np.r_[p, 1.0])[:3], scale=s, what="P^j = H P^i")


@SETTINGS
@given(poses, poses)
def test_adjoint_is_a_homomorphism(A, B):
    s = scale(A, B) ** 3
    assert_close(sg.se3_adjoint(sg.se3_compose(A, B)), sg.se3_adjoint(A) @ sg.se3_adjoint(B), scale=s,
                 what="Ad_{AB} = Ad_A Ad_B")
    assert_close(sg.se3_adjoint(sg.se3_inverse(A)), np.linalg.inv(sg.se3_adjoint(A)), rtol=1e-11,
                 scale=s, what="Ad_{H⁻¹} = Ad_H⁻¹")
    assert_close(sg.se3_adjoint(I4), I6, rtol=0.0, what="Ad_I = I")


@SETTINGS
@given(poses, vec6)
def test_adjoint_conjugates_hat(H, T):
    """Ad_H T in matrix form is H T̃ H⁻¹ (eq. 4.9)."""
    lhs = sg.se3_hat(sg.twist_transform(H, T))
    rhs = H @ sg.se3_hat(T) @ sg.se3_inverse(H)
    assert_close(lhs, rhs, scale=scale(H) ** 2 * 5, what="(Ad_H T)~ = H T̃ H⁻¹")
    assert_close(sg.twist_transform(H, T), sg.se3_adjoint(H) @ T, scale=scale(H) * 5)


@SETTINGS
@given(poses, vec6, vec6)
def test_power_is_frame_independent(H_i_j, T_i, W_j):
    """T_j = Ad_{H_i^j} T_i, W_i = Ad_{H_i^j}ᵀ W_j: then W_i T_i = W_j T_j."""
    T_j = sg.twist_transform(H_i_j, T_i)
    W_i = sg.wrench_transform(H_i_j, W_j)
    assert_close(sg.power(W_i, T_i), sg.power(W_j, T_j), scale=25 * scale(H_i_j) ** 2,
                 what="power invariance")
    assert_close(sg.power(W_j, T_j), W_j @ T_j, scale=25 * scale(H_i_j) ** 2, what="P = W T")


@SETTINGS
@given(vec3, vec6)
def test_hat_vee_round_trips(w, T):
    assert (sg.so3_vee(sg.so3_hat(w)) == w).all()
    assert (sg.se3_vee(sg.se3_hat(T)) == T).all()
    assert_close(sg.so3_hat(w) @ T[3:], np.cross(w, T[3:]), scale=25, what="w̃ x = w × x")


# --------------------------------------------------------------------------------------------
# Mozzi and Poinsot
# --------------------------------------------------------------------------------------------

@SETTINGS
@given(nonzero3, vec3)
def test_mozzi_reconstruction(w, v):
    """T = (ω, r × ω) + λ (0, ω), r ⊥ ω, direction ω/|ω| (Thm 1)."""
    T = np.r_[w, v]
    r, d, lam = sg.screw_axis(T)
    n = np.linalg.norm(w)
    s = max(1.0, np.abs(T).max()) * max(1.0, 1.0 / n) ** 2
    assert_close(np.r_[w, np.cross(r, w) + lam * w], T, scale=s, what="Mozzi")
    assert_close(r @ w, 0.0, scale=s, what="r ⊥ ω")
    assert_close(np.linalg.norm(d), 1.0, what="|direction| = 1")
    assert_close(d, w / n, what="direction = ω/|ω|")


@SETTINGS
@given(vec3, nonzero3)
def test_poinsot_reconstruction(tau, F):
    """W = (r × F, F) + λ (F, 0), r ⊥ F, direction F/|F| (Thm 2)."""
    W = np.r_[tau, F]
    r, d, lam = sg.wrench_axis(W)
    n = np.linalg.norm(F)
    s = max(1.0, np.abs(W).max()) * max(1.0, 1.0 / n) ** 2
    assert_close(np.r_[np.cross(r, F) + lam * F, F], W, scale=s, what="Poinsot")
    assert_close(r @ F, 0.0, scale=s, what="r ⊥ F")
    assert_close(d, F / n, what="direction = F/|F|")


@SETTINGS
@given(poses, nonzero3, vec3)
def test_screw_axis_moves_with_the_frame(H, w, v):
    """The axis of Ad_H T is the axis of T mapped by H; the pitch is invariant."""
    T = np.r_[w, v]
    r, d, lam = sg.screw_axis(T)
    r2, d2, lam2 = sg.screw_axis(sg.twist_transform(H, T))
    s = scale(H) * max(1.0, np.abs(T).max()) * max(1.0, 1.0 / np.linalg.norm(w)) ** 2
    assert_close(lam2, lam, scale=s, what="pitch invariant")
    assert_close(d2, H[:3, :3] @ d, scale=s, what="direction rotates")
    # r2 is on the mapped axis: H·r - r2 is parallel to the direction
    assert_close(np.cross(sg.se3_act(H, r) - r2, d2), np.zeros(3), scale=s * scale(H), what="same axis")


DEGENERATE = [
    # (kernel, input, point, direction, pitch)
    ("screw_axis", np.r_[0, 0, 0, 0, 3.0, 4.0], [0, 0, 0], [0, 0.6, 0.8], math.inf),  # pure translation
    ("screw_axis", np.zeros(6), [0, 0, 0], [0, 0, 0], 0.0),                           # zero twist
    ("screw_axis", np.r_[0, 0, 2.0, 0, 0, 0], [0, 0, 0], [0, 0, 1], 0.0),             # pure rotation
    ("screw_axis", np.r_[0, 0, 2.0, 0, 0, 6.0], [0, 0, 0], [0, 0, 1], 3.0),          # screw about z: v = 3 ω
    ("screw_axis", np.r_[0, 0, 1.0, 0, -1.0, 0], [1, 0, 0], [0, 0, 1], 0.0),         # axis through (1,0,0)
    ("wrench_axis", np.r_[3.0, 0, 4.0, 0, 0, 0], [0, 0, 0], [0.6, 0, 0.8], math.inf),  # pure torque
    ("wrench_axis", np.zeros(6), [0, 0, 0], [0, 0, 0], 0.0),                           # zero wrench
    ("wrench_axis", np.r_[0, 0, 0, 0, 0, -2.0], [0, 0, 0], [0, 0, -1], 0.0),          # pure force
    ("wrench_axis", np.r_[0, -2.0, 0, 0, 0, 2.0], [1, 0, 0], [0, 0, 1], 0.0),         # force at (1,0,0)
]


@pytest.mark.parametrize("way", WAYS, ids=[w.label for w in WAYS])
@pytest.mark.parametrize("name,x,point,direction,pitch", DEGENERATE,
                         ids=[f"{d[0]}-{i}" for i, d in enumerate(DEGENERATE)])
def test_degenerate_axes(name, x, point, direction, pitch, way):
    r, d, lam = as_tuple(way.call(BY_NAME[name], x))
    rtol = 1e-6 if way.single else 1e-15
    assert_close(r, np.array(point, float), rtol=rtol, what="point")
    assert_close(d, np.array(direction, float), rtol=rtol, what="direction")
    assert_close(lam, pitch, rtol=rtol, what="pitch")


@SETTINGS
@given(nonzero3)
def test_pure_translation_and_pure_torque(v):
    r, d, lam = sg.screw_axis(np.r_[0, 0, 0, v])
    assert (r == 0).all() and lam == math.inf
    assert_close(d, v / np.linalg.norm(v), what="direction v/|v|")
    r, d, lam = sg.wrench_axis(np.r_[v, 0, 0, 0])
    assert (r == 0).all() and lam == math.inf
    assert_close(d, v / np.linalg.norm(v), what="direction τ/|τ|")


# --------------------------------------------------------------------------------------------
# twists of a known motion
# --------------------------------------------------------------------------------------------

def _motion(R0, p0, u, a, c, t):
    """H(t) = [[Rot(u, a t) R0, p0 + c t], [0, 1]] and its analytic rate Ḣ(t), from cos/sin.
    Rot(θ) = I + sin θ K + (1 − cos θ) K², dRot/dθ = cos θ K + sin θ K²  (K = ũ)."""
    K = hat3(u)
    th = a * t
    R = rodrigues(u, th) @ R0
    R_dot = a * (math.cos(th) * K + math.sin(th) * (K @ K)) @ R0
    H = rp(R, p0 + c * t)
    H_dot = np.zeros((4, 4))
    H_dot[:3, :3] = R_dot
    H_dot[:3, 3] = c
    return H, H_dot


units = nonzero3.map(lambda v: v / np.linalg.norm(v))


@SETTINGS
@given(rotations, translations, units, st.floats(-3.0, 3.0), vec3, st.floats(-2.0, 2.0))
def test_twist_of_a_moving_pose_is_its_analytic_value(R0, p0, u, a, c, t):
    """Rotation about the fixed axis u through the origin at rate a, translation at velocity c:
    spatial twist (a u, c − a u × p(t)); body twist (Rᵀ a u, Rᵀ c) = Ad_{H⁻¹} T_spatial."""
    H, H_dot = _motion(R0, p0, u, a, c, t)
    R, p = H[:3, :3], H[:3, 3]
    w_s = a * u
    T_s = np.r_[w_s, c - np.cross(w_s, p)]
    T_b = np.r_[R.T @ w_s, R.T @ c]
    s = 60.0
    assert_close(sg.twist_spatial(H, H_dot), T_s, scale=s, what="twist_spatial = analytic")
    assert_close(sg.twist_body(H, H_dot), T_b, scale=s, what="twist_body = analytic")
    assert_close(sg.twist_body(H, H_dot), sg.twist_transform(sg.se3_inverse(H), sg.twist_spatial(H, H_dot)),
                 scale=s, what="T_body = Ad_{H⁻¹} T_spatial")
    assert_close(sg.twist_body(H, H_dot), sg.se3_adjoint(sg.se3_inverse(H)) @ sg.twist_spatial(H, H_dot),
                 scale=s * 20, what="T_body = Ad_{H⁻¹} T_spatial (matrix)")
    assert_close(sg.angular_velocity_spatial(R, H_dot[:3, :3]), w_s, scale=s, what="ω spatial = a u")
    assert_close(sg.angular_velocity_body(R, H_dot[:3, :3]), R.T @ w_s, scale=s, what="ω body = Rᵀ a u")
    assert_close(sg.twist_spatial(H, H_dot)[:3], sg.angular_velocity_spatial(R, H_dot[:3, :3]), scale=s)
    assert_close(sg.twist_body(H, H_dot)[:3], sg.angular_velocity_body(R, H_dot[:3, :3]), scale=s)
