r"""Claims of section 4.4, Geometric Interpretation: Mozzi–Chasles (Thm 1, eq. 4.11) and Poinsot
(Thm 2, eq. 4.12): existence, uniqueness of (r, λ) with r ⊥ ω (r ⊥ F), and the degenerate cases.

The kernels `screw_axis` / `wrench_axis` are Piecewise; a proof takes the branch of the case it is
about (ω ≠ 0, ω = 0 ≠ v, zero; `screw.nonzero_case`) and checks it as a rational identity.
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import screw
from . import FALSE, checker as ck, claim

Matrix = sp.Matrix


def _case(axis, *nonzero):
    """The kernel's outputs in the case where each vector of ``nonzero`` is ≠ 0 (`screw.nonzero_case`:
    its branch conditions decided, its scaling written plainly)."""
    return tuple(screw.nonzero_case(o, *nonzero) for o in axis)


def _existence(split, axis_fn, name: str):
    """(u, m) ↦ m = r × u + λ u with (r, λ) from the kernel's general branch, for u ≠ 0."""
    X = pz.vector(name, 6)
    u, m = split(X)
    r, d, lam = _case(axis_fn(X), u)
    ck.require_equal(r.cross(u) + lam * u, m, "m = r x u + lambda u")
    ck.require_zero(r.dot(u), "r . u = 0")
    ck.require_zero(d.dot(d) - 1, "unit direction")
    ck.require_zero(d.cross(u), "direction along u")
    ck.require(sp.simplify(d.dot(u).subs({u[0]: 1, u[1]: 0, u[2]: 0})) == 1, "direction is +u/|u| at u = e_x")


def _uniqueness(name: str):
    """If r × u + λ u = r' × u + λ' u, r·u = r'·u = 0 and u ≠ 0, then (r, λ) = (r', λ')."""
    u, r, s = pz.vector(name + "u"), pz.vector(name + "r"), pz.vector(name + "s")
    lam, mu = sp.symbols(f"{name}l {name}m", real=True)
    m = r.cross(u) + lam * u
    # any solution is recovered by the formulas: λ = u·m/|u|², r = u × m/|u|² + (u·r/|u|²) u
    uu = u.dot(u)
    ck.require_equal(u.dot(m) / uu, lam, "lambda = u.m/|u|^2")
    ck.require_equal(u.cross(m) / uu + (u.dot(r) / uu) * u, r, "r = u x m/|u|^2 + (u.r/|u|^2) u")
    # so with r ⊥ u, r = u × m / |u|²: unique. Without it, the solutions are the line r + μ u:
    ck.require_equal((r + mu * u).cross(u) + lam * u, m, "the line r + mu u")
    # and a difference d = r − s with d × u = 0, d·u = 0 has |d|²|u|² = |d × u|² + (d·u)² = 0 (Lagrange)
    d = r - s
    ck.require_equal(d.dot(d) * uu, d.cross(u).dot(d.cross(u)) + d.dot(u) ** 2, "Lagrange identity")


@claim("eq:4.11", line=289, kind="false",
       statement=r"$\forall \begin{pmatrix} w \\ v \end{pmatrix}, \exists r, \lambda\ s.t.\ \begin{pmatrix} w \\ v \end{pmatrix} = "
       r"\begin{pmatrix} w \\ r \wedge w \end{pmatrix} + \lambda \begin{pmatrix} 0 \\ w \end{pmatrix}$",
       status=FALSE,
       correction=r"$\forall \begin{pmatrix} w \\ v \end{pmatrix}$ with $w \ne 0$: $r = \frac{w \wedge v}{|w|^2}$, "
                  r"$\lambda = \frac{w \cdot v}{|w|^2}$ satisfy it (and are unique with $r \perp w$, thm:1:unique); "
                  r"for $w = 0$ there is no $(r, \lambda)$ unless $v = 0$",
       method=r"The general branch of `screw.screw_axis` (for $w \ne 0$): $r \wedge w + \lambda w = v$ and "
              r"$r \cdot w = 0$ cancel exactly, $w/|w|$ is a unit vector along $w$.")
def eq_4_11():
    _existence(lambda X: (X[:3, :], X[3:, :]), screw.screw_axis, "t")


@eq_4_11.counterexample
def _():
    r, lam = pz.vector("r"), sp.Symbol("lambda", real=True)
    w, v = Matrix([0, 0, 0]), Matrix([1, 0, 0])
    rhs = Matrix.vstack(w, r.cross(w)) + lam * Matrix.vstack(sp.zeros(3, 1), w)
    ck.require_equal(rhs, sp.zeros(6, 1), "for w = 0 the right side is 0 for every r, lambda")
    return ck.refute_equal(sp.zeros(6, 1), Matrix.vstack(w, v),
                           r"The pure translation $(w, v) = (0, 0, 0, 1, 0, 0)$: for $w = 0$ the right-hand side is "
                           r"$0$ for every $r, \lambda$.")


