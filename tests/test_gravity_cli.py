"""`screwgen robot --gravity` from the command line: every class of broken inertial refused with the
link named and nothing written; --allow-nonphysical-inertia generates and says which link; the
kinematics alone never read the inertials; the payload frame checked; the banner's command
regenerates the files byte for byte; the PoE JSON's "inertials" block gives the robot of the same URDF."""
from __future__ import annotations

import json
import re

import numpy as np
import pytest

import gravity_support as gs
from robot_support import assert_banner_regenerates, random_q

from screwgen.codegen import cli
from screwgen.codegen.robots import robot
from screwgen.derivations.tree import Tree

ARM = gs.hand_made("rotated")  # base -> l1 ... l4, every link with a rotated inertial


def _with_inertial(text: str, link: str, inertial: str) -> str:
    """The URDF with ``link``'s <inertial> replaced."""
    return re.sub(rf'(<link name="{link}">)<inertial>.*?</inertial>', rf"\1{inertial}", text, count=1)


def _inertial(mass="1.0", tensor=("0.01", "0", "0", "0.02", "0", "0.025"), origin='<origin xyz="0 0 0.1"/>'):
    ixx, ixy, ixz, iyy, iyz, izz = tensor
    return (f'<inertial>{origin}<mass value="{mass}"/><inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" '
            f'iyz="{iyz}" izz="{izz}"/></inertial>')


#: broken class -> (the l2 inertial, words the error says)
BROKEN = {
    "negative mass": (_inertial(mass="-2.5"), "the mass -2.5 is negative"),
    "nan mass": (_inertial(mass="nan"), "not a finite number"),
    "infinite mass": (_inertial(mass="inf"), "not a finite number"),
    "no mass": ('<inertial><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>', "no <mass"),
    "no inertia": ('<inertial><mass value="1"/></inertial>', "no <inertia>"),
    "a moment missing": ('<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0"/></inertial>',
                         "no izz"),
    "negative moment": (_inertial(tensor=("-0.01", "0", "0", "0.02", "0", "0.025")), "not positive semidefinite"),
    "indefinite products": (_inertial(tensor=("0.01", "0.03", "0", "0.02", "0", "0.025")), "not positive semidefinite"),
    "triangle inequality": (_inertial(tensor=("0.01", "0", "0", "0.01", "0", "0.05")), "triangle inequality"),
}


def _run(tmp_path, text: str, *flags: str, name: str = "arm.urdf"):
    src = tmp_path / name
    src.write_text(text)
    out = tmp_path / "out"
    return cli.main(["robot", str(src), *flags, "--out", str(out), "--no-build", "--quiet"]), out


@pytest.mark.parametrize("what", BROKEN)
def test_a_broken_inertial_is_refused_naming_the_link(tmp_path, capsys, what):
    inertial, words = BROKEN[what]
    status, out = _run(tmp_path, _with_inertial(ARM, "l2", inertial), "--frame", "l4", "--gravity")
    err = capsys.readouterr().err
    assert status == 2, err
    assert "l2" in err and words in err, err
    assert len(err.strip().splitlines()) == 1, err
    assert not out.exists()


@pytest.mark.parametrize("what", ["negative mass", "negative moment", "triangle inequality"])
def test_allow_nonphysical_inertia_generates_and_says_which(tmp_path, capsys, what):
    inertial, words = BROKEN[what]
    status, out = _run(tmp_path, _with_inertial(ARM, "l2", inertial), "--frame", "l4", "--gravity",
                       "--allow-nonphysical-inertia")
    err = capsys.readouterr().err
    assert status == 0, err
    # a warning even under --quiet, on stderr
    assert re.search(rf"screwgen: warning: robot rotated: Nonphysical inertia generated anyway [^\n]*link l2: [^\n]*{words}",
                     err), err
    header = (out / "c" / "rotated.h").read_text()
    assert re.search(rf"Nonphysical inertia generated anyway \(--allow-nonphysical-inertia\): link l2: [^\n]*{words}",
                     header)
    assert "--allow-nonphysical-inertia --out DIR" in header.splitlines()[0]


