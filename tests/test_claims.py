"""The claims registry: every claim reaches its declared status, the checker refutes wrong claims,
kernels cite existing claims, and generated/report is a fresh regeneration."""
from __future__ import annotations

import html
import io
import json
import re
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import sympy as sp

from screwgen.codegen.report import claims_html, claims_report
from screwgen.derivations import parameterisations as pz
from screwgen.derivations import lie_coefficients as lc, se3, se3_exp, so3, so3_exp, twist
from screwgen.derivations import claims as C
from screwgen.derivations.claims import checker as ck

ROOT = Path(__file__).resolve().parents[1]
CLAIMS = C.all_claims()


@pytest.fixture(scope="session")
def results():
    return {r.claim.id: r for r in C.check_all(CLAIMS)}


@pytest.mark.parametrize("cid", [c.id for c in CLAIMS])
def test_claim_reaches_its_status(results, cid):
    r = results[cid]
    assert r.ok, f"{cid}: {r.status}, expected {r.claim.status}: {r.error}"
    if r.claim.status == C.FALSE:
        assert r.counterexample and r.claim.correction


def test_required_ids_are_registered():
    ids = {c.id for c in CLAIMS}
    required = {f"eq:4.{k}" for k in range(1, 13)} | {f"prop:{k}" for k in range(1, 7)} | {"thm:1", "thm:2"}
    assert required <= ids, sorted(required - ids)


def test_lemmas_exist_and_are_acyclic():
    by_id = {c.id: c for c in CLAIMS}
    for c in CLAIMS:
        for u in c.uses:
            assert u in by_id, f"{c.id} rests on unknown claim {u}"
    state: dict[str, int] = {}

    def visit(cid, path):
        if state.get(cid) == 1:
            raise AssertionError(f"cycle: {' -> '.join(path + [cid])}")
        if state.get(cid) == 2:
            return
        state[cid] = 1
        for u in by_id[cid].uses:
            visit(u, path + [cid])
        state[cid] = 2

    for c in CLAIMS:
        visit(c.id, [])


def test_every_kernel_claim_exists():
    ids = {c.id for c in CLAIMS}
    unknown = {cid: ks for cid, ks in claims_report.kernels_by_claim().items() if cid not in ids}
    assert not unknown, unknown


def test_report_is_fresh(results):
    """generated/report is exactly what the registry gives now (``make`` regenerates it)."""
    files = claims_report.render([results[c.id] for c in CLAIMS])
    for name, text in files.items():
        path = ROOT / "generated" / "report" / name
        assert path.exists(), f"{path} missing: run `python -m screwgen.codegen.report.claims_report --out generated/report`"
        assert path.read_text(encoding="utf-8") == text, f"{path} is stale"
    assert files == claims_report.render([results[c.id] for c in CLAIMS]), "rendering is not deterministic"


# --- the checker can fail ---------------------------------------------------------------------

def _check(func, **kw):
    c = C.claim("test:wrong", "deliberately wrong", register=False, **kw)(func)
    return C.check(c)


def _perturbed_adjoint(H):
    R, p = se3.rotation(H), se3.translation(H)
    A = sp.zeros(6, 6)
    A[:3, :3], A[3:, 3:], A[3:, :3] = R, R, R * so3.hat(p)  # R p̃ instead of p̃ R
    return A


def test_perturbed_adjoint_is_refuted():
    def proof():
        H, T = pz.homogeneous("h"), pz.twist("t")
        ck.require_equal(ck.canon(se3.hat(_perturbed_adjoint(H) * T)), ck.prod(H, se3.hat(T), se3.inverse(H)))
    r = _check(proof)
    assert r.status == C.FAILED and "Refuted" in r.error


def test_printed_adjoint_of_eq_4_8_is_refuted_as_a_proof():
    def proof():  # p̃_j^k R_i^k with R_i^k = R_j^k R_i^j, as printed
        G, R_i_j, T = pz.homogeneous("g"), pz.rotation("a"), pz.twist("t")
        A = twist.adjoint(G)
        A[3:, :3] = so3.hat(G[:3, 3]) * G[:3, :3] * R_i_j
        ck.require_equal(ck.canon(A * T), ck.canon(twist.adjoint(G) * T))
    assert _check(proof).status == C.FAILED


