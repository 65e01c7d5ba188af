"""The generator's backends: one folder each (printer, templates, static runtime), one tuple of them.

A backend is an object with a ``name``, the identifiers its templates and toolchain reserve, and
``render(lowered kernels, target, files) -> {relative path: bytes}``; optionally the backends whose
files it reads (``requires``: the NumPy loops are compiled with the C and carry its digest) and a
``build`` step for what it rendered (the loops' compilation). :func:`screwgen.codegen.output.generate.render`
loops over :data:`BACKENDS` in order and hands each the files of the backends it requires, no
others; :mod:`screwgen.codegen.output.build` runs the build steps. Adding a backend is a class with those
members, added with :func:`register` (or passed to ``render``); nothing outside its folder names it.
"""
from __future__ import annotations

from ..model.registry import validate_identifier
from .base import Backend, Built, reserved_by
from .c import CBackend
from .casadi import CasadiBackend
from .docs import KernelDoc, kernel_doc
from .numpy import NumPyBackend
from .numpy.loops import NumPyLoopsBackend

#: The backends, in rendering order: C first (the loops and the NumPy module require it).
BACKENDS: tuple[Backend, ...] = (CBackend(), NumPyLoopsBackend(), NumPyBackend(), CasadiBackend())


def check_identifier(name: str, what: str) -> str:
    """``name`` if it is an identifier that no backend of :data:`BACKENDS` reserves, else
    ValueError: for code that picks names for the default backends (a robot reader prefixes a frame
    whose name is reserved)."""
    validate_identifier(name, what)
    why = reserved_by(name, BACKENDS)
    if why is not None:
        raise ValueError(f"{what} {name!r} is reserved in generated code ({why})")
    return name


def register(backend: Backend) -> None:
    """Add a backend to :data:`BACKENDS` (rendered after the built-in ones)."""
    global BACKENDS
    if not isinstance(getattr(backend, "name", None), str) or not callable(getattr(backend, "render", None)):
        raise ValueError(f"backend {backend!r} needs a name and a render method")
    missing = [r for r in getattr(backend, "requires", ()) if r not in {b.name for b in BACKENDS}]
    if missing:
        raise ValueError(f"backend {backend.name!r} requires {', '.join(map(repr, missing))}, which no "
                         "registered backend is")
    if any(b.name == backend.name for b in BACKENDS):
        raise ValueError(f"a backend named {backend.name!r} is already registered")
    BACKENDS = BACKENDS + (backend,)


__all__ = ["BACKENDS", "Backend", "Built", "KernelDoc", "check_identifier", "kernel_doc", "register", "reserved_by",
           "CBackend", "NumPyLoopsBackend", "NumPyBackend", "CasadiBackend"]
