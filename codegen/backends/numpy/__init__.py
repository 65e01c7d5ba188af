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

from pathlib import Path

from ..base import Backend, environment, runtime_text
from ..docs import kernel_doc
from ..python_text import PYTHON_GROUPS, constants, float_tuple, notes, py_function
from ...lowering import Lowered
from . import loops
from .printer import ScrewgenNumPyPrinter

_HERE = Path(__file__).parent


def doc_lines(low: Lowered) -> tuple[str, ...]:
    """The kernel's documentation facts worded for NumPy callers (the summary is the first line)."""
    return tuple(kernel_doc(low).facts()) + (
        "Returns new arrays; the inputs are never written.",)


class NumPyBackend(Backend):
    name = "numpy"
    requires = ("c",)  # the module checks that its compiled loops were built from this very C (its digest)
    reserved_groups = PYTHON_GROUPS + (
        ("a name of the generated NumPy module", frozenset(
            "numpy os warnings importlib compiled_loops use_compiled_loops".split())),)
    reserved_prefixes = ("sg_", "_")  # the kernels' locals sg_*, the module's own _names

    def render(self, lowered, target, files):
        env = environment(_HERE)
        return {"numpy/__init__.py": env.get_template("module.py.j2").render(
            banner=target.banner, functions=[py_function(low, ScrewgenNumPyPrinter, doc_lines(low)) for low in lowered],
            runtime=runtime_text(_HERE / "runtime.py", "# -- runtime --"),
            digest=loops.digest(files, target), loops_module=loops.LOOPS_MODULE,
            c_source=f"c/{target.name}.c", notes=notes(target),
            constants=constants(target, "numpy.array(({}))", "numpy.inf"),
            frozen=[k for k, v in target.constants if float_tuple(v)]).encode()}
