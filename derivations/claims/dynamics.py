r"""Claims of the robot dynamics (:mod:`screwgen.derivations.rnea`, ``crba``, ``coriolis``,
``forward_dynamics``, ``base_parameters``): each proof calls the functions the dynamics kernels are
generated from.

Two kinds of proof objects.

* Lemmas about one joint or one body use the chapter's parameterisations: a rotation R(q) of an
  unnormalised quaternion (exactly orthogonal, rational), a generic translation, a joint's (c, s)
  modulo c² + s² − 1, and symbolic inertial parameters (m, h, I_o).
* The algorithm claims run the recursions on generic 2- and 3-joint chains *in the root frame*:
  every link's quantities expressed in one frame, so carrying them from link to link is the
  identity (:class:`RootFrame`), the joints' axes S_i are generic 6-vectors of symbols (not even
  unit: any line, any pitch), the links' inertias generic parameters (m_i, h_i, I_i), q̇, q̈ and g
  symbols. At an instant, the time derivative D of the root-frame quantities is the derivation
  with D S_i = ad_{V_i} S_i, D G_i = −ad_{V_i}ᵀ G_i − G_i ad_{V_i} (:meth:`.SpatialInertia.rate`,
  V_i = Σ_{j ⪯ i} S_j q̇_j the link's twist) and D q̇ = q̈; the partial derivative ∂/∂q_k is the same
  derivation with V_i replaced by S_k for the links below joint k. Every identity is then an
  identity of polynomials in those symbols, decided in the polynomial ring over QQ.

The kernels run the same recursions in the links' own frames; claim ``dynamics:frame-independence``
connects the two (each carrying operation is the Adjoint action, under which the Newton–Euler
wrench, the inertia rate and the Lie bracket are covariant).
"""
from __future__ import annotations

import functools

import sympy as sp
from sympy import QQ
from sympy.polys.rings import ring

from .. import base_parameters, coriolis, crba, multibody, rnea, se3, so3, twist
from .. import forward_dynamics as fd
from .. import parameterisations as pz
from ..multibody import Body, RigidBodyTree
from ..spatial_inertia import SpatialInertia, ad, ad_apply, dot
from . import checker as ck, claim

Matrix = sp.Matrix


class RootFrame:
    """A joint seen from the root frame: every link's quantities are expressed there, so every
    carrying operation of :class:`.multibody.JointMotion` is the identity."""

    stages = ((sp.eye(3), sp.zeros(3, 1)), (sp.eye(3), sp.zeros(3, 1)))
    origin = sp.eye(4)
    exp = sp.eye(4)

    def pose(self):
        return sp.eye(4)

    def twist_to_child(self, T):
        return T

    def twist_to_parent(self, T, bind=None):
        return T

    def wrench_to_parent(self, W, bind=None):
        return W

    def rotation_to_parent(self, x, bind=None):
        return x

    def inertia_to_parent(self, G, bind=None):
        return G


def _inertia(name: str) -> SpatialInertia:
    m = sp.Symbol(f"m{name}", real=True)
    h = pz.vector(f"h{name}_")
    I = sp.symbols(f"I{name}_0:6", real=True)
    return SpatialInertia(m, h, Matrix([[I[0], I[1], I[2]], [I[1], I[3], I[4]], [I[2], I[4], I[5]]]))


class Chain:
    """A generic tree of N joints in the root frame (module docstring): ``parents[i]`` the parent of
    body i (−1 the root), body i on coordinate i."""

    def __init__(self, parents):
        N = len(parents)
        self.parents = tuple(parents)
        self.S = [pz.vector(f"s{i}_", 6) for i in range(N)]
        self.G = [_inertia(str(i)) for i in range(N)]
        self.qd, self.qdd, self.g = pz.vector("qd", N), pz.vector("qdd", N), pz.vector("g")
        self.tree = RigidBodyTree(tuple(Body(f"b{i}", p, sp.eye(4), self.S[i], i, self.G[i])
                                        for i, p in enumerate(parents)), N)
        self.joints = [RootFrame()] * N
        gens = [x for i in range(N) for x in (*self.S[i], *self.G[i].entries())]
        gens += [*self.qd, *self.qdd, *self.g]
        self.ring, *_ = ring(gens, QQ)
        self._gens = gens

    @property
    def N(self) -> int:
        return len(self.parents)

    def with_inertias(self, G) -> "Chain":
        other = object.__new__(Chain)
        other.__dict__.update(self.__dict__)
        other.G = list(G)
        other.tree = RigidBodyTree(tuple(Body(b.name, b.parent, b.origin, b.axis, b.coordinate, g)
                                         for b, g in zip(self.tree.bodies, G)), self.N)
        return other

    def path(self, i: int) -> list[int]:
        return self.tree.path(i)

    def poly(self, M) -> list:
        """Entries of a matrix (or one expression) as elements of the chain's polynomial ring."""
        if isinstance(M, sp.MatrixBase):
            return [self.ring(e) for e in M]
        return self.ring(M)

    def twist(self, i: int, rates=None) -> Matrix:
        """V_i = Σ_{j ⪯ i} S_j q̇_j (or with other rates)."""
        x = self.qd if rates is None else rates
        return sum((self.S[j] * x[j] for j in self.path(i)), sp.zeros(6, 1))

    @functools.cached_property
    def _rates(self):
        """D of every generator (as ring elements): the time derivative at the instant."""
        return self._derivation({i: self.twist(i) for i in range(self.N)}, with_qdd=True)

    def _derivation(self, V: dict, with_qdd: bool):
        out = {}
        for i in range(self.N):
            Vi = V.get(i)
            dS = ad_apply(Vi, self.S[i]) if Vi is not None else sp.zeros(6, 1)
            dG = self.G[i].rate(Vi).entries() if Vi is not None else [0] * 10
            for x, d in zip(self.S[i], dS):
                out[x] = self.ring(d)
            for x, d in zip(self.G[i].entries(), dG):
                out[x] = self.ring(d)
        for i in range(self.N):
            out[self.qd[i]] = self.ring(self.qdd[i]) if with_qdd else self.ring(0)
        return out

    def partial_rates(self, k: int):
        """∂/∂q_k of every generator: S_i ↦ ad_{S_k} S_i, G_i ↦ rate(S_k) for the links below k."""
        V = {}
        for i in range(self.N):
            if k in self.path(i):
                V[i] = self.S[k] if k != i else self.S[k]
        rates = self._derivation(V, with_qdd=False)
        # S_k itself does not depend on q_k: ad_{S_k} S_k = 0 already
        return rates

    def apply(self, rates, p):
        """The derivation given by ``rates`` applied to a ring element p."""
        out = self.ring(0)
        for x in self._gens:
            d = rates.get(x)
            if d is None or d == 0:
                continue
            dp = p.diff(self.ring(x))
            if dp:
                out += dp * d
        return out


def _same(chain: Chain, lhs, rhs, what: str) -> None:
    """Decide lhs = rhs entry by entry in the chain's polynomial ring (canonical sparse
    polynomials over QQ are equal exactly when the identity holds); a difference is refuted with
    a witness by :func:`checker.require_equal` on the expressions."""
    a = lhs if isinstance(lhs, list) else chain.poly(lhs)
    b = rhs if isinstance(rhs, list) else chain.poly(rhs)
    if len(a) == len(b) and all(x == y for x, y in zip(a, b)):
        ck.require(True, what)
        return
    ck.require_equal(Matrix([x.as_expr() for x in a]), Matrix([y.as_expr() for y in b]), what)


CHAINS = {2: (-1, 0), 3: (-1, 0, 1)}


@functools.cache
def _chain(N: int) -> Chain:
    return Chain(CHAINS[N])


@functools.cache
def _mass_matrix(N: int) -> Matrix:
    c = _chain(N)
    return crba.mass_matrix(c.tree, c.joints)


@functools.cache
def _coriolis(N: int) -> Matrix:
    c = _chain(N)
    return coriolis.coriolis_matrix(c.tree, c.joints, c.qd)


@functools.cache
def _poly_matrix(N: int, which: str) -> list:
    """M or C of the N-joint chain as ring elements, row-major."""
    c = _chain(N)
    return c.poly(_mass_matrix(N) if which == "M" else _coriolis(N))


