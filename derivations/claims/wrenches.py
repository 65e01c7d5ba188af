r"""Claims of section 4.3, Wrenches: power (Prop. 6), sums of wrenches, invariance of power and the
change of frame of a wrench (eq. 4.10) with its derivation."""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import se3, so3, twist, wrench
from . import symbols as sy
from . import DEFINITION, FALSE, checker as ck, claim

Matrix = sp.Matrix


@claim("power:mechanical", line=258,
       statement=r"$\sum P = Fv + \tau\omega$, where $F$ and $\tau$ are row vectors and $v$ and $\omega$ are column vectors",
       status=DEFINITION, method="Definition of mechanical power.")
def power_mechanical():
    """Nothing to prove."""


@claim("prop:6", line=264,
       statement=r"In a general case, the wrench of a body fixed with a frame $\Psi_i$ and expressed in the frame $\Psi_k$ "
       r"can be represented as $W_i^k \in \mathbb{R}^{1 \times 6}$ in a vector form … "
       r"$W_i^k = \begin{pmatrix} \tau_i^k & F_i^k \end{pmatrix}$ … where $\tau_i^k \in \mathbb{R}^{1 \times 3}$ is a "
       r"torque and $F_i^k \in \mathbb{R}^{1 \times 3}$ denotes a force applied to a body fixed with a frame $\Psi_i$ "
       r"expressed in coordinate frame $\Psi_k$",
       status=DEFINITION, method="Definition of the wrench as a row vector, torque first.")
def prop_6():
    """Nothing to prove."""


@claim("power:def", line=272, kind="typo",
       statement=r"The product of Wrench and Twist equals power, if they are expressed in the same coordinate frame … "
       r"$P = W_i^k T_i^{k,j} = \begin{pmatrix} \tau_i^k & f_i^k \end{pmatrix} \begin{pmatrix} w_i^{k,j} \\ "
       r"v_i^{k,j} \end{pmatrix} = \tau_i^k w_i^{k,j} + f_i^k v_i^{k,j}$",
       status=FALSE,
       correction=r"$P = W_i^k T_i^{k,j} = \begin{pmatrix} \tau_i^k & F_i^k \end{pmatrix} \begin{pmatrix} w_i^{k,j} \\ "
                  r"v_i^{k,j} \end{pmatrix} = \tau_i^k w_i^{k,j} + F_i^k v_i^{k,j}$: the force of $W_i^k$ is $F_i^k$ "
                  r"(prop:6, two lines before); the $f_i^k$ printed here is defined nowhere",
       method=r"Generic $W = (\tau, F)$ and $T = (\omega, v)$: `wrench.power` (row or column $W$) equals "
              r"$\tau\cdot\omega + F\cdot v$, a polynomial identity.",
       uses=("prop:6",))
def power_def():
    W, T = pz.vector("w", 6), pz.twist("t")
    expected = W[:3, :].dot(T[:3, :]) + W[3:, :].dot(T[3:, :])
    ck.require_equal(wrench.power(W, T), expected, "column W")
    ck.require_equal(wrench.power(W.T, T), expected, "row W")


@power_def.counterexample
def _():
    W, f, T = Matrix([0, 0, 0, 1, 0, 0]), sp.zeros(3, 1), Matrix([0, 0, 0, 1, 0, 0])
    tau = W[:3, :]
    return ck.refute_equal(tau.dot(T[:3, :]) + f.dot(T[3:, :]), wrench.power(W, T),
                           r"Read as printed, $f_i^k$ is a symbol of its own, not the force $F_i^k$ of $W_i^k$: for "
                           r"$W_i^k = (0, 0, 0, 1, 0, 0)$ (a pure force $F_i^k = (1, 0, 0)$), another $f_i^k = 0$ and "
                           r"$T_i^{k,j} = (0, 0, 0, 1, 0, 0)$, the printed $\tau_i^k w_i^{k,j} + f_i^k v_i^{k,j}$ should "
                           r"equal $W_i^k T_i^{k,j}$.")


@claim("wrench:sum", line=276,
       statement=r"If more than one wrench acts on a rigid body with fixed frame $\Psi_j$, the total wrench on the body is "
       r"simply the vector sum of the individual wrenches, provided the wrenches are expressed in the same frame "
       r"$\Psi_k$ … $\sum_{i}^{n} W_{j_{i}}^{k} = W_{j_{1}}^{k} + W_{j_{2}}^{k} + \dots W_{j_{n}}^{k}$",
       status=DEFINITION,
       method="Definition of the total wrench. Checked: the sum is consistent with power and with a change of frame "
              "(both linear): $P(W_1 + W_2) = P(W_1) + P(W_2)$ and the transform of the sum is the sum of the "
              "transforms (`wrench.power`, `wrench.wrench_transform`, generic $H$ blocks).")
def wrench_sum():
    W1, W2, T = pz.vector("a", 6), pz.vector("b", 6), pz.twist("t")
    ck.require_equal(wrench.power(W1 + W2, T), wrench.power(W1, T) + wrench.power(W2, T), "power is additive")
    H = se3.from_rp(sy.generic("r"), pz.vector("p"))
    ck.require_equal(wrench.wrench_transform(H, W1 + W2),
                     wrench.wrench_transform(H, W1) + wrench.wrench_transform(H, W2), "transform is additive")


