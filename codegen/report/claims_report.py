"""The claims report: run every claim of :mod:`screwgen.derivations.claims` and write
``claims.json``, ``claims.md`` and ``claims.html`` (``python -m screwgen.codegen.report.claims_report --out generated/report``).

``claims.md`` leads with the counts (the chapter's claims by verdict and erratum kind, each counted
once, then screwgen's own), in a sentence and as a table, and its contents; it summarises the errata by
kind, then gives every claim grouped by the chapter's sections in its order; ``claims.html`` is the
same document rendered, with its formulas as MathML and the contents as its navigation
(:mod:`.claims_html`). A claim of the chapter is headed *As printed* when its statement is the
chapter's words and *Paraphrased* when it is the report's; a printed statement is refuted by an
*exact counterexample* or, where it is ill-typed, by a *shape or type argument*, each under its own
name.

The files are byte-reproducible: claims in the chapter's order, JSON with sorted keys, and the time
of a claim written as its budget, never the measured time, which goes to stdout only (a line per
claim as it is settled; ``--quiet`` silences them). The proofs run in a pool of processes, one per
core (``--jobs N``). Time decides nothing: a claim over its budget gets a warning, and
``make bench`` reports the times. The report is written only by a run in which every claim reached
the status it declares, all-or-nothing (screwgen.codegen.files.fsio.write_tree); otherwise it exits
non-zero, naming the claim, and leaves the report as it was. The same if a kernel names a claim
that does not exist.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from screwgen.derivations import claims as registry

from screwgen.derivations.claims.chapter import CHAPTER, CHAPTER_FILE, CHAPTER_SHA256, KIND_PLURALS, KIND_TITLES, KINDS

from . import claims_html
from ..chapter import chapter_kernels
from ..files.fsio import write_tree

VERDICT = {
    registry.PROVEN: "proven as printed",
    registry.FALSE: "false as written; the correction is proven",
    registry.DEFINITION: "definition",
    registry.FAILED: "FAILED",
}


def kernels_by_claim() -> dict[str, list[str]]:
    """Claim id -> names of the kernels whose derivation rests on it."""
    out: dict[str, list[str]] = {}
    for k in chapter_kernels():
        for c in k.claims:
            out.setdefault(c, []).append(k.name)
    return {c: sorted(set(ks)) for c, ks in out.items()}


def budget(seconds: float) -> str:
    """A claim's CPU-time budget as the Markdown prints it ("1 s")."""
    return f"{int(seconds) if float(seconds).is_integer() else seconds} s"


def entry(result: registry.Result, kernels: dict[str, list[str]]) -> dict:
    c = result.claim
    method = c.method
    if c.uses:
        method += f" Rests on: {', '.join(c.uses)}."
    if result.error:
        method += f" FAILED: {result.error.splitlines()[0]}"
    return {
        "id": c.id,
        "statement": c.statement,
        "status": result.status,
        "correction": c.correction,
        "counterexample": result.counterexample,
        "method": method,
        "seconds": c.budget,  # the budget, never a measured time: the same bytes on every machine
        "kernels": kernels.get(c.id, []),
        "origin": c.origin,
        "section": c.section.name,
        "line": c.line,
        "kind": c.kind,
        "note": c.note,
        "paraphrase": c.paraphrase,
        "assumes": c.assumes,
        "refutation": c.refutation_kind,
    }


