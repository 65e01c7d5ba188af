"""The robot's float gravity kernels run on the emulated Cortex-M4 (QEMU's mps2-an386, with its FPU):
the same results as the host's float kernels to a few float ulps (only newlib's sinf/cosf differ
from glibc's) and as the double kernels to float rounding. Needs qemu-system-arm and the ARM
compilers (tests/test_cortex_m4.py says how); without them the test fails naming the package."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's
    sys.path.insert(0, str(ROOT))

from bench import cortex_m4  # noqa: E402

from robot_support import robot_file  # noqa: E402

#: M4 vs host float: six joints' sinf/cosf (newlib vs glibc) through the recursion's sums of products;
#: measured at most 2 here (4 on Panda's potential energy)
M4_VS_HOST_ULPS = 8
#: float vs double on the same float inputs, at the scale of the largest output: measured at most
#: 2.3 (UR5), 4.3 on Talos's arm
FLOAT_VS_DOUBLE_ULPS = 16
KERNELS = ("gravity_torque", "potential_energy", "gravity_torque_payload")


@pytest.fixture(scope="module")
def ur5(tmp_path_factory):
    missing = cortex_m4.missing_tools()
    if missing:
        pytest.fail("missing " + ", ".join(missing))
    from screwgen.codegen.output.generate import render
    from screwgen.codegen.robots import robot

    ks, target, _ = robot.load(robot_file("ur_description/urdf/ur5_robot.urdf"), ["tool0"], gravity=True,
                               payload="tool0")
    ks = [k for k in ks if k.name in KERNELS]
    d = tmp_path_factory.mktemp("ur5_gravity")
    for rel, data in render(ks, target).items():
        if rel.startswith("c/"):
            (d / rel).parent.mkdir(parents=True, exist_ok=True)
            (d / rel).write_bytes(data)
    return cortex_m4.build_and_run(d, target.name, ks, prefix=target.prefix, workdir=d / "build"), ks


@pytest.mark.parametrize("reference, bound", [("host", M4_VS_HOST_ULPS), ("host_double", FLOAT_VS_DOUBLE_ULPS)])
def test_float_gravity_kernels_on_the_m4(ur5, reference, bound):
    run, ks = ur5
    assert sorted(k.name for k in ks) == sorted(KERNELS)
    for k in ks:
        for a, got, ref in zip(k.outputs, run.m4[k.name], getattr(run, reference)[k.name]):
            assert got.shape == (run.sets, a.shape.size) and np.isfinite(got).all(), k.name
            u = cortex_m4.scaled_ulps(got, ref, ref)
            assert u.max() <= bound, f"ur5 {k.name}.{a.name}: M4 and {reference} differ by {u.max():.3g} ulps"
        assert run.instructions[k.name] > 20, k.name  # real work on the M4