def _times(c: Chain, A: list, x: Matrix) -> list:
    """A x in the ring, A row-major N×N ring elements, x a column of symbols."""
    xs = [c.ring(e) for e in x]
    N = len(xs)
    return [sum((A[i * N + j] * xs[j] for j in range(N)), c.ring(0)) for i in range(N)]


def _rnea(c: Chain, q_dot, q_ddot, g) -> Matrix:
    return rnea.inverse_dynamics(c.tree, c.joints, q_dot, q_ddot, g)


# --- the mass matrix -----------------------------------------------------------------------------

@claim("dynamics:kinetic-energy",
       r"$\tfrac12 \dot q^\top M(q)\, \dot q = \sum_i \tfrac12 T_i^\top G_i T_i$ (each link's twist $T_i$ and its "
       r"spatial inertia $G_i$ in one frame), with $M$ from the composite-rigid-body algorithm; $M = M^\top$",
       method=r"`crba.mass_matrix` on generic 2- and 3-joint chains in the root frame (module docstring): "
              r"$\tfrac12 \dot q^\top M \dot q - \sum_i$ `SpatialInertia.kinetic_energy`$(V_i)$ is the zero polynomial, "
              r"$V_i = \sum_{j \preceq i} S_j \dot q_j$; $M - M^\top$ is zero entry by entry.",
       uses=("dynamics:spatial-inertia",), budget=2.0)
def kinetic_energy():
    for N in CHAINS:
        c, M = _chain(N), _poly_matrix(N, "M")
        ke = sum((c.G[i].kinetic_energy(c.twist(i)) for i in range(N)), sp.S.Zero)
        Mq = _times(c, M, c.qd)
        quad = sum((c.ring(c.qd[i]) * Mq[i] for i in range(N)), c.ring(0)) / 2
        _same(c, [quad], Matrix([ke]), f"½ q̇ᵀMq̇ = Σ ½ TᵀGT ({N} joints)")
        _same(c, M, [M[j * N + i] for i in range(N) for j in range(N)], f"M = Mᵀ ({N} joints)")


# --- inverse dynamics ----------------------------------------------------------------------------

@claim("dynamics:rnea-acceleration",
       r"$\mathrm{RNEA}(q, \dot q, \ddot q, g) - \mathrm{RNEA}(q, \dot q, 0, g) = M(q)\, \ddot q$",
       method=r"`rnea.inverse_dynamics` and `crba.mass_matrix` on generic 2- and 3-joint chains in the root frame: "
              r"the difference minus $M \ddot q$ is the zero polynomial in the axes, inertias, $\dot q$, $\ddot q$, $g$.",
       uses=("dynamics:newton-euler",), budget=2.0)
def rnea_acceleration():
    for N in CHAINS:
        c = _chain(N)
        d = _rnea(c, c.qd, c.qdd, c.g) - _rnea(c, c.qd, None, c.g)
        _same(c, d, _times(c, _poly_matrix(N, "M"), c.qdd), f"RNEA(q̈) − RNEA(0) = M q̈ ({N} joints)")


def gravity_torque(c: Chain) -> Matrix:
    """τ_g = −Σ_i J_iᵀ G_i (0, g): the torques that hold each link's weight, the pure force m_i g at
    its centre of mass, as the wrench (h_i × g, m_i g) about the root's origin (τ = Jᵀ W, Prop. 6)."""
    tau = sp.zeros(c.N, 1)
    for i in range(c.N):
        Wg = c.G[i].momentum(Matrix.vstack(sp.zeros(3, 1), c.g))
        for j in c.path(i):
            tau[j] -= dot(c.S[j], Wg)
    return tau


@claim("dynamics:rnea-gravity",
       r"$\mathrm{RNEA}(q, 0, 0, g) = \tau_g(q) = -\sum_i J_{c_i}^\top m_i\, g$: at rest, the inverse dynamics "
       r"is the gravity torque",
       method=r"On generic 2- and 3-joint chains in the root frame: `rnea.inverse_dynamics` at $\dot q = \ddot q = 0$ "
              r"equals $-\sum_i J_i^\top (h_i \times g,\ m_i g)$, each link's weight as a wrench about the root's origin "
              r"($h_i = m_i c_i$; $J_i^\top W$ is $J_{c_i}^\top m_i g$ for the pure force $m_i g$ at $c_i$, Prop. 6), "
              r"a polynomial identity.", uses=("dynamics:newton-euler",), budget=2.0)
def rnea_gravity():
    for N in CHAINS:
        c = _chain(N)
        _same(c, _rnea(c, sp.zeros(N, 1), None, c.g), gravity_torque(c), f"RNEA(q, 0, 0, g) = τ_g ({N} joints)")


@claim("dynamics:bias",
       r"$\mathrm{RNEA}(q, \dot q, 0, g) = C(q, \dot q)\,\dot q + \tau_g(q)$ (the bias torque), with $C$ the "
       r"Coriolis matrix of `coriolis_matrix`",
       method=r"On generic 2- and 3-joint chains in the root frame: `rnea.inverse_dynamics` at $\ddot q = 0$ minus "
              r"`coriolis.coriolis_matrix`$\,\dot q$ minus the gravity torque of dynamics:rnea-gravity is the zero "
              r"polynomial.", uses=("dynamics:rnea-gravity",), budget=2.0)
def bias():
    for N in CHAINS:
        c = _chain(N)
        Cq = _times(c, _poly_matrix(N, "C"), c.qd)
        tg = c.poly(gravity_torque(c))
        _same(c, _rnea(c, c.qd, None, c.g), [a + b for a, b in zip(Cq, tg)], f"RNEA(q̇, 0, g) = C q̇ + τ_g ({N} joints)")


# --- the Coriolis matrix -------------------------------------------------------------------------

@claim("dynamics:christoffel",
       r"$C_{ij}(q, \dot q) = \sum_k \Gamma_{ijk}\, \dot q_k$ with the Christoffel symbols of the first kind "
       r"$\Gamma_{ijk} = \tfrac12 (\partial_k M_{ij} + \partial_j M_{ik} - \partial_i M_{jk})$: `coriolis_matrix` is "
       r"the Christoffel-symbol Coriolis matrix (so $C(q, x)\,y = C(q, y)\,x$)",
       method=r"On generic 2- and 3-joint chains in the root frame: $\partial_k M$ is `crba.mass_matrix` differentiated "
              r"by the derivation $\partial/\partial q_k$ of the module docstring ($S_i \mapsto ad_{S_k} S_i$, "
              r"$G_i \mapsto -ad_{S_k}^\top G_i - G_i ad_{S_k}$ below joint $k$); `coriolis.coriolis_matrix` minus "
              r"$\sum_k \Gamma_{ijk} \dot q_k$ is the zero polynomial.",
       uses=("dynamics:inertia-rate", "dynamics:kinetic-energy", "dynamics:adjoint-rate"), budget=2.0)
def christoffel():
    for N in CHAINS:
        c, Mp = _chain(N), _poly_matrix(N, "M")
        dM = [[c.apply(c.partial_rates(k), p) for p in Mp] for k in range(N)]  # dM[k][i*N + j]
        qd = [c.ring(x) for x in c.qd]
        Cc = [sum(((dM[k][i * N + j] + dM[j][i * N + k] - dM[i][j * N + k]) * qd[k] for k in range(N)), c.ring(0)) / 2
              for i in range(N) for j in range(N)]
        _same(c, _poly_matrix(N, "C"), Cc, f"C = Christoffel-symbol Coriolis matrix ({N} joints)")


@claim("dynamics:skew",
       r"$\dot M - 2C$ is skew-symmetric, so $\dot q^\top (\dot M - 2C)\, \dot q = 0$",
       method=r"On generic 2- and 3-joint chains in the root frame: $\dot M$ is `crba.mass_matrix` differentiated by "
              r"the time derivative $D$ of the module docstring; $(\dot M - 2C) + (\dot M - 2C)^\top$ and "
              r"$\dot q^\top(\dot M - 2C)\dot q$ are zero polynomials, $C$ from `coriolis.coriolis_matrix`.",
       uses=("dynamics:inertia-rate", "dynamics:adjoint-rate"), budget=2.0)
