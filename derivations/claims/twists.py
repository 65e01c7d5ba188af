r"""Claims of section 4.3, Twists: Prop. 4, eq. 4.6–4.9, Prop. 5 and the remarks about twists.

Rates at an instant: H(q, p) with Ṙ = R ω̃ and ṗ independent symbols (so3:rate, prop:2); a
composition with a constant frame is proven step by step from lemmas (the inverse of a product,
eq:4.5 corrected; the Adjoint as a conjugation, adjoint:conjugation), each step a cheap identity,
instead of expanding products of two rational rotations.

The order of the argument: eq. 4.7 defines the twist in Ψj and in Ψi, Prop. 5 what its parts are
in any frame Ψk; eq. 4.8 follows from that (the velocity field of the body), eq. 4.9 is eq. 4.8 as a
conjugation, and the remarks use eq. 4.9.
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import se3, so3, twist
from . import symbols as sy
from . import DEFINITION, FALSE, checker as ck, claim

Matrix = sp.Matrix

_Z = Matrix([0, 0, 1])


@claim("twist:change-of-coordinates", line=193,
       statement=r"It can be expressed in two random frames $\Psi_i$ and $\Psi_j$ and a homogeneous matrix $H_i^j$ "
                 r"can be used for a change of Cartesian coordinates from $P^i$ to $P^j$ … $P^j = H_i^j P^i$",
       method="The change of coordinates of se3:homogeneous (the same block multiplication).",
       uses=("se3:homogeneous",))
def twist_change_of_coordinates():
    from .motion import _homogeneous_change
    _homogeneous_change()


@claim("twist:point-rate", line=199,
       statement=r"If the physical point P is fixed with respect to $\Psi_i$ then we have that $\dot{P}^i = 0$ and time "
                 r"rate of change for $P^j$ gives … "
                 r"$\dot{P}^{j} = \dot{H}_{i}^{j} P^{i} + H_{i}^{j} \dot{P}^{i} = \dot{H}_{i}^{j} P^{i}$",
       method="$H$ and $P$ generic functions of $t$: the product rule is an identity of `diff`.")
def twist_point_rate():
    H, P = sy.of_t("h"), sy.of_t("P", 4, 1)
    ck.require_equal((H * P).diff(sy.t), H.diff(sy.t) * P + H * P.diff(sy.t), "product rule")
    Pc = Matrix.vstack(pz.vector("c"), Matrix([1]))
    ck.require_equal((H * Pc).diff(sy.t), H.diff(sy.t) * Pc, "P^i constant")


@claim("prop:4", line=203, kind="false",
       statement=r"If a homogeneous matrix $H(t) \in SE(3)$ is a differentiable function of time, it could be shown "
       r"that then the products $\dot{H}H^{\top}$ and $H^{\top}\dot{H}$ belong to Lie algebra se(3)",
       status=FALSE,
       correction=r"$\dot HH^{-1}$ and $H^{-1}\dot H$ belong to $se(3)$",
       method=r"$H(q, p)$ with $\dot R = R\tilde\omega$, $\dot p$ symbols (every rate, so3:rate): "
              r"$\dot H H^{-1}$ and $H^{-1}\dot H$ (`se3.inverse`) have a skew rotation block and a zero last row, "
              "exactly.",
       uses=("so3:rate", "se3:inverse"))
def prop_4():
    H, H_dot = sy.homogeneous_jet("h")
    Hi = se3.inverse(H)
    ck.require_zero(ck.in_se3_algebra(ck.prod(H_dot, Hi)), "H_dot H^-1 in se(3)")
    ck.require_zero(ck.in_se3_algebra(ck.prod(Hi, H_dot)), "H^-1 H_dot in se(3)")


@prop_4.counterexample
def _():
    H, H_dot = sy.homogeneous(sp.eye(3), [1, 0, 0]), sy.homogeneous(sp.zeros(3, 3), [1, 0, 0])
    H_dot[3, 3] = 0  # H(sy.t) = translation by (t, 0, 0) at t = 1
    return ck.refute_zero(ck.in_se3_algebra(H_dot * H.T),
                          r"$H(t)$ the translation by $(t, 0, 0)$, at $t = 1$: the se(3) residual of "
                          r"$\dot H H^\top$ (its rotation block plus its transpose, then its last row) is not zero "
                          r"(the rotation block of $\dot HH^\top$ is $\mathrm{diag}(1, 0, 0)$).")


@claim("eq:4.6", line=205,
       statement=r"$se(3) := \left\{ \begin{pmatrix} \Omega & v \\ 0 & 0 \end{pmatrix} s.t.\ \Omega \in so(3), "
       r"v \in \mathbb{R}^3 \right\}$",
       status=DEFINITION,
       method=r"Definition. Checked: `se3.hat` maps $(\omega, v)$ onto the set and `se3.vee` inverts it.")
def eq_4_6():
    T = pz.twist("t")
    M = se3.hat(T)
    ck.require_zero(ck.in_se3_algebra(M), "hat(T) in se(3)")
    ck.require_equal(se3.vee(M), T, "vee(hat(T)) = T")


@claim("eq:4.7", line=209,
       statement=r"$\tilde{T}_{i}^{j,j} = \dot{H}_{i}^{j} H_{j}^{i} = \begin{pmatrix} \tilde{w}_{i}^{j,j} & v_{i}^{j,j} \\ 0 & 0 "
       r"\end{pmatrix}$ … $\tilde{T}_i^{i,j} = H_j^i \dot{H}_i^j = \begin{pmatrix} \tilde{w}_i^{i,j} & v_i^{i,j} \\ 0 & 0 "
       r"\end{pmatrix}$",
       method=r"Generic blocks $R, \dot R, p, \dot p$: $\dot H H^{-1} = \begin{pmatrix}\dot RR^\top & \dot p - "
              r"\dot RR^\top p\\ 0 & 0\end{pmatrix}$ and $H^{-1}\dot H = \begin{pmatrix} R^\top\dot R & "
              r"R^\top\dot p\\ 0 & 0\end{pmatrix}$, whose rotation blocks are $\tilde w_i^{j,j}$, $\tilde w_i^{i,j}$ "
              "of Table 4.1; both are in se(3) by prop:4 (corrected). The kernels `twist_spatial`/`twist_body` are "
              "`se3.vee` of these products.",
       uses=("prop:4", "table:4.1:spatial", "table:4.1:body"))
def eq_4_7():
    R, Rd, p, pd = sy.generic("r"), sy.generic("s"), pz.vector("p"), pz.vector("u")
    H, Hd = se3.from_rp(R, p), se3.from_rp(Rd, pd)
    Hd[3, 3] = 0
    sp_ = sp.zeros(4, 4)
    sp_[:3, :3], sp_[:3, 3] = Rd * R.T, pd - Rd * R.T * p
    bd = sp.zeros(4, 4)
    bd[:3, :3], bd[:3, 3] = R.T * Rd, R.T * pd
    ck.require_equal(Hd * se3.inverse(H), sp_, "H_dot H_j^i")
    ck.require_equal(se3.inverse(H) * Hd, bd, "H_j^i H_dot")
    ck.require_equal(twist.twist_spatial(H, Hd), se3.vee(sp_), "twist_spatial kernel")
    ck.require_equal(twist.twist_body(H, Hd), se3.vee(bd), "twist_body kernel")


@claim("twist:velocity-meaning", line=213, kind="false",
       statement=r"$v_i^{j,j} \in \mathbb{R}^3$ denotes the instantaneous lateral velocity of a point fixed in frame $\Psi_i$ "
       r"that passes through the origin of frame $\Psi_j$ in respect of frame $\Psi_i$, and $v_i^{j,j} \in "
       r"\mathbb{R}^3$ is the same velocity but in respect of frame $\Psi_i$",
       status=FALSE,
       correction=r"$v_i^{j,j}$ is the velocity, relative to $\Psi_j$ and expressed in $\Psi_j$, of the body point "
                  r"passing through the origin of $\Psi_j$; $v_i^{i,j} = R_j^i \dot p_i^j$ is the velocity of a "
                  r"different point, the body point at the origin of $\Psi_i$, expressed in $\Psi_i$ (not $R_j^i v_i^{j,j}$)",
       method=r"$H(q, p)$, $\dot R = R\tilde\omega$, $\dot p$ symbols: the body point at $o_j$ has $p^i = -R^\top p$ and "
              r"velocity $\dot R p^i + \dot p = v_i^{j,j}$ (eq. 4.7); the body point at $o_i$ has velocity $\dot p$, and "
              r"$R^\top \dot p = v_i^{i,j}$.",
       uses=("eq:4.7", "so3:rate"))
def twist_velocity_meaning():
    H, Hd = sy.homogeneous_jet("h")
    R, p, Rd, pd = H[:3, :3], H[:3, 3], Hd[:3, :3], Hd[:3, 3]
    T_jj = se3.vee(ck.prod(Hd, se3.inverse(H)))
    T_ij = se3.vee(ck.prod(se3.inverse(H), Hd))
    p_i = -R.T * p  # the body point at the origin of Ψj
    ck.require_equal(ck.prod(R, p_i) + p, sp.zeros(3, 1), "it is at o_j")
    ck.require_equal(ck.canon(ck.prod(Rd, p_i) + pd), T_jj[3:, :], "its velocity is v^{j,j}")
    ck.require_equal(ck.prod(R.T, pd), T_ij[3:, :], "v^{i,j} = R_j^i p_dot")


@twist_velocity_meaning.counterexample
def _():
    R, Rd, p, pd = sp.eye(3), so3.hat(_Z), Matrix([1, 0, 0]), Matrix([0, 1, 0])  # rotation about z of Ψj
    v_jj = pd - Rd * R.T * p
    v_ij = R.T * pd
    return ck.refute_equal(R.T * v_jj, v_ij,
                           r"$\Psi_i$ at $p = (1, 0, 0)$ with $R = I$, rotating about the $\hat z$ axis of $\Psi_j$ at unit "
                           r"rate ($\dot R = \tilde{\hat z}$, $\dot p = (0, 1, 0)$): $v_i^{j,j} = 0$ (the body point at "
                           r"$o_j$ is on the axis) while $v_i^{i,j} = (0, 1, 0)$; 'the same velocity' in $\Psi_i$ would be "
                           r"$R_j^i v_i^{j,j}$.")


@claim("twist:same-twist", line=213,
       statement=r"$\tilde{T}_i^{i,j} \in se(3)$ is the same twist but expressed in $\Psi_i$",
       method=r"$\tilde T_i^{j,j} = \dot H_i^j H_j^i$ expressed in $\Psi_i$ by eq. 4.9 (corrected, $k = i$, $l = j$) is "
              r"$H_j^i (\dot H_i^j H_j^i) (H_j^i)^{-1} = H_j^i \dot H_i^j (H_j^i (H_j^i)^{-1}) = H_j^i \dot H_i^j = "
              r"\tilde T_i^{i,j}$: associativity (generic matrices) and $H_j^i (H_j^i)^{-1} = I$ for $H_j^i$ = "
              r"`se3.inverse`$(H(q, p))$ (exact).",
       uses=("eq:4.7", "eq:4.9", "se3:inverse"))
def twist_same_twist():
    Hi = se3.inverse(pz.homogeneous("h"))  # H_j^i
    ck.require_equal(ck.prod(Hi, se3.inverse(Hi)), sp.eye(4), r"$H_j^i (H_j^i)^{-1} = I$")
    A, B, C = (sy.generic(n, 4, 4) for n in "abc")  # H_j^i, H_dot_i^j, (H_j^i)^{-1}
    ck.require_equal(ck.prod(A, ck.prod(B, A), C), ck.prod(A, B, ck.prod(A, C)), "associativity")


@claim("prop:5", line=215,
       statement=r"In a general case, the twist of a body fixed with a frame $\Psi_i$ with respect to a frame $\Psi_j$ "
       r"and expressed in the frame $\Psi_k$ can be represented as $T_i^{k,j} \in \mathbb{R}^6$ in a vector form … "
       r"$T_i^{k,j} = \begin{pmatrix} w_i^{k,j} \\ v_i^{k,j} \end{pmatrix}$",
       status=DEFINITION,
       method=r"Definition of the vector form, angular part first. Checked: `se3.vee` returns $(\omega, v)$ in that "
              "order.")
def prop_5():
    w, v = pz.vector("w"), pz.vector("v")
    M = sp.zeros(4, 4)
    M[:3, :3], M[:3, 3] = so3.hat(w), v
    ck.require_equal(se3.vee(M), Matrix.vstack(w, v), "order (w, v)")


@claim("prop:5:velocity", line=219,
       statement=r"where $w_i^{k,j} \in \mathbb{R}^3$ is the angular velocity of body fixed with a frame $\Psi_i$ relative "
       r"to body fixed with a frame $\Psi_j$ expressed in coordinate frame $\Psi_k$, and $v_i^{k,j} \in \mathbb{R}^3$ "
       r"denotes the instantaneous lateral velocity of a point fixed in frame $\Psi_i$ relative to frame $\Psi_j$ "
       r"that passes through the origin of frame $\Psi_k$",
       status=DEFINITION,
       method=r"Definition of the parts of $T_i^{k,j}$ in any frame $\Psi_k$. Checked: for $k = j$ and $k = i$ it gives "
              r"the twists of eq. 4.7 ($H(q, p)$, $\dot R = R\tilde\omega$, $\dot p$ symbols): the body point at $o_j$ has "
              r"velocity $\dot R p^i + \dot p$ with $p^i = -R^\top p$, the linear part of $\dot H H^{-1}$; the one at "
              r"$o_i$ has velocity $\dot p$, in $\Psi_i$ $R^\top\dot p$, the linear part of $H^{-1}\dot H$; the angular "
              r"velocity $\omega^{j,j}$ in $\Psi_i$ is $R^\top\omega^{j,j}$, the angular part of $H^{-1}\dot H$.",
       uses=("eq:4.7", "so3:rate"))
def prop_5_velocity():
    H, Hd = sy.homogeneous_jet("h")
    R, p, Rd, pd = H[:3, :3], H[:3, 3], Hd[:3, :3], Hd[:3, 3]
    T_jj = se3.vee(ck.prod(Hd, se3.inverse(H)))
    T_ij = se3.vee(ck.prod(se3.inverse(H), Hd))
    ck.require_equal(ck.canon(ck.prod(Rd, -R.T * p) + pd), T_jj[3:, :], "k = j: the body point at o_j")
    ck.require_equal(ck.prod(R.T, pd), T_ij[3:, :], "k = i: the body point at o_i, in Psi_i")
    ck.require_equal(ck.prod(R.T, T_jj[:3, :]), T_ij[:3, :], "k = i: the angular velocity in Psi_i")


@claim("adjoint:conjugation", line=221, origin="screwgen",
       statement=r"(lemma for eq. 4.8–4.9) $H\,\tilde T\,H^{-1} = (Ad_H T)^\sim$ with $Ad_H = \begin{pmatrix} R & 0 \\ \tilde pR & R\end{pmatrix}$",
       method=r"$H(q, p)$, generic $T$: `se3.hat`(`twist.adjoint`$(H)\,T$) minus $H$ `se3.hat`$(T)$ `se3.inverse`$(H)$ "
              "cancels to 0.",
       uses=("se3:inverse",))
def adjoint_conjugation():
    H, T = pz.homogeneous("h"), pz.twist("t")
    ck.require_equal(ck.canon(se3.hat(twist.adjoint(H) * T)), ck.prod(H, se3.hat(T), se3.inverse(H)),
                     "Ad as conjugation")


def _printed_adjoint(R_j_k: Matrix, p_j_k: Matrix, R_i_k: Matrix) -> Matrix:
    A = sp.zeros(6, 6)
    A[:3, :3], A[3:, 3:], A[3:, :3] = R_j_k, R_j_k, so3.hat(p_j_k) * R_i_k
    return A


@claim("eq:4.8:name", line=221, kind="notation",
       statement=r"a matrix called an Adjoint matrix $Ad_{H_i^k}$ of $H_j^k$ can be used to change the coordinate "
                 r"frame in which the twist in vector form is expressed",
       status=FALSE,
       correction=r"the Adjoint matrix $Ad_{H_j^k}$ of $H_j^k$, as (4.8) writes it, changes the frame in which the "
                  r"twist is expressed from $\Psi_j$ to $\Psi_k$",
       method=r"The display after the words uses $Ad_{H_j^k}$ (eq:4.8, corrected): the Adjoint of the change of "
              r"coordinates from $\Psi_j$ to $\Psi_k$, a function of $H_j^k$ alone; checked: `twist.adjoint` of "
              r"$H(q, p)$ is built from its blocks only (the corrected (4.8) matrix). The slip is in the words.",
       uses=("eq:4.8",))
def eq_4_8_name():
    R, p = sy.generic("r"), pz.vector("p")
    ck.require_equal(twist.adjoint(se3.from_rp(R, p)), _adjoint_blocks(R, p), r"$Ad_{H_j^k}$ from $R_j^k$, $p_j^k$")


@eq_4_8_name.counterexample
def _():
    H_j_k, H_i_j = sp.eye(4), sy.translation(1, 0, 0)  # Ψk = Ψj; the body frame Ψi shifted by (1, 0, 0)
    H_i_k = H_j_k * H_i_j
    T = Matrix([0, 0, 1, 0, 0, 0])  # T_i^{j,j}: a rotation about the z axis of Ψj
    return ck.refute_equal(twist.adjoint(H_i_k) * T, twist.adjoint(H_j_k) * T,
                           r"$\Psi_k = \Psi_j$ ($H_j^k = I$), $\Psi_i$ shifted by $(1, 0, 0)$ ($H_i^k$ the translation), "
                           r"$T_i^{j,j} = (0, 0, 1, 0, 0, 0)$: $T_i^{k,j} = T_i^{j,j}$, and $Ad_{H_i^k}$ applied to it "
                           r"should give it back.")


def _adjoint_blocks(R: Matrix, p: Matrix) -> Matrix:
    """(4.8) corrected: [[R, 0], [p̃ R, R]]."""
    A = sp.zeros(6, 6)
    A[:3, :3], A[3:, 3:], A[3:, :3] = R, R, so3.hat(p) * R
    return A


@claim("eq:4.8", line=223, kind="typo",
       statement=r"$T_i^{k,j} = Ad_{H_j^k} T_i^{j,j} = \begin{pmatrix} R_j^k & 0\\ \tilde{p}_j^k R_i^k & R_j^k "
                 r"\end{pmatrix} T_i^{j,j}$",
       status=FALSE,
       correction=r"$T_i^{k,j} = Ad_{H_j^k} T_i^{j,j} = \begin{pmatrix} R_j^k & 0\\ \tilde p_j^k R_j^k & R_j^k "
                  r"\end{pmatrix} T_i^{j,j}$",
       method=r"From Prop. 5's meaning of the parts (prop:5:velocity), at an instant, with $H_j^k = H(q, p)$ and "
              r"$T_i^{j,j} = (w, v)$ generic: the angular velocity in $\Psi_k$ is $R_j^k w$; the origin of $\Psi_k$ is at "
              r"$x$ = the translation of `se3.inverse`$(H_j^k)$ in $\Psi_j$, the body point there moves with "
              r"$v + w \times x$ relative to $\Psi_j$ (the velocity field $\dot P^j = \tilde T_i^{j,j} P^j$ of "
              r"twist:point-rate and eq. 4.7), and in $\Psi_k$ that velocity is $R_j^k(v + w \times x)$ (a vector's "
              r"coordinates change by the rotation, se3:homogeneous). Together they are the corrected matrix times "
              r"$T_i^{j,j}$, exactly; `twist.adjoint` and `twist_transform` are that matrix and product (generic "
              r"$R$, $p$).",
       uses=("prop:5:velocity", "twist:point-rate", "eq:4.7", "se3:inverse", "se3:homogeneous"), budget=2.0)
def eq_4_8():
    G, T = pz.homogeneous("g"), pz.twist("t")
    w, v = T[:3, :], T[3:, :]
    R, p = G[:3, :3], G[:3, 3]
    x = se3.inverse(G)[:3, 3]  # o_k in Ψj
    ck.require_equal(ck.prod(se3.hat(T), Matrix.vstack(x, Matrix([1])))[:3, :], ck.canon(v + w.cross(x)),
                     r"the velocity field at $o_k$: $v + w \times x$")
    ck.require_equal(ck.canon(_adjoint_blocks(R, p) * T), ck.canon(Matrix.vstack(R * w, R * (v + w.cross(x)))),
                     r"$T_i^{k,j} = (R w, R(v + w \times x))$ = the corrected (4.8) times $T_i^{j,j}$")
    Rg, pg = sy.generic("r"), pz.vector("p")
    ck.require_equal(twist.adjoint(se3.from_rp(Rg, pg)), _adjoint_blocks(Rg, pg), "Ad blocks")
    ck.require_equal(twist.twist_transform(se3.from_rp(Rg, pg), T), _adjoint_blocks(Rg, pg) * T,
                     "twist_transform kernel")


@eq_4_8.counterexample
def _():
    R_j_k, p_j_k, R_i_j = sp.eye(3), Matrix([1, 0, 0]), pz.rot_z(sp.pi / 2)
    R_i_k = R_j_k * R_i_j
    T = Matrix([1, 0, 0, 0, 0, 0])
    return ck.refute_equal(_printed_adjoint(R_j_k, p_j_k, R_i_k) * T, twist.adjoint(sy.homogeneous(R_j_k, p_j_k)) * T,
                           r"$H_j^k$ the translation by $(1, 0, 0)$, $R_i^j = R_z(\pi/2)$ so $R_i^k = R_z(\pi/2)$, "
                           r"$T_i^{j,j} = (1, 0, 0, 0, 0, 0)$.")


@claim("eq:4.9", line=227, kind="typo",
       statement=r"$\tilde T_i^{k,j} = H_l^k \tilde T_i^{l,j} H_l^l$",
       status=FALSE,
       correction=r"$\tilde T_i^{k,j} = H_l^k \tilde T_i^{l,j} H_k^l$, with $H_k^l = (H_l^k)^{-1}$",
       method=r"`twist.twist_transform_matrix`$(H, \tilde T)$ is $H\tilde T H^{-1}$ (generic blocks) and equals "
              r"$(Ad_{H_l^k} T_i^{l,j})^\sim$ by adjoint:conjugation, i.e. eq. 4.8 (corrected) in matrix form.",
       uses=("adjoint:conjugation", "eq:4.8"))
def eq_4_9():
    H, M = sy.generic_homogeneous("h"), sy.generic("m", 4, 4)
    ck.require_equal(twist.twist_transform_matrix(H, M), _expressed_in(H, M), "kernel is H T~ H^-1")


@ck.statement_of("eq:4.9")
def _expressed_in(H_l_k: Matrix, T_l: Matrix) -> Matrix:
    """eq. 4.9 corrected: the twist T̃_i^{l,j} (matrix form) expressed in Ψk, H_l^k T̃ H_k^l."""
    return ck.prod(H_l_k, T_l, se3.inverse(H_l_k))


@eq_4_9.counterexample
def _():
    H = sy.homogeneous(sp.eye(3), [1, 0, 0])
    Tl = se3.hat(Matrix([0, 0, 1, 0, 0, 0]))
    return ck.refute_equal(H * Tl * sp.eye(4), H * Tl * se3.inverse(H),
                           r"$H_l^k$ the translation by $(1, 0, 0)$, $T_i^{l,j} = (0, 0, 1, 0, 0, 0)$; "
                           r"$H_l^l = I$.")


# --- Remarks about twists --------------------------------------------------------------------

@claim("twist:remark:spatial", line=233,
       statement=r"The twist of $\Psi_3$ with respect to $\Psi_1$ expressed in the frame $\Psi_1$ is defined as … "
                 r"$\tilde{T}_3^{1,1} = \dot{H}_3^1 H_1^3$",
       status=DEFINITION,
       method=r"Definition: eq. 4.7 with $i = 3$, $j = 1$.")
def twist_remark_spatial():
    """Nothing to prove."""


@claim("twist:remark:body-frame", line=239,
       statement=r"This shows that we can talk about the movement of the green body without taking into account which "
                 r"frames we use fixed to it since the twists $\tilde{T}_4^{1,1} = \tilde{T}_3^{1,1}$ are equal",
       assumes=r"$H_3^4$ is constant (line 231: the body is rigid)",
       method=r"$H_4^1 = H_3^1 H_4^3$ (chain rule); $\dot H_4^1 = \dot H_3^1 H_4^3$ (product rule with $H_4^3$ "
              r"constant, generic functions of $t$); $H_1^4 = H_3^4 H_1^3$ (eq:4.5); "
              r"$\dot H_3^1 H_4^3 H_3^4 H_1^3 = \dot H_3^1 H_1^3$ since $H_4^3 H_3^4 = I$ ($H_4^3 = H(q, p)$, exact) "
              r"and associativity (generic matrices).",
       note=r"This holds for twists expressed in a frame that is not fixed to the body ($\Psi_1$ here). A twist "
            r"expressed in a frame fixed to the body does depend on which body frame is used: "
            r"$\tilde T_4^{4,1} = H_3^4 \tilde T_3^{3,1} H_4^3$, i.e. $T_4^{4,1} = Ad_{H_3^4} T_3^{3,1}$; checked for "
            r"$H_4^3$ the translation by $(1, 0, 0)$ and a rotation about $\hat z$, where the two differ.",
       uses=("eq:4.5", "se3:inverse"), budget=2.0)
def twist_remark_body_frame():
    Ht, C = sy.of_t("h"), sy.generic_homogeneous("c")
    ck.require_equal((Ht * C).diff(sy.t), Ht.diff(sy.t) * C, "H_dot_4^1 = H_dot_3^1 H_4^3")
    C = pz.homogeneous("c")
    ck.require_equal(ck.prod(C, se3.inverse(C)), sp.eye(4), "H_4^3 H_3^4 = I")
    A, B, D, E = (sy.generic(n, 4, 4) for n in "abde")  # H_dot_3^1, H_4^3, H_3^4, H_1^3
    ck.require_equal(ck.prod(ck.prod(A, B), ck.prod(D, E)), ck.prod(A, ck.prod(B, D), E), "associativity")
    # the warning: body twists of Ψ3 and Ψ4 differ. H_3^1 = rotation about z at unit rate (t = 0),
    # H_4^3 = translation by (1, 0, 0): T_4^{4,1} = H_3^4 T_3^{3,1} H_4^3 ≠ T_3^{3,1}
    H31, H31_dot, H43 = sp.eye(4), sp.zeros(4, 4), sy.homogeneous(sp.eye(3), [1, 0, 0])
    H31_dot[:3, :3] = pz.rot_z_rate(0, 1)
    T33 = se3.inverse(H31) * H31_dot
    H41, H41_dot = H31 * H43, H31_dot * H43
    T44 = se3.inverse(H41) * H41_dot
    ck.require_equal(T44, se3.inverse(H43) * T33 * H43, r"$\tilde T_4^{4,1} = H_3^4 \tilde T_3^{3,1} H_4^3$")
    ck.require(T44 != T33, r"$\tilde T_4^{4,1} \ne \tilde T_3^{3,1}$ for this motion")


@claim("twist:remark:body-frame:derivation", line=237, kind="typo",
       statement=r"$\tilde{T}_4^{1,1} = \dot{H}_4^1 H_1^4 = (H_3^1 \dot{H}_4^3) H_1^4 = (\dot{H}_3^1 H_4^3 + H_3^1 \dot{H}_4^3) "
       r"H_1^4 = \dot{H}_3^1 H_4^3 H_1^4 = \dot{H}_3^1 H_1^3 = \tilde{T}_3^{1,1}$",
       status=FALSE,
       correction=r"$\tilde T_4^{1,1} = \dot H_4^1 H_1^4 = \frac{d}{dt}(H_3^1 H_4^3) H_1^4 = (\dot H_3^1 H_4^3 + "
                  r"H_3^1 \dot H_4^3) H_1^4 = \dot H_3^1 H_4^3 H_1^4 = \dot H_3^1 H_1^3 = \tilde T_3^{1,1}$ "
                  r"(the overdot of the second step is on the wrong factor: as printed it is $H_3^1 \dot H_4^3 = 0$)",
       method="Each step of the corrected chain is a step of twist:remark:body-frame; the last equality "
              r"$\dot H_3^1 H_4^3 H_1^4 = \dot H_3^1 H_1^3$ uses $H_4^3 H_1^4 = H_4^3 H_3^4 H_1^3 = H_1^3$.",
       uses=("twist:remark:body-frame",))
def twist_remark_body_frame_derivation():
    Ht, C = sy.of_t("h"), sy.generic_homogeneous("c")
    ck.require_equal((Ht * C).diff(sy.t), Ht.diff(sy.t) * C + Ht * C.diff(sy.t), "d/dt (H_3^1 H_4^3)")
    ck.require_equal(C.diff(sy.t), sp.zeros(4, 4), "H_4^3 constant")


@twist_remark_body_frame_derivation.counterexample
def _():
    H31, H31_dot, H43 = sy.homogeneous(pz.rot_z(0), [0, 0, 0]), sp.zeros(4, 4), sp.eye(4)
    H31_dot[:3, :3] = pz.rot_z_rate(0, 1)  # H_3^1(t) = rotation about z by sy.t, at t = 0; H_4^3 = I
    H41_dot = H31_dot * H43
    return ck.refute_equal(H31 * sp.zeros(4, 4), H41_dot,
                           r"$H_3^1(t)$ the rotation about $\hat z$ by $t$, at $t = 0$, and $H_4^3 = I$ (constant, so "
                           r"$\dot H_4^3 = 0$): the printed $H_3^1\dot H_4^3$ is $0$ but $\dot H_4^1 = \dot H_3^1 \ne 0$.")


@claim("twist:remark:expressed-frame", line=250,
       statement=r"This shows that the twists $\tilde{T}_3^{2,1} = \tilde{T}_3^{2,2}$ are equal",
       assumes=r"$H_1^2$ is constant (line 246)",
       method=r"$\tilde T_3^{2,1} = H_1^2 \tilde T_3^{1,1} H_2^1$ (eq. 4.9 corrected with $l = 1$, checked on "
              r"$H(q, p)$ and a generic $\dot H_3^1$ against $H_1^2 \dot H_3^1 H_1^3 H_2^1$); "
              r"$\dot H_3^2 = H_1^2 \dot H_3^1$ (product rule, $H_1^2$ constant); "
              r"$H_1^3 H_2^1 = (H_1^2 H_3^1)^{-1} = H_2^3$ (the inverse of a product, eq:4.5:transpose corrected); so it "
              r"is $\dot H_3^2 H_2^3 = \tilde T_3^{2,2}$ (associativity, generic matrices).",
       uses=("eq:4.9", "eq:4.5:transpose"), budget=2.0)
def twist_remark_expressed_frame():
    G, H31 = sy.generic_homogeneous("g"), sy.generic_homogeneous("k")  # H_1^2, H_3^1
    H31_dot = sy.generic("d", 4, 4)
    H31_dot[3, :] = sp.zeros(1, 4)
    ck.require_equal(_expressed_in(G, ck.prod(H31_dot, se3.inverse(H31))),
                     ck.prod(G, H31_dot, se3.inverse(H31), se3.inverse(G)), r"$H_1^2 \tilde T_3^{1,1} H_2^1$")
    Ht, G = sy.of_t("h"), sy.generic_homogeneous("g")
    ck.require_equal((G * Ht).diff(sy.t), G * Ht.diff(sy.t), "H_dot_3^2 = H_1^2 H_dot_3^1")
    A, B, D, E = (sy.generic(n, 4, 4) for n in "abde")  # H_1^2, H_dot_3^1, H_1^3, H_2^1
    ck.require_equal(ck.prod(A, B, ck.prod(D, E)), ck.prod(ck.prod(A, B), D, E), "associativity")


@claim("twist:remark:expressed-frame:derivation", line=248, kind="typo",
       statement=r"$\tilde{T}_3^{2,1} = H_1^2 \tilde{T}_3^{i,1} H_2^i = H_1^2 \tilde{T}_3^{1,1} H_2^1 = H_1^2 \dot{H}_3^1 H_1^3 "
       r"H_2^1 = H_1^2 \dot{H}_3^1 H_1^3 H_2^1 =$ … $= (H_1^2 \dot{H}_3^1) H_1^3 H_2^1 = \dot{H}_3^2 H_2^3 = "
       r"\tilde{T}_3^{2,2}$",
       status=FALSE,
       correction=r"$\tilde T_3^{2,1} = H_1^2 \tilde T_3^{1,1} H_2^1 = H_1^2 \dot H_3^1 H_1^3 H_2^1 = "
                  r"(H_1^2 \dot H_3^1) H_1^3 H_2^1 = \dot H_3^2 H_2^3 = \tilde T_3^{2,2}$ (the first step holds for "
                  r"$i = 1$ only; the free index $i$ is a typo)",
       method="The corrected chain is twist:remark:expressed-frame. As printed the first step has a free index $i$; "
              r"for $i = 2$ it claims $\tilde T_3^{2,1} = H_1^2 \tilde T_3^{2,1}$.",
       uses=("twist:remark:expressed-frame", "eq:4.9"))
def twist_remark_expressed_frame_derivation():
    H, T = sy.generic_homogeneous("h"), pz.twist("t")  # i = 1: H_1^2 T~^{1,1} H_2^1 is eq. 4.9 (corrected)
    ck.require_equal(twist.twist_transform_matrix(H, se3.hat(T)), _expressed_in(H, se3.hat(T)), "i = 1")


@twist_remark_expressed_frame_derivation.counterexample
def _():
    H12 = sy.homogeneous(pz.rot_z(sp.pi / 2), [0, 0, 0])
    T = se3.hat(Matrix([1, 0, 0, 0, 0, 0]))  # T~_3^{2,1}
    return ck.refute_equal(H12 * T * sp.eye(4), T,
                           r"$i = 2$, $H_1^2 = R_z(\pi/2)$ (no translation), $T_3^{2,1} = (1, 0, 0, 0, 0, 0)$: "
                           r"$H_1^2 \tilde T_3^{2,1} H_2^2 \ne \tilde T_3^{2,1}$.")


@claim("twist:notation", line=252,
       statement=r"Thus, we can consider the motion of any body without taking into account which frames we use fixed to "
                 r"it. To conclude, we use the following notation for a twist between rigid bodies A and B $T_A^{F,B}$, "
                 r"where F indicates a frame of reference",
       method=r"The two remarks together, for any frames: with $\tilde T_a^{F,b} := H_b^F (\dot H_a^b H_b^a) H_F^b$ "
              r"(eq. 4.7 in $\Psi_b$ expressed in $\Psi_F$, eq. 4.9 corrected), frames $\Psi_a, \Psi_{a'}$ fixed to A "
              r"($H_{a'}^a$ constant) and $\Psi_b, \Psi_{b'}$ fixed to B ($H_b^{b'}$ constant): "
              r"$\tilde T_{a'}^{F,b} = \tilde T_a^{F,b}$ and $\tilde T_a^{F,b'} = \tilde T_a^{F,b}$, identities in the "
              r"free algebra of the matrices and their inverses (noncommutative symbols; the inverse of a product "
              r"reverses it, eq:4.5:transpose corrected), with $\dot H_{a'}^b = \dot H_a^b H_{a'}^a$ and "
              r"$\dot H_a^{b'} = H_b^{b'} \dot H_a^b$ (product rule, generic functions of $t$).",
       note=r"F is a given frame, and the twist is 'between bodies' only for it: when F is itself fixed to A, choosing "
            r"another frame of A as F changes the twist's coordinates by $Ad$ (see twist:remark:body-frame's note).",
       uses=("eq:4.7", "eq:4.9", "eq:4.5:transpose", "twist:remark:body-frame", "twist:remark:expressed-frame"))
def twist_notation():
    Ht, C = sy.of_t("h"), sy.generic_homogeneous("c")
    ck.require_equal((Ht * C).diff(sy.t), Ht.diff(sy.t) * C, r"$\dot H_{a'}^b = \dot H_a^b H_{a'}^a$")
    ck.require_equal((C * Ht).diff(sy.t), C * Ht.diff(sy.t), r"$\dot H_a^{b'} = H_b^{b'} \dot H_a^b$")
    H, Hd, Ca, Cb, F = sp.symbols("H Hdot C_a C_b F", commutative=False)  # H_a^b, its rate, H_a'^a, H_b^b', H_b^F

    def twist_in_F(H_ab, H_ab_dot, H_bF):
        return H_bF * H_ab_dot * H_ab**-1 * H_bF**-1

    T = twist_in_F(H, Hd, F)
    ck.require_zero(sp.expand(twist_in_F(H * Ca, Hd * Ca, F) - T), r"another frame of A: $\tilde T_{a'}^{F,b}$")
    ck.require_zero(sp.expand(twist_in_F(Cb * H, Cb * Hd, F * Cb**-1) - T), r"another frame of B: $\tilde T_a^{F,b'}$")


@claim("twist:transform-blockwise", line=223, origin="screwgen",
       statement=r"(implementation) $Ad_H T = (R\omega,\ \tilde p R\omega + Rv)$, the product of eq. 4.8 (corrected) multiplied out",
       method=r"Generic $R$, $p$, $T$: `twist.twist_transform` (blockwise) equals `twist.adjoint`$(H)\,T$, a "
              "polynomial identity.",
       uses=("eq:4.8",))
def twist_transform_blockwise():
    H, T = sy.generic_homogeneous("r"), pz.twist("t")
    ck.require_equal(twist.twist_transform(H, T), twist.adjoint(H) * T, "blockwise = Ad T")
