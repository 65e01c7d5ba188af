"""Session fixtures: the generated C compiled once into a shared library, and the callers of
``harness.py`` as fixtures (``call_c(kernel, *inputs, single=False)`` takes and returns NumPy
arrays shaped like the NumPy backend's; ctypes signatures come from the kernel registry, so new
kernels are covered as soon as they are registered). ``chapter_lines`` is the chapter's text,
from the file ``$SCREWGEN_CHAPTER`` names.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

import harness
from screwgen.codegen.support.cbridge import CLibrary
from screwgen.derivations.claims.chapter import CHAPTER_FILE, CHAPTER_SHA256

# Property tests decide by their examples alone, never by the clock: no per-example deadline and no
# "too slow" health check, so a slower or busier machine gets the same verdicts.
settings.register_profile("screwgen", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("screwgen")


@pytest.fixture(scope="session")
def c_library() -> CLibrary:
    """generated/c/screwgen.c built with ``cc -O2 -shared -fPIC -std=c99``, once per session."""
    return harness.c_library()


@pytest.fixture(scope="session")
def call_c(c_library):
    """call_c(kernel, *inputs, single=False) -> array or tuple of arrays."""
    return harness.call_c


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


@pytest.fixture(scope="session")
def chapter_lines() -> list[str]:
    """The chapter's lines (``lines[k - 1]`` is line k), read from the file that the environment
    variable SCREWGEN_CHAPTER names, checked to be the text whose SHA-256 the report records.
    The chapter is not part of the repository (it is not ours to copy): without the variable the
    test that needs it is skipped, saying so; `.ci/run` sets it where the file exists."""
    path = os.environ.get("SCREWGEN_CHAPTER")
    if not path:
        pytest.skip(f"SCREWGEN_CHAPTER is not set: it names the chapter's file ({CHAPTER_FILE}), which the "
                    "repository does not hold; set it to check the report's quotes and line numbers")
    return read_chapter(Path(path))  # a variable naming a missing or different file is an error


def read_chapter(path: Path) -> list[str]:
    """The lines of the chapter's file at ``path``, refused unless its SHA-256 is CHAPTER_SHA256."""
    data = path.read_bytes()
    digest = hashlib.sha256(data).hexdigest()
    assert digest == CHAPTER_SHA256, (f"{path} is not the chapter the claims' lines are for: SHA-256 {digest}, "
                                      f"expected {CHAPTER_SHA256} (chapter.CHAPTER_SHA256)")
    return data.decode("utf-8").split("\n")
