"""A lowered kernel as a ``casadi.Function`` in this process: the builder that the generated module
holds (:mod:`.source`, the ``builder.j2`` template), executed here. Benchmarks and tests build
Functions with it; the generated module's Functions are the same graphs by construction.
"""
from __future__ import annotations

import functools
from pathlib import Path

import casadi as ca

from ...lowering import Lowered
from ..base import environment
from . import runtime
from .source import casadi_source


@functools.lru_cache(maxsize=1)
def _builder_template():
    return environment(Path(__file__).parent).get_template("builder.j2").module.builder


def builder_source(low: Lowered, summary: str = "", doc: tuple[str, ...] = ()) -> str:
    """The Python function ``_build_<kernel>`` that returns the Function's constructor arguments."""
    return str(_builder_template()({"name": low.kernel.name, "summary": summary, "doc": doc,
                                    "source": casadi_source(low)}))


def casadi_function(low: Lowered) -> ca.Function:
    namespace = {"_casadi": ca, "_square": runtime._square}
    exec(compile(builder_source(low), f"<casadi builder of {low.kernel.name}>", "exec"), namespace)
    return ca.Function(*runtime._built(namespace[f"_build_{low.kernel.name}"]))
