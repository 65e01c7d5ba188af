"""screwgen's code generator: the kernel registry, the lowering, and the C99, NumPy and CasADi
emitters. Public API for declaring your own kernels:

    from screwgen.codegen import kernel, SE3, Vec3, Vec6, Mat3, Scalar

or, declared as data, ``declare(KernelSpec(name, inputs, outputs, func, summary, equation, claims))``.
"""
import importlib
import os
import signal
import sys

if os.path.basename(sys.argv[0] if sys.argv else "") == "screwgen":
    # The screwgen program itself (its console script): until its main() answers Ctrl-C, which
    # is after SymPy's imports, Ctrl-C ends it with main's one line and exit status 130.
    def _interrupted_early(*_):
        os.write(2, b"screwgen: interrupted\n")
        os._exit(130)

    signal.signal(signal.SIGINT, _interrupted_early)

__all__ = ["Argument", "Kernel", "KernelSpec", "declare", "kernel", "kernels_of", "validate_identifier", "Shape",
           "Mat", "Vec", "Rate", "Scalar", "Vec3", "Vec6", "Mat3", "Mat4", "Mat6", "Mat3x6", "SE3", "SO3", "so3",
           "se3", "Angular", "Twist", "Wrench", "SO3Rate", "SE3Rate",
           "JointVector", "Poses"]

_REGISTRY = {"Argument", "Kernel", "KernelSpec", "declare", "kernel", "kernels_of", "validate_identifier"}


def __getattr__(name: str):
    # Imported when first used, so that importing a submodule (the command line's, before it can
    # answer Ctrl-C) does not import SymPy first.
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module = importlib.import_module(".model.registry" if name in _REGISTRY else ".model.types", __name__)
    value = getattr(module, name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