def test_a_nonphysical_inertial_is_not_read_without_gravity(tmp_path, capsys):
    """Kinematics never read the inertials: a triangle-breaking tensor generates fk and the frame's
    kernels, and no gravity kernel."""
    status, out = _run(tmp_path, _with_inertial(ARM, "l2", BROKEN["triangle inequality"][0]), "--frame", "l4")
    assert status == 0, capsys.readouterr().err
    assert "gravity_torque" not in (out / "c" / "rotated.h").read_text()


def test_every_broken_link_is_counted(tmp_path, capsys):
    text = _with_inertial(_with_inertial(ARM, "l2", BROKEN["negative mass"][0]), "l3", BROKEN["triangle inequality"][0])
    status, out = _run(tmp_path, text, "--frame", "l4", "--gravity")
    err = capsys.readouterr().err
    assert status == 2 and "link l2" in err and "1 more link: l3" in err, err


def test_the_root_groups_unused_inertia_is_said(tmp_path, capsys):
    src = tmp_path / "fc.urdf"
    src.write_text(gs.hand_made("fixed_child"))
    assert cli.main(["robot", str(src), "--frame", "l3", "--gravity", "--out", str(tmp_path / "o"), "--no-build"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"screwgen: robot fixed_child: The root link base's inertia with the links fixed to it \(plate\), "
                     r"[0-9.]+ kg, is unused: on a fixed base it never moves\.", out), out


def test_payload_frames(tmp_path, capsys):
    """--payload implies --gravity; a frame fixed to the root, or no such link, is refused."""
    text = gs.hand_made("fixed_child")
    status, out = _run(tmp_path, text, "--frame", "l3", "--payload", "plate", name="fc.urdf")
    err = capsys.readouterr().err
    assert status == 2 and "plate" in err and "fixed to the root" in err and not out.exists(), err
    status, out = _run(tmp_path, text, "--frame", "l3", "--payload", "tol", name="fc.urdf")
    err = capsys.readouterr().err
    assert status == 2 and "tool" in err and not out.exists(), err  # did you mean
    status, out = _run(tmp_path, text, "--frame", "l3", "--payload", "tool", name="fc.urdf")
    assert status == 0, capsys.readouterr().err
    header = (out / "c" / "fixed_child.h").read_text()
    for k in ("gravity_torque", "potential_energy", "com", "gravity_torque_payload", "potential_energy_payload"):
        assert f"void fixed_child_{k}(" in header
    assert "frame tool (which moves with link l2)" in header
    assert "The root link base's inertia with the links fixed to it (plate)" in header


@pytest.mark.parametrize("flags", [("--gravity",), ("--payload", "l4"), ("--gravity", "--allow-nonphysical-inertia")])
def test_the_banner_regenerates_the_files(tmp_path, monkeypatch, flags):
    src = tmp_path / "src"
    src.mkdir()
    (src / "arm.urdf").write_text(ARM)
    out = tmp_path / "out"
    assert cli.main(["robot", str(src / "arm.urdf"), "--frame", "l4", *flags, "--out", str(out), "--no-build",
                     "--quiet"]) == 0
    cmd = assert_banner_regenerates(out, src, tmp_path / "fresh", monkeypatch)
    assert all(f in cmd.split() for f in flags if f != "--gravity" or "--payload" not in flags)


# ----------------------------------------------------------------------------------------------
# PoE JSON inertials
# ----------------------------------------------------------------------------------------------

def _poe_of(mech, frame: str) -> dict:
    """The PoE description of a serial URDF chain: its space axes and the tip's pose at q = 0, and
    each link's inertial written in the base frame at q = 0 (as a user with a CAD model at home)."""
    import sympy as sp

    t = Tree(mech, sp.zeros(mech.n, 1))
    joints = [j for j in mech.joints[1:] if j.coordinate is not None]
    S = [[float(x) for x in t.space_axis(j.child)] for j in joints]
    M = [[float(x) for x in row] for row in np.array(t.poses[mech.link_index(frame)].tolist(), dtype=float)]
    inertials = {}
    for j in joints:
        el = mech.inertial(j.child)
        H = np.array(t.poses[j.child].tolist(), dtype=float)
        R = H[:3, :3] @ np.array(el.axes)
        inertials[j.name] = {"mass": el.mass, "com": list(H[:3, :3] @ el.com + H[:3, 3]),
                             "inertia": (R @ np.array(el.inertia) @ R.T).tolist(), "frame": "base"}
    return {"name": "poe_arm", "frame": "tip", "joints": [j.name for j in joints], "M": M, "S": S,
            "inertials": inertials}


def test_poe_inertials_give_the_urdfs_robot(tmp_path):
    """The same arm as a URDF and as a PoE description whose inertials are written in the base frame
    at home: the same gravity torques, energy and centre of mass at every q."""
    src = tmp_path / "arm.urdf"
    src.write_text(ARM)
    urdf = gs.generate(src, ["l4"], tmp_path / "u")
    doc = _poe_of(urdf.robot, "l4")
    (tmp_path / "arm.json").write_text(json.dumps(doc))
    poe = gs.generate(tmp_path / "arm.json", [], tmp_path / "p")
    Q = random_q(urdf.robot, 5, seed=4)
    G = np.tile([0.3, -2.0, -9.5], (5, 1))
    np.testing.assert_allclose(poe.np.gravity_torque(Q, G), urdf.np.gravity_torque(Q, G), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(poe.np.potential_energy(Q, G), urdf.np.potential_energy(Q, G), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(poe.np.com(Q)[0], urdf.np.com(Q)[0], rtol=1e-12, atol=1e-13)
    assert poe.np.MASS == pytest.approx(urdf.np.MASS, rel=1e-15)


POE_BROKEN = {
    "an unknown link": ({"nolink": {"mass": 1, "com": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}},
                        "link nolink: not a link of the robot"),
    "no com": ({"j1": {"mass": 1, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}, "link j1: no 'com'"),
    "a text mass": ({"j1": {"mass": "1", "com": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}},
                    "\"mass\" must be a number"),
    "an unknown frame": ({"j1": {"mass": 1, "com": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                                 "frame": "world"}}, "\"frame\" world is not a link"),
    "an unknown key": ({"j1": {"mass": 1, "com": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                               "density": 3}}, "unknown key(s) density"),
    "a short row": ({"j1": {"mass": 1, "com": [0, 0, 0], "inertia": [[1, 0], [0, 1, 0], [0, 0, 1]]}},
                    "\"inertia\" row 0: needs 3 numbers"),
    "asymmetric": ({"j1": {"mass": 1, "com": [0, 0, 0], "inertia": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}},
                   "link j1 <inertial>: the inertia tensor is not symmetric"),
    "negative mass": ({"j1": {"mass": -1, "com": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}},
                      "link j1 <inertial>: the mass -1.0 is negative"),
    "triangle": ({"j1": {"mass": 1, "com": [0, 0, 0], "inertia": [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.5]]}},
                 "triangle inequality"),
}


@pytest.mark.parametrize("what", POE_BROKEN)
def test_a_broken_poe_inertial_is_refused_naming_the_link(tmp_path, capsys, what):
    block, words = POE_BROKEN[what]
    doc = {"name": "p", "frame": "tip", "joints": ["j1", "j2"], "M": np.eye(4).tolist(),
           "S": [[0, 0, 1, 0, 0, 0], [0, 1, 0, 0, 0, 0.3]], "inertials": block}
    status, out = _run(tmp_path, json.dumps(doc), "--gravity", name="p.json")
    err = capsys.readouterr().err
    assert status == 2 and words in err, err
    assert not out.exists()


def test_load_refuses_before_deriving(tmp_path):
    """robot.load checks the inertials before any kernel is derived (the error is the reader's kind)."""
    src = tmp_path / "arm.urdf"
    src.write_text(_with_inertial(ARM, "l3", BROKEN["negative mass"][0]))
    with pytest.raises(robot.RobotError, match="link l3 <inertial>: the mass -2.5 is negative"):
        robot.load(src, ["l4"], gravity=True)
