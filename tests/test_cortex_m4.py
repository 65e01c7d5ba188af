"""The chapter's float kernels run on an emulated Cortex-M4 (QEMU's mps2-an386, with its FPU) and
give the host's results to a few float ulps; the instruction counter counts instructions.

Needs ``qemu-system-arm`` and the ARM compilers (README's test prerequisites; .ci/run installs
them): without one, each test fails, naming the Debian package to install.
"""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness import KERNELS

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import cortex_m4  # noqa: E402

#: M4 vs host, in float ulps of each output's largest magnitude: libm (newlib vs glibc) is the only
#: difference; measured at most 5 (so3_exp) over 3 x 64 random sets per kernel.
M4_VS_HOST_ULPS = 8
#: Each float result vs the double kernel on the same inputs, same unit: float rounding, including
#: the cancellation of a dot product (power).
FLOAT_VS_DOUBLE_ULPS = 64


def require_tools():
    """Fail without the emulator or the compilers, with the install command (as test_c_strict)."""
    missing = cortex_m4.missing_tools()
    if missing:
        pytest.fail("missing " + ", ".join(missing))


@pytest.fixture(scope="module")
def m4(tmp_path_factory):
    require_tools()
    wd = tmp_path_factory.mktemp("m4")
    run = cortex_m4.build_and_run(ROOT / "generated", "screwgen", KERNELS, "sg", workdir=wd,
                                  firmware=("se3_compose", "so3_exp"))
    return run, wd


def test_every_float_kernel_ran_on_every_input_set(m4):
    run, _ = m4
    for k in KERNELS:
        for out, a in zip(run.m4[k.name], k.outputs):
            assert out.shape == (run.sets, a.shape.size), k.name
            assert np.isfinite(out).all(), k.name


@pytest.mark.parametrize("reference, bound", [("host", M4_VS_HOST_ULPS), ("host_double", FLOAT_VS_DOUBLE_ULPS)])
def test_m4_floats_are_within_ulps_of(m4, reference, bound):
    """M4 vs the host's float kernel (the same program), and vs the host's double kernel."""
    run, _ = m4
    for k in KERNELS:
        for a, got, ref in zip(k.outputs, run.m4[k.name], getattr(run, reference)[k.name]):
            u = cortex_m4.scaled_ulps(got, ref, ref)
            assert u.max() <= bound, f"{k.name}.{a.name}: M4 and {reference} differ by {u.max():.3g} ulps"


#: IEEE 754 requires these correctly rounded, so newlib and glibc must agree on them bit for bit.
EXACT_LIBM = {"sqrtf", "fabsf", "fmaxf", "fminf", "copysignf"}


def test_only_transcendental_libm_calls_may_differ(m4):
    """Without sinf/cosf/tanf/atan2f... the two builds run the same float operations: bitwise equal.
    (Holds because -std=c99 keeps GCC from contracting a*b + c into an FMA on either side.)"""
    from bench.op_counter import function_body
    run, _ = m4
    src = (ROOT / "generated" / "c" / "screwgen.c").read_text()
    exact = [k.name for k in KERNELS
             if set(re.findall(r"\b([a-z0-9]+f)\(", function_body(src, f"sg_{k.name}_f"))) <= EXACT_LIBM]
    assert len(exact) >= 20
    for n in exact:
        for m4_out, host_out in zip(run.m4[n], run.host[n]):
            assert np.array_equal(m4_out.view(np.uint32), host_out.view(np.uint32)), n


def test_the_host_runs_the_inputs_it_was_given(m4):
    """The driver's tables hold exactly the drawn float inputs: se3_from_rp copies R and p."""
    run, _ = m4
    R, p = run.inputs["se3_from_rp"]
    H = run.host["se3_from_rp"][0].reshape(-1, 4, 4)
    assert np.array_equal(H[:, :3, :3].reshape(-1, 9), R)
    assert np.array_equal(H[:, :3, 3], p)
    assert np.array_equal(run.m4["se3_from_rp"][0], run.host["se3_from_rp"][0])


def test_systick_under_icount_counts_40_instructions_per_tick(m4):
    """25 MHz processor clock, 1 ns of virtual time per instruction."""
    run, _ = m4
    assert run.instructions_per_tick == pytest.approx(40.0, abs=0.05)


_BRANCH = re.compile(r"(?:bl?x?|cbn?z|tb[bh]|b(?:eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le))(?:\.[nw])?"
                     r"|it[te]{0,3}|pop")


def _static_instructions(elf: Path, name: str) -> tuple[int, bool]:
    """Instructions in a function's disassembly (alignment nops after the return excluded), and
    whether it is straight-line code: no branch, call or IT block before its one return."""
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)],
                         capture_output=True, text=True, check=True).stdout
    body = re.search(rf"<{name}>:\n(.*?)(?:\n\n|\Z)", dis, re.S).group(1)
    ops = [ln.split("\t")[1].split()[0] for ln in body.splitlines() if "\t" in ln]
    last = max(i for i, op in enumerate(ops) if op == "bx" or op.startswith("pop"))
    ops = ops[:last + 1]
    straight = not any(_BRANCH.fullmatch(op) for op in ops[:-1])
    return len(ops), straight


@pytest.mark.parametrize("name", ["se3_compose", "se3_inverse", "se3_act", "se3_adjoint"])
def test_instruction_count_equals_the_straight_line_code(m4, name):
    """For a kernel without branches or calls, the measured count is the number of instructions
    in its disassembly."""
    run, wd = m4
    n, straight = _static_instructions(wd / "driver.elf", f"sg_{name}_f")
    assert straight, f"sg_{name}_f is not straight-line code any more: choose another kernel"
    assert run.instructions[name] == pytest.approx(n, abs=0.1)


