"""One call per control tick: ``screwgen robot … --tick`` adds the kernel tick, every requested
frame's pose and Jacobians in one call, equal to the separate kernels in every backend (and its
(cos, sin) variant tick_cs to theirs), with one sine and cosine per joint angle in its C; the
mechanism that builds it joins any kernel specifications."""
from __future__ import annotations

import re

import numpy as np
import pytest
import sympy as sp

from robot_support import assert_banner_regenerates, backends, banner_command, generate, random_q, robot_file
from screwgen.codegen import cli, declare
from screwgen.codegen.model.registry import KernelSpec
from screwgen.codegen.model.types import Mat, Vec, Vec3
from screwgen.codegen.robots import robot
from screwgen.codegen.robots.tick import tick_spec
from test_robot_cs import MIX

ROBOTS = {
    "panda": ("panda_description/urdf/panda.urdf", ["panda_hand", "panda_leftfinger", "panda_rightfinger"]),
    "mix": (None, ["tip", "d", "b"]),
}


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def case(request, tmp_path_factory):
    rel, frames = ROBOTS[request.param]
    d = tmp_path_factory.mktemp(request.param)
    if rel is None:
        src = d / "mix.urdf"
        src.write_text(MIX)
    else:
        src = robot_file(rel)
    ks, target, rb = robot.load(src, frames, tick=True, cs=True)
    from screwgen.codegen.output import build, generate as gen
    from robot_support import Generated, load_module

    out = d / "out"
    gen.generate(ks, out, target)
    build.build(out)
    tag = f"tick_{rb.name}_{abs(hash(str(out)))}"
    ids = dict(target.constants)["FRAMES"]
    return Generated(rb, ids, out, load_module(tag + "_np", out / "numpy" / "__init__.py"),
                     load_module(tag + "_ca", out / "casadi" / "__init__.py"), ks, target)


def test_tick_returns_every_frames_pose_and_jacobians(case):
    g = case
    tick = next(k for k in g.kernels if k.name == "tick")
    assert [a.name for a in tick.inputs] == ["q"]
    assert [a.name for a in tick.outputs] == [f"{i}_{o}" for i in g.ids.values() for o in ("H", "J_s", "J_b")]


@pytest.mark.parametrize("cs", [False, True])
def test_tick_equals_the_separate_kernels_in_every_backend(case, cs):
    g = case
    Q = random_q(g.robot, 7, seed=4)
    x = g.np.cos_sin(Q) if cs else Q
    suffix = "_cs" if cs else ""
    want = [w for ident in g.ids.values() for w in getattr(g.np, f"{ident}_jacobians{suffix}")(x)]
    for label, f in backends(g, "tick" + suffix).items():
        got = f(x)
        assert len(got) == len(want)
        for a, b in zip(got, want):
            np.testing.assert_allclose(np.reshape(a, b.shape), b, rtol=0, atol=1e-13 * (1 + np.abs(b).max()),
                                       err_msg=label)
    for a, b in zip(g.np.tick(Q.astype(np.float32)), want):  # the C float kernel
        assert a.dtype == np.float32
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-5 * (1 + np.abs(b).max()))


def test_tick_computes_each_joint_angle_s_sine_and_cosine_once(case):
    """One trig pass: tick's C takes the sine and cosine of each distinct joint angle on the frames'
    chains once (a sin and a cos of libm, or one call of the C runtime's sincos), however many
    frames share it."""
    g = case
    rb = g.robot
    src = (g.out / "c" / f"{rb.name}.c").read_text()
    body = src[src.index(f"void {rb.name}_tick(const double"):]
    calls = re.findall(r"\b(?:sin|cos|\w+__sincos)\(([^()]*)\)", body[:body.index("\n}\n")])
    on_chains = {(j.coordinate, j.scale, j.offset) for f in g.ids for j in rb.chain_to(rb.link_index(f))
                 if j.coordinate is not None and any(w != 0 for w in j.axis[:3])}  # the rotating joints
    assert len(set(calls)) == len(on_chains) and len(calls) <= 2 * len(on_chains), calls


def test_the_banner_says_tick_and_regenerates_it(tmp_path, monkeypatch):
    src = tmp_path / "mix.urdf"
    src.write_text(MIX)
    out = tmp_path / "out"
    assert cli.main(["robot", str(src), "--frame", "tip", "--frame", "d", "--tick", "--cs", "--out", str(out), "--no-build"]) == 0
    header = (out / "c" / "mix.h").read_text()
    assert "void mix_tick(const double q[3], double tip_H[16], double tip_J_s[18], double tip_J_b[18], " \
           "double d_H[16], double d_J_s[18], double d_J_b[18]);" in header
    assert "void mix_tick_cs(const double cs[5]" in header
    assert banner_command(out) == "screwgen robot mix.urdf --frame tip --frame d --name mix --tick --cs --out DIR"
    assert_banner_regenerates(out, tmp_path, tmp_path / "again", monkeypatch)
    assert cli.main(["robot", str(src), "--frame", "tip", "--out", str(tmp_path / "plain"), "--no-build"]) == 0
    assert "_tick" not in (tmp_path / "plain" / "c" / "mix.h").read_text()


# -- the mechanism on its own: any specifications join -------------------------------------------

def _spec(name, inputs, outputs, func):
    return KernelSpec(name, inputs, outputs, func, f"{name}.", "eq:4.5", ("chain:joint-poe",))


def test_members_join_with_their_inputs_once_in_order_of_appearance():
    x, y = sp.symbols("x y", real=True)
    a = _spec("a", (("q", Vec(2)), ("g", Vec3)), (("u", Vec(2)),), lambda q, g: q * g[2])
    b = _spec("b", (("q", Vec(2)), ("v", Vec(2))), (("w", Mat(2, 2)),), lambda q, v: q * v.T)
    t = declare(tick_spec([("A", a), ("", b)], name="both"))
    assert [(i.name, i.shape) for i in t.inputs] == [("q", Vec(2)), ("g", Vec3), ("v", Vec(2))]
    assert [o.name for o in t.outputs] == ["A_u", "w"]
    (_, u), (_, w) = t.symbolic().outputs
    q = [sp.Symbol(f"q_{i}", real=True) for i in range(2)]
    assert list(u) == [q[0] * sp.Symbol("g_2", real=True), q[1] * sp.Symbol("g_2", real=True)]
    assert w[0, 1] == q[0] * sp.Symbol("v_1", real=True)
    assert t.claims == ("chain:joint-poe",) and t.equation == "eq:4.5"


def test_members_that_disagree_on_an_input_are_refused():
    a = _spec("a", (("q", Vec(2)),), (("u", Vec(2)),), lambda q: q)
    b = _spec("b", (("q", Vec(3)),), (("w", Vec(3)),), lambda q: q)
    with pytest.raises(ValueError, match="input q of b is Vec3, of another member Vec2"):
        tick_spec([("a", a), ("b", b)])
    with pytest.raises(ValueError, match="no kernels to join"):
        tick_spec([])
    with pytest.raises(ValueError, match="distinct"):  # two members' outputs of one name: the registry's check
        declare(tick_spec([("", a), ("", a)]))
