"""Which files in an output folder screwgen wrote: one manifest per target.

``screwgen generate … --out DIR`` records every file it writes for target ``NAME`` in
``DIR/.screwgen-NAME.json`` (sorted relative paths with the SHA-256 of their bytes, and the source
of the kernels; no dates, so the chapter's ``generated/.screwgen-screwgen.json`` is deterministic
and checked in). With it a generation

- adds and replaces only its own outputs, and removes only files that an earlier run of the same
  target wrote and this one no longer produces (a deleted kernel's files);
- refuses, before writing anything, to overwrite a file it did not write (a user's ``c/board.h``
  that happens to share an output's name, or another target's ``numpy/__init__.py``); a file
  already holding exactly the bytes it would write is taken over, which is how a tree from
  before manifests, or a run killed between two renames, is picked up again;
- never touches anything else in ``DIR`` (a user's ``c/main.c``, the compiled loops);
- refuses to replace a target generated from another source (``--name screwgen`` for a user's
  module into ``generated/`` would otherwise replace the chapter's kernels).

Several targets share a folder as far as their files differ: each target's C is ``c/NAME.{h,c}``,
so any number of C modules live side by side, but ``numpy/`` and ``casadi/`` are one Python
package each and hold one target's module; a second target whose NumPy or CasADi files would
replace the first's is refused with an error naming the files and their owner (give it its own
``--out``). A generated file edited by hand since it was written is still the target's own: it is
replaced and the report says it had been edited; one that is no longer produced is then kept
(and forgotten) rather than deleted.

Everything happens under ``fsio.locked(DIR)``, after the leftovers of killed runs are removed. The
manifest first grows to cover every file about to be added and is cut down to the new outputs only
after the files are in place, so a run killed half way leaves no file that is screwgen's but
unrecorded.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

from . import fsio

PREFIX, SUFFIX = ".screwgen-", ".json"


def manifest_name(target: str) -> str:
    return f"{PREFIX}{target}{SUFFIX}"


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def manifest_bytes(target: str, files: dict[str, str], source: str | None = None) -> bytes:
    """The manifest of ``target`` recording ``files`` (relative path -> digest) and the ``source``
    of its kernels (what the banner names), deterministic."""
    data = {"target": target, **({"source": source} if source is not None else {}),
            "files": dict(sorted(files.items()))}
    return (json.dumps(data, indent=1) + "\n").encode()


def read_manifest(root: Path, target: str) -> dict[str, str] | None:
    """The files (relative path -> digest) recorded for ``target`` in ``root``, or None."""
    got = _load(root, target)
    return None if got is None else got[0]


def _load(root: Path, target: str) -> tuple[dict[str, str], str | None] | None:
    """(files, source) of ``target``'s manifest in ``root``, or None when there is none."""
    path = Path(root) / manifest_name(target)
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_bytes())
        files, source = data["files"], data.get("source")
        ok = (data["target"] == target and isinstance(source, (str, type(None)))
              and all(isinstance(k, str) and isinstance(v, str) for k, v in files.items()))
    except (ValueError, KeyError, TypeError, AttributeError, OSError) as e:
        raise ValueError(f"{path} is not a screwgen manifest ({e}); remove it if it is not yours") from None
    if not ok:
        raise ValueError(f"{path} is not the screwgen manifest of target {target}; remove it if it is not yours")
    for rel in files:
        if not _is_relative(rel):
            raise ValueError(f"{path} names {rel!r}, which is outside {root}")
    return files, source


def _is_relative(rel: str) -> bool:
    p = Path(rel)
    return not p.is_absolute() and ".." not in p.parts and rel == p.as_posix()


def other_targets(root: Path, target: str) -> dict[str, str]:
    """Every file recorded by another target's manifest in ``root`` -> that target's name."""
    owners: dict[str, str] = {}
    for p in sorted(Path(root).glob(f"{PREFIX}*{SUFFIX}")):
        name = p.name[len(PREFIX):-len(SUFFIX)]
        if name != target:
            for rel in read_manifest(root, name) or {}:
                owners.setdefault(rel, name)
    return owners


def owner(root: str | Path, rel: str) -> str | None:
    """The target whose manifest in ``root`` records ``rel``, or None."""
    owners = other_targets(Path(root), "")
    return owners.get(rel)


