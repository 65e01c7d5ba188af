"""An output folder is shared with its owner: generation replaces and removes only the files its
target wrote before (the manifest ``DIR/.screwgen-NAME.json``), refuses to overwrite anything else,
takes turns with concurrent runs (a lock), and cleans up after killed ones.
"""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
import traceback
from pathlib import Path

import pytest

from harness import GENERATED, KERNELS, ROOT
from screwgen.codegen import cli
from screwgen.codegen.backends import BACKENDS, Backend
from screwgen.codegen.files import fsio
from screwgen.codegen.files.manifest import digest, manifest_bytes, manifest_name, read_manifest, write_outputs
from screwgen.codegen.output.generate import CHAPTER_TARGET, Target, generate, render

SMALL = [k for k in KERNELS if k.name in ("so3_hat", "se3_act", "power")]


class PerKernelFiles(Backend):
    """A backend with one file per kernel (the built-in ones write one module per target), so
    that a run without a kernel has a file of its own to remove."""

    name = "per_kernel"

    def render(self, lowered, target, files):
        return {f"extra/{low.kernel.name}.txt": f"{target.banner}\n{low.kernel.name}\n".encode()
                for low in lowered}


BACKS = BACKENDS + (PerKernelFiles(),)
FEWER = SMALL[:2]  # without power
A, B = Target("alpha", "sg", "the tests"), Target("beta", "sg", "the tests")

USER_C = {"c/main.c": b"#include \"alpha.h\"\nint main(void) { return 0; }\n",
          "c/board.h": b"#define LED 13\n", "numpy/notes.py": b"# mine\n", "casadi/mine.casadi": b"x"}


