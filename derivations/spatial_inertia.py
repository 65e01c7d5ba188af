r"""The spatial inertia of a rigid body: the map from its twist to its momentum, in the chapter's
twist order (ω, v) and wrench order (τ, F).

A body with mass m, centre of mass c and rotational inertia I_c about c (all in the axes of a frame
Ψ fixed to it, c measured from Ψ's origin) has, in Ψ, the spatial inertia

    G = [[I_o, h̃], [h̃ᵀ, m 1]],   h = m c (the first moment),   I_o = I_c + m c̃ c̃ᵀ (about Ψ's origin),

so that its momentum is G T = (I_o ω + h × v, m v + ω × h) (angular about Ψ's origin, linear) and
its kinetic energy ½ Tᵀ G T, for its twist T = (ω, v) in Ψ (the body twist of Prop. 5). The ten
numbers (m, h, I_o) are what the recursions carry: a sum of bodies is the sum of their parameters,
and a change of frame (below) keeps the form.

Change of frame. The momentum is a wrench (a row, eq. 4.10) and the twist a twist (eq. 4.8): with
H = H_Ψ^Φ (Ψ's pose in Φ) the body's twist in Φ is Ad_H T and its momentum in Φ is Ad_{H⁻¹}ᵀ G T,
so G^Φ = Ad_{H⁻¹}ᵀ G Ad_{H⁻¹}. Blockwise, with R, p of H and a = R h:

    m^Φ = m,   h^Φ = a + m p,   I_o^Φ = R I_o Rᵀ + 2 (a·p) 1 − (p aᵀ + a pᵀ) + m (|p|² 1 − p pᵀ)

(the parallel-axis theorem with rotation, in the parameters the recursions carry; claim
``dynamics:inertia-transform``). The newton–euler wrench of the body in its own frame,
G Ṫ − ad_Tᵀ G T (claim ``dynamics:newton-euler``), is evaluated in the form

    τ = I_o ω̇ + ω × (I_o ω) + h × a_c,   F = m a_c + ω̇ × h + ω × (ω × h),   a_c = v̇ + ω × v,

(a_c is the classical acceleration of Ψ's origin, in Ψ's axes), about two thirds of the operations
of the matrix form: v × v = 0 and the Jacobi identity are used once here rather than never by CSE.

Ψ is the link's own frame (the child frame of the joint that carries it) in the robot recursions.
The rotational-inertia model itself (mass, centre of mass, inertia about it, the URDF frame change,
lumping) is :mod:`.inertia`'s; :meth:`SpatialInertia.from_com` builds the ten parameters from it.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import so3
from .chain import product as _mul

Matrix = sp.Matrix


def dot(a: Matrix, b: Matrix) -> sp.Expr:
    """a · b as the one sum of the products of the entries (SymPy's ``Matrix.dot`` forms a matrix
    product, with an assumption query per entry: most of a recursion's derivation time)."""
    return sp.Add(*[x * y for x, y in zip(a, b)])


def _sym(entries) -> Matrix:
    """A symmetric 3×3 from its six entries (xx, xy, xz, yy, yz, zz)."""
    xx, xy, xz, yy, yz, zz = entries
    return Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def _upper(M: Matrix) -> tuple:
    return (M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2], M[2, 2])


