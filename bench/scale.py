"""Generation time against the chain's depth: ``screwgen robot ROBOT.urdf --frame TIP --no-build``
on serial chains of 6, 12, 24, 48 and 96 generic revolute joints, and on a tree of 50 branches of
depth 3, each in a fresh interpreter.

The robots are what a CAD export gives (the SO-ARM101's URDF is one): every joint's axis a random
unit vector, its origin a random translation and random rpy angles, nothing a multiple of π/2, so
no product folds to a constant and every link costs a full pose composition. Seeded: the same
URDF text every run (:func:`chain_urdf`, :func:`tree_urdf`).

Reported per robot: CPU time of the command (user + system of the child process), its peak resident
memory, the generated operation count per joint (the header's counts, summed over the kernels), and
the CPU time gcc -O2 takes to compile the generated double and float C. CPU times, not wall
times: a busier machine gives the same verdicts.

    python -m bench.scale                 # the markdown section
    python -m bench.scale --urdf 24 OUT   # write the 24-joint chain's URDF to OUT (tree: --urdf tree)
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .targets import SCALE_CPU_TARGETS, SCALE_GROWTH_TARGET

ROOT = Path(__file__).resolve().parents[1]
#: joints of the serial chains measured
DEPTHS = (6, 12, 24, 48, 96)
#: the tree: branches from the root, joints per branch
TREE = (50, 3)
SEED = 20240516


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _joint(rng: np.random.Generator, name: str, parent: str, child: str) -> str:
    xyz = rng.uniform(-0.2, 0.2, size=3)
    rpy = rng.uniform(-math.pi, math.pi, size=3)
    axis = _unit(rng)
    f = " ".join
    return (f'  <joint name="{name}" type="revolute">\n'
            f'    <parent link="{parent}"/><child link="{child}"/>\n'
            f'    <origin xyz="{f(repr(float(x)) for x in xyz)}" rpy="{f(repr(float(a)) for a in rpy)}"/>\n'
            f'    <axis xyz="{f(repr(float(a)) for a in axis)}"/>\n'
            f'    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>\n'
            "  </joint>\n")


def chain_urdf(n: int, seed: int = SEED) -> str:
    """A serial chain of ``n`` generic revolute joints, links ``base``, ``l1`` … ``l{n}``."""
    rng = np.random.default_rng([seed, n])
    parts = [f'<?xml version="1.0"?>\n<robot name="chain{n}">\n  <link name="base"/>\n']
    for i in range(1, n + 1):
        parts.append(f'  <link name="l{i}"/>\n')
        parts.append(_joint(rng, f"j{i}", "base" if i == 1 else f"l{i - 1}", f"l{i}"))
    parts.append("</robot>\n")
    return "".join(parts)


def tree_urdf(branches: int = TREE[0], depth: int = TREE[1], seed: int = SEED) -> str:
    """``branches`` chains of ``depth`` generic revolute joints from one root; tips ``b{i}_{depth}``."""
    rng = np.random.default_rng([seed, branches, depth])
    parts = [f'<?xml version="1.0"?>\n<robot name="tree{branches}x{depth}">\n  <link name="base"/>\n']
    for b in range(1, branches + 1):
        for i in range(1, depth + 1):
            parts.append(f'  <link name="b{b}_{i}"/>\n')
            parts.append(_joint(rng, f"j{b}_{i}", "base" if i == 1 else f"b{b}_{i - 1}", f"b{b}_{i}"))
    parts.append("</robot>\n")
    return "".join(parts)


def tree_frames(branches: int = TREE[0], depth: int = TREE[1]) -> list[str]:
    """The tree's requested frames: every branch's tip."""
    return [f"b{b}_{depth}" for b in range(1, branches + 1)]


def _ops(header: str) -> int:
    """Operations per call summed over the kernels, from the generated header's comments."""
    return sum(int(m) for m in re.findall(r"Operations after CSE: (\d+)\.", header))


def run(urdf: str, frames: list[str], workdir: Path, label: str) -> dict:
    """``screwgen robot`` on ``urdf`` in a fresh interpreter: CPU seconds (user + system), peak RSS
    (MiB), operations, and gcc's compile time of the generated C."""
    src = workdir / f"{label}.urdf"
    src.write_text(urdf)
    out = workdir / label
    cmd = [sys.executable, "-m", "bench.scale", "--cli", "robot", str(src), "--out", str(out), "--no-build"]
    for f in frames:
        cmd += ["--frame", f]
    code, out_text, err, usage, wall = _child(cmd)
    if code != 0:
        return {"label": label, "error": err.strip().splitlines()[-1] if err.strip() else f"exit {code}"}
    peak_kib = json.loads(out_text.strip().splitlines()[-1])["peak_kib"]
    (c_file,) = (out / "c").glob("*.c")
    ops = _ops(c_file.with_suffix(".h").read_text())
    cc, _, cc_err, cc_usage, _ = _child(["gcc", "-std=c99", "-O2", "-c", str(c_file), "-o", str(workdir / f"{label}.o")])
    if cc != 0:
        return {"label": label, "error": "gcc: " + cc_err.strip().splitlines()[-1]}
    return {"label": label, "cpu": usage.ru_utime + usage.ru_stime, "wall": wall,
            "rss_mib": peak_kib / 1024, "ops": ops, "compile": cc_usage.ru_utime + cc_usage.ru_stime}


