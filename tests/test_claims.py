"""The claims registry: every claim reaches its declared status, the checker refutes wrong claims,
kernels cite existing claims, and generated/report is a fresh regeneration."""
from __future__ import annotations

from pathlib import Path

import pytest
import sympy as sp

from screwgen.codegen import report
from screwgen.derivations import parameterisations as pz
from screwgen.derivations import se3, so3, twist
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
    assert r.seconds <= C.LIMIT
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
    unknown = {cid: ks for cid, ks in report.kernels_by_claim().items() if cid not in ids}
    assert not unknown, unknown


def test_report_is_fresh(results):
    """generated/report is exactly what the registry gives now (``make`` regenerates it)."""
    files = report.render([results[c.id] for c in CLAIMS])
    for name, text in files.items():
        path = ROOT / "generated" / "report" / name
        assert path.exists(), f"{path} missing: run `python -m screwgen.codegen.report --out generated/report`"
        assert path.read_text(encoding="utf-8") == text, f"{path} is stale"
    assert files == report.render([results[c.id] for c in CLAIMS]), "rendering is not deterministic"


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