@dataclass(eq=False)
class Changes:
    """What one generation did to its folder, by relative path. As a sequence it is the sorted
    paths that changed (added, replaced or removed), which is what ``generate`` used to return."""
    added: list[str] = field(default_factory=list)
    replaced: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    edited: list[str] = field(default_factory=list)  # replaced, though changed since screwgen wrote them
    kept: list[str] = field(default_factory=list)  # no longer produced but changed: left in place, forgotten
    cleaned: list[str] = field(default_factory=list)  # leftovers of killed runs, removed

    @property
    def changed(self) -> list[str]:
        return sorted(self.added + self.replaced + self.removed)

    def __iter__(self):
        return iter(self.changed)

    def __len__(self) -> int:
        return len(self.changed)

    def __contains__(self, rel: object) -> bool:
        return rel in self.changed

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Changes):
            return vars(self) == vars(other)
        return isinstance(other, list) and self.changed == sorted(other)

    def summary(self) -> str:
        """One line per kind of change, for the person who ran the command."""
        parts = [f"{what} {len(rels)} ({', '.join(rels)})"
                 for what, rels in (("added", self.added), ("replaced", self.replaced), ("removed", self.removed))
                 if rels]
        lines = ["; ".join(parts) or "no file changed"]
        if self.edited:
            lines.append("replaced, though changed since screwgen last wrote them (edited by hand?): "
                         + ", ".join(self.edited))
        if self.kept:
            lines.append("no longer generated but changed since screwgen wrote them, so kept (and no "
                         "longer screwgen's): " + ", ".join(self.kept))
        if self.cleaned:
            lines.append("removed leftovers of interrupted runs: " + ", ".join(self.cleaned))
        return "\n".join(lines)


def write_outputs(root: str | Path, target: str, files: dict[str, bytes], source: str | None = None) -> Changes:
    """Write ``files`` (relative path -> bytes) as target ``target``'s outputs in ``root`` by the
    rules of the module docstring; all or nothing. Raises ValueError, writing nothing, when an
    output would replace a file that is not this target's, or when ``target`` was generated there
    from another ``source`` (another module given the same ``--name``)."""
    root = Path(root)
    for rel in files:
        if not _is_relative(rel) or Path(rel).name.startswith(PREFIX):
            raise ValueError(f"output path {rel!r} is not a plain relative path")
    with fsio.locked(root):
        changes = Changes(cleaned=fsio.remove_leftovers(
            root, {Path(rel).parent.as_posix() for rel in files} | {"numpy"}))
        own = _load(root, target)
        recorded = dict(own[0]) if own else {}
        if own and None not in (own[1], source) and own[1] != source:
            raise ValueError(f"nothing written to {root}: its target {target} was generated from {own[1]}, "
                             f"not {source} ({manifest_name(target)}); give this one another --name or --out, "
                             "or remove that target's files and manifest first")
        theirs = other_targets(root, target)
        conflicts = []
        for rel, data in sorted(files.items()):
            path = root / rel
            if rel in theirs:
                conflicts.append(f"{rel} belongs to target {theirs[rel]} ({manifest_name(theirs[rel])})")
            elif not (path.exists() or path.is_symlink()):
                changes.added.append(rel)
            elif path.is_dir() or not path.is_file():
                conflicts.append(f"{rel} exists and is not a regular file")
            else:
                now = digest(path.read_bytes())
                if now == digest(data):
                    pass  # unchanged (or taken over: the very bytes this run writes)
                elif rel in recorded:
                    changes.replaced.append(rel)
                    if now != recorded[rel]:
                        changes.edited.append(rel)
                else:
                    conflicts.append(f"{rel} exists and was not written by screwgen for target {target}")
        if conflicts:
            raise ValueError(f"nothing written to {root}: " + "; ".join(conflicts)
                             + ". Move those files away, or generate into another --out folder")
        for rel in sorted(set(recorded) - set(files)):
            path = root / rel
            if not path.is_file():
                continue
            if digest(path.read_bytes()) == recorded[rel]:
                changes.removed.append(rel)
            else:
                changes.kept.append(rel)
        final = manifest_bytes(target, {rel: digest(data) for rel, data in files.items()}, source)
        man = manifest_name(target)
        if changes.added:  # record them before they exist: a run killed now leaves nothing unrecorded
            pending = {**recorded, **{rel: digest(files[rel]) for rel in changes.added}}
            fsio.write_tree(root, {man: manifest_bytes(target, pending, source)})
        fsio.write_tree(root, {rel: files[rel] for rel in changes.added + changes.replaced}, remove=changes.removed)
        # Last: until here the old record (with the pending additions) still covers every file.
        fsio.write_tree(root, {man: final})
    return changes
