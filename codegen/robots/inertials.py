"""A description's inertials for the dynamics: physical or refused (naming the link and the rule),
and the PoE JSON's ``"inertials"`` block.

Physical (:func:`screwgen.derivations.inertia.physical_violations`): a mass that is finite and ≥ 0,
a finite symmetric tensor, positive semidefinite, whose principal moments satisfy the triangle
inequality. URDF's readers do not check this (urdfdom, and Pinocchio after it, load a negative mass
or a tensor no body has without a word); screwgen refuses such a link when gravity or dynamics
kernels are asked for (``--allow-nonphysical-inertia`` generates anyway, and the files say which
links broke which rule). Kinematics never read the inertials, so they are not checked then; nor are the root link's and
those of the links fixed to it, which never move on a fixed base (the files say they are unused).

PoE JSON: an optional ``"inertials"`` object, one entry per link (the links are ``"base"``, the
joints' links named after the joints, and the frame)::

    "inertials": {"j2": {"mass": 1.5, "com": [x, y, z], "inertia": [[ixx, ixy, ixz], [ixy, iyy, iyz],
                                                                     [ixz, iyz, izz]],
                         "frame": "base"}}

``com`` is the centre of mass and ``inertia`` the rotational inertia about it, both written in the
frame ``frame`` (a link's name; default the link itself) at the home configuration q = 0; the reader
moves them into the link's own frame (the centre by the home pose, the tensor's axes with it).
"""
from __future__ import annotations

import numpy as np

from screwgen.derivations import inertia
from screwgen.derivations.mechanism import Inertial, Mechanism

from .common import RobotError, check_name, finite, show, snap

_KEYS = ("mass", "com", "inertia", "frame")


def violations(mech: Mechanism, used_only: bool = True) -> list[tuple[str, list[str]]]:
    """(link, rules it breaks) for every link whose inertial is not physical; with ``used_only``,
    of the links whose inertia the kernels use: not the root link's and its fixed children's, which
    never move on a fixed base."""
    rides = inertia.of_mechanism(mech)[0].rides if used_only else None
    out = []
    for i, link in enumerate(mech.links):
        el = mech.inertial(i)
        if el is None or (rides is not None and rides[i][0] < 0):
            continue
        broken = inertia.physical_violations(el.mass, [list(r) for r in el.inertia])
        if broken:
            out.append((link, broken))
    return out


def check(mech: Mechanism, allow_nonphysical: bool = False) -> list[str]:
    """Refuse a mechanism with a nonphysical inertial (the first such link named, with every rule it
    breaks, and how many other links do), or with ``allow_nonphysical`` return the notes that say
    which links were generated anyway."""
    bad = violations(mech)
    if not bad:
        return []
    if not allow_nonphysical:
        link, rules = bad[0]
        others = [b for b, _ in bad[1:]]
        listed = ", ".join(others[:5]) + (f" and {len(others) - 5} more" if len(others) > 5 else "")
        more = f" ({len(others)} more link{'s' if len(others) > 1 else ''}: {listed})" if others else ""
        raise RobotError(f"robot {mech.name}: link {link} <inertial>: {'; '.join(rules)}: no rigid body has that "
                         f"mass or inertia{more}; fix the description, or give --allow-nonphysical-inertia to "
                         "generate anyway")
    return [f"Nonphysical inertia generated anyway (--allow-nonphysical-inertia): link {link}: {'; '.join(rules)}"
            for link, rules in bad]


def _vector(value, n: int, what: str) -> list[float]:
    if not isinstance(value, list) or len(value) != n:
        raise RobotError(f"{what}: needs {n} numbers")
    for i, x in enumerate(value):
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise RobotError(f"{what}: entry [{i}] must be a number, not {show(x)}")
    return [finite(x, f"{what}: entry [{i}]") for i, x in enumerate(value)]


def poe_block(value, links: list[str], home: dict[str, np.ndarray], what: str) -> dict[str, Inertial]:
    """The ``"inertials"`` object of a PoE description: link name -> its :class:`Inertial` in the
    link's frame (module docstring). ``home`` holds each link's pose at q = 0 (4×4)."""
    if not isinstance(value, dict):
        raise RobotError(f"{what}: \"inertials\" must be an object: link name -> {{\"mass\", \"com\", \"inertia\"}}")
    out = {}
    for link, entry in value.items():
        check_name(link, f"{what}: \"inertials\"")
        w = f"{what}: \"inertials\" of link {link}"
        if link not in home:
            raise RobotError(f"{w}: not a link of the robot (the links are {', '.join(links)})")
        if not isinstance(entry, dict):
            raise RobotError(f"{w}: must be an object with \"mass\", \"com\", \"inertia\" (and \"frame\")")
        unknown = sorted(k for k in entry if k not in _KEYS)
        if unknown:
            raise RobotError(f"{w}: unknown key(s) {', '.join(check_name(k, f'{w}: key') for k in unknown)}")
        missing = [k for k in ("mass", "com", "inertia") if k not in entry]
        if missing:
            raise RobotError(f"{w}: no {', '.join(repr(k) for k in missing)}")
        m = entry["mass"]
        if isinstance(m, bool) or not isinstance(m, (int, float)):
            raise RobotError(f"{w}: \"mass\" must be a number, not {show(m)}")
        mass = finite(m, f"{w}: \"mass\"")
        com = _vector(entry["com"], 3, f"{w}: \"com\"")
        rows = entry["inertia"]
        if not isinstance(rows, list) or len(rows) != 3:
            raise RobotError(f"{w}: \"inertia\" needs 3 rows of 3 numbers")
        I = [_vector(r, 3, f"{w}: \"inertia\" row {i}") for i, r in enumerate(rows)]
        frame = entry.get("frame", link)
        check_name(frame, f"{w}: \"frame\"")
        if frame not in home:
            raise RobotError(f"{w}: \"frame\" {frame} is not a link of the robot (the links are {', '.join(links)})")
        # F's coordinates to the link's at q = 0: H_link⁻¹ H_F, rotations within SNAP_CONSTANT of
        # 0 or ±1 exact (the readers' rule)
        if frame == link:
            R, p = np.eye(3), np.zeros(3)
        else:
            A, B = home[link], home[frame]
            R = A[:3, :3].T @ B[:3, :3]
            p = A[:3, :3].T @ (B[:3, 3] - A[:3, 3])
            R = np.array([[float(snap(x)) for x in row] for row in R])
        c = R @ np.array(com) + p
        out[link] = Inertial(mass, tuple(float(x) for x in c), tuple(tuple(r) for r in I),
                             tuple(tuple(float(x) for x in r) for r in R))
    return out
