"""Objects the claims are proven on, written once: generic matrices of symbols (an identity that needs
no orthogonality, proven for them, holds for every matrix), homogeneous matrices with a generic block,
translations, and matrices of functions of time (for the product rule).
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import se3

Matrix = sp.Matrix
#: Time, for claims about rates.
t = sp.Symbol("t", real=True)


def generic(name: str, rows: int = 3, cols: int = 3) -> Matrix:
    """A rows × cols matrix of independent real symbols ``name{i}{j}``."""
    return Matrix(rows, cols, lambda i, j: sp.Symbol(f"{name}{i}{j}", real=True))


def generic_homogeneous(name: str) -> Matrix:
    """[[A, b], [0, 1]] with A, b generic (no orthogonality)."""
    return se3.from_rp(generic(name), pz.vector(name + "b"))


def homogeneous(R: Matrix, p) -> Matrix:
    """[[R, p], [0, 1]] of a given rotation block and translation (a list or a column)."""
    return se3.from_rp(R, Matrix(p))


def translation(x, y, z) -> Matrix:
    """The pure translation by (x, y, z)."""
    return homogeneous(sp.eye(3), [x, y, z])


def of_t(name: str, rows: int = 4, cols: int = 4) -> Matrix:
    """A rows × cols matrix of independent functions of :data:`t`."""
    return Matrix(rows, cols, lambda i, j: sp.Function(f"{name}{i}{j}", real=True)(t))


__all__ = ["t", "generic", "generic_homogeneous", "homogeneous", "translation", "of_t"]
