"""The README's examples run as printed: the C program, the NumPy and CasADi snippets, and the
user-kernel module with its `screwgen generate` command."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, re.S)


def test_c_example_builds_with_one_gcc_line_and_prints_the_composed_origin(tmp_path):
    (tmp_path / "main.c").write_text(blocks("c")[0])
    line = [l for l in blocks("sh")[1].splitlines() if l.startswith("gcc ")][0]
    cmd = line.split("&&")[0].strip().replace("main.c", str(tmp_path / "main.c")) \
        .replace("-o demo", f"-o {tmp_path / 'demo'}") + " -Wall -Wextra -pedantic -Werror"
    subprocess.run(cmd, shell=True, check=True, cwd=ROOT)
    out = subprocess.run([str(tmp_path / "demo")], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "origin of frame 2 in frame 0: -1 0 0"
    assert "# origin of frame 2 in frame 0: -1 0 0" in blocks("sh")[1]


def test_numpy_example_runs():
    ns: dict = {}
    exec(blocks("python")[0], ns)
    H, H_inv, T = ns["H"], ns["H_inv"], ns["T"]
    assert H_inv.shape == (1000, 4, 4) and T.shape == (1000, 6)
    np.testing.assert_allclose(np.matmul(H, H_inv), np.broadcast_to(np.eye(4), H.shape), atol=1e-12)
    point, direction, pitch = ns["point"], ns["direction"], ns["pitch"]
    assert point.shape == (1000, 3) and direction.shape == (1000, 3) and pitch.shape == (1000,)


def test_casadi_example_solves_to_the_target():
    ns: dict = {}
    src = blocks("python")[1].replace('opti.solver("ipopt")',
                                      'opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})')
    exec(src, ns)
    np.testing.assert_allclose(np.ravel(ns["sol"].value(ns["p"])), [1, 2, 3], atol=1e-7)


def test_user_kernel_example_generates_all_three_backends(tmp_path):
    (tmp_path / "my_kernels.py").write_text(blocks("python")[2])
    exe = Path(sys.executable).with_name("screwgen")
    cmd = blocks("sh")[2].split("#")[0].split()
    assert cmd[0].endswith("screwgen") and cmd[1] == "generate"
    subprocess.run([str(exe), "generate", "my_kernels.py", "--out", "build/my"], cwd=tmp_path, check=True,
                   capture_output=True)
    out = tmp_path / "build" / "my"
    header = (out / "c" / "my_kernels.h").read_text()
    assert "void sg_scaled_act(const double H[16], const double p[3], const double s[1], double p_j[3]);" in header
    assert "void sg_scaled_act_f(const float H[16]" in header
    assert (out / "numpy" / "__init__.py").is_file()
    assert "def _build_scaled_act():" in (out / "casadi" / "__init__.py").read_text()
