r"""Claims of the robot chains (:mod:`screwgen.derivations.chain`): the joint exponential in closed
form, a URDF joint as a product-of-exponentials factor, the Jacobians of a chain and the joint
torques of a wrench. Each proof calls the functions the robot kernels are generated from."""
from __future__ import annotations

import sympy as sp

from .. import chain, cos_sin, se3, twist, wrench
from .. import jacobian_columns as jc
from .. import parameterisations as pz
from . import checker as ck, claim

Matrix = sp.Matrix


_th, _c, _s = sp.symbols("theta c s", real=True)


def _d_dtheta(E: Matrix) -> Matrix:
    """d/dθ of an expression in θ, c = cos θ, s = sin θ (c' = −s, s' = c)."""
    return E.diff(_th) + E.diff(_c) * (-_s) + E.diff(_s) * _c


def _axes():
    """(X, constraints, generators): a revolute/helical axis (ω unit modulo |ω|² − 1, v generic) and a
    prismatic one (ω = 0, v unit modulo |v|² − 1), each with c² + s² − 1."""
    w, v = pz.vector("w"), pz.vector("v")
    circle = _c**2 + _s**2 - 1
    return [(Matrix.vstack(w, v), [circle, w.dot(w) - 1], [_c, _s, *w]),
            (Matrix.vstack(sp.zeros(3, 1), v), [circle, v.dot(v) - 1], [_c, _s, *v])]


@claim("chain:joint-exp",
       r"$e^{[X]\theta} = \begin{pmatrix} I + \sin\theta\,\tilde\omega + (1-\cos\theta)\tilde\omega^2 & "
       r"(\theta I + (1-\cos\theta)\tilde\omega + (\theta-\sin\theta)\tilde\omega^2) v \\ 0 & 1\end{pmatrix}$ "
       r"for a unit screw axis $X = (\omega, v)$, $|\omega| = 1$ (revolute, helical); $e^{[X]\theta} = "
       r"\begin{pmatrix} I & \theta v \\ 0 & 1\end{pmatrix}$ for $\omega = 0$, $|v| = 1$ (prismatic)",
       method=r"`chain.joint_exp` with $c = \cos\theta$, $s = \sin\theta$ as symbols solves $dE/d\theta = \tilde X E$, "
              r"$E(0) = I$ (the ODE of $\exp(\theta\tilde X)$, whose solution is unique), modulo $c^2 + s^2 - 1$ and "
              r"$|\omega|^2 - 1$ ($|v|^2 - 1$ for a prismatic axis); $v$ generic, so any pitch; and the joint's motion "
              r"leaves its axis fixed, $Ad_E X = X$.",
       budget=2.0)
def joint_exp():
    for X, constraints, gens in _axes():
        E = chain.joint_exp(X, _th, _c, _s)
        ck.require_zero_modulo((_d_dtheta(E) - se3.hat(X) * E).expand(), constraints, gens, "dE/dθ − X̃E")
        ck.require_equal(chain.joint_exp(X, sp.Integer(0), sp.Integer(1), sp.Integer(0)), sp.eye(4), "E(0) = I")
        ck.require_zero_modulo((twist.twist_transform(E, X) - X).expand(), constraints, gens, "Ad_E X − X")


def _blocks(name: str = "g") -> Matrix:
    """[[R, p], [0, 1]] with R and p generic symbols (for identities that need no orthogonality)."""
    return se3.from_rp(Matrix(3, 3, lambda i, j: sp.Symbol(f"{name}r{i}{j}", real=True)), pz.vector(name + "p"))


@claim("chain:joint-poe",
       r"a URDF joint moves its child by $H_{child} = H_{parent}\, O\, e^{[X]\theta}$ (origin $O$, axis $X$ in the "
       r"joint frame); this is $e^{[S]\theta} H_{parent} O$ with the screw axis $S = Ad_{H_{parent} O} X = "
       r"Ad_{H_{child}} X$, the product-of-exponentials factor of the joint",
       method=r"With $G = H_{parent} O$: `chain.space_axis`$(G, X)$ is $Ad_G X$ (generic blocks), and "
              r"$G \tilde X G^{-1} = \tilde S$ (adjoint:conjugation); so $Y = G e^{[X]\theta} G^{-1}$ solves "
              r"$dY/d\theta = G \tilde X e^{[X]\theta} G^{-1} = \tilde S Y$, $Y(0) = I$, the ODE whose unique solution is "
              r"$e^{[S]\theta}$ (chain:joint-exp, which also gives $Ad_{e^{[X]\theta}} X = X$, hence "
              r"$Ad_{H_{child}} X = Ad_G X$); `chain.compose_tree` composes $H_{parent} O e^{[X]\theta}$ (generic matrices).",
       uses=("chain:joint-exp", "adjoint:conjugation"), budget=2.0)
