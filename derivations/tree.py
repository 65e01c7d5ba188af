r"""A mechanism's tree evaluated on symbols: every link's pose and the joints' screw axes.

For joint coordinates q (a column of symbols, or any expressions), each link's pose in the root
frame composes along the tree, H_child = H_parent O exp([X] θ) with θ = a q_k + b (:mod:`.chain`,
eq. 4.5 and claim ``chain:joint-poe``); the space axis of a joint is Ad_{H_parent O} X and a
frame's Jacobians collect them per coordinate (claims ``chain:jacobian-space``,
``chain:jacobian-body``, eq. 4.8). Evaluated once per set of symbols and shared by the kernels.

Built as steps (:mod:`.steps`), the way a hand-written recursion is: each joint's local transform
O exp([X] θ), each link's pose and each joint's space axis is bound to new symbols once, and
everything after it is written in those symbols, so no expression is deeper than one link's
composition however long the chain, and the work per link is the same at any depth. With the
default :class:`~.steps.Inline` the same walk builds the plain expressions (claims, small chains).
"""
from __future__ import annotations

import sympy as sp

from . import chain
from .mechanism import Mechanism
from .steps import Inline, Steps


class Tree:
    """Poses of every link for the symbols q, and the space axes of the joints that need them.

    ``steps``: where intermediate results are bound (module docstring); a kernel returns its
    outputs with ``tree.steps.result(...)``. Default: none (plain expressions)."""

    def __init__(self, mechanism: Mechanism, q: sp.Matrix, steps: Steps | None = None):
        self.mechanism = mechanism
        self.steps = Inline() if steps is None else steps
        bind = self.steps.bind
        locals_, parents = [sp.eye(4)], [-1]
        self.theta: list[sp.Expr] = [sp.Integer(0)]
        for j in mechanism.joints[1:]:
            if j.coordinate is None:
                th = sp.Integer(0)
                locals_.append(j.origin)
            else:
                th = j.scale * q[j.coordinate] + j.offset
                locals_.append(bind(chain.local_transform(j.origin, j.axis, th)))
            self.theta.append(th)
            parents.append(j.parent)
        # links[0] is the root, pose I; the others compose from it
        self.poses = [sp.eye(4)] + chain.compose_tree([p - 1 for p in parents[1:]], locals_[1:], bind)
        self._axes: dict[int, sp.Matrix] = {}
        self._jacobians: dict[int, tuple] = {}

    def space_axis(self, link: int) -> sp.Matrix:
        """S = Ad_{H_link} X of the joint that carries ``link``, in the root frame (bound once)."""
        if link not in self._axes:
            axis = chain.space_axis(self.poses[link], self.mechanism.joints[link].axis)
            self._axes[link] = self.steps.bind(axis)
        return self._axes[link]

    def jacobians(self, link: int):
        """(H, J_s, J_b) of ``link``: ḢH⁻¹ = (J_s q̇)~, H⁻¹Ḣ = (J_b q̇)~, one column per coordinate
        (computed once per link)."""
        if link not in self._jacobians:
            self._jacobians[link] = self._jacobians_of(link)
        return self._jacobians[link]

    def _jacobians_of(self, link: int):
        H = self.poses[link]
        cols_s, cols_b = [], []
        node = link
        while self.mechanism.joints[node] is not None:
            j = self.mechanism.joints[node]
            if j.coordinate is not None:
                cols_s.append((j.coordinate, j.scale, self.space_axis(node)))
                cols_b.append((j.coordinate, j.scale, chain.body_axis(H, self.poses[node], j.axis)))
            node = j.parent
        n = self.mechanism.n
        return H, chain.jacobian_space(n, cols_s[::-1]), chain.jacobian_space(n, cols_b[::-1])
