"""Published limits (NAME_Q_LOWER, NAME_Q_UPPER, NAME_V_MAX, NAME_EFFORT_MAX): per coordinate, as
the description gives them, against Pinocchio's model of the same URDF; continuous joints ±inf;
nonsense limits refused; and the arrays bound q in a CasADi Opti problem as published."""
from __future__ import annotations

import math

import numpy as np
import pytest

from robot_support import robot_file

from screwgen.codegen import cli
from screwgen.codegen.robots import robot
from screwgen.codegen.robots import urdf as reader

ROBOTS = ["panda_description/urdf/panda.urdf", "ur_description/urdf/ur5_joint_limited_robot.urdf",
          "double_pendulum_description/urdf/double_pendulum_continuous.urdf", "tiago_description/robots/tiago.urdf",
          "talos_data/robots/talos_left_arm.urdf", "centauro_description/urdf/centauro.urdf"]


def published(rb) -> dict:
    _, target, _ = robot.from_mechanism(rb, [rb.links[-1]])
    return {k: v for k, v in target.constants if k in ("Q_LOWER", "Q_UPPER", "V_MAX", "EFFORT_MAX")}


@pytest.mark.parametrize("rel", ROBOTS)
def test_limits_are_pinocchios(rel, capfd):
    """Each coordinate's lower, upper, velocity and effort are those Pinocchio reads for that joint
    (its urdfdom); a continuous joint, (cos, sin) in Pinocchio, has position limits ±inf here."""
    import pinocchio as pin

    src = robot_file(rel)
    model = pin.buildModelFromUrdf(str(src))
    rb = reader.read(src)
    lim = published(rb)
    assert all(len(v) == rb.n for v in lim.values())
    continuous = 0
    for k, name in enumerate(rb.coordinates):
        j = model.joints[model.getJointId(name)]
        if j.nq == 2:  # unbounded revolute: no position limits
            continuous += 1
            assert (lim["Q_LOWER"][k], lim["Q_UPPER"][k]) == (-math.inf, math.inf), name
            assert rb.limits[k].continuous
        else:
            assert lim["Q_LOWER"][k] == model.lowerPositionLimit[j.idx_q], name
            assert lim["Q_UPPER"][k] == model.upperPositionLimit[j.idx_q], name
        assert lim["V_MAX"][k] == model.velocityLimit[j.idx_v], name
        assert lim["EFFORT_MAX"][k] == model.effortLimit[j.idx_v], name
    if "continuous" in rel or "tiago" in rel:
        assert continuous > 0  # the case is exercised
    capfd.readouterr()


def test_the_header_says_which_joints_are_continuous_or_empty(tmp_path):
    src = robot_file("centauro_description/urdf/centauro.urdf")
    rb = reader.read(src)
    ks, target, _ = robot.load(src, [rb.links[-1]])
    notes = "\n".join(target.notes)
    empty = [c for c, lim in zip(rb.coordinates, rb.limits) if lim.lower == lim.upper]
    assert empty == ["j_wheel_1", "j_wheel_2", "j_wheel_3", "j_wheel_4"]
    assert "position range is empty (lower = upper, as given" in notes and ", ".join(empty) in notes
    cont = reader.read(robot_file("double_pendulum_description/urdf/double_pendulum_continuous.urdf"))
    _, t2, _ = robot.from_mechanism(cont, ["link3"] if "link3" in cont.links else [cont.links[-1]])
    assert "Continuous joints (no position limits, Q_LOWER -inf and Q_UPPER inf): joint1, joint2" in t2.notes


LIMIT = 'effort="{e}" velocity="{v}" lower="{lo}" upper="{hi}"'


def _urdf(**kw):
    lim = dict(e="1", v="1", lo="-1", hi="1")
    lim.update(kw)
    return ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
            f'<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
            f'<limit {LIMIT.format(**lim)}/></joint>'
            '<joint name="j2" type="continuous"><parent link="b"/><child link="c"/></joint></robot>')


@pytest.mark.parametrize("kw, message", [
    (dict(v="-2"), "joint j1 <limit>: velocity -2.0 is negative"),
    (dict(e="-0.5"), "joint j1 <limit>: effort -0.5 is negative"),
    (dict(lo="1", hi="-1"), "joint j1 <limit>: lower 1.0 is above upper -1.0"),
])
def test_nonsense_limits_are_refused_naming_the_joint(kw, message, tmp_path, capsys):
    src = tmp_path / "r.urdf"
    src.write_text(_urdf(**kw))
    assert cli.main(["robot", str(src), "--frame", "c", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err, err
    assert not (tmp_path / "out").exists()


def test_negative_velocity_or_effort_pinocchio_refuses_too(capfd):
    import pinocchio as pin

    for kw in (dict(v="-2"), dict(e="-0.5")):
        with pytest.raises(ValueError, match="greater than max"):
            pin.buildModelFromXML(_urdf(**kw))
    capfd.readouterr()


def test_limits_bound_q_in_an_opti_problem(tmp_path):
    """The CasADi module's arrays as published bound an inverse-kinematics problem: the target is
    out of reach within the limits, so the solution sits on the bound; the continuous joint is free."""
    import casadi as ca

    from robot_support import generate

    src = tmp_path / "r.urdf"
    src.write_text(_urdf(lo="-0.25", hi="0.5").replace('<joint name="j2" type="continuous">',
                                                       '<joint name="j2" type="continuous"><origin xyz="1 0 0"/>'))
    g = generate(src, ["c"], tmp_path / "out")
    np.testing.assert_array_equal(np.array(g.ca.Q_LOWER).ravel(), [-0.25, -np.inf])
    opti = ca.Opti()
    q = opti.variable(g.ca.NQ)
    opti.subject_to(opti.bounded(g.ca.Q_LOWER, q, g.ca.Q_UPPER))
    H = g.ca.c_pose(q)
    opti.minimize(ca.sumsqr(H[:3, 3] - ca.DM([0.0, 1.0, 0.0])))  # j1 about z would need π/2
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})
    qs = np.ravel(opti.solve().value(q))
    assert abs(qs[0] - 0.5) < 1e-6, qs
    with pytest.raises(ValueError, match="read-only"):
        g.np.Q_UPPER[0] = 3.0
