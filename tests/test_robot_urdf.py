"""URDF semantics on hand-written robots (against Pinocchio) and every class of hostile or broken input
(exit status 2, a message naming the element, no traceback, nothing written)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robot_support import (PinocchioOracle, assert_banner_regenerates, assert_constants_agree, generate, random_q,
                           robot_file)

from screwgen.codegen import cli
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import robot
from screwgen.codegen.robots import urdf as reader

LIMIT = 'effort="1" velocity="1"'

# Every URDF case at once: an unaligned, unnormalised axis; general rpy; a missing <origin> and a
# missing <axis>; a continuous joint; a prismatic one; fixed joints in the middle of the chain; a joint
# and a link sharing a name; mimics with multiplier and offset, of a continuous joint, of a mimic,
# listed before their primary, on a side branch; mimic and limits on a fixed joint (ignored);
# π/2 written 1.57079632679 and a translation of 1e-13 (snapped); tags that do not apply.
SINK = f"""<?xml version="1.0"?>
<robot name="sink">
  <!-- RAW_URDF_COMMENT must never reach generated code -->
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="l1"/><link name="l1b"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/>
  <link name="tool"/><link name="s1"/><link name="s2"/>
  <joint name="side" type="revolute"><parent link="base"/><child link="s1"/>
    <origin xyz="0 0.3 0" rpy="0 0 0.7"/><axis xyz="0 0 1"/><mimic joint="a" multiplier="0.5" offset="-0.2"/>
    <limit lower="-1" upper="1" {LIMIT}/></joint>
  <joint name="side2" type="revolute">
    <parent link="s1"/><child link="s2"/><origin xyz="0.2 0 0"/><axis xyz="0 1 0"/>
    <mimic joint="m1" multiplier="-1.5"/><limit lower="-1" upper="1" {LIMIT}/>
  </joint>
  <joint name="a" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0.1 0 0.2" rpy="0.3 -0.2 0.1"/><axis xyz="1 1 0"/>
    <limit lower="-2" upper="2" {LIMIT}/><dynamics damping="0.1"/><safety_controller k_velocity="1"/>
    <calibration rising="0"/>
  </joint>
  <joint name="fix1" type="fixed">
    <parent link="l1"/><child link="l1b"/><origin xyz="0 0.1 0.05" rpy="0 1.57079632679 0"/>
    <mimic joint="a" multiplier="3"/><limit lower="0" upper="1" {LIMIT}/>
  </joint>
  <joint name="l2" type="continuous">
    <parent link="l1b"/><child link="l2"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l2"/><child link="l3"/><origin xyz="1e-13 0.5 0" rpy="1.57079632679 0 0"/><axis xyz="0 0 2"/>
    <limit lower="-0.3" upper="0.4" {LIMIT}/>
  </joint>
  <joint name="m1" type="revolute">
    <parent link="l3"/><child link="l4"/><origin xyz="0.1 0.2 0.3" rpy="-0.4 0.5 0.6"/><axis xyz="0.2 -0.3 0.9"/>
    <mimic joint="l2" multiplier="-2" offset="0.3"/><limit lower="-3" upper="3" {LIMIT}/>
  </joint>
  <joint name="b" type="revolute">
    <parent link="l4"/><child link="l5"/><origin xyz="0 0 0.4"/><axis xyz="0 -1 0"/>
    <limit lower="-1.5" upper="1.5" {LIMIT}/>
  </joint>
  <joint name="tool_fix" type="fixed"><parent link="l5"/><child link="tool"/><origin xyz="0 0 0.1"/></joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="l1"><material>Gazebo/Blue</material></gazebo>
