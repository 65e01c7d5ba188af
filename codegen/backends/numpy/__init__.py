"""The NumPy backend: ``numpy/__init__.py``, the kernels for Python users, over the compiled batch
loops of :mod:`.loops` (``numpy/_loops.c``).

Kernels broadcast over any leading batch shape. float64 and float32 batches go to the compiled
loops, a CPython extension that applies the generated C kernels row by row over the arrays'
buffers: one pass over memory, where NumPy needs one per operation.

The pure-NumPy path, for other dtypes or where nothing was compiled, evaluates the same CSE'd
expressions in blocks of rows: each block is turned component-major (one contiguous array per
matrix entry) so every operation of the straight-line code runs on contiguous, cache-resident data.
The module's static part (loading the loops, argument checks) is :file:`runtime.py`, included verbatim.
"""
from __future__ import annotations

import builtins
import keyword
import math
import unicodedata
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from ..base import Backend, environment, runtime_text
from ..docs import kernel_doc
from ...lowering import Lowered
from . import loops
from .printer import ScrewgenNumPyPrinter

_HERE = Path(__file__).parent


@dataclass(frozen=True)
class PyFunction:
    name: str
    summary: str
    doc: tuple[str, ...]
    inputs: tuple[tuple[str, tuple[int, ...], int], ...]  # name, trailing shape, flat size
    outputs: tuple[tuple[str, tuple[int, ...], int], ...]
    loads: tuple[tuple[str, str, int], ...]  # (local, argument, flat index) read per block
    temps: tuple[tuple[str, str], ...]
    stores: tuple[tuple[str, int, str], ...]  # (output, flat index, expression)
    guarded: bool  # has branches whose discarded side may divide by zero


def docstring_text(text: str) -> str:
    """User text for a line of a generated docstring (or comment): no line breaks, quotes or
    backslashes that could end the string or escape out of it, and no NUL or other control
    character (Python refuses a NUL in source; the rest garble a terminal): those are written as
    the escape a reader sees, ``\\x00``."""
    text = " ".join(text.splitlines())
    text = text.replace("\\", "\\\\").replace('"', '\\"')
    return "".join(f"\\\\x{ord(ch):02x}" if unicodedata.category(ch) == "Cc" else ch for ch in text)


def doc_lines(low: Lowered) -> tuple[str, ...]:
    """The kernel's documentation facts worded for NumPy callers (the summary is the first line)."""
    return tuple(kernel_doc(low).facts()) + (
        "Returns new arrays; the inputs are never written.",)


def py_function(low: Lowered, printer=ScrewgenNumPyPrinter) -> PyFunction:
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
        names[s] = str(s)
    pr = printer(names)
    temps = tuple((str(s), pr.doprint(e)) for s, e in low.temps)
    stores = tuple((a.name, idx, pr.doprint(e)) for a, es in low.outputs for idx, e in enumerate(es))
    guarded = any(e.has(sp.Piecewise) for e in [e for _, e in low.temps] + [e for _, es in low.outputs for e in es])
    return PyFunction(
        k.name, docstring_text(k.summary), tuple(docstring_text(line) for line in doc_lines(low)),
        tuple((a.name, a.shape.numpy_shape, a.shape.size) for a, _ in low.inputs),
        tuple((a.name, a.shape.numpy_shape, a.shape.size) for a, _ in low.outputs),
        tuple(loads), temps, stores, guarded)


#: why names are reserved in a generated Python module
PYTHON_GROUPS = (
    ("a Python keyword", frozenset(keyword.kwlist)),
    ("a Python builtin: the generated module calls builtins (type, range, min, ...), and a kernel "
     "or argument of that name would shadow one", frozenset(n for n in dir(builtins) if not n.startswith("_"))),
)


class NumPyBackend(Backend):
    name = "numpy"
    reserved_groups = PYTHON_GROUPS + (
        ("a name of the generated NumPy module", frozenset(
            "numpy os warnings importlib compiled_loops use_compiled_loops".split())),)
    reserved_prefixes = ("sg_", "_")  # the kernels' locals sg_*, the module's own _names

    def render(self, lowered, target, files):
        env = environment(_HERE)
        return {"numpy/__init__.py": env.get_template("module.py.j2").render(
            banner=target.banner, functions=[py_function(low) for low in lowered],
            runtime=runtime_text(_HERE / "runtime.py", "# -- runtime --"),
            digest=loops.digest(files, target), loops_module=loops.LOOPS_MODULE,
            c_source=f"c/{target.name}.c", notes=[docstring_text(n) for n in target.notes],
            constants=[(k, constant_text(v, "numpy.array(({}))", "numpy.inf")) for k, v in target.constants],
            frozen=[k for k, v in target.constants if float_tuple(v)]).encode()}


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
