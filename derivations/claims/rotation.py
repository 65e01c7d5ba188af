r"""Claims of section 4.1, Rotation: planar rotation, eq. 4.1, Prop. 1, SO(2), the chain rule,
angular velocity (eq. 4.2, Prop. 2) and Table 4.1.

Rotations are R(q) of an unnormalised quaternion (rational, exactly orthogonal); planar axes are
(c, s) reduced modulo c² + s² − 1; where an identity needs no orthogonality a generic matrix of
symbols is used, which proves more.
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import so3
from . import symbols as sy
from . import DEFINITION, FALSE, checker as ck, claim

Matrix = sp.Matrix

_ORTHONORMAL_1 = (r"the axes $\hat x_1$, $\hat y_1$ of $\Psi_1$ are orthogonal: the text says only that they are unit "
                  r"vectors (line 34), and for unit vectors at another angle the inner products are not the "
                  r"coefficients (checked: $\hat x_1 = (1, 0)$, $\hat y_1 = (\frac35, \frac45)$, $p - o_1 = (1, 0)$)")


def _planar_frame(name: str):
    """Unit axes x̂ = (c, s), ŷ = (−s, c) of a right-handed planar frame, in ambient coordinates."""
    c, s = sp.symbols(f"c{name} s{name}", real=True)
    return Matrix([c, s]), Matrix([-s, c]), pz.unit_circle(c, s), (c, s)


# --- Angular position ---------------------------------------------------------------------------

@claim("rot:common-origin", line=15, kind="typo",
       statement=r"$o = o_1 = 0_2$ is the origins of the coordinate systems",
       status=FALSE,
       correction=r"$o = o_1 = o_2$: the two frames share their origin $o$ (as line 42 uses it: $o_1 = o_2$)",
       method=r"With unit axes $(c_k, s_k)$, $(-s_k, c_k)$ (rows of $A_k$) and origins $o_k$, $p^k = A_k(p - o_k)$ "
              r"(rot:coordinates): $p^2 - R_1^2 p^1 = A_2(o_1 - o_2)$ modulo $c_k^2 + s_k^2 - 1$, zero exactly when "
              r"$o_1 = o_2$ ($A_2$ is invertible): the rotation of the section is about the common origin.",
       uses=("rot:coordinates",))
def rot_common_origin():
    xh1, yh1, circle1, cs1 = _planar_frame("1")
    xh2, yh2, circle2, cs2 = _planar_frame("2")
    A1, A2 = Matrix.vstack(xh1.T, yh1.T), Matrix.vstack(xh2.T, yh2.T)
    p, o1, o2 = pz.vector("p", 2), pz.vector("a", 2), pz.vector("b", 2)
    R12 = A2 * A1.T  # the inner-product matrix of rot:planar:derivation
    ck.require_zero_modulo(A2 * (p - o2) - R12 * A1 * (p - o1) - A2 * (o1 - o2), [circle1, circle2], cs1 + cs2,
                           r"$p^2 - R_1^2 p^1 = A_2(o_1 - o_2)$")
    ck.require_zero_modulo(A2.T * A2 - sp.eye(2), [circle2], cs2, r"$A_2$ invertible: $A_2^\top A_2 = I$")


@rot_common_origin.type_argument
def _():
    d = pz.vector("d", 2)  # o's coordinates in a frame with origin o are (0, 0) whatever its axes
    xh, yh, _, _ = _planar_frame("1")
    zero = Matrix([d.dot(xh), d.dot(yh)]).subs({x: 0 for x in d})
    return ck.refute(zero == sp.zeros(2, 1),
                     r"As printed, $0_2$ is the zero of $\mathbb{R}^2$, the pair $(0, 0)$: the coordinates of $o$ in "
                     r"either frame, not a point of $\varepsilon(2)$ like $o$ and $o_1$; the origins of the two "
                     r"coordinate systems are $o_1$ and $o_2$ (line 42: 'since $o_1 = o_2$').")


@claim("rot:coordinates", line=24,
       statement=r"$x_i = \langle (p-o), \hat{x}_i \rangle \in \mathbb{R}, \ \forall i$ … "
                 r"$y_i = \langle (p-o), \hat{y}_i \rangle \in \mathbb{R}, \ \forall i$",
       status=DEFINITION,
       method="Definition of coordinates by inner products with the frame's unit axes.")
def rot_coordinates():
    """Nothing to prove: coordinates are defined as inner products."""


@claim("rot:planar:p1", line=32,
       statement=r"$p^{1} := \begin{pmatrix} x_{1} \\ y_{1} \end{pmatrix} = \begin{pmatrix} \langle (p - o_{1}), "
                 r"\hat{x}_{1} \rangle \\ \langle (p - o_{1}), \hat{y}_{1} \rangle \end{pmatrix}$",
       status=DEFINITION,
       method=r"Definition: the coordinates of rot:coordinates in $\Psi_1$, as a column.", uses=("rot:coordinates",))
def rot_planar_p1():
    """Nothing to prove."""


@claim("rot:planar:p2", line=40,
       statement=r"$p^{2} = \begin{pmatrix} x_{2} \\ y_{2} \end{pmatrix} = \begin{pmatrix} \langle (p - o_{2}), "
                 r"\hat{x}_{2} \rangle \\ \langle (p - o_{2}), \hat{y}_{2} \rangle \end{pmatrix}$",
       status=DEFINITION,
       method=r"Definition: the coordinates of rot:coordinates in $\Psi_2$, as a column.", uses=("rot:coordinates",))
def rot_planar_p2():
    """Nothing to prove."""


@ck.statement_of("rot:planar:combination")
def _planar_combination():
    """(p − o₁) = x₁x̂₁ + y₁ŷ₁ with x₁, y₁ the inner products, modulo c² + s² − 1; and the axes'
    orthogonality is needed: unit axes at another angle give another vector."""
    xh, yh, circle, cs = _planar_frame("1")
    d = pz.vector("d", 2)  # p − o₁ in ambient coordinates
    x1, y1 = d.dot(xh), d.dot(yh)
    ck.require_zero_modulo(x1 * xh + y1 * yh - d, [circle], cs, r"$p - o_1 = x_1\hat x_1 + y_1\hat y_1$")
    xs, ys, ds = Matrix([1, 0]), Matrix([sp.Rational(3, 5), sp.Rational(4, 5)]), Matrix([1, 0])  # unit, not orthogonal
    ck.require(ds.dot(xs) * xs + ds.dot(ys) * ys != ds and ys.dot(ys) == 1, "orthogonality is needed")


@claim("rot:planar:combination", line=36,
       statement=r"$(p - o_1) = (x_1 \quad y_1) \begin{pmatrix} \hat{x}_1 \\ \hat{y}_1 \end{pmatrix} = x_1 \hat{x}_1 "
                 r"+ y_1 \hat{y}_1$ … $\hat{x}_1, \hat{y}_1 \in \varepsilon_*(2)$",
       assumes=_ORTHONORMAL_1,
       method=r"Axes $\hat x_1 = (c, s)$, $\hat y_1 = (-s, c)$ and a generic $p - o_1$ in ambient coordinates, "
              r"$x_1$, $y_1$ its inner products with the axes; $x_1\hat x_1 + y_1\hat y_1 - (p - o_1)$ reduces to 0 "
              r"modulo $c^2 + s^2 - 1$. (For the coefficients named in the sentence before it, see "
              r"rot:planar:coefficients.)",
       note=r"The display goes on '$x_1, x_2 \in \mathbb{R}$': true as printed (both are real numbers), though "
            r"$y_1$ is meant.")
def rot_planar_combination():
    _planar_combination()


@claim("rot:planar:coefficients", line=34, kind="notation",
       statement=r"the basis vectors $\hat{x}_1$ and $\hat{y}_1$ with coefficients $x_1, y_2 \in \mathbb{R}$ "
                 r"respectively forms a linear combination",
       status=FALSE,
       correction=r"the coefficients are $x_1, y_1 \in \mathbb{R}$: $(p-o_1) = x_1\hat x_1 + y_1\hat y_1$ with "
                  r"$x_1 = \langle p-o_1, \hat x_1\rangle$, $y_1 = \langle p-o_1, \hat y_1\rangle$",
       assumes=_ORTHONORMAL_1,
       method=r"The index slip is in the words before the display: the display itself (rot:planar:combination) "
              r"uses $x_1, y_1$, which the same reduction modulo $c^2 + s^2 - 1$ proves.",
       uses=("rot:planar:combination",))
def rot_planar_coefficients():
    _planar_combination()


@rot_planar_coefficients.counterexample
def _():
    # Ψ1 the ambient axes, Ψ2 rotated by 90°, p − o = (1, 0): x1 = 1, y1 = 0, y2 = −1.
    xh1, yh1, xh2, yh2 = Matrix([1, 0]), Matrix([0, 1]), Matrix([0, 1]), Matrix([-1, 0])
    d = Matrix([1, 0])
    x1, y2 = d.dot(xh1), d.dot(yh2)
    return ck.refute_equal(x1 * xh1 + y2 * yh1, d,
                           r"$\Psi_2$ rotated by $90^\circ$ from $\Psi_1$, $p - o = (1, 0)$ in $\Psi_1$: "
                           r"$x_1 = 1$, $y_2 = -1$; $x_1 \hat x_1 + y_2 \hat y_1$ should equal $p - o_1$.")


@claim("rot:planar:derivation", line=44,
       statement=r"since $o_1 = o_2$ we have that $(p - o_2) = (p - o_1)$ … "
       r"$p^2 = \begin{pmatrix} \langle x_1 \hat{x}_1 + y_1 \hat{y}_1, \hat{x}_2 \rangle \\ \langle x_1 \hat{x}_1 + y_1 \hat{y}_1, \hat{y}_2 \rangle \end{pmatrix}"
       r" = \begin{pmatrix} x_1 \langle \hat{x}_1, \hat{x}_2 \rangle + y_1 \langle \hat{y}_1, \hat{x}_2 \rangle \\ x_1 \langle \hat{x}_1, \hat{y}_2 \rangle + y_1 \langle \hat{y}_1, \hat{y}_2 \rangle \end{pmatrix}"
       r" = \begin{pmatrix} \langle \hat{x}_1, \hat{x}_2 \rangle & \langle \hat{y}_1, \hat{x}_2 \rangle \\ \langle \hat{x}_1, \hat{y}_2 \rangle & \langle \hat{y}_1, \hat{y}_2 \rangle \end{pmatrix} \begin{pmatrix} x_1 \\ y_1 \end{pmatrix} = R_1^2 p^1$",
       assumes=_ORTHONORMAL_1,
       method="Two planar frames with axes $(c_k, s_k)$, $(-s_k, c_k)$ and a generic $p - o$; each equality of "
              r"the chain is checked, the first modulo $c_1^2 + s_1^2 - 1$ (it uses $p - o = x_1\hat x_1 + y_1\hat y_1$, "
              "rot:planar:combination), the others as polynomial identities (linearity of the inner product).",
       uses=("rot:planar:combination",))
def rot_planar_derivation():
    xh1, yh1, circle1, cs1 = _planar_frame("1")
    xh2, yh2, circle2, cs2 = _planar_frame("2")
    d = pz.vector("d", 2)
    x1, y1 = d.dot(xh1), d.dot(yh1)
    p2 = Matrix([d.dot(xh2), d.dot(yh2)])
    comb = x1 * xh1 + y1 * yh1
    step1 = Matrix([comb.dot(xh2), comb.dot(yh2)])
    step2 = Matrix([x1 * xh1.dot(xh2) + y1 * yh1.dot(xh2), x1 * xh1.dot(yh2) + y1 * yh1.dot(yh2)])
    R12 = Matrix([[xh1.dot(xh2), yh1.dot(xh2)], [xh1.dot(yh2), yh1.dot(yh2)]])
    ck.require_zero_modulo(p2 - step1, [circle1], cs1, "p^2 = <x1 x1^ + y1 y1^, .>")
    ck.require_equal(step1, step2, "linearity")
    ck.require_equal(step2, R12 * Matrix([x1, y1]), "matrix form")


@claim("rot:planar", line=48,
       statement=r"In this particular example $R_1^2$ equals to … "
                 r"$R_1^2 = \begin{pmatrix} \cos \theta & \sin \theta \\ -\sin \theta & \cos \theta \end{pmatrix}$",
       assumes=r"$\Psi_2$ is $\Psi_1$ rotated counter-clockwise by $\theta$ (the text says 'rotated with respect to "
               r"each other of an angle $\theta$' and leaves the sense to Fig. 4.1, which the file does not contain; "
               r"this sense matches the printed signs)",
       method=r"$\hat x_1 = (1, 0)$, $\hat y_1 = (0, 1)$, $\hat x_2 = (c, s)$, $\hat y_2 = (-s, c)$: the "
              r"inner-product matrix equals the printed one identically; it is in $SO(2)$ (line 15: the rotation "
              r"matrices 'happen to belong to' $SO(2)$): $R^\top R = I$ and $\det R = 1$ modulo $c^2 + s^2 - 1$.")
def rot_planar():
    c, s = sp.symbols("c s", real=True)
    xh1, yh1, xh2, yh2 = Matrix([1, 0]), Matrix([0, 1]), Matrix([c, s]), Matrix([-s, c])
    R12 = Matrix([[xh1.dot(xh2), yh1.dot(xh2)], [xh1.dot(yh2), yh1.dot(yh2)]])
    ck.require_equal(R12, Matrix([[c, s], [-s, c]]), "R_1^2 as printed")
    circle = [pz.unit_circle(c, s)]
    ck.require_zero_modulo(R12.T * R12 - sp.eye(2), circle, (c, s), "R^T R = I")
    ck.require_zero_modulo(R12.det() - 1, circle, (c, s), "det R = 1")


@claim("eq:4.1", line=52,
       statement=r"$p^j = \begin{pmatrix} x_j\\ y_j\\ z_j\end{pmatrix} = \begin{pmatrix}"
       r"\langle\hat x_i,\hat x_j\rangle & \langle\hat y_i,\hat x_j\rangle & \langle\hat z_i,\hat x_j\rangle\\"
       r"\langle\hat x_i,\hat y_j\rangle & \langle\hat y_i,\hat y_j\rangle & \langle\hat z_i,\hat y_j\rangle\\"
       r"\langle\hat x_i,\hat z_j\rangle & \langle\hat y_i,\hat z_j\rangle & \langle\hat z_i,\hat z_j\rangle\end{pmatrix}"
       r"\begin{pmatrix} x_i\\ y_i\\ z_i\end{pmatrix} = R_i^j p^i$",
       assumes=r"the axes of $\Psi_i$ are orthonormal (the text says 'right-handed coordinate frames' and names "
               r"orthogonality only in the next sentence, line 54); the axes of $\Psi_j$ may be any",
       method=r"Axes of $\Psi_i$ as the rows of $A_i = R(q)$ (any orthonormal right-handed frame), axes of $\Psi_j$ "
              "as the rows of a generic $A_j$, $p - o$ generic, all in a common frame; $p^i = A_i(p - o)$, "
              "$p^j = A_j(p - o)$; `so3.rotation_from_axes` gives the inner-product matrix and "
              "$R_i^j p^i - p^j$ cancels to 0.")
def eq_4_1():
    A_i, A_j, d = pz.rotation("q"), sy.generic("a"), pz.vector("d")
    R = so3.rotation_from_axes(A_i, A_j)
    ck.require_equal(R * (A_i * d), A_j * d, "R_i^j p^i = p^j")


@claim("rot:orthogonal", line=54,
       statement=r"if frames are right-oriented and orthogonal ($\langle e_i, e_j\rangle = \delta_{ij}$), then "
       r"$R^\top = R^{-1}$ and $\det R = 1$",
       method=r"With the axes as rows of $A_i, A_j \in SO(3)$, `so3.rotation_from_axes` is $A_j A_i^\top$ "
              r"(a polynomial identity in generic matrices); $A_i^\top \in SO(3)$ (so3:inverse) and a product of "
              "rotations is a rotation (so3:closure).",
       uses=("so3:closure", "so3:inverse"))
def rot_orthogonal():
    A_i, A_j = sy.generic("a"), sy.generic("b")
    ck.require_equal(so3.rotation_from_axes(A_i, A_j), A_j * A_i.T, "R_i^j = A_j A_i^T")


# --- Prop. 1: SO(3) is a group ----------------------------------------------------------------

@claim("so3:closure", line=67, statement=r"Closure: $\forall R_1, R_2 \in SO(3)$: $R_1R_2 \in SO(3)$",
       method=r"$R_1 = R(q)$, $R_2$ generic: $(R_1R_2)^\top(R_1R_2) - R_2^\top R_2$ cancels to 0, so it is $I$ "
              r"when $R_2^\top R_2 = I$; $\det(R_1 R_2) = \det R_1 \det R_2$ (generic matrices) and "
              r"$\det R(q) = 1$.")
def so3_closure():
    R1, R2 = pz.rotation("q"), sy.generic("b")
    ck.require_equal(ck.prod(R2.T, R1.T, R1, R2), R2.T * R2, "(R1 R2)^T (R1 R2) = R2^T R2")
    ck.require_equal(ck.prod(R1, R2).T, ck.prod(R2.T, R1.T), "transpose of a product")
    A = sy.generic("a")
    ck.require_equal(ck.det(ck.prod(A, R2)), ck.canon(ck.det(A) * ck.det(R2)), "det is multiplicative")
    ck.require_equal(ck.det(R1), 1, "det R(q) = 1")
    ck.require_equal(ck.prod(R1.T, R1), sp.eye(3), "R(q) orthogonal")


@claim("so3:associativity", line=68, statement=r"Associativity: $\forall R_1, R_2, R_3 \in SO(3)$: $(R_1R_2)R_3 = R_1(R_2R_3)$",
       method=r"A polynomial identity in three generic $3\times 3$ matrices.")
def so3_associativity():
    A, B, C = sy.generic("a"), sy.generic("b"), sy.generic("c")
    ck.require_equal(ck.prod(ck.prod(A, B), C), ck.prod(A, ck.prod(B, C)), "associativity")


@claim("so3:identity", line=70, statement=r"Identity element existence: $\exists I \in SO(3)\ \forall R \in SO(3)$: $IR = RI = R$",
       method=r"$I^\top I = I$, $\det I = 1$; $IR = RI = R$ for a generic matrix.")
def so3_identity():
    R, I = sy.generic("a"), sp.eye(3)
    ck.require_equal(I.T * I, I, "I orthogonal")
    ck.require_equal(I.det(), 1, "det I = 1")
    ck.require_equal(I * R, R, "IR = R")
    ck.require_equal(R * I, R, "RI = R")


@claim("so3:inverse", line=71, statement=r"Inverse element existence: $\forall R \in SO(3)\ \exists R^{-1} \in SO(3)$: $RR^{-1} = R^{-1}R = I$",
       method=r"$R = R(q)$, $R^{-1} = R^\top$: $RR^\top = R^\top R = I$ and $\det R^\top = 1$ cancel exactly.")
def so3_inverse():
    R = pz.rotation("q")
    ck.require_equal(R * R.T, sp.eye(3), "R R^T = I")
    ck.require_equal(R.T * R, sp.eye(3), "R^T R = I")
    ck.require_equal(ck.det(R.T), 1, "det R^T = 1")
    ck.require_equal(R.T.T * R.T, sp.eye(3), "R^T orthogonal")


@claim("prop:1", line=61,
       statement=r"The set of $3 \times 3$ rotation matrices such that $R^{-1} = R^{\top}$ and $\det R = 1$ together "
       r"with the matrix multiplication forms the special orthogonal group $SO(3)$: … "
       r"$SO(3) := \{ R \in \mathbb{R}^{3 \times 3}; R^{-1} = R^{\top}, \det R = 1 \}$",
       method="The four group axioms, each a claim: so3:closure, so3:associativity, so3:identity, so3:inverse. "
              r"Also checked here: every $R(q)$, $q \ne 0$, is in the set.",
       uses=("so3:closure", "so3:associativity", "so3:identity", "so3:inverse"))
def prop_1():
    R = pz.rotation("q")
    ck.require_equal(R.T * R, sp.eye(3), "R(q) in SO(3)")


@claim("so2:subgroup", line=65, kind="notation",
       statement=r"The set of $2\times 2$ rotation matrices is a subgroup of $SO(3)$ and it is denoted "
       r"$SO(2) := \{R \in \mathbb{R}^{2\times 2}; R^{-1} = R^\top, \det R = 1\}$",
       status=FALSE,
       correction=r"$SO(2)$ is a group, and $R \mapsto \begin{pmatrix} R & 0\\ 0 & 1\end{pmatrix}$ is an injective "
                  r"group homomorphism $SO(2) \to SO(3)$ onto the subgroup of rotations about $\hat z$; "
                  r"so $SO(2)$ is isomorphic to a subgroup of $SO(3)$, not a subset of it",
       method=r"Planar rotations $\begin{pmatrix} c & -s\\ s & c\end{pmatrix}$ with $c^2 + s^2 = 1$ (every element "
              r"of $SO(2)$); modulo $c_k^2 + s_k^2 - 1$: closure, $R^\top R = I$, $\det = 1$, the embedding is in "
              r"$SO(3)$, fixes $\hat z$ and is multiplicative; it is injective since its top-left block is $R$.")
def so2_subgroup():
    c1, s1, c2, s2 = sp.symbols("c1 s1 c2 s2", real=True)
    circles = [pz.unit_circle(c1, s1), pz.unit_circle(c2, s2)]
    gens = (c1, s1, c2, s2)
    R1, R2 = pz.planar_rotation(c1, s1), pz.planar_rotation(c2, s2)
    ck.require_zero_modulo(R1.T * R1 - sp.eye(2), circles, gens, "R^T R = I")
    ck.require_zero_modulo(R1.det() - 1, circles, gens, "det R = 1")
    P = R1 * R2  # closure: the product is again of the form [[c, -s], [s, c]] on the circle
    ck.require_equal(P, pz.planar_rotation(P[0, 0], P[1, 0]), "product is a planar rotation")
    ck.require_zero_modulo(pz.unit_circle(P[0, 0], P[1, 0]), circles, gens, "product on the circle")
    E1, E2 = pz.embed_planar(R1), pz.embed_planar(R2)
    ck.require_zero_modulo(E1.T * E1 - sp.eye(3), circles, gens, "embedding orthogonal")
    ck.require_zero_modulo(E1.det() - 1, circles, gens, "embedding det 1")
    ck.require_equal(E1 * Matrix([0, 0, 1]), Matrix([0, 0, 1]), "embedding fixes z")
    ck.require_equal(pz.embed_planar(R1 * R2), E1 * E2, "embedding is a homomorphism")


@so2_subgroup.type_argument
def _():
    R = pz.planar_rotation(0, 1)
    ck.require_equal(R.T * R, sp.eye(2), "R in SO(2)")
    return ck.refute(R.shape != (3, 3) and R.det() == 1,
                     r"$R = \begin{pmatrix} 0 & -1\\ 1 & 0\end{pmatrix}$ is in $SO(2)$ ($R^\top R = I$, $\det R = 1$) "
                     r"but it is $2\times 2$, so it is not an element of $SO(3) \subset \mathbb{R}^{3\times 3}$: "
                     r"$SO(2) \not\subset SO(3)$.")


@claim("so3:chain", line=75,
       statement=r"$R_n^1 = R_2^1 R_3^2 \dots R_n^{n-1},\ R_1^n = {R_n^1}^\top = R_{n-1}^n \dots R_2^3 R_1^2$",
       method=r"By induction on $n$. With the axes of $\Psi_k$ as rows of $A_k \in SO(3)$, $R_k^l = A_l A_k^\top$ "
              r"(eq. 4.1); the step $R_k^1 R_{k+1}^k = R_{k+1}^1$ is $A_1 A_k^\top A_k A_{k+1}^\top = A_1 A_{k+1}^\top$ "
              "($A_k = R(q)$, $A_1, A_{k+1}$ generic), the transpose reverses a product (generic matrices), and "
              r"$R_l^k = (R_k^l)^\top = (R_k^l)^{-1}$ (so3:inverse).",
       uses=("eq:4.1", "so3:inverse"), budget=2.0)
def so3_chain():
    A1, Ak, Ak1 = sy.generic("a"), pz.rotation("q"), sy.generic("b")
    ck.require_equal(ck.prod(Ak.T, Ak), sp.eye(3), "A_k^T A_k = I")
    ck.require_equal(ck.prod(ck.prod(A1, Ak.T), ck.prod(Ak, Ak1.T)), ck.prod(A1, ck.prod(Ak.T, Ak), Ak1.T),
                     "R_k^1 R_{k+1}^k = A_1 (A_k^T A_k) A_{k+1}^T = R_{k+1}^1")
    X, Y = sy.generic("x"), sy.generic("y")
    ck.require_equal(ck.prod(X, Y).T, ck.prod(Y.T, X.T), "(R_k^1 R_{k+1}^k)^T = (R_{k+1}^k)^T (R_k^1)^T")
    ck.require_equal((A1 * Ak1.T).T, Ak1 * A1.T, "(R_l^k)^T = R_k^l")


# --- Angular velocity ---------------------------------------------------------------------------

def _require_spatial_kernel():
    """`angular_velocity_spatial` is vee(Ṙ Rᵀ), for generic matrices."""
    A, B = sy.generic("a"), sy.generic("b")
    ck.require_equal(so3.angular_velocity_spatial(A, B), so3.vee(B * A.T), r"the kernel is $(\dot RR^\top)^\vee$")


def _require_body_kernel():
    """`angular_velocity_body` is vee(Rᵀ Ṙ), for generic matrices."""
    A, B = sy.generic("a"), sy.generic("b")
    ck.require_equal(so3.angular_velocity_body(A, B), so3.vee(A.T * B), r"the kernel is $(R^\top\dot R)^\vee$")


@ck.statement_of("pdot:rotation")
def _rotated_point_rate():
    """d/dt (R p) = Ṙ p + R ṗ (generic functions of t), = Ṙ p for a constant p."""
    R, p, t = sy.of_t("r", 3, 3), sy.of_t("p", 3, 1), sy.t
    ck.require_equal((R * p).diff(t), R.diff(t) * p + R * p.diff(t), "product rule")
    pc = pz.vector("c")
    ck.require_equal((R * pc).diff(t), R.diff(t) * pc, r"$p^i$ constant")


@claim("pdot:rotation:frame", line=84, kind="notation",
       statement=r"Considering eq. 4.1 it is possible to derive the position rate of the point p in the frame "
                 r"$\Psi_i$",
       status=FALSE,
       correction=r"the position rate of $p$ in the frame $\Psi_j$: $\dot p^j = \dot R_i^j p^i$; in $\Psi_i$, to "
                  r"which $p$ is fixed, its rate is $\dot p^i = 0$",
       method=r"$R_i^j$ and $p^i$ generic functions of $t$: $\frac{d}{dt}(R_i^j p^i) = \dot R_i^j p^i + R_i^j \dot p^i$ "
              r"is an identity of `diff`, and with $p^i$ constant it is $\dot R_i^j p^i$: the rate derived is that of "
              r"$p^j$, the coordinates in $\Psi_j$. The slip is in the words: the display after them (pdot:rotation, "
              r"corrected) is the rate in $\Psi_j$.",
       uses=("pdot:rotation",))
def pdot_rotation_frame():
    _rotated_point_rate()


@pdot_rotation_frame.counterexample
def _():
    R_dot, p_i = pz.rot_z_rate(0, 1), Matrix([1, 0, 0])
    return ck.refute_equal(sp.zeros(3, 1), R_dot * p_i,
                           r"$R_i^j(t) = R_z(t)$ at $t = 0$, $p^i = (1, 0, 0)$ fixed in $\Psi_i$: its rate in "
                           r"$\Psi_i$ is $\dot p^i = 0$, while the rate derived, $\dot p^j = \dot R_i^j p^i$, is not.")


@claim("pdot:rotation", line=86, kind="typo",
       statement=r"$\dot{p}^{j} = (R_{i}^{j} p^{i}) = \dot{R}_{i}^{j} p^{i} + R_{i}^{j} \dot{p}^{i} = \dot{R}_{i}^{j} p^{i}$ "
                 r"… since $\dot{p}^i$ =0",
       status=FALSE,
       correction=r"$\dot p^j = \frac{d}{dt}(R_i^j p^i) = \dot R_i^j p^i + R_i^j \dot p^i = \dot R_i^j p^i$, "
                  r"since $\dot p^i = 0$ (the overdot on $(R_i^j p^i)$ is missing: as printed the rate equals the position)",
       method="$R_i^j$ and $p^i$ generic functions of $t$: the product rule is an identity of `diff`; "
              "with $p^i$ constant the second term vanishes.")
def pdot_rotation():
    _rotated_point_rate()


@pdot_rotation.counterexample
def _():
    R, R_dot, p_i = pz.rot_z(0), pz.rot_z_rate(0, 1), Matrix([1, 0, 0])
    return ck.refute_equal(R * p_i, R_dot * p_i,
                           r"$R_i^j(t) = R_z(t)$ at $t = 0$, $p^i = (1, 0, 0)$: the printed $(R_i^j p^i)$ is the "
                           r"position, not the rate $\dot p^j$.")


@claim("eq:4.2", line=90, kind="typo",
       statement=r"Taking into account that $p^i = R^i_i p^j$, we can come up with … "
       r"$\dot{p}^j = \dot{R}_i^j R_i^i p^j = \tilde{w}_i^{j,j} p^j, \Longrightarrow \tilde{w}_i^{j,j} = \dot{R}_i^j R_i^i$",
       assumes=r"the axes of $\Psi_i$ and $\Psi_j$ are orthonormal (the text says 'unit axis', line 84), so that "
               r"$R_j^i = (R_i^j)^{-1} = (R_i^j)^\top$",
       status=FALSE,
       correction=r"$p^i = R_j^i p^j$, $\dot p^j = \dot R_i^j R_j^i p^j = \tilde w_i^{j,j} p^j \Longrightarrow "
                  r"\tilde w_i^{j,j} = \dot R_i^j R_j^i = \dot R_i^j (R_i^j)^\top$",
       method=r"Quaternion jet $R(q)$, $\dot R = R\tilde\omega$ (so3:rate), $p^j$ generic: "
              r"$p^i = R^\top p^j$ inverts $p^j = R p^i$ and $\dot R p^i = \dot R R^\top p^j$ (cancels exactly); "
              r"`so3.angular_velocity_spatial` is the vee of $\dot R R^\top$, skew by prop:2.",
       uses=("prop:2", "so3:rate", "so3:inverse"))
def eq_4_2():
    R, R_dot, _ = sy.rotation_jet_omega("q")
    p_j = pz.vector("p")
    p_i = R.T * p_j
    ck.require_equal(R * p_i, p_j, "p^i = R_j^i p^j inverts p^j = R_i^j p^i")
    W = ck.prod(R_dot, R.T)
    _require_spatial_kernel()
    ck.require_equal(so3.hat(so3.vee(W)), W, "w~ = R_dot R^T")
    ck.require_equal(ck.prod(R_dot, p_i), ck.prod(W, p_j), "p_dot^j = w~ p^j")


@eq_4_2.counterexample
def _():
    R, R_dot = pz.rot_z(sp.pi / 2), pz.rot_z_rate(sp.pi / 2, 1)
    printed = R_dot * sp.eye(3)  # R_i^i, the change of coordinates from Ψi to itself, is I
    return ck.refute_equal(printed, R_dot * R.T,
                           r"$R_i^j = R_z(\pi/2)$ rotating about $\hat z$ at unit rate, so "
                           r"$\dot R_i^j = \tilde{\hat z} R_i^j$; $R_i^i = I$, so the printed "
                           r"$\tilde w_i^{j,j} = \dot R_i^j R_i^i = \dot R_i^j$ is not even skew-symmetric.")


@claim("prop:2", line=94, budget=2.0, statement=
       r"If a rotation matrix $R(t) \in SO(3)$ is a differentiable function of time, in this case $\dot{R}R^{\top}$ "
       r"and $R^{\top}\dot{R}$ are skew-symmetric and belonging to Lie algebra so(3): … "
       r"$so(3) := \{ \tilde{w} \in \mathbb{R}^{3 \times 3} \ s.t. \ -\tilde{w} = \tilde{w}^{\top} \}$",
       method="Every differentiable $R(t)$ is $R(q(t))$ for a differentiable unnormalised quaternion; "
              r"with $q, \dot q$ independent symbols and $\dot R = \sum_k \partial R/\partial q_k\, \dot q_k$, "
              r"$\dot RR^\top + (\dot RR^\top)^\top$ and $R^\top\dot R + (R^\top\dot R)^\top$ cancel to 0.")
def prop_2():  # budget: the general quaternion rate is the one heavy expression here
    R, R_dot = sy.rotation_jet("q")
    R_dot = ck.canon(R_dot)
    ck.require_zero(ck.is_skew(ck.prod(R_dot, R.T)), "R_dot R^T skew")
    ck.require_zero(ck.is_skew(ck.prod(R.T, R_dot)), "R^T R_dot skew")


@claim("so3:rate", line=94, origin="screwgen",
       statement=r"(parameterisation used by the proofs) with $\dot q = \tfrac12 q \otimes (0, \omega)$, "
       r"$\frac{d}{dt} R(q) = R(q)\,\tilde\omega$; and every rate is of this form: $\dot R = R\,(R^\top \dot R)$ "
       r"with $R^\top\dot R \in so(3)$",
       method=r"Chain rule $\sum_k \partial R/\partial q_k\, \dot q_k$ with that $\dot q$ cancels to $R\tilde\omega$; "
              r"the second part is prop:2. Proofs below use $R(q)$, $\dot R = R\tilde\omega$ with $\omega$ symbols.",
       uses=("prop:2",))
def so3_rate():
    q, w = pz.quaternion("q"), pz.vector("w")
    R = pz.rotation_from_quaternion(q)
    ck.require_equal(pz.rate(R, q, pz.quaternion_rate(q, w)), R * so3.hat(w), "R_dot = R w~")


@claim("so3:algebra", line=96, statement=r"$so(3) := \{\tilde w \in \mathbb{R}^{3\times 3}\ s.t.\ -\tilde w = \tilde w^\top\}$",
       status=DEFINITION,
       method=r"Definition. Checked: `so3.hat` is onto so(3) and `so3.vee` inverts it (the $w \in \mathbb{R}^3$ of a "
              r"skew matrix exists and is unique), and $\tilde w x = w \times x$.")
def so3_algebra():
    w, x = pz.vector("w"), pz.vector("x")
    S = Matrix(3, 3, lambda i, j: 0 if i == j else (sp.Symbol(f"s{min(i, j)}{max(i, j)}") * (1 if i < j else -1)))
    ck.require_equal(so3.hat(so3.vee(S)), S, "hat(vee(S)) = S for skew S")
    ck.require_equal(so3.vee(so3.hat(w)), w, "vee(hat(w)) = w")
    ck.require_equal(so3.hat(w) * x, w.cross(x), "w~ x = w x x")


@claim("angvel:vectors", line=100, budget=2.0, statement=
       r"$\exists\, w_i^{j,j}, w_i^{i,j} \in \mathbb{R}^3\ s.t.\ \tilde w_i^{j,j} = \dot R_i^j {R_i^j}^\top,\ "
       r"\tilde w_i^{i,j} = {R_i^j}^\top \dot R_i^j$",
       method=r"Both products are skew (prop:2) and every skew matrix is $\tilde w$ of $w = $ `so3.vee` of it "
              "(so3:algebra); checked on the quaternion jet: `so3.hat` of `angular_velocity_spatial` / `_body` "
              r"gives back $\dot RR^\top$ / $R^\top \dot R$.",
       uses=("prop:2", "so3:algebra"))
def angvel_vectors():
    R, R_dot = sy.rotation_jet("q")  # the general rate: this is where the vectors come from
    _require_spatial_kernel()
    _require_body_kernel()
    R_dot = ck.canon(R_dot)
    for W, what in ((ck.prod(R_dot, R.T), "w^{j,j}"), (ck.prod(R.T, R_dot), "w^{i,j}")):
        ck.require_equal(so3.hat(so3.vee(W)), W, what)


@ck.statement_of("angvel:change-frame")
def _change_frame():
    """On the quaternion jet: R_j^i w_i^{j,j} (the kernel) is w_i^{i,j} = vee(Rᵀ Ṙ)."""
    R, R_dot, w = sy.rotation_jet_omega("q")
    _require_spatial_kernel()
    w_jj = so3.vee(ck.prod(R_dot, R.T))
    ck.require_equal(ck.prod(so3.change_frame_angular_velocity(R, w_jj)), so3.vee(ck.prod(R.T, R_dot)),
                     r"$w_i^{i,j} = R_j^i w_i^{j,j}$")


@claim("angvel:change-frame", line=104,
       statement=r"$w_i^{i,j} = R_j^i w_i^{j,j}$",
       method=r"On the quaternion jet ($\dot R = R\tilde\omega$, so3:rate), `so3.change_frame_angular_velocity` "
              r"($R_j^i w_i^{j,j}$) equals `angular_velocity_body` exactly. It maps the expression in $\Psi_j$ to the "
              r"one in $\Psi_i$; the sentence that introduces it names the frames the other way round "
              r"(see angvel:change-frame:wording).",
       uses=("so3:rate",))
def angvel_change_frame():
    _change_frame()


@claim("angvel:change-frame:wording", line=102, kind="notation",
       statement=r"To change the reference frame for angular velocity from $\Psi_i$ to $\Psi_j$ use the following … "
                 r"$w_i^{i,j} = R_j^i w_i^{j,j}$",
       status=FALSE,
       correction=r"$R_j^i$ changes the frame in which the angular velocity is expressed from $\Psi_j$ to $\Psi_i$: "
                  r"$w_i^{i,j} = R_j^i w_i^{j,j}$; from $\Psi_i$ to $\Psi_j$ use $w_i^{j,j} = R_i^j w_i^{i,j}$",
       method=r"The formula is angvel:change-frame; the reverse map is its inverse, $R_i^j R_j^i = I$ (so3:inverse). "
              r"The same slip, with a correct formula, as the wrenches' (see eq:4.10:direction).",
       uses=("angvel:change-frame", "so3:inverse"))
def angvel_change_frame_wording():
    _change_frame()
    R = pz.rotation("q")
    ck.require_equal(ck.prod(R, R.T), sp.eye(3), r"$R_i^j R_j^i = I$")


@angvel_change_frame_wording.counterexample
def _():
    R = pz.rot_z(sp.pi / 2)
    w_ij = Matrix([1, 0, 0])  # body angular velocity
    w_jj = R * w_ij
    return ck.refute_equal(R.T * w_ij, w_jj,
                           r"$R_i^j = R_z(\pi/2)$, $w_i^{i,j} = (1, 0, 0)$, so $w_i^{j,j} = R_i^j w_i^{i,j} = (0, 1, 0)$: "
                           r"applying $R_j^i$ to the expression in $\Psi_i$, 'from $\Psi_i$ to $\Psi_j$', should give "
                           r"$w_i^{j,j}$.")


@claim("table:4.1:spatial", line=107,
       statement=r"$\tilde{w}_i^{j,j} := \dot{R}_i^j R_j^i$ … $\dot{R}_i^j = \tilde{w}_i^{j,j} R_i^j$ … "
       r"$\dot{p}^j = (w_i^{j,j} \wedge R_i^j)p^i = \tilde{w}_i^{j,j}R_i^jp^i = \tilde{w}_i^{j,j}p^j$ … $\Psi_j$ frame",
       method=r"The row of Table 4.1 for the $\Psi_j$ frame, its cells separated by … above. Quaternion jet "
              r"$\dot R = R\tilde\omega$ (so3:rate), $R_j^i = R^\top$, $w = $ `angular_velocity_spatial`: each equality cancels to 0 "
              r"($w \wedge R$ is read column-wise, $= \tilde w R$; $\dot p^j = \dot R p^i$ by pdot:rotation "
              "corrected).",
       uses=("pdot:rotation", "so3:rate"))
def table_spatial():
    R, R_dot, _ = sy.rotation_jet_omega("q")
    p_i = pz.vector("p")
    _require_spatial_kernel()
    W = ck.prod(R_dot, R.T)
    w = so3.vee(W)
    ck.require_equal(so3.hat(w), W, "w~ := R_dot R_j^i")
    ck.require_equal(R_dot, ck.prod(W, R), "R_dot = w~ R")
    wedge = ck.canon(Matrix.hstack(*[w.cross(R[:, k]) for k in range(3)]))
    ck.require_equal(ck.prod(R_dot, p_i), ck.prod(wedge, p_i), "p_dot^j = (w ^ R) p^i")
    ck.require_equal(ck.prod(wedge, p_i), ck.prod(W, R, p_i), "= w~ R p^i")


@claim("table:4.1:body", line=108,
       statement=r"$\tilde{w}_i^{i,j} := R_j^i \dot{R}_i^j$ … $\dot{R}_i^j = R_i^j \tilde{w}_i^{i,j}$ … "
       r"$\dot{p}^{j} = R_{i}^{j}(w_{i}^{i,j} \wedge p^{i}) = R_{i}^{j}(R_{j}^{i}\tilde{w}_{i}^{j,j}R_{i}^{j})p^{i} = "
       r"\tilde{w}_{i}^{j,j}p^{j}$ … $\Psi_i$ frame",
       method=r"The row of Table 4.1 for the $\Psi_i$ frame, its cells separated by … above. Quaternion jet $\dot R = R\tilde\omega$ (so3:rate), $R_j^i = R^\top$, $w = $ `angular_velocity_body`: each equality cancels to 0.",
       uses=("pdot:rotation", "so3:rate"), budget=2.0)
def table_body():
    R, R_dot, _ = sy.rotation_jet_omega("q")
    p_i = pz.vector("p")
    _require_body_kernel()
    W = ck.prod(R.T, R_dot)
    w = so3.vee(W)
    W_jj = ck.prod(R_dot, R.T)
    ck.require_equal(so3.hat(w), W, "w~ := R_j^i R_dot")
    ck.require_equal(R_dot, ck.prod(R, W), "R_dot = R w~")
    ck.require_equal(ck.prod(R_dot, p_i), ck.prod(R, w.cross(p_i)), "p_dot^j = R (w ^ p^i)")
    inner = ck.prod(R.T, W_jj, R)
    ck.require_equal(ck.prod(R, w.cross(p_i)), ck.prod(R, inner, p_i), "= R (R^T w~^{j,j} R) p^i")
    ck.require_equal(ck.prod(R, inner, p_i), ck.prod(W_jj, R, p_i), "= w~^{j,j} p^j")
