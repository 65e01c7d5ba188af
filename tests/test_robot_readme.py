"""README's "Your robot in three commands" runs as printed: the command, the C program (its printed
output checked against Pinocchio), the NumPy and the CasADi Opti snippets."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robot_support import robot_file

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()
SECTION = README.split("## Your robot in three commands", 1)[1].split("\n## ", 1)[0]


def blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", SECTION, re.S)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("readme_robot")
    copy, command = blocks("sh")[0].splitlines()
    # the copy's source, in this venv (which need not be the checkout's .venv), is the Panda
    cp, pattern, dest = copy.split()
    assert cp == "cp" and dest == "." and pattern.startswith(".venv/")
    found = list(Path(sys.prefix).glob(pattern[len(".venv/"):]))
    assert found == [robot_file("panda_description/urdf/panda.urdf")], found
    (d / "panda.urdf").write_bytes(found[0].read_bytes())
    cmd = command.split("#")[0].split()
    assert cmd[0] == ".venv/bin/screwgen"
    exe = Path(sys.executable).with_name("screwgen")
    r = subprocess.run([str(exe), *cmd[1:]], cwd=d, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d


def test_c_example_prints_the_hand_position(workdir):
    (workdir / "arm.c").write_text(blocks("c")[0])
    line = blocks("sh")[1].splitlines()[0]
    build = line.split("&&")[0].split() + ["-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion"]
    subprocess.run(build, cwd=workdir, check=True)
    out = subprocess.run(["./arm"], cwd=workdir, capture_output=True, text=True, check=True).stdout.strip()
    assert "# " + out in blocks("sh")[1]
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(workdir / "panda.urdf"))
    data = model.createData()
    q = np.array([0.3, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.02, 0.02])  # the mimic finger follows
    pin.framesForwardKinematics(model, data, q)
    p = data.oMf[model.getFrameId("panda_hand")].translation
    np.testing.assert_allclose([float(x) for x in out.split()[2:]], p, atol=6e-4)  # printed to 3 decimals


def test_python_examples_run(workdir):
    here = os.getcwd()
    os.chdir(workdir)
    try:
        ns: dict = {}
        exec(blocks("python")[0], ns)
        assert ns["H"].shape == (1000, 4, 4) and ns["J_s"].shape == (1000, 6, 8) and ns["J_b"].shape == (1000, 6, 8)
        src = blocks("python")[1].replace(
            'opti.solver("ipopt")', 'opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})')
        exec(src, ns)
        q = np.ravel(ns["sol"].value(ns["q"]))
        H = ns["panda"].hand_pose(q)
        assert np.all(q >= ns["panda_ca"].Q_LOWER.full().ravel() - 1e-9) and np.all(q <= ns["panda"].Q_UPPER + 1e-9)
        np.testing.assert_allclose(H[:3, 3], [0.4, 0.1, 0.5], atol=1e-6)
    finally:
        os.chdir(here)
