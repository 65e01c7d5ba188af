r"""(cos, sin) inputs: any robot kernel with q replaced by the cosine and sine of each revolute
coordinate, so that a controller computes them once per tick for all its kernels (the robot's
``cos_sin`` kernel, or its own trig pass) or reads them from an encoder that gives them.

A revolute coordinate q_k moves its joints only through cos θ and sin θ of their angles
θ = a q_k + b (eq. 4.5: Rodrigues' formula and, for a revolute joint, a translation without θ), and
for a ∈ {1, −1} the angle sum gives them in c_k = cos q_k and s_k = sin q_k
(:func:`screwgen.derivations.cos_sin.angle_sum`, claim ``chain:cos-sin``)::

    cos(a q_k + b) = cos b c_k − a sin b s_k,      sin(a q_k + b) = a cos b s_k + sin b c_k.

So the ``_cs`` variant of a kernel is the kernel's own derivation with every cosine and sine of
such an angle replaced by that combination of the inputs (a prismatic coordinate is its own entry,
q_k), and nothing else changed: the gravity and dynamics kernels get theirs the same way.

Arguments: the variant takes ``cs`` in place of ``q``: the coordinates the kernels read
(:func:`scope`: those of the requested frames' chains, or every coordinate when the gravity or
dynamics kernels are generated), in q order (``CS_JOINTS``), two entries (cos q_k, sin q_k) for a
revolute one and one, q_k, for a prismatic one (:func:`~screwgen.derivations.types.CosSinVector`;
Pinocchio lays out a continuous joint the same way), so ``cos_sin`` computes the sines and cosines
of those only (a humanoid's gripper: 9 of its 32 coordinates). ``fk`` reads every coordinate: it
has its ``_cs`` variant when the scope is all of them. The other inputs are the kernel's. A
mechanism is refused for ``_cs`` (:func:`refusal`, and no variant is generated) when a revolute
coordinate of the scope moves a joint by a multiple other than ±1 of itself (a mimic joint: cos 2q
is no affine function of (cos q, sin q)), or moves a prismatic or helical joint (whose displacement
is a multiple of the angle itself), or is itself helical.
"""
from __future__ import annotations

import sympy as sp

from screwgen.derivations.cos_sin import angle_sum
from screwgen.derivations.mechanism import Joint, Mechanism
from screwgen.derivations.steps import Stepped, free_symbols, live

from ..model.registry import Kernel, KernelSpec, declare
from ..model.types import CosSinVector, Shape, Vec

#: The suffix of a kernel's (cos, sin) variant.
SUFFIX = "_cs"
#: The name of the kernel that computes ``cs`` from q (one trig pass for every ``_cs`` kernel).
COS_SIN_KERNEL = "cos_sin"
#: The claim a variant rests on beside its kernel's (the angle sum, :mod:`screwgen.derivations.cos_sin`).
CLAIM = "chain:cos-sin"
#: The kernel of every link's pose, which reads every coordinate.
FK = "fk"


def _kind(j: Joint) -> str:
    """"revolute" (ω ≠ 0, no pitch: ω·v = 0 exactly), "helical" (ω·v ≠ 0) or "prismatic" (ω = 0)."""
    w, v = j.axis[:3, 0], j.axis[3:, 0]
    if all(x == 0 for x in w):
        return "prismatic"
    return "revolute" if sp.expand(w.dot(v)) == 0 else "helical"


def revolute(robot: Mechanism) -> tuple[bool, ...]:
    """Per coordinate (q order): whether its own joint is revolute."""
    return tuple(_kind(robot.coordinate_joint(k)) == "revolute" for k in range(robot.n))


def scope(robot: Mechanism, links=None) -> tuple[int, ...]:
    """The coordinates ``cs`` gives, in q order: those that move the joints from the root to any of
    ``links`` (the requested frames; a mimic joint on a chain brings the coordinate it follows), or
    every coordinate when ``links`` is None."""
    if links is None:
        return tuple(range(robot.n))
    return tuple(sorted({j.coordinate for link in links for j in robot.chain_to(link) if j.coordinate is not None}))


def refusal(robot: Mechanism, coordinates=None) -> str | None:
    """Why ``robot``'s kernels cannot take (cos, sin) inputs for the ``coordinates`` of
    :func:`scope` (default: every one), or None when they can."""
    rev = revolute(robot)
    inside = set(range(robot.n) if coordinates is None else coordinates)
    for k in sorted(inside):
        j = robot.coordinate_joint(k)
        if _kind(j) == "helical":
            return (f"joint {j.name} is helical (a screw of nonzero pitch): its displacement is a multiple of "
                    "its angle, which (cos, sin) does not give")
    for j in robot.joints:
        if j is None or j.coordinate is None or j.coordinate not in inside or not rev[j.coordinate]:
            continue
        primary = robot.coordinates[j.coordinate]
        if _kind(j) != "revolute":
            return (f"{_kind(j)} joint {j.name} follows the revolute coordinate {primary}: its displacement is a "
                    "multiple of that angle, which (cos, sin) does not give")
        if abs(j.scale) != 1:
            return (f"mimic joint {j.name} follows {primary} with multiplier {float(j.scale):g}: the cosine and "
                    "sine of a multiple other than +-1 of an angle are not affine in its (cos, sin)")
    return None


