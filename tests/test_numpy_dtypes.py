"""screwgen.numpy's dtype rule, on both paths and every kernel: float32 arguments compute and
return float32; everything else (integers, bool, float16, longdouble, mixtures) is converted to
float64, computed in float64 and returned as float64. And broadcasting never copies an argument
to the full batch shape.
"""
from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

import screwgen.numpy as sg
from harness import BY_NAME, KERNEL_IDS, KERNELS, assert_close
from screwgen.codegen.support.samples import samples, stack

# dtype -> how its arguments are drawn (values chosen so that their own type overflows)
DRAWS = {
    "uint8": lambda rng, shape: rng.integers(100, 256, shape).astype(np.uint8),
    "int16": lambda rng, shape: rng.integers(-30000, 30000, shape).astype(np.int16),
    "int32": lambda rng, shape: rng.integers(-2**31, 2**31, shape).astype(np.int32),
    "int64": lambda rng, shape: rng.integers(-2**40, 2**40, shape),
    "bool": lambda rng, shape: rng.integers(0, 2, shape).astype(bool),
    "float16": lambda rng, shape: rng.normal(size=shape).astype(np.float16),
    "longdouble": lambda rng, shape: rng.normal(size=shape).astype(np.longdouble),
}


def _tuple(r):
    return r if isinstance(r, tuple) else (r,)


@pytest.mark.parametrize("name", KERNEL_IDS)
def test_every_dtype_computes_in_float64_on_both_paths(name, numpy_path):
    """The result for arguments of each dtype is the result for the same values as float64, and
    float64 (bit for bit: the same float64 computation)."""
    k = BY_NAME[name]
    fn = getattr(sg, name)
    rng = np.random.default_rng(sum(map(ord, name)))
    shapes = [np.shape(x) for x in samples(k, "random", n=1)[0]]
    for dtype in DRAWS:
        for batch in ((5,), ()):
            check_dtype(fn, dtype, batch, shapes, rng, f"{name}({dtype}), {numpy_path} path")


def check_dtype(fn, dtype: str, batch: tuple, shapes: list, rng, what: str) -> None:
    """fn on arguments of ``dtype`` (drawn from DRAWS, batch shape ``batch``) returns float64, bit for
    bit its result on the same values as float64; an AssertionError says what differs."""
    args = [DRAWS[dtype](rng, batch + shape) for shape in shapes]
    got = _tuple(fn(*args))
    with np.errstate(all="ignore"):
        want = _tuple(fn(*[a.astype(np.float64) for a in args]))
    for g, w in zip(got, want):
        assert g.dtype == np.float64, f"{what}: returned {g.dtype}"
        np.testing.assert_array_equal(g, w, err_msg=what)


@pytest.mark.parametrize("name", KERNEL_IDS)
def test_float32_stays_float32_and_a_mixture_computes_in_float64(name, numpy_path):
    k = BY_NAME[name]
    fn = getattr(sg, name)
    args = stack(samples(k, "random", n=4))
    f32 = _tuple(fn(*[a.astype(np.float32) for a in args]))
    ref = _tuple(fn(*[a.astype(np.float32).astype(np.float64) for a in args]))
    for g, r in zip(f32, ref):
        assert g.dtype == np.float32
        assert_close(g, r, 2e-4, what=f"{name} float32, {numpy_path}")
    if len(args) > 1:  # the common type decides: float32 with float16 or int8 is float32,
        for other, want in ((np.float16, np.float32), (np.int8, np.float32), (np.int32, np.float64),
                            (np.float64, np.float64)):  # with int32 or float64 it is float64
            got = _tuple(fn(args[0].astype(np.float32), *[np.round(a).astype(other) for a in args[1:]]))
            assert all(g.dtype == want for g in got), (other, [g.dtype for g in got])


def test_the_cases_the_fallback_used_to_get_wrong(numpy_path):
    """Each computed exactly, not in the arguments' own dtype."""
    T = np.array([0, 0, 0, 10, 10, 10], np.uint8)
    W = np.array([0, 0, 0, 30, 30, 30], np.uint8)
    assert sg.power(W, T) == 900.0  # in uint8: 900 mod 256 = 132, each product 300 -> 44
    big = np.array([300, 300, 300], np.int16)
    assert sg.se3_act(np.eye(4, dtype=np.int16) * 300, big)[0] == 90000.0  # in int16: 24464
    assert_close(sg.so3_exp(np.zeros(3, np.float16)), np.eye(3), 0.0)  # NaN when computed in float16
    assert sg.so3_exp(np.zeros(3, np.longdouble)).dtype == np.float64
    assert sg.so3_hat(np.array([True, False, True])).dtype == np.float64
    assert sg.so3_vee(np.array([[0, 2, 2], [2, 0, 2], [2, 2, 0]], bool).astype(np.uint8) * 200)[0] == 0.0


# --------------------------------------------------------------------------------------------
# broadcasting without materialising
# --------------------------------------------------------------------------------------------

def _poses(shape, seed):
    (H,) = stack(samples(BY_NAME["se3_compose"], "random", n=int(np.prod(shape)), seed=seed))[:1]
    return H.reshape(shape + (4, 4))


@pytest.mark.parametrize("a_shape, b_shape", [((300, 1), (1, 300)), ((300, 1), (300,)), ((1, 300), (300, 1, 1))])
def test_broadcasting_allocates_the_output_and_little_more(a_shape, b_shape, numpy_path):
    A, B = _poses(a_shape, 1), _poses(b_shape, 2)
    tracemalloc.start()
    try:
        out = sg.se3_compose(A, B)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    extra = peak - out.nbytes
    assert out.shape == np.broadcast_shapes(a_shape, b_shape) + (4, 4)
    # an operand copied to the batch shape is out.nbytes more; a block of gathered rows is 2048 x 16
    assert extra < 2_000_000, f"{extra / 1e6:.1f} MB beyond the {out.nbytes / 1e6:.1f} MB output ({numpy_path})"
    full_a = np.broadcast_to(A, out.shape)
    full_b = np.broadcast_to(B, out.shape)
    rng = np.random.default_rng(0)
    for idx in [tuple(rng.integers(0, s) for s in out.shape[:-2]) for _ in range(20)]:
        assert_close(out[idx], full_a[idx] @ full_b[idx], 1e-14, what=f"{idx}")


def test_broadcast_rows_of_every_kind_give_the_elementwise_result(numpy_path):
    """Strided views, stride-0 rows and gathered blocks across a block boundary, vs a Python loop."""
    A, B = _poses((3, 1, 1), 3), _poses((1, 1000), 4)  # batch (3, 1, 1000): 3000 rows, > one block
    p = np.arange(3.0)
    out = sg.se3_compose(A, B)
    full_a, full_b = np.broadcast_to(A, out.shape), np.broadcast_to(B, out.shape)
    for idx in np.ndindex(out.shape[:3]):
        if idx[2] % 97 == 0 or idx[2] in (2047, 2048, 999):
            assert_close(out[idx], full_a[idx] @ full_b[idx], 1e-14, what=f"{idx}")
    y = sg.se3_act(A[:, 0, 0][:, None], np.stack([p, p + 1, p + 2]))  # (3, 1) x (3,)
    assert_close(y, np.einsum("...ij,...j->...i", A[:, 0, 0][:, None, :3, :3], np.stack([p, p + 1, p + 2]))
                 + A[:, 0, 0][:, None, :3, 3], 1e-14)
