"""The dynamics recursions as a careful CasADi user writes them by hand in SX, over the same model as
screwgen's kernels (the same lumped bodies, joint origins, axes and inertias): Featherstone's
recursive Newton–Euler algorithm and composite-rigid-body algorithm in 6×6 spatial algebra (RBDA,
tables 5.1 and 6.2; ``spatial_v2``'s ``ID`` and ``HandC``), and the velocity-product recursion for
a frame's J̇q̇, each passed through ``casadi.cse``. Not AD and not ``ca.jacobian`` of anything.

What the expert does that a naive port would not: a spatial transform is kept as Featherstone's
pair (E, r) and applied blockwise, X v = (E ω, E (v − r × ω)), Xᵀ f = (Eᵀ τ + r × Eᵀ F, Eᵀ F)
(RBDA §2.8's efficient spatial arithmetic), the joint's X_J(q) after the constant X_tree, never a
dense 6×6 product; inertias are carried as (m, h, Ī) by the parallel-axis formulas (RBDA §2.13,
what Pinocchio's ``Inertia::se3Action`` does), not as Xᵀ I X of 6×6 matrices; every constant is a
sparse DM, so CasADi's SX drops its structural zeros; sin and cos of each coordinate once; gravity
the root's acceleration (0, −g), g an input. Twist order (ω, v), as screwgen's; Featherstone's
spatial vectors use the same order.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from screwgen.derivations.multibody import RigidBodyTree

from .op_counts import casadi_arithmetic


def _dm(M) -> ca.DM:
    """A constant matrix with its zeros structural (CasADi then drops them from products)."""
    return ca.sparsify(ca.DM(np.array(M, dtype=float)))


class Xform:
    """Featherstone's spatial transform from a parent's coordinates to a child's, as (E, r): E the
    rotation of coordinates (child axes in parent = Eᵀ), r the child's origin in the parent."""

    def __init__(self, E, r):
        self.E, self.r = E, r

    def twist(self, v):
        """X v = (E ω, E (v − r × ω))."""
        w = v[:3]
        return ca.vertcat(ca.mtimes(self.E, w), ca.mtimes(self.E, v[3:] - ca.cross(self.r, w)))

    def wrench_T(self, f):
        """Xᵀ f = (Eᵀ τ + r × (Eᵀ F), Eᵀ F): a child's wrench in the parent's coordinates."""
        Ft = ca.mtimes(self.E.T, f[3:])
        return ca.vertcat(ca.mtimes(self.E.T, f[:3]) + ca.cross(self.r, Ft), Ft)

    def inertia_T(self, m, h, I):
        """Xᵀ I X for the body inertia (m, h, Ī): the same body's parameters in the parent."""
        Et = self.E.T
        a = ca.mtimes(Et, h)
        r = self.r
        rx = _skew(r)
        ax = _skew(a)
        Ip = ca.mtimes([Et, I, self.E]) - ca.mtimes(rx, ax) - ca.mtimes(ax, rx) - m * ca.mtimes(rx, rx)
        return m, a + m * r, Ip


def _skew(w) -> ca.SX:
    S = ca.SX(3, 3)
    S[0, 1], S[0, 2], S[1, 2] = -w[2], w[1], -w[0]
    S[1, 0], S[2, 0], S[2, 1] = w[2], -w[1], w[0]
    return S


def crm_apply(v, u):
    """(v×) u: the Lie bracket of twists, blockwise."""
    return ca.vertcat(ca.cross(v[:3], u[:3]), ca.cross(v[3:], u[:3]) + ca.cross(v[:3], u[3:]))


def crf_apply(v, f):
    """(v×*) f = (ω × τ + v × F, ω × F)."""
    return ca.vertcat(ca.cross(v[:3], f[:3]) + ca.cross(v[3:], f[3:]), ca.cross(v[:3], f[3:]))


def _rodrigues(axis, c, s):
    W = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return ca.SX.eye(3) + s * ca.SX(_dm(W)) + (1 - c) * ca.SX(_dm(W @ W)), W


