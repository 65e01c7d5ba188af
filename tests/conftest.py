"""Session fixtures: the generated C compiled once into a shared library, and the callers.

``call_c(kernel, *inputs, single=False)`` takes and returns NumPy arrays shaped like the NumPy
backend's; ctypes signatures come from the kernel registry, so new kernels are covered as soon as
they are registered (see ``harness.py`` for ``call_numpy``, ``call_casadi``, ``call_sympy``).
"""
from __future__ import annotations

import shutil

import pytest

import harness


@pytest.fixture(scope="session")
def c_library(tmp_path_factory) -> harness.CLibrary:
    """generated/c/screwgen.c built with ``cc -O2 -shared -fPIC -std=c99``, once per session."""
    if shutil.which("cc") is None:
        pytest.fail("no C compiler `cc` on PATH: install gcc (apt-get install gcc)")
    out = tmp_path_factory.mktemp("clib") / "libscrewgen.so"
    harness.compile_shared(harness.C_SOURCE, out)
    return harness.CLibrary(out, harness.KERNELS)


@pytest.fixture(scope="session")
def call_c(c_library):
    """call_c(kernel, *inputs, single=False) -> array or tuple of arrays."""
    def call(k, *inputs, single=False):
        return c_library.call(k, *inputs, single=single)
    return call


@pytest.fixture(scope="session")
def call_numpy():
    return harness.call_numpy


@pytest.fixture(scope="session")
def call_casadi():
    return harness.call_casadi


@pytest.fixture(scope="session")
def call_sympy():
    return harness.call_sympy


@pytest.fixture(params=["compiled", "pure"])
def numpy_path(request):
    """Run the test with screwgen.numpy's compiled loops, then again in pure NumPy."""
    import screwgen.numpy as sg
    with sg.use_compiled_loops(request.param == "compiled"):
        if request.param == "compiled" and not sg.compiled_loops():
            pytest.fail("screwgen.numpy's compiled loops are not built: run `make`")
        yield request.param