def render_json(entries: list[dict]) -> str:
    return json.dumps(entries, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def _anchor(cid: str) -> str:
    return "claim-" + "".join(ch if ch.isalnum() else "-" for ch in cid)


def _where(e: dict) -> str:
    return f"{e['section']}, line {e['line']}" if e["line"] is not None else e["section"]


def is_erratum(e: dict) -> bool:
    return e["origin"] == CHAPTER and e["status"] == registry.FALSE


def _counts(entries: list[dict]) -> dict:
    ours = [e for e in entries if e["origin"] == CHAPTER]
    theirs = [e for e in entries if e["origin"] != CHAPTER]
    errata = [e for e in ours if is_erratum(e)]
    count = lambda es, s: sum(e["status"] == s for e in es)
    return {
        "ours": ours, "theirs": theirs, "errata": errata,
        "proven": count(ours, registry.PROVEN), "definitions": count(ours, registry.DEFINITION),
        "kinds": {k: sum(e["kind"] == k for e in errata) for k in KINDS},
        "exact": sum(e["refutation"] == registry.COUNTEREXAMPLE for e in errata),
        "typed": sum(e["refutation"] == registry.TYPE_ARGUMENT for e in errata),
        "paraphrased": sum(bool(e["paraphrase"]) for e in ours),
        "theirs_proven": count(theirs, registry.PROVEN),
        "failed": count(entries, registry.FAILED),
    }


def headline(entries: list[dict]) -> list[str]:
    """The counts, each claim counted once: the chapter's by verdict and erratum kind, then screwgen's."""
    n = _counts(entries)
    kinds = ", ".join(f"{n['kinds'][k]} {KIND_PLURALS[k]}" for k in reversed(KINDS))
    return [
        f"The chapter makes {len(n['ours'])} claims, checked as printed: {n['proven']} are proven, "
        f"{n['definitions']} are definitions, and {len(n['errata'])} are errata ({kinds}), each with a proven "
        f"correction and a refutation of the printed statement: {n['exact']} by an exact counterexample, "
        f"{n['typed']} by a shape or type argument. screwgen adds {len(n['theirs'])} claims of its own (lemmas, "
        f"the degenerate-case conventions, and the exponential, logarithm and Jacobians its kernels use): "
        f"{n['theirs_proven']} proven."
        + (f" **{n['failed']} FAILED.**" if n["failed"] else ""),
    ]


def counts_table(entries: list[dict]) -> list[str]:
    """The counts of :func:`headline` as a table."""
    n = _counts(entries)
    rows = [("the chapter's claims, proven as printed", n["proven"]),
            ("the chapter's definitions", n["definitions"])]
    rows += [(f"errata: {KIND_PLURALS[k]}", n["kinds"][k]) for k in reversed(KINDS)]
    rows += [("the chapter's claims in all", len(n["ours"])),
             ("errata refuted by an exact counterexample", n["exact"]),
             ("errata refuted by a shape or type argument", n["typed"]),
             ("statements paraphrased, not quoted", n["paraphrased"]),
             ("screwgen's own claims, proven", n["theirs_proven"]),
             ("failed", n["failed"])]
    return ["| claims | count |", "| --- | --- |"] + [f"| {what} | {k} |" for what, k in rows]


METHOD_NOTE = (
    "Every proof is a symbolic identity settled exactly by SymPy (rational functions of an unnormalised "
    "quaternion, polynomial remainders, exact polynomial rings); numbers appear only in counterexamples, where "
    "the failure of the printed statement is verified with exact arithmetic. A claim is read as the chapter's "
    "reader would read it, a universal claim only where the text states one; a compound sentence is split so "
    "that only its wrong part is false. *As printed* heads the chapter's own words (… marks words left out, and "
    "the LaTeX is respelled at most); *Paraphrased* heads a statement in the report's words; *Assumed* names a "
    "hypothesis the text leaves out and the proof needs. *Line* is the line of the chapter's file `" + CHAPTER_FILE + "` "
    "(SHA-256 `" + CHAPTER_SHA256 + "`) on which the claim is printed. *Budget* is the CPU time that "
    "`make bench` holds the claim's proof and counterexample to, naming those over it: a benchmark's figure, "
    "no part of the verdict. A slower or busier machine takes longer, reaches the same verdicts and writes "
    "this same report."
)


def _section_anchor(title: str) -> str:
    return "section-" + "-".join("".join(ch if ch.isalnum() else " " for ch in title.lower()).split())


ERRATA_TITLE = "Errata"


def contents(entries: list[dict]) -> list[str]:
    """The contents: the errata by kind, then the sections, each with its count of claims."""
    errata = [e for e in entries if is_erratum(e)]
    lines = [f"- [{ERRATA_TITLE}](#{_section_anchor(ERRATA_TITLE)}) ({len(errata)})"]
    lines += [f"- [{title}](#{_section_anchor(title)}) ({len(group)})" for title, group in sections(entries)]
    return lines


def sections(entries: list[dict]) -> list[tuple[str, list[dict]]]:
    """The entries grouped by section, in the chapter's order (entries are already in it)."""
    out: list[tuple[str, list[dict]]] = []
    for e in entries:
        if not out or out[-1][0] != e["section"]:
            out.append((e["section"], []))
        out[-1][1].append(e)
    return out


def render_markdown(entries: list[dict]) -> str:
    lines = [
        "<!-- Generated by `python -m screwgen.codegen.report.claims_report`; do not edit. -->",
        "# Claims of chapter 4, checked as printed",
        "",
        *headline(entries),
        "",
        *counts_table(entries),
        "",
        METHOD_NOTE,
        "",
        "## Contents",
        "",
        *contents(entries),
        "",
        f'<a id="{_section_anchor(ERRATA_TITLE)}"></a>',
        "",
        f"## {ERRATA_TITLE}",
        "",
        "Each erratum is counted once, under the most serious of its slips. A *false mathematical statement* "
        "changes a result; a slip of *notation or wording* is in the words around a formula that is right; a "
        "*typo or index slip* is in a formula (a wrong or lost index, a lost overdot or hat, a symbol that changes "
        "name within a few lines) whose intended form is plain from the text around it. Each printed statement is "
        "refuted by exact numbers at which it fails (an *exact counterexample*) or, where it is ill-typed (a "
        "$2\\times 2$ matrix said to be in $SO(3)$, a pose where a velocity is meant), by a *shape or type "
        "argument*.",
        "",
    ]
    errata = [e for e in entries if is_erratum(e)]
    for k in reversed(KINDS):
        group = [e for e in errata if e["kind"] == k]
        lines += [f"### {KIND_PLURALS[k].capitalize()} ({len(group)})", ""]
        lines += [f"- [`{e['id']}`](#{_anchor(e['id'])}) ({_where(e)}). Corrected: {e['correction']}" for e in group]
        lines.append("")
    failed = [e for e in entries if e["status"] == registry.FAILED]
    if failed:
        lines += ["## FAILED", ""] + [f"- [`{e['id']}`](#{_anchor(e['id'])}): {e['method']}" for e in failed] + [""]
    for title, group in sections(entries):
        lines += [f'<a id="{_section_anchor(title)}"></a>', "", f"## {title}", "",
                  "| claim | line | origin | status | budget | kernels |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for e in group:
            ks = ", ".join(f"`{k}`" for k in e["kernels"]) or "—"
            status = e["status"] + (f" ({e['kind']})" if e["kind"] else "")
            lines.append(f"| [`{e['id']}`](#{_anchor(e['id'])}) | {e['line'] or '—'} | {e['origin']} | {status} | "
                         f"{budget(e['seconds'])} | {ks} |")
        lines.append("")
        for e in group:
            lines += [f'<a id="{_anchor(e["id"])}"></a>', "", f"### `{e['id']}`", ""]
            who = "the chapter" if e["origin"] == CHAPTER else "screwgen"
            label = "Statement" if e["origin"] != CHAPTER else "Paraphrased" if e["paraphrase"] else "As printed"
            lines += [f"*Stated by {who}: {_where(e)}.*", "", f"**{label}.** {e['statement']}", ""]
            if e["assumes"]:
                lines += [f"**Assumed (the text leaves it out).** {e['assumes']}", ""]
            if e["correction"]:
                lines += [f"**Corrected.** {e['correction']}", ""]
            verdict = VERDICT.get(e["status"], e["status"])
            if e["origin"] != CHAPTER:  # screwgen's statements are not printed anywhere
                verdict = verdict.replace(" as printed", "").replace("false as written", "false as stated")
            if e["kind"]:
                verdict += f" ({KIND_TITLES[e['kind']]})"
            lines += [f"**Verdict.** {verdict}.", ""]
            if e["note"]:
                lines += [f"**Note.** {e['note']}", ""]
            if e["counterexample"]:
                name = "Shape or type argument" if e["refutation"] == registry.TYPE_ARGUMENT else "Counterexample"
                lines += [f"**{name}.** {e['counterexample']}", ""]
            lines += [f"**Method.** {e['method']}", "", f"**Budget.** {budget(e['seconds'])} of CPU time", "",
                      "**Kernels resting on it.** " + (", ".join(f"`{k}`" for k in e["kernels"]) or "none"), ""]
    return "\n".join(lines).rstrip("\n") + "\n"


def render(results: list[registry.Result], kernels: dict[str, list[str]] | None = None) -> dict[str, str]:
    """The report files' contents: {"claims.json": ..., "claims.md": ..., "claims.html": ...}."""
    kernels = kernels_by_claim() if kernels is None else kernels
    entries = [entry(r, kernels) for r in results]
    markdown = render_markdown(entries)
    return {"claims.json": render_json(entries), "claims.md": markdown,
            "claims.html": claims_html.render(markdown)}


def _line(r: registry.Result, width: int) -> str:
    flag = "" if r.ok else "  <-- " + (r.error or f"expected {r.claim.status}").splitlines()[0]
    return f"{r.claim.id:<{width}}  {r.status:<16}  {r.cpu:6.2f} s CPU  {r.seconds:6.2f} s{flag}"


def build(out: Path | None = None, stream=None, *, jobs: int | None = None,
          quiet: bool = False) -> tuple[list[registry.Result], list[str]]:
    """Check every claim (in ``jobs`` processes, default one per core), print a line per claim as
    it is settled (none if ``quiet``), and write the report into ``out`` (if given) only when every
    claim reached the status it declares. Returns the results and a list of problems (empty when
    all is well; otherwise nothing was written). The measured times go to ``stream`` only; a claim
    over its budget gets a warning there, never a problem."""
    stream = sys.stdout if stream is None else stream
    say = (lambda text: None) if quiet else (lambda text: print(text, file=stream, flush=True))
    t0 = time.perf_counter()
    claims = registry.all_claims()
    jobs = registry.cores() if jobs is None else jobs
    width = max(len(c.id) for c in claims)
    say(f"report: proving {len(claims)} claims in {min(jobs, len(claims))} process(es)")
    digits = len(str(len(claims)))
    results = registry.check_all(claims, jobs=jobs, progress=lambda r, done, total: say(
        f"[{done:>{digits}}/{total}] {_line(r, width)}"))
    wall = time.perf_counter() - t0
    kernels = kernels_by_claim()
    known = {c.id for c in claims}
    problems = [f"kernel(s) {', '.join(ks)} name unknown claim {cid}" for cid, ks in sorted(kernels.items())
                if cid not in known]
    for r in results:
        if not r.ok:
            problems.append(f"claim {r.claim.id}: {r.error or 'unexpected status ' + r.status}")
            if r.status == registry.FAILED and r.error and r.error.startswith("rests on"):
                say(f"report: {_line(r, width)}")  # failed through a lemma, after its own proof passed
    cpu = sum(r.cpu for r in results)
    slowest = max(results, key=lambda r: r.cpu)
    say(f"report: {len(results)} claims in {cpu:.2f} s CPU, {wall:.2f} s wall on {min(jobs, len(claims))} "
        f"process(es) (max {slowest.cpu:.2f} s CPU, {slowest.claim.id})")
    over = [r for r in results if r.over_budget]
    for r in over:  # the benchmark's business (bench/claims.py); printed even when quiet
        print(f"warning: claim {r.claim.id} took {r.cpu:.2f} s CPU, over its budget of {r.claim.budget:g} s "
              "(a benchmark's figure: the verdict stands)", file=stream)
    if out is not None and not problems:
        files = render(results, kernels)
        write_tree(out, {name: text.encode("utf-8") for name, text in files.items()})
        say(f"report: wrote {', '.join(sorted(files))} in {out}")
    return results, problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("generated/report"), help="output directory")
    ap.add_argument("--jobs", "-j", type=int, default=None,
                    help="processes that run the proofs (default: one per core this process may use)")
    ap.add_argument("--quiet", "-q", action="store_true", help="print only warnings and errors")
    args = ap.parse_args(argv)
    if args.jobs is not None and args.jobs < 1:
        ap.error(f"--jobs must be at least 1, not {args.jobs}")
    _, problems = build(args.out, jobs=args.jobs, quiet=args.quiet)
    for p in problems:
        print("ERROR:", p, file=sys.stderr)
    if problems:
        print(f"ERROR: {len(problems)} problem(s); {args.out} is left as it was", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
