r"""A mechanism's tree evaluated on symbols: every link's pose and the joints' screw axes.

For joint coordinates q (a column of symbols, or any expressions), each link's pose in the root
frame composes along the tree, H_child = H_parent O exp([X] θ) with θ = a q_k + b (:mod:`.chain`,
eq. 4.5 and claim ``chain:joint-poe``); the space axis of a joint is Ad_{H_parent O} X and a
frame's Jacobians collect them per coordinate (claims ``chain:jacobian-space``,
``chain:jacobian-body``, eq. 4.8). Evaluated once per set of symbols and shared by the kernels.

Built as steps (:mod:`.steps`), the way a hand-written recursion is: each pose and each joint's
space axis is bound to new symbols once, and everything after it is written in those symbols, so
no expression is deeper than one link's composition however long the chain. With the default
:class:`~.steps.Inline` the same walk builds the plain expressions (claims, small chains).

What a careful hand-written chain does, the walk does too:

- fixed joints are folded: a link's pose is its *anchor*'s (the nearest ancestor moved by a joint,
  or the root) times one constant, the product of the fixed origins between them (se3:associativity);
- a joint frame whose constant rotation is not a signed permutation gets its rotation R_a R_O once
  and its origin as p_a + (R_a R_O)(R_Oᵀ t), so the rotation the pose needs is the one the origin uses;
- a joint's space axis takes its moment about any point of its axis: the anchor's origin when the
  joint's origin is offset from it along the axis (:func:`.jacobian_columns.on_axis`, claim
  ``chain:lever``);
- J_b's columns come from the frame's side (:func:`.jacobian_columns.tip_column`, claim
  ``chain:tip-column``): the frame's pose G in each joint's child link is O e^{[X]θ} G of the next
  one, a sparse product per joint, and a joint that carries the frame rigidly gives a constant
  column; that walk ends at the frame's pose in the root frame, and J_s of the joints near the
  frame is Ad_H of their J_b column (chain:jacobian-body).

Which columns come from which side is chosen per frame by counting the distinct operations each
choice leaves (:func:`.jacobian_columns.dag_ops`): a count of expressions, the same on every machine.
"""
from __future__ import annotations

import sympy as sp

from . import chain
from . import jacobian_columns as jc
from .mechanism import Mechanism
from .steps import Inline, Steps, live

EYE = sp.eye(4)
#: J_s columns from the frame's side are tried for at most this many joints nearest the frame (the
#: count of operations grows past a few: an Ad_H per column against the root side's cross product).
NEAR_FRAME = 4


def _signed_permutation(R: sp.Matrix) -> bool:
    return all(e in (0, 1, -1) for e in R)