def _contents(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def _put(root: Path, files: dict[str, bytes]) -> None:
    for rel, data in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_bytes(data)


def _render(kernels, target) -> dict[str, bytes]:
    """render(), once per kernel set and target for the module (the bytes are what matter here)."""
    key = (tuple(k.name for k in kernels), target)
    if key not in _RENDERED:
        _RENDERED[key] = render(kernels, target, backends=BACKS)
    return _RENDERED[key]


_RENDERED: dict = {}


def _generate(kernels, root, target):
    """generate() with the rendering cached: write_outputs is what these tests test."""
    return write_outputs(root, target.name, _render(kernels, target), target.source)


# --------------------------------------------------------------------------------------------
# (1) nothing of the user's is ever lost
# --------------------------------------------------------------------------------------------

def test_a_users_own_files_beside_the_outputs_survive_generation_and_regeneration(tmp_path):
    _put(tmp_path, USER_C)
    _generate(SMALL, tmp_path, A)
    _generate(FEWER, tmp_path, A)  # the run that removes a kernel's files
    have = _contents(tmp_path)
    for rel, data in USER_C.items():
        assert have.get(rel) == data, f"{rel} was lost"
    assert "extra/power.txt" not in have  # its own stale file did go


def test_a_users_file_with_an_outputs_name_is_an_error_and_nothing_is_written(tmp_path):
    mine = {"c/alpha.h": b"/* my header, not screwgen's */\n"}
    _put(tmp_path, mine)
    with pytest.raises(ValueError, match=r"nothing written.*c/alpha\.h exists and was not written by screwgen"):
        _generate(SMALL, tmp_path, A)
    assert _contents(tmp_path) == mine


def test_a_second_target_in_the_same_folder_is_refused_and_the_first_survives(tmp_path):
    _generate(SMALL, tmp_path, A)
    first = _contents(tmp_path)
    with pytest.raises(ValueError, match=r"numpy/__init__\.py belongs to target alpha \(\.screwgen-alpha\.json\)"):
        _generate(FEWER, tmp_path, B)
    assert _contents(tmp_path) == first


def test_generating_a_user_module_into_generated_keeps_screwgens_own_files(tmp_path):
    tree = tmp_path / "generated"
    shutil.copytree(GENERATED, tree, ignore=shutil.ignore_patterns("*.so", "report"))
    before = _contents(tree)
    assert "c/screwgen.c" in before and manifest_name("screwgen") in before
    with pytest.raises(ValueError, match=r"belongs to target screwgen"):
        _generate(FEWER, tree, Target("mine", "my", "the tests"))
    assert _contents(tree) == before


def test_a_hand_edited_output_is_replaced_and_said_so_and_a_dropped_one_is_kept(tmp_path):
    _generate(SMALL, tmp_path, A)
    (tmp_path / "c" / "alpha.h").write_bytes(b"edited\n")
    (tmp_path / "extra" / "power.txt").write_bytes(b"edited\n")
    changes = _generate(FEWER, tmp_path, A)
    assert "c/alpha.h" in changes.replaced and changes.edited == ["c/alpha.h"]
    assert changes.kept == ["extra/power.txt"] and not changes.removed
    assert (tmp_path / "extra" / "power.txt").read_bytes() == b"edited\n"
    assert "extra/power.txt" not in read_manifest(tmp_path, "alpha")  # no longer screwgen's
    assert "changed since screwgen last wrote them (edited by hand?): c/alpha.h" in changes.summary()


def test_the_report_says_what_was_added_replaced_and_removed(tmp_path):
    first = generate(SMALL, tmp_path, A, backends=BACKS)  # the API itself, rendering as it goes
    assert first.added == sorted(render(SMALL, A, backends=BACKS)) and not first.replaced and not first.removed
    changes = generate(FEWER, tmp_path, A, backends=BACKS)
    assert changes.removed == ["extra/power.txt"]
    assert changes.replaced == ["c/alpha.c", "c/alpha.h", "c/alpha_inline.h", "casadi/__init__.py",
                                "numpy/__init__.py", "numpy/_loops.c"]
    assert changes.added == []
    text = changes.summary()
    assert "replaced 6 (c/alpha.c, " in text and "removed 1 (extra/power.txt)" in text
    assert _generate(FEWER, tmp_path, A).summary() == "no file changed"


def test_the_manifest_records_every_output_with_its_digest_and_nothing_else(tmp_path):
    _put(tmp_path, USER_C)
    files = _render(SMALL, A)
    _generate(SMALL, tmp_path, A)
    data = json.loads((tmp_path / ".screwgen-alpha.json").read_bytes())
    assert data == {"target": "alpha", "source": "the tests",
                    "files": {rel: digest(b) for rel, b in sorted(files.items())}}


def test_a_user_module_named_like_the_chapter_does_not_replace_it(tmp_path):
    """`screwgen generate mine.py --name screwgen --out generated` is another module's target."""
    tree = tmp_path / "generated"
    shutil.copytree(GENERATED, tree, ignore=shutil.ignore_patterns("*.so", "report"))
    before = _contents(tree)
    with pytest.raises(ValueError, match=r"its target screwgen was generated from screwgen\.codegen\.chapter\.kernels"):
        generate(FEWER, tree, Target("screwgen", "sg", "mine.py"))
    assert _contents(tree) == before


def test_a_tree_from_before_manifests_is_taken_over_when_its_bytes_are_the_outputs(tmp_path):
    files = _render(SMALL, A)
    _put(tmp_path, files)  # as an older screwgen left it: the outputs, no manifest
    changes = _generate(SMALL, tmp_path, A)
    assert changes.changed == [] and read_manifest(tmp_path, "alpha") == {r: digest(b) for r, b in files.items()}
    assert _generate(FEWER, tmp_path, A).removed == ["extra/power.txt"]  # now it knows its own


def test_an_unrecorded_file_with_this_outputs_banner_is_taken_over_and_said_so(tmp_path):
    """As after a merge brought in another branch's generated/c/alpha.h (or a tree from before
    manifests): it names this target's source in its banner, so it is screwgen's to replace."""
    files = _render(SMALL, A)
    banner = files["c/alpha.h"].split(b"\n", 1)[0]
    _put(tmp_path, {"c/alpha.h": banner + b"\n/* an older version */\n", "c/alpha.c": b"/* mine */\n"})
    with pytest.raises(ValueError, match=r"c/alpha\.c exists and was not written") as e:
        _generate(SMALL, tmp_path, A)
    assert "alpha.h" not in str(e.value)
    (tmp_path / "c" / "alpha.c").unlink()
    changes = _generate(SMALL, tmp_path, A)
    assert changes.adopted == ["c/alpha.h"] and "c/alpha.h" in changes.replaced
    assert "carry this target's generated-file banner: c/alpha.h" in changes.summary()
    other = _render(SMALL, Target("alpha", "sg", "another module"))["c/alpha.h"]  # same name, other source
    (tmp_path / ".screwgen-alpha.json").unlink()
    (tmp_path / "c" / "alpha.h").write_bytes(other)
    with pytest.raises(ValueError, match=r"c/alpha\.h exists and was not written"):
        _generate(SMALL, tmp_path, A)


def test_the_checked_in_manifest_is_current():
    """make writes generated/.screwgen-screwgen.json deterministically; a fresh clone has it. It
    records exactly the checked-in outputs (which test_generated checks against the declarations)."""
    outputs = {p.relative_to(GENERATED).as_posix(): p.read_bytes()
               for sub in sorted(GENERATED.iterdir()) if sub.is_dir() and sub.name != "report"  # the proofs'
               for p in sorted(sub.iterdir()) if p.is_file() and p.suffix in {".c", ".h", ".py", ".casadi"}}
    want = manifest_bytes(CHAPTER_TARGET.name, {rel: digest(b) for rel, b in outputs.items()}, CHAPTER_TARGET.source)
    assert (GENERATED / manifest_name("screwgen")).read_bytes() == want


def test_a_broken_manifest_is_an_error_naming_it(tmp_path):
    (tmp_path / ".screwgen-alpha.json").write_text("{not json")
    with pytest.raises(ValueError, match=r"\.screwgen-alpha\.json is not a screwgen manifest"):
        _generate(SMALL, tmp_path, A)
    (tmp_path / ".screwgen-alpha.json").write_text(json.dumps({"target": "alpha", "files": {"../x": "0"}}))
    with pytest.raises(ValueError, match=r"names '\.\./x', which is outside"):
        _generate(SMALL, tmp_path, A)


def test_the_build_compiles_its_own_targets_c_beside_a_users(tmp_path, capsys):
    """A user's c/main.c does not make the tree unbuildable: the build compiles the C its target
    wrote (the manifest names it), not the one c/*.c there is."""
    mod = tmp_path / "mod.py"
    mod.write_text(textwrap.dedent('''\
        from screwgen.codegen import kernel, Vec3, Scalar
        @kernel(outputs=("d2",))
        def norm2(a: Vec3) -> Scalar:
            """|a|^2."""
            return a.dot(a)
    '''))
    out = tmp_path / "out"
    _put(out, {"c/main.c": b"int main(void) { return 0; }\n"})
    assert cli.main(["generate", str(mod), "--out", str(out)]) == 0
    said = capsys.readouterr()
    assert "compiled loops built" in said.out, said.out + said.err
    assert "added 6 (c/mod.c, c/mod.h, c/mod_inline.h, casadi/__init__.py, numpy/__init__.py, numpy/_loops.c)" in said.out
    assert (out / "c" / "main.c").read_bytes() == b"int main(void) { return 0; }\n"


# --------------------------------------------------------------------------------------------
# (2) concurrent and killed runs
# --------------------------------------------------------------------------------------------

def _fork(fn) -> int:
    """Run ``fn()`` in a forked child of this process (its imports, no interpreter to start);
    returns the child's pid. The child never returns into pytest."""
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            fn()
            code = 0
        except BaseException:
            traceback.print_exc()
        finally:
            os._exit(code)
    return pid


def _status(pid: int, block: bool = True) -> int | None:
    """The child's exit status, -N for a signal N (as subprocess reports it); None while it runs."""
    done, status = os.waitpid(pid, 0 if block else os.WNOHANG)
    if done == 0:
        return None
    return -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)


