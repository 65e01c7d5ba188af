"""The distribution: the sdist and the wheel built from a copy of this tree hold what users come
for (the C sources, the proof report, the LICENSE) and what the sdist's tests need; the package
declares ranges, the lock exact versions inside them; `screwgen --version`; `screwgen c-sources`.
"""
from __future__ import annotations

import ast
import contextlib
import hashlib
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import zipfile
from importlib.metadata import requires, version
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from harness import GENERATED, ROOT
from screwgen.codegen import cli

VERSION = re.search(r'^version = "(.+)"$', (ROOT / "pyproject.toml").read_text(), re.M).group(1)
SCREWGEN = Path(sys.executable).with_name("screwgen")
# import package -> source folder: the wheel's layout, setup.py's ROOTS (a backend's generated
# package among them)
_ROOTS = next(n.value for n in ast.parse((ROOT / "setup.py").read_text()).body
              if isinstance(n, ast.Assign) and [t.id for t in n.targets] == ["ROOTS"])
LAYOUT = {name.replace(".", "/"): folder for name, folder in ast.literal_eval(_ROOTS).items()}
TREE = ("derivations", "codegen", "conventions", "generated", "tests", "docs")
TOP_FILES = ("pyproject.toml", "setup.py", "MANIFEST.in", "LICENSE", "README.md", "Makefile", "constraints.txt")


def copy_tree(dest: Path) -> Path:
    """The distributed part of the repository, without what builds and runs leave in it."""
    ignore = shutil.ignore_patterns("__pycache__", "*.so", "*.pyd", ".build-*", "*.egg-info")
    for d in TREE:
        if (ROOT / d).is_dir():
            shutil.copytree(ROOT / d, dest / d, ignore=ignore)
    for f in TOP_FILES:
        shutil.copy2(ROOT / f, dest / f)
    return dest


@pytest.fixture(scope="module")
def dists(tmp_path_factory) -> dict[str, Path | str]:
    """sdist and wheel of a copy of the tree (`python -m build`: the wheel is built from the
    sdist, so the sdist must be complete), with the build's output. CC=false: the optional
    extension is skipped, which keeps this fast; its sources are still checked."""
    tmp = tmp_path_factory.mktemp("dist")
    src = copy_tree(tmp / "src")
    out = subprocess.run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(tmp / "dist"), str(src)],
                         capture_output=True, text=True, env={**os.environ, "CC": "false"},
                         cwd=tmp)  # not the repository: its build/ folder would shadow the `build` package
    assert out.returncode == 0, out.stdout + out.stderr
    (sdist,) = (tmp / "dist").glob("*.tar.gz")
    (wheel,) = (tmp / "dist").glob("*.whl")
    return {"sdist": sdist, "wheel": wheel, "log": out.stdout + out.stderr}


