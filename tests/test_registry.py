"""The kernel declaration: derivation functions registered as they are, types with meaning, rates
bound to their argument, one chapter list, and ``kernel`` applied at run time (as the robot
readers do) or by a user's module."""
from __future__ import annotations

import importlib
import inspect

import numpy as np
import pytest
import sympy as sp

from harness import KERNELS, assert_close, call_sympy
from screwgen.codegen import chapter
from screwgen.codegen.model.registry import kernel, kernels_of
from screwgen.codegen.model.types import (SE3, SO3, Mat, Mat3, Rate, SE3Rate, SO3Rate, Vec, Vec3, se3)
from screwgen.codegen.output import generate
from screwgen.codegen.report import claims_report
from screwgen.codegen.support.samples import samples
from screwgen.derivations import se3 as se3_math


# --------------------------------------------------------------------------------------------
# one declaration per kernel
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("k", KERNELS, ids=[k.name for k in KERNELS])
def test_chapter_kernel_is_its_derivation(k):
    """The kernel's function is the derivation itself (no wrapper in codegen restating it), its
    summary the first line of the derivation's docstring, and it belongs to its chapter module."""
    assert k.func.__module__.startswith("screwgen.derivations."), k.func.__module__
    assert k.summary and k.summary == inspect.getdoc(k.func).splitlines()[0]
    assert k.module in chapter.CHAPTER_MODULES and k.__name__ == k.name
    assert getattr(importlib.import_module(k.module), k.name) is k


@pytest.mark.parametrize("k", KERNELS, ids=[k.name for k in KERNELS])
def test_every_chapter_input_has_a_meaning(k):
    """No chapter kernel takes a bare matrix, nor a 6-vector that is not a twist or a wrench: each
    input says what a valid value is (a 3-vector is a point unless it is an angular vector)."""
    generic = [a.name for a in k.inputs if a.shape.kind == "matrix"
               or (a.shape.vector and a.shape.rows == 6 and a.shape.kind not in ("twist", "wrench"))]
    assert not generic, f"{k.name}: inputs without a meaning: {generic}"


def test_rotations_are_typed_so3_and_rates_bound():
    by = {k.name: k for k in KERNELS}
    for name in ("angular_velocity_spatial", "angular_velocity_body"):
        R, R_dot = by[name].inputs
        assert R.shape is SO3 and R_dot.shape.kind == "rate" and R_dot.shape.rate_of == "R"
        assert (R_dot.shape.rows, R_dot.shape.cols, R_dot.shape.fixed) == (3, 3, ())
    for name in ("twist_spatial", "twist_body"):
        H, H_dot = by[name].inputs
        assert H.shape is SE3 and H_dot.shape.rate_of == "H"
        assert H_dot.shape.fixed == SE3Rate.fixed == ((3, 0, 0), (3, 1, 0), (3, 2, 0), (3, 3, 0))
    for name in ("so3_log", "se3_from_rp", "rotation_from_axes"):
        assert by[name].inputs[0].shape is SO3
    assert by["so3_exp"].outputs[0].shape is SO3


def test_one_chapter_list():
    assert generate.CHAPTER_MODULES is chapter.CHAPTER_MODULES
    assert claims_report.chapter_kernels is generate.chapter_kernels is chapter.chapter_kernels
    assert generate.CHAPTER_TARGET.source == chapter.CHAPTER_SOURCE == " and ".join(chapter.CHAPTER_MODULES)
    assert [k.name for k in generate.chapter_kernels()] == [k.name for k in KERNELS]
    names = {k.name for k in KERNELS}
    assert {k for ks in claims_report.kernels_by_claim().values() for k in ks} == names


# --------------------------------------------------------------------------------------------
# rates
# --------------------------------------------------------------------------------------------

def _declare(annotations: dict, name: str = "k", outputs=("out",), doc: str = "A kernel."):
    """A function whose signature exists only at run time, as the robot readers build them."""
    params = [p for p in annotations if p != "return"]
    ns: dict = {}
    exec(f"def f({', '.join(params)}):\n    return ({params[0]})\n", ns)
    f = ns["f"]
    f.__annotations__ = dict(annotations)
    f.__doc__ = doc
    return kernel(name, outputs=outputs)(f)


def test_rate_binds_to_the_group_of_its_argument():
    k = _declare({"R": SO3, "R_dot": Rate("R"), "return": Mat3})
    assert k.inputs[1].shape == SO3Rate.of("R")
    k = _declare({"H": SE3, "H_dot": Rate("H"), "return": SE3})
    assert k.inputs[1].shape == SE3Rate.of("H")
    k = _declare({"H": SE3, "H_dot": SE3Rate.of("H"), "return": SE3})  # the group written out
    assert k.inputs[1].shape == SE3Rate.of("H")


