"""Decisive checks for proofs and exact refutations for counterexamples.

Proofs: :func:`require_zero` decides a rational-function identity exactly (the numerator of the
combined fraction expands to 0); when it does not hold it looks for exact rational values of the
symbols at which the expression is non-zero and raises :class:`Refuted` with that witness, so a
wrong claim fails loudly. :func:`require_zero_modulo` decides a polynomial identity on a variety
(c² + s² = 1, |q|² = 1) by the remainder modulo a Gröbner basis. Numbers are never a proof.

Refutations of a statement as printed: :func:`refute_equal` and :func:`refute_zero` verify with
exact arithmetic that it fails at the given numbers (an :class:`ExactCounterexample`); :func:`refute`
states an exactly decided structural fact that contradicts it, a shape or type argument (a
:class:`TypeArgument`: a 2×2 matrix is not in SO(3), a product of two columns is undefined). The two
are reported under their own names: a type argument is not called a counterexample.

Dependencies: :func:`statement_of` registers a function as (part of) a claim's statement or proof;
while a proof runs inside :func:`counting`, every call of such a function of another claim is
recorded (``count.claims``), so that a proof which relies on a claim it does not declare in
``uses`` is caught.
"""
from __future__ import annotations

import contextlib
import functools

import sympy as sp
from sympy.polys.matrices import DomainMatrix


class Refuted(AssertionError):
    """The identity is false (with a witness where one was found)."""


class Undecided(AssertionError):
    """The check could not settle the identity (never counted as proven)."""


class Counterexample(str):
    """The text of a verified refutation of a statement as printed (one of the two kinds below)."""


class ExactCounterexample(Counterexample):
    """Exact numbers at which the printed statement fails, verified with exact arithmetic."""


class TypeArgument(Counterexample):
    """An exactly decided fact of shape or type that the printed statement contradicts."""


class _Count:
    def __init__(self) -> None:
        self.n = 0  # decisive checks made
        self.claims: set[str] = set()  # claims whose statement functions were called
        self.base = len(_ACTIVE)  # statement functions running when counting began


_COUNTERS: list[_Count] = []
#: The claims whose statement functions are running, outermost first.
_ACTIVE: list[str] = []


@contextlib.contextmanager
def counting():
    """Count the decisive checks a proof makes (a proof that checks nothing is not a proof), and
    record the claims whose :func:`statement_of` functions it calls."""
    c = _Count()
    _COUNTERS.append(c)
    try:
        yield c
    finally:
        _COUNTERS.remove(c)


def _counted() -> None:
    for c in _COUNTERS:
        c.n += 1


def statement_of(claim_id: str):
    """Decorator: ``func`` proves or builds (part of) claim ``claim_id``'s statement. A proof that
    calls it relies on that claim, and must name it in ``uses`` (every claim's proof and
    counterexample are registered so by the registry; helpers shared between proofs by this)."""
    def wrap(func):
        @functools.wraps(func)
        def recorded(*args, **kwargs):
            for c in _COUNTERS:
                # a call made inside another claim's statement function is that claim's reliance, not
                # this proof's (the proof names the other claim, which names its own)
                if len(set(_ACTIVE[c.base:])) <= 1:
                    c.claims.add(claim_id)
            _ACTIVE.append(claim_id)
            try:
                return func(*args, **kwargs)
            finally:
                _ACTIVE.pop()
        recorded.statement_of = claim_id
        return recorded
    return wrap


def _entries(x):
    if isinstance(x, sp.MatrixBase):
        return [(f"[{i},{j}]", x[i, j]) for i in range(x.rows) for j in range(x.cols)]
    return [("", sp.sympify(x))]


def numerator(e: sp.Expr) -> sp.Expr:
    """The expanded numerator of ``e`` written as one fraction."""
    return sp.expand(sp.numer(sp.together(e)))


_VALUES = [sp.Integer(v) for v in (1, 2, -1, 3, -2)] + [sp.Rational(1, 2), sp.Rational(-3, 2)]


