"""derivations/inertia.py on numbers: URDF's inertial frame, lumping of fixed children and the spatial
inertia against Pinocchio's URDF reader; the three moments against their definition; the physical
rules, each broken on purpose."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from screwgen.derivations import inertia

import gravity_support as gs


def _numbers(M) -> np.ndarray:
    return np.array(sp.Matrix(M).evalf(30).tolist(), dtype=float)


@pytest.fixture(scope="module")
def urdfs(tmp_path_factory):
    d = tmp_path_factory.mktemp("inertia")
    out = {}
    for case in gs.HAND_MADE:
        p = d / f"{case}.urdf"
        p.write_text(gs.hand_made(case))
        out[case] = p
    return out


@pytest.mark.parametrize("case", gs.HAND_MADE)
def test_lumped_bodies_are_pinocchios(urdfs, case):
    """Each moving link's body, with the fixed links it carries lumped in (the parallel-axis theorem
    with rotation) and URDF's R I Rᵀ, is the body Pinocchio's URDF reader gives its joint: mass,
    centre of mass and rotational inertia about it, in the link's frame."""
    import pinocchio as pin

    mech = gs.load(urdfs[case])
    tree, joints = inertia.of_mechanism(mech)
    model = pin.buildModelFromUrdf(str(urdfs[case]))
    by_name = {model.names[i]: model.inertias[i] for i in range(1, model.njoints)}
    for j, body in zip(joints, tree.bodies):
        ref = by_name[j.name]
        assert float(body.mass) == pytest.approx(ref.mass, rel=1e-14, abs=1e-300)
        # the first moment m c (a massless body's centre is its description's, Pinocchio's 0)
        np.testing.assert_allclose(_numbers(body.first_moment).ravel(), ref.mass * ref.lever, rtol=0, atol=1e-14)
        np.testing.assert_allclose(_numbers(body.inertia), ref.inertia, rtol=0, atol=1e-14)


def test_root_group_is_left_out(urdfs):
    """The root link's inertia and its fixed children's are the root group's (unused on a fixed base),
    not any moving link's."""
    mech = gs.load(urdfs["fixed_child"])
    tree, _ = inertia.of_mechanism(mech)
    expect = inertia.lump(inertia.of_description(mech.inertial(0)),
                          inertia.transform(mech.joints[1].origin, inertia.of_description(mech.inertial(1))))
    assert float(tree.root.mass) == pytest.approx(float(expect.mass), rel=1e-15)
    np.testing.assert_allclose(_numbers(tree.root.inertia), _numbers(expect.inertia), atol=1e-15)
    assert float(tree.root.mass) == pytest.approx(mech.inertial(0).mass + mech.inertial(1).mass, rel=1e-15)


def test_spatial_inertia_is_pinocchios():
    """G about the frame's origin for twists (ω, v): Pinocchio's Inertia.matrix() (linear first)
    with its blocks swapped."""
    import pinocchio as pin

    rng = np.random.default_rng(4)
    for _ in range(5):
        I = pin.Inertia.Random()
        body = inertia.Inertial(sp.Float(I.mass, 17), sp.Matrix(I.lever), sp.Matrix(I.inertia))
        G = _numbers(inertia.spatial_inertia(body))
        P = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])
        np.testing.assert_allclose(G, P @ I.matrix() @ P, rtol=0, atol=1e-13)
        T = rng.normal(size=6)
        # the kinetic energy of the body's twist, from the tensor: ½ m |v + ω × c|² + ½ ωᵀ I_c ω
        w, v = T[:3], T[3:]
        vc = v + np.cross(w, I.lever)
        assert 0.5 * T @ G @ T == pytest.approx(0.5 * I.mass * vc @ vc + 0.5 * w @ I.inertia @ w, rel=1e-13)


