"""The ``screwgen`` command.

    screwgen generate                         the chapter's kernels into ./generated
    screwgen generate my_kernels.py --out DIR [--name NAME] [--prefix PREFIX] [--no-build]
    screwgen list [my_kernels.py]             kernels with their operation counts
    screwgen robot SOURCE --frame F [--frame F2 ...] [--name NAME] [--tick] [--cs] --out DIR [--no-build]
                                              a URDF's or PoE description's kernels
    screwgen c-sources DIR                    copy the installed screwgen.h/screwgen.c into DIR
    screwgen --version
"""
from __future__ import annotations

import os
import signal
import sys
import time

# SymPy and the generator are imported inside main(), where Ctrl-C is answered: a user who
# interrupts the first second (the imports) gets the same one line and exit status 130.


def _kernels(module: str | None):
    from pathlib import Path

    from .output import generate as gen
    from .model.registry import kernels_of
    from .model.target import Target

    if module is None:
        return gen.chapter_kernels(), gen.CHAPTER_TARGET
    mod = gen.load_user_module(module)
    ks = kernels_of(mod)
    if not ks:
        raise ValueError(f"{module} declares no kernels (decorate functions with @kernel)")
    stem = Path(module).stem
    return ks, Target(stem, "sg", Path(module).name)


def _list(args, ap) -> int:
    from .lowering import lower

    ks, _ = _kernels(args.module)
    for k in ks:
        print(f"{k.name:32s} {lower(k).op_count:6d} ops  {k.equation}")
    return 0


def _generate(args, ap) -> int:
    from pathlib import Path

    from .files import fsio
    from .output import generate as gen
    from .model.target import Target, regenerate_with

    if args.module is not None and args.out is None:
        ap.error("--out is required with a user module")
    out = Path(args.out or "generated")
    if out.exists() and not out.is_dir():  # before the module is imported: fail fast
        raise ValueError(f"--out {out} exists and is not a folder")
    ks, target = _kernels(args.module)
    regenerate = target.regenerate
    if args.module is not None:  # the command line that regenerates these files, options included
        opts = (f" --name {args.name}" if args.name else "") + (f" --prefix {args.prefix}" if args.prefix != "sg" else "")
        regenerate = regenerate_with(f"screwgen generate {Path(args.module).name}{opts} --out DIR")
    target = Target(args.name or target.name, args.prefix, target.source, regenerate=regenerate)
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


def _build(out, quiet: bool = False) -> None:
    from .output import build

    try:
        made = build.build(out)
    except build.BuildError as e:
        # Still a usable tree: the backend says what its files do without the build.
        print(f"screwgen: warning: {e}" + (f"\nscrewgen: {e.backend.without_build}" if e.backend.without_build else ""),
              file=sys.stderr)
    else:
        if not quiet:
            for m in made:
                print(f"screwgen: {m.what} {'built' if m.built else 'up to date'}: {m.path}")


def _robot(args, ap) -> int:
    """`screwgen robot`: the description is read and checked, and every kernel derived, before
    anything is written (an error leaves the output folder as it was). A line per stage (parsed,
    derived, lowered kernel k of N, written, loops compiled) unless --quiet."""
    from pathlib import Path

    from .files import fsio
    from .robots import robot
    from .output import generate as gen
    from .lowering import lower

    def say(text: str) -> None:
        if not args.quiet:
            print(f"screwgen: robot {text}", flush=True)

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a folder")
    t0 = time.perf_counter()
    ks, target, rb = robot.load(args.source, args.frame, args.name, cs=args.cs, tick=args.tick,
                                gravity=args.gravity, payload=args.payload,
                                allow_nonphysical=args.allow_nonphysical_inertia, dynamics=args.dynamics)
    frames = dict(target.constants)["FRAMES"]
    say(f"{rb.name}: parsed {Path(args.source).name}: {rb.n} coordinates, {len(rb.links)} links; "
        f"{len(ks)} kernels for frame{'s' if len(frames) > 1 else ''} {', '.join(frames)}")
    for note in target.notes if args.cs else ():
        if note.startswith("No (cos, sin) kernels (_cs): "):
            say(f"{rb.name}: n{note[1:].rstrip('.')}")
    for note in target.notes:  # what --gravity found in the inertials
        if note.startswith("The root link"):
            say(f"{rb.name}: {note}")
        elif note.startswith("Nonphysical inertia"):
            print(f"screwgen: warning: robot {rb.name}: {note}", file=sys.stderr, flush=True)
    t = time.perf_counter()
    for k in ks:
        k.symbolic()
    say(f"{rb.name}: derived {len(ks)} kernels in {time.perf_counter() - t:.1f} s")
    for i, k in enumerate(ks, 1):
        t = time.perf_counter()
        ops = lower(k).op_count
        say(f"{rb.name}: lowered kernel {i} of {len(ks)}, {k.name}: {ops} operations in {time.perf_counter() - t:.1f} s")
    with fsio.locked(out):
        changes = gen.generate(ks, out, target)
        dt = time.perf_counter() - t0
        say(f"{rb.name}: {rb.n} coordinates, {len(rb.listed)} links, {len(ks)} kernels -> {out}/ in {dt:.2f} s: "
            f"{changes.summary()}")
        if not args.no_build:
            _build(out, args.quiet)
    return 0


