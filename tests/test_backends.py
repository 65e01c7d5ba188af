"""Every registered kernel in every backend of ``harness.CALLERS`` (C double and float, NumPy compiled
and pure, in float64 and float32, CasADi) agrees with the SymPy expressions.

The reference is the kernel's own symbolic output (``k.symbolic()``) evaluated in mpmath with 40
digits at the very inputs given to the backends, so a disagreement is an emitter bug (printing,
CSE, storage order, precision), never a sampling artefact; a float version is compared with its
backend's double version on the float-rounded inputs. Inputs are valid for the kernel (rigid
transforms, rotations, rates of a motion) and come from the sample sets identity, near identity
(1e-8), random, large translations (1e3) and rotations by π and π ± 1e-9.
"""
from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np
import pytest

from harness import (CALLERS, KERNEL_IDS, KERNELS, RTOL_FLOAT, as_tuple, assert_close, assert_outputs_close,
                     call_numpy, call_sympy, casadi_function, casadi_to_numpy)
from screwgen.codegen.support.samples import SAMPLE_SETS, samples, stack

by_kernel = pytest.mark.parametrize("k", KERNELS, ids=KERNEL_IDS)
multi_input = pytest.mark.parametrize("k", [k for k in KERNELS if len(k.inputs) > 1],
                                      ids=[k.name for k in KERNELS if len(k.inputs) > 1])
by_backend = pytest.mark.parametrize("backend", list(CALLERS))


def _float_scale(inputs, outputs) -> float:
    """The scale of a float32 comparison: rounding errors of the inputs' products show up in
    the outputs' absolute error (Ḣ H⁻¹ with |p| = 1e3 loses three digits of v), so the scale is
    the largest of 1, the outputs and the inputs."""
    vals = [np.max(np.abs(x), initial=0.0) for x in inputs]
    vals += [np.max(np.abs(o[np.isfinite(o)]), initial=0.0) for o in outputs]
    return max(1.0, *map(float, vals))


# --------------------------------------------------------------------------------------------
# values
# --------------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def _reference(k, set_name: str):
    """(the sample set's batch, the SymPy expressions at it)."""
    batch = stack(samples(k, set_name))
    return batch, call_sympy(k, *batch)


@pytest.mark.parametrize("set_name", SAMPLE_SETS)
@by_kernel
@by_backend
def test_every_backend_equals_the_sympy_expression(backend, k, set_name):
    """Every way the backend runs in double, to 1e-12 of the outputs' scale."""
    batch, ref = _reference(k, set_name)
    for way in CALLERS[backend]:
        if not way.single:
            assert_outputs_close(k, way.call(k, *batch), ref, what=f"{way.label}, {set_name}")


@pytest.mark.parametrize("set_name", SAMPLE_SETS)
@by_kernel
@pytest.mark.parametrize("backend", [b for b, ways in CALLERS.items() if any(w.single for w in ways)])
def test_every_float_version_equals_its_double_version_on_the_same_inputs(backend, k, set_name):
    """A backend's float kernel (sg_k_f; NumPy on float32) against its double one on the
    float-rounded inputs (the double one is checked against SymPy), to 1e-5 of the inputs' and
    outputs' scale."""
    ways = CALLERS[backend]
    double = next(w for w in ways if not w.single)
    for way in (w for w in ways if w.single):
        for inputs in samples(k, set_name):
            rounded = tuple(x.astype(np.float32).astype(np.float64) for x in inputs)
            ref = as_tuple(double.call(k, *rounded))
            got = as_tuple(way.call(k, *rounded))
            scale = _float_scale(rounded, ref)
            for a, g, r in zip(k.outputs, got, ref):
                assert_close(g, r, RTOL_FLOAT, scale=scale, what=f"{k.name}.{a.name} {way.label}, {set_name}")


def test_assert_close_fails_on_nan_and_on_mismatch():
    """The helper every comparison rests on must not pass NaNs or real differences."""
    with pytest.raises(AssertionError):
        assert_close(np.array([1.0, np.nan]), np.array([1.0, 2.0]))
    with pytest.raises(AssertionError):
        assert_close(np.array([1.0, 2.0]), np.array([1.0, np.nan]))
    with pytest.raises(AssertionError):
        assert_close(np.array([np.nan, np.nan]), np.array([np.nan, np.nan]))
    with pytest.raises(AssertionError):
        assert_close(np.array([1.0, 2.0 + 1e-9]), np.array([1.0, 2.0]))
    with pytest.raises(AssertionError):
        assert_close(np.array([np.inf]), np.array([1e300]))
    assert_close(np.array([1.0, np.inf]), np.array([1.0 + 1e-13, np.inf]))


