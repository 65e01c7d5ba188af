"""The sampler keyed by type (screwgen.codegen.support.samples), which tests and bench share, and the
SymPy reference keyed by the kernel object."""
from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from harness import KERNELS, ROOT, assert_close, call_sympy
from screwgen.codegen import kernel
from screwgen.codegen.chapter.kernels import se3_act
from screwgen.codegen.model.types import SE3, SO3, Rate, Scalar, Vec3, so3
from screwgen.codegen.support import samples as sampling
from screwgen.codegen.support.samples import SAMPLE_SETS, samples
from screwgen.derivations import se3 as se3_math

ANGLE = {"identity": 0.0, "near_identity": 1e-8, "theta_pi": math.pi,
         "theta_pi_minus": math.pi - 1e-9, "theta_pi_plus": math.pi + 1e-9}


def rotation_angle(R) -> float:
    """The angle of a rotation from its skew and symmetric parts (accurate at 0 and at π)."""
    s = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return math.atan2(np.linalg.norm(s), np.trace(R) - 1.0)


def assert_rotation(R, what):
    assert_close(R @ R.T, np.eye(3), rtol=1e-14, what=f"{what}: R Rᵀ")
    assert abs(np.linalg.det(R) - 1.0) < 1e-14, f"{what}: det {np.linalg.det(R)}"


def assert_skew(M, scale, what):
    assert_close(M + M.T, np.zeros((3, 3)), rtol=1e-14, scale=max(1.0, scale), what=f"{what}: not skew")


def check_value(shape, v, values, set_name, what):
    """The invariant each kind promises, on one drawn value."""
    kind = shape.kind
    if kind == "rotation":
        assert_rotation(v, what)
        if set_name in ANGLE and set_name != "near_identity":
            # a rotation by the set's angle (θ > π is the rotation by 2π − θ about −n)
            a = ANGLE[set_name]
            assert abs(rotation_angle(v) - min(a, 2 * math.pi - a)) < 1e-12, f"{what}: angle"
    elif kind == "pose":
        assert np.array_equal(v[3], [0.0, 0.0, 0.0, 1.0]), f"{what}: last row {v[3]}"
        assert_rotation(v[:3, :3], what)
    elif kind == "rate":
        base = values[shape.rate_of]
        if base.shape == (3, 3):  # Ṙ Rᵀ = ω̃
            assert_skew(v @ base.T, np.abs(v).max(), f"{what}: Ṙ Rᵀ")
        else:  # Ḣ H⁻¹ = T̃ ∈ se(3)
            assert np.array_equal(v[3], np.zeros(4)), f"{what}: last row {v[3]}"
            T_hat = v @ np.linalg.inv(base)
            assert_skew(T_hat[:3, :3], np.abs(v).max(), f"{what}: Ḣ H⁻¹")
    elif kind == "so3":
        assert np.array_equal(v, -v.T), f"{what}: not skew"
    elif kind == "se3":
        assert np.array_equal(v[3], np.zeros(4)) and np.array_equal(v[:3, :3], -v[:3, :3].T), what
    elif kind == "angular" and set_name == "near_identity":  # entries of size 1e-8
        assert 0 < np.linalg.norm(v) < 1e-7, what
    elif kind == "angular" and set_name in ANGLE:  # a rotation vector of the set's angle
        assert abs(np.linalg.norm(v) - ANGLE[set_name]) <= 4e-15 * max(1.0, ANGLE[set_name]), what


@pytest.mark.parametrize("k", KERNELS, ids=[k.name for k in KERNELS])
def test_every_sample_is_valid_for_its_type(k):
    for set_name, xs in ((s, xs) for s in SAMPLE_SETS for xs in samples(k, s)):
        values = {}
        for a, v in zip(k.inputs, xs):
            assert v.shape == a.shape.numpy_shape and np.isfinite(v).all(), (k.name, a.name)
            m = v.reshape(a.shape.rows, a.shape.cols)
            for i, j, fv in a.shape.fixed:
                assert m[i, j] == fv, (k.name, a.name, i, j)
            values[a.name] = m
            check_value(a.shape, m if not a.shape.vector else v, values, set_name,
                        f"{k.name}.{a.name} ({set_name})")


