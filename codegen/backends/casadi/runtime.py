"""The static part of every generated CasADi module (``casadi/__init__.py``): the kernels as
``casadi.Function`` objects with their own docstrings, built on first use.

The CasADi backend includes everything below the line ``# -- runtime --`` verbatim, after the
module's docstring, ``import casadi as _casadi`` and ``__all__``; the generated module then defines
one ``_build_<kernel>`` per kernel. The placeholders here keep this file a valid module for linters.
"""
import casadi as _casadi

__all__ = []
# -- runtime --


class _Kernel(_casadi.Function):
    """A kernel as a ``casadi.Function`` whose ``__doc__`` is the kernel's own."""

    def __init__(self, build):
        super().__init__(*build())
        self.__doc__ = build.__doc__


def load(name):
    """A new ``casadi.Function`` of kernel ``name``, built afresh."""
    if name not in __all__:
        raise ValueError(f"no kernel named {name!r}")
    return _Kernel(globals()["_build_" + name])


def __getattr__(name):
    # A kernel's Function is built the first time it is used, so that importing costs little.
    if name in __all__:
        kernel = globals()[name] = load(name)
        return kernel
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))


def _square(x):
    return x * x