@claim("wrench:pure", line=278,
       statement=r"Wrench with a zero linear component is called a pure torque, and Wrench with a zero angular component is "
       r"called a pure force", status=DEFINITION, method="Definition.")
def wrench_pure():
    """Nothing to prove."""


@claim("power:invariance", line=280,
       statement=r"the power $W T$ is the same in every frame: $W_j^j T_j^{j,i} = W_j^i T_j^{i,i}$ when "
       r"$T_j^{j,i} = Ad_{H_i^j} T_j^{i,i}$ and ${W_j^i}^\top = Ad_{H_i^j}^\top {W_j^j}^\top$",
       paraphrase=True,
       method=r"For any $6\times 6$ matrix $A$: $(A^\top W)\cdot T = W\cdot (AT)$, a polynomial identity; checked on "
              "the kernels: `wrench.power`(`wrench_transform`$(H, W)$, $T$) = `wrench.power`$(W$, "
              "`twist_transform`$(H, T))$ for generic $H$ blocks.")
def power_invariance():
    H = se3.from_rp(sy.generic("r"), pz.vector("p"))
    W, T = pz.vector("w", 6), pz.twist("t")
    ck.require_equal(wrench.power(wrench.wrench_transform(H, W), T), wrench.power(W, twist.twist_transform(H, T)),
                     "power invariance")


@claim("eq:4.10", line=282, kind="typo",
       statement=r"${W_j^i}^\top = Ad_{H_i^j}^\top {W^j}^\top = \begin{pmatrix} R_j^i & -R_j^i\tilde p_i^j \\ 0 & R_j^i "
       r"\end{pmatrix} {W_j^j}^\top$",
       status=FALSE,
       correction=r"${W_j^i}^\top = Ad_{H_i^j}^\top {W_j^j}^\top = \begin{pmatrix} R_j^i & -R_j^i\tilde p_i^j \\ 0 & "
                  r"R_j^i \end{pmatrix} {W_j^j}^\top$: the wrench on the body of $\Psi_j$ expressed in $\Psi_j$, as on "
                  r"both sides (the middle term's $W^j$ lost its subscript)",
       method=r"$Ad_{H_i^j}^\top = \begin{pmatrix} R^\top & R^\top \tilde p^\top\\ 0 & R^\top\end{pmatrix}$ with "
              r"$\tilde p^\top = -\tilde p$ (generic $R$, $p$), and $R^\top = R_j^i$ (rot:orthogonal); "
              "`wrench.wrench_transform` is this product. Power is preserved (power:invariance).",
       uses=("rot:orthogonal", "power:invariance"))
def eq_4_10():
    R, p = sy.generic("r"), pz.vector("p")
    H = se3.from_rp(R, p)
    M = sp.zeros(6, 6)
    M[:3, :3], M[:3, 3:], M[3:, 3:] = R.T, -R.T * so3.hat(p), R.T
    ck.require_equal(twist.adjoint(H).T, M, "Ad^T blocks")
    W = pz.vector("w", 6)
    ck.require_equal(wrench.wrench_transform(H, W), M * W, "wrench_transform kernel")


@eq_4_10.counterexample
def _():
    A = twist.adjoint(sp.eye(4)).T  # H_i^j = I: the frames coincide
    W_jj, W_other = Matrix([0, 0, 0, 1, 0, 0]), sp.zeros(6, 1)
    return ck.refute_equal(A * W_other, A * W_jj,
                           r"Read as printed, $W^j$ is a wrench expressed in $\Psi_j$ on no body in particular, a symbol "
                           r"of its own (Prop. 6 writes $W_i^k$, the body's frame in the subscript): for $H_i^j = I$, "
                           r"$W_j^j = (0, 0, 0, 1, 0, 0)$ and another wrench in $\Psi_j$, $W^j = 0$, the middle term "
                           r"should equal the right-hand side.")


@claim("eq:4.10:derivation", line=280, kind="typo",
       statement=r"$W_{j}^{j}T_{j}^{j,i} = W_{j}^{j}Ad_{H_{i}^{j}}T_{j}^{i,i} = (Ad_{H_{i}^{j}}^{\top}{W_{j}^{j}}^{\top})"
       r"T_{j}^{i,i} = W_{j}^{i}T_{j}^{i,i}$",
       status=FALSE,
       correction=r"$W_{j}^{j}T_{j}^{j,i} = W_{j}^{j}Ad_{H_{i}^{j}}T_{j}^{i,i} = (Ad_{H_{i}^{j}}^{\top}{W_{j}^{j}}^{\top})"
                  r"^\top T_{j}^{i,i} = W_{j}^{i}T_{j}^{i,i}$",
       method=r"Generic $6\times 6$ $A$, row $W$, column $T$: $W(AT) = (A^\top W^\top)^\top T$, a polynomial identity; "
              "$T_j^{j,i} = Ad_{H_i^j} T_j^{i,i}$ is eq. 4.8 (corrected) for the body and spatial twists.",
       uses=("eq:4.8", "power:invariance"))
