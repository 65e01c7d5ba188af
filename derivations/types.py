"""What a derivation's arguments and results are: a shape, entries fixed by the math, and a meaning.

A derivation's signature is its kernel's specification (wrenfold's habit):
``def act(H: SE3, p: Vec3) -> Vec3``. The annotations are plain data and change nothing when a
claim calls the function on a parameterised instance; the kernel registry
(:mod:`screwgen.codegen.model.registry`, which re-exports this module as
:mod:`screwgen.codegen.model.types`) reads them to build the kernel.

Shape
    Every type stores row-major, and the C and NumPy backends read and write the whole array (an
    SE(3) element is 16 numbers even though its last row is fixed). Fixed entries are what make
    homogeneous matrices cheap: the last row of ``SE3`` is (0, 0, 0, 1) and that of ``se3`` (a
    twist in matrix form) is (0, 0, 0, 0). A fixed entry of an input is a constant in the
    derivation and is never read; a fixed entry of an output is written as the constant, and the
    registry checks that the derivation really produces it. ``SO3`` is a plain 3x3 (no entry of a
    rotation is fixed).
Meaning (``kind``)
    What a valid value is, for whoever draws inputs (``screwgen.codegen.support.samples``): a rotation
    (``SO3``), a rigid transform (``SE3``), an element of so(3) or se(3) in matrix form, an angular
    vector ω (``Angular``: an angular velocity or a rotation vector), a twist (ω, v), a wrench
    (τ, F), a point or any vector, a scalar, or any matrix. It never changes the generated code.
Robots
    ``JointVector(n, lower, upper)`` is a mechanism's joint coordinates q, each within its range
    [lower_i, upper_i] (finite: where a joint has no limit, the range a sampler draws from, a full
    turn), ``CosSinVector(revolute, lower, upper)`` the same coordinates given by the cosine and sine
    of each revolute one (two entries, cos q_k then sin q_k) and by q_k itself for the others (one
    entry), in q order, and ``Poses(count)`` a stack of ``count`` rigid transforms (4·count rows,
    each last row (0, 0, 0, 1); NumPy (count, 4, 4)).
Rates
    ``Rate("R")`` is the time derivative of the argument named ``R``: the registry binds it to the
    rate type of R's group, ``SO3Rate`` (Ṙ = ω̃ R, a plain 3x3) or ``SE3Rate`` (Ḣ = T̃ H, last
    row (0, 0, 0, 0)), so a rate is always drawn consistent with the value it is the rate of.
    ``SO3Rate.of("R")`` and ``SE3Rate.of("H")`` say the same with the group written out.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import sympy as sp

#: The meanings a shape can carry (``Shape.kind``).
KINDS = ("matrix", "vector", "scalar", "rotation", "pose", "so3", "se3", "angular", "twist",
         "wrench", "rate", "joints", "joints_cs", "poses")


@dataclass(frozen=True)
class Shape:
    """A row-major array type: ``rows`` x ``cols`` (a vector has cols == 1, a scalar is 1 x 1).

    ``kind`` is what a valid value is (:data:`KINDS`); ``rate_of`` names the argument a rate is the
    time derivative of (a ``Rate`` before the registry binds it has no rows or columns yet)."""

    name: str
    rows: int
    cols: int
    fixed: tuple[tuple[int, int, int], ...] = field(default=())  # (i, j, value)
    scalar: bool = False
    vector: bool = False
    kind: str = "matrix"
    rate_of: str | None = None

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"shape {self.name}: unknown kind {self.kind!r} (one of {', '.join(KINDS)})")

    @property
    def size(self) -> int:
        return self.rows * self.cols

    @property
    def numpy_shape(self) -> tuple[int, ...]:
        """The trailing axes in NumPy: () for a scalar, (n,) for a vector, (r, c) for a matrix."""
        if self.scalar:
            return ()
        if self.vector:
            return (self.rows,)
        return (self.rows, self.cols)

    @property
    def bound(self) -> bool:
        """False only for a ``Rate`` whose group is not known yet (its rows and cols are 0)."""
        return self.rows > 0

    def fixed_value(self, i: int, j: int):
        for fi, fj, v in self.fixed:
            if (fi, fj) == (i, j):
                return sp.Integer(v)
        return None

    def of(self, argument: str) -> Shape:
        """This rate type, as the time derivative of the argument named ``argument``."""
        if self.kind != "rate":
            raise ValueError(f"{self.name} is not a rate type: only a rate is the rate of an argument")
        return replace(self, rate_of=argument)

    def __repr__(self) -> str:
        return self.name if self.rate_of is None else f"{self.name}.of({self.rate_of!r})"


def Mat(rows: int, cols: int, name: str | None = None, last_row: tuple[int, ...] | None = None,
        kind: str = "matrix") -> Shape:
    fixed = ()
    if last_row is not None:
        if len(last_row) != cols:
            raise ValueError(f"last_row must have {cols} entries")
        fixed = tuple((rows - 1, j, int(v)) for j, v in enumerate(last_row))
    return Shape(name or f"Mat{rows}x{cols}", rows, cols, fixed, kind=kind)


def Vec(n: int, name: str | None = None, kind: str = "vector") -> Shape:
    return Shape(name or f"Vec{n}", n, 1, vector=True, kind=kind)


def Rate(of: str) -> Shape:
    """The time derivative of the argument named ``of`` (an SO3 or SE3 argument declared before it);
    the registry gives it the shape of that group's rate, ``SO3Rate`` or ``SE3Rate``."""
    if not isinstance(of, str) or not of:
        raise ValueError(f"Rate(of=...) names the argument it is the rate of, got {of!r}")
    return Shape("Rate", 0, 0, kind="rate", rate_of=of)


