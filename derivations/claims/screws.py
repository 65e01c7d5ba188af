r"""Claims of section 4.4, Geometric Interpretation: Mozzi–Chasles (Thm 1, eq. 4.11) and Poinsot
(Thm 2, eq. 4.12): existence, uniqueness of (r, λ) with r ⊥ ω (r ⊥ F), and the degenerate cases.

The kernels `screw_axis` / `wrench_axis` are Piecewise; a proof takes the branch of the case it is
about (ω ≠ 0, ω = 0 ≠ v, zero; `screw.nonzero_case`) and checks it as a rational identity.
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import screw, se3, wrench
from . import symbols as sy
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


@claim("eq:4.11", line=289, kind="false",
       statement=r"$\forall \begin{pmatrix} w \\ v \end{pmatrix}, \exists r, \lambda \ s.t. \implies "
                 r"\underbrace{\begin{pmatrix} w \\ v \end{pmatrix}}_{twist} = \underbrace{\begin{pmatrix} w \\ r \wedge w "
                 r"\end{pmatrix}}_{rotation} + \underbrace{\lambda \begin{pmatrix} 0 \\ w \end{pmatrix}}_{translation}$",
       status=FALSE,
       correction=r"$\forall \begin{pmatrix} w \\ v \end{pmatrix}$ with $w \ne 0$: $r = \frac{w \wedge v}{|w|^2}$, "
                  r"$\lambda = \frac{w \cdot v}{|w|^2}$ satisfy it (and are unique with $r \perp w$, thm:1:unique); "
                  r"for $w = 0$ there is no $(r, \lambda)$ unless $v = 0$ (and the $\implies$ after 's.t.' is stray)",
       method=r"The general branch of `screw.screw_axis` (for $w \ne 0$): $r \wedge w + \lambda w = v$ and "
              r"$r \cdot w = 0$ cancel exactly, $w/|w|$ is a unit vector along $w$.",
       uses=("thm:1:unique",))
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
       statement=r"Mozzi's theorem … states that any element of SE(3) can be described as a pure instantaneous "
                 r"rotation around an axis plus a pure instantaneous translation along the same axis",
       status=FALSE,
       correction=r"any element of $se(3)$, a twist $(w, v)$, which is what (4.11) decomposes, can be described as a pure "
                  r"instantaneous rotation around an axis plus a pure instantaneous translation along the same axis: "
                  r"for $w \ne 0$ the axis through $r = \frac{w \wedge v}{|w|^2}$ along $w$, with pitch "
                  r"$\lambda = \frac{w \cdot v}{|w|^2}$ (eq:4.11, corrected); a twist with $w = 0$ is a pure translation "
                  r"(thm:1:degenerate). The slip is the space named, not the theorem: for an element of $SE(3)$, a "
                  r"finite displacement, the same words without 'instantaneous' are Chasles' theorem, also true: it "
                  r"rotates about an axis and slides along it (log:se3:screw; the footnote's 'Chasles' decomposition "
                  r"theorem')",
       method=r"The twist $(w, v)$ of (4.11) is an element of $se(3)$: `se3.hat` maps it into the set (4.6) and "
              r"`se3.vee` gives it back (eq:4.6); the decomposition itself is eq:4.11 (corrected) with thm:1:unique "
              r"and thm:1:degenerate, and the finite displacement's is log:se3:screw. The sentence's own slip is the "
              r"space; its mathematical exception, $w = 0$, is counted once, under eq:4.11.",
       uses=("eq:4.6", "eq:4.11", "thm:1:unique", "thm:1:degenerate", "log:se3:screw"))
def thm_1():
    T = pz.twist("t")
    ck.require_zero(ck.in_se3_algebra(se3.hat(T)), r"$\tilde T \in se(3)$")
    ck.require_equal(se3.vee(se3.hat(T)), T, r"$(\tilde T)^\vee = T$")


@thm_1.type_argument
def _():
    H, T = sp.eye(4), se3.hat(pz.twist("t"))
    return ck.refute(H[3, 3] == 1 and T[3, 3] == 0 and T[3, :] == sp.zeros(1, 4),
                     r"An element of $SE(3)$ is a pose, a $4\times 4$ matrix $\begin{pmatrix} R & p\\ 0 & 1"
                     r"\end{pmatrix}$ (e.g. $I_4$), not a motion: an instantaneous rotation or translation is a "
                     r"velocity. What (4.11) decomposes is a twist $(w, v)$, an element of $se(3)$, whose matrices "
                     r"$\begin{pmatrix}\tilde w & v\\ 0 & 0\end{pmatrix}$ (eq. 4.6) have the last row $0$: none of them "
                     r"is in $SE(3)$.")


@claim("thm:1:unique", line=289, origin="screwgen",
       statement=r"$(r, \lambda)$ in (4.11) is unique when $r \perp w$ ($w \ne 0$): the point on the axis closest to the origin; "
       r"without $r \perp w$ the points $r$ form the line through $r$ spanned by $w$",
       method=r"For $v = r \wedge w + \lambda w$: $\lambda = w\cdot v/|w|^2$ and $r = w \wedge v/|w|^2 + "
              r"(w\cdot r/|w|^2)\,w$ identically (rational), so $r \perp w$ fixes $r$; every $r + \mu w$ solves it; "
              r"Lagrange's identity $|d|^2|w|^2 = |d\wedge w|^2 + (d\cdot w)^2$.")
def thm_1_unique():
    u, r, s = pz.vector("mu"), pz.vector("mr"), pz.vector("ms")
    lam, mu = sp.symbols("ml mm", real=True)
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


@claim("thm:1:axis", line=293,
       statement=r"Examination of this equation together with Fig. 4.6a shows that v is the velocity of an imaginary "
                 r"point passing through the origin of the coordinate system in which the twist is expressed and "
                 r"moving together with the object. The twist can be associated with a geometrical line, namely the "
                 r"line passing through r and spanned by w, which is left invariant by the rotation",
       assumes=r"$w \ne 0$: for $w = 0$ the 'line spanned by $w$' is a point, and a pure translation has no axis "
               r"(see thm:1:degenerate)",
       method=r"The velocity field of $T = (w, v)$ is $u(x) = v + w \wedge x$ ($\dot P = \tilde T P$, twist:point-rate "
              r"and eq. 4.7); $u(0) = v$, and for $v = r \wedge w + \lambda w$, $u(r + \mu w) = \lambda w$ is along the "
              r"line (polynomial identities).",
       uses=("twist:point-rate", "eq:4.7"))
def thm_1_axis():
    w, r, x = pz.vector("w"), pz.vector("r"), pz.vector("x")
    lam, mu = sp.symbols("lam mu", real=True)
    v = r.cross(w) + lam * w
    T = Matrix.vstack(w, v)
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
       statement=r"$\forall \begin{pmatrix} \tau \\ F \end{pmatrix}, \exists r, \lambda \ s.t. \implies "
                 r"\begin{pmatrix} \tau \\ F \end{pmatrix} = \underbrace{\begin{pmatrix} r \land F \\ F "
                 r"\end{pmatrix}}_{force} + \underbrace{\lambda \begin{pmatrix} F \\ 0 \end{pmatrix}}_{torque}$",
       status=FALSE,
       correction=r"$\forall \begin{pmatrix} \tau \\ F \end{pmatrix}$ with $F \ne 0$: $r = \frac{F \wedge \tau}{|F|^2}$, "
                  r"$\lambda = \frac{F\cdot\tau}{|F|^2}$ satisfy it (unique with $r \perp F$, thm:2:unique); for $F = 0$ "
                  r"there is no $(r, \lambda)$ unless $\tau = 0$ (and the $\implies$ after 's.t.' is stray)",
       method=r"The general branch of `screw.wrench_axis` (for $F \ne 0$): $r \wedge F + \lambda F = \tau$ and "
              r"$r\cdot F = 0$ cancel exactly.",
       uses=("thm:2:unique",))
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
       statement=r"The decomposition of twists using Mozzi's theorem, can be given for wrenches by its dual analogous "
                 r"theorem, called Poinsot's theorem. This theorem states that any element of the dual $SE^*(3)$ can "
                 r"be split as a sum of two terms",
       status=FALSE,
       correction=r"any element of $se^*(3)$, the dual of the Lie algebra $se(3)$, a wrench $(\tau, F)$, which is what "
                  r"(4.12) splits, can be split as a sum of two terms: for $F \ne 0$ a pure force $F$ along the line "
                  r"through $r = \frac{F \wedge \tau}{|F|^2}$ and a pure torque $\lambda F$, "
                  r"$\lambda = \frac{F\cdot\tau}{|F|^2}$ (eq:4.12, corrected, and thm:2:interpretation); a wrench with "
                  r"$F = 0$ is a pure torque (thm:2:degenerate). The slip is the space named, not the theorem: "
                  r"Poinsot's theorem, that every system of forces on a rigid body reduces to a force along a line and "
                  r"a couple about that line, is true",
       method=r"A wrench is a linear function on twists, its value the power (power:def, corrected): "
              r"$W(T_1 + a T_2) = W T_1 + a\, W T_2$, so wrenches are the dual of $se(3)$; the split itself is eq:4.12 "
              r"(corrected) with thm:2:unique, thm:2:degenerate and thm:2:interpretation. The sentence's own slip is "
              r"the space; its mathematical exception, $F = 0$, is counted once, under eq:4.12.",
       uses=("power:def", "eq:4.12", "thm:2:unique", "thm:2:degenerate", "thm:2:interpretation"))
def thm_2():
    W, T1, T2 = pz.vector("w", 6), pz.twist("t"), pz.twist("u")
    a = sp.Symbol("a", real=True)
    ck.require_equal(wrench.power(W, T1 + a * T2), wrench.power(W, T1) + a * wrench.power(W, T2),
                     "a wrench is a linear function of the twist")


@thm_2.type_argument
def _():
    H, W = sp.eye(4), pz.vector("w", 6)
    return ck.refute((H + H)[3, 3] == 2 and (H + H).det() == 16 and W.shape == (6, 1),
                     r"$SE(3)$ is a group of $4\times 4$ matrices, not a vector space ($I_4 + I_4 = 2 I_4$ is not in it: "
                     r"its last row is $(0, 0, 0, 2)$, its determinant 16), so it has no dual $SE^*(3)$; the wrenches "
                     r"$(\tau, F) \in \mathbb{R}^6$ split "
                     r"by (4.12) are the dual $se^*(3)$ of the Lie algebra.")


@claim("thm:2:unique", line=297, origin="screwgen",
       statement=r"$(r, \lambda)$ in (4.12) is unique when $r \perp F$ ($F \ne 0$); without it the points $r$ form the line "
       r"through $r$ spanned by $F$",
       method=r"thm:1:unique with $(F, \tau)$ in the roles of $(w, v)$: exchanging the two halves of a 6-vector maps "
              r"(4.12)'s right-hand side to (4.11)'s, exactly.",
       uses=("thm:1:unique",))
def thm_2_unique():
    r, F = pz.vector("r"), pz.vector("f")
    lam = sp.Symbol("lambda", real=True)
    swap = lambda X: Matrix.vstack(X[3:, :], X[:3, :])
    poinsot = Matrix.vstack(r.cross(F), F) + lam * Matrix.vstack(F, sp.zeros(3, 1))
    mozzi = Matrix.vstack(F, r.cross(F)) + lam * Matrix.vstack(sp.zeros(3, 1), F)
    ck.require_equal(swap(poinsot), mozzi, r"(4.12) is (4.11) with $(w, v) = (F, \tau)$")


@claim("thm:2:degenerate", line=297, origin="screwgen",
       statement=r"(degenerate cases of Thm 2) $F = 0$, $\tau \ne 0$: a pure torque: point $0$, direction $\tau/|\tau|$, pitch "
       r"$+\infty$; $\tau = F = 0$: zeros and pitch $0$",
       method="`screw.wrench_axis` at $F = 0$, the same check as for `screw_axis` (see thm:1:degenerate).")
def thm_2_degenerate():
    _degenerate(lambda tau: Matrix.vstack(tau, sp.zeros(3, 1)), screw.wrench_axis)


@claim("thm:2:interpretation", line=301,
       statement=r"Analog to the twist, Fig. 4.6b shows how a wrench can be visualized. The first element of the "
                 r"equation (4.12) is representing a pure force applied along the line passing through r. The second is "
                 r"instead a pure torque, which does not need to be associated with a point on an axis of motion",
       assumes=r"$F \ne 0$, for a line along $F$ (for $F = 0$ the first element is zero and there is no line: see "
               r"thm:2:degenerate)",
       method=r"A force $F$ applied at a point $x$ is the pure force $(0, F)$ in a frame at $x$ with the axes of "
              r"$\Psi$; in $\Psi$ it is `wrench_transform` (eq. 4.10, corrected) of it by the translation by $-x$: "
              r"$(x \wedge F, F)$, and for every $x = r + \mu F$ on the line through $r$ along $F$ that is "
              r"$(r \wedge F, F)$, the first element. The second, $(\lambda F, 0)$, is the same wrench about every "
              r"point $x$: no point of application (polynomial identities in $x$, $r$, $F$, $\mu$, $\lambda$).",
       uses=("eq:4.10",))
def thm_2_interpretation():
    r, F, x = pz.vector("r"), pz.vector("f"), pz.vector("x")
    lam, mu = sp.symbols("lambda mu", real=True)
    about_origin = lambda W_at_x, at: wrench.wrench_transform(sy.translation(*(-at)), W_at_x)
    force = Matrix.vstack(sp.zeros(3, 1), F)
    ck.require_equal(about_origin(force, x), Matrix.vstack(x.cross(F), F), r"a force at $x$: $(x \wedge F, F)$")
    ck.require_equal(about_origin(force, r + mu * F), Matrix.vstack(r.cross(F), F),
                     r"every point of the line through $r$ along $F$ gives the first element")
    couple = Matrix.vstack(lam * F, sp.zeros(3, 1))
    ck.require_equal(about_origin(couple, x), couple, "the pure torque is the same about every point")
