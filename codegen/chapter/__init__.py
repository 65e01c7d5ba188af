"""The chapter's kernels, in the order they are generated: the one list that generation, the claims
report, the tests and the benchmarks read; the chapter's target; and the rule that keeps other
kernels' C apart from the chapter's.
"""
from __future__ import annotations

import importlib

from ..model.registry import Kernel, kernels_of
from ..model.target import Target

#: The modules that register the chapter's kernels, in order (imported when the kernels are asked
#: for, not with this module).
CHAPTER_MODULES = ("screwgen.codegen.chapter.kernels", "screwgen.codegen.chapter.kernels_explog")

#: What the generated files' banner names as the source of the chapter's kernels.
CHAPTER_SOURCE = " and ".join(CHAPTER_MODULES)

#: screwgen's own generated files: c/screwgen.{h,c} with functions sg_k, sg_k_f.
CHAPTER_TARGET = Target("screwgen", "sg", CHAPTER_SOURCE)


def check_unique(ks: list[Kernel]) -> None:
    seen: set[str] = set()
    for k in ks:
        if k.name in seen:
            raise ValueError(f"two kernels named {k.name}")
        seen.add(k.name)


def chapter_kernels() -> list[Kernel]:
    """Every chapter kernel, in generation order (the modules' registration order)."""
    ks = [k for modname in CHAPTER_MODULES for k in kernels_of(importlib.import_module(modname))]
    check_unique(ks)
    return ks


def check_apart(kernels: list[Kernel], target: Target) -> None:
    """Raise ValueError when kernels other than the chapter's would give the C names or the header
    of screwgen's own C: compiled or included together with it they would be a multiple
    definition, or a header skipped by its include guard. A rule for what is written where users
    link it (``generate``, hence every command), not for rendering in memory."""
    chapter = {k.name: k for k in chapter_kernels()}
    if all(chapter.get(k.name) is k for k in kernels):
        return  # screwgen's own kernels, all or some
    if target.name.upper() == CHAPTER_TARGET.name.upper():
        raise ValueError(f"target name {target.name!r} is screwgen's own (c/{CHAPTER_TARGET.name}.h, include "
                         f"guard {CHAPTER_TARGET.name.upper()}_H): where both headers are included the "
                         "second is skipped; choose another --name")
    if target.prefix == CHAPTER_TARGET.prefix:
        for k in kernels:
            if chapter.get(k.name, k) is not k:
                raise ValueError(
                    f"kernel {k.name!r} with prefix {target.prefix!r} gives the C functions "
                    f"{target.prefix}_{k.name}(_f), which screwgen's own {k.name} defines: linked together "
                    "they are a multiple definition; choose another --prefix or kernel name")