</robot>
"""


@pytest.fixture(scope="module")
def sink(tmp_path_factory):
    d = tmp_path_factory.mktemp("sink")
    src = d / "sink.urdf"
    src.write_text(SINK)
    return generate(src, ["tool", "s2", "l2"], d / "out"), src


def test_sink_reader_semantics(sink):
    g, _ = sink
    rb = g.robot
    # independent coordinates in tree order; the mimics follow a, l2 (continuous) and a mimic
    assert rb.coordinates == ("a", "l2", "slide", "b")
    assert set(rb.mimics) == {"side", "side2", "m1"}
    A, b, names = rb.affine()
    row = dict(zip(names, zip(A, b)))
    assert row["side"] == ([0.5, 0, 0, 0], -0.2)
    assert row["m1"] == ([0, -2.0, 0, 0], 0.3)
    assert row["side2"] == ([0, 3.0, 0, 0], -1.5 * 0.3)  # mimic of a mimic: -1.5 (-2 l2 + 0.3)
    notes = " ".join(rb.notes)
    assert "fix1: rpy pitch 1.57079632679 taken as 1 pi/2" in notes
    assert "slide: translation entries within 1e-12" in notes
    assert rb.sampling_ranges()[rb.coordinates.index("slide")] == (-0.3, 0.4)
    header = (g.out / "c" / "sink.h").read_text()
    assert "fix1: rpy pitch 1.57079632679 taken as 1 pi/2" in header  # the comment says what was snapped


def test_sink_matches_pinocchio(sink):
    g, src = sink
    oracle = PinocchioOracle(src, g.robot)
    Q = random_q(g.robot, 12, seed=7)
    for frame in ("tool", "s2", "l2"):
        H, J_s, J_b = getattr(g.np, g.ids[frame] + "_jacobians")(Q)
        for k in range(len(Q)):
            Hp, J_sp, J_bp = oracle.jacobians(Q[k], frame)
            # 1e-9: screwgen's model is the snapped one (π/2 exact), Pinocchio's is not
            for a, b_, what in ((H[k], Hp, "H"), (J_s[k], J_sp, "J_s"), (J_b[k], J_bp, "J_b")):
                err = np.max(np.abs(a - b_))
                assert err < 1e-9, f"{frame} {what}: {err}"
    Hs = g.np.fk(Q[:3])
    for i, link in enumerate(g.np.LINKS):
        for k in range(3):
            assert np.max(np.abs(Hs[k, i] - oracle.pose(Q[k], link))) < 1e-9, link


def test_every_backend_publishes_the_same_constants(sink):
    """Read off SINK by hand: coordinates in tree order (mimics left out), links depth first from
    the root with children in document order (side before a), the frames as requested."""
    g, _ = sink
    assert_constants_agree(g, {
        "JOINTS": ("a", "l2", "slide", "b"),
        "LINKS": ("base", "s1", "s2", "l1", "l1b", "l2", "l3", "l4", "l5", "tool"),
        "FRAMES": {"tool": "tool", "s2": "s2", "l2": "l2"},
        "NQ": 4, "NLINKS": 10,
        # a, l2 (continuous, no <limit>: none at all), slide, b; every <limit> effort and velocity 1
        "Q_LOWER": (-2.0, -np.inf, -0.3, -1.5), "Q_UPPER": (2.0, np.inf, 0.4, 1.5),
        "V_MAX": (1.0, np.inf, 1.0, 1.0), "EFFORT_MAX": (1.0, np.inf, 1.0, 1.0)})


def test_banner_names_the_command_that_regenerates_the_files(sink, tmp_path, monkeypatch):
    g, src = sink
    cmd = assert_banner_regenerates(g.out, src.parent, tmp_path / "again", monkeypatch)
    assert cmd == "screwgen robot sink.urdf --frame tool --frame s2 --frame l2 --name sink --out DIR"


def test_banner_says_source_for_a_file_name_unsafe_in_a_comment_or_a_shell(tmp_path):
    for name in ("arm.urdf", "my arm.urdf", "-arm.urdf", "arm*.urdf"):
        src = tmp_path / name
        src.write_text(_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c"), name="x-1"))
        ks, target, _ = robot.load(src, ["c"])
        first = gen.render(ks, target)["c/x_1.h"].decode().splitlines()[0]
        expected = "screwgen robot arm.urdf" if name == "arm.urdf" else "screwgen robot SOURCE"
        assert f"regenerate with `{expected} --frame c --name x_1 --out DIR`" in first, first


def test_joint_and_link_sharing_a_name_is_applied_once(sink):
    """Link l2 is carried by joint l2: its pose is l1b's times one rotation (urdf2casadi applies it twice)."""
    g, _ = sink
    q = np.array([0.4, 0.9, 0.1, -0.2])
    Hs = g.np.fk(q)
    L = list(g.np.LINKS)
    rel = np.linalg.inv(Hs[L.index("l1b")]) @ Hs[L.index("l2")]
    c, s = np.cos(0.9), np.sin(0.9)  # default axis x, no origin
    np.testing.assert_allclose(rel, [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]], atol=1e-14)


