"""screwgen's code generator: the kernel registry, the lowering, and the C99, NumPy and CasADi
emitters. Public API for declaring your own kernels:

    from screwgen.codegen import kernel, SE3, Vec3, Vec6, Mat3, Scalar

or, declared as data, ``declare(KernelSpec(name, inputs, outputs, func, summary, equation, claims))``.
"""
from .registry import Argument, Kernel, KernelSpec, declare, kernel, kernels_of, validate_identifier
from .types import (SE3, SO3, Angular, JointVector, Mat, Mat3, Mat3x6, Mat4, Mat6, Poses, Rate, Scalar, SE3Rate,
                    Shape, SO3Rate, Twist, Vec, Vec3, Vec6, Wrench, se3, so3)

__all__ = ["Argument", "Kernel", "KernelSpec", "declare", "kernel", "kernels_of", "validate_identifier", "Shape", "Mat", "Vec",
           "Rate", "Scalar", "Vec3", "Vec6", "Mat3", "Mat4", "Mat6", "Mat3x6", "SE3", "SO3", "so3",
           "se3", "Angular", "Twist", "Wrench", "SO3Rate", "SE3Rate",
           "JointVector", "Poses"]