class Model:
    """The numbers of a :class:`RigidBodyTree` (floats), in Featherstone's terms."""

    def __init__(self, tree: RigidBodyTree):
        self.tree = tree
        self.N, self.n = tree.N, tree.n
        self.parent = [b.parent for b in tree.bodies]
        self.S = [np.array(b.axis, dtype=float).reshape(6) for b in tree.bodies]
        self.m = [float(b.inertia.mass) for b in tree.bodies]
        self.h = [np.array(b.inertia.first_moment, dtype=float).reshape(3) for b in tree.bodies]
        self.I = [np.array(b.inertia.rotational, dtype=float) for b in tree.bodies]
        self.O = [np.array(b.origin, dtype=float) for b in tree.bodies]
        self.scale = [float(b.scale) for b in tree.bodies]
        self.offset = [float(b.offset) for b in tree.bodies]
        self.coord = [b.coordinate for b in tree.bodies]

    def Xtree(self, i) -> Xform:
        R, p = self.O[i][:3, :3], self.O[i][:3, 3]
        return Xform(_dm(R.T), _dm(p.reshape(3, 1)))

    def joint_pose(self, i, q):
        """(R, p) of exp([X] θ) (Rodrigues and its translation) as SX."""
        w, v = self.S[i][:3], self.S[i][3:]
        th = self.theta(i, q)
        if np.any(w):
            c, s = ca.cos(th), ca.sin(th)
            R, W = _rodrigues(w, c, s)
            p = (ca.mtimes(th * ca.DM.eye(3) + (1 - c) * ca.DM(W) + (th - s) * ca.DM(W @ W), _dm(v.reshape(3, 1)))
                 if np.any(v) else ca.SX(3, 1))
            return R, p
        return ca.SX.eye(3), th * _dm(v.reshape(3, 1))

    def Xjoint(self, i, q) -> Xform:
        R, p = self.joint_pose(i, q)
        return Xform(R.T, p)

    def theta(self, i, q):
        return self.scale[i] * q[self.coord[i]] + self.offset[i]

    def rate(self, i, x):
        return self.scale[i] * x[self.coord[i]]

    def axis(self, i):
        return _dm(self.S[i].reshape(6, 1))

    def momentum(self, i, v):
        """I v = (Ī ω + h × v, m v − h × ω) for the body's (m, h, Ī)."""
        h = _dm(self.h[i].reshape(3, 1))
        return ca.vertcat(ca.mtimes(_dm(self.I[i]), v[:3]) + ca.cross(h, v[3:]), self.m[i] * v[3:] - ca.cross(h, v[:3]))

    def to_coordinates(self, per_body):
        out = [0] * self.n
        for i in range(self.N):
            out[self.coord[i]] = out[self.coord[i]] + self.scale[i] * per_body[i]
        return ca.vertcat(*out)


def rnea(model: Model, q, qd, qdd, g):
    """Featherstone's RNEA (RBDA table 5.1): τ for (q, q̇, q̈) and gravity g in the root frame."""
    v, a, f = [None] * model.N, [None] * model.N, [None] * model.N
    X = [None] * model.N
    a0 = ca.vertcat(0, 0, 0, -g[0], -g[1], -g[2])
    for i in range(model.N):
        S = model.axis(i)
        vJ = S * model.rate(i, qd)
        X[i] = (model.Xtree(i), model.Xjoint(i, q))
        lam = model.parent[i]

        def up(x, i=i):
            return X[i][1].twist(X[i][0].twist(x))

        if lam < 0:
            v[i] = vJ
            a[i] = up(a0) + S * model.rate(i, qdd)
        else:
            v[i] = up(v[lam]) + vJ
            a[i] = up(a[lam]) + S * model.rate(i, qdd) + crm_apply(v[i], vJ)
        f[i] = model.momentum(i, a[i]) + crf_apply(v[i], model.momentum(i, v[i]))
    tau = [None] * model.N
    for i in reversed(range(model.N)):
        tau[i] = ca.dot(model.axis(i), f[i])
        lam = model.parent[i]
        if lam >= 0:
            f[lam] = f[lam] + X[i][0].wrench_T(X[i][1].wrench_T(f[i]))
    return model.to_coordinates(tau)