@dataclass(frozen=True)
class SpatialInertia:
    """(m, h, I_o) of a body in a frame Ψ: mass, first moment h = m c, rotational inertia about Ψ's
    origin in Ψ's axes (symmetric; stored whole, its upper triangle is what is computed)."""

    mass: sp.Expr
    first_moment: Matrix  # 3×1
    rotational: Matrix  # 3×3 symmetric
    #: K, when it is known exactly (:mod:`.base_parameters` clears entries of it: recomputing it from
    #: I_o in floating point would leave a rounding residue where the entry is exactly 0)
    moment: Matrix | None = None

    @classmethod
    def from_com(cls, mass, com: Matrix, inertia_com: Matrix) -> "SpatialInertia":
        """From the mass m, centre of mass c and inertia I_c about c (Ψ's axes):
        h = m c, I_o = I_c + m (|c|² 1 − c cᵀ) (the parallel-axis theorem, c̃ c̃ᵀ = |c|² 1 − c cᵀ)."""
        c = Matrix(com)
        m = sp.sympify(mass)
        I = Matrix(inertia_com)
        cc = dot(c, c)
        Io = _sym([I[i, j] + m * ((cc if i == j else 0) - c[i] * c[j])
                   for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))])
        return cls(m, m * c, Io)

    @classmethod
    def zero(cls) -> "SpatialInertia":
        return cls(sp.Integer(0), sp.zeros(3, 1), sp.zeros(3, 3))

    def matrix(self) -> Matrix:
        """G = [[I_o, h̃], [h̃ᵀ, m 1]] (6×6, symmetric)."""
        G = sp.zeros(6, 6)
        H = so3.hat(self.first_moment)
        G[:3, :3] = self.rotational
        G[:3, 3:] = H
        G[3:, :3] = H.T
        G[3:, 3:] = self.mass * sp.eye(3)
        return G

    def momentum(self, T: Matrix) -> Matrix:
        """G T = (I_o ω + h × v, m v + ω × h), blockwise (equal to ``matrix() * T``)."""
        w, v = T[:3, 0], T[3:, 0]
        h = self.first_moment
        return Matrix.vstack(_mul(self.rotational, w) + h.cross(v), self.mass * v + w.cross(h))

    def second_moment(self) -> Matrix:
        """K = Σ m r rᵀ about Ψ's origin: I_o = tr(K) 1 − K, so K = ½ tr(I_o) 1 − I_o (or the exact
        ``moment`` when one is given)."""
        if self.moment is not None:
            return self.moment
        I = self.rotational
        t = (I[0, 0] + I[1, 1] + I[2, 2]) / 2
        return _sym([(t - I[i, j]) if i == j else -I[i, j]
                     for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))])

    def newton_euler(self, motion, step=None) -> Matrix:
        """G Ṫ − ad_Tᵀ G T, the wrench (τ, F) that moves the body with twist T and twist rate Ṫ
        (both in Ψ), in the module docstring's form. ``motion`` is a :class:`.rnea.Classical`
        (ω, ω̇, a = v̇ + ω × v, U = ω̇~ + ω̃²) or a :class:`.rnea.Spatial` (T, Ṫ), from which those
        are formed. ``step`` (a recursion's step, :mod:`.multibody`) binds a and U, which several
        products read: a constant times a sum would otherwise be distributed into each of them."""
        if hasattr(motion, "T"):
            T, Td = motion.T, motion.T_dot
            w, wd = T[:3, 0], Td[:3, 0]
            a, U = Td[3:, 0] + w.cross(T[3:, 0]), so3.hat(wd) + _mul(so3.hat(w), so3.hat(w))
            if step is not None:
                a, U = step("ac", a), step("U", U)
        else:
            a, U = motion.a, motion.U
        h, m = self.first_moment, self.mass
        K = self.second_moment()
        UK = _mul(U, K)
        tau = Matrix([UK[2, 1] - UK[1, 2], UK[0, 2] - UK[2, 0], UK[1, 0] - UK[0, 1]]) + h.cross(a)
        F = m * a + _mul(U, h)
        return Matrix.vstack(tau, F)

    def rate(self, T: Matrix) -> "SpatialInertia":
        """The rate of the body's inertia seen from a frame in which the body moves with twist T:
        d/dt (Ad^{-T} G Ad^{-1}) = −ad_Tᵀ G − G ad_T, which keeps the form (m, h, I) with
        ṁ = 0, ḣ = ω × h + m v, İ = ω̃ I − I ω̃ − (ṽ h̃ + h̃ ṽ) (claim ``dynamics:inertia-rate``)."""
        w, v = T[:3, 0], T[3:, 0]
        h, I, m = self.first_moment, self.rotational, self.mass
        WI = _mul(so3.hat(w), I)
        vh = dot(v, h)

        def entry(i, j):  # ω̃I − Iω̃ = ω̃I + (ω̃I)ᵀ; ṽh̃ + h̃ṽ = v hᵀ + h vᵀ − 2 (v·h) 1
            e = WI[i, j] + WI[j, i] - (v[i] * h[j] + h[i] * v[j])
            return e + 2 * vh if i == j else e

        Id = _sym([entry(i, j) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))])
        return SpatialInertia(sp.Integer(0), w.cross(h) + m * v, Id)

    def kinetic_energy(self, T: Matrix) -> sp.Expr:
        """½ Tᵀ G T."""
        return sp.Rational(1, 2) * dot(T, self.momentum(T))

    def __add__(self, other: "SpatialInertia") -> "SpatialInertia":
        """Two bodies in the same frame: the parameters add."""
        return SpatialInertia(self.mass + other.mass, self.first_moment + other.first_moment,
                              self.rotational + other.rotational)

    def transformed(self, R: Matrix, p: Matrix) -> "SpatialInertia":
        """The same body's parameters in Φ, for Ψ's pose (R, p) in Φ (module docstring):
        G^Φ = Ad_{H⁻¹}ᵀ G Ad_{H⁻¹}."""
        m = self.mass
        a = _mul(R, self.first_moment)
        RI = _mul(R, self.rotational)
        ap = dot(a, p)
        pp = dot(p, p)

        def entry(i, j):
            e = sum(RI[i, k] * R[j, k] for k in range(3)) - (p[i] * a[j] + a[i] * p[j]) - m * p[i] * p[j]
            return e + 2 * ap + m * pp if i == j else e

        Io = _sym([entry(i, j) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))])
        return SpatialInertia(m, a + m * p, Io)

    def rotated(self, R: Matrix) -> "SpatialInertia":
        """:meth:`transformed` with p = 0: (m, R h, R I_o Rᵀ)."""
        RI = _mul(R, self.rotational)
        Io = _sym([sum(RI[i, k] * R[j, k] for k in range(3))
                   for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))])
        return SpatialInertia(self.mass, _mul(R, self.first_moment), Io)

    def entries(self) -> list:
        """The ten parameters (m, h, upper triangle of I_o): what a recursion step carries."""
        return [self.mass, *self.first_moment, *_upper(self.rotational)]

    @classmethod
    def from_entries(cls, e) -> "SpatialInertia":
        e = list(e)
        return cls(e[0], Matrix(e[1:4]), _sym(e[4:10]))


