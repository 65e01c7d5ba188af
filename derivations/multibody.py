r"""A fixed-base tree of rigid bodies for the dynamics recursions, in the chapter's terms.

Body i (0 … N−1, parents before children) is a moving link: the joint that carries it moves it
relative to its parent λ(i) (another body, or the fixed root, λ = −1) by

    L_i = H_i^{λ(i)} = O_i exp([X_i] θ_i),   θ_i = a_i q_{k(i)} + b_i,

with O_i a constant transform (the joint's origin, links fixed in between composed into it), X_i a
unit screw axis (ω, v) in the joint's frame (eq. 4.6; Prop. 5's order) and θ_i an affine function
of one coordinate (a mimic joint: a_i, b_i its multiplier and offset). Body i's frame Ψ_i is the
child frame of its joint; exp([X]θ) leaves X fixed, so X_i is also the axis in Ψ_i, and the body
twist of link i is T_i = Ad_{L_i⁻¹} T_{λ(i)} + X_i θ̇_i. Its inertia (:class:`.SpatialInertia`) is
in Ψ_i, with every link rigidly attached to it lumped in.

:class:`JointMotion` carries what the recursions do with L_i, each in two stages (the constant O,
and the joint's own motion E = exp([X]θ)), so that a constant stage with exact zeros and ones
costs nothing and a joint about a coordinate axis mixes only two entries of each vector:

* ``twist_to_child(T)``:   Ad_{L⁻¹} T = Ad_{E⁻¹} Ad_{O⁻¹} T (eq. 4.8),
* ``twist_to_parent(T)``:  Ad_L T = Ad_O Ad_E T,
* ``wrench_to_parent(W)``: Ad_{L⁻¹}ᵀ W = Ad_{O⁻¹}ᵀ Ad_{E⁻¹}ᵀ W (eq. 4.10: W^λ = Ad_{H_λ^i}ᵀ W^i),
* ``inertia_to_parent(G)``: Ad_{L⁻¹}ᵀ G Ad_{L⁻¹} (:meth:`.SpatialInertia.transformed`),
* ``stages``: the (R, p) of O and of E, for the classical-acceleration step of :mod:`.rnea`.

The recursions (:mod:`.rnea`, :mod:`.crba`, :mod:`.coriolis`) use nothing else of a joint, so a
proof can run them on other objects with the same operations (claims in :mod:`.claims.dynamics`
run them in the root frame, where every transport is the identity), and lemmas prove the blockwise
forms equal the matrices.

Steps. Each recursion passes every per-link result (a twist, a wrench, a composite inertia) through
``step(name, matrix) -> matrix``. The default, :func:`inline`, returns the matrix itself (claims see
plain expressions); the generator's step binds the entries to new symbols, so no expression is
deeper than one link's step and the generated code has one block per link.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import sympy as sp

from . import chain, se3
from .chain import product as _mul
from .spatial_inertia import SpatialInertia

Matrix = sp.Matrix
Step = Callable[[str, Matrix], Matrix]


def inline(name: str, M: Matrix) -> Matrix:
    """The default step: the expressions themselves (claims, small chains)."""
    return M


def twist_to_child(H: Matrix, T: Matrix) -> Matrix:
    """Ad_{H⁻¹} T = (Rᵀ ω, Rᵀ (v + ω × p)) for H = (R, p): a twist in the parent's frame expressed in
    the child's, H the child's pose in the parent (eq. 4.8 with H⁻¹ after Prop. 3), blockwise."""
    R, p = se3.rotation(H), se3.translation(H)
    w, v = T[:3, 0], T[3:, 0]
    return Matrix.vstack(_mul(R.T, w), _mul(R.T, v + w.cross(p)))


def twist_to_parent(H: Matrix, T: Matrix) -> Matrix:
    """Ad_H T = (R ω, p × (R ω) + R v): a twist in the child's frame expressed in the parent's
    (eq. 4.8), blockwise."""
    R, p = se3.rotation(H), se3.translation(H)
    Rw = _mul(R, T[:3, 0])
    return Matrix.vstack(Rw, p.cross(Rw) + _mul(R, T[3:, 0]))


def wrench_to_parent(H: Matrix, W: Matrix) -> Matrix:
    """Ad_{H⁻¹}ᵀ W = (R τ + p × (R F), R F) for H = (R, p): a wrench (τ, F) in the child's frame
    expressed in the parent's (eq. 4.10, W^λ = Ad_{H_λ^i}ᵀ W^i with H_λ^i = H⁻¹), blockwise."""
    R, p = se3.rotation(H), se3.translation(H)
    tau, F = W[:3, 0], W[3:, 0]
    RF = _mul(R, F)
    return Matrix.vstack(_mul(R, tau) + p.cross(RF), RF)


