"""A kernel as a function of a C-like language, before any printing: names, sizes, temporaries and
stores as SymPy expressions. The C backend prints it in double and float; a Rust or CUDA backend
could print the same model with its own printer and templates.

Every argument is a flat row-major array (a scalar is an array of one). Every output entry that is
not a constant is computed into a local first, and no output is written before every input is read,
so an output may be the same array as an input: the printed C stores them last, or (a kernel with
many output entries, :func:`~screwgen.codegen.backends.c.c_function`) copies its inputs into locals
first and stores each entry right after it is computed.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..docs import KernelDoc, kernel_doc
from ...lowering import Lowered


@dataclass(frozen=True)
class Param:
    name: str
    size: int
    output: bool


@dataclass(frozen=True)
class Store:
    output: str  # the output parameter's name
    index: int  # flat row-major index into it
    value: sp.Expr  # a constant, or the local symbol that holds the entry


@dataclass(frozen=True)
class FunctionModel:
    kernel: str  # the kernel's name; a backend adds its prefix and precision suffix
    params: tuple[Param, ...]  # inputs, then outputs
    entries: tuple[tuple[sp.Symbol, str, int], ...]  # (input symbol, parameter, flat index)
    unused: tuple[str, ...]  # inputs the kernel does not read
    temps: tuple[tuple[sp.Symbol, sp.Expr], ...]  # the lowering's, then one local per computed output entry
    stores: tuple[Store, ...]
    doc: KernelDoc


def function_model(low: Lowered, local_prefix: str) -> FunctionModel:
    """The model of ``low``; output locals are named ``local_prefix0``, ``local_prefix1``, ..."""
    entries = tuple((e, a.name, idx) for a, m in low.inputs for idx, e in enumerate(m)
                    if isinstance(e, sp.Symbol))
    used = {name for e, name, _ in entries if e in low.used_inputs}
    locals_, stores = [], []
    for a, es in low.outputs:
        for idx, e in enumerate(es):
            if e.is_number:
                stores.append(Store(a.name, idx, e))
            else:
                s = sp.Symbol(f"{local_prefix}{len(locals_)}", real=True)
                locals_.append((s, e))
                stores.append(Store(a.name, idx, s))
    return FunctionModel(
        low.kernel.name,
        tuple(Param(a.name, a.shape.size, False) for a, _ in low.inputs)
        + tuple(Param(a.name, a.shape.size, True) for a, _ in low.outputs),
        entries, tuple(a.name for a, _ in low.inputs if a.name not in used),
        tuple(low.temps) + tuple(locals_), tuple(stores), kernel_doc(low))
