r"""The claims registry: every claim of the chapter, checked as printed.

A claim is a statement of the chapter (LaTeX, with its indices exactly as printed), an expected
status, and a proof that SymPy settles. Statuses:

``proven``
    the statement as printed is true; the decorated function proves it.
``false-as-written``
    the statement as printed is false; the decorated function proves the *corrected* statement
    (``correction=``) and a second function refutes the printed one: registered with
    ``@<claim>.counterexample``, it exhibits exact numbers for which the printed statement fails,
    verified exactly by SymPy (``checker.refute_equal``, ``refute_zero``); registered with
    ``@<claim>.type_argument``, it states the exactly decided fact of shape or type that the
    printed statement contradicts (``checker.refute``: a 2×2 matrix is not an element of SO(3)).
``definition``
    the text defines something; the decorated function checks that the definition is well formed
    (it may check nothing).

Registering a claim (every module of this package other than the proof machinery of
:data:`ENGINE_MODULES` is picked up automatically: a new module of claims is one new file)::

    import sympy as sp
    from screwgen.derivations import parameterisations as pz, se3
    from screwgen.derivations.claims import claim, PROVEN, FALSE, DEFINITION
    from screwgen.derivations.claims import checker as ck

    @claim("se3:inverse", line=180,
           statement=r"$H_j^i = (H_i^j)^{-1} = \begin{pmatrix} R^\top & -R^\top o \\ 0 & 1 \end{pmatrix}$",
           method=r"$R(q)$, generic $p$: $H H^{-1} - I$ cancels to 0")
    def se3_inverse():
        H = pz.homogeneous()                  # R(q) from an unnormalised quaternion, generic p
        ck.require_equal(ck.prod(H, se3.inverse(H)), sp.eye(4), "H H^-1 = I")

    @claim("eq:4.9", line=227, kind="typo", status=FALSE,
           statement=r"$\tilde T_i^{k,j} = H_l^k \tilde T_i^{l,j} H_l^l$",
           correction=r"$\tilde T_i^{k,j} = H_l^k \tilde T_i^{l,j} H_k^l$", method=r"...")
    def eq_4_9():
        ...                                   # proves the correction

    @eq_4_9.counterexample
    def _():
        ...                                   # exact numbers
        return ck.refute_equal(printed, true, r"$H_l^k$ = translation by (1, 0, 0), ...")

Statements, corrections, methods and notes are LaTeX in raw strings (``$…$`` for math), so that
the Markdown report and its MathML rendering show one notation. Shared proof objects (generic
matrices, translations, functions of time) are in :mod:`.symbols`, exact polynomial matrices in
:mod:`.polynomials`.

Speed (a benchmark, never a verdict): build objects from
:mod:`screwgen.derivations.parameterisations` (rational quaternion rotations, rates Ṙ = R ω̃ at an
instant, planar (c, s) modulo c² + s² − 1), multiply with ``ck.prod`` (exact sparse polynomial /
rational-function arithmetic, far faster than expanding SymPy expressions), use generic symbol
matrices where an identity needs no orthogonality, and split long chains into lemma claims named
in ``uses=(...)``.

A proof uses the decisive helpers of :mod:`.checker` (``require_zero``, ``require_equal``,
``require_zero_modulo``, ...); each raises :class:`checker.Refuted` (with a witness) or
:class:`checker.Undecided`, and a ``proven`` or ``false-as-written`` claim whose proof made no
decisive check at all is a failure, never silently proven. A counterexample must return the text
of :func:`checker.refute_equal` (or another ``refute_*``), which verifies with exact arithmetic
that the printed statement fails.

``budget`` (seconds of CPU time, one of :data:`BUDGETS`, default 1) is what the claim's proof and
counterexample take on the reference machine, with room to spare: ``make bench`` (bench/claims.py)
reports each claim's CPU time beside it and names the claims over it, and ``make check`` prints a
warning for them. Time never decides a verdict: a claim is proven, false as written or a definition
when its proof says so, on any machine however slow or busy, and FAILED only when its proof (or a
lemma's) failed. The report prints the budget, never a measured time, so that it is
byte-reproducible.

:func:`check_all` runs the claims in a pool of processes, one per core by default; the results are
the serial run's, in the same order.

A chapter's statement is its words verbatim (LaTeX spelling aside; `` … `` marks an elision),
checked against the chapter by the quote test; ``paraphrase=True`` says that the statement is the
report's words for what the chapter says, and the report labels it so. ``assumes`` names the
hypotheses that the text leaves out and the proof needs (orthonormal axes where the text says unit
vectors, ``w ≠ 0`` where an axis is taken). ``uses`` names every claim the proof relies on: a proof
that calls another claim's proof or statement function (``checker.statement_of``) without naming
it fails, and so does every claim on a cycle of ``uses`` (a circular argument).

``line`` is the line of the chapter file on which the claim is printed: the report files the claim
under that section (:mod:`.chapter`), in the chapter's order. ``origin`` says whether the chapter
states the claim or screwgen does (a lemma, a convention, an exp/log/Jacobian form), and a
false-as-written claim of the chapter has a ``kind``: a typo or index slip, notation or wording,
or a false mathematical statement.

API: :func:`claim`, :class:`Claim`, :class:`Result`, :func:`all_claims`, :func:`get`,
:func:`check`, :func:`check_all`, :func:`cores`, constants :data:`PROVEN`, :data:`FALSE`,
:data:`DEFINITION`, :data:`FAILED`, :data:`LIMIT`, :data:`TOTAL_LIMIT`, :data:`BUDGETS`.
"""
from __future__ import annotations

