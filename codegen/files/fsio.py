"""All-or-nothing writes of a generated tree.

``write_tree`` writes every changed file to a temporary beside it first; only when all of them
are on disk does it move them into place, with SIGINT/SIGTERM/SIGHUP held back until the last
rename so that Ctrl-C cannot land between two. If a rename fails, the files already moved are put back from
hard-linked backups. An interrupted or failed generation therefore leaves the previous tree, and
a finished one the new tree, never a mix (short of SIGKILL or power loss inside the rename loop,
which lasts microseconds).

``locked`` makes runs into one folder take turns (an ``fcntl.flock`` on ``DIR/.screwgen.lock``;
``msvcrt.locking`` where there is no fcntl), and
``remove_leftovers`` deletes what a killed run leaves behind: its ``.NAME.XXXXXXXX.tmp`` files,
``.NAME.<12 hex>.old`` backups and the ``.build-XXXXXXXX`` folders a backend's build makes beside
what it builds (only names of exactly those shapes, which screwgen alone makes). That includes the backups a failed undo keeps and names: the
previous generation's bytes, which the next run into the folder replaces by a whole new tree.
"""
from __future__ import annotations

import contextlib
import os
import re
import secrets
import shutil
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Iterable
from pathlib import Path

try:
    import fcntl
except ImportError:  # Windows: msvcrt's byte-range lock instead
    fcntl = None
    import msvcrt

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


def write_tree(root: Path, files: dict[str, bytes], remove: Iterable[str] = ()) -> list[str]:
    """Write every file (relative path -> bytes) whose bytes differ, then remove the files named in
    ``remove`` (relative paths; the caller decides which are its own to remove, nothing else is
    touched). All or nothing (module docstring). Returns the relative paths that changed."""
    root = Path(root)
    changed = [rel for rel, data in sorted(files.items())
               if not ((root / rel).is_file() and (root / rel).read_bytes() == data)]
    stale = sorted(rel for rel in set(remove) - set(files) if (root / rel).is_file())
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


LOCK = ".screwgen.lock"


def _try_lock(fd: int) -> None:
    """Lock the open lock file exclusively or raise BlockingIOError at once."""
    if fcntl is not None:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return
    try:
        msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
    except OSError as e:
        raise BlockingIOError(str(e)) from None


_held = threading.local()  # the folders this thread has locked (locking is re-entrant per thread)


@contextlib.contextmanager
def locked(root: str | Path, timeout: float = 600.0):
    """Hold an exclusive ``fcntl.flock`` on ``root/.screwgen.lock`` for the block, creating ``root``
    if needed (and removing it again if it is still empty at the end). A run that finds the folder
    locked says so on stderr and waits up to ``timeout`` seconds, then fails with RuntimeError.
    The lock file is removed on release; a waiter that then holds a lock on the removed file sees
    that the path no longer names its file and tries again."""
    root = Path(root)
    key = os.path.realpath(root)
    held = _held.__dict__.setdefault("roots", set())
    if key in held:
        yield
        return
    if root.exists() and not root.is_dir():
        raise ValueError(f"output folder {root} exists and is not a folder")
    created = False
    path = root / LOCK
    deadline = time.monotonic() + timeout
    told = False
    while True:
        if not root.is_dir():  # again each time: the run before us removes a folder it left empty
            created = True
            root.mkdir(parents=True, exist_ok=True)
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o644)
        except FileNotFoundError:
            continue
        try:
            _try_lock(fd)
        except BlockingIOError:
            os.close(fd)
            if time.monotonic() > deadline:
                raise RuntimeError(f"{root} is locked by another screwgen run ({path}); "
                                   f"gave up after {timeout:g} s") from None
            if not told:
                print(f"screwgen: waiting for another screwgen run to finish with {root} ({path})",
                      file=sys.stderr, flush=True)
                told = True
            time.sleep(0.05)
            continue
        try:
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    held.add(key)
    try:
        yield
    finally:
        held.discard(key)
        with contextlib.suppress(FileNotFoundError, PermissionError):  # Windows: open files stay
            os.unlink(path)  # before unlocking: whoever waits then finds the path gone and retries
        os.close(fd)
        if created:
            with contextlib.suppress(OSError):
                root.rmdir()  # only if empty: a run that wrote nothing leaves no folder


#: the prefix of a build's temporary folder (``tempfile.TemporaryDirectory(prefix=BUILD_PREFIX)``)
BUILD_PREFIX = ".build-"
# The names _temporary (mkstemp's 8 letters), write_tree's backups and the build folders get.
_LEFTOVER_FILE = re.compile(r"\..+\.([a-z0-9_]{8}\.tmp|[0-9a-f]{12}\.old)")
_LEFTOVER_DIR = re.compile(re.escape(BUILD_PREFIX) + r"[a-z0-9_]{8}")


def remove_leftovers(root: str | Path, subfolders: Iterable[str]) -> list[str]:
    """Delete the temporaries, backups and build folders that a killed run left in ``root`` and
    its ``subfolders``. Call it holding ``locked(root)``: then no live run owns any of them.
    Returns the relative paths removed."""
    root = Path(root)
    gone = []
    for sub in sorted(set(subfolders) | {"."}):
        d = root / sub
        if not d.is_dir():
            continue
        for p in sorted(d.iterdir()):
            if p.is_file() and not p.is_symlink() and _LEFTOVER_FILE.fullmatch(p.name):
                p.unlink()
            elif p.is_dir() and not p.is_symlink() and _LEFTOVER_DIR.fullmatch(p.name):
                shutil.rmtree(p)
            else:
                continue
            gone.append(p.relative_to(root).as_posix())
    return gone
