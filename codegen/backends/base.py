"""What every backend is: a name, the identifiers it reserves, ``render``, and optionally the
backends whose files it reads (``requires``) and a ``build`` step for what it rendered."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Mapping

import jinja2
import sympy as sp

from ..model.target import Target

if TYPE_CHECKING:
    from ..lowering import Lowered


def name(s) -> str:
    """A symbol's text, ``str(s)`` without a SymPy printer made for it (a plain Symbol's name)."""
    return s.name if type(s) is sp.Symbol else str(s)


class NamedSymbols:
    """Printer mixin: a symbol prints as the code ``self.names`` gives it (an array entry, a local)."""

    names: dict

    def _print_Symbol(self, expr):
        try:
            return self.names[expr]
        except KeyError:
            raise ValueError(f"symbol {expr} has no name in the {self.language} code") from None


@dataclass(frozen=True)
class Built:
    """What a backend's ``build`` made in a generated tree: ``what`` it is ("compiled loops"), its
    path, and whether it was built now (False: it was current)."""

    what: str
    path: Path
    built: bool


class Backend:
    """One target language or runtime. Subclasses set ``name`` and ``reserved`` and implement
    ``render``; ``reserved_prefixes`` and ``reserved_why`` say what else they keep for themselves;
    ``requires`` and ``build`` are for a backend whose output is made from another's or compiled."""

    #: short name, used in messages ("c", "numpy", ...)
    name: str = ""
    #: the backends whose rendered files ``render`` reads (they render before it); no others' are
    #: passed to it
    requires: tuple[str, ...] = ()
    #: what the generated files do when ``build`` fails, said with its error (e.g. "the NumPy
    #: module will run in pure NumPy")
    without_build: str = ""
    #: identifiers that must not name a kernel, argument or output: the language's keywords, the
    #: toolchain's macros and functions, the generated code's own names
    reserved: frozenset[str] = frozenset()
    #: prefixes of the generated code's internal names
    reserved_prefixes: tuple[str, ...] = ()
    #: why ``reserved`` is reserved, for the error message
    reserved_why: str = "used by its generated code"
    #: more reserved names, each group with its reason: (why, names)
    reserved_groups: tuple[tuple[str, frozenset[str]], ...] = ()

    def render(self, lowered: list[Lowered], target: Target, files: Mapping[str, bytes]) -> dict[str, bytes]:
        """The files this backend generates (relative path -> bytes); ``files`` holds, read-only,
        what the backends it ``requires`` rendered."""
        raise NotImplementedError

    def build(self, tree: Path, force: bool = False) -> list[Built]:
        """Compile what this backend wrote into the generated tree ``tree`` unless it is current
        (``force``: even then); [] when the backend has nothing to build there (the default).
        Raises RuntimeError when a build fails, leaving the previous one in place. Called by
        :mod:`screwgen.codegen.output.build` holding ``fsio.locked(tree)``."""
        return []

    def why_reserved(self, name: str, prefixes: bool = True) -> str | None:
        """Why ``name`` cannot reach this backend's output, or None when it can (``prefixes``:
        also the prefixes of the generated code's internal names)."""
        for why, names in self.reserved_groups:
            if name in names:
                return why
        if name in self.reserved:
            return self.reserved_why
        for p in self.reserved_prefixes if prefixes else ():
            if name.startswith(p):
                return f"names starting with {p!r} are its generated code's own"
        return None

    def check(self, kernels, target: Target) -> None:
        """Raise ValueError when names would break this backend's output together (two kernels
        giving one C function, a target name shadowing a system header, ...); each single name
        has passed :meth:`why_reserved` already."""


def reserved_by(name: str, backends: Iterable[Backend]) -> str | None:
    """The first backend reason why ``name`` is reserved ("c: a C keyword"), or None."""
    for b in backends:
        why = b.why_reserved(name)
        if why is not None:
            return f"{b.name}: {why}"
    return None


def environment(folder: Path) -> jinja2.Environment:
    """The templates of the backend in ``folder`` (its ``templates/``), strict and whitespace-exact."""
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(folder / "templates")),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
        keep_trailing_newline=True, autoescape=False)


def runtime_text(path: Path, start: str) -> str:
    """A backend's static runtime, included verbatim in what it generates: the lines of ``path``
    after the line ``start`` (what comes before says what the file is, for its readers)."""
    text = path.read_text()
    head, sep, body = text.partition(start + "\n")
    if not sep:
        raise RuntimeError(f"{path} has no line {start!r}")
    return body


def check_names(kernels, target: Target, backends: Iterable[Backend]) -> None:
    """Raise ValueError naming the first name reaching generated code (the target's name and C
    prefix, each kernel, argument and output name) that one of ``backends`` reserves, then let each
    backend check the names together. The registry checks only that names are identifiers: what is
    reserved depends on the backends a generation renders with."""
    backends = tuple(backends)
    for what, name in [("target name", target.name), ("C prefix", target.prefix)] + kernel_names(kernels):
        why = reserved_by(name, backends)
        if why is not None:
            raise ValueError(f"{what} {name!r} is reserved in generated code ({why})")
    for b in backends:
        b.check(kernels, target)


def kernel_names(kernels) -> list[tuple[str, str]]:
    """(what, name) for every name of ``kernels`` that reaches generated code."""
    return [(what, name) for k in kernels for what, name in
            [("kernel name", k.name)] + [(f"kernel {k.name}: argument", a.name) for a in k.inputs]
            + [(f"kernel {k.name}: output", a.name) for a in k.outputs]]
