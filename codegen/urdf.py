"""URDF → :class:`~screwgen.codegen.robot.Robot`, checked as urdfdom checks and for what it misses.

Semantics (the URDF specification's):

* ``<origin xyz rpy>`` of a joint is the child joint frame in the parent link's frame, with
  R = Rz(yaw) Ry(pitch) Rx(roll); a missing origin, xyz or rpy is zero.
* ``<axis xyz>`` (default (1, 0, 0)) is in the joint frame, normalised here. revolute and continuous
  joints rotate about it (a continuous joint's coordinate is its angle), prismatic ones slide along it,
  fixed joints are frames merged into the chain. planar and floating joints are not supported.
* ``<mimic joint multiplier offset>``: θ = multiplier θ_joint + offset (defaults 1, 0), resolved
  through chains of mimics to an independent coordinate, so q_all = A q + b; on a fixed joint it
  is checked and does not apply.
* ``<limit lower upper effort velocity>``: required on revolute and prismatic joints, effort and
  velocity required wherever a ``<limit>`` is, lower and upper 0 when missing: urdfdom's rules
  (``urdf_parser/src/joint.cpp``), so that a URDF screwgen accepts is one that ROS and Pinocchio
  load too. The limits do not enter the kinematics (q is not clamped); lower and upper set the
  range that tests sample (a full turn, or 1 m, when empty).
* Joints and links are separate namespaces (a joint may share its link's name).

Rejected, naming the element: a document over :data:`MAX_BYTES`, a DTD, entities or external
references (defusedxml), malformed XML, an unexpanded xacro file, a root element other than
``<robot>``, missing names, parent or child links, duplicate names, unknown links, two parents,
several roots or none (a cycle), unknown or unsupported joint types, zero axes or an ``<axis>``
without xyz, a revolute or prismatic joint without ``<limit>``, a ``<limit>`` without effort or
velocity, a ``<mimic>`` without joint, non-finite or malformed numbers, a mimic of an unknown or
fixed joint, mimic cycles, names outside the safe characters of :mod:`.robot`.
"""
from __future__ import annotations

import math
from pathlib import Path

import defusedxml
import defusedxml.ElementTree as DET
from xml.etree.ElementTree import ParseError

import sympy as sp

from .robot import (Joint, Robot, RobotError, check_names, exact_pose, finite, read_bounded, robot_name, rpy_matrix,
                    unit_axis)

#: Largest URDF accepted (a humanoid's is about 100 kB).
MAX_BYTES = 8 * 2**20
MOVABLE = ("revolute", "continuous", "prismatic")
UNSUPPORTED = ("planar", "floating")
#: How ElementTree spells an element in the xacro namespace (xmlns:xacro="http://www.ros.org/wiki/xacro").
XACRO = "{http://www.ros.org/wiki/xacro}"


def read(path: str | Path, name: str | None = None) -> Robot:
    path = Path(path)
    return parse(read_bounded(path, MAX_BYTES), name, what=path.name)


def _numbers(el, attr: str, n: int, default: list[float], what: str) -> list[float]:
    text = el.get(attr) if el is not None else None
    if text is None:
        return list(default)
    parts = text.split()
    if len(parts) != n:
        raise RobotError(f"{what}: {attr} needs {n} numbers, got {len(parts)}")
    return [finite(p, f"{what} {attr}") for p in parts]


def _limit(lim, jtype: str, w: str) -> tuple[float, float] | None:
    """(lower, upper) of a revolute or prismatic joint, by urdfdom's rules (urdf_parser/src/joint.cpp):
    those two types need a <limit>; a <limit>, on any joint, needs effort and velocity (numbers,
    unused here); lower and upper default to 0. On other joints a <limit> is checked and unused."""
    if lim is None:
        if jtype in ("revolute", "prismatic"):
            raise RobotError(f"{w}: a {jtype} joint needs a <limit> (effort and velocity; lower and upper, "
                             "default 0), as urdfdom, and so ROS and Pinocchio, require")
        return None
    for attr in ("effort", "velocity"):
        if lim.get(attr) is None:
            raise RobotError(f"{w} <limit>: no {attr} (urdfdom requires effort and velocity)")
        finite(lim.get(attr), f"{w} <limit {attr}>")
    bounds = (finite(lim.get("lower", "0"), f"{w} <limit lower>"), finite(lim.get("upper", "0"), f"{w} <limit upper>"))
    return bounds if jtype in ("revolute", "prismatic") else None


