"""What several benchmark sections share, each part computed on first use: the chapter's kernels,
lowered and rendered in this run (so a kernel not yet regenerated into generated/ is measured as
declared), their CasADi Functions, and one compiled C benchmark build."""
from __future__ import annotations

import tempfile
from functools import cached_property
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


class Context:
    """Use as ``with Context() as ctx:``; the temporary build folder goes with it."""

    def __enter__(self) -> "Context":
        self._tmp = tempfile.TemporaryDirectory(prefix="screwgen-bench-")
        self.workdir = Path(self._tmp.name)
        return self

    def __exit__(self, *exc) -> None:
        self._tmp.cleanup()

    @cached_property
    def kernels(self) -> list:
        from screwgen.codegen.output.generate import chapter_kernels
        return chapter_kernels()

    @cached_property
    def lows(self) -> list:
        from screwgen.codegen.lowering import lower
        return [lower(k) for k in self.kernels]

    @cached_property
    def files(self) -> dict[str, bytes]:
        """Every generated file, rendered in memory: relative path -> bytes."""
        from screwgen.codegen.output.generate import CHAPTER_TARGET, render
        return render(self.kernels, CHAPTER_TARGET, self.lows)

    @cached_property
    def casadi_functions(self) -> dict:
        """The same Functions as screwgen.casadi.<k>, built from this run's kernels."""
        from screwgen.codegen.backends.casadi.translate import casadi_function
        return {low.kernel.name: casadi_function(low) for low in self.lows}

    @cached_property
    def stale(self) -> list[str]:
        """Generated files that differ from what the kernel declarations render to now."""
        gen = ROOT / "generated"
        return sorted(rel for rel, data in self.files.items()
                      if not (gen / rel).is_file() or (gen / rel).read_bytes() != data)

    @cached_property
    def c_build(self):
        """screwgen's C and CasADi's C in one benchmark executable, compiled."""
        from .c_kernels import Build
        c_files = {r: d for r, d in self.files.items() if r.startswith("c/")}
        build = Build(self.lows, self.casadi_functions, c_files, self.workdir / "c")
        build.compile()
        return build
