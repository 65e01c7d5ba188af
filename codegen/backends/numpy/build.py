"""The NumPy backend's build: ``numpy/_loops.c`` with ``c/NAME.c`` compiled into the CPython
extension ``numpy/_loops<EXT_SUFFIX>`` that the generated NumPy module loads.

setuptools' compiler driver does the compiling (the one ``pip install`` uses for the chapter's
loops, declared in setup.py). The extension is built in a temporary folder beside it and moved
into place with ``os.replace``, so a failed or interrupted build leaves the previous one. Nothing
is rebuilt while the extension is newer than its sources and holds their digest.
"""
from __future__ import annotations

import hashlib
import os
import sysconfig
import tempfile
from pathlib import Path

from ...files import fsio, manifest

#: The extension module's name, next to the generated numpy/__init__.py.
LOOPS_MODULE = "_loops"

#: Hidden visibility: the kernels' C symbols stay inside the extension, so two generated trees
#: with the same prefix can be loaded in one process.
COMPILE_ARGS = ("-O2", "-fvisibility=hidden")


def c_digest(header: bytes, source: bytes) -> str:
    """The digest of generated C (header, then source) that the loops carry, and the NumPy module
    beside them: an extension built from other C is refused."""
    return hashlib.sha256(b"\0".join((header, source))).hexdigest()[:16]


def extension_path(tree: str | Path) -> Path:
    return Path(tree) / "numpy" / (LOOPS_MODULE + sysconfig.get_config_var("EXT_SUFFIX"))


def has_loops(tree: str | Path) -> bool:
    """Whether the tree holds the loops' source (the NumPy backend rendered there)."""
    return (Path(tree) / "numpy" / f"{LOOPS_MODULE}.c").is_file()


def sources(tree: str | Path) -> tuple[Path, Path, Path]:
    """(loops source, kernel source, kernel header) of a generated tree."""
    tree = Path(tree)
    loops = tree / "numpy" / f"{LOOPS_MODULE}.c"
    # The target that wrote the loops names its C (c/NAME.c); other C in c/ is not its business.
    name = manifest.owner(tree, f"numpy/{LOOPS_MODULE}.c")
    kernels = [tree / "c" / f"{name}.c"] if name else sorted((tree / "c").glob("*.c"))
    if not loops.is_file() or len(kernels) != 1 or not kernels[0].is_file():
        raise FileNotFoundError(f"{tree} is not a generated tree (needs numpy/{LOOPS_MODULE}.c and "
                                "its c/NAME.c)")
    return loops, kernels[0], kernels[0].with_suffix(".h")


def digest(tree: str | Path) -> str:
    """The digest of the tree's generated C, computed as the loops backend computed the one its
    loops source carries."""
    _, source, header = sources(tree)
    return c_digest(header.read_bytes(), source.read_bytes())


def is_current(tree: str | Path) -> bool:
    """Whether the built extension is newer than the tree's sources and holds the digest of its C
    (a string constant). Either alone can be fooled: times by copies that keep them (cp -p, tar),
    the digest by an edit of the loops source alone."""
    so = extension_path(tree)
    if not so.is_file():
        return False
    built = so.stat().st_mtime_ns
    if any(p.stat().st_mtime_ns > built for p in sources(tree)):
        return False
    return f"{digest(tree)}\0".encode() in so.read_bytes()


def build_loops(tree: str | Path, force: bool = False) -> tuple[Path, bool]:
    """Compile the tree's loops unless current; returns (extension path, whether it was built).
    Raises RuntimeError when the build fails (the compiler's complaint, or no setuptools)."""
    tree = Path(tree)
    with fsio.locked(tree):  # not while a generation rewrites the sources (re-entrant within one)
        fsio.remove_leftovers(tree, ("numpy",))  # build folders of killed builds: no live run owns them
        return _build_loops(tree, force)


def _build_loops(tree: Path, force: bool) -> tuple[Path, bool]:
    loops, kernels, header = sources(tree)
    target = extension_path(tree)
    if not force and is_current(tree):
        return target, False
    try:
        from setuptools import Distribution, Extension
        from setuptools.command.build_ext import build_ext
    except ImportError as e:  # a dependency of screwgen, but an environment may lack it
        raise RuntimeError(f"building {target} needs setuptools: {e}") from e
    with tempfile.TemporaryDirectory(prefix=fsio.BUILD_PREFIX, dir=target.parent) as tmp:
        ext = Extension(LOOPS_MODULE, sources=[str(loops), str(kernels)], include_dirs=[str(header.parent)],
                        depends=[str(header)], extra_compile_args=list(COMPILE_ARGS))
        cmd = build_ext(Distribution({"name": "screwgen-loops", "ext_modules": [ext]}))
        cmd.build_lib = str(Path(tmp) / "lib")
        cmd.build_temp = str(Path(tmp) / "obj")
        cmd.force = True
        try:
            cmd.ensure_finalized()
            cmd.run()
        except Exception as e:  # setuptools raises its own CompileError/LinkError classes
            raise RuntimeError(f"building {target} failed: {e}") from e
        os.replace(Path(cmd.get_ext_fullpath(LOOPS_MODULE)), target)
    return target, True
