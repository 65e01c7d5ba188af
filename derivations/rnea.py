r"""The recursive Newton–Euler algorithm over a fixed-base tree (:mod:`.multibody`), in the chapter's
terms: link twists and their rates carried outward with Ad (eq. 4.8), wrenches carried inward with
Adᵀ (eq. 4.10), joint torques from the power pairing τ θ̇ = W (X θ̇) (Prop. 6).

Outward, for each body i with parent λ (at the fixed root T = 0 and Ṫ = (0, −g): gravity is the
root's acceleration, Featherstone's trick):

    T_i = Ad_{L_i⁻¹} T_λ + X_i θ̇_i                         (body twist of link i, Prop. 5)
    Ṫ_i = Ad_{L_i⁻¹} Ṫ_λ + X_i θ̈_i + ad_{T_i} X_i θ̇_i       (its rate, :class:`Spatial`)

and inward, the wrench the joint transmits to link i and the joint's torque:

    W_i = G_i Ṫ_i − ad_{T_i}ᵀ G_i T_i + W_i^F + Σ_{children c} Ad_{L_c⁻¹}ᵀ W_c,   τ_i = X_iᵀ W_i,

with W_i^F the wrenches the robot exerts at frames fixed to link i (as ``F_torques`` defines them,
τ = J_bᵀ W_F), carried into Ψ_i. The torques of the coordinates are τ_k = Σ a_i τ_i over the
joints that follow q_k (a mimic's multiplier).

Ṫ_i is the rate of link i's body twist: the components, in Ψ_i, of d/dt of its spatial twist
(V̇_s = Ad_H (Ṫ_b + ad_{T_b} T_b) = Ad_H Ṫ_b); at q̈ = 0 and g = 0 it is J̇_b q̇ of link i.

The torques need of a link's motion only ω, ω̇ and its origin's classical acceleration
a = v̇ + ω × v (:meth:`.SpatialInertia.newton_euler`), so :func:`inverse_dynamics` carries those
(:class:`Classical`): through a stage (R, p) of the joint's transform (:mod:`.multibody`),

    ω ↦ Rᵀ ω,   ω̇ ↦ Rᵀ ω̇,   a ↦ Rᵀ (a + U p),   U = ω̇~ + ω̃²

(the classical acceleration of the child's origin, the point p of the parent: a + ω̇ × p +
ω × (ω × p)), then the joint's own motion, X = (x, y) at rate θ̇:

    ω_i = ω' + x θ̇,   ω̇_i = ω̇' + ω_i × x θ̇ + x θ̈,   a_i = a' + y θ̈ + 2 ω_i × y θ̇ − (x × y) θ̇²,

(claim ``dynamics:classical-step``: this is :class:`Spatial`'s step read classically). It spares
each link the linear velocity v and the product ω × v: fewer operations than the twist form.

The classical acceleration of a frame's origin (what operational-space controllers use) is likewise
not a twist rate: R (v̇ + ω × v) in the root's axes, with (ω, v) the frame's body twist and
(ω̇, v̇) its rate (:func:`bias_acceleration`).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from .multibody import RigidBodyTree, Step, inline, twist_to_child, twist_to_parent, wrench_to_parent
from . import so3
from .chain import product as _mul
from .spatial_inertia import ad_apply, dot

Matrix = sp.Matrix


def _zero(x) -> bool:
    return x is None or all(e == 0 for e in x)


@dataclass(frozen=True)
class Spatial:
    """A link's motion as its body twist T = (ω, v) and its rate Ṫ, in the link's frame."""

    T: Matrix
    T_dot: Matrix

    @classmethod
    def root(cls, g: Matrix | None) -> "Spatial":
        """The fixed root: T = 0, Ṫ = (0, −g) (gravity as the root's upward acceleration)."""
        return cls(sp.zeros(6, 1), sp.zeros(6, 1) if g is None else Matrix.vstack(sp.zeros(3, 1), -Matrix(g)))

    def child(self, joint, X: Matrix, rate, accel, step: Step, i: int) -> "Spatial":
        """The child's (T, Ṫ) through ``joint`` (its ``twist_to_child``), X at θ̇ = rate, θ̈ = accel."""
        Xd = X * rate
        T = Xd if _zero(self.T) else joint.twist_to_child(self.T) + Xd
        T = step(f"T{i}", T)
        Td = sp.zeros(6, 1) if _zero(self.T_dot) else joint.twist_to_child(self.T_dot)
        if accel is not None:
            Td = Td + X * accel
        if not _zero(self.T):  # ad_{T_i} X θ̇ = ad_{Ad T_λ} X θ̇: 0 when the parent is still
            Td = Td + ad_apply(T, Xd)
        return Spatial(T, step(f"Td{i}", Td))


@dataclass(frozen=True)
class Classical:
    """A link's motion as ω, ω̇ (the angular parts of T, Ṫ), a = v̇ + ω × v, the classical
    acceleration of the link's origin, and U = ω̇~ + ω̃², the map from a point's position to its
    classical acceleration relative to the origin's (a point r of the link accelerates at a + U r),
    all in the link's axes."""

    w: Matrix
    w_dot: Matrix
    a: Matrix
    U: Matrix

    @classmethod
    def root(cls, g: Matrix | None) -> "Classical":
        z = sp.zeros(3, 1)
        return cls(z, z, z if g is None else -Matrix(g), sp.zeros(3, 3))

    @staticmethod
    def turn(w: Matrix, w_dot: Matrix) -> Matrix:
        """U = ω̇~ + ω̃² = ω̇~ + ω ωᵀ − |ω|² 1 (r ↦ ω̇ × r + ω × (ω × r))."""
        W2 = _mul(w, w.T)
        return so3.hat(w_dot) + W2 - (W2[0, 0] + W2[1, 1] + W2[2, 2]) * sp.eye(3)

    def child(self, joint, X: Matrix, rate, accel, step: Step, i: int) -> "Classical":
        """The child's (ω, ω̇, a, U) through ``joint``'s stages (module docstring)."""
        w, wd, a, U = self.w, self.w_dot, self.a, self.U
        for k, (R, p) in enumerate(joint.stages):
            if not _zero(p):
                if k > 0:  # the joint's own stage (a prismatic or helical joint moves the origin)
                    U = Classical.turn(w, wd)
                a = a + _mul(U, p)
            w, wd, a = _mul(R.T, w), _mul(R.T, wd), _mul(R.T, a)
        x, y = X[:3, 0], X[3:, 0]
        w = step(f"w{i}", w + x * rate)
        if accel is not None:
            wd = wd + x * accel
        if not _zero(x):
            wd = wd + w.cross(x * rate)
        if not _zero(y):
            if accel is not None:
                a = a + y * accel
            a = a + 2 * w.cross(y * rate) - x.cross(y) * rate**2
        wd = step(f"wd{i}", wd)
        return Classical(w, wd, step(f"a{i}", a), step(f"U{i}", Classical.turn(w, wd)))


def motions(tree: RigidBodyTree, joints: Sequence, q_dot: Matrix, q_ddot: Matrix | None, g: Matrix | None,
            form=Classical, bodies=None, step: Step = inline) -> dict:
    """Each body's motion (``form``: :class:`Classical` or :class:`Spatial`), outward from the root;
    ``q_ddot`` None means q̈ = 0, ``g`` None no gravity; ``bodies``: the subset to compute (closed
    under parents; default all)."""
    wanted = range(tree.N) if bodies is None else sorted(bodies)
    root = form.root(g)
    out: dict = {}
    for i in wanted:
        lam = tree.parent(i)
        up = root if lam < 0 else out[lam]
        accel = None if q_ddot is None else tree.rate(i, q_ddot)
        out[i] = up.child(joints[i], tree.axis(i), tree.rate(i, q_dot), accel, step, i)
    return out


def inverse_dynamics(tree: RigidBodyTree, joints: Sequence, q_dot: Matrix, q_ddot: Matrix | None,
                     g: Matrix | None, wrenches: Sequence = (), step: Step = inline, form=Classical) -> Matrix:
    """τ (n×1) with M(q) q̈ + C(q, q̇) q̇ + τ_g(q) + Σ J_bᵀ W_F = τ.

    ``q_ddot`` None: q̈ = 0 (the bias torque); ``g`` None: no gravity. ``wrenches``: (body i,
    H_F^i the frame's constant pose in Ψ_i, W_F = (τ, F) 6×1 in F's axes) for each wrench the robot
    exerts at a frame F, as ``F_torques`` defines it."""
    S = motions(tree, joints, q_dot, q_ddot, g, form=form, step=step)
    ext: dict[int, Matrix] = {}
    for i, H, W in wrenches:
        w = wrench_to_parent(H, Matrix(W))
        ext[i] = ext[i] + w if i in ext else w
    W: dict[int, Matrix] = {}
    tau = [sp.S.Zero] * tree.N
    for i in reversed(range(tree.N)):
        w = tree.inertia(i).newton_euler(S[i], step=lambda name, M, i=i: step(f"{name}{i}", M))
        if i in ext:
            w = w + ext[i]
        for c in tree.children(i):
            w = w + joints[c].wrench_to_parent(W[c], lambda M, c=c: step(f"We{c}", M))
        W[i] = step(f"W{i}", w)
        tau[i] = dot(tree.axis(i), W[i])
    return tree.per_coordinate(Matrix(tau))


def _shares_origin(joint) -> bool:
    """The joint moves its body about its parent's origin: no offset, and a turn through the origin
    (both stages translate by 0), so the body's twist is its parent's plus its own axis, at one point."""
    return all(all(e == 0 for e in p) for _, p in joint.stages)


def bias_acceleration(tree: RigidBodyTree, joints: Sequence, q_dot: Matrix, body: int, H_F: Matrix,
                      step: Step = inline, hub: bool = True) -> tuple[Matrix, Matrix, Matrix]:
    """(A_s, A_b, a) of a frame F fixed to ``body`` (H_F = (R_F, p_F) its constant pose in Ψ_body), at q̈ = 0:

    * A_b = J̇_b q̇, the rate of F's body twist (H⁻¹Ḣ = (J_b q̇)~): Ad_{H_F⁻¹} Ṫ_body;
    * A_s = J̇_s q̇, the rate of F's spatial twist (ḢH⁻¹ = (J_s q̇)~): Ad_H A_b (V̇_s = Ad_H Ṫ_b), that
      is Ad_{H_body} Ṫ_body: Ṫ_body carried to the root link by link, Ad_{H_body} = Ad_{L_1} ⋯ Ad_{L_body}
      (F's own H_F cancels: Ad_{H_F} Ad_{H_F⁻¹} = 1, so it costs nothing);
    * a, the classical acceleration of F's origin in the root's axes: R_F (v̇_b + ω_b × v_b) with
      T_b = (ω_b, v_b) F's body twist and (ω̇_b, v̇_b) = A_b, which in the body's axes is the classical
      acceleration of its point p_F, v̇ + ω̇ × p_F + ω × (v + ω × p_F) for (ω, v) = T_body and
      (ω̇, v̇) = Ṫ_body (no R_F: a free vector), rotated to the root link by link.

    With ``hub``, the last bodies of the path that turn about their parent's origin (a spherical
    wrist) are not carried one by one: in the axes of the first body h whose origin they share, each
    one's twist is its parent's plus its axis U_j θ̇_j (U_j = Ad_{R} X_j, R the rotation from the
    joint's frame to h's axes) and its rate its parent's plus ad_{T} U_j θ̇_j (the recursion of
    :class:`Spatial` with pure rotations, dynamics:frame-independence); A_s and a leave from h, and
    only Ṫ is turned out to the body's frame for A_b (p_F turned in, once, for a). Fewer rotations:
    Talos's arm 337 → 312 operations.

    Only the bodies from the root to ``body`` are visited."""
    path = tree.path(body)
    g = len(path) - 1
    while hub and g > 0 and _shares_origin(joints[path[g]]):
        g -= 1
    members = path[g + 1:]
    S = motions(tree, joints, q_dot, None, None, form=Spatial, bodies=path[:g + 1], step=step)
    T, Td = S[path[g]].T, S[path[g]].T_dot
    p = H_F[:3, 3]
    for n, j in enumerate(members):  # in the hub's axes
        U = twist_to_parent(joints[j].origin, tree.axis(j))  # the joint's own turn leaves its axis fixed
        for m in reversed(members[:n]):
            U = joints[m].twist_to_parent(U)
        Ud = step(f"hU{j}", U) * tree.rate(j, q_dot)
        Td = step(f"hTd{j}", Td + ad_apply(T, Ud))
        T = step(f"hT{j}", T + Ud)
    Tb, Tdb = T, Td
    for j in members:
        Tdb = step(f"hA{j}", joints[j].twist_to_child(Tdb))
    for j in reversed(members):
        p = step(f"hp{j}", joints[j].rotation_to_parent(p))
    Ab = twist_to_child(H_F, Tdb)
    w, v, wd, vd = Tb[:3, 0], Tb[3:, 0], Td[:3, 0], Td[3:, 0]
    a = vd + wd.cross(p) + w.cross(v + w.cross(p))
    As = Td
    for i in reversed(path[:g + 1]):
        As = step(f"As{i}", As)
        a = step(f"ac{i}", a)
        As = joints[i].twist_to_parent(As, lambda M, i=i: step(f"Ase{i}", M))
        a = joints[i].rotation_to_parent(a, lambda M, i=i: step(f"ace{i}", M))
    return As, Ab, a


__all__ = ["Spatial", "Classical", "motions", "inverse_dynamics", "bias_acceleration"]
