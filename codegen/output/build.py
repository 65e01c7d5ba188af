"""Build what the backends compile in a generated tree: each backend's ``build`` step (the NumPy
module's compiled batch loops, :mod:`screwgen.codegen.backends.numpy.build`), in the order of
:data:`screwgen.codegen.backends.BACKENDS`, under the tree's lock.

    python -m screwgen.codegen.output.build generated       # what `make` runs for the chapter
    screwgen generate my_kernels.py --out DIR        # builds DIR's too (--no-build skips)

A step that is current does nothing; a failed step leaves the previous build in place.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import backends as _backends
from ..files import fsio
from ..backends.base import Backend, Built


class BuildError(RuntimeError):
    """A backend's build failed; ``backend`` says which (its ``without_build``: what the generated
    files do without it)."""

    def __init__(self, backend: Backend, error: Exception):
        super().__init__(str(error))
        self.backend = backend


def build(tree: str | Path, force: bool = False, backends=None) -> list[Built]:
    """Run every backend's build over ``tree`` (``force``: even where current); returns what they
    made. Raises BuildError when one fails, FileNotFoundError when none has anything to build."""
    tree = Path(tree)
    backends = _backends.BACKENDS if backends is None else tuple(backends)
    made: list[Built] = []
    with fsio.locked(tree):  # not while a generation rewrites the sources (re-entrant within one)
        for b in backends:
            try:
                made += b.build(tree, force)
            except RuntimeError as e:
                raise BuildError(b, e) from e
    if not made:
        raise FileNotFoundError(f"{tree} is not a generated tree: none of the backends "
                                f"({', '.join(b.name for b in backends)}) has anything to build in it")
    return made


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m screwgen.codegen.output.build", description=__doc__.splitlines()[0])
    ap.add_argument("tree", nargs="?", default="generated", help="a generated tree (default: generated)")
    ap.add_argument("--force", action="store_true", help="rebuild even when current")
    args = ap.parse_args(argv)
    try:
        made = build(args.tree, args.force)
    except (OSError, RuntimeError, ValueError) as e:  # no tree, a failed build, a broken manifest
        print(f"screwgen: error: {e}", file=sys.stderr)
        return 2
    for m in made:
        print(f"screwgen: {'built' if m.built else 'up to date:'} {m.path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
