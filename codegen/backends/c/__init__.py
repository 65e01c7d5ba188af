"""The C99 backend: ``c/NAME.h`` (one documented prototype pair per kernel) and ``c/NAME.c``.

Each kernel exists in double (``prefix_k``) and float (``prefix_k_f``), printed from one
:class:`~.model.FunctionModel` by :class:`~.printer.ScrewgenC99Printer`.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from ..base import Backend, environment, kernel_names, name
from . import reserved as r
from .model import FunctionModel, function_model
from .printer import ScrewgenC99Printer, ascii_text, literal
from .regimes import Block, Branch, Temp, regimes
from .schedule import statement_order

_HERE = Path(__file__).parent


@dataclass(frozen=True)
class CFunction:
    """One kernel in one precision, printed: the template builds the signature from ``params``."""

    name: str
    scalar: str  # "double" or "float"
    model: FunctionModel
    lines: tuple[tuple[int, str], ...]  # the body's statements (nesting depth, text), each computed output's store after it
    stores: tuple[tuple[str, str], ...]  # (target, expression): the constant output entries, stored last


def c_function(model: FunctionModel, prefix: str, single: bool, own_sincos: bool = True,
               branches: bool = True, shared: dict | None = None) -> CFunction:
    """The kernel in one precision; ``own_sincos``: sin and cos from the runtime's sincos (else libm's).
    ``branches``: the temporaries by regime (regimes.py: one ``if`` per regime, straight-line code in
    it); False: in order, every select a ``?:``. ``shared``: a dict the calls for one model and the
    same ``branches`` pass (double, then float), which keeps what does not depend on the precision
    (the regimes, the statements' order, the sines' and cosines' arguments) from the first for the
    second."""
    shared = {} if shared is None else shared
    scalar = "float" if single else "double"
    names = {e: f"{param}[{idx}]" for e, param, idx in model.entries}  # a scalar is a pointer to one number too
    names.update((s, name(s)) for s, _ in model.temps)
    lines: list[tuple[int, str]] = []
    # every input entry the kernel reads is copied into a local first: then an output entry can be
    # stored as soon as it is computed and an output may still be the same array as an input
    outputs = [st.value for st in model.stores if not st.value.is_number]
    inputs = {e for e, _, _ in model.entries}
    value = dict(model.temps)
    reorder = sum(1 for s in outputs if value[s] not in inputs) > EARLY_STORES_ABOVE
    used = set().union(*(e.free_symbols for _, e in model.temps)) if reorder else set()
    for e, param, idx in model.entries:
        if e in used:
            names[e] = f"sg_i{len(lines)}"
            lines.append((0, f"const {scalar} {names[e]} = {param}[{idx}];"))
    pr = ScrewgenC99Printer(names, single, prefix)
    defined: dict[sp.Symbol, int] = {}  # a local of the outermost block -> len(lines) after its statement

    def block(b: Block, depth: int):
        outer = dict(pr.sincos)  # a sincos local declared in this block is not seen after it
        for item in b.items:
            if isinstance(item, Branch):
                for s, e in item.declared:
                    lines.append((depth, f"{_ctype(e, scalar)} {name(s)};"))
                pr.decided = {}
                lines.append((depth, f"if ({pr.doprint(item.cond)}) {{"))
                block(item.then, depth + 1)
                lines.append((depth, "} else {"))
                block(item.orelse, depth + 1)
                lines.append((depth, "}"))
                if depth == 0:
                    defined.update((s, len(lines)) for s, _ in item.declared)
                continue
            # sin a and cos a of each argument a come from one runtime sincos(a), a local of its own
            # declared before the first temporary that reads it (a's own terms come before that one)
            if own_sincos:
                args = shared.get(item)
                if args is None:
                    args = shared[item] = trig_arguments(item.resolved())
            for a in args if own_sincos else ():
                if a not in pr.sincos:
                    local = f"sg_sc{len(pr.sincos)}"
                    lines.append((depth, f"const {prefix}__{SINCOS[single]}_t {local} = "
                                         f"{prefix}__{SINCOS[single]}({pr.doprint(a)});"))
                    pr.sincos[a] = local
            pr.decided = dict(item.decided)
            text = f"{name(item.symbol)} = {pr.doprint(item.expr)};"
            lines.append((depth, text if item.assign else f"const {_ctype(item.expr, scalar)} {text}"))
            if depth == 0:
                defined[item.symbol] = len(lines)
        pr.sincos.clear()
        pr.sincos.update(outer)

    if "block" not in shared:
        shared["block"] = (regimes(model.temps, outputs) if branches
                           else Block(tuple(Temp(s, e, False) for s, e in model.temps)))
    top = shared["block"]
    if reorder and "ordered" not in shared:
        shared["ordered"] = statement_order(top, set(outputs), inputs)
    block(shared["ordered"] if reorder else top, 0)
    # an output entry's store right after the statement that computes it (the constants' at the end)
    early: dict[int, list[str]] = {}
    stores = []
    for st in model.stores:
        target = f"{st.output}[{st.index}]"
        if reorder and st.value in defined:
            early.setdefault(defined[st.value], []).append(f"{target} = {pr.doprint(st.value)};")
        else:
            stores.append((target, _literal(st.value, single) if st.value.is_Integer else pr.doprint(st.value)))
    body: list[tuple[int, str]] = []
    for i, line in enumerate(lines, 1):
        body.append(line)
        body.extend((0, text) for text in early.get(i, ()))
    return CFunction(f"{prefix}_{model.kernel}" + ("_f" if single else ""), scalar, model, tuple(body), tuple(stores))


#: A kernel that computes more output entries than this (the floating-point registers of x86-64, and
#: the Cortex-M4's in double) has its inputs copied into locals first, its statements reordered for
#: few live values (schedule.py) and each computed output entry stored right after its statement: with
#: every store at the end, the entries that do not fit in registers would be spilled and reloaded
#: (a robot's Jacobians). A smaller kernel keeps the lowering's order and its stores at the end, where
#: reordering measured no gain (the chapter's kernels).
EARLY_STORES_ABOVE = 16

#: the runtime's sincos in double and float (runtime.c)
SINCOS = {False: "sincos", True: "sincosf"}


def trig_arguments(e: sp.Expr) -> list[sp.Expr]:
    """The arguments of the sines and cosines in ``e``, each once, in a fixed order (every model
    entry is a Symbol or an expression of Symbols, so the order of SymPy's sort is deterministic)."""
    return sorted({f.args[0] for f in e.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key)


def runtime_parts(model: FunctionModel, own_sincos: bool = True) -> set[str]:
    """The sections of runtime.c the kernel's double and float functions call."""
    exprs = [e for _, e in model.temps] + [st.value for st in model.stores]
    parts = set()
    if any(e.has(sp.atan2) for e in exprs):
        parts.add("atan2")  # the float functions call atan2f
    if own_sincos and any(e.has(sp.sin, sp.cos) for e in exprs):
        parts |= {"sincos", "sincosf"}
    return parts


RUNTIME_PARTS = ("atan2", "sincos", "sincosf")  # in runtime.c's order


def runtime_sections(path: Path) -> dict[str, str]:
    """runtime.c's sections by name: the text after each line ``/* -- runtime: NAME -- */`` up to the
    next (what comes before the first says what the file is, for its readers)."""
    text = path.read_text()
    parts = re.split(r"^/\* -- runtime: (\w+) -- \*/\n", text, flags=re.M)
    if len(parts) < 3:
        raise RuntimeError(f"{path} has no line '/* -- runtime: NAME -- */'")
    found = dict(zip(parts[1::2], parts[2::2]))
    if tuple(found) != RUNTIME_PARTS:
        raise RuntimeError(f"{path}: sections {tuple(found)}, expected {RUNTIME_PARTS}")
    return found


def runtime_text(parts: set[str], prefix: str) -> str:
    """The sections ``parts`` of runtime.c, in its order, sg__ renamed to ``prefix``__."""
    sections = runtime_sections(_HERE / "runtime.c")
    text = "\n".join(sections[p].strip("\n") + "\n" for p in RUNTIME_PARTS if p in parts)
    return text.replace("sg__", f"{prefix}__")


def _ctype(e: sp.Expr, scalar: str) -> str:
    """A condition is an int; anything else, including a plain input entry, the scalar type
    (SymPy counts a Symbol as a Boolean too)."""
    return "int" if isinstance(e, sp.logic.boolalg.Boolean) and not e.is_Symbol else scalar


def _literal(v: sp.Integer, single: bool) -> str:
    return f"{int(v)}.0F" if single else f"{int(v)}.0"


def doc_lines(model: FunctionModel) -> tuple[str, ...]:
    """The kernel's documentation as C comment lines: what C callers need to know about aliasing."""
    d = model.doc
    lines = ([d.summary] if d.summary else []) + d.facts()
    lines.append("Outputs may alias inputs: every input is read before any output is written.")
    return tuple(ascii_text(line) for line in lines)


#: why names are reserved in C, shared with the compiled loops (which include the same header)
C_GROUPS = (
    ("a C keyword", r.KEYWORDS),
    ("a <math.h> function or macro", r.MATH),
    ("a <stdint.h>/<stddef.h> type or macro", r.STDINT),
    ("a <limits.h>/<float.h> macro", r.LIMITS_FLOAT),
    ("a macro gcc and clang predefine in their default modes", r.PREDEFINED),
)


def c_names(kernels, prefix: str) -> dict[str, str]:
    """Every C function name ``kernels`` give, with its kernel; ValueError when two kernels give
    the same one (``foo``'s float version and a kernel ``foo_f``)."""
    names: dict[str, str] = {}
    for k in kernels:
        for fn, what in ((f"{prefix}_{k.name}", "double"), (f"{prefix}_{k.name}_f", "float")):
            if fn in names:
                raise ValueError(f"kernels {names[fn]!r} and {k.name!r} both give the C function {fn} "
                                 f"(c: the {what} version of {k.name!r} is {fn}): rename one")
            names[fn] = k.name
    return names


def check_c_names(backend: Backend, kernels, target, macros: frozenset[str], toolchain: str) -> dict[str, str]:
    """The checks the C and the loops backends share: C function names distinct and not reserved,
    and no name a macro of ``toolchain``."""
    functions = c_names(kernels, target.prefix)
    for fn, k in functions.items():
        why = backend.why_reserved(fn, prefixes=False) or (f"a macro of {toolchain}" if fn in macros else None)
        if why is not None:
            raise ValueError(f"kernel {k!r}: its C function {fn} is reserved ({backend.name}: {why}); "
                             "choose another kernel name or --prefix")
    for what, name in kernel_names(kernels):
        if name in macros:
            raise ValueError(f"{what} {name!r} is reserved in generated code ({backend.name}: a macro "
                             f"of {toolchain})")
    return functions


#: The inline header's kernels: those that call no function and take at most this many operations
INLINE_MAX_OPS = 100


def inlinable(model: FunctionModel, c_double: CFunction) -> bool:
    """Whether the kernel goes into the inline header as static inline definitions: no call (no
    sqrt, trig, atan2: only arithmetic and selects) and at most INLINE_MAX_OPS operations."""
    exprs = [e for _, e in model.temps] + [st.value for st in model.stores]
    calls = any(isinstance(f, sp.Function) or (isinstance(f, sp.Pow) and not f.exp.is_Integer)
                for e in exprs for f in sp.preorder_traversal(e))
    return not calls and model.doc.op_count <= INLINE_MAX_OPS


#: Kernels whose C keeps libm's sin and cos: a static decision, from bench/trig.py's timings of
#: each kernel both ways (the runtime's sincos is taken wherever it is not slower).
LIBM_SINCOS: frozenset[str] = frozenset()


class CBackend(Backend):
    name = "c"
    reserved_groups = C_GROUPS
    reserved_prefixes = ("sg_",)  # the lowering's temporaries sg_tN, the output locals sg_oN, sg_scN

    def __init__(self, libm_sincos: frozenset[str] = LIBM_SINCOS, branches: bool = True):
        #: the kernels printed with libm's sin and cos (the bench renders every kernel both ways)
        self.libm_sincos = libm_sincos
        #: the regimes as branches (False: every select a ?:, which the tests compare bitwise)
        self.branches = branches

    def check(self, kernels, target):
        functions = check_c_names(self, kernels, target, r.toolchain_macros(False),
                                  "the C compiler here (cc -dM -E with <math.h>)")
        if target.name.lower() in {h.lower() for h in r.SYSTEM_HEADERS}:  # case-blind file systems too
            raise ValueError(f"target name {target.name!r} would give c/{target.name}.h, which shadows the "
                             f"system header <{target.name}.h> (c: the compiled loops are built with -I c/)")
        guard = f"{target.name.upper()}_H"
        clash = self.why_reserved(guard, prefixes=False) or ("a C function of these kernels" if guard in functions else None)
        if clash is not None:
            raise ValueError(f"target name {target.name!r}: its include guard {guard} is reserved (c: {clash})")

    def render(self, lowered, target, files):
        env = environment(_HERE)
        kernels, runtime = [], set()
        for low in lowered:
            model = function_model(low, "sg_o")
            own = model.kernel not in self.libm_sincos
            runtime |= runtime_parts(model, own)
            shared: dict = {}
            double = c_function(model, target.prefix, False, own, self.branches, shared)
            kernels.append({"double": double,
                            "single": c_function(model, target.prefix, True, own, self.branches, shared),
                            "inline": inlinable(model, double),
                            "doc": doc_lines(model)})
        header = f"{target.name}.h"
        # a tuple of floats (a robot's limits) is a static const array in double and in float (_F)
        arrays = [(f"{target.prefix}_{k}", [literal(x, False) for x in v], [literal(x, True) for x in v])
                  for k, v in target.constants
                  if isinstance(v, tuple) and v and all(isinstance(x, float) for x in v)]
        # a float (a robot's mass) is a static const double and float (_F)
        scalars = [(f"{target.prefix}_{k}", literal(v, False), literal(v, True))
                   for k, v in target.constants if isinstance(v, float)]
        common = dict(banner=ascii_text(target.banner), guard=f"{target.name.upper()}_H", kernels=kernels,
                      notes=[ascii_text(n) for n in target.notes],
                      defines=[(f"{target.prefix}_{k}", v) for k, v in target.constants if isinstance(v, int)],
                      arrays=arrays, scalars=scalars, math_h=any("HUGE_VAL" in x for _, d, f in arrays for x in d + f))
        inline = {}
        if any(k["inline"] for k in kernels):
            inline[f"c/{target.name}_inline.h"] = env.get_template("header.h.j2").render(
                inline=True, header=header, source=f"{target.name}.c", max_ops=INLINE_MAX_OPS, **common).encode()
        return {
            f"c/{header}": env.get_template("header.h.j2").render(inline=False, **common).encode(),
            **inline,
            f"c/{target.name}.c": env.get_template("source.c.j2").render(
                banner=ascii_text(target.banner), header=header, kernels=kernels,
                runtime=runtime_text(runtime, target.prefix) if runtime else "").encode(),
        }
