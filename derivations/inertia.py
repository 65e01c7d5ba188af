r"""The inertia of a rigid body: its mass, its centre of mass and its rotational inertia about it.

A link is "a compact volume of point masses, all of which have fixed relative distances" (the
chapter's section 4, line 9). What the dynamics of a link need from those point masses are three
moments: the mass m = ∫ dm, the centre of mass c = (1/m) ∫ r dm and the rotational inertia about
it, I_c = ∫ (|r − c|² E − (r − c)(r − c)ᵀ) dm (E the identity), all in the link's frame Ψi and its
axes. :class:`Inertial` holds them; everything here is a function of those three.

URDF writes an ``<inertial>`` as ``<origin xyz rpy>``, ``<mass value>`` and ``<inertia ixx … izz>``:
the tensor is about the centre of mass, in the axes of the inertial frame (the link frame rotated
by rpy), and xyz is the centre of mass in the link frame (urdfdom's ``Inertial``; not rotated).
:func:`from_urdf` turns that into the link's axes: I_c = R I Rᵀ, R the rpy rotation (claim
``inertia:urdf-frame``).

Moving a body rigidly (:func:`transform`): seen from another frame Ψj, with H_i^j = [[R, p], [0, 1]]
(eq. 4.4), the body has the same mass, its centre of mass at R c + p (eq. 4.4 on the point) and its
rotational inertia R I_c Rᵀ. Two bodies fixed to each other are one (:func:`lump`): mass
m_a + m_b, centre of mass the mass-weighted mean, and about it the sum of each body's inertia moved
to the common centre by the parallel-axis theorem (:func:`parallel_axis`), I_c = Σ (I_k − m_k
(c̃_k − c̃)²) (claim ``inertia:lump``: the union's three moments).

A body is physical when its point masses are: m ≥ 0 and the second moment of its mass about the
centre of mass, Σ = ∫ (r − c)(r − c)ᵀ dm = ½ tr(I_c) E − I_c, is positive semidefinite. Σ ⪰ 0 is
the triangle inequality of the principal moments (Σ's eigenvalues are (I₂ + I₃ − I₁)/2, …), and it
implies I_c ⪰ 0 (I_c = tr(Σ) E − Σ). :func:`physical_violations` names the rule a tensor breaks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp

from . import se3, so3

Matrix = sp.Matrix


@dataclass(frozen=True)
class Inertial:
    """A rigid body's mass m, centre of mass c (3×1, in the frame's coordinates) and rotational
    inertia I (3×3, symmetric, about c, in the frame's axes)."""

    mass: sp.Expr
    com: Matrix
    inertia: Matrix

    @property
    def first_moment(self) -> Matrix:
        """h = m c, the first moment of the mass about the frame's origin."""
        return self.mass * self.com


def of_points(masses, points) -> Inertial:
    """The three moments of a finite set of point masses m_k at x_k (the definition): m = Σ m_k,
    c = Σ m_k x_k / m, I = Σ m_k (|x_k − c|² E − (x_k − c)(x_k − c)ᵀ). The claims' reference for
    a body; m must not be 0."""
    m = sum(masses, sp.Integer(0))
    c = sum((mk * Matrix(x) for mk, x in zip(masses, points)), sp.zeros(3, 1)) / m
    I = sp.zeros(3, 3)
    for mk, x in zip(masses, points):
        d = Matrix(x) - c
        I += mk * (d.dot(d) * sp.eye(3) - d * d.T)
    return Inertial(m, c, I)


def zero() -> Inertial:
    """The empty body (a massless link): m = 0, c = 0, I = 0; lumping it changes nothing."""
    return Inertial(sp.Integer(0), sp.zeros(3, 1), sp.zeros(3, 3))


def point_mass(m, c: Matrix) -> Inertial:
    """A point mass m at c: no rotational inertia about itself (a payload held at c)."""
    return Inertial(sp.sympify(m), Matrix(c), sp.zeros(3, 3))


def tensor(ixx, ixy, ixz, iyy, iyz, izz) -> Matrix:
    """The symmetric 3×3 tensor of URDF's six numbers (``<inertia ixx ixy ixz iyy iyz izz>``,
    the products of inertia as URDF writes them: I_xy is the (0, 1) and (1, 0) entry)."""
    return Matrix([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def rotate(R: Matrix, I: Matrix) -> Matrix:
    """R I Rᵀ: a rotational inertia written in axes rotated by R, in the unrotated axes.

    With r' = R r for the points' coordinates, ∫ (|r'|² E − r' r'ᵀ) dm = R (∫ (|r|² E − r rᵀ) dm) Rᵀ."""
    return R * I * R.T


def from_urdf(mass, xyz: Matrix, R: Matrix, I_inertial: Matrix) -> Inertial:
    """The body of a URDF ``<inertial>`` in the link's frame: mass as given, the centre of mass at
    ``xyz`` (the inertial origin's translation, not rotated), the tensor I (about the centre of mass,
    in the inertial frame's axes, R = the origin's rpy rotation) as R I Rᵀ in the link's axes
    (claim ``inertia:urdf-frame``)."""
    return Inertial(sp.sympify(mass), Matrix(xyz), rotate(R, I_inertial))


def transform(H: Matrix, body: Inertial) -> Inertial:
    """The body seen from frame Ψj, H = H_i^j (eq. 4.4): mass m, centre of mass R c + p, inertia
    R I Rᵀ."""
    R = se3.rotation(H)
    return Inertial(body.mass, se3.act(H, body.com), rotate(R, body.inertia))


def parallel_axis(m, d: Matrix, I_c: Matrix) -> Matrix:
    """The rotational inertia about the point −d from the centre of mass (so that the centre of mass
    is at d from it): I_c + m (|d|² E − d dᵀ) = I_c − m d̃ d̃ (Huygens–Steiner)."""
    D = so3.hat(d)
    return I_c - m * D * D


def about_origin(body: Inertial) -> Matrix:
    """I_o, the rotational inertia about the frame's origin: the parallel-axis theorem with d = c."""
    return parallel_axis(body.mass, body.com, body.inertia)


def lump(a: Inertial, b: Inertial) -> Inertial:
    """The union of two bodies given in the same frame (claim ``inertia:lump``): mass m = m_a + m_b,
    centre of mass (m_a c_a + m_b c_b) / m, inertia Σ_k I_k − m_k (c̃_k − c̃)² about it (each body's
    moved to the common centre of mass by :func:`parallel_axis`).

    A massless body adds nothing (a zero mass is exact here: a link without ``<inertial>``); two
    massless bodies lump to the zero body."""
    if a.mass == 0 and a.inertia == sp.zeros(3, 3):
        return b
    if b.mass == 0 and b.inertia == sp.zeros(3, 3):
        return a
    m = a.mass + b.mass
    if m == 0:
        return Inertial(sp.Integer(0), sp.zeros(3, 1), a.inertia + b.inertia)
    c = (a.first_moment + b.first_moment) / m
    I_c = parallel_axis(a.mass, a.com - c, a.inertia) + parallel_axis(b.mass, b.com - c, b.inertia)
    return Inertial(m, c, I_c)


def spatial_inertia(body: Inertial) -> Matrix:
    """G (6×6), the spatial inertia about the frame's origin for twists (ω, v) (Prop. 5):
    G = [[I_o, m c̃], [−m c̃, m E]], so that the momentum is G T and the kinetic energy ½ Tᵀ G T
    (with p = m (v + ω × c), L_o = I_o ω + m c × v)."""
    m, C = body.mass, so3.hat(body.com)
    G = sp.zeros(6, 6)
    G[:3, :3] = about_origin(body)
    G[:3, 3:] = m * C
    G[3:, :3] = -m * C
    G[3:, 3:] = m * sp.eye(3)
    return G


def second_moment(I_c: Matrix) -> Matrix:
    """Σ = ∫ (r − c)(r − c)ᵀ dm = ½ tr(I_c) E − I_c: the mass's second moment about its centre, from
    the rotational inertia (I_c = tr(Σ) E − Σ)."""
    return sp.Rational(1, 2) * I_c.trace() * sp.eye(3) - I_c


# ------------------------------------------------------------------------------------------------
# physical validity, on numbers (a reader's check; the link's name is the caller's)
# ------------------------------------------------------------------------------------------------

#: Relative tolerance of the semidefiniteness checks, against the largest moment: a URDF prints
#: its tensor to 6–9 significant digits, so a flat plate's I₁ + I₂ = I₃, exact in CAD, may come out
#: a few parts in 10⁷ short; a tensor that breaks a rule by more than this is no rounding.
PSD_TOLERANCE = 1e-6


def _principal_minors(S: list[list[float]]) -> list[float]:
    """The seven principal minors of a symmetric 3×3 (three diagonal entries, three 2×2, the
    determinant): all ≥ 0 exactly when S ⪰ 0."""
    (a, b, c), (_, d, e), (_, _, f) = S
    return [a, d, f, a * d - b * b, a * f - c * c, d * f - e * e,
            a * (d * f - e * e) - b * (b * f - c * e) + c * (b * e - c * d)]


def _psd(S: list[list[float]], scale: float) -> bool:
    """S ⪰ 0 up to the tolerance: its eigenvalues ≥ −PSD_TOLERANCE · scale (by the principal minors
    of S + PSD_TOLERANCE · scale · E, each ≥ 0 exactly when that shifted matrix is ⪰ 0)."""
    eps = PSD_TOLERANCE * scale
    shifted = [[S[i][j] + (eps if i == j else 0.0) for j in range(3)] for i in range(3)]
    return all(m >= 0 for m in _principal_minors(shifted))


def physical_violations(mass: float, I: list[list[float]]) -> list[str]:
    """The physical rules a body with this mass and rotational inertia about its centre of mass
    (numbers, 3×3 nested lists) breaks, as short phrases; empty when it is physical:

    - the mass is finite and ≥ 0;
    - the tensor's entries are finite and it is symmetric;
    - the tensor is positive semidefinite;
    - its principal moments satisfy the triangle inequality (I₁ + I₂ ≥ I₃ for every order), i.e.
      the second moment ½ tr(I) E − I is positive semidefinite.

    Semidefiniteness is checked up to :data:`PSD_TOLERANCE` times the largest diagonal entry."""
    out = []
    if not math.isfinite(mass):
        out.append(f"the mass {mass!r} is not finite")
    elif mass < 0:
        out.append(f"the mass {mass!r} is negative")
    flat = [x for row in I for x in row]
    if not all(math.isfinite(x) for x in flat):
        return out + ["the inertia tensor has an entry that is not finite"]
    scale = max([abs(x) for x in flat] + [0.0])
    if any(abs(I[i][j] - I[j][i]) > PSD_TOLERANCE * scale for i in range(3) for j in range(i)):
        out.append("the inertia tensor is not symmetric")
        return out
    if not _psd(I, scale):
        out.append("the inertia tensor is not positive semidefinite")
    else:
        half = 0.5 * (I[0][0] + I[1][1] + I[2][2])
        S = [[(half if i == j else 0.0) - I[i][j] for j in range(3)] for i in range(3)]
        if not _psd(S, scale):
            out.append("the principal moments break the triangle inequality (I1 + I2 >= I3)")
    return out


# ------------------------------------------------------------------------------------------------
# a tree's moving links, each with the bodies fixed to it
# ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Moving:
    """A kinematic tree seen by its moving joints. Joint k carries moving link k: ``parents[k]`` is
    the moving joint whose link carries it (earlier in the list) or −1 for the root, ``origins[k]``
    the pose of joint k's frame in that link's frame (the fixed joints between them composed in),
    ``axes[k]`` its unit screw axis X = (ω, v) in its own frame, and ``bodies[k]`` the body of link k
    with every link fixed to it lumped in, in link k's frame. ``root`` is the body of the root link
    and the links fixed to it, which never moves on a fixed base. ``rides[i]`` says where link i of
    the original tree is: (k, H) with k its moving link (−1: fixed to the root) and H the pose of
    link i's frame in link k's frame."""

    parents: tuple[int, ...]
    origins: tuple[Matrix, ...]
    axes: tuple[Matrix, ...]
    bodies: tuple[Inertial, ...]
    root: Inertial
    rides: tuple[tuple[int, Matrix], ...]

    @property
    def n(self) -> int:
        return len(self.parents)

    def children(self, k: int) -> list[int]:
        return [j for j, p in enumerate(self.parents) if p == k]


def moving(parents, origins, axes, bodies) -> Moving:
    """The moving links of a tree, fixed links lumped into the moving link they ride on.

    Links are in tree order, link 0 the root: for i ≥ 1, ``parents[i]`` is its parent link,
    ``origins[i]`` the joint origin (the pose of the joint frame in the parent's frame), ``axes[i]``
    the joint's unit screw axis in its frame or None for a fixed joint, ``bodies[i]`` the link's
    :class:`Inertial` or None (no ``<inertial>``); index 0 of ``parents``, ``origins`` and ``axes``
    is not read. A fixed link's frame stays where it is; its body moves into its moving link's
    frame (:func:`transform`) and is lumped there (:func:`lump`, claim ``inertia:lump``)."""
    rides: list[tuple[int, Matrix]] = [(-1, sp.eye(4))]
    m_parents, m_origins, m_axes = [], [], []
    lumped: list[Inertial] = []
    root = bodies[0] if bodies and bodies[0] is not None else zero()
    for i in range(1, len(parents)):
        k, H = rides[parents[i]]
        H_i = H * origins[i] if H != sp.eye(4) else Matrix(origins[i])  # se3.compose
        if axes[i] is None:
            rides.append((k, H_i))
            body = bodies[i]
            if body is not None:
                moved = transform(H_i, body)
                if k < 0:
                    root = lump(root, moved)
                else:
                    lumped[k] = lump(lumped[k], moved)
            continue
        m_parents.append(k)
        m_origins.append(H_i)
        m_axes.append(Matrix(axes[i]))
        lumped.append(bodies[i] if bodies[i] is not None else zero())
        rides.append((len(m_parents) - 1, sp.eye(4)))
    return Moving(tuple(m_parents), tuple(m_origins), tuple(m_axes), tuple(lumped), root, tuple(rides))


def exact(x: float) -> sp.Expr:
    """A description's number as a SymPy constant: an integer exactly (so that 0 and ±1 fold), any
    other double as the Float of the same value."""
    return sp.Integer(int(x)) if x == int(x) else sp.Float(x, 17)


def of_description(inertial) -> Inertial:
    """The body of a :class:`.mechanism.Inertial` (floats as read: mass, centre of mass, the tensor in
    the axes ``axes``) in the link's frame, R I Rᵀ (:func:`from_urdf`); None for None."""
    if inertial is None:
        return None
    R = Matrix(3, 3, [exact(x) for row in inertial.axes for x in row])
    I = Matrix(3, 3, [exact(x) for row in inertial.inertia for x in row])
    return from_urdf(exact(inertial.mass), Matrix([exact(x) for x in inertial.com]), R, I)


def of_mechanism(mech) -> tuple[Moving, tuple]:
    """The moving links of a :class:`.mechanism.Mechanism` (:func:`moving`) and its moving joints in
    the same order (each carries its coordinate: θ = scale q_k + offset)."""
    joints = mech.joints
    axes = [None] + [j.axis if j.coordinate is not None else None for j in joints[1:]]
    tree = moving([-1] + [j.parent for j in joints[1:]], [None] + [j.origin for j in joints[1:]], axes,
                  [of_description(mech.inertial(i)) for i in range(len(mech.links))])
    return tree, tuple(j for j in joints[1:] if j.coordinate is not None)


__all__ = ["Inertial", "of_points", "zero", "point_mass", "tensor", "rotate", "from_urdf", "transform", "parallel_axis",
           "about_origin", "lump", "spatial_inertia", "second_moment", "PSD_TOLERANCE", "physical_violations",
           "Moving", "moving", "exact", "of_description", "of_mechanism"]
