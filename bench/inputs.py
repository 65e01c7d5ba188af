"""Random valid arguments for any registered kernel, from its declared shapes.

An SE3 argument is a real rigid transform (uniform random rotation from a unit quaternion, normal
translation, last row 0 0 0 1); SO3 and rotation-like Mat3 arguments (named R..., axes...) are
rotations; se3/SE3Rate have a zero last row; a Scalar is in [0.2, 1.5]; all else standard normal.
"""
from __future__ import annotations

import numpy as np

from screwgen.codegen.registry import Argument


def rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    R = np.empty((n, 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z); R[:, 0, 1] = 2 * (x * y - z * w); R[:, 0, 2] = 2 * (x * z + y * w)
    R[:, 1, 0] = 2 * (x * y + z * w); R[:, 1, 1] = 1 - 2 * (x * x + z * z); R[:, 1, 2] = 2 * (y * z - x * w)
    R[:, 2, 0] = 2 * (x * z - y * w); R[:, 2, 1] = 2 * (y * z + x * w); R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def rigid(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` rigid transforms, shape (n, 4, 4)."""
    H = np.zeros((n, 4, 4))
    H[:, :3, :3] = rotations(rng, n)
    H[:, :3, 3] = rng.normal(size=(n, 3))
    H[:, 3, 3] = 1.0
    return H


def _is_rotation(arg: Argument) -> bool:
    s = arg.shape
    return s.name == "SO3" or (s.name == "Mat3" and arg.name.startswith(("R", "axes"))
                               and "dot" not in arg.name)


def batch(arg: Argument, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` valid values of ``arg``, shape (n, rows, cols)."""
    s = arg.shape
    if s.name == "SE3":
        return rigid(rng, n)
    if _is_rotation(arg):
        return rotations(rng, n)
    if s.scalar:
        return rng.uniform(0.2, 1.5, size=(n, 1, 1))
    m = rng.normal(size=(n, s.rows, s.cols))
    for i, j, v in s.fixed:
        m[:, i, j] = v
    return m


def numpy_shaped(arg: Argument, m: np.ndarray) -> np.ndarray:
    """(n, rows, cols) -> NumPy's trailing shape for the argument ((n,), (n, k) or (n, r, c))."""
    return m.reshape((m.shape[0],) + arg.shape.numpy_shape)