def test_raw_urdf_text_never_reaches_generated_files(sink):
    g, _ = sink
    for path in g.out.rglob("*"):
        if path.suffix in (".c", ".h", ".py"):
            text = path.read_text()
            assert "RAW_URDF_COMMENT" not in text and "Gazebo/Blue" not in text, path


def test_names_map_to_distinct_identifiers(tmp_path):
    src = tmp_path / "names.urdf"
    src.write_text('<robot name="my-robot.v2"><link name="base"/><link name="tool-0.tip"/><link name="tool_0.tip"/>'
                   '<link name="9th"/><link name="sg_x"/>'
                   '<joint name="j-1" type="continuous"><parent link="base"/><child link="tool-0.tip"/></joint>'
                   '<joint name="j2" type="fixed"><parent link="tool-0.tip"/><child link="tool_0.tip"/></joint>'
                   '<joint name="j3" type="fixed"><parent link="base"/><child link="9th"/></joint>'
                   '<joint name="j4" type="fixed"><parent link="base"/><child link="sg_x"/></joint></robot>')
    g = generate(src, ["tool-0.tip", "tool_0.tip", "9th", "sg_x"], tmp_path / "out")
    assert g.robot.name == "my_robot_v2"
    assert g.np.FRAMES == {"tool-0.tip": "tool_0_tip", "tool_0.tip": "tool_0_tip_2", "9th": "f_9th", "sg_x": "f_sg_x"}
    assert g.np.JOINTS == ("j-1",)
    H = g.np.tool_0_tip_2_pose(np.array([0.3]))
    np.testing.assert_allclose(H, g.np.fk(np.array([0.3]))[1], atol=0)


# ----------------------------------------------------------------------------------------------
# hostile and broken input
# ----------------------------------------------------------------------------------------------

def _robot(body: str, name: str = "r") -> str:
    return f'<robot name="{name}">{body}</robot>'


def _j(name, parent, child, type_="revolute", extra="", limit=f'<limit {LIMIT}/>'):
    """A joint; a revolute or prismatic one with the <limit> urdfdom requires, unless ``limit`` says otherwise."""
    limit = limit if type_ in ("revolute", "prismatic") else ""
    return (f'<joint name="{name}" type="{type_}"><parent link="{parent}"/><child link="{child}"/>'
            f'<axis xyz="0 0 1"/>{limit}{extra}</joint>')


def _one(type_="revolute", extra="", limit=f'<limit {LIMIT}/>'):
    """a -j1-> b -j2-> c with j1 as given."""
    return _robot(L3 + _j("j1", "a", "b", type_, extra, limit) + _j("j2", "b", "c"))


