"""The order of evaluation, decided once by the lowering: every sum and every product a binary tree.

Floating-point + and × are commutative but not associative, so the value of ``a + b + c`` depends
on how it is grouped, and the backends agree bitwise only if they group alike. The lowering's last
step (:func:`associate`) therefore writes every sum and product of the lowered code as binary
nodes (unevaluated ``Add``/``Mul`` of two arguments), by one rule:

- a sum is (the positive terms) − (the negated negative terms), each half a balanced tree, the
  terms in SymPy's print order. C evaluates ``a + b + c - d - e - f`` as one dependency chain of
  five additions, which a C compiler may not reassociate without -ffast-math;
  ``(a + b) + c - (d + (e + f))`` has the same operations and a chain about half as long, so the
  additions of a row of ṘRᵀ − (ṘRᵀ)ᵀ overlap. A sum of negative terms only is −t₁ − (t₂ + …).
- a product is sign · (c · f1 · … · fn) / (g1 · … · gm): a rational or float coefficient c first,
  then the factors in SymPy's print order, folded left; the factors with a negative exponent form
  the denominator, folded left too, and divide once. A coefficient −1 is a negation.
- x**n for an integer n > 1 is x·x·…·x folded left, x**−n is 1/(x·…·x); √x and 1/√x stay calls.

A negation is exact, so where a sign sits (−(a·b), (−a)·b, a − b or a + (−b)) does not change a
value. The printers (C, NumPy, CasADi) only spell these nodes (:class:`Spelling`, and the CasADi
source printer): ``a − b`` for a sum with a negated operand, ``a/g`` for a product with a
reciprocal, parentheses where their language's left-to-right parsing would group otherwise. They
add no reassociation, so the backends compute the same floating-point operations in the same
order, and :func:`~screwgen.codegen.lowering.count_ops` counts exactly what each of them prints.

A numeric constant subexpression (√2/2) is left as SymPy holds it: each printer spells it as one
literal or a compile-time constant.
"""
from __future__ import annotations

import functools

import sympy as sp
from sympy.printing.precedence import PRECEDENCE, precedence

_ADD, _MUL, _ATOM = PRECEDENCE["Add"], PRECEDENCE["Mul"], PRECEDENCE["Atom"]


def add(a: sp.Expr, b: sp.Expr) -> sp.Add:
    return sp.Add(a, b, evaluate=False)


def mul(a: sp.Expr, b: sp.Expr) -> sp.Mul:
    return sp.Mul(a, b, evaluate=False)


def neg(a: sp.Expr) -> sp.Mul:
    """−a, a node of its own (an exact operation, free inside a subtraction)."""
    return sp.Mul(sp.S.NegativeOne, a, evaluate=False)


def reciprocal(a: sp.Expr) -> sp.Pow:
    return sp.Pow(a, sp.S.NegativeOne, evaluate=False)


def negative(t: sp.Expr) -> bool:
    """Whether the term ``t`` of a sum is negative (subtracted): a product by its coefficient's
    sign, without building −t (SymPy's ``could_extract_minus_sign`` of a product compares it
    with its negation), anything else as SymPy says."""
    if t.is_Mul:
        c = t.args[0]
        return c.is_Number and negative_number(c)
    if t.is_Number:
        return negative_number(t)
    return t.could_extract_minus_sign()


def negative_number(c: sp.Number) -> bool:
    """``c.is_extended_negative`` of a number, read off a Float's or Rational's value for those
    (SymPy's assumptions deduce every fact of a new number on its first question)."""
    t = type(c)
    if t is sp.Float:
        sign, man, exp, _ = c._mpf_
        if man or not exp:  # finite (zero included): its sign bit, zero not negative
            return bool(sign and man)
    elif isinstance(c, sp.Rational):
        return c.p < 0
    return bool(c.is_extended_negative)


def is_neg(e: sp.Expr) -> bool:
    """Whether ``e`` is a negation node −a."""
    return e.is_Mul and len(e.args) == 2 and e.args[0] is sp.S.NegativeOne


def is_reciprocal(e: sp.Expr) -> bool:
    return e.is_Pow and e.args[1] is sp.S.NegativeOne


