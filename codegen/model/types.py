"""Argument and result types of a kernel (a shape, entries fixed by the math, and a meaning).

The types live in :mod:`screwgen.derivations.types`, so that a derivation function can carry its
kernel's signature without importing anything from ``codegen``; this module is the same objects
under the name users import them by (``from screwgen.codegen import SE3, Vec, Mat``).
"""
from screwgen.derivations.types import *  # noqa: F401,F403  (the public types, re-exported)
from screwgen.derivations.types import __all__  # noqa: F401
