r"""Claims of the inertia of rigid bodies (:mod:`screwgen.derivations.inertia`) and of gravity on a
tree of links (:mod:`screwgen.derivations.gravity`): URDF's inertial frame, the union of two bodies,
the weight of a link as a wrench, the torques that hold a tree still as the gradient of its
potential energy, the barycentric recursion the kernels evaluate, and the payload.

Instances. A body is a few point masses at generic points (the chapter's "volume of point masses",
line 9): every identity here is linear in the mass distribution, so it holds for every body once it
holds for generic point masses. Rotations of the gravity claims are polynomial: a unit quaternion's
matrix (modulo |q|² − 1), and a revolute joint turns about z of its frame by c = cos θ, s = sin θ as
symbols (modulo c² + s² − 1), passed to :func:`.chain.joint_exp`, with d/dθ = −s ∂/∂c + c ∂/∂s. A
z axis is no loss: the joint origins are generic rigid transforms, so the axis in the parent's frame
is any line. Each identity is decided in the polynomial ring over QQ: the difference's remainder
modulo the constraints (a Gröbner basis as it stands: each constraint is monic in its own variables,
their leading monomials coprime) is 0; rational ones (a centre of mass divides by the mass) in the
field of rational functions. Never on numbers.
"""
from __future__ import annotations

import sympy as sp
from sympy.polys.domains import QQ
from sympy.polys.orderings import grevlex
from sympy.polys.rings import ring

from .. import chain, gravity, inertia, se3, wrench
from .. import parameterisations as pz
from . import checker as ck, claim

Matrix = sp.Matrix
_Z = Matrix([0, 0, 1, 0, 0, 0])


def _symbols_of(entries, constraints=()) -> list[sp.Symbol]:
    syms = set()
    for e in [*entries, *constraints]:
        syms |= sp.sympify(e).free_symbols
    return sorted(syms, key=lambda s: s.name)


def _zero_modulo(x, constraints, what: str) -> None:
    """Decide that every entry of ``x`` vanishes where the ``constraints`` vanish: its remainder in
    QQ[symbols] (grevlex) modulo them is 0 (so the entry is in the ideal they generate). A division
    by a polynomial b (a centre of mass divides by the mass) becomes a new symbol w with the
    constraint w b − 1 (Rabinowitsch's trick: the identity is claimed where b ≠ 0). The entries are
    built by ring arithmetic from the expressions as they stand (no SymPy expand)."""
    entries = list(x) if isinstance(x, sp.MatrixBase) else [sp.sympify(x)]
    constraints = list(constraints)
    inverses: dict = {}
    for e in entries:
        for a in sp.preorder_traversal(e):
            if a.is_Pow and a.exp.is_Integer and a.exp < 0 and not a.base.is_Number and a.base not in inverses:
                w = sp.Symbol(f"w{len(inverses)}", real=True)
                inverses[a.base] = w
                constraints.append(w * a.base - 1)
    if inverses:
        entries = [e.replace(lambda a: a.is_Pow and a.exp.is_Integer and a.exp < 0 and a.base in inverses,
                             lambda a: inverses[a.base] ** (-a.exp)) for e in entries]
    syms = _symbols_of(entries, constraints)
    if not syms:
        ck.require_zero(Matrix(entries), what)
        return
    R = ring(syms, QQ, grevlex)[0]
    G = [R.from_expr(c) for c in constraints]
    for i, e in enumerate(entries):
        r = R.from_expr(e).rem(G) if G else R.from_expr(e)
        if r != R.zero:
            raise ck.Refuted(f"{what}[{i}]: remainder modulo {constraints} is {r.as_expr()}, not 0")
    ck.require(True, what)  # counted: every entry decided


def _field_zero(x, what: str) -> None:
    """Decide that every entry of ``x`` (rational in its symbols) is 0 in QQ(symbols), each entry one
    cancelled fraction; otherwise :func:`checker.require_zero` refutes with a witness."""
    entries = list(x) if isinstance(x, sp.MatrixBase) else [sp.sympify(x)]
    syms = _symbols_of(entries)
    if not syms:
        ck.require_zero(Matrix(entries), what)
        return
    K = QQ.frac_field(*syms)
    for i, e in enumerate(entries):
        if K.from_sympy(e) != K.zero:
            ck.require_zero(e, f"{what}[{i}]")
    ck.require(True, what)  # counted: every entry decided


