"""The ``screwgen`` command.

    screwgen generate                         the chapter's kernels into ./generated
    screwgen generate my_kernels.py --out DIR [--name NAME] [--prefix PREFIX] [--no-build]
    screwgen list [my_kernels.py]             kernels with their operation counts
    screwgen robot SOURCE --frame F [--frame F2 ...] [--name NAME] --out DIR [--no-build]
                                              a URDF's or PoE description's kernels
    screwgen c-sources DIR                    copy the installed screwgen.h/screwgen.c into DIR
    screwgen --version
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from importlib.metadata import version
from pathlib import Path

from . import build, csources, fsio
from . import generate as gen
from .lowering import lower
from .registry import kernels_of


def _kernels(module: str | None):
    if module is None:
        return gen.chapter_kernels(), gen.CHAPTER_TARGET
    mod = gen.load_user_module(module)
    ks = kernels_of(mod)
    if not ks:
        raise ValueError(f"{module} declares no kernels (decorate functions with @kernel)")
    stem = Path(module).stem
    return ks, gen.Target(stem, "sg", Path(module).name)


def _list(args, ap) -> int:
    ks, _ = _kernels(args.module)
    for k in ks:
        print(f"{k.name:32s} {lower(k).op_count:6d} ops  {k.equation}")
    return 0


def _generate(args, ap) -> int:
    if args.module is not None and args.out is None:
        ap.error("--out is required with a user module")
    out = Path(args.out or "generated")
    if out.exists() and not out.is_dir():  # before the module is imported: fail fast
        raise ValueError(f"--out {out} exists and is not a folder")
    ks, target = _kernels(args.module)
    target = gen.Target(args.name or target.name, args.prefix, target.source)
    # One lock over writing and building: a concurrent run neither interleaves its files with
    # ours nor compiles a tree half of which is the other's.
    with fsio.locked(out):
        t0 = time.perf_counter()
        changes = gen.generate(ks, out, target)
        dt = time.perf_counter() - t0
        print(f"screwgen: {len(ks)} kernels -> {out}/ in {dt:.2f} s: {changes.summary()}")
        if not args.no_build:
            _build(out)
    return 0


def _build(out: Path) -> None:
    try:
        path, built = build.build_loops(out)
    except RuntimeError as e:
        # Still a usable tree: the NumPy module falls back to pure NumPy.
        print(f"screwgen: warning: {e}\nscrewgen: the NumPy module will run in pure NumPy",
              file=sys.stderr)
    else:
        print(f"screwgen: compiled loops {'built' if built else 'up to date'}: {path}")


def _robot(args, ap) -> int:
    """`screwgen robot`: the description is read and checked, and every kernel derived, before
    anything is written (an error leaves the output folder as it was)."""
    from . import robot

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a folder")
    t0 = time.perf_counter()
    ks, target, rb = robot.load(args.source, args.frame, args.name)
    with fsio.locked(out):
        changes = gen.generate(ks, out, target)
        dt = time.perf_counter() - t0
        print(f"screwgen: robot {rb.name}: {rb.n} coordinates, {len(rb.listed)} links, {len(ks)} kernels -> "
              f"{out}/ in {dt:.2f} s: {changes.summary()}")
        if not args.no_build:
            _build(out)
    return 0


def _c_sources(args, ap) -> int:
    written = csources.copy_c_sources(args.dir)
    print(f"screwgen: C sources in {args.dir}/ ({csources.source_dir()}): "
          + (", ".join(written) + " written" if written else "already current"))
    return 0


COMMANDS = {"generate": _generate, "list": _list, "robot": _robot, "c-sources": _c_sources}


def _message(e: BaseException) -> str:
    """What went wrong, in a line: the exception's own text, its kind when that is not obvious."""
    if isinstance(e, OSError) and e.filename is not None:
        return f"{e.filename}: {e.strerror or e}"
    if isinstance(e, (ValueError, FileNotFoundError, gen.UserModuleError)):
        return str(e)
    return f"{type(e).__name__}: {e}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="screwgen", description=__doc__.splitlines()[0])
    ap.add_argument("--version", action="version", version=f"screwgen {version('screwgen')}")
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate", help="write C99, NumPy and CasADi code")
    g.add_argument("module", nargs="?", help="a Python file of @kernel functions (default: the chapter)")
    g.add_argument("--out", default=None, help="output folder (default: generated/ for the chapter)")
    g.add_argument("--name", default=None, help="file stem of the C header and source")
    g.add_argument("--prefix", default="sg", help="prefix of the C function names (default: sg)")
    g.add_argument("--no-build", action="store_true",
                   help="do not compile the NumPy module's batch loops (it then runs in pure NumPy)")
    ls = sub.add_parser("list", help="list kernels and their operation counts")
    ls.add_argument("module", nargs="?")
    r = sub.add_parser("robot", help="kernels of a robot (URDF or JSON product of exponentials)")
    r.add_argument("source", help="a URDF file, or a .json product-of-exponentials description")
    r.add_argument("--frame", action="append", default=[], help="a link whose pose and Jacobians to generate")
    r.add_argument("--name", default=None, help="the robot's C prefix (default: its name in the description)")
    r.add_argument("--out", required=True, help="output folder")
    r.add_argument("--no-build", action="store_true", help="do not compile the NumPy module's batch loops")
    cs = sub.add_parser("c-sources", help="copy the installed C sources (screwgen.h, screwgen.c) into DIR")
    cs.add_argument("dir", help="destination folder (created if missing)")
    args = ap.parse_args(argv)

    # Every subcommand's failures end here: one line on stderr and exit status 2, no traceback
    # (Ctrl-C: exit status 130; SystemExit, argparse's own exit, passes through).
    try:
        return COMMANDS[args.cmd](args, ap)
    except KeyboardInterrupt:  # the writes undo themselves (fsio); say so rather than a traceback
        print("screwgen: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `screwgen list | head`: the reader left, which is not an error
        # point stdout at /dev/null so the interpreter's final flush does not fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as e:
        print(f"screwgen: error: {_message(e)}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
