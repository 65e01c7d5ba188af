"""exp, log, ad and the Jacobians of SO(3)/SE(3) at the SymPy level (lambdified lowered kernels),
against Pinocchio, Modern Robotics and central finite differences, on identity, near-identity
(1e-8, 1e-12), random and near-π (π − 1e-9, π) samples. The cross-backend harness (C / NumPy /
CasADi) is in test_backends.py.

Pinocchio conventions (checked here): Motion is linear-first (v, ω), so a 6-vector or 6×6 block is
permuted with P = [[0, I], [I, 0]]; pin.Jexp3(w) = J_r(w), pin.Jlog3(R) = J_r(log R)⁻¹,
pin.Jexp6(m) = P J_r(T) P and pin.Jlog6(H) = P J_r(log H)⁻¹ P (right Jacobians, as ours).
"""
from __future__ import annotations

import functools
import math
import warnings

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from screwgen.codegen.chapter import kernels_explog as ke
from screwgen.codegen.lowering import lower
from screwgen.codegen.model.registry import kernels_of

pin = pytest.importorskip("pinocchio")
mr = pytest.importorskip("modern_robotics")

P6 = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])
ANGLES = [0.0, 1e-12, 1e-8, 1e-6, 1e-4, 0.3, 1.0, 2.0, math.pi / 2, 3.0, math.pi - 1e-6,
          math.pi - 1e-9, math.pi]


# --- helpers --------------------------------------------------------------------------------------

EPS = np.finfo(float).eps
#: Pinocchio's Taylor threshold for its Jacobians' coefficients (TaylorSeriesExpansion<double>::
#: precision<3>() = ε^¼ ≈ 1.2e-4): below it a series, above it the closed form.
PIN_TAYLOR = EPS ** 0.25


def pin_tol(th, scale=1.0):
    """How far Pinocchio's J_r (Jexp3, Jexp6) may be from the exact value, ours being within an ulp
    or two of it. Below PIN_TAYLOR its series for b = −(1 − cos θ)/θ² is −1/2 − θ²/24 (the θ² term's
    sign flipped), off by θ²/12 times ŵ's entries (≤ θ): θ³/12, 8.3e-14 at θ = 1e-4, whatever the
    CPU. Above it, 1 − cos θ carries cos θ's rounding (ε/4), divided by θ² and times ŵ: ε/(4θ)."""
    model = th**3 / 12 if th < PIN_TAYLOR else EPS / (4 * th)
    return (1e-14 + 2 * model) * scale


def pin_log_tol(th, scale=1.0):
    """How far Pinocchio's Jlog3(R), Jlog6(H) may be from the exact J_r⁻¹: they read θ and the axis
    back from R, and near θ = π that costs ≈ 1.5 ε/(π − θ)² (against a 50-digit J_r⁻¹: 24 ε at
    π − 0.15, 1.8e4 ε at π − 0.01; ours 1 ε at both); elsewhere as pin_tol."""
    return pin_tol(th, scale) + 4 * EPS / (math.pi - th) ** 2 * scale


def log_tol(th, base):
    """How far log R may be from ω when R = exp(ω̃) is right to an ulp or two: ``base`` where the log
    is well conditioned, and near θ = π the axis is fixed by (R − Rᵀ)/2 = sin θ ñ only, to
    ε/sin θ ≈ ε/(π − θ): ω to θ ε/(π − θ), times a few for the entries' roundings."""
    return base + 4 * EPS * th / (math.pi - th)


