"""Derivations as steps (screwgen.derivations.steps): bound intermediate results, carried by the
registry, lowered as temporaries; the tree evaluator built as steps gives the plain expressions."""
from __future__ import annotations

import random

import pytest
import sympy as sp

from screwgen.codegen import Scalar, Vec3, kernel
from screwgen.codegen.lowering import count_ops, lower
from screwgen.codegen.lowering.straightline import INLINE_DEPTH, MAX_DEPTH, height
from screwgen.derivations import chain
from screwgen.derivations.mechanism import Joint, Mechanism
from screwgen.derivations.steps import Inline, Steps, inline, live
from screwgen.derivations.tree import Tree

x, y, z = sp.symbols("x y z", real=True)
R = sp.Rational


def _inline(temps, outs):
    sub = {}
    for s, e in temps:
        sub[s] = e.xreplace(sub)
    return [o.xreplace(sub) for o in outs]


def test_bind_names_what_is_not_an_atom_and_keeps_atoms():
    s = Steps()
    M = s.bind(sp.Matrix([[0, x, x * y], [1, R(5, 2), sp.sin(x) + 1]]))
    assert M[0, 0] == 0 and M[0, 1] == x and M[1, 0] == 1 and M[1, 1] == R(5, 2)
    a, b = M[0, 2], M[1, 2]
    assert a.is_Symbol and b.is_Symbol and a != b and str(a).startswith("sg_s")
    assert s.definitions == ((a, x * y), (b, sp.sin(x) + 1))
    # a later step written in the earlier ones; inline gives the plain expression back
    c = s.bind(a * b + x)
    assert s.inline(c) == x * y * (sp.sin(x) + 1) + x
    assert s.bind(z) is z and len(s) == 3


def test_inline_steps_are_not_taken():
    s = Inline()
    e = x * y + 1
    assert s.bind(e) is e and s.definitions == ()
    assert s.result(e) is e and s.result(e, x) == (e, x)


def test_live_keeps_what_the_roots_need_in_order():
    s = Steps()
    a = s.bind(x * y)
    s.bind(x + y)  # dead
    c = s.bind(a + z)
    d = s.bind(sp.cos(c))
    assert [v for v, _ in live(s.definitions, [d])] == [a, c, d]
    assert live(s.definitions, [x]) == ()


def test_step_prefix_is_reserved_in_generated_code():
    with pytest.raises(ValueError, match="sg_"):
        Steps("tmp")


# ------------------------------------------------------------------------------------------------
# a kernel written as steps
# ------------------------------------------------------------------------------------------------

def _stepped_kernel():
    @kernel(outputs=("y", "n"), module="test_steps")
    def stepped(p: Vec3, s: Scalar) -> tuple[Vec3, Scalar]:
        """A chain of steps: each one squares the last and adds p (zeros stay zeros)."""
        st = Steps()
        v = st.bind(sp.Matrix([p[0] * s, 0, p[2] + s]))
        st.bind(sp.Matrix([sp.cos(s) * p[1]]))  # never read: a dead step
        for _ in range(40):
            v = st.bind(sp.Matrix([v[0] * v[0] + p[0], v[1] * p[1], v[2] * v[0] - s]))
        return st.result(v, st.bind(v[0] + v[2]))
    return stepped


def test_a_kernel_returns_its_outputs_in_steps_and_the_registry_keeps_them():
    k = _stepped_kernel()
    sym = k.symbolic()
    assert len(sym.steps) == 2 + 1 + 40 * 2 + 1  # v, the dead step, two per round, n
    (_, y_out), (_, n_out) = sym.outputs
    assert y_out[1] == 0  # 0 * p_1 folded in every step: the zero never became a step
    plain = [e for _, m in sym.inline() for e in m]
    p0, p1, p2, s = sp.symbols("p_0 p_1 p_2 s", real=True)
    v = [p0 * s, 0, p2 + s]
    for _ in range(40):
        v = [v[0] * v[0] + p0, v[1] * p1, v[2] * v[0] - s]
    assert plain == v + [v[0] + v[2]]
    assert height(plain[0]) > MAX_DEPTH  # written out, the expression is as deep as the recursion


def test_a_stepped_kernel_lowers_to_the_same_values_with_bounded_temporaries():
    k = _stepped_kernel()
    low = lower(k)
    got = _inline(low.temps, [e for _, es in low.outputs for e in es])
    want = [e for _, m in k.symbolic().inline() for e in m]
    assert got == want
    # the dead step (cos s) is gone, nothing deeper than a step reached the code
    assert not any(e.has(sp.cos) for _, e in low.temps)
    assert max(height(e) for _, e in low.temps) <= INLINE_DEPTH + 2
    # one temporary per step read more than once, and no operation beyond those the steps write
    assert low.op_count == sum(count_ops(e) for _, e in low.temps) + sum(
        count_ops(e) for _, es in low.outputs for e in es)
    assert low.op_count <= 2 + 40 * 4 + 1
    assert all(str(t).startswith("sg_t") for t, _ in low.temps)
    assert [str(t) for t, _ in low.temps] == [f"sg_t{i}" for i in range(len(low.temps))]


def test_steps_of_another_kernel_are_not_confused():
    """Two derivations each with their own Steps: the same names, each kernel its own definitions."""
    a = Steps()
    b = Steps()
    ea = a.bind(x * y)
    eb = b.bind(x + y)
    assert ea == eb  # both sg_s0: names are per Steps, the definitions travel with the result
    assert inline(ea, a.definitions) == x * y and inline(eb, b.definitions) == x + y


