"""Generate C99, NumPy and CasADi code for a set of kernels: registry → lowering → emitters → files.

    python -m screwgen.codegen                    # the chapter's kernels into generated/
    screwgen generate my_kernels.py --out DIR     # a user's own module

Everything is rendered in memory first; only then are files written, each atomically, so a failed
or interrupted generation leaves the previous tree intact. Output is deterministic: no dates, no
versions, sorted where order is not the declaration order.
"""
from __future__ import annotations

import importlib.util
import sys
import traceback
from pathlib import Path
from types import MappingProxyType

from .. import backends as _backends
from ..backends.base import check_names
from ..chapter import CHAPTER_MODULES, CHAPTER_SOURCE, CHAPTER_TARGET, chapter_kernels  # noqa: F401 (public here too)
from ..chapter import check_apart
from ..chapter import check_unique as _check_unique
from ..lowering import Lowered, lower
from ..files.manifest import Changes, write_outputs
from ..model.registry import Kernel, validate_identifier
from ..model.target import BANNER, MAKE, Target, regenerate_with  # noqa: F401 (public here too)


class UserModuleError(Exception):
    """A user's kernel module could not be read or imported; the message says which and why."""


def load_user_module(path: str | Path):
    """Import a user's kernel module from a file path (its kernels are its own Kernel objects).
    Raises FileNotFoundError for no such file, ValueError for a name that is not an identifier,
    UserModuleError when it cannot be read or raises anything while it is imported."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such kernel module: {path}")
    if path.suffix != ".py":
        raise ValueError(f"kernel module {path} is not a .py file")
    stem = validate_identifier(path.stem, "module name")
    try:
        path.read_bytes()  # a plain message for an unreadable file, before the import machinery
    except OSError as e:
        raise UserModuleError(f"cannot read kernel module {path}: {e.strerror or e}") from e
    spec = importlib.util.spec_from_file_location(f"screwgen_user_{stem}", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    try:
        spec.loader.exec_module(mod)
    except BaseException as e:
        del sys.modules[spec.name]
        if isinstance(e, KeyboardInterrupt):  # the user's Ctrl-C, not the module's error
            raise
        raise UserModuleError(f"importing kernel module {path} failed: {_where(e, path)}") from e
    return mod


def _where(e: Exception, path: Path) -> str:
    """``Kind: message`` and the line of ``path`` (or of the file with a SyntaxError) it came from."""
    if isinstance(e, SyntaxError):
        return f"{type(e).__name__}: {e.msg} ({e.filename}, line {e.lineno})"
    lines = [f.lineno for f in traceback.extract_tb(e.__traceback__)
             if Path(f.filename).resolve() == path.resolve()]
    return f"{type(e).__name__}: {e}" + (f" ({path}, line {lines[-1]})" if lines else "")


def render(kernels: list[Kernel], target: Target, lowered: list[Lowered] | None = None,
           backends=None) -> dict[str, bytes]:
    """All generated files (relative path -> bytes) for ``kernels``, rendered in memory by each
    backend in turn (default :data:`screwgen.codegen.backends.BACKENDS`). A backend reads the
    files of the backends it ``requires`` (rendered before it) and no others."""
    validate_identifier(target.name, "target name")
    validate_identifier(target.prefix, "C prefix")
    _check_unique(kernels)
    backends = _backends.BACKENDS if backends is None else tuple(backends)
    check_names(kernels, target, backends)
    lows = lowered if lowered is not None else [lower(k) for k in kernels]
    files: dict[str, bytes] = {}
    by_backend: dict[str, dict[str, bytes]] = {}
    for b in backends:
        theirs = {}
        for name in b.requires:
            if name not in by_backend:
                raise ValueError(f"backend {b.name!r} requires backend {name!r} rendered before it "
                                 f"(rendering {', '.join(repr(x.name) for x in backends)}): add {name!r} "
                                 f"ahead of {b.name!r}")
            theirs.update(by_backend[name])
        mine = b.render(lows, target, MappingProxyType(theirs))
        for rel, data in mine.items():
            if rel in files:
                raise ValueError(f"backend {b.name} renders {rel}, which another backend rendered")
            files[rel] = data
        by_backend[b.name] = dict(mine)
    return files


def generate(kernels: list[Kernel], out: str | Path, target: Target, backends=None) -> Changes:
    """Render, then write as ``target.name``'s outputs in ``out`` (screwgen.codegen.files.manifest: only
    its own files are replaced or removed; a file it did not write is an error, nothing written).
    Returns what was added, replaced and removed (as a sequence: the paths that changed). Kernels
    other than the chapter's must keep their C apart from screwgen's own (:func:`..chapter.check_apart`)."""
    check_apart(kernels, target)
    files = render(kernels, target, backends=backends)
    return write_outputs(Path(out), target.name, files, target.source)