L3 = '<link name="a"/><link name="b"/><link name="c"/>'
BAD = {
    "dtd": ('<?xml version="1.0"?><!DOCTYPE robot [<!ELEMENT robot ANY>]>' + _robot(L3), "DTD"),
    "entities": ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x "xxxxxxxxxx"><!ENTITY y "&x;&x;&x;&x;">]>'
                 '<robot name="&y;"/>', "DTD"),
    "external": ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/passwd">]><robot name="&e;"/>',
                 "DTD"),
    "malformed": ('<robot name="r"><link name="a">', "not well-formed XML"),
    "not a robot": ('<sdf name="r"/>', "root element is <sdf>"),
    "cycle": (_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c") + _j("j3", "c", "a")), "cycle"),
    "two parents": (_robot(L3 + _j("j1", "a", "b") + _j("j2", "c", "b")), "link b has two parents (joints j1 and j2)"),
    "several roots": (_robot(L3 + _j("j1", "a", "b")), "several root links (a, c)"),
    "unknown parent": (_robot(L3 + _j("j1", "zz", "b")), "joint j1: parent link 'zz' is not a <link>"),
    "unknown child": (_robot(L3 + _j("j1", "a", "zz")), "joint j1: child link 'zz' is not a <link>"),
    "duplicate link": (_robot(L3 + '<link name="b"/>' + _j("j1", "a", "b") + _j("j2", "b", "c")),
                       "duplicate link name(s) b"),
    "duplicate joint": (_robot(L3 + _j("j1", "a", "b") + _j("j1", "b", "c")), "duplicate joint name(s) j1"),
    "unknown type": (_robot(L3 + _j("j1", "a", "b", "hinge") + _j("j2", "b", "c")),
                     "joint j1: unknown joint type 'hinge'"),
    "planar": (_robot(L3 + _j("j1", "a", "b", "planar") + _j("j2", "b", "c")), "joint j1: type planar is not supported"),
    "floating": (_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c", "floating")),
                 "joint j2: a floating joint: screwgen generates a floating-base robot relative to its root link"),
    "zero axis": (_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c").replace('xyz="0 0 1"', 'xyz="0 0 0"')),
                  "joint j2 <axis>: the axis is zero"),
    "nan": (_robot(L3 + _j("j1", "a", "b", extra='<origin xyz="0 nan 0"/>') + _j("j2", "b", "c")),
            "joint j1 <origin> xyz: 'nan' is not a finite number"),
    "inf": (_robot(L3 + _j("j1", "a", "b", extra='<origin rpy="0 0 -inf"/>') + _j("j2", "b", "c")),
            "joint j1 <origin> rpy: '-inf' is not a finite number"),
    "not a number": (_robot(L3 + _j("j1", "a", "b", extra='<origin xyz="0 1,5 0"/>') + _j("j2", "b", "c")),
                     "joint j1 <origin> xyz: '1,5' is not a number"),
    "short vector": (_robot(L3 + _j("j1", "a", "b", extra='<origin xyz="0 1"/>') + _j("j2", "b", "c")),
                     "joint j1 <origin>: xyz needs 3 numbers, got 2"),
    "mimic unknown": (_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c", extra='<mimic joint="ghost"/>')),
                      "joint j2 <mimic>: mimics 'ghost', which is not a joint"),
    "mimic cycle": (_robot(L3 + _j("j1", "a", "b", extra='<mimic joint="j2"/>') + _j("j2", "b", "c", extra='<mimic joint="j1"/>')),
                    "mimic cycle j1 -> j2 -> j1"),
    "mimic of fixed": (_robot(L3 + _j("j1", "a", "b", "fixed") + _j("j2", "b", "c", extra='<mimic joint="j1"/>')),
                       "joint j2 <mimic>: mimics j1, a fixed joint"),
    "bad link names": (_robot('<link name="a b"/><link name="c*/d"/><link name="ok"/>'),
                       "links with names that are not allowed"),
    "bad joint name": (_robot(L3 + _j("j 1", "a", "b") + _j("j2", "b", "c")), "joints with names that are not allowed"),
    "bad robot name": (_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c"), name="r*/x"), "<robot name>: name"),
    "no parent element": (_robot(L3 + '<joint name="j1" type="fixed"><child link="b"/></joint>' + _j("j2", "b", "c")),
                          "joint j1: no <parent link=...>"),
    "unknown frame": (_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c")), "no link or frame named 'x'"),
}
# What urdfdom refuses too (urdf_parser/src/joint.cpp; checked through Pinocchio below)
URDFDOM = {
    "revolute without limit": (_one(limit=""), "joint j1: a revolute joint needs a <limit> (effort and velocity"),
    "prismatic without limit": (_one("prismatic", limit=""), "joint j1: a prismatic joint needs a <limit>"),
    "limit without effort": (_one(limit='<limit velocity="1" lower="-1" upper="1"/>'),
                             "joint j1 <limit>: no effort (urdfdom requires effort and velocity)"),
    "limit without velocity": (_one("prismatic", limit='<limit effort="1"/>'), "joint j1 <limit>: no velocity"),
    "limit of a continuous joint without effort": (_one("continuous", '<limit velocity="1"/>'),
                                                   "joint j1 <limit>: no effort"),
    "limit of a fixed joint without velocity": (_one("fixed", '<limit effort="1"/>'), "joint j1 <limit>: no velocity"),
    "effort not a number": (_one(limit='<limit effort="a lot" velocity="1"/>'),
                            "joint j1 <limit effort>: 'a lot' is not a number"),
    "lower not finite": (_one(limit=f'<limit lower="-inf" {LIMIT}/>'), "joint j1 <limit lower>: '-inf' is not a finite"),
    "upper not a number": (_one(limit=f'<limit upper="1,5" {LIMIT}/>'), "joint j1 <limit upper>: '1,5' is not a number"),
    "mimic of a fixed joint without joint": (_one("fixed", "<mimic/>"), "joint j1: <mimic> has no joint"),
    "digit separators": (_one(extra='<origin xyz="1_0 0 0"/>'), "joint j1 <origin> xyz: '1_0' is not a number"),
    "non-ASCII digits": (_one(extra='<origin xyz="\u0661 0 0"/>'), "joint j1 <origin> xyz: '\u0661' is not a number"),
    "infinity spelled out": (_one(extra='<mimic joint="j2" multiplier="Infinity"/>'),
                             "joint j1 <mimic multiplier>: 'Infinity' is not a finite number"),
    # the document as TinyXML2 gives it to urdfdom: attribute values as written (never white space
    # normalised), numbers separated by spaces only, nothing after a number
    "tab-separated numbers": (_one(extra='<origin xyz="0\t0\t1"/>'),
                              "joint j1 <origin> xyz: '0\\t0\\t1' is not a number: urdfdom separates numbers by spaces"),
    "newline-separated numbers": (_one(extra='<origin xyz="0\n0 1"/>'), "joint j1 <origin> xyz: '0\\n0' is not a number"),
    "no-break space between numbers": (_one(extra='<origin rpy="0\u00a00 1"/>'),
                                       "joint j1 <origin> rpy: '0\\xa00' is not a number: urdfdom separates"),
    "a tab as a character reference": (_one(extra='<origin xyz="0&#9;0 1"/>'), "'0\\t0' is not a number"),
    "a tab after the last number": (_one(extra='<origin xyz="0 0 1\t"/>'),
                                    "joint j1 <origin> xyz: '1\\t' is not a number: nothing may follow it"),
    "a space after a number": (_one(limit='<limit lower="1 " upper="2" effort="1" velocity="1"/>'),
                               "joint j1 <limit lower>: '1 ' is not a number: nothing may follow it, not even"),
    "hexadecimal": (_one(extra='<origin xyz="0x1 0 0"/>'), "joint j1 <origin> xyz: '0x1' is not a number"),
    "an exponent without digits": (_one(extra='<origin xyz="1e 0 0"/>'), "joint j1 <origin> xyz: '1e' is not a number"),
    "version 2.0": (_one().replace('<robot name="r">', '<robot name="r" version="2.0">'),
                    "<robot version='2.0'>: urdfdom reads version 1.0 only"),
    "version without a minor number": (_one().replace('<robot name="r">', '<robot name="r" version="1">'),
                                       "<robot version='1'>: urdfdom reads version 1.0 only"),
    "no robot name": (_one().replace('<robot name="r">', "<robot>"), "no <robot name> (urdfdom requires one"),
    "dynamics without damping or friction": (_one(extra="<dynamics/>"),
                                             "joint j1 <dynamics>: neither damping nor friction"),
    "safety controller without k_velocity": (_one(extra='<safety_controller k_position="1"/>'),
                                             "joint j1 <safety_controller>: no k_velocity"),
    "calibration not a number": (_one(extra='<calibration rising="abc"/>'),
                                 "joint j1 <calibration rising>: 'abc' is not a number"),
}
BAD.update(URDFDOM)
BAD["xacro"] = ('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="l" value="1"/>'
                '<xacro:macro name="arm"><link name="a"/></xacro:macro><xacro:arm/></robot>',
                "bad.urdf: a xacro file (elements in the xacro namespace): expand it to a URDF first, xacro FILE")
# What urdfdom accepts and makes a zero axis of (Pinocchio then turns q into a scaling cos q I)
AXIS_WITHOUT_XYZ = _one(extra="<axis/>").replace('<axis xyz="0 0 1"/>', "", 1)
BAD["axis without xyz"] = (AXIS_WITHOUT_XYZ, "joint j1 <axis>: no xyz (urdfdom reads it as the zero axis")


def test_urdfdom_reads_an_axis_without_xyz_as_zero(capfd):
    """Why screwgen refuses it rather than taking the (1, 0, 0) of a missing <axis>: the other
    tools read a different, degenerate joint."""
    import pinocchio as pin

    model = pin.buildModelFromXML(AXIS_WITHOUT_XYZ)
    np.testing.assert_array_equal(model.joints[1].extract().axis, [0, 0, 0])
    capfd.readouterr()


@pytest.mark.parametrize("case", sorted(URDFDOM))
def test_urdfdom_refuses_them_too(case, capfd):
    """The independent reference for these rules: Pinocchio's URDF reader, which is urdfdom."""
    import pinocchio as pin

    with pytest.raises(ValueError, match="does not contain a valid URDF model"):
        pin.buildModelFromXML(URDFDOM[case][0])
    capfd.readouterr()  # urdfdom's own log lines


@pytest.mark.parametrize("case", ["continuous without limit", "limit without lower and upper",
                                  "limit of a fixed joint", "a leading plus and spaces",
                                  "white space before a vector's number", "a newline before a number", "version 1.0"])
def test_what_urdfdom_accepts_of_limits_and_numbers_is_accepted(case, capfd):
    """Accepted by both readers; lower and upper default to 0 in both (urdfdom's defaults); an
    empty range leaves the sampling range a full turn."""
    import pinocchio as pin

    text = {"continuous without limit": _one("continuous"),
            "limit without lower and upper": _one(),
            "limit of a fixed joint": _one("fixed", f'<limit lower="1" upper="2" {LIMIT}/>'),
            "a leading plus and spaces": _one(limit=f'<limit lower=" +.5e0" upper="2." {LIMIT}/>'),
            "white space before a vector's number": _one(extra='<origin xyz="0 0 \t1" rpy="  0 0 0  "/>'),
            "a newline before a number": _one(limit=f'<limit lower="\n-1" upper="2" {LIMIT}/>'),
            "version 1.0": _one().replace('<robot name="r">', '<robot name="r" version="1.0">'),
            }[case]
    model = pin.buildModelFromXML(text)
    rb = reader.parse(text.encode())
    first = model.joints[1]
    assert rb.coordinates == tuple(model.names[i] for i in range(1, model.njoints) if model.joints[i].nq > 0)
    if case == "limit without lower and upper":
        assert (model.lowerPositionLimit[first.idx_q], model.upperPositionLimit[first.idx_q]) == (0, 0)
        assert rb.sampling_ranges()[0] == (-np.pi, np.pi)
    if case == "a leading plus and spaces":
        assert (model.lowerPositionLimit[first.idx_q], model.upperPositionLimit[first.idx_q]) == (0.5, 2)
        assert rb.sampling_ranges()[0] == (0.5, 2.0)
    if case == "white space before a vector's number":
        np.testing.assert_array_equal(model.jointPlacements[1].translation, [0, 0, 1])
        assert rb.joints[1].origin[2, 3] == 1
    if case == "a newline before a number":
        assert model.lowerPositionLimit[first.idx_q] == rb.limits[0].lower == -1
    capfd.readouterr()


@pytest.mark.parametrize("case", sorted(BAD))
def test_hostile_or_broken_urdf_is_rejected_and_nothing_written(case, tmp_path, capsys):
    text, message = BAD[case]
    src = tmp_path / "bad.urdf"
    src.write_text(text)
    out = tmp_path / "out"
    status = cli.main(["robot", str(src), "--frame", "x" if case == "unknown frame" else "c", "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith("screwgen: error: ") and message in err, err
    assert "Traceback" not in err
    assert not out.exists()


def test_too_large_urdf_is_rejected(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(reader, "MAX_BYTES", 1000)
    src = tmp_path / "big.urdf"
    src.write_text(_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c") + "<!--" + "x" * 2000 + "-->"))
    assert cli.main(["robot", str(src), "--frame", "c", "--out", str(tmp_path / "out")]) == 2
    assert "big.urdf: larger than 1000 bytes" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_entity_bomb_as_a_process_exits_2_without_traceback(tmp_path):
    src = tmp_path / "bomb.urdf"
    src.write_text(BAD["entities"][0])
    exe = Path(sys.executable).with_name("screwgen")
    r = subprocess.run([str(exe), "robot", str(src), "--frame", "a", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "DTD is not allowed" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o").exists()


def test_a_failed_robot_leaves_an_existing_tree_untouched(tmp_path, capsys):
    good = tmp_path / "good.urdf"
    good.write_text(_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c")))
    out = tmp_path / "out"
    assert cli.main(["robot", str(good), "--frame", "c", "--out", str(out), "--no-build"]) == 0
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    bad = tmp_path / "bad.urdf"
    bad.write_text(BAD["mimic cycle"][0])
    assert cli.main(["robot", str(bad), "--frame", "c", "--out", str(out)]) == 2
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


def test_no_frame_names_the_links_at_the_tips(tmp_path, capsys):
    src = tmp_path / "tree.urdf"
    src.write_text(_robot(L3 + '<link name="d"/>' + _j("j1", "a", "b") + _j("j2", "b", "c") + _j("j3", "a", "d")))
    assert cli.main(["robot", str(src), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "robot r: name at least one frame: --frame LINK, any link, as often as needed; the links at the tips " \
           "of the tree are c, d\n" in err, err
    assert not (tmp_path / "out").exists()


def test_robot_help_names_every_kernel_and_constant(capsys, tmp_path):
    """The --help a newcomer reads first lists what the command writes: the kernels robot.kernels
    makes for a frame F, and the constants every module publishes."""
    with pytest.raises(SystemExit) as e:
        cli.main(["robot", "--help"])
    assert e.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    src = tmp_path / "r.urdf"
    src.write_text(_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c")))
    ks, target, _ = robot.load(src, ["c"], cs=True)
    for k in ks:
        name = k.name[:-3] if k.name.endswith("_cs") else k.name
        assert (name if name in ("fk", "cos_sin") else "F_" + name.split("_", 1)[1]) in text, k.name
    assert "K_cs" in text
    for name, _ in target.constants:
        assert name in text, name
    assert "NAME_NQ, NAME_NLINKS" in text and "--frame LINK" in text and "OUT/c/NAME.{h,c}" in text


# ----------------------------------------------------------------------------------------------
# what a new user meets: frame names, the default frame, the floating base
# ----------------------------------------------------------------------------------------------

def test_a_frame_that_is_not_a_link_gets_the_closest_names(tmp_path, capsys):
    src = robot_file("panda_description/urdf/panda.urdf")
    assert cli.main(["robot", str(src), "--frame", "panda_hnd", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "robot panda: no link or frame named 'panda_hnd'; did you mean panda_hand or panda_hand_tcp or " in err, err
    assert cli.main(["robot", str(src), "--frame", "zzz", "--out", str(tmp_path / "out")]) == 2
    assert "no link or frame named 'zzz'; frames are the links: panda_link0, panda_link1" in capsys.readouterr().err


def test_a_tree_with_one_tip_needs_no_frame(tmp_path, monkeypatch):
    src = tmp_path / "chain.urdf"
    src.write_text(_robot(L3 + _j("j1", "a", "b") + _j("j2", "b", "c")))
    out = tmp_path / "out"
    assert cli.main(["robot", str(src), "--out", str(out), "--no-build", "--quiet"]) == 0
    cmd = assert_banner_regenerates(out, tmp_path, tmp_path / "again", monkeypatch)
    assert cmd == "screwgen robot chain.urdf --frame c --name r --out DIR"


def test_frame_names_keep_the_robots_name_once_where_no_link_would_collide():
    def ids(links, frames, name="arm"):
        body = "".join(f'<link name="{ln}"/>' for ln in links)
        body += "".join(_j(f"j{i}", links[0], ln, "continuous") for i, ln in enumerate(links[1:]))
        _, target, _ = robot.from_mechanism(reader.parse(_robot(body, name).encode()), frames)
        return dict(target.constants)["FRAMES"]

    assert ids(["base", "arm_hand", "arm_tool"], ["arm_hand", "arm_tool"]) == {"arm_hand": "hand", "arm_tool": "tool"}
    # another link would give the same identifier: kept whole
    assert ids(["base", "arm_hand", "hand"], ["arm_hand"]) == {"arm_hand": "arm_hand"}
    # what is left is not an identifier, or the name is the robot's name only
    assert ids(["base", "arm_0", "arm_"], ["arm_0", "arm_"]) == {"arm_0": "arm_0", "arm_": "arm_"}
    # another robot's name: nothing to remove
    assert ids(["base", "arm_hand"], ["arm_hand"], name="leg") == {"arm_hand": "arm_hand"}


def test_the_header_says_poses_are_relative_to_the_root_link():
    src = robot_file("solo_description/robots/solo.urdf")  # a quadruped: a floating base
    rb = reader.read(src)
    _, target, _ = robot.from_mechanism(rb, [rb.tips()[0]])
    assert (f"Poses in the frame of the root link, {rb.links[0]} (a floating-base robot's relative to its base: "
            "the base's own pose is not in q)") in "\n".join(target.notes)
