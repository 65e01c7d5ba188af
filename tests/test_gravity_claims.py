"""The inertia and gravity claims can fail: each is run with one derivation broken the way such code
goes wrong (the inertial's rotation transposed, the parallel-axis term's sign, the wrench's cross
product reversed, the subtree's mass left out of its first moment, a payload not moved into its
link's frame, …) and must then fail, refuted; unbroken, it is proven."""
from __future__ import annotations

import pytest
import sympy as sp

from screwgen.derivations import claims, gravity, inertia, so3

IDS = ("inertia:urdf-frame", "inertia:lump", "inertia:physical", "gravity:torque-sum", "gravity:barycentric-step",
       "gravity:barycentric", "gravity:gradient", "gravity:payload")


@pytest.mark.parametrize("cid", IDS)
def test_proven_as_they_stand(cid):
    r = claims.check(claims.get(cid))
    assert r.status == claims.PROVEN and r.error is None, r.error


@staticmethod
def _broken_carry(H, h, M):
    R = H[:3, :3]
    return R * h  # the subtree's mass times the offset left out


def _broken_payload(tree, frame, m, c):
    k, _ = tree.rides[frame]
    return k, m, m * c  # c_p not moved into the moving link's frame


def _broken_jacobian(n, columns, x):
    J = sp.zeros(3, n)
    for k, a, S in columns:
        J[:, k] += a * (S[:3, 0].cross(x) - S[3:, 0])
    return J


BROKEN = {
    "R I Rᵀ written Rᵀ I R": (inertia, "rotate", lambda R, I: R.T * I * R, ("inertia:urdf-frame", "inertia:lump")),
    "parallel axis with + m d̃ d̃": (inertia, "parallel_axis", lambda m, d, I: I + m * so3.hat(d) * so3.hat(d),
                                    ("inertia:lump",)),
    "second moment without ½": (inertia, "second_moment", lambda I: I.trace() * sp.eye(3) - I,
                                ("inertia:physical", "inertia:lump")),
    "weight as (g × h, M g)": (gravity, "weight_wrench", lambda h, M, g: sp.Matrix.vstack(g.cross(h), M * g),
                               ("gravity:barycentric-step", "gravity:barycentric")),
    "first moment without M p": (gravity.Barycentric, "_carry", _broken_carry,
                                 ("gravity:barycentric",)),
    "payload not in its link's frame": (gravity, "payload", _broken_payload, ("gravity:payload",)),
    "point Jacobian ω × x − v": (gravity, "point_jacobian", _broken_jacobian,
                                 ("gravity:torque-sum", "gravity:barycentric")),
}


@pytest.mark.parametrize("what", BROKEN)
def test_a_broken_derivation_is_refuted(monkeypatch, what):
    owner, name, replacement, ids = BROKEN[what]
    monkeypatch.setattr(owner, name, replacement)
    for cid in ids:
        r = claims.check(claims.get(cid))
        assert r.status == claims.FAILED, (what, cid)
        assert r.error and ("Refuted" in r.error or "Undecided" in r.error), (what, cid, r.error)