def crba(model: Model, q):
    """Featherstone's CRBA (RBDA table 6.2): the full symmetric mass matrix, composite inertias as
    (m, h, Ī)."""
    X = [(model.Xtree(i), model.Xjoint(i, q)) for i in range(model.N)]
    comp = [(model.m[i], ca.SX(_dm(model.h[i].reshape(3, 1))), ca.SX(_dm(model.I[i]))) for i in range(model.N)]
    for i in reversed(range(model.N)):
        lam = model.parent[i]
        if lam >= 0:
            m, h, I = X[i][0].inertia_T(*X[i][1].inertia_T(*comp[i]))
            ml, hl, Il = comp[lam]
            comp[lam] = (ml + m, hl + h, Il + I)
    H = [[None] * model.N for _ in range(model.N)]
    for i in range(model.N):
        S = model.axis(i)
        m, h, I = comp[i]
        F = ca.vertcat(ca.mtimes(I, S[:3]) + ca.cross(h, S[3:]), m * S[3:] - ca.cross(h, S[:3]))
        H[i][i] = ca.dot(S, F)
        j = i
        while model.parent[j] >= 0:
            F = X[j][0].wrench_T(X[j][1].wrench_T(F))
            j = model.parent[j]
            H[i][j] = H[j][i] = ca.dot(model.axis(j), F)
    Hm = ca.SX(model.n, model.n)
    for i in range(model.N):
        for j in range(model.N):
            if H[i][j] is not None:
                ci, cj = model.coord[i], model.coord[j]
                Hm[ci, cj] = Hm[ci, cj] + model.scale[i] * model.scale[j] * H[i][j]
    return Hm


def bias_acceleration(model: Model, q, qd, body: int, H_F):
    """(A_s, A_b, a) of a frame F fixed to ``body`` at H_F, at q̈ = 0: the velocity recursion with
    crm(v) S q̇ terms (spatial accelerations in link coordinates), the frame's pose by forward
    kinematics (rotation and translation composed link by link), A_b = X_F a, A_s = Ad_H A_b,
    a = R (v̇ + ω × v)."""
    path = []
    i = body
    while i >= 0:
        path.append(i)
        i = model.parent[i]
    path.reverse()
    v, acc = {}, {}
    R, p = ca.SX.eye(3), ca.SX(3, 1)
    for i in path:
        Xt, Xj = model.Xtree(i), model.Xjoint(i, q)
        S = model.axis(i)
        vJ = S * model.rate(i, qd)
        lam = model.parent[i]
        if lam < 0:
            v[i], acc[i] = vJ, ca.SX(6, 1)
        else:
            v[i] = Xj.twist(Xt.twist(v[lam])) + vJ
            acc[i] = Xj.twist(Xt.twist(acc[lam])) + crm_apply(v[i], vJ)
        O = model.O[i]
        p = p + ca.mtimes(R, _dm(O[:3, 3].reshape(3, 1)))
        R = ca.mtimes(R, _dm(O[:3, :3]))
        Rj, pj = model.joint_pose(i, q)
        p = p + ca.mtimes(R, pj)
        R = ca.mtimes(R, Rj)
    HF = np.array(H_F, dtype=float)
    XF = Xform(_dm(HF[:3, :3].T), _dm(HF[:3, 3].reshape(3, 1)))
    Tb, Ab = XF.twist(v[body]), XF.twist(acc[body])
    p = p + ca.mtimes(R, _dm(HF[:3, 3].reshape(3, 1)))
    R = ca.mtimes(R, _dm(HF[:3, :3]))
    Aw = ca.mtimes(R, Ab[:3])
    As = ca.vertcat(Aw, ca.cross(p, Aw) + ca.mtimes(R, Ab[3:]))
    a = ca.mtimes(R, Ab[3:] + ca.cross(Tb[:3], Tb[3:]))
    return As, Ab, a


def _hat6(w):
    """ad_T = (T×) = [[ω̂, 0], [v̂, ω̂]] for T = (ω, v): the 6×6 of crm_apply."""
    W, V = _skew(w[:3]), _skew(w[3:])
    return ca.vertcat(ca.horzcat(W, ca.SX(3, 3)), ca.horzcat(V, W))


def _dual_hat6(f):
    """ad*(f) with ad*(f) T = ad_Tᵀ f, f = (τ, F): [[τ̂, F̂], [F̂, 0]]."""
    t, F = _skew(f[:3]), _skew(f[3:])
    return ca.vertcat(ca.horzcat(t, F), ca.horzcat(F, ca.SX(3, 3)))


def _inertia6(m, h, I):
    """The 6×6 spatial inertia of (m, h, Ī) for twists (ω, v): [[Ī, ĥ], [ĥᵀ, m 1]]."""
    H = _skew(h)
    return ca.vertcat(ca.horzcat(I, H), ca.horzcat(H.T, m * ca.SX.eye(3)))