def skew():
    for N in CHAINS:
        c = _chain(N)
        Md = [c.apply(c._rates, p) for p in _poly_matrix(N, "M")]
        Cp = _poly_matrix(N, "C")
        K = [Md[i] - 2 * Cp[i] for i in range(N * N)]
        sym = [K[i * N + j] + K[j * N + i] for i in range(N) for j in range(N)]
        _same(c, sym, [c.ring(0)] * (N * N), f"Ṁ − 2C + (Ṁ − 2C)ᵀ = 0 ({N} joints)")
        qd = [c.ring(x) for x in c.qd]
        quad = sum((qd[i] * K[i * N + j] * qd[j] for i in range(N) for j in range(N)), c.ring(0))
        _same(c, [quad], [c.ring(0)], f"q̇ᵀ(Ṁ − 2C)q̇ = 0 ({N} joints)")


# --- forward dynamics ----------------------------------------------------------------------------

@claim("dynamics:ltdl",
       r"`forward_dynamics.solve`$(M, b)$ solves $M x = b$ for a symmetric $M$ with nonzero pivots: "
       r"$M = L^\top D L$ and $x = M^{-1} b$",
       method=r"Generic symmetric $3\times 3$ $M$ and generic $b$ (symbols): $L^\top \mathrm{diag}(D) L = M$ and "
              r"$M\,$`solve`$(M, b) = b$, rational identities (the pivots are the denominators).", budget=1.0)
def ltdl():
    a = sp.symbols("a0:6", real=True)
    M = Matrix([[a[0], a[1], a[2]], [a[1], a[3], a[4]], [a[2], a[4], a[5]]])
    b = pz.vector("b")
    L, inv = fd.ltdl(M)
    Lu = L + sp.eye(3)
    D = sp.diag(*[1 / x for x in inv])
    ck.require_equal(Lu.T * D * Lu, M, "Lᵀ D L = M")
    ck.require_equal(M * fd.solve(M, b), b, "M solve(M, b) = b")


@claim("dynamics:forward-inverse",
       r"forward dynamics undoes inverse dynamics: $\mathrm{FD}(q, \dot q, \mathrm{RNEA}(q, \dot q, \ddot q, g), g) = \ddot q$",
       method=r"`forward_dynamics.forward_dynamics` is `solve` of `forward_dynamics.system`, $(M, \tau - "
              r"\mathrm{RNEA}(q, \dot q, 0, g))$ with $M$ from `crba.mass_matrix`: on the generic chains $\mathrm{RNEA}(\ddot q) - \mathrm{RNEA}(0) = M\ddot q$ "
              r"(dynamics:rnea-acceleration) and `solve`$(M, Mx) = x$ (dynamics:ltdl, for every symmetric $M$ with "
              r"nonzero pivots; the right-hand side handed to it is checked to be $M\ddot q$ here, on 2 and 3 joints).",
       uses=("dynamics:rnea-acceleration", "dynamics:ltdl"), budget=2.0)
def forward_inverse():
    for N in CHAINS:
        c, M = _chain(N), _poly_matrix(N, "M")
        Ms, rhs = fd.system(c.tree, c.joints, c.qd, _rnea(c, c.qd, c.qdd, c.g), c.g)
        _same(c, Ms, M, f"FD solves with M ({N} joints)")
        _same(c, rhs, _times(c, M, c.qdd), f"FD's right-hand side is M q̈ ({N} joints)")


@claim("dynamics:adjoint-rate",
       r"(lemma) for a moving pose $H(t)$ with spatial twist $\tilde V = \dot H H^{-1}$: $\frac{d}{dt} Ad_H = ad_V\, Ad_H$; "
       r"so a joint axis fixed to a link, $S = Ad_H X$, moves at $\dot S = ad_V S$, and the rates of the module "
       r"docstring's derivation $D$ are the time derivative (a partial $\partial/\partial q_k$ is $D$ for "
       r"$\dot q = e_k$, $V_i = S_k$ below joint $k$, by chain:jacobian-space)",
       method=r"$R$ of a unit quaternion (modulo $|q|^2 - 1$), $\dot R = R\tilde\omega$ (prop:2), generic $p$, "
              r"$\dot p$: the blockwise derivative $\begin{pmatrix}\dot R & 0\\ \tilde{\dot p}R + \tilde p\dot R & "
              r"\dot R\end{pmatrix}$ of `twist.adjoint`$(H)$ minus `spatial_inertia.ad`$(V)$ `twist.adjoint`$(H)$, "
              r"$V$ from `twist.twist_spatial`$(H, \dot H)$, reduces to 0.",
       uses=("prop:2", "adjoint:conjugation", "chain:jacobian-space"), budget=2.0)
def adjoint_rate():
    H, unit, q = _unit_pose("h")
    R, p = se3.rotation(H), se3.translation(H)
    w, pd = pz.vector("w"), pz.vector("pd")
    Rd = R * so3.hat(w)
    Hd = sp.zeros(4, 4)
    Hd[:3, :3], Hd[:3, 3] = Rd, pd
    Ad_dot = sp.zeros(6, 6)
    Ad_dot[:3, :3], Ad_dot[3:, 3:] = Rd, Rd
    Ad_dot[3:, :3] = so3.hat(pd) * R + so3.hat(p) * Rd
    V = twist.twist_spatial(H, Hd)
    Rg, *_ = ring([*q, *p, *w, *pd], QQ)
    _zero_modulo_unit(Rg, list(Ad_dot - ad(V) * twist.adjoint(H)), unit, "d/dt Ad_H = ad_V Ad_H")


# --- lemmas: one body, one joint ---------------------------------------------------------------

def _twist_pair(name: str):
    return pz.twist(name), pz.twist(name + "d")


@claim("dynamics:spatial-inertia",
       r"(lemma) the spatial inertia of a body of mass $m$, centre of mass $c$ and inertia $I_c$ about it is "
       r"$G = \begin{pmatrix} I_c + m\tilde c\tilde c^\top & m\tilde c \\ m\tilde c^\top & m 1\end{pmatrix}$ in $(\omega, v)$ "
       r"order; its momentum $G T = (I_o\omega + h\times v,\ m v + \omega\times h)$, $h = mc$, and kinetic energy "
       r"$\tfrac12 T^\top G T$; $I_o = \mathrm{tr}(K) 1 - K$ for the second moment $K$",
       method=r"`SpatialInertia.from_com`$(m, c, I_c)$`.matrix()` equals $Ad_{H^{-1}}^\top \mathrm{diag}(I_c, m 1) "
              r"Ad_{H^{-1}}$ for $H$ the translation by $c$ (the body's inertia at its centre of mass, where momentum is "
              r"$(I_c\omega, m v)$, carried to the frame's origin as a wrench, eq. 4.10); `momentum`$(T)$ = `matrix()`$\,T$ "
              r"and `kinetic_energy`$(T) = \tfrac12 T^\top$`matrix()`$\,T$ for symbolic $(m, h, I_o)$, $T$; "
              r"tr(`second_moment()`)$\,1 -$ `second_moment()` $= I_o$; polynomial identities.", uses=("eq:4.10",))
def spatial_inertia():
    m, c = sp.Symbol("m", real=True), pz.vector("c")
    Ic = _inertia("c").rotational
    H = se3.from_rp(sp.eye(3), c)
    A = twist.adjoint(se3.inverse(H))
    Gc = sp.diag(Ic, m * sp.eye(3))
    ck.require_equal(SpatialInertia.from_com(m, c, Ic).matrix(), A.T * Gc * A, "from_com: parallel axis")
    G, T = _inertia(""), pz.twist("t")
    ck.require_equal(G.momentum(T), G.matrix() * T, "momentum = G T")
    ck.require_equal(G.kinetic_energy(T), (T.T * G.matrix() * T)[0, 0] / 2, "kinetic energy")
    K = G.second_moment()
    ck.require_equal((K[0, 0] + K[1, 1] + K[2, 2]) * sp.eye(3) - K, G.rotational, "I = tr(K) 1 − K")


