"""URDF → :class:`~screwgen.derivations.mechanism.Mechanism`, checked as urdfdom checks and for what it misses.

Semantics (the URDF specification's):

* ``<origin xyz rpy>`` of a joint is the child joint frame in the parent link's frame, with
  R = Rz(yaw) Ry(pitch) Rx(roll); a missing origin, xyz or rpy is zero.
* ``<axis xyz>`` (default (1, 0, 0)) is in the joint frame, normalised here. revolute and continuous
  joints rotate about it (a continuous joint's coordinate is its angle), prismatic ones slide along it,
  fixed joints are frames merged into the chain. planar and floating joints are not supported: a
  floating-base robot (a legged one) is described without its floating joint, and its kernels are
  relative to its root link.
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
* ``<inertial>`` of a link: ``<mass value>`` and ``<inertia ixx ixy ixz iyy iyz izz>`` required, as
  urdfdom requires them; ``<origin xyz rpy>`` (default identity) places the centre of mass (xyz) and
  gives the axes the tensor is written in (rpy). Kept on the link as read
  (:class:`~screwgen.derivations.mechanism.Inertial`); the kinematics do not use it.
* Joints and links are separate namespaces (a joint may share its link's name).

The document as urdfdom reads it (TinyXML2): UTF-8 text (whatever its declaration says); element names as written, so a default
namespace on ``<robot>`` changes nothing and an element with a prefix (``x:link``) is not a link;
attribute values as written, entities replaced, never whitespace-normalised (Python's XML parser
turns a tab into a space). A number is what urdfdom's ``strToDouble`` reads: optional leading
white space, a C-locale decimal, nothing after it; a vector's numbers are separated by spaces
(a tab, a newline or a no-break space is not a separator). ``<robot name>`` is required and a
``version``, if given, is 1.0. The joint elements urdfdom parses and screwgen does not use are
checked by its rules too (``<dynamics>`` needs damping or friction, ``<safety_controller>``
k_velocity, numbers everywhere). Not checked: ``<visual>``, ``<collision>``, ``<material>`` and
the tags urdfdom ignores (``<transmission>``, ``<gazebo>``), which screwgen does not read.

Rejected, naming the element: a document over :data:`MAX_BYTES`, UTF-16 or UTF-32, a DTD, entities or external references (defusedxml), malformed XML, an unexpanded xacro
file, a root element other than ``<robot>``, a version other than 1.0, missing names, parent or
child links, duplicate names, unknown links, two parents, several roots or none (a cycle), unknown
or unsupported joint types, zero axes or an ``<axis>`` without xyz, a revolute or prismatic joint
without ``<limit>``, a ``<limit>`` without effort or velocity, a negative effort or velocity
(Pinocchio refuses them too) or lower above upper, a ``<mimic>`` without joint, an ``<inertial>``
without ``<mass value>`` or one of the six inertia moments, non-finite or malformed numbers, a
mimic of an unknown or fixed joint, mimic cycles, names outside the safe characters of
:mod:`.common`.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import defusedxml
import defusedxml.ElementTree as DET
from xml.etree.ElementTree import ParseError

from screwgen.derivations.mechanism import Inertial, Limits, Mechanism

from .common import JointSpec, RobotError, assemble, check_names, read_bounded, robot_name, rpy_matrix, show

#: Largest URDF accepted (a humanoid's is about 100 kB).
MAX_BYTES = 8 * 2**20
MOVABLE = ("revolute", "continuous", "prismatic")
UNSUPPORTED = ("planar", "floating")
#: How ElementTree spells an element in the xacro namespace (xmlns:xacro="http://www.ros.org/wiki/xacro").
XACRO = "{http://www.ros.org/wiki/xacro}"


def read(path: str | Path, name: str | None = None) -> Mechanism:
    path = Path(path)
    return parse(read_bounded(path, MAX_BYTES), name, what=path.name)


# ----------------------------------------------------------------------------------------------
# the document as urdfdom (TinyXML2) sees it
# ----------------------------------------------------------------------------------------------

def _text(data: bytes, what: str) -> str:
    """The document as text, read as TinyXML2 reads every file: UTF-8 whatever its declaration says,
    without checking it (a byte that is not UTF-8 can only be harmless: in a comment, or in a name,
    which is then refused); UTF-16 and UTF-32, which it cannot read, refused."""
    if data[:2] in (b"\xff\xfe", b"\xfe\xff") or b"\x00" in data:
        raise RobotError(f"{what}: UTF-16 or UTF-32 text: urdfdom (ROS, Pinocchio) reads UTF-8 only; "
                         "save the file as UTF-8")
    text = data.decode("utf-8", errors="replace")
    return text[1:] if text.startswith("\ufeff") else text


# What is not an element's start tag: comments, CDATA sections, processing instructions (a DTD is
# refused before this runs); attribute values cannot hold "<".
_NOT_TAGS = re.compile(r"<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>", re.S)
_START_TAG = re.compile(r"<([^\s/>!?][^\s/>]*)((?:[^>\"']|\"[^\"]*\"|'[^']*')*)>")
_ATTRIBUTE = re.compile(r"([^\s=/]+)\s*=\s*(?:\"([^\"]*)\"|'([^']*)')")
_ENTITY = re.compile(r"&(lt|gt|amp|quot|apos|#[0-9]+|#x[0-9A-Fa-f]+);")
_ENTITIES = {"lt": "<", "gt": ">", "amp": "&", "quot": '"', "apos": "'"}


def _value(raw: str) -> str:
    """An attribute value as TinyXML2 gives it: line ends made \\n, entities replaced, white space kept."""
    raw = raw.replace("\r\n", "\n").replace("\r", "\n")

    def entity(m):
        e = m.group(1)
        if e[0] != "#":
            return _ENTITIES[e]
        return chr(int(e[2:], 16) if e[1] == "x" else int(e[1:]))
    return _ENTITY.sub(entity, raw)


def _document(data: bytes, what: str):
    """The root element, with every element's name as written (``x:link``, not its namespace URI)
    and its attributes as TinyXML2 reads them; refused if it is not well-formed XML, has a DTD, or
    is a xacro file."""
    text = _text(data, what)
    try:
        root = DET.fromstring(text, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except defusedxml.DTDForbidden:
        raise RobotError(f"{what}: a DTD is not allowed in a URDF") from None
    except defusedxml.EntitiesForbidden:
        raise RobotError(f"{what}: entity declarations are not allowed in a URDF") from None
    except defusedxml.ExternalReferenceForbidden:
        raise RobotError(f"{what}: external references are not allowed in a URDF") from None
    except ParseError as e:
        raise RobotError(f"{what}: not well-formed XML ({e})") from None
    elements = list(root.iter())
    if any(str(el.tag).startswith(XACRO) for el in elements):  # before its links go missing in macros
        raise RobotError(f"{what}: a xacro file (elements in the xacro namespace): expand it to a URDF first, "
                         "xacro FILE > robot.urdf (ROS's xacro, also on PyPI)")
    raw = [(m.group(1), {a.group(1): _value(a.group(2) if a.group(2) is not None else a.group(3))
                         for a in _ATTRIBUTE.finditer(m.group(2))})
           for m in _START_TAG.finditer(_NOT_TAGS.sub("", text))]
    local = [str(el.tag).rsplit("}", 1)[-1] for el in elements]
    if len(raw) != len(elements) or any(n.rsplit(":", 1)[-1] != ln for (n, _), ln in zip(raw, local)):
        raise RobotError(f"{what}: could not read the document's elements as urdfdom does")
    for el, (tag, attrs) in zip(elements, raw):
        el.tag = tag
        el.attrib.clear()
        el.attrib.update(attrs)
    return root


# ----------------------------------------------------------------------------------------------
# numbers, as urdfdom's strToDouble and Vector3::init read them
# ----------------------------------------------------------------------------------------------

_LEADING = " \t\n\v\f\r"  # what a C++ stream skips before a number (the classic locale's isspace)
_DOUBLE = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)


def _double(text: str, what: str) -> float:
    """strToDouble: leading white space, a C-locale decimal, nothing after it; finite."""
    body = text.lstrip(_LEADING)
    if not _DOUBLE.fullmatch(body):
        try:
            loose = float(body)  # what Python takes and urdfdom does not: nan, inf, 1_0, other digits
        except ValueError:
            loose = None
        if loose is not None and not math.isfinite(loose):
            raise RobotError(f"{what}: {show(text)} is not a finite number")
        if body and body.rstrip() != body and _DOUBLE.fullmatch(body.rstrip()):
            raise RobotError(f"{what}: {show(text)} is not a number: nothing may follow it, not even white "
                             "space (urdfdom)")
        if any(c.isspace() for c in body.strip()):
            raise RobotError(f"{what}: {show(text)} is not a number: urdfdom separates numbers by spaces "
                             "only (a tab, a newline or a no-break space is not a separator)")
        raise RobotError(f"{what}: {show(text)} is not a number (write a decimal such as -1.5e-3)")
    x = float(body)
    if not math.isfinite(x):
        raise RobotError(f"{what}: {show(text)} is not a finite number (beyond the largest double)")
    return x


def _numbers(el, attr: str, n: int, default: list[float], what: str) -> list[float]:
    """A vector attribute: numbers separated by spaces (empty pieces skipped), exactly n of them."""
    text = el.get(attr) if el is not None else None
    if text is None:
        return list(default)
    parts = [p for p in text.split(" ") if p != ""]
    values = [_double(p, f"{what} {attr}") for p in parts]
    if len(values) != n:
        raise RobotError(f"{what}: {attr} needs {n} numbers, got {len(values)}")
    return values


def _scalar(el, attr: str, what: str, default: float | None = None) -> float | None:
    text = el.get(attr)
    return default if text is None else _double(text, f"{what} {attr}>")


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
    effort, velocity = (_scalar(lim, a, f"{w} <limit") for a in ("effort", "velocity"))
    lower, upper = (_scalar(lim, a, f"{w} <limit", 0.0) for a in ("lower", "upper"))
    if jtype == "fixed":
        return None
    if jtype == "continuous":
        return Limits(velocity=velocity, effort=effort)
    return Limits(lower, upper, velocity, effort)


def _checked_only(el, w: str) -> None:
    """The joint elements urdfdom parses and screwgen does not use, by urdfdom's rules."""
    d = el.find("dynamics")
    if d is not None:
        if d.get("damping") is None and d.get("friction") is None:
            raise RobotError(f"{w} <dynamics>: neither damping nor friction (urdfdom requires one)")
        for attr in ("damping", "friction"):
            _scalar(d, attr, f"{w} <dynamics")
    s = el.find("safety_controller")
    if s is not None:
        if s.get("k_velocity") is None:
            raise RobotError(f"{w} <safety_controller>: no k_velocity (urdfdom requires it)")
        for attr in ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"):
            _scalar(s, attr, f"{w} <safety_controller")
    c = el.find("calibration")
    if c is not None:
        for attr in ("rising", "falling"):
            _scalar(c, attr, f"{w} <calibration")


