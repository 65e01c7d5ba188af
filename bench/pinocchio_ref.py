"""Single calls from Python, for reference only: Pinocchio's bindings vs screwgen's NumPy kernel
(and, for scale, the CasADi Function called with numbers and a plain NumPy expression).

These time Python call overhead far more than arithmetic and are NOT comparable to the C table.
Pinocchio's C++ is not benchmarked (no headers installed here). Pinocchio's ``action`` is the 6x6
adjoint for twists ordered (v, w); screwgen's se3_adjoint is for (w, v): same work, other layout.
"""
from __future__ import annotations

import statistics
import timeit

import numpy as np

from . import inputs

REPEAT = 7


def _ns(fn, repeat_s: float = 0.02) -> float:
    """Median over REPEAT repeats of about ``repeat_s`` seconds each, in ns per call."""
    t = timeit.Timer(fn)
    number = 1
    while (dt := t.timeit(number)) < repeat_s / 4:
        number *= 4
    number = max(1, int(number * repeat_s / dt))
    return statistics.median(t.repeat(repeat=REPEAT, number=number)) / number * 1e9


def measure() -> list[dict] | None:
    try:
        import pinocchio as pin
    except ImportError:
        return None
    import screwgen.casadi as sgc
    import screwgen.numpy as sg
    rng = np.random.default_rng(3)
    H1, H2 = inputs.rigid(rng, 2)
    p = rng.normal(size=3)
    M1, M2 = pin.SE3(H1[:3, :3], H1[:3, 3]), pin.SE3(H2[:3, :3], H2[:3, 3])
    assert np.allclose((M1 * M2).homogeneous, sg.se3_compose(H1, H2))
    assert np.allclose(M1.inverse().homogeneous, sg.se3_inverse(H1))
    assert np.allclose(M1.act(p), sg.se3_act(H1, p))
    cases = [
        ("se3_compose", "M1 * M2", lambda: M1 * M2, lambda: sg.se3_compose(H1, H2),
         lambda: sgc.se3_compose(H1, H2), lambda: H1 @ H2),
        ("se3_inverse", "M.inverse()", lambda: M1.inverse(), lambda: sg.se3_inverse(H1),
         lambda: sgc.se3_inverse(H1), lambda: np.linalg.inv(H1)),
        ("se3_act", "M.act(p)", lambda: M1.act(p), lambda: sg.se3_act(H1, p),
         lambda: sgc.se3_act(H1, p), lambda: H1[:3, :3] @ p + H1[:3, 3]),
        ("se3_adjoint", "M.action", lambda: M1.action, lambda: sg.se3_adjoint(H1),
         lambda: sgc.se3_adjoint(H1), None),
    ]
    rows = []
    for kernel, pin_label, f_pin, f_sg, f_cas, f_np in cases:
        rows.append({"kernel": kernel, "pin_call": pin_label, "pin": _ns(f_pin), "sg": _ns(f_sg),
                     "casadi": _ns(f_cas), "numpy": None if f_np is None else _ns(f_np)})
    return rows


def section(ctx) -> str:
    rows = measure()
    if rows is None:
        return "Pinocchio is not installed: skipped."
    return ("Python-level single calls, for reference only: these measure binding and call overhead, not "
            "arithmetic, and are not comparable to the C table. Pinocchio's C++ is not benchmarked (no "
            f"headers here). Median of {REPEAT} `timeit` repeats of ≈20 ms.\n\n" + markdown(rows))


def markdown(rows: list[dict]) -> str:
    from .report import table
    out = [[r["kernel"], f"`{r['pin_call']}`", r["pin"], r["sg"], r["casadi"],
            "" if r["numpy"] is None else r["numpy"]] for r in rows]
    return table(["kernel", "Pinocchio call", "Pinocchio ns", "sg (NumPy, one pose) ns",
                  "screwgen.casadi Function ns", "plain NumPy ns"], out)