def balanced(items: list[sp.Expr], op) -> sp.Expr:
    """``items`` combined by the binary ``op`` as a balanced tree (the left half one larger)."""
    if len(items) == 1:
        return items[0]
    half = (len(items) + 1) // 2
    return op(balanced(items[:half], op), balanced(items[half:], op))


def fold(items: list[sp.Expr], op) -> sp.Expr:
    out = items[0]
    for x in items[1:]:
        out = op(out, x)
    return out


@functools.lru_cache(maxsize=1 << 16)
def _ordered_terms(e: sp.Add) -> tuple[sp.Expr, ...]:
    return tuple(e.as_ordered_terms())


@functools.lru_cache(maxsize=1 << 16)
def _ordered_factors(e: sp.Mul) -> tuple[sp.Expr, ...]:
    return tuple(f for f in e.as_ordered_factors() if not f.is_Number)


class _Associate:
    """One walk over a kernel's code: each distinct subexpression rewritten once, bottom up."""

    def __init__(self, names: dict | None = None):
        self.memo: dict = dict(names or {})
        #: bases of integer powers that are not atoms, named before the code that reads them
        #: (b**2 is b*b: the base computed once, as the count of b**2 assumes)
        self.bases: list = []
        self._base_names: dict = {}

    def __call__(self, root: sp.Expr) -> sp.Expr:
        memo = self.memo
        stack = [root]
        while stack:
            x = stack[-1]
            if x in memo:
                stack.pop()
                continue
            if x.is_Atom or x.is_number:
                memo[x] = x
                stack.pop()
                continue
            todo = [a for a in self._parts(x) if a not in memo]
            if todo:
                stack.extend(todo)
                continue
            stack.pop()
            memo[x] = self._node(x)
        return memo[root]

    @staticmethod
    def _parts(x: sp.Expr) -> list:
        """The subexpressions whose rewritten forms ``x``'s own node is built from: a product's
        factors (a factor b**-k by its base, for the denominator), a sum's terms (a negative
        product term by its factors, for its negation), a power's base."""
        if isinstance(x, sp.Pow):
            b, e = x.args
            return [b] if e.is_Rational else [b, e]
        if isinstance(x, sp.Mul):
            return _factor_parts(x)
        if isinstance(x, sp.Add):
            return [p for t in x.args
                    for p in (_factor_parts(t) if t.is_Mul and negative(t) else [t])]
        return list(x.args)

    def _node(self, x: sp.Expr) -> sp.Expr:
        m = self.memo
        if isinstance(x, sp.Add):
            pos, negs = [], []
            for t in _ordered_terms(x):
                if negative(t):
                    negs.append(-t if t.is_Number else self._product(t, -1))
                else:
                    pos.append(m[t])
            if not negs:
                return balanced(pos, add)
            if not pos:  # −t₁ − (t₂ + …): the negation on a term, as a C compiler can share it
                return neg(negs[0]) if len(negs) == 1 else add(neg(negs[0]), neg(balanced(negs[1:], add)))
            return add(balanced(pos, add), neg(balanced(negs, add)))
        if isinstance(x, sp.Mul):
            return self._product(x, 1)
        if isinstance(x, sp.Pow):
            return self._power(m[x.args[0]], x.args[1])
        args = [m[a] for a in x.args]
        if all(a is b for a, b in zip(args, x.args)):
            return x
        try:
            return x.func(*args, evaluate=False)
        except TypeError:
            return x.func(*args)

    def _power(self, b: sp.Expr, e: sp.Expr) -> sp.Expr:
        if e.is_Integer:
            n = int(e)
            if abs(n) > 1 and not (b.is_Atom or b.is_number):
                if b not in self._base_names:
                    self._base_names[b] = sp.Symbol(f"sg_pow{len(self._base_names)}", real=True)
                    self.bases.append((self._base_names[b], b))
                b = self._base_names[b]
            p = fold([b] * abs(n), mul)
            return p if n > 0 else reciprocal(p)
        if e == sp.Rational(1, 2):
            return sp.Pow(b, e, evaluate=False)
        if e == -sp.Rational(1, 2):
            return reciprocal(sp.Pow(b, sp.S.Half, evaluate=False))
        return sp.Pow(b, self.memo.get(e, e), evaluate=False)

    def _product(self, x: sp.Mul, sign: int) -> sp.Expr:
        """``sign``·``x`` as coefficient, numerator fold, one division, and a negation if −1."""
        c, _ = x.as_coeff_Mul()
        c = sign * c
        num, den = [], []
        for f in _ordered_factors(x):
            if f.is_Pow and f.args[1].is_Rational and f.args[1].is_negative:
                den.append(self._power(self.memo[f.args[0]], -f.args[1]))
            else:
                num.append(self.memo[f])
        if c != 1 and c != -1:
            num.insert(0, c)
        out = fold(num, mul) if num else None
        if den:
            d = reciprocal(fold(den, mul)) if out is None else None
            out = d if out is None else _divide(out, fold(den, mul))
        return neg(out) if c == -1 else out


