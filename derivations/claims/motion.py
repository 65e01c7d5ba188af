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
from . import FALSE, checker as ck, claim

Matrix = sp.Matrix








@claim("eq:4.3", line=129,
       statement=r"$p^j = Ap^i + B$ (4.3); with $p = o_i$: $B = o_i^j$; with $p = \hat x_i$: $(x_i^j - B) = A_1$; with "
       r"$p = y_i$: $(y_i^j - B) = A_2$; if the frames are orthonormal, $p^j = R_i^j p^i + o_i^j$",
       method=r"Planar $\Psi_i$ with origin $o$ and axes $(c, s)$, $(-s, c)$ expressed in $\Psi_j$; a point with "
              r"$\Psi_i$ coordinates $(x, y)$ is $o + x\hat x_i + y\hat y_i$ in $\Psi_j$ (eq. 4.1's reasoning), "
              "which is affine: $B$ = its value at $(0, 0)$ is $o_i^j$, the columns of $A$ are the images of the unit "
              "points minus $B$, and $A$ equals the inner-product matrix $R_i^j$, in $SO(2)$ modulo $c^2+s^2-1$. "
              r"('$p = y_i$' is read as the tip of $\hat y_i$, like '$p = \hat x_i$'.)")
def eq_4_3():
    c, s = sp.symbols("c s", real=True)
    o, xy = pz.vector("o", 2), pz.vector("x", 2)
    xh, yh = Matrix([c, s]), Matrix([-s, c])  # axes of Ψi in Ψj
    point = lambda u: o + u[0] * xh + u[1] * yh  # p^j of the point with p^i = u
    B = point(Matrix([0, 0]))
    A = Matrix.hstack(point(Matrix([1, 0])) - B, point(Matrix([0, 1])) - B)
    ck.require_equal(B, o, "B = o_i^j")
    ck.require_equal(point(xy), A * xy + B, "p^j = A p^i + B")
    ej = (Matrix([1, 0]), Matrix([0, 1]))  # axes of Ψj in Ψj
    R = Matrix(2, 2, lambda r, k: (xh, yh)[k].dot(ej[r]))
    ck.require_equal(A, R, "A = R_i^j")
    ck.require_zero_modulo(R.T * R - sp.eye(2), [pz.unit_circle(c, s)], (c, s), "A orthogonal")
    ck.require_zero_modulo(R.det() - 1, [pz.unit_circle(c, s)], (c, s), "det A = 1")


@claim("eq:4.3:dimensions", line=153, kind="typo",
       statement=r"(planar case) $p^j = Ap^i + B \implies p^j = R_i^j p^i + o_i^j$ where $R_i^j \in SO(3)$ is a rotation "
       r"matrix and $o_i^j \in \mathbb{R}^3$ is a position vector",
       status=FALSE,
       correction=r"in the plane $R_i^j \in SO(2)$ and $o_i^j \in \mathbb{R}^2$ (in space, $SO(3)$ and $\mathbb{R}^3$)",
       method=r"The planar derivation (eq:4.3) gives a $2\times 2$ $A = R_i^j \in SO(2)$ and a 2-vector $B$.",
       uses=("eq:4.3",))
def eq_4_3_dimensions():
    c, s = sp.symbols("c s", real=True)
    R = pz.planar_rotation(c, s)
    ck.require(R.shape == (2, 2), "the planar R_i^j is 2x2")
    ck.require_zero_modulo(R.T * R - sp.eye(2), [pz.unit_circle(c, s)], (c, s), "in SO(2)")


@eq_4_3_dimensions.type_argument
def _():
    R, o = pz.planar_rotation(0, 1), Matrix([1, 0])
    return ck.refute(R.shape == (2, 2) and o.shape == (2, 1),
                     r"$\Psi_i$ rotated by $90^\circ$ and shifted by $(1, 0)$ in the plane: "
                     r"$R_i^j = \begin{pmatrix} 0 & -1\\ 1 & 0\end{pmatrix}$ is $2\times 2$, not in "
                     r"$SO(3) \subset \mathbb{R}^{3\times 3}$, and $o_i^j = (1, 0) \notin \mathbb{R}^3$.")