def assert_close(a, b, tol, what=""):
    """|a − b| ≤ tol entrywise; fails on NaN or Inf in either."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, f"{what}: shapes {a.shape} {b.shape}"
    assert np.all(np.isfinite(a)), f"{what}: non-finite {a}"
    assert np.all(np.isfinite(b)), f"{what}: non-finite reference {b}"
    err = np.max(np.abs(a - b)) if a.size else 0.0
    assert err <= tol, f"{what}: max error {err:.3g} > {tol:.3g}\n{a}\n{b}"


@functools.lru_cache(maxsize=None)
def numeric(name: str):
    """The lowered kernel (temps and outputs, as every backend prints them) as a NumPy callable on
    float64 arrays; SE3 inputs are passed as 4×4. Both Piecewise branches are evaluated
    (np.select), with floating-point errors raised: an unguarded branch fails the test."""
    k = getattr(ke, name)
    low = lower(k)
    ins = [s for _, m in low.inputs for s in m if isinstance(s, sp.Symbol)]
    temps = [t for t, _ in low.temps]
    f_temps = [sp.lambdify(ins + temps[:i], e, modules="numpy") for i, (_, e) in enumerate(low.temps)]
    outs = [e for _, es in low.outputs for e in es]
    f_out = sp.lambdify(ins + temps, outs, modules="numpy")

    def call(*args):
        flat = []
        for a, (arg, m) in zip(args, low.inputs):
            a = np.asarray(a, float)
            if arg.shape.name == "SE3":
                a = a[:3, :]
            flat += list(a.ravel())
        with np.errstate(divide="raise", invalid="raise", over="raise", under="ignore"), \
                warnings.catch_warnings():
            warnings.simplefilter("error")
            vals = list(flat)
            for f in f_temps:
                vals.append(f(*vals))
            res = [float(x) for x in f_out(*vals)]
        out, pos = [], 0
        for arg, _ in low.outputs:
            n = arg.shape.rows * arg.shape.cols
            m = np.array(res[pos:pos + n]).reshape(arg.shape.rows, arg.shape.cols)
            out.append(m.ravel() if arg.shape.cols == 1 else m)
            pos += n
        return out[0] if len(out) == 1 else tuple(out)

    return call


def axis(rng):
    n = rng.normal(size=3)
    return n / np.linalg.norm(n)


def samples(seed=0):
    """Rotation vectors at every angle of ANGLES (random axes, and the coordinate axes at π)."""
    rng = np.random.default_rng(seed)
    out = [th * axis(rng) for th in ANGLES for _ in range(2)]
    out += [math.pi * e for e in np.eye(3)] + [math.pi * np.array([1, 1, 0]) / math.sqrt(2)]
    return out


def twists(seed=1):
    rng = np.random.default_rng(seed)
    return [np.r_[w, rng.normal(size=3) * s] for w in samples(seed) for s in (1.0, 10.0)]


def exp3(w):
    return numeric("so3_exp")(w)


def exp6(T):
    return numeric("se3_exp")(T)


def log3(R):
    return numeric("so3_log")(R)


def log6(H):
    return numeric("se3_log")(H)


def pin_twist(T):
    return pin.Motion(np.asarray(T[3:], float), np.asarray(T[:3], float))


# --- exp and log ----------------------------------------------------------------------------------

@pytest.mark.parametrize("w", samples(), ids=lambda w: f"{np.linalg.norm(w):.3g}")
def test_so3_exp_oracles(w):
    R = exp3(w)
    assert_close(R, pin.exp3(w), 4 * EPS, "pin.exp3")  # entries ≤ 1, each side within 2 ulp
    th = np.linalg.norm(w)
    if th > 1e-5:  # MR returns I below its NearZero threshold (1e-6); its unit-axis Rodrigues is a few ulp off
        assert_close(R, mr.MatrixExp3(mr.VecToso3(w)), 8 * EPS, "mr.MatrixExp3")
    # sums of three products of entries each within an ulp or two: a few ε, however the BLAS rounds
    assert_close(R.T @ R, np.eye(3), 8 * EPS, "orthogonal")


@pytest.mark.parametrize("w", samples(), ids=lambda w: f"{np.linalg.norm(w):.3g}")
def test_so3_log_inverts_exp(w):
    R = pin.exp3(w)
    got = log3(R)
    th = np.linalg.norm(w)
    if th < math.pi - 1e-5:
        assert_close(got, w, log_tol(th, 2e-15), "log exp")
        assert_close(got, pin.log3(R), pin_log_tol(th), "pin.log3")  # Pinocchio loses ~ε/(π − θ)² near π
    else:  # near π the axis is determined to ~ε/(π − θ): compare exp(log R) with R, and ‖ω‖
        assert_close(exp3(got), R, 2e-15, "exp log near π")
        assert abs(np.linalg.norm(got) - th) <= 1e-10 or abs(np.linalg.norm(got) - th) < 2e-15
        assert min(np.abs(got - w).max(), np.abs(got + w).max()) <= 1e-10
    assert np.linalg.norm(got) <= math.pi + 4e-16


@pytest.mark.parametrize("T", twists(), ids=lambda T: f"{np.linalg.norm(T[:3]):.3g}")
def test_se3_exp_oracles(T):
    H = exp6(T)
    scale = max(1.0, np.abs(T[3:]).max())
    assert_close(H, pin.exp6(pin_twist(T)).homogeneous, 4e-16 * scale * 4, "pin.exp6")
    th = np.linalg.norm(T[:3])
    if th > 1e-5:  # MR treats |ω| < 1e-6 as a pure translation, and cancels like ε/θ above
        assert_close(H, mr.MatrixExp6(mr.VecTose3(T)), (1e-14 + 1e-15 / th) * scale, "mr.MatrixExp6")


@pytest.mark.parametrize("T", twists(), ids=lambda T: f"{np.linalg.norm(T[:3]):.3g}")
def test_se3_log_inverts_exp(T):
    H = pin.exp6(pin_twist(T)).homogeneous
    got = log6(H)
    th = np.linalg.norm(T[:3])
    scale = max(1.0, np.abs(T[3:]).max())
    if th < math.pi - 1e-5:
        assert_close(got, T, log_tol(th, 4e-15) * scale, "log exp")
        m = pin.log6(pin.SE3(H))
        assert_close(got, np.r_[m.angular, m.linear], pin_log_tol(th, scale), "pin.log6")  # as pin.log3
        if th > 1e-5:
            assert_close(got, mr.se3ToVec(mr.MatrixLog6(H)), (1e-14 + 1e-15 / th) * scale / (math.pi - th),
                         "mr.MatrixLog6")  # MR uses acos: ε/(π − θ) near π
    assert_close(exp6(got), H, 4e-15 * scale, "exp log")


def test_log_at_pi_exactly():
    """R = diag(1, −1, −1) etc.: rotations by exactly π (Sophus's edge cases)."""
    for R in (np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1]),
              pin.exp3(math.pi * np.array([1.0, 1, 1]) / math.sqrt(3))):
        w = log3(R)
        assert abs(np.linalg.norm(w) - math.pi) < 1e-15
        assert_close(exp3(w), R, 2e-15, "exp(log R) at π")
        H = np.eye(4)
        H[:3, :3] = R
        H[:3, 3] = [1.0, 2.0, 3.0]
        assert_close(exp6(log6(H)), H, 1e-14, "se3 at π")


