"""The compiled batch loops behind screwgen.numpy, as a C extension for `pip install`.

Everything else is declared in pyproject.toml. The extension is optional: without a C compiler
the install still succeeds and screwgen.numpy runs in pure NumPy. `make` builds the same
extension in place through screwgen.codegen.build.
"""
from setuptools import Extension, setup

setup(ext_modules=[Extension(
    "screwgen.numpy._loops",
    sources=["generated/numpy/_loops.c", "generated/c/screwgen.c"],
    include_dirs=["generated/c"],
    depends=["generated/c/screwgen.h"],
    extra_compile_args=["-O2", "-fvisibility=hidden"],  # as screwgen.codegen.build.COMPILE_ARGS
    optional=True,
)])
