"""A mechanism's kernels: ``fk`` and, per requested frame F, ``F_pose``, ``F_jacobians``,
``F_twists`` and ``F_torques`` (DESIGN § Robot chains), declared in the kernel registry like the
chapter's. The math is :mod:`screwgen.derivations.tree` over :mod:`screwgen.derivations.chain`.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from screwgen.derivations import chain
from screwgen.derivations.mechanism import Mechanism
from screwgen.derivations.tree import Tree

from ..registry import Kernel, kernel
from ..types import SE3, Mat, Shape, Vec, Vec6
from .common import RobotError, identifier

#: Claims each robot kernel rests on (screwgen.derivations.claims.chain and the chapter's).
CLAIMS_POSE = ("chain:joint-poe", "eq:4.5")
CLAIMS_JACOBIAN = CLAIMS_POSE + ("chain:jacobian-space", "chain:jacobian-body", "eq:4.8")
CLAIMS_TORQUE = CLAIMS_JACOBIAN + ("chain:torques", "power:invariance")


def _pose_stack(count: int) -> Shape:
    """count 4x4 poses stacked (4·count rows), each last row fixed (0, 0, 0, 1); NumPy (count, 4, 4)."""
    fixed = tuple((4 * i + 3, c, v) for i in range(count) for c, v in enumerate((0, 0, 0, 1)))
    return _Stack(f"SE3x{count}", 4 * count, 4, fixed, count=count)


@dataclass(frozen=True)
class _Stack(Shape):
    count: int = 1

    @property
    def numpy_shape(self) -> tuple[int, ...]:
        return (self.count, 4, 4)

    @property
    def text(self) -> str:
        return f"{self.count} poses 4x4 one after the other, row-major, each last row fixed (0 0 0 1)"


def _declare(name: str, func, annotations: dict, doc: str, outputs: tuple[str, ...], equation: str,
             claims: tuple[str, ...]) -> Kernel:
    func.__name__ = func.__qualname__ = name
    func.__annotations__ = annotations
    func.__doc__ = doc
    return kernel(name, outputs=outputs, equation=equation, claims=claims)(func)


def _frame_functions(tree_for, link: int):
    """The derivations of one frame's kernels (their parameters are the kernels' arguments)."""
    def pose(q):
        return tree_for(q).poses[link]

    def jacobians(q):
        return tree_for(q).jacobians(link)

    def twists(q, q_dot):
        _, J_s, J_b = tree_for(q).jacobians(link)
        return chain.twists(J_s, J_b, q_dot)

    def torques(q, W_b):
        _, _, J_b = tree_for(q).jacobians(link)
        return chain.torques(J_b, W_b)

    return pose, jacobians, twists, torques


def kernels(robot: Mechanism, frames: list[str]) -> tuple[list[Kernel], dict[str, str]]:
    """The robot's kernels (``fk`` then, per frame, pose, jacobians, twists, torques) and the
    frame name → identifier map."""
    if not frames:
        parents = {j.parent for j in robot.joints if j is not None}
        leaves = [ln for i, ln in enumerate(robot.links) if i not in parents]
        raise RobotError(f"robot {robot.name}: name at least one frame: --frame LINK, any link, as often as "
                         f"needed; the links at the tips of the tree are {', '.join(leaves[:20])}"
                         + (f" and {len(leaves) - 20} more" if len(leaves) > 20 else ""))
    taken = {"fk"}
    ids: dict[str, str] = {}
    for f in frames:
        robot.link_index(f)
        if f in ids:
            raise RobotError(f"robot {robot.name}: frame {f!r} requested twice")
        ids[f] = identifier(f, taken)
    cache: dict[tuple, Tree] = {}

    def tree_for(q) -> Tree:
        key = tuple(q)
        if key not in cache:
            cache[key] = Tree(robot, q)
        return cache[key]

    n, L = robot.n, len(robot.listed)
    Q = Vec(n)
    out: list[Kernel] = []

    def fk(q):
        c = tree_for(q)
        return sp.Matrix.vstack(*[c.poses[i] for i in robot.listed])

    out.append(_declare("fk", fk, {"q": Q, "return": _pose_stack(L)},
                        f"Poses of the {L} links in the root frame, in the order LINKS, at q (order JOINTS).",
                        ("H",), "eq:4.5", CLAIMS_POSE))
    for fname, ident in ids.items():
        pose, jacobians, twists, torques = _frame_functions(tree_for, robot.link_index(fname))
        out.append(_declare(f"{ident}_pose", pose, {"q": Q, "return": SE3},
                            f"Pose H of frame {fname} in the root frame at q (order JOINTS).",
                            ("H",), "eq:4.5", CLAIMS_POSE))
        out.append(_declare(f"{ident}_jacobians", jacobians,
                            {"q": Q, "return": tuple[SE3, Mat(6, n), Mat(6, n)]},
                            f"Pose H of frame {fname}, spatial Jacobian J_s (H_dot H^-1 = (J_s q_dot)~) and "
                            f"body Jacobian J_b (H^-1 H_dot = (J_b q_dot)~); rows (w, v), one column per "
                            "coordinate of JOINTS.", ("H", "J_s", "J_b"), "eq:4.8", CLAIMS_JACOBIAN))
        out.append(_declare(f"{ident}_twists", twists, {"q": Q, "q_dot": Q, "return": tuple[Vec6, Vec6]},
                            f"Spatial twist T_s = J_s q_dot (from H_dot H^-1) and body twist T_b = J_b q_dot "
                            f"(from H^-1 H_dot) of frame {fname}, order (w, v).",
                            ("T_s", "T_b"), "Prop. 5", CLAIMS_JACOBIAN))
        out.append(_declare(f"{ident}_torques", torques, {"q": Q, "W_b": Vec6, "return": Vec(n)},
                            f"Joint torques tau = J_b^T W_b with which the robot exerts the wrench W_b = (tau, F) "
                            f"(about the origin of frame {fname}, in its axes); = J_s^T W_s.",
                            ("tau",), "Prop. 6", CLAIMS_TORQUE))
    return out, ids
