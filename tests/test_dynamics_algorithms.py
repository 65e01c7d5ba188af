"""The dynamics recursions of screwgen.derivations against Pinocchio's, on Pinocchio's own models of
example-robot-data robots (its joint placements, axes and lumped inertias): the algorithms alone,
evaluated in SymPy on numbers, independent of screwgen's URDF reader (tests/test_dynamics_kernels.py
checks the generated kernels from the URDF).

For each robot, random states and several gravity vectors: inverse dynamics (``rnea``, both the
classical and the twist form), the mass matrix (``crba``, upper triangle filled), the bias torque
(``nonLinearEffects``), the Coriolis matrix (``computeCoriolisMatrix``), forward dynamics (``aba``)
and a frame's J̇q̇ and classical acceleration (``getFrameAcceleration`` / ``getFrameClassicalAcceleration``
after ``forwardKinematics(q, v, 0)``); and the same with the tree's base parameters regrouped.
"""
from __future__ import annotations

import sysconfig
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from screwgen.derivations import base_parameters, coriolis, crba, forward_dynamics, rnea
from screwgen.derivations.multibody import Body, RigidBodyTree
from screwgen.derivations.spatial_inertia import SpatialInertia

try:
    import pinocchio as pin
except ImportError as e:  # a missing oracle fails, naming what installs it
    raise ImportError("the dynamics oracle tests need Pinocchio: pip install pin (screwgen's test extra)") from e

ROBOTS = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
#: (URDF, a frame for the bias acceleration): an arm with a quarter-turn chain, a 9-joint arm with
#: prismatic fingers, a 7-joint arm with dense inertias, continuous joints, a 16-joint hand (a tree
#: with unaligned axes), a 19-joint tree with a prismatic joint
CASES = [
    ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("panda_description/urdf/panda.urdf", "panda_rightfinger"),
    ("talos_data/robots/talos_left_arm.urdf", "gripper_left_fingertip_3_link"),
    ("kinova_description/robots/kinova.urdf", None),
    ("allegro_hand_description/urdf/allegro_right_hand.urdf", None),
    ("baxter_description/urdf/baxter.urdf", None),
]
GRAVITIES = (np.array([0.0, 0.0, -9.81]), np.array([3.1, -7.2, 2.4]))
RTOL = 1e-12


def _axis(joint) -> list[int | float]:
    name = joint.shortname()
    for prefix, lin in (("JointModelRUB", 0), ("JointModelR", 0), ("JointModelP", 3)):
        if name.startswith(prefix) and name[len(prefix):] in ("X", "Y", "Z"):
            X = [0] * 6
            X[lin + "XYZ".index(name[-1])] = 1
            return X
    if name == "JointModelRevoluteUnaligned":
        return [*joint.extract().axis, 0, 0, 0]
    if name == "JointModelPrismaticUnaligned":
        return [0, 0, 0, *joint.extract().axis]
    raise ValueError(f"joint type {name}")


def _num(x) -> sp.Expr:
    return sp.Float(float(x), 17) if x != 0 else sp.Integer(0)


def tree_of(model) -> RigidBodyTree:
    """Pinocchio's model as a RigidBodyTree: body i is joint i + 1, origin its placement, axis as its
    type says, inertia Pinocchio's (fixed children already lumped in), coordinate its velocity index."""
    bodies = []
    for i in range(1, model.njoints):
        M = model.jointPlacements[i].homogeneous
        Y = model.inertias[i]
        G = SpatialInertia.from_com(_num(Y.mass), sp.Matrix([_num(x) for x in Y.lever]),
                                    sp.Matrix(3, 3, lambda r, c: _num(Y.inertia[r, c])))
        bodies.append(Body(model.names[i], model.parents[i] - 1, sp.Matrix(4, 4, lambda r, c: _num(M[r, c])),
                           sp.Matrix(_axis(model.joints[i])), model.joints[i].idx_v, G))
    return RigidBodyTree(tuple(bodies), model.nv)


def _config(model, theta: np.ndarray) -> np.ndarray:
    q = np.zeros(model.nq)
    for i in range(1, model.njoints):
        j = model.joints[i]
        t = theta[j.idx_v]
        q[j.idx_q:j.idx_q + j.nq] = (np.cos(t), np.sin(t)) if j.nq == 2 else (t,)
    return q


def _col(x) -> sp.Matrix:
    return sp.Matrix([_num(e) for e in x])


def _arr(M) -> np.ndarray:
    return np.array(sp.Matrix(M).tolist(), dtype=float)