import concurrent.futures
import functools
import importlib
import multiprocessing
import os
import pkgutil
import re
import sys
import time
import traceback
from dataclasses import dataclass, field
from typing import Callable

from . import chapter, checker

PROVEN = "proven"
FALSE = "false-as-written"
DEFINITION = "definition"
FAILED = "failed"
STATUSES = (PROVEN, FALSE, DEFINITION)
#: The two ways a false-as-written statement is refuted (``Claim.refutation_kind``).
COUNTEREXAMPLE, TYPE_ARGUMENT = "exact counterexample", "shape or type argument"
#: The largest budget a claim may declare (seconds of CPU time on the reference machine).
LIMIT = 5.0
#: The budget of all claims together (seconds of CPU time on the reference machine: 13 s for 97
#: claims idle, 20 s with the other core busy), for ``make bench`` to hold the total to.
TOTAL_LIMIT = 30.0
#: The budgets a claim may declare: its CPU time on the reference machine with room to spare (for
#: the lowest SymPy CI tests, 1.13, up to twice as slow as 1.14 on some proofs, and for a busy
#: machine). A benchmark's figure, never a verdict's.
BUDGETS = (1.0, 2.0, LIMIT)

_ID = re.compile(r"^[a-z0-9:._-]+$")
_REGISTRY: dict[str, "Claim"] = {}


@dataclass(eq=False)
class Claim:
    id: str
    statement: str  # as printed (Markdown with LaTeX)
    proof: Callable[[], object]
    status: str = PROVEN  # the expected status
    correction: str | None = None  # the corrected statement (FALSE only)
    method: str = ""
    budget: float = 1.0
    module: str = ""  # the module that registers it
    uses: tuple[str, ...] = ()  # claims the proof rests on (lemmas); a failed one fails this one
    refutation: Callable[[], str] | None = field(default=None, repr=False)
    line: int | None = None  # the chapter file's line on which the statement is printed
    origin: str = chapter.CHAPTER  # who states it: the chapter, or screwgen
    kind: str | None = None  # for a false-as-written claim of the chapter: chapter.KINDS
    note: str | None = None  # a warning for the reader (what the statement does not say)
    paraphrase: bool = False  # a chapter's statement in the report's words, not the chapter's
    assumes: str | None = None  # hypotheses the text leaves out and the proof needs
    refutation_kind: str | None = None  # COUNTEREXAMPLE or TYPE_ARGUMENT (false-as-written only)

    @property
    def section(self) -> chapter.Section:
        """The chapter's section in which the claim is printed (screwgen's own: chapter.BEYOND)."""
        return chapter.section_of(self.line)

    def counterexample(self, func: Callable[[], str]) -> Callable[[], str]:
        """Decorator: register the exact counterexample of a false-as-written claim (it returns
        ``checker.refute_equal`` or ``refute_zero``)."""
        return self._refuted_by(func, checker.ExactCounterexample, COUNTEREXAMPLE)

    def type_argument(self, func: Callable[[], str]) -> Callable[[], str]:
        """Decorator: register the shape or type argument that refutes a false-as-written claim (it
        returns ``checker.refute``): where the printed statement is ill-typed, there are no numbers."""
        return self._refuted_by(func, checker.TypeArgument, TYPE_ARGUMENT)

    def _refuted_by(self, func, cls, kind: str):
        if self.status != FALSE:
            raise ValueError(f"claim {self.id}: only a false-as-written claim has a {kind}")
        recorded = checker.statement_of(self.id)(func)

        @functools.wraps(func)
        def refutation():
            out = recorded()
            if not isinstance(out, cls):
                raise checker.Undecided(f"claim {self.id} declares a {kind}, but its function returned "
                                        f"{type(out).__name__}")
            return out

        self.refutation, self.refutation_kind = refutation, kind
        return func


