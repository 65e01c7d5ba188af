"""The CasADi backend: one ``casadi.Function`` per kernel, built over SX from the lowered
expressions (:mod:`.translate`), and ``casadi/__init__.py`` that exposes them by kernel name.

CasADi itself is imported only when this backend renders.
"""
from __future__ import annotations

from pathlib import Path

from ..base import Backend, environment
from ..numpy import PYTHON_GROUPS, docstring_text

_HERE = Path(__file__).parent


class CasadiBackend(Backend):
    name = "casadi"
    reserved_groups = PYTHON_GROUPS + (
        ("a name of the generated CasADi module", frozenset("load".split())),)
    reserved_prefixes = ("_",)

    def render(self, lowered, target, files):
        from . import translate  # imports casadi

        out, fns = {}, []
        for low in lowered:
            out[f"casadi/{low.kernel.name}.casadi"] = translate.saved_bytes(translate.casadi_function(low))
            fns.append({"name": low.kernel.name, "summary": docstring_text(low.kernel.summary),
                        "inputs": [a.name for a, _ in low.inputs], "outputs": [a.name for a, _ in low.outputs]})
        out["casadi/__init__.py"] = environment(_HERE).get_template("module.py.j2").render(
            banner=target.banner, functions=fns).encode()
        return out