# ------------------------------------------------------------------------------------------------
# the tree evaluator
# ------------------------------------------------------------------------------------------------

def _rot(c, s, axis):
    """An exact rotation by the angle with cos c, sin s about a coordinate axis."""
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    M = sp.eye(3)
    M[i, i], M[i, j], M[j, i], M[j, j] = c, -s, s, c
    return M


def _exact_mechanism() -> Mechanism:
    """Four links: a revolute joint on a generic unit axis, a prismatic one, a fixed offset, and a
    mimic of the first (θ = 2 q_0 + 1/3), every constant exact."""
    def pose(Rm, p):
        H = sp.eye(4)
        H[:3, :3] = Rm
        H[:3, 3] = sp.Matrix(p)
        return H

    O1 = pose(_rot(R(3, 5), R(4, 5), 0), [R(1, 2), 0, R(1, 3)])
    O2 = pose(_rot(R(5, 13), R(12, 13), 2), [0, R(1, 4), 1])
    O3 = pose(_rot(R(8, 17), -R(15, 17), 1), [R(2, 7), R(1, 5), 0])
    O4 = pose(sp.eye(3), [0, 0, R(1, 2)])
    X1 = sp.Matrix([R(2, 3), R(1, 3), R(2, 3), 0, 0, 0])
    X2 = sp.Matrix([0, 0, 0, R(3, 5), 0, R(4, 5)])
    X4 = sp.Matrix([0, R(3, 5), R(4, 5), R(1, 5), 0, 0])  # a screw with pitch
    joints = (None,
              Joint("j1", 0, 1, O1, X1, 0),
              Joint("j2", 1, 2, O2, X2, 1),
              Joint("f", 2, 3, O3, None),
              Joint("m", 3, 4, O4, X4, 0, R(2), R(1, 3)))
    return Mechanism("exact", ("base", "a", "b", "c", "d"), joints, ("j1", "j2"), ((-1, 1), (-1, 1)),
                     (0, 1, 2, 3, 4))


def test_the_tree_in_steps_is_the_tree_written_out():
    mech = _exact_mechanism()
    q = sp.Matrix(sp.symbols("q_0 q_1", real=True))
    plain = Tree(mech, q)
    stepped = Tree(mech, q, Steps())
    assert plain.steps.definitions == () and len(stepped.steps) > 0
    for link in range(1, 5):
        for a, b in zip(plain.poses[link], stepped.steps.inline(stepped.poses[link])):
            assert sp.expand(a - b) == 0
        # the Jacobians' forms may differ (each tree picks its columns' side by counting its own
        # operations): equal as values, at exact points to 40 digits
        H, J_s, J_b = plain.jacobians(link)
        H2, J_s2, J_b2 = (stepped.steps.inline(m) for m in stepped.jacobians(link))
        for at in ({q[0]: R(1, 3), q[1]: R(-2, 5)}, {q[0]: R(-7, 4), q[1]: R(3, 2)}):
            for m1, m2 in ((H, H2), (J_s, J_s2), (J_b, J_b2)):
                assert all(abs(sp.N((a - b).xreplace(at), 50)) < 1e-40 for a, b in zip(m1, m2))
    # every step a single composition: bounded whatever the chain
    assert max(height(e) for _, e in stepped.steps.definitions) <= 6


def test_the_tree_in_steps_keeps_the_zeros_of_a_pose():
    mech = _exact_mechanism()
    q = sp.Matrix(sp.symbols("q_0 q_1", real=True))
    t = Tree(mech, q, Steps())
    for link in range(5):
        assert list(t.poses[link][3, :]) == [0, 0, 0, 1]
    # the prismatic joint's translation-only exponential: its rotation is the origin's, constants
    assert all(e.is_Number for e in t.steps.inline(chain.joint_exp(mech.joints[2].axis, q[1]))[:3, :3])


def test_the_steps_grow_linearly_with_the_chain():
    """Each link adds the same number of steps, each of bounded depth: no step sees the chain. The
    links repeat with period three (a link's count depends on the axis its origin rotates about,
    the zeros of a sparse product), so each period adds the same."""
    def serial(n):
        rng = random.Random(n)
        joints = [None]
        for i in range(n):
            c, s = [(R(3, 5), R(4, 5)), (R(5, 13), R(12, 13)), (R(8, 17), R(15, 17))][i % 3]
            O = sp.eye(4)
            O[:3, :3] = _rot(c, s, i % 3)
            O[:3, 3] = sp.Matrix([R(rng.randint(1, 9), 10), 0, R(1, 3)])
            joints.append(Joint(f"j{i}", i, i + 1, O, sp.Matrix([R(2, 3), R(1, 3), R(2, 3), 0, 0, 0]), i))
        names = ("base",) + tuple(f"l{i}" for i in range(n))
        return Mechanism(f"s{n}", names, tuple(joints), tuple(f"j{i}" for i in range(n)),
                         ((-1, 1),) * n, (n,))

    counts, depths = [], []
    for n in (6, 12, 42):
        t = Tree(serial(n), sp.Matrix(sp.symbols(f"q_0:{n}", real=True)), Steps())
        t.jacobians(n)
        counts.append(len(t.steps))
        memo: dict = {}
        depths.append(max(height(e, memo) for _, e in t.steps.definitions))
    per_link = [(counts[1] - counts[0]) / 6, (counts[2] - counts[1]) / 30]
    assert per_link[0] == per_link[1], counts
    assert max(depths) == min(depths), depths
