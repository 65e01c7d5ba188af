"""<inertial> read by urdfdom's rules and kept on the link (mass, centre of mass in the link frame,
the tensor about it in the inertial origin's axes, R I Rᵀ in the link's): against Pinocchio's model
of the same URDFs, and each rule urdfdom requires, refused naming the link."""
from __future__ import annotations

import numpy as np
import pytest

from robot_support import robot_file

from screwgen.codegen.robots import urdf as reader
from screwgen.derivations.mechanism import Inertial

ROBOTS = ["ur_description/urdf/ur5_robot.urdf", "panda_description/urdf/panda.urdf",
          "talos_data/robots/talos_left_arm.urdf", "so_arm_description/urdf/so101.urdf",
          "allegro_hand_description/urdf/allegro_left_hand.urdf"]


def _bodies_pinocchio_keeps_apart(rb):
    """Links carried by a movable joint none of whose fixed descendants has an inertial: Pinocchio's
    inertia of that joint is then the link's own (it lumps fixed children into their joint)."""
    children = {i: [] for i in range(len(rb.links))}
    for i, j in enumerate(rb.joints):
        if j is not None:
            children[j.parent].append(i)

    def fixed_mass(i):
        return any(rb.joints[c].coordinate is None and (rb.inertial(c) is not None or fixed_mass(c))
                   for c in children[i])

    return [i for i, j in enumerate(rb.joints) if j is not None and j.coordinate is not None
            and rb.inertial(i) is not None and not fixed_mass(i)]


@pytest.mark.parametrize("rel", ROBOTS)
def test_inertials_are_pinocchios(rel, capfd):
    import pinocchio as pin

    src = robot_file(rel)
    model = pin.buildModelFromUrdf(str(src))
    rb = reader.read(src)
    links = _bodies_pinocchio_keeps_apart(rb)
    assert len(links) >= 3, rel  # the case is exercised
    for i in links:
        mine, theirs = rb.inertial(i), model.inertias[model.getJointId(rb.joints[i].name)]
        assert mine.mass == theirs.mass, rb.links[i]
        np.testing.assert_allclose(mine.com, theirs.lever, rtol=0, atol=1e-15, err_msg=rb.links[i])
        np.testing.assert_allclose(np.array(mine.inertia_in_link()), theirs.inertia, rtol=1e-12, atol=1e-15,
                                   err_msg=rb.links[i])
    capfd.readouterr()


def _link(inertial: str) -> bytes:
    return ('<robot name="r"><link name="a"/><link name="b">' + inertial + '</link>'
            '<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>').encode()


MOMENTS = 'ixx="0.3" ixy="0.01" ixz="-0.02" iyy="0.2" iyz="0.03" izz="0.1"'


def test_the_tensor_is_kept_in_the_origins_axes_and_given_in_the_links():
    c, s = np.cos(0.4), np.sin(0.4)
    rb = reader.parse(_link(f'<inertial><origin xyz="0.1 -0.2 0.3" rpy="0 0 0.4"/><mass value="2.5"/>'
                            f'<inertia {MOMENTS}/></inertial>'))
    i = rb.inertial(rb.links.index("b"))
    I = np.array([[0.3, 0.01, -0.02], [0.01, 0.2, 0.03], [-0.02, 0.03, 0.1]])
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert i.mass == 2.5 and i.com == (0.1, -0.2, 0.3)  # the centre of mass is not rotated
    np.testing.assert_array_equal(i.inertia, I)
    np.testing.assert_allclose(i.axes, R, atol=1e-16)
    np.testing.assert_allclose(i.inertia_in_link(), R @ I @ R.T, atol=1e-16)
    assert rb.inertial(rb.links.index("a")) is None  # no <inertial>: none


def test_an_omitted_origin_is_the_identity():
    i = reader.parse(_link(f'<inertial><mass value="1"/><inertia {MOMENTS}/></inertial>')).inertials[1]
    assert i == Inertial(1.0, (0.0, 0.0, 0.0), i.inertia)
    assert i.inertia_in_link() == i.inertia


@pytest.mark.parametrize("inertial, message", [
    (f"<inertial><inertia {MOMENTS}/></inertial>", "link b <inertial>: no <mass value=...> (urdfdom requires it)"),
    (f"<inertial><mass/><inertia {MOMENTS}/></inertial>", "link b <inertial>: no <mass value=...>"),
    ('<inertial><mass value="1"/></inertial>', "link b <inertial>: no <inertia> (urdfdom requires ixx ixy ixz"),
    (f'<inertial><mass value="1"/><inertia {MOMENTS.replace(" iyz=" + chr(34) + "0.03" + chr(34), "")}/></inertial>',
     "link b <inertial> <inertia>: no iyz"),
    (f'<inertial><mass value="nan"/><inertia {MOMENTS}/></inertial>',
     "link b <inertial> <mass value>: 'nan' is not a finite number"),
    (f'<inertial><mass value="1 kg"/><inertia {MOMENTS}/></inertial>', "<mass value>: '1 kg' is not a number"),
    (f'<inertial><mass value="1"/><inertia {MOMENTS.replace("0.3", "0,3")}/></inertial>',
     "link b <inertial> <inertia ixx>: '0,3' is not a number"),
    (f'<inertial><origin xyz="0 0"/><mass value="1"/><inertia {MOMENTS}/></inertial>',
     "link b <inertial> <origin>: xyz needs 3 numbers, got 2"),
])
def test_what_urdfdom_requires_of_an_inertial_is_required(inertial, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        reader.parse(_link(inertial))