def layout(robot: Mechanism, coordinates=None) -> tuple[str, ...]:
    """The entries of ``cs`` for the ``coordinates`` of :func:`scope` (default: every one), named:
    "cos J", "sin J" for a revolute coordinate J, "J" for another."""
    rev = revolute(robot)
    out: list[str] = []
    for k in range(robot.n) if coordinates is None else coordinates:
        name = robot.coordinates[k]
        out.extend((f"cos {name}", f"sin {name}") if rev[k] else (name,))
    return tuple(out)


def cs_type(robot: Mechanism, q_type: Shape, coordinates=None) -> Shape:
    """The type of ``cs``: its layout and the ranges of the coordinates it gives (those of q)."""
    ks = range(robot.n) if coordinates is None else coordinates
    rev = revolute(robot)
    return CosSinVector([rev[k] for k in ks], [q_type.lower[k] for k in ks], [q_type.upper[k] for k in ks])


def cos_sin_spec(robot: Mechanism, q_type: Shape, coordinates=None) -> KernelSpec:
    """The kernel ``cos_sin``: q → cs (:func:`layout`), the one trig pass of the ``_cs`` kernels."""
    rev, m = revolute(robot), len(layout(robot, coordinates))
    ks = tuple(range(robot.n) if coordinates is None else coordinates)

    def cos_sin(q):
        out = []
        for k in ks:
            out.extend((sp.cos(q[k]), sp.sin(q[k])) if rev[k] else (q[k],))
        return sp.Matrix(out)

    return KernelSpec(COS_SIN_KERNEL, (("q", q_type),), (("cs", Vec(m)),), cos_sin,
                      "The kernels' (cos, sin) input cs from q: per coordinate they read (cos q_k, sin q_k) if it is "
                      "revolute, else q_k (order CS_JOINTS).", "eq:4.5", (CLAIM,))


class CosSin:
    """The substitution of one mechanism's ``coordinates`` (:func:`scope`, default every one) by
    ``cs``, shared by all its kernels (a definition shared by several kernels is rewritten once)."""

    def __init__(self, robot: Mechanism, coordinates=None):
        self.robot = robot
        self.revolute = revolute(robot)
        self.coordinates = tuple(range(robot.n) if coordinates is None else coordinates)
        self._done: dict = {}  # (expression, rules' key) -> rewritten
        self._rules_of: dict = {}

    def spec(self, spec: KernelSpec) -> KernelSpec:
        """``spec`` with its input q (a joint vector) replaced by ``cs``: the same outputs."""
        at = [i for i, (_, s) in enumerate(spec.inputs) if s.kind == "joints"]
        if len(at) != 1:
            raise ValueError(f"kernel {spec.name}: a (cos, sin) variant replaces one joint vector input, "
                             f"found {len(at)}")
        i = at[0]
        q_name, q_type = spec.inputs[i]
        cs = cs_type(self.robot, q_type, self.coordinates)
        q = sp.Matrix([sp.Symbol(f"{q_name}_{k}", real=True) for k in range(q_type.rows)])
        name = spec.name + SUFFIX

        def func(*args):
            result = spec.func(*args[:i], q, *args[i + 1:])
            return self.substitute(name, result, q, args[i])

        inputs = spec.inputs[:i] + (("cs", cs),) + spec.inputs[i + 1:]
        summary = f"{spec.summary} From cs (cos q_k, sin q_k per revolute coordinate, q_k per other) instead of q."
        claims = spec.claims + ((CLAIM,) if CLAIM not in spec.claims else ())
        return KernelSpec(name, inputs, spec.outputs, func, summary, spec.equation, claims)

    def substitute(self, kernel: str, result, q: sp.Matrix, cs: sp.Matrix):
        """A derivation's ``result`` (a matrix, a tuple of them, or steps' values and definitions)
        in ``cs``; a revolute coordinate left outside a cosine or sine is an error naming it."""
        rules = self._rules(q, cs)
        if hasattr(result, "definitions"):  # derivation steps: their values and ordered definitions
            defs = tuple((s, self._rewrite(e, rules)) for s, e in live(result.definitions, _flat(result.values)))
            out = Stepped(tuple(self._rewrite(v, rules) for v in result.values), defs)
            left = [e for _, e in defs] + _flat(out.values)
        else:
            out = tuple(self._rewrite(v, rules) for v in result) if isinstance(result, tuple) \
                else self._rewrite(result, rules)
            left = _flat(out if isinstance(out, tuple) else (out,))
        inside = set(self.coordinates)
        outside = {q[k] for k in range(q.rows) if k not in inside}
        angles = {q[k] for k, r in enumerate(self.revolute) if r} - outside
        free = {s for e in left for s in free_symbols(e)}
        for k in range(q.rows):
            if q[k] in free and q[k] in outside:
                raise ValueError(f"kernel {kernel}: it reads coordinate {self.robot.coordinates[k]}, which cs does "
                                 "not give (CS_JOINTS); its (cos, sin) variant cannot be formed")
            if q[k] in free and q[k] in angles:
                raise ValueError(f"kernel {kernel}: coordinate {self.robot.coordinates[k]} enters other than "
                                 "through the cosine and sine of its angle; its (cos, sin) variant cannot be formed")
        return out

    def _rules(self, q: sp.Matrix, cs: sp.Matrix) -> dict:
        """q_k → cs entry for the other coordinates; the revolute ones: (symbol, c_k, s_k)."""
        key = (tuple(q), tuple(cs))
        if key in self._rules_of:
            return self._rules_of[key]
        rules: dict = {"rev": {}, "other": {}, "key": len(self._rules_of)}
        self._rules_of[key] = rules
        pos = 0
        for k in self.coordinates:
            if self.revolute[k]:
                rules["rev"][q[k]] = (cs[pos], cs[pos + 1])
                pos += 2
            else:
                rules["other"][q[k]] = cs[pos]
                pos += 1
        return rules

    def _rewrite(self, value, rules: dict):
        if isinstance(value, sp.MatrixBase):
            return value.applyfunc(lambda e: self._rewrite_expr(e, rules))
        return self._rewrite_expr(sp.sympify(value), rules)

    def _rewrite_expr(self, e: sp.Expr, rules: dict) -> sp.Expr:
        key = (e, rules["key"])
        hit = self._done.get(key)
        if hit is not None:
            return hit
        mapping: dict = {}
        for f in _trig(e):
            new = _angle_sum(f, rules["rev"])
            if new is not None:
                mapping[f] = new
        out = e.xreplace(mapping) if mapping else e
        if rules["other"]:
            out = out.xreplace(rules["other"])
        self._done[key] = out
        return out


