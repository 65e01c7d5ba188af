"""The chapter's C sources as installed with the package: ``screwgen c-sources DIR``.

The wheel ships ``generated/c`` as the data package ``screwgen.c`` (``screwgen.h``,
``screwgen.c``), so a firmware build can take the C from an installed screwgen without a clone.
Copying never overwrites a file the command did not write: a file already in ``DIR`` must have
the bytes being written, or those recorded in ``DIR/.screwgen-c-sources`` (the digests of the
files it wrote there last time, so that it can update its own unmodified copies after an
upgrade). Anything else is refused with an error naming the file, and nothing is written.
"""
from __future__ import annotations

import hashlib
import importlib.util
import json
from pathlib import Path

from ..files import fsio

#: In DIR: the name -> sha256 of each file c-sources wrote there.
MANIFEST = ".screwgen-c-sources"


def source_dir() -> Path:
    """The installed ``screwgen.c`` folder (in an editable install: generated/c)."""
    spec = importlib.util.find_spec("screwgen.c")
    for d in (spec.submodule_search_locations or []) if spec else []:
        if (Path(d) / "screwgen.h").is_file():
            return Path(d)
    raise FileNotFoundError("the C sources (screwgen.c/screwgen.h) are not installed with this screwgen")


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def copy_c_sources(dest: str | Path) -> list[str]:
    """Copy screwgen.h and screwgen.c into ``dest`` (created if missing). Returns the names of
    the files written or updated; raises ValueError naming a file it would overwrite but did not
    write."""
    src, dest = source_dir(), Path(dest)
    files = {p.name: p.read_bytes() for p in sorted(src.iterdir()) if p.suffix in (".h", ".c")}
    if dest.exists() and not dest.is_dir():
        raise ValueError(f"{dest} exists and is not a folder")
    recorded: dict[str, str] = {}
    if (dest / MANIFEST).is_file():
        try:
            recorded = dict(json.loads((dest / MANIFEST).read_text()))
        except (ValueError, TypeError):
            raise ValueError(f"{dest / MANIFEST} is not c-sources' record of what it wrote") from None
    for name, data in files.items():
        target = dest / name
        if target.is_dir() or target.is_symlink():
            raise ValueError(f"{target} is not a file that c-sources wrote; not replacing it")
        if target.exists():
            old = _sha256(target.read_bytes())
            if old != _sha256(data) and recorded.get(name) != old:
                raise ValueError(f"{target} exists and was not written by screwgen c-sources "
                                 "(or was edited since); move it away or choose another folder")
    if (dest / MANIFEST).exists() and not (dest / MANIFEST).is_file():
        raise ValueError(f"{dest / MANIFEST} is not a file")
    dest.mkdir(parents=True, exist_ok=True)
    manifest = json.dumps({name: _sha256(data) for name, data in files.items()}, indent=1, sort_keys=True)
    changed = fsio.write_tree(dest, {**files, MANIFEST: (manifest + "\n").encode()})
    return [name for name in changed if name != MANIFEST]