def _unit_pose(name: str):
    """(H, relation, quaternion): H = (R, p) with R the rotation of a unit quaternion written as a
    polynomial (R(q) for |q|² = 1), to be reduced modulo |q|² − 1; p generic."""
    q = pz.quaternion(name)
    R = pz.rotation_from_quaternion(q) * (q[0]**2 + q[1]**2 + q[2]**2 + q[3]**2)
    return se3.from_rp(R.applyfunc(sp.expand), pz.vector(name + "p")), sum(x**2 for x in q) - 1, q


def _zero_modulo_unit(c_ring, exprs, relation, what: str) -> None:
    """Decide that polynomial ``exprs`` vanish modulo ``relation`` (one polynomial, or several in
    disjoint variables whose leading terms are coprime: a Gröbner basis, so the remainder is
    canonical), in the ring ``c_ring``; otherwise refuted by :func:`checker.require_zero_modulo`."""
    relations = relation if isinstance(relation, list) else [relation]
    rels = [c_ring(r) for r in relations]
    rems = [c_ring(e).rem(rels) for e in exprs]
    if all(r == 0 for r in rems):
        ck.require(True, what)
        return
    gens = [g.as_expr() for g in c_ring.gens]
    ck.require_zero_modulo(Matrix(exprs), relations, gens, what)


@claim("dynamics:inertia-transform",
       r"(lemma) the parameters of a body's spatial inertia in a frame $\Phi$, for its frame's pose $H = (R, p)$ in "
       r"$\Phi$: $G^\Phi = Ad_{H^{-1}}^\top G\, Ad_{H^{-1}}$ has $m^\Phi = m$, $h^\Phi = R h + m p$, "
       r"$I^\Phi = R I R^\top + 2 (a\cdot p) 1 - (p a^\top + a p^\top) + m(|p|^2 1 - p p^\top)$, $a = R h$",
       method=r"$R$ of a unit quaternion (polynomial, reduced modulo $|q|^2 - 1$), generic $p$, $(m, h, I)$: "
              r"`SpatialInertia.transformed`$(R, p)$`.matrix()` minus $Ad_{H^{-1}}^\top$`matrix()`$Ad_{H^{-1}}$ "
              r"(`twist.adjoint`, with $H^{-1} = (R^\top, -R^\top p)$) reduces to 0; so does `rotated`$(R)$ for $p = 0$.",
       uses=("se3:inverse",), budget=2.0)
def inertia_transform():
    H, unit, q = _unit_pose("h")
    G = _inertia("")
    R, p = se3.rotation(H), se3.translation(H)
    A = twist.adjoint(se3.from_rp(R.T, -R.T * p))
    gens = [*q, *p, *G.entries()]
    Rg, *_ = ring(gens, QQ)
    diff = G.transformed(R, p).matrix() - A.T * G.matrix() * A
    _zero_modulo_unit(Rg, list(diff), unit, "G^Φ = Ad_{H⁻¹}ᵀ G Ad_{H⁻¹}")
    A0 = twist.adjoint(se3.from_rp(R.T, sp.zeros(3, 1)))
    _zero_modulo_unit(Rg, list(G.rotated(R).matrix() - A0.T * G.matrix() * A0), unit, "rotated")


@claim("dynamics:newton-euler",
       r"(lemma) the wrench that moves a body with twist $T = (\omega, v)$ and twist rate $\dot T = (\dot\omega, \dot v)$ "
       r"(in a frame fixed to it) is $G\dot T - ad_T^\top G T = (\mathrm{vee}(UK - KU^\top) + h\times a,\ m a + U h)$ with "
       r"$a = \dot v + \omega\times v$ (the classical acceleration of the frame's origin), $U = \tilde{\dot\omega} + "
       r"\tilde\omega^2$ and $K$ the second moment",
       method=r"Symbolic $(m, h, I_o)$, $T$, $\dot T$: `SpatialInertia.newton_euler` of a `rnea.Classical` $(\omega, "
              r"\dot\omega, a, U)$ and of a `rnea.Spatial` $(T, \dot T)$ each minus $G\dot T - ad_T^\top G T$ "
              r"(`matrix()`, `spatial_inertia.ad`) is the zero polynomial.", uses=("dynamics:spatial-inertia",))
def newton_euler():
    G = _inertia("")
    T, Td = _twist_pair("t")
    w, v, wd, vd = T[:3, 0], T[3:, 0], Td[:3, 0], Td[3:, 0]
    ref = G.matrix() * Td - ad(T).T * G.matrix() * T
    classical = rnea.Classical(w, wd, vd + w.cross(v), rnea.Classical.turn(w, wd))
    ck.require_equal(G.newton_euler(classical), ref, "classical form")
    ck.require_equal(G.newton_euler(rnea.Spatial(T, Td)), ref, "twist form")


@claim("dynamics:inertia-rate",
       r"(lemma) seen from a frame in which a body moves with twist $T$, its spatial inertia changes at "
       r"$\dot G = -ad_T^\top G - G\, ad_T$, which has the form of an inertia with $\dot m = 0$, "
       r"$\dot h = \omega\times h + m v$, $\dot I = \tilde\omega I - I\tilde\omega - (\tilde v\tilde h + \tilde h\tilde v)$",
       method=r"Symbolic $(m, h, I_o)$ and $T$: `SpatialInertia.rate`$(T)$`.matrix()` minus $-ad_T^\top G - G\,ad_T$ is "
              r"the zero polynomial. That this is the rate: the body's inertia seen from the frame is "
              r"$Ad_{H^{-1}}^\top G_0 Ad_{H^{-1}}$ ($H$ its pose there, $G_0$ constant) and "
              r"$\frac{d}{dt}Ad_{H^{-1}} = -Ad_{H^{-1}} ad_T$ (dynamics:adjoint-rate, $Ad_{H^{-1}} = Ad_H^{-1}$).",
       uses=("dynamics:spatial-inertia", "dynamics:adjoint-rate"))
def inertia_rate():
    G, T = _inertia(""), pz.twist("t")
    ck.require_equal(G.rate(T).matrix(), -ad(T).T * G.matrix() - G.matrix() * ad(T), "Ġ = −ad_Tᵀ G − G ad_T")


def _adjoint_unit(H: Matrix) -> tuple[Matrix, Matrix]:
    """(Ad_H, Ad_{H⁻¹}) for H = (R, p) with R orthogonal (H⁻¹ = (Rᵀ, −Rᵀ p))."""
    R, p = se3.rotation(H), se3.translation(H)
    return twist.adjoint(H), twist.adjoint(se3.from_rp(R.T, -R.T * p))


@claim("dynamics:transports",
       r"(lemma) the blockwise carrying operations are the Adjoint actions: for $H = (R, p)$ (a child's pose in its "
       r"parent) `twist_to_child`$(H, T) = Ad_{H^{-1}} T = (R^\top\omega, R^\top(v + \omega\times p))$, "
       r"`twist_to_parent`$(H, T) = Ad_H T$, `wrench_to_parent`$(H, W) = Ad_{H^{-1}}^\top W = (R\tau + p\times RF, RF)$ "
       r"(eq. 4.10); and $Ad_{H_1 H_2} = Ad_{H_1} Ad_{H_2}$, so a joint's two stages $L = O\,e^{[X]\theta}$ carry "
       r"as $L$ does",
       method=r"$R$ of a unit quaternion (reduced modulo $|q|^2 - 1$), generic $p$, $T$, $W$: each `multibody` function "
              r"minus its matrix form reduces to 0; `twist.adjoint`$(H_1H_2) - $ `twist.adjoint`$(H_1)$"
              r"`twist.adjoint`$(H_2)$ reduces to 0 for $H_1$ such a pose and $H_2$ with a generic block (only $R_1$'s "
              r"orthogonality is used: $(R_1 p)^\sim R_1 = R_1 \tilde p$). "
              r"`JointMotion`'s operations are these functions applied stage by stage ($O$, then $e^{[X]\theta}$ toward the "
              r"child), hence the Adjoint actions of $L$.", uses=("se3:inverse", "eq:4.10"), budget=2.0)