def _angle_sum(f: sp.Expr, rev: dict) -> sp.Expr | None:
    """cos(a q + b) or sin(a q + b), a = ±1 and q a revolute coordinate, in that coordinate's
    (c, s) by the angle sum; None for any other argument."""
    arg = f.args[0]
    found = [x for x in rev if arg.has(x)]
    if len(found) != 1:
        return None
    x = found[0]
    a = sp.diff(arg, x)
    if a not in (1, -1):
        return None
    b = sp.expand(arg - a * x)
    if b.free_symbols:
        return None
    c, s = rev[x]
    return angle_sum(f.func, a, b, c, s)


def _trig(e: sp.Expr) -> set:
    """The cosines and sines in ``e``, each distinct subexpression visited once, without recursion."""
    found: set = set()
    seen: set = set()
    stack = [e]
    while stack:
        x = stack.pop()
        if x.is_Atom or x in seen:
            continue
        seen.add(x)
        if isinstance(x, (sp.cos, sp.sin)):
            found.add(x)
        stack.extend(x.args)
    return found



def variants(robot: Mechanism, kernels: list[Kernel], coordinates=None) -> list[Kernel]:
    """``cos_sin`` and the ``_cs`` variant of every kernel in ``kernels`` (kinematics, gravity,
    dynamics: any kernel with one joint vector input among others) for the ``coordinates`` of
    :func:`scope` (default every one; ``fk``, which reads them all, only then), each declared in its
    kernel's module; none when the mechanism is refused (:func:`refusal`) or no kernel takes q."""
    coordinates = tuple(range(robot.n) if coordinates is None else coordinates)
    if refusal(robot, coordinates) is not None:
        return []
    every = len(coordinates) == robot.n
    taking = [k for k in kernels if sum(a.shape.kind == "joints" for a in k.inputs) == 1
              and (every or k.name != FK)]
    if not taking:
        return []
    q_type = next(a.shape for a in taking[0].inputs if a.shape.kind == "joints")
    subst = CosSin(robot, coordinates)
    out = [declare(cos_sin_spec(robot, q_type, coordinates), taking[0].module)]
    for k in taking:
        spec = KernelSpec(k.name, tuple((a.name, a.shape) for a in k.inputs),
                          tuple((a.name, a.shape) for a in k.outputs), k.func, k.summary, k.equation, k.claims)
        out.append(declare(subst.spec(spec), k.module))
    return out


def _flat(values) -> list:
    out = []
    for v in values:
        out.extend(list(v) if isinstance(v, sp.MatrixBase) else [sp.sympify(v)])
    return out


__all__ = ["SUFFIX", "COS_SIN_KERNEL", "CosSin", "cos_sin_spec", "cs_type", "layout", "refusal", "revolute", "scope",
           "variants"]
