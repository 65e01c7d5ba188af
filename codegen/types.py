"""Argument and result types of a kernel: a shape, and optionally entries fixed by the math.

A kernel's signature is its specification (wrenfold's habit): ``def k(H: SE3, p: Vec3) -> Vec3``.
Every type stores row-major, and the C and NumPy backends read and write the whole array
(an SE(3) element is 16 numbers even though its last row is fixed).

Fixed entries are what make homogeneous matrices cheap: the last row of ``SE3`` is (0, 0, 0, 1)
and that of ``se3`` (a twist in matrix form) is (0, 0, 0, 0). A fixed entry of an input is a
constant in the derivation and is never read; a fixed entry of an output is written as the
constant, and the registry checks that the derivation really produces it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp


@dataclass(frozen=True)
class Shape:
    """A row-major array type: ``rows`` x ``cols`` (a vector has cols == 1, a scalar is 1 x 1)."""

    name: str
    rows: int
    cols: int
    fixed: tuple[tuple[int, int, int], ...] = field(default=())  # (i, j, value)
    scalar: bool = False
    vector: bool = False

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

    def fixed_value(self, i: int, j: int):
        for fi, fj, v in self.fixed:
            if (fi, fj) == (i, j):
                return sp.Integer(v)
        return None

    def __repr__(self) -> str:
        return self.name


def Mat(rows: int, cols: int, name: str | None = None, last_row: tuple[int, ...] | None = None) -> Shape:
    fixed = ()
    if last_row is not None:
        if len(last_row) != cols:
            raise ValueError(f"last_row must have {cols} entries")
        fixed = tuple((rows - 1, j, int(v)) for j, v in enumerate(last_row))
    return Shape(name or f"Mat{rows}x{cols}", rows, cols, fixed)


def Vec(n: int, name: str | None = None) -> Shape:
    return Shape(name or f"Vec{n}", n, 1, vector=True)


Scalar = Shape("Scalar", 1, 1, scalar=True)
Vec3 = Vec(3, "Vec3")
Vec6 = Vec(6, "Vec6")
Mat3 = Mat(3, 3, "Mat3")
Mat4 = Mat(4, 4, "Mat4")
Mat6 = Mat(6, 6, "Mat6")
Mat3x6 = Mat(3, 6, "Mat3x6")
#: A homogeneous transformation (eq. 4.4): last row (0, 0, 0, 1), not read, always written.
SE3 = Mat(4, 4, "SE3", last_row=(0, 0, 0, 1))
#: An element of se(3) in matrix form (eq. 4.6) or the rate Ḣ: last row (0, 0, 0, 0).
se3 = Mat(4, 4, "se3", last_row=(0, 0, 0, 0))
#: A 4x4 matrix whose last row is zero: the time rate of an SE(3) element.
SE3Rate = Mat(4, 4, "SE3Rate", last_row=(0, 0, 0, 0))
SO3 = Mat(3, 3, "SO3")

__all__ = ["Shape", "Mat", "Vec", "Scalar", "Vec3", "Vec6", "Mat3", "Mat4", "Mat6", "Mat3x6",
           "SE3", "se3", "SE3Rate", "SO3"]
