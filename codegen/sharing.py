"""What SymPy's CSE leaves on the table: parts of products and sums used more than once.

``sympy.cse`` shares whole subexpressions. It misses a product that is part of another product,
such as ``2 t5 t9`` inside ``2 t5 t9 w1 w2`` when ``t10 = 2 t5 t9`` is already a temporary, and it
misses a sum used negated in one place and plain in another, such as ``-a - b + c`` and
``a + b``. This pass finds those. Each time, it takes the pair of factors, or of terms with the
same relative sign, that occurs most often across all the straight-line code. If the pair occurs
twice or more, it becomes a new temporary, and every occurrence is rewritten to use it. Each
rewrite saves one operation per occurrence less the one the temporary costs. The pass repeats
until no pair repeats.

Only identities are used: a·b·c = (a·b)·c, and a + b + c = (a + b) + c with a sign factored out. So
the values are unchanged, and the rounding changes only by the new association. The backend
tests compare every kernel with its unlowered SymPy expression, and the accuracy benchmark
measures it in ulp.
"""
from __future__ import annotations

import functools
from collections import Counter

import sympy as sp

_key = sp.default_sort_key


def _signed(t: sp.Expr) -> tuple[int, sp.Expr]:
    return (-1, -t) if t.could_extract_minus_sign() else (1, t)


def _factors(e: sp.Mul) -> tuple[int, list[sp.Expr]]:
    """A product as (sign, factors); a numeric coefficient other than ±1 is a factor too."""
    c, rest = e.as_coeff_Mul()
    fs = list(sp.Mul.make_args(rest))
    if abs(c) != 1:
        fs.append(abs(c))
    return (-1 if c < 0 else 1), fs


def _occurrences(e: sp.Expr, out: list) -> None:
    if e.is_Atom:
        return
    if isinstance(e, (sp.Add, sp.Mul)):
        out.append(e)
    for a in e.args:
        _occurrences(a, out)


@functools.lru_cache(maxsize=1 << 16)
def _pairs(e: sp.Expr) -> frozenset:
    """The pairs a rewrite could share: ("mul", a, b) or ("add", a, b, relative sign). Cached: most
    expressions are unchanged from one round of :func:`share_pairs` to the next."""
    if isinstance(e, sp.Mul):
        fs = sorted(_factors(e)[1], key=_key)
        return frozenset(("mul", fs[i], fs[j]) for i in range(len(fs)) for j in range(i + 1, len(fs)))
    ts = sorted((_signed(t) for t in e.args), key=lambda st: _key(st[1]))
    return frozenset(("add", ts[i][1], ts[j][1], ts[i][0] * ts[j][0])
                     for i in range(len(ts)) for j in range(i + 1, len(ts)))


def _rewrite(e: sp.Expr, pair: tuple, s: sp.Symbol) -> sp.Expr:
    """``e`` with every occurrence of ``pair`` replaced by the symbol ``s`` (bottom up)."""
    if e.is_Atom:
        return e
    args = [_rewrite(a, pair, s) for a in e.args]
    if any(x is not y for x, y in zip(args, e.args)):
        e = e.func(*args)
    if pair[0] == "mul" and isinstance(e, sp.Mul):
        sign, fs = _factors(e)
        _, a, b = pair
        if a in fs:
            fs.remove(a)
            if b in fs:
                fs.remove(b)
                return sign * sp.Mul(*fs, s)
    elif pair[0] == "add" and isinstance(e, sp.Add):
        _, a, b, rel = pair
        ts = [_signed(t) for t in e.args]
        ia = next((i for i, (_, t) in enumerate(ts) if t == a), None)
        ib = next((i for i, (_, t) in enumerate(ts) if t == b and i != ia), None)
        if ia is not None and ib is not None and ts[ia][0] * ts[ib][0] == rel:
            # sa·a + sb·b = sa·(a + sa·sb·b) = sa·s
            rest = [sg * t for i, (sg, t) in enumerate(ts) if i not in (ia, ib)]
            return sp.Add(*rest, ts[ia][0] * s)
    return e


def share_pairs(temps, outputs, name: str = "sg_t"):
    """Rewrite the temporaries and outputs of CSE'd code so that no pair of factors and no pair
    of terms occurs twice. Returns (temporaries in dependency order, renamed ``name0``,
    ``name1``, …; outputs)."""
    defs = dict(temps)
    order = [s for s, _ in temps]
    outs = list(outputs)
    fresh = sp.numbered_symbols("sg_share", real=True)
    while True:
        occ: list = []
        for e in list(defs.values()) + outs:
            _occurrences(e, occ)
        counts = Counter(p for e in occ for p in _pairs(e))
        repeated = [p for p, c in counts.items() if c >= 2]
        if not repeated:
            break
        # most occurrences first, then a fixed order: the output must not depend on hashing
        pair = min(repeated, key=lambda p: (-counts[p], p[0], _key(p[1]), _key(p[2])))
        s = next(fresh)
        defs = {k: _rewrite(v, pair, s) for k, v in defs.items()}
        outs = [_rewrite(o, pair, s) for o in outs]
        defs[s] = pair[1] * pair[2] if pair[0] == "mul" else pair[1] + pair[3] * pair[2]
        order.append(s)
        # a temporary that became a bare symbol or number is an alias: substitute it away
        for k in [k for k, v in defs.items() if v.is_Symbol or v.is_Number]:
            v = defs.pop(k)
            defs = {kk: vv.xreplace({k: v}) for kk, vv in defs.items()}
            outs = [o.xreplace({k: v}) for o in outs]
    placed: list[sp.Symbol] = []
    seen: set = set()

    def place(x):
        if x in seen or x not in defs:
            return
        seen.add(x)
        for f in sorted(defs[x].free_symbols, key=_key):
            place(f)
        placed.append(x)

    for x in order:
        place(x)
    names = dict(zip(placed, sp.numbered_symbols(name, real=True)))
    new_temps = tuple((names[x], defs[x].xreplace(names)) for x in placed)
    return new_temps, [o.xreplace(names) for o in outs]
