"""Names and annotations that the registry refuses."""
from __future__ import annotations

import pytest

from screwgen.codegen import SE3, Scalar, Vec3, kernel


@pytest.mark.parametrize("bad", ["x; system(\"rm -rf /\")", "int", "double", "return", "class", "2x", "a b",
                                 "sg_private", "_hidden", "x-y", "π", "while", "restrict", "numpy"])
def test_kernel_rejects_bad_kernel_names(bad):
    with pytest.raises(ValueError, match="identifier|reserved"):
        @kernel(bad, outputs=("y",))
        def f(p: Vec3) -> Vec3:
            return p


@pytest.mark.parametrize("bad", ["y; exit(1)", "float", "const", "y z", "def"])
def test_kernel_rejects_bad_output_names(bad):
    with pytest.raises(ValueError, match="identifier|reserved"):
        @kernel(outputs=(bad,))
        def good_name(p: Vec3) -> Vec3:
            return p


def test_kernel_rejects_bad_argument_names():
    ns: dict = {}
    exec("def f(H: SE3, static: Vec3) -> Vec3:\n    return static\n", {"SE3": SE3, "Vec3": Vec3}, ns)
    with pytest.raises(ValueError, match="reserved"):
        kernel("ok_name")(ns["f"])


def test_kernel_rejects_bad_annotations():
    with pytest.raises(ValueError, match="shape annotation"):
        @kernel(outputs=("y",))
        def no_annotation(p) -> Vec3:
            return p

    with pytest.raises(ValueError, match="shape annotation"):
        @kernel(outputs=("y",))
        def wrong_annotation(p: int) -> Vec3:
            return p

    with pytest.raises(ValueError, match="return annotation"):
        @kernel(outputs=("y",))
        def no_return(p: Vec3):
            return p

    with pytest.raises(ValueError, match="return annotation"):
        @kernel(outputs=("y",))
        def bad_return(p: Vec3) -> list:
            return p

    with pytest.raises(ValueError, match="output shape"):
        @kernel(outputs=("y", "z"))
        def count_mismatch(p: Vec3) -> Vec3:
            return p

    with pytest.raises(ValueError, match="distinct"):
        @kernel(outputs=("p",))
        def same_names(p: Vec3) -> Vec3:
            return p


def test_declared_shapes_are_checked_against_the_derivation():
    @kernel(outputs=("y",))
    def wrong_shape(p: Vec3) -> Scalar:
        return p

    with pytest.raises(ValueError, match="wrong_shape.*output y"):
        wrong_shape.symbolic()

    @kernel(outputs=("H",))
    def not_rigid(p: Vec3) -> SE3:
        import sympy as sp
        return sp.Matrix(4, 4, lambda i, j: p[0])

    with pytest.raises(ValueError, match="fixes it"):
        not_rigid.symbolic()


def test_argument_names_cannot_alias_each_others_entries():
    """BUG (registry._symbol_matrix): entry i of a vector p is the symbol ``p_i``, so a second
    argument named ``p_0`` is *the same SymPy symbol* and the derivation silently conflates them
    (here p[0] - p_0 became 0). The declaration must either be refused or keep them apart."""
    try:
        @kernel(outputs=("y",))
        def difference(p: Vec3, p_0: Scalar) -> Scalar:
            return p[0] - p_0
    except ValueError:
        return  # refusing the declaration is a fix
    (_, y), = difference.symbolic().outputs
    assert y[0, 0] != 0, "p[0] and the argument p_0 are the same symbol"
