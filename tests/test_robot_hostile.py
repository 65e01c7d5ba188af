"""Hostile and odd descriptions, one test per class: axes of any finite size, angles that are and are
not quarter turns, integer-valued constants beyond 2^24, no movable joints, a default XML namespace,
urdfdom's encodings, PoE numbers that are not finite doubles, and Ctrl-C at any stage."""
from __future__ import annotations

import math
import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from robot_support import backends, generate, robot_file
from test_c_strict import M4, STRICT, run, tool

from screwgen.codegen import cli
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import robot
from screwgen.codegen.robots import poe
from screwgen.codegen.robots import urdf as reader

LIMIT = '<limit effort="1" velocity="1" lower="-2" upper="2"/>'


def _chain(axis="0 0 1", rpy="0 0 0", xyz="0.1 0.2 0.3", extra="", mimic="", name="r", root_attrs=""):
    """a -j1-> b -j2-> c: j1 revolute with the given axis and origin, j2 as j1's mimic when asked."""
    j2 = (f'<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.5 0 0"/>'
          f'<axis xyz="0 1 0"/>{LIMIT}{mimic}</joint>')
    return (f'<robot name="{name}"{root_attrs}><link name="a"/><link name="b"/><link name="c"/>'
            f'<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="{xyz}" rpy="{rpy}"/>'
            f'<axis xyz="{axis}"/>{LIMIT}{extra}</joint>{j2}</robot>')


def _pose(text: str, frame: str = "c") -> sp.Matrix:
    """The frame's pose kernel's expression (on q's symbols) for a URDF given as text."""
    rb = reader.parse(text.encode())
    ks, _, _ = robot.from_mechanism(rb, [frame])
    k = next(k for k in ks if k.name == f"{frame}_pose")
    return k.symbolic().outputs[0][1]


# ----------------------------------------------------------------------------------------------
# axes: normalised by scaling first
# ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("axis, same_as", [
    ("1e300 1e300 0", "1 1 0"),  # |axis|^2 overflows: it was the zero axis, a joint that never moved
    ("8.98846567431158e307 -8.98846567431158e307 8.98846567431158e307", "1 -1 1"),  # 2^1023 each
    ("1e-300 0 1e-300", "1 0 1"),  # |axis|^2 underflows: it was refused as zero
    ("5e-324 0 0", "1 0 0"),  # the smallest double
    ("3e-310 4e-310 0", "0.6 0.8 0"),  # subnormal entries
])
def test_an_axis_of_any_finite_size_is_its_direction(axis, same_as):
    big, plain = reader.parse(_chain(axis).encode()), reader.parse(_chain(same_as).encode())
    u, v = (np.array([float(x) for x in rb.joints[1].axis]) for rb in (big, plain))
    np.testing.assert_allclose(u, v, rtol=3e-16, atol=0)  # the same direction, to rounding
    assert abs(np.linalg.norm(u) - 1) < 4e-16


def test_an_ordinary_axis_gives_the_bits_of_x_over_its_norm():
    """Scaling by a power of two first changes nothing for an axis of ordinary size."""
    rng = np.random.default_rng(3)
    for _ in range(300):
        x = rng.standard_normal(3) * 10.0 ** rng.uniform(-3, 3)
        rb = reader.parse(_chain(" ".join(repr(float(v)) for v in x)).encode())
        n = math.sqrt(sum(float(v) * float(v) for v in x))
        want = [float(v) / n for v in x]
        got = [float(e) for e in rb.joints[1].axis[:3]]
        assert got == [0.0 if abs(w) <= 1e-12 else (round(w) if abs(abs(w) - 1) <= 1e-12 else w) for w in want]


@pytest.mark.parametrize("row, unit, scale", [
    ([0, 0, 1e-200, 0, 0, 0], [0, 0, 1, 0, 0, 0], 1e-200),  # a tiny screw, not the zero one
    ([0, 0, 1e200, 1e200, 0, 0], [0, 0, 1, 1, 0, 0], 1e200),
    ([0, 0, 0, 0, 3e-250, 4e-250], [0, 0, 0, 0, 0.6, 0.8], 5e-250),  # prismatic
])
def test_a_poe_screw_of_any_finite_size_is_its_unit_screw_times_its_length(row, unit, scale):
    rb = poe.from_dict({"name": "s", "frame": "tip", "joints": ["j"], "M": np.eye(4).tolist(), "S": [row]})
    j = rb.joints[1]
    np.testing.assert_allclose([float(x) for x in j.axis], unit, rtol=1e-15)
    assert math.isclose(float(j.scale), scale, rel_tol=1e-15)


