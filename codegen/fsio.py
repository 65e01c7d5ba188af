"""All-or-nothing writes of a generated tree.

``write_tree`` writes every changed file to a temporary beside it first; only when all of them
are on disk does it move them into place, with SIGINT/SIGTERM/SIGHUP held back until the last
rename so that Ctrl-C cannot land between two. If a rename fails, the files already moved are put back from
hard-linked backups. An interrupted or failed generation therefore leaves the previous tree, and
a finished one the new tree, never a mix (short of SIGKILL or power loss inside the rename loop,
which lasts microseconds).
"""
from __future__ import annotations

import contextlib
import os
import secrets
import signal
import tempfile
import threading
from pathlib import Path

_HELD = tuple(s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP")) if s is not None)


@contextlib.contextmanager
def signals_held():
    """Defer SIGINT/SIGTERM/SIGHUP until the block ends, then deliver them to the handlers that
    were in place. Python runs signal handlers in the main thread whichever thread the signal hits,
    so swapping the handlers (not the thread's signal mask) is what holds them; elsewhere a no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    old = {}
    for s in _HELD:
        if signal.getsignal(s) is not None:  # None: a handler installed from C, left alone
            old[s] = signal.signal(s, lambda signum, frame: pending.append(signum))
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        for s in dict.fromkeys(pending):
            signal.raise_signal(s)


def _temporary(path: Path, data: bytes) -> str:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
    except BaseException:
        os.unlink(tmp)
        raise
    return tmp


def write_tree(root: Path, files: dict[str, bytes], managed: tuple[str, ...] = ()) -> list[str]:
    """Write every file (relative path -> bytes) whose bytes differ, then remove the files in the
    ``managed`` subfolders that this generation no longer produces (a deleted kernel's .casadi
    file): files of the kinds (suffixes) it writes, so what else lives there (a compiled
    extension) stays. All or nothing (module docstring). Returns the relative paths that changed."""
    root = Path(root)
    changed = [rel for rel, data in sorted(files.items())
               if not ((root / rel).is_file() and (root / rel).read_bytes() == data)]
    kinds = {Path(rel).suffix for rel in files}
    stale = []
    for sub in managed:
        d = root / sub
        if d.is_dir():
            stale += [p.relative_to(root).as_posix() for p in sorted(d.iterdir())
                      if p.is_file() and p.suffix in kinds and not p.name.startswith(".")
                      and p.relative_to(root).as_posix() not in files]
    temps: dict[str, str] = {}
    backups: dict[str, str] = {}
    try:
        for rel in changed:
            temps[rel] = _temporary(root / rel, files[rel])
        for rel in changed + stale:  # hard links: the old bytes, to put back if a rename fails
            target = root / rel
            if target.exists():
                backups[rel] = str(target.parent / f".{target.name}.{secrets.token_hex(6)}.old")
                os.link(target, backups[rel])  # fails rather than overwrite an existing name
        done: list[str] = []
        with signals_held():
            try:
                for rel in changed:
                    os.replace(temps[rel], root / rel)
                    del temps[rel]
                    done.append(rel)
                for rel in stale:
                    os.unlink(root / rel)
                    done.append(rel)
            except BaseException:
                _roll_back(root, done, backups)
                raise
            # still holding signals: a SIGTERM delivered after the block finds no backups left
            for b in backups.values():
                os.unlink(b)
            backups.clear()
    finally:
        for tmp in list(temps.values()) + list(backups.values()):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
    return changed + stale


def _roll_back(root: Path, done: list[str], backups: dict[str, str]) -> None:
    """Undo the renames and removals in ``done``; if that fails too, keep every backup (the
    previous bytes) and say where they are."""
    try:
        for rel in reversed(done):
            if rel in backups:
                os.replace(backups.pop(rel), root / rel)
            else:
                os.unlink(root / rel)
    except BaseException as e:
        kept = sorted(backups.values())
        backups.clear()  # so that the caller's clean-up leaves them
        raise RuntimeError(f"writing {root} failed and so did undoing it; the previous files are kept "
                           f"as {', '.join(kept)}") from e
