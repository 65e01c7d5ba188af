r"""A frame's Jacobian columns, from the root's side and from the frame's side (eq. 4.8).

For a joint with unit screw X = (ω, v) in its frame, whose frame has pose H_j in the root frame,
and a frame of pose H = H_j G (G: the frame's pose in the joint's child link; the joint's motion
fixes its own axis, so the child link's frame and the joint's frame see X alike):

- the column of J_s is the space axis S = Ad_{H_j} X = (R_j ω, p_j × R_j ω + R_j v)
  (:func:`~screwgen.derivations.chain.space_axis`). Any point of the joint's axis gives the same
  moment, so where the joint's origin is offset from its anchor's (the pose it is composed on) along
  the axis, the anchor's origin serves (:func:`on_axis`): p_a × z instead of p_j × z, claim
  ``chain:lever``.
- the column of J_b is Ad_{H⁻¹} S = Ad_{G⁻¹} X = (R_Gᵀ ω, R_Gᵀ (v + ω × p_G)) (:func:`tip_column`,
  claim ``chain:tip-column``): from the frame's side, G of the joint's parent link is O E G (the
  joint's origin and motion, eq. 4.5), one sparse product per joint, and an axis-aligned ω reads a
  row of R_G and two entries of p_G. The column of a joint that carries the frame rigidly is a
  constant.
- J_s = Ad_H J_b column by column (``twist.twist_transform``, claim ``chain:jacobian-body``): for the
  joints near the frame, whose tip-side columns are sparse, cheaper than the root's side.

:func:`dag_ops` counts what each choice costs (the distinct operations left after common
subexpressions are shared), so that the tree evaluator (:mod:`.tree`) takes the cheaper one: a
count of the expressions, the same on every machine.
"""
from __future__ import annotations

from collections.abc import Iterable

import sympy as sp

from . import chain

Matrix = sp.Matrix


def tip_column(G: Matrix, X: Matrix) -> Matrix:
    """Ad_{G⁻¹} X = (R_Gᵀ ω, R_Gᵀ (v + ω × p_G)): the screw X of a joint as a column of the body
    Jacobian of the frame whose pose in the joint's child link is G (claim ``chain:tip-column``)."""
    R, p = G[:3, :3], G[:3, 3]
    w, v = X[:3, 0], X[3:, 0]
    return Matrix.vstack(chain.product(R.T, w), chain.product(R.T, v + w.cross(p)))


def on_axis(offset: Matrix, X: Matrix) -> bool:
    """Whether the joint's origin, ``offset`` (4×4) from its anchor's frame, lies on the joint's axis
    through the anchor's origin: its translation t parallel to the axis R_O ω (t × R_O ω = 0
    exactly), so the anchor's origin is a point of the axis (claim ``chain:lever``)."""
    w = X[:3, 0]
    if all(x == 0 for x in w):
        return False
    t = offset[:3, 3]
    return all(sp.expand(e) == 0 for e in t.cross(chain.product(offset[:3, :3], w)))


def space_column(R: Matrix, p: Matrix, X: Matrix) -> Matrix:
    """(R ω, p × R ω + R v): the space axis of X for a joint frame of rotation R with p any point
    of its axis (its origin, or the anchor's origin when :func:`on_axis`)."""
    w, v = X[:3, 0], X[3:, 0]
    z = chain.product(R, w)
    return Matrix.vstack(z, p.cross(z) + chain.product(R, v))


def dag_ops(exprs: Iterable[sp.Expr]) -> int:
    """The operations of the distinct subexpressions of ``exprs``, each counted once (what common
    subexpression elimination leaves): an n-term sum or product n − 1, a factor −1 free, an integer
    power |n| − 1 (one more when negative), any other call 1. Without recursion."""
    seen: set = set()
    total = 0
    stack = list(exprs)
    while stack:
        e = stack.pop()
        if e.is_Atom or e in seen:
            continue
        seen.add(e)
        args = e.args
        if e.is_Add:
            total += len(args) - 1
        elif e.is_Mul:
            total += max(len(args) - (2 if args[0] == -1 else 1), 0)
        elif e.is_Pow and args[1].is_Integer:
            total += abs(int(args[1])) - 1 + (1 if args[1] < 0 else 0)
        else:
            total += 1
        stack.extend(args)
    return total


__all__ = ["tip_column", "on_axis", "space_column", "dag_ops"]
