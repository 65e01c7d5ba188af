"""The claims report as one self-contained HTML page: the Markdown of :mod:`.claims_report` rendered, each
``$…$`` formula converted to MathML by ``latex2mathml`` (browsers render MathML natively: no
network, no script, no web font), with a small inline style sheet. Deterministic: the same Markdown
gives the same bytes.

Only the Markdown that the report writes is understood: ``#``–``###`` headings, paragraphs,
``- `` lists, pipe tables, raw ``<a id>`` anchors, and inline ``**bold**``, ``*italic*``,
```code``` , ``[text](#anchor)`` and ``$math$``. The section headed ``## Contents`` (a list of links)
becomes the page's ``<nav>``; the table after the headline, the counts, is set apart (``class="counts"``).
"""
from __future__ import annotations

import html
import re

from latex2mathml.converter import convert as _latex_to_mathml

STYLE = """
body { font-family: Georgia, 'DejaVu Serif', serif; max-width: 60rem; margin: 2rem auto; padding: 0 1rem;
       line-height: 1.5; color: #1b1b1b; }
h1, h2, h3 { font-family: 'DejaVu Sans', Helvetica, sans-serif; line-height: 1.2; }
h2 { border-bottom: 1px solid #ccc; margin-top: 2.5rem; }
h3 { margin-top: 2rem; }
code { font-family: 'DejaVu Sans Mono', monospace; font-size: 0.9em; background: #f3f3f3; padding: 0 0.2em; }
table { border-collapse: collapse; margin: 1rem 0; }
th, td { border: 1px solid #ccc; padding: 0.2rem 0.5rem; text-align: left; vertical-align: top; }
td:not(:last-child) { white-space: nowrap; }
math { font-size: 1.05em; }
nav ul { columns: 2; list-style: none; padding-left: 0; }
table.counts td:last-child { text-align: right; }
math[display="block"] { margin: 0.5rem 0; }
""".strip()

#: The heading of the contents, rendered as the page's navigation.
CONTENTS = "## Contents"

# a code span, or an inline formula (the report writes no `$` inside code and no escaped `\$`)
_TOKEN = re.compile(r"`([^`]*)`|\$([^$]+)\$")
_LINK = re.compile(r"\[([^\]]*)\]\((#[A-Za-z0-9_-]+)\)")


def formula(latex: str) -> str:
    """One inline formula as a MathML ``<math>`` element (its LaTeX kept as an annotation)."""
    mathml = _latex_to_mathml(latex)
    if not mathml.startswith("<math") or re.search(r">\\[A-Za-z]", mathml):  # an unknown command, kept as text
        raise ValueError(f"report: cannot render the formula ${latex}$ as MathML")
    annotation = f'<annotation encoding="application/x-tex">{html.escape(latex, quote=False)}</annotation>'
    head, _, rest = mathml.partition(">")
    inner = rest[: -len("</math>")]
    return f'{head} data-latex="{html.escape(latex)}"><semantics><mrow>{inner}</mrow>{annotation}</semantics></math>'


def _emphasis(text: str) -> str:
    text = html.escape(text, quote=False)
    text = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", text)
    text = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<em>\1</em>", text)
    return text


def inline(text: str) -> str:
    """Inline Markdown to HTML: links first (their text is inline Markdown), then code spans and
    formulas (their contents are not Markdown), then emphasis in the plain text between them."""
    out, pos = [], 0
    for m in _LINK.finditer(text):
        out.append(_spans(text[pos:m.start()]))
        out.append(f'<a href="{m.group(2)}">{_spans(m.group(1))}</a>')
        pos = m.end()
    out.append(_spans(text[pos:]))
    return "".join(out)


def _spans(text: str) -> str:
    out, pos = [], 0
    for m in _TOKEN.finditer(text):
        out.append(_emphasis(text[pos:m.start()]))
        out.append(f"<code>{html.escape(m.group(1), quote=False)}</code>" if m.group(1) is not None
                   else formula(m.group(2)))
        pos = m.end()
    out.append(_emphasis(text[pos:]))
    return "".join(out)


def _cells(row: str) -> list[str]:
    return [c.strip() for c in row.strip().strip("|").split("|")]


def body(markdown: str) -> list[str]:
    """The HTML lines of the report's Markdown (block structure)."""
    out: list[str] = []
    lines = [ln for ln in markdown.splitlines() if not ln.startswith("<!--")]
    i, tables, in_nav = 0, 0, False
    while i < len(lines):
        ln = lines[i]
        if not ln.strip():
            i += 1
        elif ln.startswith("#"):
            level = len(ln) - len(ln.lstrip("#"))
            in_nav = ln == CONTENTS  # its list follows, and closes it
            if in_nav:
                out.append('<nav aria-label="Contents">')
            out.append(f"<h{level}>{inline(ln[level:].strip())}</h{level}>")
            i += 1
        elif re.fullmatch(r'<a id="[A-Za-z0-9_-]+"></a>', ln):
            out.append(ln)
            i += 1
        elif ln.startswith("| "):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append(lines[i])
                i += 1
            head, rest = _cells(rows[0]), [r for r in rows[1:] if not set(r) <= set("|- ")]
            out.append('<table class="counts">' if tables == 0 else "<table>")
            tables += 1
            out.append("<tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr>")
            out += ["<tr>" + "".join(f"<td>{inline(c)}</td>" for c in _cells(r)) + "</tr>" for r in rest]
            out.append("</table>")
        elif ln.startswith("- "):
            out.append("<ul>")
            while i < len(lines) and lines[i].startswith("- "):
                out.append(f"<li>{inline(lines[i][2:])}</li>")
                i += 1
            out.append("</ul>")
            if in_nav:
                out.append("</nav>")
                in_nav = False
        else:
            para = []
            while i < len(lines) and lines[i].strip() and not lines[i].startswith(("#", "| ", "- ", "<a id")):
                para.append(lines[i])
                i += 1
            out.append(f"<p>{inline(' '.join(para))}</p>")
    return out


def render(markdown: str) -> str:
    """The whole page: a generated-file comment, the title, the style sheet and the body."""
    title = next((ln[2:].strip() for ln in markdown.splitlines() if ln.startswith("# ")), "Claims")
    return "\n".join([
        "<!DOCTYPE html>",
        "<!-- Generated by `python -m screwgen.codegen.report.claims_report`; do not edit. -->",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        f"<style>\n{STYLE}\n</style>",
        "</head>",
        "<body>",
        *body(markdown),
        "</body>",
        "</html>",
    ]) + "\n"


__all__ = ["CONTENTS", "formula", "inline", "body", "render"]
