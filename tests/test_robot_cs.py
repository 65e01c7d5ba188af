"""The (cos, sin) variants (``--cs``, ``cs=True``): every robot kernel K (kinematics, gravity, dynamics) as K_cs, taking per coordinate (cos q_k, sin q_k)
(revolute) or q_k (prismatic) in place of q, equal to K at (cos q, sin q) in every backend (the
compiled C loops in double and float, pure NumPy, CasADi); the kernel cos_sin that computes that
input; the layout published; and the mechanisms refused for them, with the reason."""
from __future__ import annotations

import json
import re

import numpy as np
import pytest

from robot_support import backends, generate, random_q, robot_file
from screwgen.codegen import cli
from screwgen.codegen.robots import robot
from screwgen.codegen.robots import cos_sin
from screwgen.codegen.robots import urdf as reader
from screwgen.codegen.support import samples

LIMIT = '<limit lower="-2" upper="2.5" effort="1" velocity="1"/>'


def _joint(name, parent, child, type_="revolute", axis="0 0 1", xyz="0.1 0.2 0.3", rpy="0 0 0", extra=""):
    limit = LIMIT if type_ in ("revolute", "prismatic") else ""
    return (f'<joint name="{name}" type="{type_}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>{limit}{extra}</joint>')


def _urdf(*joints, name="mix") -> str:
    links = sorted({m for j in joints for m in re.findall(r'link="(\w+)"', j)})
    return f'<robot name="{name}">' + "".join(f'<link name="{ln}"/>' for ln in links) + "".join(joints) + "</robot>"


#: revolute, continuous (a rotated origin, a generic axis), a revolute mimic with multiplier -1 and an
#: offset, a prismatic joint, a revolute mimic of the prismatic one (its own trig, inside), a fixed tip
MIX = _urdf(_joint("j1", "a", "b"),
            _joint("j2", "b", "c", "continuous", axis="0.3 -0.4 0.866", rpy="0.2 -0.7 1.1"),
            _joint("j3", "c", "d", extra='<mimic joint="j1" multiplier="-1" offset="0.3"/>', axis="1 0 0"),
            _joint("j4", "d", "e", "prismatic", axis="0 1 0"),
            _joint("j5", "e", "f", axis="0 0 1", extra='<mimic joint="j4" multiplier="2" offset="0.1"/>'),
            _joint("j6", "f", "tip", "fixed", xyz="0 0 0.2", rpy="0 1.5707963267948966 0"))

#: UR5 with its gravity and dynamics kernels too, Panda with its gravity kernels (MIX has no inertials)
ROBOTS = {
    "mix": (None, ["tip", "d"]),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", ["tool0"]),
    "panda": ("panda_description/urdf/panda.urdf", ["panda_hand", "panda_rightfinger"]),  # a prismatic mimic
}


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def case(request, tmp_path_factory):
    rel, frames = ROBOTS[request.param]
    d = tmp_path_factory.mktemp(request.param)
    src = d / "mix.urdf"
    if rel is None:
        src.write_text(MIX)
    else:
        src = robot_file(rel)
    return generate(src, frames, d / "out", cs=True, gravity=rel is not None, dynamics=request.param == "ur5")


def _inputs(k, n: int, seed: int):
    """n draws of the kernel's inputs after q (q̇, W_b: the sampler's), one array per input."""
    rng = np.random.default_rng(seed)
    rest = [samples.draw(k.inputs[1:], rng) for _ in range(n)]
    return [np.stack(col) for col in zip(*rest)] if k.inputs[1:] else []


def _as_tuple(x):
    return x if isinstance(x, tuple) else (x,)