def test_wrong_inverse_is_refuted():
    def proof():
        H = pz.homogeneous("h")
        R, p = se3.rotation(H), se3.translation(H)
        ck.require_equal(ck.prod(H, se3.from_rp(R.T, R.T * p)), sp.eye(4))
    r = _check(proof)
    assert r.status == C.FAILED and "Refuted" in r.error


def test_right_inverse_passes_the_same_harness():
    def proof():
        H = pz.homogeneous("h")
        ck.require_equal(ck.prod(H, se3.inverse(H)), sp.eye(4))
    assert _check(proof).status == C.PROVEN


# the log claims prove the functions the kernels are generated from, as assembled: a wrong
# so3_exp.log / se3_exp.log (the pieces of the log left intact) is refuted
def _so3_log_of_transpose(R, coefficients=lc.FLOATING):  # log Rᵀ = −ω: the classic sign slip
    return _so3_log(R.T, coefficients)


def _so3_log_unsigned_near_pi(R, coefficients=lc.FLOATING):  # sign(s_k) dropped: right for c ≥ 0 only
    return _so3_log(R, coefficients).replace(
        lambda e: isinstance(e, sp.Piecewise) and e.args[0][0] == -1, lambda e: sp.S.One)


def _se3_log_without_V_inverse(H, coefficients=lc.FLOATING):  # v = p, V⁻¹ forgotten
    return sp.Matrix.vstack(so3_exp.log(se3.rotation(H), coefficients), se3.translation(H))


_so3_log, _se3_log = so3_exp.log, se3_exp.log


@pytest.mark.parametrize("cid, module, wrong", [
    ("log:so3:inverse", so3_exp, _so3_log_of_transpose),
    ("log:so3:inverse", so3_exp, _so3_log_unsigned_near_pi),
    ("log:se3:inverse", se3_exp, _se3_log_without_V_inverse),
], ids=["so3-transpose", "so3-unsigned-near-pi", "se3-no-V-inverse"])
def test_log_claims_refute_a_wrong_assembled_log(monkeypatch, cid, module, wrong):
    assert C.check(C.get(cid)).status == C.PROVEN
    monkeypatch.setattr(module, "log", wrong)
    r = C.check(C.get(cid))
    assert r.status == C.FAILED and "Refuted" in r.error, r.error


@pytest.mark.parametrize("region, wrong", [
    (2, lambda x, y: sp.pi - sp.atan(y / -x)),  # quadrant III with quadrant II's +π
    (3, lambda x, y: sp.pi / 2 - sp.atan(y / x)),  # the reciprocal's atan, not its complement
    (1, lambda x, y: sp.pi + sp.atan(y / -x)),  # π + atan(y/x) is right; with y/|x| it is not
], ids=["quadrant-III-sign", "upper-half-plane", "quadrant-II-abs"])
def test_atan2_claim_refutes_a_wrong_quadrant_formula(monkeypatch, region, wrong):
    from screwgen.derivations.claims import explog

    right = explog.atan2_quadrants

    def patched():
        x, y, regions = right()
        where, point, _ = regions[region]
        return x, y, regions[:region] + ((where, point, wrong(x, y)),) + regions[region + 1:]

    assert C.check(C.get("log:atan2:quadrants")).status == C.PROVEN
    monkeypatch.setattr(explog, "atan2_quadrants", patched)
    r = C.check(C.get("log:atan2:quadrants"))
    assert r.status == C.FAILED and "Refuted" in r.error, r.error


def test_a_proof_that_checks_nothing_fails():
    assert _check(lambda: None).status == C.FAILED


def test_a_counterexample_that_does_not_refute_fails():
    c = C.claim("test:bogus", "H^-1 H = I (declared false)", status=C.FALSE, correction="same",
                register=False)(lambda: ck.require_equal(sp.eye(2), sp.eye(2)))

    @c.counterexample
    def _():
        H = se3.from_rp(pz.rot_z(sp.pi / 2), sp.Matrix([1, 0, 0]))
        return ck.refute_equal(se3.inverse(H) * H, sp.eye(4), "a true identity")

    assert C.check(c).status == C.FAILED


def test_a_false_claim_without_counterexample_fails():
    c = C.claim("test:nocex", "x", status=C.FALSE, correction="y", register=False)(
        lambda: ck.require_equal(sp.eye(2), sp.eye(2)))
    assert C.check(c).status == C.FAILED


