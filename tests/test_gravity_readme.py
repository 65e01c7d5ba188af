"""README's "Gravity compensation in firmware" runs as printed: the command, the C loop (its printed
torques checked against Pinocchio with the payload appended to the hand), the NumPy and the CasADi
snippets (with the `load` helper of the section before)."""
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
SECTION = README.split("## Gravity compensation in firmware", 1)[1].split("\n## ", 1)[0]
ROBOT_SECTION = README.split("## Your robot in three commands", 1)[1].split("\n## ", 1)[0]


def blocks(lang: str, section: str = SECTION) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", section, re.S)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("readme_gravity")
    (d / "panda.urdf").write_bytes(robot_file("panda_description/urdf/panda.urdf").read_bytes())
    cmd = blocks("sh")[0].strip().split()
    assert cmd[0] == ".venv/bin/screwgen"
    exe = Path(sys.executable).with_name("screwgen")
    r = subprocess.run([str(exe), *cmd[1:]], cwd=d, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d


def test_c_loop_prints_pinocchios_torques(workdir):
    import pinocchio as pin

    (workdir / "hold.c").write_text(blocks("c")[0])
    line = blocks("sh")[1].splitlines()[0]
    build = line.split("&&")[0].split() + ["-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion",
                                           "-Wconversion"]
    subprocess.run(build, cwd=workdir, check=True)
    out = subprocess.run(["./hold"], cwd=workdir, capture_output=True, text=True, check=True).stdout.strip()
    assert "# " + out in blocks("sh")[1]
    model = pin.buildModelFromUrdf(str(workdir / "panda.urdf"))
    f = model.frames[model.getFrameId("panda_hand")]
    model.appendBodyToJoint(f.parentJoint, pin.Inertia(0.5, f.placement.act(np.array([0.0, 0.0, 0.1])),
                                                       np.zeros((3, 3))), pin.SE3.Identity())
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    q = np.array([0.3, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.02, 0.02])  # the mimic finger follows
    tau = pin.computeGeneralizedGravity(model, model.createData(), q)
    shoulder, elbow = (float(x) for x in re.findall(r"(-?\d+\.\d+) N m", out))
    assert shoulder == pytest.approx(tau[1], abs=6e-4) and elbow == pytest.approx(tau[3], abs=6e-4)


def test_python_examples_run(workdir):
    here = os.getcwd()
    os.chdir(workdir)
    try:
        ns: dict = {}
        exec(blocks("python", ROBOT_SECTION)[0].split("panda = load")[0], ns)  # imports and load()
        exec("import casadi as ca", ns)
        numpy_block, casadi_block = blocks("python")
        exec(numpy_block, ns)
        assert ns["tau"].shape == (1000, 8) and ns["J_c"].shape == (1000, 3, 8)
        assert np.abs(ns["tau_p"] - ns["tau"])[:, :7].max() > 0.1  # the 0.5 kg weighs on the arm joints
        exec(casadi_block, ns)
        sol, panda = ns["sol"], ns["panda_g"]
        q = np.array(sol.value(ns["q"])).ravel()
        H = ns["load"]("panda_k", "build/panda_g/numpy/__init__.py").hand_pose(q)
        np.testing.assert_allclose(H[:3, 3], [0.5, 0.0, 0.4], atol=1e-6)
        tau = panda.gravity_torque(q, [0.0, 0.0, -9.81])
        assert np.all(np.abs(tau) <= panda.EFFORT_MAX + 1e-6)
        assert np.all(panda.Q_LOWER - 1e-6 <= q) and np.all(q <= panda.Q_UPPER + 1e-6)
    finally:
        os.chdir(here)
