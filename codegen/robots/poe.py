"""JSON product of exponentials → :class:`~screwgen.derivations.mechanism.Mechanism` (DESIGN § Robot chains).

    {"name": "arm", "frame": "tool", "joints": ["j1", ...], "M": [[...4 rows...]],
     "S": [[w1, w2, w3, v1, v2, v3], ...]}          (or "B": body-frame axes instead of "S")

H(q) = e^{[S_1] q_1} … e^{[S_n] q_n} M = M e^{[B_1] q_1} … e^{[B_n] q_n}, twist order (ω, v). Any
nonzero screw axis is accepted (helical ones too): X = a X̂ with X̂ unit (|ω̂| = 1, or ω = 0 and
|v̂| = 1) is the joint exp([X̂] a q). As a tree, joint i carries link i (named after the joint), with
origin I for S (the axes are already in the frame of the product before them) and origin M before the
first joint for B; the frame is the last link, after M (S) or the last joint (B). ``fk`` returns the
frame's pose. M must be a rigid transformation (R orthonormal to 1e-9, last row 0 0 0 1).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from screwgen.derivations.mechanism import Mechanism

from .common import JointSpec, RobotError, assemble, check_name, check_names, finite, read_bounded, robot_name, show
from .inertials import poe_block

MAX_BYTES = 2**20


def read(path: str | Path, name: str | None = None) -> Mechanism:
    path = Path(path)
    data = read_bounded(path, MAX_BYTES)
    try:
        doc = json.loads(data)
    except (ValueError, UnicodeDecodeError) as e:
        raise RobotError(f"{path.name}: not valid JSON ({type(e).__name__})") from None
    except RecursionError:
        raise RobotError(f"{path.name}: not a description: JSON nested too deeply") from None
    return from_dict(doc, name, path.name)


def _matrix(value, rows: int, cols: int, what: str) -> list[list[float]]:
    if not isinstance(value, list) or len(value) != rows or any(
            not isinstance(r, list) or len(r) != cols for r in value):
        raise RobotError(f"{what}: needs {rows} rows of {cols} numbers")
    for i, r in enumerate(value):
        for j, x in enumerate(r):
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise RobotError(f"{what}: entry [{i}][{j}] must be a number, not {show(x)}")
    return [[finite(x, f"{what}: entry [{i}][{j}]") for j, x in enumerate(r)] for i, r in enumerate(value)]


def from_dict(doc, name: str | None = None, what: str = "PoE") -> Mechanism:
    if not isinstance(doc, dict):
        raise RobotError(f"{what}: the description must be a JSON object")
    unknown = sorted(k for k in doc if k not in ("name", "frame", "joints", "M", "S", "B", "inertials"))
    if unknown:
        raise RobotError(f"{what}: unknown key(s) {', '.join(check_name(k, f'{what}: key') for k in unknown)}")
    if ("S" in doc) == ("B" in doc):
        raise RobotError(f"{what}: give exactly one of \"S\" (space-frame axes) and \"B\" (body-frame axes)")
    form = "S" if "S" in doc else "B"
    rname = robot_name(name if name is not None else doc.get("name"), f"{what}: \"name\"")
    frame = check_name(doc.get("frame"), f"{what}: \"frame\"")
    joints = doc.get("joints")
    if not isinstance(joints, list) or not joints:
        raise RobotError(f"{what}: \"joints\" must be a non-empty list of names")
    check_names(joints, f"{what}: \"joints\"")
    if len(set(joints)) != len(joints) or frame in joints:
        raise RobotError(f"{what}: \"joints\" and \"frame\" must be distinct names")
    axes = _matrix(doc[form], len(joints), 6, f"{what}: \"{form}\" (one row (w, v) per joint)")
    Mf = _matrix(doc.get("M"), 4, 4, f"{what}: \"M\"")
    R = [row[:3] for row in Mf[:3]]
    if Mf[3] != [0.0, 0.0, 0.0, 1.0] or any(
            abs(sum(R[k][i] * R[k][j] for k in range(3)) - (i == j)) > 1e-9 for i in range(3) for j in range(3)) \
            or _det(R) < 0:
        raise RobotError(f"{what}: \"M\" is not a rigid transformation (orthonormal R, det 1, last row 0 0 0 1)")
    links = ["base"] + list(joints) + ([frame] if form == "S" else [])
    if form == "B":
        links = ["base"] + list(joints[:-1]) + [frame]  # the last joint carries the frame itself
    if len(set(links)) != len(links):
        raise RobotError(f"{what}: the name \"base\" is taken by the root")
    home = dict(xyz=tuple(row[3] for row in Mf[:3]), rotation=tuple(map(tuple, R)), label="M")
    specs = []
    for i, (jn, row) in enumerate(zip(joints, axes)):
        # B: the frame's home pose M comes before the first joint; S: every axis is already in
        # the frame of the product before it (origin I)
        origin = home if form == "B" and i == 0 else dict(rotation=_I)
        specs.append(JointSpec(jn, "screw", links[i], links[i + 1], axis=tuple(row), **origin))
    if form == "S":
        specs.append(JointSpec("M", "fixed", links[-2], links[-1], **home))
    inertials = None
    if "inertials" in doc:  # each link's pose at q = 0: the origins composed (joints at 0)
        poses = {links[0]: np.eye(4)}
        for s in specs:
            O = np.eye(4)
            O[:3, :3], O[:3, 3] = np.array(s.rotation, dtype=float), np.array(s.xyz, dtype=float)
            poses[s.child] = poses[s.parent] @ O
        inertials = poe_block(doc["inertials"], links, poses, what)
    return assemble(rname, links, specs, what, f"PoE description of robot {rname} ({form} axes)", listed=[links[-1]],
                    inertials=inertials)


_I = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _det(R) -> float:
    return (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0])
            + R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]))
