"""Valid inputs for any kernel, drawn by the type of each argument: the one sampler that the tests
(``tests/harness.py``) and the benchmarks (``bench/inputs.py``) share.

What a value must be is the argument's type (``Shape.kind``, :mod:`screwgen.derivations.types`),
never a guess from its name: a rotation for ``SO3``, a rigid transform for ``SE3``, a skew matrix
for ``so3``, ``[[ω̃, v], [0, 0]]`` for ``se3``, and for the rate of an argument (``Rate("R")``) the
rate of a motion through the value drawn for that argument, Ṙ = ω̃ R or Ḣ = T̃ H. Other matrices
are standard normal with their fixed entries set.

Sample sets (the edge cases the tests run every kernel on, after manif and Sophus):

identity            rotations I, translations and vectors 0, rates 0, scalars 1, joint coordinates 0
near_identity       rotation angles and vector entries of size 1e-8
random              uniform random rotations (unit quaternions), standard normal vectors
large_translation   random rotations, translations, linear velocities and forces of size 1e3
                    (angular vectors stay ordinary: their kernels' domain is ‖ω‖ < 2π)
theta_pi            rotations by exactly π (about the coordinate axes first), angular vectors of
                    length π, twists and wrenches whose first three entries have length π
theta_pi_minus/plus the same at π ∓ 1e-9 and π + 1e-9

A mechanism's joint coordinates (``JointVector``) stay within each coordinate's range in every
set (:func:`joint_vector`), and so do those given by their cosines and sines (``CosSinVector``,
:func:`cos_sin` of the same draw).

Deterministic: a set, a kernel and a seed give the same values on every machine.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..model.registry import Argument, Kernel
from ..model.types import Shape

SAMPLE_SETS = ("identity", "near_identity", "random", "large_translation",
               "theta_pi", "theta_pi_minus", "theta_pi_plus")

_ANGLE = {"identity": 0.0, "near_identity": 1e-8, "theta_pi": math.pi,
          "theta_pi_minus": math.pi - 1e-9, "theta_pi_plus": math.pi + 1e-9}


# --------------------------------------------------------------------------------------------
# the math the samples are built with (NumPy only, independent of the derivations)
# --------------------------------------------------------------------------------------------

def hat3(w) -> np.ndarray:
    w = np.asarray(w, dtype=float)
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def hat6(T) -> np.ndarray:
    M = np.zeros((4, 4))
    M[:3, :3] = hat3(T[:3])
    M[:3, 3] = T[3:]
    return M


def rodrigues(axis, angle) -> np.ndarray:
    """Rotation by ``angle`` about the unit ``axis``."""
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    K = hat3(u)
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def quat_to_rot(q) -> np.ndarray:
    """The rotation of the quaternion (w, x, y, z), normalised first."""
    return rotations_from_quaternions(np.asarray(q, dtype=float).reshape(1, 4))[0]


def rotations_from_quaternions(q: np.ndarray) -> np.ndarray:
    """(n, 4) quaternions (w, x, y, z), normalised here, to (n, 3, 3) rotations."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1)],
        axis=-2)


def rp(R, p) -> np.ndarray:
    H = np.eye(4)
    H[:3, :3] = R
    H[:3, 3] = p
    return H


def unit(rng) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


# --------------------------------------------------------------------------------------------
# values of each kind, for one sample set
# --------------------------------------------------------------------------------------------

def rotation(rng, set_name: str = "random", i: int = 0) -> np.ndarray:
    """A rotation of the set; ``i`` picks the axis of the exact π rotations (i < 3)."""
    if set_name in ("random", "large_translation"):
        return quat_to_rot(rng.normal(size=4))
    if set_name == "identity":
        return np.eye(3)
    if set_name == "theta_pi" and i < 3:  # exact rotations by pi about a coordinate axis
        R = -np.eye(3)
        R[i, i] = 1.0
        return R
    return rodrigues(unit(rng), _ANGLE[set_name])