Scalar = Shape("Scalar", 1, 1, scalar=True, kind="scalar")
Vec3 = Vec(3, "Vec3")
Vec6 = Vec(6, "Vec6")
Mat3 = Mat(3, 3, "Mat3")
Mat4 = Mat(4, 4, "Mat4")
Mat6 = Mat(6, 6, "Mat6")
Mat3x6 = Mat(3, 6, "Mat3x6")
#: A rotation R_i^j ∈ SO(3) (eq. 4.1): orthonormal, det 1; a plain 3x3, no entry fixed.
SO3 = Mat(3, 3, "SO3", kind="rotation")
#: A homogeneous transformation (eq. 4.4): last row (0, 0, 0, 1), not read, always written.
SE3 = Mat(4, 4, "SE3", last_row=(0, 0, 0, 1), kind="pose")
#: An element of so(3) in matrix form, w̃ (Table 4.1): skew-symmetric.
so3 = Mat(3, 3, "so3", kind="so3")
#: An element of se(3) in matrix form, T̃ = [[ω̃, v], [0, 0]] (eq. 4.6): last row (0, 0, 0, 0).
se3 = Mat(4, 4, "se3", last_row=(0, 0, 0, 0), kind="se3")
#: An angular vector ω: an angular velocity (eq. 4.2) or a rotation vector (exp, log), radians.
Angular = Vec(3, "Angular", kind="angular")
#: A twist T = (ω, v), angular first (Prop. 5).
Twist = Vec(6, "Twist", kind="twist")
#: A wrench W = (τ, F) (Prop. 6), stored as 6 numbers.
Wrench = Vec(6, "Wrench", kind="wrench")
#: The time rate Ṙ = ω̃ R of a rotation: a plain 3x3 (``SO3Rate.of("R")``).
SO3Rate = Mat(3, 3, "SO3Rate", kind="rate")
#: The time rate Ḣ = T̃ H of an SE(3) element: last row (0, 0, 0, 0) (``SE3Rate.of("H")``).
SE3Rate = Mat(4, 4, "SE3Rate", last_row=(0, 0, 0, 0), kind="rate")



@dataclass(frozen=True)
class _JointVector(Shape):
    lower: tuple[float, ...] = ()
    upper: tuple[float, ...] = ()

    def __post_init__(self):
        super().__post_init__()
        if not (len(self.lower) == len(self.upper) == self.rows) or not all(
                math.isfinite(a) and math.isfinite(b) and a <= b for a, b in zip(self.lower, self.upper)):
            raise ValueError(f"shape {self.name}: a finite range lower <= upper for each of the {self.rows} "
                             "coordinates")


def JointVector(n: int, lower, upper, name: str | None = None) -> Shape:
    """A mechanism's n joint coordinates q (a vector), coordinate i within [lower[i], upper[i]]."""
    return _JointVector(name or f"Joints{n}", n, 1, vector=True, kind="joints",
                        lower=tuple(float(x) for x in lower), upper=tuple(float(x) for x in upper))


@dataclass(frozen=True)
class _CosSinVector(_JointVector):
    revolute: tuple[bool, ...] = ()

    def __post_init__(self):
        if len(self.revolute) != len(self.lower) or self.rows != len(self.lower) + sum(self.revolute):
            raise ValueError(f"shape {self.name}: two entries per revolute coordinate, one per other")
        Shape.__post_init__(self)

    @property
    def text(self) -> str:
        return (f"{self.rows}-vector: per coordinate in q order (cos q_k, sin q_k) if revolute, else q_k "
                f"({sum(self.revolute)} revolute of {len(self.revolute)})")


def CosSinVector(revolute, lower, upper, name: str | None = None) -> Shape:
    """A mechanism's coordinates given as (cos q_k, sin q_k) for each ``revolute[k]`` and as q_k for
    the others, in q order (2 + 2 + 1 + ... entries); q_k drawn within [lower[k], upper[k]]."""
    revolute = tuple(bool(r) for r in revolute)
    m = len(revolute) + sum(revolute)
    return _CosSinVector(name or f"CosSin{m}", m, 1, vector=True, kind="joints_cs",
                         lower=tuple(float(x) for x in lower), upper=tuple(float(x) for x in upper),
                         revolute=revolute)


@dataclass(frozen=True)
class _Poses(Shape):
    count: int = 1

    @property
    def numpy_shape(self) -> tuple[int, ...]:
        return (self.count, 4, 4)

    @property
    def text(self) -> str:
        return f"{self.count} poses 4x4 one after the other, row-major, each last row fixed (0 0 0 1)"


def Poses(count: int) -> Shape:
    """``count`` poses (eq. 4.4) stacked: 4·count rows of 4, each last row fixed (0, 0, 0, 1)."""
    fixed = tuple((4 * i + 3, c, v) for i in range(count) for c, v in enumerate((0, 0, 0, 1)))
    return _Poses(f"SE3x{count}", 4 * count, 4, fixed, kind="poses", count=count)


#: The rate type of each group a rate can be bound to, by the group's kind.
RATE_OF_KIND = {"rotation": SO3Rate, "pose": SE3Rate}

__all__ = ["KINDS", "Shape", "Mat", "Vec", "Rate", "Scalar", "Vec3", "Vec6", "Mat3", "Mat4", "Mat6",
           "Mat3x6", "SO3", "SE3", "so3", "se3", "Angular", "Twist", "Wrench", "SO3Rate", "SE3Rate",
           "JointVector", "CosSinVector", "Poses", "RATE_OF_KIND"]