@claim("se3:homogeneous", line=163,
       statement=r"$H_i^j := \begin{pmatrix} R_i^j & o_i^j \\ 0 & 1\end{pmatrix}$, $p^j = R_i^j p^i + o_i^j \implies "
       r"P^j = H_i^j P^i$ with $P = (p, 1)$",
       method="Block multiplication with generic $R$, $o$, $p$: `se3.from_rp` times $(p, 1)$ is "
              "$(Rp + o, 1)$ and `se3.act` is $Rp + o$.")
def se3_homogeneous():
    R, o, p = sy.generic("r"), pz.vector("o"), pz.vector("p")
    H = se3.from_rp(R, o)
    ck.require_equal(H * Matrix.vstack(p, Matrix([1])), Matrix.vstack(R * p + o, Matrix([1])), "P^j = H P^i")
    ck.require_equal(se3.act(H, p), R * p + o, "se3.act")


@claim("eq:4.4", line=167, kind="notation",
       statement=r"$H_i^j := \left\{ \begin{pmatrix} R_i^j & p_i^j \\ 0 & 1 \end{pmatrix} s.t.\ R_i^j \in SO(3), "
       r"p_i^j \in \mathbb{R}^3 \right\}$",
       status=FALSE,
       correction=r"$SE(3) := \left\{ \begin{pmatrix} R & p \\ 0 & 1 \end{pmatrix} s.t.\ R \in SO(3), "
                  r"p \in \mathbb{R}^3 \right\}$, and $H_i^j \in SE(3)$",
       method="The set is named $SE(3)$ (Prop. 3); $H_i^j$ is one of its elements. Checked: `se3.from_rp` of "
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
       statement=r"Inverse element existence: $\forall H \in SE(3)\ \exists H^{-1} \in SE(3)$: $HH^{-1} = H^{-1}H = I$",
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
       statement=r"The chain rule: $H_n^1 = H_2^1 H_3^2 \dots H_n^{n-1},\ H_1^n = H_{n-1}^n \dots H_2^3 H_1^2$",
       method=r"By induction on $n$. With absolute poses $M_k$ of the frames, $H_k^l = M_l^{-1} M_k$; the step "
              r"$H_k^1 H_{k+1}^k = H_{k+1}^1$ is $(AM)(M^{-1}B) = A(MM^{-1})B = AB$ (associativity of generic "
              r"$4\times 4$ matrices, $MM^{-1} = I$ for $M = H(q, p)$), and the reversed chain is the same "
              r"telescoping product read from $\Psi_1$ to $\Psi_n$. (The middle term of the printed second chain, "
              r"${H_n^1}^\top$, is eq:4.5:transpose.)",
       uses=("se3:inverse",), budget=2.0)
def eq_4_5():
    M = pz.homogeneous("m")
    ck.require_equal(ck.prod(M, se3.inverse(M)), sp.eye(4), r"$M M^{-1} = I$")
    A, X, Y, B = (sy.generic(n, 4, 4) for n in "axyb")
    ck.require_equal(ck.prod(ck.prod(A, X), ck.prod(Y, B)), ck.prod(A, ck.prod(X, Y), B),
                     r"telescoping: $(A M)(M^{-1} B) = A (M M^{-1}) B$")


@claim("eq:4.5:transpose", line=184, kind="false",
       statement=r"$H_1^n = {H_n^1}^\top$ (the middle term of eq. 4.5's second chain)",
       status=FALSE,
       correction=r"$H_1^n = (H_n^1)^{-1} = H_{n-1}^n \dots H_2^3 H_1^2$, with $H_k^{k+1} = (H_{k+1}^k)^{-1}$; "
                  r"the transpose is the inverse only for a pure rotation (se3:transpose)",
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