@by_kernel
@by_backend
def test_nan_in_gives_nan_out(backend, k):
    """NumPy's convention (DESIGN): a NaN in an entry the kernel reads reaches an output."""
    sym = k.symbolic()
    used = set()
    for _, m in sym.outputs:
        for e in m:
            used |= e.free_symbols
    (inputs,) = samples(k, "random", n=1)
    for (a, m), x in zip(sym.inputs, inputs):
        read = [i for i, e in enumerate(m) if e in used]
        if not read:
            continue
        bad = [v.copy() for v in inputs]
        flat = bad[[b.name for b in k.inputs].index(a.name)].reshape(-1)
        flat[read[0]] = np.nan
        for way in CALLERS[backend]:
            out = way.call(k, *bad)
            assert any(np.isnan(o).any() for o in as_tuple(out)), f"{k.name}: NaN in {a.name} lost by {way.label}"


@pytest.mark.parametrize("k", [k for k in KERNELS if any(a.shape.fixed for a in k.inputs)],
                         ids=[k.name for k in KERNELS if any(a.shape.fixed for a in k.inputs)])
@by_backend
def test_fixed_entries_of_inputs_are_not_read(backend, k):
    """The last row of an SE(3) input (and of Ḣ, T̃) is fixed by the math: garbage there changes nothing."""
    (inputs,) = samples(k, "random", n=1)
    dirty = [x.copy() for x in inputs]
    for a, x in zip(k.inputs, dirty):
        for i, j, _ in a.shape.fixed:
            x[i, j] = np.nan
    for way in CALLERS[backend]:
        clean = way.call(k, *inputs)
        assert_outputs_close(k, way.call(k, *dirty), clean, rtol=0.0, what=f"{way.label} with NaN in fixed entries")


# --------------------------------------------------------------------------------------------
# NumPy: batching, broadcasting, shape errors
# --------------------------------------------------------------------------------------------

def _loop(k, inputs, batch):
    """The NumPy kernel applied sample by sample over ``batch``."""
    outs = [np.empty(batch + a.shape.numpy_shape) for a in k.outputs]
    for idx in np.ndindex(*batch):
        res = as_tuple(call_numpy(k, *[np.broadcast_to(x, batch + a.shape.numpy_shape)[idx]
                                       for a, x in zip(k.inputs, inputs)]))
        for o, r in zip(outs, res):
            o[idx] = r
    return tuple(outs)


@pytest.mark.parametrize("batch", [(), (5,), (2, 3)], ids=["scalar", "5", "2x3"])
@by_kernel
def test_numpy_batches_like_a_loop(k, batch, numpy_path):
    n = math.prod(batch)
    flat = stack(samples(k, "random", n=n, seed=1))
    inputs = tuple(x.reshape(batch + a.shape.numpy_shape) for a, x in zip(k.inputs, flat))
    got = as_tuple(call_numpy(k, *inputs))
    for a, g in zip(k.outputs, got):
        assert np.shape(g) == batch + a.shape.numpy_shape, (k.name, a.name, np.shape(g))
    assert_outputs_close(k, got, _loop(k, inputs, batch), rtol=1e-15, what=f"batch {batch}")


@multi_input
def test_numpy_broadcasts_between_arguments(k, numpy_path):
    # the first argument varies along axis 0 (2, 1), the others along axis 1 (3,)
    draws = samples(k, "random", n=6, seed=2)
    inputs = []
    for i, a in enumerate(k.inputs):
        col = np.stack([d[i] for d in draws])
        inputs.append(col[:2].reshape((2, 1) + a.shape.numpy_shape) if i == 0 else col[:3])
    got = as_tuple(call_numpy(k, *inputs))
    assert_outputs_close(k, got, _loop(k, inputs, (2, 3)), rtol=1e-15, what="broadcast (2,1) x (3,)")
    # one argument unbatched, another batched
    single = [inputs[0][0, 0]] + [x for x in inputs[1:]]
    got = as_tuple(call_numpy(k, *single))
    assert_outputs_close(k, got, _loop(k, single, (3,)), rtol=1e-15, what="broadcast () x (3,)")


def _wrong_shapes(shape: tuple[int, ...]):
    if len(shape) == 1:
        return [(shape[0] + 1,), (shape[0], 1), (1, shape[0] - 1)]
    r, c = shape
    wrong = [(r, c + 1), (r * c,), (r + 1, c)]
    if r != c:
        wrong.append((c, r))
    return wrong


@by_kernel
def test_numpy_wrong_shape_names_kernel_argument_and_expected_shape(k):
    (good,) = samples(k, "random", n=1)
    for i, a in enumerate(k.inputs):
        if a.shape.scalar:
            continue  # any array is a batch of scalars
        want = "(..., " + ", ".join(map(str, a.shape.numpy_shape)) + ")"
        for bad_shape in _wrong_shapes(a.shape.numpy_shape):
            args = list(good)
            args[i] = np.zeros(bad_shape)
            with pytest.raises(ValueError) as e:
                call_numpy(k, *args)
            msg = str(e.value)
            assert k.name in msg and a.name in msg and want in msg, msg


