"""bench/hardening.py counts failures, not just cases: each counter given a deliberately broken
backend, kernel or derivative sees its failures, and the real ones none."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import hardening  # noqa: E402
from harness import BY_NAME, WAYS, Way, call_numpy  # noqa: E402
import test_names  # noqa: E402


def test_a_backend_that_drops_nans_is_counted():
    """A backend that turns NaN into 0 (as an ``fmax(x, c)`` guard would) fails every NaN case of a
    kernel whose outputs all depend on its inputs; the NumPy backend fails none."""
    k = BY_NAME["so3_hat"]

    numpy_backend = Way("NumPy", False, call_numpy)
    dropping = Way("dropping", False, lambda k, *batch: np.nan_to_num(call_numpy(k, *batch), nan=0.0))

    tried, failed = hardening.nan_counts([k], [numpy_backend] * 2)
    assert tried == 3 * 5 * 2 and failed == 0  # 3 entries × 5 samples × 2 ways
    assert hardening.nan_counts([k], [dropping, numpy_backend]) == (tried, tried // 2)
    assert hardening.nan_counts([k])[0] == 3 * 5 * len(WAYS)  # every way of every backend by default


def test_a_kernel_computing_in_its_arguments_dtype_is_counted():
    """so3_hat in the arguments' own dtype keeps uint8, int16, … : every dtype but longdouble (a
    wider float, not float64 either) fails, so all 7 × 2 shapes × 2 paths."""
    import screwgen.numpy as sg
    k = BY_NAME["so3_hat"]

    def own_dtype(p):
        return sg.so3_hat(p).astype(np.asarray(p).dtype)

    assert hardening.dtype_counts([k]) == (28, 0)
    assert hardening.dtype_counts([k], lambda k: own_dtype) == (28, 28)


def test_a_derivative_off_by_more_than_the_tolerance_is_counted_with_its_error():
    import test_derivatives as td

    def off(name, x):
        v, J, H = td.casadi_derivatives(name, x)
        return v, J * (1 + 1e-6), H

    (d1, d2, tried, failed), = hardening.derivative_errors(["so3_exp"], off).values()
    assert tried == 2 * len(td.THETAS) and failed == len(td.THETAS)
    assert 0.9e-6 < d1 < 1.1e-6 and d2 < td.RTOL


def test_the_name_cases_are_the_name_tests_lists():
    cases = hardening._params(test_names.test_kernel_rejects_bad_kernel_names)
    assert ("int",) in cases and len(cases) == 14
    assert hardening._fails(test_names.test_kernel_rejects_bad_kernel_names, "fine_name")
    assert not hardening._fails(test_names.test_kernel_rejects_bad_kernel_names, "int")