def _equal(a, b, what: str) -> None:
    _field_zero(Matrix(a) - Matrix(b), what)


def _unit_rotation(name: str):
    """(R, |q|² − 1): the rotation of a unit quaternion q, polynomial in q."""
    a, b, c, d = pz.quaternion(name)
    R = Matrix([[a**2 + b**2 - c**2 - d**2, 2 * (b * c - a * d), 2 * (b * d + a * c)],
                [2 * (b * c + a * d), a**2 - b**2 + c**2 - d**2, 2 * (c * d - a * b)],
                [2 * (b * d - a * c), 2 * (c * d + a * b), a**2 - b**2 - c**2 + d**2]])
    return R, a**2 + b**2 + c**2 + d**2 - 1


def _rigid(name: str):
    """(H, constraint): a generic rigid transform, rotation of a unit quaternion, generic translation."""
    R, con = _unit_rotation(name + "q")
    return se3.from_rp(R, pz.vector(name + "p")), con


def _placement(name: str):
    """(O, constraints): a joint origin R_z(φ) R_x(ψ) and a generic translation, cos and sin of each
    angle symbols. With the joint's angle (or, for a prismatic leaf, its generic direction and body)
    it is every placement: a third turn R_z(χ) before a revolute joint is one of its angle."""
    c1, s1, c2, s2 = sp.symbols(f"{name}c1 {name}s1 {name}c2 {name}s2", real=True)
    Rz = Matrix([[c1, -s1, 0], [s1, c1, 0], [0, 0, 1]])
    Rx = Matrix([[1, 0, 0], [0, c2, -s2], [0, s2, c2]])
    return se3.from_rp(chain.product(Rz, Rx), pz.vector(name + "p")), [c1**2 + s1**2 - 1, c2**2 + s2**2 - 1]


def _revolute(name: str):
    """(X, E, constraint, (c, s)): a revolute joint about z, its motion at cos θ = c, sin θ = s."""
    c, s = sp.symbols(f"{name}c {name}s", real=True)
    return _Z, chain.joint_exp(_Z, sp.Symbol(f"{name}th", real=True), c, s), c**2 + s**2 - 1, (c, s)


def _prismatic(name: str):
    """(X, E, None, θ): a prismatic joint along a generic v (its motion θ v; no unit length needed)."""
    v, th = pz.vector(name + "v"), sp.Symbol(name + "th", real=True)
    X = Matrix.vstack(sp.zeros(3, 1), v)
    return X, chain.joint_exp(X, th), None, th


def _body(name: str) -> inertia.Inertial:
    """A body of mass m and centre of mass c (generic symbols; gravity needs no more)."""
    return inertia.Inertial(sp.Symbol(name + "m", real=True), pz.vector(name + "c"), sp.zeros(3, 3))


def _tree(parents, joints, origin_names):
    """A tree of the given joints: joint 0's origin a translation (a rotation there is one of g), the
    others generic rigid transforms; generic bodies. Returns (tree, motions, constraints)."""
    n = len(parents)
    origins, constraints = [se3.from_rp(sp.eye(3), pz.vector(origin_names[0]))], []
    for name in origin_names[1:]:
        H, con = _placement(name)
        origins.append(H)
        constraints += con
    constraints += [j[2] for j in joints if j[2] is not None]
    tree = inertia.Moving(tuple(parents), tuple(origins), tuple(j[0] for j in joints),
                          tuple(_body(f"k{name}") for name in origin_names), inertia.zero(),
                          tuple((k, sp.eye(4)) for k in range(-1, n)))
    return tree, [j[1] for j in joints], constraints


