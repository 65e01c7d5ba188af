"""The generated tree: up to date, deterministic, free of dates and versions, written atomically;
the user-module path end to end; and the registry's refusal of bad names.

To refresh generated/ after changing a declaration: ``.venv/bin/python -m screwgen.codegen``.
"""
from __future__ import annotations

import ctypes
import difflib
import hashlib
import importlib.util
import json
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import casadi
import jinja2
import numpy as np
import pytest
import sympy

import screwgen.codegen.fsio as fsio
from harness import GENERATED, KERNELS, ROOT, assert_close
from screwgen.codegen import SE3, Scalar, Vec3, kernel
from screwgen.codegen.generate import CHAPTER_TARGET, Target, chapter_kernels, generate, render

MANAGED = ("c", "numpy", "casadi")
STRICT = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wconversion", "-Wdouble-promotion", "-O2"]


@pytest.fixture(scope="module")
def rendered() -> dict[str, bytes]:
    return render(chapter_kernels(), CHAPTER_TARGET)


GENERATED_KINDS = {".c", ".h", ".py", ".casadi"}  # not the compiled extension built beside them


def _checked_in() -> dict[str, bytes]:
    files = {}
    for sub in MANAGED:
        for p in sorted((GENERATED / sub).iterdir()):
            if p.is_file() and not p.name.startswith(".") and p.suffix in GENERATED_KINDS:
                files[p.relative_to(GENERATED).as_posix()] = p.read_bytes()
    return files


def _decode_casadi(data: bytes) -> bytes:
    """CasADi's text serialisation writes each byte as two letters a..p, low nibble first."""
    s = data.decode("ascii")
    return bytes((ord(s[i]) - 97) | ((ord(s[i + 1]) - 97) << 4) for i in range(0, len(s) - 1, 2))


# --------------------------------------------------------------------------------------------
# (a) checked-in generated/ is what the declarations give
# --------------------------------------------------------------------------------------------

def test_checked_in_generated_tree_is_up_to_date(rendered):
    have = _checked_in()
    problems = []
    for rel in sorted(set(rendered) - set(have)):
        problems.append(f"missing from generated/: {rel}")
    for rel in sorted(set(have) - set(rendered)):
        problems.append(f"stale file in generated/ (no kernel produces it): {rel}")
    differing_casadi = []
    for rel in sorted(set(have) & set(rendered)):
        if have[rel] == rendered[rel]:
            continue
        if rel.endswith(".casadi"):
            differing_casadi.append(rel)
            continue
        diff = difflib.unified_diff(have[rel].decode().splitlines(), rendered[rel].decode().splitlines(),
                                    f"generated/{rel} (checked in)", f"generated/{rel} (regenerated)",
                                    lineterm="", n=2)
        problems.append("\n".join(list(diff)[:80]))
    if differing_casadi:
        problems.append("serialised CasADi functions differ: " + ", ".join(differing_casadi))
    assert not problems, ("generated/ is stale; run `.venv/bin/python -m screwgen.codegen`\n"
                          + "\n".join(problems))


def test_every_registered_kernel_has_all_three_outputs(rendered):
    header = rendered["c/screwgen.h"].decode()
    numpy_module = rendered["numpy/__init__.py"].decode()
    for k in KERNELS:
        assert re.search(rf"\bvoid sg_{k.name}\(", header), k.name
        assert re.search(rf"\bvoid sg_{k.name}_f\(", header), k.name
        assert re.search(rf"^def {k.name}\(", numpy_module, re.M), k.name
        assert f"casadi/{k.name}.casadi" in rendered


# --------------------------------------------------------------------------------------------
# (b) deterministic, (c) no dates, no versions
# --------------------------------------------------------------------------------------------

_DIGEST_SCRIPT = textwrap.dedent("""
    import hashlib, json
    from screwgen.codegen.generate import CHAPTER_TARGET, chapter_kernels, render
    files = render(chapter_kernels(), CHAPTER_TARGET)
    print(json.dumps({k: hashlib.sha256(v).hexdigest() for k, v in files.items()}))
""")


