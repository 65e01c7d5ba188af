r"""The joint-space mass matrix M(q) by the composite-rigid-body algorithm, in the chapter's terms.

The kinetic energy of the tree is Σ_i ½ T_iᵀ G_i T_i with T_i = J_i q̇ (J_i the body Jacobian of
link i, in Ψ_i), so M = Σ_i J_iᵀ G_i J_i (claim ``dynamics:kinetic-energy``). Grouping the links
below each joint: the composite inertia of the subtree of body i, in Ψ_i,

    G_i^c = G_i + Σ_{children c} Ad_{L_c⁻¹}ᵀ G_c^c Ad_{L_c⁻¹}     (:meth:`.SpatialInertia.transformed`),

and the wrench F = G_i^c X_i (the momentum of the subtree moving with joint i at unit rate) carried
up the path with Adᵀ (eq. 4.10) give every entry that involves joint i:

    M_ii = X_iᵀ G_i^c X_i,   M_ji = M_ij = X_jᵀ (Ad_{L⁻¹}ᵀ … F) for each ancestor j of i

(every other entry is 0: two joints on different branches share no link). Joints of one coordinate
(a mimic) sum: M = Aᵀ M_all A. The full symmetric matrix is returned, each off-diagonal entry
computed once.
"""
from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from .multibody import RigidBodyTree, Step, inline
from .spatial_inertia import SpatialInertia, dot

Matrix = sp.Matrix


def composite_inertias(tree: RigidBodyTree, joints: Sequence, step: Step = inline) -> list[SpatialInertia]:
    """G_i^c per body, in Ψ_i: the inertia of the subtree below joint i (module docstring)."""
    Gc: list = [None] * tree.N
    carried: dict[int, SpatialInertia] = {}
    for i in reversed(range(tree.N)):
        g = tree.inertia(i)
        for c in tree.children(i):
            g = g + carried[c]
        Gc[i] = _bound(step, f"Gc{i}", g)
        if tree.parent(i) >= 0:
            carried[i] = _bound(step, f"Gp{i}", joints[i].inertia_to_parent(Gc[i], lambda M, i=i: step(f"Ge{i}", M)))
    return Gc


def _bound(step: Step, name: str, G: SpatialInertia) -> SpatialInertia:
    return SpatialInertia.from_entries(step(name, Matrix(G.entries())))


def mass_matrix(tree: RigidBodyTree, joints: Sequence, step: Step = inline) -> Matrix:
    """M(q) (n×n, symmetric) by the composite-rigid-body algorithm (module docstring)."""
    N = tree.N
    Gc = composite_inertias(tree, joints, step)
    M = sp.zeros(N, N)
    for i in range(N):
        F = step(f"F{i}_{i}", Gc[i].momentum(tree.axis(i)))
        M[i, i] = dot(tree.axis(i), F)
        j = i
        while tree.parent(j) >= 0:
            F = joints[j].wrench_to_parent(F, lambda M, i=i, j=j: step(f"Fe{j}_{i}", M))
            j = tree.parent(j)
            if tree.parent(j) >= 0:
                F = step(f"F{j}_{i}", F)
            M[j, i] = M[i, j] = dot(tree.axis(j), F)
    return tree.per_coordinate_matrix(M)


__all__ = ["composite_inertias", "mass_matrix"]