def _poses_axes(tree: inertia.Moving, motions):
    """Link poses by the chain rule (eq. 4.5) and the joints' space axes (eq. 4.8)."""
    poses = chain.compose_tree(list(tree.parents), [tree.origins[k] * motions[k] for k in range(tree.n)])
    axes = [chain.space_axis((poses[p] if p >= 0 else sp.eye(4)) * tree.origins[k], tree.axes[k])
            for k, p in enumerate(tree.parents)]
    return poses, axes


def _sum_form(tree: inertia.Moving, motions, g):
    """The textbook forms over links: centre-of-mass points, their Jacobians (columns from the space
    axes of the joints that move them), −Σ J_{x_i}ᵀ m_i g and U = −Σ m_i g·x_i."""
    n = tree.n
    poses, axes = _poses_axes(tree, motions)
    points, Js, masses = [], [], []
    for i in range(n):
        support, k = [], i
        while k >= 0:
            support.append((k, sp.Integer(1), axes[k]))
            k = tree.parents[k]
        x = se3.act(poses[i], tree.bodies[i].com)
        points.append(x)
        masses.append(tree.bodies[i].mass)
        Js.append(gravity.point_jacobian(n, support, x))
    return (gravity.gravity_torque_sum(Js, masses, g), gravity.potential_energy_sum(masses, points, g),
            sum((m * x for m, x in zip(masses, points)), sp.zeros(3, 1)))


# ------------------------------------------------------------------------------------------------
# inertia
# ------------------------------------------------------------------------------------------------

def _points(name: str, k: int, total=None):
    """k point masses at generic points; the last mass is ``total`` minus the others (total a symbol
    M by default), so a centre of mass divides by one symbol, not a sum."""
    M = sp.Symbol(f"{name}M", positive=True) if total is None else total
    m = [sp.Symbol(f"{name}m{i}", positive=True) for i in range(k - 1)]
    return m + [M - sum(m, sp.Integer(0))], [pz.vector(f"{name}x{i}_") for i in range(k)]


def _moments(body: inertia.Inertial):
    """(m, h, J): mass, first moment and second moment Σ m x xᵀ about the frame's origin (additive over
    a union): J = Σ_c + m c cᵀ, Σ_c = ½ tr(I) E − I (inertia:physical)."""
    return body.mass, body.first_moment, inertia.second_moment(body.inertia) + body.mass * body.com * body.com.T


def _stack(body: inertia.Inertial) -> Matrix:
    return Matrix.vstack(Matrix([body.mass]), body.com, body.inertia.reshape(9, 1))


@claim("inertia:urdf-frame",
       r"a URDF inertial $\langle origin\ xyz\ rpy\rangle$ with tensor $I$ puts the centre of mass at $xyz$ "
       r"(not rotated) and the rotational inertia about it, in the link's axes, at $R I R^\top$, $R$ the rpy rotation",
       method=r"Three pairs of point masses $m_k$ at $\pm r_k$ in the inertial frame's axes (about their centre of "
              r"mass, as URDF's inertial frame is) sit at $x = xyz \pm R r_k$ in the link frame, $R$ a unit-quaternion "
              r"rotation. The three moments of the $x$ (`inertia.of_points`, the definition) equal "
              r"`inertia.from_urdf`$(m, xyz, R, I)$, $I$ the moments of the $\pm r_k$, modulo $|q|^2 - 1$.",
       budget=2.0)
def urdf_frame():
    m, r = _points("u", 3, sp.Symbol("uM", positive=True) / 2)
    (R, con), xyz = _unit_rotation("uq"), pz.vector("uo")
    pairs_m, pairs_r = m + m, r + [-x for x in r]
    I = inertia.of_points(pairs_m, pairs_r)
    _zero_modulo(I.com, [], "the ±r_k are about their centre of mass")
    body = inertia.of_points(pairs_m, [xyz + R * x for x in pairs_r])
    _zero_modulo(_stack(inertia.from_urdf(I.mass, xyz, R, I.inertia)) - _stack(body), [con], "from_urdf = the moments")


