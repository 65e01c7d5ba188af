"""What a robot's generated files say about it: the generate Target (name, prefix, published
constants, the notes of the header and module docstrings) and the banner's regenerating command."""
from __future__ import annotations

import math
from pathlib import Path

from screwgen.derivations.mechanism import Mechanism

from ..model.target import Target, regenerate_with
from . import cos_sin
from .common import SAFE_NAME


def command(source: str | Path, robot: Mechanism, ids: dict[str, str], cs: bool = False, tick: bool = False,
            gravity: bool = False, payload: str | None = None, allow_nonphysical: bool = False,
            dynamics: bool = False) -> str:
    """``screwgen robot SOURCE --frame F ... --name NAME [--tick] [--cs] [--gravity] [--dynamics] [--payload P]
    [--allow-nonphysical-inertia] --out DIR``, which regenerates these files. SOURCE is the
    description's file name (its folder would make the files depend on where they were generated), or
    the word SOURCE when that name is not safe in a comment and a shell."""
    name = Path(source).name
    shown = name if SAFE_NAME.match(name) and not name.startswith("-") else "SOURCE"
    frames = "".join(f" --frame {f}" for f in ids)
    flags = (" --tick" if tick else "") + (" --cs" if cs else "") \
        + (" --dynamics" if dynamics else " --gravity" if gravity and payload is None else "") \
        + (f" --payload {payload}" if payload else "") \
        + (" --allow-nonphysical-inertia" if allow_nonphysical else "")
    return f"screwgen robot {shown}{frames} --name {robot.name}{flags} --out DIR"


def cos_sin_notes(robot: Mechanism, cs: bool = False, coordinates=None) -> tuple[list[str], tuple]:
    """The notes and constants that say how the ``_cs`` kernels take their input, or why there are none;
    ``coordinates``: those cs gives (:func:`.cos_sin.scope`, default every one)."""
    if not cs:
        return [], ()
    why = cos_sin.refusal(robot, coordinates)
    if why is not None:
        return [f"No (cos, sin) kernels (_cs): {why}."], ()
    entries = cos_sin.layout(robot, coordinates)
    every = coordinates is None or len(coordinates) == robot.n
    which = ("per coordinate of JOINTS" if every else
             f"per coordinate the kernels read ({len(coordinates)} of the {robot.n} of JOINTS: those of the frames' "
             "chains; fk, which reads them all, has no K_cs)")
    return ([f"(cos, sin) kernels: each kernel K also as K_cs, which takes cs ({len(entries)} entries, NCS) in place of "
             f"q: {which} cos q_k, sin q_k if it is revolute, else q_k (CS_JOINTS); cos_sin(q) computes it."],
            (("NCS", len(entries)), ("CS_JOINTS", entries)))


def limit_notes(robot: Mechanism) -> list[str]:
    """What the published limits are, and which coordinates have none."""
    lines = ["Limits per coordinate (q order), as the description gives them: Q_LOWER <= q <= Q_UPPER "
             "(rad or m), |q_dot| <= V_MAX, |tau| <= EFFORT_MAX (N m or N); inf where none is given "
             "(C: NAME_Q_LOWER, ... double, NAME_Q_LOWER_F, ... float, inf as HUGE_VAL)."]
    continuous = [c for c, lim in zip(robot.coordinates, robot.limits) if lim.continuous]
    if continuous:
        lines.append("Continuous joints (no position limits, Q_LOWER -inf and Q_UPPER inf): " + ", ".join(continuous))
    empty = [c for c, lim in zip(robot.coordinates, robot.limits) if lim.lower == lim.upper]
    if empty:
        lines.append("Joints whose position range is empty (lower = upper, as given; urdfdom's default 0 when "
                     "omitted): " + ", ".join(empty))
    unlimited = [c for c, lim in zip(robot.coordinates, robot.limits)
                 if lim.velocity == math.inf or lim.effort == math.inf]
    if unlimited:
        lines.append("No velocity or effort limit given (inf): " + ", ".join(unlimited))
    if robot.mimics:
        lines.append("A mimic joint's own limits are not published: it follows its coordinate (q_all = A q + b).")
    return lines


def target(robot: Mechanism, ids: dict[str, str], command: str | None = None, cs: bool = False,
           coordinates=None) -> Target:
    """The generate Target: name and prefix the robot's name; the orders as constants and comments;
    the banner names ``command``, the ``screwgen robot`` command line that regenerates the files;
    ``cs``: the ``_cs`` kernels were asked for (their layout, or why there are none), taking the
    ``coordinates`` of :func:`.cos_sin.scope` (default every one)."""
    lines = [f"Robot {robot.name}: {robot.n} independent joint coordinates q, {len(robot.listed)} links.",
             "JOINTS (q order): " + ", ".join(robot.coordinates)]
    if robot.mimics:
        lines.append("Mimic joints (q_all = A q + b, not in q): " + ", ".join(robot.mimics))
    lines.append("LINKS (fk order): " + ", ".join(robot.links[i] for i in robot.listed))
    lines.append("FRAMES (name -> kernel prefix): " + ", ".join(f"{k} -> {v}" for k, v in ids.items()))
    lines.append(f"Poses in the frame of the root link, {robot.links[0]} (a floating-base robot's relative to its "
                 "base: the base's own pose is not in q); twists (w, v), wrenches (tau, F).")
    lines.extend(limit_notes(robot))
    cs_lines, cs_constants = cos_sin_notes(robot, cs, coordinates)
    lines.extend(cs_lines)
    lines.extend(robot.notes)
    constants = (("JOINTS", tuple(robot.coordinates)), ("LINKS", tuple(robot.links[i] for i in robot.listed)),
                 ("FRAMES", dict(ids)), ("NQ", robot.n), ("NLINKS", len(robot.listed)),
                 ("Q_LOWER", tuple(lim.lower for lim in robot.limits)),
                 ("Q_UPPER", tuple(lim.upper for lim in robot.limits)),
                 ("V_MAX", tuple(lim.velocity for lim in robot.limits)),
                 ("EFFORT_MAX", tuple(lim.effort for lim in robot.limits))) + cs_constants
    command = command or "screwgen robot SOURCE --out DIR"
    return Target(robot.name, robot.name, robot.source, notes=tuple(lines), constants=constants,
                  origin=robot.source, regenerate=regenerate_with(command, change=None))