def test_a_poe_screw_too_long_for_a_double_is_refused_naming_the_joint():
    with pytest.raises(ValueError, match="joint j: the screw axis's length is not a finite nonzero double"):
        poe.from_dict({"name": "s", "frame": "tip", "joints": ["j"], "M": np.eye(4).tolist(),
                       "S": [[1.7e308, 1.7e308, 1.7e308, 0, 0, 0]]})


# ----------------------------------------------------------------------------------------------
# snapping: quarter turns only
# ----------------------------------------------------------------------------------------------

def _pinocchio_rotation(text: str) -> np.ndarray:
    import pinocchio as pin

    return pin.buildModelFromXML(text).jointPlacements[1].rotation


@pytest.mark.parametrize("yaw, snapped", [
    ("1.57079632679", "taken as 1 pi/2"),  # π/2 to 11 digits, as URDFs write it
    (repr(4 * math.pi + 5e-10), "taken as 8 pi/2"),  # two turns: still a quarter turn
    (repr(10 * math.pi + 5e-10), None),  # k = 20: a large angle, as given
    ("1e10", None),  # within 1e-9 of a multiple of π/2 in double arithmetic, and no quarter turn
    ("-123456.789", None),
])
def test_only_angles_a_urdf_writes_as_quarter_turns_are_snapped(yaw, snapped, capfd):
    text = _chain(rpy=f"0 0 {yaw}")
    rb = reader.parse(text.encode())
    notes = " ".join(rb.notes)
    R = np.array(rb.joints[1].origin[:3, :3], dtype=float)
    if snapped:
        assert f"joint j1: rpy yaw {float(yaw)!r} {snapped}" in notes, notes
        k = int(snapped.split()[2])
        c, s = ((1, 0), (0, 1), (-1, 0), (0, -1))[k % 4]
        np.testing.assert_array_equal(R[:2, :2], [[c, -s], [s, c]])
    else:
        assert "taken as given" in notes and "pi/2" not in notes, notes
        np.testing.assert_allclose(R, _pinocchio_rotation(text), atol=1e-15)  # cos and sin of the double
    capfd.readouterr()


# ----------------------------------------------------------------------------------------------
# constants: floating literals of the kernel's type
# ----------------------------------------------------------------------------------------------

BIG = _chain(xyz="1e20 0 3e9", mimic='<mimic joint="j1" multiplier="1e12" offset="1e20"/>')


def test_integer_valued_constants_beyond_2_24_print_as_floating_literals(tmp_path):
    ks, target, _ = robot.load(_write(tmp_path, BIG), ["c"])
    files = gen.render(ks, target)
    c = files["c/r.c"].decode()
    body = c[c.index("void r_fk("):]
    assert not re.findall(r"(?<![\w.])[0-9]{9,}(?![\w.])", body)  # no integer literal of 9 digits or more
    assert "1.0e+20F" in body and "1.0e+12F" in body and re.search(r"1\.0e\+20[^F]", body)
    py = files["numpy/__init__.py"].decode()
    assert not re.findall(r"(?<![\w.])[0-9]{9,}(?![\w.])", py[py.index("def fk("):])
    (tmp_path / "c").mkdir()
    for rel, data in files.items():
        if rel.startswith("c/"):
            (tmp_path / rel).write_bytes(data)
    for cc, extra in (("gcc", []), ("clang", []), ("arm-none-eabi-gcc", M4)):
        run([tool(cc), *STRICT, *extra, "-O1", "-c", tmp_path / "c" / "r.c", "-o", tmp_path / "r.o"])


def test_large_constants_give_the_same_numbers_in_every_backend(tmp_path):
    g = generate(_write(tmp_path, BIG), ["c"], tmp_path / "out")
    q = np.array([[0.3], [-1e-9], [1.1]])  # j2 follows 1e12 q + 1e20
    ref = None
    for label, f in backends(g, "c_pose").items():
        H = np.asarray(f(q))
        assert np.all(np.isfinite(H)), label
        ref = H if ref is None else ref
        np.testing.assert_allclose(H, ref, rtol=1e-12, atol=1e-12 * 1e20, err_msg=label)
    H32 = g.np.c_pose(q.astype(np.float32))
    assert H32.dtype == np.float32 and np.all(np.isfinite(H32))