@claim("inertia:lump",
       r"two bodies fixed to each other, given in different frames, are one body: moved into one frame "
       r"($m$, $R c + p$, $R I R^\top$) and lumped (mass $m_a + m_b$, the mass-weighted centre, "
       r"$\sum_k I_k - m_k(\tilde c_k - \tilde c)^2$ by the parallel-axis theorem), it has the three moments of "
       r"their union",
       method=r"`inertia.transform`$(H$, `inertia.of_points`$(P))$ is `inertia.of_points`$(H P)$ for two generic point "
              r"masses $P$ and $H$ with a unit-quaternion rotation (modulo $|q|^2 - 1$). For generic bodies $a$, $b$ "
              r"(mass, centre, symmetric tensor) in one frame, `inertia.lump`$(a, b)$ has the union's mass, first "
              r"moment and second moment about the origin (each the sum of the two: they are sums over the points), "
              r"read back through $c = h/m$, $I = \mathrm{tr}(\Sigma) E - \Sigma$, $\Sigma = J - m c c^\top$ "
              r"(inertia:physical); polynomial identities with $1/m$ as a symbol $w$, $w m = 1$.",
       uses=("inertia:physical",), budget=2.0)
def lump():
    mb, xb = _points("lb", 2)
    H, con = _rigid("lh")
    moved = inertia.transform(H, inertia.of_points(mb, xb))
    _zero_modulo(_stack(moved) - _stack(inertia.of_points(mb, [se3.act(H, x) for x in xb])), [con],
                 "transform = the moments of the moved points")
    M, ma = sp.Symbol("lM", positive=True), sp.Symbol("lma", positive=True)
    sym = (lambda n: Matrix(3, 3, lambda i, j: sp.Symbol(f"{n}{min(i, j)}{max(i, j)}", real=True)))
    a = inertia.Inertial(ma, pz.vector("lca"), sym("lIa"))
    b = inertia.Inertial(M - ma, pz.vector("lcb"), sym("lIb"))
    got = inertia.lump(a, b)
    (m1, h1, J1), (m2, h2, J2) = _moments(a), _moments(b)
    m, h, J = m1 + m2, h1 + h2, J1 + J2
    c = h / m
    S = J - m * c * c.T
    _zero_modulo(_stack(got) - _stack(inertia.Inertial(m, c, S.trace() * sp.eye(3) - S)), [],
                 "lump = the union's moments")


@claim("inertia:physical",
       r"point masses $m_k \ge 0$ have $\Sigma = \tfrac12 \mathrm{tr}(I) E - I = \sum_k m_k (x_k - c)(x_k - c)^\top "
       r"\succeq 0$ (the triangle inequality of the principal moments) and $I = \mathrm{tr}(\Sigma) E - \Sigma "
       r"\succeq 0$; the spatial inertia $G$ gives the kinetic energy $\tfrac12 T^\top G T = \sum_k \tfrac12 m_k "
       r"|v + \omega \times x_k|^2$",
       method=r"For three generic point masses: `inertia.second_moment` of their $I$ is "
              r"$\sum m_k d_k d_k^\top$ ($d_k = x_k - c$), a sum of $m_k \ge 0$ times positive semidefinite matrices; "
              r"$I = \mathrm{tr}(\Sigma) E - \Sigma$; and $T^\top$ `inertia.spatial_inertia` $T = \sum m_k |v + "
              r"\omega \times x_k|^2$: polynomial identities with $1/m$ as a symbol $w$, $w m = 1$.", budget=2.0)
def physical():
    m, x = _points("p", 3)
    body = inertia.of_points(m, x)
    S = inertia.second_moment(body.inertia)
    ref = sum((mk * (xk - body.com) * (xk - body.com).T for mk, xk in zip(m, x)), sp.zeros(3, 3))
    _zero_modulo(S - ref, [], "Σ = Σ m d dᵀ")
    _zero_modulo(body.inertia - (S.trace() * sp.eye(3) - S), [], "I = tr(Σ) E − Σ")
    T = pz.twist("pt")
    w, v = T[:3, 0], T[3:, 0]
    ke = sum((mk * (v + w.cross(xk)).dot(v + w.cross(xk)) for mk, xk in zip(m, x)), sp.Integer(0))
    _zero_modulo(Matrix([(T.T * inertia.spatial_inertia(body) * T)[0, 0] - ke]), [], "Tᵀ G T = Σ m |ẋ|²")


