"""Batched NumPy throughput: screwgen's NumPy kernels vs plain NumPy on N poses.

screwgen.numpy runs float64 batches in its compiled loops over the generated C; the same kernel in
pure NumPy (``use_compiled_loops(False)``, what runs without a C compiler) is timed beside it.
Every candidate of a case is first checked to give the same result as screwgen's kernel, then the
candidates are timed interleaved (one call each, in turn, RUNS times, in one process) and the
median is reported as ns per pose. Inputs are real rigid transforms, (N, 4, 4) float64.
"""
from __future__ import annotations

import gc
import statistics
import time

import numpy as np

from . import inputs

N = 10 ** 6
RUNS = 5


def _hand_inverse(H):
    out = np.empty_like(H)
    Rt = H[:, :3, :3].transpose(0, 2, 1)
    out[:, :3, :3] = Rt
    out[:, :3, 3] = -np.einsum("nij,nj->ni", Rt, H[:, :3, 3])
    out[:, 3, :] = (0.0, 0.0, 0.0, 1.0)
    return out


def _hand_adjoint(H):
    R, p = H[:, :3, :3], H[:, :3, 3]
    P = np.zeros((len(H), 3, 3))
    P[:, 0, 1], P[:, 0, 2], P[:, 1, 2] = -p[:, 2], p[:, 1], -p[:, 0]
    P[:, 1, 0], P[:, 2, 0], P[:, 2, 1] = p[:, 2], -p[:, 1], p[:, 0]
    Ad = np.zeros((len(H), 6, 6))
    Ad[:, :3, :3] = R
    Ad[:, 3:, 3:] = R
    Ad[:, 3:, :3] = np.matmul(P, R)
    return Ad


def _pure(sg, thunk):
    """``thunk`` run in screwgen.numpy's pure-NumPy path."""
    def run():
        with sg.use_compiled_loops(False):
            return thunk()
    return run


def cases(n: int = N, seed: int = 7):
    """(kernel, [(label, thunk), ...]); the first candidate is screwgen's, the second the same
    kernel in pure NumPy."""
    import screwgen.numpy as sg
    if not sg.compiled_loops():
        raise RuntimeError("screwgen.numpy's compiled loops are not built: run `make`")
    rng = np.random.default_rng(seed)
    A, B = inputs.rigid(rng, n), inputs.rigid(rng, n)
    p = rng.normal(size=(n, 3))
    R, t = A[:, :3, :3], A[:, :3, 3]
    return [
        ("se3_compose", [("sg.se3_compose(A, B)", lambda: sg.se3_compose(A, B)),
                         ("sg.se3_compose(A, B), pure NumPy", _pure(sg, lambda: sg.se3_compose(A, B))),
                         ("np.matmul(A, B)", lambda: np.matmul(A, B)),
                         ("np.einsum('nij,njk->nik', A, B)", lambda: np.einsum("nij,njk->nik", A, B))]),
        ("se3_act", [("sg.se3_act(A, p)", lambda: sg.se3_act(A, p)),
                     ("sg.se3_act(A, p), pure NumPy", _pure(sg, lambda: sg.se3_act(A, p))),
                     ("einsum('nij,nj->ni', R, p) + t", lambda: np.einsum("nij,nj->ni", R, p) + t),
                     ("matmul(R, p[..., None])[..., 0] + t", lambda: np.matmul(R, p[..., None])[..., 0] + t)]),
        ("se3_inverse", [("sg.se3_inverse(A)", lambda: sg.se3_inverse(A)),
                         ("sg.se3_inverse(A), pure NumPy", _pure(sg, lambda: sg.se3_inverse(A))),
                         ("hand-vectorised (Rᵀ, −Rᵀp)", lambda: _hand_inverse(A)),
                         ("np.linalg.inv(A)", lambda: np.linalg.inv(A))]),
        ("se3_adjoint", [("sg.se3_adjoint(A)", lambda: sg.se3_adjoint(A)),
                         ("sg.se3_adjoint(A), pure NumPy", _pure(sg, lambda: sg.se3_adjoint(A))),
                         ("hand-vectorised [[R,0],[p̃R,R]]", lambda: _hand_adjoint(A))]),
    ]