def transports():
    H, unit, q = _unit_pose("h")
    T, W = pz.twist("t"), pz.vector("w", 6)
    Ad, Adi = _adjoint_unit(H)
    p = se3.translation(H)
    Rg, *_ = ring([*q, *p, *T, *W], QQ)
    _zero_modulo_unit(Rg, list(multibody.twist_to_child(H, T) - Adi * T), unit, "twist_to_child = Ad_{H⁻¹} T")
    _zero_modulo_unit(Rg, list(multibody.twist_to_parent(H, T) - Ad * T), unit, "twist_to_parent = Ad_H T")
    _zero_modulo_unit(Rg, list(multibody.wrench_to_parent(H, W) - Adi.T * W), unit, "wrench_to_parent = Ad_{H⁻¹}ᵀ W")
    # Ad_{H1 H2} = Ad_{H1} Ad_{H2} needs only H1's rotation orthogonal ((R1 p)~ R1 = R1 p̃): H2's block generic
    G2 = se3.from_rp(Matrix(3, 3, lambda i, j: sp.Symbol(f"k{i}{j}", real=True)), pz.vector("kp"))
    Rg2, *_ = ring([*q, *p, *G2[:3, :]], QQ)
    prod = twist.adjoint(H * G2).applyfunc(sp.expand) - twist.adjoint(H) * twist.adjoint(G2)
    _zero_modulo_unit(Rg2, list(prod), unit, "Ad_{H1H2} = Ad_{H1}Ad_{H2}")


class _Stage:
    """A joint whose transform is the single stage (R, p) (a rotation and translation): the
    carrying operations of :class:`.multibody.JointMotion` for L = H."""

    def __init__(self, H: Matrix):
        self.H = H
        self.stages = ((se3.rotation(H), se3.translation(H)),)

    def twist_to_child(self, T):
        return multibody.twist_to_child(self.H, T)


@claim("dynamics:classical-step",
       r"(lemma) the classical step of the inverse dynamics is the twist step read classically: through a stage "
       r"$(R, p)$ and a joint of axis $X = (x, y)$ at rates $\dot\theta, \ddot\theta$, `rnea.Classical.child` gives "
       r"$(\omega, \dot\omega, \dot v + \omega\times v, \tilde{\dot\omega} + \tilde\omega^2)$ of the child's $(T, \dot T)$ "
       r"from `rnea.Spatial.child`, for the parent's $(T, \dot T)$ read the same way",
       method=r"$R$ of a unit quaternion (modulo $|q|^2 - 1$), generic $p$, parent $(T, \dot T)$, axis $X$ (any "
              r"screw), $\dot\theta$, $\ddot\theta$: the four classical quantities minus those of the twist step reduce "
              r"to 0; a second stage that moves the origin (a prismatic or helical joint's own stage, $R = 1$, generic $p$) "
              r"likewise. Induction over the tree, the root being $(0, 0, -g, 0)$ read from $T = 0$, "
              r"$\dot T = (0, -g)$, makes the two forms of `rnea.inverse_dynamics` equal (dynamics:newton-euler reads "
              r"either).", uses=("dynamics:transports", "dynamics:newton-euler"), budget=2.0)
def classical_step():
    H, unit, q = _unit_pose("h")
    T, Td = _twist_pair("t")
    X = pz.twist("x")
    rate, accel = sp.symbols("thd thdd", real=True)
    w, v, wd, vd = T[:3, 0], T[3:, 0], Td[:3, 0], Td[3:, 0]
    parent_c = rnea.Classical(w, wd, vd + w.cross(v), rnea.Classical.turn(w, wd))
    for joint, rel, qs in ((_Stage(H), unit, q), (_Stage(se3.from_rp(sp.eye(3), pz.vector("e"))), None, ())):
        sp_child = rnea.Spatial(T, Td).child(joint, X, rate, accel, multibody.inline, 0)
        cl_child = parent_c.child(joint, X, rate, accel, multibody.inline, 0)
        Tc, Tdc = sp_child.T, sp_child.T_dot
        wc, vc, wdc, vdc = Tc[:3, 0], Tc[3:, 0], Tdc[:3, 0], Tdc[3:, 0]
        diff = [*(cl_child.w - wc), *(cl_child.w_dot - wdc), *(cl_child.a - (vdc + wc.cross(vc))),
                *(cl_child.U - rnea.Classical.turn(wc, wdc))]
        gens = [*qs, *joint.stages[0][1], *T, *Td, *X, rate, accel]
        Rg, *_ = ring(gens, QQ)
        if rel is None:
            _same_ring(Rg, diff, "classical step, moving origin")
        else:
            _zero_modulo_unit(Rg, diff, rel, "classical step through (R, p)")


def _same_ring(Rg, diff, what: str) -> None:
    if all(Rg(e) == 0 for e in diff):
        ck.require(True, what)
        return
    ck.require_zero(Matrix(diff), what)


def _axis_rotation(axis: int, c, s) -> Matrix:
    """The rotation about coordinate axis ``axis`` with cos, sin = (c, s) (modulo c² + s² − 1)."""
    R = sp.eye(3)
    i, j = [k for k in range(3) if k != axis]
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


@claim("dynamics:covariance",
       r"(lemma) the Lie bracket, the Newton–Euler wrench and the inertia rate are covariant: for a pose $H$, "
       r"$Ad_H\, ad_T Y = ad_{Ad_H T} Ad_H Y$, $Ad_{H^{-1}}^\top (G\dot T - ad_T^\top G T) = G' \dot T' - ad_{T'}^\top G' T'$ "
       r"and $Ad_{H^{-1}}^\top \dot G\, Ad_{H^{-1}} = \dot G'$ with $T' = Ad_H T$, $\dot T' = Ad_H \dot T$, "
       r"$G' = Ad_{H^{-1}}^\top G\, Ad_{H^{-1}}$",
       method=r"For $H$ a rotation about each coordinate axis ($(c, s)$ modulo $c^2 + s^2 - 1$) and a translation "
              r"(generic $p$), generic $T$, $\dot T$, $Y$, $(m, h, I)$: `spatial_inertia.ad_apply`, "
              r"`SpatialInertia.newton_euler` (twist form), `rate` and `transformed` on both sides; the differences "
              r"reduce to 0. These poses generate SE(3) (a rotation is a product of three about the axes, Euler's "
              r"angles; a pose a translation after a rotation), and each side is an action of the pose ($Ad$ a "
              r"homomorphism, dynamics:transports; inertias carried by congruence, dynamics:inertia-transform), so "
              r"the identities hold for every $H$.",
       uses=("dynamics:inertia-transform", "dynamics:newton-euler", "dynamics:inertia-rate", "dynamics:transports"),
       budget=2.0)
def covariance():
    c_, s_ = sp.symbols("c s", real=True)
    T, Td = _twist_pair("t")
    Y = pz.twist("y")
    G = _inertia("")
    p0 = pz.vector("p")
    Rg, *_ = ring([c_, s_, *p0, *T, *Td, *Y, *G.entries()], QQ)
    poses = [(se3.from_rp(_axis_rotation(k, c_, s_), sp.zeros(3, 1)), f"rotation about axis {k}") for k in range(3)]
    poses.append((se3.from_rp(sp.eye(3), p0), "translation"))
    for H, what in poses:
        R, p = se3.rotation(H), se3.translation(H)
        Ad, Adi = _adjoint_unit(H)
        Gp = G.transformed(R, p)
        checks = [*(Ad * ad_apply(T, Y) - ad_apply(Ad * T, Ad * Y)),
                  *(Adi.T * G.newton_euler(rnea.Spatial(T, Td)) - Gp.newton_euler(rnea.Spatial(Ad * T, Ad * Td))),
                  *(G.rate(T).transformed(R, p).matrix() - Gp.rate(Ad * T).matrix())]
        _zero_modulo_unit(Rg, checks, c_**2 + s_**2 - 1, f"bracket, Newton–Euler and rate covariant ({what})")


