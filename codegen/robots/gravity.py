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
from screwgen.derivations.steps import Steps

from ..model.registry import Kernel, KernelSpec, declare
from ..model.types import Mat, Scalar, Vec, Vec3
from .common import RobotError
from .kernels import joint_vector

#: Claims the gravity kernels rest on (screwgen.derivations.claims.gravity and the chapter's).
CLAIMS_INERTIA = ("inertia:urdf-frame", "inertia:lump")
CLAIMS_TORQUE = CLAIMS_INERTIA + ("gravity:torque-sum", "gravity:barycentric-step", "gravity:barycentric",
                                  "gravity:gradient", "chain:joint-exp", "eq:4.10", "power:invariance")
CLAIMS_ENERGY = CLAIMS_INERTIA + ("gravity:barycentric", "gravity:gradient")
CLAIMS_COM = CLAIMS_ENERGY + ("chain:joint-exp",)
CLAIMS_PAYLOAD = ("gravity:payload",)


class Model:
    """The moving links of a mechanism with their lumped bodies, and the recursion per set of
    symbols (shared by the kernels), built as steps (:mod:`screwgen.derivations.steps`): each
    link's subtree first moment, each joint's g and rotation bound once, so no expression is deeper
    than one joint's step whatever the depth of the tree."""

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
            steps = Steps()
            self._cache[key] = steps, gravity.Barycentric(self.tree, self.motions(q), loads,
                                                          lambda name, v: steps.bind(v))
        return self._cache[key]

    def torque(self, q, g, m_p=None, c_p=None):
        steps, b = self.barycentric(q, m_p, c_p)
        return steps.result(gravity.coordinate_torques(self.mech.n, self.coordinates, b.torques(g, self.frames)))

    def energy(self, q, g, m_p=None, c_p=None):
        steps, b = self.barycentric(q, m_p, c_p)
        return steps.result(b.potential_energy(g))

    def com(self, q):
        M = self.mass
        if M == 0:
            raise RobotError(f"robot {self.mech.name}: its moving links have no mass, so no centre of mass "
                             "(give the links <inertial> elements)")
        steps, b = self.barycentric(q)
        return steps.result(b.first_moment() / M, gravity.com_jacobian(self.mech.n, b, self.coordinates))


def kernels(mech: Mechanism, payload: str | None = None, frames: str = "cheapest",
            model: Model | None = None) -> list[Kernel]:
    """gravity_torque, potential_energy, com, and with ``payload`` (a link's name) their payload
    variants, of ``mech``. ``frames`` is the recursion's choice of frame per joint
    (:meth:`.gravity.Barycentric.torques`; the tests try each)."""
    n = mech.n
    model = model or Model(mech, payload, frames)
    Q = joint_vector(mech)

    def gravity_torque(q, g):
        return model.torque(q, g)

    def potential_energy(q, g):
        return model.energy(q, g)

    def com(q):
        return model.com(q)

    specs = [
        KernelSpec("gravity_torque", (("q", Q), ("g", Vec3)), (("tau_g", Vec(n)),), gravity_torque,
                   "Joint torques tau_g = dU/dq = -sum_i J_ci^T m_i g that hold the robot still against gravity g "
                   "(the acceleration of gravity in the root frame, e.g. (0, 0, -9.81)): "
                   "M(q) q_ddot + C q_dot + tau_g = tau.", "Prop. 6", CLAIMS_TORQUE),
        KernelSpec("potential_energy", (("q", Q), ("g", Vec3)), (("U", Scalar),), potential_energy,
                   "Potential energy U = -sum_i m_i g . c_i of the moving links in gravity g (zero at the root "
                   "frame's origin).", "Prop. 6", CLAIMS_ENERGY),
        KernelSpec("com", (("q", Q),), (("c", Vec3), ("J_c", Mat(3, n))), com,
                   "Centre of mass c of the moving links in the root frame and its Jacobian J_c = dc/dq (one "
                   "column per coordinate of JOINTS).", "eq:4.8", CLAIMS_COM),
    ]
    if payload is not None:
        def gravity_torque_payload(q, g, m_p, c_p):
            return model.torque(q, g, m_p, c_p)

        def potential_energy_payload(q, g, m_p, c_p):
            return model.energy(q, g, m_p, c_p)

        ins = (("q", Q), ("g", Vec3), ("m_p", Scalar), ("c_p", Vec3))
        specs.append(KernelSpec("gravity_torque_payload", ins, (("tau_g", Vec(n)),), gravity_torque_payload,
                                f"gravity_torque with a payload: a point mass m_p at c_p (in the axes and from the "
                                f"origin of frame {payload}); m_p = 0 gives gravity_torque's torques.", "Prop. 6",
                                CLAIMS_TORQUE + CLAIMS_PAYLOAD))
        specs.append(KernelSpec("potential_energy_payload", ins, (("U", Scalar),), potential_energy_payload,
                                f"potential_energy with a payload: a point mass m_p at c_p (in the axes and from the "
                                f"origin of frame {payload}).", "Prop. 6", CLAIMS_ENERGY + CLAIMS_PAYLOAD))
    return [declare(sp_) for sp_ in specs]


def _number(x) -> float:
    return float(sp.Float(x, 17))


def publish(model: Model, payload: str | None = None) -> tuple[tuple, list[str]]:
    """(constants, notes) for the generated files: ``MASS`` (the moving links' mass), ``INERTIALS``
    (per moving link after lumping, in its frame: (link, mass, centre of mass, 3×3 inertia about it))
    and what a reader of the header needs to know: g an input, the root's group unused, the payload."""
    mech, tree = model.mech, model.tree
    links = [mech.links[j.child] for j in model.joints]
    inertials = tuple((link, _number(b.mass), tuple(_number(x) for x in b.com),
                       tuple(tuple(_number(b.inertia[i, k]) for k in range(3)) for i in range(3)))
                      for link, b in zip(links, tree.bodies))
    mass = _number(model.mass)
    notes = [f"Gravity: g is an input, the acceleration of gravity in the root frame ({mech.links[0]}'s), e.g. "
             "(0, 0, -9.81) when its z axis points up. MASS = sum of the moving links' masses (kg).",
             "INERTIALS (per moving link, its fixed children lumped in; in the link's frame): link, mass, centre of "
             "mass, rotational inertia about it:"]
    for link, m, c, I in inertials:
        notes.append(f"  {link}: {m!r}, ({', '.join(map(repr, c))}), ({'; '.join(', '.join(map(repr, r)) for r in I)})")
    root = tree.root
    if root.mass != 0 or root.inertia != sp.zeros(3, 3):
        fixed = [mech.links[i] for i, (k, _) in enumerate(tree.rides) if k < 0 and i > 0
                 and mech.inertial(i) is not None]
        with_ = f" with the links fixed to it ({', '.join(fixed)})" if fixed else ""
        notes.append(f"The root link {mech.links[0]}'s inertia{with_}, {_number(root.mass)!r} kg, is unused: on a "
                     "fixed base it never moves.")
    if payload is not None:
        k = tree.rides[mech.link_index(payload)][0]
        notes.append(f"Payload (the _payload kernels): a point mass m_p at c_p, in the axes and from the origin of "
                     f"frame {payload} (which moves with link {links[k]}).")
    return (("MASS", mass), ("INERTIALS", inertials)), notes
