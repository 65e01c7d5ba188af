"""Random valid arguments for any registered kernel, from its declared types.

The values come from the sampler the tests use (:mod:`screwgen.codegen.support.samples`, its "random" set):
an SE3 argument is a rigid transform (uniform random rotation, normal translation, last row
0 0 0 1), an SO3 argument a rotation, the rate of an argument the rate of a motion through the value
drawn for it (Ṙ = ω̃ R, Ḣ = T̃ H), so3/se3 elements in their matrix form, all else standard normal.
"""
from __future__ import annotations

import numpy as np

from screwgen.codegen.model.registry import Argument, Kernel
from screwgen.codegen.support import samples


def rigid(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` rigid transforms, shape (n, 4, 4)."""
    return samples.rigid(rng, n)


def batches(k: Kernel, n: int, rng: np.random.Generator) -> list[np.ndarray]:
    """``n`` valid input tuples of ``k``, as one array per input of shape (n, rows, cols)."""
    drawn = [samples.draw(k.inputs, rng, "random", i) for i in range(n)]
    return [np.stack(col).reshape((n, a.shape.rows, a.shape.cols)) for a, col in zip(k.inputs, zip(*drawn))]


def numpy_shaped(arg: Argument, m: np.ndarray) -> np.ndarray:
    """(n, rows, cols) -> NumPy's trailing shape for the argument ((n,), (n, k) or (n, r, c))."""
    return m.reshape((m.shape[0],) + arg.shape.numpy_shape)