def _pose_act(R, p, x):
    """Ad_H x for H = (R, p): (R ω, p × R ω + R v)."""
    w = ca.mtimes(R, x[:3])
    return ca.vertcat(w, ca.cross(p, w) + ca.mtimes(R, x[3:]))


def coriolis(model: Model, q, qd):
    """C(q, q̇) by Pinocchio's ``computeCoriolisMatrix`` algorithm (Echeandia & Wensing's composite
    form, the one with Ṁ − 2C skew, screwgen's convention): in the world frame, each link's pose
    oMᵢ, its twist Vᵢ, its joint's column Sᵢ = Ad_{oMᵢ} Xᵢ and Ṡᵢ = Vᵢ × Sᵢ, its 6×6 inertia Gᵢ
    = (oMᵢ).act(Yᵢ) (parallel-axis form, as ``Inertia::se3Action``) and Bᵢ = ½ (Ġᵢ − ad*(Gᵢ Vᵢ)) with
    Ġᵢ = (Vᵢ×*) Gᵢ − Gᵢ (Vᵢ×); composites G^c, B^c summed over each subtree; then for each joint b
    and each ancestor a ⪯ b: C_ab = S_aᵀ (G^c_b Ṡ_b + B^c_b S_b), C_ba = Ṡ_aᵀ G^c_b S_b + S_aᵀ B^c_bᵀ S_b."""
    N = model.N
    R, p, V, S, Sd, G, B = ([None] * N for _ in range(7))
    for i in range(N):
        lam = model.parent[i]
        O = model.O[i]
        R0, p0 = (ca.SX.eye(3), ca.SX(3, 1)) if lam < 0 else (R[lam], p[lam])
        pi = p0 + ca.mtimes(R0, _dm(O[:3, 3].reshape(3, 1)))
        Ri = ca.mtimes(R0, _dm(O[:3, :3]))
        Rj, pj = model.joint_pose(i, q)
        p[i] = pi + ca.mtimes(Ri, pj)
        R[i] = ca.mtimes(Ri, Rj)
        S[i] = _pose_act(R[i], p[i], model.axis(i) * model.scale[i])
        V[i] = S[i] * qd[model.coord[i]] + (0 if lam < 0 else V[lam])
        Sd[i] = crm_apply(V[i], S[i])
        # the body's (m, h, Ī) in the world: h = m c → R h + m p, Ī by the parallel-axis formulas
        m, h, I = model.m[i], ca.mtimes(R[i], _dm(model.h[i].reshape(3, 1))), ca.mtimes([R[i], _dm(model.I[i]), R[i].T])
        px, hx = _skew(p[i]), _skew(h)
        Iw = I - ca.mtimes(px, hx) - ca.mtimes(hx, px) - m * ca.mtimes(px, px)
        G[i] = _inertia6(m, h + m * p[i], Iw)
        X = _hat6(V[i])
        Gd = -ca.mtimes(X.T, G[i]) - ca.mtimes(G[i], X)
        B[i] = 0.5 * (Gd - _dual_hat6(ca.mtimes(G[i], V[i])))
    for i in reversed(range(N)):
        lam = model.parent[i]
        if lam >= 0:
            G[lam], B[lam] = G[lam] + G[i], B[lam] + B[i]
    C = [[0] * N for _ in range(N)]
    for b in range(N):
        F1 = ca.mtimes(G[b], Sd[b]) + ca.mtimes(B[b], S[b])
        F2 = ca.mtimes(G[b], S[b])
        F4 = ca.mtimes(B[b].T, S[b])
        a = b
        while a >= 0:
            C[a][b] = ca.dot(S[a], F1)
            if a != b:
                C[b][a] = ca.dot(Sd[a], F2) + ca.dot(S[a], F4)
            a = model.parent[a]
    Cm = ca.SX(model.n, model.n)
    for i in range(N):
        for j in range(N):
            if not (isinstance(C[i][j], int) and C[i][j] == 0):
                ci, cj = model.coord[i], model.coord[j]
                Cm[ci, cj] = Cm[ci, cj] + C[i][j]
    return Cm


def _xform6(X: Xform):
    """Featherstone's 6×6 X = [[E, 0], [−E r̂, E]] of a transform (E, r), as SX."""
    E = ca.SX(X.E)
    return ca.vertcat(ca.horzcat(E, ca.SX(3, 3)), ca.horzcat(-ca.mtimes(E, _skew(ca.SX(X.r))), E))