@dataclass(frozen=True)
class JointMotion:
    """The joint of one body at given (θ, cos θ, sin θ): L = O exp([X] θ) (module docstring)."""

    origin: Matrix  # O, 4×4, exact constants
    axis: Matrix  # X = (ω, v), a unit screw in the joint's frame
    theta: sp.Expr
    c: sp.Expr | None = None  # cos θ, sin θ (default: of θ)
    s: sp.Expr | None = None
    exp: Matrix = field(init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "exp", chain.joint_exp(self.axis, self.theta, self.c, self.s))

    @property
    def stages(self) -> tuple[tuple[Matrix, Matrix], tuple[Matrix, Matrix]]:
        """((R_O, p_O), (R_E, p_E)): L = O E, parent side first."""
        O, E = self.origin, self.exp
        return (se3.rotation(O), se3.translation(O)), (se3.rotation(E), se3.translation(E))

    def pose(self) -> Matrix:
        """L = O exp([X] θ), the body's pose in its parent's frame."""
        return chain.product(self.origin, self.exp)

    def twist_to_child(self, T: Matrix) -> Matrix:
        return twist_to_child(self.exp, twist_to_child(self.origin, T))

    # Toward the parent the joint's stage comes first and the constant one second; ``bind`` (a
    # step) names the joint stage's entries, sums in cos θ and sin θ, which the constant stage's
    # products would otherwise distribute a number into, one copy per product.
    def twist_to_parent(self, T: Matrix, bind=None) -> Matrix:
        return twist_to_parent(self.origin, _bound(twist_to_parent(self.exp, T), bind))

    def wrench_to_parent(self, W: Matrix, bind=None) -> Matrix:
        return wrench_to_parent(self.origin, _bound(wrench_to_parent(self.exp, W), bind))

    def rotation_to_parent(self, x: Matrix, bind=None) -> Matrix:
        """R_O R_E x: a free vector (no point attached) in the parent's axes."""
        (RO, _), (RE, _) = self.stages
        return _mul(RO, _bound(_mul(RE, x), bind))

    def inertia_to_parent(self, G: SpatialInertia, bind=None) -> SpatialInertia:
        (RO, pO), (RE, pE) = self.stages
        inner = G.transformed(RE, pE)
        if bind is not None:
            inner = SpatialInertia.from_entries(bind(Matrix(inner.entries())))
        return inner.transformed(RO, pO)


def _bound(M: Matrix, bind) -> Matrix:
    return M if bind is None else bind(M)


@dataclass(frozen=True)
class Body:
    """One moving link (module docstring): parent body (−1: the root), joint origin O and axis X,
    θ = scale q[coordinate] + offset, and the link's spatial inertia in its own frame."""

    name: str
    parent: int
    origin: Matrix
    axis: Matrix
    coordinate: int
    inertia: SpatialInertia
    scale: sp.Expr = sp.Integer(1)
    offset: sp.Expr = sp.Integer(0)


