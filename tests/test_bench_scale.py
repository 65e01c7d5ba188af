"""bench/scale.py: the generic chains and tree it generates, and one measured run."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench import scale  # noqa: E402
from screwgen.codegen.robots import robot  # noqa: E402


def test_the_chains_are_seeded_and_generic(tmp_path):
    assert scale.chain_urdf(12) == scale.chain_urdf(12)
    assert scale.chain_urdf(12, seed=1) != scale.chain_urdf(12)
    p = tmp_path / "c.urdf"
    p.write_text(scale.chain_urdf(12))
    mech = robot.read(p)
    assert mech.n == 12 and len(mech.links) == 13
    assert not mech.notes  # nothing snapped: every axis, origin and angle generic
    for j in mech.joints[1:]:
        assert sum(1 for e in j.axis[:3] if e == 0) == 0
        assert all(not e.is_Integer for e in j.origin[:3, :3])


def test_the_tree_has_its_branches_and_tips(tmp_path):
    p = tmp_path / "t.urdf"
    p.write_text(scale.tree_urdf(5, 3))
    mech = robot.read(p)
    assert mech.n == 15
    tips = scale.tree_frames(5, 3)
    parents = {j.parent for j in mech.joints if j is not None}
    assert sorted(tips) == sorted(ln for i, ln in enumerate(mech.links) if i not in parents)


def test_one_run_is_measured_and_reported(tmp_path):
    r = scale.run(scale.chain_urdf(3), ["l3"], tmp_path, "chain3")
    assert "error" not in r, r
    assert r["cpu"] > 0 and r["rss_mib"] > 10 and r["ops"] > 3 * 100 and r["compile"] > 0
    r["joints"] = 3
    text = scale.markdown([r, {"label": "chain99", "joints": 99, "error": "boom"}])
    assert "| chain3 | 3 |" in text and "| chain99 | 99 |" in text and "boom" in text
    # what failed is reported, not raised
    bad = scale.run("<robot/>", ["l3"], tmp_path, "bad")
    assert "error" in bad
