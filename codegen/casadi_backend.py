"""Kept for importers of the old path: the translation lives in screwgen.codegen.backends.casadi.translate."""
from .backends.casadi.translate import casadi_function  # noqa: F401
