r"""Claims of section 4.3, Twists: Prop. 4, eq. 4.6–4.9, Prop. 5 and the remarks about twists.

Rates at an instant: H(q, p) with Ṙ = R ω̃ and ṗ independent symbols (so3:rate, prop:2); a
composition with a constant frame is proven step by step from lemmas (the inverse of a product,
eq:4.5 corrected; the Adjoint as a conjugation, adjoint:conjugation), each step a cheap identity,
instead of expanding products of two rational rotations.
"""
from __future__ import annotations

import sympy as sp

from .. import parameterisations as pz
from .. import se3, so3, twist
from . import symbols as sy
from . import DEFINITION, FALSE, checker as ck, claim

Matrix = sp.Matrix










_Z = Matrix([0, 0, 1])


@claim("twist:point-rate", line=199,
       statement=r"$\dot P^j = \dot H_i^j P^i + H_i^j \dot P^i = \dot H_i^j P^i$ for $P$ fixed in $\Psi_i$ ($\dot P^i = 0$)",
       method="$H$ and $P$ generic functions of $t$: the product rule is an identity of `diff`.")
def twist_point_rate():
    H, P = sy.of_t("h"), sy.of_t("P", 4, 1)
    ck.require_equal((H * P).diff(sy.t), H.diff(sy.t) * P + H * P.diff(sy.t), "product rule")
    Pc = Matrix.vstack(pz.vector("c"), Matrix([1]))
    ck.require_equal((H * Pc).diff(sy.t), H.diff(sy.t) * Pc, "P^i constant")


@claim("prop:4", line=203, kind="false",
       statement=r"If a homogeneous matrix $H(t) \in SE(3)$ is a differentiable function of time, then the products "
       r"$\dot HH^\top$ and $H^\top\dot H$ belong to the Lie algebra $se(3)$",
       status=FALSE,
       correction=r"$\dot HH^{-1}$ and $H^{-1}\dot H$ belong to $se(3)$",
       method=r"$H(q, p)$ with $\dot R = R\tilde\omega$, $\dot p$ symbols (every rate, so3:rate): "
              r"$\dot H H^{-1}$ and $H^{-1}\dot H$ (`se3.inverse`) have a skew rotation block and a zero last row, "
              "exactly.",
       uses=("so3:rate", "se3:inverse"))
def prop_4():
    H, H_dot = pz.homogeneous_jet("h")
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
       statement=r"$\tilde T_i^{j,j} = \dot H_i^j H_j^i = \begin{pmatrix} \tilde w_i^{j,j} & v_i^{j,j} \\ 0 & 0 \end{pmatrix}$, "
       r"$\tilde T_i^{i,j} = H_j^i \dot H_i^j = \begin{pmatrix} \tilde w_i^{i,j} & v_i^{i,j} \\ 0 & 0 \end{pmatrix}$",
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
    H, Hd = pz.homogeneous_jet("h")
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


@claim("prop:5", line=215,
       statement=r"the twist of a body fixed with a frame $\Psi_i$ with respect to a frame $\Psi_j$ and expressed in the "
       r"frame $\Psi_k$ can be represented as $T_i^{k,j} = \begin{pmatrix} w_i^{k,j} \\ v_i^{k,j}\end{pmatrix} \in \mathbb{R}^6$",
       status=DEFINITION,
       method=r"Definition of the vector form, angular part first. Checked: `se3.vee` returns $(\omega, v)$ in that "
              "order.")
def prop_5():
    w, v = pz.vector("w"), pz.vector("v")
    M = sp.zeros(4, 4)
    M[:3, :3], M[:3, 3] = so3.hat(w), v
    ck.require_equal(se3.vee(M), Matrix.vstack(w, v), "order (w, v)")


@claim("prop:5:velocity", line=219,
       statement=r"$v_i^{k,j} \in \mathbb{R}^3$ denotes the instantaneous lateral velocity of a point fixed in frame $\Psi_i$ "
       r"relative to frame $\Psi_j$ that passes through the origin of frame $\Psi_k$",
       method=r"For $\Psi_k$ fixed relative to $\Psi_j$ ($H_j^k = H(q, p)$ constant) and $T_i^{j,j} = (\omega, v)$: the "
              "body point at $o_k$ is at $p_k^j$ = the translation of `se3.inverse`$(H_j^k)$, its velocity is "
              r"$v + \omega \times p_k^j$ (the velocity field $\tilde T_i^{j,j} P^j$), and expressed in $\Psi_k$ it is "
              "the linear part of `twist_transform`$(H_j^k, T_i^{j,j})$, exactly.",
       uses=("eq:4.8", "se3:inverse"))