def test_concurrent_runs_take_turns_and_never_leave_a_mixed_tree(tmp_path):
    """Two processes each write their own tree (two versions each) 8 times into one folder while
    this one, taking the lock like any run, looks at the tree in between: always one whole tree."""
    one, two = _render(SMALL, A), _render(FEWER, A)
    variants = [one, {r: d + b" " for r, d in one.items()}, two, {r: d + b" " for r, d in two.items()}]
    root = tmp_path / "out"

    def writer(files):
        for _ in range(8):
            write_outputs(root, "alpha", files)
            write_outputs(root, "alpha", {rel: data + b" " for rel, data in files.items()})

    pids = [_fork(lambda files=files: writer(files)) for files in (one, two)]
    running, looks, statuses = set(pids), 0, {}
    while running or looks == 0:
        if root.is_dir():
            with fsio.locked(root):
                have = {r: d for r, d in _contents(root).items() if not r.startswith(".screwgen")}
            if have:
                assert any(have == v for v in variants), f"a mixed tree: {sorted(have)}"
                looks += 1
        for pid in list(running):
            st = _status(pid, block=False)
            if st is not None:
                statuses[pid] = st
                running.discard(pid)
        time.sleep(0.005)
    assert list(statuses.values()) == [0, 0]
    have = _contents(root)
    manifest = json.loads(have.pop(".screwgen-alpha.json"))
    assert any(have == v for v in variants[1::2])
    assert manifest["files"] == {r: digest(d) for r, d in have.items()}
    assert looks >= 1 and not (root / fsio.LOCK).exists()


