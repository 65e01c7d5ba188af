"""Markdown helpers and the header saying how the numbers were measured."""
from __future__ import annotations

import math
import os
import platform
import subprocess


def table(header: list[str], rows: list[list]) -> str:
    def cell(x):
        if isinstance(x, float):
            return f"{x:.3g}" if abs(x) < 100 else f"{x:.0f}"
        return str(x)
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(cell(x) for x in r) + " |" for r in rows]
    return "\n".join(lines)


def gmean(xs) -> str:
    """The geometric mean of positive ratios, bold, for a table's last row ("" if none)."""
    xs = list(xs)
    return f"**{math.exp(sum(math.log(x) for x in xs) / len(xs)):.2f}**" if xs else ""


def _cmd(*args) -> str:
    try:
        return subprocess.run(args, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict[str, str]:
    import casadi
    import numpy
    import sympy
    return {"cpu": cpu_model(), "nproc": _cmd("nproc"), "os": platform.platform(),
            "cc": _cmd(os.environ.get("CC", "cc"), "--version").splitlines()[0],
            "python": platform.python_version(), "numpy": numpy.__version__,
            "sympy": sympy.__version__, "casadi": casadi.__version__}