def test_sample_sets_reach_the_edge_cases():
    R = [sampling.rotation(np.random.default_rng(0), "theta_pi", i) for i in range(3)]
    for i, Ri in enumerate(R):  # exactly π about each coordinate axis
        expected = -np.eye(3)
        expected[i, i] = 1.0
        assert np.array_equal(Ri, expected)
    rng = np.random.default_rng(1)
    assert np.array_equal(sampling.rotation(rng, "identity"), np.eye(3))
    near = sampling.rotation(rng, "near_identity")
    assert 0 < np.abs(near - np.eye(3)).max() < 2e-8
    big = sampling.pose(rng, "large_translation")
    assert np.linalg.norm(big[:3, 3]) > 10
    assert np.linalg.norm(sampling.vector(rng, 3, "large_translation", angular=True)) < 10


def test_samples_are_deterministic_and_keyed_by_seed():
    k = KERNELS[0]
    a, b, c = samples(k, "random"), samples(k, "random"), samples(k, "random", seed=1)
    assert all(np.array_equal(x, y) for s, t in zip(a, b) for x, y in zip(s, t))
    assert not np.array_equal(a[0][0], c[0][0])
    with pytest.raises(ValueError, match="unknown sample set 'halfway'"):
        sampling.draw(k.inputs, np.random.default_rng(0), "halfway")


def test_a_rate_of_a_named_argument_is_the_rate_of_that_argument():
    """The rate follows the argument it is declared the rate of, wherever that argument is."""
    def two(A: SO3, B: SO3, B_dot: Rate("A")) -> Vec3:
        """Ḃ is declared the rate of A, not of B."""
        return A[:, 0]

    k = kernel("two", outputs=("out",))(two)
    for A, B, B_dot in samples(k, "random"):
        assert_skew(B_dot @ A.T, 1.0, "Ḃ Aᵀ")
        assert np.abs((B_dot @ B.T) + (B_dot @ B.T).T).max() > 1e-3  # not a rate of B


def test_bench_draws_from_the_same_sampler():
    """bench/inputs.py: valid inputs for every kernel, the rates consistent with their motion
    (the old bench drew R_dot as a normal matrix, the rate of no motion)."""
    sys.path.insert(0, str(ROOT))
    try:
        from bench import inputs
    finally:
        sys.path.remove(str(ROOT))
    rng = np.random.default_rng(5)
    for k in KERNELS:
        pool = inputs.batches(k, 6, rng)
        assert [p.shape for p in pool] == [(6, a.shape.rows, a.shape.cols) for a in k.inputs]
        for n in range(6):
            values = {}
            for a, p in zip(k.inputs, pool):
                v = p[n] if not a.shape.vector else p[n].reshape(-1)
                values[a.name] = p[n]
                check_value(a.shape, v, values, "random", f"bench {k.name}.{a.name}")
    H = inputs.rigid(rng, 1000)
    assert np.array_equal(H[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (1000, 1)))
    assert_close(np.einsum("nij,nkj->nik", H[:, :3, :3], H[:, :3, :3]), np.tile(np.eye(3), (1000, 1, 1)),
                 rtol=1e-14, what="rigid: R Rᵀ")


def test_sympy_reference_is_keyed_by_the_kernel_object():
    """A user kernel named like one of the chapter's is evaluated as itself (H p + p), and the
    chapter's kernel of that name is still H p, in either order."""
    def act_plus(H: SE3, p: Vec3) -> Vec3:
        """H p + p."""
        return se3_math.act(H, p) + p

    mine = kernel("se3_act", outputs=("p_j",))(act_plus)
    (H, p), = samples(se3_act, "random", 1)
    expected = H[:3, :3] @ p + H[:3, 3]
    assert_close(call_sympy(se3_act, H, p), expected, what="chapter se3_act")
    assert_close(call_sympy(mine, H, p), expected + p, what="user se3_act")
    assert_close(call_sympy(se3_act, H, p), expected, what="chapter se3_act after the user's")


def test_scalar_and_generic_inputs():
    def f(s: Scalar, W: so3) -> Scalar:
        """s."""
        return s

    k = kernel("scalar_kernel", outputs=("out",))(f)
    (s, W), = samples(k, "identity")
    assert s.shape == () and s == 1.0 and np.array_equal(W, np.zeros((3, 3)))