def wheel_files(wheel: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(wheel) as z:
        return {n: z.read(n) for n in z.namelist()}


def test_wheel_ships_the_c_sources_the_report_and_the_license(dists):
    files = wheel_files(dists["wheel"])
    for name in ("screwgen.h", "screwgen.c"):
        assert files[f"screwgen/c/{name}"] == (GENERATED / "c" / name).read_bytes()
    report = sorted(p.name for p in (GENERATED / "report").iterdir() if p.is_file())
    assert {"claims.md", "claims.json"} <= set(report)
    for name in report:
        assert files[f"screwgen/report/{name}"] == (GENERATED / "report" / name).read_bytes()
    (lic,) = [n for n in files if n.endswith(".dist-info/licenses/LICENSE")]
    assert files[lic] == (ROOT / "LICENSE").read_bytes()
    assert b"BSD 3-Clause License" in files[lic]
    meta = next(files[n] for n in files if n.endswith(".dist-info/METADATA")).decode()
    assert "License-Expression: BSD-3-Clause" in meta.splitlines()
    assert "Author: screwgen developers" in meta.splitlines()
    assert "Classifier: Topic :: Scientific/Engineering :: Mathematics" in meta.splitlines()


def test_wheel_holds_every_module_of_the_source_tree(dists):
    """A new subpackage (a folder under codegen/, say) or a data file beside the code (a
    template, the C runtime of the NumPy loops) cannot be left out of the wheel."""
    files = wheel_files(dists["wheel"])
    for pkg, folder in LAYOUT.items():
        for p in sorted((ROOT / folder).rglob("*")):
            if (p.suffix in (".py", ".j2", ".c", ".casadi") and "__pycache__" not in p.parts
                    and p != GENERATED / "numpy" / "_loops.c"):  # compiled into the extension
                assert f"{pkg}/{p.relative_to(ROOT / folder).as_posix()}" in files, p


def test_sdist_has_what_its_tests_and_make_need(dists):
    with tarfile.open(dists["sdist"]) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    for p in ("tests/conftest.py", "tests/harness.py", "LICENSE", "Makefile", "constraints.txt",
              "generated/c/screwgen.h", "generated/c/screwgen.c", "generated/numpy/_loops.c",
              "generated/report/claims.md", "generated/report/claims.json",
              "conventions/__init__.py", "docs/conventions.md", "docs/design.md"):
        assert p in names, p
    assert {p.relative_to(ROOT).as_posix() for p in (ROOT / "tests").glob("*.py")} <= names


def test_the_table_tests_pass_in_the_unpacked_sdist_alone(dists, tmp_path):
    """The sdist unpacked into an empty folder, nothing beside it: the tests that check
    docs/design.md's and README's kernel tables pass there (they read nothing outside it)."""
    with tarfile.open(dists["sdist"]) as t:
        # the "data" filter where this Python has it (3.10.12, 3.11.4 on): no links out, no absolute paths
        t.extractall(tmp_path / "empty", **({"filter": "data"} if hasattr(tarfile, "data_filter") else {}))
    (top,) = (tmp_path / "empty").iterdir()
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/test_tables.py"],
                         cwd=top, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert " passed" in run.stdout and "skipped" not in run.stdout, run.stdout[-500:]


def test_build_prints_no_setuptools_warning(dists):
    """No setuptools warning about a data folder missing from `packages` (setup.py finds them all)."""
    log = dists["log"]
    for bad in ("Warning:", "Package would be ignored", "SetuptoolsDeprecationWarning", "is absent from"):
        assert bad not in log, log


def test_dependencies_are_ranges_and_the_lock_pins_versions_inside_them():
    """Of the installed package's metadata: what it needs, and its CasADi extra."""
    reqs = [Requirement(r) for r in requires("screwgen")]
    reqs = [r for r in reqs if r.marker is None or r.marker.evaluate({"extra": "casadi"})]
    lock = dict(line.split("==") for line in (ROOT / "constraints.txt").read_text().splitlines()
                if line and not line.startswith("#"))
    lock = {Requirement(k).name.lower(): v for k, v in lock.items()}
    for r in reqs:
        assert not any(s.operator == "==" for s in r.specifier), r  # beside the user's own pins
        assert r.name.lower() in lock, f"{r.name} is not locked in constraints.txt"
        assert r.specifier.contains(lock[r.name.lower()]), f"lock {r.name}=={lock[r.name.lower()]} outside {r}"
    for name in ("sympy", "casadi"):  # the printed code depends on them: bounded above by the next major
        (r,) = [r for r in reqs if r.name == name]
        assert any(s.operator == "<" for s in r.specifier)


def requirements_of(name: str, extras: set[str]) -> list[Requirement]:
    """An installed distribution's requirements, with those of the given extras ("" the base)."""
    return [r for r in map(Requirement, requires(name) or [])
            if r.marker is None or any(r.marker.evaluate({"extra": e}) for e in extras)]


def test_each_lower_bound_is_accepted_by_everything_the_tests_install():
    """.ci/run tests the wheel with NumPy, SymPy and CasADi at their `>=` bounds, beside the
    oracles: a bound that some dependency of screwgen[test] refuses cannot be installed, so it
    is a claim nobody can test (numpy>=1.24 was, while Pinocchio 4.1's cmeel-boost needs 2.0)."""
    own = {canonicalize_name(r.name): r for r in requirements_of("screwgen", {"", "casadi", "test"})
           if canonicalize_name(r.name) != "screwgen"}
    needs, seen, todo = [], {"screwgen"}, [("screwgen", {"", "casadi", "test"})]
    while todo:  # every requirement of every installed distribution screwgen[test] pulls in
        name, extras = todo.pop()
        for r in requirements_of(name, extras):
            key = canonicalize_name(r.name)
            if name != "screwgen":
                needs.append((name, r))
            if key not in seen:
                seen.add(key)
                todo.append((r.name, {""} | r.extras))
    assert {"pin", "cmeel-boost", "casadi", "modern-robotics"} <= seen
    checked = set()
    for key, mine in own.items():
        for low in (s.version for s in mine.specifier if s.operator == ">="):
            for name, r in needs:
                if canonicalize_name(r.name) == key:
                    assert r.specifier.contains(low, prereleases=True), f"{mine}, but {name} needs {r}"
                    checked.add(key)
    assert {"numpy", "mpmath"} <= checked  # the closure was walked: numpy has dependants


def test_version_is_the_package_version():
    out = subprocess.run([str(SCREWGEN), "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"screwgen {VERSION}"
    assert version("screwgen") == VERSION


def c_sources(dest: Path) -> subprocess.CompletedProcess:
    """`screwgen c-sources DEST`, in this process (the entry point itself: test_version...)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(["c-sources", str(dest)])
    return subprocess.CompletedProcess(["screwgen", "c-sources", str(dest)], code, out.getvalue(), err.getvalue())


def test_c_sources_copies_the_installed_header_and_source(tmp_path):
    out = c_sources(tmp_path / "fw" / "sg")
    assert out.returncode == 0, out.stderr
    for name in ("screwgen.h", "screwgen.c"):
        assert (tmp_path / "fw" / "sg" / name).read_bytes() == (GENERATED / "c" / name).read_bytes()
    again = c_sources(tmp_path / "fw" / "sg")
    assert again.returncode == 0 and "already current" in again.stdout


def test_c_sources_never_overwrites_a_file_it_did_not_write(tmp_path):
    (tmp_path / "screwgen.c").write_text("/* mine */\n")
    out = c_sources(tmp_path)
    assert out.returncode == 2
    assert out.stderr.startswith("screwgen: error: ") and str(tmp_path / "screwgen.c") in out.stderr
    assert (tmp_path / "screwgen.c").read_text() == "/* mine */\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["screwgen.c"]  # nothing written


def test_c_sources_refuses_its_own_copy_once_edited_and_updates_it_unedited(tmp_path):
    assert c_sources(tmp_path).returncode == 0
    with open(tmp_path / "screwgen.h", "a") as f:
        f.write("/* a local edit */\n")
    out = c_sources(tmp_path)
    assert out.returncode == 2 and str(tmp_path / "screwgen.h") in out.stderr
    assert (tmp_path / "screwgen.h").read_text().endswith("/* a local edit */\n")
    # As after an upgrade: the copy is an older one that c-sources wrote and recorded.
    old = b"/* an older screwgen.h */\n"
    (tmp_path / "screwgen.h").write_bytes(old)
    record = json.loads((tmp_path / ".screwgen-c-sources").read_text())
    record["screwgen.h"] = hashlib.sha256(old).hexdigest()
    (tmp_path / ".screwgen-c-sources").write_text(json.dumps(record))
    out = c_sources(tmp_path)
    assert out.returncode == 0 and re.search(r"screwgen\.h written", out.stdout), out
    assert (tmp_path / "screwgen.h").read_bytes() == (GENERATED / "c" / "screwgen.h").read_bytes()


def test_c_sources_refuses_a_file_as_destination(tmp_path):
    (tmp_path / "fw").write_text("not a folder\n")
    out = c_sources(tmp_path / "fw")
    assert out.returncode == 2 and "is not a folder" in out.stderr


def test_generate_needs_no_casadi(tmp_path):
    """CasADi is the `casadi` extra: generation writes the CasADi module as Python without it."""
    (tmp_path / "mine.py").write_text(
        'from screwgen.codegen import kernel, SE3, Vec3\nfrom screwgen.derivations import se3\n\n\n'
        '@kernel(outputs=("p_j",), equation="eq:4.4")\ndef act(H: SE3, p: Vec3) -> Vec3:\n'
        '    """H p."""\n    return se3.act(H, p)\n')
    code = ("import sys; sys.modules['casadi'] = None\n"  # import casadi now fails as if absent
            "from screwgen.codegen.cli import main\n"
            f"sys.exit(main(['generate', {str(tmp_path / 'mine.py')!r}, '--out', {str(tmp_path / 'out')!r}, '--no-build']))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    for f in ("c/mine.h", "numpy/__init__.py", "casadi/__init__.py"):
        assert (tmp_path / "out" / f).is_file(), f
