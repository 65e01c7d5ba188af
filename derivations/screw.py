"""Section 4.4: Mozzi–Chasles (Thm 1, eq. 4.11) and Poinsot (Thm 2, eq. 4.12).

The axis point is the one closest to the origin: r ⊥ ω (r ⊥ F), which makes (r, λ) unique.
Degenerate cases (DESIGN): ω = 0, v ≠ 0 gives point 0, direction v/|v|, pitch +∞; a zero twist gives
zeros and pitch 0; likewise F = 0 for a wrench with τ in the role of v.
The branches test exact zeros, so NaN input falls through to the general branch and stays NaN;
the vector whose norm is needed is scaled by its largest entry before it is squared (:func:`_axis`),
so the axis is right for every finite ω ≠ 0, however small or large.
"""
from __future__ import annotations

import sympy as sp

from . import types as t

Matrix = sp.Matrix


def _scaled(e: Matrix):
    """(ê, t, q): e divided by its largest entry t = max |e_i| (ê's entries in [−1, 1]) and
    q = |ê|² ∈ [1, 3], so |e| = t √q with no square that can under- or overflow; t = q = 1 for
    e = 0, so that nothing divides by 0. max is NaN-propagating: a NaN entry makes all three NaN."""
    t = sp.Max(*(sp.Abs(x) for x in e))
    zero = sp.Eq(t, 0)
    eh = (e / sp.Piecewise((1, zero), (t, True))).applyfunc(whole)
    return eh, t, sp.Piecewise((1, zero), (eh.dot(eh), True))


def whole(x):
    """x, for a quotient with |x| ≤ 1, written Max(x, −1) (= x) so that SymPy keeps it whole:
    it would otherwise distribute the square over it, (e/t)² → e²/t², and e² is what underflows."""
    return sp.Max(x, -1)


def _axis(u: Matrix, m: Matrix):
    """Solve m = r × u + λ u with r ⊥ u: r = u × m / |u|², λ = u·m / |u|², direction u / |u|
    (for u = 0: point 0, direction m / |m|, pitch +∞; all zero, pitch 0, for u = m = 0).

    Floating point: |u|² under- or overflows long before u does (|u| < 1.5e-154 or > 1.3e154 in
    double), so u is scaled first (:func:`_scaled`, u = t ê, |u|² = t² q): r = (ê × m)/(t q),
    λ = (ê·m)/(t q), direction ê/√q, and m likewise for the pure translation's direction. No
    branch divides by 0 even where it is not selected (no floating-point exception on valid input).
    The branch conditions test exact zeros and the default branches are the general formulas, so
    a NaN falls through to them and stays NaN."""
    uh, tu, qu = _scaled(u)
    mh, tm, qm = _scaled(m)
    pure = sp.Eq(tu, 0)          # u = 0 exactly (|u|² = 0 would also hold for a tiny u)
    k = 1 / (sp.Piecewise((1, pure), (tu, True)) * qu)
    rm = uh.cross(m)
    point = sp.Matrix([sp.Piecewise((0, pure), (rm[i] * k, True)) for i in range(3)])
    d, d_deg = uh / sp.sqrt(qu), mh / sp.sqrt(qm)
    direction = sp.Matrix([sp.Piecewise((d_deg[i], pure), (d[i], True)) for i in range(3)])
    pitch = sp.Piecewise((sp.oo, sp.And(pure, tm > 0)), (uh.dot(m) * k, True))
    return point, direction, pitch


def nonzero_case(expr, *vectors):
    """``expr`` (an output of :func:`_axis`) where each of ``vectors`` is ≠ 0: its scale
    max |e_i| is > 0, so the guards take their default branches and ``whole(x)`` is x. For the
    proofs, which check each case's formulas as rational identities."""
    scales = [sp.Max(*(sp.Abs(x) for x in e)) for e in vectors]
    subs = {}
    for scale in scales:
        subs[sp.Eq(scale, 0)] = sp.false
        subs[sp.StrictGreaterThan(scale, 0)] = sp.true
    out = expr.xreplace(subs) if subs else expr
    return out.replace(lambda z: isinstance(z, sp.Max) and -1 in z.args and len(z.args) == 2,
                       lambda z: [a for a in z.args if a != -1][0])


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
