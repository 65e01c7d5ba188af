"""Every way `screwgen` can fail ends in one line, ``screwgen: error: …``, exit status 2, no
traceback, and nothing written."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from screwgen.codegen import cli

GOOD = '''\
from screwgen.codegen import kernel, Vec3, Scalar


@kernel(outputs=("d2",))
def norm2(a: Vec3) -> Scalar:
    """|a|^2."""
    return a.dot(a)
'''

# name -> (files to create, argv after "generate" / "list", what the message must say)
CASES = {
    "out is a file": ({"mod.py": GOOD, "taken": "x"}, ["generate", "mod.py", "--out", "taken"],
                      "--out taken exists and is not a folder"),
    "out below a file": ({"mod.py": GOOD, "taken": "x"}, ["generate", "mod.py", "--out", "taken/sub"],
                         "taken/sub"),
    "no such module": ({}, ["generate", "nothere.py", "--out", "o"], "no such kernel module: nothere.py"),
    "module is a folder": ({"pkg.py/x": ""}, ["generate", "pkg.py", "--out", "o"], "no such kernel module"),
    "not a .py file": ({"mod.txt": GOOD}, ["generate", "mod.txt", "--out", "o"], "is not a .py file"),
    "module name not an identifier": ({"my-mod.py": GOOD}, ["generate", "my-mod.py", "--out", "o"], "my-mod"),
    "syntax error": ({"mod.py": "def f(:\n"}, ["generate", "mod.py", "--out", "o"],
                     "importing kernel module mod.py failed: SyntaxError: "),
    "import error": ({"mod.py": "import no_such_package_here\n"}, ["generate", "mod.py", "--out", "o"],
                     "ModuleNotFoundError: No module named 'no_such_package_here' (mod.py, line 1)"),
    "exception at import": ({"mod.py": GOOD + "\n1 / 0\n"}, ["generate", "mod.py", "--out", "o"],
                            "ZeroDivisionError: division by zero (mod.py, line 9)"),
    "exit at import": ({"mod.py": "import sys\nsys.exit(3)\n"}, ["generate", "mod.py", "--out", "o"],
                       "SystemExit: 3 (mod.py, line 2)"),
    "no kernels": ({"mod.py": "x = 1\n"}, ["generate", "mod.py", "--out", "o"], "mod.py declares no kernels"),
    "no kernels, list": ({"mod.py": "x = 1\n"}, ["list", "mod.py"], "mod.py declares no kernels"),
    "bad --name": ({"mod.py": GOOD}, ["generate", "mod.py", "--out", "o", "--name", "2x"], "target name"),
    "bad --prefix": ({"mod.py": GOOD}, ["generate", "mod.py", "--out", "o", "--prefix", "a b"], "C prefix"),
    "derivation fails": ({"mod.py": GOOD.replace("return a.dot(a)", "raise RuntimeError('no derivation')")},
                         ["generate", "mod.py", "--out", "o"], "RuntimeError: no derivation"),
    "a user's file in the way": ({"mod.py": GOOD, "o/c/mod.h": "mine"}, ["generate", "mod.py", "--out", "o"],
                                 "c/mod.h exists and was not written by screwgen"),
    "broken manifest": ({"mod.py": GOOD, "o/.screwgen-mod.json": "{"}, ["generate", "mod.py", "--out", "o"],
                        ".screwgen-mod.json is not a screwgen manifest"),
}


def _tree(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("case", list(CASES))
def test_each_failure_is_one_error_line_and_exit_2_and_nothing_written(case, tmp_path, monkeypatch, capsys):
    files, argv, says = CASES[case]
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    before = _tree(tmp_path)
    monkeypatch.chdir(tmp_path)
    rc = cli.main(argv)
    err = capsys.readouterr().err
    assert rc == 2, (rc, err)
    assert err.startswith("screwgen: error: ") and err.count("\n") == 1, err
    assert says in err, err
    assert "Traceback" not in err
    assert _tree(tmp_path) == before, "a failed run wrote or removed files"
    assert not (tmp_path / "o").exists() or "o/c/mod.h" in files or "o/.screwgen-mod.json" in files


def test_an_unreadable_module_is_an_error(tmp_path, monkeypatch, capsys):
    mod = tmp_path / "mod.py"
    mod.write_text(GOOD)
    if os.geteuid() != 0:
        mod.chmod(0)
    else:  # root reads anything: have the read fail as it would for anyone else
        real = Path.read_bytes

        def read_bytes(self):
            if self.name == "mod.py":
                raise PermissionError(13, "Permission denied", str(self))
            return real(self)
        monkeypatch.setattr(Path, "read_bytes", read_bytes)
    rc = cli.main(["generate", str(mod), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and err == f"screwgen: error: cannot read kernel module {mod}: Permission denied\n", err
    assert not (tmp_path / "o").exists()


def test_the_console_script_reports_an_import_error_without_a_traceback(tmp_path):
    (tmp_path / "mod.py").write_text(GOOD + "\nraise ImportError('needs a robot')\n")
    exe = Path(sys.executable).parent / "screwgen"
    r = subprocess.run([str(exe), "generate", "mod.py", "--out", "o"], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 2 and r.stdout == "", (r.returncode, r.stdout)
    assert r.stderr == ("screwgen: error: importing kernel module mod.py failed: ImportError: needs a robot "
                        "(mod.py, line 9)\n"), r.stderr


def test_ctrl_c_is_a_one_line_message_and_exit_130(tmp_path, monkeypatch, capsys):
    (tmp_path / "mod.py").write_text("raise KeyboardInterrupt\n")
    monkeypatch.chdir(tmp_path)
    assert cli.main(["generate", "mod.py", "--out", "o"]) == 130
    assert capsys.readouterr().err == "screwgen: interrupted\n"
    assert not (tmp_path / "o").exists()


def test_the_standalone_build_reports_a_broken_tree_in_one_line(tmp_path, capsys):
    from screwgen.codegen.output import build
    (tmp_path / "numpy").mkdir()
    (tmp_path / "numpy" / "_loops.c").write_text("/* */\n")
    (tmp_path / ".screwgen-x.json").write_text("{")
    assert build.main([str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("screwgen: error: ") and ".screwgen-x.json is not a screwgen manifest" in err
    (tmp_path / ".screwgen-x.json").unlink()
    assert build.main([str(tmp_path)]) == 2
    assert "is not a generated tree" in capsys.readouterr().err


def test_a_reader_that_leaves_early_is_not_an_error():
    # `screwgen list | head -1`: the pipe closes after one line; exit 0, nothing on stderr
    exe = Path(sys.executable).parent / "screwgen"
    r = subprocess.run(f"'{exe}' list | head -1", shell=True, capture_output=True, text=True, executable="/bin/bash")
    assert r.stdout.startswith("so3_hat") and r.stdout.count("\n") == 1, r.stdout
    assert r.stderr == "", r.stderr
    r = subprocess.run(f"set -o pipefail; '{exe}' list | head -1 >/dev/null", shell=True, capture_output=True,
                       text=True, executable="/bin/bash")
    assert r.returncode == 0 and r.stderr == "", (r.returncode, r.stderr)
