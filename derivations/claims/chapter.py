r"""Where a claim stands in the chapter: its sections in the chapter's order, and the kinds of errata.

A claim names the line of the chapter file (``chapter4-rigid-body-spatial-kinematics.md``) on which
its statement is printed (``line=``); its section is the last heading at or above that line
(:data:`SECTIONS`). A claim without a line is screwgen's own (exp, log, Jacobians, series) and is
filed under :data:`BEYOND`, after the chapter's sections.

A claim of the chapter quotes it: its statement is the chapter's words verbatim, up to the spelling
of the LaTeX (:func:`tokens`: ``\hat{x}_1`` is ``\hat x_1``, ``\intercal`` is ``\top``, spacing and
``**bold**`` do not count), with `` … `` where words are left out; :func:`find_quote` finds it at its
line. A statement that is not the chapter's words is declared a paraphrase (``paraphrase=True``).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

#: The chapter's file name (line references are into this file).
CHAPTER_FILE = "chapter4-rigid-body-spatial-kinematics.md"
#: The SHA-256 of the chapter's file whose lines the claims name (the report prints it, so that a
#: reader can tell which text the line numbers are for; the quote test checks the file it reads).
CHAPTER_SHA256 = "a7c768690ebace2aec83f1d27f88ec679c1a6be40dd975095f6921c1c1c37703"

#: Who states the claim: the chapter, or screwgen (a lemma, a convention, a kernel's own form).
CHAPTER, SCREWGEN = "chapter", "screwgen"
ORIGINS = (CHAPTER, SCREWGEN)

#: Kinds of erratum (false-as-written claims of the chapter), from the least to the most serious.
TYPO = "typo"          # a typo or index slip in a formula: the intended statement is plain
NOTATION = "notation"  # notation or wording of the prose: the formula beside it is right
FALSE = "false"        # a false mathematical statement: the result changes
KINDS = (TYPO, NOTATION, FALSE)
KIND_TITLES = {
    TYPO: "typo or index slip",
    NOTATION: "notation or wording",
    FALSE: "false mathematical statement",
}
#: The same, for a count ("5 false mathematical statements").
KIND_PLURALS = {
    TYPO: "typos or index slips",
    NOTATION: "slips of notation or wording",
    FALSE: "false mathematical statements",
}


@dataclass(frozen=True)
class Section:
    number: str      # "4.1"; "" for screwgen's own claims
    title: str       # the section's heading as printed
    part: str        # the sub-heading ("Angular velocity"), or ""
    line: int        # the heading's line in the chapter file (0 for :data:`BEYOND`)

    @property
    def name(self) -> str:
        head = f"{self.number} {self.title}".strip()
        return f"{head}: {self.part}" if self.part else head


#: The chapter's sections and sub-sections, in its order, with the line of each heading.
SECTIONS = (
    Section("4", "Rigid body spatial kinematics", "", 3),
    Section("4.1", "Rotation", "Angular position", 11),
    Section("4.1", "Rotation", "Angular velocity", 77),
    Section("4.2", "General Motion", "Change of Cartesian coordinates in 2D", 112),
    Section("4.2", "General Motion", "Change of Cartesian coordinates in 3D", 155),
    Section("4.3", "Twists & Wrenches", "Twists", 187),
    Section("4.3", "Twists & Wrenches", "Remarks about Twists", 229),
    Section("4.3", "Twists & Wrenches", "Wrenches", 254),
    Section("4.4", "Geometric Interpretation", "", 285),
)
#: Claims that the chapter does not make: what screwgen adds (exp, log, Jacobians, series, chains).
BEYOND = Section("", "Beyond the chapter: screwgen's own claims", "", 0)
#: The last line of the chapter file.
LAST_LINE = 310


def section_of(line: int | None) -> Section:
    """The section in which ``line`` of the chapter lies (:data:`BEYOND` for no line)."""
    if line is None:
        return BEYOND
    if not isinstance(line, int) or not 1 <= line <= LAST_LINE:
        raise ValueError(f"chapter line {line!r} is not a line of {CHAPTER_FILE} (1 … {LAST_LINE})")
    return ([s for s in SECTIONS if s.line <= line] or [SECTIONS[0]])[-1]  # lines 1-2: the chapter's title


def order(line: int | None) -> tuple[int, int]:
    """Sort key in the chapter's order: by line, screwgen's own claims last."""
    return (1, 0) if line is None else (0, line)


#: Marks words of the chapter left out of a quote.
ELISION = " … "
#: How far from its line a quote's pieces may lie (a sentence before its display, a display after it).
QUOTE_BEFORE, QUOTE_AFTER = 4, 8

_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|\S")
#: LaTeX spellings of one symbol.
_ALIASES = {r"\intercal": r"\top", r"\land": r"\wedge", r"\lor": r"\vee", r"\ne": r"\neq",
            r"\le": r"\leq", r"\ge": r"\geq", r"\to": r"\rightarrow", r"\lbrace": r"\{",
            r"\rbrace": r"\}", r"\vert": "|"}
#: Spacing and sizing, which do not change what is written.
_LAYOUT = {r"\left", r"\right", r"\big", r"\Big", r"\bigl", r"\bigr", r"\quad", r"\qquad",
           r"\,", r"\;", r"\:", r"\!", r"\ ", r"\displaystyle", r"\textstyle", "{", "}", "$", "&"}
#: Operator names written either as a command or as letters (``\det R`` or ``det R``).
_OPERATORS = {r"\det", r"\sin", r"\cos", r"\tan", r"\exp", r"\log"}


_ENV = re.compile(r"\\(begin|end)\{([a-z*]+)\}|\\\\")


def _unsplit(text: str) -> str:
    """A ``split`` environment is a layout of one formula: its line breaks (not its matrices'
    rows) and the environment itself dropped."""
    out, pos, depth = [], 0, 0  # depth: environments open inside the outermost split
    for m in _ENV.finditer(text):
        begin, name = m.group(1) == "begin", m.group(2)
        if name == "split" and (depth == 0 if begin else depth == 1):
            out.append(text[pos:m.start()] + " ")
            pos, depth = m.end(), 1 if begin else 0
        elif depth == 1 and m.group(0) == r"\\":
            out.append(text[pos:m.start()] + " ")
            pos = m.end()
        elif depth and name:
            depth += 1 if begin else -1
    return "".join(out) + text[pos:]


def tokens(text: str) -> list[str]:
    """The symbols of a text of prose and LaTeX, without its spelling: whitespace, braces, ``$``,
    ``**``, alignment marks, spacing and sizing commands and the layout of a ``split`` dropped,
    aliases merged, operator names spelled as letters."""
    text = _unsplit(text.replace("**", ""))
    out: list[str] = []
    for t in _TOKEN.findall(text):
        t = _ALIASES.get(t, t)
        if t in _LAYOUT:
            continue
        out.extend(t[1:]) if t in _OPERATORS else out.append(t)
    return out


def quoted_lines(statement: str, lines: list[str], line: int) -> set[int] | str:
    """Where ``statement`` quotes the chapter (``lines``, the file split at newlines) at ``line``: its
    pieces (split at :data:`ELISION`) occur in order within :data:`QUOTE_BEFORE` lines before and
    :data:`QUOTE_AFTER` after it, one of them on it. The set of lines the pieces lie on if so, else
    what is missing."""
    first, last = max(1, line - QUOTE_BEFORE), min(len(lines), line + QUOTE_AFTER)
    text, where = [], []
    for k in range(first, last + 1):
        ts = tokens(lines[k - 1])
        text += ts
        where += [k] * len(ts)
    pos, found = 0, set()
    for piece in statement.split(ELISION):
        want = tokens(piece)
        if not want:
            return f"an empty piece in {statement!r}"
        for start in range(pos, len(text) - len(want) + 1):
            if text[start:start + len(want)] == want:
                break
        else:
            return f"{piece!r} is not in lines {first}-{last} (after the previous piece)"
        found |= set(where[start:start + len(want)])
        pos = start + len(want)
    return found if line in found else f"no piece of the quote is on line {line}"


def find_quote(statement: str, lines: list[str], line: int) -> str | None:
    """None if ``statement`` quotes the chapter at ``line`` (:func:`quoted_lines`), else what is missing."""
    where = quoted_lines(statement, lines, line)
    return where if isinstance(where, str) else None


__all__ = ["CHAPTER_FILE", "CHAPTER_SHA256", "CHAPTER", "SCREWGEN", "ORIGINS", "TYPO", "NOTATION", "FALSE", "KINDS",
           "KIND_TITLES", "KIND_PLURALS", "Section", "SECTIONS", "BEYOND", "LAST_LINE", "section_of", "order",
           "ELISION", "tokens", "quoted_lines", "find_quote"]