def test_rendering_is_deterministic_across_runs_and_hash_seeds(rendered):
    assert render(chapter_kernels(), CHAPTER_TARGET) == rendered
    here = {k: hashlib.sha256(v).hexdigest() for k, v in rendered.items()}
    for seed in ("12345",):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        r = subprocess.run([sys.executable, "-c", _DIGEST_SCRIPT], capture_output=True, text=True,
                           env=env, cwd=ROOT, timeout=120)
        assert r.returncode == 0, r.stderr
        other = json.loads(r.stdout)
        differ = sorted(k for k in set(here) | set(other) if here.get(k) != other.get(k))
        assert not differ, f"PYTHONHASHSEED={seed} renders different bytes for {differ}"


YEAR = re.compile(rb"(?<![\w.])20[23]\d(?![\w.])")


def test_no_dates_or_versions_in_generated_files(rendered):
    versions = {"sympy": sympy.__version__, "casadi": casadi.__version__, "jinja2": jinja2.__version__,
                "numpy": np.__version__, "python": "%d.%d.%d" % sys.version_info[:3]}
    patterns = {
        "a year 2020-2039": YEAR,
        "an ISO date": re.compile(rb"\d{4}-\d{2}-\d{2}"),
        "a time of day": re.compile(rb"\b\d{1,2}:\d{2}:\d{2}\b"),
        "a month name": re.compile(rb"\b(Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec)[a-z]* \d", re.I),
        "a generation stamp": re.compile(rb"generated (on|at) ", re.I),
    }
    found = []
    for rel, data in rendered.items():
        text = _decode_casadi(data) if rel.endswith(".casadi") else data
        for lib, v in versions.items():
            if v.encode() in text:
                found.append(f"{rel}: {lib} version {v}")
        for what, pat in patterns.items():
            if not rel.endswith(".casadi"):  # binary payload: numbers are not text there
                for m in pat.finditer(text):
                    found.append(f"{rel}: {what} {m.group(0)!r}")
    assert not found, "\n".join(found[:20])


def test_the_date_check_would_see_a_year():
    assert YEAR.search(b"/* generated 2026 */") and YEAR.search(b"(c) 2031, x")
    assert not YEAR.search(b"_BLOCK = 2048; x = 0.2026; y = 2026.5; H[12026]")


# --------------------------------------------------------------------------------------------
# (d) atomic writes
# --------------------------------------------------------------------------------------------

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


# the new tree changes two files' bytes, adds one kernel's files and drops another's (power)
NEW_KERNELS = SMALL[:2] + [k for k in KERNELS if k.name == "se3_inverse"]


@pytest.mark.parametrize("where", ["temporary 2", "replace 1", "replace 3", "unlink 1"])
def test_an_interrupted_write_leaves_exactly_the_old_tree(tmp_path, monkeypatch, where):
    generate(SMALL, tmp_path, TARGET)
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
        fsio.write_tree(tmp_path, new_files, managed=MANAGED)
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
        fsio.write_tree(tmp_path, render(NEW_KERNELS, TARGET), managed=MANAGED)
    monkeypatch.undo()
    kept = [Path(p) for p in str(e.value).split("kept as ")[1].split(", ")]
    assert kept and all(p.is_file() for p in kept)
    olds = set(old.values())
    assert all(p.read_bytes() in olds for p in kept)


def test_ctrl_c_during_the_renames_is_held_until_the_new_tree_is_complete(tmp_path, monkeypatch):
    import signal
    generate(SMALL, tmp_path, TARGET)
    new_files = render(NEW_KERNELS, TARGET)
    real_replace = os.replace

    def replace_with_ctrl_c(src, dst):
        os.kill(os.getpid(), signal.SIGINT)  # delivered only when the renames are done
        real_replace(src, dst)

    monkeypatch.setattr(fsio.os, "replace", replace_with_ctrl_c)
    with pytest.raises(KeyboardInterrupt):
        fsio.write_tree(tmp_path, new_files, managed=MANAGED)
    monkeypatch.undo()
    assert _contents(tmp_path) == {rel: new_files[rel] for rel in sorted(new_files)}