class Tree:
    """Poses of every link for the symbols q, and the space axes of the joints that need them.

    ``steps``: where intermediate results are bound (module docstring); a kernel returns its
    outputs with ``tree.steps.result(...)``. Default: none (plain expressions)."""

    def __init__(self, mechanism: Mechanism, q: sp.Matrix, steps: Steps | None = None):
        self.mechanism = mechanism
        self.steps = Inline() if steps is None else steps
        joints = mechanism.joints
        self.theta: list[sp.Expr] = [sp.Integer(0)]
        for j in joints[1:]:
            self.theta.append(sp.Integer(0) if j.coordinate is None else j.scale * q[j.coordinate] + j.offset)
        L = len(joints)
        # link i = anchor's pose × offset (fixed joints folded) × the joint's motion
        self._anchor, self._offset = [0] * L, [EYE] * L
        for i in range(1, L):
            p = joints[i].parent
            if p >= i:
                raise ValueError(f"tree: link {mechanism.links[i]}'s parent comes after it")
            if p > 0 and joints[p].coordinate is None:
                self._anchor[i], self._offset[i] = self._anchor[p], chain.product(self._offset[p], joints[i].origin)
            else:
                self._anchor[i], self._offset[i] = p, joints[i].origin
        self.poses: list[sp.Matrix] = [EYE]
        for i in range(1, L):
            self.poses.append(self._pose(i))
        self._axes: dict[int, sp.Matrix] = {}
        self._jacobians: dict[int, tuple] = {}

    def _pose(self, i: int) -> sp.Matrix:
        j = self.mechanism.joints[i]
        a, C = self._anchor[i], self._offset[i]
        bind = self.steps.bind
        if j.coordinate is None:
            return sp.Matrix(C) if a == 0 else bind(chain.product(self.poses[a], C))
        E = chain.joint_exp(j.axis, self.theta[i])
        if a == 0:
            return bind(chain.product(C, E))
        Ha = self.poses[a]
        Rc, t = C[:3, :3], C[:3, 3]
        if _signed_permutation(Rc):  # R_a Rc only permutes R_a's columns: compose the local transform
            return bind(chain.product(Ha, bind(chain.product(C, E))))
        Rj = bind(chain.product(Ha[:3, :3], Rc))
        Hj = sp.eye(4)
        Hj[:3, :3], Hj[:3, 3] = Rj, chain.product(Rj, chain.product(Rc.T, t)) + Ha[:3, 3]
        return bind(chain.product(Hj, bind(E)))

    def space_axis(self, link: int) -> sp.Matrix:
        """S = Ad_{H_joint} X of the joint that carries ``link``, in the root frame (bound once):
        Ad_{H_link} X, the joint's motion leaving its own axis fixed; for an axis through the joint's
        origin (v = 0) the moment about the anchor's origin when that is on the axis."""
        if link not in self._axes:
            X, H = self.mechanism.joints[link].axis, self.poses[link]
            p = H[:3, 3]
            if all(e == 0 for e in X[3:, 0]) and jc.on_axis(self._offset[link], X):
                p = self.poses[self._anchor[link]][:3, 3]
            self._axes[link] = self.steps.bind(jc.space_column(H[:3, :3], p, X))
        return self._axes[link]

    def jacobians(self, link: int):
        """(H, J_s, J_b) of ``link``: ḢH⁻¹ = (J_s q̇)~, H⁻¹Ḣ = (J_b q̇)~, one column per coordinate
        (computed once per link)."""
        if link not in self._jacobians:
            self._jacobians[link] = self._jacobians_of(link)
        return self._jacobians[link]

    def _moving(self, link: int) -> list[int]:
        """The links of the movable joints from the root to ``link``."""
        out, node = [], link
        while self.mechanism.joints[node] is not None:
            if self.mechanism.joints[node].coordinate is not None:
                out.append(node)
            node = self.mechanism.joints[node].parent
        return out[::-1]

    def _tip_side(self, link: int) -> tuple[dict[int, sp.Matrix], sp.Matrix]:
        """G per movable joint (``link``'s pose in that joint's child link), walking from ``link``
        to the root: G ← O e^{[X]θ} G at a joint, the fixed origins multiplied first; and the pose
        of ``link`` in the root frame that the walk ends with."""
        joints, bind = self.mechanism.joints, self.steps.bind
        G, pending = EYE, EYE
        out: dict[int, sp.Matrix] = {}
        node = link
        while joints[node] is not None:
            j = joints[node]
            if j.coordinate is not None:
                if pending != EYE:
                    G, pending = bind(chain.product(pending, G)), EYE
                out[node] = G
                G = bind(chain.product(bind(chain.joint_exp(j.axis, self.theta[node])), G))
            pending = chain.product(j.origin, pending)
            node = j.parent
        if pending != EYE:
            G = bind(chain.product(pending, G))
        return out, G

    def _jacobians_of(self, link: int):
        joints, n = self.mechanism.joints, self.mechanism.n
        nodes = self._moving(link)
        m = len(nodes)
        tip, H_tip = self._tip_side(link)
        H = self.poses[link]
        space = {k: self.space_axis(k) for k in nodes}
        body_root = {k: chain.body_axis(H, self.poses[k], joints[k].axis) for k in nodes}
        body_tip = {k: jc.tip_column(tip[k], joints[k].axis) for k in nodes}
        space_tip = {k: jc.space_column(H_tip[:3, :3], H_tip[:3, 3], body_tip[k]) for k in nodes}
        # the last `near` joints' J_b from the frame's side, and (when all are) the last `ts` joints' J_s
        defs, best = self.steps.definitions, None
        for near in range(m + 1):
            for ts in range(min(near, NEAR_FRAME) + 1) if near == m else (0,):
                pose = H_tip if near == m else H
                J_b = [body_tip[k] if i >= m - near else body_root[k] for i, k in enumerate(nodes)]
                J_s = [space_tip[k] if i >= m - ts else space[k] for i, k in enumerate(nodes)]
                roots = [e for M in (pose, *J_s, *J_b) for e in M]
                cost = jc.dag_ops([e for _, e in live(defs, roots)] + roots)
                if best is None or cost < best[0]:
                    best = (cost, pose, J_s, J_b)
        _, pose, J_s, J_b = best

        def columns(cols):
            return [(joints[k].coordinate, joints[k].scale, c) for k, c in zip(nodes, cols)]

        return pose, chain.jacobian_space(n, columns(J_s)), chain.jacobian_space(n, columns(J_b))
