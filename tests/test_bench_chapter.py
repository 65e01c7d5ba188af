"""bench/chapter_peers.py: the eight-kernel table names the best peer of each kernel, judges
screwgen against it with the 5 % slack and against the instruction targets, reports a mismatch,
and says how to get SymForce and wrenfold when they are missing (from the counts it is given)."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import chapter_peers as cp  # noqa: E402
from bench.targets import INSTRUCTION_TARGETS  # noqa: E402


def _result(**sg):
    ir = {n: {"sg": sg.get(n, 100.0), "cas_d": 120.0, "pin_d": None, "sf": None, "wf": None} for n in cp.KERNELS}
    ir["se3_act"].update(sf=27.0, wf=20.0)
    ir["so3_log"]["pin_d"] = 1000.0
    return {"ir": ir, "errors": {n: {"sg": 0.0, "cas_d": 1e-16} for n in cp.KERNELS}, "peers_missing": None,
            "ops": {n: 10 for n in cp.KERNELS}}


def _row(text: str, kernel: str) -> list[str]:
    line = next(ln for ln in text.splitlines() if ln.startswith(f"| {kernel} |"))
    return [c.strip() for c in line.strip("|").split("|")]


def test_the_best_peer_and_the_slack():
    at, over = 20.0 * cp.SLACK, 20.0 * cp.SLACK + 0.5
    for sg, want in ((at, "PASS (1.05)"), (over, "**FAIL** (1.07)")):
        cells = _row(cp.markdown(_result(se3_act=sg)), "se3_act")
        assert cells[-3:-1] == ["wrenfold", want]
    cells = _row(cp.markdown(_result()), "so3_log")
    assert cells[-3:-1] == ["CasADi", "PASS (0.83)"]


def test_the_targets_and_a_mismatch():
    for n, target in INSTRUCTION_TARGETS.items():
        assert _row(cp.markdown(_result(**{n: float(target)})), n)[-1] == f"≤ {target}: PASS"
        assert _row(cp.markdown(_result(**{n: target + 1.0})), n)[-1] == f"≤ {target}: **FAIL**"
    res = _result()
    res["errors"]["se3_log"]["pin_d"] = 1e-6
    assert "**MISMATCH**: se3_log pin_d." in cp.markdown(res)


def test_missing_peers_say_how_to_install_them():
    res = _result()
    res["peers_missing"] = "no interpreter"
    text = cp.markdown(res)
    assert "SymForce and wrenfold were not measured here: no interpreter" in text
    assert "pip install symforce==" in text