def eq_4_10_derivation():
    A, W, T = sy.generic("a", 6, 6), pz.vector("w", 6).T, pz.twist("t")
    ck.require_equal(W * (A * T), (A.T * W.T).T * T, "(Ad^T W^T)^T T")


@eq_4_10_derivation.type_argument
def _():
    A, W, T = sp.eye(6), Matrix([[1, 0, 0, 0, 0, 0]]), Matrix([1, 0, 0, 0, 0, 0])
    col = A.T * W.T
    try:
        col * T
        ill_formed = False
    except sp.ShapeError:
        ill_formed = True
    return ck.refute(ill_formed and col.shape == (6, 1) and T.shape == (6, 1),
                     r"As printed, $(Ad^\top {W_j^j}^\top)\,T_j^{i,i}$ multiplies a $6\times 1$ column by a $6\times 1$ "
                     r"column, which is undefined (SymPy raises ShapeError, e.g. for $Ad = I$, $W = (1, 0, 0, 0, 0, 0)$, "
                     r"$T = (1, 0, 0, 0, 0, 0)^\top$); the outer transpose is missing.")


@claim("eq:4.10:direction", line=278, kind="notation",
       statement=r"A wrench expressed in frame $\Psi_i$ can be converted to a different frame $\Psi_j$ using a transpose "
       r"adjoint $Ad_{H_i^j}^\top$",
       status=FALSE,
       correction=r"$Ad_{H_i^j}^\top$ converts a wrench expressed in $\Psi_j$ into $\Psi_i$: ${W_b^i}^\top = "
                  r"Ad_{H_i^j}^\top {W_b^j}^\top$ for the wrench on any body $b$ (eq. 4.10, corrected); from $\Psi_i$ "
                  r"to $\Psi_j$ use $Ad_{H_j^i}^\top$",
       method=r"Power invariance fixes the transform: with $T_b^{j,a} = Ad_{H_i^j} T_b^{i,a}$, ${W_b^i}^\top = "
              r"Ad_{H_i^j}^\top {W_b^j}^\top$ (eq:4.10, corrected); and $Ad_{H_j^i}^\top$ inverts "
              r"$Ad_{H_i^j}^\top$ ($H(q, p)$, "
              r"exact). The same slip, with a correct formula, as the angular velocity's (see "
              r"angvel:change-frame:wording).",
       uses=("eq:4.10", "power:invariance", "adjoint:conjugation"))
def eq_4_10_direction():
    H = pz.homogeneous("h")
    ck.require_equal(ck.prod(twist.adjoint(se3.inverse(H)).T, twist.adjoint(H).T), sp.eye(6),
                     "Ad_{H_j^i}^T Ad_{H_i^j}^T = I")


@eq_4_10_direction.counterexample
def _():
    H_i_j = se3.from_rp(sp.eye(3), Matrix([1, 0, 0]))
    W_i, T_i = Matrix([0, 0, 0, 0, 1, 0]), Matrix([0, 0, 1, 0, 0, 0])  # pure force (0, 1, 0); rotation about z
    T_j = twist.twist_transform(H_i_j, T_i)
    W_j_printed = wrench.wrench_transform(H_i_j, W_i)  # Ad_{H_i^j}^T applied to W^i
    return ck.refute_equal(wrench.power(W_j_printed, T_j), wrench.power(W_i, T_i),
                           r"$H_i^j$ the translation by $(1, 0, 0)$, $W_b^i = (0, 0, 0, 0, 1, 0)$ (a pure force), "
                           r"$T_b^{i,a} = (0, 0, 1, 0, 0, 0)$, $T_b^{j,a} = Ad_{H_i^j} T_b^{i,a}$: with $W_b^j := "
                           r"(Ad_{H_i^j}^\top {W_b^i}^\top)^\top$ the power $W_b^j T_b^{j,a}$ should equal "
                           r"$W_b^i T_b^{i,a}$.")


@claim("wrench:transform-blockwise", line=282, origin="screwgen",
       statement=r"(implementation) ${W_b^i}^\top = Ad_{H_i^j}^\top {W_b^j}^\top = (R^\top(\tau_b^j - p \wedge F_b^j),\ "
       r"R^\top F_b^j)$, eq. 4.10 (corrected) multiplied out",
       method=r"Generic $R$, $p$, $W$: `wrench.wrench_transform_blockwise` equals `twist.adjoint`$(H)^\top W$ and "
              "`wrench.wrench_transform`, polynomial identities.",
       uses=("eq:4.10",))
def wrench_transform_blockwise():
    H, W = se3.from_rp(sy.generic("r"), pz.vector("p")), pz.vector("w", 6)
    ck.require_equal(wrench.wrench_transform_blockwise(H, W), twist.adjoint(H).T * W, "blockwise = Ad^T W")
    ck.require_equal(wrench.wrench_transform_blockwise(H, W.T), wrench.wrench_transform(H, W), "row W")
