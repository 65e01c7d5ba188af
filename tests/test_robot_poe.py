"""JSON product-of-exponentials robots against Modern Robotics' FKinSpace, FKinBody, JacobianSpace
and JacobianBody: the UR5 of the book's Example 4.5 in space ("S") and body ("B") form, and a chain
with a helical axis, a non-unit rotation axis and a non-unit prismatic axis; every backend."""
from __future__ import annotations

import json

import modern_robotics as mr
import numpy as np
import pytest

from robot_support import assert_banner_regenerates, assert_constants_agree, backends, generate

from screwgen.codegen import cli

W1, W2, L1, L2, H1, H2 = 0.109, 0.082, 0.425, 0.392, 0.089, 0.095
UR5_M = [[-1, 0, 0, L1 + L2], [0, 0, 1, W1 + W2], [0, 1, 0, H1 - H2], [0, 0, 0, 1]]
UR5_S = [[0, 0, 1, 0, 0, 0], [0, 1, 0, -H1, 0, 0], [0, 1, 0, -H1, 0, L1], [0, 1, 0, -H1, 0, L1 + L2],
         [0, 0, -1, -W1, L1 + L2, 0], [0, 1, 0, H2 - H1, 0, L1 + L2]]
# a helical axis (pitch 0.1 about an axis through (0.2, 0, 0)), |ω| = 2, a prismatic axis of length 5
c, s = np.cos(0.4), np.sin(0.4)
ODD_M = [[c, -s, 0, 0.3], [s, c, 0, -0.1], [0, 0, 1, 0.5], [0, 0, 0, 1]]
ODD_S = [[0, 0, 1, 0, -0.2, 0.1], [0, 2, 0, -0.4, 0, 0.6], [0, 0, 0, 0, 3, 4], [0.6, 0, 0.8, 0.1, 0.2, -0.075]]


def _body_axes(M, S):
    return [list(mr.Adjoint(mr.TransInv(np.array(M, float))) @ np.array(x, float)) for x in S]


CASES = {
    "ur5_space": dict(name="ur5poe", frame="tool", joints=[f"j{i}" for i in range(1, 7)], M=UR5_M, S=UR5_S),
    "ur5_body": dict(name="ur5poe", frame="tool", joints=[f"j{i}" for i in range(1, 7)], M=UR5_M,
                     B=_body_axes(UR5_M, UR5_S)),
    "odd_space": dict(name="odd", frame="tip", joints=["h", "r2", "p5", "r"], M=ODD_M, S=ODD_S),
    "odd_body": dict(name="odd", frame="tip", joints=["h", "r2", "p5", "r"], M=ODD_M, B=_body_axes(ODD_M, ODD_S)),
}


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request, tmp_path_factory):
    d = tmp_path_factory.mktemp(request.param)
    desc = CASES[request.param]
    src = d / "robot.json"
    src.write_text(json.dumps(desc))
    return generate(src, [], d / "out"), desc


def _mr(desc, q):
    M = np.array(desc["M"], float)
    if "S" in desc:
        S = np.array(desc["S"], float).T
        T = mr.FKinSpace(M, S, q)
        J_s = mr.JacobianSpace(S, q)
        J_b = mr.Adjoint(mr.TransInv(T)) @ J_s
        B = mr.Adjoint(mr.TransInv(M)) @ S
    else:
        B = np.array(desc["B"], float).T
        T = mr.FKinBody(M, B, q)
        J_b = mr.JacobianBody(B, q)
        J_s = mr.Adjoint(T) @ J_b
        S = mr.Adjoint(M) @ B
    # the other form of the same robot must agree too (checks the oracle and the B/S relation)
    np.testing.assert_allclose(mr.FKinBody(M, B, q), mr.FKinSpace(M, S, q), atol=1e-12)
    np.testing.assert_allclose(mr.JacobianBody(B, q), J_b, atol=1e-12)
    np.testing.assert_allclose(mr.JacobianSpace(S, q), J_s, atol=1e-12)
    return T, J_s, J_b


def test_poe_matches_modern_robotics(case):
    g, desc = case
    rng = np.random.default_rng(11)
    Q = rng.uniform(-np.pi, np.pi, (10, len(desc["joints"])))
    Qd = rng.standard_normal(Q.shape)
    W = rng.standard_normal((10, 6))
    F = g.ids[desc["frame"]]
    want = [_mr(desc, q) for q in Q]
    for label, f in backends(g, F + "_jacobians").items():
        H, J_s, J_b = (np.reshape(x, (10,) + w.shape) for x, w in zip(f(Q), want[0]))
        for k in range(10):
            for a, b, what in ((H[k], want[k][0], "H"), (J_s[k], want[k][1], "J_s"), (J_b[k], want[k][2], "J_b")):
                err = np.max(np.abs(a - b))
                assert err <= 1e-12, f"{label} {what}: {err}"
    twists = backends(g, F + "_twists")
    torques = backends(g, F + "_torques")
    for label in ("loops", "pure", "casadi"):
        T_s, T_b = (np.reshape(x, (10, 6)) for x in twists[label](Q, Qd))
        tau = np.reshape(torques[label](Q, W), (10, -1))
        for k in range(10):
            np.testing.assert_allclose(T_s[k], want[k][1] @ Qd[k], atol=1e-12, rtol=0)
            np.testing.assert_allclose(T_b[k], want[k][2] @ Qd[k], atol=1e-12, rtol=0)
            np.testing.assert_allclose(tau[k], want[k][2].T @ W[k], atol=1e-12, rtol=0)
            # = J_sᵀ W_s with W_s the same wrench in the space frame (eq. 4.10)
            W_s = np.linalg.inv(mr.Adjoint(want[k][0])).T @ W[k]
            np.testing.assert_allclose(tau[k], want[k][1].T @ W_s, atol=1e-11, rtol=0)
    # one configuration, and the pose kernel
    H1 = getattr(g.np, F + "_pose")(Q[2])
    np.testing.assert_allclose(H1, want[2][0], atol=1e-12, rtol=0)
    np.testing.assert_allclose(g.np.fk(Q[2])[0], want[2][0], atol=1e-12, rtol=0)


