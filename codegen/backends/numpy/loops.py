"""The compiled batch loops of the NumPy backend: ``numpy/_loops.c``, a CPython extension that
applies each generated C kernel (``prefix_k`` / ``prefix_k_f``) over rows of the arrays' buffers.

It is compiled with the generated C, and carries the C's :func:`digest` so that the NumPy module
refuses an extension built from other C: so it requires the C backend and reads the C it rendered.
The NumPy module and the build (:mod:`.build`) compute the same digest with the same function.
The static part of the extension (argument checks) is :file:`loops_runtime.c`, included verbatim.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..base import Backend, Built, environment, runtime_text
from ..c import C_GROUPS, check_c_names
from ..c import reserved as r
from ..c.model import Param
from ..c.printer import ascii_text
from .build import LOOPS_MODULE, build_loops, c_digest, has_loops

_HERE = Path(__file__).parent


def digest(files, target) -> str:
    """The digest of the generated C (header, then source) that the loops are built from."""
    return c_digest(files[f"c/{target.name}.h"], files[f"c/{target.name}.c"])


@dataclass(frozen=True)
class LoopFunction:
    """One kernel of the compiled batch loops: ``prefix_k`` / ``prefix_k_f`` applied over rows."""

    name: str
    c_name: str
    args: tuple[Param, ...]  # inputs, then outputs

    @property
    def n_in(self) -> int:
        return sum(not a.output for a in self.args)

    @property
    def n_out(self) -> int:
        return sum(a.output for a in self.args)


def loop_functions(lows, prefix: str) -> list[LoopFunction]:
    return [LoopFunction(low.kernel.name, f"{prefix}_{low.kernel.name}",
                         tuple(Param(a.name, a.shape.size, False) for a, _ in low.inputs)
                         + tuple(Param(a.name, a.shape.size, True) for a, _ in low.outputs))
            for low in lows]


class NumPyLoopsBackend(Backend):
    name = "numpy loops"
    requires = ("c",)
    without_build = "the NumPy module will run in pure NumPy"
    reserved_groups = C_GROUPS + (
        ("a name <Python.h> brings (<stdio.h>, <stdlib.h>, <errno.h>, method flags)", r.HOSTED),
        ("the compiled loops' own attribute", frozenset({"DIGEST", LOOPS_MODULE})),
    )
    reserved_prefixes = ("sg_",)

    def why_reserved(self, name, prefixes=True):
        why = super().why_reserved(name, prefixes)
        if why is None and re.match(r"E[0-9A-Z]", name):
            why = "<errno.h> (which <Python.h> includes) reserves E followed by a digit or capital"
        if why is None and re.match(r"P[yY](_|[A-Z])", name):
            why = "a CPython API name (Py_*, PyXxx, PY_*)"
        return why

    def check(self, kernels, target):
        check_c_names(self, kernels, target, r.toolchain_macros(True),
                      "the C compiler here with <Python.h> (cc -dM -E)")

    def render(self, lowered, target, files):
        fns = loop_functions(lowered, target.prefix)
        runtime = runtime_text(_HERE / "loops_runtime.c", "/* -- runtime -- */").replace("sg__", f"{target.prefix}__")
        text = environment(_HERE).get_template("loops.c.j2").render(
            banner=ascii_text(target.banner), header=f"{target.name}.h", source=f"{target.name}.c", prefix=target.prefix,
            module=LOOPS_MODULE, functions=fns, digest=digest(files, target), runtime=runtime,
            max_args=max(len(f.args) for f in fns))
        return {f"numpy/{LOOPS_MODULE}.c": text.encode()}

    def build(self, tree, force=False):
        if not has_loops(tree):
            return []
        path, built = build_loops(tree, force)
        return [Built("compiled loops", path, built)]
