"""Operations in emitted C/C++ source, by screwgen's own rule (``lowering.count_ops``) applied to
printed code, so that screwgen's generated C and a peer's C++ are counted alike.

The rule: each binary ``+ - * /`` and each math-function call counts 1; a negation counts 1,
except the leading one of a sum that also has a positive term (``-a*b + c*d`` is ``c*d - a*b``, an
exact rewrite the compiler may make); a sign before a numeric literal is part of the literal
(``-0.5*x`` is one multiplication); a ``*`` or ``/`` between two numeric literals is a constant
and free. Only assignments to a temporary (``const T name = ...``) or to an output element
(``out[3] = ...``, ``out(1, 2) = ...``) are counted; control flow is not parsed (no ternaries).
"""
from __future__ import annotations

import re

_NUM = r"(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?[fFlLuU]*"
_TOKEN = re.compile(rf"\s*(?:(?P<num>{_NUM})|(?P<id>[A-Za-z_][A-Za-z0-9_:]*)|(?P<op>[-+*/()\[\],]))")
_MATH = frozenset(("sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
                   "exp", "log", "log10", "log2", "log1p", "expm1", "pow", "cbrt", "hypot", "fabs", "abs",
                   "fmin", "fmax", "fma", "floor", "ceil", "round", "trunc", "fmod", "copysign", "min", "max"))
_ASSIGN = re.compile(
    r"^(?:const\s+(?:Scalar|double|float)\s+[A-Za-z_]\w*"           # a temporary
    r"|[A-Za-z_]\w*\s*(?:\[\s*\d+\s*\]|\(\s*\d+\s*(?:,\s*\d+\s*)?\)))"  # an output element
    r"\s*=\s*(?P<rhs>.+)$", re.DOTALL)


def function_body(source: str, name: str) -> str:
    """The text between the braces of the definition of function ``name`` in ``source``."""
    m = re.search(rf"\b{re.escape(name)}\s*\([^;{{]*\)\s*\{{", source)
    if not m:
        raise ValueError(f"no definition of {name}")
    depth, i = 1, m.end()
    while depth:
        c = source[i]
        depth += (c == "{") - (c == "}")
        i += 1
    return source[m.end():i - 1]


def _tokens(rhs: str) -> list[tuple[str, str]]:
    rhs = re.sub(r"static_cast<\s*\w+\s*>", "", rhs)
    toks, pos = [], 0
    while rhs[pos:].strip():
        m = _TOKEN.match(rhs, pos)
        if not m or m.end() == pos:
            raise ValueError(f"cannot tokenize {rhs[pos:pos + 20]!r} in {rhs!r}")
        pos = m.end()
        toks.append((m.lastgroup, m.group(m.lastgroup)))
    return toks


class _Ops:
    """Recursive-descent count over sum := term (±term)*, term := [-]factor (*|/ factor)*,
    factor := -factor | number | name | name(args) | name[args] | (sum)."""

    def __init__(self, toks):
        self.t, self.i = toks, 0

    def peek(self):
        return self.t[self.i][1] if self.i < len(self.t) else None

    def take(self):
        if self.i == len(self.t):
            raise ValueError("expression ends early")
        self.i += 1
        return self.t[self.i - 1]

    def literal_next(self) -> bool:
        """Whether a sign and then a numeric literal come next (-0.5: a negative literal)."""
        return self.i + 1 < len(self.t) and self.t[self.i + 1][0] == "num"

    def sum(self) -> int:
        neg = [False]
        if self.peek() in ("-", "+") and not self.literal_next():
            neg[0] = self.take()[1] == "-"
        ops = [self.term()]
        while self.peek() in ("+", "-"):
            neg.append(self.take()[1] == "-")
            ops.append(self.term())
        # screwgen's rule: one operation between consecutive terms, and a leading negation only
        # when every term is negative (-a + b is b - a; -a - b costs its negation)
        return len(ops) - 1 + (1 if all(neg) else 0) + sum(ops)

    def term(self) -> int:
        n, prev_num = self.factor()
        while self.peek() in ("*", "/"):
            self.take()
            f, is_num = self.factor()
            n += f + (0 if (prev_num and is_num) else 1)  # literal * literal: a compile-time constant
            prev_num = prev_num and is_num
        return n

    def factor(self) -> tuple[int, bool]:
        kind, tok = self.take()
        if (tok == "-" or tok == "+") and self.i < len(self.t) and self.t[self.i][0] == "num":
            self.take()
            return 0, True  # a signed literal is a constant
        if tok == "-" or tok == "+":
            f, _ = self.factor()
            return f + (tok == "-"), False
        if kind == "num":
            return 0, True
        if tok == "(":
            n = self.sum()
            if self.take()[1] != ")":
                raise ValueError("unbalanced parenthesis")
            return n, False
        if kind == "id":
            if self.peek() in ("(", "["):
                close = ")" if self.take()[1] == "(" else "]"
                args = []
                while self.peek() != close:
                    args.append(self.sum())
                    if self.peek() == ",":
                        self.take()
                self.take()
                call = tok.split("::")[-1] in _MATH
                return (1 if call else 0) + sum(args), False
            return 0, False
        raise ValueError(f"unexpected token {tok!r}")


def expression_ops(rhs: str) -> int:
    """Operations in one C/C++ expression, by screwgen's rule (``count_ops``): each binary
    + - * / and each math call 1; a leading negation of a sum 1 unless some term of that sum is
    positive (then it is a subtraction); any other negation 1; literal-only products and quotients
    (compile-time constants) free."""
    p = _Ops(_tokens(rhs))
    n = p.sum()
    if p.i != len(p.t):
        raise ValueError(f"trailing tokens in {rhs!r}")
    return n


def emitted_ops(source: str, name: str) -> int:
    """Operations in the body of function ``name`` of ``source``: the sum of ``expression_ops``
    over its assignments to temporaries and output elements (comments ignored)."""
    body = re.sub(r"//[^\n]*|/\*.*?\*/", "", function_body(source, name), flags=re.DOTALL)
    total = 0
    for stmt in body.split(";"):
        stmt = stmt.strip()
        # drop the control-flow prefixes SymForce emits (``if (X.data() != nullptr) {``, braces)
        stmt = re.sub(r"^(?:[{}]\s*|if\s*\([^)]*\)[^{]*\)?\s*\{\s*)+", "", stmt).strip()
        m = _ASSIGN.match(stmt)
        if m:
            total += expression_ops(m.group("rhs"))
    return total
