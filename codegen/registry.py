"""The kernel registry: a kernel is one decorated, typed function.

    from screwgen.codegen import kernel, SE3, Vec3

    @kernel(outputs=("p_j",), equation="eq:4.4")
    def se3_act(H: SE3, p: Vec3) -> Vec3:
        return (H[:3, :3] * p + H[:3, 3])

The argument names and annotations give the inputs and their shapes; the return annotation gives
the outputs' shapes and ``outputs=`` their names. The function receives SymPy matrices of real
symbols (fixed entries such as the last row of an SE(3) element are constants) and returns SymPy
matrices: the registry evaluates it once and the emitters print the result.

A module's kernels are the :class:`Kernel` objects defined in it (``kernels_of``), in the order
they are defined; the chapter's are in :mod:`screwgen.codegen.kernels`, and a user's own module
generates through the same emitters (``screwgen generate my_kernels.py --out DIR``).
"""
from __future__ import annotations

import functools
import re
import types
import typing
from dataclasses import dataclass, field

import sympy as sp

from .types import Shape

_IDENT = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def validate_identifier(name: str, what: str) -> str:
    """Names reach generated C and Python: accept only plain identifiers, never pasted text."""
    if not isinstance(name, str) or not _IDENT.match(name):
        raise ValueError(f"{what} {name!r} is not a valid identifier (letters, digits, '_'; "
                         "starting with a letter)")
    from .backends import BACKENDS, reserved_by  # each backend says what it reserves

    why = reserved_by(name, BACKENDS)
    if why is not None:
        raise ValueError(f"{what} {name!r} is reserved in generated code ({why})")
    return name


@dataclass(frozen=True)
class Argument:
    name: str
    shape: Shape


@dataclass(frozen=True)
class Symbolic:
    """A kernel evaluated on generic symbols."""

    inputs: tuple[tuple[Argument, sp.Matrix], ...]  # each input as a matrix of symbols/constants
    outputs: tuple[tuple[Argument, sp.Matrix], ...]


@dataclass(eq=False)
class Kernel:
    name: str
    func: typing.Callable
    inputs: tuple[Argument, ...]
    outputs: tuple[Argument, ...]
    equation: str = ""
    claims: tuple[str, ...] = ()
    summary: str = ""
    module: str = ""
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
            if len(self.outputs) == 1 and not isinstance(result, tuple):
                result = (result,)
            if not isinstance(result, tuple) or len(result) != len(self.outputs):
                raise ValueError(f"kernel {self.name}: returned {type(result).__name__}, "
                                 f"expected {len(self.outputs)} output(s)")
            outs = tuple((a, _as_matrix(self.name, a, r)) for a, r in zip(self.outputs, result))
            self._symbolic = Symbolic(ins, outs)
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


def _as_matrix(kname: str, arg: Argument, value) -> sp.Matrix:
    s = arg.shape
    if s.scalar:
        m = sp.Matrix([[sp.sympify(value)]]) if not isinstance(value, sp.MatrixBase) else sp.Matrix(value)
    else:
        m = sp.Matrix(value)
    if m.shape != (s.rows, s.cols):
        raise ValueError(f"kernel {kname}: output {arg.name} has shape {m.shape}, "
                         f"declared {s.name} {(s.rows, s.cols)}")
    for i, j, v in s.fixed:
        if sp.expand(m[i, j] - v) != 0:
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


def kernel(name: str | None = None, *, outputs: tuple[str, ...] | str = ("out",), equation: str = "",
           claims: tuple[str, ...] = ()):
    """Declare a kernel. ``outputs`` names the results; ``equation`` is the chapter equation
    (e.g. ``"eq:4.8"``) and ``claims`` the claim ids the derivation rests on."""
    if isinstance(outputs, str):
        outputs = (outputs,)

    def wrap(func) -> Kernel:
        kname = validate_identifier(func.__name__ if name is None else name, "kernel name")
        hints = typing.get_type_hints(func, include_extras=True)
        params = list(func.__code__.co_varnames[: func.__code__.co_argcount])
        ins = []
        for p in params:
            if not isinstance(hints.get(p), Shape):
                raise ValueError(f"kernel {kname}: argument {p!r} needs a shape annotation "
                                 "(Vec3, Mat3, SE3, Scalar, ...)")
            ins.append(Argument(validate_identifier(p, f"kernel {kname}: argument"), hints[p]))
        if "return" not in hints:
            raise ValueError(f"kernel {kname}: a return annotation gives the output shapes")
        shapes = _result_shapes(kname, hints["return"])
        if len(shapes) != len(outputs):
            raise ValueError(f"kernel {kname}: {len(shapes)} output shape(s) but "
                             f"{len(outputs)} output name(s) {outputs!r}")
        outs = tuple(Argument(validate_identifier(o, f"kernel {kname}: output"), s)
                     for o, s in zip(outputs, shapes))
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
        for c in claims:
            if not isinstance(c, str) or not re.match(r"^[a-z0-9:._-]+$", c):
                raise ValueError(f"kernel {kname}: bad claim id {c!r}")
        summary = (func.__doc__ or "").strip().splitlines()[0] if func.__doc__ else ""
        k = Kernel(kname, func, tuple(ins), outs, equation, tuple(claims), summary, func.__module__)
        functools.update_wrapper(k, func, updated=())
        return k

    return wrap


def kernels_of(module: types.ModuleType) -> list[Kernel]:
    """The kernels a module defines, in definition order (imported ones are not its own)."""
    ks = [v for v in vars(module).values() if isinstance(v, Kernel) and v.module == module.__name__]
    seen = set()
    for k in ks:
        if k.name in seen:
            raise ValueError(f"module {module.__name__}: two kernels named {k.name}")
        seen.add(k.name)
    return ks