# ------------------------------------------------------------------------------------------------
# gravity
# ------------------------------------------------------------------------------------------------

@claim("gravity:torque-sum",
       r"the weight of link $i$, a pure force $m_i g$ through its centre of mass $x_i$, is the wrench "
       r"$W_i = (x_i \times m_i g,\ m_i g)$ (Thm 2, Prop. 6); by $\tau = J^\top W$ the torques that hold the links "
       r"still are $\tau_{g,j} = -\sum_i W_i S_j$ over the links $i$ joint $j$ moves, which is "
       r"$\tau_g = -\sum_i J_{x_i}^\top m_i g$ with $J_{x_i}$ the Jacobian of the point $x_i$",
       method=r"Generic $m$, $x$, $g$ and screw axis $S = (\omega, v)$: `wrench.power`(`gravity.weight`$(m, x, g)$, $S$) "
              r"$= m\, g \cdot (\omega \times x + v)$, the entry of `gravity.point_jacobian` times $m g$; and "
              r"`gravity.gravity_torque_sum` is $-\sum J^\top m g$ for generic $J$ (polynomial identities). "
              r"The power of a wrench on a twist is frame independent (power:invariance), so the root frame serves.",
       uses=("power:invariance",), budget=1.0)
def torque_sum():
    m, x, g, S = sp.Symbol("m", real=True), pz.vector("x"), pz.vector("g"), pz.twist("s")
    J = gravity.point_jacobian(1, [(0, sp.Integer(1), S)], x)
    ck.require_equal(Matrix([wrench.power(gravity.weight(m, x, g), S)]), J.T * (m * g), "W S = J_xᵀ m g")
    Ja, Jb = (Matrix(3, 2, lambda i, j, n=n: sp.Symbol(f"{n}{i}{j}", real=True)) for n in "ab")
    ma, mb = sp.symbols("ma mb", real=True)
    ck.require_equal(gravity.gravity_torque_sum([Ja, Jb], [ma, mb], g), -(Ja.T * ma * g + Jb.T * mb * g),
                     "gravity_torque_sum")


@claim("gravity:barycentric-step",
       r"for a pure force along $g$, the wrench change of frame (eq. 4.10) carries the weight of a subtree of mass "
       r"$M$ and first moment $h$ from its frame to its parent's, $H = [[R, p], [0, 1]]$ its pose there: "
       r"$Ad_{H^{-1}}^\top (h \times R^\top g,\ M R^\top g) = ((R h + M p) \times g,\ M g)$; and the weights of "
       r"bodies add up to one: $\sum_i (x_i \times m_i g, m_i g) = (h \times g, M g)$",
       method=r"$R$ a quaternion rotation, generic $p$, $h$, $M$, $g$: `wrench.wrench_transform`"
              r"(`se3.inverse`$(H)$, `gravity.weight_wrench`$(h, M, R^\top g)$) equals `gravity.weight_wrench`"
              r"$(R h + M p, M, g)$ (`chain.product`, as the recursion carries $h$), and $\sum$ `gravity.weight`"
              r"$(m_i, x_i, g)$ = `gravity.weight_wrench`$(\sum m_i x_i, \sum m_i, g)$ (wrench:sum): rational "
              r"identities.", uses=("eq:4.10", "wrench:sum"), budget=1.0)
def barycentric_step():
    (H, con), h, M, g = _rigid("bh"), pz.vector("h"), sp.Symbol("M", real=True), pz.vector("g")
    R, p = se3.rotation(H), se3.translation(H)
    W_child = gravity.weight_wrench(h, M, R.T * g)
    _zero_modulo(wrench.wrench_transform(se3.inverse(H), W_child)
                 - gravity.weight_wrench(chain.product(R, h) + M * p, M, g), [con], "Ad_{H⁻¹}ᵀ W = W(Rh + Mp)")
    m, x = _points("bw", 2)
    ck.require_equal(gravity.weight(m[0], x[0], g) + gravity.weight(m[1], x[1], g),
                     gravity.weight_wrench(m[0] * x[0] + m[1] * x[1], m[0] + m[1], g), "Σ weights = one weight")


