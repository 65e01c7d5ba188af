"""The kernel registry: a kernel is one typed function, registered with ``kernel`` (or, declared as
data, a :class:`KernelSpec` registered with ``declare``).

    from screwgen.codegen import kernel, SE3, Vec3

    @kernel(outputs=("p_j",), equation="eq:4.4")
    def se3_act(H: SE3, p: Vec3) -> Vec3:
        "p^j = R p^i + o."
        return (H[:3, :3] * p + H[:3, 3])

The argument names and annotations give the inputs and their types (:mod:`.types`); the return
annotation gives the outputs' types and ``outputs=`` their names; the docstring's first line is the
summary. Parameters with a default value are not inputs: the kernel uses the default. The function
receives SymPy matrices of real symbols (fixed entries such as the last row of an SE(3) element are
constants) and returns SymPy matrices: the registry evaluates it once and the emitters print the
result. A derivation function is registered as it is, ``kernel("so3_hat", ...)(so3.hat)``: that is
how the chapter's kernels are declared (:mod:`screwgen.codegen.chapter.kernels`), each once.

A module's kernels are the :class:`Kernel` objects registered in it (``kernels_of``), in the order
they are registered; the chapter's list of modules is :mod:`screwgen.codegen.chapter`, and a user's
own module generates through the same emitters (``screwgen generate my_kernels.py --out DIR``).
"""
from __future__ import annotations

import functools
import inspect
import re
import sys
import types
import typing
from dataclasses import dataclass, field

import sympy as sp

from screwgen.derivations import steps

from .types import RATE_OF_KIND, Shape

_IDENT = re.compile(r"[A-Za-z][A-Za-z0-9_]*")  # whole names only: fullmatch, never a trailing newline


def validate_identifier(name: str, what: str) -> str:
    """Names reach generated C and Python: accept only plain identifiers, never pasted text. Which
    identifiers a language or its generated code reserves is for the backends to say, when
    rendering with them (:func:`screwgen.codegen.backends.base.check_names`)."""
    if not isinstance(name, str) or not _IDENT.fullmatch(name):
        raise ValueError(f"{what} {name!r} is not a valid identifier (letters, digits, '_'; "
                         "starting with a letter)")
    return name


@dataclass(frozen=True)
class Argument:
    name: str
    shape: Shape


@dataclass(frozen=True)
class Symbolic:
    """A kernel evaluated on generic symbols. A derivation built as steps
    (:mod:`screwgen.derivations.steps`) gives its outputs in step symbols, and ``steps`` holds their
    definitions in order (each in the inputs and the steps before it); otherwise ``steps`` is empty
    and the outputs are plain expressions in the inputs."""

    inputs: tuple[tuple[Argument, sp.Matrix], ...]  # each input as a matrix of symbols/constants
    outputs: tuple[tuple[Argument, sp.Matrix], ...]
    steps: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()

    def inline(self) -> tuple[tuple[Argument, sp.Matrix], ...]:
        """The outputs as plain expressions in the inputs (the steps substituted; small kernels:
        the expressions grow with the depth of the recursion the steps kept flat)."""
        if not self.steps:
            return self.outputs
        return tuple((a, steps.inline(m, self.steps)) for a, m in self.outputs)


@dataclass(eq=False)
class Kernel:
    name: str
    func: typing.Callable
    inputs: tuple[Argument, ...]
    outputs: tuple[Argument, ...]
    equation: str = ""
    claims: tuple[str, ...] = ()
    summary: str = ""
    module: str = ""  # the module that registered it (kernels_of), not the function's own
    _symbolic: Symbolic | None = field(default=None, repr=False)

    def __call__(self, *args, **kwargs):
        """Call the derivation itself (on SymPy matrices)."""
        return self.func(*args, **kwargs)

    def input_symbols(self) -> tuple[tuple[Argument, sp.Matrix], ...]:
        return tuple((a, _symbol_matrix(a)) for a in self.inputs)

    def symbolic(self) -> Symbolic:
        """The kernel on generic symbols, computed once and checked against the declaration."""
        if self._symbolic is None:
            ins = self.input_symbols()
            values = [m[0, 0] if a.shape.scalar else m for a, m in ins]
            result = self.func(*values)
            defs: tuple = ()
            if isinstance(result, steps.Stepped):
                defs = result.definitions
                result = result.values[0] if len(result.values) == 1 else result.values
            if len(self.outputs) == 1 and not isinstance(result, tuple):
                result = (result,)
            if not isinstance(result, tuple) or len(result) != len(self.outputs):
                raise ValueError(f"kernel {self.name}: returned {type(result).__name__}, "
                                 f"expected {len(self.outputs)} output(s)")
            outs = tuple((a, _as_matrix(self.name, a, r, defs)) for a, r in zip(self.outputs, result))
            self._symbolic = Symbolic(ins, outs, defs)
        return self._symbolic