@claim("dynamics:frame-independence",
       r"the recursions give the same torques, mass matrix, Coriolis matrix and twist rates whether every link's "
       r"quantities are expressed in the link's own frame (the kernels) or in the root frame (the proofs of "
       r"dynamics:rnea-acceleration to dynamics:forward-inverse)",
       method=r"Induction over the tree. With $H_i$ link $i$'s pose, the root-frame quantities are $S_i = Ad_{H_i} X_i$, "
              r"$V_i = Ad_{H_i} T_i$, $\dot V_i = Ad_{H_i}\dot T_i$, $G_i^s = Ad_{H_i^{-1}}^\top G_i Ad_{H_i^{-1}}$, "
              r"wrenches $W_i^s = Ad_{H_i^{-1}}^\top W_i$; carrying from link to link is $Ad_{L_i^{\pm 1}}$ "
              r"(dynamics:transports, $H_i = H_{\lambda(i)} L_i$, $Ad$ a homomorphism), in the root frame the identity. "
              r"Outward, $T_i = Ad_{L_i^{-1}}T_\lambda + X_i\dot\theta$ maps to $V_i = V_\lambda + S_i\dot\theta$, and the "
              r"bracket term to $ad_{V_i} S_i\dot\theta$ (dynamics:covariance); inward the Newton–Euler wrench, the "
              r"composite inertias and their rates map likewise (dynamics:covariance, dynamics:inertia-transform), and "
              r"every torque or entry is a pairing $X_j^\top W = (Ad_{H_j} X_j)^\top (Ad_{H_j^{-1}}^\top W) = S_j^\top W^s$. "
              r"The classical form reads the same twists (dynamics:classical-step). Checked here on a 2-joint chain "
              r"with joints about $z$ ($(c_i, s_i)$ modulo $c_i^2 + s_i^2 - 1$), a translated and turned second joint "
              r"(a quarter turn about $x$) and symbolic inertias: `rnea.inverse_dynamics` in the links' frames equals the "
              r"root-frame run on $S_i$, $G_i^s$.",
       uses=("dynamics:transports", "dynamics:covariance", "dynamics:inertia-transform", "dynamics:classical-step"),
       budget=2.0)
def frame_independence():
    c1, s1, c2, s2 = sp.symbols("c1 s1 c2 s2", real=True)
    z = Matrix([0, 0, 1, 0, 0, 0])
    O1 = se3.from_rp(sp.eye(3), pz.vector("o"))
    O2 = se3.from_rp(Matrix([[1, 0, 0], [0, 0, -1], [0, 1, 0]]), pz.vector("r"))
    G = [_inertia("0"), _inertia("1")]
    qd, qdd, g = pz.vector("qd", 2), pz.vector("qdd", 2), pz.vector("g")
    th = sp.symbols("th0:2", real=True)
    bodies = (Body("b0", -1, O1, z, 0, G[0]), Body("b1", 0, O2, z, 1, G[1]))
    tree = RigidBodyTree(bodies, 2)
    joints = [multibody.JointMotion(O1, z, th[0], c1, s1), multibody.JointMotion(O2, z, th[1], c2, s2)]
    tau = rnea.inverse_dynamics(tree, joints, qd, qdd, g)
    H1 = joints[0].pose()
    H2 = H1 * joints[1].pose()
    S = [twist.adjoint(H1) * z, twist.adjoint(H2) * z]
    Gs = [G[0].transformed(se3.rotation(H1), se3.translation(H1)), G[1].transformed(se3.rotation(H2), se3.translation(H2))]
    root = RigidBodyTree(tuple(Body(b.name, b.parent, sp.eye(4), S[i], i, Gs[i]) for i, b in enumerate(bodies)), 2)
    tau_s = rnea.inverse_dynamics(root, [RootFrame()] * 2, qd, qdd, g)
    circles = [c1**2 + s1**2 - 1, c2**2 + s2**2 - 1]
    gens = [c1, s1, c2, s2, *pz.vector("o"), *pz.vector("r"), *G[0].entries(), *G[1].entries(), *qd, *qdd, *g, *th]
    Rg, *_ = ring(gens, QQ)
    _zero_modulo_unit(Rg, list(tau - tau_s), circles, "link frames = root frame")


# --- the bias acceleration of a frame -----------------------------------------------------------

@claim("dynamics:bias-acceleration",
       r"`rnea.bias_acceleration` gives, for a frame $F$ fixed to a link, $A_s = \dot J_s \dot q$ and "
       r"$A_b = \dot J_b\dot q$ (the rates of $F$'s spatial and body twists at $\ddot q = 0$) and the classical "
       r"acceleration $\ddot p$ of $F$'s origin in the root frame",
       method=r"On the generic 3-joint chain in the root frame, $F$ the last link's frame: $A_s - \sum_j D(S_j)\dot q_j$ "
              r"($J_s$'s columns are the $S_j$; $D$ the time derivative of the module docstring), $A_b - A_s$ and "
              r"$a - (\dot v_s + \omega_s \times v_s)$ are zero polynomials, with the outward and inward passes "
              r"meeting at each of the three joints (the joints after it summed in its frame). On the generic two-joint chain with $F$ at a "
              r"pose $H_F = (R, p)$ of the second link, meeting at either joint ($R$ of a unit quaternion, modulo $|q|^2 - 1$): $A_s - D(S)\dot q$, "
              r"$A_b - Ad_{H_F^{-1}} A_s$ and $a - (\dot v_s + \dot\omega_s\times p + \omega_s\times(v_s + "
              r"\omega_s\times p))$ ($\ddot p$ from $\dot p = v_s + \omega_s\times p$) reduce to 0.",
       uses=("dynamics:adjoint-rate", "dynamics:transports"), budget=2.0)
def bias_acceleration():
    c = _chain(3)
    rates = c._rates
    Js_rate = sp.zeros(6, 1)
    for j in c.path(2):
        Js_rate += Matrix([c.apply(rates, c.poly(x)).as_expr() for x in c.S[j]]) * c.qd[j]
    V = c.twist(2)
    # the passes meeting at each joint (in the root frame every joint shares its origin: 0 is the hub)
    for meet in (0, 1, 2):
        for at_joint in (False, True):
            As, Ab, a = rnea.bias_acceleration(c.tree, c.joints, c.qd, 2, sp.eye(4), meet=meet, at_joint=at_joint)
            where = f"meeting at {meet}, at_joint {at_joint}"
            _same(c, As, Js_rate, f"A_s = J̇_s q̇ ({where})")
            _same(c, Ab, As, f"A_b = A_s at the root frame ({where})")
            _same(c, a, As[3:, 0] + V[:3, 0].cross(V[3:, 0]), f"a = v̇ + ω × v at the root's origin ({where})")
    # F at a generic pose on a two-joint chain: the body quantities of F, and its origin's acceleration
    two = Chain((-1, 0))
    H, unit, q = _unit_pose("f")
    Rg, *_ = ring([*two._gens, *q, *se3.translation(H)], QQ)
    Js_rate = sp.zeros(6, 1)
    for j in (0, 1):
        Js_rate += Matrix([two.apply(two._rates, two.poly(x)).as_expr() for x in two.S[j]]) * two.qd[j]
    _, Adi = _adjoint_unit(H)
    V, p = two.twist(1), se3.translation(H)
    w, v = V[:3, 0], V[3:, 0]
    for meet, at_joint in ((0, False), (1, False), (1, True)):
        As, Ab, a = rnea.bias_acceleration(two.tree, two.joints, two.qd, 1, H, meet=meet, at_joint=at_joint)
        pdd = As[3:, 0] + As[:3, 0].cross(p) + w.cross(v + w.cross(p))
        _zero_modulo_unit(Rg, [*(As - Js_rate), *(Ab - Adi * As), *(a - pdd)], unit,
                          f"F at a pose H_F: A_s, A_b = Ad_{{H_F⁻¹}} A_s, a = p̈ (meeting at {meet}, at_joint {at_joint})")


@claim("dynamics:wrist-sum",
       r"(lemma) joints that turn about one point, summed in a frame at that point: for $U_j = (u_j, 0)$ and "
       r"$W_{<j} = \sum_{i<j} U_i$, $\sum_j ad_{T + W_{<j}} U_j = (\sum_j (\omega + w_{<j}) \times u_j,\ "
       r"v \times \sum_j u_j)$ for $T = (\omega, v)$: the linear part is one cross product "
       r"(`rnea.bias_acceleration`'s wrist)",
       method=r"Symbolic $\omega$, $v$ and three $u_j$: the difference of the two sides is the zero vector.",
       budget=2.0)