@dataclass(frozen=True)
class Result:
    claim: Claim
    status: str  # PROVEN, FALSE, DEFINITION, or FAILED
    seconds: float  # wall-clock time of the proof (and counterexample)
    counterexample: str | None = None
    error: str | None = None
    cpu: float = 0.0  # CPU time of the process that ran it, the time bench compares with the budget

    @property
    def ok(self) -> bool:
        return self.status == self.claim.status and self.error is None

    @property
    def over_budget(self) -> bool:
        """Took more CPU time than the claim's budget: a benchmark's warning, not a failure."""
        return self.cpu > self.claim.budget


def claim(id: str, statement: str, *, status: str = PROVEN, correction: str | None = None,
          method: str = "", budget: float = 1.0, uses: tuple[str, ...] = (), line: int | None = None,
          origin: str | None = None, kind: str | None = None, note: str | None = None,
          paraphrase: bool = False, assumes: str | None = None, register: bool = True):
    """Declare a claim; the decorated function is its proof (of the correction, if FALSE).

    ``uses`` names the claims the proof rests on (for a false-as-written claim, its correction);
    a claim whose lemma fails is reported as failed. ``line`` is the line of the chapter file on
    which the statement is printed (its section follows from it); ``origin`` is
    ``chapter.CHAPTER`` (the default for a claim with a line) or ``chapter.SCREWGEN`` (the default
    without one: a lemma, a convention or a form of screwgen's); ``kind`` (one of ``chapter.KINDS``)
    says what sort of erratum a false-as-written claim of the chapter is, and is given exactly for
    those. ``note`` is a warning for the reader: what a true statement does not say. ``paraphrase``
    (claims of the chapter only) says the statement is not the chapter's words; ``assumes`` states
    the hypotheses the text leaves out. ``register=False`` builds a claim without adding it to the
    registry (tests use it to feed the checker deliberately wrong claims)."""
    if not isinstance(id, str) or not _ID.match(id):
        raise ValueError(f"bad claim id {id!r}")
    if status not in STATUSES:
        raise ValueError(f"claim {id}: status must be one of {STATUSES}, not {status!r}")
    if (status == FALSE) != (correction is not None):
        raise ValueError(f"claim {id}: a correction is given exactly when the claim is false-as-written")
    if budget not in BUDGETS:
        raise ValueError(f"claim {id}: budget must be one of {BUDGETS}")
    try:
        chapter.section_of(line)
    except ValueError as e:
        raise ValueError(f"claim {id}: {e}") from None
    origin = origin or (chapter.CHAPTER if line is not None else chapter.SCREWGEN)
    if origin not in chapter.ORIGINS:
        raise ValueError(f"claim {id}: origin must be one of {chapter.ORIGINS}, not {origin!r}")
    if origin == chapter.CHAPTER and line is None:
        raise ValueError(f"claim {id}: a claim of the chapter names the line it is printed on")
    erratum = status == FALSE and origin == chapter.CHAPTER
    if erratum and kind not in chapter.KINDS:
        raise ValueError(f"claim {id}: an erratum of the chapter has a kind, one of {chapter.KINDS}")
    if not erratum and kind is not None:
        raise ValueError(f"claim {id}: only a false-as-written claim of the chapter has a kind")
    if paraphrase and origin != chapter.CHAPTER:
        raise ValueError(f"claim {id}: only a claim of the chapter quotes or paraphrases it")

    def wrap(func) -> Claim:
        c = Claim(id, statement, checker.statement_of(id)(func), status, correction, method, budget,
                  func.__module__, tuple(uses), line=line, origin=origin, kind=kind, note=note,
                  paraphrase=paraphrase, assumes=assumes)
        if register:
            if id in _REGISTRY:
                raise ValueError(f"claim {id} registered twice ({_REGISTRY[id].module}, {c.module})")
            _REGISTRY[id] = c
        return c

    return wrap


