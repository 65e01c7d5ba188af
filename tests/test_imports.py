"""The package's import graph is a layering, not a convention: no import cycle among screwgen's
modules, and no module imports one of a higher layer (``derivations`` imports nothing of
``codegen``; inside it, one subpackage per layer: model → lowering → files → backends → chapter
and robots → output → support → report → the CLI).

An edge is every ``import`` / ``from … import`` a module's source holds, read with ``ast``: at
module level, inside a function (a lazy import), or for type checkers alone (``if TYPE_CHECKING``),
since each says the importer depends on the imported. ``importlib.import_module(name)`` with a
literal name (or ``a if c else b`` of literals, relative to ``__name__``) is an edge too; an import
by a computed name is allowed only where listed in
:data:`BY_NAME` (the chapter's kernel modules, named by ``chapter.CHAPTER_MODULES``, are edges of
``chapter``; the claims package imports its own plug-ins, which import it, by scanning its folder).
Importing a submodule also runs its parents' ``__init__``; that is Python's, not an edge.

:data:`LAYERS` lists the layers, lowest first, as module-name prefixes: a module belongs to the layer
of the longest prefix naming it. They are the table of docs/design.md's "The layout", one
subpackage of ``codegen`` each (and every subpackage is one: a new one is placed, not left in the
top layer by default).
"""
from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

from harness import ROOT

#: import name -> folder, as setup.py maps them (the generated packages import nothing of ours)
PACKAGES = {"screwgen.derivations": ROOT / "derivations", "screwgen.codegen": ROOT / "codegen"}

#: The layers, lowest first: each a tuple of module-name prefixes (docs/design.md, "The layout").
LAYERS: tuple[tuple[str, ...], ...] = (
    ("screwgen.derivations",),
    ("screwgen.codegen.model",),
    ("screwgen.codegen.lowering",),
    ("screwgen.codegen.files",),
    ("screwgen.codegen.backends",),
    ("screwgen.codegen.chapter", "screwgen.codegen.robots"),
    ("screwgen.codegen.output",),
    ("screwgen.codegen.support",),
    ("screwgen.codegen.report",),
    ("screwgen.codegen",),
)

#: Modules that import by a computed name, and the modules they import so (None: their own
#: plug-ins, which import them; not an edge of theirs).
BY_NAME = {
    "screwgen.codegen.chapter": "CHAPTER_MODULES",
    "screwgen.derivations.claims": None,
}

#: What the package never imports: the tests' and benchmarks' modules (not in a user's install).
OUTSIDE = ("harness", "conftest", "robot_support", "bench", "tests")


@dataclass(frozen=True)
class Edge:
    source: str
    target: str
    line: int

    def __str__(self) -> str:
        return f"{self.source} -> {self.target} (line {self.line})"


def modules(packages: dict[str, Path] = PACKAGES) -> dict[str, tuple[Path, bool]]:
    """Module name -> (file, whether it is a package's ``__init__``)."""
    out = {}
    for name, folder in packages.items():
        for path in sorted(folder.rglob("*.py")):
            parts = list(path.relative_to(folder).with_suffix("").parts)
            is_pkg = parts[-1] == "__init__"
            if is_pkg:
                parts = parts[:-1]
            if "__pycache__" not in parts:
                out[".".join([name, *parts])] = (path, is_pkg)
    return out


def _known(name: str, known) -> str | None:
    """The longest prefix of ``name`` that is one of ``known`` (``a.b.c`` imports module ``a.b``
    when ``c`` is a name in it), or None for a module that is not ours."""
    while name and name not in known:
        name = name.rpartition(".")[0]
    return name or None


def _dynamic(node: ast.Call) -> ast.expr | None:
    """The name argument of ``importlib.import_module(x)`` / ``import_module(x)`` / ``__import__(x)``."""
    f = node.func
    called = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else None
    if called in ("import_module", "__import__") and node.args:
        return node.args[0]
    return None


