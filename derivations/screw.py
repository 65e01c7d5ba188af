"""Section 4.4: Mozzi–Chasles (Thm 1, eq. 4.11) and Poinsot (Thm 2, eq. 4.12).

The axis point is the one closest to the origin: r ⊥ ω (r ⊥ F), which makes (r, λ) unique.
Degenerate cases (DESIGN): ω = 0, v ≠ 0 gives point 0, direction v/|v|, pitch +∞; a zero twist gives
zeros and pitch 0; likewise F = 0 for a wrench with τ in the role of v.
The branches test exact zeros, so NaN input falls through to the general branch and stays NaN.
"""
from __future__ import annotations

import sympy as sp

from . import types as t

Matrix = sp.Matrix


def _axis(u: Matrix, m: Matrix):
    """Solve m = r × u + λ u with r ⊥ u: r = u × m / |u|², λ = u·m / |u|², direction u / |u|."""
    uu = u.dot(u)
    mm = m.dot(m)
    r = u.cross(m) / uu
    lam = u.dot(m) / uu
    d = u / sp.sqrt(uu)
    d_deg = m / sp.sqrt(mm)
    none = sp.And(sp.Eq(uu, 0), sp.Eq(mm, 0))
    pure = sp.Eq(uu, 0)

    def pick(general, degenerate, zero):
        return sp.Piecewise((zero, none), (degenerate, pure), (general, True))

    point = sp.Matrix([sp.Piecewise((0, pure), (r[k], True)) for k in range(3)])
    direction = sp.Matrix([pick(d[k], d_deg[k], 0) for k in range(3)])
    pitch = pick(lam, sp.oo, 0)
    return point, direction, pitch


def screw_axis(T: t.Twist) -> tuple[t.Vec3, t.Vec3, t.Scalar]:
    """Mozzi–Chasles: the screw axis (point closest to the origin, unit direction) and pitch.

    (r, ω/|ω|, λ) with T = (ω, r × ω) + λ (0, ω) and r ⊥ ω (Thm 1, eq. 4.11):
    r = ω × v / |ω|², λ = ω·v / |ω|²."""
    return _axis(T[:3, 0], T[3:, 0])


def wrench_axis(W: t.Wrench) -> tuple[t.Vec3, t.Vec3, t.Scalar]:
    """Poinsot: the wrench axis (point closest to the origin, unit direction) and pitch.

    (r, F/|F|, λ) with W = (r × F, F) + λ (F, 0) and r ⊥ F (Thm 2, eq. 4.12):
    r = F × τ / |F|², λ = F·τ / |F|²."""
    Wc = W if W.shape[1] == 1 else W.T
    return _axis(Wc[3:, 0], Wc[:3, 0])