def test_a_mimic_chain_whose_multiplier_overflows_is_refused():
    text = _chain(mimic='<mimic joint="j1" multiplier="1e200"/>').replace(
        "</robot>", '<link name="d"/><joint name="j3" type="revolute"><parent link="c"/><child link="d"/>'
                    f'{LIMIT}<mimic joint="j2" multiplier="1e200"/></joint></robot>')
    with pytest.raises(ValueError, match=r"joint j3 <mimic>: its angle through the mimics, inf \* j1 \+ 0.0, is "
                                         "beyond the largest double"):
        reader.parse(text.encode())


# ----------------------------------------------------------------------------------------------
# nothing moves
# ----------------------------------------------------------------------------------------------

def test_a_description_without_movable_joints_is_refused_saying_so(tmp_path, capsys):
    src = _write(tmp_path, '<robot name="r"><link name="a"/><link name="b"/><joint name="f" type="fixed">'
                           '<parent link="a"/><child link="b"/></joint></robot>')
    assert cli.main(["robot", str(src), "--frame", "b", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "robot r: no movable joints (every joint is fixed): each link's pose is a constant" in err, err
    assert not (tmp_path / "out").exists()


# ----------------------------------------------------------------------------------------------
# the document as urdfdom reads it
# ----------------------------------------------------------------------------------------------

def test_a_default_namespace_changes_nothing_as_in_urdfdom(capfd):
    import pinocchio as pin

    plain = _chain()
    spaced = _chain(root_attrs=' xmlns="http://www.ros.org/urdf" xmlns:g="http://gazebosim.org"')
    assert reader.parse(spaced.encode()) == reader.parse(plain.encode())
    assert pin.buildModelFromXML(spaced).nq == pin.buildModelFromXML(plain).nq == 2
    capfd.readouterr()


def test_a_prefixed_element_is_not_a_link_as_in_urdfdom(capfd):
    import pinocchio as pin

    text = _chain(root_attrs=' xmlns:x="http://example.com"').replace('<link name="c"/>', '<x:link name="c"/>')
    with pytest.raises(ValueError, match="joint j2: child link 'c' is not a <link>"):
        reader.parse(text.encode())
    with pytest.raises(ValueError, match="does not contain a valid URDF model"):
        pin.buildModelFromXML(text)
    capfd.readouterr()


ENCODINGS = {
    "UTF-16": (_chain().encode("utf-16"), "UTF-16 or UTF-32 text: urdfdom (ROS, Pinocchio) reads UTF-8 only"),
    "UTF-16 declared": (('<?xml version="1.0" encoding="UTF-16"?>' + _chain()).encode("utf-16-be"),
                        "UTF-16 or UTF-32 text"),
    "UTF-32": (_chain().encode("utf-32"), "UTF-16 or UTF-32 text"),
}


@pytest.mark.parametrize("case", sorted(ENCODINGS))
def test_text_urdfdom_cannot_read_is_refused(case, tmp_path, capfd):
    import pinocchio as pin

    data, message = ENCODINGS[case]
    src = tmp_path / "r.urdf"
    src.write_bytes(data)
    assert cli.main(["robot", str(src), "--frame", "c", "--out", str(tmp_path / "out")]) == 2
    err = capfd.readouterr().err
    assert message in err and "Traceback" not in err, err
    with pytest.raises(ValueError, match="does not contain a valid URDF model"):
        pin.buildModelFromUrdf(str(src))
    capfd.readouterr()


def test_bytes_that_are_not_utf8_are_read_as_urdfdom_reads_them(tmp_path, capfd):
    """TinyXML2 takes every file as UTF-8, whatever its declaration says, without checking it: a
    Latin-1 comment is harmless to both; a Latin-1 name is refused here (not a safe name)."""
    import pinocchio as pin

    src = tmp_path / "r.urdf"
    src.write_bytes(('<?xml version="1.0" encoding="ISO-8859-1"?>' + _chain().replace(
        '<link name="a"/>', '<link name="a"/><!-- caf\u00e9 -->')).encode("latin-1"))
    assert reader.read(src).coordinates == ("j1", "j2")
    assert pin.buildModelFromUrdf(str(src)).nq == 2
    src.write_bytes(_chain().replace('<link name="a"/>', '<link name="a\u00e9"/>').encode("latin-1"))
    with pytest.raises(ValueError, match="links with names that are not allowed"):
        reader.read(src)
    capfd.readouterr()


def test_utf8_with_a_byte_order_mark_is_read_as_urdfdom_reads_it(tmp_path, capfd):
    import pinocchio as pin

    src = tmp_path / "r.urdf"
    src.write_bytes(b"\xef\xbb\xbf" + _chain().encode())
    assert reader.read(src) == reader.parse(_chain().encode(), what="r.urdf")
    assert pin.buildModelFromUrdf(str(src)).nq == 2
    capfd.readouterr()


# ----------------------------------------------------------------------------------------------
# PoE numbers: every error names its entry
# ----------------------------------------------------------------------------------------------

POE = '{"name": "s", "frame": "tip", "joints": ["j1", "j2"], "M": %s, "S": %s}'
EYE = "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"
S2 = "[[0, 0, 1, 0, 0, 0], [0, 1, 0, %s, 0, 0]]"


@pytest.mark.parametrize("text, message", [
    (POE % (EYE, S2 % "1e999"), '"S" (one row (w, v) per joint): entry [1][3]: inf is not a finite number'),
    (POE % (EYE, S2 % ("1" + "0" * 400)), "entry [1][3]: 1" + "0" * 36 + "... is not a finite number (beyond "
                                          "the largest double)"),
    (POE % (EYE, S2 % "NaN"), "entry [1][3]: nan is not a finite number"),
    (POE % (EYE, S2 % "-Infinity"), "entry [1][3]: -inf is not a finite number"),
    (POE % (EYE.replace("[0, 0, 1, 0]", "[0, 0, 1, 1e400]"), S2 % "0"), '"M": entry [2][3]: inf is not a finite'),
    (POE % (EYE, S2 % '"0.1"'), "entry [1][3] must be a number, not '0.1'"),
    (POE % (EYE, S2 % "true"), "entry [1][3] must be a number, not True"),
    ("[" * 100000 + "]" * 100000, "JSON nested too deeply"),
])
def test_a_poe_number_error_names_the_entry(text, message, tmp_path, capsys):
    src = tmp_path / "s.json"
    src.write_text(text)
    assert cli.main(["robot", str(src), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()


# ----------------------------------------------------------------------------------------------
# Ctrl-C
# ----------------------------------------------------------------------------------------------

def _interrupt_when(tmp_path, seen, *args) -> subprocess.CompletedProcess:
    """Run the screwgen program on UR5 and send it SIGINT when a line of stderr or stdout matches ``seen``
    (with -X importtime, Python reports each module as its import ends: a point inside the imports)."""
    exe = Path(sys.executable).with_name("screwgen")
    src = robot_file("ur_description/urdf/ur5_robot.urdf")
    cmd = [sys.executable, "-X", "importtime", str(exe), "robot", str(src), "--frame", "tool0", "--out",
           str(tmp_path / "out"), *args]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines = []
    for line in p.stdout:
        lines.append(line)
        if re.search(seen, line):
            p.send_signal(signal.SIGINT)
            break
    else:
        p.wait()
        pytest.fail(f"never saw {seen!r}: {''.join(lines)[-2000:]}")
    rest = p.stdout.read()
    p.wait()
    output = [ln for ln in "".join(lines).splitlines() + rest.splitlines() if not ln.startswith("import time:")]
    return subprocess.CompletedProcess(cmd, p.returncode, "\n".join(output), "")


@pytest.mark.parametrize("seen", [
    r"\|\s+screwgen\.codegen$",  # its package imported, its command line not yet running
    r"\|\s+sympy\.core\.numbers$",  # inside SymPy's imports, which main() runs
    r"^screwgen: robot ur5: parsed",  # deriving the kernels
])
def test_ctrl_c_at_any_stage_exits_130_with_one_line(seen, tmp_path):
    r = _interrupt_when(tmp_path, seen, "--no-build")
    assert r.returncode == 130, r.stdout
    assert "Traceback" not in r.stdout and r.stdout.splitlines()[-1] == "screwgen: interrupted", r.stdout
    assert not (tmp_path / "out").exists()


def _write(tmp_path: Path, text: str, name: str = "r.urdf") -> Path:
    src = tmp_path / name
    src.write_text(text)
    return src


def test_the_big_chain_is_what_it_says():
    """The chain of the constant tests: j2 follows j1 (1e12 q + 1e20), its origin 1e20 away."""
    rb = reader.parse(BIG.encode())
    assert rb.coordinates == ("j1",) and rb.mimics == ("j2",)
    assert rb.affine() == ([[1.0], [1e12]], [0.0, 1e20], ["j1", "j2"])
