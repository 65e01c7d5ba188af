"""The chapter's kernels (DESIGN, first table): each one a derivation function, registered as it is.

The derivation's signature gives the inputs and their types, its docstring's first line the
summary (:mod:`screwgen.derivations`); the registration adds only what the generated code needs
besides: the kernel's name, its outputs' names, the chapter equation its comment cites and the
claims (ids of :mod:`screwgen.derivations.claims`) its derivation rests on. The report lists, per
claim, the kernels that depend on it. The order here is the order of the generated files.
"""
from __future__ import annotations

from screwgen.derivations import screw, se3, so3, twist, wrench

from ..model.registry import kernel

so3_hat = kernel("so3_hat", outputs=("W",), equation="Table 4.1", claims=("prop:2",))(so3.hat)
so3_vee = kernel("so3_vee", outputs=("w",), equation="Table 4.1", claims=("prop:2",))(so3.vee)
rotation_from_axes = kernel("rotation_from_axes", outputs=("R_i_j",), equation="eq:4.1",
                            claims=("eq:4.1", "rot:orthogonal"))(so3.rotation_from_axes)
angular_velocity_spatial = kernel("angular_velocity_spatial", outputs=("w",), equation="eq:4.2",
                                  claims=("eq:4.2", "prop:2", "table:4.1:spatial"))(
    so3.angular_velocity_spatial)
angular_velocity_body = kernel("angular_velocity_body", outputs=("w",), equation="Table 4.1",
                               claims=("prop:2", "table:4.1:body"))(so3.angular_velocity_body)

se3_from_rp = kernel("se3_from_rp", outputs=("H",), equation="eq:4.4", claims=("prop:3",))(se3.from_rp)
se3_compose = kernel("se3_compose", outputs=("H",), equation="eq:4.5",
                     claims=("prop:3", "eq:4.5"))(se3.compose)
se3_inverse = kernel("se3_inverse", outputs=("H_inv",), equation="inverse of H (after Prop. 3)",
                     claims=("se3:inverse",))(se3.inverse)
se3_act = kernel("se3_act", outputs=("p_j",), equation="eq:4.4", claims=("eq:4.3", "prop:3"))(se3.act)
se3_hat = kernel("se3_hat", outputs=("T_hat",), equation="eq:4.6", claims=("eq:4.6",))(se3.hat)
se3_vee = kernel("se3_vee", outputs=("T",), equation="eq:4.6", claims=("eq:4.6",))(se3.vee)

twist_spatial = kernel("twist_spatial", outputs=("T",), equation="eq:4.7",
                       claims=("eq:4.7", "prop:4"))(twist.twist_spatial)
twist_body = kernel("twist_body", outputs=("T",), equation="eq:4.7",
                    claims=("eq:4.7", "prop:4"))(twist.twist_body)
se3_adjoint = kernel("se3_adjoint", outputs=("Ad",), equation="eq:4.8", claims=("eq:4.8",))(twist.adjoint)
twist_transform = kernel("twist_transform", outputs=("T_k",), equation="eq:4.8",
                         claims=("eq:4.8", "twist:transform-blockwise"))(twist.twist_transform)

wrench_transform = kernel("wrench_transform", outputs=("W_i",), equation="eq:4.10",
                          claims=("eq:4.10", "power:invariance", "wrench:transform-blockwise"))(
    wrench.wrench_transform_blockwise)
power = kernel("power", outputs=("P",), equation="Prop. 6", claims=("power:def",))(wrench.power)

screw_axis = kernel("screw_axis", outputs=("point", "direction", "pitch"), equation="eq:4.11",
                    claims=("thm:1", "thm:1:unique", "thm:1:degenerate"))(screw.screw_axis)
wrench_axis = kernel("wrench_axis", outputs=("point", "direction", "pitch"), equation="eq:4.12",
                     claims=("thm:2", "thm:2:unique", "thm:2:degenerate"))(screw.wrench_axis)
