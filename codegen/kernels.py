"""The chapter's kernels: where the registry meets the derivations, and nothing else.

Each kernel names its chapter equation and the claims its derivation rests on (ids of
:mod:`screwgen.derivations.claims`); the C comment cites both and the report lists, per claim,
the kernels that depend on it.
"""
from __future__ import annotations


from screwgen.derivations import screw, se3, so3, twist, wrench

from .registry import kernel
from .types import SE3, Mat3, Mat6, Scalar, SE3Rate, Vec3, Vec6, se3 as se3_matrix


@kernel(outputs=("W",), equation="Table 4.1", claims=("prop:2",))
def so3_hat(w: Vec3) -> Mat3:
    """The skew-symmetric matrix w̃ of w, with w̃ x = w × x."""
    return so3.hat(w)


@kernel(outputs=("w",), equation="Table 4.1", claims=("prop:2",))
def so3_vee(W: Mat3) -> Vec3:
    """w from w̃ (the vee of the skew part of W)."""
    return so3.vee(W)


@kernel(outputs=("R_i_j",), equation="eq:4.1", claims=("eq:4.1", "rot:orthogonal"))
def rotation_from_axes(axes_i: Mat3, axes_j: Mat3) -> Mat3:
    """R_i^j from the inner products of the frames' unit axes (rows, in a common frame)."""
    return so3.rotation_from_axes(axes_i, axes_j)


@kernel(outputs=("w",), equation="eq:4.2", claims=("eq:4.2", "prop:2", "table:4.1:spatial"))
def angular_velocity_spatial(R: Mat3, R_dot: Mat3) -> Vec3:
    """w_i^{j,j} from Ṙ Rᵀ."""
    return so3.angular_velocity_spatial(R, R_dot)


@kernel(outputs=("w",), equation="Table 4.1", claims=("prop:2", "table:4.1:body"))
def angular_velocity_body(R: Mat3, R_dot: Mat3) -> Vec3:
    """w_i^{i,j} from Rᵀ Ṙ."""
    return so3.angular_velocity_body(R, R_dot)


@kernel(outputs=("H",), equation="eq:4.4", claims=("prop:3",))
def se3_from_rp(R: Mat3, p: Vec3) -> SE3:
    """H = [[R, p], [0, 1]]."""
    return se3.from_rp(R, p)


@kernel(outputs=("H",), equation="eq:4.5", claims=("prop:3", "eq:4.5"))
def se3_compose(H_a: SE3, H_b: SE3) -> SE3:
    """H_a H_b, one link of the chain rule."""
    return se3.compose(H_a, H_b)


@kernel(outputs=("H_inv",), equation="inverse of H (after Prop. 3)", claims=("se3:inverse",))
def se3_inverse(H: SE3) -> SE3:
    """H⁻¹ = [[Rᵀ, −Rᵀp], [0, 1]]."""
    return se3.inverse(H)


@kernel(outputs=("p_j",), equation="eq:4.4", claims=("eq:4.3", "prop:3"))
def se3_act(H: SE3, p: Vec3) -> Vec3:
    """p^j = R p^i + o (the point P^i = (p, 1) mapped by H)."""
    return se3.act(H, p)


@kernel(outputs=("T_hat",), equation="eq:4.6", claims=("eq:4.6",))
def se3_hat(T: Vec6) -> se3_matrix:
    """T̃ = [[ω̃, v], [0, 0]]."""
    return se3.hat(T)


@kernel(outputs=("T",), equation="eq:4.6", claims=("eq:4.6",))
def se3_vee(T_hat: se3_matrix) -> Vec6:
    """T = (ω, v) from T̃."""
    return se3.vee(T_hat)


@kernel(outputs=("T",), equation="eq:4.7", claims=("eq:4.7", "prop:4"))
def twist_spatial(H: SE3, H_dot: SE3Rate) -> Vec6:
    """T_i^{j,j} from Ḣ H⁻¹."""
    return twist.twist_spatial(H, H_dot)


@kernel(outputs=("T",), equation="eq:4.7", claims=("eq:4.7", "prop:4"))
def twist_body(H: SE3, H_dot: SE3Rate) -> Vec6:
    """T_i^{i,j} from H⁻¹ Ḣ."""
    return twist.twist_body(H, H_dot)


@kernel(outputs=("Ad",), equation="eq:4.8", claims=("eq:4.8",))
def se3_adjoint(H: SE3) -> Mat6:
    """Ad_H = [[R, 0], [p̃R, R]]."""
    return twist.adjoint(H)


@kernel(outputs=("T_k",), equation="eq:4.8", claims=("eq:4.8", "twist:transform-blockwise"))
def twist_transform(H: SE3, T: Vec6) -> Vec6:
    """Ad_H T: the twist expressed in another frame."""
    return twist.twist_transform(H, T)


@kernel(outputs=("W_i",), equation="eq:4.10", claims=("eq:4.10", "power:invariance", "wrench:transform-blockwise"))
def wrench_transform(H_i_j: SE3, W_j: Vec6) -> Vec6:
    """W^i = (Ad_{H_i^j}ᵀ W^jᵀ)ᵀ."""
    return wrench.wrench_transform_blockwise(H_i_j, W_j)


@kernel(outputs=("P",), equation="Prop. 6", claims=("power:def",))
def power(W: Vec6, T: Vec6) -> Scalar:
    """P = W T = τ·ω + F·v."""
    return wrench.power(W, T)


@kernel(outputs=("point", "direction", "pitch"), equation="eq:4.11",
        claims=("thm:1", "thm:1:unique", "thm:1:degenerate"))
def screw_axis(T: Vec6) -> tuple[Vec3, Vec3, Scalar]:
    """Mozzi–Chasles: the screw axis (point closest to the origin, unit direction) and pitch."""
    return screw.screw_axis(T)


@kernel(outputs=("point", "direction", "pitch"), equation="eq:4.12",
        claims=("thm:2", "thm:2:unique", "thm:2:degenerate"))
def wrench_axis(W: Vec6) -> tuple[Vec3, Vec3, Scalar]:
    """Poinsot: the wrench axis (point closest to the origin, unit direction) and pitch."""
    return screw.wrench_axis(W)
