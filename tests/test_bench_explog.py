"""bench/explog.py: its stratified pools hold the angles they claim, one real build (the near-π
pool, Pinocchio's C++ included) agrees with screwgen's NumPy variant by variant, the comparison
would see a convention slip in Pinocchio's layout conversion, and the table judges the instruction
targets (bench/targets.py) from the counts it was given."""
from __future__ import annotations

import copy
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import c_kernels, explog  # noqa: E402
from bench.targets import INSTRUCTION_TARGETS  # noqa: E402


def expm(X):
    """The matrix exponential by its Taylor series (converged far below 1e-14 for |X| < 4)."""
    out, term = np.eye(len(X)), np.eye(len(X))
    for k in range(1, 60):
        term = term @ X / k
        out = out + term
    return out


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


@pytest.fixture(scope="module")
def lows():
    from screwgen.codegen.lowering import lower
    from screwgen.codegen.output.generate import chapter_kernels
    return [lower(k) for k in chapter_kernels() if k.name in explog.KERNELS]


@pytest.fixture(scope="module")
def near_pi(lows, tmp_path_factory):
    """The section's build on the near-π pool, measured as the section measures it."""
    from screwgen.codegen.backends import BACKENDS
    from screwgen.codegen.backends.casadi.translate import casadi_function
    from screwgen.codegen.output.generate import CHAPTER_TARGET, render
    c_files = render([low.kernel for low in lows], CHAPTER_TARGET, lows, backends=[b for b in BACKENDS if b.name == "c"])
    funcs = {low.kernel.name: casadi_function(low) for low in lows}
    [result] = explog.measure(lows, funcs, c_files, tmp_path_factory.mktemp("explog"), pool_names=("near π",))
    return result


@pytest.mark.parametrize("name, lo, hi", [("general", *explog.GENERAL), ("near π", *explog.NEAR_PI)])
def test_the_stratified_pools_hold_their_angles(lows, name, lo, hi):
    pool = explog.pools(lows, (name,))[name]
    [w] = pool["so3_exp"]
    [T] = pool["se3_exp"]
    [R] = pool["so3_log"]
    [H] = pool["se3_log"]
    th = np.linalg.norm(w[:, :, 0], axis=1)
    assert np.all((lo <= th) & (th < hi))
    if name == "near π":
        assert th[0] == pytest.approx(math.pi - 1e-6, abs=1e-15)  # the set verify() checks
    np.testing.assert_array_equal(T[:, :3], w)
    np.testing.assert_allclose(explog.angles(pool), th, atol=1e-6)  # arccos near π: to sqrt(eps)
    for j in range(c_kernels.POOL):
        np.testing.assert_allclose(R[j], expm(hat(w[j, :, 0])), atol=1e-13)
        np.testing.assert_array_equal(H[j, :3, :3], R[j])
        np.testing.assert_array_equal(H[j, 3], [0, 0, 0, 1])
    assert np.all(np.abs(H[:, :3, 3]) > 0) and np.std(H[:, :3, 3]) > 0.3  # translations drawn, not zero


def test_the_standard_pool_is_the_one_the_other_builds_use(lows):
    """Drawn from every chapter kernel in order, the four kernels' input sets are those of the
    callgrind section's build; drawn from the four alone they would differ."""
    from screwgen.codegen.output.generate import chapter_kernels

    class K:  # draw_pool reads only .kernel
        def __init__(self, k):
            self.kernel = k

    every = [K(k) for k in chapter_kernels()]
    std = explog.pools(every, ("standard",))["standard"]
    full = c_kernels.Build.draw_pool(every)
    for n in explog.KERNELS:
        np.testing.assert_array_equal(std[n][0], full[n][0])
    assert not np.array_equal(explog.pools(lows, ("standard",))["standard"]["se3_log"][0], full["se3_log"][0])


def test_every_variant_agrees_with_numpy_near_pi(near_pi):
    assert explog.mismatches(near_pi) == []
    for n in explog.KERNELS:
        e = near_pi["errors"][n]
        assert set(e) == {"sg_d", "cas_d", "sg_f", "cas_f", "pin_d", "pin_d all"}
        assert e["pin_d all"] <= 1e-12 and e["sg_d"] <= 1e-12  # on π − 1e-6 too
        assert 0 < e["sg_f"] <= 1e-4  # float is float: a zero would mean it was not compared