def test_float_counterexamples_are_rejected():
    with pytest.raises(ck.Undecided):
        ck.refute_equal(sp.Matrix([sp.Float(0.5)]), sp.Matrix([0]), "not exact")


def test_a_failed_lemma_fails_its_dependents():
    bad = C.claim("test:lemma", "wrong lemma", register=False)(lambda: ck.require_equal(sp.eye(2), sp.zeros(2)))
    good = C.claim("test:dep", "rests on it", register=False, uses=("test:lemma",))(
        lambda: ck.require_equal(sp.eye(2), sp.eye(2)))
    rs = C.check_all([bad, good])
    assert [r.status for r in rs] == [C.FAILED, C.FAILED]


def test_texts_have_no_control_characters():
    """A LaTeX command in a non-raw string (\\tilde, \\frac) silently becomes a tab or form feed."""
    for c in CLAIMS:
        for text in (c.statement, c.correction or "", c.method):
            assert not any(ch in text for ch in "\t\x0c\x08\x07\x0b\r"), c.id


# --- the polynomial-ring engine ---------------------------------------------------------------

def test_polynomial_engine_decides_and_refutes():
    from screwgen.derivations.claims.polynomials import Polynomials
    x, y, a = sp.symbols("x y a")
    P = Polynomials((x, y), scale=1 + x**2)
    lhs = P.at(sp.Matrix([[a * x]]), {a: 1 / (1 + x**2)})          # (1 + x²) · x/(1 + x²) = x
    with ck.counting() as n:
        ck.require_equal_polynomials(lhs, P.matrix(sp.Matrix([[x]])), "x")
    assert n.n == 1
    with pytest.raises(ck.Refuted):
        ck.require_equal_polynomials(lhs, P.matrix(sp.Matrix([[y]])), "x = y")
    assert P.scaled(P.matrix(sp.Matrix([[1]])), 2).to_Matrix() == sp.Matrix([[sp.expand((1 + x**2)**2)]])
    with pytest.raises(ValueError, match="degree"):
        P.at(sp.Matrix([[a**2]]), {a: x})


# --- where a claim stands, and what kind of erratum it is ---------------------------------------

def test_claim_declarations_are_checked():
    ok = lambda: None
    with pytest.raises(ValueError, match="kind"):          # an erratum of the chapter needs a kind
        C.claim("test:k", "x", status=C.FALSE, correction="y", line=24, register=False)(ok)
    with pytest.raises(ValueError, match="kind"):          # a true claim has none
        C.claim("test:k", "x", line=24, kind="typo", register=False)(ok)
    with pytest.raises(ValueError, match="line"):          # the chapter's claims say where they are
        C.claim("test:k", "x", origin="chapter", register=False)(ok)
    with pytest.raises(ValueError, match="not a line"):
        C.claim("test:k", "x", line=10_000, register=False)(ok)
    assert C.claim("test:k", "x", register=False)(ok).origin == "screwgen"


def test_every_claim_has_its_place_and_kind():
    from screwgen.derivations.claims import chapter
    for c in CLAIMS:
        assert c.origin in chapter.ORIGINS, c.id
        if c.origin == chapter.CHAPTER:
            assert c.line is not None and c.section in chapter.SECTIONS, c.id
        erratum = c.origin == chapter.CHAPTER and c.status == C.FALSE
        assert (c.kind in chapter.KINDS) if erratum else c.kind is None, c.id
    explog = [c for c in CLAIMS if c.module.endswith(".explog")]
    assert explog and all(c.origin == chapter.SCREWGEN and c.section == chapter.BEYOND for c in explog)