def test_every_kernel_has_its_cs_variant_and_they_agree_in_every_backend(case):
    g = case
    by = {k.name: k for k in g.kernels}
    bases = [k for k in g.kernels if not k.name.endswith("_cs") and k.name != "cos_sin"]
    assert bases and all(k.name + "_cs" in by for k in bases)
    assert ("gravity_torque" in by) == (g.robot.name != "mix")
    assert ("mass_matrix" in by and "forward_dynamics" in by) == (g.robot.name == "ur5")
    Q = random_q(g.robot, 6, seed=7)
    CS = samples.cos_sin(cos_sin.revolute(g.robot), Q)  # in NumPy, independently of the kernels
    for k in bases:
        kc = by[k.name + "_cs"]
        assert [a.name for a in kc.inputs] == ["cs"] + [a.name for a in k.inputs[1:]]
        assert [(a.name, a.shape) for a in kc.outputs] == [(a.name, a.shape) for a in k.outputs]
        rest = _inputs(k, len(Q), seed=len(k.name))
        want = _as_tuple(getattr(g.np, k.name)(Q, *rest))
        reach = 1 + max(np.abs(w).max() for w in want)
        for label, f in backends(g, kc.name).items():
            got = _as_tuple(f(CS, *rest))
            for a, b in zip(got, want):
                err = np.max(np.abs(np.reshape(a, b.shape) - b))
                assert np.all(np.isfinite(a)) and err <= 1e-13 * reach, f"{kc.name} {label}: {err:.3g}"
        # the C float kernels (float32 in): the same within float rounding of the double result
        got = _as_tuple(getattr(g.np, kc.name)(CS.astype(np.float32), *[r.astype(np.float32) for r in rest]))
        for a, b in zip(got, want):
            assert a.dtype == np.float32
            assert np.max(np.abs(a - b)) <= 64 * np.finfo(np.float32).eps * reach * (1 + np.abs(rest[0]).max()
                                                                                      if rest else 1), kc.name


def test_cos_sin_computes_the_input_and_the_layout_is_published(case):
    g = case
    rb = g.robot
    rev = cos_sin.revolute(rb)
    Q = random_q(rb, 5, seed=3)
    CS = samples.cos_sin(rev, Q)
    for label, f in backends(g, "cos_sin").items():
        np.testing.assert_allclose(np.reshape(f(Q), CS.shape), CS, rtol=0, atol=2e-16, err_msg=label)
    names = []
    for name, r in zip(rb.coordinates, rev):
        names += [f"cos {name}", f"sin {name}"] if r else [name]
    assert g.np.CS_JOINTS == g.ca.CS_JOINTS == tuple(names) and g.np.NCS == len(names)
    header = (g.out / "c" / f"{rb.name}.h").read_text()
    assert f"#define {rb.name}_NCS {len(names)}\n" in header
    assert "(cos, sin) kernels: each kernel K also as K_cs" in header and "(cos, sin) kernels" in g.np.__doc__
    jac = next(k for k in g.kernels if k.name.endswith("_jacobians"))
    assert f"void {rb.name}_{jac.name}_cs(const double cs[{len(names)}], double H[16]" in header
    assert f"void {rb.name}_cos_sin(const double q[{rb.n}], double cs[{len(names)}]);" in header


def test_the_layout_is_cos_then_sin_per_revolute_coordinate_in_q_order():
    rb = reader.parse(MIX.encode())
    assert rb.coordinates == ("j1", "j2", "j4")
    assert cos_sin.revolute(rb) == (True, True, False)
    assert cos_sin.layout(rb) == ("cos j1", "sin j1", "cos j2", "sin j2", "j4")
    assert cos_sin.refusal(rb) is None


def test_a_revolute_coordinates_cs_kernel_calls_no_trig(case):
    """The point of the variant: no sin or cos of a revolute coordinate is left in its C (MIX's
    revolute mimic of the prismatic j4 keeps its own)."""
    g = case
    src = (g.out / "c" / f"{g.robot.name}.c").read_text()
    for k in g.kernels:
        if k.name.endswith("_cs"):
            body = src[src.index(f"void {g.robot.name}_{k.name}(const double"):]
            body = body[:body.index("\n}\n")]
            angles = set(re.findall(r"\b(?:sin|cos|\w+__sincos)\(([^()]*)\)", body))  # libm's or the runtime's
            assert len(angles) <= (1 if g.robot.name == "mix" else 0), (k.name, angles)