def translation_scale(set_name: str) -> float:
    return {"identity": 0.0, "near_identity": 1e-8, "large_translation": 1e3}.get(set_name, 1.0)


def pose(rng, set_name: str = "random", i: int = 0) -> np.ndarray:
    """A rigid transform of the set (4x4, last row 0 0 0 1)."""
    return rp(rotation(rng, set_name, i), translation_scale(set_name) * rng.normal(size=3))


def vector(rng, n: int, set_name: str = "random", angular: bool = False) -> np.ndarray:
    """A vector (point, twist, wrench) of the set; ``angular``: a rotation vector, which "large
    translations" leave at ordinary size."""
    if set_name == "identity":
        return np.zeros(n)
    if set_name == "near_identity":
        return 1e-8 * rng.normal(size=n)
    if set_name == "random":
        return rng.normal(size=n)
    if set_name == "large_translation":
        v = rng.normal(size=n)
        if n == 6:
            v[3:] *= 1e3  # the linear part of a twist, the force of a wrench
        elif not angular:
            v *= 1e3
        return v
    # theta = pi (and +- 1e-9): a rotation vector of that length, a twist whose angular part is
    angle = _ANGLE[set_name]
    if n == 3:
        return unit(rng) * angle
    if n == 6:
        return np.concatenate([unit(rng) * angle, rng.normal(size=3)])
    return rng.normal(size=n)


def velocity(rng, set_name: str = "random") -> np.ndarray:
    """A twist (ω, v) for the rates: zero at the identity, tiny near it, large v with large p."""
    if set_name == "identity":
        return np.zeros(6)
    if set_name == "near_identity":
        return 1e-8 * rng.normal(size=6)
    T = rng.normal(size=6)
    if set_name == "large_translation":
        T[3:] *= 1e3
    return T


def _rate(s: Shape, rng, set_name, i, values) -> np.ndarray:
    if s.rate_of is not None:
        base = values[s.rate_of]
    else:  # a rate of no argument in particular: of a value drawn for it alone
        base = rotation(rng, set_name, i) if (s.rows, s.cols) == (3, 3) else pose(rng, set_name, i)
    T = velocity(rng, set_name)
    return hat3(T[:3]) @ base if base.shape == (3, 3) else hat6(T) @ base


def _matrix(s: Shape, rng, set_name, i, values) -> np.ndarray:
    v = rng.normal(size=(s.rows, s.cols))
    for fi, fj, fv in s.fixed:
        v[fi, fj] = fv
    return v


def joint_vector(s: Shape, rng, set_name: str = "random") -> np.ndarray:
    """A mechanism's q within each coordinate's range [lower, upper] (``JointVector``): 0 (the
    identity set), 1e-8-sized (near identity), uniform (random, large translation), ±π (or the
    nearest value in range) and π ∓ 1e-9 (the θ = π sets); each clipped into its range."""
    lo, hi = np.array(s.lower), np.array(s.upper)
    n = len(lo)
    if set_name in ("random", "large_translation"):
        return lo + (hi - lo) * rng.random(n)
    if set_name == "identity":
        q = np.zeros(n)
    elif set_name == "near_identity":
        q = 1e-8 * rng.normal(size=n)
    else:
        q = _ANGLE[set_name] * rng.choice((-1.0, 1.0), size=n)
    return np.clip(q, lo, hi)


def cos_sin(revolute: Sequence[bool], q: np.ndarray, coordinates: Sequence[int] | None = None) -> np.ndarray:
    """The ``CosSinVector`` of q (trailing axis): (cos q_k, sin q_k) for a revolute coordinate,
    q_k for another, in q order, for the ``coordinates`` given (default every one)."""
    q = np.asarray(q, dtype=np.float64)
    ks = range(len(revolute)) if coordinates is None else coordinates
    parts = [np.stack([np.cos(q[..., k]), np.sin(q[..., k])], axis=-1) if revolute[k] else q[..., k:k + 1]
             for k in ks]
    return np.concatenate(parts, axis=-1)