def test_function_bytes_fit_the_instructions(m4):
    run, wd = m4
    n, _ = _static_instructions(wd / "driver.elf", "sg_se3_compose_f")
    # Thumb-2 instructions are 2 or 4 bytes, plus at most one alignment halfword
    assert 2 * n <= run.function_bytes["se3_compose"] <= 4 * n + 2


def test_firmware_bytes_include_the_libm_a_kernel_pulls_in(m4):
    run, wd = m4
    sizes = run.firmware_bytes
    assert sorted(sizes) == ["se3_compose", "so3_exp"]
    # no libm: the function itself, give or take alignment
    assert 0 <= sizes["se3_compose"] - run.function_bytes["se3_compose"] <= 8
    libm = cortex_m4.function_sizes(wd / "driver.elf", ["sinf", "cosf"])
    assert sizes["so3_exp"] >= run.function_bytes["so3_exp"] + libm["sinf"] + libm["cosf"]


def test_ulp_distance_counts_floats_between():
    one = np.float32(1.0)
    up = np.nextafter(one, np.float32(2.0))
    assert cortex_m4.ulp_distance(np.array([one]), np.array([up]))[0] == 1
    assert cortex_m4.ulp_distance(np.array([np.float32(-0.0)]), np.array([np.float32(0.0)]))[0] == 0
    tiny = np.float32(1e-45)  # smallest subnormals either side of zero are two apart
    assert cortex_m4.ulp_distance(np.array([-tiny]), np.array([tiny]))[0] == 2
    assert cortex_m4.ulp_distance(np.array([np.float32("nan")]), np.array([one]))[0] == np.inf


def test_scaled_ulps_judge_an_entry_at_its_arrays_scale():
    ref = np.array([[1.0, 1e-6]], np.float32)
    got = ref.copy()
    got[0, 1] += np.float32(2.0 ** -23)  # one ulp of 1.0: far more than one ulp of 1e-6
    assert cortex_m4.scaled_ulps(got, ref, ref).max() == pytest.approx(1.0)
    assert cortex_m4.ulp_distance(got, ref).max() > 1000


def test_a_tree_without_the_named_sources_is_refused(tmp_path):
    (tmp_path / "c").mkdir()
    with pytest.raises(ValueError, match=r"no c/robot\.c"):
        cortex_m4.build_and_run(tmp_path, "robot", KERNELS[:1])


def test_any_generated_tree_name_and_prefix(tmp_path):
    """The harness takes a generated tree DIR/c/NAME.{h,c} and a kernel list, not the chapter's."""
    require_tools()
    from screwgen.codegen.output.generate import Target, render
    ks = [k for k in KERNELS if k.name in ("se3_act", "so3_log")]
    for rel, data in render(ks, Target("mini", "mg", "a test")).items():
        if rel.startswith("c/"):
            (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / rel).write_bytes(data)
    run = cortex_m4.build_and_run(tmp_path, "mini", ks, prefix="mg", workdir=tmp_path / "build")
    assert sorted(run.instructions) == ["se3_act", "so3_log"]
    e = cortex_m4.errors(run)
    assert e["se3_act"]["bitwise"] and e["so3_log"]["m4_host"] <= M4_VS_HOST_ULPS
    assert run.function_bytes["se3_act"] > 0


@pytest.fixture(scope="module")
def ur5_m4(tmp_path_factory):
    """UR5 from example-robot-data (frame tool0): every float kernel of its generated tree (the C
    part only, rendered in memory: a few seconds)."""
    require_tools()
    from robot_support import robot_file
    from screwgen.codegen.output.generate import render
    from screwgen.codegen.robots import robot
    ks, target, _ = robot.load(robot_file("ur_description/urdf/ur5_robot.urdf"), ["tool0"])
    d = tmp_path_factory.mktemp("ur5")
    for rel, data in render(ks, target).items():
        if rel.startswith("c/"):
            (d / rel).parent.mkdir(parents=True, exist_ok=True)
            (d / rel).write_bytes(data)
    return cortex_m4.build_and_run(d, target.name, ks, prefix=target.prefix, workdir=d / "build"), ks


#: A robot kernel chains six joints' sinf/cosf (newlib's vs glibc's): measured at most 8 ulps M4 vs
#: host (tool0_torques, a sum of six products) and 7 vs the double kernel, over 3 x 64 random sets.
ROBOT_M4_VS_HOST_ULPS = 12


@pytest.mark.parametrize("reference, bound", [("host", ROBOT_M4_VS_HOST_ULPS), ("host_double", FLOAT_VS_DOUBLE_ULPS)])
def test_a_robots_float_kernels_on_the_m4_are_within_ulps_of(ur5_m4, reference, bound):
    run, ks = ur5_m4
    assert [k.name for k in ks] == ["fk", "tool0_pose", "tool0_jacobians", "tool0_twists", "tool0_torques"]
    for k in ks:
        for a, got, ref in zip(k.outputs, run.m4[k.name], getattr(run, reference)[k.name]):
            assert got.shape == (run.sets, a.shape.size) and np.isfinite(got).all(), k.name
            u = cortex_m4.scaled_ulps(got, ref, ref)
            assert u.max() <= bound, f"ur5 {k.name}.{a.name}: M4 and {reference} differ by {u.max():.3g} ulps"
    # the robot's kernels do real work on the M4: more than a handful of instructions each
    assert all(run.instructions[k.name] > 100 for k in ks)
