"""The generator's backends: one folder each (printer, templates, static runtime), one tuple of them.

A backend is an object with a ``name``, the identifiers its templates and toolchain reserve, and
``render(lowered kernels, target, files rendered so far) -> {relative path: bytes}``.
:func:`screwgen.codegen.generate.render` loops over :data:`BACKENDS` in order, so a backend may read
what an earlier one rendered (the NumPy loops take the digest of the generated C). Adding a backend
is a class with those three members, added with :func:`register` (or passed to ``render``); nothing
outside its folder names it.
"""
from __future__ import annotations

from .base import Backend, reserved_by
from .c import CBackend
from .casadi import CasadiBackend
from .docs import KernelDoc, kernel_doc
from .numpy import NumPyBackend
from .numpy.loops import NumPyLoopsBackend

#: The backends, in rendering order: C first (the loops are built from it), the loops before the
#: NumPy module (which checks their digest).
BACKENDS: tuple[Backend, ...] = (CBackend(), NumPyLoopsBackend(), NumPyBackend(), CasadiBackend())


def register(backend: Backend) -> None:
    """Add a backend to :data:`BACKENDS` (rendered after the built-in ones)."""
    global BACKENDS
    if not isinstance(getattr(backend, "name", None), str) or not callable(getattr(backend, "render", None)):
        raise ValueError(f"backend {backend!r} needs a name and a render method")
    if any(b.name == backend.name for b in BACKENDS):
        raise ValueError(f"a backend named {backend.name!r} is already registered")
    BACKENDS = BACKENDS + (backend,)


__all__ = ["BACKENDS", "Backend", "KernelDoc", "kernel_doc", "register", "reserved_by",
           "CBackend", "NumPyLoopsBackend", "NumPyBackend", "CasadiBackend"]