def _generic_tree():
    """Root → 1 → {2, 3}: a revolute joint carrying a prismatic and a revolute one."""
    return _tree([-1, 0, 0], [_revolute("a"), _prismatic("b"), _revolute("c")], ["oa", "ob", "oc"])


@claim("gravity:barycentric",
       r"the barycentric recursion (each subtree's mass $M_k$ and first moment $h_k$ carried up joint by joint, "
       r"$g$ rotated down, $\tau_k = -(h_k \times g_k,\ M_k g_k)\, X_k$ in the frame before or after joint $k$'s "
       r"motion) gives $\tau_g = -\sum_i J_{x_i}^\top m_i g$, and $-g \cdot h$ gives $U = -\sum_i m_i g \cdot x_i$",
       method=r"A tree $\mathrm{root} \to 1 \to \{2, 3\}$ (revolute; prismatic along a generic $v$ and revolute), "
              r"generic origins, motions and bodies as in the module's note: `gravity.Barycentric`'s torques, in the "
              r"frames before, after and the cheaper per joint, its potential energy and its first moment equal "
              r"the sums over links of the chain's poses (`chain.compose_tree`), space axes (`chain.space_axis`) and "
              r"`gravity.point_jacobian`, modulo the constraints of the rotations.",
       uses=("gravity:barycentric-step", "gravity:torque-sum", "chain:joint-poe", "chain:jacobian-space"),
       budget=2.0)
def barycentric():
    tree, E, cons = _generic_tree()
    g = pz.vector("g")
    tau, U, h = _sum_form(tree, E, g)
    bary = gravity.Barycentric(tree, E)
    for frames in ("post", "pre", "cheapest"):
        _zero_modulo(Matrix(bary.torques(g, frames)) - tau, cons, f"recursion ({frames}) = −Σ J_xᵀ m g")
    _zero_modulo(Matrix([bary.potential_energy(g) - U]), cons, "−g·h = U")
    _zero_modulo(bary.first_moment() - h, cons, "h = Σ m x")


@claim("gravity:gradient",
       r"$\tau_g = \partial U / \partial q$ and $J_c = \partial c / \partial q$ for $U = -\sum_i m_i g \cdot x_i(q)$ "
       r"and the centre of mass $c(q) = h(q) / M$ of the moving links; so $\tau_g = -M J_c^\top g$",
       method=r"The chain $\mathrm{root} \to 1 \to 2 \to 3$ (revolute, prismatic along a generic $v$, revolute), generic origins, "
              r"motions and bodies as in the module's note: $d/d\theta$ of the kernels' $U$ "
              r"(`gravity.Barycentric.potential_energy`) and first moment $h$ ($-s\,\partial_c + c\,\partial_s$ for a "
              r"revolute joint) equal `gravity.Barycentric.torques` and $M$ `gravity.com_jacobian` column by column, "
              r"modulo the constraints; and $-M J_c^\top g$ equals the torques.",
       uses=("chain:joint-exp",), budget=2.0)
