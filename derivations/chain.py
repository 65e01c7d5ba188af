r"""Kinematic chains as products of exponentials (PoE), built from the chapter's derivations.

A joint moves its child by exp([X] θ) after a constant transform O (its origin), with X = (ω, v) a
unit screw axis in the joint's own frame, twist order (ω, v) (Prop. 5): |ω| = 1 for a revolute or
helical joint, ω = 0 and |v| = 1 for a prismatic one. θ is a joint coordinate, or for a mimic joint
an affine function a q_k + b of one. A link's pose in the root frame composes along the tree
(eq. 4.5, the chain rule):

    H_child = H_parent O exp([X] θ),

which equals e^{[S] θ} H_parent O with the space screw axis S = Ad_{H_parent O} X (claim
``chain:joint-poe``); along one branch this is the product of exponentials
H(q) = e^{[S_1] q_1} … e^{[S_n] q_n} M = M e^{[B_1] q_1} … e^{[B_n] q_n}.

Jacobians (claim ``chain:jacobian-space``): the column of J_s for a coordinate is the sum, over the
joints that move the frame and follow that coordinate, of a · Ad_{H_parent O} X (eq. 4.8), so that
ḢH⁻¹ = (J_s q̇)~; J_b = Ad_{H⁻¹} J_s gives H⁻¹Ḣ = (J_b q̇)~ (claim ``chain:jacobian-body``; its columns are formed per joint
by :func:`body_axis`, from the lever between the joint and the frame), and the
joint torques that exert the wrench W_b (at the frame, in its axes) are τ = J_bᵀ W_bᵀ = J_sᵀ W_sᵀ
(power invariance, Prop. 6; claim ``chain:torques``).

Scale: poses are composed incrementally (each joint's local transform O exp([X]θ) first, a small
expression in sin θ and cos θ, then one product with the parent's pose), never expanded, so every
link costs one 4×4 product and CSE shares the whole tree.
"""
from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from . import se3, so3_exp, twist

Matrix = sp.Matrix


def product(A: Matrix, B: Matrix) -> Matrix:
    """A B with the very entries SymPy's ``A * B`` gives: each one Add of the products A_ik B_kj of
    the stored (nonzero) entries, k ascending, an entry that sums to 0 left 0.

    Why not ``A * B``: SymPy's product of matrices of expressions first tests 0·A_ik == 0 for
    every entry of both factors (so that 0·∞ gives NaN), an assumption query (is A_ik finite?)
    over each new expression tree; along a 60-link chain that query was most of the derivation's
    time. Every entry here is finite (real symbols, sin, cos, constants), so the test is always
    passed and can be left out. Beyond 8 inner terms SymPy visits k in a hash-table order, not
    ascending; the order matters to an Add only where like terms or numbers are summed (floating
    point), so there ``A * B`` itself is used, unless B's entries are distinct symbols that A does
    not contain (J_s q̇): then every product A_ik b_k is a distinct term and no order matters."""
    if A.cols != B.rows:
        return A * B
    if A.cols > 8:
        b = list(B)
        if not (all(isinstance(x, sp.Symbol) for x in b) and len(set(b)) == len(b)
                and not _mentions(A, set(b))):
            return A * B
    rows_b: dict[int, list] = {}
    for (k, j), b in B.todok().items():
        rows_b.setdefault(k, []).append((j, b))
    terms: dict[tuple[int, int], list] = {}
    for (i, k), a in sorted(A.todok().items()):
        for j, b in rows_b.get(k, ()):
            terms.setdefault((i, j), []).append(a * b)
    flat = [sp.S.Zero] * (A.rows * B.cols)
    for (i, j), ts in terms.items():
        e = sp.Add(*ts)
        if e:  # as SymPy: a sum that is 0 (or 0.0) is not stored
            flat[i * B.cols + j] = e
    return Matrix(A.rows, B.cols, flat)


def _mentions(A: Matrix, symbols: set) -> bool:
    """Whether an entry of A contains one of ``symbols``; each distinct subexpression visited once
    (``free_symbols`` walks a chain's shared subtrees once per occurrence)."""
    seen: set = set()
    stack = list(A)
    while stack:
        e = stack.pop()
        if e in symbols:
            return True
        if not e.is_Atom and e not in seen:
            seen.add(e)
            stack.extend(e.args)
    return False


def split(X: Matrix):
    """(ω, v) of a screw axis X = (ω, v)."""
    return X[:3, 0], X[3:, 0]


def joint_exp(X: Matrix, theta, c=None, s=None) -> Matrix:
    """exp([X] θ) for a unit screw axis X = (ω, v) (eq. 4.6 integrated), in closed form in c = cos θ,
    s = sin θ: one sincos per joint, no guards.

    |ω| = 1: R = I + s ω̃ + (1 − c) ω̃² (Rodrigues, :func:`.so3_exp.quadratic` with ω·ω = 1) and
    p = (θ I + (1 − c) ω̃ + (θ − s) ω̃²) v = θ v + ω × ((1 − c) v + (θ − s) ω × v) (the V of
    :mod:`.se3_exp` with A = s/θ, B = (1 − c)/θ², C = (θ − s)/θ³, times θ).
    ω = 0: R = I, p = θ v (a prismatic joint, |v| = 1).

    The precondition |ω| ∈ {0, 1} (and |v| = 1 when ω = 0) is the caller's: readers normalise axes
    and put the scale into θ."""
    w, v = split(X)
    if c is None:
        c, s = sp.cos(theta), sp.sin(theta)
    if all(e == 0 for e in w):
        return se3.from_rp(sp.eye(3), theta * v)
    R = so3_exp.quadratic(w, s, 1 - c, x=sp.Integer(1))
    if all(e == 0 for e in v):
        p = sp.zeros(3, 1)
    else:
        p = theta * v + w.cross((1 - c) * v + (theta - s) * w.cross(v))
    return se3.from_rp(R, p)