@pytest.mark.parametrize("cid, status, kind", [
    ("se3:transpose", C.PROVEN, None),             # "not equal" means "not in general"
    ("rot:planar:combination", C.PROVEN, None),    # the display is right ...
    ("rot:planar:coefficients", C.FALSE, "notation"),  # ... the words' y_2 is not
    ("eq:4.5", C.PROVEN, None),                    # the chain rule is right ...
    ("eq:4.5:transpose", C.FALSE, "false"),        # ... the transpose as inverse is not
    ("pdot:rotation:frame", C.FALSE, "notation"),  # the words say Ψi; the display is the rate in Ψj
    ("angvel:change-frame", C.PROVEN, None),       # a correct formula ...
    ("angvel:change-frame:wording", C.FALSE, "notation"),  # ... reversed prose, judged alike with
    ("eq:4.10:direction", C.FALSE, "notation"),    # ... the wrench's, whose formula
    ("eq:4.10", C.FALSE, "typo"),                  # has lost a subscript (W^j)
    ("eq:4.11", C.FALSE, "false"),                 # w = 0 counted here ...
    ("thm:1", C.FALSE, "notation"),                # ... and thm:1 only for SE(3) vs se(3)
    ("eq:4.12", C.FALSE, "false"),
    ("thm:2", C.FALSE, "notation"),
])
def test_claims_read_as_the_chapter_means_them(results, cid, status, kind):
    r = results[cid]
    assert (r.status, r.claim.kind) == (status, kind)


def test_body_frame_remark_warns_that_body_twists_depend_on_the_body_frame(results):
    c = results["twist:remark:body-frame"].claim
    assert c.note and "does depend on which body frame" in c.note and "Ad_{H_3^4}" in c.note


class _Clock:
    """A CPU clock that a proof moves forward: a proof as slow as it likes, at no cost."""

    def __init__(self):
        self.now = 0.0

    def process_time(self):
        return self.now

    def perf_counter(self):
        return self.now


def _over_budget_claim(clock):
    def slow():
        clock.now += 7.0  # over the largest budget
        ck.require(True, "done")
    return C.claim("test:slow", "slow", register=False)(slow)


def test_a_claim_over_its_budget_is_proven_with_a_warning(monkeypatch, tmp_path, capsys):
    clock = _Clock()
    monkeypatch.setattr(C, "time", clock)
    c = _over_budget_claim(clock)
    r = C.check(c)
    assert (r.status, r.error, r.cpu) == (C.PROVEN, None, 7.0) and r.ok and r.over_budget
    monkeypatch.setattr(C, "all_claims", lambda: [c])
    monkeypatch.setattr(claims_report, "kernels_by_claim", dict)
    out = io.StringIO()
    results, problems = claims_report.build(None, stream=out)
    assert problems == [] and [r.status for r in results] == [C.PROVEN]
    assert "warning: claim test:slow took 7.00 s CPU, over its budget of 1 s" in out.getvalue()
    assert claims_report.main(["--out", str(tmp_path), "--quiet"]) == 0  # make check passes
    assert json.loads((tmp_path / "claims.json").read_text())[0]["status"] == C.PROVEN
    captured = capsys.readouterr()
    assert "warning: claim test:slow" in captured.out and "[1/1]" not in captured.out  # quiet: warnings only
    assert captured.err == ""


def test_a_failed_run_says_so_and_leaves_the_report_as_it_was(monkeypatch, tmp_path, capsys):
    bad = C.claim("test:lemma", "wrong lemma", register=False)(lambda: ck.require_equal(sp.eye(2), sp.zeros(2)))
    good = C.claim("test:dep", "rests on it", register=False, uses=("test:lemma",))(
        lambda: ck.require_equal(sp.eye(2), sp.eye(2)))
    monkeypatch.setattr(C, "_REGISTRY", {**C._REGISTRY, "test:lemma": bad, "test:dep": good})
    monkeypatch.setattr(C, "all_claims", lambda: [bad, good])
    monkeypatch.setattr(claims_report, "kernels_by_claim", dict)
    before = {name: f"the previous {name}\n" for name in ("claims.json", "claims.md", "claims.html")}
    for name, text in before.items():
        (tmp_path / name).write_text(text)
    assert claims_report.main(["--out", str(tmp_path)]) == 1
    assert {p.name: p.read_text() for p in tmp_path.iterdir()} == before
    err = capsys.readouterr().err
    assert "ERROR: claim test:lemma: Refuted" in err and "ERROR: claim test:dep: rests on failed" in err
    assert f"{tmp_path} is left as it was" in err


def test_a_proof_resting_on_an_undeclared_claim_fails():
    lemma = C.get("se3:inverse")
    c = C.claim("test:self", "x", register=False)(lambda: lemma.proof())
    r = C.check(c)
    assert r.status == C.FAILED and "relies on claim(s) ['se3:inverse']" in r.error, r.error
    c = C.claim("test:self", "x", register=False, uses=("se3:inverse",))(lambda: lemma.proof())
    assert C.check(c).status == C.PROVEN