@dataclass(frozen=True)
class RigidBodyTree:
    """The moving bodies of a fixed-base tree, parents before children, over n coordinates."""

    bodies: tuple[Body, ...]
    n: int

    def __post_init__(self):
        for i, b in enumerate(self.bodies):
            if not -1 <= b.parent < i:
                raise ValueError(f"tree: body {b.name} has parent {b.parent}, not an earlier body")
            if not 0 <= b.coordinate < self.n:
                raise ValueError(f"tree: body {b.name} follows coordinate {b.coordinate}, not one of {self.n}")

    @property
    def N(self) -> int:
        return len(self.bodies)

    def parent(self, i: int) -> int:
        return self.bodies[i].parent

    def axis(self, i: int) -> Matrix:
        return self.bodies[i].axis

    def inertia(self, i: int):
        return self.bodies[i].inertia

    def rate(self, i: int, x: Matrix) -> sp.Expr:
        """θ̇_i (or θ̈_i) from the coordinates' rates x: a_i x[k(i)]."""
        b = self.bodies[i]
        return x[b.coordinate] if b.scale == 1 else b.scale * x[b.coordinate]

    def theta(self, i: int, q: Matrix) -> sp.Expr:
        return self.rate(i, q) + self.bodies[i].offset

    def motions(self, q: Matrix, cos_sin=None) -> list[JointMotion]:
        """Every joint's :class:`JointMotion` at q (``cos_sin``: (c, s) per body instead of cos θ, sin θ)."""
        out = []
        for i, b in enumerate(self.bodies):
            c, s = cos_sin[i] if cos_sin is not None else (None, None)
            out.append(JointMotion(b.origin, b.axis, self.theta(i, q), c, s))
        return out

    def children(self, i: int) -> list[int]:
        return [j for j, b in enumerate(self.bodies) if b.parent == i]

    def path(self, i: int) -> list[int]:
        """The bodies from the root's child down to i (i last)."""
        out = []
        while i >= 0:
            out.append(i)
            i = self.bodies[i].parent
        return out[::-1]

    def per_coordinate(self, per_body: Matrix) -> Matrix:
        """τ_k = Σ a_i τ_i over the bodies following coordinate k: the coordinates' torques from the
        joints' (virtual work, τ = Aᵀ τ_all for θ = A q + b)."""
        out = [sp.S.Zero] * self.n
        for i, b in enumerate(self.bodies):
            out[b.coordinate] += per_body[i] if b.scale == 1 else b.scale * per_body[i]
        return Matrix(out)

    def per_coordinate_matrix(self, per_body: Matrix) -> Matrix:
        """M_kl = Σ a_i a_j M_all[i, j]: Aᵀ M_all A (for a matrix of joint quantities)."""
        out = sp.zeros(self.n, self.n)
        for i, bi in enumerate(self.bodies):
            for j, bj in enumerate(self.bodies):
                e = per_body[i, j]
                if e == 0:
                    continue
                a = bi.scale * bj.scale
                out[bi.coordinate, bj.coordinate] += e if a == 1 else a * e
        return out


def from_moving(moving, joints) -> RigidBodyTree:
    """The tree of :func:`.inertia.moving`'s moving links: body k is moving joint k, with ``joints``
    the mechanism's movable joints in the same (tree) order, each giving its coordinate, multiplier
    and offset; the body's spatial inertia from its lumped :class:`.inertia.Inertial`."""
    bodies = []
    for k, (j, body) in enumerate(zip(joints, moving.bodies)):
        G = SpatialInertia.from_com(body.mass, body.com, body.inertia)
        bodies.append(Body(j.name, moving.parents[k], moving.origins[k], moving.axes[k], j.coordinate, G,
                           j.scale, j.offset))
    n = 1 + max((j.coordinate for j in joints), default=-1)
    return RigidBodyTree(tuple(bodies), n)


__all__ = ["Step", "inline", "twist_to_child", "twist_to_parent", "wrench_to_parent", "JointMotion",
           "Body", "RigidBodyTree", "from_moving"]
