"""Objects the claims are proven on, written once: generic matrices of symbols (an identity that needs
no orthogonality, proven for them, holds for every matrix), homogeneous matrices with a generic block,
translations, matrices of functions of time (for the product rule), and rotations and poses with
their rates at an instant, registered as the claims that justify them (a proof built on a rate
Ṙ = R ω̃ relies on so3:rate: every rate is of that form).
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import se3
from . import checker as ck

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


#: R(q(t)) and its general rate Ṙ (q, q̇ symbols): every differentiable rotation, as prop:2 argues.
rotation_jet = ck.statement_of("prop:2")(pz.rotation_jet)
#: R(q) and Ṙ = R ω̃ (ω symbols): every rate, by so3:rate.
rotation_jet_omega = ck.statement_of("so3:rate")(pz.rotation_jet_omega)
#: H(q, p) and Ḣ with Ṙ = R ω̃, ṗ symbols: every rate of a pose, by so3:rate.
homogeneous_jet = ck.statement_of("so3:rate")(pz.homogeneous_jet)

__all__ = ["t", "generic", "generic_homogeneous", "homogeneous", "translation", "of_t", "rotation_jet",
           "rotation_jet_omega", "homogeneous_jet"]