_SIGTERM_SCRIPT = textwrap.dedent("""
    import os, signal, sys
    from pathlib import Path
    import screwgen.codegen.fsio as fsio
    root = Path(sys.argv[1])
    real = os.replace
    def replace(src, dst):
        os.kill(os.getpid(), signal.SIGTERM)  # default handler: the process ends when it arrives
        real(src, dst)
    fsio.os.replace = replace
    fsio.write_tree(root, {"c/a.h": b"new a", "c/b.h": b"new b"}, managed=("c",))
    print("not reached")
""")


def test_sigterm_during_the_renames_ends_the_process_on_a_complete_clean_tree(tmp_path):
    (tmp_path / "c").mkdir()
    for name in ("a.h", "b.h", "gone.h"):
        (tmp_path / "c" / name).write_bytes(b"old")
    r = subprocess.run([sys.executable, "-c", _SIGTERM_SCRIPT, str(tmp_path)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == -15 and "not reached" not in r.stdout, (r.returncode, r.stdout, r.stderr)
    assert _contents(tmp_path) == {"c/a.h": b"new a", "c/b.h": b"new b"}  # no .old, no .tmp left


def test_generation_removes_files_of_deleted_kernels(tmp_path):
    generate(SMALL, tmp_path, TARGET)
    assert (tmp_path / "casadi" / "power.casadi").exists()
    changed = generate(SMALL[:2], tmp_path, TARGET)
    assert "casadi/power.casadi" in changed
    assert not (tmp_path / "casadi" / "power.casadi").exists()
    assert "def power(" not in (tmp_path / "numpy" / "__init__.py").read_text()


# --------------------------------------------------------------------------------------------
# (e) a user's module through the CLI, then compiled and called
# --------------------------------------------------------------------------------------------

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
def se3_act(H: SE3, p: Vec3) -> Vec3:
    """Not the chapter's se3_act, though its C name is the same: H p + p."""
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
    assert exe.exists(), f"console script {exe} missing: pip install -e /work/main"
    r = subprocess.run([str(exe), "generate", "mod.py", "--out", "out"], cwd=d, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "3 kernels" in r.stdout
    assert "compiled loops built" in r.stdout, r.stdout + r.stderr
    return d / "out"


def test_user_module_generates_every_target(user_build):
    for rel in ("c/mod.h", "c/mod.c", "numpy/__init__.py", "numpy/_loops.c", "casadi/__init__.py",
                "casadi/scaled_act.casadi", "casadi/distance_squared.casadi"):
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


def test_two_trees_with_the_same_c_names_keep_their_own_kernels(user_build):
    """The user's se3_act and the chapter's are both sg_se3_act in C; each extension calls its own."""
    import screwgen.numpy as sg
    sgu = _load_by_path("user_numpy_same_names", user_build / "numpy" / "__init__.py")
    assert sgu.compiled_loops() and sg.compiled_loops()
    H = np.eye(4)
    H[:3, 3] = [1, 2, 3]
    p = np.array([1.0, 1.0, 1.0])
    assert list(sg.se3_act(H, p)) == [2.0, 3.0, 4.0]
    assert list(sgu.se3_act(H, p)) == [3.0, 4.0, 5.0]


def test_generate_without_a_compiler_still_writes_a_pure_numpy_tree(tmp_path):
    (tmp_path / "mod.py").write_text(USER_MODULE)
    exe = Path(sys.executable).parent / "screwgen"
    env = dict(os.environ, CC="/nonexistent/cc", LDSHARED="/nonexistent/cc -shared")
    r = subprocess.run([str(exe), "generate", "mod.py", "--out", "out"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "will run in pure NumPy" in r.stderr
    sgu = _load_by_path("user_numpy_no_cc", tmp_path / "out" / "numpy" / "__init__.py")
    assert not sgu.compiled_loops()
    assert sgu.distance_squared(np.zeros(3), np.array([1.0, 2.0, 2.0])) == 9.0
    r = subprocess.run([str(exe), "generate", "mod.py", "--out", "out2", "--no-build"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "compiled loops" not in r.stdout + r.stderr, r.stdout + r.stderr
    assert not list((tmp_path / "out2" / "numpy").glob("_loops*.so"))


def test_cli_reports_bad_module_without_traceback(tmp_path):
    (tmp_path / "empty.py").write_text("x = 1\n")
    exe = Path(sys.executable).parent / "screwgen"
    r = subprocess.run([str(exe), "generate", "empty.py", "--out", "o"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode != 0 and "declares no kernels" in (r.stdout + r.stderr)
    assert not (tmp_path / "o").exists()
    (tmp_path / "bad.py").write_text(USER_MODULE.replace("def scaled_act", "def int"))
    r = subprocess.run([str(exe), "generate", "bad.py", "--out", "o"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode != 0 and "Traceback" not in r.stderr, r.stderr


# --------------------------------------------------------------------------------------------
# (f) names and annotations the registry refuses
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("bad", ["x; system(\"rm -rf /\")", "int", "double", "return", "class", "2x", "a b",
                                 "sg_private", "_hidden", "x-y", "π", "while", "restrict", "numpy"])
def test_kernel_rejects_bad_kernel_names(bad):
    with pytest.raises(ValueError, match="identifier|reserved"):
        @kernel(bad, outputs=("y",))
        def f(p: Vec3) -> Vec3:
            return p


@pytest.mark.parametrize("bad", ["y; exit(1)", "float", "const", "y z", "def"])
def test_kernel_rejects_bad_output_names(bad):
    with pytest.raises(ValueError, match="identifier|reserved"):
        @kernel(outputs=(bad,))
        def good_name(p: Vec3) -> Vec3:
            return p


def test_kernel_rejects_bad_argument_names():
    ns: dict = {}
    exec("def f(H: SE3, static: Vec3) -> Vec3:\n    return static\n", {"SE3": SE3, "Vec3": Vec3}, ns)
    with pytest.raises(ValueError, match="reserved"):
        kernel("ok_name")(ns["f"])


def test_kernel_rejects_bad_annotations():
    with pytest.raises(ValueError, match="shape annotation"):
        @kernel(outputs=("y",))
        def no_annotation(p) -> Vec3:
            return p

    with pytest.raises(ValueError, match="shape annotation"):
        @kernel(outputs=("y",))
        def wrong_annotation(p: int) -> Vec3:
            return p

    with pytest.raises(ValueError, match="return annotation"):
        @kernel(outputs=("y",))
        def no_return(p: Vec3):
            return p

    with pytest.raises(ValueError, match="return annotation"):
        @kernel(outputs=("y",))
        def bad_return(p: Vec3) -> list:
            return p

    with pytest.raises(ValueError, match="output shape"):
        @kernel(outputs=("y", "z"))
        def count_mismatch(p: Vec3) -> Vec3:
            return p

    with pytest.raises(ValueError, match="distinct"):
        @kernel(outputs=("p",))
        def same_names(p: Vec3) -> Vec3:
            return p


def test_declared_shapes_are_checked_against_the_derivation():
    @kernel(outputs=("y",))
    def wrong_shape(p: Vec3) -> Scalar:
        return p

    with pytest.raises(ValueError, match="wrong_shape.*output y"):
        wrong_shape.symbolic()

    @kernel(outputs=("H",))
    def not_rigid(p: Vec3) -> SE3:
        import sympy as sp
        return sp.Matrix(4, 4, lambda i, j: p[0])

    with pytest.raises(ValueError, match="fixes it"):
        not_rigid.symbolic()


def test_argument_names_cannot_alias_each_others_entries():
    """BUG (registry._symbol_matrix): entry i of a vector p is the symbol ``p_i``, so a second
    argument named ``p_0`` is *the same SymPy symbol* and the derivation silently conflates them
    (here p[0] - p_0 became 0). The declaration must either be refused or keep them apart."""
    try:
        @kernel(outputs=("y",))
        def difference(p: Vec3, p_0: Scalar) -> Scalar:
            return p[0] - p_0
    except ValueError:
        return  # refusing the declaration is a fix
    (_, y), = difference.symbolic().outputs
    assert y[0, 0] != 0, "p[0] and the argument p_0 are the same symbol"
