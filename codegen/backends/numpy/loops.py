"""The compiled batch loops of the NumPy backend: ``numpy/_loops.c``, a CPython extension that
applies each generated C kernel (``prefix_k`` / ``prefix_k_f``) over rows of the arrays' buffers.

It is built from the generated C, so it renders after the C backend and takes the C's
:func:`digest` from the files already rendered; the NumPy module and
:mod:`screwgen.codegen.build` compute the same digest with the same function, and the extension
carries it, so a build of other generated code is refused. The static part of the extension
(argument checks) is :file:`loops_runtime.c`, included verbatim.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from ..base import Backend, environment, runtime_text
from ..c.model import Param

_HERE = Path(__file__).parent

#: The extension module's name, next to the generated numpy/__init__.py.
LOOPS_MODULE = "_loops"


def digest(files: dict[str, bytes], target) -> str:
    """The digest of the generated C (header, then source) that the loops are built from."""
    return c_digest(files[f"c/{target.name}.h"], files[f"c/{target.name}.c"])


def c_digest(header: bytes, source: bytes) -> str:
    return hashlib.sha256(b"\0".join((header, source))).hexdigest()[:16]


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
    reserved = frozenset()
    reserved_why = "a name of the compiled loops"

    def render(self, lowered, target, files):
        fns = loop_functions(lowered, target.prefix)
        runtime = runtime_text(_HERE / "loops_runtime.c", "/* -- runtime -- */").replace("sg__", f"{target.prefix}__")
        text = environment(_HERE).get_template("loops.c.j2").render(
            banner=target.banner, header=f"{target.name}.h", source=f"{target.name}.c", prefix=target.prefix,
            module=LOOPS_MODULE, functions=fns, digest=digest(files, target), runtime=runtime,
            max_args=max(len(f.args) for f in fns))
        return {f"numpy/{LOOPS_MODULE}.c": text.encode()}
