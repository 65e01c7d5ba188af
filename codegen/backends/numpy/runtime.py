"""The static part of every generated NumPy module (``numpy/__init__.py``): loading the compiled
loops, switching paths, validating and broadcasting arguments.

The NumPy backend includes everything below the line ``# -- runtime --`` verbatim, after the
module's docstring; the generated module then defines ``__all__``, ``_DIGEST``, ``_BUILT``,
``_loops`` and the kernels. The placeholders here keep this file a valid module for linters.
"""
_BUILT = _loops = None
# -- runtime --
import importlib.machinery
import importlib.util
import os
import warnings

import numpy

# Rows per block: each block is evaluated component-major in cache (see screwgen.codegen.backends.numpy).
_BLOCK = 2048


def _load_loops(module, digest):
    """The compiled loops ``module`` beside this file if they were built from the C of ``digest``,
    else None (with a warning when they exist but cannot be used)."""
    # By file next to this one, so that a tree loaded by path (not importable as a package) finds it too.
    here = os.path.dirname(os.path.abspath(__file__))
    paths = [os.path.join(here, module + s) for s in importlib.machinery.EXTENSION_SUFFIXES]
    paths = [p for p in paths if os.path.isfile(p)]
    if not paths:
        return None
    spec = importlib.util.spec_from_file_location(__name__ + "." + module, paths[0])
    try:
        loops = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(loops)
    except ImportError as e:
        warnings.warn(f"{__name__}: cannot load {paths[0]} ({e}); using pure NumPy", RuntimeWarning, 2)
        return None
    if getattr(loops, "DIGEST", None) != digest:
        warnings.warn(f"{__name__}: the compiled loops in {loops.__file__} were built from other "
                      "generated code; using pure NumPy (rebuild with `make`)", RuntimeWarning, 2)
        return None
    return loops


def compiled_loops():
    """True when kernels run in the compiled loops, False for pure NumPy."""
    return _loops is not None


class use_compiled_loops:
    """``use_compiled_loops(False)`` switches to pure NumPy, ``use_compiled_loops()`` back to the
    compiled loops (if built). As a context manager, only for the ``with`` block."""

    def __init__(self, flag=True):
        global _loops
        self._before = _loops
        _loops = _BUILT if flag else None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        global _loops
        _loops = self._before


_F64, _F32 = numpy.dtype(numpy.float64), numpy.dtype(numpy.float32)


def _plain(a, shape):
    """A C-contiguous, aligned, writeable float64 array of exactly ``shape``: the one-pose fast path."""
    return type(a) is numpy.ndarray and a.shape == shape and a.dtype == _F64 and a.flags.carray


def _rows(a, dtype):
    """``a`` (rows, size) as the compiled loops take it: ``dtype``, aligned, contiguous rows."""
    if a.dtype != dtype or not a.flags.aligned or (a.shape[1] > 1 and a.strides[1] != a.itemsize):
        return numpy.array(a, dtype, order="C")  # a fresh, hence aligned, copy
    return a


def _prepare(kernel, args):
    """Validate shapes, broadcast the batch axes; return (n, batch, dtype, [(n, size) arrays]).
    Each argument is (name, value, trailing shape, size)."""
    arrays, batches = [], []
    for name, value, shape, size in args:
        a = value if type(value) is numpy.ndarray else numpy.asarray(value)
        if a.dtype.kind not in "fiub":
            raise ValueError(f"{kernel}: argument {name} must be a real array, got dtype {a.dtype}")
        k = a.ndim - len(shape)
        if k < 0 or a.shape[k:] != shape:
            want = "(..., " + ", ".join(str(s) for s in shape) + ")" if shape else "(...)"
            raise ValueError(f"{kernel}: argument {name} must have shape {want}, got {a.shape}")
        arrays.append(a)
        batches.append(a.shape[:k])
    batch = batches[0]
    if any(b != batch for b in batches):
        try:
            batch = numpy.broadcast_shapes(*batches)
        except ValueError:
            raise ValueError(f"{kernel}: batch shapes {batches} of the arguments do not broadcast") from None
    # The dtype rule (module docstring); result_type also gives native byte order for big-endian.
    dtype = _F32 if numpy.result_type(*arrays) == _F32 else _F64
    n = 1
    for s in batch:
        n *= s
    flat = []
    for (name, value, shape, size), a, b in zip(args, arrays, batches):
        if a.dtype != dtype:
            a = a.astype(dtype)  # the argument's own size, before any broadcast
        if b == batch:
            flat.append(a.reshape(n, size))
        else:
            flat.append(_broadcast_rows(a, b, batch, n, size))
    return n, batch, dtype, flat


def _broadcast_rows(a, own, batch, n, size):
    """``a`` (batch ``own``) broadcast to ``batch`` as (n, size) rows without a copy of that size:
    a strided view when the broadcast batch axes merge into one row stride (a repeated pose: stride
    0), otherwise a _Gathered that builds the rows of each block on demand."""
    a = numpy.ascontiguousarray(a)
    own = (1,) * (len(batch) - len(own)) + own
    steps, step = [], size * a.itemsize  # each batch axis' row stride in the broadcast view
    for o in reversed(own):
        steps.append(step if o != 1 else 0)
        step *= o
    steps.reverse()
    axes = [(s, st) for s, st in zip(batch, steps) if s != 1]
    if all(st == st2 * s2 for (s, st), (s2, st2) in zip(axes, axes[1:])):
        row = axes[-1][1] if axes else 0
        return numpy.lib.stride_tricks.as_strided(a, (n, size), (row, a.itemsize), writeable=False)
    return _Gathered(a.reshape(-1, size), own, batch, n)


class _Gathered:
    """Rows of an argument broadcast to the batch, gathered for a block at a time: ``g[s:e]`` is the
    (e - s, size) array of batch rows s..e-1, ``g[i]`` one row."""

    def __init__(self, rows, own, batch, n):
        self.rows, self.batch, self.shape, self.dtype = rows, batch, (n, rows.shape[1]), rows.dtype
        self.scale, m = [], 1  # flat batch index digit d of axis j -> own row += d * scale[j]
        for o in reversed(own):
            self.scale.append(m if o != 1 else 0)
            m *= o
        self.scale.reverse()

    def __getitem__(self, key):
        flat = numpy.arange(key.start, key.stop) if isinstance(key, slice) else key
        digits = numpy.unravel_index(flat, self.batch)
        return self.rows[sum(d * m for d, m in zip(digits, self.scale) if m)]


def _gathered_loops(loop, n, dtype, inputs, outputs):
    """Run compiled ``loop`` over n rows block by block, gathering each block's rows."""
    for s in range(0, n, _BLOCK):
        e = min(s + _BLOCK, n)
        loop(e - s, *[_rows(a[s:e], dtype) for a in inputs], *[o[s:e] for o in outputs])


def _finish(out, batch, shape):
    out = out.reshape(batch + shape)
    return out[()] if out.ndim == 0 else out
