"""NaN in, NaN out: a NaN in any input entry of any kernel reaches every output entry that depends
on that entry, in every way every backend runs (``harness.WAYS``: C double and float, NumPy
compiled and pure in float64 and float32, CasADi).

Which output entries depend on which input entry is found without screwgen's expressions: an
entry depends on an input entry if moving that input entry by a small amount moves it (NumPy
kernel, two perturbations, on valid samples from several sample sets). A guard that keeps a branch
finite with ``fmax(x, c)`` fails here (C's and CasADi's ``fmax(NaN, c)`` is ``c``): the guards
compare and select, so that a NaN falls through.
"""
from __future__ import annotations

import functools

import numpy as np
import pytest

from harness import BY_NAME, KERNEL_IDS, KERNELS, WAYS, Way, as_tuple, call_numpy
from screwgen.codegen.support.samples import samples

SETS = ("identity", "near_identity", "random", "theta_pi_minus", "theta_pi")
PER_SET = 1
DELTAS = (1e-6, -3.7e-7)


def _entries(k):
    """(argument index, flat index) of every input entry the kernel may read (not fixed ones)."""
    out = []
    for ai, a in enumerate(k.inputs):
        fixed = {fi * a.shape.cols + fj for fi, fj, _ in a.shape.fixed}
        out += [(ai, j) for j in range(a.shape.size) if j not in fixed]
    return out


def _inputs(k):
    return [inp for s in SETS for inp in samples(k, s, n=PER_SET)]


def _flat(outs) -> np.ndarray:
    """Outputs of a batch as one (batch, entries) array."""
    outs = as_tuple(outs)
    n = outs[0].shape[0]
    return np.concatenate([np.asarray(o, dtype=np.float64).reshape(n, -1) for o in outs], axis=1)


def _with(k, inputs, changes):
    """A batch: one row per (sample, entry, value), the entry of the sample set to the value."""
    rows = []
    for inp in inputs:
        for ai, j, v in changes:
            xs = [np.array(x, dtype=np.float64, copy=True) for x in inp]
            xs[ai].reshape(-1)[j] = xs[ai].reshape(-1)[j] + v if np.isfinite(v) else v
            rows.append(xs)
    return tuple(np.stack(col) for col in zip(*rows))


@functools.lru_cache(maxsize=None)
def dependence(name: str) -> np.ndarray:
    """(samples, entries, outputs) bool: output entry moves when the input entry is moved."""
    k = BY_NAME[name]
    inputs, entries = _inputs(k), _entries(k)
    base = _flat(call_numpy(k, *(np.stack(c) for c in zip(*inputs))))
    dep = np.zeros((len(inputs), len(entries), base.shape[1]), dtype=bool)
    for d in DELTAS:
        moved = _flat(call_numpy(k, *_with(k, inputs, [(ai, j, d) for ai, j in entries])))
        moved = moved.reshape(len(inputs), len(entries), -1)
        dep |= moved != base[:, None, :]
    return dep


def lost_nan(k, way: Way) -> np.ndarray:
    """(samples, entries, outputs) bool: a NaN put in the input entry did not reach an output entry
    that depends on it, running the kernel ``way``."""
    inputs, entries = _inputs(k), _entries(k)
    batch = _with(k, inputs, [(ai, j, np.nan) for ai, j in entries])
    got = _flat(way.call(k, *batch)).reshape(len(inputs), len(entries), -1)
    return dependence(k.name) & ~np.isnan(got)


@pytest.mark.parametrize("way", WAYS, ids=[w.label for w in WAYS])
@pytest.mark.parametrize("k", KERNELS, ids=KERNEL_IDS)
def test_nan_in_any_entry_reaches_every_output_that_depends_on_it(k, way):
    assert dependence(k.name).any(), f"{k.name}: no output moved when its inputs were moved"
    lost = lost_nan(k, way)
    if lost.any():
        s, e, o = np.argwhere(lost)[0]
        ai, j = _entries(k)[e]
        raise AssertionError(
            f"{k.name} ({way.label}): NaN in {k.inputs[ai].name}[{j}] of sample {s} ({SETS[s // PER_SET]}) "
            f"is lost in output entry {o} (of {lost.sum()} that lost the NaN)")