def test_se3_ad():
    rng = np.random.default_rng(3)
    for _ in range(5):
        T, X = rng.normal(size=6), rng.normal(size=6)
        ad = numeric("se3_ad")(T)
        assert_close(ad, mr.ad(T), 0, "mr.ad")
        assert_close(ad @ X, mr.se3ToVec(mr.VecTose3(T) @ mr.VecTose3(X) - mr.VecTose3(X) @ mr.VecTose3(T)),
                     1e-15, "bracket")


# --- Jacobians ------------------------------------------------------------------------------------

def _fd(f, x, h=1e-6):
    x = np.asarray(x, float)
    cols = []
    for i in range(x.size):
        d = np.zeros_like(x)
        d[i] = h
        cols.append((f(x + d) - f(x - d)) / (2 * h))
    return np.stack(cols, axis=-1)


def _pinlog3(R):
    return pin.log3(R)


def _pinlog6(H):
    m = pin.log6(pin.SE3(H))
    return np.r_[m.angular, m.linear]


JAC_W = [w for w in samples(5) if np.linalg.norm(w) < math.pi - 1e-3] + [np.array([3.0, 0.5, -0.2])]


@pytest.mark.parametrize("w", JAC_W, ids=lambda w: f"{np.linalg.norm(w):.3g}")
def test_so3_jacobians(w):
    Jr, Jl = numeric("so3_right_jacobian")(w), numeric("so3_left_jacobian")(w)
    Jri, Jli = numeric("so3_right_jacobian_inverse")(w), numeric("so3_left_jacobian_inverse")(w)
    R = exp3(w)
    th = np.linalg.norm(w)
    assert_close(Jr, pin.Jexp3(w), pin_tol(th), "pin.Jexp3")
    assert_close(Jl, pin.Jexp3(-w), pin_tol(th), "J_l(w) = J_r(−w)")
    assert_close(Jri, pin.Jlog3(R), pin_log_tol(th), "pin.Jlog3")
    assert_close(Jl, R @ Jr, 8 * EPS, "J_l = R J_r")  # products of three entries ≤ 1.6, as "orthogonal"
    assert_close(Jr @ Jri, np.eye(3), 16 * EPS, "J_r J_r⁻¹")
    assert_close(Jl @ Jli, np.eye(3), 16 * EPS, "J_l J_l⁻¹")
    assert_close(Jr, _fd(lambda x: _pinlog3(R.T @ exp3(x)), w), 1e-8, "FD J_r")
    assert_close(Jl, _fd(lambda x: _pinlog3(exp3(x) @ R.T), w), 1e-8, "FD J_l")


