"""Generation writes atomically: a failed or interrupted run leaves exactly the previous tree."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import screwgen.codegen.files.fsio as fsio
from harness import KERNELS
from screwgen.codegen import Vec3, kernel
from screwgen.codegen.output.generate import Target, generate, render


def _snapshot(root: Path) -> dict[str, tuple[bytes, int]]:
    return {p.relative_to(root).as_posix(): (p.read_bytes(), p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*")) if p.is_file()}


@kernel(outputs=("y",))
def broken(p: Vec3) -> Vec3:
    """A kernel whose derivation fails."""
    raise RuntimeError("derivation failed")


SMALL = [k for k in KERNELS if k.name in ("so3_hat", "se3_act", "power")]
TARGET = Target("small", "sg", "the tests")


def test_failed_generation_leaves_the_previous_tree_intact(tmp_path):
    changed = generate(SMALL, tmp_path, TARGET)
    assert sorted(changed) == sorted(render(SMALL, TARGET))
    before = _snapshot(tmp_path)
    with pytest.raises(RuntimeError, match="derivation failed"):
        generate(SMALL + [broken], tmp_path, TARGET)
    assert _snapshot(tmp_path) == before
    # regenerating the same kernels changes nothing, not even modification times
    assert generate(SMALL, tmp_path, TARGET) == []
    assert _snapshot(tmp_path) == before


def _contents(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


# the new tree changes every file's bytes (se3_inverse in, power out) and, written over a tree with
# one more file of its own, removes that file
NEW_KERNELS = SMALL[:2] + [k for k in KERNELS if k.name == "se3_inverse"]
STALE = ("casadi/gone.py",)


@pytest.mark.parametrize("where", ["temporary 2", "replace 1", "replace 3", "unlink 1"])
def test_an_interrupted_write_leaves_exactly_the_old_tree(tmp_path, monkeypatch, where):
    fsio.write_tree(tmp_path, {**render(SMALL, TARGET), STALE[0]: b"a file of the old tree"})
    old = _contents(tmp_path)
    new_files = render(NEW_KERNELS, TARGET)
    what, nth = where.split()
    real = {"temporary": fsio._temporary, "replace": os.replace, "unlink": os.unlink}[what]
    calls = []

    def flaky(*args):
        calls.append(args)
        if len(calls) == int(nth):
            raise KeyboardInterrupt(f"interrupted at {where}")
        return real(*args)

    if what == "temporary":
        monkeypatch.setattr(fsio, "_temporary", flaky)
    else:
        monkeypatch.setattr(fsio.os, what, flaky)
    with pytest.raises(KeyboardInterrupt):
        fsio.write_tree(tmp_path, new_files, remove=STALE)
    monkeypatch.undo()
    assert len(calls) >= int(nth)
    assert _contents(tmp_path) == old, f"interrupted at {where}: the tree is not the old one"


def test_when_undoing_fails_too_the_previous_files_are_kept_and_named(tmp_path, monkeypatch):
    generate(SMALL, tmp_path, TARGET)
    old = _contents(tmp_path)
    real_replace, calls = os.replace, []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise KeyboardInterrupt("interrupted")
        if len(calls) == 3:  # the first step of the rollback
            raise OSError("disk gone")
        real_replace(src, dst)

    monkeypatch.setattr(fsio.os, "replace", replace)
    with pytest.raises(RuntimeError, match=r"so did undoing it; the previous files are kept as") as e:
        fsio.write_tree(tmp_path, render(NEW_KERNELS, TARGET), remove=STALE)
    monkeypatch.undo()
    kept = [Path(p) for p in str(e.value).split("kept as ")[1].split(", ")]
    assert kept and all(p.is_file() for p in kept)
    olds = set(old.values())
    assert all(p.read_bytes() in olds for p in kept)


def test_ctrl_c_during_the_renames_is_held_until_the_new_tree_is_complete(tmp_path, monkeypatch):
    import signal
    # Python's own Ctrl-C handler, as in a terminal: a process started with SIGINT ignored (in the
    # background of a script, under some CI runners) would not raise KeyboardInterrupt at all
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _ctrl_c_during_the_renames(tmp_path, monkeypatch)
    finally:
        signal.signal(signal.SIGINT, previous)


def _ctrl_c_during_the_renames(tmp_path, monkeypatch):
    import signal
    generate(SMALL, tmp_path, TARGET)
    new_files = render(NEW_KERNELS, TARGET)
    real_replace = os.replace

    def replace_with_ctrl_c(src, dst):
        os.kill(os.getpid(), signal.SIGINT)  # delivered only when the renames are done
        real_replace(src, dst)

    monkeypatch.setattr(fsio.os, "replace", replace_with_ctrl_c)
    with pytest.raises(KeyboardInterrupt):
        fsio.write_tree(tmp_path, new_files, remove=STALE)
    monkeypatch.undo()
    assert {rel: data for rel, data in _contents(tmp_path).items() if not rel.startswith(".screwgen-")} == new_files


_SIGTERM_SCRIPT = textwrap.dedent("""
    import os, signal, sys
    from pathlib import Path
    import screwgen.codegen.files.fsio as fsio
    root = Path(sys.argv[1])
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # even if this process was started with it ignored
    real = os.replace
    def replace(src, dst):
        os.kill(os.getpid(), signal.SIGTERM)  # default handler: the process ends when it arrives
        real(src, dst)
    fsio.os.replace = replace
    fsio.write_tree(root, {"c/a.h": b"new a", "c/b.h": b"new b"}, remove=("c/gone.h",))
    print("not reached")
""")


def test_sigterm_during_the_renames_ends_the_process_on_a_complete_clean_tree(tmp_path):
    (tmp_path / "c").mkdir()
    for name in ("a.h", "b.h", "gone.h"):
        (tmp_path / "c" / name).write_bytes(b"old")
    r = subprocess.run([sys.executable, "-c", _SIGTERM_SCRIPT, str(tmp_path)], capture_output=True,
                       text=True)
    assert r.returncode == -15 and "not reached" not in r.stdout, (r.returncode, r.stdout, r.stderr)
    assert _contents(tmp_path) == {"c/a.h": b"new a", "c/b.h": b"new b"}  # no .old, no .tmp left


def test_generation_drops_deleted_kernels(tmp_path):
    generate(SMALL, tmp_path, TARGET)
    assert "def _build_power(" in (tmp_path / "casadi" / "__init__.py").read_text()
    changed = generate(SMALL[:2], tmp_path, TARGET)
    assert "casadi/__init__.py" in changed
    assert "def _build_power(" not in (tmp_path / "casadi" / "__init__.py").read_text()
    assert "def power(" not in (tmp_path / "numpy" / "__init__.py").read_text()
