r"""A joint's angle in the cosine and sine of its coordinate: the angle sum.

A revolute coordinate q moves its joints through cos θ and sin θ of their angles θ = a q + b
(Rodrigues' formula, eq. 4.5; a mimic joint has a ≠ 1 or b ≠ 0). For a ∈ {1, −1} the angle sum
writes them in c = cos q and s = sin q:

    cos(a q + b) = cos b · c − a sin b · s,      sin(a q + b) = a cos b · s + sin b · c,

so a kernel of q is a kernel of (c, s) (claim ``chain:cos-sin``). For another a, cos(a q) is no
affine function of (c, s), and neither is a displacement proportional to q.
"""
from __future__ import annotations

import sympy as sp


def angle_sum(f, a, b, c, s) -> sp.Expr:
    """f(a q + b) for f = ``sp.cos`` or ``sp.sin`` and a ∈ {1, −1}, in c = cos q and s = sin q."""
    if a not in (1, -1):
        raise ValueError(f"angle_sum: the multiplier of q must be 1 or -1, not {a}")
    if f is sp.cos:
        return sp.cos(b) * c - a * sp.sin(b) * s
    if f is sp.sin:
        return a * sp.cos(b) * s + sp.sin(b) * c
    raise ValueError(f"angle_sum: {f} is neither cos nor sin")


__all__ = ["angle_sum"]
