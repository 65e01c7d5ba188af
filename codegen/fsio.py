"""Atomic, all-or-nothing writes of a generated tree."""
from __future__ import annotations

import os
import tempfile
from importlib.machinery import EXTENSION_SUFFIXES
from pathlib import Path


def is_build_product(name: str) -> bool:
    """A compiled extension built next to generated sources (not generated, not checked in)."""
    return name.endswith(tuple(EXTENSION_SUFFIXES))


def write_atomic(path: Path, data: bytes) -> bool:
    """Write ``data`` to ``path`` through a temporary file and ``os.replace``; an interrupted run
    leaves either the old file or the new one. Unchanged files are not touched. Returns whether
    the file changed."""
    path = Path(path)
    if path.exists() and path.read_bytes() == data:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return True


def write_tree(root: Path, files: dict[str, bytes], managed: tuple[str, ...] = ()) -> list[str]:
    """Write every file (relative path -> bytes) atomically; then remove files in the ``managed``
    subfolders that this generation no longer produces (a deleted kernel's .casadi file), but not
    the compiled extensions built there.
    Everything is rendered before this is called, so a failure while generating writes nothing."""
    root = Path(root)
    changed = [rel for rel, data in sorted(files.items()) if write_atomic(root / rel, data)]
    for sub in managed:
        d = root / sub
        if not d.is_dir():
            continue
        for p in sorted(d.iterdir()):
            rel = p.relative_to(root).as_posix()
            if (p.is_file() and rel not in files and not p.name.startswith(".")
                    and not is_build_product(p.name)):
                p.unlink()
                changed.append(rel)
    return changed