def _c_sources(args, ap) -> int:
    from .output import csources

    written = csources.copy_c_sources(args.dir)
    print(f"screwgen: C sources in {args.dir}/ ({csources.source_dir()}): "
          + (", ".join(written) + " written" if written else "already current"))
    return 0


COMMANDS = {"generate": _generate, "list": _list, "robot": _robot, "c-sources": _c_sources}

# --help text, under 80 columns (argparse does not rewrap it)
ROBOT_DESCRIPTION = """\
A robot's kinematics as C99, NumPy and CasADi: fk (every link's pose, in the
order LINKS) and, for each --frame F, F_pose (H), F_jacobians (H, J_s, J_b;
rows (w, v); H_dot H^-1 = (J_s q_dot)~, H^-1 H_dot = (J_b q_dot)~), F_twists
and F_torques; with --tick, tick: every frame's H, J_s and J_b in one call.
With --cs, every kernel K (gravity and dynamics too) also comes as K_cs, which
takes cs (NCS entries, in the order CS_JOINTS) in place of q: per coordinate
(cos q_k, sin q_k) if revolute, else q_k; cos_sin(q) computes it. Not for a
mimic multiplier other than +-1 (the notes say why). By default there are none.
Poses are in the root link's frame (a floating-base robot's too: its base is
the root link).

q holds the independent joint coordinates (mimic joints follow theirs; fixed
joints are frames) in the order JOINTS, which every output publishes: the
NumPy and CasADi modules as JOINTS, LINKS, FRAMES, NQ, NLINKS and the limits
per coordinate Q_LOWER, Q_UPPER, V_MAX, EFFORT_MAX (arrays; inf where none),
the C header in its comment, as NAME_NQ, NAME_NLINKS, and as static const
arrays NAME_Q_LOWER, ... (double) and NAME_Q_LOWER_F, ... (float)."""

ROBOT_EPILOG = """\
examples:
  screwgen robot panda.urdf --frame panda_hand --out build/panda
  screwgen robot arm.json --out build/arm
    arm.json: {"name": "arm", "frame": "tool", "joints": ["j1", ...],
               "M": 4x4 home pose of the frame,
               "S": [[w, v], ...] space-frame screw axes, or "B": body-frame}

A broken or hostile description is refused with a message naming the
element, exit status 2, and nothing written; Ctrl-C, exit status 130. The
URDF is read as urdfdom (ROS, Pinocchio) reads it, and checked for what
urdfdom lets through (zero axes, mimic cycles, mimics of unknown joints).
Without --frame, a tree with one tip generates that tip; a name that is not
a link gets the closest ones. A floating-base robot is relative to its root
link (its base); an explicit floating joint is refused."""


def _message(e: BaseException) -> str:
    """What went wrong, in a line: the exception's own text, its kind when that is not obvious."""
    if isinstance(e, OSError) and e.filename is not None:
        return f"{e.filename}: {e.strerror or e}"
    gen = sys.modules.get(__package__ + ".output.generate")
    if isinstance(e, (ValueError, FileNotFoundError)) or (gen is not None and isinstance(e, gen.UserModuleError)):
        return str(e)
    return f"{type(e).__name__}: {e}"


def _interrupted(*_) -> int:
    print("screwgen: interrupted", file=sys.stderr)
    return 130


#: Entries of SymPy's expression cache in this command (SymPy's default: 1000). A robot's lowering
#: rebuilds the same sums and products many times over thousands of temporaries, and a cache that
#: holds them all takes a sixth off the generation time of a 150-joint tree (peak memory + ~100 MiB).
SYMPY_CACHE_SIZE = 200_000


def _import_sympy() -> None:
    """SymPy imported with :data:`SYMPY_CACHE_SIZE` (read once, at its import), unless it is
    imported already or the user set ``SYMPY_CACHE_SIZE``; the environment is left as it was."""
    if "sympy" in sys.modules or "SYMPY_CACHE_SIZE" in os.environ:
        return
    os.environ["SYMPY_CACHE_SIZE"] = str(SYMPY_CACHE_SIZE)
    try:
        import sympy  # noqa: F401
    finally:
        del os.environ["SYMPY_CACHE_SIZE"]


def _quiet_exit(*_) -> None:
    """Ctrl-C once the work is done (Python's own shutdown): the same line, exit status 130."""
    os.write(2, b"screwgen: interrupted\n")
    os._exit(130)


