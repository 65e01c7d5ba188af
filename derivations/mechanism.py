r"""A mechanism: a tree of links carried by joints, its independent coordinates and the mimic map.

The model every robot algorithm reads (the tree evaluator :mod:`.tree`, the kernels, the dynamics),
built by a description reader (``screwgen.codegen.robots``), never by hand-parsing text here.

Links are in tree order: a link's parent comes before it, ``links[0]`` is the root. Each link but
the root is carried by one :class:`Joint`: its origin O (a constant 4×4 transform from the parent
link's frame to the joint's frame, exact SymPy constants), a unit screw axis X = (ω, v) in the
joint's frame (|ω| = 1 for a revolute or helical joint, ω = 0 and |v| = 1 for a prismatic one;
``None`` for a fixed joint), and its angle θ = a q_k + b of the independent coordinate q_k. So
the child's pose is H_child = H_parent O exp([X] θ) (:mod:`.chain`), and every movable joint's
angle is affine in q: q_all = A q + b (the mimic map, :meth:`Mechanism.affine`). Each coordinate
has its :class:`Limits` (position, velocity, effort), as the description gives them.

A link may carry an :class:`Inertial` (mass, centre of mass, rotational inertia), as the
description gives it; the kinematics do not read it.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field

import sympy as sp


class MechanismError(ValueError):
    """A mechanism that cannot become code; the message names the element."""


@dataclass(frozen=True)
class Inertial:
    """A link's mass properties as the description writes them.

    ``com`` is the centre of mass in the link's frame. ``inertia`` is the symmetric 3×3 rotational
    inertia about the centre of mass, written in the axes ``axes``: the columns of ``axes`` are
    those axes in the link's frame (URDF: the rotation of ``<inertial><origin rpy>``, the identity
    when it is omitted). :meth:`inertia_in_link` gives R I Rᵀ, the same tensor in the link's axes.
    Plain floats, as read; nothing here checks that they are physical."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]  # 3x3, about the centre of mass, in ``axes``
    axes: tuple[tuple[float, float, float], ...] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

    def inertia_in_link(self) -> tuple[tuple[float, float, float], ...]:
        """R I Rᵀ with R = ``axes``: the tensor about the centre of mass in the link's axes."""
        R, Ic = self.axes, self.inertia
        RI = [[sum(R[i][k] * Ic[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        return tuple(tuple(sum(RI[i][k] * R[j][k] for k in range(3)) for j in range(3)) for i in range(3))


@dataclass(frozen=True)
class Limits:
    """One coordinate's limits as the description gives them, in q's units (rad or m, per second;
    N m or N): position ``lower`` ≤ q ≤ ``upper`` (±inf for a continuous joint, or where the
    description gives none), ``velocity`` and ``effort`` bounds on |q̇| and |τ| (inf where none)."""

    lower: float = -math.inf
    upper: float = math.inf
    velocity: float = math.inf
    effort: float = math.inf

    @property
    def continuous(self) -> bool:
        """No position limit at all (a continuous joint)."""
        return self.lower == -math.inf and self.upper == math.inf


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
class Mechanism:
    name: str  # the identifier used as C prefix and target name
    links: tuple[str, ...]  # tree order: a link's parent comes before it; links[0] is the root
    joints: tuple[Joint | None, ...]  # joints[i] carries links[i]; None for the root
    coordinates: tuple[str, ...]  # the independent joint coordinates, q order
    limits: tuple[Limits, ...]  # per coordinate, q order
    listed: tuple[int, ...]  # the links fk returns, in order
    notes: tuple[str, ...] = ()  # what the reader snapped or merged (for generated comments)
    source: str = ""  # plain description of where it came from (never raw file text)
    mimics: tuple[str, ...] = field(default=())  # names of the mimic joints, in tree order
    inertials: tuple[Inertial | None, ...] = ()  # inertials[i] of links[i] (empty: none given)

    @property
    def n(self) -> int:
        return len(self.coordinates)

    def link_index(self, name: str) -> int:
        try:
            return self.links.index(name)
        except ValueError:
            close = difflib.get_close_matches(str(name), self.links, n=3, cutoff=0.6)
            hint = (f"did you mean {' or '.join(close)}?" if close else
                    "frames are the links: " + ", ".join(self.links[:20])
                    + (f" and {len(self.links) - 20} more" if len(self.links) > 20 else ""))
            raise MechanismError(f"robot {self.name}: no link or frame named {name!r}; {hint}") from None

    def tips(self) -> tuple[str, ...]:
        """The links at the tips of the tree (no child), in tree order."""
        parents = {j.parent for j in self.joints if j is not None}
        return tuple(ln for i, ln in enumerate(self.links) if i not in parents)

    def coordinate_joint(self, k: int) -> Joint:
        """The joint that is coordinate k (not a mimic of it)."""
        return next(j for j in self.joints if j is not None and j.name == self.coordinates[k]
                    and j.coordinate == k)

    def sampling_ranges(self) -> tuple[tuple[float, float], ...]:
        """Per coordinate, a finite range valid q are drawn from (tests, benchmarks): its limits
        where they are finite and not empty, else one turn, (-π, π), or for a prismatic joint 1 m."""
        out = []
        for k, lim in enumerate(self.limits):
            if math.isfinite(lim.lower) and math.isfinite(lim.upper) and lim.lower < lim.upper:
                out.append((lim.lower, lim.upper))
            elif all(w == 0 for w in self.coordinate_joint(k).axis[:3]):  # a prismatic joint: ω = 0
                out.append((-1.0, 1.0))
            else:
                out.append((-math.pi, math.pi))
        return tuple(out)

    def inertial(self, link: int) -> Inertial | None:
        return self.inertials[link] if self.inertials else None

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
