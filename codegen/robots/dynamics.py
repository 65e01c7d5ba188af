"""A mechanism's dynamics kernels (``screwgen robot ... --dynamics``, DESIGN § Robot limits, inertials
and dynamics): ``inverse_dynamics``, ``mass_matrix``, ``bias_torque``, ``coriolis_matrix``,
``forward_dynamics``, and per requested frame F ``F_bias_acceleration`` and ``F_inverse_dynamics``
(the inverse dynamics with a wrench the robot exerts at F, as ``F_torques`` defines it); with
``--payload P`` the ``_payload`` variants, whose extra inputs are the payload's mass, centre of mass
and inertia about it, in P's axes.

The math is :mod:`screwgen.derivations.rnea`, ``crba``, ``coriolis``, ``forward_dynamics`` over the
mechanism's moving links with the links fixed to them lumped in (:func:`screwgen.derivations.inertia.of_mechanism`)
and the inertia each joint cannot move carried by its parent (:mod:`screwgen.derivations.base_parameters`:
the same dynamics, fewer operations). Every per-link result is a step (:mod:`screwgen.derivations.steps`),
so the code grows linearly with the number of links.
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from screwgen.derivations import base_parameters, coriolis, crba, forward_dynamics, inertia, rnea
from screwgen.derivations.jacobian_columns import dag_ops
from screwgen.derivations.mechanism import Mechanism
from screwgen.derivations.multibody import RigidBodyTree, from_moving, slid_along_axes, turn_into_joint
from screwgen.derivations.spatial_inertia import SpatialInertia
from screwgen.derivations.steps import Steps

from ..model.registry import Kernel, KernelSpec, declare
from ..model.types import Mat, Mat3, Scalar, Vec, Vec3, Vec6, Wrench

#: Claims the dynamics kernels rest on (screwgen.derivations.claims.dynamics).
CLAIMS_COMMON = ("dynamics:transports", "dynamics:covariance", "dynamics:frame-independence",
                 "dynamics:spatial-inertia", "dynamics:inertia-transform", "dynamics:regrouping")
CLAIMS_RNEA = CLAIMS_COMMON + ("dynamics:newton-euler", "dynamics:classical-step", "dynamics:rnea-acceleration",
                               "dynamics:rnea-gravity", "dynamics:bias")
CLAIMS_MASS = CLAIMS_COMMON + ("dynamics:kinetic-energy", "dynamics:rnea-acceleration")
CLAIMS_CORIOLIS = CLAIMS_COMMON + ("dynamics:inertia-rate", "dynamics:christoffel", "dynamics:skew", "dynamics:bias")
CLAIMS_FORWARD = CLAIMS_RNEA + CLAIMS_MASS[len(CLAIMS_COMMON):] + ("dynamics:ltdl", "dynamics:forward-inverse")
CLAIMS_BIAS_ACCELERATION = ("dynamics:transports", "dynamics:covariance", "dynamics:frame-independence",
                            "dynamics:adjoint-rate", "dynamics:bias-acceleration", "dynamics:axis-slide",
                            "dynamics:turn-into-joint", "dynamics:wrist-sum", "dynamics:offset-in-child",
                            "dynamics:joint-point")
CLAIMS_WRENCH = CLAIMS_RNEA + ("chain:torques",)


#: How a frame's path may be slid (:func:`.multibody.slid_along_axes`'s weight of the k-th of n offsets,
#: F's the n-th; None: the frames as they are): offsets weighed evenly, moved toward the tip (where the
#: twists are dense anyway), and that with F's offset costlier (it enters A_b and the point's
#: acceleration). Toward the root was tried: never fewer operations on UR5, Panda or Talos's arm.
#: How many frames before the default one (:func:`.rnea.meeting_frames`) the outward and inward
#: passes of F_bias_acceleration may meet at (each a candidate counted like the slides).
MEETINGS = 2
SLIDES = (None, lambda k, n: 1, lambda k, n: 2 - k / 16, lambda k, n: 2 - k / 16 + 2 * (k == n))


def tree_of(robot: Mechanism, regroup: bool = True, moving=None):
    """(the RigidBodyTree of the robot's moving links, its base parameters regrouped unless
    ``regroup`` is False, and :class:`.inertia.Moving`'s ``rides``: where each link is, (moving
    link, pose in it)). ``moving``: :func:`.inertia.of_mechanism`'s (tree, joints) if already built
    (the gravity kernels' model)."""
    m, joints = moving if moving is not None else inertia.of_mechanism(robot)
    tree = from_moving(m, joints)
    return (base_parameters.regroup(tree) if regroup else tree), m.rides


def with_payload(tree: RigidBodyTree, rides, link: int, m_p, c_p, I_p) -> RigidBodyTree:
    """The tree with a payload (mass m_p, centre of mass c_p and inertia I_p about it, in link's
    axes) carried by ``link``'s moving link (a payload fixed to the root moves nothing)."""
    k, H = rides[link]
    if k < 0:
        return tree
    I = sp.Matrix(3, 3, lambda r, c: I_p[min(r, c), max(r, c)])  # symmetric: the upper triangle
    G = SpatialInertia.from_com(m_p, c_p, I).transformed(H[:3, :3], H[:3, 3])
    bodies = list(tree.bodies)
    bodies[k] = replace(bodies[k], inertia=bodies[k].inertia + G)
    return RigidBodyTree(tuple(bodies), tree.n)


def _signed_atom(e: sp.Expr) -> bool:
    return e.is_Atom or (isinstance(e, sp.Mul) and len(e.args) == 2 and e.args[0] == -1 and e.args[1].is_Atom)


def _binder(steps: Steps):
    """A recursion's step: each entry bound to a step symbol, except an atom or a negated one (a
    transform with a signed permutation, a quarter turn, flips signs: bound, each flip would be a
    temporary and an operation; left as it is, the next sum absorbs it)."""
    def step(name: str, M: sp.Matrix) -> sp.Matrix:
        return sp.Matrix(M.rows, M.cols, [e if _signed_atom(e) else steps.bind(e) for e in M])
    return step


def kernels(robot: Mechanism, ids: dict[str, str], joint_vector, payload: str | None = None,
            moving=None) -> list[Kernel]:
    """The dynamics kernels of ``robot`` (module docstring) for the frames ``ids`` (name → identifier)
    and ``payload`` (a link name, or None); ``moving`` as :func:`tree_of` takes it."""
    n = robot.n
    tree, rides = tree_of(robot, moving=moving)
    Q, V = joint_vector, Vec(n)
    cache: dict[tuple, list] = {}

    def joints_at(q):
        key = tuple(q)
        if key not in cache:
            cache[key] = tree.motions(q)
        return cache[key]

    def steps():
        s = Steps()
        return s, _binder(s)

    specs: list[KernelSpec] = []

    def family(suffix: str, t_of, extra_in: tuple):
        """The five joint-space kernels over the tree ``t_of(*extra)``."""
        def inverse_dynamics(q, q_dot, q_ddot, g, *extra):
            s, step = steps()
            return s.result(rnea.inverse_dynamics(t_of(*extra), joints_at(q), q_dot, q_ddot, g, step=step))

        def mass_matrix(q, *extra):
            s, step = steps()
            return s.result(crba.mass_matrix(t_of(*extra), joints_at(q), step=step))

        def bias_torque(q, q_dot, g, *extra):
            s, step = steps()
            return s.result(rnea.inverse_dynamics(t_of(*extra), joints_at(q), q_dot, None, g, step=step))

        def coriolis_matrix(q, q_dot, *extra):
            s, step = steps()
            return s.result(coriolis.coriolis_matrix(t_of(*extra), joints_at(q), q_dot, step=step))

        def forward(q, q_dot, tau, g, *extra):
            s, step = steps()
            return s.result(forward_dynamics.forward_dynamics(t_of(*extra), joints_at(q), q_dot, tau, g, step=step))

        what = " with the payload" if suffix else ""
        specs.extend([
            KernelSpec(f"inverse_dynamics{suffix}", (("q", Q), ("q_dot", V), ("q_ddot", V), ("g", Vec3), *extra_in),
                       (("tau", Vec(n)),), inverse_dynamics,
                       f"Joint torques tau = M(q) q_ddot + C(q, q_dot) q_dot + tau_g(q){what} (recursive Newton-Euler), "
                       "g the acceleration of gravity in the root frame, order JOINTS.", "eq:4.10", CLAIMS_RNEA),
            KernelSpec(f"mass_matrix{suffix}", (("q", Q), *extra_in),
                       (("M", Mat(n, n)),), mass_matrix,
                       f"Joint-space mass matrix M(q){what} (composite rigid bodies), full and symmetric, "
                       "row-major, order JOINTS.", "eq:4.10", CLAIMS_MASS),
            KernelSpec(f"bias_torque{suffix}", (("q", Q), ("q_dot", V), ("g", Vec3), *extra_in),
                       (("tau", Vec(n)),), bias_torque,
                       f"Bias torque C(q, q_dot) q_dot + tau_g(q){what}: the inverse dynamics at q_ddot = 0.",
                       "eq:4.10", CLAIMS_RNEA),
            KernelSpec(f"coriolis_matrix{suffix}", (("q", Q), ("q_dot", V), *extra_in),
                       (("C", Mat(n, n)),), coriolis_matrix,
                       f"Coriolis matrix C(q, q_dot){what} of the Christoffel symbols (M_dot - 2C skew, "
                       "C(q, x) y = C(q, y) x), row-major, order JOINTS.", "eq:4.10", CLAIMS_CORIOLIS),
            KernelSpec(f"forward_dynamics{suffix}", (("q", Q), ("q_dot", V), ("tau", V), ("g", Vec3), *extra_in),
                       (("q_ddot", Vec(n)),), forward,
                       f"Joint accelerations q_ddot = M(q)^-1 (tau - C q_dot - tau_g){what} (M = L^T D L solved), "
                       "order JOINTS.", "eq:4.10", CLAIMS_FORWARD),
        ])

    family("", lambda: tree, ())
    if payload is not None:
        carrier = robot.link_index(payload)

        def with_p(m_p, c_p, I_p):
            return with_payload(tree, rides, carrier, m_p, c_p, I_p)

        family("_payload", with_p, (("m_p", Scalar), ("c_p", Vec3), ("I_p", Mat3)))
    for fname, ident in ids.items():
        k, H = rides[robot.link_index(fname)]
        specs.extend(_frame_specs(tree, joints_at, steps, fname, ident, k, H, Q, V))
    return [declare(s) for s in specs]


def _frame_specs(tree, joints_at, steps, fname: str, ident: str, k: int, H, Q, V) -> list[KernelSpec]:
    n = tree.n

    def bias_acceleration(q, q_dot):
        s, step = steps()
        if k < 0:  # a frame fixed to the root never accelerates
            z = sp.zeros(6, 1)
            return s.result(z, z, sp.zeros(3, 1))
        # The path's frames slid along their joints' axes (fewer nonzero offsets, the same motion of
        # F) or kept (SLIDES): whichever leaves the fewest distinct operations (a count of
        # expressions, the same on every machine; ties to the first).
        joints, path = joints_at(q), tree.path(k)
        joints, H_F0 = turn_into_joint(joints, k, tree.axis(k), H)
        best = None
        for weight in SLIDES:
            js, H_F = (joints, H_F0) if weight is None else slid_along_axes(tree, joints, path, H_F0, weight)
            for meet in rnea.meeting_frames(tree, js, k, MEETINGS):
                for at_joint in (False, True):
                    s, step = steps()
                    out = rnea.bias_acceleration(tree, js, q_dot, k, H_F, step=step, meet=meet, at_joint=at_joint)
                    ops = dag_ops([e for _, e in s.definitions] + [e for M in out for e in M])
                    if best is None or ops < best[0]:
                        best = (ops, s, out)
        _, s, out = best
        return s.result(*out)

    def inverse_dynamics_wrench(q, q_dot, q_ddot, g, W_b):
        s, step = steps()
        wrenches = () if k < 0 else ((k, H, W_b),)
        return s.result(rnea.inverse_dynamics(tree, joints_at(q), q_dot, q_ddot, g, wrenches, step=step))

    return [
        KernelSpec(f"{ident}_bias_acceleration", (("q", Q), ("q_dot", V)),
                   (("A_s", Vec6), ("A_b", Vec6), ("a", Vec3)), bias_acceleration,
                   f"Frame {fname} at q_ddot = 0: A_s = J_s_dot q_dot, the rate of its spatial twist (H_dot H^-1 = "
                   f"(J_s q_dot)~), A_b = J_b_dot q_dot, the rate of its body twist (H^-1 H_dot = (J_b q_dot)~), "
                   "both (w, v); a, the classical acceleration of its origin in the root frame (what "
                   "operational-space control uses; not the linear part of A_s or A_b).", "eq:4.8",
                   CLAIMS_BIAS_ACCELERATION),
        KernelSpec(f"{ident}_inverse_dynamics", (("q", Q), ("q_dot", V), ("q_ddot", V), ("g", Vec3), ("W_b", Wrench)),
                   (("tau", Vec(n)),), inverse_dynamics_wrench,
                   f"Joint torques for q_ddot while the robot exerts the wrench W_b = (tau, F) at frame {fname} "
                   f"(about its origin, in its axes): inverse_dynamics + J_b^T W_b, as {ident}_torques defines it.",
                   "eq:4.10", CLAIMS_WRENCH),
    ]


__all__ = ["CLAIMS_RNEA", "CLAIMS_MASS", "CLAIMS_CORIOLIS", "CLAIMS_FORWARD", "CLAIMS_BIAS_ACCELERATION",
           "tree_of", "with_payload", "kernels"]
