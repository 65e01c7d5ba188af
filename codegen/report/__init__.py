"""The proof report: every claim of the chapter proven in a pool of processes and written as
``claims.json``, ``claims.md`` and ``claims.html`` (:mod:`.claims_report`, with the HTML page's
MathML in :mod:`.claims_html`). ``make check`` runs
``python -m screwgen.codegen.report.claims_report --out generated/report``.
"""