@claim("thm:1", line=287, kind="notation",
       statement=r"Mozzi's theorem states that any element of $SE(3)$ can be described as a pure instantaneous "
                 r"rotation around an axis plus a pure instantaneous translation along the same axis",
       status=FALSE,
       correction=r"any element of $se(3)$, a twist $(w, v)$ (not of the group $SE(3)$, whose elements are poses), is "
                  r"a rotation about an axis plus a translation along it, as (4.11) writes it: for $w \ne 0$ about the "
                  r"axis through $r = \frac{w \wedge v}{|w|^2}$ along $w$, with pitch $\lambda = \frac{w \cdot v}{|w|^2}$ "
                  r"(eq:4.11, corrected), a twist with $w = 0$ being a pure translation (thm:1:degenerate)",
       method=r"The general branch of `screw.screw_axis` as in eq:4.11. The sentence's own slip is the group: its "
              r"mathematical exception, $w = 0$, is counted once, under eq:4.11.",
       uses=("eq:4.11", "thm:1:unique", "thm:1:degenerate"))
def thm_1():
    _existence(lambda X: (X[:3, :], X[3:, :]), screw.screw_axis, "t")


@thm_1.type_argument
def _():
    H, T = sp.eye(4), pz.twist("t")
    return ck.refute(H.shape == (4, 4) and T.shape == (6, 1),
                     r"$H = I_4$ is an element of $SE(3)$, a $4\times 4$ matrix; the decomposition (4.11) is of "
                     r"pairs $(w, v) \in \mathbb{R}^6$, twists, elements of $se(3)$.")


@claim("thm:1:unique", line=289, origin="screwgen",
       statement=r"$(r, \lambda)$ in (4.11) is unique when $r \perp w$ ($w \ne 0$): the point on the axis closest to the origin; "
       r"without $r \perp w$ the points $r$ form the line through $r$ spanned by $w$",
       method=r"For $v = r \wedge w + \lambda w$: $\lambda = w\cdot v/|w|^2$ and $r = w \wedge v/|w|^2 + "
              r"(w\cdot r/|w|^2)\,w$ identically (rational), so $r \perp w$ fixes $r$; every $r + \mu w$ solves it; "
              r"Lagrange's identity $|d|^2|w|^2 = |d\wedge w|^2 + (d\cdot w)^2$.")
def thm_1_unique():
    _uniqueness("m")


@claim("thm:1:axis", line=293,
       statement=r"$v$ is the velocity of an imaginary point passing through the origin of the coordinate system in which the "
       r"twist is expressed; the line passing through $r$ and spanned by $w$ is left invariant by the rotation",
       method=r"The velocity field of $T = (w, v)$ is $u(x) = v + w \wedge x$ (eq. 4.7: $\tilde T P$); $u(0) = v$, and "
              r"for $v = r \wedge w + \lambda w$, $u(r + \mu w) = \lambda w$ is along the line (polynomial identities).")
def thm_1_axis():
    w, r, x = pz.vector("w"), pz.vector("r"), pz.vector("x")
    lam, mu = sp.symbols("lam mu", real=True)
    v = r.cross(w) + lam * w
    T = Matrix.vstack(w, v)
    from .. import se3
    u = lambda y: (se3.hat(T) * Matrix.vstack(y, Matrix([1])))[:3, :]
    ck.require_equal(u(x), v + w.cross(x), "velocity field")
    ck.require_equal(u(sp.zeros(3, 1)), v, "u(0) = v")
    ck.require_equal(u(r + mu * w), lam * w, "axis invariant")


@claim("thm:1:degenerate", line=289, origin="screwgen",
       statement=r"(degenerate cases of Thm 1) $w = 0$, $v \ne 0$: a pure translation, no finite axis: point $0$, direction "
       r"$v/|v|$, pitch $+\infty$; $w = v = 0$: zeros and pitch $0$",
       method="`screw.screw_axis` at $w = 0$: its branch conditions evaluate exactly ('$w = 0$' is true), the "
              r"degenerate branch (for $v \ne 0$) gives $0$, $v/|v|$ (a unit vector) and $\infty$; at $T = 0$ "
              r"every output is $0$.")
def thm_1_degenerate():
    _degenerate(lambda v: Matrix.vstack(sp.zeros(3, 1), v), screw.screw_axis)


def _degenerate(make, axis_fn):
    v = pz.vector("v")
    axis = axis_fn(make(v))
    # at u = 0 exactly the conditions on u evaluate; the pitch's is then 'max |v_i| > 0', i.e. v != 0
    pure_cond = axis[2].args[0][1]
    ck.require(pure_cond == (sp.Max(*(sp.Abs(x) for x in v)) > 0), "the pure branch applies exactly when v != 0")
    point, direction, pitch = _case(axis, v)
    ck.require_equal(point, sp.zeros(3, 1), "point 0")
    ck.require(pitch == sp.oo, "pitch +oo")
    ck.require_zero(direction.dot(direction) - 1, "unit direction")
    ck.require_zero(direction.cross(v), "direction along v")
    zero = axis_fn(make(sp.zeros(3, 1)))
    ck.require_equal(zero[0], sp.zeros(3, 1), "zero: point")
    ck.require_equal(zero[1], sp.zeros(3, 1), "zero: direction")
    ck.require(zero[2] == 0, "zero: pitch")