def test_a_run_that_finds_the_folder_locked_waits_and_says_so(tmp_path):
    """A real second `screwgen generate` while this process holds the folder's lock."""
    mod = tmp_path / "mod.py"
    mod.write_text("from screwgen.codegen import kernel, Vec3, Scalar\n\n\n"
                   "@kernel(outputs=('s',))\ndef total(a: Vec3) -> Scalar:\n    \"\"\"a0+a1+a2.\"\"\"\n"
                   "    return a[0] + a[1] + a[2]\n")
    out = tmp_path / "out"
    exe = Path(sys.executable).parent / "screwgen"
    with fsio.locked(out):
        p = subprocess.Popen([str(exe), "generate", str(mod), "--out", str(out), "--no-build"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = p.stderr.readline()
        assert "waiting for another screwgen run to finish with" in line, line
        assert not (out / "c").exists()  # nothing written while we hold the lock
    stdout, stderr = p.communicate()
    assert p.returncode == 0, stderr
    assert (out / "c" / "mod.c").is_file() and not (out / fsio.LOCK).exists()


def _killed_run(root: Path, where: str, sig: int, files: dict[str, bytes]) -> None:
    """A run of ``files`` into ``root`` that signals itself ``sig`` part way (in a child)."""
    def after(n, fn):
        calls = []

        def wrapped(*args):
            out = fn(*args)
            calls.append(args)
            if len(calls) == n:
                os.kill(os.getpid(), sig)
            return out
        return wrapped

    if where == "rename":  # after two files are in place, with the others' temporaries on disk
        fsio.os.replace = after(2, os.replace)
    elif where == "temporary":  # while the temporaries are being written
        fsio._temporary = after(3, fsio._temporary)
    elif where == "build":  # in the compiler, inside numpy/.build-XXXXXXXX
        from setuptools.command.build_ext import build_ext
        from screwgen.codegen.output import build
        build_ext.run = lambda self: os.kill(os.getpid(), sig)
        build.build(root)
    write_outputs(root, "alpha", files)


@pytest.mark.parametrize("where, sig", [("rename", "SIGKILL"), ("temporary", "SIGKILL"),
                                        ("temporary", "SIGTERM"), ("build", "SIGKILL")])
def test_the_next_run_removes_what_a_killed_run_left_and_only_that(tmp_path, where, sig):
    root = tmp_path / "out"
    _generate(SMALL, root, A)
    mine = {"c/.notes.tmp": b"mine", "numpy/.build-mine/x": b"mine", "c/.x.abcdefgh.tmp.keep": b"mine"}
    _put(root, mine)
    fewer = _render(FEWER, A)
    status = _status(_fork(lambda: _killed_run(root, where, getattr(signal, sig), fewer)))
    assert status == -getattr(signal, sig), f"the run was to be killed by {sig}, ended with {status}"
    left = [rel for rel in _contents(root) if fsio._LEFTOVER_FILE.fullmatch(Path(rel).name)]
    left += [f"numpy/{p.name}" for p in (root / "numpy").iterdir() if fsio._LEFTOVER_DIR.fullmatch(p.name)]
    assert left, f"the killed run ({where}, {sig}) left nothing to clean up: the test tests nothing"
    changes = _generate(FEWER, root, A)
    assert sorted(changes.cleaned) == sorted(left)
    have = _contents(root)
    assert json.loads(have.pop(".screwgen-alpha.json"))["files"] == {r: digest(d) for r, d in fewer.items()}
    assert have == {**fewer, **mine}, sorted(set(have) ^ set({**fewer, **mine}))
    assert not (root / fsio.LOCK).exists()


def test_a_lock_left_by_a_killed_holder_does_not_block(tmp_path):
    def holder():
        with fsio.locked(tmp_path):
            os.kill(os.getpid(), signal.SIGKILL)
    assert _status(_fork(holder)) == -signal.SIGKILL and (tmp_path / fsio.LOCK).exists()
    assert write_outputs(tmp_path, "alpha", {"c/a.h": b"a"}).added == ["c/a.h"]
    assert not (tmp_path / fsio.LOCK).exists()


def test_a_run_that_cannot_get_the_lock_in_time_fails_clearly(tmp_path, capsys):
    import threading
    held, release = threading.Event(), threading.Event()

    def holder():  # another thread: its own lock file description, so it excludes this one
        with fsio.locked(tmp_path):
            held.set()
            release.wait(30)
    t = threading.Thread(target=holder)
    t.start()
    try:
        assert held.wait(30)
        with pytest.raises(RuntimeError, match=r"is locked by another screwgen run .*gave up after 0\.2 s"):
            with fsio.locked(tmp_path, timeout=0.2):
                pass
        assert "waiting for another screwgen run to finish with" in capsys.readouterr().err
    finally:
        release.set()
        t.join()
    assert not (tmp_path / fsio.LOCK).exists()


def test_a_build_after_a_killed_build_removes_its_build_folder(tmp_path):
    from screwgen.codegen.backends.numpy.build import is_current
    from screwgen.codegen.output import build
    root = tmp_path / "out"
    _generate(SMALL, root, A)

    def killed_build():
        from setuptools.command.build_ext import build_ext
        build_ext.run = lambda self: os.kill(os.getpid(), signal.SIGKILL)
        build.build(root)
    assert _status(_fork(killed_build)) == -signal.SIGKILL
    assert [p.name[:7] for p in (root / "numpy").iterdir() if p.is_dir()] == [".build-"]
    build.build(root)
    assert not [p for p in (root / "numpy").iterdir() if p.is_dir()]
    assert is_current(root)