@pytest.mark.parametrize("T", [np.r_[w, v] for w in JAC_W[::2] for v in ([0.3, -1.0, 2.0], [0, 0, 0])],
                         ids=lambda T: f"{np.linalg.norm(T[:3]):.3g}")
def test_se3_jacobians(T):
    Jr, Jl = numeric("se3_right_jacobian")(T), numeric("se3_left_jacobian")(T)
    Jri, Jli = numeric("se3_right_jacobian_inverse")(T), numeric("se3_left_jacobian_inverse")(T)
    H = exp6(T)
    Hi = np.linalg.inv(H)
    th, scale = np.linalg.norm(T[:3]), max(1.0, np.abs(T[3:]).max())
    assert_close(Jr, P6 @ pin.Jexp6(pin_twist(T)) @ P6, pin_tol(th, scale), "pin.Jexp6")
    assert_close(Jri, P6 @ pin.Jlog6(pin.SE3(H)) @ P6, pin_log_tol(th, scale) * 10, "pin.Jlog6")
    Ad = P6 @ pin.SE3(H).action @ P6
    assert_close(Jl, Ad @ Jr, 1e-14, "J_l = Ad J_r")
    assert_close(Jr @ Jri, np.eye(6), 1e-14, "J_r J_r⁻¹")
    assert_close(Jl @ Jli, np.eye(6), 1e-14, "J_l J_l⁻¹")
    assert_close(Jr, _fd(lambda x: _pinlog6(Hi @ exp6(x)), T), 1e-8, "FD J_r")
    assert_close(Jl, _fd(lambda x: _pinlog6(exp6(x) @ Hi), T), 1e-8, "FD J_l")


def _random_H(rng):
    H = np.eye(4)
    H[:3, :3] = pin.exp3(rng.normal(size=3))
    H[:3, 3] = rng.normal(size=3)
    return H


def test_compose_and_act_jacobians():
    rng = np.random.default_rng(7)
    for _ in range(4):
        H1, H2, p = _random_H(rng), _random_H(rng), rng.normal(size=3)
        J1, J2 = numeric("se3_compose_jacobians")(H1, H2)
        F = H1 @ H2
        Fi = np.linalg.inv(F)
        assert_close(J1, _fd(lambda d: _pinlog6(Fi @ H1 @ exp6(d) @ H2), np.zeros(6)), 1e-8, "FD d/dH1")
        assert_close(J2, _fd(lambda d: _pinlog6(Fi @ H1 @ H2 @ exp6(d)), np.zeros(6)), 1e-8, "FD d/dH2")
        JH, Jp = numeric("se3_act_jacobians")(H1, p)
        act = lambda H, q: H[:3, :3] @ q + H[:3, 3]  # noqa: E731
        assert_close(JH, _fd(lambda d: act(H1 @ exp6(d), p), np.zeros(6)), 1e-8, "FD d/dH")
        assert_close(Jp, _fd(lambda q: act(H1, q), p), 1e-8, "FD d/dp")
        # Pinocchio: d(H1 H2)/dH1 of the right convention is Ad_{H2⁻¹}
        assert_close(J1, P6 @ pin.SE3(H2).inverse().action @ P6, 1e-14, "Ad_{H2⁻¹}")


# --- property tests -------------------------------------------------------------------------------

_special = st.sampled_from([0.0, 1e-12, 1e-8, 1e-4, math.pi - 1e-9, math.pi])
angles = st.one_of(_special, st.floats(0.0, math.pi))
unit = st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda x: np.linalg.norm(x) > 0.1)


@settings(max_examples=60, deadline=None)
@given(angles, unit, st.lists(st.floats(-10, 10), min_size=3, max_size=3))
def test_round_trips(th, n, v):
    n = np.asarray(n) / np.linalg.norm(n)
    w = th * n
    T = np.r_[w, v]
    R = exp3(w)
    assert_close(exp3(log3(R)), R, 16 * EPS, "exp log R")  # exp is well conditioned: exp's, log's and R's ulps
    H = exp6(T)
    assert_close(exp6(log6(H)), H, 1e-14 * max(1, np.abs(v).max()), "exp log H")
    if th < math.pi - 1e-6:
        assert_close(log3(R), w, log_tol(th, 4e-15), "log exp w")
        assert_close(log6(H), T, log_tol(th, 1e-14) * max(1, np.abs(v).max()), "log exp T")