def joint_vectors(s: Shape, n: int, rng) -> np.ndarray:
    """``n`` configurations (n, rows) uniform within each coordinate's range, at once: the random
    set's distribution, for large batches."""
    lo, hi = np.array(s.lower), np.array(s.upper)
    return lo + (hi - lo) * rng.random((n, s.rows))


def _scalar(s: Shape, rng, set_name, i, values) -> np.ndarray:
    return np.array(1.0 if set_name == "identity" else float(vector(rng, 1, set_name)[0]))


#: How a value of each kind is drawn: (shape, rng, set, index, values drawn so far) -> array.
DRAW = {
    "pose": lambda s, rng, set_name, i, values: pose(rng, set_name, i),
    "rotation": lambda s, rng, set_name, i, values: rotation(rng, set_name, i),
    "rate": _rate,
    "so3": lambda s, rng, set_name, i, values: hat3(vector(rng, 3, set_name)),
    "se3": lambda s, rng, set_name, i, values: hat6(vector(rng, 6, set_name)),
    "scalar": _scalar,
    "angular": lambda s, rng, set_name, i, values: vector(rng, s.rows, set_name, angular=True),
    "twist": lambda s, rng, set_name, i, values: vector(rng, s.rows, set_name),
    "wrench": lambda s, rng, set_name, i, values: vector(rng, s.rows, set_name),
    "vector": lambda s, rng, set_name, i, values: vector(rng, s.rows, set_name),
    "matrix": _matrix,
    "joints": lambda s, rng, set_name, i, values: joint_vector(s, rng, set_name),
    "joints_cs": lambda s, rng, set_name, i, values: cos_sin(s.revolute, joint_vector(s, rng, set_name)),
    "poses": lambda s, rng, set_name, i, values: np.concatenate([pose(rng, set_name, i) for _ in range(s.count)]),
}


def draw(args: Sequence[Argument], rng, set_name: str = "random", i: int = 0) -> tuple[np.ndarray, ...]:
    """One valid value per argument, in order, each shaped as NumPy sees it (``numpy_shape``)."""
    if set_name not in SAMPLE_SETS:
        raise ValueError(f"unknown sample set {set_name!r} (one of {', '.join(SAMPLE_SETS)})")
    values: dict[str, np.ndarray] = {}
    out = []
    for a in args:
        v = np.asarray(DRAW[a.shape.kind](a.shape, rng, set_name, i, values), dtype=np.float64)
        values[a.name] = v
        out.append(v.reshape(a.shape.numpy_shape))
    return tuple(out)


def samples(k: Kernel, set_name: str, n: int | None = None, seed: int = 0) -> list[tuple[np.ndarray, ...]]:
    """``n`` valid input tuples for ``k`` from one sample set (by default 1 at the identity, 8
    random, 4 otherwise), the same for the same kernel name, set and seed."""
    if n is None:
        n = {"identity": 1, "random": 8}.get(set_name, 4)
    rng = np.random.default_rng([seed, SAMPLE_SETS.index(set_name), sum(map(ord, k.name))])
    return [draw(k.inputs, rng, set_name, i) for i in range(n)]


def stack(sample_list: list[tuple[np.ndarray, ...]]) -> tuple[np.ndarray, ...]:
    """A list of input tuples as one batch (leading axis)."""
    return tuple(np.stack(col) for col in zip(*sample_list))


def rigid(rng, n: int) -> np.ndarray:
    """``n`` random rigid transforms at once, (n, 4, 4): the "random" set's distribution
    (uniform rotations, standard normal translations), vectorised for large batches."""
    H = np.zeros((n, 4, 4))
    H[:, :3, :3] = rotations_from_quaternions(rng.normal(size=(n, 4)))
    H[:, :3, 3] = rng.normal(size=(n, 3))
    H[:, 3, 3] = 1.0
    return H
