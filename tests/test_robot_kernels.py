"""Robot kernels declared as data (registry.KernelSpec): their types (q a JointVector with each
coordinate's range, a stack of Poses, Twist and Wrench), the checks a spec goes through (the same as
@kernel's), and the one sampler that draws q within range for tests and bench."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from screwgen.codegen.model.registry import KernelSpec, declare, kernel
from screwgen.codegen.model.types import SE3, SO3, JointVector, Mat, Poses, Rate, Scalar, Twist, Vec, Vec3, Wrench
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import poe
from screwgen.codegen.robots import kernels as robot_kernels
from screwgen.codegen.support import samples

ARM = {"name": "arm", "frame": "tool", "joints": ["j1", "j2", "j3"],
       "M": [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0.2], [0, 0, 0, 1]],
       "S": [[0, 0, 1, 0, 0, 0], [0, 1, 0, -0.1, 0, 0], [0, 0, 0, 1, 0, 0]]}


def test_a_spec_is_a_kernel_with_its_declared_types():
    def act(H, p):
        return H[:3, :3] * p + H[:3, 3]

    k = declare(KernelSpec("my_act", (("H", SE3), ("p", Vec3)), (("p_j", Vec3),), act,
                           "p^j = R p^i + o.", "eq:4.4", ("eq:4.4",)))
    assert [(a.name, a.shape) for a in k.inputs] == [("H", SE3), ("p", Vec3)]
    assert [(a.name, a.shape) for a in k.outputs] == [("p_j", Vec3)]
    assert (k.name, k.summary, k.equation, k.claims, k.module) == ("my_act", "p^j = R p^i + o.", "eq:4.4",
                                                                  ("eq:4.4",), __name__)
    assert act.__annotations__ == {}  # nothing written onto the function
    H, p = k.input_symbols()[0][1], k.input_symbols()[1][1]
    assert k.symbolic().outputs[0][1] == H[:3, :3] * p + H[:3, 3]
    header = gen.render([k], gen.Target("spec", "sp", "a test"))["c/spec.h"].decode()
    assert "void sp_my_act(const double H[16], const double p[3], double p_j[3]);" in header


def _as_decorated(name, inputs, outputs):
    """The same declaration through @kernel: a function whose annotations say it."""
    ns: dict = {}
    exec(f"def f({', '.join(n for n, _ in inputs)}):\n    return 0\n", ns)
    f = ns["f"]
    f.__annotations__ = dict(inputs, **{"return": outputs[0][1] if len(outputs) == 1 else
                                        tuple[tuple(s for _, s in outputs)]})
    return kernel(name, outputs=tuple(n for n, _ in outputs))(f)


@pytest.mark.parametrize("name, inputs, outputs, message", [
    ("k", (("x", "Vec3"),), (("y", Vec3),), "argument 'x' needs a shape"),
    ("k", (("R", SO3), ("R_dot", Rate("S"))), (("y", Vec3),), "not an argument declared before it"),
    ("k", (("R", SO3),), (("y", Rate("R")),), "a rate of an argument is an input type"),
    ("k", (("x", Vec3),), (("x", Vec3),), "argument and output names must be distinct"),
    ("k", (("p", Vec3), ("p_0", Scalar)), (("y", Vec3),), "clashes with argument 'p'"),
    ("k 1", (("x", Vec3),), (("y", Vec3),), "kernel name 'k 1' is not a valid identifier"),
    ("k", (("x", Vec3),), (("y-1", Vec3),), "output 'y-1' is not a valid identifier"),
])
def test_a_spec_is_checked_as_a_decorated_kernel_is(name, inputs, outputs, message):
    with pytest.raises(ValueError, match=message):
        declare(KernelSpec(name, inputs, outputs, lambda *a: 0))
    if all(not isinstance(s, str) for _, s in inputs):
        with pytest.raises(ValueError, match=message):
            _as_decorated(name, inputs, outputs)


def test_a_spec_with_a_bad_claim_id_is_refused():
    with pytest.raises(ValueError, match="bad claim id 'Eq 4.4'"):
        declare(KernelSpec("k", (("x", Vec3),), (("y", Vec3),), lambda x: x, claims=("Eq 4.4",)))


def test_robot_kernels_carry_the_robots_types():
    robot = poe.from_dict(ARM)
    ks, ids = robot_kernels.kernels(robot, ["tool"])
    by = {k.name: k for k in ks}
    q = by["fk"].inputs[0].shape
    # no limits in a PoE description: one turn for the revolute joints, 1 m for the prismatic j3
    assert q.kind == "joints" and q.rows == 3 and q.lower == (-np.pi, -np.pi, -1.0) and q.upper == (np.pi, np.pi, 1.0)
    assert by["fk"].outputs[0].shape == Poses(1) and Poses(1).numpy_shape == (1, 4, 4)
    assert [a.shape for a in by["tool_jacobians"].outputs] == [SE3, Mat(6, 3), Mat(6, 3)]
    assert [a.shape for a in by["tool_twists"].inputs] == [q, Vec(3)]
    assert [a.shape for a in by["tool_twists"].outputs] == [Twist, Twist]
    assert [a.shape for a in by["tool_torques"].inputs] == [q, Wrench]
    for k in ks:  # every kernel of a robot is data: its function carries no annotations
        assert k.func.__annotations__ == {}, k.name
        assert all(a.shape is q for a in k.inputs if a.name == "q")


def test_a_joint_vector_needs_a_finite_range_per_coordinate():
    for lower, upper in (((0.0,), (1.0, 2.0)), ((0.0, 3.0), (1.0, 2.0)), ((0.0, -np.inf), (1.0, 2.0))):
        with pytest.raises(ValueError, match="a finite range lower <= upper"):
            JointVector(2, lower, upper)


@pytest.mark.parametrize("set_name", samples.SAMPLE_SETS)
def test_the_sampler_draws_q_within_each_range_in_every_set(set_name):
    s = JointVector(4, (-0.5, 0.0, -3.0, 2.0), (0.5, 1.0, 3.5, 2.0))
    rng = np.random.default_rng(1)
    for _ in range(50):
        q = samples.joint_vector(s, rng, set_name)
        assert q.shape == (4,) and np.all(np.array(s.lower) <= q) and np.all(q <= np.array(s.upper)), q
    if set_name == "identity":
        np.testing.assert_array_equal(q, [0.0, 0.0, 0.0, 2.0])  # 0 clipped into [2, 2]
    if set_name == "theta_pi":  # ±π where the range allows it
        assert abs(q[2]) == np.pi or q[2] == 3.5 or q[2] == -3.0
    Q = samples.joint_vectors(s, 1000, rng)
    assert Q.shape == (1000, 4) and np.all(Q >= s.lower) and np.all(Q <= s.upper)
    assert np.ptp(Q[:, 2]) > 6.0  # uniform: it fills the range


def test_a_stack_of_poses_is_drawn_as_rigid_transforms():
    k = declare(KernelSpec("first", (("Hs", Poses(3)),), (("H", SE3),), lambda Hs: Hs[:4, :]))
    (Hs,) = samples.samples(k, "random", 1)[0]
    assert Hs.shape == (3, 4, 4)
    for H in Hs:
        np.testing.assert_allclose(H[:3, :3] @ H[:3, :3].T, np.eye(3), atol=1e-12)
        np.testing.assert_array_equal(H[3], [0, 0, 0, 1])
    assert sp.Matrix(k.symbolic().outputs[0][1]).shape == (4, 4)
