"""A mechanism's gravity kernels (``--gravity``, ``--payload FRAME``; DESIGN § Robot limits, inertials
and dynamics): ``gravity_torque`` (q, g) → τ_g, ``potential_energy`` (q, g) → U, ``com`` (q) → c, J_c,
and with a payload frame ``gravity_torque_payload`` and ``potential_energy_payload`` (q, g, m_p, c_p).

The math is :mod:`screwgen.derivations.gravity` (the barycentric recursion) over the moving links of
:mod:`screwgen.derivations.inertia` (fixed links lumped in); g is an input, the acceleration of
gravity in the root frame.
"""
from __future__ import annotations

import sympy as sp

from screwgen.derivations import chain, gravity, inertia
from screwgen.derivations.mechanism import Mechanism
from screwgen.derivations.tree import Tree

from ..registry import Kernel, kernel
from ..types import Mat, Scalar, Vec, Vec3
from .common import RobotError

#: Claims the gravity kernels rest on (screwgen.derivations.claims.gravity and the chapter's).
CLAIMS_INERTIA = ("inertia:urdf-frame", "inertia:lump")
CLAIMS_TORQUE = CLAIMS_INERTIA + ("gravity:torque-sum", "gravity:barycentric-step", "gravity:barycentric",
                                  "gravity:gradient", "chain:joint-exp", "eq:4.10", "power:invariance")
CLAIMS_ENERGY = CLAIMS_INERTIA + ("gravity:barycentric", "gravity:gradient")
CLAIMS_COM = CLAIMS_ENERGY + ("chain:joint-poe", "chain:jacobian-space")
CLAIMS_PAYLOAD = ("gravity:payload",)


def _declare(name: str, func, annotations: dict, doc: str, outputs: tuple[str, ...], equation: str,
             claims: tuple[str, ...]) -> Kernel:
    func.__name__ = func.__qualname__ = name
    func.__annotations__ = annotations
    func.__doc__ = doc
    return kernel(name, outputs=outputs, equation=equation, claims=claims)(func)


class Model:
    """The moving links of a mechanism with their lumped bodies, and the recursion per set of
    symbols (shared by the kernels)."""

    def __init__(self, mech: Mechanism, payload: str | None = None, frames: str = "cheapest"):
        self.mech, self.frames = mech, frames
        self.tree, self.joints = inertia.of_mechanism(mech)
        self.payload = None if payload is None else mech.link_index(payload)
        if self.payload is not None and self.tree.rides[self.payload][0] < 0:
            raise RobotError(f"robot {mech.name}: --payload {payload}: that frame is fixed to the root link, so on "
                             "a fixed base a payload there loads no joint; name a link that moves")
        self.coordinates = [(j.coordinate, j.scale) for j in self.joints]
        self._cache: dict = {}

    @property
    def mass(self) -> sp.Expr:
        """The mass of the moving links (the root's group excluded)."""
        return sum((b.mass for b in self.tree.bodies), sp.Integer(0))

    def motions(self, q) -> list[sp.Matrix]:
        return [chain.joint_exp(j.axis, j.scale * q[j.coordinate] + j.offset) for j in self.joints]

    def barycentric(self, q, m_p=None, c_p=None) -> gravity.Barycentric:
        key = (tuple(q), m_p, None if c_p is None else tuple(c_p))
        if key not in self._cache:
            loads = []
            if m_p is not None:
                load = gravity.payload(self.tree, self.payload, m_p, c_p)
                loads = [load] if load is not None else []
            self._cache[key] = gravity.Barycentric(self.tree, self.motions(q), loads)
        return self._cache[key]

    def torque(self, q, g, m_p=None, c_p=None) -> sp.Matrix:
        b = self.barycentric(q, m_p, c_p)
        return gravity.coordinate_torques(self.mech.n, self.coordinates, b.torques(g, self.frames))

    def energy(self, q, g, m_p=None, c_p=None) -> sp.Expr:
        return self.barycentric(q, m_p, c_p).potential_energy(g)

    def com(self, q) -> tuple[sp.Matrix, sp.Matrix]:
        M = self.mass
        if M == 0:
            raise RobotError(f"robot {self.mech.name}: its moving links have no mass, so no centre of mass "
                             "(give the links <inertial> elements)")
        b = self.barycentric(q)
        t = Tree(self.mech, q)
        poses = [t.poses[j.child] for j in self.joints]
        axes = [t.space_axis(j.child) for j in self.joints]
        return b.first_moment() / M, gravity.com_jacobian(self.mech.n, b, poses, axes, self.coordinates)


def kernels(mech: Mechanism, payload: str | None = None, frames: str = "cheapest") -> list[Kernel]:
    """gravity_torque, potential_energy, com, and with ``payload`` (a link's name) their payload
    variants, of ``mech``. ``frames`` is the recursion's choice of frame per joint
    (:meth:`.gravity.Barycentric.torques`; the tests try each)."""
    n = mech.n
    model = Model(mech, payload, frames)
    Q = Vec(n)
    out = []

    def gravity_torque(q, g):
        return model.torque(q, g)

    def potential_energy(q, g):
        return model.energy(q, g)

    def com(q):
        return model.com(q)

    out.append(_declare("gravity_torque", gravity_torque, {"q": Q, "g": Vec3, "return": Vec(n)},
                        "Joint torques tau_g = dU/dq = -sum_i J_ci^T m_i g that hold the robot still against "
                        "gravity g (the acceleration of gravity in the root frame, e.g. (0, 0, -9.81)): "
                        "M(q) q_ddot + C q_dot + tau_g = tau.", ("tau_g",), "Prop. 6", CLAIMS_TORQUE))
    out.append(_declare("potential_energy", potential_energy, {"q": Q, "g": Vec3, "return": Scalar},
                        "Potential energy U = -sum_i m_i g . c_i of the moving links in gravity g (zero at the "
                        "root frame's origin).", ("U",), "Prop. 6", CLAIMS_ENERGY))
    out.append(_declare("com", com, {"q": Q, "return": tuple[Vec3, Mat(3, n)]},
                        "Centre of mass c of the moving links in the root frame and its Jacobian J_c = dc/dq "
                        "(one column per coordinate of JOINTS).", ("c", "J_c"), "eq:4.8", CLAIMS_COM))
    if payload is not None:
        def gravity_torque_payload(q, g, m_p, c_p):
            return model.torque(q, g, m_p, c_p)

        def potential_energy_payload(q, g, m_p, c_p):
            return model.energy(q, g, m_p, c_p)

        ann = {"q": Q, "g": Vec3, "m_p": Scalar, "c_p": Vec3}
        out.append(_declare("gravity_torque_payload", gravity_torque_payload, {**ann, "return": Vec(n)},
                            f"gravity_torque with a payload: a point mass m_p at c_p (in the axes and from the "
                            f"origin of frame {payload}); m_p = 0 gives gravity_torque's torques.",
                            ("tau_g",), "Prop. 6", CLAIMS_TORQUE + CLAIMS_PAYLOAD))
        out.append(_declare("potential_energy_payload", potential_energy_payload, {**ann, "return": Scalar},
                            f"potential_energy with a payload: a point mass m_p at c_p (in the axes and from the "
                            f"origin of frame {payload}).", ("U",), "Prop. 6", CLAIMS_ENERGY + CLAIMS_PAYLOAD))
    return out
