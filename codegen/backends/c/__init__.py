"""The C99 backend: ``c/NAME.h`` (one documented prototype pair per kernel) and ``c/NAME.c``.

Each kernel exists in double (``prefix_k``) and float (``prefix_k_f``), printed from one
:class:`~.model.FunctionModel` by :class:`~.printer.ScrewgenC99Printer`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from ..base import Backend, environment
from .model import FunctionModel, function_model
from .printer import ScrewgenC99Printer, ascii_text

_HERE = Path(__file__).parent

#: C99 keywords (and C11's, which a C99 compiler may take as extensions)
C_KEYWORDS = frozenset("""
auto break case char const continue default do double else enum extern float for goto if inline
int long register restrict return short signed sizeof static struct switch typedef union unsigned
void volatile while _Bool _Complex _Imaginary bool true false
""".split())
#: <math.h> names the printed code may call or use: an argument named like one would shadow it
MATH_NAMES = frozenset(
    f + suffix for f in """sin cos tan asin acos atan atan2 sinh cosh tanh exp log log10 log2 log1p expm1
    pow sqrt cbrt hypot fabs fmin fmax fma floor ceil round trunc fmod copysign""".split()
    for suffix in ("", "f", "l")) | frozenset("HUGE_VAL HUGE_VALF INFINITY NAN".split())


@dataclass(frozen=True)
class CFunction:
    """One kernel in one precision, printed: the template builds the signature from ``params``."""

    name: str
    scalar: str  # "double" or "float"
    model: FunctionModel
    temps: tuple[tuple[str, str, str], ...]  # (C type, name, expression)
    stores: tuple[tuple[str, str], ...]  # (target, expression)


def c_function(model: FunctionModel, prefix: str, single: bool) -> CFunction:
    scalar = "float" if single else "double"
    names = {e: f"{param}[{idx}]" for e, param, idx in model.entries}  # a scalar is a pointer to one number too
    names.update((s, str(s)) for s, _ in model.temps)
    pr = ScrewgenC99Printer(names, single)
    temps = tuple((_ctype(e, scalar), str(s), pr.doprint(e)) for s, e in model.temps)
    stores = tuple((f"{st.output}[{st.index}]", _literal(st.value, single) if st.value.is_Integer
                    else pr.doprint(st.value)) for st in model.stores)
    return CFunction(f"{prefix}_{model.kernel}" + ("_f" if single else ""), scalar, model, temps, stores)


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


class CBackend(Backend):
    name = "c"
    reserved = C_KEYWORDS | MATH_NAMES
    reserved_prefixes = ("sg_",)  # the lowering's temporaries sg_tN, the output locals sg_oN
    reserved_why = "a C keyword or a <math.h> name the generated C uses"

    def render(self, lowered, target, files):
        env = environment(_HERE)
        kernels = []
        for low in lowered:
            model = function_model(low, "sg_o")
            kernels.append({"double": c_function(model, target.prefix, False),
                            "single": c_function(model, target.prefix, True),
                            "doc": doc_lines(model)})
        header = f"{target.name}.h"
        return {
            f"c/{header}": env.get_template("header.h.j2").render(
                banner=target.banner, guard=f"{target.name.upper()}_H", kernels=kernels).encode(),
            f"c/{target.name}.c": env.get_template("source.c.j2").render(
                banner=target.banner, header=header, kernels=kernels).encode(),
        }