def ad(T: Matrix) -> Matrix:
    """ad_T = [[ω̃, 0], [ṽ, ω̃]] (6×6): ad_T Y = (ω × Y_ω, v × Y_ω + ω × Y_v)."""
    A = sp.zeros(6, 6)
    W = so3.hat(T[:3, 0])
    A[:3, :3] = W
    A[3:, 3:] = W
    A[3:, :3] = so3.hat(T[3:, 0])
    return A


def ad_apply(T: Matrix, Y: Matrix) -> Matrix:
    """ad_T Y = (ω × Y_ω, v × Y_ω + ω × Y_v), the Lie bracket of twists, blockwise."""
    w, v = T[:3, 0], T[3:, 0]
    yw, yv = Y[:3, 0], Y[3:, 0]
    return Matrix.vstack(w.cross(yw), v.cross(yw) + w.cross(yv))


def ad_dual_apply(T: Matrix, W: Matrix) -> Matrix:
    """−ad_Tᵀ W = (ω × τ + v × F, ω × F) for a wrench W = (τ, F): the rate of a momentum W carried
    along with twist T (Featherstone's T ×* W), blockwise."""
    w, v = T[:3, 0], T[3:, 0]
    tau, F = W[:3, 0], W[3:, 0]
    return Matrix.vstack(w.cross(tau) + v.cross(F), w.cross(F))


__all__ = ["SpatialInertia", "dot", "ad", "ad_apply", "ad_dual_apply"]
