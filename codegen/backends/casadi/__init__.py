"""The CasADi backend: ``casadi/__init__.py``, generated Python that builds one ``casadi.Function``
per kernel over SX from the lowered expressions (:mod:`.source`; :mod:`.translate` runs the same
builders in process). Readable, diffable, and loadable on any CasADi
that has SX, unlike a serialised Function, whose format is bound to the CasADi that wrote it.
The module's static part is :file:`runtime.py`, included verbatim.
"""
from __future__ import annotations

from pathlib import Path

from ..base import Backend, environment, runtime_text
from ..docs import kernel_doc
from ..python_text import PYTHON_GROUPS, constants, docstring_text, notes
from .source import casadi_source

_HERE = Path(__file__).parent


def doc_lines(low) -> tuple[str, ...]:
    """The kernel's documentation facts worded for CasADi users."""
    d = kernel_doc(low)
    shapes = lambda args: ", ".join(f"{a.name} ({r}x{c})" for a, (_, r, c) in args)  # noqa: E731
    src = casadi_source(low)
    return tuple(d.facts()) + (
        f"casadi.Function {d.name}: inputs {shapes(zip(d.inputs, src.inputs))} -> outputs "
        f"{', '.join(f'{n} ({r}x{c})' for n, r, c, _ in src.outputs)}; called by name, it returns a dict "
        "of the outputs by name.",)


class CasadiBackend(Backend):
    name = "casadi"
    reserved_groups = PYTHON_GROUPS + (
        ("a name of the generated CasADi module", frozenset("load".split())),)
    reserved_prefixes = ("_", "sg_")  # the module's own _names, the lowering's temporaries sg_tN

    def render(self, lowered, target, files):
        fns = [{"name": low.kernel.name, "summary": docstring_text(low.kernel.summary),
                "doc": tuple(docstring_text(line) for line in doc_lines(low)), "source": casadi_source(low)}
               for low in lowered]
        return {"casadi/__init__.py": environment(_HERE).get_template("module.py.j2").render(
            banner=docstring_text(target.banner), functions=fns,
            notes=notes(target), constants=constants(target, "_casadi.DM([{}])", "_casadi.inf"),
            runtime=runtime_text(_HERE / "runtime.py", "# -- runtime --")).encode()}
