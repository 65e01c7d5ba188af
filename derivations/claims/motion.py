r"""Claims of section 4.2, General Motion: the planar change of coordinates (eq. 4.3), homogeneous
matrices, SE(3) (eq. 4.4, Prop. 3), the inverse of H, its transpose, and the chain rule (eq. 4.5).

H(q, p) with R(q) a rational quaternion rotation and p generic; where an identity needs no
orthogonality the rotation block is a generic matrix.
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import se3
from . import symbols as sy
from . import DEFINITION, FALSE, checker as ck, claim

Matrix = sp.Matrix


_PSI_I = (r"the axes of $\Psi_i$ are orthonormal (the text asks for 'right-handed coordinate frames', line 125, and "
          r"names orthonormality only at line 149): then the coordinates $p^i = (x, y)$ are the coefficients of "
          r"$p - o_i$ on the axes (rot:planar:combination)")


def _planar_change():
    """A planar Ψi with origin o and axes x̂ = (c, s), ŷ = (−s, c) expressed in Ψj: the point with
    Ψi coordinates u is o + u₀x̂ + u₁ŷ in Ψj (its coefficients on orthonormal axes)."""
    c, s = sp.symbols("c s", real=True)
    o = pz.vector("o", 2)
    xh, yh = Matrix([c, s]), Matrix([-s, c])
    point = lambda u: o + u[0] * xh + u[1] * yh
    B = point(Matrix([0, 0]))
    A = Matrix.hstack(point(Matrix([1, 0])) - B, point(Matrix([0, 1])) - B)
    return point, A, B, o, (xh, yh), (c, s)


@claim("eq:4.3", line=129,
       statement=r"Suppose that the physical point p expressed in the frame $\Psi_j$ can be described as function of "
                 r"p expressed in $\Psi_i$ in as follows … $p^j = Ap^i + B$",
       assumes=_PSI_I,
       method=r"Proven in the sense of the supposition: such $A$ and $B$ exist. A planar $\Psi_i$ with origin $o$ and "
              r"axes $(c, s)$, $(-s, c)$ expressed in $\Psi_j$; the point with $\Psi_i$ coordinates $u$ is "
              r"$o + u_1\hat x_i + u_2\hat y_i$ in $\Psi_j$, and that equals $Au + B$ for $A$ the matrix of the axes "
              r"as columns and $B = o$, a polynomial identity in $u$.",
       uses=("rot:planar:combination",))
def eq_4_3():
    point, A, B, _, _, _ = _planar_change()
    u = pz.vector("x", 2)
    ck.require_equal(point(u), A * u + B, "p^j = A p^i + B")


@claim("eq:4.3:origin", line=137,
       statement=r"To calculate B let's assume that point p is coincident with the origin $o_i$ of the frame $\Psi_i$ … "
                 r"$p = o_i \implies p^i = o_i^i = \begin{pmatrix} 0 \\ 0 \end{pmatrix}$ … "
                 r"$p^{j} = Ap^{i} + B = A \begin{pmatrix} 0 \\ 0 \end{pmatrix} + B \implies B = o_{i}^{j}$ … "
                 r"Thus, we get that $B = o_i^j$ is the position of the origin of frame $\Psi_i$ expressed in frame "
                 r"$\Psi_j$",
       method=r"In eq:4.3's parameterisation the point with $\Psi_i$ coordinates $(0, 0)$ is $o_i$, and $A\cdot 0 + B = "
              r"B$ is its $\Psi_j$ coordinates $o_i^j$, identically.",
       uses=("eq:4.3",))
def eq_4_3_origin():
    point, A, B, o, _, _ = _planar_change()
    ck.require_equal(A * sp.zeros(2, 1) + B, point(sp.zeros(2, 1)), "A 0 + B = p^j at p = o_i")
    ck.require_equal(B, o, "B = o_i^j")


@claim("eq:4.3:columns", line=143, kind="typo",
       statement=r"If we suppose $p = \hat{x}_i$, then $p^i = 1 \cdot \hat{x}_i + 0 \cdot \hat{y}_i = x_i^i = "
                 r"\begin{pmatrix} 1 \\ 0 \end{pmatrix}$ … $(p^{j} - B) = Ap^{i} \implies (x_{i}^{j} - B) = A_{1}$ … "
                 r"If we suppose $p = y_i$, then $p^i = \hat{y}_i^i = \begin{pmatrix} 0 \\ 1 \end{pmatrix}$ … "
                 r"$(p^j - B) = Ap^i \implies (y_i^j - B) = A_2$",
       status=FALSE,
       correction=r"with the hats: for $p = \hat x_i$ (the point $o_i + \hat x_i$), $p^i = \hat x_i^i = "
                  r"\begin{pmatrix} 1 \\ 0 \end{pmatrix}$ and $(\hat x_i^j - B) = A_1$; for $p = \hat y_i$, $p^i = "
                  r"\hat y_i^i = \begin{pmatrix} 0 \\ 1 \end{pmatrix}$ and $(\hat y_i^j - B) = A_2$: the columns of $A$ are "
                  r"the axes of $\Psi_i$ expressed in $\Psi_j$ ($1 \cdot \hat x_i + 0 \cdot \hat y_i$ is the vector "
                  r"$p - o_i$, whose coordinates are $p^i$; and the sentence after the display lacks its subject: "
                  r"'where $A_2$ is the second column of A')",
       method=r"In eq:4.3's parameterisation the points $o_i + \hat x_i$ and $o_i + \hat y_i$ have $\Psi_i$ coordinates "
              r"$(1, 0)$, $(0, 1)$, and their $\Psi_j$ coordinates minus $B$ are the columns of $A$ and the axes "
              r"$\hat x_i^j = (c, s)$, $\hat y_i^j = (-s, c)$, identically.",
       uses=("eq:4.3", "eq:4.3:origin"))
def eq_4_3_columns():
    point, A, B, _, (xh, yh), _ = _planar_change()
    ck.require_equal(point(Matrix([1, 0])) - B, A[:, 0], r"$\hat x_i^j - B = A_1$")
    ck.require_equal(point(Matrix([0, 1])) - B, A[:, 1], r"$\hat y_i^j - B = A_2$")
    ck.require_equal(Matrix.hstack(xh, yh), A, r"the columns of $A$ are the axes of $\Psi_i$ in $\Psi_j$")


@eq_4_3_columns.type_argument
def _():
    d = pz.vector("d", 2)
    x_i = d.dot(Matrix([1, 0])).subs({d[0]: 1, d[1]: 0})  # line 24's x_i at p = o_i + x̂_i: a number
    A1 = Matrix([1, 0])
    return ck.refute(not isinstance(x_i, sp.MatrixBase) and x_i == 1 and A1.shape == (2, 1),
                     r"As printed, $x_i$ and $y_i$ are the chapter's coordinates of $p$ (line 24), numbers: at "
                     r"$p = o_i + \hat x_i$, $x_i = 1$ and $y_i = 0$. A number is not the pair $p^i = (1, 0)$, "
                     r"'$p = y_i$' sets a point equal to a number, and $(x_i^j - B)$, $(y_i^j - B)$ are not the columns "
                     r"$A_1$, $A_2$ of $A$, 2-vectors: the hats of $\hat x_i$, $\hat y_i$ (the unit vectors, as "
                     r"'$p = \hat x_i$' and '$\hat y_i^i$' print them) are lost.")


@claim("eq:4.3:orthonormal", line=151,
       statement=r"It could further be seen that if the frame are orthonormal we have … "
                 r"$p^j = Ap^i + B \implies p^j = R_i^j p^i + o_i^j$",
       method=r"With the columns of $A$ the axes of $\Psi_i$ in $\Psi_j$ (eq:4.3:columns, corrected), $A$ is the "
              r"inner-product matrix $R_i^j$ of eq. 4.1 (its entries $\langle \hat x_i, \hat x_j\rangle$, ... with "
              r"$\hat x_j = (1, 0)$, $\hat y_j = (0, 1)$), in $SO(2)$ modulo $c^2 + s^2 - 1$, and $B = o_i^j$ "
              r"(eq:4.3:origin).",
       uses=("eq:4.3:origin", "eq:4.3:columns"))
def eq_4_3_orthonormal():
    _, A, B, o, (xh, yh), (c, s) = _planar_change()
    ej = (Matrix([1, 0]), Matrix([0, 1]))  # axes of Ψj in Ψj
    R = Matrix(2, 2, lambda r, k: (xh, yh)[k].dot(ej[r]))
    ck.require_equal(A, R, "A = R_i^j")
    ck.require_zero_modulo(R.T * R - sp.eye(2), [pz.unit_circle(c, s)], (c, s), "A orthogonal")
    ck.require_zero_modulo(R.det() - 1, [pz.unit_circle(c, s)], (c, s), "det A = 1")
    ck.require_equal(B, o, "B = o_i^j")


@claim("eq:4.3:dimensions", line=153, kind="notation",
       statement=r"where $R_i^j \in SO(3)$ is a rotation matrix and $o_i^j \in \mathbb{R}^3$ is a position vector",
       status=FALSE,
       correction=r"in the plane $R_i^j \in SO(2)$ and $o_i^j \in \mathbb{R}^2$ (in space, $SO(3)$ and $\mathbb{R}^3$)",
       method=r"The planar derivation (eq:4.3:orthonormal) gives a $2\times 2$ $A = R_i^j \in SO(2)$ and a 2-vector "
              r"$B = o_i^j$. The slip is in the words after the display, which is right.",
       uses=("eq:4.3:orthonormal",))
def eq_4_3_dimensions():
    _, A, B, _, _, (c, s) = _planar_change()
    ck.require(A.shape == (2, 2) and B.shape == (2, 1), "the planar R_i^j is 2x2, o_i^j a 2-vector")
    ck.require_zero_modulo(A.T * A - sp.eye(2), [pz.unit_circle(c, s)], (c, s), "in SO(2)")


@eq_4_3_dimensions.type_argument
def _():
    R, o = pz.planar_rotation(0, 1), Matrix([1, 0])
    return ck.refute(R.shape == (2, 2) and o.shape == (2, 1),
                     r"$\Psi_i$ rotated by $90^\circ$ and shifted by $(1, 0)$ in the plane: "
                     r"$R_i^j = \begin{pmatrix} 0 & -1\\ 1 & 0\end{pmatrix}$ is $2\times 2$, not in "
                     r"$SO(3) \subset \mathbb{R}^{3\times 3}$, and $o_i^j = (1, 0) \notin \mathbb{R}^3$.")


@claim("point:homogeneous", line=159,
       statement=r"$p = \begin{pmatrix} p_x \\ p_y \\ p_z \end{pmatrix} \implies P := \begin{pmatrix} p_x \\ p_y \\ p_z \\ 1 "
                 r"\end{pmatrix}$",
       status=DEFINITION,
       method=r"Definition of the homogeneous coordinates $P = (p, 1)$ of a point.")
def point_homogeneous():
    """Nothing to prove."""


@ck.statement_of("se3:homogeneous")
def _homogeneous_change():
    """P^j = H P^i is p^j = R p^i + o with P = (p, 1), for generic blocks."""
    R, o, p = sy.generic("r"), pz.vector("o"), pz.vector("p")
    H = se3.from_rp(R, o)
    ck.require_equal(H * Matrix.vstack(p, Matrix([1])), Matrix.vstack(R * p + o, Matrix([1])), "P^j = H P^i")
    ck.require_equal(se3.act(H, p), R * p + o, "se3.act")


@claim("se3:homogeneous", line=163,
       statement=r"$H_i^j := \begin{pmatrix} R_i^j & o_i^j \\ 0 & 1 \end{pmatrix}$ … $p^j = R_i^j p^i + o_i^j \implies "
       r"P^j = \begin{pmatrix} R_i^j & o_i^j \\ 0 & 1 \end{pmatrix} P^i = H_i^j P^i$",
       method="Block multiplication with generic $R$, $o$, $p$ and $P = (p, 1)$ (point:homogeneous): `se3.from_rp` "
              "times $(p, 1)$ is $(Rp + o, 1)$ and `se3.act` is $Rp + o$.",
       uses=("point:homogeneous",))
def se3_homogeneous():
    _homogeneous_change()


@claim("eq:4.4", line=167, kind="typo",
       statement=r"$H_i^j := \left\{ \begin{pmatrix} R_i^j & p_i^j \\ 0 & 1 \end{pmatrix} s.t.\ R_i^j \in SO(3), "
       r"p_i^j \in \mathbb{R}^3 \right\}$",
       status=FALSE,
       correction=r"$SE(3) := \left\{ \begin{pmatrix} R & p \\ 0 & 1 \end{pmatrix} s.t.\ R \in SO(3), "
                  r"p \in \mathbb{R}^3 \right\}$, and $H_i^j \in SE(3)$",
       method="The set is named $SE(3)$ (Prop. 3, the sentence before it); $H_i^j$ is one of its elements (its "
              r"translation named $o_i^j$ at line 163, $p_i^j$ here, the set's bound name). Checked: `se3.from_rp` of "
              r"$R(q)$, $p$ has the block form with $R(q) \in SO(3)$.",
       uses=("prop:3",))
def eq_4_4():
    R, p = pz.rotation("q"), pz.vector("p")
    H = se3.from_rp(R, p)
    ck.require_equal(H[3, :], Matrix([[0, 0, 0, 1]]), "last row")
    ck.require_equal(ck.prod(R.T, R), sp.eye(3), "R in SO(3)")


@eq_4_4.type_argument
def _():
    a, b = sp.eye(4), sy.translation(1, 0, 0)
    return ck.refute(a != b and a[3, :] == b[3, :],
                     r"$H_i^j$ was defined as one matrix (e.g. $I_4$ for coincident frames); the right-hand side "
                     r"of (4.4) is a set with distinct elements, e.g. $I_4$ and the translation by $(1, 0, 0)$, "
                     r"so it cannot be $H_i^j$.")


@claim("se3:closure", line=173, statement=r"Closure: $\forall H_1, H_2 \in SE(3)$: $H_1H_2 \in SE(3)$",
       method=r"Generic blocks: $H_1H_2 = \begin{pmatrix} R_1R_2 & R_1p_2 + p_1\\ 0 & 1\end{pmatrix}$ "
              r"(`se3.compose`), and $R_1R_2 \in SO(3)$ by so3:closure.",
       uses=("so3:closure",))
def se3_closure():
    A, a, B, b = sy.generic("a"), pz.vector("u"), sy.generic("b"), pz.vector("v")
    ck.require_equal(se3.compose(se3.from_rp(A, a), se3.from_rp(B, b)), se3.from_rp(A * B, A * b + a), "block form")


@claim("se3:associativity", line=174, statement=r"Associativity: $\forall H_1, H_2, H_3 \in SE(3)$: $(H_1H_2)H_3 = H_1(H_2H_3)$",
       method=r"A polynomial identity in three generic $4\times 4$ matrices.")
def se3_associativity():
    A, B, C = sy.generic("a", 4, 4), sy.generic("b", 4, 4), sy.generic("c", 4, 4)
    ck.require_equal(ck.prod(ck.prod(A, B), C), ck.prod(A, ck.prod(B, C)), "associativity")


@claim("se3:identity", line=175, statement=r"Identity element existence: $\exists I \in SE(3)\ \forall H \in SE(3)$: $IH = HI = H$",
       method=r"$I_4$ = `se3.from_rp`$(I_3, 0)$, with $I_3 \in SO(3)$; $IH = HI = H$ for generic $H$.",
       uses=("so3:identity",))
def se3_identity():
    H, I = sy.generic_homogeneous("h"), sp.eye(4)
    ck.require_equal(se3.from_rp(sp.eye(3), sp.zeros(3, 1)), I, "I in SE(3)")
    ck.require_equal(I * H, H, "IH = H")
    ck.require_equal(H * I, H, "HI = H")


@claim("se3:inverse-element", line=176,
       statement=r"Inverse element existence: $\forall H \in SE(3) \quad \exists H^{-1} \in SE(3) \colon "
                 r"HH^{-1} = H^{-1}H = I$",
       method=r"$H^{-1}$ = `se3.inverse`$(H)$ (se3:inverse) has the block form with $R^\top \in SO(3)$ (so3:inverse).",
       uses=("se3:inverse", "so3:inverse"))
def se3_inverse_element():
    R, p = sy.generic("r"), pz.vector("p")
    Hi = se3.inverse(se3.from_rp(R, p))
    ck.require_equal(Hi, se3.from_rp(R.T, -R.T * p), "block form")


@claim("prop:3", line=165,
       statement=r"The set of $4\times 4$ homogeneous transformation matrices $H \in \mathbb{R}^{4\times 4}$ together with "
       r"the matrix multiplication forms the Special Euclidean group $SE(3)$",
       method="The four group axioms, each a claim: se3:closure, se3:associativity, se3:identity, "
              "se3:inverse-element. Checked here: `se3.from_rp` builds the block matrix.",
       uses=("se3:closure", "se3:associativity", "se3:identity", "se3:inverse-element"))
def prop_3():
    R, p = sy.generic("r"), pz.vector("p")
    H = se3.from_rp(R, p)
    ck.require_equal(H[:3, :3], R, "R block")
    ck.require_equal(H[:, 3], Matrix.vstack(p, Matrix([1])), "p block")
    ck.require_equal(H[3, :3], sp.zeros(1, 3), "zero row")


@claim("se3:inverse", line=180,
       statement=r"$H^i_j = (H^j_i)^{-1} = \begin{pmatrix} (R^j_i)^\top & -(R^j_i)^\top o^j_i \\ 0 & 1 \end{pmatrix}$",
       method=r"$R(q)$, generic $o$: `se3.inverse`$(H)\,H = H\,$`se3.inverse`$(H) = I$ cancels exactly.")
def se3_inverse():
    H = pz.homogeneous("h")
    Hi = se3.inverse(H)
    ck.require_equal(ck.prod(H, Hi), sp.eye(4), "H H^-1 = I")
    ck.require_equal(ck.prod(Hi, H), sp.eye(4), "H^-1 H = I")


@claim("se3:transpose", line=178,
       statement=r"the transpose of a homogeneous transformation matrix is not equal to its inverse",
       method=r"Read as the chapter means it, against rotations (where $R^\top = R^{-1}$): not in general. "
              r"$H^\top H = \begin{pmatrix} I & R^\top p\\ p^\top R & 1 + p^\top p\end{pmatrix}$ for $R(q)$ and a "
              r"generic $p$ (cancels exactly), so $H^\top = H^{-1}$ if and only if $p = 0$; the translation by "
              r"$(1, 0, 0)$ has $H^\top \ne H^{-1}$. (For $p = 0$, a pure rotation, $H^\top = H^{-1}$; and "
              r"$H^\top \notin SE(3)$ when $p \ne 0$: its last row is $(p^\top, 1)$.)",
       uses=("so3:inverse",))
def se3_transpose():
    R, p = pz.rotation("q"), pz.vector("p")
    H = se3.from_rp(R, p)
    expected = sp.eye(4)
    expected[:3, 3] = R.T * p
    expected[3, :3] = (R.T * p).T
    expected[3, 3] = 1 + p.dot(p)
    ck.require_equal(ck.prod(H.T, H), ck.canon(expected), r"$H^\top H$")
    ck.require_equal(ck.prod((R.T * p).T, R.T * p)[0, 0], p.dot(p), r"$|R^\top p| = |p|$")
    H0 = se3.from_rp(R, sp.zeros(3, 1))
    ck.require_equal(ck.prod(H0.T, H0), sp.eye(4), r"$p = 0$: $H^\top = H^{-1}$")
    T = sy.translation(1, 0, 0)
    ck.require(T.T != se3.inverse(T), r"the translation by $(1, 0, 0)$: $H^\top \ne H^{-1}$")


@claim("eq:4.5", line=184,
       statement=r"The chain rule, thanks to the introduced construction and extension to 4-vectors, holds … "
                 r"$H_n^1 = H_2^1 H_3^2 \dots H_n^{n-1}, \ H_1^n =$ … $= H_{n-1}^n \dots H_2^3 H_1^2$",
       method=r"By induction on $n$. With absolute poses $M_k$ of the frames, $H_k^l = M_l^{-1} M_k$; the step "
              r"$H_k^1 H_{k+1}^k = H_{k+1}^1$ is $(AM)(M^{-1}B) = A(MM^{-1})B = AB$ (associativity of generic "
              r"$4\times 4$ matrices, $MM^{-1} = I$ for $M = H(q, p)$), and the reversed chain is the same "
              r"telescoping product read from $\Psi_1$ to $\Psi_n$. (For the middle term of the printed second chain, "
              r"left out here, see eq:4.5:transpose.)",
       uses=("se3:inverse",), budget=2.0)
def eq_4_5():
    M = pz.homogeneous("m")
    ck.require_equal(ck.prod(M, se3.inverse(M)), sp.eye(4), r"$M M^{-1} = I$")
    A, X, Y, B = (sy.generic(n, 4, 4) for n in "axyb")
    ck.require_equal(ck.prod(ck.prod(A, X), ck.prod(Y, B)), ck.prod(A, ck.prod(X, Y), B),
                     r"telescoping: $(A M)(M^{-1} B) = A (M M^{-1}) B$")


@claim("eq:4.5:transpose", line=184, kind="false",
       statement=r"$H_1^n = H_n^{1 \top}$",
       status=FALSE,
       correction=r"$H_1^n = (H_n^1)^{-1} = H_{n-1}^n \dots H_2^3 H_1^2$, with $H_k^{k+1} = (H_{k+1}^k)^{-1}$; "
                  r"the transpose is the inverse only for a pure rotation (se3:transpose)",
       note=r"The middle term of (4.5)'s second chain, $H_1^n = H_n^{1 \top} = H_{n-1}^n \dots H_2^3 H_1^2$; the "
            r"rotations' chain rule (line 75) has ${R_n^1}^\top$ there, right for rotations.",
       method=r"$H_1^n H_n^1 = M_n^{-1} M_1 M_1^{-1} M_n = I$ ($M_1 = H(q, p)$, $M_n$ generic, associativity), and "
              r"the inverse of a product reverses it: `se3.inverse`$(H_1 H_2)$ = `se3.inverse`$(H_2)$ "
              r"`se3.inverse`$(H_1)$ ($H_1 = H(q, p)$, $H_2$ with a generic block, cancels exactly).",
       uses=("eq:4.5", "se3:inverse", "se3:transpose"), budget=2.0)
def eq_4_5_transpose():
    M1, N, Ni = pz.homogeneous("m"), sy.generic("n", 4, 4), sy.generic("k", 4, 4)  # Ni stands for M_n^{-1}
    ck.require_equal(ck.prod(Ni, ck.prod(M1, se3.inverse(M1)), N), ck.prod(Ni, N),
                     r"$M_n^{-1} M_1 M_1^{-1} M_n = M_n^{-1} M_n$")
    H1, H2 = pz.homogeneous("h"), sy.generic_homogeneous("g")
    ck.require_equal(ck.canon(se3.inverse(se3.compose(H1, H2))),
                     ck.prod(se3.inverse(H2), se3.inverse(H1)), r"$(H_1 H_2)^{-1} = H_2^{-1} H_1^{-1}$")


@eq_4_5_transpose.counterexample
def _():
    H_2_1 = sy.translation(1, 0, 0)  # n = 2: Ψ2 shifted by (1, 0, 0) from Ψ1
    return ck.refute_equal(H_2_1.T, se3.inverse(H_2_1),
                           r"$n = 2$, $H_2^1$ the translation by $(1, 0, 0)$: $H_1^2$ is its inverse, the translation "
                           r"by $(-1, 0, 0)$, not ${H_2^1}^\top$.")