def test_the_check_would_see_a_layout_slip(near_pi):
    """Pinocchio's twist as (v, ω) or its R column-major, printed as is, would not agree."""
    build = near_pi["build"]
    got = c_kernels.dumped_outputs(c_kernels._run([str(build.exe), "dump"], build.dir))
    lows = {low.kernel.name: low for low in build.lows}
    ref = {n: c_kernels.numpy_reference(lows[n], build.pool[n]) for n in ("se3_log", "so3_exp")}
    T, R = got[("se3_log", "pin_d")], got[("so3_exp", "pin_d")]
    assert c_kernels._rel_err(T, ref["se3_log"]) <= 1e-12
    assert c_kernels._rel_err(np.roll(T, 3), ref["se3_log"]) > 0.1
    assert c_kernels._rel_err(R, ref["so3_exp"]) <= 1e-12
    # at θ = π − 1e-6 R is nearly symmetric (R − Rᵀ = 2 sin θ K): the transpose is off by about 1e-6,
    # still a million times the tolerance
    assert c_kernels._rel_err(R.reshape(3, 3).T.reshape(-1), ref["so3_exp"]) > 1e6 * explog.TOLERANCE["pin_d"]


def test_counts_are_real(near_pi):
    """Every variant was counted; libm is part of screwgen's count for the logs (atan) and none of it
    for the exps (sin and cos are the C runtime's own), and Pinocchio's log3 spends well over twice
    screwgen's libm instructions (three atan2, an acos and a sin against one atan2)."""
    ir, libm = near_pi["ir"], near_pi["libm"]
    for n in explog.KERNELS:
        assert set(ir[n]) == set(c_kernels.VARIANTS) | {"pin_d"}
        assert all(50 < x < 5000 for x in ir[n].values())
        assert (0 < libm[n]["sg_d"] < ir[n]["sg_d"]) if n.endswith("log") else libm[n]["sg_d"] == 0
        assert 0 < libm[n]["pin_d"] < ir[n]["pin_d"]
    assert libm["so3_log"]["pin_d"] > 2.5 * libm["so3_log"]["sg_d"]


def _row(text: str, kernel: str, pool: str) -> list[str]:
    line = next(ln for ln in text.splitlines() if ln.startswith(f"| {kernel} | {pool} |"))
    return [c.strip() for c in line.strip("|").split("|")]


def test_the_table_has_the_rows_and_judges_the_targets(lows, near_pi):
    text = explog.markdown(lows, [near_pi])
    head = explog.HEADER
    for n in explog.KERNELS:
        cells = _row(text, n, "near π")
        assert cells[head.index("Pinocchio double")] == f"{near_pi['ir'][n]['pin_d']:.0f}"
        assert cells[head.index("sg double")] == f"{near_pi['ir'][n]['sg_d']:.0f}"
        assert cells[head.index("target (sg double, standard)")] == ""  # judged on the standard pool only
    assert "**MISMATCH**" not in text and "every variant agrees" in text

    standard = copy.deepcopy({k: v for k, v in near_pi.items() if k != "build"})
    standard["pool"] = "standard"
    verdicts = {}
    for n, target in INSTRUCTION_TARGETS.items():
        for ir in (target, target + 1):
            standard["ir"][n]["sg_d"] = float(ir)
            cells = _row(explog.markdown(lows, [standard]), n, "standard")
            verdicts[(n, ir)] = cells[head.index("target (sg double, standard)")]
    assert verdicts == {("se3_log", 280): "≤ 280: PASS", ("se3_log", 281): "≤ 280: **FAIL**",
                        ("so3_exp", 180): "≤ 180: PASS", ("so3_exp", 181): "≤ 180: **FAIL**",
                        ("se3_exp", 225): "≤ 225: PASS", ("se3_exp", 226): "≤ 225: **FAIL**"}

    broken = copy.deepcopy(standard)
    broken["errors"]["se3_log"]["pin_d all"] = 1e-6
    assert "**MISMATCH**: se3_log pin_d all (standard)." in explog.markdown(lows, [broken])
