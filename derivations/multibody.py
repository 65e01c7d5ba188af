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

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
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


def slide_terms(O: Matrix, x: Matrix, t, x_up: Matrix, t_up) -> tuple[Matrix, Matrix, Matrix]:
    """The three terms of the translation of D_λ⁻¹ O D, for D = Trans(t x) (the child's frame slid by
    t along its axis x) and D_λ = Trans(t_λ x_λ) (the parent's): p_O + t R_O x − t_λ x_λ; its rotation
    is R_O's (claim ``dynamics:axis-slide``)."""
    return Matrix(O[:3, 3]), t * (O[:3, :3] * x), -t_up * x_up


def _offset_zero(e: sp.Expr, scale: float) -> sp.Expr:
    """An offset entry, exactly 0 when it is a rounding residue of a cancellation (|e| within 1e-15 of
    the magnitudes summed into it: the URDF's numbers are doubles, so no geometry is that fine)."""
    return sp.S.Zero if abs(float(e)) <= 1e-15 * scale else e


def slid_along_axes(tree: RigidBodyTree, joints: Sequence, path: Sequence[int], H_F: Matrix,
                    weight: Callable[[int, int], float] = lambda k, n: 1):
    r"""(joints, H_F) with the frames of the bodies on ``path`` (root side first, a chain) slid along
    their joints' axes, so that their origins carry fewer nonzero offsets; the motion of every body
    and of F is unchanged.

    A revolute or helical joint X = (x, h x) (x ≠ 0) turns about the line through Ψ_i's origin along
    x, so the translation D_i = Trans(t_i x) commutes with its motion, exp([X]θ) D_i = D_i exp([X]θ)
    (claim ``dynamics:axis-slide``). With Ψ_i' = Ψ_i D_i, body i's pose in its parent's Ψ_λ' is
    D_λ⁻¹ O_i exp([X]θ) D_i = (D_λ⁻¹ O_i D_i) exp([X]θ): a joint with origin O_i' = D_λ⁻¹ O_i D_i,
    offset p_i' = p_i + t_i R_i x_i − t_λ x_λ, the same axis (Ad_{D⁻¹} X = X), and F at D_body⁻¹ H_F.
    The products telescope: every body's and F's pose in the root frame (D = 1 at the root) is what
    it was, so the twists, their rates and the classical accelerations of F are. A DH-like choice:
    each offset component along the joint's axis can be absorbed, and parallel consecutive axes pass
    it on to where it vanishes (UR5's shoulder offsets; 0.13585 − 0.1197 along y).

    The t_i are chosen by dynamic programming along the path over the candidate slides that zero an
    offset component (given the parent's slide) or the next one's, minimising the nonzero offset
    entries of the path and of F (each costs multiplications in every twist carried through the
    joint), an entry of the k-th offset counted ``weight(k, n)`` (n = len(path); k = n: F's); where
    the weights differ an offset moves toward the root or the tip, whose cost the caller may compare. Bodies off
    the path, a prismatic joint (x = 0) and symbolic origins keep their frames."""
    if not path or any(not e.is_number for i in path for e in joints[i].origin) or any(
            not e.is_number for e in H_F):
        return list(joints), H_F
    xs = [sp.Matrix(tree.axis(i)[:3, 0]) for i in path]
    us = [joints[i].origin[:3, :3] * xs[k] for k, i in enumerate(path)]
    ps = [sp.Matrix(joints[i].origin[:3, 3]) for i in path]
    ends = ps[1:] + [sp.Matrix(H_F[:3, 3])]  # the next offset each slide also moves

    def offset(k: int, t, t_up) -> Matrix:
        up = xs[k - 1] if k > 0 else sp.zeros(3, 1)
        terms = slide_terms(joints[path[k]].origin, xs[k], t, up, t_up)
        return Matrix([_offset_zero(sum((v[r] for v in terms), sp.S.Zero), sum(abs(float(v[r])) for v in terms))
                       for r in range(3)])

    def nonzero(p: Matrix, k: int) -> float:
        return weight(k, len(path)) * sum(1 for e in p if e != 0)

    zero = sp.S.Zero
    states = {zero: (0, ())}  # the last body's slide → (nonzero entries so far, the slides)
    for k in range(len(path)):
        new: dict = {}
        for t_up, (cost, chosen) in states.items():
            cands = {zero}
            if any(e != 0 for e in xs[k]):
                here = offset(k, zero, t_up)
                cands |= {-here[r] / us[k][r] for r in range(3) if us[k][r] != 0 and here[r] != 0}
                cands |= {ends[k][r] / xs[k][r] for r in range(3) if xs[k][r] != 0 and ends[k][r] != 0}
            for t in sorted(cands, key=lambda x: (float(x), str(x))):  # deterministic order, ties to the first
                c = cost + nonzero(offset(k, t, t_up), k)
                if t not in new or c < new[t][0]:
                    new[t] = (c, chosen + (t,))
        states = new

    def end(t) -> Matrix:  # F's offset: D_body⁻¹ H_F, the terms of slide_terms with no slide of F
        terms = slide_terms(H_F, sp.zeros(3, 1), zero, xs[-1], t)
        return Matrix([_offset_zero(sum((v[r] for v in terms), sp.S.Zero), sum(abs(float(v[r])) for v in terms))
                       for r in range(3)])

    t_last, (_, slides) = min(states.items(), key=lambda kv: kv[1][0] + nonzero(end(kv[0]), len(path)))
    out = list(joints)
    for k, i in enumerate(path):
        O = sp.Matrix(joints[i].origin)
        O[:3, 3] = offset(k, slides[k], slides[k - 1] if k > 0 else zero)
        out[i] = replace(joints[i], origin=O)
    H = sp.Matrix(H_F)
    H[:3, 3] = end(t_last)
    return out, H