@pytest.mark.parametrize("mimic, joint_type, why", [
    ('<mimic joint="j1" multiplier="2" offset="0"/>', "revolute",
     "mimic joint j2 follows j1 with multiplier 2: the cosine and sine of a multiple other than +-1"),
    ('<mimic joint="j1" multiplier="0.5"/>', "continuous", "mimic joint j2 follows j1 with multiplier 0.5"),
    ('<mimic joint="j1" multiplier="1"/>', "prismatic",
     "prismatic joint j2 follows the revolute coordinate j1: its displacement is a multiple of that angle"),
])
def test_a_mechanism_that_cannot_take_cos_sin_is_refused_for_it_saying_why(tmp_path, mimic, joint_type, why, capsys):
    text = _urdf(_joint("j1", "a", "b"), _joint("j2", "b", "c", joint_type, extra=mimic))
    rb = reader.parse(text.encode())
    assert cos_sin.refusal(rb).startswith(why)
    ks, target, _ = robot.from_mechanism(rb, ["c"], cs=True)
    assert not any(k.name.endswith("_cs") or k.name == "cos_sin" for k in ks) and ks
    assert f"No (cos, sin) kernels (_cs): {cos_sin.refusal(rb)}." in target.notes
    assert "NCS" not in dict(target.constants)
    src = tmp_path / "r.urdf"
    src.write_text(text)
    assert cli.main(["robot", str(src), "--frame", "c", "--cs", "--out", str(tmp_path / "out"), "--no-build"]) == 0
    assert f"robot mix: no (cos, sin) kernels (_cs): {why}" in capsys.readouterr().out
    assert "No (cos, sin) kernels (_cs)" in (tmp_path / "out" / "c" / "mix.h").read_text()


def test_a_helical_screw_is_refused_for_cs(tmp_path):
    from test_robot_poe import CASES

    rb = robot.read(_json(tmp_path, CASES["odd_space"]))
    assert cos_sin.refusal(rb).startswith("joint h is helical (a screw of nonzero pitch)")


def test_a_poe_description_of_revolute_screws_gets_its_variants(tmp_path):
    """Space-frame screws of pitch 0 whose points are off the origin (v ≠ 0): no stray angle."""
    from test_robot_poe import CASES

    g = generate(_json(tmp_path, CASES["ur5_space"]), [], tmp_path / "out", cs=True)
    Q = random_q(g.robot, 4, seed=2)
    got = g.np.tool_jacobians_cs(g.np.cos_sin(Q))
    for a, b in zip(got, g.np.tool_jacobians(Q)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-14)


def _json(tmp_path, desc):
    src = tmp_path / "robot.json"
    src.write_text(json.dumps(desc))
    return src


def test_they_are_opt_in_and_the_banner_says_cs_when_asked(tmp_path, monkeypatch):
    from robot_support import assert_banner_regenerates, banner_command

    src = tmp_path / "mix.urdf"
    src.write_text(MIX)
    assert cli.main(["robot", str(src), "--frame", "tip", "--out", str(tmp_path / "plain"), "--no-build"]) == 0
    header = (tmp_path / "plain" / "c" / "mix.h").read_text()
    assert "_cs(" not in header and "cos_sin" not in header and "(cos, sin)" not in header and "NCS" not in header
    assert banner_command(tmp_path / "plain") == "screwgen robot mix.urdf --frame tip --name mix --out DIR"
    assert cli.main(["robot", str(src), "--frame", "tip", "--cs", "--out", str(tmp_path / "out"), "--no-build"]) == 0
    header = (tmp_path / "out" / "c" / "mix.h").read_text()
    assert "void mix_tip_jacobians_cs(const double cs[5]" in header and "void mix_cos_sin(" in header
    assert banner_command(tmp_path / "out") == "screwgen robot mix.urdf --frame tip --name mix --cs --out DIR"
    assert_banner_regenerates(tmp_path / "out", tmp_path, tmp_path / "again", monkeypatch)


def test_a_cs_input_of_the_wrong_shape_is_refused_naming_kernel_and_argument(case):
    g = case
    jac = next(k.name for k in g.kernels if k.name.endswith("_jacobians_cs"))
    with pytest.raises(ValueError, match=rf"{jac}.*\bcs\b"):
        getattr(g.np, jac)(np.zeros(g.np.NCS + 1))