def _close(got, ref, what):
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    scale = max(1.0, float(np.max(np.abs(ref))))
    err = float(np.max(np.abs(got - ref))) / scale
    assert np.all(np.isfinite(got)) and err <= RTOL, f"{what}: relative error {err:.2e} > {RTOL:g}"


def _frame(model, name):
    """(body index, the frame's pose in the body's frame) for a Pinocchio frame name."""
    f = model.frames[model.getFrameId(name)]
    return f.parentJoint - 1, sp.Matrix(4, 4, lambda r, c: _num(f.placement.homogeneous[r, c]))


@pytest.fixture(scope="module", params=CASES, ids=[c[0].split("/")[-1] for c in CASES])
def robot(request):
    urdf, frame = request.param
    model = pin.buildModelFromUrdf(str(ROBOTS / urdf))
    tree = tree_of(model)
    return model, tree, base_parameters.regroup(tree), frame


@pytest.mark.parametrize("seed", [0, 1])
def test_dynamics_match_pinocchio(robot, seed):
    model, tree, grouped, frame = robot
    data = model.createData()
    rng = np.random.default_rng(seed)
    n = model.nv
    th, v, a, tau = (rng.uniform(-1.5, 1.5, n) for _ in range(4))
    g = GRAVITIES[seed]
    model.gravity.linear = g
    q = _config(model, th)
    joints = tree.motions(_col(th))
    M_ref = pin.crba(model, data, q)
    M_ref = np.triu(M_ref) + np.triu(M_ref, 1).T
    refs = {"rnea": pin.rnea(model, data, q, v, a), "nle": pin.nonLinearEffects(model, data, q, v),
            "C": pin.computeCoriolisMatrix(model, data, q, v), "aba": pin.aba(model, data, q, v, tau)}
    for label, t in (("tree", tree), ("regrouped", grouped)):
        for form in (rnea.Classical, rnea.Spatial):
            got = rnea.inverse_dynamics(t, joints, _col(v), _col(a), _col(g), form=form)
            _close(_arr(got).ravel(), refs["rnea"], f"{label} rnea ({form.__name__})")
        _close(_arr(crba.mass_matrix(t, joints)), M_ref, f"{label} crba")
        _close(_arr(rnea.inverse_dynamics(t, joints, _col(v), None, _col(g))).ravel(), refs["nle"], f"{label} bias")
        _close(_arr(coriolis.coriolis_matrix(t, joints, _col(v))), refs["C"], f"{label} Coriolis")
        qdd = forward_dynamics.forward_dynamics(t, joints, _col(v), _col(tau), _col(g))
        _close(_arr(qdd).ravel(), refs["aba"], f"{label} forward dynamics")
    if frame is not None:
        body, H = _frame(model, frame)
        pin.forwardKinematics(model, data, q, v, np.zeros(n))
        pin.updateFramePlacements(model, data)
        fid = model.getFrameId(frame)

        def wv(m):
            return np.r_[m.angular, m.linear]

        ref_b = wv(pin.getFrameAcceleration(model, data, fid, pin.LOCAL))
        ref_s = wv(pin.getFrameAcceleration(model, data, fid, pin.WORLD))
        ref_a = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
        # every frame the outward and inward passes may meet at, the default (None) included
        for meet in (None, *range(len(tree.path(body)))):
            for at_joint in (False, True):
                As, Ab, acc = rnea.bias_acceleration(tree, joints, _col(v), body, H, meet=meet, at_joint=at_joint)
                where = f"meeting at {meet}, at_joint {at_joint}"
                _close(_arr(Ab).ravel(), ref_b, f"J̇_b q̇ ({where})")
                _close(_arr(As).ravel(), ref_s, f"J̇_s q̇ ({where})")
                _close(_arr(acc).ravel(), ref_a, f"classical acceleration ({where})")


def test_regrouping_clears_parameters(robot):
    """Base parameters: every revolute link's mass and its first moment along the axis go to the
    parent (the root's children lose them), and its second moment along the axis is cleared."""
    _, tree, grouped, _ = robot
    for b, g in zip(tree.bodies, grouped.bodies):
        w, y = b.axis[:3, 0], b.axis[3:, 0]
        if all(e == 0 for e in y):
            assert g.inertia.mass == 0, b.name
            assert abs(float(w.dot(g.inertia.first_moment))) < 1e-15, b.name
            assert abs(float(w.dot(g.inertia.second_moment() * w))) < 1e-15, b.name
