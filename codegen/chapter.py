"""The chapter's kernels, in the order they are generated: the one list that generation, the claims
report, the tests and the benchmarks read.
"""
from __future__ import annotations

import importlib

from .registry import Kernel, kernels_of

#: The modules that register the chapter's kernels, in order.
CHAPTER_MODULES = ("screwgen.codegen.kernels", "screwgen.codegen.kernels_explog")

#: What the generated files' banner names as the source of the chapter's kernels.
CHAPTER_SOURCE = " and ".join(CHAPTER_MODULES)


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
