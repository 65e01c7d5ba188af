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
from . import se3, so3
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
        to_child = self._to_child(joint, step, i)
        Xd = X * rate
        T = Xd if _zero(self.T) else to_child(self.T) + Xd
        T = step(f"T{i}", T)
        Td = sp.zeros(6, 1) if _zero(self.T_dot) else to_child(self.T_dot)
        if accel is not None:
            Td = Td + X * accel
        if not _zero(self.T):  # ad_{T_i} X θ̇ = ad_{Ad T_λ} X θ̇: 0 when the parent is still
            Td = Td + ad_apply(T, Xd)
        return type(self)(T, step(f"Td{i}", Td))

    @staticmethod
    def _to_child(joint, step: Step, i: int):
        return joint.twist_to_child


class SpatialOffsetInChild(Spatial):
    """:class:`Spatial` whose twists cross a joint's offset in the child's axes where that is no
    denser: with L = (R, p), Ad_{L⁻¹} T = (Rᵀ ω, Rᵀ v + (Rᵀ ω) × p') for p' = Rᵀ p (claim
    ``dynamics:offset-in-child``). p' is named once and serves T and Ṫ, and Rᵀ ω is the child's
    angular velocity less its own axis, already at hand; crossing first (Rᵀ (v + ω × p)) turns the
    cross product's components instead. An offset in the plane normal to a joint's axis (an elbow's)
    keeps p' as sparse as p; where p' would be denser the first form is kept."""

    @staticmethod
    def _to_child(joint, step: Step, i: int):
        R, p = _composed(joint)
        p_child = _mul(R.T, p)
        if _zero(p) or sum(e != 0 for e in p_child) > sum(e != 0 for e in p):
            return joint.twist_to_child
        p_child = step(f"pc{i}", p_child)

        def to_child(T: Matrix) -> Matrix:
            w = _mul(R.T, T[:3, 0])
            return Matrix.vstack(w, _mul(R.T, T[3:, 0]) + w.cross(p_child))
        return to_child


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


def meeting_frames(tree: RigidBodyTree, joints: Sequence, body: int, earlier: int) -> list[int]:
    """Where :func:`bias_acceleration`'s passes may meet (indices into ``tree.path(body)``): its
    default, the first of the path's last bodies that turn about one point, and up to ``earlier``
    joints before it."""
    path = tree.path(body)
    g = len(path) - 1
    while g > 0 and _shares_origin(joints[path[g]]):
        g -= 1
    return list(range(g, max(g - earlier, 0) - 1, -1))


def _shares_origin(joint) -> bool:
    """The joint moves its body about its parent's origin: no offset, and a turn through the origin
    (both stages translate by 0), so the body's twist is its parent's plus its own axis, at one point."""
    return all(all(e == 0 for e in p) for _, p in joint.stages)