def test_claims_on_a_cycle_of_uses_fail():
    ok = lambda: ck.require_equal(sp.eye(2), sp.eye(2))
    a = C.claim("test:a", "a", register=False, uses=("test:b",))(ok)
    b = C.claim("test:b", "b", register=False, uses=("test:a",))(ok)
    after = C.claim("test:after", "rests on the cycle", register=False, uses=("test:a",))(ok)
    alone = C.claim("test:alone", "on nothing", register=False)(ok)
    rs = C.check_all([a, b, after, alone])
    assert [r.status for r in rs] == [C.FAILED, C.FAILED, C.FAILED, C.PROVEN]
    assert "circular" in rs[0].error and "circular" in rs[1].error and "rests on failed" in rs[2].error, rs


# --- the proofs in a pool of processes -------------------------------------------------------

POOLED = ["se3:inverse", "eq:4.9", "eq:4.11", "twist:remark:expressed-frame", "log:atan2:quadrants",
          "so3:inverse", "eq:4.1", "power:invariance"]


def test_the_pool_gives_the_serial_results_in_the_same_order():
    claims = [C.get(cid) for cid in POOLED]
    assert any(c.status == C.FALSE for c in claims) and any(c.uses for c in claims)
    key = lambda rs: [(r.claim.id, r.status, r.counterexample, r.error) for r in rs]
    serial = C.check_all(claims, jobs=1)
    assert key(C.check_all(claims, jobs=2)) == key(serial) == key(C.check_all(claims, jobs=3))
    assert [r.claim for r in serial] == claims and all(r.ok for r in serial)


def test_in_the_pool_a_claim_whose_lemma_failed_fails(monkeypatch):
    lemma = C.get("se3:inverse")
    dependents = [c for c in CLAIMS if lemma.id in c.uses][:2]
    assert dependents
    monkeypatch.setattr(lemma, "proof", lambda: ck.require_equal(sp.eye(2), sp.zeros(2)))  # seen by forked workers
    results = C.check_all([lemma, *dependents], jobs=2)
    assert [r.status for r in results] == [C.FAILED] * (1 + len(dependents))
    assert all("rests on failed" in r.error and lemma.id in r.error for r in results[1:])


def test_jobs_must_be_positive():
    with pytest.raises(ValueError, match="jobs"):
        C.check_all([], jobs=0)


# --- make check's command on a machine several times slower ----------------------------------

SLOW_CLOCKS = """# Every clock of the time module runs {factor} times fast: each proof looks {factor} times slower.
import time

def _slowed(clock):
    origin = clock()
    return lambda: origin + {factor} * (clock() - origin)

for _name in ("process_time", "perf_counter", "monotonic", "time", "thread_time"):
    setattr(time, _name, _slowed(getattr(time, _name)))
    _ns = getattr(time, _name + "_ns")
    setattr(time, _name + "_ns", lambda _ns=_ns, _o=_ns(): _o + {factor} * (_ns() - _o))
"""


def _make_check_command() -> list[str]:
    """The command `make check` runs, from the Makefile, with $(PYTHON) this interpreter."""
    makefile = (ROOT / "Makefile").read_text()
    recipe = makefile.split("\ncheck:", 1)[1].split("\n\n", 1)[0]
    (line,) = [ln.strip() for ln in recipe.splitlines() if "screwgen.codegen.report.claims_report" in ln]
    words = line.split()
    assert words[0] == "$(PYTHON)" and "--out" in words, line
    return [sys.executable, *words[1:]]


def test_make_check_on_a_machine_ten_times_slower_writes_the_same_report(tmp_path):
    """Every clock of the proof run, in every worker, made 10 times slower: the claims go over
    their budgets (warnings), the verdicts and the report's bytes stay those checked in."""
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(SLOW_CLOCKS.format(factor=10))
    out = tmp_path / "report"
    cmd = _make_check_command()
    cmd[cmd.index("--out") + 1] = str(out)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(hook), *filter(None, [os.environ.get("PYTHONPATH")])])}
    run = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert "over its budget" in run.stdout, "the clocks were not slowed: no claim went over its budget"
    for name in ("claims.json", "claims.md", "claims.html"):
        assert (out / name).read_bytes() == (ROOT / "generated" / "report" / name).read_bytes(), name


