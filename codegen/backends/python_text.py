"""What the backends that generate a Python module share: user text made safe for a docstring,
the names a Python module reserves, the target's notes and constants as the modules print them,
and a kernel's straight-line code for a NumPy-like module (:func:`py_function`).
"""
from __future__ import annotations

import builtins
import keyword
import math
import unicodedata
from dataclasses import dataclass
from typing import TYPE_CHECKING

import sympy as sp

from ..model.target import Target
from .base import name

if TYPE_CHECKING:
    from ...lowering import Lowered

#: why names are reserved in a generated Python module
PYTHON_GROUPS = (
    ("a Python keyword", frozenset(keyword.kwlist)),
    ("a Python builtin: the generated module calls builtins (type, range, min, ...), and a kernel "
     "or argument of that name would shadow one", frozenset(n for n in dir(builtins) if not n.startswith("_"))),
)


def docstring_text(text: str) -> str:
    """User text for a line of a generated docstring (or comment): no line breaks, quotes or
    backslashes that could end the string or escape out of it, and no NUL or other control
    character (Python refuses a NUL in source; the rest garble a terminal): those are written as
    the escape a reader sees, ``\\x00``."""
    text = " ".join(text.splitlines())
    text = text.replace("\\", "\\\\").replace('"', '\\"')
    return "".join(f"\\\\x{ord(ch):02x}" if unicodedata.category(ch) == "Cc" else ch for ch in text)


def notes(target: Target) -> list[str]:
    """The target's notes as docstring lines."""
    return [docstring_text(n) for n in target.notes]


def float_tuple(value) -> bool:
    """A constant that is a tuple of floats (a robot's limits): published as an array."""
    return isinstance(value, tuple) and bool(value) and all(isinstance(x, float) for x in value)


def constant_text(value, array: str, inf: str) -> str:
    """A module constant as Python text: its repr, or for a tuple of floats ``array`` around the
    entries, infinities spelled ``inf``."""
    if not float_tuple(value):
        return repr(value)
    items = [repr(x) if math.isfinite(x) else ("-" if x < 0 else "") + inf for x in value]
    return array.format(", ".join(items) + ("," if len(items) == 1 and array.endswith("))") else ""))


def constants(target: Target, array: str, inf: str) -> list[tuple[str, str]]:
    """The target's constants as (name, Python text): :func:`constant_text` of each."""
    return [(k, constant_text(v, array, inf)) for k, v in target.constants]


@dataclass(frozen=True)
class PyFunction:
    """One kernel of a NumPy-like module: its signature, documentation and straight-line code."""

    name: str
    summary: str
    doc: tuple[str, ...]
    inputs: tuple[tuple[str, tuple[int, ...], int], ...]  # name, trailing shape, flat size
    outputs: tuple[tuple[str, tuple[int, ...], int], ...]
    loads: tuple[tuple[str, str, int], ...]  # (local, argument, flat index) read per block
    temps: tuple[tuple[str, str], ...]
    stores: tuple[tuple[str, int, str], ...]  # (output, flat index, expression)
    guarded: bool  # has branches whose discarded side may divide by zero


def py_function(low: Lowered, printer, doc: tuple[str, ...]) -> PyFunction:
    """A kernel's straight-line code printed by ``printer`` (a NumPy-like printer class taking
    ``names``), with its documentation lines ``doc``: what a NumPy-like module's template needs."""
    k = low.kernel
    names: dict[sp.Symbol, str] = {}
    loads = []
    used = low.used_inputs
    for a, m in low.inputs:
        for idx, e in enumerate(m):
            if isinstance(e, sp.Symbol):
                local = str(e)
                names[e] = local
                if e in used:
                    loads.append((local, a.name, idx))
    for s, _ in low.temps:
        names[s] = name(s)
    pr = printer(names)
    temps = tuple((name(s), pr.doprint(e)) for s, e in low.temps)
    stores = tuple((a.name, idx, pr.doprint(e)) for a, es in low.outputs for idx, e in enumerate(es))
    guarded = any(e.has(sp.Piecewise) for e in [e for _, e in low.temps] + [e for _, es in low.outputs for e in es])
    return PyFunction(
        k.name, docstring_text(k.summary), tuple(docstring_text(line) for line in doc),
        tuple((a.name, a.shape.numpy_shape, a.shape.size) for a, _ in low.inputs),
        tuple((a.name, a.shape.numpy_shape, a.shape.size) for a, _ in low.outputs),
        tuple(loads), temps, stores, guarded)
