"""README's "Your robot's dynamics" runs as printed: the command, the computed-torque loop in C (its
printed torques checked against Pinocchio's M a + h, its final state against the reference it
tracks) and the CasADi optimal-control problem over forward_dynamics (its trajectory checked against
the NumPy kernel and its printed objective against the README's)."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robot_support import robot_file

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()
SECTION = README.split("## Your robot's dynamics", 1)[1].split("\n## ", 1)[0]
#: the loader the README's robot section defines (the dynamics section reuses it)
LOADER = re.findall(r"```python\n(import importlib.util.*?)\npanda = ", README, re.S)[0]


def blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", SECTION, re.S)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("readme_dynamics")
    (d / "panda.urdf").write_bytes(robot_file("panda_description/urdf/panda.urdf").read_bytes())
    cmd = blocks("sh")[0].split("#")[0].split()
    assert cmd[0] == ".venv/bin/screwgen" and "--dynamics" in cmd
    exe = Path(sys.executable).with_name("screwgen")
    r = subprocess.run([str(exe), *cmd[1:], "--quiet"], cwd=d, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d


def _state():
    c = blocks("c")[0]
    q0 = [float(x) for x in re.search(r"double q\[panda_NQ\] = \{(.*?)\}", c).group(1).split(",")]
    q_ref = [float(x) for x in re.search(r"q_ref\[panda_NQ\] = \{(.*?)\}", c).group(1).split(",")]
    return np.array(q0), np.array(q_ref)


def test_computed_torque_loop_prints_what_the_readme_says(workdir):
    (workdir / "ctc.c").write_text(blocks("c")[0])
    line = blocks("sh")[1].splitlines()[0]
    build = line.split("&&")[0].split() + ["-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion"]
    subprocess.run(build, cwd=workdir, check=True)
    out = subprocess.run(["./ctc"], cwd=workdir, capture_output=True, text=True, check=True).stdout
    printed = [ln[2:] for ln in blocks("sh")[1].splitlines()[1:] if ln.startswith("# ")]
    assert out.splitlines() == printed
    # the first tick's torques: Pinocchio's M(q0) a + h(q0, 0) with a = kp (q_ref − q0)
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(workdir / "panda.urdf"))
    data = model.createData()
    q0, q_ref = _state()
    qp = np.r_[q0, q0[-1]]  # the mimic finger follows the first
    M = pin.crba(model, data, qp)
    M = np.triu(M) + np.triu(M, 1).T
    A = np.zeros((9, 8))
    A[:8, :8], A[8, 7] = np.eye(8), 1.0
    h = A.T @ pin.nonLinearEffects(model, data, qp, np.zeros(9))
    tau = A.T @ M @ A @ (100.0 * (q_ref - q0)) + h
    first = [float(x) for x in out.splitlines()[0].split()[2:]]
    np.testing.assert_allclose(first, tau[:4], atol=6e-4)  # printed to 3 decimals
    # after a second of critically damped tracking (kp = 100, kd = 20) the arm is at q_ref
    last = [float(x.rstrip(",")) for x in re.findall(r"-?\d+\.\d+", out.splitlines()[1])]
    np.testing.assert_allclose(last, q_ref[[1, 3]], atol=2e-3)


def test_optimal_control_problem_solves_through_forward_dynamics(workdir, monkeypatch, capsys):
    monkeypatch.chdir(workdir)
    env: dict = {}
    exec(LOADER + "\n" + blocks("python")[0], env)
    printed = capsys.readouterr().out.strip().splitlines()[-1]
    want = re.search(r"# (\d+)", blocks("python")[0]).group(1)
    assert printed == f"sum of squared torques {want}"
    # the trajectory obeys the generated NumPy forward dynamics, step by step
    np_arm = env["load"]("panda_dyn_np", "build/panda_dyn/numpy/__init__.py")
    sol, Q, V, U, N, T = (env[k] for k in ("sol", "Q", "V", "U", "N", "T"))
    q, v, u = sol.value(Q), sol.value(V), sol.value(U)
    qdd = np_arm.forward_dynamics(q[:, :-1].T, v[:, :-1].T, u.T, np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose(v[:, 1:], v[:, :-1] + T / N * qdd.T, atol=1e-7)
    np.testing.assert_allclose(q[:, -1], np.array(env["q_ref"]).ravel(), atol=1e-8)
