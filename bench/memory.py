"""Peak memory of broadcasting in screwgen.numpy: ``se3_compose`` of (1000, 1, 4, 4) with
(1, 1000, 4, 4) poses (1.3 MB in, a 128 MB (1000, 1000, 4, 4) result), on both paths.

Each case runs in a fresh process, which reports the growth of its peak resident set
(``ru_maxrss``) over the call and the peak that NumPy reported to ``tracemalloc``, both beside the
size of the result itself: what is beyond it is the kernel's own working memory.

    python -m bench.memory          # the markdown section alone
"""
from __future__ import annotations

import json
import subprocess
import sys

_CASE = r"""
import json, resource, sys, tracemalloc
import numpy as np
import screwgen.numpy as sg
A = np.tile(np.eye(4), (1000, 1, 1, 1)); A[:, 0, 0, 3] = np.arange(1000.0)
B = np.tile(np.eye(4), (1, 1000, 1, 1)); B[0, :, 1, 3] = np.arange(1000.0)
with sg.use_compiled_loops(sys.argv[1] == "compiled"):
    sg.se3_compose(A[:2], B[:, :2])  # warm up: imports, first-call allocations
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    tracemalloc.start()
    out = sg.se3_compose(A, B)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
assert out[7, 9, 0, 3] == 7.0 and out[7, 9, 1, 3] == 9.0
print(json.dumps({"in": A.nbytes + B.nbytes, "out": out.nbytes, "rss": (after - before) * 1024,
                  "traced": peak}))
"""


def measure(path: str) -> dict:
    r = subprocess.run([sys.executable, "-c", _CASE, path], capture_output=True, text=True, timeout=600, check=True)
    return json.loads(r.stdout)


def main() -> str:
    rows = ["| path | input | result | peak RSS growth | beyond the result | tracemalloc peak | beyond the result |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    mb = 1 / 2**20
    for path in ("compiled", "pure"):
        m = measure(path)
        rows.append(f"| {path} | {m['in'] * mb:.1f} MiB | {m['out'] * mb:.1f} MiB | {m['rss'] * mb:.1f} MiB | "
                    f"{(m['rss'] - m['out']) * mb:+.1f} MiB | {m['traced'] * mb:.1f} MiB | "
                    f"{(m['traced'] - m['out']) * mb:+.1f} MiB |")
    return ("`se3_compose` of (1000, 1, 4, 4) with (1, 1000, 4, 4) poses, each in a fresh process "
            "(`python -m bench.memory`). Broadcast operands are strided views or gathered 2048 rows at a "
            "time, never copied to the batch shape.\n\n" + "\n".join(rows) + "\n")


def section(ctx=None) -> str:
    return main()


if __name__ == "__main__":
    print(main())
