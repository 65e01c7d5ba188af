"""README's and docs/design.md's kernel tables agree with the registry: the same set of names, and
in the design's tables the input and output sizes wherever a row states them."""
from __future__ import annotations

import re

import pytest

from harness import KERNELS, ROOT

DESIGN = ROOT / "docs" / "design.md"
README = ROOT / "README.md"
BY_NAME = {k.name: k for k in KERNELS}

_SIZE = re.compile(r"(\d+)\s*[×x]\s*(\d+)(\s+each)?|\((\d+)\)")


def _cells(line: str) -> list[str]:
    # split a table row on the pipes that are not inside backticks
    cells, cur, code = [], "", False
    for ch in line.strip().strip("|"):
        if ch == "`":
            code = not code
        if ch == "|" and not code:
            cells.append(cur.strip())
            cur = ""
        else:
            cur += ch
    return cells + [cur.strip()]


def design_rows(text: str) -> list[tuple[list[str], str, str]]:
    """(kernel names, in, out) of every row of the tables headed ``| kernel | in | out |``."""
    rows, in_table = [], False
    for line in text.splitlines():
        if not line.startswith("|"):
            in_table = False
            continue
        cells = _cells(line)
        if cells == ["kernel", "in", "out"]:
            in_table = True
            continue
        if not in_table or set(line) <= set("|- "):
            continue
        names_cell, ins, outs = cells
        names = re.findall(r"`([a-z][a-z0-9_]*)`", names_cell)
        # "`so3_left_jacobian`, `so3_right_jacobian` (+ `_inverse`)": each name and each + suffix
        suffixes = re.findall(r"\(\+\s*`(_[a-z0-9_]+)`\)", names_cell)
        names = [n for n in names if not n.startswith("_")]
        names += [n + s for s in suffixes for n in list(names)]
        rows.append((names, ins, outs))
    return rows


def stated_sizes(cell: str, count: int) -> list[tuple[int, int] | str]:
    """The sizes a cell states, in order: (rows, cols) for "3×3" and "(3)" (a vector), "scalar"
    for the word; "(6×6 each)" stands for ``count`` of them. Code spans are not sizes."""
    cell = re.sub(r"`[^`]*`", "", cell)
    out: list[tuple[int, int] | str] = []
    for m in _SIZE.finditer(cell):
        if m.group(4):
            out.append((int(m.group(4)), 1))
        else:
            size = (int(m.group(1)), int(m.group(2)))
            out += [size] * (count if m.group(3) else 1)
    if re.search(r"\bscalar\b", cell):
        out.append("scalar")
    return out


def _size(shape) -> tuple[int, int] | str:
    return "scalar" if shape.scalar else (shape.rows, shape.cols)


def _alternatives(cell: str, n: int) -> list[str]:
    """A cell "a / b" gives one alternative per kernel of a row of n; otherwise one for all."""
    parts = [p.strip() for p in re.sub(r"`[^`]*`", lambda m: m.group(0).replace("/", "\0"), cell).split(" / ")]
    parts = [p.replace("\0", "/") for p in parts]
    return parts if len(parts) == n else [cell] * n


def check_design(text: str, kernels: dict) -> list[str]:
    problems = []
    rows = design_rows(text)
    named = [n for names, _, _ in rows for n in names]
    if len(named) != len(set(named)):
        problems.append(f"named twice: {sorted({n for n in named if named.count(n) > 1})}")
    missing, unknown = set(kernels) - set(named), set(named) - set(kernels)
    if missing:
        problems.append(f"registered but not in the design's tables: {sorted(missing)}")
    if unknown:
        problems.append(f"in the design's tables but not registered: {sorted(unknown)}")
    for names, ins, outs in rows:
        for name, i_cell, o_cell in zip(names, _alternatives(ins, len(names)), _alternatives(outs, len(names))):
            k = kernels.get(name)
            if k is None:
                continue
            for side, cell, args in (("in", i_cell, k.inputs), ("out", o_cell, k.outputs)):
                stated = stated_sizes(cell, len(args))
                actual = [_size(a.shape) for a in args][:len(stated)]
                if stated != actual:
                    problems.append(f"{name} {side}: DESIGN states {stated} ({cell!r}), "
                                    f"registered {[_size(a.shape) for a in args]}")
    return problems


def readme_names(text: str) -> set[str]:
    m = re.search(r"^## The kernels\n(.*?)(?=^## )", text, re.S | re.M)
    assert m, "README has no '## The kernels' section"
    return set(re.findall(r"`([a-z][a-z0-9_]*)`", m.group(1)))


def test_design_tables_match_the_registry():
    assert DESIGN.is_file(), f"the project's design document {DESIGN} is missing"
    problems = check_design(DESIGN.read_text(encoding="utf-8"), BY_NAME)
    assert not problems, "docs/design.md's kernel tables disagree with the registry:\n" + "\n".join(problems)


def test_readme_names_every_kernel():
    names = readme_names(README.read_text(encoding="utf-8"))
    assert names == set(BY_NAME), (f"README's '## The kernels' lacks {sorted(set(BY_NAME) - names)} "
                                   f"and names unknown {sorted(names - set(BY_NAME))}")


# The checks themselves fail where they should:
TABLE = """| kernel | in | out |
| --- | --- | --- |
| `so3_hat`, `so3_vee` | w (3) / W (3×3) | W (3×3) / w (3) |
| `se3_compose_jacobians` | H1, H2 | right Jacobians (6×6 each) |
| `screw_axis` | T | point r (3), unit direction (3), pitch λ (Thm 1) |
| `power` | W, T | scalar |
"""


def _subset(*names):
    return {n: BY_NAME[n] for n in names}


def test_design_check_accepts_a_true_table():
    assert check_design(TABLE, _subset("so3_hat", "so3_vee", "se3_compose_jacobians", "screw_axis",
                                       "power")) == []


@pytest.mark.parametrize("bad, expected", [
    (TABLE.replace("w (3) / W (3×3)", "w (3) / W (4×4)"), "so3_vee in: DESIGN states [(4, 4)]"),
    (TABLE.replace("(6×6 each)", "(6×6)"), None),  # one of two stated: still a true prefix
    (TABLE.replace("(6×6 each)", "(3×6 each)"), "se3_compose_jacobians out"),
    (TABLE.replace("| scalar |", "| (6) |"), "power out"),
    (TABLE.replace("`power`", "`powr`"), "not registered: ['powr']"),
])
def test_design_check_finds_a_wrong_table(bad, expected):
    problems = check_design(bad, _subset("so3_hat", "so3_vee", "se3_compose_jacobians", "screw_axis",
                                         "power"))
    if expected is None:
        assert problems == []
    else:
        assert any(expected in p for p in problems), problems


def test_design_rows_expand_the_inverse_suffix():
    rows = design_rows("| kernel | in | out |\n| --- | --- | --- |\n"
                       "| `so3_left_jacobian`, `so3_right_jacobian` (+ `_inverse`) | w (3) | 3×3 |\n")
    assert rows[0][0] == ["so3_left_jacobian", "so3_right_jacobian", "so3_left_jacobian_inverse",
                          "so3_right_jacobian_inverse"]


def test_readme_check_sees_a_missing_kernel():
    text = "## The kernels\n\n`so3_hat` and `screwgen list`.\n\n## Next\n`so3_vee`\n"
    assert readme_names(text) == {"so3_hat"}