def test_poe_float_within_a_few_ulps(case):
    g, desc = case
    Q = np.random.default_rng(12).uniform(-np.pi, np.pi, (32, len(desc["joints"]))).astype(np.float32)
    F = g.ids[desc["frame"]]
    f = getattr(g.np, F + "_jacobians")
    eps = np.finfo(np.float32).eps
    d = f(Q.astype(np.float64))
    reach = 1 + np.max(np.linalg.norm(d[0][:, :3, 3], axis=-1))
    for a, b in zip(f(Q), d):
        # J_b = Ad_{H⁻¹} J_s subtracts terms of the size of the reach: ulps are of that size
        assert a.dtype == np.float32
        assert np.max(np.abs(a - b) / (1 + np.abs(b))) <= 8 * eps * reach


def test_poe_publishes_joints_and_frame(case):
    g, desc = case
    assert g.np.JOINTS == tuple(desc["joints"]) and g.np.FRAMES == {desc["frame"]: desc["frame"]}
    assert g.np.LINKS == (desc["frame"],)


def test_every_backend_publishes_the_same_constants(case):
    g, desc = case
    n = len(desc["joints"])
    inf = (float("inf"),) * n  # a PoE description gives no limits
    assert_constants_agree(g, {"JOINTS": tuple(desc["joints"]), "LINKS": (desc["frame"],),
                               "FRAMES": {desc["frame"]: desc["frame"]}, "NQ": n, "NLINKS": 1,
                               "Q_LOWER": tuple(-x for x in inf), "Q_UPPER": inf, "V_MAX": inf, "EFFORT_MAX": inf})


def test_banner_names_the_command_that_regenerates_the_files(tmp_path, monkeypatch, capsys):
    """Generated with the default frame and name; the banner's command spells both out."""
    src = tmp_path / "odd.json"
    src.write_text(json.dumps(CASES["odd_body"]))
    out = tmp_path / "out"
    assert cli.main(["robot", str(src), "--out", str(out), "--no-build"]) == 0
    cmd = assert_banner_regenerates(out, tmp_path, tmp_path / "again", monkeypatch)
    assert cmd == "screwgen robot odd.json --frame tip --name odd --out DIR"


BAD = {
    "both forms": ({"S": UR5_S, "B": UR5_S}, 'exactly one of "S"'),
    "no name": ({"name": None}, "no robot name"),
    "bad M": ({"M": [[1, 0, 0, 0], [0, 2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}, '"M" is not a rigid transformation'),
    "mirror M": ({"M": [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}, '"M" is not a rigid'),
    "zero axis": ({"S": [[0] * 6] + UR5_S[1:]}, "joint j1: the screw axis is zero"),
    "short axis": ({"S": [[0, 0, 1]] + UR5_S[1:]}, '"S" (one row (w, v) per joint): needs 6 rows of 6'),
    "nan": ({"S": [[0, 0, float("nan"), 0, 0, 0]] + UR5_S[1:]}, "entry [0][2]: nan is not a finite number"),
    "string entry": ({"M": [["1", 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}, "entry [0][0] must be a number, not '1'"),
    "bad joint name": ({"joints": ["j 1", "j2", "j3", "j4", "j5", "j6"]}, "names that are not allowed"),
    "unknown key": ({"extra": 1}, "unknown key(s) extra"),
    "duplicate joints": ({"joints": ["j1"] * 6}, '"joints" and "frame" must be distinct'),
}


@pytest.mark.parametrize("case_", sorted(BAD))
def test_broken_poe_is_rejected_and_nothing_written(case_, tmp_path, capsys):
    change, message = BAD[case_]
    desc = dict(CASES["ur5_space"])
    desc.update(change)
    if "B" in change and "S" not in change:
        desc.pop("S")
    src = tmp_path / "r.json"
    src.write_text(json.dumps(desc))
    out = tmp_path / "out"
    assert cli.main(["robot", str(src), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("screwgen: error: ") and message in err, err
    assert not out.exists()


def test_not_json_is_rejected(tmp_path, capsys):
    src = tmp_path / "r.json"
    src.write_text("{ not json")
    assert cli.main(["robot", str(src), "--out", str(tmp_path / "o")]) == 2
    assert "r.json: not valid JSON" in capsys.readouterr().err


def test_robot_kernels_name_registered_claims(case):
    from screwgen.derivations import claims

    ids = {c.id for c in claims.all_claims()}
    for k in case[0].kernels:
        assert k.claims and set(k.claims) <= ids, (k.name, set(k.claims) - ids)
        assert "chain:joint-poe" in k.claims or k.name == "cos_sin"  # cos_sin: the (cos, sin) input alone
        assert ("chain:cos-sin" in k.claims) == (k.name.endswith("_cs") or k.name == "cos_sin")
