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
        super().__init__(*_built(build))
        self.__doc__ = build.__doc__


def _built(build):
    """``build()`` with CasADi's on-the-fly simplifications off (and the caller's setting back
    after): SX would otherwise rewrite the kernel's operations as it builds them (a·(1/b) into
    a/b, x − (x + y) into −y, c₁·(c₂·x) into (c₁c₂)·x), each a different rounding from the C's and
    NumPy's, which compute the kernel's operations in the order written here."""
    before = _casadi.GlobalOptions.getSimplificationOnTheFly()
    _casadi.GlobalOptions.setSimplificationOnTheFly(False)
    try:
        return build()
    finally:
        _casadi.GlobalOptions.setSimplificationOnTheFly(before)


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