def test_nan_in_cs_gives_nan_out_where_nan_in_q_does(case):
    """NaN as a coordinate's cs entries (both for a revolute one) gives NaN in the very output entries
    that NaN as that coordinate of q gives NaN in, in each backend; NaN in one of them, in some of
    those."""
    g = case
    jac = next(k.name for k in g.kernels if k.name.endswith("_jacobians_cs"))
    of_q = backends(g, jac[:-3])
    pos = 0
    for k, r in enumerate(cos_sin.revolute(g.robot)):
        entries = [pos, pos + 1] if r else [pos]
        pos += len(entries)
        q = random_q(g.robot, 1, seed=k)
        cs = g.np.cos_sin(q)
        q[0, k] = np.nan
        for label, f in backends(g, jac).items():
            want = [np.isnan(x) for x in of_q[label](q)]
            for nan_at in [entries] + ([[e] for e in entries] if r else []):
                c = cs.copy()
                c[0, nan_at] = np.nan
                got = [np.isnan(np.reshape(x, w.shape)) for x, w in zip(f(c), want)]
                if len(nan_at) == len(entries):
                    assert all((a == b).all() for a, b in zip(got, want)), (label, k)
                else:
                    assert all((a <= b).all() for a, b in zip(got, want)), (label, k)
                    assert any(a.any() for a in got) == any(w.any() for w in want), (label, nan_at)


def test_cs_gives_only_the_coordinates_of_the_frames_chains(tmp_path):
    """A frame whose chain leaves a coordinate out (MIX's d: j1 and j2, not j4): cs has their (cos,
    sin) only and cos_sin computes those; fk, which reads j4 too, has no _cs variant; the frame's
    _cs kernels equal its q kernels in every backend."""
    src = tmp_path / "mix.urdf"
    src.write_text(MIX)
    g = generate(src, ["d"], tmp_path / "out", cs=True)
    assert cos_sin.scope(g.robot, [g.robot.link_index("d")]) == (0, 1)
    assert g.np.CS_JOINTS == g.ca.CS_JOINTS == ("cos j1", "sin j1", "cos j2", "sin j2") and g.np.NCS == 4
    names = {k.name for k in g.kernels}
    assert "fk" in names and "fk_cs" not in names
    assert {"d_pose_cs", "d_jacobians_cs", "d_twists_cs", "d_torques_cs", "cos_sin"} <= names
    header = (g.out / "c" / "mix.h").read_text()
    assert "void mix_cos_sin(const double q[3], double cs[4]);" in header
    assert "2 of the 3 of JOINTS: those of the frames' chains; fk, which reads them all, has no K_cs" in header
    Q = random_q(g.robot, 5, seed=4)
    CS = samples.cos_sin(cos_sin.revolute(g.robot), Q, (0, 1))
    np.testing.assert_allclose(g.np.cos_sin(Q), CS, rtol=0, atol=1e-15)
    for name in ("d_pose", "d_jacobians"):
        want = _as_tuple(getattr(g.np, name)(Q))
        for label, f in backends(g, name + "_cs").items():
            for a, b in zip(_as_tuple(f(CS)), want):
                np.testing.assert_allclose(np.reshape(a, b.shape), b, rtol=0, atol=1e-14, err_msg=label)


def test_a_refused_joint_off_the_frames_chains_does_not_refuse_them():
    """A mimic with multiplier 2 on another branch: the frame's chain does not read it, so its
    kernels get their _cs variants; asked for that branch's frame, they are refused, saying why."""
    text = _urdf(_joint("j1", "a", "b"), _joint("j2", "b", "c", extra='<mimic joint="j1" multiplier="2"/>'),
                 _joint("j3", "a", "e"))
    rb = reader.parse(text.encode())
    ks, target, _ = robot.from_mechanism(rb, ["e"], cs=True)
    assert {"e_jacobians_cs", "cos_sin"} <= {k.name for k in ks} and dict(target.constants)["CS_JOINTS"] == ("cos j3", "sin j3")
    ks, target, _ = robot.from_mechanism(rb, ["c"], cs=True)
    assert not any(k.name.endswith("_cs") for k in ks)
    assert any(n.startswith("No (cos, sin) kernels (_cs): mimic joint j2 follows j1 with multiplier 2") for n in target.notes)
