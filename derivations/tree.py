r"""A mechanism's tree evaluated on symbols: every link's pose and the joints' screw axes.

For joint coordinates q (a column of symbols, or any expressions), each link's pose in the root
frame composes along the tree, H_child = H_parent O exp([X] θ) with θ = a q_k + b (:mod:`.chain`,
eq. 4.5 and claim ``chain:joint-poe``); the space axis of a joint is Ad_{H_parent O} X and a
frame's Jacobians collect them per coordinate (claims ``chain:jacobian-space``,
``chain:jacobian-body``, eq. 4.8). Evaluated once per set of symbols and shared by the kernels.
"""
from __future__ import annotations

import sympy as sp

from . import chain
from .mechanism import Mechanism


class Tree:
    """Poses of every link for the symbols q, and the space axes of the joints that need them."""

    def __init__(self, mechanism: Mechanism, q: sp.Matrix):
        self.mechanism = mechanism
        locals_, parents = [sp.eye(4)], [-1]
        self.theta: list[sp.Expr] = [sp.Integer(0)]
        for j in mechanism.joints[1:]:
            if j.coordinate is None:
                th = sp.Integer(0)
                locals_.append(j.origin)
            else:
                th = j.scale * q[j.coordinate] + j.offset
                locals_.append(chain.local_transform(j.origin, j.axis, th))
            self.theta.append(th)
            parents.append(j.parent)
        # links[0] is the root, pose I; the others compose from it
        self.poses = [sp.eye(4)] + chain.compose_tree([p - 1 for p in parents[1:]], locals_[1:])
        self._axes: dict[int, sp.Matrix] = {}

    def space_axis(self, link: int) -> sp.Matrix:
        if link not in self._axes:
            self._axes[link] = chain.space_axis(self.poses[link], self.mechanism.joints[link].axis)
        return self._axes[link]

    def jacobians(self, link: int):
        """(H, J_s, J_b) of ``link``: ḢH⁻¹ = (J_s q̇)~, H⁻¹Ḣ = (J_b q̇)~, one column per coordinate."""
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