def _factor_parts(x: sp.Mul) -> list:
    return [f.args[0] if f.is_Pow and f.args[1].is_Rational and f.args[1].is_negative else f
            for f in x.args]


def _divide(a: sp.Expr, b: sp.Expr) -> sp.Mul:
    return mul(a, reciprocal(b))


def associate(temps, exprs, names: dict | None = None):
    """(temporaries, expressions) of lowered code with every sum and product a binary tree by
    the module's rule; ``names`` renames symbols on the way (old -> new)."""
    walk = _Associate(names)
    out_temps: list = []
    for s, e in temps:
        e = walk(e)
        out_temps += walk.bases
        walk.bases = []
        out_temps.append((walk.memo.get(s, s), e))
    out = [walk(e) for e in exprs]
    return tuple(out_temps + walk.bases), out


def binary(e: sp.Expr) -> bool:
    """Whether every sum and product in ``e`` is a binary node and every integer power a
    reciprocal (what :func:`associate` makes)."""
    for x in sp.preorder_traversal(e):
        if x.is_number:
            continue
        if isinstance(x, (sp.Add, sp.Mul)) and len(x.args) != 2:
            return False
        if isinstance(x, sp.Pow) and x.args[1].is_Integer and x.args[1] != -1:
            return False
    return True


def _precedence(e: sp.Expr) -> int:
    """SymPy's ``precedence`` of ``e``, without its cost for the lowered form's nodes: a product's
    is Add's when its first factor is a negative number (SymPy asks ``could_extract_minus_sign``,
    which builds −e), else Mul's."""
    t = type(e)
    if t is sp.Symbol:
        return _ATOM
    if t is sp.Add:
        return _ADD
    if t is sp.Mul and not any(isinstance(a, sp.Function) and hasattr(a, "precedence") for a in e.args):
        c = e.args[0]
        return _ADD if c.is_Number and c.is_extended_negative else _MUL
    return precedence(e)


@functools.lru_cache(maxsize=None)
def _direct(printer: type, printmethod: str, node: type):
    """The method SymPy's ``Printer._print`` dispatches a ``node`` to first, when that is the
    one named after the node's own class (``_print_Add`` for Add) and nothing precedes it (the
    node prints itself through the printer's ``printmethod``, or is an undefined function, which
    SymPy dispatches by its base classes): else None, and SymPy's own dispatch is used."""
    from sympy.core.function import AppliedUndef, UndefinedFunction
    if not issubclass(node, sp.Basic) or issubclass(node, (AppliedUndef, UndefinedFunction)):
        return None
    if printmethod and hasattr(node, printmethod):
        return None
    return getattr(printer, "_print_" + node.__name__, None)


class _SymPysDoprint(Exception):
    """An expression that SymPy's ``doprint`` rewrites before printing (it has an ``re`` node)."""


#: numbers as each kind of printer spells them
_NUMBERS: dict = {}