def main(argv: list[str] | None = None) -> int:
    """The command; ``argv`` None is the program's own command line (the ``screwgen`` script), and
    then a Ctrl-C after main returns, in Python's shutdown, also ends with the one line and 130."""
    if argv is None:  # from here on Ctrl-C is a KeyboardInterrupt: the writes undo themselves (fsio)
        signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        return _main(argv)
    except KeyboardInterrupt:  # in argparse, or between the lines that handle it
        return _interrupted()
    finally:
        if argv is None and signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            for stream in (sys.stdout, sys.stderr):
                try:
                    stream.flush()
                except (OSError, ValueError):
                    pass
            signal.signal(signal.SIGINT, _quiet_exit)


def _main(argv: list[str] | None) -> int:
    import argparse
    from importlib.metadata import version

    ap = argparse.ArgumentParser(
        prog="screwgen", description="Rigid-body kinematics kernels as C99, NumPy and CasADi code: the chapter's, "
        "your own @kernel functions', or a robot's from its URDF.")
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
    r = sub.add_parser("robot", help="kernels of a robot (URDF or JSON product of exponentials)",
                       description=ROBOT_DESCRIPTION, epilog=ROBOT_EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("source", help="a URDF file (expanded from xacro), or a .json product-of-exponentials "
                   "description")
    r.add_argument("--frame", action="append", default=[], metavar="LINK",
                   help="a link whose pose, Jacobians, twists and torques to generate; repeat it for more "
                        "(a URDF needs one; a .json description's frame is the default)")
    r.add_argument("--name", default=None, help="C prefix and file stem: OUT/c/NAME.h, NAME_fk, ... (default: "
                   "the robot's name in the description, as an identifier)")
    r.add_argument("--gravity", action="store_true",
                   help="also the gravity kernels: gravity_torque (q, g) -> tau_g, potential_energy (q, g) -> U, "
                        "com (q) -> c, J_c; g the acceleration of gravity in the root frame, an input; publishes "
                        "MASS and INERTIALS (the links' inertials must be physical)")
    r.add_argument("--dynamics", action="store_true",
                   help="also the dynamics kernels (implies --gravity): inverse_dynamics, mass_matrix, bias_torque, "
                        "coriolis_matrix, forward_dynamics and, per frame F, F_bias_acceleration and "
                        "F_inverse_dynamics")
    r.add_argument("--payload", default=None, metavar="LINK",
                   help="with --gravity (implied): gravity_torque_payload and potential_energy_payload, which "
                        "add a point mass m_p at c_p (inputs; c_p in LINK's axes, from its origin); with "
                        "--dynamics also the dynamics kernels' _payload variants (a rigid body: m_p, c_p and "
                        "I_p, its inertia about c_p in LINK's axes)")
    r.add_argument("--allow-nonphysical-inertia", action="store_true",
                   help="generate the gravity kernels even when a link's inertial is not physical (negative "
                        "mass, a tensor not positive semidefinite or breaking the triangle inequality); the "
                        "files' notes name the links")
    r.add_argument("--out", required=True, help="output folder: OUT/c/NAME.{h,c}, OUT/numpy/, OUT/casadi/")
    r.add_argument("--tick", action="store_true",
                   help="add the kernel tick: the pose and Jacobians of every --frame in one call, from one trig and "
                        "forward pass (outputs F_H, F_J_s, F_J_b per frame)")
    r.add_argument("--cs", action="store_true",
                   help="add the (cos, sin) variant K_cs of every kernel (input cs: cos q_k, sin q_k per revolute "
                        "coordinate, q_k per other) and cos_sin(q), which computes cs; about twice the generation "
                        "time")
    r.add_argument("--no-build", action="store_true",
                   help="do not compile the NumPy module's batch loops (it then runs in pure NumPy)")
    r.add_argument("--quiet", action="store_true",
                   help="print nothing but warnings and errors (by default a line per stage: parsed, derived, "
                        "lowered kernel k of N, written, loops compiled)")
    cs = sub.add_parser("c-sources", help="copy the installed C sources (screwgen.h, screwgen.c) into DIR")
    cs.add_argument("dir", help="destination folder (created if missing)")
    args = ap.parse_args(argv)
    if args.cmd != "c-sources":
        _import_sympy()

    # Every subcommand's failures end here: one line on stderr and exit status 2, no traceback
    # (Ctrl-C: exit status 130; SystemExit, argparse's own exit, passes through).
    try:
        return COMMANDS[args.cmd](args, ap)
    except KeyboardInterrupt:  # the writes undo themselves (fsio); say so rather than a traceback
        return _interrupted()
    except BrokenPipeError:  # `screwgen list | head`: the reader left, which is not an error
        # point stdout at /dev/null so the interpreter's final flush does not fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as e:
        print(f"screwgen: error: {_message(e)}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
