r"""Gravity on a tree of rigid links: the joint torques that hold it still, its potential energy and
its centre of mass, on a fixed base.

The weight of link i is a pure force m_i g through its centre of mass x_i (Thm 2's force term with
r = x_i, F = m_i g): in the root frame the wrench W_i = (x_i × m_i g, m_i g) (Prop. 6), g the
acceleration of gravity in the root frame. By the chapter's τ = Jᵀ W (power invariance, Prop. 6),
the torque the weights put on joint j is Σ_i W_i S_j over the links i that joint j moves, S_j its
screw axis in the root frame (eq. 4.8); W_i S_j = m_i g·(ω_j × x_i + v_j), the velocity of the point
x_i under the unit twist S_j, which is the column j of the point's Jacobian J_{x_i}. The torques
that hold the robot up are the opposite,

    τ_g = −Σ_i J_{x_i}ᵀ m_i g = ∂U/∂q,    U = −Σ_i m_i g·x_i,

the gradient of the potential energy (claims ``gravity:torque-sum`` and ``gravity:gradient``), so
that M(q) q̈ + C(q, q̇) q̇ + τ_g = τ. With M = Σ m_i and c = Σ m_i x_i / M the centre of mass,
U = −M g·c and τ_g = −M J_cᵀ g, J_c = ∂c/∂q.

The kernels do not sum over links: the weights of a subtree add up to one pure force M_k g through
its centre of mass (the wrench sum of the chapter's line 274), so the subtree below joint k needs
only its mass M_k and first moment h_k = Σ m_i x_i. Both go up the tree one joint at a time, the
first moment carried by eq. 4.10 (for a pure force along g, Ad_Hᵀ maps (h × g', M g') to
((R h + M p) × g, M g) with g' = Rᵀ g: claim ``gravity:barycentric-step``), while g goes down,
rotated into each joint's frame. Joint k's torque is then one cross product,

    τ_k = −W_k X_k,   W_k = (h_k × g_k, M_k g_k),

in whichever of its two frames costs fewer operations: the frame after its own motion (where h_k
is born) or before it (where the parent needs h_k anyway), X_k being the same in both (a joint's
motion leaves its axis fixed, chain:joint-exp). This is the barycentric recursion (claim
``gravity:barycentric``: it equals the sum). A payload is one more point mass: it adds m_p to the
masses and m_p c_p to the first moments along its support, so every output is linear in (m_p,
m_p c_p) (claim ``gravity:payload``).

Trees are given as :class:`.inertia.Moving` (fixed links already lumped) with each joint's motion
E_k = exp([X_k] θ_k) (:func:`.chain.joint_exp`), so the same functions serve the kernels (symbols)
and the claims (parameterised instances).
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

import sympy as sp

from . import chain, se3, wrench
from .inertia import Moving

Matrix = sp.Matrix
#: Names a vector as an intermediate result (a kernel step) and returns what stands for it; the
#: identity by default (a claim sees whole expressions).
Step = Callable[[str, Matrix], Matrix]


def _same(name: str, v: Matrix) -> Matrix:
    return v


# ------------------------------------------------------------------------------------------------
# the sums over links (the textbook forms: claims and tests)
# ------------------------------------------------------------------------------------------------

def weight(m, x: Matrix, g: Matrix) -> Matrix:
    """W = (x × m g, m g): the wrench (τ, F) of the weight of a mass m at the point x (Prop. 6;
    the force term of Thm 2 with r = x, F = m g), in the frame x and g are written in."""
    F = m * g
    return Matrix.vstack(x.cross(F), F)


def point_jacobian(n: int, columns: Sequence[tuple[int, sp.Expr, Matrix]], x: Matrix) -> Matrix:
    """J_x (3×n): ẋ = J_x q̇ for the point x (root frame) of a link moved by the joints ``columns``
    = (coordinate k, rate factor a, space axis S = (ω, v)); column k is Σ a (ω × x + v), the
    velocity of x under the twist S (the translation of S̃ (x, 1))."""
    J = sp.zeros(3, n)
    for k, a, S in columns:
        w, v = S[:3, 0], S[3:, 0]
        J[:, k] += a * (w.cross(x) + v)
    return J


def gravity_torque_sum(jacobians: Sequence[Matrix], masses: Sequence, g: Matrix) -> Matrix:
    """τ_g = −Σ_i J_{x_i}ᵀ m_i g: the torques that hold the weights of the links (each link's
    centre-of-mass Jacobian J_{x_i}, mass m_i) still."""
    tau = sp.zeros(jacobians[0].cols, 1) if jacobians else sp.zeros(0, 1)
    for J, m in zip(jacobians, masses):
        tau -= J.T * (m * g)
    return tau


def potential_energy_sum(masses: Sequence, points: Sequence[Matrix], g: Matrix) -> sp.Expr:
    """U = −Σ_i m_i g·x_i (zero at the root's origin)."""
    return -sum((m * g.dot(x) for m, x in zip(masses, points)), sp.Integer(0))


# ------------------------------------------------------------------------------------------------
# the barycentric recursion
# ------------------------------------------------------------------------------------------------

class Barycentric:
    """The subtree masses and first moments of a :class:`.inertia.Moving` tree at the joint motions
    ``motions`` (E_k, 4×4 each), and, given g, the gravity torques.

    ``loads`` adds (mass, first moment) to links, each in its link's frame: a payload point mass
    m_p at c_p is (m_p, m_p c_p) (:func:`payload`). ``step`` names intermediate vectors (the
    kernels' steps); the identity by default."""

    def __init__(self, tree: Moving, motions: Sequence[Matrix],
                 loads: Sequence[tuple[int, sp.Expr, Matrix]] = (), step: Step = _same):
        if len(motions) != tree.n:
            raise ValueError(f"Barycentric: {len(motions)} motions for {tree.n} joints")
        self.tree, self.E, self.step = tree, list(motions), step
        n = tree.n
        self.mass = [sp.sympify(b.mass) for b in tree.bodies]
        h = [b.first_moment for b in tree.bodies]
        for k, m, hk in loads:
            self.mass[k] += m
            h[k] = h[k] + hk
        self._children = [tree.children(k) for k in range(n)]
        # up the tree: a child's subtree into its parent's frame, leaves first
        self.h_post: list[Matrix | None] = [None] * n  # h_k in link k's frame
        self.h_pre: list[Matrix | None] = [None] * n  # in joint k's frame before its motion
        self.h_up: list[Matrix | None] = [None] * n  # in the frame of the link that carries joint k
        for k in reversed(range(n)):
            for j in self._children[k]:
                self.mass[k] += self.mass[j]
                h[k] = h[k] + self.h_up[j]
            self.h_post[k] = step(f"h{k}", h[k])
            # h_pre is one rotation of a named h_post (so not named itself: its readers, h_up and
            # the joint's torque, share its products better written out)
            self.h_pre[k] = self._carry(self.E[k], self.h_post[k], self.mass[k])
            self.h_up[k] = step(f"hup{k}", self._carry(tree.origins[k], self.h_pre[k], self.mass[k]))

    @staticmethod
    def _carry(H: Matrix, h: Matrix, M) -> Matrix:
        """The first moment h of a subtree of mass M in the frame H maps it to: R h + M p
        (the first moment of the points R x + p)."""
        R, p = se3.rotation(H), se3.translation(H)
        return chain.product(R, h) + M * p

    # -- results without g ----------------------------------------------------------------------
    @property
    def total_mass(self) -> sp.Expr:
        """The mass of the moving links (the root's group excluded)."""
        return sum((self.mass[k] for k in range(self.tree.n) if self.tree.parents[k] < 0), sp.Integer(0))

    def first_moment(self) -> Matrix:
        """h = Σ m_i x_i over the moving links, in the root frame."""
        h = sp.zeros(3, 1)
        for k in range(self.tree.n):
            if self.tree.parents[k] < 0:
                h += self.h_up[k]
        return h

    def joint_rotations(self) -> list[Matrix]:
        """R_k: the orientation in the root frame of each joint's frame before its motion
        (R_k = R_parent R_O, the parent's after its own motion: R_parent = R_{parent's joint} R_E)."""
        tree, step = self.tree, self.step
        pre: list[Matrix] = []
        post: list[Matrix] = []
        for k in range(tree.n):
            RO = se3.rotation(tree.origins[k])
            p = tree.parents[k]
            pre.append(RO if p < 0 else step(f"Rj{k}", chain.product(post[p], RO)))
            RE = se3.rotation(self.E[k])
            post.append(pre[k] if RE == sp.eye(3) else step(f"R{k}", chain.product(pre[k], RE)))
        return pre

    # -- with g ----------------------------------------------------------------------------------
    def torques(self, g: Matrix, frames: str = "cheapest") -> list[sp.Expr]:
        """τ_k = −W_k X_k per joint (in tree order), W_k = (h_k × g_k, M_k g_k) the weight of
        joint k's subtree in one of its frames: after its motion (``frames="post"``), before it
        (``"pre"``), or per joint whichever costs fewer operations, counting as free what the
        recursion computes anyway (g after the motion when children need it, h before it when the
        parent does): the default, ``"cheapest"``. The three agree (claim ``gravity:barycentric``)."""
        if frames not in ("cheapest", "pre", "post"):
            raise ValueError(f"Barycentric.torques: frames is 'cheapest', 'pre' or 'post', not {frames!r}")
        tree, n, step = self.tree, self.tree.n, self.step
        g_pre: list[Matrix | None] = [None] * n
        g_post: list[Matrix | None] = [None] * n
        for k in range(n):
            g_parent = g if tree.parents[k] < 0 else g_post[tree.parents[k]]
            g_pre[k] = step(f"gpre{k}", chain.product(se3.rotation(tree.origins[k]).T, g_parent))
            if self._children[k]:
                g_post[k] = step(f"g{k}", chain.product(se3.rotation(self.E[k]).T, g_pre[k]))
        out = []
        for k in range(n):
            X, M, E = tree.axes[k], self.mass[k], self.E[k]
            # costs on stand-ins for the vectors (each computed once), so that only this joint's
            # own operations count
            hs, ms = _stand_in(self.h_post[k]), _stand_in(Matrix([M]))[0]
            gs = _stand_in(g_pre[k])
            cost_pre = _cost(wrench.power(weight_wrench(_stand_in(self.h_pre[k]), ms, gs), X))
            if tree.parents[k] < 0:  # nobody else needs h_pre
                cost_pre += _cost(chain.product(se3.rotation(E), hs) + ms * se3.translation(E))
            post_g = chain.product(se3.rotation(E).T, gs)
            cost_post = _cost(wrench.power(weight_wrench(hs, ms, _stand_in(post_g)), X))
            if g_post[k] is None:  # nobody else needs g after the motion
                cost_post += _cost(post_g)
            if frames == "pre" or (frames == "cheapest" and cost_pre < cost_post):
                W = weight_wrench(self.h_pre[k], M, g_pre[k])
            else:
                g_k = g_post[k] if g_post[k] is not None else chain.product(se3.rotation(E).T, g_pre[k])
                W = weight_wrench(self.h_post[k], M, g_k)
            out.append(-wrench.power(W, X))
        return out

    def potential_energy(self, g: Matrix) -> sp.Expr:
        """U = −g·h, h the moving links' first moment in the root frame (= −Σ m_i g·x_i)."""
        return -g.dot(self.first_moment())


def weight_wrench(h: Matrix, M, g: Matrix) -> Matrix:
    """W = (h × g, M g): the weight of bodies of total mass M and first moment h (about the frame's
    origin), one pure force M g through their centre of mass h / M (the sum of the
    :func:`weight` of each: Σ x_i × m_i g = h × g)."""
    return Matrix.vstack(h.cross(g), M * g)


def payload(tree: Moving, frame: int, m, c: Matrix) -> tuple[int, sp.Expr, Matrix]:
    """The load of a point mass m at c (in the axes and from the origin of link ``frame`` of the
    original tree): (moving link, m, m c in that link's frame), for :class:`Barycentric`'s
    ``loads``. A payload on a link fixed to the root is no load on a fixed base: None."""
    k, H = tree.rides[frame]
    if k < 0:
        return None
    return k, m, m * se3.act(H, c)


def coordinate_torques(n: int, coordinates: Sequence[tuple[int, sp.Expr]], tau: Sequence[sp.Expr]) -> Matrix:
    """τ_q (n) from the torque of each joint: τ_q = Aᵀ τ with θ = A q + b, i.e. Σ a τ_j over the
    joints j that follow coordinate k with the factor a (virtual work; a mimic joint adds its own
    torque times its multiplier)."""
    out = sp.zeros(n, 1)
    for (k, a), t in zip(coordinates, tau):
        out[k] += t if a == 1 else a * t
    return out


def com_jacobian(n: int, bary: Barycentric, coordinates: Sequence[tuple[int, sp.Expr]]) -> Matrix:
    """J_c (3×n) = ∂c/∂q of the moving links' centre of mass: column k is Σ a R_j (X_ω × h_j + M_j X_v)
    / M over the joints j of coordinate k, with R_j the orientation of joint j's frame (before its
    motion) in the root frame, h_j and M_j its subtree's first moment about that frame's origin (in
    its axes) and mass, M the total mass: the velocity of the subtree's first moment under the unit
    twist X_j (each point x moves at ω × (x − p_j) + v), over M; Σ_i m_i J_{x_i} / M."""
    M = bary.total_mass
    R = bary.joint_rotations()
    J = sp.zeros(3, n)
    for j, (k, a) in enumerate(coordinates):
        X = bary.tree.axes[j]
        w, v = X[:3, 0], X[3:, 0]
        col = chain.product(R[j], w.cross(bary.h_pre[j]) + bary.mass[j] * v)
        J[:, k] += col if a == 1 else a * col
    return J / M if M != 0 else J


def _stand_in(v: Matrix) -> Matrix:
    """v with each entry that is not a number replaced by a new symbol (a computed value)."""
    return Matrix(v.rows, v.cols, [e if e.is_Number else sp.Dummy() for e in v])


def _cost(x) -> int:
    """Operations to evaluate ``x`` (an expression or matrix) with its symbols given."""
    return int(sp.count_ops(list(x) if isinstance(x, sp.MatrixBase) else x))


__all__ = ["weight", "point_jacobian", "gravity_torque_sum", "potential_energy_sum", "Barycentric",
           "weight_wrench", "payload", "coordinate_torques", "com_jacobian"]