def measure(n: int = N, runs: int = RUNS) -> list[dict]:
    rows = []
    for kernel, cands in cases(n):
        ref = cands[0][1]()
        agree = [bool(np.allclose(th(), ref, rtol=1e-9, atol=1e-9)) for _, th in cands]
        del ref
        times: list[list[float]] = [[] for _ in cands]
        for _ in range(runs):
            for i, (_, th) in enumerate(cands):
                gc.collect()
                t0 = time.perf_counter()
                r = th()
                times[i].append(time.perf_counter() - t0)
                del r
        med = [statistics.median(ts) * 1e9 / n for ts in times]
        for (label, _), m, ok in zip(cands, med, agree):
            rows.append({"kernel": kernel, "candidate": label, "ns_per_pose": m,
                         "vs_sg": m / med[0], "agrees": ok})
        gc.collect()
    return rows


def markdown(rows: list[dict]) -> str:
    from .report import table
    out = [[r["kernel"], f"`{r['candidate']}`", r["ns_per_pose"], f"{r['vs_sg']:.2f}",
            "yes" if r["agrees"] else "NO"] for r in rows]
    return table(["kernel", "candidate", "ns/pose", "time / screwgen's", "same result"], out)


def compose_verdict(rows: list[dict]) -> str:
    sg = next(r for r in rows if r["candidate"] == "sg.se3_compose(A, B)")
    pure = next(r for r in rows if r["candidate"] == "sg.se3_compose(A, B), pure NumPy")
    mm = next(r for r in rows if r["candidate"].startswith("np.matmul"))
    ratio = sg["ns_per_pose"] / mm["ns_per_pose"]
    ok = ratio <= 1.0
    return (f"Requirement *batched compose not slower than np.matmul*: **{'PASS' if ok else 'FAIL'}** — "
            f"sg.se3_compose {sg['ns_per_pose']:.1f} ns/pose vs np.matmul {mm['ns_per_pose']:.1f} ns/pose "
            f"({ratio:.2f}x the time of matmul). Without the compiled loops (pure NumPy) it is "
            f"{pure['ns_per_pose']:.1f} ns/pose, {pure['ns_per_pose'] / mm['ns_per_pose']:.2f}x matmul.")


def single_call(runs: int = 7, calls: int = 20000) -> list[dict]:
    """Microseconds per call on one pose (Python call overhead dominates), median of ``runs``."""
    import screwgen.numpy as sg
    rng = np.random.default_rng(3)
    a, b = inputs.rigid(rng, 2)
    cands = [("sg.se3_compose(a, b)", lambda: sg.se3_compose(a, b)),
             ("sg.se3_compose(a, b), pure NumPy", _pure(sg, lambda: sg.se3_compose(a, b))),
             ("a @ b", lambda: a @ b)]
    times: list[list[float]] = [[] for _ in cands]
    for _ in range(runs):
        for i, (_, th) in enumerate(cands):
            t0 = time.perf_counter()
            for _ in range(calls):
                th()
            times[i].append((time.perf_counter() - t0) / calls)
    return [{"candidate": label, "us_per_call": statistics.median(ts) * 1e6}
            for (label, _), ts in zip(cands, times)]


def single_markdown(rows: list[dict]) -> str:
    from .report import table
    return table(["one pose", "µs/call"], [[f"`{r['candidate']}`", r["us_per_call"]] for r in rows])


def section(ctx) -> str:
    rows = measure()
    return (f"N = {N:,} rigid transforms, (N, 4, 4) float64; median of {RUNS} interleaved runs; every "
            "candidate is checked to match screwgen's result first. `sg.*` runs in screwgen.numpy's compiled "
            "loops over the generated C (float64: `sg_k`); *pure NumPy* is the same module with "
            "`use_compiled_loops(False)`, what runs where no C compiler built the loops.\n\n"
            + compose_verdict(rows) + "\n\n" + markdown(rows)
            + "\n\nOne pose per call, where Python's call overhead is what is measured:\n\n"
            + single_markdown(single_call()))