def one_body_per_coordinate(model: Model) -> bool:
    """The articulated-body algorithm needs each coordinate to move one body (no mimic joints)."""
    return sorted(model.coord) == list(range(model.n)) and model.N == model.n


def _symmetric(A):
    """A's upper triangle mirrored: one expression per pair of a symmetric result (SX does not see
    that two differently summed entries are equal)."""
    n = A.shape[0]
    B = ca.SX(n, n)
    for i in range(n):
        for j in range(i, n):
            B[i, j] = A[i, j]
            if j != i:
                B[j, i] = A[i, j]
    return B


def _congruence(X: Xform, A):
    """Xᵀ A X for a symmetric 6×6 A, X = [[E, 0], [−E r̂, E]]: one stage per transform (the joint's,
    then the tree's constant one), its zeros structural, the symmetric half computed."""
    return _symmetric(ca.mtimes([_xform6(X).T, A, _xform6(X)]))


def aba(model: Model, q, qd, tau, g):
    """Featherstone's articulated-body algorithm (RBDA table 7.1): q̈ for (q, q̇, τ) and gravity g,
    in the links' frames. The careful parts: vectors carried blockwise (:class:`Xform`), articulated
    inertias 6×6 SX carried by the joint's transform and then the constant one (not their dense
    product), symmetric halves only, 1/d once per joint; each joint's axis scaled by its multiplier
    so that it acts on q directly."""
    N = model.N
    Xs, v, c, IA, pA = ([None] * N for _ in range(5))
    S = [model.axis(i) * model.scale[i] for i in range(N)]
    for i in range(N):
        Xt, Xj = model.Xtree(i), model.Xjoint(i, q)
        Xs[i] = (Xt, Xj)
        vJ = S[i] * qd[model.coord[i]]
        lam = model.parent[i]
        v[i] = vJ if lam < 0 else Xj.twist(Xt.twist(v[lam])) + vJ
        c[i] = ca.SX(6, 1) if lam < 0 else crm_apply(v[i], vJ)
        IA[i] = _inertia6(model.m[i], _dm(model.h[i].reshape(3, 1)), _dm(model.I[i]))
        pA[i] = crf_apply(v[i], model.momentum(i, v[i]))
    U, dinv, u = [None] * N, [None] * N, [None] * N
    for i in reversed(range(N)):
        U[i] = ca.mtimes(IA[i], S[i])
        dinv[i] = 1 / ca.dot(S[i], U[i])
        u[i] = tau[model.coord[i]] - ca.dot(S[i], pA[i])
        lam = model.parent[i]
        if lam >= 0:
            Ud = U[i] * dinv[i]
            Ia = _symmetric(IA[i] - ca.mtimes(U[i], Ud.T))
            pa = pA[i] + ca.mtimes(Ia, c[i]) + Ud * u[i]
            Xt, Xj = Xs[i]
            IA[lam] = IA[lam] + _congruence(Xt, _congruence(Xj, Ia))
            pA[lam] = pA[lam] + Xt.wrench_T(Xj.wrench_T(pa))
    a0 = ca.vertcat(0, 0, 0, -g[0], -g[1], -g[2])
    qdd, a = [None] * model.n, [None] * N
    for i in range(N):
        lam = model.parent[i]
        Xt, Xj = Xs[i]
        ap = Xj.twist(Xt.twist(a0 if lam < 0 else a[lam])) + c[i]
        qdd[model.coord[i]] = (u[i] - ca.dot(U[i], ap)) * dinv[i]
        a[i] = ap + S[i] * qdd[model.coord[i]]
    return ca.vertcat(*qdd)


def ltdl_solve(M, b):
    """x with M x = b, M symmetric positive definite n×n SX, by Featherstone's LTDL (RBDA §6.5,
    M = Lᵀ D L from the last row up, no square roots), unrolled: what an expert writes for a fixed n
    (``ca.solve`` on SX is a generic symbolic QR)."""
    n = M.shape[0]
    A = [[M[i, j] for j in range(n)] for i in range(n)]
    for k in reversed(range(n)):
        inv = 1 / A[k][k]
        for i in reversed(range(k)):  # descending: A[k][j], j < i, is still unscaled when row i reads it
            a = A[k][i] * inv
            for j in range(i + 1):
                A[i][j] = A[i][j] - a * A[k][j]
            A[k][i] = a
        A[k][k] = inv
    z = [b[i] for i in range(n)]
    for i in reversed(range(n)):  # Lᵀ z = b
        for j in range(i):
            z[j] = z[j] - A[i][j] * z[i]
    z = [z[i] * A[i][i] for i in range(n)]
    for i in range(n):  # L x = z
        for j in range(i):
            z[i] = z[i] - A[i][j] * z[j]
    return ca.vertcat(*z)