def wrist_sum():
    w, v = pz.vector("w"), pz.vector("v")
    us = [pz.vector(f"u{j}_") for j in range(3)]
    T = Matrix.vstack(w, v)
    lhs, W = sp.zeros(6, 1), sp.zeros(6, 1)
    ang, acc = sp.zeros(3, 1), sp.zeros(3, 1)
    for u in us:
        U = Matrix.vstack(u, sp.zeros(3, 1))
        lhs += ad_apply(T + W, U)
        ang += (w + acc).cross(u)
        W, acc = W + U, acc + u
    rhs = Matrix.vstack(ang, v.cross(acc))
    ck.require_equal((lhs - rhs).applyfunc(sp.expand), sp.zeros(6, 1), "Σ ad_{T + W_<j} U_j, linear part v × Σ u_j")


@claim("dynamics:offset-in-child",
       r"(lemma) a twist carried to a child through $L = (R, p)$ may cross the offset in the child's axes: "
       r"$Ad_{L^{-1}} T = (R^\top\omega,\ R^\top v + (R^\top\omega) \times (R^\top p))$ "
       r"(`rnea.SpatialOffsetInChild`, where $R^\top p$ is no denser than $p$)",
       method=r"$R$ of a unit quaternion (modulo $|q|^2 - 1$), generic $p$ and $T$: the class's carrying map, "
              r"with its offset rule forced, minus $Ad_{L^{-1}} T$ reduces to 0 ($R^\top (a \times b) = "
              r"R^\top a \times R^\top b$ for a rotation). Two joints whose $R^\top p$ is as sparse as $p$ (a quarter "
              r"turn about $y$, $p$ in the $xz$-plane; about $x$, $p$ on $y$): the rule takes this form there, and it "
              r"equals `multibody.twist_to_child`.",
       uses=("dynamics:transports",), budget=2.0)
def offset_in_child():
    H, unit, q = _unit_pose("h")
    T = pz.twist("t")
    Rg, *_ = ring([*q, *se3.translation(H), *T], QQ)
    mapped = rnea.SpatialOffsetInChild._to_child(_Stage(H), multibody.inline, 0)(T)
    Adi = _adjoint_unit(H)[1]
    _zero_modulo_unit(Rg, [sp.expand(e) for e in mapped - Adi * T], unit, "(Rᵀω, Rᵀv + Rᵀω × Rᵀp) = Ad_{L⁻¹} T")
    a, b = sp.symbols("a b", real=True)
    for R, p in ((Matrix([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]), Matrix([a, 0, b])),
                 (Matrix([[1, 0, 0], [0, 0, -1], [0, 1, 0]]), Matrix([0, a, 0]))):
        L = se3.from_rp(R, p)
        stage = _Stage(L)
        mapped = rnea.SpatialOffsetInChild._to_child(stage, multibody.inline, 0)
        ck.require(mapped != stage.twist_to_child, "the offset crossed in the child's axes where as sparse")
        ck.require_zero((mapped(T) - multibody.twist_to_child(L, T)).applyfunc(sp.expand), "and equal there")


@claim("dynamics:joint-point",
       r"(lemma) a child's twist taken at its joint's point $p$ (the parent's origin) in the child's axes: for "
       r"$L = (R, p)$ and $p' = R^\top p$, $Ad_{\mathrm{Trans}(p')} Ad_{L^{-1}} = Ad_{(R^\top, 0)}$ (a pure turn: "
       r"$(R^\top\omega, R^\top v)$) and $Ad_{\mathrm{Trans}(p')} X = (x, y + p' \times x)$; with "
       r"dynamics:covariance the child's rate there is $R^\top \dot T_\lambda + ad_{C} X' \dot\theta$, $C$ the "
       r"parent's twist so turned ($ad_{C + X'\dot\theta} X' = ad_C X'$) (`rnea.bias_acceleration`'s `at_joint`)",
       method=r"$R$ of a unit quaternion (modulo $|q|^2 - 1$), generic $p$, $T$, $X$: $Ad_{\mathrm{Trans}(R^\top p)} "
              r"Ad_{L^{-1}} T$ minus `rnea`'s turn of $T$, $Ad_{\mathrm{Trans}(p')} X - (x, y + p' \times x)$ and "
              r"$ad_{T + X} X - ad_T X$ reduce to 0.",
       uses=("dynamics:transports", "dynamics:covariance"), budget=2.0)
def joint_point():
    H, unit, q = _unit_pose("h")
    T, X = pz.twist("t"), pz.twist("x")
    R, p = se3.rotation(H), se3.translation(H)
    Rg, *_ = ring([*q, *p, *T, *X], QQ)
    Adi = _adjoint_unit(H)[1]
    shift = twist.adjoint(se3.from_rp(sp.eye(3), (R.T * p).applyfunc(sp.expand)))
    _zero_modulo_unit(Rg, [sp.expand(e) for e in shift * Adi * T - rnea._rotate_to_child(R, T)], unit,
                      "Ad_{Trans(Rᵀp)} Ad_{L⁻¹} T = (Rᵀω, Rᵀv)")
    pc = pz.vector("c")
    lhs = twist.adjoint(se3.from_rp(sp.eye(3), pc)) * X
    ck.require_zero((lhs - rnea._axis_at(X, pc)).applyfunc(sp.expand),
                    "Ad_{Trans(p')} X = (x, y + p' × x)")
    ck.require_zero((ad_apply(T + X, X) - ad_apply(T, X)).applyfunc(sp.expand), "ad_{T + X} X = ad_T X")


@claim("dynamics:axis-slide",
       r"(lemma) a body's frame slid by $t$ along its joint's axis leaves the motion of the tree unchanged: for "
       r"$X = (x, h x)$, $|x| = 1$, $D = \mathrm{Trans}(t x)$ commutes with $e^{[X]\theta}$, and "
       r"`multibody.slide_terms` is the translation of $D_\lambda^{-1} O D$ (whose rotation is $O$'s)",
       method=r"Symbolic unit $x$ ($|x|^2 - 1$), pitch $h$, $t$, $(c, s)$ ($c^2 + s^2 - 1$, a Gröbner basis with "
              r"the first: disjoint variables): $e^{[X]\theta} D - D e^{[X]\theta}$ of `chain.joint_exp` reduces to 0. "
              r"For a generic $O = (R, p)$ and parent slide $t_\lambda x_\lambda$: $D_\lambda^{-1} O D$ minus "
              r"$(R, \sum$ `slide_terms`$)$ is the zero matrix. So the slid joint's pose "
              r"$D_\lambda^{-1} O e^{[X]\theta} D = (D_\lambda^{-1} O D) e^{[X]\theta}$, the product of the slid poses "
              r"along a path telescopes to the original one times $D$ of the last body, which $F$'s slid pose "
              r"$D^{-1} H_F$ cancels (se3:associativity), and $Ad_{D^{-1}} X = X$: every pose, twist and rate of the "
              r"path and of $F$ is the same.",
       uses=("chain:joint-exp", "se3:associativity"))
def axis_slide():
    x, y, p = pz.vector("x"), pz.vector("xl"), pz.vector("p")
    h, t, tl, c_, s_, th = sp.symbols("h t t_l c s theta", real=True)
    X = Matrix.vstack(x, h * x)
    E = multibody.chain.joint_exp(X, th, c_, s_)
    D = se3.from_rp(sp.eye(3), t * x)
    Rg, *_ = ring([*x, c_, s_, h, t, th], QQ)
    _zero_modulo_unit(Rg, [sp.expand(e) for e in E * D - D * E], [x.dot(x) - 1, c_**2 + s_**2 - 1],
                      "exp([X]θ) Trans(t x) = Trans(t x) exp([X]θ)")
    R = Matrix(3, 3, sp.symbols("r0:9", real=True))
    O = se3.from_rp(R, p)
    slid = se3.inverse(se3.from_rp(sp.eye(3), tl * y)) * O * D
    terms = multibody.slide_terms(O, x, t, y, tl)
    ck.require_zero((slid - se3.from_rp(R, terms[0] + terms[1] + terms[2])).applyfunc(sp.expand),
                    "D_λ⁻¹ O D = (R_O, slide_terms)")


