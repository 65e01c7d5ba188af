"""The C backend's regimes (codegen/backends/c/regimes.py): a select between costly arms is one
branch to a straight-line block per regime. The generated C with its regimes gives bit for bit what
the same kernels give with every select printed as ``?:`` (both arms computed), in double and float,
on inputs at and across every threshold (θ near 0, the series' bounds, 2π/3 region, near π along
each axis, π), with NaN and infinity in any entry; and no select between costly arms is left."""
from __future__ import annotations

import math

import numpy as np
import pytest

from harness import KERNELS

from screwgen.codegen.backends.c import CBackend
from screwgen.codegen.backends.c.model import function_model
from screwgen.codegen.backends.c.regimes import Branch, Temp, _regime_conditions, regimes
from screwgen.codegen.lowering import lower
from screwgen.codegen.output.generate import CHAPTER_TARGET
from screwgen.codegen.support.cbridge import CLibrary, compile_shared

#: kernels that have regimes, and how many branches each (the logs: near π, the series; se3_log
#: also the series of V⁻¹; the exps and Jacobians: the series near θ = 0; screw_axis: ω = 0)
REGIMES = {"so3_exp": 1, "so3_log": 2, "se3_exp": 1, "se3_log": 3, "screw_axis": 3, "wrench_axis": 3,
           "so3_left_jacobian": 1, "so3_right_jacobian": 1, "so3_left_jacobian_inverse": 1,
           "so3_right_jacobian_inverse": 1, "se3_left_jacobian": 2, "se3_right_jacobian": 2,
           "se3_left_jacobian_inverse": 2, "se3_right_jacobian_inverse": 2}
BY_NAME = {k.name: k for k in KERNELS}


def _model(k):
    return function_model(lower(k), "sg_o")


def _tree(m):
    return regimes(m.temps, [st.value for st in m.stores if not st.value.is_number])


def test_the_kernels_with_costly_selects_have_regimes_and_no_such_select_is_left():
    def walk(block):
        for item in block.items:
            if isinstance(item, Branch):
                yield from walk(item.then)
                yield from walk(item.orelse)
            else:
                yield item

    found = {}
    for k in KERNELS:
        tree = _tree(_model(k))
        if tree.branches():
            found[k.name] = tree.branches()
        for t in walk(tree):
            assert isinstance(t, Temp)
            assert _regime_conditions(t.resolved()) == [], (k.name, t.symbol, t.resolved())
    assert found == REGIMES


def _rotation(w: np.ndarray) -> np.ndarray:
    th = float(np.linalg.norm(w))
    if th == 0:
        return np.eye(3)
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) / th
    return np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K


def _inputs(k, rng) -> list[list[np.ndarray]]:
    """Input sets at and across every threshold: θ from 0 to π along each axis and random axes,
    with a zero and a random translation; then each entry of one set NaN, +inf and -inf in turn."""
    thetas = [0.0, 1e-300, 1e-12, 1e-8, 1e-4, 0.05, 0.1999, 0.2, 0.2001, 0.5, 1.0, 2.0, 2 * math.pi / 3 - 1e-9,
              2 * math.pi / 3, 2.1, 3.0, math.pi - 1e-3, math.pi - 1e-6, math.pi - 1e-9, math.pi, 4.0]
    axes = [np.eye(3)[i] for i in range(3)] + [x / np.linalg.norm(x) for x in rng.standard_normal((3, 3))]
    axes += [np.array([1.0, 1.0, 1.0]) / math.sqrt(3), np.array([1.0, 1e-7, -1e-7])]
    sets = []
    for th in thetas:
        for ax in axes:
            for v in (np.zeros(3), rng.standard_normal(3)):
                w = th * ax
                one = []
                for a in k.inputs:
                    shape = a.shape.numpy_shape
                    if shape == (3,):
                        one.append(w)
                    elif shape == (6,):
                        one.append(np.concatenate([w, v]))
                    elif shape == (3, 3):
                        one.append(_rotation(w))
                    elif shape == (4, 4):
                        H = np.eye(4)
                        H[:3, :3], H[:3, 3] = _rotation(w), v
                        one.append(H)
                    else:
                        raise AssertionError(f"{k.name}: no input set for shape {shape}")
                sets.append(one)
    base = sets[len(sets) // 2]
    for i, a in enumerate(k.inputs):
        for e in range(a.shape.size):
            for bad in (math.nan, math.inf, -math.inf):
                one = [x.copy() for x in base]
                one[i].reshape(-1)[e] = bad
                sets.append(one)
    return sets


@pytest.fixture(scope="module")
def libraries(tmp_path_factory):
    """The chapter's C rendered with regimes and with every select as ?:, each compiled."""
    lows = [lower(k) for k in KERNELS]
    out = {}
    for tag, branches in (("regimes", True), ("selects", False)):
        d = tmp_path_factory.mktemp(tag)
        files = CBackend(branches=branches).render(lows, CHAPTER_TARGET, {})
        for rel, data in files.items():
            (d / rel.split("/")[-1]).write_bytes(data)
        src = d / f"{CHAPTER_TARGET.name}.c"
        out[tag] = (CLibrary(compile_shared(src, d / "lib.so"), KERNELS, CHAPTER_TARGET.prefix), src.read_text())
    return out


def test_the_regimes_are_printed_as_branches(libraries):
    with_regimes, plain = libraries["regimes"][1], libraries["selects"][1]
    assert with_regimes != plain
    for name, n in REGIMES.items():
        k = BY_NAME[name]
        head = f"void sg_{name}(" + ", ".join([f"const double {a.name}[{a.shape.size}]" for a in k.inputs]
                                              + [f"double {a.name}[{a.shape.size}]" for a in k.outputs]) + ")\n{\n"
        body, selects = (text.split(head)[1].split("\n}\n")[0] for text in (with_regimes, plain))
        assert body.count("if (") == body.count("} else {") == n, name
        assert "if (" not in selects, name


@pytest.mark.parametrize("name", sorted(REGIMES))
@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_regimes_give_bitwise_what_the_selects_give(libraries, name, single):
    k = BY_NAME[name]
    sets = _inputs(k, np.random.default_rng(20261224))
    lib_r, lib_s = libraries["regimes"][0], libraries["selects"][0]
    for one in sets:
        got = lib_r.call(k, *one, single=single)
        want = lib_s.call(k, *one, single=single)
        got, want = (got,) if isinstance(got, np.ndarray) else got, (want,) if isinstance(want, np.ndarray) else want
        for a, g, w in zip(k.outputs, got, want):
            assert _bitwise_equal(g, w), (name, a.name, one, g, w)


def _bitwise_equal(g, w) -> bool:
    """The same bits (so -0.0 is not 0.0), a NaN where the other has a NaN."""
    g, w = np.asarray(g, dtype=np.float64).reshape(-1), np.asarray(w, dtype=np.float64).reshape(-1)
    nan = np.isnan(g)
    return bool(np.array_equal(nan, np.isnan(w)) and np.array_equal(g[~nan].view(np.uint64), w[~nan].view(np.uint64)))
