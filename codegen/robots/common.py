"""The format-independent half of every description reader: numbers, names, and the assembly of
joints into a :class:`~screwgen.derivations.mechanism.Mechanism` (tree order, mimics into
coordinates, limits, exact constants). A reader (:mod:`.urdf`, :mod:`.poe`; MJCF or SDF later)
checks its own format's rules and hands :func:`assemble` one :class:`JointSpec` per joint.

Names. Joint, link and frame names are written into generated comments and string constants only
if they use the characters ``A-Z a-z 0-9 _ . - / :`` (at most 100); any other name is rejected,
listing it. A frame's identifier (the F in kernel names) is its name with every character outside
``[A-Za-z0-9_]`` replaced by ``_``, without a leading ``ROBOT_`` (the robot's name, which the C names
carry already) where no other link would give the same identifier, prefixed with ``f_`` if it does
not start with a letter or is reserved, and suffixed ``_2``, ``_3``, … if two frames would share one.

Numbers. A number in a description's text is a C-locale decimal; constants within
:data:`SNAP_CONSTANT` of 0 or ±1 and rpy angles within :data:`SNAP_ANGLE` of a multiple of π/2 are
taken as exact (the notes say which).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from screwgen.derivations import chain
from screwgen.derivations.mechanism import Inertial, Joint, Limits, Mechanism, MechanismError

from ..backends import check_identifier

#: The error every reader raises: a description that cannot become code, the element named.
RobotError = MechanismError

MAX_NAME = 100
SAFE_NAME = re.compile(r"^[A-Za-z0-9_.\-/:]{1,%d}$" % MAX_NAME)
#: Numbers this close to 0 or ±1 are taken as exact (URDFs write cos(π/2) as 4.9e-12).
SNAP_CONSTANT = 1e-12
#: rpy angles this close to a multiple k π/2 of a quarter turn, |k| <= QUARTER_TURNS, are taken as exact.
SNAP_ANGLE = 1e-9
#: Two full turns: the quarter turns a URDF writes (±π/2, π, 3π/2, 2π, ...); a larger angle is as given.
QUARTER_TURNS = 8
#: Integers up to this are exact in float and double and fit any C int: exact constants. A
#: larger integer-valued number (1e12) is a floating constant, printed as a floating literal.
EXACT_INTEGER = 2**24
#: The joint types :func:`assemble` knows: a screw joint (PoE) has a 6-vector axis (ω, v) of any pitch.
MOVABLE = ("revolute", "continuous", "prismatic", "screw")


# ----------------------------------------------------------------------------------------------
# numbers: checked, snapped, exact
# ----------------------------------------------------------------------------------------------

#: A number as text: a C-locale decimal, as urdfdom's strToDouble reads it (Python's float() also
#: takes "1_000", non-ASCII digits, "infinity" and "nan", which urdfdom, ROS and Pinocchio refuse).
_DECIMAL = re.compile(r"\s*[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\s*")


def finite(value: str | float, what: str) -> float:
    """A finite float from text (a decimal, :data:`_DECIMAL`) or a number, or a RobotError naming ``what``."""
    try:
        x = float(value)
    except OverflowError:  # an integer beyond the largest double
        raise RobotError(f"{what}: {show(value)} is not a finite number (beyond the largest double)") from None
    except (TypeError, ValueError):
        raise RobotError(f"{what}: {show(value)} is not a number") from None
    if not math.isfinite(x):
        raise RobotError(f"{what}: {show(value)} is not a finite number")
    if isinstance(value, str) and not _DECIMAL.fullmatch(value):
        raise RobotError(f"{what}: {show(value)} is not a number (write a decimal such as -1.5e-3)")
    return x


def show(value) -> str:
    """A short, printable rendering of bad input for an error message (never pasted whole)."""
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def snap(x: float) -> sp.Expr:
    """x as an exact constant: 0, ±1 within SNAP_CONSTANT, else the double itself."""
    for v in (0, 1, -1):
        if abs(x - v) <= SNAP_CONSTANT:
            return sp.Integer(v)
    return exact(x)


def snapped_any(xs) -> bool:
    return any(x != v and abs(x - v) <= SNAP_CONSTANT for x in xs for v in (0, 1, -1))


def exact(x: float) -> sp.Expr:
    """The double x as a constant, unsnapped: an Integer if it is one of at most :data:`EXACT_INTEGER`,
    else a Float of its 17 significant digits (which print as floating literals)."""
    if not math.isfinite(x):
        raise ValueError(f"{x!r} is not a finite number")
    return sp.Integer(int(x)) if x == int(x) and abs(x) <= EXACT_INTEGER else sp.Float(x, 17)


def quarter_turn(a: float) -> int | None:
    """k if a is within SNAP_ANGLE of k π/2 with |k| <= QUARTER_TURNS (up to two turns), else None."""
    if not abs(a) <= (QUARTER_TURNS + 0.5) * math.pi / 2:
        return None
    k = round(a / (math.pi / 2))
    return k if abs(k) <= QUARTER_TURNS and abs(a - k * math.pi / 2) <= SNAP_ANGLE else None


def _cos_sin(a: float) -> tuple[float, float, bool]:
    """(cos a, sin a, snapped): exact for multiples of π/2."""
    k = quarter_turn(a)
    if k is not None:
        c, s = ((1, 0), (0, 1), (-1, 0), (0, -1))[k % 4]
        return float(c), float(s), a != k * math.pi / 2
    return math.cos(a), math.sin(a), False


def rpy_matrix(rpy: tuple[float, float, float]) -> tuple[list[list[float]], list[str]]:
    """R = Rz(yaw) Ry(pitch) Rx(roll) as URDF defines rpy; angles near k π/2 made exact.
    Returns the matrix (floats) and notes on what was snapped."""
    notes = []
    cs = []
    for name, a in zip(("roll", "pitch", "yaw"), rpy):
        c, s, moved = _cos_sin(a)
        if moved:
            notes.append(f"{name} {a!r} taken as {quarter_turn(a)} pi/2")
        elif abs(a) > 2 * math.pi:
            notes.append(f"{name} {a!r} (more than a turn) taken as given")
        cs.append((c, s))
    (cr, sr), (cp, sp_), (cy, sy) = cs
    R = [[cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
         [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
         [-sp_, cp * sr, cp * cr]]
    return R, notes


def exact_pose(R: list[list[float]], p: list[float], what: str) -> tuple[sp.Matrix, list[str]]:
    """H = [[R, p], [0, 1]] with constants snapped; notes say what was."""
    notes = []
    flat = [x for row in R for x in row]
    if snapped_any(flat):
        notes.append(f"{what}: rotation entries within {SNAP_CONSTANT:g} of 0 or +-1 taken as exact")
    if snapped_any(p):
        notes.append(f"{what}: translation entries within {SNAP_CONSTANT:g} of 0 or +-1 taken as exact")
    H = sp.eye(4)
    for i in range(3):
        for j in range(3):
            H[i, j] = snap(R[i][j])
        H[i, 3] = snap(p[i])
    return H, notes


def scaled(xs: list[float]) -> tuple[list[float], int]:
    """(y, e) with x = y 2^e and the largest |y| in [0.5, 1): exact (a power of two), so that
    squares neither overflow nor underflow. xs not all zero."""
    e = math.frexp(max(abs(x) for x in xs))[1]
    return [math.ldexp(x, -e) for x in xs], e


def unit_axis(xyz: list[float], what: str) -> tuple[sp.Matrix, list[str]]:
    """The axis normalised, entries near 0/±1 exact; a zero axis is an error. Scaled by a power of
    two first: any nonzero finite axis has a direction (1e-300 and 1e300 alike), and an ordinary
    one gives the very bits of x / |x|."""
    if all(x == 0 for x in xyz):
        raise RobotError(f"{what}: the axis is zero")
    y, _ = scaled(xyz)
    n = math.sqrt(sum(x * x for x in y))
    u = [x / n for x in y]
    notes = [f"{what}: axis entries within {SNAP_CONSTANT:g} of 0 or +-1 taken as exact"] if snapped_any(u) else []
    return sp.Matrix([snap(x) for x in u]), notes


#: A screw row whose largest entry is outside [1/SCREW_RANGE, SCREW_RANGE] is scaled by a power of
#: two before its entries are snapped (snapping is absolute: a tiny screw would become zero).
SCREW_RANGE = 2.0**20


def unit_screw(row: list[float], what: str) -> tuple[sp.Matrix, sp.Expr]:
    """X = a X̂ as (X̂, a): X̂ unit (|ω̂| = 1, or ω = 0 and |v̂| = 1), entries snapped; a zero screw
    is an error, and so is one whose length a is not a finite double."""
    if all(x == 0 for x in row):
        raise RobotError(f"{what}: the screw axis is zero")
    e = 0
    if not 1 / SCREW_RANGE <= max(abs(x) for x in row) <= SCREW_RANGE:
        row, e = scaled(row)
    unit, a = chain.unit_screw(sp.Matrix([snap(x) for x in row]))
    if not a.is_Integer or e:  # a float norm: 1 within 1e-12 is 1 (no multiplication by 1.0 in the code)
        try:
            length = math.ldexp(math.sqrt(float(a**2)), e)
        except OverflowError:
            length = math.inf
        if not math.isfinite(length) or length == 0:
            raise RobotError(f"{what}: the screw axis's length is not a finite nonzero double "
                             f"(|w| or, for w = 0, |v| of {show(row)} times 2^{e})")
        a = sp.Integer(1) if abs(length - 1) <= SNAP_CONSTANT else exact(length)  # a length is never 0
        unit = sp.Matrix([snap(float(x)) for x in unit])
    return unit, a


def read_bounded(path: str | Path, max_bytes: int) -> bytes:
    """The bytes of a description file, refused if missing or larger than ``max_bytes``."""
    path = Path(path)
    if not path.is_file():
        raise RobotError(f"no such robot description: {path}")
    if path.stat().st_size > max_bytes:
        raise RobotError(f"{path.name}: larger than {max_bytes} bytes")
    return path.read_bytes()


# ----------------------------------------------------------------------------------------------
# names
# ----------------------------------------------------------------------------------------------

def check_name(name, what: str) -> str:
    if not isinstance(name, str) or not SAFE_NAME.match(name):
        raise RobotError(f"{what}: name {show(name)} is not allowed (use at most {MAX_NAME} of "
                         "A-Z a-z 0-9 _ . - / :)")
    return name


def check_names(names, what: str) -> None:
    """Reject every name outside the safe characters at once, listing them."""
    bad = [n for n in names if not isinstance(n, str) or not SAFE_NAME.match(n)]
    if bad:
        raise RobotError(f"{what} with names that are not allowed (use at most {MAX_NAME} of "
                         f"A-Z a-z 0-9 _ . - / :): {', '.join(show(b) for b in bad[:10])}"
                         + (f" and {len(bad) - 10} more" if len(bad) > 10 else ""))


def identifier(name: str, taken: set[str], robot: str | None = None, links=()) -> str:
    """The identifier for a frame name (module docstring), distinct from ``taken`` (updated). A name
    that starts with the robot's name and ``_`` (panda_hand of robot panda) loses that prefix, which
    the C names carry already (panda_hand_pose, not panda_panda_hand_pose), unless what is left is
    not an identifier or another link of the robot would have it."""
    base = _plain(name)
    if robot and base.startswith(robot + "_"):
        short = base[len(robot) + 1:]
        if short[:1].isalpha() and not any(_plain(ln) == short for ln in links if ln != name):
            base = short
    candidate = base
    try:
        check_identifier(candidate + "_pose", "frame")
    except ValueError:
        candidate = base = "f_" + base
    k = 2
    while candidate in taken:
        candidate = f"{base}_{k}"
        k += 1
    taken.add(candidate)
    return candidate


def _plain(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", name)


def robot_name(raw: str | None, what: str) -> str:
    """The C prefix: the given or described name as an identifier."""
    if raw is None:
        raise RobotError(f"{what}: no robot name (give --name)")
    check_name(raw, what)
    ident = _plain(raw)
    if not ident[0].isalpha():
        ident = "robot_" + ident
    try:
        return check_identifier(ident, "robot name")
    except ValueError:
        return check_identifier(ident + "_robot", "robot name")


# ----------------------------------------------------------------------------------------------
# the assembly: joints as a reader found them -> the mechanism
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class JointSpec:
    """One joint as a reader found it: names and floats, already checked by the format's rules.

    The origin is ``xyz`` with the rotation ``rpy`` (URDF's Rz Ry Rx) or ``rotation`` (a matrix);
    ``axis`` is 3 numbers in the joint's frame for a revolute, continuous or prismatic joint, the
    6 numbers (ω, v) of any screw for a ``screw`` joint, None for a fixed one. ``mimic`` is
    (joint, multiplier, offset): θ = multiplier θ_joint + offset. ``limit`` is the joint's
    :class:`~screwgen.derivations.mechanism.Limits` as the description gives them (a continuous
    joint's position limits ±inf), None where it gives none. ``label`` names the origin in notes."""

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, ...] = (0.0, 0.0, 0.0)
    rpy: tuple[float, ...] | None = None
    rotation: tuple[tuple[float, ...], ...] | None = None
    axis: tuple[float, ...] | None = None
    mimic: tuple[str, float, float] | None = None
    limit: Limits | None = None
    label: str | None = None


def check_limits(lim: Limits, what: str) -> None:
    """A range lower ≤ upper (an empty one, lower = upper, is as given), velocity and effort ≥ 0
    (Pinocchio refuses negative ones too; urdfdom reads them)."""
    for attr in ("velocity", "effort"):
        if getattr(lim, attr) < 0:
            raise RobotError(f"{what}: {attr} {getattr(lim, attr)!r} is negative (a bound on |q_dot| or "
                             "|tau| is >= 0)")
    if lim.lower > lim.upper:
        raise RobotError(f"{what}: lower {lim.lower!r} is above upper {lim.upper!r}")


def assemble(name: str, links: list[str], joints: list[JointSpec], what: str, source: str,
             listed: list[str] | None = None, notes: list[str] | None = None,
             inertials: dict[str, Inertial | None] | None = None) -> Mechanism:
    """The mechanism of ``links`` (names, in the description's order) joined by ``joints``: one
    root, every other link one parent joint, no cycle; links in tree order (depth first from the
    root, children in the order of ``joints``); the independent coordinates (movable joints that are
    not mimics, tree order) with their sampling ranges; every mimic resolved to an affine function of
    one coordinate, each coordinate's limits those of its joint; constants exact (snapped where the
    notes say). ``listed``: the links ``fk``
    returns (default all, tree order); ``inertials``: link name -> its inertial, kept on the link.
    Errors name the element, prefixed ``what``."""
    known = set(links)
    parent_of: dict[str, str] = {}
    byname: dict[str, JointSpec] = {}
    for j in joints:
        w = f"{what}: joint {j.name}"
        for end, ln in (("parent", j.parent), ("child", j.child)):
            if ln not in known:
                raise RobotError(f"{w}: {end} link {show(ln)} is not a <link> of the robot")
        if j.child in parent_of:
            raise RobotError(f"{w}: link {j.child} has two parents (joints {parent_of[j.child]} and {j.name})")
        parent_of[j.child] = j.name
        byname[j.name] = j

    roots = [ln for ln in links if ln not in parent_of]
    if len(roots) > 1:
        raise RobotError(f"{what}: several root links ({', '.join(roots[:10])}): every link but one needs a parent joint")
    if not roots:
        raise RobotError(f"{what}: no root link: the joints form a cycle")
    # tree order: depth first from the root, children in the joints' order
    children: dict[str, list[JointSpec]] = {ln: [] for ln in links}
    for j in joints:
        children[j.parent].append(j)
    tree: list[str] = []  # links
    via: list[JointSpec | None] = []
    stack: list[tuple[str, JointSpec | None]] = [(roots[0], None)]
    while stack:
        ln, j = stack.pop()
        tree.append(ln)
        via.append(j)
        stack.extend((c.child, c) for c in reversed(children[ln]))
    if len(tree) != len(links):
        lost = [ln for ln in links if ln not in tree]
        raise RobotError(f"{what}: links {', '.join(lost[:10])} are in a cycle, not reachable from the root {roots[0]}")

    # independent coordinates and mimics
    def resolve(jn: str, seen: tuple[str, ...]) -> tuple[str, float, float]:
        mim = byname[jn].mimic
        if mim is None:
            return jn, 1.0, 0.0
        target, a, b = mim
        w = f"{what}: joint {jn} <mimic>"
        if target not in byname:
            raise RobotError(f"{w}: mimics {show(target)}, which is not a joint of the robot")
        if byname[target].type == "fixed":
            raise RobotError(f"{w}: mimics {target}, a fixed joint")
        if target in seen:
            raise RobotError(f"{w}: mimic cycle {' -> '.join(seen + (target,))}")
        base, a2, b2 = resolve(target, seen + (target,))
        return base, a * a2, a * b2 + b

    movable = [j for j in via if j is not None and j.type != "fixed"]
    coords = [j for j in movable if j.mimic is None]
    mimics = [j.name for j in movable if j.mimic is not None]
    index = {j.name: i for i, j in enumerate(coords)}
    for j in movable:
        if j.limit is not None:
            check_limits(j.limit, f"{what}: joint {j.name} <limit>")
    limits = [j.limit or Limits() for j in coords]

    notes = list(notes or [])
    out: list[Joint | None] = [None]
    pos = {ln: i for i, ln in enumerate(tree)}
    for ln, j in zip(tree[1:], via[1:]):
        label = j.label or f"joint {j.name}"
        if j.rotation is not None:
            R = [list(r) for r in j.rotation]
        else:
            R, rn = rpy_matrix(j.rpy or (0.0, 0.0, 0.0))
            notes.extend(f"{label}: rpy {t}" for t in rn)
        H, hn = exact_pose(R, list(j.xyz), label)
        notes.extend(hn)
        axis = coord = None
        length, scale, offset = None, sp.Integer(1), sp.Integer(0)
        if j.type != "fixed":
            if j.type == "screw":  # X = a X̂: the joint is exp([X̂] a θ)
                axis, length = unit_screw(list(j.axis), f"{what}: joint {j.name}")
            else:
                u, an = unit_axis(list(j.axis), f"{what}: joint {j.name} <axis>")
                notes.extend(n.replace(f"{what}: ", "") for n in an)
                zero = sp.zeros(3, 1)
                axis = sp.Matrix.vstack(zero, u) if j.type == "prismatic" else sp.Matrix.vstack(u, zero)
            base, a, b = resolve(j.name, (j.name,))
            if not (math.isfinite(a) and math.isfinite(b)):  # multipliers multiplied along the mimics
                raise RobotError(f"{what}: joint {j.name} <mimic>: its angle through the mimics, "
                                 f"{a!r} * {base} + {b!r}, is beyond the largest double")
            coord = index[base]
            scale, offset = exact(a) if length is None else length * exact(a), exact(b)
        out.append(Joint(j.name, pos[j.parent], pos[ln], H, axis, coord, scale, offset))
    shown = tuple(range(len(tree))) if listed is None else tuple(pos[ln] for ln in listed)
    kept = tuple((inertials or {}).get(ln) for ln in tree) if inertials else ()
    return Mechanism(name, tuple(tree), tuple(out), tuple(j.name for j in coords), tuple(limits), shown,
                     tuple(notes), source, tuple(mimics), kept)