# --- the report as a document ----------------------------------------------------------------

def _entries():
    return json.loads((ROOT / "generated" / "report" / "claims.json").read_text(encoding="utf-8"))


def test_report_counts_each_claim_once():
    entries = _entries()
    md = (ROOT / "generated" / "report" / "claims.md").read_text(encoding="utf-8")
    ours = [e for e in entries if e["origin"] == "chapter"]
    errata = [e for e in ours if e["status"] == C.FALSE]
    kinds = {k: sum(e["kind"] == k for e in errata) for k in ("false", "notation", "typo")}
    head = md.split("\n## ")[0]
    assert f"The chapter makes {len(ours)} claims" in head
    assert f"{sum(e['status'] == C.PROVEN for e in ours)} are proven" in head
    assert f"{len(errata)} are errata ({kinds['false']} false mathematical statements, {kinds['notation']} " \
           f"slips of notation or wording, {kinds['typo']} typos or index slips)" in head
    assert f"screwgen adds {len(entries) - len(ours)} claims" in head
    assert sum(kinds.values()) == len(errata) and kinds["false"] == 5
    # the errata summary lists each erratum exactly once, before the sections
    summary = md.split("\n## Errata\n")[1].split("\n## ")[0]
    for e in errata:
        assert summary.count(f"[`{e['id']}`]") == 1, e["id"]
    assert summary.count("[`") == len(errata)


def test_report_follows_the_chapter():
    from screwgen.derivations.claims import chapter
    entries = _entries()
    keys = [chapter.order(e["line"]) for e in entries]
    assert keys == sorted(keys)
    md = (ROOT / "generated" / "report" / "claims.md").read_text(encoding="utf-8")
    titles = [s.name for s in chapter.SECTIONS + (chapter.BEYOND,) if any(e["section"] == s.name for e in entries)]
    positions = [md.index(f"\n## {t}\n") for t in titles]
    assert positions == sorted(positions) and md.index("\n## Errata\n") < positions[0]
    assert entries[0]["section"].startswith("4.1") and entries[-1]["section"] == chapter.BEYOND.name


# --- the HTML report, in a real browser --------------------------------------------------------

PROBE = """<script>
const maths = [...document.getElementsByTagName('math')];
const box = e => e.getBoundingClientRect();
const seen = e => box(e).width > 0 && box(e).height > 0;
const fracs = [...document.getElementsByTagName('mfrac')];
const out = document.createElement('pre');
out.id = 'probe-output';
document.body.appendChild(out);
out.textContent = JSON.stringify({
  maths: maths.length,
  mathml: maths.filter(m => m instanceof MathMLElement).length,
  unrendered: maths.filter(m => !seen(m)).map(m => m.getAttribute('data-latex')),
  fractions: fracs.length,
  stacked: fracs.filter(f => f.children.length == 2 && box(f.children[0]).bottom <= box(f.children[1]).top + 1).length,
  claims: [...document.querySelectorAll('h3 > code')].filter(seen).map(c => c.textContent),
  anchors: [...document.querySelectorAll('a[id^="claim-"]')].map(a => a.id),
  contents: [...document.querySelectorAll('nav a')].map(a => [a.getAttribute('href').slice(1), seen(a),
             !!document.getElementById(a.getAttribute('href').slice(1))]),
  counts: [...document.querySelectorAll('table.counts tr')].filter(seen).map(r => r.textContent.trim()),
});
</script>"""