def test_moments_of_points_against_their_definition():
    """of_points against the sums written out in NumPy; transform, lump and parallel_axis against
    the moments of the moved and united points."""
    rng = np.random.default_rng(1)
    m = rng.uniform(0.1, 2, 5)
    x = rng.normal(size=(5, 3))
    c = (m[:, None] * x).sum(0) / m.sum()
    d = x - c
    I = sum(mk * (dk @ dk * np.eye(3) - np.outer(dk, dk)) for mk, dk in zip(m, d))
    pts = [sp.Matrix([sp.Float(v, 17) for v in row]) for row in x]
    ms = [sp.Float(v, 17) for v in m]
    body = inertia.of_points(ms, pts)
    np.testing.assert_allclose(_numbers(body.com).ravel(), c, atol=1e-14)
    np.testing.assert_allclose(_numbers(body.inertia), I, atol=1e-14)
    # about the origin: parallel axis
    np.testing.assert_allclose(_numbers(inertia.about_origin(body)),
                               sum(mk * (xk @ xk * np.eye(3) - np.outer(xk, xk)) for mk, xk in zip(m, x)), atol=1e-13)
    # moved rigidly, and united with other points
    R = gs._rotation(rng.uniform(-3, 3, 3))
    p = rng.normal(size=3)
    H = sp.Matrix(np.block([[R, p[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]]).tolist())
    moved = inertia.transform(H, inertia.of_points(ms[:2], pts[:2]))
    union = inertia.lump(inertia.of_points(ms[2:], pts[2:]), moved)
    y = np.vstack([x[2:], x[:2] @ R.T + p])
    ref = inertia.of_points([sp.Float(v, 17) for v in np.concatenate([m[2:], m[:2]])],
                            [sp.Matrix([sp.Float(v, 17) for v in row]) for row in y])
    np.testing.assert_allclose(_numbers(union.com), _numbers(ref.com), atol=1e-14)
    np.testing.assert_allclose(_numbers(union.inertia), _numbers(ref.inertia), atol=1e-13)


def test_lump_of_massless_bodies():
    """A massless body changes nothing; two massless bodies lump to the zero body."""
    a = inertia.Inertial(sp.Float(2.5), sp.Matrix([1, 2, 3]), sp.eye(3))
    assert inertia.lump(a, inertia.zero()) is a and inertia.lump(inertia.zero(), a) is a
    z = inertia.lump(inertia.zero(), inertia.zero())
    assert z.mass == 0 and z.com == sp.zeros(3, 1) and z.inertia == sp.zeros(3, 3)


def _box(a, b, c, m=1.0):
    """A solid box's principal moments (a physical tensor)."""
    return [[m * (b * b + c * c) / 12, 0, 0], [0, m * (a * a + c * c) / 12, 0], [0, 0, m * (a * a + b * b) / 12]]


GOOD = {
    "box": (2.0, _box(0.1, 0.2, 0.3, 2.0)),
    "zero mass, zero tensor": (0.0, [[0, 0, 0], [0, 0, 0], [0, 0, 0]]),
    "point mass": (1.5, [[0, 0, 0], [0, 0, 0], [0, 0, 0]]),
    "thin rod (I1 = I2, I3 = 0)": (1.0, [[0.25, 0, 0], [0, 0.25, 0], [0, 0, 0]]),
    # a flat plate: I1 + I2 = I3, with URDF's six printed digits making it 2e-7 short
    "flat plate, rounded": (1.0, [[0.0833333, 0, 0], [0, 0.0208333, 0], [0, 0, 0.1041667]]),
    "rotated box": (1.0, (gs._rotation((0.3, -1.1, 2.0)) @ np.diag([0.02, 0.03, 0.04])
                          @ gs._rotation((0.3, -1.1, 2.0)).T).tolist()),
}
BAD = {
    "negative mass": (-1.0, _box(0.1, 0.1, 0.1), "the mass -1.0 is negative"),
    "nan mass": (float("nan"), _box(0.1, 0.1, 0.1), "is not finite"),
    "infinite mass": (float("inf"), _box(0.1, 0.1, 0.1), "is not finite"),
    "infinite entry": (1.0, [[float("inf"), 0, 0], [0, 1, 0], [0, 0, 1]], "entry that is not finite"),
    "asymmetric": (1.0, [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]], "not symmetric"),
    "negative moment": (1.0, [[-0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]], "not positive semidefinite"),
    "indefinite products": (1.0, [[0.1, 0.2, 0], [0.2, 0.1, 0], [0, 0, 0.15]], "not positive semidefinite"),
    "triangle": (1.0, [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.3]], "triangle inequality"),
    "triangle, rotated": (1.0, (gs._rotation((1, 2, 3)) @ np.diag([0.1, 0.1, 0.25])
                                @ gs._rotation((1, 2, 3)).T).tolist(), "triangle inequality"),
}


@pytest.mark.parametrize("case", GOOD)
def test_physical_bodies_pass(case):
    m, I = GOOD[case]
    assert inertia.physical_violations(m, I) == []


@pytest.mark.parametrize("case", BAD)
def test_each_broken_rule_is_named(case):
    m, I, words = BAD[case]
    found = inertia.physical_violations(m, I)
    assert len(found) == 1 and words in found[0], found


def test_tolerance_is_relative_and_tight():
    """A triangle inequality broken by 1e-7 of the largest moment passes (URDF rounding); by 1e-5 it
    does not; scaling the tensor by 1e-6 (a small link) changes neither verdict."""
    for scale in (1.0, 1e-6):
        ok = np.diag([0.1, 0.1, 0.2 * (1 + 5e-7)]) * scale
        bad = np.diag([0.1, 0.1, 0.2 * (1 + 1e-4)]) * scale
        assert inertia.physical_violations(1.0, ok.tolist()) == []
        assert "triangle" in inertia.physical_violations(1.0, bad.tolist())[0]