def _inertial(el, what: str) -> Inertial | None:
    """A link's <inertial> by urdfdom's rules (urdf_parser/src/link.cpp): <mass value> and
    <inertia> with all six moments required, <origin> optional (the identity)."""
    i = el.find("inertial")
    if i is None:
        return None
    w = f"{what} <inertial>"
    o = i.find("origin")
    xyz = _numbers(o, "xyz", 3, [0.0, 0.0, 0.0], f"{w} <origin>")
    rpy = _numbers(o, "rpy", 3, [0.0, 0.0, 0.0], f"{w} <origin>")
    m = i.find("mass")
    if m is None or m.get("value") is None:
        raise RobotError(f"{w}: no <mass value=...> (urdfdom requires it)")
    mass = _scalar(m, "value", f"{w} <mass")
    t = i.find("inertia")
    if t is None:
        raise RobotError(f"{w}: no <inertia> (urdfdom requires ixx ixy ixz iyy iyz izz)")
    moments = {}
    for attr in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
        if t.get(attr) is None:
            raise RobotError(f"{w} <inertia>: no {attr} (urdfdom requires ixx ixy ixz iyy iyz izz)")
        moments[attr] = _scalar(t, attr, f"{w} <inertia")
    I = ((moments["ixx"], moments["ixy"], moments["ixz"]), (moments["ixy"], moments["iyy"], moments["iyz"]),
         (moments["ixz"], moments["iyz"], moments["izz"]))
    R, _ = rpy_matrix(tuple(rpy))
    return Inertial(mass, tuple(xyz), I, tuple(tuple(r) for r in R))


