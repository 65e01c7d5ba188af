"""Kept for importers of the old path: the translation lives in screwgen.codegen.backends.casadi.translate."""
from .backends.casadi.translate import ToCasadi, casadi_function, saved_bytes  # noqa: F401
