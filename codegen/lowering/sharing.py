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

Scale: a robot's kernels have thousands of temporaries and hundreds of rounds, so the counts are
kept in an index (:class:`_PairIndex`) rather than recounted over all the code each round: a
round touches only the expressions that hold the chosen pair (or the temporary substituted away),
and the most frequent pair comes off a heap. The choice is the one a full recount makes (most
occurrences, then kind and sort keys, then the first occurrence in the code's order).
"""
from __future__ import annotations

import functools
import heapq
from collections import Counter

import sympy as sp

from .order import negative
from .straightline import dependency_order, rename

_key = sp.default_sort_key


def _signed(t: sp.Expr) -> tuple[int, sp.Expr]:
    return (-1, -t) if negative(t) else (1, t)


def _factors(e: sp.Mul) -> tuple[int, list[sp.Expr]]:
    """A product as (sign, factors); a numeric coefficient other than ±1 is a factor too."""
    c, rest = e.as_coeff_Mul()
    fs = list(sp.Mul.make_args(rest))
    if abs(c) != 1:
        fs.append(abs(c))
    return (-1 if c < 0 else 1), fs


def _occurrences(e: sp.Expr, out: list) -> None:
    """Every sum and product in ``e``, in preorder, a repeated subtree once per occurrence."""
    stack = [e]
    while stack:
        x = stack.pop()
        if x.is_Atom:
            continue
        if isinstance(x, (sp.Add, sp.Mul)):
            out.append(x)
        stack.extend(reversed(x.args))


#: A sum or product of more operands than this offers no pairs: its pairs grow with the square of
#: its length and every rewrite recounts them (a twist J_s q̇ of a 300-joint chain is a sum of 600
#: products: minutes of pair sharing for nothing a robot kernel of a usual depth has).
PAIR_WIDTH = 24


@functools.lru_cache(maxsize=1 << 16)
def _pairs(e: sp.Expr) -> frozenset:
    """The pairs a rewrite could share: ("mul", a, b) or ("add", a, b, relative sign). Cached: most
    expressions are unchanged from one round of :func:`share_pairs` to the next."""
    if len(e.args) > PAIR_WIDTH:
        return frozenset()
    if isinstance(e, sp.Mul):
        fs = sorted(_factors(e)[1], key=_key)
        return frozenset(("mul", fs[i], fs[j]) for i in range(len(fs)) for j in range(i + 1, len(fs)))
    ts = sorted((_signed(t) for t in e.args), key=lambda st: _key(st[1]))
    return frozenset(("add", ts[i][1], ts[j][1], ts[i][0] * ts[j][0])
                     for i in range(len(ts)) for j in range(i + 1, len(ts)))


@functools.lru_cache(maxsize=1 << 14)
def _pair_counts(e: sp.Expr) -> Counter:
    """How often each pair occurs in ``e`` (all its sums and products). Shared: never mutated."""
    occ: list = []
    _occurrences(e, occ)
    return Counter(p for node in occ for p in _pairs(node))


@functools.lru_cache(maxsize=1 << 16)
def _subtrees(e: sp.Expr) -> frozenset:
    """The symbols and numbers anywhere in ``e`` (what an ``xreplace`` of a temporary can hit)."""
    atoms: set = set()
    seen: set = set()
    stack = [e]
    while stack:
        x = stack.pop()
        if x.is_Atom:
            atoms.add(x)
        elif x not in seen:
            seen.add(x)
            stack.extend(x.args)
    return frozenset(atoms)


def _rewrite(e: sp.Expr, pair: tuple, s: sp.Symbol) -> sp.Expr:
    """``e`` with every occurrence of ``pair`` replaced by the symbol ``s`` (bottom up); ``e``
    itself (the same object) where ``pair`` does not occur. Without recursion: each distinct
    subexpression is rewritten once."""
    done: dict = {}
    stack = [e]
    while stack:
        x = stack[-1]
        if x in done:
            stack.pop()
            continue
        if x.is_Atom:
            done[x] = x
            stack.pop()
            continue
        todo = [a for a in x.args if a not in done]
        if todo:
            stack.extend(todo)
            continue
        stack.pop()
        done[x] = _rewrite_node(x, [done[a] for a in x.args], pair, s)
    return done[e]


def _rewrite_node(e: sp.Expr, args: list, pair: tuple, s: sp.Symbol) -> sp.Expr:
    """``e`` with its arguments rewritten to ``args``, then ``pair`` in ``e`` itself replaced."""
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


class _PairIndex:
    """The straight-line code (temporaries' definitions and outputs, each an *entry*) with, kept
    current as entries change: every pair's total count, the entries each pair occurs in, the
    entries each symbol occurs in, and a heap of pairs by (−count, kind, sort keys).

    Entry keys are positions in the code's order: (0, i) for the i-th definition ever added (a
    definition removed leaves a gap), (1, i) for output i. A full recount walks the definitions in
    that order and then the outputs, so "first occurrence" is the least key, then the least
    position in the entry's preorder walk."""

    def __init__(self):
        self.expr: dict[tuple, sp.Expr] = {}
        self.counts: Counter = Counter()
        self.where: dict[tuple, set] = {}
        self.users: dict[sp.Expr, set] = {}
        self.heap: list = []
        self._sort_keys: dict[sp.Expr, tuple] = {}
        self._pushed = 0

    def _sort_key(self, e: sp.Expr):
        k = self._sort_keys.get(e)
        if k is None:
            k = self._sort_keys[e] = _key(e)
        return k

    def _rank(self, p: tuple) -> tuple:
        return (-self.counts[p], p[0], self._sort_key(p[1]), self._sort_key(p[2]))

    def _push(self, p: tuple) -> None:
        if self.counts[p] >= 2:
            self._pushed += 1
            heapq.heappush(self.heap, (self._rank(p), self._pushed, p))

    def set(self, key: tuple, e: sp.Expr | None) -> None:
        """Entry ``key`` becomes ``e`` (None: removed)."""
        old = self.expr.pop(key, None)
        changed: set = set()
        if old is not None:
            for p, c in _pair_counts(old).items():
                self.counts[p] -= c
                if not self.counts[p]:
                    del self.counts[p]
                self.where[p].discard(key)
                changed.add(p)
            for x in _subtrees(old):
                self.users[x].discard(key)
        if e is not None:
            self.expr[key] = e
            for p, c in _pair_counts(e).items():
                self.counts[p] += c
                self.where.setdefault(p, set()).add(key)
                changed.add(p)
            for x in _subtrees(e):
                self.users.setdefault(x, set()).add(key)
        for p in changed:
            self._push(p)

    def _first(self, p: tuple) -> tuple:
        """Where ``p`` first occurs in the code's order: (entry key, preorder position)."""
        key = min(self.where[p])
        occ: list = []
        _occurrences(self.expr[key], occ)
        return key, next(i for i, node in enumerate(occ) if p in _pairs(node))

    def most_frequent(self) -> tuple | None:
        """The pair a full recount picks (most occurrences, then kind and sort keys, then first
        occurrence), or None when no pair occurs twice."""
        best = None
        while self.heap:
            rank, _, p = self.heap[0]
            if self.counts.get(p, 0) < 2 or rank[0] != -self.counts[p]:
                heapq.heappop(self.heap)  # stale: the count changed since it was pushed
                continue
            best = rank
            break
        if best is None:
            return None
        # pairs that differ only in the relative sign of an "add" tie on the rank: a recount
        # takes the one it meets first (Counter keeps first-insertion order)
        tied = []
        while self.heap and self.heap[0][0] == best:
            _, _, p = heapq.heappop(self.heap)
            if self.counts.get(p, 0) >= 2 and self._rank(p) == best and p not in tied:
                tied.append(p)
        pick = min(tied, key=self._first) if len(tied) > 1 else tied[0]
        for p in tied:
            self._push(p)
        return pick


def share_pairs(temps, outputs, name: str = "sg_t"):
    """Rewrite the temporaries and outputs of CSE'd code so that no pair of factors and no pair
    of terms occurs twice. Returns (temporaries in dependency order, renamed ``name0``,
    ``name1``, …; outputs)."""
    order = [s for s, _ in temps]
    index = _PairIndex()
    key_of: dict[sp.Symbol, tuple] = {}  # a definition's entry key
    sym_of: dict[tuple, sp.Symbol] = {}
    aliases: set = set()  # definitions that are a bare symbol or number

    def set_def(sym, e):
        k = key_of[sym]
        index.set(k, e)
        (aliases.add if e is not None and (e.is_Symbol or e.is_Number) else aliases.discard)(k)

    for i, (s, e) in enumerate(temps):
        key_of[s], sym_of[(0, i)] = (0, i), s
        set_def(s, e)
    n_outs = len(outputs)
    for i, o in enumerate(outputs):
        index.set((1, i), o)
    fresh = sp.numbered_symbols("sg_share", real=True)
    added = len(temps)
    while True:
        pair = index.most_frequent()
        if pair is None:
            break
        s = next(fresh)
        for k in sorted(index.where[pair]):
            new = _rewrite(index.expr[k], pair, s)
            if k[0] == 0:
                set_def(sym_of[k], new)
            else:
                index.set(k, new)
        key_of[s], sym_of[(0, added)] = (0, added), s
        added += 1
        order.append(s)
        set_def(s, pair[1] * pair[2] if pair[0] == "mul" else pair[1] + pair[3] * pair[2])
        # a temporary that became a bare symbol or number is an alias: substitute it away (those
        # that are aliases now, in the code's order; one made by these substitutions waits for
        # the next round, as in a recount)
        for k in sorted(aliases):
            sym = sym_of[k]
            v = index.expr[k]
            set_def(sym, None)
            for u in sorted(index.users.get(sym, ())):
                new = index.expr[u].xreplace({sym: v})
                if u[0] == 0:
                    set_def(sym_of[u], new)
                else:
                    index.set(u, new)
    defs = {sym_of[k]: e for k, e in sorted(index.expr.items()) if k[0] == 0}
    outs = [index.expr[(1, i)] for i in range(n_outs)]
    # each definition after those it uses, in the order they were made
    return rename(dependency_order(defs, order), outs, name)