#: Modules of this package that hold proof machinery, not claims.
ENGINE_MODULES = ("chapter", "checker", "polynomials", "symbols")


def _import_all() -> None:
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name not in ENGINE_MODULES and not info.name.startswith("_"):
            importlib.import_module(f"{__name__}.{info.name}")


def all_claims() -> list[Claim]:
    """Every registered claim (all modules of this package imported), in the chapter's order
    (by the line it is printed on, then by id; screwgen's own claims last)."""
    _import_all()
    return sorted(_REGISTRY.values(), key=lambda c: (chapter.order(c.line), _sort_key(c.id)))


def get(id: str) -> Claim:
    _import_all()
    return _REGISTRY[id]


def _sort_key(id: str):
    """Natural order: eq:4.2 < eq:4.10, numbers compared as numbers."""
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", id)]


def check(c: Claim) -> Result:
    """Run a claim's proof (and counterexample); never raises. A failure of any kind is FAILED;
    the time it took is measured, never judged."""
    t0, c0 = time.perf_counter(), time.process_time()
    cex = None
    try:
        with checker.counting() as count:
            c.proof()
        if c.status in (PROVEN, FALSE) and count.n == 0:
            raise checker.Undecided("the proof made no decisive check")
        if c.status == FALSE:
            if c.refutation is None:
                raise checker.Undecided("false-as-written but no counterexample registered")
            with checker.counting() as refuting:
                cex = c.refutation()
            count.claims |= refuting.claims
            if not isinstance(cex, checker.Counterexample):
                raise checker.Undecided("the counterexample must be built by a checker.refute_* helper")
        undeclared = sorted(count.claims - {c.id} - set(c.uses))
        if undeclared:
            raise checker.Undecided(f"the proof relies on claim(s) {undeclared} it does not name in uses")
        status, error = c.status, None
    except Exception as e:  # noqa: BLE001 - any failure is reported, never swallowed as proven
        status, error = FAILED, f"{type(e).__name__}: {e}"
        if not isinstance(e, (checker.Refuted, checker.Undecided)):
            error += "\n" + traceback.format_exc(limit=3)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    return Result(c, status, seconds, str(cex) if cex is not None else None, error, cpu)


def cycles(claims) -> dict[str, list[str]]:
    """The claims that lie on a cycle of ``uses`` (a circular argument), each with one such cycle
    (ids, from the claim back to itself)."""
    by_id = {c.id: c for c in claims}
    out: dict[str, list[str]] = {}
    for start in by_id:
        stack, seen = [(start, [start])], set()
        while stack:
            cid, path = stack.pop()
            for u in by_id[cid].uses if cid in by_id else ():
                if u == start:
                    out[start] = path + [start]
                    stack = []
                    break
                if u not in seen:
                    seen.add(u)
                    stack.append((u, path + [u]))
    return out


