"""screwgen's code generator: the kernel registry, the lowering, and the C99, NumPy and CasADi
emitters. Public API for declaring your own kernels:

    from screwgen.codegen import kernel, SE3, Vec3, Vec6, Mat3, Scalar
"""
from .registry import Argument, Kernel, kernel, kernels_of, validate_identifier
from .types import SE3, SO3, Mat, Mat3, Mat3x6, Mat4, Mat6, Scalar, SE3Rate, Shape, Vec, Vec3, Vec6, se3

__all__ = ["Argument", "Kernel", "kernel", "kernels_of", "validate_identifier", "Shape", "Mat", "Vec",
           "Scalar", "Vec3", "Vec6", "Mat3", "Mat4", "Mat6", "Mat3x6", "SE3", "SO3", "SE3Rate", "se3"]