def gradient():
    joints = [_revolute("a"), _prismatic("b"), _revolute("c")]
    tree, E, cons = _tree([-1, 0, 1], joints, ["oa", "ob", "oc"])
    g = pz.vector("g")
    bary = gravity.Barycentric(tree, E)
    U, h, M = bary.potential_energy(g), bary.first_moment(), bary.total_mass
    tau = bary.torques(g)
    J_c = gravity.com_jacobian(3, bary, [(k, sp.Integer(1)) for k in range(3)])
    entries = [U, *h, *tau, *(M * J_c)]
    syms = _symbols_of(entries, cons)
    R = ring(syms, QQ, grevlex)[0]
    G = [R.from_expr(c) for c in cons]
    gen = dict(zip(syms, R.gens))
    fU, fh = R.from_expr(U), [R.from_expr(e) for e in h]
    for k, (_, _, _, var) in enumerate(joints):
        if isinstance(var, tuple):  # revolute: d/dθ = −s ∂/∂c + c ∂/∂s
            c, s = gen[var[0]], gen[var[1]]

            def dd(f, c=c, s=s):
                return -s * f.diff(c) + c * f.diff(s)
        else:
            def dd(f, th=gen[var]):
                return f.diff(th)
        ck.require((dd(fU) - R.from_expr(tau[k])).rem(G) == R.zero, f"∂U/∂q_{k} = τ_{k}")
        for r in range(3):
            ck.require((dd(fh[r]) - R.from_expr(M * J_c[r, k])).rem(G) == R.zero, f"∂h_{r}/∂q_{k} = M J_c[{r},{k}]")
    _zero_modulo(-(M * J_c).T * g - Matrix(tau), cons, "τ_g = −M J_cᵀ g")


@claim("gravity:payload",
       r"a payload of mass $m_p$ at $c_p$ (in a frame fixed to a link) adds $(m_p, m_p c_p)$ to that link's mass "
       r"and first moment: the gravity torques and $U$ are those of the link's body lumped with the point mass, "
       r"affine in $(m_p, m_p c_p)$, and $m_p = 0$ gives exactly the torques without it",
       method=r"On the tree of gravity:barycentric with a payload on link 2, in a frame fixed to it by a generic "
              r"rigid transform (as `gravity.payload` maps it): the torques and $U$ with the load equal those of the "
              r"tree whose link-2 body is `inertia.lump`ed with `inertia.point_mass`$(m_p, c_p)$ (modulo the "
              r"constraints); with $m_p$ and $h = m_p c_p$ as independent symbols every second derivative in "
              r"$(m_p, h)$ is 0; at $m_p = h = 0$ the result is the payload-free torques, expression for expression.",
       uses=("gravity:barycentric", "inertia:lump"), budget=2.0)
def payload():
    tree, E, cons = _generic_tree()
    g = pz.vector("g")
    F, con = _placement("pf")
    cons = cons + con
    tree = inertia.Moving(tree.parents, tree.origins, tree.axes, tree.bodies, tree.root, tree.rides + ((1, F),))
    mp, cp = sp.Symbol("mp", real=True), pz.vector("cp")
    load = gravity.payload(tree, len(tree.rides) - 1, mp, cp)
    ck.require(load[0] == 1, "the payload rides on link 2")
    loaded = gravity.Barycentric(tree, E, [load])
    bodies = list(tree.bodies)
    bodies[1] = inertia.lump(bodies[1], inertia.point_mass(mp, se3.act(F, cp)))
    lumped = gravity.Barycentric(inertia.Moving(tree.parents, tree.origins, tree.axes, tuple(bodies), tree.root,
                                                tree.rides), E)
    _zero_modulo(Matrix(loaded.torques(g)) - Matrix(lumped.torques(g)), cons, "load = lumped point mass")
    _zero_modulo(Matrix([loaded.potential_energy(g) - lumped.potential_energy(g)]), cons, "U: load = lumped")
    m, h = sp.Symbol("pm", real=True), pz.vector("ph")
    lin = Matrix(gravity.Barycentric(tree, E, [(1, m, h)]).torques(g))
    syms = _symbols_of(lin)
    R = ring(syms, QQ, grevlex)[0]
    gen = dict(zip(syms, R.gens))
    for e in lin:
        f = R.from_expr(e)
        for a in (m, *h):
            for b in (m, *h):
                ck.require(f.diff(gen[a]).diff(gen[b]) == R.zero, f"∂²τ/∂{a}∂{b} = 0")
    zero = gravity.Barycentric(tree, E, [(1, sp.Integer(0), sp.zeros(3, 1))]).torques(g)
    ck.require(list(zero) == list(gravity.Barycentric(tree, E).torques(g)), "m_p = 0: the payload-free torques")
