"""A robot as one more source of kernels: a validated tree of joints in, registry kernels out.

    from screwgen.codegen import robot
    kernels, target, panda = robot.load("panda.urdf", frames=["panda_hand"])
    generate(kernels, "build/panda", target)

The readers (:mod:`.urdf`, :mod:`.poe`) build a :class:`Robot`: links in tree order, each non-root
link with the joint that carries it (origin O, unit screw axis X in the joint's frame, and its
angle θ = a q_k + b of an independent coordinate q_k, or θ = 0 for a fixed joint). The math is
:mod:`screwgen.derivations.chain`; the kernels per requested frame F are ``fk``, ``F_pose``,
``F_jacobians``, ``F_twists`` and ``F_torques`` (DESIGN § Robot chains).

Names. Joint, link and frame names are written into generated comments and string constants only
if they use the characters ``A-Z a-z 0-9 _ . - / :`` (at most 100); any other name is rejected,
listing it. A frame's identifier (the F in kernel names) is its name with every character outside
``[A-Za-z0-9_]`` replaced by ``_``, prefixed with ``f_`` if it does not start with a letter or is
reserved, and suffixed ``_2``, ``_3``, … if two frames would share one.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import sympy as sp

from screwgen.derivations import chain

from . import generate as gen
from .registry import Kernel, kernel, validate_identifier
from .types import SE3, Mat, Shape, Vec, Vec6

#: Claims each robot kernel rests on (screwgen.derivations.claims.chain and the chapter's).
CLAIMS_POSE = ("chain:joint-poe", "eq:4.5")
CLAIMS_JACOBIAN = CLAIMS_POSE + ("chain:jacobian-space", "chain:jacobian-body", "eq:4.8")
CLAIMS_TORQUE = CLAIMS_JACOBIAN + ("chain:torques", "power:invariance")

MAX_NAME = 100
_SAFE_NAME = re.compile(r"^[A-Za-z0-9_.\-/:]{1,%d}$" % MAX_NAME)
#: Numbers this close to 0 or ±1 are taken as exact (URDFs write cos(π/2) as 4.9e-12).
SNAP_CONSTANT = 1e-12
#: rpy angles this close to a multiple of π/2 are taken as exact.
SNAP_ANGLE = 1e-9


class RobotError(ValueError):
    """A robot description that cannot become code; the message names the element."""


@dataclass(frozen=True)
class Joint:
    name: str
    parent: int  # link index
    child: int  # link index
    origin: sp.Matrix  # 4x4, exact constants
    axis: sp.Matrix | None  # unit screw (ω, v) in the joint's frame; None for a fixed joint
    coordinate: int | None = None  # index into q; None for a fixed joint
    scale: sp.Expr = sp.Integer(1)  # θ = scale q_k + offset
    offset: sp.Expr = sp.Integer(0)


@dataclass(frozen=True)
class Robot:
    name: str  # the identifier used as C prefix and target name
    links: tuple[str, ...]  # tree order: a link's parent comes before it; links[0] is the root
    joints: tuple[Joint | None, ...]  # joints[i] carries links[i]; None for the root
    coordinates: tuple[str, ...]  # the independent joint coordinates, q order
    limits: tuple[tuple[float, float], ...]  # per coordinate, for sampling
    listed: tuple[int, ...]  # the links fk returns, in order
    notes: tuple[str, ...] = ()  # what the reader snapped or merged (for generated comments)
    source: str = ""  # plain description of where it came from (never raw file text)
    mimics: tuple[str, ...] = field(default=())  # names of the mimic joints, in tree order

    @property
    def n(self) -> int:
        return len(self.coordinates)

    def link_index(self, name: str) -> int:
        try:
            return self.links.index(name)
        except ValueError:
            raise RobotError(f"robot {self.name}: no link or frame named {name!r}; frames are the "
                             f"links: {', '.join(self.links)}") from None

    def chain_to(self, link: int) -> list[Joint]:
        """The joints from the root to ``link``, root first."""
        out = []
        while self.joints[link] is not None:
            j = self.joints[link]
            out.append(j)
            link = j.parent
        return out[::-1]

    def affine(self) -> tuple[list[list[float]], list[float], list[str]]:
        """q_all = A q + b over the movable joints (names returned in tree order)."""
        names, A, b = [], [], []
        for j in self.joints:
            if j is None or j.coordinate is None:
                continue
            row = [0.0] * self.n
            row[j.coordinate] = float(j.scale)
            names.append(j.name)
            A.append(row)
            b.append(float(j.offset))
        return A, b, names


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
    except (TypeError, ValueError):
        raise RobotError(f"{what}: {_show(value)} is not a number") from None
    if not math.isfinite(x):
        raise RobotError(f"{what}: {_show(value)} is not a finite number")
    if isinstance(value, str) and not _DECIMAL.fullmatch(value):
        raise RobotError(f"{what}: {_show(value)} is not a number (write a decimal such as -1.5e-3)")
    return x


def _show(value) -> str:
    """A short, printable rendering of bad input for an error message (never pasted whole)."""
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def snap(x: float) -> sp.Expr:
    """x as an exact constant: 0, ±1 within SNAP_CONSTANT, else the double itself."""
    for v in (0, 1, -1):
        if abs(x - v) <= SNAP_CONSTANT:
            return sp.Integer(v)
    return sp.Float(x, 17) if x != int(x) else sp.Integer(int(x))


def snapped_any(xs) -> bool:
    return any(x != v and abs(x - v) <= SNAP_CONSTANT for x in xs for v in (0, 1, -1))


def quarter_turn(a: float) -> int | None:
    """k if a is within SNAP_ANGLE of k π/2, else None."""
    k = round(a / (math.pi / 2))
    return k if abs(a - k * math.pi / 2) <= SNAP_ANGLE else None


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


def unit_axis(xyz: list[float], what: str) -> tuple[sp.Matrix, list[str]]:
    """The axis normalised, entries near 0/±1 exact; a zero axis is an error."""
    n = math.sqrt(sum(x * x for x in xyz))
    if n == 0:
        raise RobotError(f"{what}: the axis is zero")
    u = [x / n for x in xyz]
    notes = [f"{what}: axis entries within {SNAP_CONSTANT:g} of 0 or +-1 taken as exact"] if snapped_any(u) else []
    return sp.Matrix([snap(x) for x in u]), notes


def read_bounded(path: str | Path, max_bytes: int) -> bytes:
    """The bytes of a description file, refused if missing or larger than ``max_bytes``."""
    path = Path(path)
    if not path.is_file():
        raise RobotError(f"no such robot description: {path}")
    if path.stat().st_size > max_bytes:
        raise RobotError(f"{path.name}: larger than {max_bytes} bytes")
    return path.read_bytes()


def check_name(name, what: str) -> str:
    if not isinstance(name, str) or not _SAFE_NAME.match(name):
        raise RobotError(f"{what}: name {_show(name)} is not allowed (use at most {MAX_NAME} of "
                         "A-Z a-z 0-9 _ . - / :)")
    return name


def check_names(names, what: str) -> None:
    """Reject every name outside the safe characters at once, listing them."""
    bad = [n for n in names if not isinstance(n, str) or not _SAFE_NAME.match(n)]
    if bad:
        raise RobotError(f"{what} with names that are not allowed (use at most {MAX_NAME} of "
                         f"A-Z a-z 0-9 _ . - / :): {', '.join(_show(b) for b in bad[:10])}"
                         + (f" and {len(bad) - 10} more" if len(bad) > 10 else ""))


def identifier(name: str, taken: set[str]) -> str:
    """The identifier for a frame name (module docstring), distinct from ``taken`` (updated)."""
    base = re.sub(r"[^A-Za-z0-9_]", "_", name)
    candidate = base
    try:
        validate_identifier(candidate + "_pose", "frame")
    except ValueError:
        candidate = base = "f_" + base
    k = 2
    while candidate in taken:
        candidate = f"{base}_{k}"
        k += 1
    taken.add(candidate)
    return candidate


# ----------------------------------------------------------------------------------------------
# the chain, evaluated once per set of symbols and shared by the kernels
# ----------------------------------------------------------------------------------------------

class Chain:
    """Poses of every link for the symbols q, and the space axes of the joints that need them."""

    def __init__(self, robot: Robot, q: sp.Matrix):
        self.robot = robot
        locals_, parents = [sp.eye(4)], [-1]
        self.theta: list[sp.Expr] = [sp.Integer(0)]
        for j in robot.joints[1:]:
            if j.coordinate is None:
                th = sp.Integer(0)
                locals_.append(j.origin)
            else:
                th = j.scale * q[j.coordinate] + j.offset
                locals_.append(chain.local_transform(j.origin, j.axis, th))
            self.theta.append(th)
            parents.append(j.parent)
        # links[0] is the root, pose I; the others compose from it
        self.poses = [sp.eye(4)] + chain.compose_tree([p - 1 for p in parents[1:]], locals_[1:])
        self._axes: dict[int, sp.Matrix] = {}

    def space_axis(self, link: int) -> sp.Matrix:
        if link not in self._axes:
            self._axes[link] = chain.space_axis(self.poses[link], self.robot.joints[link].axis)
        return self._axes[link]

    def jacobians(self, link: int):
        H = self.poses[link]
        cols_s, cols_b = [], []
        node = link
        while self.robot.joints[node] is not None:
            j = self.robot.joints[node]
            if j.coordinate is not None:
                cols_s.append((j.coordinate, j.scale, self.space_axis(node)))
                cols_b.append((j.coordinate, j.scale, chain.body_axis(H, self.poses[node], j.axis)))
            node = j.parent
        n = self.robot.n
        return H, chain.jacobian_space(n, cols_s[::-1]), chain.jacobian_space(n, cols_b[::-1])


def _pose_stack(count: int) -> Shape:
    """count 4x4 poses stacked (4·count rows), each last row fixed (0, 0, 0, 1); NumPy (count, 4, 4)."""
    fixed = tuple((4 * i + 3, c, v) for i in range(count) for c, v in enumerate((0, 0, 0, 1)))
    return _Stack(f"SE3x{count}", 4 * count, 4, fixed, count=count)


@dataclass(frozen=True)
class _Stack(Shape):
    count: int = 1

    @property
    def numpy_shape(self) -> tuple[int, ...]:
        return (self.count, 4, 4)

    @property
    def text(self) -> str:
        return f"{self.count} poses 4x4 one after the other, row-major, each last row fixed (0 0 0 1)"


def _declare(name: str, func, annotations: dict, doc: str, outputs: tuple[str, ...], equation: str,
             claims: tuple[str, ...]) -> Kernel:
    func.__name__ = func.__qualname__ = name
    func.__annotations__ = annotations
    func.__doc__ = doc
    return kernel(name, outputs=outputs, equation=equation, claims=claims)(func)


def _frame_functions(chain_for, link: int):
    """The derivations of one frame's kernels (their parameters are the kernels' arguments)."""
    def pose(q):
        return chain_for(q).poses[link]

    def jacobians(q):
        return chain_for(q).jacobians(link)

    def twists(q, q_dot):
        _, J_s, J_b = chain_for(q).jacobians(link)
        return chain.twists(J_s, J_b, q_dot)

    def torques(q, W_b):
        _, _, J_b = chain_for(q).jacobians(link)
        return chain.torques(J_b, W_b)

    return pose, jacobians, twists, torques


def kernels(robot: Robot, frames: list[str]) -> tuple[list[Kernel], dict[str, str]]:
    """The robot's kernels (``fk`` then, per frame, pose, jacobians, twists, torques) and the
    frame name → identifier map."""
    if not frames:
        parents = {j.parent for j in robot.joints if j is not None}
        leaves = [ln for i, ln in enumerate(robot.links) if i not in parents]
        raise RobotError(f"robot {robot.name}: name at least one frame: --frame LINK, any link, as often as "
                         f"needed; the links at the tips of the tree are {', '.join(leaves[:20])}"
                         + (f" and {len(leaves) - 20} more" if len(leaves) > 20 else ""))
    taken = {"fk"}
    ids: dict[str, str] = {}
    for f in frames:
        robot.link_index(f)
        if f in ids:
            raise RobotError(f"robot {robot.name}: frame {f!r} requested twice")
        ids[f] = identifier(f, taken)
    cache: dict[tuple, Chain] = {}

    def chain_for(q) -> Chain:
        key = tuple(q)
        if key not in cache:
            cache[key] = Chain(robot, q)
        return cache[key]

    n, L = robot.n, len(robot.listed)
    Q = Vec(n)
    out: list[Kernel] = []

    def fk(q):
        c = chain_for(q)
        return sp.Matrix.vstack(*[c.poses[i] for i in robot.listed])

    out.append(_declare("fk", fk, {"q": Q, "return": _pose_stack(L)},
                        f"Poses of the {L} links in the root frame, in the order LINKS, at q (order JOINTS).",
                        ("H",), "eq:4.5", CLAIMS_POSE))
    for fname, ident in ids.items():
        pose, jacobians, twists, torques = _frame_functions(chain_for, robot.link_index(fname))
        out.append(_declare(f"{ident}_pose", pose, {"q": Q, "return": SE3},
                            f"Pose H of frame {fname} in the root frame at q (order JOINTS).",
                            ("H",), "eq:4.5", CLAIMS_POSE))
        out.append(_declare(f"{ident}_jacobians", jacobians,
                            {"q": Q, "return": tuple[SE3, Mat(6, n), Mat(6, n)]},
                            f"Pose H of frame {fname}, spatial Jacobian J_s (H_dot H^-1 = (J_s q_dot)~) and "
                            f"body Jacobian J_b (H^-1 H_dot = (J_b q_dot)~); rows (w, v), one column per "
                            "coordinate of JOINTS.", ("H", "J_s", "J_b"), "eq:4.8", CLAIMS_JACOBIAN))
        out.append(_declare(f"{ident}_twists", twists, {"q": Q, "q_dot": Q, "return": tuple[Vec6, Vec6]},
                            f"Spatial twist T_s = J_s q_dot (from H_dot H^-1) and body twist T_b = J_b q_dot "
                            f"(from H^-1 H_dot) of frame {fname}, order (w, v).",
                            ("T_s", "T_b"), "Prop. 5", CLAIMS_JACOBIAN))
        out.append(_declare(f"{ident}_torques", torques, {"q": Q, "W_b": Vec6, "return": Vec(n)},
                            f"Joint torques tau = J_b^T W_b with which the robot exerts the wrench W_b = (tau, F) "
                            f"(about the origin of frame {fname}, in its axes); = J_s^T W_s.",
                            ("tau",), "Prop. 6", CLAIMS_TORQUE))
    return out, ids


def command(source: str | Path, robot: Robot, ids: dict[str, str]) -> str:
    """``screwgen robot SOURCE --frame F ... --name NAME --out DIR``, which regenerates these files.
    SOURCE is the description's file name (its folder would make the files depend on where they
    were generated), or the word SOURCE when that name is not safe in a comment and a shell."""
    name = Path(source).name
    shown = name if _SAFE_NAME.match(name) and not name.startswith("-") else "SOURCE"
    frames = "".join(f" --frame {f}" for f in ids)
    return f"screwgen robot {shown}{frames} --name {robot.name} --out DIR"


def target(robot: Robot, ids: dict[str, str], command: str | None = None) -> gen.Target:
    """The generate Target: name and prefix the robot's name; the orders as constants and comments;
    the banner names ``command``, the ``screwgen robot`` command line that regenerates the files."""
    lines = [f"Robot {robot.name}: {robot.n} independent joint coordinates q, {len(robot.listed)} links.",
             "JOINTS (q order): " + ", ".join(robot.coordinates)]
    if robot.mimics:
        lines.append("Mimic joints (q_all = A q + b, not in q): " + ", ".join(robot.mimics))
    lines.append("LINKS (fk order): " + ", ".join(robot.links[i] for i in robot.listed))
    lines.append("FRAMES (name -> kernel prefix): " + ", ".join(f"{k} -> {v}" for k, v in ids.items()))
    lines.append("Poses in the root link's frame; twists (w, v), wrenches (tau, F).")
    lines.extend(robot.notes)
    constants = (("JOINTS", tuple(robot.coordinates)), ("LINKS", tuple(robot.links[i] for i in robot.listed)),
                 ("FRAMES", dict(ids)), ("NQ", robot.n), ("NLINKS", len(robot.listed)))
    command = command or "screwgen robot SOURCE --out DIR"
    return gen.Target(robot.name, robot.name, robot.source, notes=tuple(lines), constants=constants,
                      origin=robot.source, regenerate=f"regenerate with `{command}`, DIR the folder that holds c/, numpy/ and casadi/")


def read(source: str | Path, name: str | None = None) -> Robot:
    """A URDF (``.urdf``/``.xml``) or JSON PoE (``.json``) description, validated."""
    from . import poe, urdf

    path = Path(source)
    if path.suffix.lower() == ".json":
        return poe.read(path, name)
    return urdf.read(path, name)


def load(source: str | Path, frames: list[str] | None = None, name: str | None = None):
    """(kernels, target) for ``generate``: ``screwgen robot SOURCE --frame F ... --name NAME``.
    A PoE description's one frame is the default."""
    robot = read(source, name)
    if not frames and robot.source.startswith("PoE"):
        frames = [robot.links[robot.listed[-1]]]
    ks, ids = kernels(robot, list(frames or []))
    return ks, target(robot, ids, command(source, robot, ids)), robot


def robot_name(raw: str | None, what: str) -> str:
    """The C prefix: the given or described name as an identifier."""
    if raw is None:
        raise RobotError(f"{what}: no robot name (give --name)")
    check_name(raw, what)
    ident = re.sub(r"[^A-Za-z0-9_]", "_", raw)
    if not ident[0].isalpha():
        ident = "robot_" + ident
    try:
        return validate_identifier(ident, "robot name")
    except ValueError:
        return validate_identifier(ident + "_robot", "robot name")
