"""The report read fairly: the claims' dependencies declared, quotes that are the chapter's
words (or say they are a paraphrase), refutations called by their kind, errata judged by one rule,
and the report's counts table and contents."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import sympy as sp

from screwgen.codegen.report import claims_html, claims_report
from screwgen.derivations import claims as C
from screwgen.derivations.claims import chapter as ch
from screwgen.derivations.claims import checker as ck
from screwgen.derivations.claims import rotation

ROOT = Path(__file__).resolve().parents[1]
REPORT = ROOT / "generated" / "report"
CLAIMS = C.all_claims()
BY_ID = {c.id: c for c in CLAIMS}


def _entries() -> list[dict]:
    return json.loads((REPORT / "claims.json").read_text(encoding="utf-8"))


def _markdown() -> str:
    return (REPORT / "claims.md").read_text(encoding="utf-8")


# --- uses: declared (acyclic: tests/test_claims.py) ---------------------------------------------

def test_a_proof_that_calls_another_claims_statement_must_name_it():
    def proof():
        rotation._planar_combination()  # rot:planar:combination's statement

    planted = C.claim("test:planted", "relies on the planar combination", register=False)(proof)
    r = C.check(planted)
    assert r.status == C.FAILED and "['rot:planar:combination']" in r.error and "does not name in uses" in r.error
    declared = C.claim("test:declared", "the same, declared", register=False, uses=("rot:planar:combination",))(proof)
    assert C.check(declared).status == C.PROVEN


def test_a_counterexample_that_calls_another_claims_statement_must_name_it():
    c = C.claim("test:false", "x", status=C.FALSE, correction="y", register=False)(
        lambda: ck.require_equal(sp.eye(2), sp.eye(2)))

    @c.counterexample
    def _():
        rotation._planar_combination()
        return ck.refute_equal(sp.Matrix([1]), sp.Matrix([0]), "1 is not 0.")

    r = C.check(c)
    assert r.status == C.FAILED and "rot:planar:combination" in r.error


def test_what_a_named_claim_relies_on_is_its_own_declaration():
    # angvel:change-frame's statement runs on the rate of so3:rate; naming angvel:change-frame is enough
    def proof():
        rotation._change_frame()

    c = C.claim("test:transitive", "uses the change of frame", register=False, uses=("angvel:change-frame",))(proof)
    assert C.check(c).status == C.PROVEN
    assert "so3:rate" in BY_ID["angvel:change-frame"].uses


_MENTION = re.compile(r"(?<![\w:.-])(" + "|".join(re.escape(i) for i in sorted(BY_ID, key=len, reverse=True))
                      + r")(?![\w:-])")


@pytest.mark.parametrize("cid", sorted(BY_ID))
def test_a_claim_named_in_a_claims_text_is_one_it_rests_on_unless_it_says_see(cid):
    """The report's words agree with the graph: a method, correction, note or hypothesis that names
    another claim rests on it (`uses`), unless the name follows 'see' (a cross-reference)."""
    c = BY_ID[cid]
    for field in ("method", "correction", "note", "assumes"):
        text = getattr(c, field) or ""
        for m in _MENTION.finditer(text):
            other = m.group(1)
            if other == cid or other in c.uses:
                continue
            assert re.search(r"\bsee (?:[\w:.-]+, )*$", text[:m.start()]), \
                f"{cid} {field} names {other} without resting on it (add it to uses, or write 'see {other}')"


# --- quotes: verbatim, or declared a paraphrase -----------------------------------------------------

def test_tokens_ignore_the_spelling_of_the_latex_only():
    same = [(r"$\hat{x}_1$", r"$\hat x_1$"), (r"${R_i^j}^\intercal$", r"${R_i^j}^\top$"), (r"$r \land F$", r"$r \wedge F$"),
            (r"$(x_1 \quad y_1)$", r"$(x_1\ y_1)$"), (r"**Lie algebra** so(3)", r"Lie algebra $so(3)$"),
            (r"det R=1", r"$\det R = 1$"), (r"$\left\{ a \right\}$", r"$\{ a \}$"),
            (r"$\begin{split} a &= b \\ &= c \end{split}$", r"$a = b = c$")]
    for a, b in same:
        assert ch.tokens(a) == ch.tokens(b), (a, b)
    different = [(r"$R_i^j$", r"$R_j^i$"), (r"$\dot p$", r"$p$"), (r"$x_1, y_2$", r"$x_1, y_1$"), (r"$W^j$", r"$W_j^j$"),
                 (r"$\begin{pmatrix} a \\ b \end{pmatrix}$", r"$\begin{pmatrix} a & b \end{pmatrix}$"), ("forms", "form")]
    for a, b in different:
        assert ch.tokens(a) != ch.tokens(b), (a, b)


def test_find_quote_wants_the_pieces_in_order_and_one_on_the_line():
    lines = ["Intro.", "", "Let  $x = 1$  and", "", "$$y = x + 1,$$", "", "so **y** = 2."]
    assert ch.find_quote(r"Let $x = 1$ and … $y = x + 1$", lines, 3) is None
    assert ch.find_quote(r"Let $x = 1$ and … $y = x + 1$", lines, 5) is None
    assert ch.find_quote(r"$y = x + 1$ … Let $x = 1$", lines, 5) is not None       # out of order
    assert ch.find_quote(r"Let $x = 2$", lines, 3) is not None                     # misquoted
    assert ch.find_quote(r"Intro.", lines, 7) is not None                          # not on its line
    assert "not in lines" in ch.find_quote(r"$y = x - 1$", lines, 5)


def test_only_a_claim_of_the_chapter_is_a_quote_or_a_paraphrase():
    with pytest.raises(ValueError, match="quotes or paraphrases"):
        C.claim("test:p", "x", paraphrase=True, register=False)(lambda: None)
    assert [c.id for c in CLAIMS if c.paraphrase] == ["power:invariance"]


@pytest.mark.parametrize("cid", [c.id for c in CLAIMS if c.origin == ch.CHAPTER])
def test_a_statement_headed_as_printed_is_the_chapters_words(chapter_lines, cid):
    c = BY_ID[cid]
    problem = ch.find_quote(c.statement, chapter_lines, c.line)
    if c.paraphrase:
        assert problem is not None, f"{cid} is declared a paraphrase but quotes the chapter word for word"
    else:
        assert problem is None, f"{cid}: {problem} (quote the chapter, or declare paraphrase=True)"


# --- refutations by their kind, errata by one rule ------------------------------------------------

def test_a_refutation_is_registered_as_what_it_is():
    def make():
        return C.claim("test:r", "x", status=C.FALSE, correction="y", register=False)(
            lambda: ck.require_equal(sp.eye(2), sp.eye(2)))

    typed_as_exact = make()
    typed_as_exact.counterexample(lambda: ck.refute(True, "a 2x2 matrix is not 3x3"))
    r = C.check(typed_as_exact)
    assert r.status == C.FAILED and "exact counterexample" in r.error
    exact_as_typed = make()
    exact_as_typed.type_argument(lambda: ck.refute_equal(sp.Matrix([1]), sp.Matrix([0]), "1 is not 0."))
    r = C.check(exact_as_typed)
    assert r.status == C.FAILED and "shape or type argument" in r.error
    right = make()
    right.type_argument(lambda: ck.refute(True, "a 2x2 matrix is not 3x3"))
    assert C.check(right).status == C.FALSE and right.refutation_kind == C.TYPE_ARGUMENT
    # a shape mismatch caught by refute_equal is a type argument, not numbers
    assert isinstance(ck.refute_equal(sp.eye(2), sp.eye(3), "shapes."), ck.TypeArgument)


#: Every erratum of the chapter: its kind by the report's rule (a slip in the words around a right
#: formula is notation or wording; a slip in a formula is a typo; a changed result is false) and how
#: the printed statement is refuted.
ERRATA = {
    "rot:common-origin": ("typo", C.TYPE_ARGUMENT),              # 0_2 for o_2
    "rot:planar:coefficients": ("notation", C.COUNTEREXAMPLE),   # y_2 in the words, the display right
    "so2:subgroup": ("notation", C.TYPE_ARGUMENT),
    "pdot:rotation:frame": ("notation", C.COUNTEREXAMPLE),       # 'in the frame Psi_i', the display's p^j
    "pdot:rotation": ("typo", C.COUNTEREXAMPLE),                 # a lost overdot
    "eq:4.2": ("typo", C.COUNTEREXAMPLE),
    "angvel:change-frame:wording": ("notation", C.COUNTEREXAMPLE),
    "eq:4.3:columns": ("typo", C.TYPE_ARGUMENT),                 # lost hats
    "eq:4.3:dimensions": ("notation", C.TYPE_ARGUMENT),          # SO(3) in the words after a right display
    "eq:4.4": ("typo", C.TYPE_ARGUMENT),                         # the formula names the set H_i^j
    "eq:4.5:transpose": ("false", C.COUNTEREXAMPLE),
    "prop:4": ("false", C.COUNTEREXAMPLE),
    "twist:velocity-meaning": ("false", C.COUNTEREXAMPLE),
    "eq:4.8:name": ("notation", C.COUNTEREXAMPLE),               # 'Ad_{H_i^k} of H_j^k' in the words
    "eq:4.8": ("typo", C.COUNTEREXAMPLE),
    "eq:4.9": ("typo", C.COUNTEREXAMPLE),
    "twist:remark:body-frame:derivation": ("typo", C.COUNTEREXAMPLE),
    "twist:remark:expressed-frame:derivation": ("typo", C.COUNTEREXAMPLE),
    "power:def": ("typo", C.COUNTEREXAMPLE),                     # F becomes f two lines on
    "eq:4.10:direction": ("notation", C.COUNTEREXAMPLE),
    "eq:4.10:derivation": ("typo", C.TYPE_ARGUMENT),             # a product of two columns
    "eq:4.10": ("typo", C.COUNTEREXAMPLE),                       # W^j without its subscript
    "thm:1": ("notation", C.TYPE_ARGUMENT),                      # SE(3), poses, for se(3), twists
    "eq:4.11": ("false", C.COUNTEREXAMPLE),
    "thm:2": ("notation", C.TYPE_ARGUMENT),
    "eq:4.12": ("false", C.COUNTEREXAMPLE),
}


def test_the_errata_and_their_kinds():
    errata = {c.id: (c.kind, c.refutation_kind) for c in CLAIMS if c.origin == ch.CHAPTER and c.status == C.FALSE}
    assert errata == ERRATA


def test_the_true_theorems_are_not_denied():
    """thm:1 and thm:2 are slips of the space named: the corrections affirm Chasles' and Poinsot's theorems."""
    t1, t2 = BY_ID["thm:1"], BY_ID["thm:2"]
    assert "Chasles' theorem, also true" in t1.correction and "log:se3:screw" in t1.uses
    assert "Poinsot's theorem" in t2.correction and "is true" in t2.correction
    assert "not of the group" not in t1.correction


NUMBERED = {"prop:1": 61, "prop:2": 94, "prop:3": 165, "prop:4": 203, "prop:5": 215, "prop:6": 264, "thm:1": 287,
            "thm:2": 295}


def test_the_numbered_statements_are_claims_on_their_lines():
    for cid, line in NUMBERED.items():
        assert BY_ID[cid].line == line, cid
    for k in range(1, 13):
        assert f"eq:4.{k}" in BY_ID


def test_every_display_theorem_and_proposition_of_the_chapter_is_quoted_by_a_claim(chapter_lines):
    """Each displayed equation (a line opening with $$, a lone tag aside), theorem and proposition lies
    on the lines some claim quotes."""
    lines = chapter_lines
    quoted: set[int] = set()
    for c in CLAIMS:
        if c.origin == ch.CHAPTER:
            where = ch.quoted_lines(c.statement, lines, c.line)
            quoted |= {c.line} | (where if isinstance(where, set) else set())
    displays = {k for k, ln in enumerate(lines, 1) if ln.lstrip().startswith("$$")
                and not re.fullmatch(r"\$\$\\tag\{[\d.]+\}\$\$", ln.strip())}
    numbered = {k for k, ln in enumerate(lines, 1) if re.match(r"\*\*(Theorem|Proposition) \d", ln)}
    assert displays and numbered and not (displays | numbered) - quoted, sorted((displays | numbered) - quoted)


# --- the report: labels, counts table, contents ---------------------------------------------------------

def _section(md: str, cid: str) -> str:
    start = md.index(f'<a id="{claims_report._anchor(cid)}"></a>')
    return md[start:md.index("**Kernels resting on it.**", start)]


def test_labels_follow_the_fields():
    md = _markdown()
    for e in _entries():
        text = _section(md, e["id"])
        label = "Statement" if e["origin"] != ch.CHAPTER else "Paraphrased" if e["paraphrase"] else "As printed"
        assert f"**{label}.**" in text, e["id"]
        assert ("**Assumed (the text leaves it out).**" in text) == bool(e["assumes"]), e["id"]
        if e["counterexample"]:
            name = "Shape or type argument" if e["refutation"] == C.TYPE_ARGUMENT else "Counterexample"
            assert f"**{name}.**" in text, e["id"]
    assert sum(e["assumes"] is not None for e in _entries()) >= 8


def test_the_counts_table_agrees_with_the_claims():
    entries = _entries()
    md = _markdown()
    head = md.split("\n## ")[0]
    table = dict(re.findall(r"^\| ([^|]+?) \| (\d+) \|$", head, re.M))
    ours = [e for e in entries if e["origin"] == ch.CHAPTER]
    errata = [e for e in ours if e["status"] == C.FALSE]
    expect = {
        "the chapter's claims, proven as printed": sum(e["status"] == C.PROVEN for e in ours),
        "the chapter's definitions": sum(e["status"] == C.DEFINITION for e in ours),
        "errata: false mathematical statements": sum(e["kind"] == "false" for e in errata),
        "errata: slips of notation or wording": sum(e["kind"] == "notation" for e in errata),
        "errata: typos or index slips": sum(e["kind"] == "typo" for e in errata),
        "the chapter's claims in all": len(ours),
        "errata refuted by an exact counterexample": sum(e["refutation"] == C.COUNTEREXAMPLE for e in errata),
        "errata refuted by a shape or type argument": sum(e["refutation"] == C.TYPE_ARGUMENT for e in errata),
        "statements paraphrased, not quoted": sum(e["paraphrase"] for e in ours),
        "screwgen's own claims, proven": sum(e["status"] == C.PROVEN for e in entries if e["origin"] != ch.CHAPTER),
        "failed": 0,
    }
    assert {k: int(v) for k, v in table.items()} == expect
    n = expect
    assert (f"each with a proven correction and a refutation of the printed statement: "
            f"{n['errata refuted by an exact counterexample']} by an exact counterexample, "
            f"{n['errata refuted by a shape or type argument']} by a shape or type argument") in head


def test_the_contents_link_every_section_in_order():
    md = _markdown()
    contents = md.split("\n## Contents\n")[1].split("\n## ")[0]
    links = re.findall(r"^- \[([^\]]+)\]\(#([\w-]+)\) \((\d+)\)$", contents, re.M)
    sections = re.findall(r'^<a id="(section-[\w-]+)"></a>\n\n## (.+)$', md, re.M)
    assert [(t, a) for t, a, _ in links] == [(t, a) for a, t in sections]
    entries = _entries()
    counts = {t: int(k) for t, _, k in links}
    assert counts.pop("Errata") == sum(e["origin"] == ch.CHAPTER and e["status"] == C.FALSE for e in entries)
    assert counts == {t: sum(e["section"] == t for e in entries) for t in counts}


def test_the_html_has_the_contents_as_navigation_and_the_counts_table_first():
    page = (REPORT / "claims.html").read_text(encoding="utf-8")
    nav = re.search(r'<nav aria-label="Contents">(.*?)</nav>', page, re.S)
    assert nav and page.index("<nav") < page.index("<h2>Errata</h2>")
    targets = re.findall(r'href="#([\w-]+)"', nav.group(1))
    ids = set(re.findall(r'<a id="([\w-]+)"></a>', page))
    assert targets and set(targets) <= ids
    assert page.index('<table class="counts">') < page.index("<nav") and page.count('<table class="counts">') == 1
    assert claims_html.render(_markdown()) == page
