r"""Inertia that a joint cannot move, carried by the joint's parent instead: fewer nonzero inertial
parameters, the same dynamics.

Part of a link's spatial inertia, δG, neither feels nor shows the motion of the link's own joint
when

    δG X = 0   and   ad_Xᵀ δG + δG ad_X = 0

(it gives the joint's motion no momentum, and the joint's motion leaves it unchanged, so
Ad_{E⁻¹}ᵀ δG Ad_{E⁻¹} = δG for E = exp([X] θ)). Then the link's kinetic energy ½ T_iᵀ δG T_i, with
T_i = Ad_{L_i⁻¹} T_λ + X θ̇_i, is ½ T_λᵀ (Ad_{O⁻¹}ᵀ δG Ad_{O⁻¹}) T_λ: that of δG fixed to the
parent at the joint's origin; and its potential energy in gravity is unchanged as well (its centre
of mass lies on the joint's axis). Moving δG to the parent, as Ad_{O⁻¹}ᵀ δG Ad_{O⁻¹}, leaves the
Lagrangian, and so M(q), C(q, q̇), τ_g(q) and the inverse dynamics, exactly as they were (claims
``dynamics:regrouping-invariant`` and ``dynamics:regrouping``). At the root's children the moved
part vanishes: the fixed base absorbs it.

For a revolute joint about a unit axis ω through the joint frame's origin (X = (ω, 0)):
δG = (m, (h·ω) ω, λ (1 − ω ωᵀ)): the link's whole mass, the part of its first moment along the
axis, and a rotational inertia symmetric about the axis, λ (1 − ω ωᵀ) = tr(K_δ) 1 − K_δ with
K_δ = λ ω ωᵀ, a rod along the axis: λ = ωᵀ K ω clears the second moment K = Σ m r rᵀ along the
axis (the form :meth:`.SpatialInertia.newton_euler` reads; for a joint about z, K_zz = 0 and seven
parameters remain, the classical base parameters of the link). For a prismatic joint (X = (0, y)): δG = (0, 0, I_o), the whole rotational
inertia. Helical joints keep their inertia.

Leaves first, so a link's regrouped parameters already hold what its children moved into it.
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from . import se3
from .chain import product as _mul
from .multibody import RigidBodyTree
from .spatial_inertia import SpatialInertia, dot

Matrix = sp.Matrix


def movable_part(G: SpatialInertia, X: Matrix) -> SpatialInertia | None:
    """δG of the module docstring for a body with inertia G on a joint with axis X (None: none)."""
    w, y = X[:3, 0], X[3:, 0]
    if all(e == 0 for e in y) and any(e != 0 for e in w):
        h_axis = w * dot(w, G.first_moment)
        lam = dot(w, _mul(G.second_moment(), w))  # K's part along the axis: a rod on it, λ ω ωᵀ
        return SpatialInertia(G.mass, h_axis, lam * (sp.eye(3) - _mul(w, w.T)))
    if all(e == 0 for e in w):
        return SpatialInertia(sp.Integer(0), sp.zeros(3, 1), Matrix(G.rotational))
    return None


def _minus(G: SpatialInertia, d: SpatialInertia) -> SpatialInertia:
    """G − δG, its second moment K − K_δ kept exactly (K_δ = λ ω ωᵀ clears K along the axis: for a
    coordinate axis that entry is x − x, exactly 0, where ½ tr(I) − I_kk of the difference would
    leave a rounding residue)."""
    K = G.second_moment() - d.second_moment()
    return SpatialInertia(G.mass - d.mass, G.first_moment - d.first_moment, G.rotational - d.rotational, K)


def regroup(tree: RigidBodyTree) -> RigidBodyTree:
    """The same tree with each body's movable part (module docstring) carried by its parent."""
    G = [tree.inertia(i) for i in range(tree.N)]
    for i in reversed(range(tree.N)):
        d = movable_part(G[i], tree.axis(i))
        if d is None:
            continue
        G[i] = _minus(G[i], d)
        lam = tree.parent(i)
        if lam >= 0:
            O = tree.bodies[i].origin
            G[lam] = G[lam] + d.transformed(se3.rotation(O), se3.translation(O))
    return RigidBodyTree(tuple(replace(b, inertia=g) for b, g in zip(tree.bodies, G)), tree.n)


__all__ = ["movable_part", "regroup"]