@multi_input
def test_numpy_incompatible_batches_raise_naming_the_kernel(k):
    draws = samples(k, "random", n=3, seed=3)
    inputs = [np.stack([d[i] for d in draws[:2 if i == 0 else 3]]) for i in range(len(k.inputs))]
    with pytest.raises(ValueError, match=k.name):
        call_numpy(k, *inputs)


# --------------------------------------------------------------------------------------------
# CasADi: SX, MX, names
# --------------------------------------------------------------------------------------------

@by_kernel
def test_casadi_names_and_shapes_follow_the_declaration(k):
    f = casadi_function(k)
    assert f.name() == k.name
    assert f.name_in() == [a.name for a in k.inputs]
    assert f.name_out() == [a.name for a in k.outputs]
    for i, a in enumerate(k.inputs):
        assert (f.size1_in(i), f.size2_in(i)) == (a.shape.rows, a.shape.cols)
    for i, a in enumerate(k.outputs):
        assert (f.size1_out(i), f.size2_out(i)) == (a.shape.rows, a.shape.cols)


@pytest.mark.parametrize("sym", [ca.SX, ca.MX], ids=["SX", "MX"])
@by_kernel
def test_casadi_symbolic_call_gives_the_same_numbers(k, sym):
    f = casadi_function(k)
    xs = [sym.sym(a.name, a.shape.rows, a.shape.cols) for a in k.inputs]
    res = f(*xs)
    res = list(res) if isinstance(res, (tuple, list)) else [res]
    for r in res:
        assert isinstance(r, sym)
    g = ca.Function("g", xs, res)
    (inputs,) = samples(k, "random", n=1, seed=4)
    got = g(*[ca.DM(x.reshape(a.shape.rows, a.shape.cols)) for a, x in zip(k.inputs, inputs)])
    got = got if isinstance(got, (tuple, list)) else (got,)
    got = tuple(casadi_to_numpy(v, a) for v, a in zip(got, k.outputs))
    assert_outputs_close(k, got, call_sympy(k, *inputs), what=f"CasADi via {sym.__name__}")


@by_kernel
def test_casadi_call_by_keyword_names(k):
    f = casadi_function(k)
    (inputs,) = samples(k, "random", n=1, seed=5)
    kw = {a.name: ca.DM(x.reshape(a.shape.rows, a.shape.cols)) for a, x in zip(k.inputs, inputs)}
    res = f(**kw)
    assert sorted(res) == sorted(a.name for a in k.outputs)
    got = tuple(casadi_to_numpy(res[a.name], a) for a in k.outputs)
    assert_outputs_close(k, got, call_sympy(k, *inputs), what="CasADi by keyword")


# --------------------------------------------------------------------------------------------
# C: in-place use
# --------------------------------------------------------------------------------------------

def _alias_cases():
    cases = []
    for k in KERNELS:
        for o, out in enumerate(k.outputs):
            same = [i for i, a in enumerate(k.inputs) if a.shape.size == out.shape.size]
            for i in same:
                cases.append(pytest.param(k, o, (i,), id=f"{k.name}-{out.name}={k.inputs[i].name}"))
            if len(same) > 1:
                cases.append(pytest.param(k, o, tuple(same), id=f"{k.name}-{out.name}=all"))
    return cases


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("k,o,aliased", _alias_cases())
def test_c_output_may_alias_inputs(k, o, aliased, single, c_library):
    """e.g. sg_se3_compose(A, B, A) and sg_se3_compose(A, A, A) (A = A·A) give the plain result."""
    dt = np.float32 if single else np.float64
    for set_name in ("random", "large_translation", "theta_pi"):
        for inputs in samples(k, set_name, n=2, seed=6):
            ins = [np.ascontiguousarray(x, dtype=dt).reshape(-1) for x in inputs]
            if len(aliased) > 1:  # the same array for all those inputs
                for i in aliased[1:]:
                    ins[i] = ins[aliased[0]].copy()
            outs = [np.full(a.shape.size, np.nan, dt) for a in k.outputs]
            c_library.call_raw(k, [x.copy() for x in ins] + outs, single)
            shared = ins[aliased[0]].copy()
            bufs = [shared if i in aliased else x.copy() for i, x in enumerate(ins)]
            out_bufs = [shared if j == o else np.full(a.shape.size, np.nan, dt)
                        for j, a in enumerate(k.outputs)]
            c_library.call_raw(k, bufs + out_bufs, single)
            for j, a in enumerate(k.outputs):
                assert_close(out_bufs[j], outs[j], rtol=0.0,
                             what=f"{k.name}.{a.name} with {k.outputs[o].name} aliasing "
                                  f"{[k.inputs[i].name for i in aliased]} ({set_name})")