def _literals(node: ast.expr) -> list[str] | None:
    """The names an import-by-name argument can be when they are literals: a string, or either
    side of ``a if c else b``; None when one is computed."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return [node.value]
    if isinstance(node, ast.IfExp):
        a, b = _literals(node.body), _literals(node.orelse)
        return None if a is None or b is None else a + b
    return None


def _absolute(name: str, anchor: str) -> str:
    """``name`` (``.sub`` relative to the package ``anchor``, as import_module's ``package``) as an
    absolute module name."""
    level = len(name) - len(name.lstrip("."))
    if not level:
        return name
    parts = anchor.split(".")
    return ".".join(parts[:len(parts) - (level - 1)] + ([name[level:]] if name[level:] else []))


def imports(name: str, path: Path, is_pkg: bool, known) -> tuple[list[Edge], list[int], list[str]]:
    """(edges to our modules, lines importing by a computed name, names imported from outside)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = name if is_pkg else name.rpartition(".")[0]
    edges, computed, foreign = [], [], []
    for node in ast.walk(tree):
        targets = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                base = ".".join(up + ([node.module] if node.module else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        elif isinstance(node, ast.Call) and (arg := _dynamic(node)) is not None:
            names = _literals(arg)
            if names is None:
                computed.append(node.lineno)
            else:  # relative to the package argument, which is the module's own __name__ here
                targets = [_absolute(n, name) for n in names]
        for t in targets:
            ours = _known(t, known)
            if ours is not None and ours != name:
                edges.append(Edge(name, ours, node.lineno))
            elif ours is None and t.split(".")[0] in OUTSIDE:
                foreign.append(f"{name} imports {t} (line {node.lineno})")
    return edges, computed, foreign


def graph(packages: dict[str, Path] = PACKAGES) -> tuple[dict[str, list[Edge]], dict[str, list[int]], list[str]]:
    """Every module's edges; the lines of each module importing by a computed name; foreign imports."""
    mods = modules(packages)
    edges, computed, foreign = {}, {}, []
    for name, (path, is_pkg) in mods.items():
        e, c, f = imports(name, path, is_pkg, mods)
        edges[name] = e
        foreign += f
        if c:
            computed[name] = c
    return edges, computed, foreign


def with_named_imports(edges: dict[str, list[Edge]]) -> dict[str, list[Edge]]:
    """``edges`` with those of the modules of :data:`BY_NAME` that name their imports in a constant."""
    import importlib

    out = {m: list(es) for m, es in edges.items()}
    for mod, attr in BY_NAME.items():
        if attr is not None:
            for target in getattr(importlib.import_module(mod), attr):
                out[mod].append(Edge(mod, _known(target, edges), 0))
    return out


def cycles(edges: dict[str, list[Edge]]) -> list[list[str]]:
    """The strongly connected components of more than one module, or of one importing itself
    (Tarjan's algorithm, iterative), each in a sorted order; sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found = []
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted({e.target for e in edges[root]})))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted({e.target for e in edges.get(w, [])}))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1 or any(e.target == v for e in edges.get(v, [])):
                    found.append(sorted(comp))
    return sorted(found)


def layer_of(name: str, layers=LAYERS) -> int | None:
    """The index in ``layers`` of the longest prefix naming module ``name`` (None: no layer)."""
    best, where = -1, None
    for i, prefixes in enumerate(layers):
        for p in prefixes:
            if (name == p or name.startswith(p + ".")) and len(p) > best:
                best, where = len(p), i
    return where


def upward(edges: dict[str, list[Edge]], layers=LAYERS) -> list[str]:
    """Every edge from a module to one of a higher layer, and every module in no layer."""
    bad = [f"{m} is in no layer of LAYERS" for m in sorted(edges) if layer_of(m, layers) is None]
    for es in edges.values():
        for e in es:
            a, b = layer_of(e.source, layers), layer_of(e.target, layers)
            if a is not None and b is not None and b > a:
                bad.append(f"{e}: {layers[a]} imports the higher layer {layers[b]}")
    return bad


def _cycle_text(edges, comp) -> str:
    """The cycle's edges, each (importer, imported) once with its first line."""
    inside, first = set(comp), {}
    for m in comp:
        for e in sorted(edges[m], key=lambda e: e.line):
            if e.target in inside:
                first.setdefault((e.source, e.target), e)
    return "; ".join(str(e) for e in first.values())


@pytest.fixture(scope="module")
def package_graph():
    return graph()


def test_no_import_cycle(package_graph):
    edges = with_named_imports(package_graph[0])
    found = cycles(edges)
    assert not found, "import cycles:\n" + "\n".join(f"{c}: {_cycle_text(edges, c)}" for c in found)


def test_no_module_imports_a_higher_layer(package_graph):
    bad = upward(with_named_imports(package_graph[0]))
    assert not bad, "\n".join(bad)


def test_every_subpackage_of_codegen_is_a_layer():
    """The top layer (the CLI and the public names) holds modules, not a package left unplaced."""
    subpackages = {f"screwgen.codegen.{p.parent.name}" for p in (ROOT / "codegen").glob("*/__init__.py")}
    placed = {prefix for layer in LAYERS for prefix in layer}
    assert subpackages - placed == set(), "add these to LAYERS: " + ", ".join(sorted(subpackages - placed))
    assert subpackages >= placed - {"screwgen.derivations", "screwgen.codegen"}


def test_imports_by_a_computed_name_are_the_listed_ones(package_graph):
    """Elsewhere an import by name would be an edge this test cannot see."""
    computed = package_graph[1]
    assert set(computed) == set(BY_NAME), computed


def test_the_package_imports_nothing_of_the_tests_or_benchmarks(package_graph):
    assert not package_graph[2], package_graph[2]


# --------------------------------------------------------------------------------------------
# the checks find what they look for
# --------------------------------------------------------------------------------------------

def _package(tmp_path, files: dict[str, str]) -> dict[str, Path]:
    root = tmp_path / "pkg"
    for rel, text in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    return {"top": root}


def test_lazy_type_checking_relative_and_literal_by_name_imports_are_edges(tmp_path):
    files = {
        "__init__.py": "",
        "a.py": "def f():\n    from . import b\n",  # lazy
        "b.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .sub.c import X\n",
        "sub/__init__.py": "import importlib\n\n\ndef get(x):\n    return importlib.import_module('.c' if x else '..d', __name__)\n",
        "sub/c.py": "import importlib\nm = importlib.import_module('top.d')\nfrom ..d import name_in_d\n",
        "d.py": "import numpy\nfrom top.sub import c\nname = 'x'\nimportlib.import_module(name)\n",
    }
    edges, computed, foreign = graph(_package(tmp_path, files))
    got = {m: sorted({e.target for e in es}) for m, es in edges.items() if es}
    assert got == {"top.a": ["top.b"], "top.b": ["top.sub.c"], "top.sub": ["top.d", "top.sub.c"],
                   "top.sub.c": ["top.d"], "top.d": ["top.sub.c"]}
    assert computed == {"top.d": [4]} and foreign == []
    assert cycles(edges) == [["top.d", "top.sub.c"]]


def test_a_longer_cycle_and_a_self_import_are_found_and_a_tree_is_not():
    def g(pairs):
        out: dict[str, list[Edge]] = {}
        for a, b in pairs:
            out.setdefault(a, []).append(Edge(a, b, 1))
            out.setdefault(b, [])
        return out
    assert cycles(g([("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")])) == [["a", "b", "c"]]
    assert cycles(g([("a", "a"), ("a", "b")])) == [["a"]]
    assert cycles(g([("a", "b"), ("a", "c"), ("b", "c"), ("c", "d")])) == []


def test_an_import_of_a_higher_layer_and_a_module_in_no_layer_are_found():
    layers = (("x.low",), ("x.high", "x.top"))
    edges = {"x.low.m": [Edge("x.low.m", "x.high.n", 3)], "x.high.n": [Edge("x.high.n", "x.low.m", 1)],
             "x.top": [], "y": []}
    assert upward(edges, layers) == ["y is in no layer of LAYERS",
                                     "x.low.m -> x.high.n (line 3): ('x.low',) imports the higher layer "
                                     "('x.high', 'x.top')"]
    assert layer_of("x.high.n.deep", layers) == 1 and layer_of("x.lower", layers) is None