def parse(data: bytes, name: str | None = None, what: str = "URDF") -> Robot:
    if len(data) > MAX_BYTES:
        raise RobotError(f"{what}: larger than {MAX_BYTES} bytes")
    try:
        root = DET.fromstring(data, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except defusedxml.DTDForbidden:
        raise RobotError(f"{what}: a DTD is not allowed in a URDF") from None
    except defusedxml.EntitiesForbidden:
        raise RobotError(f"{what}: entity declarations are not allowed in a URDF") from None
    except defusedxml.ExternalReferenceForbidden:
        raise RobotError(f"{what}: external references are not allowed in a URDF") from None
    except ParseError as e:
        raise RobotError(f"{what}: not well-formed XML ({e})") from None
    if any(str(el.tag).startswith(XACRO) for el in root.iter()):  # before its links go missing in macros
        raise RobotError(f"{what}: a xacro file (elements in the xacro namespace): expand it to a URDF first, "
                         "xacro FILE > robot.urdf (ROS's xacro, also on PyPI)")
    if root.tag != "robot":
        raise RobotError(f"{what}: the root element is <{_tag(root.tag)}>, not <robot>")
    rname = robot_name(name if name is not None else root.get("name"), f"{what}: <robot name>")

    links = []
    for el in root.findall("link"):
        n = el.get("name")
        if n is None:
            raise RobotError(f"{what}: a <link> has no name")
        links.append(n)
    check_names(links, f"{what}: links")
    dup = sorted({n for n in links if links.count(n) > 1})
    if dup:
        raise RobotError(f"{what}: duplicate link name(s) {', '.join(dup)}")
    if not links:
        raise RobotError(f"{what}: no <link>")

    joints = {}
    order = []
    jnames = [el.get("name") for el in root.findall("joint")]
    if any(n is None for n in jnames):
        raise RobotError(f"{what}: a <joint> has no name")
    check_names(jnames, f"{what}: joints")
    dup = sorted({n for n in jnames if jnames.count(n) > 1})
    if dup:
        raise RobotError(f"{what}: duplicate joint name(s) {', '.join(dup)}")
    parent_of: dict[str, str] = {}
    for el in root.findall("joint"):
        jn = el.get("name")
        w = f"{what}: joint {jn}"
        jtype = el.get("type")
        if jtype in UNSUPPORTED:
            raise RobotError(f"{w}: type {jtype} is not supported (revolute, continuous, prismatic, fixed are)")
        if jtype not in MOVABLE + ("fixed",):
            raise RobotError(f"{w}: unknown joint type {_show_type(jtype)}")
        ends = {}
        for end in ("parent", "child"):
            e = el.find(end)
            if e is None or e.get("link") is None:
                raise RobotError(f"{w}: no <{end} link=...>")
            ln = e.get("link")
            if ln not in links:
                raise RobotError(f"{w}: {end} link {_show(ln)} is not a <link> of the robot")
            ends[end] = ln
        if ends["child"] in parent_of:
            raise RobotError(f"{w}: link {ends['child']} has two parents (joints {parent_of[ends['child']]} and {jn})")
        parent_of[ends["child"]] = jn
        o = el.find("origin")
        xyz = _numbers(o, "xyz", 3, [0.0, 0.0, 0.0], f"{w} <origin>")
        rpy = _numbers(o, "rpy", 3, [0.0, 0.0, 0.0], f"{w} <origin>")
        axis = None
        if jtype != "fixed":
            ax = el.find("axis")
            if ax is not None and ax.get("xyz") is None:  # urdfdom: an <axis> without xyz is zero
                raise RobotError(f"{w} <axis>: no xyz (urdfdom reads it as the zero axis; a missing "
                                 "<axis> is (1, 0, 0))")
            axis = _numbers(ax, "xyz", 3, [1.0, 0.0, 0.0], f"{w} <axis>")
        # <mimic> and <limit> are checked on every joint, as urdfdom does, and apply where they can
        mimic = None
        m = el.find("mimic")
        if m is not None:
            target = m.get("joint")
            if target is None:
                raise RobotError(f"{w}: <mimic> has no joint")
            mimic = (target, finite(m.get("multiplier", "1"), f"{w} <mimic multiplier>"),
                     finite(m.get("offset", "0"), f"{w} <mimic offset>"))
            if jtype == "fixed":  # a fixed joint has no angle to follow another's
                mimic = None
        limit = _limit(el.find("limit"), jtype, w)
        joints[jn] = dict(type=jtype, parent=ends["parent"], child=ends["child"], xyz=xyz, rpy=rpy,
                          axis=axis, mimic=mimic, limit=limit)
        order.append(jn)

    roots = [ln for ln in links if ln not in parent_of]
    if len(roots) > 1:
        raise RobotError(f"{what}: several root links ({', '.join(roots[:10])}): every link but one needs a parent joint")
    if not roots:
        raise RobotError(f"{what}: no root link: the joints form a cycle")
    # tree order: depth first from the root, children in document order
    children: dict[str, list[str]] = {ln: [] for ln in links}
    for jn in order:
        children[joints[jn]["parent"]].append(jn)
    tree: list[str] = []  # links
    via: list[str | None] = []
    stack = [(roots[0], None)]
    while stack:
        ln, jn = stack.pop()
        tree.append(ln)
        via.append(jn)
        stack.extend((joints[c]["child"], c) for c in reversed(children[ln]))
    if len(tree) != len(links):
        lost = [ln for ln in links if ln not in tree]
        raise RobotError(f"{what}: links {', '.join(lost[:10])} are in a cycle, not reachable from the root {roots[0]}")

    # independent coordinates and mimics
    def resolve(jn: str, seen: tuple[str, ...]) -> tuple[str, float, float]:
        mim = joints[jn]["mimic"]
        if mim is None:
            return jn, 1.0, 0.0
        target, a, b = mim
        w = f"{what}: joint {jn} <mimic>"
        if target not in joints:
            raise RobotError(f"{w}: mimics {_show(target)}, which is not a joint of the robot")
        if joints[target]["type"] == "fixed":
            raise RobotError(f"{w}: mimics {target}, a fixed joint")
        if target in seen:
            raise RobotError(f"{w}: mimic cycle {' -> '.join(seen + (target,))}")
        base, a2, b2 = resolve(target, seen + (target,))
        return base, a * a2, a * b2 + b

    movable_in_tree = [jn for jn in via if jn is not None and joints[jn]["type"] != "fixed"]
    coords = [jn for jn in movable_in_tree if joints[jn]["mimic"] is None]
    mimics = [jn for jn in movable_in_tree if joints[jn]["mimic"] is not None]
    index = {jn: i for i, jn in enumerate(coords)}
    limits = []
    for jn in coords:
        # the sampling range of tests: the limits where given and not empty, else one turn (or 1 m)
        lim = joints[jn]["limit"]
        if lim is None or lim[1] <= lim[0]:
            lim = (-1.0, 1.0) if joints[jn]["type"] == "prismatic" else (-math.pi, math.pi)
        limits.append(lim)

    notes: list[str] = []
    out_joints: list[Joint | None] = [None]
    pos = {ln: i for i, ln in enumerate(tree)}
    for ln, jn in zip(tree[1:], via[1:]):
        j = joints[jn]
        w = f"joint {jn}"
        R, rn = rpy_matrix(j["rpy"])
        notes.extend(f"{w}: rpy {t}" for t in rn)
        H, hn = exact_pose(R, j["xyz"], w)
        notes.extend(hn)
        axis = coord = None
        scale, offset = sp.Integer(1), sp.Integer(0)
        if j["type"] != "fixed":
            u, an = unit_axis(j["axis"], f"{what}: {w} <axis>")
            notes.extend(n.replace(f"{what}: ", "") for n in an)
            zero = sp.zeros(3, 1)
            axis = sp.Matrix.vstack(zero, u) if j["type"] == "prismatic" else sp.Matrix.vstack(u, zero)
            base, a, b = resolve(jn, (jn,))
            coord = index[base]
            scale, offset = _exact(a), _exact(b)
        out_joints.append(Joint(jn, pos[j["parent"]], pos[ln], H, axis, coord, scale, offset))
    return Robot(rname, tuple(tree), tuple(out_joints), tuple(coords), tuple(limits),
                 tuple(range(len(tree))), tuple(notes), f"the URDF of robot {rname}", tuple(mimics))


def _exact(x: float) -> sp.Expr:
    return sp.Integer(int(x)) if x == int(x) else sp.Float(x, 17)


def _tag(tag) -> str:
    t = str(tag)
    return t if len(t) <= 30 and t.replace("_", "").isalnum() else "(unnamed)"


def _show_type(t) -> str:
    if t is None:
        return "(none given)"
    return repr(t) if len(t) <= 30 and t.replace("_", "").isalnum() else "(not a name)"


def _show(v) -> str:
    from .robot import _show as show
    return show(v)
