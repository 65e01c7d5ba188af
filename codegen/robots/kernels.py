"""A mechanism's kernels: ``fk`` and, per requested frame F, ``F_pose``, ``F_jacobians``,
``F_twists`` and ``F_torques`` (DESIGN § Robot chains), declared in the kernel registry like the
chapter's. The math is :mod:`screwgen.derivations.tree` over :mod:`screwgen.derivations.chain`.

On request ``tick``, the requested frames' poses and Jacobians in one kernel (:mod:`.tick`). The
(cos, sin) variants ``K_cs`` of these and the gravity and dynamics kernels are added by
:func:`screwgen.codegen.robots.robot.from_mechanism` on request (:func:`.cos_sin.variants`). Both are
built from the kernels' specifications, whatever the kernels are.
"""
from __future__ import annotations

import sympy as sp

from screwgen.derivations import chain
from screwgen.derivations.mechanism import Mechanism
from screwgen.derivations.steps import Steps
from screwgen.derivations.tree import Tree

from ..model.registry import Kernel, KernelSpec, declare
from ..model.types import SE3, JointVector, Mat, Poses, Shape, Twist, Vec, Wrench
from . import cos_sin
from .common import RobotError, identifier
from .tick import tick_spec

#: Claims each robot kernel rests on (screwgen.derivations.claims.chain and the chapter's).
CLAIMS_POSE = ("chain:joint-poe", "eq:4.5")
CLAIMS_JACOBIAN = CLAIMS_POSE + ("chain:jacobian-space", "chain:jacobian-body", "chain:tip-column", "chain:lever",
                                 "eq:4.8")
CLAIMS_TORQUE = CLAIMS_JACOBIAN + ("chain:torques", "power:invariance")


def _frame_functions(tree_for, link: int):
    """The derivations of one frame's kernels (their parameters are the kernels' arguments)."""
    def pose(q):
        t = tree_for(q)
        return t.steps.result(t.poses[link])

    def jacobians(q):
        t = tree_for(q)
        return t.steps.result(*t.jacobians(link))

    def twists(q, q_dot):
        t = tree_for(q)
        _, J_s, J_b = t.jacobians(link)
        return t.steps.result(*chain.twists(J_s, J_b, q_dot))

    def torques(q, W_b):
        t = tree_for(q)
        _, _, J_b = t.jacobians(link)
        return t.steps.result(chain.torques(J_b, W_b))

    return pose, jacobians, twists, torques


def kernels(robot: Mechanism, frames: list[str], cs: bool = False,
            tick: bool = False) -> tuple[list[Kernel], dict[str, str]]:
    """The robot's kernels (``fk`` then, per frame, pose, jacobians, twists, torques; ``tick`` if
    asked; then, if ``cs``, ``cos_sin`` and every kernel's ``_cs`` variant when the mechanism allows
    them, :func:`.cos_sin.refusal`) and the frame name → identifier map."""
    if robot.n == 0:
        raise RobotError(f"robot {robot.name}: no movable joints (every joint is fixed): each link's pose is a "
                         "constant and there is no q for kernels to take; nothing to generate")
    if not frames:
        leaves = robot.tips()
        raise RobotError(f"robot {robot.name}: name at least one frame: --frame LINK, any link, as often as "
                         f"needed; the links at the tips of the tree are {', '.join(leaves[:20])}"
                         + (f" and {len(leaves) - 20} more" if len(leaves) > 20 else ""))
    taken = {"fk"}
    ids: dict[str, str] = {}
    for f in frames:
        robot.link_index(f)
        if f in ids:
            raise RobotError(f"robot {robot.name}: frame {f!r} requested twice")
        ids[f] = identifier(f, taken, robot.name, robot.links)
    cache: dict[tuple, Tree] = {}

    def tree_for(q) -> Tree:
        key = tuple(q)
        if key not in cache:
            cache[key] = Tree(robot, q, Steps())  # the kernels share its steps
        return cache[key]

    n, L = robot.n, len(robot.listed)
    Q = joint_vector(robot)
    specs: list[KernelSpec] = []
    members: list[tuple[str, KernelSpec]] = []  # what tick returns

    def fk(q):
        t = tree_for(q)
        return t.steps.result(sp.Matrix.vstack(*[t.poses[i] for i in robot.listed]))

    specs.append(KernelSpec("fk", (("q", Q),), (("H", Poses(L)),), fk,
                            f"Poses of the {L} links in the root frame, in the order LINKS, at q (order JOINTS).",
                            "eq:4.5", CLAIMS_POSE))
    for fname, ident in ids.items():
        pose, jacobians, twists, torques = _frame_functions(tree_for, robot.link_index(fname))
        specs.append(KernelSpec(f"{ident}_pose", (("q", Q),), (("H", SE3),), pose,
                                f"Pose H of frame {fname} in the root frame at q (order JOINTS).", "eq:4.5",
                                CLAIMS_POSE))
        specs.append(KernelSpec(f"{ident}_jacobians", (("q", Q),), (("H", SE3), ("J_s", Mat(6, n)), ("J_b", Mat(6, n))),
                                jacobians,
                                f"Pose H of frame {fname}, spatial Jacobian J_s (H_dot H^-1 = (J_s q_dot)~) and "
                                f"body Jacobian J_b (H^-1 H_dot = (J_b q_dot)~); rows (w, v), one column per "
                                "coordinate of JOINTS.", "eq:4.8", CLAIMS_JACOBIAN))
        members.append((ident, specs[-1]))
        specs.append(KernelSpec(f"{ident}_twists", (("q", Q), ("q_dot", Vec(n))), (("T_s", Twist), ("T_b", Twist)),
                                twists,
                                f"Spatial twist T_s = J_s q_dot (from H_dot H^-1) and body twist T_b = J_b q_dot "
                                f"(from H^-1 H_dot) of frame {fname}, order (w, v).", "Prop. 5", CLAIMS_JACOBIAN))
        specs.append(KernelSpec(f"{ident}_torques", (("q", Q), ("W_b", Wrench)), (("tau", Vec(n)),), torques,
                                f"Joint torques tau = J_b^T W_b with which the robot exerts the wrench W_b = (tau, F) "
                                f"(about the origin of frame {fname}, in its axes); = J_s^T W_s.", "Prop. 6",
                                CLAIMS_TORQUE))
    if tick:
        specs.append(tick_spec(members))
    ks = [declare(s) for s in specs]
    return ks + (cos_sin.variants(robot, ks, cos_sin.scope(robot, [robot.link_index(f) for f in ids]))
                 if cs else []), ids


def joint_vector(robot: Mechanism) -> Shape:
    """The type of the robot's q: n coordinates, each within its sampling range."""
    ranges = robot.sampling_ranges()
    return JointVector(robot.n, [lo for lo, _ in ranges], [hi for _, hi in ranges], f"Joints{robot.n}")
