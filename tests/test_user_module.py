"""A user's own kernel module through the ``screwgen`` command, then compiled and called."""
from __future__ import annotations

import ctypes
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness import assert_close

STRICT = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wconversion", "-Wdouble-promotion", "-O2"]


USER_MODULE = '''\
"""A user's own kernels."""
from screwgen.codegen import kernel, SE3, Vec3, Scalar


@kernel(outputs=("y",))
def scaled_act(H: SE3, p: Vec3, s: Scalar) -> Vec3:
    """s times the point H p."""
    return s * (H[:3, :3] * p + H[:3, 3])


@kernel(outputs=("d2",))
def distance_squared(a: Vec3, b: Vec3) -> Scalar:
    """|a - b|^2."""
    return (a - b).dot(a - b)


@kernel(outputs=("q",))
def act_plus(H: SE3, p: Vec3) -> Vec3:
    """H p + p."""
    return H[:3, :3] * p + H[:3, 3] + p
'''


def _load_by_path(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def user_build(tmp_path_factory):
    d = tmp_path_factory.mktemp("user")
    (d / "mod.py").write_text(USER_MODULE)
    exe = Path(sys.executable).parent / "screwgen"
    assert exe.exists(), f"console script {exe} missing: pip install -e ."
    r = subprocess.run([str(exe), "generate", "mod.py", "--out", "out"], cwd=d, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "3 kernels" in r.stdout
    assert "compiled loops built" in r.stdout, r.stdout + r.stderr
    return d / "out"


def test_user_module_generates_every_target(user_build):
    for rel in ("c/mod.h", "c/mod.c", "numpy/__init__.py", "numpy/_loops.c", "casadi/__init__.py"):
        assert (user_build / rel).is_file(), rel


def test_user_module_c_compiles_strictly_and_computes(user_build, tmp_path):
    """A scalar input is a pointer to one number like every other argument (DESIGN)."""
    so = tmp_path / "libmod.so"
    r = subprocess.run(["gcc", *STRICT, "-shared", "-fPIC", "-o", str(so), str(user_build / "c" / "mod.c"), "-lm"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lib = ctypes.CDLL(str(so))
    H = np.eye(4)
    H[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    H[:3, 3] = [1, 2, 3]
    p, s = np.array([1.0, 0.0, 0.0]), np.array([2.0])
    y = np.full(3, np.nan)
    dptr = ctypes.POINTER(ctypes.c_double)
    lib.sg_scaled_act.argtypes = [dptr] * 4
    lib.sg_scaled_act(*[a.ctypes.data_as(dptr) for a in (H.reshape(-1).copy(), p, s, y)])
    assert list(y) == [2.0, 6.0, 6.0]
    d2 = np.full(1, np.nan)
    lib.sg_distance_squared.argtypes = [dptr] * 3
    lib.sg_distance_squared(*[a.ctypes.data_as(dptr) for a in (p, np.array([1.0, 2.0, 2.0]), d2)])
    assert d2[0] == 8.0


def test_user_module_numpy_and_casadi_load_by_path_and_compute(user_build):
    sgu = _load_by_path("user_numpy", user_build / "numpy" / "__init__.py")
    assert sgu.compiled_loops(), "screwgen generate built the loops; the module must use them"
    H = np.eye(4)
    H[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    H[:3, 3] = [1, 2, 3]
    assert_close(sgu.scaled_act(H, np.array([1.0, 0.0, 0.0]), 2.0), np.array([2.0, 6.0, 6.0]), rtol=0.0)
    batch = sgu.scaled_act(H, np.zeros((4, 3)), np.arange(4.0))
    assert_close(batch, np.arange(4.0)[:, None] * np.array([1.0, 2.0, 3.0]), rtol=0.0)
    with pytest.raises(ValueError, match=r"scaled_act.*argument p.*\(\.\.\., 3\)"):
        sgu.scaled_act(H, np.zeros(4), 1.0)
    assert sgu.distance_squared(np.zeros(3), np.array([1.0, 2.0, 2.0])) == 9.0

    with sgu.use_compiled_loops(False):
        assert_close(sgu.scaled_act(H, np.zeros((4, 3)), np.arange(4.0)), batch, rtol=0.0)

    cau = _load_by_path("user_casadi", user_build / "casadi" / "__init__.py")
    f = cau.scaled_act
    assert f.name_in() == ["H", "p", "s"] and f.name_out() == ["y"]
    y = f(H=H, p=np.array([1.0, 0.0, 0.0]), s=2.0)["y"]
    assert_close(np.array(y).reshape(-1), np.array([2.0, 6.0, 6.0]), rtol=0.0)
    assert float(cau.distance_squared(np.zeros(3), np.array([1.0, 2.0, 2.0]))) == 9.0


def test_two_trees_with_the_same_c_names_keep_their_own_kernels(user_build, tmp_path):
    """Another module whose act_plus is H p + 2p: both trees' C is sg_act_plus; each extension
    calls its own."""
    (tmp_path / "mod.py").write_text(USER_MODULE.replace("+ p\n", "+ 2 * p\n"))
    r = subprocess.run([str(Path(sys.executable).parent / "screwgen"), "generate", "mod.py", "--out", "out"],
                       cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    one = _load_by_path("user_numpy_same_names", user_build / "numpy" / "__init__.py")
    two = _load_by_path("user_numpy_same_names_2", tmp_path / "out" / "numpy" / "__init__.py")
    assert one.compiled_loops() and two.compiled_loops()
    H = np.eye(4)
    H[:3, 3] = [1, 2, 3]
    p = np.array([1.0, 1.0, 1.0])
    assert list(one.act_plus(H, p)) == [3.0, 4.0, 5.0]
    assert list(two.act_plus(H, p)) == [4.0, 5.0, 6.0]


def test_generate_without_a_compiler_still_writes_a_pure_numpy_tree(tmp_path):
    (tmp_path / "mod.py").write_text(USER_MODULE)
    exe = Path(sys.executable).parent / "screwgen"
    env = dict(os.environ, CC="/nonexistent/cc", LDSHARED="/nonexistent/cc -shared")
    r = subprocess.run([str(exe), "generate", "mod.py", "--out", "out"], cwd=tmp_path, capture_output=True,
                       text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "will run in pure NumPy" in r.stderr
    sgu = _load_by_path("user_numpy_no_cc", tmp_path / "out" / "numpy" / "__init__.py")
    assert not sgu.compiled_loops()
    assert sgu.distance_squared(np.zeros(3), np.array([1.0, 2.0, 2.0])) == 9.0
    r = subprocess.run([str(exe), "generate", "mod.py", "--out", "out2", "--no-build"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert r.returncode == 0 and "compiled loops" not in r.stdout + r.stderr, r.stdout + r.stderr
    assert not list((tmp_path / "out2" / "numpy").glob("_loops*.so"))


def test_cli_reports_bad_module_without_traceback(tmp_path):
    (tmp_path / "empty.py").write_text("x = 1\n")
    exe = Path(sys.executable).parent / "screwgen"
    r = subprocess.run([str(exe), "generate", "empty.py", "--out", "o"], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode != 0 and "declares no kernels" in (r.stdout + r.stderr)
    assert not (tmp_path / "o").exists()
    (tmp_path / "bad.py").write_text(USER_MODULE.replace("def scaled_act", "def int"))
    r = subprocess.run([str(exe), "generate", "bad.py", "--out", "o"], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode != 0 and "Traceback" not in r.stderr, r.stderr


@pytest.mark.parametrize("options", [[], ["--name", "kin", "--prefix", "kn"]], ids=["defaults", "name-and-prefix"])
def test_banner_names_the_command_that_regenerates_the_files(tmp_path, monkeypatch, options):
    """Every file's first line names the `screwgen generate` command (with the options that change
    the output) that regenerates it, byte for byte; not the chapter's `make`."""
    import re

    from screwgen.codegen import cli

    (tmp_path / "mod.py").write_text(USER_MODULE)
    monkeypatch.chdir(tmp_path)
    assert cli.main(["generate", "mod.py", *options, "--out", "first", "--no-build"]) == 0
    commands = set()
    for path in sorted((tmp_path / "first").rglob("*")):
        if path.suffix in (".h", ".c", ".py"):
            first = path.read_text().splitlines()[0]
            assert "`make`" not in first, (path, first)
            m = re.search(r"run `(screwgen generate [^`]+ --out DIR)`, DIR the folder that holds", first)
            assert m, (path, first)
            commands.add(m.group(1))
    assert commands == {" ".join(["screwgen generate mod.py", *options, "--out DIR"])}
    args = [str(tmp_path / "again") if a == "DIR" else a for a in commands.pop().split()[1:]]
    assert cli.main(args + ["--no-build"]) == 0
    first = {p.relative_to(tmp_path / "first"): p.read_bytes() for p in (tmp_path / "first").rglob("*")
             if p.is_file() and not p.name.startswith(".screwgen")}
    again = {p.relative_to(tmp_path / "again"): p.read_bytes() for p in (tmp_path / "again").rglob("*")
             if p.is_file() and not p.name.startswith(".screwgen")}
    assert first == again and len(first) >= 5
