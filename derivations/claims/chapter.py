r"""Where a claim stands in the chapter: its sections in the chapter's order, and the kinds of errata.

A claim names the line of the chapter file (``chapter4-rigid-body-spatial-kinematics.md``) on which
its statement is printed (``line=``); its section is the last heading at or above that line
(:data:`SECTIONS`). A claim without a line is screwgen's own (exp, log, Jacobians, series) and is
filed under :data:`BEYOND`, after the chapter's sections.
"""
from __future__ import annotations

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


__all__ = ["CHAPTER_FILE", "CHAPTER_SHA256", "CHAPTER", "SCREWGEN", "ORIGINS", "TYPO", "NOTATION", "FALSE", "KINDS",
           "KIND_TITLES", "KIND_PLURALS", "Section", "SECTIONS", "BEYOND", "LAST_LINE", "section_of", "order"]