def test_html_report_renders_every_claim_and_formula_in_a_browser(tmp_path):
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    assert browser, "the HTML report test needs Chromium: apt-get install -y chromium"
    page = (ROOT / "generated" / "report" / "claims.html").read_text(encoding="utf-8")
    assert "<script" not in page and not re.search(r'(?:src|href)="(?!#)', page), "not self-contained"
    probe = tmp_path / "claims.html"
    probe.write_text(page.replace("</body>", PROBE + "\n</body>"), encoding="utf-8")
    run = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}",
         "--dump-dom", probe.as_uri()], capture_output=True, text=True)
    m = re.search(r'<pre id="probe-output">(.*?)</pre>', run.stdout, re.S)
    assert m, f"no probe output from the browser: {run.stderr[-2000:]}"
    seen = json.loads(html.unescape(m.group(1)))
    md = (ROOT / "generated" / "report" / "claims.md").read_text(encoding="utf-8")
    formulas = sum(1 for t in claims_html._TOKEN.finditer(md) if t.group(2) is not None)
    assert seen["maths"] == formulas and seen["mathml"] == formulas
    assert seen["unrendered"] == []
    assert seen["fractions"] > 0 and seen["stacked"] == seen["fractions"]  # laid out as MathML, not text
    ids = [e["id"] for e in _entries()]
    assert seen["claims"] == ids
    assert seen["anchors"] == [claims_report._anchor(i) for i in ids]
    # the contents, every link shown and its target on the page; the counts table, every row shown
    assert seen["contents"] and all(shown and target for _, shown, target in seen["contents"]), seen["contents"]
    rows = [ln for ln in md.split("\n## ")[0].splitlines() if ln.startswith("| ") and not ln.startswith("| ---")]
    assert len(seen["counts"]) == len(rows) > 5


def test_html_formula_that_cannot_be_rendered_is_an_error():
    assert claims_html.formula(r"\frac{a}{b}").startswith("<math")
    with pytest.raises(ValueError, match="cannot render"):
        claims_html.formula(r"\notacommand x")


def test_latex_is_written_in_raw_strings():
    """A LaTeX command in a plain string needs doubled backslashes (and a single one silently becomes
    a control character); claim modules write every string with a backslash as a raw string."""
    import io
    import tokenize
    pkg = ROOT / "derivations" / "claims"
    for name in ("__init__", "rotation", "motion", "twists", "wrenches", "screws", "explog", "chapter", "checker",
                 "polynomials"):
        src = (pkg / f"{name}.py").read_text(encoding="utf-8")
        for tok in tokenize.generate_tokens(io.StringIO(src).readline):
            s = tok.string
            if tok.type == tokenize.STRING and "\\\\" in s and not s.lower().startswith(("r", "b")):
                raise AssertionError(f"{name}.py:{tok.start[0]}: LaTeX in a plain string: {s[:60]}")


def test_line_references_point_into_the_chapter(chapter_lines):
    from screwgen.derivations.claims import chapter
    lines = chapter_lines
    assert len(lines) == chapter.LAST_LINE
    assert chapter.SECTIONS == tuple(sorted(chapter.SECTIONS, key=lambda s: s.line))
    for s in chapter.SECTIONS:
        heading = lines[s.line - 1].lower()
        assert heading.startswith("#") and (s.title.lower() in heading or s.part.lower() in heading), s
    for c in CLAIMS:
        if c.line is not None:
            assert lines[c.line - 1].strip(), f"{c.id}: line {c.line} of the chapter is blank"
    # a few claims whose words are on their line
    for cid, words in [("se3:transpose", "transpose of a homogeneous"), ("rot:planar:coefficients", "x_1, y_2"),
                       ("angvel:change-frame:wording", "from  $\\Psi_i$  to  $\\Psi_j$"),
                       ("thm:1", "any element of SE(3)"), ("eq:4.9", "H_l^l"), ("pdot:rotation:frame", "in the frame  $\\Psi_i$")]:
        assert words in lines[C.get(cid).line - 1], cid


def test_a_chapter_file_with_other_bytes_is_refused(tmp_path):
    from conftest import read_chapter
    other = tmp_path / "chapter.md"
    other.write_text("# 4 Rigid body spatial kinematics\n")
    with pytest.raises(AssertionError, match="not the chapter the claims' lines are for"):
        read_chapter(other)


def test_one_notation_latex():
    """Math in statements, corrections, methods and notes is LaTeX between dollars, never Unicode
    symbols in the prose (ω̃, θ², Rᵀ, H⁻¹ next to $\\tilde\\omega$ would be two notations)."""
    unicode_math = re.compile(r"[α-ωΑ-ΩϕϑϵΨ\u0303\u0302ᵀ⁻⁰¹²³⁴ᵏ×·≤≥≠→∘∂√∞⊥⇔Σ½]")
    for c in CLAIMS:
        for field in ("statement", "correction", "method", "note"):
            prose = re.sub(r"\$[^$]*\$", "", getattr(c, field) or "")
            assert not unicode_math.search(prose), f"{c.id} {field}: {unicode_math.search(prose).group()!r} outside $…$"