def local_transform(origin: Matrix, X: Matrix, theta, c=None, s=None) -> Matrix:
    """O exp([X] θ): the child's pose in the parent's frame (a fixed joint: θ = 0, just O)."""
    if theta == 0 and c is None:
        return Matrix(origin)
    return product(origin, joint_exp(X, theta, c, s))  # se3.compose


def compose_tree(parents: Sequence[int], locals_: Sequence[Matrix], bind=None) -> list[Matrix]:
    """Poses of the links of a tree in the root frame, H_i = H_parent(i) L_i (eq. 4.5), in one pass;
    ``parents[i]`` is the index of link i's parent (earlier in the list) or −1 for the root's
    children (whose parent pose is I, so H_i = L_i). ``bind`` (a :meth:`.steps.Steps.bind`) is
    applied to each pose composed, so that the next ones are written in its symbols."""
    out: list[Matrix] = []
    for p, L in zip(parents, locals_):
        if p >= len(out):
            raise ValueError(f"compose_tree: parent {p} comes after its child {len(out)}")
        H = Matrix(L) if p < 0 else product(out[p], L)  # se3.compose
        out.append(H if bind is None or p < 0 else bind(H))
    return out


def space_axis(H_joint: Matrix, X: Matrix) -> Matrix:
    """S = Ad_{H_joint} X: the joint's screw axis in the root frame (eq. 4.8, blockwise), with
    H_joint = H_parent O the pose of the joint's frame (exp([X]θ) leaves its own axis fixed)."""
    return twist.twist_transform(H_joint, X)


def jacobian_space(n: int, columns: Sequence[tuple[int, sp.Expr, Matrix]]) -> Matrix:
    """J_s (6×n) from (coordinate k, rate factor a, space axis S) of every joint that moves the
    frame: column k is Σ a S, so that ḢH⁻¹ = (J_s q̇)~ (a = dθ/dq_k: 1, or a mimic's multiplier)."""
    J = sp.zeros(6, n)
    for k, a, S in columns:
        J[:, k] += S if a == 1 else a * S
    return J


def body_axis(H: Matrix, H_joint: Matrix, X: Matrix) -> Matrix:
    """B = Ad_{H⁻¹} Ad_{H_joint} X, the joint's screw axis in the frame H (a column of J_b), blockwise:
    with ω_s = R_j ω, B = (Rᵀ ω_s, Rᵀ((p_j − p) × ω_s + R_j v)). The lever p_j − p is formed first, so
    no two terms of the size of the frame's distance from the root cancel (and a revolute joint,
    v = 0, costs one cross product and two rotations)."""
    R, p = se3.rotation(H), se3.translation(H)
    Rj, pj = se3.rotation(H_joint), se3.translation(H_joint)
    w, v = split(X)
    ws = product(Rj, w)
    return Matrix.vstack(product(R.T, ws), product(R.T, (pj - p).cross(ws) + product(Rj, v)))


def jacobian_body(H: Matrix, J_s: Matrix) -> Matrix:
    """J_b = Ad_{H⁻¹} J_s (eq. 4.8 with the inverse of H after Prop. 3), H⁻¹Ḣ = (J_b q̇)~."""
    H_inv = se3.inverse(H)
    return Matrix.hstack(*[twist.twist_transform(H_inv, J_s[:, k]) for k in range(J_s.shape[1])])


def twists(J_s: Matrix, J_b: Matrix, q_dot: Matrix) -> tuple[Matrix, Matrix]:
    """(T_s, T_b) = (J_s q̇, J_b q̇): the spatial and body twists of the frame (Prop. 5)."""
    return product(J_s, q_dot), product(J_b, q_dot)


def torques(J_b: Matrix, W_b: Matrix) -> Matrix:
    """τ = J_bᵀ W_bᵀ: the joint torques whose power τ·q̇ equals the power W_b T_b of the wrench
    (Prop. 6) for every q̇."""
    Wc = W_b if W_b.shape[1] == 1 else W_b.T
    return product(J_b.T, Wc)


def unit_screw(X: Matrix) -> tuple[Matrix, sp.Expr]:
    """(X̂, a) with X = a X̂ and X̂ a unit screw axis (|ω̂| = 1, or ω = 0 and |v̂| = 1):
    exp([X] q) = exp([X̂] a q), so a scales the coordinate. a = 0 (X = 0) is the caller's error."""
    w, v = split(X)
    n2 = w.dot(w)
    if n2 == 0:
        n2 = v.dot(v)
    a = sp.sqrt(n2)
    return (X / a if a != 1 else Matrix(X)), a


__all__ = ["product", "joint_exp", "local_transform", "compose_tree", "space_axis", "jacobian_space",
           "jacobian_body", "body_axis", "twists", "torques", "unit_screw"]