@claim("eq:4.12", line=297, kind="false",
       statement=r"$\forall \begin{pmatrix} \tau \\ F \end{pmatrix}, \exists r, \lambda\ s.t.\ \begin{pmatrix} \tau \\ F \end{pmatrix} "
       r"= \begin{pmatrix} r \wedge F \\ F \end{pmatrix} + \lambda \begin{pmatrix} F \\ 0 \end{pmatrix}$",
       status=FALSE,
       correction=r"$\forall \begin{pmatrix} \tau \\ F \end{pmatrix}$ with $F \ne 0$: $r = \frac{F \wedge \tau}{|F|^2}$, "
                  r"$\lambda = \frac{F\cdot\tau}{|F|^2}$ satisfy it (unique with $r \perp F$, thm:2:unique); for $F = 0$ "
                  r"there is no $(r, \lambda)$ unless $\tau = 0$",
       method=r"The general branch of `screw.wrench_axis` (for $F \ne 0$): $r \wedge F + \lambda F = \tau$ and "
              r"$r\cdot F = 0$ cancel exactly.")
def eq_4_12():
    _existence(lambda X: (X[3:, :], X[:3, :]), screw.wrench_axis, "w")


@eq_4_12.counterexample
def _():
    r, lam = pz.vector("r"), sp.Symbol("lambda", real=True)
    tau, F = Matrix([1, 0, 0]), Matrix([0, 0, 0])
    rhs = Matrix.vstack(r.cross(F), F) + lam * Matrix.vstack(F, sp.zeros(3, 1))
    ck.require_equal(rhs, sp.zeros(6, 1), "for F = 0 the right side is 0 for every r, lambda")
    return ck.refute_equal(sp.zeros(6, 1), Matrix.vstack(tau, F),
                           r"The pure torque $(\tau, F) = (1, 0, 0, 0, 0, 0)$: for $F = 0$ the right-hand side is $0$ "
                           r"for every $r, \lambda$.")


@claim("thm:2", line=295, kind="notation",
       statement=r"Poinsot's theorem states that any element of the dual $SE^*(3)$ can be split as a sum of two terms",
       status=FALSE,
       correction=r"any element of the dual $se^*(3)$ of the Lie algebra, a wrench $(\tau, F)$, splits as in (4.12): "
                  r"for $F \ne 0$ a pure force $F$ along the line through $r = \frac{F \wedge \tau}{|F|^2}$ plus a pure "
                  r"torque $\lambda F$, $\lambda = \frac{F\cdot\tau}{|F|^2}$ (eq:4.12, corrected), a wrench with $F = 0$ "
                  r"being a pure torque (thm:2:degenerate)",
       method=r"The general branch of `screw.wrench_axis` as in eq:4.12. The sentence's own slip is the space: "
              r"$SE^*(3)$, a dual of the group, is not defined; its mathematical exception, $F = 0$, is counted once, "
              r"under eq:4.12.",
       uses=("eq:4.12", "thm:2:unique", "thm:2:degenerate"))
def thm_2():
    _existence(lambda X: (X[3:, :], X[:3, :]), screw.wrench_axis, "w")


@thm_2.type_argument
def _():
    H, W = sp.eye(4), pz.vector("w", 6)
    return ck.refute(H.shape == (4, 4) and W.shape == (6, 1),
                     r"$SE(3)$ is a group of $4\times 4$ matrices (e.g. $I_4$), not a vector space, so it has no dual "
                     r"$SE^*(3)$; the wrenches $(\tau, F) \in \mathbb{R}^6$ split by (4.12) are the dual $se^*(3)$ of "
                     r"the Lie algebra.")


@claim("thm:2:unique", line=297, origin="screwgen",
       statement=r"$(r, \lambda)$ in (4.12) is unique when $r \perp F$ ($F \ne 0$); without it the points $r$ form the line "
       r"through $r$ spanned by $F$",
       method=r"As thm:1:unique with $(F, \tau)$ in the roles of $(w, v)$.")
def thm_2_unique():
    _uniqueness("f")


@claim("thm:2:degenerate", line=297, origin="screwgen",
       statement=r"(degenerate cases of Thm 2) $F = 0$, $\tau \ne 0$: a pure torque: point $0$, direction $\tau/|\tau|$, pitch "
       r"$+\infty$; $\tau = F = 0$: zeros and pitch $0$",
       method="`screw.wrench_axis` at $F = 0$, as thm:1:degenerate.")
def thm_2_degenerate():
    _degenerate(lambda tau: Matrix.vstack(tau, sp.zeros(3, 1)), screw.wrench_axis)
