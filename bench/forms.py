"""Forms: the operations of the form a kernel is generated from beside the chapter's direct form.

Where a derivation multiplies a product out blockwise instead of forming it as the chapter writes
it (its docstring says why; a claim proves the two equal), this section counts both after the same
lowering (CSE and pair sharing), so the docstrings keep the reason and the numbers live here.
"""
from __future__ import annotations

import dataclasses

import sympy as sp

from screwgen.codegen.chapter import chapter_kernels
from screwgen.codegen.lowering import lower
from screwgen.derivations import se3, twist, wrench


def _spatial_translation_last(H, H_dot):
    """Ḣ H⁻¹ blockwise with its translation as ṗ − (ṘRᵀ)p."""
    R, p = se3.rotation(H), se3.translation(H)
    M = sp.zeros(4, 4)
    M[:3, :3] = H_dot[:3, :3] * R.T
    M[:3, 3] = H_dot[:3, 3] - M[:3, :3] * p
    return se3.vee(M)


#: (kernel, the alternative form in words, the alternative as a function of the kernel's inputs)
ALTERNATIVES = (
    ("twist_spatial", "vee(Ḣ H⁻¹), the full 4x4 product (eq. 4.7)",
     lambda H, H_dot: se3.vee(H_dot * se3.inverse(H))),
    ("twist_spatial", "blockwise, translation as ṗ − (ṘRᵀ)p", _spatial_translation_last),
    ("twist_transform", "Ad_H T, the 6x6 product (eq. 4.8)", lambda H, T: twist.adjoint(H) * T),
    ("wrench_transform", "(Ad_Hᵀ Wᵀ)ᵀ, the 6x6 product (eq. 4.10)", wrench.wrench_transform),
)


def measure() -> list[dict]:
    ks = {k.name: k for k in chapter_kernels()}
    rows = []
    for name, words, func in ALTERNATIVES:
        k = ks[name]
        alt = dataclasses.replace(k, func=func, _symbolic=None)
        rows.append({"kernel": name, "used": lower(k).op_count, "alternative": words,
                     "alternative_ops": lower(alt).op_count})
    return rows


def section(ctx=None) -> str:
    """The section's markdown: what it counts, then the table."""
    from .report import table
    rows = measure()
    return ("Operations after the same lowering (`lower(k).op_count`) of the form each kernel is "
            "generated from and of the chapter's direct form (the claims prove each kernel equal to the chapter's form).\n\n" + table(["kernel", "ops of the form used", "alternative form", "its ops"],
                 [[r["kernel"], r["used"], r["alternative"], r["alternative_ops"]] for r in rows]))
