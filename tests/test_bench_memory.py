"""bench/memory.py measures the call, not the process: the resident set's high-water mark is
reset before the call, so neither what this process held before nor what the parent of a case's
fresh process held (Linux hands ``ru_maxrss`` from parent to child) shows in the figures."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import memory  # noqa: E402

MiB = 2**20


def hold_and_free(nbytes: int) -> None:
    """Raise this process's peak resident set by about nbytes (touched, then returned)."""
    a = np.ones(nbytes // 8)
    assert a[-1] == 1.0
    del a


def test_peak_rss_growth_is_the_calls_peak_over_the_resident_set_before_it():
    hold_and_free(256 * MiB)  # a higher peak before the call must not count
    out, grown = memory.peak_rss_growth(lambda: np.ones(8 * MiB))  # 64 MiB, kept
    # within a MiB below (pages the interpreter returns meanwhile) and a few above (its own)
    assert out.nbytes == 64 * MiB and 63 * MiB <= grown <= 68 * MiB, grown / MiB
    # A temporary freed before the call returns still counts: it is a peak, not the end state.
    total, grown = memory.peak_rss_growth(lambda: float(np.ones(4 * MiB).sum()))  # 32 MiB, freed
    assert total == 4 * MiB and 31 * MiB <= grown <= 36 * MiB, grown / MiB


def test_each_case_holds_its_result_and_little_beyond_it_whatever_the_parent_held():
    """Under ru_maxrss both cases read 0 growth once this process had peaked above them."""
    hold_and_free(512 * MiB)
    result = 1000 * 1000 * 16 * 8  # (1000, 1000, 4, 4) doubles
    for path in memory.PATHS:
        m = memory.measure(path)
        assert m["in"] == 2 * 1000 * 16 * 8 and m["out"] == result, m
        # beyond the result: the kernel's working memory, a few 2048-row blocks, never the batch shape
        assert result <= m["rss"] <= result + 8 * MiB, (path, m)
        assert result <= m["traced"] <= result + 8 * MiB, (path, m)
