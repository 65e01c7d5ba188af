"""screwgen.casadi as generated Python: the same expression graphs as the in-process translation,
per-kernel documentation, built on first use, usable as casadi.Functions."""
from __future__ import annotations

import pydoc
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest

import screwgen.casadi as sgc
from harness import GENERATED, KERNEL_IDS, KERNELS
from screwgen.codegen.backends.casadi.translate import casadi_function
from screwgen.codegen.lowering import lower
from screwgen.codegen.support.samples import samples

by_kernel = pytest.mark.parametrize("k", KERNELS, ids=KERNEL_IDS)


@by_kernel
def test_the_generated_function_is_the_translated_graph(k):
    """Equal serialisations: the same instructions on the same constants, so the same numbers and
    the same CasADi derivatives as a Function built in process from the lowering."""
    f = getattr(sgc, k.name)
    assert isinstance(f, ca.Function)
    assert f.serialize() == casadi_function(lower(k)).serialize()


@by_kernel
def test_help_shows_the_kernels_own_documentation(k):
    text = pydoc.render_doc(getattr(sgc, k.name), renderer=pydoc.plaintext)
    assert k.summary.split()[0] in text and f"Operations after CSE: {lower(k).op_count}." in text
    assert len(text.splitlines()) < 40, "CasADi's generic class documentation, not the kernel's"


def test_kernels_are_built_on_first_use_and_reachable_in_every_way():
    code = ("import screwgen.casadi as m; assert 'se3_act' not in vars(m); "
            "from screwgen.casadi import se3_act; assert vars(m)['se3_act'] is se3_act is m.se3_act; "
            "assert 'so3_exp' in dir(m) and 'so3_exp' not in vars(m); print('ok')")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr
    fresh = sgc.load("se3_act")
    assert fresh is not sgc.se3_act and fresh.serialize() == sgc.se3_act.serialize()
    with pytest.raises(ValueError, match="no kernel named 'nope'"):
        sgc.load("nope")
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        sgc.nope  # noqa: B018


def test_derivatives_go_through_the_generated_function():
    k = next(k for k in KERNELS if k.name == "se3_exp")
    T = ca.MX.sym("T", 6)
    H = sgc.se3_exp(T)
    J = ca.Function("J", [T], [ca.jacobian(ca.vec(H), T)])
    (x,) = samples(k, "random", n=1, seed=9)[0]
    eps = 1e-6
    fd = np.column_stack([(np.asarray(sgc.se3_exp(x + eps * e)).reshape(-1, order="F")
                           - np.asarray(sgc.se3_exp(x - eps * e)).reshape(-1, order="F")) / (2 * eps)
                          for e in np.eye(6)])
    assert np.allclose(np.asarray(J(x)), fd, atol=1e-8)


def test_the_module_is_readable_source_with_no_serialised_files():
    src = (GENERATED / "casadi" / "__init__.py").read_text()
    assert "def _build_se3_act():" in src and "Function.load" not in src
    assert not list((GENERATED / "casadi").glob("*.casadi"))