def cores() -> int:
    """The cores this process may run on (``taskset`` and cgroup CPU sets respected)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _check_registered(ids: tuple[str, ...]) -> list[tuple]:
    """A pool worker's job: the claims registered under ``ids``, checked one after the other; each
    result as plain data (a Claim holds its proof function, which pickle cannot name: the
    decorator replaced it)."""
    return [(r.status, r.seconds, r.counterexample, r.error, r.cpu) for r in (check(get(cid)) for cid in ids)]


def _jobs_of(claims: list[Claim], jobs: int) -> list[list[Claim]]:
    """The claims cut into the pool's jobs: runs of consecutive claims of one module, each about a
    quarter of a worker's share (by budget), so that claims sharing a module's lemmas and caches
    (its symbols, one series that several claims expand) mostly compute them once, and the jobs
    are still many enough to keep every worker busy."""
    share = max(max(c.budget for c in claims), sum(c.budget for c in claims) / (4 * jobs))
    out: list[list[Claim]] = []
    for c in claims:
        if out and out[-1][0].module == c.module and sum(x.budget for x in out[-1]) + c.budget <= share:
            out[-1].append(c)
        else:
            out.append([c])
    return out


def _context():
    # fork on Linux: the workers start with the registry the parent imported (and any claim a
    # caller patched) instead of importing SymPy and every claim again; spawn elsewhere.
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if sys.platform.startswith("linux") and "fork" in methods
                                       else "spawn")


def _check_in_pool(claims: list[Claim], jobs: int, progress) -> list[Result]:
    results: dict[str, Result] = {}
    # by module, and the dearest jobs first (by budget), so that no long one starts last and runs alone
    order = sorted(_jobs_of(claims, jobs), key=lambda job: -sum(c.budget for c in job))
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs, mp_context=_context()) as pool:
        futures = {pool.submit(_check_registered, tuple(c.id for c in job)): job for job in order}
        for future in concurrent.futures.as_completed(futures):
            job = futures[future]
            try:
                done = future.result()
            except Exception as e:  # noqa: BLE001 - a worker that died: its claims are not proven
                done = [(FAILED, 0.0, None, f"the proof's process failed: {e!r}", 0.0)] * len(job)
            for c, (status, seconds, cex, error, cpu) in zip(job, done):
                results[c.id] = Result(c, status, seconds, cex, error, cpu)
                if progress is not None:
                    progress(results[c.id], len(results), len(claims))
    return [results[c.id] for c in claims]


def check_all(claims=None, *, jobs: int | None = None, progress=None) -> list[Result]:
    """Check every claim (in the given order; default all, in the chapter's); a claim whose lemma
    (``uses``) failed or is missing fails too, and so does every claim on a cycle of ``uses``.

    ``jobs`` processes run the proofs (default :func:`cores`); 1 runs them here, one after the
    other. Every proof is independent of the others' results (a lemma's verdict is applied after),
    so the results are the same, in the same order, for any ``jobs``. Claims not in the registry
    (built with ``register=False``) are checked here. ``progress(result, done, total)`` is called as
    each claim is settled, in the order they finish."""
    claims = list(all_claims() if claims is None else claims)
    jobs = cores() if jobs is None else jobs
    if jobs < 1:
        raise ValueError(f"jobs must be at least 1, not {jobs}")
    registered = all(_REGISTRY.get(c.id) is c for c in claims)
    if jobs > 1 and len(claims) > 1 and registered:
        results = _check_in_pool(claims, min(jobs, len(claims)), progress)
    else:
        results = []
        for c in claims:
            results.append(check(c))
            if progress is not None:
                progress(results[-1], len(results), len(claims))
    circular = cycles(claims)
    results = [Result(r.claim, FAILED, r.seconds, r.counterexample,
                      f"rests on a circular argument: {' -> '.join(circular[r.claim.id])}", r.cpu)
               if r.claim.id in circular and r.status != FAILED else r for r in results]
    by_id = {r.claim.id: r for r in results}
    changed = True
    while changed:
        changed = False
        for i, r in enumerate(results):
            if r.status == FAILED:
                continue
            bad = [u for u in r.claim.uses
                   if u not in _REGISTRY or (u in by_id and by_id[u].status == FAILED)]
            if bad:
                results[i] = Result(r.claim, FAILED, r.seconds, r.counterexample,
                                    f"rests on failed or missing claim(s) {bad}", r.cpu)
                by_id[r.claim.id] = results[i]
                changed = True
    return results


__all__ = ["claim", "Claim", "Result", "all_claims", "get", "check", "check_all", "cycles", "cores", "checker",
           "chapter", "PROVEN", "FALSE", "DEFINITION", "FAILED", "COUNTEREXAMPLE", "TYPE_ARGUMENT",
           "LIMIT", "TOTAL_LIMIT", "BUDGETS"]
