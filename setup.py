"""The package layout and the compiled batch loops behind screwgen.numpy, for `pip install`.

Metadata and dependencies are declared in pyproject.toml. The packages are found here, not listed
there: every folder under codegen/ and derivations/ is a subpackage of screwgen.codegen or
screwgen.derivations, so a new one cannot be left out of the wheel (and setuptools does not warn
about an importable folder it was not told of). generated/c and generated/report ship as the data
packages screwgen.c (the C sources, `screwgen c-sources DIR`) and screwgen.report (the proofs).

The extension is optional: without a C compiler the install still succeeds and screwgen.numpy
runs in pure NumPy. `make` builds the same extension in place through screwgen.codegen.output.build.
"""
from pathlib import Path

from setuptools import Extension, setup

# import name -> folder; the top level of the repository is fixed, the import namespace is one.
ROOTS = {"screwgen.derivations": "derivations", "screwgen.codegen": "codegen",
         "screwgen.conventions": "conventions",
         "screwgen.numpy": "generated/numpy", "screwgen.casadi": "generated/casadi",
         "screwgen.c": "generated/c", "screwgen.report": "generated/report"}


def subpackages(name: str, folder: str) -> dict[str, str]:
    """name -> folder for the folder and every folder below it that holds files (not caches or
    hidden folders such as a build's temporaries)."""
    out = {name: folder}
    for sub in sorted(Path(folder).rglob("*")):
        parts = sub.relative_to(folder).parts
        if (sub.is_dir() and not any(p == "__pycache__" or p.startswith(".") for p in parts)
                and any(p.is_file() for p in sub.iterdir())):
            out[".".join((name, *parts))] = sub.as_posix()
    return out


PACKAGES = {k: v for name, folder in ROOTS.items() for k, v in subpackages(name, folder).items()}
# Data beside the Python: templates, the C sources and header, the proof report, serialised CasADi.
DATA = ["*.j2", "*.h", "*.c", "*.md", "*.json", "*.html", "*.casadi"]

setup(
    package_dir=PACKAGES,
    packages=list(PACKAGES),
    package_data={name: DATA for name in PACKAGES},
    exclude_package_data={"screwgen.numpy": ["_loops.c"]},
    ext_modules=[Extension(
        "screwgen.numpy._loops",
        sources=["generated/numpy/_loops.c", "generated/c/screwgen.c"],
        include_dirs=["generated/c"],
        depends=["generated/c/screwgen.h"],
        extra_compile_args=["-O2", "-fvisibility=hidden"],  # as screwgen.codegen.output.build.COMPILE_ARGS
        optional=True,
    )],
)