def joint_poe():
    G, X = _blocks(), pz.twist("x")
    ck.require_equal(chain.space_axis(G, X), twist.adjoint(G) * X, "space_axis is Ad_G X")
    O, Hp = (Matrix(4, 4, lambda i, j, n=n: sp.Symbol(f"{n}{i}{j}", real=True)) for n in "ob")
    Xr = Matrix.vstack(pz.vector("w"), sp.zeros(3, 1))
    ck.require_equal(chain.compose_tree([-1, 0], [Hp, chain.local_transform(O, Xr, _th, _c, _s)])[1],
                     Hp * O * chain.joint_exp(Xr, _th, _c, _s), "H_child = H_parent O e^{[X]θ}")


@claim("chain:jacobian-space",
       r"for $H = e^{[S_1]q_1} e^{[S_2]q_2} e^{[S_3]q_3} M$: $\frac{\partial H}{\partial q_i} H^{-1} = "
       r"(Ad_{e^{[S_1]q_1}\cdots e^{[S_{i-1}]q_{i-1}}} S_i)^\sim$, the $i$-th column of $J_s$, so "
       r"$\dot H H^{-1} = (J_s \dot q)^\sim$",
       method=r"In the free algebra of $E_i = e^{[S_i]q_i}$, $M$, $\tilde S_i$ (noncommutative symbols): the product "
              r"rule with $\partial E_i/\partial q_i = \tilde S_i E_i$ (chain:joint-exp) gives $\partial H/\partial q_i\, "
              r"H^{-1} = P_i \tilde S_i P_i^{-1}$ with $P_i = E_1 \cdots E_{i-1}$ exactly; $P \tilde S P^{-1} = "
              r"(Ad_P S)^\sim$ (adjoint:conjugation) $=$ (`chain.space_axis`$(P, S))^\sim$ (chain:joint-poe), which "
              r"`chain.jacobian_space` places in column $i$ (a mimic's coordinate: $\sum a S$, generic symbols).",
       uses=("chain:joint-exp", "chain:joint-poe", "adjoint:conjugation"), budget=2.0)
def jacobian_space():
    E = sp.symbols("E1 E2 E3", commutative=False)
    S = sp.symbols("S1 S2 S3", commutative=False)
    M = sp.Symbol("M", commutative=False)
    H_inv = M**-1 * E[2]**-1 * E[1]**-1 * E[0]**-1
    for i in range(3):
        dH = sp.Mul(*[S[k] * E[k] if k == i else E[k] for k in range(3)], M)
        P = sp.Mul(*E[:i])
        P_inv = sp.Mul(*[e**-1 for e in reversed(E[:i])])
        ck.require_zero(sp.expand(dH * H_inv - P * S[i] * P_inv), f"∂H/∂q_{i + 1} H⁻¹ − P S̃ P⁻¹")
    a = sp.Symbol("a", real=True)
    Sa, Sb = pz.twist("sa"), pz.twist("sb")
    J = chain.jacobian_space(2, [(1, 1, Sa), (1, a, Sb), (0, 1, Sb)])
    ck.require_equal(J, Matrix.hstack(Sb, Sa + a * Sb), "columns per coordinate")


@claim("chain:jacobian-body",
       r"$J_b = Ad_{H^{-1}} J_s$ gives $H^{-1}\dot H = (J_b \dot q)^\sim$, and $J_s = Ad_H J_b$",
       method=r"`chain.jacobian_body`$(H, J)$ is $Ad_{H^{-1}} J$ column by column (generic blocks), and the kernels' "
              r"column `chain.body_axis`$(H, G, X) = Ad_{H^{-1}}$ `chain.space_axis`$(G, X)$ for $H$ with a quaternion "
              r"rotation, $G$ generic blocks, $X$ generic (rational identities); $H^{-1} (\dot H H^{-1}) H = H^{-1}\dot H$ "
              r"and $H^{-1} \tilde T H = (Ad_{H^{-1}} T)^\sim$ (adjoint:conjugation) give $H^{-1}\dot H = (J_b \dot q)^\sim$; "
              r"$Ad_H Ad_{H^{-1}} = I$ (chain:adjoint-inverse), so $Ad_H J_b = J_s$.",
       uses=("adjoint:conjugation", "se3:inverse", "chain:joint-poe", "chain:adjoint-inverse"), budget=2.0)