def _symbol_matrix(arg: Argument) -> sp.Matrix:
    s = arg.shape
    if s.scalar:
        return sp.Matrix([[sp.Symbol(arg.name, real=True)]])

    def entry(i, j):
        v = s.fixed_value(i, j)
        if v is not None:
            return v
        return sp.Symbol(f"{arg.name}_{i}" if s.vector else f"{arg.name}_{i}_{j}", real=True)

    return sp.Matrix(s.rows, s.cols, entry)


def _as_matrix(kname: str, arg: Argument, value, defs=()) -> sp.Matrix:
    s = arg.shape
    if s.scalar:
        m = sp.Matrix([[sp.sympify(value)]]) if not isinstance(value, sp.MatrixBase) else sp.Matrix(value)
    else:
        m = sp.Matrix(value)
    if m.shape != (s.rows, s.cols):
        raise ValueError(f"kernel {kname}: output {arg.name} has shape {m.shape}, "
                         f"declared {s.name} {(s.rows, s.cols)}")
    for i, j, v in s.fixed:
        if m[i, j] != v and sp.expand(steps.inline(m[i, j], defs) - v) != 0:
            raise ValueError(f"kernel {kname}: output {arg.name}[{i},{j}] is {m[i, j]}, "
                             f"but {s.name} fixes it to {v}")
        m[i, j] = sp.Integer(v)
    return m


def _result_shapes(kname: str, hint) -> tuple[Shape, ...]:
    if isinstance(hint, Shape):
        return (hint,)
    origin = typing.get_origin(hint)
    if origin is tuple:
        shapes = typing.get_args(hint)
        if shapes and all(isinstance(s, Shape) for s in shapes):
            return tuple(shapes)
    raise ValueError(f"kernel {kname}: the return annotation must be a shape or tuple[shape, ...], "
                     f"got {hint!r}")


def _parameters(kname: str, func, hints) -> tuple[tuple[str, Shape], ...]:
    """The parameters without a default, each with its annotated type."""
    ins: list[tuple[str, Shape]] = []
    for p in inspect.signature(func).parameters.values():
        if p.default is not inspect.Parameter.empty or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue  # not an input: the kernel is the function at its default
        if p.kind is p.KEYWORD_ONLY:
            raise ValueError(f"kernel {kname}: keyword-only argument {p.name!r} needs a default "
                             "(inputs are positional)")
        ins.append((p.name, hints.get(p.name)))
    return tuple(ins)


def _inputs(kname: str, params) -> tuple[Argument, ...]:
    """Each input with its type, checked; rates bound to their argument."""
    ins: list[Argument] = []
    for pname, shape in params:
        if not isinstance(shape, Shape):
            raise ValueError(f"kernel {kname}: argument {pname!r} needs a shape annotation "
                             "(Vec3, Mat3, SE3, Scalar, ...)")
        name = validate_identifier(pname, f"kernel {kname}: argument")
        if shape.kind == "rate":
            shape = _bind_rate(kname, name, shape, {a.name: a.shape for a in ins})
        ins.append(Argument(name, shape))
    return tuple(ins)


def _bind_rate(kname: str, name: str, shape: Shape, before: dict[str, Shape]) -> Shape:
    """A rate of argument X takes the rate type of X's group (SO3Rate or SE3Rate)."""
    if shape.rate_of is None:
        if not shape.bound:
            raise ValueError(f"kernel {kname}: argument {name!r}: a Rate names its argument, Rate(\"R\")")
        return shape  # a rate of no argument in particular (the shape alone, e.g. SE3Rate)
    base = before.get(shape.rate_of)
    if base is None:
        raise ValueError(f"kernel {kname}: argument {name!r} is the rate of {shape.rate_of!r}, "
                         "which is not an argument declared before it")
    if base.kind not in RATE_OF_KIND:
        raise ValueError(f"kernel {kname}: argument {name!r} is the rate of {shape.rate_of!r}, a "
                         f"{base.name}: only an SO3 or SE3 argument has a rate")
    group_rate = RATE_OF_KIND[base.kind].of(shape.rate_of)
    if shape.bound and (shape.rows, shape.cols, shape.fixed) != (group_rate.rows, group_rate.cols,
                                                                group_rate.fixed):
        raise ValueError(f"kernel {kname}: argument {name!r} is declared {shape!r}, but the rate "
                         f"of the {base.name} {shape.rate_of!r} is {group_rate!r}")
    return group_rate


@dataclass(frozen=True)
class KernelSpec:
    """A kernel declared as data: its name, typed inputs and outputs (name, shape), the function
    that derives the outputs (called positionally with one SymPy matrix, or a scalar, per input; it
    returns one matrix per output), a one-line summary, the chapter equation and the claims it rests
    on. :func:`declare` registers it; ``@kernel`` builds one from a function's signature."""

    name: str
    inputs: tuple[tuple[str, Shape], ...]
    outputs: tuple[tuple[str, Shape], ...]
    func: typing.Callable
    summary: str = ""
    equation: str = ""
    claims: tuple[str, ...] = ()