@settings(max_examples=40, deadline=None)
@given(angles, unit)
def test_jacobian_identities(th, n):
    w = th * np.asarray(n) / np.linalg.norm(n)
    Jr, Jri = numeric("so3_right_jacobian")(w), numeric("so3_right_jacobian_inverse")(w)
    assert_close(Jr @ Jri, np.eye(3), 16 * EPS, "J_r J_r⁻¹")  # entries up to 2.5 at θ = π, as above
    assert_close(numeric("so3_left_jacobian")(w), exp3(w) @ Jr, 16 * EPS, "J_l = R J_r")


# --- finiteness, gradients, op counts ---------------------------------------------------------------

EDGE_W = [np.zeros(3), np.array([1e-300, 0, 0]), np.array([1e-20, -1e-20, 0]), np.array([math.pi, 0, 0]),
          np.array([0, 0, -math.pi]), np.array([1e10, 1, 0])]


@pytest.mark.parametrize("k", [k.name for k in kernels_of(ke)])
def test_finite_everywhere(k):
    """Valid finite inputs give finite outputs with both branches evaluated (errors raised)."""
    kern = getattr(ke, k)
    kinds = [a.shape.kind for a in kern.inputs]
    rng = np.random.default_rng(11)
    for w in EDGE_W:
        args = []
        for s in kinds:
            if s in ("angular", "vector"):
                args.append(w if abs(np.linalg.norm(w)) < 2 * math.pi else w * 0)
            elif s == "twist":
                args.append(np.r_[w if np.linalg.norm(w) < 2 * math.pi else w * 0, 1.0, -2.0, 0.5])
            elif s == "rotation":
                args.append(pin.exp3(w if np.linalg.norm(w) < 1e3 else w * 0))
            elif s == "pose":
                H = np.eye(4)
                H[:3, :3] = pin.exp3(w if np.linalg.norm(w) < 1e3 else w * 0)
                H[:3, 3] = rng.normal(size=3)
                args.append(H)
        out = numeric(k)(*args)
        for a in (out if isinstance(out, tuple) else (out,)):
            assert np.all(np.isfinite(a)), f"{k}({args}) = {a}"


def test_casadi_gradients_finite_at_0_and_pi():
    ca = pytest.importorskip("casadi")
    from screwgen.codegen.backends.casadi.translate import casadi_function

    for name, points in [("so3_exp", [np.zeros(3), [math.pi, 0, 0]]),
                         ("se3_exp", [np.zeros(6), [math.pi, 0, 0, 1, 2, 3]]),
                         ("so3_left_jacobian_inverse", [np.zeros(3), [0, math.pi, 0]]),
                         ("se3_right_jacobian", [np.zeros(6), [0, 0, math.pi, 1, 0, 0]]),
                         ("so3_log", [np.eye(3), np.diag([1.0, -1, -1]), pin.exp3(np.array([0, 0, math.pi - 1e-9]))]),
                         ("se3_log", [np.eye(4), np.diag([-1.0, 1, -1, 1])])]:
        f = casadi_function(lower(getattr(ke, name)))
        x = ca.SX.sym("x", *f.size_in(0))
        J = ca.Function("J", [x], [ca.jacobian(f(x), x)])
        for p in points:
            val = np.array(J(np.asarray(p, float)))  # a 2-D array is passed as a matrix
            assert np.all(np.isfinite(val)), f"{name} gradient at {p}: {val}"


def test_claims_of_the_kernels_are_registered():
    from screwgen.derivations import claims

    ids = {c.id for c in claims.all_claims()}
    for k in kernels_of(ke):
        assert k.equation, k.name
        assert set(k.claims) <= ids, (k.name, set(k.claims) - ids)


def branch_counts(k):
    """(main, total) operation counts: the main branch is every Piecewise replaced by its default
    (last) branch, i.e. the general-angle formula; total is lower(k).op_count (all branches)."""
    from screwgen.codegen.lowering import count_ops

    outs = [e.replace(lambda z: isinstance(z, sp.Piecewise), lambda z: z.args[-1].expr)
            for _, m in k.symbolic().outputs for e in m]
    r, red = sp.cse(outs, order="none")
    return sum(count_ops(e) for _, e in r) + sum(count_ops(e) for e in red), lower(k).op_count


def test_op_count_targets():
    # the targets apply to the general branch: the series below θ = 0.2 (exact derivatives at 0)
    # and the π branch are the price on top (bench/accuracy.py, BENCHMARKS.md)
    assert branch_counts(ke.so3_exp)[0] <= 44
    assert branch_counts(ke.se3_exp)[0] <= 88
    assert branch_counts(ke.se3_log)[0] <= 81