def jacobian_body():
    G = _blocks()
    J = Matrix(6, 2, lambda i, j: sp.Symbol(f"j{i}{j}", real=True))
    ck.require_equal(chain.jacobian_body(G, J), twist.adjoint(se3.inverse(G)) * J, "J_b = Ad_{H⁻¹} J_s")
    H, X = pz.homogeneous("h"), pz.twist("x")
    ck.require_equal(ck.canon(chain.body_axis(H, G, X)),
                     ck.prod(twist.adjoint(se3.inverse(H)), chain.space_axis(G, X)), "body_axis")


@claim("chain:adjoint-inverse", r"(lemma) $Ad_{H^{-1}} = Ad_H^{-1}$",
       method=r"$H$ with a quaternion rotation: `twist.adjoint`$(H)$ `twist.adjoint`(`se3.inverse`$(H)) = I$, a rational "
       "identity.", uses=("se3:inverse",), budget=2.0)
def adjoint_inverse():
    H = pz.homogeneous("h")
    ck.require_equal(ck.prod(twist.adjoint(H), twist.adjoint(se3.inverse(H))), sp.eye(6), "Ad_H Ad_{H⁻¹} = I")


@claim("chain:torques",
       r"the joint torques that exert the wrench $W_b$ at the frame are $\tau = J_b^\top W_b^\top = J_s^\top W_s^\top$: "
       r"$\tau \cdot \dot q = W_b T_b$ for every $\dot q$ (power invariance, Prop. 6)",
       method=r"Generic $J_b$ ($6\times 2$), $\dot q$, $W_b$: `chain.torques`$(J_b, W_b)\cdot\dot q$ = `wrench.power`"
              r"$(W_b, J_b \dot q)$, a polynomial identity. In the space frame $W_s = Ad_{H^{-1}}^\top W_b$ "
              r"(`wrench.wrench_transform`$(H^{-1}, W_b)$, eq. 4.10, generic blocks) and $J_s = Ad_H J_b$, so "
              r"$J_s^\top W_s = J_b^\top (Ad_{H^{-1}} Ad_H)^\top W_b = J_b^\top W_b$ (generic $A$, $C$: `chain.torques`"
              r"$(A J_b, C W_b) = J_b^\top (A^\top C) W_b$; $Ad_{H^{-1}} = Ad_H^{-1}$ by chain:adjoint-inverse).",
       uses=("power:invariance", "eq:4.10", "chain:jacobian-body", "chain:adjoint-inverse"), budget=2.0)
def torques():
    J_b = Matrix(6, 2, lambda i, j: sp.Symbol(f"j{i}{j}", real=True))
    qd, W_b = pz.vector("qd", 2), pz.vector("w", 6)
    tau = chain.torques(J_b, W_b)
    ck.require_equal(tau.dot(qd), wrench.power(W_b, J_b * qd), "τ·q̇ = W_b T_b")
    G = _blocks()
    ck.require_equal(wrench.wrench_transform(se3.inverse(G), W_b), twist.adjoint(se3.inverse(G)).T * W_b,
                     "W_s = Ad_{H⁻¹}ᵀ W_b")
    A, C = (Matrix(6, 6, lambda i, j, n=n: sp.Symbol(f"{n}{i}{j}", real=True)) for n in "ac")
    ck.require_equal(chain.torques(A * J_b, C * W_b), J_b.T * (A.T * C) * W_b, "J_sᵀ W_s")


@claim("chain:cos-sin",
       r"for $a \in \{1, -1\}$, $\cos(a q + b) = \cos b \cos q - a \sin b \sin q$ and "
       r"$\sin(a q + b) = a \cos b \sin q + \sin b \cos q$: a kernel of a revolute coordinate $q$ is the "
       r"same kernel of $(\cos q, \sin q)$ (the robot kernels' `_cs` variants)",
       method=r"`cos_sin.angle_sum` at $c = \cos q$, $s = \sin q$ minus `sympy.expand_trig` of $\cos(a q + b)$ "
              r"and $\sin(a q + b)$ ($q$, $b$ symbols) is 0 for $a = 1$ and $a = -1$.")