def witness(e: sp.Expr, tries: int = 24):
    """Exact rational values of the free symbols at which ``e`` is defined and non-zero, or None."""
    syms = sorted(e.free_symbols, key=lambda s: s.name)
    if not syms:
        return {} if sp.simplify(e) != 0 else None
    for k in range(tries):
        vals = {s: _VALUES[(k + 3 * i + (i * i) * (k // len(_VALUES))) % len(_VALUES)]
                for i, s in enumerate(syms)}
        try:
            v = sp.simplify(e.subs(vals))
        except ZeroDivisionError:
            continue
        if v.has(sp.zoo, sp.nan, sp.oo) or v == 0:
            continue
        return vals
    return None


def require_zero(x, what: str = "") -> None:
    """Decide that ``x`` (expression or matrix, rational in its symbols) is identically zero."""
    _counted()
    for where, e in _entries(x):
        if numerator(e) == 0:
            continue
        w = witness(e)
        if w is not None:
            raise Refuted(f"{what}{where}: not identically zero; at {w} it is {sp.simplify(e.subs(w))}")
        raise Undecided(f"{what}{where}: could not decide {e}")


def require_equal(a, b, what: str = "") -> None:
    """Decide ``a == b`` identically (matrices of equal shape, or expressions)."""
    if isinstance(a, sp.MatrixBase) or isinstance(b, sp.MatrixBase):
        if a.shape != b.shape:
            _counted()
            raise Refuted(f"{what}: shapes {a.shape} and {b.shape} differ")
        if a == b:  # identical expressions (e.g. two canonical forms from :func:`prod`)
            _counted()
            return
    require_zero(a - b, what)


def require_zero_modulo(x, constraints, gens, what: str = "", points=()) -> None:
    """Decide that ``x`` vanishes on the variety ``constraints = 0``: the numerator's remainder
    modulo a Gröbner basis of the constraints is zero (decisive for the prime ideals used here:
    c² + s² − 1, |q|² − 1). ``points`` are exact points of the variety tried as witnesses."""
    _counted()
    G = sp.groebner(list(constraints), *gens, order="grevlex")
    for where, e in _entries(x):
        num = numerator(e)
        if num == 0:
            continue
        _, r = sp.reduced(num, list(G.exprs), *gens, order="grevlex")
        if sp.expand(r) == 0:
            continue
        for pt in points:
            others = sorted(e.free_symbols - set(pt), key=lambda s: s.name)
            for k in range(6):
                vals = dict(pt)
                vals.update({s: _VALUES[(k + i) % len(_VALUES)] for i, s in enumerate(others)})
                v = sp.simplify(e.subs(vals))
                if v != 0 and not v.has(sp.zoo, sp.nan):
                    raise Refuted(f"{what}{where}: false; at {vals} it is {v}")
        raise Refuted(f"{what}{where}: remainder modulo {constraints} is {r}, not 0")


def require_equal_polynomials(lhs, rhs, what: str = "") -> None:
    """Decide lhs = rhs for two matrices of exact polynomials (DomainMatrix over one polynomial
    ring, e.g. of :class:`.polynomials.Polynomials`): sparse polynomials over QQ are canonical (a dict
    of monomials to nonzero rationals), so the identity holds iff they are equal — the same decision
    as :func:`require_equal`'s comparison of canonical forms, without writing large polynomials back
    as SymPy expressions. When they differ, :func:`require_equal` on the SymPy forms refutes with a
    witness."""
    if lhs.shape == rhs.shape and lhs.domain == rhs.domain and lhs == rhs:
        _counted()
        return
    require_equal(lhs.to_Matrix(), rhs.to_Matrix(), what)


def require(condition: bool, what: str) -> None:
    """A structural fact decided exactly (a shape, membership of a finite set, a Boolean)."""
    _counted()
    if condition is not True:
        raise Refuted(what)


def _is_exact(x) -> bool:
    return not any(isinstance(a, sp.Float) for a in sp.preorder_traversal(x))


def _nonzero_exact(d) -> bool:
    if d.free_symbols:
        raise Undecided(f"a counterexample must be numbers, not {d}")
    if not _is_exact(d):
        raise Undecided(f"a counterexample must be exact, not {d}")
    return sp.simplify(d) != 0


def refute_equal(printed, correct, description: str) -> Counterexample:
    """Verify exactly that ``printed`` (the statement as printed, evaluated at numbers) differs
    from ``correct`` (the true value at the same numbers); return the counterexample text (a
    :class:`TypeArgument` when the two differ in shape)."""
    _counted()
    if isinstance(printed, sp.MatrixBase) and isinstance(correct, sp.MatrixBase):
        if printed.shape != correct.shape:
            return TypeArgument(description + f" (shapes {printed.shape} and {correct.shape} differ)")
        diff = [printed[i] - correct[i] for i in range(len(printed))]
    else:
        diff = [sp.sympify(printed) - sp.sympify(correct)]
    if not any(_nonzero_exact(d) for d in diff):
        raise Undecided(f"the counterexample does not refute: both sides equal {printed}")
    return ExactCounterexample(f"{description} The printed form gives ${tex(printed)}$, "
                               f"the true value is ${tex(correct)}$.")


def refute_zero(expr, description: str) -> Counterexample:
    """Verify exactly that ``expr``, which the printed statement says is zero, is not."""
    _counted()
    entries = [e for _, e in _entries(expr)]
    if not any(_nonzero_exact(e) for e in entries):
        raise Undecided(f"the counterexample does not refute: {expr} is zero")
    return ExactCounterexample(f"{description} It is ${tex(expr)}$, not zero.")


def refute(condition: bool, description: str) -> TypeArgument:
    """A shape or type argument against a printed statement (a shape, a set against an element, a
    group against a vector space): ``condition`` is the exactly decided fact that contradicts it."""
    _counted()
    if condition is not True:
        raise Undecided(f"the argument does not refute: {description}")
    return TypeArgument(description)


def canon(x):
    """Each entry as one cancelled fraction (the same function, a canonical form): keeps products of
    rational rotations small, so long chains stay fast. Sound: it never changes a value."""
    if isinstance(x, sp.MatrixBase):
        return prod(x)
    return prod(sp.Matrix([[x]]))[0, 0]


def prod(*factors):
    """The exact product of matrices, computed in a polynomial ring or field of rational functions
    over QQ (sparse polynomial arithmetic, every entry kept cancelled); returned as a SymPy matrix."""
    factors = [f if isinstance(f, sp.MatrixBase) else sp.Matrix([[f]]) for f in factors]
    dms = [DomainMatrix.from_list_sympy(*m.shape, m.tolist()) for m in factors]
    out = dms[0]
    for d in dms[1:]:
        out, d = out.unify(d)
        out = out * d
    return out.to_Matrix()


def det(M: sp.Matrix) -> sp.Expr:
    """The exact determinant, computed over the matrix's polynomial ring or rational-function field."""
    d = DomainMatrix.from_list_sympy(*M.shape, M.tolist())
    return d.domain.to_sympy(d.det())


def tex(x) -> str:
    """LaTeX of a SymPy object, matrices with parentheses (the chapter's style); a column of more
    than three entries as a transposed row, so that it reads on one line."""
    if isinstance(x, sp.MatrixBase) and x.cols == 1 and x.rows > 3:
        return sp.latex(x.T, mat_delim="(") + r"^\top"
    return sp.latex(x, mat_delim="(")


def is_skew(M: sp.Matrix) -> sp.Matrix:
    """M + Mᵀ, zero exactly when M is skew-symmetric (M ∈ so(3))."""
    return M + M.T


def in_se3_algebra(M: sp.Matrix) -> sp.Matrix:
    """The residual of M ∈ se(3) (eq. 4.6): the skew test of the rotation block and the last row,
    stacked; zero exactly when M = [[Ω, v], [0, 0]] with Ω ∈ so(3)."""
    return sp.Matrix(list(is_skew(M[:3, :3])) + list(M[3, :]))


__all__ = ["Refuted", "Undecided", "Counterexample", "ExactCounterexample", "TypeArgument", "counting",
           "statement_of", "numerator", "witness",
           "require_zero", "require_equal", "require_equal_polynomials", "require_zero_modulo", "require", "refute_equal",
           "refute_zero", "refute", "canon", "prod", "det", "tex", "is_skew", "in_se3_algebra"]
