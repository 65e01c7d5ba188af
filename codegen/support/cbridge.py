"""Call generated C from Python: compile a generated source into a shared library and bind every
kernel with ctypes from its declaration (``void prefix_k(in..., out...)``).

For tests, benchmarks and integrators checking their own generated kernels:

    lib = CLibrary.build("generated/c/screwgen.c", chapter_kernels(), workdir)
    H = lib.call(k, H1, H2)                  # NumPy arrays in and out, any leading batch shape
    H32 = lib.call(k, H1, H2, single=True)   # the float kernel sg_k_f
"""
from __future__ import annotations

import ctypes
import functools
import subprocess
from pathlib import Path

import numpy as np

from ..model.registry import Kernel


def compile_shared(source: str | Path, out: str | Path, cc: str = "cc") -> Path:
    """``cc -O2 -shared -fPIC -std=c99 source -lm``; raises with the compiler's message on failure."""
    source, out = Path(source), Path(out)
    cmd = [cc, "-O2", "-shared", "-fPIC", "-std=c99", "-I", str(source.parent), "-o", str(out),
           str(source), "-lm"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"compiling {source} failed:\n{' '.join(cmd)}\n{r.stderr}")
    return out


def batched(k: Kernel, inputs, one):
    """Apply ``one(list_of_single_inputs) -> outputs`` over the broadcast batch axes of ``inputs``
    (shaped like the NumPy backend's arguments); returns arrays shaped like its results."""
    if len(inputs) != len(k.inputs):
        raise TypeError(f"{k.name} takes {len(k.inputs)} inputs, got {len(inputs)}")
    arrs = [np.asarray(x, dtype=np.float64) for x in inputs]
    batches = []
    for a, x in zip(k.inputs, arrs):
        tr = a.shape.numpy_shape
        if x.ndim < len(tr) or x.shape[x.ndim - len(tr):] != tr:
            raise ValueError(f"{k.name}: argument {a.name} must have trailing shape {tr}, got {x.shape}")
        batches.append(x.shape[:x.ndim - len(tr)])
    batch = np.broadcast_shapes(*batches)
    arrs = [np.broadcast_to(x, batch + a.shape.numpy_shape) for a, x in zip(k.inputs, arrs)]
    outs = [np.empty(batch + a.shape.numpy_shape) for a in k.outputs]
    for idx in np.ndindex(*batch):
        res = one([x[idx] for x in arrs])
        for o, r in zip(outs, res):
            o[idx] = r
    outs = [o[()] if o.ndim == 0 else o for o in outs]
    return outs[0] if len(outs) == 1 else tuple(outs)


class CLibrary:
    """ctypes bindings of a compiled generated source, built from the kernel declarations."""

    def __init__(self, path: str | Path, kernels: list[Kernel], prefix: str = "sg"):
        self.lib = ctypes.CDLL(str(path))
        self.prefix = prefix
        self.kernels = {k.name: k for k in kernels}

    @classmethod
    def build(cls, source: str | Path, kernels: list[Kernel], workdir: str | Path, prefix: str = "sg",
              cc: str = "cc") -> "CLibrary":
        out = Path(workdir) / (Path(source).stem + ".so")
        return cls(compile_shared(source, out, cc), kernels, prefix)

    @functools.lru_cache(maxsize=None)
    def function(self, name: str, single: bool = False):
        k = self.kernels[name]
        ct = ctypes.c_float if single else ctypes.c_double
        f = getattr(self.lib, f"{self.prefix}_{name}" + ("_f" if single else ""))
        f.argtypes = [ctypes.POINTER(ct)] * (len(k.inputs) + len(k.outputs))
        f.restype = None
        return f

    def call_raw(self, k: Kernel, buffers, single: bool = False) -> None:
        """Call with explicit flat, C-contiguous buffers (inputs then outputs); aliasing allowed."""
        f = self.function(k.name, single)
        ct = ctypes.c_float if single else ctypes.c_double
        f(*[b.ctypes.data_as(ctypes.POINTER(ct)) for b in buffers])

    def call(self, k: Kernel, *inputs, single: bool = False):
        """Inputs rounded to the kernel's precision; outputs returned as float64 arrays."""
        dt = np.float32 if single else np.float64

        def one(xs):
            ins = [np.ascontiguousarray(x, dtype=dt).reshape(-1) for x in xs]
            for a, b in zip(k.inputs, ins):
                if b.size != a.shape.size:
                    raise ValueError(f"{k.name}: argument {a.name} has {b.size} numbers, needs {a.shape.size}")
            outs = [np.full(a.shape.size, np.nan, dtype=dt) for a in k.outputs]
            self.call_raw(k, ins + outs, single)
            return [o.astype(np.float64).reshape(a.shape.numpy_shape) for a, o in zip(k.outputs, outs)]

        return batched(k, inputs, one)