def prop_5_velocity():
    G, T = pz.homogeneous("g"), pz.twist("t")
    w, v = T[:3, :], T[3:, :]
    x = se3.inverse(G)[:3, 3]  # o_k in Ψj
    ck.require_equal(ck.prod(se3.hat(T), Matrix.vstack(x, Matrix([1])))[:3, :], ck.canon(v + w.cross(x)),
                     "velocity field")
    ck.require_equal(ck.prod(G[:3, :3], v + w.cross(x)), ck.canon(twist.twist_transform(G, T)[3:, :]),
                     "expressed in Psi_k")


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


@claim("eq:4.8", line=223, kind="typo",
       statement=r"an Adjoint matrix $Ad_{H_i^k}$ of $H_j^k$ can be used to change the coordinate frame: "
       r"$T_i^{k,j} = Ad_{H_j^k} T_i^{j,j} = \begin{pmatrix} R_j^k & 0\\ \tilde p_j^k R_i^k & R_j^k \end{pmatrix} T_i^{j,j}$",
       status=FALSE,
       correction=r"the Adjoint $Ad_{H_j^k}$ of $H_j^k$: $T_i^{k,j} = Ad_{H_j^k} T_i^{j,j} = "
                  r"\begin{pmatrix} R_j^k & 0\\ \tilde p_j^k R_j^k & R_j^k \end{pmatrix} T_i^{j,j}$",
       method=r"For $\Psi_k$ fixed relative to $\Psi_j$ (so $T_i^{k,j} = T_i^{k,k}$, twist:remark:expressed-frame) and "
              r"$H_i^k = H_j^k H_i^j$: $\dot H_i^k = H_j^k \dot H_i^j$ (product rule, generic functions of $t$), "
              r"$H_k^i = H_i^j{}^{-1} H_j^k{}^{-1}$ (eq:4.5 corrected), so $\tilde T_i^{k,k} = H_j^k (\dot H_i^j H_j^i) "
              r"H_k^j$ (associativity, generic matrices) $= H_j^k \tilde T_i^{j,j} H_k^j = (Ad_{H_j^k} T_i^{j,j})^\sim$ "
              r"(adjoint:conjugation, with $\tilde T_i^{j,j} \in se(3)$ by prop:4). `twist.adjoint` has the corrected "
              "blocks (generic $R$, $p$).",
       uses=("adjoint:conjugation", "eq:4.5", "prop:4", "twist:remark:expressed-frame"), budget=2.0)
def eq_4_8():
    G = sy.generic_homogeneous("g")
    Ht = sy.of_t("h")
    ck.require_equal((G * Ht).diff(sy.t), G * Ht.diff(sy.t), "H_dot_i^k = H_j^k H_dot_i^j")
    A, B, C, D = (sy.generic(n, 4, 4) for n in "abcd")  # H_j^k, H_dot_i^j, H_j^i, H_k^j
    ck.require_equal(ck.prod(ck.prod(A, B), ck.prod(C, D)), ck.prod(A, ck.prod(B, C), D), "associativity")
    R, p = sy.generic("r"), pz.vector("p")
    Ad = sp.zeros(6, 6)
    Ad[:3, :3], Ad[3:, 3:], Ad[3:, :3] = R, R, so3.hat(p) * R
    ck.require_equal(twist.adjoint(se3.from_rp(R, p)), Ad, "Ad blocks")
    T = pz.twist("t")
    ck.require_equal(twist.twist_transform(se3.from_rp(R, p), T), Ad * T, "twist_transform kernel")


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
    ck.require_equal(twist.twist_transform_matrix(H, M), H * M * se3.inverse(H), "kernel is H T~ H^-1")


@eq_4_9.counterexample
def _():
    H = sy.homogeneous(sp.eye(3), [1, 0, 0])
    Tl = se3.hat(Matrix([0, 0, 1, 0, 0, 0]))
    return ck.refute_equal(H * Tl * sp.eye(4), H * Tl * se3.inverse(H),
                           r"$H_l^k$ the translation by $(1, 0, 0)$, $T_i^{l,j} = (0, 0, 1, 0, 0, 0)$; "
                           r"$H_l^l = I$.")


# --- Remarks about twists --------------------------------------------------------------------

