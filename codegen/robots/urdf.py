"""URDF → :class:`~screwgen.derivations.mechanism.Mechanism`, checked as urdfdom checks and for what it misses.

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
  load too. A continuous joint has no position limits (±inf) and, without a ``<limit>``, no velocity
  or effort limit (inf), as in Pinocchio. The limits do not enter the kinematics (q is not
  clamped); they are published per coordinate, and lower and upper set the range that tests
  sample (a full turn, or 1 m, when empty).
* Joints and links are separate namespaces (a joint may share its link's name).

Rejected, naming the element: a document over :data:`MAX_BYTES`, a DTD, entities or external
references (defusedxml), malformed XML, an unexpanded xacro file, a root element other than
``<robot>``, missing names, parent or child links, duplicate names, unknown links, two parents,
several roots or none (a cycle), unknown or unsupported joint types, zero axes or an ``<axis>``
without xyz, a revolute or prismatic joint without ``<limit>``, a ``<limit>`` without effort or
velocity, a negative effort or velocity (Pinocchio refuses them too) or lower above upper, a ``<mimic>`` without joint, non-finite or malformed numbers, a mimic of an unknown or
fixed joint, mimic cycles, names outside the safe characters of :mod:`.common`.
"""
from __future__ import annotations

from pathlib import Path

import defusedxml
import defusedxml.ElementTree as DET
from xml.etree.ElementTree import ParseError

from screwgen.derivations.mechanism import Limits, Mechanism

from .common import JointSpec, RobotError, assemble, check_names, finite, read_bounded, robot_name, show

#: Largest URDF accepted (a humanoid's is about 100 kB).
MAX_BYTES = 8 * 2**20
MOVABLE = ("revolute", "continuous", "prismatic")
UNSUPPORTED = ("planar", "floating")
#: How ElementTree spells an element in the xacro namespace (xmlns:xacro="http://www.ros.org/wiki/xacro").
XACRO = "{http://www.ros.org/wiki/xacro}"


def read(path: str | Path, name: str | None = None) -> Mechanism:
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


def _limit(lim, jtype: str, w: str) -> Limits | None:
    """The joint's limits by urdfdom's rules (urdf_parser/src/joint.cpp): a revolute or prismatic
    joint needs a <limit>; a <limit>, on any joint, needs effort and velocity; lower and upper
    default to 0 and do not apply to a continuous joint (±inf). A fixed joint's <limit> is checked
    and unused; a continuous joint without one has no limits (inf), as in Pinocchio."""
    if lim is None:
        if jtype in ("revolute", "prismatic"):
            raise RobotError(f"{w}: a {jtype} joint needs a <limit> (effort and velocity; lower and upper, "
                             "default 0), as urdfdom, and so ROS and Pinocchio, require")
        return None if jtype == "fixed" else Limits()
    for attr in ("effort", "velocity"):
        if lim.get(attr) is None:
            raise RobotError(f"{w} <limit>: no {attr} (urdfdom requires effort and velocity)")
    effort, velocity = (finite(lim.get(a), f"{w} <limit {a}>") for a in ("effort", "velocity"))
    lower, upper = (finite(lim.get(a, "0"), f"{w} <limit {a}>") for a in ("lower", "upper"))
    if jtype == "fixed":
        return None
    if jtype == "continuous":
        return Limits(velocity=velocity, effort=effort)
    return Limits(lower, upper, velocity, effort)


def parse(data: bytes, name: str | None = None, what: str = "URDF") -> Mechanism:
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

    jnames = [el.get("name") for el in root.findall("joint")]
    if any(n is None for n in jnames):
        raise RobotError(f"{what}: a <joint> has no name")
    check_names(jnames, f"{what}: joints")
    dup = sorted({n for n in jnames if jnames.count(n) > 1})
    if dup:
        raise RobotError(f"{what}: duplicate joint name(s) {', '.join(dup)}")
    joints = []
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
            ends[end] = e.get("link")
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
        joints.append(JointSpec(jn, jtype, ends["parent"], ends["child"], tuple(xyz), tuple(rpy),
                                axis=None if axis is None else tuple(axis), mimic=mimic, limit=limit))
    return assemble(rname, links, joints, what, f"the URDF of robot {rname}")


def _tag(tag) -> str:
    t = str(tag)
    return t if len(t) <= 30 and t.replace("_", "").isalnum() else "(unnamed)"


def _show_type(t) -> str:
    if t is None:
        return "(none given)"
    return repr(t) if len(t) <= 30 and t.replace("_", "").isalnum() else "(not a name)"