def bias_acceleration(tree: RigidBodyTree, joints: Sequence, q_dot: Matrix, body: int, H_F: Matrix,
                      step: Step = inline, meet: int | None = None,
                      at_joint: bool = False) -> tuple[Matrix, Matrix, Matrix]:
    """(A_s, A_b, a) of a frame F fixed to ``body`` (H_F = (R_F, p_F) its constant pose in Ψ_body), at q̈ = 0:

    * A_b = J̇_b q̇, the rate of F's body twist (H⁻¹Ḣ = (J_b q̇)~): Ad_{H_F⁻¹} Ṫ_body;
    * A_s = J̇_s q̇, the rate of F's spatial twist (ḢH⁻¹ = (J_s q̇)~): Ad_H A_b (V̇_s = Ad_H Ṫ_b), that
      is Ad_{H_body} Ṫ_body: Ṫ_body carried to the root link by link, Ad_{H_body} = Ad_{L_1} ⋯ Ad_{L_body}
      (F's own H_F cancels: Ad_{H_F} Ad_{H_F⁻¹} = 1, so it costs nothing);
    * a, the classical acceleration of F's origin in the root's axes: R_F (v̇_b + ω_b × v_b) with
      T_b = (ω_b, v_b) F's body twist and (ω̇_b, v̇_b) = A_b, which in the body's axes is the classical
      acceleration of its point p_F, v̇ + ω̇ × p_F + ω × (v + ω × p_F) for (ω, v) = T_body and
      (ω̇, v̇) = Ṫ_body (no R_F: a free vector), rotated to the root link by link.

    The outward pass (T, Ṫ link by link, :class:`Spatial`) and the inward one (A_s and a carried to
    the root) meet at one joint h of the path, L_h = O_h E_h with E_h = exp([X_h] θ_h) its own turn.
    In O_h's frame, with T_in the parent's twist there, the joints from h to ``body`` are summed in
    one frame (:class:`Spatial`'s recursion in O_h's frame, dynamics:frame-independence):
    T = T_in + Σ_j U_j θ̇_j and Ṫ = Ṫ_in + D, D = Σ_j ad_{T_in + W_<j} U_j θ̇_j, with U_j joint j's axis
    in O_h's frame and W_<j the sum of those before it; if every U_j turns about O_h's origin (a
    spherical wrist), D's linear part is v_in × Σ u_j (dynamics:wrist-sum). The rate in the parent's
    frame is then A = Ṫ_λ + Ad_{O_h} D: the parent's own rate never crosses O_h. From A and p, F's
    origin in the parent's frame:

    * A_b: the rate taken at F's origin, (ω̇, v̇ + ω̇ × p), whose two vectors only turn on the way out
      to F's axes (Ad_{H⁻¹} is a translation, then a turn);
    * a = (v̇ + ω̇ × p) + ω × v_F, its first term shared with A_b, v_F F's origin's velocity;
    * A_s = A carried to the root joint by joint, and a likewise.

    Meeting at O_h rather than in the body's frame spares the turn E_h of T and Ṫ on the way out and
    of A_s and a on the way back: the rate is turned once, for A_b. ``meet`` is the index of h in
    ``tree.path(body)``; by default the first of the path's last bodies that turn about one point
    (:func:`meeting_frames`; the body itself if it has none). UR5's tool0, Panda's
    hand and Talos's fingertip: 323 → 293, 377 → 333 (meeting at joint 6), 312 → 290 operations;
    the outward twists crossing an offset in the child's axes where that is no denser
    (:class:`SpatialOffsetInChild`): 293, 329, 286.

    With ``at_joint`` the parent λ's twist and rate are taken at λ's joint's point (its own parent's
    origin), in λ's axes (dynamics:joint-point): A is then the rate there, p F's origin from there,
    and A_s and a cross back through L_λ by a turn alone, λ's offset never applied to a rate. It
    pays where that point stands still (a shoulder whose joints meet at one point, as Talos's arm's):
    286 → 270 there; UR5's and Panda's keep the other form.

    Only the bodies from the root to ``body`` are visited."""
    path = tree.path(body)
    if meet is not None and not 0 <= meet < len(path):
        raise ValueError(f"bias_acceleration: meet {meet} is not an index of the path's {len(path)} bodies")
    g = meeting_frames(tree, joints, body, 0)[0] if meet is None else meet
    h, later = path[g], path[g + 1:]
    J = joints[h]
    O, E = J.origin, J.exp
    # In O_h (joint h's frame before its own turn): the parent's twist,
    up = path[g - 1] if g > 0 else None
    at_joint = at_joint and up is not None
    if up is None:
        T_in, Td_up = sp.zeros(6, 1), sp.zeros(6, 1)
    elif not at_joint:
        S = motions(tree, joints, q_dot, None, None, form=SpatialOffsetInChild, bodies=path[:g], step=step)
        T_in = step(f"hTi{h}", twist_to_child(O, S[up].T))
        Td_up = S[up].T_dot
    else:
        # or (``at_joint``) the parent λ's twist and rate taken at its joint's point (its own parent's
        # origin) in λ's axes: through L_λ = (R, p) that is a pure turn, Ad_{Trans(p')} Ad_{L_λ⁻¹} =
        # Ad_{(Rᵀ, 0)} for p' = Rᵀ p, and λ's axis there is (x, y + p' × x) (dynamics:joint-point);
        # the rate then crosses back through L_λ by a turn alone, and O_h is Trans(p') O_h.
        R, p_up = _composed(joints[up])
        S = motions(tree, joints, q_dot, None, None, form=SpatialOffsetInChild, bodies=path[:g - 1], step=step)
        mu = S[path[g - 2]] if g > 1 else Spatial.root(None)
        p_c = step(f"hpc{up}", _mul(R.T, p_up))
        Y = _axis_at(tree.axis(up), p_c) * tree.rate(up, q_dot)
        carried = _rotate_to_child(R, mu.T)
        T_up = step(f"hT{up}", carried + Y)
        Td_up = _rotate_to_child(R, mu.T_dot)
        if not _zero(mu.T):  # ad_{T_λ} Y = ad_{T_λ − Y} Y: the carried twist, here (Rᵀω_μ, Rᵀv_μ)
            Td_up = Td_up + ad_apply(carried, Y)
        Td_up = step(f"hTd{up}", Td_up)
        O = se3.from_rp(se3.rotation(O), step(f"hoc{h}", se3.translation(O) + p_c))
        T_in = step(f"hTi{h}", twist_to_child(O, T_up))
    # joint h's axis and the later joints' (exp([X]θ) leaves X fixed; theirs carried through the
    # joints between, then E_h) at their rates,
    Us = [tree.axis(h) * tree.rate(h, q_dot)]
    for n, j in enumerate(later):
        U = twist_to_parent(joints[j].origin, tree.axis(j))
        for m in reversed(later[:n]):
            U = joints[m].twist_to_parent(U)
        Us.append(step(f"hU{j}", twist_to_parent(E, U)) * tree.rate(j, q_dot))
    # the body's twist T = T_in + Σ U_j θ̇_j and its rate's part from these joints,
    # Σ_j ad_{T_in + W_<j} U_j θ̇_j (docstring); when every U_j turns about O_h's origin, the sum's
    # linear part is one cross product (dynamics:wrist-sum).
    if all(_zero(U[3:, 0]) for U in Us):
        w_acc, dw, w_rel = T_in[:3, 0], sp.zeros(3, 1), sp.zeros(3, 1)
        for U in Us:
            dw = dw + w_acc.cross(U[:3, 0])
            w_acc = step(f"hw{h}", w_acc + U[:3, 0])
            w_rel = w_rel + U[:3, 0]
        T = Matrix.vstack(w_acc, T_in[3:, 0])
        dTd = Matrix.vstack(dw, T_in[3:, 0].cross(step(f"hwr{h}", w_rel)))
    else:
        T, dTd = T_in, sp.zeros(6, 1)
        for U in Us:
            dTd = dTd + ad_apply(T, U)
            T = step(f"hT{h}", T + U)
    # The body's rate in the parent's frame: the parent's own plus that part carried through O_h
    # (the parent's rate never crosses O_h), and F's origin there, through the later joints, E_h, O_h
    A = step(f"hA{h}", Td_up + twist_to_parent(O, step(f"hdT{h}", dTd)))
    p = H_F[:3, 3]
    for j in reversed(later):
        L = joints[j].pose()
        p = step(f"hp{j}", _mul(L[:3, :3], p) + L[:3, 3])
    p_h = step(f"hpE{h}", _mul(E[:3, :3], p) + E[:3, 3])
    p = step(f"hpO{h}", _mul(O[:3, :3], p_h) + O[:3, 3])
    # A_b: the rate taken at F's origin, whose two vectors only turn on the way out to F's axes
    wd = A[:3, 0]
    vdp = step("hvp", A[3:, 0] + wd.cross(p))
    Tdb = Matrix.vstack(wd, vdp)
    for R in (O[:3, :3], E[:3, :3]):
        Tdb = step(f"hAE{h}", _rotate_to_child(R, Tdb))
    for j in later:
        (RO, _), (RE, _) = joints[j].stages
        Tdb = step(f"hA{j}", _rotate_to_child(RE, _rotate_to_child(RO, Tdb)))
    Ab = _rotate_to_child(H_F[:3, :3], Tdb)
    # a: F's origin's velocity (from O_h's origin's, in O_h's axes) turned to the parent's axes
    w, v = T[:3, 0], T[3:, 0]
    RO = O[:3, :3]
    a = vdp + _mul(RO, w).cross(_mul(RO, step(f"hvF{h}", v + w.cross(p_h))))
    # A_s and a: from the parent's frame (at its joint's point: a turn) joint by joint to the root
    As = A
    if at_joint:
        As = Matrix.vstack(*(joints[up].rotation_to_parent(step(f"As{up}", As)[k:k + 3, 0],
                                                           lambda M, k=k: step(f"Ase{up}_{k}", M)) for k in (0, 3)))
        a = joints[up].rotation_to_parent(step(f"ac{up}", a), lambda M: step(f"ace{up}", M))
    for i in reversed(path[:g - 1] if at_joint else path[:g]):
        As = step(f"As{i}", As)
        a = step(f"ac{i}", a)
        As = joints[i].twist_to_parent(As, lambda M, i=i: step(f"Ase{i}", M))
        a = joints[i].rotation_to_parent(a, lambda M, i=i: step(f"ace{i}", M))
    return As, Ab, a


def _axis_at(X: Matrix, c: Matrix) -> Matrix:
    """A screw X = (x, y) taken at the point c: Ad_{Trans(c)} X = (x, y + c × x)."""
    return Matrix.vstack(X[:3, 0], X[3:, 0] + c.cross(X[:3, 0]))


def _composed(joint) -> tuple[Matrix, Matrix]:
    """L = (R, p) of a joint's stages composed."""
    R, p = sp.eye(3), sp.zeros(3, 1)
    for Rk, pk in joint.stages:
        R, p = _mul(R, Rk), p + _mul(R, pk)
    return R, p


def _rotate_to_child(R: Matrix, X: Matrix) -> Matrix:
    """Both 3-vectors of a 6-vector in the axes turned by R (Rᵀ x): a screw taken at a point that does not move."""
    return Matrix.vstack(_mul(R.T, X[:3, 0]), _mul(R.T, X[3:, 0]))


__all__ = ["Spatial", "SpatialOffsetInChild", "Classical", "motions", "inverse_dynamics", "bias_acceleration", "meeting_frames"]