def turn_into_joint(joints: Sequence, body: int, axis: Matrix, H_F: Matrix):
    r"""(joints, H_F) with F's constant turn about ``body``'s revolute joint axis moved into the joint's
    angle: if R_F = exp([x]φ) (a turn about the axis x through the body's origin, X = (x, 0)), then
    exp([X]θ) H_F = exp([X]θ) exp([X]φ) Trans(R_Fᵀ p_F) = exp([X](θ + φ)) Trans(R_Fᵀ p_F) (one-parameter
    subgroup, claim ``dynamics:turn-into-joint``): the body's frame turned by φ about its own axis, F
    a pure translation in it; every pose of F is the same. One addition to θ instead of a rotation of
    F's twists and points (Panda's hand, 45° about joint 7's axis). Unchanged otherwise: a joint with
    (c, s) given, not revolute, R_F not a turn about x (checked on the numbers, within their rounding),
    symbolic entries."""
    J = joints[body]
    R = H_F[:3, :3]
    x, v = axis[:3, 0], axis[3:, 0]
    if J.c is not None or any(e != 0 for e in v) or all(e == 0 for e in x) or R == sp.eye(3) \
            or any(not e.is_number for e in H_F):
        return list(joints), H_F
    # sin φ = x · vee((R − Rᵀ)/2), cos φ = (tr R − 1)/2 for a turn about the unit x
    sin_phi = (x[0] * (R[2, 1] - R[1, 2]) + x[1] * (R[0, 2] - R[2, 0]) + x[2] * (R[1, 0] - R[0, 1])) / 2
    cos_phi = (R[0, 0] + R[1, 1] + R[2, 2] - 1) / 2
    phi = sp.atan2(sin_phi, cos_phi)
    turn = se3.rotation(chain.joint_exp(axis, phi, sp.cos(phi), sp.sin(phi)))
    if not all(abs(float(a - b)) <= 1e-15 for a, b in zip(turn, R)):  # (a NaN of atan2(0, 0) fails too)
        return list(joints), H_F
    out = list(joints)
    out[body] = JointMotion(J.origin, J.axis, J.theta + phi)
    H = se3.from_rp(sp.eye(3), R.T * H_F[:3, 3])
    return out, H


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
           "Body", "RigidBodyTree", "slide_terms", "slid_along_axes", "turn_into_joint", "from_moving"]
