"""Hardening, counted: the checks of the hardening tests run again here, case by case, and the
failures they find tallied (NaN propagation, the NumPy dtype rule, refused names, concurrent and
killed runs into one folder, exact derivatives near θ = 0), with the worst relative error of
CasADi's first and second derivatives of each exp/log/Jacobian kernel against the tests'
high-precision reference.

The checks are the tests' own (imported from tests/, not copied); a failing case is counted, not
raised, so the table shows how many of how many.
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from .context import ROOT

if str(ROOT / "tests") not in sys.path:  # the tests import their helpers as top-level modules
    sys.path.insert(0, str(ROOT / "tests"))

#: concurrent runs: how many times the test's two concurrent writers run (each 16 writes)
CONCURRENT_RUNS = 10


def _fails(fn, *args) -> bool:
    """True when the check ``fn(*args)`` fails: an AssertionError, pytest's ``Failed`` (a
    ``pytest.raises`` that saw nothing raised; a BaseException) or any error it did not expect."""
    import pytest
    try:
        fn(*args)
    except (Exception, pytest.fail.Exception):  # noqa: BLE001 - a failing check is a count here
        return True
    return False


# --- NaN injections -------------------------------------------------------------------------------

def nan_counts(kernels, ways=None) -> tuple[int, int]:
    """(cases, failures): one case per kernel × input entry × sample × way a backend runs
    (``harness.WAYS`` unless given); a failure is a case whose NaN is lost in an output entry that
    depends on it."""
    import harness
    import test_nan
    tried = failed = 0
    for k in kernels:
        for way in harness.WAYS if ways is None else ways:
            lost = test_nan.lost_nan(k, way)
            tried += lost.shape[0] * lost.shape[1]
            failed += int(lost.any(axis=2).sum())
    return tried, failed


# --- dtypes -----------------------------------------------------------------------------------------

def dtype_counts(kernels, fn_of=None) -> tuple[int, int]:
    """(cases, failures): kernel × dtype × batch shape (5,) and () × NumPy path (compiled, pure)."""
    import screwgen.numpy as sg
    import test_numpy_dtypes as td
    from screwgen.codegen.support.samples import samples
    fn_of = fn_of or (lambda k: getattr(sg, k.name))
    tried = failed = 0
    for path in ("compiled", "pure"):
        with sg.use_compiled_loops(path == "compiled"):
            if path == "compiled" and not sg.compiled_loops():
                raise RuntimeError("screwgen.numpy's compiled loops are not built: run `make`")
            for k in kernels:
                rng = np.random.default_rng(sum(map(ord, k.name)))
                shapes = [np.shape(x) for x in samples(k, "random", n=1)[0]]
                for dtype in td.DRAWS:
                    for batch in ((5,), ()):
                        tried += 1
                        failed += _fails(td.check_dtype, fn_of(k), dtype, batch, shapes, rng, k.name)
    return tried, failed


# --- names ------------------------------------------------------------------------------------------

def _params(test) -> list[tuple]:
    """The argument tuples a parametrized test runs with (its own ``parametrize`` list)."""
    (mark,) = [m for m in test.pytestmark if m.name == "parametrize"]
    return [v if isinstance(v, tuple) else (v,) for v in mark.args[1]]


def name_counts() -> tuple[int, int]:
    """(cases, failures): every reserved or malformed name the name tests try (kernel, output and
    argument names, targets), each a case that fails when the name is not refused as it should be."""
    import pytest
    import test_names as tn
    tests = [tn.test_kernel_rejects_bad_kernel_names, tn.test_kernel_rejects_bad_output_names,
             tn.test_a_kernel_named_like_what_a_python_module_uses_is_refused,
             tn.test_a_target_named_like_screwgens_own_header_is_refused,
             tn.test_a_target_named_like_a_system_header_is_refused]
    tried = failed = 0
    for test in tests:
        for args in _params(test):
            tried += 1
            failed += _fails(test, *args)
    macro_test = tn.test_an_argument_named_like_a_c_or_python_h_macro_is_refused_without_asking_a_compiler
    for args in _params(macro_test):
        tried += 1
        with pytest.MonkeyPatch.context() as mp:
            failed += _fails(macro_test, *args, mp)
    for test in (tn.test_kernel_rejects_bad_argument_names, tn.test_argument_names_cannot_alias_each_others_entries,
                 tn.test_two_kernels_giving_one_c_function_are_refused, tn.test_an_output_name_ending_in_a_newline_is_refused,
                 tn.test_a_prefix_and_kernel_giving_a_reserved_c_name_are_refused,
                 tn.test_an_argument_named_like_a_macro_of_this_toolchain_is_refused_when_rendering):
        tried += 1
        failed += _fails(test)
    return tried, failed


# --- concurrent and killed runs ------------------------------------------------------------------

def concurrent_counts(runs: int = CONCURRENT_RUNS) -> tuple[int, int]:
    """(cases, failures): runs of the test's two concurrent writers (16 writes each) into one folder,
    the tree looked at under the lock in between; a failure is a run that saw a mixed tree, a
    writer that failed or a final tree that is not one whole output."""
    import test_output_folder as to
    failed = 0
    for _ in range(runs):
        with tempfile.TemporaryDirectory(prefix="screwgen-hardening-") as tmp:
            failed += _fails(to.test_concurrent_runs_take_turns_and_never_leave_a_mixed_tree, Path(tmp))
    return runs, failed


def killed_counts() -> tuple[int, int]:
    """(cases, failures): a run killed (SIGKILL, SIGTERM) while renaming, writing temporaries or
    building, then the next run: it must remove exactly what the killed one left; and a lock left
    by a killed holder must not block."""
    import test_output_folder as to
    cases = [(to.test_the_next_run_removes_what_a_killed_run_left_and_only_that, *args)
             for args in _params(to.test_the_next_run_removes_what_a_killed_run_left_and_only_that)]
    cases += [(to.test_a_lock_left_by_a_killed_holder_does_not_block,),
              (to.test_a_build_after_a_killed_build_removes_its_build_folder,)]
    failed = 0
    for test, *args in cases:
        with tempfile.TemporaryDirectory(prefix="screwgen-hardening-") as tmp:
            failed += _fails(test, Path(tmp), *args)
    return len(cases), failed


# --- derivatives ----------------------------------------------------------------------------------

def _relative(got, ref) -> float:
    """max |got − ref| over the largest |ref| (the tests' measure); inf when not finite."""
    if not np.all(np.isfinite(got)):
        return float("inf")
    return float(np.max(np.abs(got - ref))) / max(float(np.max(np.abs(ref))), 1e-300)


def derivative_errors(names=None, derivatives=None) -> dict[str, tuple[float, float, int, int]]:
    """name -> (worst relative error of the first derivatives, of the second, cases, failures) over
    the tests' θ points; a case is one θ and one order, failing above the tests' tolerance."""
    import test_derivatives as td
    derivatives = derivatives or td.casadi_derivatives
    out = {}
    for name in names or sorted(td.KERNEL_FUNCTIONS):
        worst, tried, failed = [0.0, 0.0], 0, 0
        for th in td.THETAS:
            x = td.point(name, th)
            _, J, H = derivatives(name, x)
            _, rJ, rH = td.reference(name, x)
            for order, (got, ref) in enumerate(((J, rJ), (H, rH))):
                err = _relative(got, ref)
                worst[order] = max(worst[order], err)
                tried += 1
                failed += not err <= td.RTOL
        out[name] = (worst[0], worst[1], tried, failed)
    return out


# --- the section ------------------------------------------------------------------------------------

def section(ctx) -> str:
    import harness
    import test_derivatives as tdv
    import test_nan
    kernels = harness.KERNELS
    nan = nan_counts(kernels)
    derivs = derivative_errors()
    d_tried = sum(v[2] for v in derivs.values())
    d_failed = sum(v[3] for v in derivs.values())
    rows = [
        (f"NaN injections ({len(kernels)} kernels × every input entry × {len(test_nan.SETS)} samples × "
         f"{len(harness.WAYS)} ways of running the backends: {', '.join(w.label for w in harness.WAYS)})", *nan),
        (f"dtypes ({len(kernels)} kernels × 7 dtypes × 2 batch shapes × 2 NumPy paths)", *dtype_counts(kernels)),
        ("names (reserved and malformed kernel, output, argument and target names)", *name_counts()),
        (f"concurrent runs ({CONCURRENT_RUNS} × 2 concurrent writers of 16 writes; a mixed tree fails)",
         *concurrent_counts()),
        ("killed runs (SIGKILL/SIGTERM mid-rename, mid-write, mid-build; a killed lock holder)", *killed_counts()),
        (f"derivative points ({len(derivs)} kernels × {len(tdv.THETAS)} θ × first/second)", d_tried, d_failed),
    ]
    lines = ["The hardening tests' checks (tests/test_nan.py, test_numpy_dtypes.py, test_names.py, "
             "test_output_folder.py, test_derivatives.py), run case by case and counted.", "",
             "| area | cases tried | failures |", "|---|---:|---:|"]
    lines += [f"| {area} | {tried} | {failed} |" for area, tried, failed in rows]
    lines += ["", "Worst relative error (max |error| over the largest |entry|) of CasADi's derivatives against the "
              f"40-digit reference, over θ ∈ {{{', '.join(f'{t:g}' for t in tdv.THETAS)}}} (tolerance "
              f"{tdv.RTOL:g}):", "",
              "| kernel | first derivatives | second derivatives |", "|---|---:|---:|"]
    lines += [f"| `{name}` | {d1:.1e} | {d2:.1e} |" for name, (d1, d2, _, _) in derivs.items()]
    return "\n".join(lines) + "\n"