def _version(text: str | None, what: str) -> None:
    """urdfdom's URDFVersion: absent, or "major.minor" (strtol each) equal to 1.0."""
    if text is None:
        return
    parts = text.split(".")
    if len(parts) != 2 or not all(re.fullmatch(r"[ \t\n\v\f\r]*[+-]?[0-9]+", p, re.ASCII) for p in parts) \
            or (int(parts[0]), int(parts[1])) != (1, 0):
        raise RobotError(f"{what}: <robot version={show(text)}>: urdfdom reads version 1.0 only")


def parse(data: bytes, name: str | None = None, what: str = "URDF") -> Mechanism:
    if len(data) > MAX_BYTES:
        raise RobotError(f"{what}: larger than {MAX_BYTES} bytes")
    root = _document(data, what)
    if root.tag != "robot":
        raise RobotError(f"{what}: the root element is <{_tag(root.tag)}>, not <robot>")
    _version(root.get("version"), what)
    if root.get("name") is None:
        raise RobotError(f"{what}: no <robot name> (urdfdom requires one; --name sets the C prefix)")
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
    inertials = {el.get("name"): _inertial(el, f"{what}: link {el.get('name')}") for el in root.findall("link")}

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
        if jtype == "floating":
            raise RobotError(f"{w}: a floating joint: screwgen generates a floating-base robot relative to its "
                             "root link, so describe it without the floating joint (the link it hangs from "
                             "removed, its child the root) and compose the base's pose with the kernels' outputs")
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
            mimic = (target, _scalar(m, "multiplier", f"{w} <mimic", 1.0), _scalar(m, "offset", f"{w} <mimic", 0.0))
            if jtype == "fixed":  # a fixed joint has no angle to follow another's
                mimic = None
        limit = _limit(el.find("limit"), jtype, w)
        _checked_only(el, w)
        joints.append(JointSpec(jn, jtype, ends["parent"], ends["child"], tuple(xyz), tuple(rpy),
                                axis=None if axis is None else tuple(axis), mimic=mimic, limit=limit))
    return assemble(rname, links, joints, what, f"the URDF of robot {rname}", inertials=inertials)


def _tag(tag) -> str:
    t = str(tag)
    return t if len(t) <= 30 and t.replace("_", "").isalnum() else "(unnamed)"


def _show_type(t) -> str:
    if t is None:
        return "(none given)"
    return repr(t) if len(t) <= 30 and t.replace("_", "").isalnum() else "(not a name)"