@claim("twist:remark:body-frame", line=239,
       statement=r"For $H_3^4$ constant: $\tilde T_4^{1,1} = \tilde T_3^{1,1}$: 'we can talk about the movement of the "
                 r"green body without taking into account which frames we use fixed to it'",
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
       statement=r"$\tilde T_4^{1,1} = \dot H_4^1 H_1^4 = (H_3^1 \dot H_4^3) H_1^4 = (\dot H_3^1 H_4^3 + H_3^1 \dot H_4^3) H_1^4 "
       r"= \dot H_3^1 H_4^3 H_1^4 = \dot H_3^1 H_1^3 = \tilde T_3^{1,1}$",
       status=FALSE,
       correction=r"$\tilde T_4^{1,1} = \dot H_4^1 H_1^4 = \frac{d}{dt}(H_3^1 H_4^3) H_1^4 = (\dot H_3^1 H_4^3 + "
                  r"H_3^1 \dot H_4^3) H_1^4 = \dot H_3^1 H_4^3 H_1^4 = \dot H_3^1 H_1^3 = \tilde T_3^{1,1}$ "
                  r"(the second step, as printed, is $H_3^1 \dot H_4^3 = 0$)",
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
       statement=r"For $H_1^2$ constant: $\tilde T_3^{2,1} = \tilde T_3^{2,2}$",
       method=r"$\tilde T_3^{2,1} := H_1^2 \tilde T_3^{1,1} H_2^1$ (eq. 4.9 corrected with $l = 1$) $= H_1^2 \dot H_3^1 "
              r"H_1^3 H_2^1$; $\dot H_3^2 = H_1^2 \dot H_3^1$ (product rule, $H_1^2$ constant); "
              r"$H_1^3 H_2^1 = (H_1^2 H_3^1)^{-1} = H_2^3$ (eq:4.5 corrected); so it is $\dot H_3^2 H_2^3 = \tilde T_3^{2,2}$ "
              "(associativity, generic matrices).",
       uses=("eq:4.5",), budget=2.0)
def twist_remark_expressed_frame():
    Ht, G = sy.of_t("h"), sy.generic_homogeneous("g")
    ck.require_equal((G * Ht).diff(sy.t), G * Ht.diff(sy.t), "H_dot_3^2 = H_1^2 H_dot_3^1")
    A, B, D, E = (sy.generic(n, 4, 4) for n in "abde")  # H_1^2, H_dot_3^1, H_1^3, H_2^1
    ck.require_equal(ck.prod(A, B, ck.prod(D, E)), ck.prod(ck.prod(A, B), D, E), "associativity")


@claim("twist:remark:expressed-frame:derivation", line=248, kind="typo",
       statement=r"$\tilde T_3^{2,1} = H_1^2 \tilde T_3^{i,1} H_2^i = H_1^2 \tilde T_3^{1,1} H_2^1 = H_1^2 \dot H_3^1 H_1^3 H_2^1 "
       r"= (H_1^2 \dot H_3^1) H_1^3 H_2^1 = \dot H_3^2 H_2^3 = \tilde T_3^{2,2}$",
       status=FALSE,
       correction=r"$\tilde T_3^{2,1} = H_1^2 \tilde T_3^{1,1} H_2^1 = H_1^2 \dot H_3^1 H_1^3 H_2^1 = "
                  r"(H_1^2 \dot H_3^1) H_1^3 H_2^1 = \dot H_3^2 H_2^3 = \tilde T_3^{2,2}$ (the first step holds for "
                  r"$i = 1$ only; the free index $i$ is a typo)",
       method="The corrected chain is twist:remark:expressed-frame. As printed the first step has a free index $i$; "
              r"for $i = 2$ it claims $\tilde T_3^{2,1} = H_1^2 \tilde T_3^{2,1}$.",
       uses=("twist:remark:expressed-frame",))
def twist_remark_expressed_frame_derivation():
    H, T = pz.homogeneous("h"), pz.twist("t")  # i = 1: H_1^2 T~^{1,1} H_2^1 is eq. 4.9 (corrected)
    ck.require_equal(twist.twist_transform_matrix(H, se3.hat(T)), H * se3.hat(T) * se3.inverse(H), "i = 1")


@twist_remark_expressed_frame_derivation.counterexample
def _():
    H12 = sy.homogeneous(pz.rot_z(sp.pi / 2), [0, 0, 0])
    T = se3.hat(Matrix([1, 0, 0, 0, 0, 0]))  # T~_3^{2,1}
    return ck.refute_equal(H12 * T * sp.eye(4), T,
                           r"$i = 2$, $H_1^2 = R_z(\pi/2)$ (no translation), $T_3^{2,1} = (1, 0, 0, 0, 0, 0)$: "
                           r"$H_1^2 \tilde T_3^{2,1} H_2^2 \ne \tilde T_3^{2,1}$.")


@claim("twist:transform-blockwise", line=223, origin="screwgen",
       statement=r"(implementation) $Ad_H T = (R\omega,\ \tilde p R\omega + Rv)$, the product of eq. 4.8 (corrected) multiplied out",
       method=r"Generic $R$, $p$, $T$: `twist.twist_transform` (blockwise) equals `twist.adjoint`$(H)\,T$, a "
              "polynomial identity.",
       uses=("eq:4.8",))
def twist_transform_blockwise():
    H, T = sy.generic_homogeneous("r"), pz.twist("t")
    ck.require_equal(twist.twist_transform(H, T), twist.adjoint(H) * T, "blockwise = Ad T")