def _child(cmd: list[str]):
    """Run ``cmd``: (exit status, stdout, stderr, its resource usage, wall seconds). The usage is
    the child's own (os.wait4), so other processes on the machine do not count."""
    t0 = time.perf_counter()
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        p = subprocess.Popen(cmd, cwd=ROOT, stdout=out, stderr=err)
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        texts = [f.read().decode(errors="replace") for f in (out, err)]
    return p.returncode, texts[0], texts[1], usage, time.perf_counter() - t0


def cli_child(argv: list[str]) -> int:
    """``screwgen`` with ``argv`` in this process, then its peak resident memory as the last line
    of stdout (JSON). VmHWM is this process's own: ``ru_maxrss`` would carry the parent's peak,
    which Linux hands to a child at exec."""
    from screwgen.codegen.cli import main

    code = main(argv)
    status = Path("/proc/self/status").read_text()
    peak = int(re.search(r"^VmHWM:\s+(\d+) kB", status, re.M).group(1))
    print(json.dumps({"peak_kib": peak}), flush=True)
    return code


def measure(depths=DEPTHS, tree=True) -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory(prefix="screwgen-scale-") as tmp:
        work = Path(tmp)
        for n in depths:
            r = run(chain_urdf(n), [f"l{n}"], work, f"chain{n}")
            r["joints"] = n
            rows.append(r)
            print(f"[bench] scale: {r}", file=sys.stderr, flush=True)
        if tree:
            r = run(tree_urdf(), tree_frames(), work, "tree")
            r["joints"] = TREE[0] * TREE[1]
            rows.append(r)
            print(f"[bench] scale: {r}", file=sys.stderr, flush=True)
    return rows


def markdown(rows: list[dict]) -> str:
    from .report import table
    body = []
    cpu = {r["joints"]: r.get("cpu") for r in rows if r["label"].startswith("chain")}
    for r in rows:
        key = "tree" if r["label"] == "tree" else r["joints"]
        if "error" in r:
            body.append([r["label"], r["joints"], "—", "—", "—", "—", "—", r["error"]])
            continue
        target = SCALE_CPU_TARGETS.get(key)
        verdict = "" if target is None else (f"≤ {target:.0f} s " + ("PASS" if r["cpu"] <= target else "FAIL"))
        body.append([r["label"], r["joints"], f"{r['cpu']:.1f}", f"{r['rss_mib']:.0f}", r["ops"],
                     f"{r['ops'] / r['joints']:.0f}", f"{r['compile']:.1f}", verdict])
    out = table(["robot", "joints", "CPU (s)", "peak RSS (MiB)", "ops (sum over kernels)", "ops per joint",
                 "gcc -O2 CPU (s)", "target"], body)
    if cpu.get(12) and cpu.get(48):
        ratio = cpu[48] / cpu[12]
        out += (f"\n48 joints cost {ratio:.1f}× the CPU time of 12 (4× the joints; target ≤ {SCALE_GROWTH_TARGET:.0f}×: "
                + ("PASS" if ratio <= SCALE_GROWTH_TARGET else "FAIL") + ").\n")
    return out


def section(ctx=None) -> str:
    return ("`screwgen robot ROBOT.urdf --frame TIP --no-build` in a fresh interpreter per robot (bench/scale.py): "
            "serial chains of generic revolute joints (random unit axes, random origins and rpy, seeded), and "
            f"a tree of {TREE[0]} branches of {TREE[1]} joints with every tip a frame. CPU time is the child's "
            "user + system time; the compile is `gcc -std=c99 -O2 -c` of the generated C (double and float).\n\n"
            + markdown(measure()))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python -m bench.scale", description=__doc__.splitlines()[0])
    ap.add_argument("--urdf", nargs=2, metavar=("N|tree", "OUT"), help="write a generated URDF and exit")
    ap.add_argument("--depths", type=int, nargs="*", default=list(DEPTHS))
    ap.add_argument("--no-tree", action="store_true")
    ap.add_argument("--cli", nargs=argparse.REMAINDER, help="run `screwgen ARGS` here, then print its peak memory")
    args = ap.parse_args()
    if args.cli is not None:
        sys.exit(cli_child(args.cli))
    if args.urdf:
        which, dest = args.urdf
        Path(dest).write_text(tree_urdf() if which == "tree" else chain_urdf(int(which)))
    else:
        print(markdown(measure(args.depths, not args.no_tree)))