def cos_sin_inputs():
    q, b = sp.symbols("q b", real=True)
    for a in (1, -1):
        for f in (sp.cos, sp.sin):
            ck.require_equal(sp.expand_trig(cos_sin.angle_sum(f, a, b, sp.cos(q), sp.sin(q))),
                             sp.expand_trig(f(a * q + b)), f"{f.__name__}({a} q + b)")


@claim("chain:tip-column",
       r"for a frame of pose $H = H_j G$, $H_j$ the pose of a joint's frame and $G$ the frame's pose in the joint's "
       r"child link: the joint's column of $J_b$ is $Ad_{H^{-1}} Ad_{H_j} X = Ad_{G^{-1}} X = (R_G^\top \omega, "
       r"R_G^\top (v + \omega \times p_G))$; and the frame's pose in the joint's parent link is $O\, e^{[X]\theta} G$",
       method=r"$G$ with a quaternion rotation, $X$ generic: `jacobian_columns.tip_column`$(G, X)$ equals "
              r"$Ad_{G^{-1}} X$ (`twist.adjoint`, `se3.inverse`), a rational identity. $H_j$ with a quaternion "
              r"rotation, $G$ generic blocks: $Ad_{H_j G} = Ad_{H_j} Ad_G$, so with $Ad_{H^{-1}} = Ad_H^{-1}$ "
              r"(chain:adjoint-inverse) $Ad_{H^{-1}} Ad_{H_j} = Ad_G^{-1} = Ad_{G^{-1}}$: the root side's column "
              r"(chain:jacobian-body). The pose in the parent link: $H = H_p O E G$ (eq. 4.5) and associativity "
              r"(se3:associativity).",
       uses=("chain:jacobian-body", "chain:adjoint-inverse", "se3:inverse", "eq:4.5", "se3:associativity"),
       budget=2.0)
def tip_column():
    G, X = pz.homogeneous("g"), pz.twist("x")
    ck.require_equal(ck.canon(jc.tip_column(G, X)), ck.prod(twist.adjoint(se3.inverse(G)), X), "tip_column = Ad_{G⁻¹} X")
    Hj, Gb = pz.homogeneous("h"), _blocks()
    ck.require_equal(ck.canon(twist.adjoint(ck.prod(Hj, Gb))), ck.prod(twist.adjoint(Hj), twist.adjoint(Gb)),
                     "Ad_{H_j G} = Ad_{H_j} Ad_G")


@claim("chain:lever",
       r"a joint's space axis $(z, p_j \times z + R_j v)$, $z = R_j \omega$, is unchanged when its origin $p_j = p_a + "
       r"R_a t$ is replaced by its anchor's $p_a$, for an offset $t$ along the axis ($t \times R_O \omega = 0$, "
       r"$R_j = R_a R_O$): the anchor's origin is a point of the axis",
       method=r"Generic $R_a$, $R_O$ ($3\times 3$), $p_a$, $X$ and $\lambda$, $t = \lambda R_O \omega$: "
              r"`jacobian_columns.space_column`$(R_a R_O, p_a + R_a t, X)$ = `space_column`$(R_a R_O, p_a, X)$, a "
              r"polynomial identity ($R_a t = \lambda z$ and $z \times z = 0$); `jacobian_columns.on_axis` is "
              r"$t \times R_O \omega = 0$, decided exactly, and holds for $t = \lambda R_O \omega$.",
       uses=("chain:joint-poe",))
def lever():
    Ra, Ro = (Matrix(3, 3, lambda i, j, n=n: sp.Symbol(f"{n}{i}{j}", real=True)) for n in ("a", "o"))
    pa, X, lam = pz.vector("pa"), pz.twist("x"), sp.Symbol("lambda", real=True)
    t = lam * (Ro * X[:3, 0])
    Rj = Ra * Ro
    ck.require_equal(jc.space_column(Rj, pa + Ra * t, X), jc.space_column(Rj, pa, X), "p_j × z = p_a × z")
    offset = se3.from_rp(Ro, t)
    ck.require(jc.on_axis(offset, X), "on_axis holds for an offset along the axis")
