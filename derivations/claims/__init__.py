r"""The claims registry: every claim of the chapter, checked as printed.

A claim is a statement of the chapter (LaTeX, with its indices exactly as printed), an expected
status, and a proof that SymPy settles. Statuses:

``proven``
    the statement as printed is true; the decorated function proves it.
``false-as-written``
    the statement as printed is false; the decorated function proves the *corrected* statement
    (``correction=``) and a second function, registered with ``@<claim>.counterexample``, exhibits
    exact numbers for which the printed statement fails, verified exactly by SymPy.
``definition``
    the text defines something; the decorated function checks that the definition is well formed
    (it may check nothing).

Registering a claim (modules of this package are picked up automatically)::

    import sympy as sp
    from screwgen.derivations import parameterisations as pz, se3
    from screwgen.derivations.claims import claim, PROVEN, FALSE, DEFINITION
    from screwgen.derivations.claims import checker as ck

    @claim("se3:inverse", r"$H_j^i = (H_i^j)^{-1} = \begin{pmatrix} R^\top & -R^\top o \\ 0 & 1 \end{pmatrix}$",
           method="quaternion R(q), generic p; H H^{-1} - I cancels to 0")
    def se3_inverse():
        H = pz.homogeneous()                  # R(q) from an unnormalised quaternion, generic p
        ck.require_equal(ck.prod(H, se3.inverse(H)), sp.eye(4), "H H^-1 = I")

    @claim("eq:4.9", r"$\tilde T_i^{k,j} = H_l^k \tilde T_i^{l,j} H_l^l$", status=FALSE,
           correction=r"$\tilde T_i^{k,j} = H_l^k \tilde T_i^{l,j} H_k^l$", method="...")
    def eq_4_9():
        ...                                   # proves the correction

    @eq_4_9.counterexample
    def _():
        ...                                   # exact numbers
        return ck.refute_equal(printed, true, r"$H_l^k$ = translation by (1, 0, 0), ...")

Speed (each claim must finish in 5 s, all of them in 20 s): build objects from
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

``budget`` (seconds, default 1) is the time bucket the claim is reported in; a claim taking more
than its budget is reported on stdout, a claim taking more than :data:`LIMIT` seconds fails. The
report writes the budget, not the measured time, so that it is byte-reproducible.

API: :func:`claim`, :class:`Claim`, :class:`Result`, :func:`all_claims`, :func:`get`,
:func:`check`, :func:`check_all`, constants :data:`PROVEN`, :data:`FALSE`, :data:`DEFINITION`,
:data:`FAILED`, :data:`LIMIT`.
"""
from __future__ import annotations

import importlib
import pkgutil
import re
import time
import traceback
from dataclasses import dataclass, field
from typing import Callable

from . import checker

PROVEN = "proven"
FALSE = "false-as-written"
DEFINITION = "definition"
FAILED = "failed"
STATUSES = (PROVEN, FALSE, DEFINITION)
#: Hard limit in seconds per claim (issue 3): a claim taking longer fails.
LIMIT = 5.0
BUDGETS = (1.0, 2.0, 5.0)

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
    section: str = ""
    uses: tuple[str, ...] = ()  # claims the proof rests on (lemmas); a failed one fails this one
    refutation: Callable[[], str] | None = field(default=None, repr=False)

    def counterexample(self, func: Callable[[], str]) -> Callable[[], str]:
        """Decorator: register the exact counterexample of a false-as-written claim."""
        if self.status != FALSE:
            raise ValueError(f"claim {self.id}: only a false-as-written claim has a counterexample")
        self.refutation = func
        return func


@dataclass(frozen=True)
class Result:
    claim: Claim
    status: str  # PROVEN, FALSE, DEFINITION, or FAILED
    seconds: float
    counterexample: str | None = None
    error: str | None = None

    @property
    def ok(self) -> bool:
        return self.status == self.claim.status and self.error is None


def claim(id: str, statement: str, *, status: str = PROVEN, correction: str | None = None,
          method: str = "", budget: float = 1.0, uses: tuple[str, ...] = (), register: bool = True):
    """Declare a claim; the decorated function is its proof (of the correction, if FALSE).

    ``uses`` names the claims the proof rests on (for a false-as-written claim, its correction);
    a claim whose lemma fails is reported as failed. ``register=False`` builds a claim without adding it to the registry (tests use it to feed the
    checker deliberately wrong claims)."""
    if not isinstance(id, str) or not _ID.match(id):
        raise ValueError(f"bad claim id {id!r}")
    if status not in STATUSES:
        raise ValueError(f"claim {id}: status must be one of {STATUSES}, not {status!r}")
    if (status == FALSE) != (correction is not None):
        raise ValueError(f"claim {id}: a correction is given exactly when the claim is false-as-written")
    if budget not in BUDGETS:
        raise ValueError(f"claim {id}: budget must be one of {BUDGETS}")

    def wrap(func) -> Claim:
        c = Claim(id, statement, func, status, correction, method, budget, func.__module__, tuple(uses))
        if register:
            if id in _REGISTRY:
                raise ValueError(f"claim {id} registered twice ({_REGISTRY[id].section}, {c.section})")
            _REGISTRY[id] = c
        return c

    return wrap


#: Modules of this package that hold proof machinery, not claims.
ENGINE_MODULES = ("checker", "polynomials")


def _import_all() -> None:
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name not in ENGINE_MODULES and not info.name.startswith("_"):
            importlib.import_module(f"{__name__}.{info.name}")


def all_claims() -> list[Claim]:
    """Every registered claim (all modules of this package imported), sorted by id."""
    _import_all()
    return sorted(_REGISTRY.values(), key=lambda c: _sort_key(c.id))


def get(id: str) -> Claim:
    _import_all()
    return _REGISTRY[id]


def _sort_key(id: str):
    """Natural order: eq:4.2 < eq:4.10, numbers compared as numbers."""
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", id)]


def check(c: Claim) -> Result:
    """Run a claim's proof (and counterexample); never raises. A failure of any kind is FAILED."""
    t0 = time.perf_counter()
    cex = None
    try:
        with checker.counting() as count:
            c.proof()
        if c.status in (PROVEN, FALSE) and count.n == 0:
            raise checker.Undecided("the proof made no decisive check")
        if c.status == FALSE:
            if c.refutation is None:
                raise checker.Undecided("false-as-written but no counterexample registered")
            cex = c.refutation()
            if not isinstance(cex, checker.Counterexample):
                raise checker.Undecided("the counterexample must be built by a checker.refute_* helper")
        status, error = c.status, None
    except Exception as e:  # noqa: BLE001 - any failure is reported, never swallowed as proven
        status, error = FAILED, f"{type(e).__name__}: {e}"
        if not isinstance(e, (checker.Refuted, checker.Undecided)):
            error += "\n" + traceback.format_exc(limit=3)
    seconds = time.perf_counter() - t0
    if status != FAILED and seconds > LIMIT:
        status, error = FAILED, f"took {seconds:.2f} s, over the limit of {LIMIT} s"
    return Result(c, status, seconds, str(cex) if cex is not None else None, error)


def check_all(claims=None) -> list[Result]:
    """Check every claim; a claim whose lemma (``uses``) failed or is missing fails too."""
    results = [check(c) for c in (all_claims() if claims is None else claims)]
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
                                    f"rests on failed or missing claim(s) {bad}")
                by_id[r.claim.id] = results[i]
                changed = True
    return results


__all__ = ["claim", "Claim", "Result", "all_claims", "get", "check", "check_all", "checker",
           "PROVEN", "FALSE", "DEFINITION", "FAILED", "LIMIT"]