@claim("dynamics:turn-into-joint",
       r"(lemma) a frame turned by $\phi$ about its body's revolute joint axis is the same frame of a body whose "
       r"joint angle is $\theta + \phi$: for $X = (x, 0)$, $|x| = 1$, $e^{[X]\theta} e^{[X]\phi} = "
       r"e^{[X](\theta + \phi)}$, and $H_F = (R_F, p_F) = (R_F, 0)\,\mathrm{Trans}(R_F^\top p_F)$, as "
       r"`multibody.turn_into_joint` uses them",
       method=r"`chain.joint_exp` with $(c_1, s_1)$, $(c_2, s_2)$ and $(c_1c_2 - s_1s_2,\ s_1c_2 + c_1s_2)$ for the sum: the "
              r"product minus the sum's reduces to 0 modulo $|x|^2 - 1$, $c_i^2 + s_i^2 - 1$ (disjoint variables: a "
              r"Gröbner basis). $R_F$ of a unit quaternion, generic $p_F$: $(R_F, 0)\,\mathrm{Trans}(R_F^\top p_F) - "
              r"(R_F, p_F)$ reduces to 0 modulo $|q|^2 - 1$. That $R_F = e^{[X]\phi}$ is checked on the numbers before "
              r"the turn is moved.",
       uses=("chain:joint-exp",))
def turn_into_joint():
    x = pz.vector("x")
    c1, s1, c2, s2, t1, t2 = sp.symbols("c1 s1 c2 s2 theta1 theta2", real=True)
    X = Matrix.vstack(x, sp.zeros(3, 1))
    E = multibody.chain.joint_exp
    prod = E(X, t1, c1, s1) * E(X, t2, c2, s2) - E(X, t1 + t2, c1 * c2 - s1 * s2, s1 * c2 + c1 * s2)
    Rg, *_ = ring([*x, c1, s1, c2, s2, t1, t2], QQ)
    _zero_modulo_unit(Rg, [sp.expand(e) for e in prod], [x.dot(x) - 1, c1**2 + s1**2 - 1, c2**2 + s2**2 - 1],
                      "exp([X]θ) exp([X]φ) = exp([X](θ + φ))")
    H, unit, q = _unit_pose("f")
    R, p = se3.rotation(H), se3.translation(H)
    split = se3.from_rp(R, sp.zeros(3, 1)) * se3.from_rp(sp.eye(3), R.T * p) - H
    Rq, *_ = ring([*q, *p], QQ)
    _zero_modulo_unit(Rq, [sp.expand(e) for e in split], unit, "(R, p) = (R, 0) Trans(Rᵀ p)")


# --- regrouping: inertia a joint cannot move ------------------------------------------------------

@claim("dynamics:regrouping-invariant",
       r"(lemma) the part $\delta G$ of a link's inertia that `base_parameters.movable_part` takes satisfies "
       r"$\delta G X = 0$ and $ad_X^\top\delta G + \delta G\, ad_X = 0$ for its joint's axis $X$, so the joint's "
       r"motion neither moves it nor changes it: $Ad_{E^{-1}}^\top \delta G\, Ad_{E^{-1}} = \delta G$ for "
       r"$E = e^{[X]\theta}$",
       method=r"Symbolic $(m, h, I_o)$. Revolute $X = (\omega, 0)$, $|\omega|^2 - 1$: $\delta G$`.momentum`$(X)$, "
              r"$\delta G$`.rate`$(X)$ (which is $-ad_X^\top\delta G - \delta G\,ad_X$, dynamics:inertia-rate) and "
              r"$\delta G$`.transformed`$(E) - \delta G$ for `chain.joint_exp`$(X, \theta, c, s)$ reduce to 0 modulo "
              r"$|\omega|^2 - 1$, $c^2 + s^2 - 1$ (a Gröbner basis: coprime leading terms). Prismatic "
              r"$X = (0, y)$: the same, without relations.",
       uses=("dynamics:inertia-rate", "dynamics:inertia-transform", "chain:joint-exp"), budget=2.0)
def regrouping_invariant():
    G = _inertia("")
    w, y = pz.vector("w"), pz.vector("y")
    cs, th = sp.symbols("c s", real=True), sp.Symbol("theta", real=True)
    rels = [w.dot(w) - 1, cs[0]**2 + cs[1]**2 - 1]
    for X, relations, gens in ((Matrix.vstack(w, sp.zeros(3, 1)), rels, [*w, *cs]),
                               (Matrix.vstack(sp.zeros(3, 1), y), [], [])):
        d = base_parameters.movable_part(G, X)
        E = multibody.chain.joint_exp(X, th, *cs)
        moved = d.transformed(se3.rotation(E), se3.translation(E)).matrix() - d.matrix()
        checks = [*d.momentum(X), *d.rate(X).matrix(), *moved]
        Rg, *_ = ring([*w, *cs, *y, th, *G.entries()], QQ)
        if relations:
            _zero_modulo_unit(Rg, checks, relations, "revolute: δG X = 0, rate 0, E-invariant")
        else:
            _same_ring(Rg, checks, "prismatic: δG X = 0, rate 0, E-invariant")


@claim("dynamics:regrouping",
       r"`base_parameters.regroup` leaves the dynamics unchanged: the inverse dynamics and the mass matrix of the "
       r"regrouped tree (each link's movable part carried by its parent, dropped at the fixed base) are those of "
       r"the tree",
       method=r"On the generic 3-joint chain in the root frame, its origin on the regrouped joint's axis (w.l.o.g., "
              r"dynamics:frame-independence): the middle joint of three revolute $S_1 = (\omega, 0)$, $|\omega|^2 - 1$, "
              r"or prismatic $S_1 = (0, y)$, its part moved into link 0; and the first joint of two so, its part dropped; "
              r"the second moment each regrouped body keeps exactly is $\tfrac12\mathrm{tr}(I_o) 1 - I_o$ of its $I_o$. "
              r"`rnea.inverse_dynamics` (symbolic $\ddot q$) before minus after reduces to 0 modulo $|\omega|^2 - 1$ "
              r"(or is 0); so does the mass matrix, its $\ddot q$ part (dynamics:rnea-acceleration). Along a real tree the part is carried through the joint's constant origin only, which "
              r"dynamics:regrouping-invariant allows ($Ad_{L^{-1}}^\top\delta G Ad_{L^{-1}} = Ad_{O^{-1}}^\top\delta G Ad_{O^{-1}}$).",
       uses=("dynamics:regrouping-invariant", "dynamics:frame-independence", "dynamics:rnea-acceleration"), budget=2.0)
def regrouping():
    w, y = pz.vector("w"), pz.vector("y")
    cases = [(3, 1, Matrix.vstack(w, sp.zeros(3, 1)), w.dot(w) - 1), (3, 1, Matrix.vstack(sp.zeros(3, 1), y), None),
             (2, 0, Matrix.vstack(w, sp.zeros(3, 1)), w.dot(w) - 1), (2, 0, Matrix.vstack(sp.zeros(3, 1), y), None)]
    for N, k, S, relation in cases:
        base = _chain(N)
        bodies = list(base.tree.bodies)
        bodies[k] = Body(bodies[k].name, bodies[k].parent, sp.eye(4), S, k, bodies[k].inertia)
        tree = RigidBodyTree(tuple(bodies), N)
        grouped = base_parameters.regroup(tree)
        for b in grouped.bodies:  # the exactly kept second moment is the rotational inertia's
            G = b.inertia
            kept = G.second_moment()
            ck.require_equal(kept, SpatialInertia(G.mass, G.first_moment, G.rotational).second_moment(), "K kept")
        before, after = _rnea_tree(tree, base), _rnea_tree(grouped, base)
        Rg, *_ = ring([*base._gens, *w, *y], QQ)
        diff = [b_ - a_ for b_, a_ in zip(before, after)]
        what = f"joint {k} of {N} regrouped ({'revolute' if relation is not None else 'prismatic'})"
        if relation is None:
            _same_ring(Rg, diff, what)
        else:
            _zero_modulo_unit(Rg, diff, relation, what)


def _rnea_tree(tree: RigidBodyTree, c: Chain) -> Matrix:
    return rnea.inverse_dynamics(tree, c.joints, c.qd, c.qdd, c.g)
