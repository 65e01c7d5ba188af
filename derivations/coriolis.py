r"""The Coriolis matrix C(q, q̇) of the Christoffel symbols, by composite quantities in O(n²).

With M(q) the mass matrix, the Christoffel symbols of the first kind give

    C_ij = Σ_k Γ_ijk q̇_k,   Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i),

the one factorisation of the velocity terms C(q, q̇) q̇ that is symmetric in its two velocities
(C(q, x) y = C(q, y) x) and for which Ṁ − 2C is skew-symmetric (claims ``dynamics:christoffel``,
``dynamics:skew``). Pinocchio's ``computeCoriolisMatrix`` computes the same matrix (tests compare
them).

In spatial terms (Echeandia & Wensing's form), with S_j the joint axes, V_i the links' twists and
G_i their inertias, all in one frame, Ṡ_j = ad_{V_j} S_j and Ġ_i = −ad_{V_i}ᵀ G_i − G_i ad_{V_i}:

    C = Σ_i J_iᵀ (G_i J̇_i + B_i J_i),   B_i = ½ (Ġ_i − ad*(G_i V_i)),   ad*(w) T = ad_Tᵀ w.

Summed over the links below each joint b (composite inertia G^c_b, its rate Ġ^c_b and the
subtree's momentum h^c_b = Σ G_i V_i), every entry involving b and an ancestor a (a ⪯ b) is

    C_ab = S_aᵀ F1_b,   C_ba = Ṡ_aᵀ F2_b + S_aᵀ F4_b   (a ≠ b),
    F1_b = G^c_b Ṡ_b + P − Q,   F2_b = G^c_b S_b,   F4_b = P + Q,   P = ½ Ġ^c_b S_b,   Q = ½ ad_{S_b}ᵀ h^c_b,

and every other entry is 0. In the links' own frames (the kernels) S_b is X_b, Ṡ_b is ad_{T_b} X_b,
G^c_b and Ġ^c_b are composites carried inward like :mod:`.crba`'s (:meth:`.SpatialInertia.rate`
keeps an inertia's form), h^c_b is carried inward like a wrench, and F1, F2, F4 are carried up the
path with Adᵀ (eq. 4.10) to each ancestor a, where X_a and ad_{T_a} X_a read them.
"""
from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from . import crba, rnea
from .multibody import RigidBodyTree, Step, inline
from .spatial_inertia import SpatialInertia, ad_apply, ad_dual_apply, dot

Matrix = sp.Matrix


def _bound_inertia(step: Step, name: str, G: SpatialInertia) -> SpatialInertia:
    return SpatialInertia.from_entries(step(name, Matrix(G.entries())))


def coriolis_matrix(tree: RigidBodyTree, joints: Sequence, q_dot: Matrix, step: Step = inline) -> Matrix:
    """C(q, q̇) (n×n) of the Christoffel symbols (module docstring)."""
    N = tree.N
    T = {i: m.T for i, m in rnea.motions(tree, joints, q_dot, None, None, form=rnea.Spatial, step=step).items()}
    Gc = crba.composite_inertias(tree, joints, step)
    Kc: list = [None] * N
    hc: list = [None] * N
    up_K: dict = {}
    up_h: dict = {}
    for i in reversed(range(N)):
        G = tree.inertia(i)
        k, h = G.rate(T[i]), G.momentum(T[i])
        for c in tree.children(i):
            k, h = k + up_K[c], h + up_h[c]
        Kc[i] = _bound_inertia(step, f"Kc{i}", k)
        hc[i] = step(f"hc{i}", h)
        if tree.parent(i) >= 0:
            J = joints[i]
            up_K[i] = _bound_inertia(step, f"Kp{i}", J.inertia_to_parent(Kc[i], lambda M, i=i: step(f"Ke{i}", M)))
            up_h[i] = J.wrench_to_parent(hc[i], lambda M, i=i: step(f"he{i}", M))
    half = sp.Rational(1, 2)
    Sd = {i: step(f"Sd{i}", ad_apply(T[i], tree.axis(i))) for i in range(N)}  # Ṡ_i in Ψ_i
    C = sp.zeros(N, N)
    for b in range(N):
        X = tree.axis(b)
        P = half * Kc[b].momentum(X)
        Q = -half * ad_dual_apply(X, hc[b])  # ½ ad_Xᵀ h
        F1 = step(f"Fa{b}_{b}", Gc[b].momentum(Sd[b]) + P - Q)
        F2 = step(f"Fb{b}_{b}", Gc[b].momentum(X))
        F4 = step(f"Fc{b}_{b}", P + Q)
        C[b, b] = dot(X, F1)
        j = b
        while tree.parent(j) >= 0:
            J = joints[j]
            F1, F2, F4 = (J.wrench_to_parent(F, lambda M, t=t, j=j: step(f"F{t}e{j}_{b}", M))
                          for t, F in (("a", F1), ("b", F2), ("c", F4)))
            j = tree.parent(j)
            if tree.parent(j) >= 0:
                F1, F2, F4 = (step(f"F{t}{j}_{b}", F) for t, F in (("a", F1), ("b", F2), ("c", F4)))
            Xa = tree.axis(j)
            C[j, b] = dot(Xa, F1)
            C[b, j] = dot(Sd[j], F2) + dot(Xa, F4)
    return tree.per_coordinate_matrix(C)


__all__ = ["coriolis_matrix"]
