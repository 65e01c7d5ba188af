"""Peak memory of broadcasting in screwgen.numpy: ``se3_compose`` of (1000, 1, 4, 4) with
(1, 1000, 4, 4) poses (0.25 MiB in, a 122 MiB (1000, 1000, 4, 4) result), on both paths.

Each case runs in a fresh process (``python -m bench.memory --case compiled``) that imports only
NumPy and screwgen.numpy, and reports two figures, each beside the size of the result itself (what
is beyond it is the kernel's own working memory):

- peak RSS growth: how far the process's resident-set high-water mark (Linux's ``VmHWM``, reset
  to the current resident set just before the call through ``/proc/self/clear_refs``) rose over
  the resident set before the call. Not ``ru_maxrss``: Linux carries it from the parent into the
  child across fork and exec (Python spawns with vfork, so the child starts at the parent's
  peak), and under ``python -m bench``, whose process has held far more than 122 MiB by then,
  every case read 0, a baseline child alike.
- tracemalloc peak: what NumPy reported to ``tracemalloc`` during a second call, traced (tracing
  is kept off the call whose RSS is measured: its own tables are resident memory too).

    python -m bench.memory          # the markdown section alone
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PATHS = ("compiled", "pure")


def _status() -> dict[str, int]:
    """This process's resident set (VmRSS) and its high-water mark (VmHWM), in bytes (Linux)."""
    with open("/proc/self/status") as f:
        fields = (line.split(":", 1) for line in f)
        return {k: int(v.split()[0]) * 1024 for k, v in fields if k in ("VmRSS", "VmHWM")}


def peak_rss_growth(f):
    """``f()`` and how far the resident set rose above where it was before, at its highest during
    the call, in bytes. Whatever this process held earlier does not count: the high-water mark is
    reset first (``5`` to clear_refs, Linux 4.0 on)."""
    with open("/proc/self/clear_refs", "w") as c:
        c.write("5")
    before = _status()["VmRSS"]
    out = f()
    return out, _status()["VmHWM"] - before


def case(path: str) -> dict:
    """One case, in this process (the child's side of :func:`measure`): sizes in bytes."""
    import numpy as np

    import screwgen.numpy as sg
    A = np.tile(np.eye(4), (1000, 1, 1, 1))
    A[:, 0, 0, 3] = np.arange(1000.0)
    B = np.tile(np.eye(4), (1, 1000, 1, 1))
    B[0, :, 1, 3] = np.arange(1000.0)
    with sg.use_compiled_loops(path == "compiled"):
        sg.se3_compose(A[:2], B[:, :2])  # warm up: lazy imports, first-call allocations
        out, rss = peak_rss_growth(lambda: sg.se3_compose(A, B))
        assert out[7, 9, 0, 3] == 7.0 and out[7, 9, 1, 3] == 9.0
        result = out.nbytes
        del out
        tracemalloc.start()
        out = sg.se3_compose(A, B)
        _, traced = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert out[7, 9, 0, 3] == 7.0 and out[7, 9, 1, 3] == 9.0
    return {"in": A.nbytes + B.nbytes, "out": result, "rss": rss, "traced": traced}


def measure(path: str) -> dict:
    """:func:`case` in a fresh interpreter."""
    r = subprocess.run([sys.executable, "-m", "bench.memory", "--case", path], cwd=ROOT,
                       capture_output=True, text=True, timeout=600, check=True)
    return json.loads(r.stdout)


def main() -> str:
    rows = ["| path | input | result | peak RSS growth | beyond the result | tracemalloc peak | beyond the result |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    mb = 1 / 2**20
    for path in PATHS:
        m = measure(path)
        rows.append(f"| {path} | {m['in'] * mb:.2f} MiB | {m['out'] * mb:.1f} MiB | {m['rss'] * mb:.1f} MiB | "
                    f"{(m['rss'] - m['out']) * mb:+.1f} MiB | {m['traced'] * mb:.1f} MiB | "
                    f"{(m['traced'] - m['out']) * mb:+.1f} MiB |")
    return ("`se3_compose` of (1000, 1, 4, 4) with (1, 1000, 4, 4) poses, each in a fresh process "
            "(`python -m bench.memory`). Peak RSS growth: the resident set's high-water mark over the call "
            "(`VmHWM`, reset just before it) minus the resident set before it. Broadcast operands are "
            "strided views or gathered 2048 rows at a time, never copied to the batch shape.\n\n"
            + "\n".join(rows) + "\n")


def section(ctx=None) -> str:
    return main()


if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python -m bench.memory", description=__doc__.splitlines()[0])
    ap.add_argument("--case", choices=PATHS, help="run one case in this process and print its JSON")
    args = ap.parse_args()
    print(json.dumps(case(args.case)) if args.case else main())