class Spelling:
    """Printer mixin (C, NumPy): a binary sum or product as its language writes it, grouped as
    the node says. ``a − b`` for a sum with a negated operand, ``a/g`` for a product whose right
    operand is a reciprocal; the right operand of + − × / parenthesised unless it binds tighter,
    since these languages group left to right.

    Printing is SymPy's dispatch, taken faster (a robot's code has some 10⁵ nodes per backend): a
    node goes straight to the ``_print_<its class>`` method SymPy's own dispatch would choose
    first (:func:`_direct`), and a symbol or number, which prints the same wherever it occurs
    (inside an expression or at the top level: SymPy's Float prints its trailing zeros only at
    the top), is printed once (SymPy prints a Float through mpmath)."""

    def doprint(self, expr, assign_to=None):
        """SymPy's ``CodePrinter.doprint`` for an expression without ``assign_to``, less its walk
        over the expression for ``re`` nodes (which it rewrites): an expression that has one, or
        prints anything SymPy lists as unsupported or as a number constant to declare, is
        printed again by SymPy's own ``doprint``, so the text is SymPy's in every case."""
        if assign_to is not None or not isinstance(expr, sp.Basic) or not self._settings.get("human"):
            return super().doprint(expr, assign_to)
        self._not_supported = set()
        self._number_symbols = set()
        outer, self._lean = getattr(self, "_lean", False), True
        try:
            text = self._print(expr)
        except _SymPysDoprint:
            text = None
        finally:
            self._lean = outer
        if text is None or self._not_supported or self._number_symbols:
            return super().doprint(expr)
        return "\n".join(self._format_code(text.splitlines()))

    def _print(self, expr, **kwargs):
        if kwargs:
            return super()._print(expr, **kwargs)
        if isinstance(expr, sp.re) and getattr(self, "_lean", False):
            raise _SymPysDoprint
        if getattr(expr, "is_Atom", False):
            if expr.is_Number:  # the same text in every kernel a printer of this kind prints
                atoms = _NUMBERS
                key = (type(self), self.literal_kind(), type(expr), expr, self._print_level > 0)
            else:
                try:
                    atoms = self._atoms
                except AttributeError:
                    atoms = self._atoms = {}
                key = (type(expr), expr, self._print_level > 0)
            text = atoms.get(key)
            if text is None:
                if len(atoms) > 1 << 16:
                    atoms.clear()
                text = atoms[key] = super()._print(expr)
            return text
        method = _direct(type(self), self.printmethod, type(expr))
        if method is None:
            return super()._print(expr)
        self._print_level += 1
        try:
            return method(self, expr)
        finally:
            self._print_level -= 1

    def literal_kind(self):
        """What, besides its class, decides how this printer spells a number (C: the precision)."""
        return None

    def _operand(self, e: sp.Expr, level: int, right: bool) -> str:
        """``e`` printed as an operand of an operator of precedence ``level``: parenthesised when
        it binds less tightly, or as tightly on the right (these languages group left to right);
        a negation binds tighter than any binary operator on the left (−a·b is (−a)·b, the same
        value as −(a·b)), and a rational constant p/q is one parenthesised operand of × and /."""
        text = self._print(e)
        if e.is_Rational and "/" in text and level == _MUL and not (text.startswith("(") and text.endswith(")")):
            return f"({text})"
        p = _precedence(e)
        if is_neg(e) or (e.is_Number and e.is_negative):
            p = _ADD if right else level
        if p < level or (right and p == level):
            return f"({text})"
        return text

    def _print_Add(self, expr, order=None):
        if len(expr.args) != 2 or expr.is_number:
            return super()._print_Add(expr, order=order)
        a, b = expr.args
        if is_neg(a) and not is_neg(b):
            a, b = b, a
        if is_neg(b):
            return f"{self._operand(a, _ADD, False)} - {self._operand(b.args[1], _ADD, True)}"
        return f"{self._operand(a, _ADD, False)} + {self._operand(b, _ADD, True)}"

    def _print_Mul(self, expr):
        if len(expr.args) != 2 or expr.is_number:
            return super()._print_Mul(expr)
        a, b = expr.args
        if a is sp.S.NegativeOne:
            text = self._operand(b, _MUL, False)
            return f"-({text})" if text.startswith("-") else f"-{text}"
        if is_reciprocal(a) and not is_reciprocal(b):
            a, b = b, a
        if is_reciprocal(b):
            return f"{self._operand(a, _MUL, False)}/{self._operand(b.args[0], _MUL, True)}"
        return f"{self._operand(a, _MUL, False)}*{self._operand(b, _MUL, True)}"