@pytest.mark.parametrize("annotations, message", [
    ({"R_dot": Rate("R"), "R": SO3, "return": Mat3}, "not an argument declared before it"),
    ({"R": SO3, "R_dot": Rate("S"), "return": Mat3}, "not an argument declared before it"),
    ({"p": Vec3, "p_dot": Rate("p"), "return": Vec3}, "only an SO3 or SE3 argument has a rate"),
    ({"R": SO3, "R_dot": SE3Rate.of("R"), "return": Mat3}, "but the rate of the SO3 'R' is SO3Rate"),
    ({"R": SO3, "return": Rate("R")}, "a rate of an argument is an input type"),
])
def test_rate_errors_name_the_argument(annotations, message):
    with pytest.raises(ValueError, match=message):
        _declare(annotations)


def test_only_a_rate_is_the_rate_of_an_argument():
    with pytest.raises(ValueError, match="not a rate type"):
        SO3.of("R")


# --------------------------------------------------------------------------------------------
# kernel() at run time, on derivation functions, in a user's module
# --------------------------------------------------------------------------------------------

def test_runtime_annotations_as_the_robot_readers_build_them():
    """``__annotations__`` and ``__doc__`` set on a function built at run time, then ``kernel``:
    shapes, summary and outputs come from them, and the kernel lowers and renders."""
    q = sp.symbols("q_0:7", real=True)  # the registry names entry i of q q_i

    def chain(q):
        H = sp.eye(4)
        H[0, 3] = sum(q[i, 0] for i in range(7))
        return H, sp.Matrix(6, 7, lambda i, j: q[j, 0] * (i + 1)), sp.zeros(6, 7)

    chain.__annotations__ = {"q": Vec(7), "return": tuple[SE3, Mat(6, 7), Mat(6, 7)]}
    chain.__doc__ = "Pose and Jacobians of a toy chain.\n\nColumns give ḢH⁻¹ and H⁻¹Ḣ, (ω, v)."
    k = kernel("toy_jacobians", outputs=("H", "J_s", "J_b"), equation="PoE", claims=("eq:4.5",))(chain)
    assert [(a.name, a.shape.rows, a.shape.cols) for a in k.inputs] == [("q", 7, 1)]
    assert [(a.name, a.shape.rows, a.shape.cols) for a in k.outputs] == [("H", 4, 4), ("J_s", 6, 7),
                                                                         ("J_b", 6, 7)]
    assert k.summary == "Pose and Jacobians of a toy chain." and k.equation == "PoE"
    assert k.module == __name__
    sym = k.symbolic()
    assert sym.outputs[0][1][0, 3] == sum(q)
    assert sym.outputs[1][1][5, 6] == 6 * q[6]
    files = generate.render([k], generate.Target("toy", "toy", "a test"))
    header = files["c/toy.h"].decode()
    assert "void toy_toy_jacobians(const double q[7], double H[16], double J_s[42], double J_b[42]);" in header
    assert "Pose and Jacobians of a toy chain." in header


def test_a_derivation_registered_in_a_user_module_is_that_modules_kernel(tmp_path):
    """A kernel belongs to the module that registers it, not to the module of its function."""
    path = tmp_path / "mine.py"
    path.write_text("from screwgen.codegen import kernel\n"
                    "from screwgen.derivations import se3\n"
                    "from screwgen.codegen.chapter.kernels import se3_act  # imported: not its own\n"
                    "my_inverse = kernel('my_inverse', outputs=('H_inv',))(se3.inverse)\n")
    mod = generate.load_user_module(path)
    assert [k.name for k in kernels_of(mod)] == ["my_inverse"]
    assert kernels_of(mod)[0].func is se3_math.inverse


def test_parameters_with_defaults_are_not_inputs():
    def scaled(H: SE3, p: Vec3, s=sp.Rational(1, 2)) -> Vec3:
        """s (R p + o)."""
        return s * se3_math.act(H, p)

    k = kernel("scaled", outputs=("q",), module="elsewhere")(scaled)
    assert [a.name for a in k.inputs] == ["H", "p"] and k.module == "elsewhere"
    H, p = samples(k, "random", 1)[0]
    assert_close(call_sympy(k, H, p), 0.5 * (H[:3, :3] @ p + H[:3, 3]), what="default parameter")


def test_shape_types_stay_what_the_backends_see():
    assert (SO3.rows, SO3.cols, SO3.fixed, SO3.numpy_shape) == (3, 3, (), (3, 3))
    assert se3.fixed == ((3, 0, 0), (3, 1, 0), (3, 2, 0), (3, 3, 0))
    assert np.array_equal(np.zeros(SE3.numpy_shape), np.zeros((4, 4)))