def crba_forward(model: Model, q, qd, tau, g):
    """q̈ = M⁻¹ (τ − RNEA(q, q̇, 0, g)): the hand-written CRBA and RNEA and an unrolled LTDL solve."""
    M = crba(model, q)
    return ltdl_solve(M, tau - rnea(model, q, qd, ca.SX.zeros(model.n), g))


def functions(model: Model, names: dict[str, str], frame=None) -> dict[str, ca.Function]:
    """The cse'd SX Functions under screwgen's kernel names (``names``: role → kernel name; roles
    ``inverse_dynamics``, ``mass_matrix``, ``bias_acceleration``), inputs and outputs as screwgen's
    kernels order them; ``frame`` = (body, H_F) for the bias acceleration."""
    n = model.n
    q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("q_dot", n), ca.SX.sym("q_ddot", n)
    g = ca.SX.sym("g", 3)
    out = {}
    if "inverse_dynamics" in names:
        tau = ca.cse(ca.densify(rnea(model, q, qd, qdd, g)))
        out["inverse_dynamics"] = ca.Function(names["inverse_dynamics"], [q, qd, qdd, g], [tau],
                                              ["q", "q_dot", "q_ddot", "g"], ["tau"])
    if "mass_matrix" in names:
        M = ca.cse(ca.densify(crba(model, q)))
        out["mass_matrix"] = ca.Function(names["mass_matrix"], [q], [M], ["q"], ["M"])
    if "coriolis_matrix" in names:
        C = ca.cse(ca.densify(coriolis(model, q, qd)))
        out["coriolis_matrix"] = ca.Function(names["coriolis_matrix"], [q, qd], [C], ["q", "q_dot"], ["C"])
    if "bias_acceleration" in names and frame is not None:
        outs = ca.cse([ca.densify(x) for x in bias_acceleration(model, q, qd, *frame)])
        out["bias_acceleration"] = ca.Function(names["bias_acceleration"], [q, qd], outs, ["q", "q_dot"],
                                               ["A_s", "A_b", "a"])
    return out


def forward_function(model: Model, name: str) -> tuple[ca.Function, str, dict[str, int]]:
    """(the cse'd forward dynamics q̈(q, q̇, τ, g), which way, ops after cse of each way): the
    articulated-body algorithm (one body per coordinate only) and CRBA + RNEA + LTDL, of which an
    expert keeps the one with fewer operations."""
    n = model.n
    q, qd, tau, g = ca.SX.sym("q", n), ca.SX.sym("q_dot", n), ca.SX.sym("tau", n), ca.SX.sym("g", 3)
    ways = {"CRBA + LTDL": crba_forward} | ({"ABA": aba} if one_body_per_coordinate(model) else {})
    fns = {w: ca.Function(name, [q, qd, tau, g], [ca.cse(ca.densify(f(model, q, qd, tau, g)))],
                          ["q", "q_dot", "tau", "g"], ["q_ddot"]) for w, f in ways.items()}
    ops = {w: casadi_arithmetic(fn) for w, fn in fns.items()}
    way = min(ops, key=ops.get)
    return fns[way], way, ops


def bias_function(model: Model, name: str) -> ca.Function:
    """The bias torque C q̇ + τ_g as the hand-written RNEA at q̈ = 0, cse'd."""
    n = model.n
    q, qd, g = ca.SX.sym("q", n), ca.SX.sym("q_dot", n), ca.SX.sym("g", 3)
    tau = ca.cse(ca.densify(rnea(model, q, qd, ca.SX.zeros(n), g)))
    return ca.Function(name, [q, qd, g], [tau], ["q", "q_dot", "g"], ["tau"])


__all__ = ["Model", "Xform", "bias_function", "forward_function", "coriolis", "aba", "crba_forward", "ltdl_solve", "crm_apply", "crf_apply", "rnea", "crba", "bias_acceleration", "functions"]
