"""A robot as one more source of kernels: a validated tree of joints in, registry kernels out.

    from screwgen.codegen.robots import robot
    kernels, target, panda = robot.load("panda.urdf", frames=["panda_hand"])
    generate(kernels, "build/panda", target)

The readers (:mod:`.urdf`, :mod:`.poe`) build a mechanism
(:class:`~screwgen.derivations.mechanism.Mechanism`, here :class:`Robot`): links in tree order, each
non-root link with the joint that carries it (origin O, unit screw axis X in the joint's frame, and
its angle θ = a q_k + b of an independent coordinate q_k, or θ = 0 for a fixed joint). The math is
:mod:`screwgen.derivations.tree`; the kernels per requested frame F are ``fk``, ``F_pose``,
``F_jacobians``, ``F_twists`` and ``F_torques`` (DESIGN § Robot chains, :mod:`.kernels`),
with ``tick`` on request, the gravity kernels on request, and on request (``cs``, ``--cs``) every
kernel's (cos, sin) variant ``_cs`` (:mod:`.cos_sin`).
Names are checked and made identifiers as :mod:`.common` says.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from screwgen.derivations.mechanism import Joint, Mechanism

from . import cos_sin, inertials, poe, urdf
from . import dynamics as dynamics_kernels
from . import gravity as gravity_kernels
from .common import RobotError
from .kernels import joint_vector, kernels
from .target import command, target

#: The mechanism a reader builds, under the name the robot command's users know.
Robot = Mechanism

__all__ = ["Joint", "Robot", "RobotError", "command", "from_mechanism", "kernels", "load", "read", "target"]


def read(source: str | Path, name: str | None = None) -> Robot:
    """A URDF (``.urdf``/``.xml``) or JSON PoE (``.json``) description, validated."""
    path = Path(source)
    if path.suffix.lower() == ".json":
        return poe.read(path, name)
    return urdf.read(path, name)


def load(source: str | Path, frames: list[str] | None = None, name: str | None = None, cs: bool = False,
         tick: bool = False, gravity: bool = False, payload: str | None = None, allow_nonphysical: bool = False,
         dynamics: bool = False):
    """(kernels, target, robot) for ``generate``: ``screwgen robot SOURCE --frame F ... --name NAME``
    (``tick``: ``--tick``; ``cs``: ``--cs``; ``gravity``, ``payload``, ``allow_nonphysical``,
    ``dynamics``: ``--gravity``, ``--payload P``, ``--allow-nonphysical-inertia``, ``--dynamics``). A
    PoE description's one frame is the default, and so is the one tip of a tree that has one."""
    return from_mechanism(read(source, name), frames, source, cs, tick, gravity, payload, allow_nonphysical,
                          dynamics)


def from_mechanism(robot: Robot, frames: list[str] | None = None, source: str | Path = "SOURCE", cs: bool = False,
                   tick: bool = False, gravity: bool = False, payload: str | None = None,
                   allow_nonphysical: bool = False, dynamics: bool = False):
    """(kernels, target, robot) for a mechanism already read; ``source`` is the description's file
    name the banner's command names. ``gravity`` (or a ``payload`` frame) adds the gravity kernels
    (:mod:`.gravity`), the inertials checked first (:mod:`.inertials`); ``dynamics``
    (implies ``gravity``) the dynamics kernels after them (:mod:`.dynamics`). ``cs`` adds
    ``cos_sin`` and the ``_cs`` variant of every kernel before it (kinematics, gravity, dynamics),
    unless the mechanism is refused for them (:func:`.robots.cos_sin.refusal`): keep it last."""
    gravity = gravity or dynamics
    if not frames and (robot.source.startswith("PoE") or len(robot.tips()) == 1):
        frames = [robot.links[robot.listed[-1]]] if robot.source.startswith("PoE") else list(robot.tips())
    ks, ids = kernels(robot, list(frames or []), False, tick)
    extra, notes, constants = [], [], ()
    gravity = gravity or payload is not None
    if gravity:
        notes = inertials.check(robot, allow_nonphysical)
        if payload is not None:
            robot.link_index(payload)
        model = gravity_kernels.Model(robot, payload)
        extra = gravity_kernels.kernels(robot, payload, model=model)
        if dynamics:
            extra = extra + dynamics_kernels.kernels(robot, ids, joint_vector(robot), payload,
                                                     moving=(model.tree, model.joints))
        constants, more = gravity_kernels.publish(model, payload)
        if dynamics and payload is not None:
            more.append("The dynamics kernels' _payload variants (inverse_dynamics_payload, ...) take the payload as "
                        "a rigid body: m_p and c_p as above, and I_p, its inertia about c_p in the same axes (3x3, "
                        "its upper triangle read).")
        notes = more + notes
    # cs gives the coordinates the kernels read: the frames' chains', or all of them for gravity and dynamics
    coordinates = cos_sin.scope(robot, None if gravity else [robot.link_index(f) for f in ids])
    t = target(robot, ids, command(source, robot, ids, cs, tick, gravity, payload, allow_nonphysical,
                                   dynamics), cs, coordinates)
    if extra:
        t = replace(t, notes=t.notes + tuple(notes), constants=t.constants + constants)
    ks = ks + extra
    return ks + (cos_sin.variants(robot, ks, coordinates) if cs else []), t, robot
