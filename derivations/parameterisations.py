"""Parameterisations in which the chapter's identities become rational-function identities.

Proofs are made of these (DESIGN, "Claims"): a rotation from an *unnormalised* quaternion
q = (a, b, c, d), R(q) = M(q) / |q|², is exactly orthogonal with det 1 for every q ≠ 0, and every
rotation is R(q) for some q; so an identity over SO(3) holds iff a rational function of q cancels
to zero. A rate at an instant uses independent symbols q̇ and the chain rule Ṙ = Σ ∂R/∂q_k q̇_k
(every differentiable R(t) lifts to a differentiable q(t)). Translations p and their rates ṗ are
plain symbols. Planar rotations use cosine/sine symbols (c, s) reduced modulo c² + s² − 1.

Exact numbers for counterexamples: :func:`rot_z` (a rotation about z by an exact angle).
"""
from __future__ import annotations

import sympy as sp

from . import se3, so3

Matrix = sp.Matrix


def symbols(name: str, n: int) -> tuple[sp.Symbol, ...]:
    """n real symbols ``name0 … name{n-1}``."""
    return sp.symbols(f"{name}0:{n}", real=True)


def vector(name: str, n: int = 3) -> Matrix:
    """A generic real n-vector."""
    return Matrix(symbols(name, n))


def quaternion(name: str = "q") -> tuple[sp.Symbol, ...]:
    """Four real symbols (a, b, c, d): an unnormalised quaternion a + b i + c j + d k."""
    return symbols(name, 4)


def rotation_from_quaternion(q) -> Matrix:
    """R(q) = M(q) / |q|², orthogonal with det 1 for every q ≠ 0 (a rational function of q)."""
    a, b, c, d = q
    n = a**2 + b**2 + c**2 + d**2
    M = Matrix([[a**2 + b**2 - c**2 - d**2, 2 * (b * c - a * d), 2 * (b * d + a * c)],
                [2 * (b * c + a * d), a**2 - b**2 + c**2 - d**2, 2 * (c * d - a * b)],
                [2 * (b * d - a * c), 2 * (c * d + a * b), a**2 - b**2 - c**2 + d**2]])
    return M / n


def rate(expr: Matrix, coords, coords_dot) -> Matrix:
    """The time rate of ``expr(coords)`` along coords(t) with coords'(t) = coords_dot (chain rule)."""
    out = sp.zeros(*expr.shape)
    for x, xd in zip(coords, coords_dot):
        out += expr.diff(x) * xd
    return out


def rotation(name: str = "q") -> Matrix:
    """A generic rotation R(q)."""
    return rotation_from_quaternion(quaternion(name))


def rotation_jet(name: str = "q") -> tuple[Matrix, Matrix]:
    """A generic rotation R(q(t)) and its rate Ṙ at one instant (q, q̇ independent symbols)."""
    q, qd = quaternion(name), quaternion(name + "d")
    R = rotation_from_quaternion(q)
    return R, rate(R, q, qd)


def quaternion_product(p, q) -> tuple:
    """The Hamilton product p ⊗ q of quaternions (a, b, c, d) = a + b i + c j + d k."""
    a1, b1, c1, d1 = p
    a2, b2, c2, d2 = q
    return (a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
            a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
            a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
            a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2)


def quaternion_rate(q, w_body) -> tuple:
    """q̇ = ½ q ⊗ (0, ω): the quaternion rate of body angular velocity ω (claim so3:rate)."""
    h = sp.Rational(1, 2)
    return tuple(h * x for x in quaternion_product(q, (0, *w_body)))


def rotation_jet_omega(name: str = "q") -> tuple[Matrix, Matrix, Matrix]:
    """A generic rotation R(q) and its rate Ṙ = R ω̃ at one instant, ω ∈ R³ independent symbols
    (the rate of q̇ = ½ q ⊗ (0, ω), claim so3:rate; every rate is of this form, prop:2).
    Returns (R, Ṙ, ω)."""
    R = rotation_from_quaternion(quaternion(name))
    w = vector(name + "w")
    return R, R * so3.hat(w), w


def homogeneous(name: str = "h") -> Matrix:
    """A generic H = [[R(q), p], [0, 1]] ∈ SE(3) (q, p symbols named after ``name``)."""
    return se3.from_rp(rotation(name + "q"), vector(name + "p"))


def homogeneous_jet(name: str = "h") -> tuple[Matrix, Matrix]:
    """A generic H(t) ∈ SE(3) and its rate Ḣ = [[Ṙ, ṗ], [0, 0]] at one instant, Ṙ = R ω̃ with ω
    and ṗ independent symbols (see :func:`rotation_jet_omega`)."""
    R, R_dot, _ = rotation_jet_omega(name + "q")
    H = se3.from_rp(R, vector(name + "p"))
    H_dot = sp.zeros(4, 4)
    H_dot[:3, :3] = R_dot
    H_dot[:3, 3] = vector(name + "pd")
    return H, H_dot


def twist(name: str = "t") -> Matrix:
    """A generic twist (ω, v) ∈ R⁶."""
    return vector(name, 6)


def rot_z(theta) -> Matrix:
    """The exact rotation about z by ``theta`` (for counterexamples, e.g. ``sp.pi / 2``)."""
    c, s = sp.cos(theta), sp.sin(theta)
    return Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rot_z_rate(theta, theta_dot=1) -> Matrix:
    """d/dt Rz(θ(t)) at θ = ``theta`` with θ̇ = ``theta_dot``: θ̇ ẑ^ Rz(θ)."""
    return theta_dot * so3.hat(Matrix([0, 0, 1])) * rot_z(theta)


def planar_rotation(c, s) -> Matrix:
    """[[c, −s], [s, c]], a planar rotation when c² + s² = 1 (see :data:`unit_circle`)."""
    return Matrix([[c, -s], [s, c]])


def unit_circle(c, s) -> sp.Expr:
    """The constraint polynomial c² + s² − 1 of a planar rotation."""
    return c**2 + s**2 - 1


def embed_planar(R2: Matrix) -> Matrix:
    """diag(R2, 1): a planar rotation as the rotation about z it is in SO(3)."""
    R = sp.eye(3)
    R[:2, :2] = R2
    return R