def declare(spec: KernelSpec, module: str | None = None) -> Kernel:
    """The kernel of ``spec``, checked as ``@kernel`` checks a declaration. It belongs to the module
    that calls ``declare`` (or ``module``)."""
    owner = module if module is not None else sys._getframe(1).f_globals.get("__name__", "")
    k = _register(spec, owner)
    k.__name__ = k.__qualname__ = k.name
    k.__doc__ = spec.summary
    return k


def _register(spec: KernelSpec, owner: str) -> Kernel:
    kname = validate_identifier(spec.name, "kernel name")
    ins = _inputs(kname, spec.inputs)
    shapes = tuple(s for _, s in spec.outputs)
    if not all(isinstance(s, Shape) for s in shapes):
        raise ValueError(f"kernel {kname}: every output needs a shape (Vec3, Mat3, SE3, Scalar, ...)")
    if any(not s.bound or s.rate_of is not None for s in shapes):
        raise ValueError(f"kernel {kname}: a rate of an argument is an input type, not an output")
    outs = tuple(Argument(validate_identifier(o, f"kernel {kname}: output"), s) for o, s in spec.outputs)
    names = [a.name for a in ins] + [a.name for a in outs]
    if len(set(names)) != len(names):
        raise ValueError(f"kernel {kname}: argument and output names must be distinct: {names}")
    # Entry i of a vector p is the symbol p_i: an argument named p_0 would be the same symbol.
    entries: dict[str, str] = {}
    for a in ins:
        for e in _symbol_matrix(a):
            if isinstance(e, sp.Symbol):
                if str(e) in entries:
                    raise ValueError(f"kernel {kname}: argument {a.name!r} clashes with "
                                     f"argument {entries[str(e)]!r} (both give the symbol {e})")
                entries[str(e)] = a.name
    for a in outs:
        if a.name in entries:
            raise ValueError(f"kernel {kname}: output {a.name!r} clashes with an entry of "
                             f"argument {entries[a.name]!r}")
    for c in spec.claims:
        if not isinstance(c, str) or not re.match(r"^[a-z0-9:._-]+$", c):
            raise ValueError(f"kernel {kname}: bad claim id {c!r}")
    return Kernel(kname, spec.func, ins, outs, spec.equation, tuple(spec.claims), spec.summary, owner)


def kernel(name: str | None = None, *, outputs: tuple[str, ...] | str = ("out",), equation: str = "",
           claims: tuple[str, ...] = (), module: str | None = None):
    """Declare a kernel. ``outputs`` names the results; ``equation`` is the chapter equation
    (e.g. ``"eq:4.8"``) and ``claims`` the claim ids the derivation rests on. The kernel belongs
    to the module that applies ``kernel`` (or ``module``), which may not be the function's own.
    The function's signature is the :class:`KernelSpec`: its parameters without defaults, their
    annotations, the return annotation, and the first line of its docstring as the summary."""
    if isinstance(outputs, str):
        outputs = (outputs,)

    def wrap(func) -> Kernel:
        owner = module if module is not None else sys._getframe(1).f_globals.get("__name__", "")
        kname = validate_identifier(func.__name__ if name is None else name, "kernel name")
        hints = typing.get_type_hints(func, include_extras=True)
        params = _parameters(kname, func, hints)
        _inputs(kname, params)  # the inputs' errors before the outputs'
        if "return" not in hints:
            raise ValueError(f"kernel {kname}: a return annotation gives the output shapes")
        shapes = _result_shapes(kname, hints["return"])
        if any(not s.bound or s.rate_of is not None for s in shapes):
            raise ValueError(f"kernel {kname}: a rate of an argument is an input type, not an output")
        if len(shapes) != len(outputs):
            raise ValueError(f"kernel {kname}: {len(shapes)} output shape(s) but "
                             f"{len(outputs)} output name(s) {outputs!r}")
        summary = (func.__doc__ or "").strip().splitlines()[0] if func.__doc__ else ""
        k = _register(KernelSpec(kname, params, tuple(zip(outputs, shapes)), func, summary, equation,
                                 tuple(claims)), owner)
        functools.update_wrapper(k, func, updated=())
        k.__name__ = k.__qualname__ = kname  # the kernel's name, whatever the function is called
        return k

    return wrap


def kernels_of(module: types.ModuleType) -> list[Kernel]:
    """The kernels a module registers, in registration order (imported ones are not its own)."""
    ks = [v for v in vars(module).values() if isinstance(v, Kernel) and v.module == module.__name__]
    seen = set()
    for k in ks:
        if k.name in seen:
            raise ValueError(f"module {module.__name__}: two kernels named {k.name}")
        seen.add(k.name)
    return ks
