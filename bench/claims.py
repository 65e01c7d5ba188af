"""The proofs' time: `make check`'s run on one core and on all of them, and each claim's CPU time
beside its budget (the claims over it named). Budgets are this benchmark's business: no verdict,
build or test depends on them.

Each run is `make check`'s, `screwgen.codegen.report.claims_report.build` (every claim proven, the report
rendered and written, here into a temporary folder), in a fresh process
(``python -m bench.claims --run JOBS``) that prints its claims' times as JSON:

- one core: the process pinned to one CPU (``sched_setaffinity``, as ``taskset -c 0``), one process
  proving the claims one after another;
- all cores: one process per core the benchmark may use, the claims shared out among them.

Wall time is measured around the whole process (start-up and imports included), CPU time is the
process's and its workers' (``RUSAGE_CHILDREN``). The per-claim figures are the one-core run's:
CPU time, which is what a budget holds.

    python -m bench.claims          # the markdown section alone
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(jobs: int) -> dict:
    """`make check`'s build in this process with ``jobs`` processes (the child's side of :func:`measure`)."""
    from screwgen.codegen.report import claims_report
    with tempfile.TemporaryDirectory(prefix="screwgen-bench-claims-") as out:
        results, problems = claims_report.build(Path(out), jobs=jobs, quiet=True, stream=sys.stderr)
    return {"problems": problems,
            "claims": [{"id": r.claim.id, "status": r.status, "budget": r.claim.budget, "cpu": r.cpu,
                        "wall": r.seconds} for r in results]}


def measure(jobs: int, cpus: set[int] | None = None) -> dict:
    """:func:`run` in a fresh interpreter (on ``cpus`` only, if given), with its wall and CPU time."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "bench.claims", "--run", str(jobs)], cwd=ROOT, capture_output=True,
                       text=True, timeout=3600, check=True,
                       preexec_fn=(lambda: os.sched_setaffinity(0, cpus)) if cpus else None)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = json.loads(r.stdout)
    out.update(jobs=jobs, wall=wall,
               cpu=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
    return out


def main() -> str:
    from screwgen.derivations import claims as registry
    cores = registry.cores()
    pin = hasattr(os, "sched_getaffinity")  # Linux: one CPU of those this process may use
    one = measure(1, {min(os.sched_getaffinity(0))} if pin else None)
    every = measure(cores)
    lines = [
        "`make check`'s proof run (`screwgen.codegen.report.claims_report.build`: every claim proven, the report written into a "
        "temporary folder), each in a fresh process (`python -m bench.claims`); wall time around the whole process, "
        "imports included; CPU time the process's and its workers'. One core: pinned to one CPU, as `taskset -c 0`.",
        "",
        "| run | processes | wall (s) | CPU (s) | CPU / wall | sum of the claims' CPU (s) |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for name, m in (("one core" if pin else "one process", one), (f"all {cores} cores", every)):
        lines.append(f"| {name} | {m['jobs']} | {m['wall']:.1f} | {m['cpu']:.1f} | {m['cpu'] / m['wall']:.2f} | "
                     f"{sum(c['cpu'] for c in m['claims']):.1f} |")
    lines.append("")
    lines.append(f"All cores against one: {one['wall'] / every['wall']:.2f}× shorter wall time.")
    same = [(c["id"], c["status"]) for c in one["claims"]] == [(c["id"], c["status"]) for c in every["claims"]]
    problems = one["problems"] + every["problems"]
    lines.append("Both runs reached the same verdicts." if same and not problems else
                 f"**The runs differ or failed:** {problems or 'verdicts differ'}.")
    total = sum(c["cpu"] for c in one["claims"])
    over = sorted((c for c in one["claims"] if c["cpu"] > c["budget"]), key=lambda c: -c["cpu"] / c["budget"])
    lines += ["", f"Per claim (the one-core run), the dearest first: {len(one['claims'])} claims, {total:.1f} s of CPU "
              f"time against the total budget of {registry.TOTAL_LIMIT:g} s"
              + (" (**over it**)" if total > registry.TOTAL_LIMIT else "") + ". "
              + (f"**Over their budgets ({len(over)}):** " + ", ".join(
                  f"`{c['id']}` ({c['cpu']:.2f} s of {c['budget']:g} s)" for c in over) + "." if over
                 else "No claim is over its budget."), "",
              "| claim | budget (s) | CPU (s) | CPU / budget | wall (s) |", "| --- | ---: | ---: | ---: | ---: |"]
    for c in sorted(one["claims"], key=lambda c: (-c["cpu"], c["id"])):
        flag = " **over**" if c["cpu"] > c["budget"] else ""
        lines.append(f"| `{c['id']}` | {c['budget']:g} | {c['cpu']:.2f} | {c['cpu'] / c['budget']:.2f}{flag} | "
                     f"{c['wall']:.2f} |")
    return "\n".join(lines) + "\n"


def section(ctx=None) -> str:
    return main()


if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python -m bench.claims", description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=int, metavar="JOBS", help="run the proofs in this process and print their JSON")
    args = ap.parse_args()
    print(json.dumps(run(args.run)) if args.run else main())
