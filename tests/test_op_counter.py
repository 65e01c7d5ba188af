"""bench/op_counter.py counts operations in emitted C/C++ by screwgen's rule: hand-written snippets
whose counts are known, and screwgen's own generated C, whose count the generator states."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

from bench.op_counter import emitted_ops, expression_ops, function_body  # noqa: E402
from bench.peers import reported_sg  # noqa: E402


@pytest.mark.parametrize("expr, n", [
    ("a", 0),
    ("a*b + c", 2),
    ("a*b + c*d - e", 4),
    ("-a*b + c*d", 3),           # c*d - a*b: the leading negation is a subtraction
    ("-a - b", 2),                # every term negative: the negation is paid
    ("-(a + b)", 2),
    ("-x", 1),
    ("a/b/c", 2),
    ("2*3*x", 1),                 # 2*3 is a compile-time constant
    ("x*2*3", 2),                 # (x*2)*3: not reassociated
    ("-0.5*x", 1),                # a negative literal, not a negation
    ("-0.5*x - 2*y", 3),
    ("a*(-2.0)", 1),
    ("-(0.5*x)", 2),
    ("0.5f*x + 1.0e-3*y", 3),
    ("sqrt(x*x + y*y)", 4),
    ("std::sin(a)*std::cos(a)", 3),
    ("atan2(y, x)", 1),
    ("static_cast<Scalar>(2)*a", 1),
    ("H[3]*p[1] + H(0, 2)", 2),   # indexing is not arithmetic
    ("foo(a + b)", 1),            # a call of a non-math function is free, its arguments are not
])
def test_expression_counts(expr, n):
    assert expression_ops(expr) == n


@pytest.mark.parametrize("expr", ["a +", "a b", "(a + b", "c ? a : b"])
def test_malformed_or_unsupported_expressions_are_refused(expr):
    with pytest.raises(ValueError):
        expression_ops(expr)


C_SNIPPET = """
static int helper(int i) { return i + 1; }
void k(const double *x, double *out) {
  const double t0 = x[0]*x[1];
  const double t1 = t0 + x[2];  // a*b in a comment is not counted
  /* nor c + d here */
  out[0] = t1*t1;
  out[1] = -t0;
}
"""

CXX_SNIPPET = """
template <typename Scalar>
void SfK(const Eigen::Matrix<Scalar, 3, 1>& p, Eigen::Map<Eigen::Matrix<Scalar, 3, 1>> out) {
  // Total ops: 4
  const Scalar _tmp0 = p(0, 0)*p(1, 0);
  const Scalar _tmp1 = std::sqrt(_tmp0 + p(2, 0));
  if (out.data() != nullptr) {
    out(0, 0) = _tmp1;
    out(1, 0) = -_tmp0;
  }
}
"""


def test_function_counts_assignments_only():
    assert emitted_ops(C_SNIPPET, "k") == 4
    assert emitted_ops(C_SNIPPET, "helper") == 0  # a return is not an assignment


def test_cxx_function_with_maps_and_guards():
    assert emitted_ops(CXX_SNIPPET, "SfK") == 4


def test_function_body_is_between_the_definitions_braces():
    assert function_body(C_SNIPPET, "helper").strip() == "return i + 1;"
    with pytest.raises(ValueError, match="no definition of missing"):
        function_body(C_SNIPPET, "missing")


@pytest.mark.parametrize("name", ["se3_compose", "se3_inverse", "se3_act", "se3_adjoint", "so3_hat",
                                  "twist_transform", "se3_compose_jacobians"])
def test_screwgens_generated_c_counts_as_the_generator_says(name):
    from screwgen.codegen.lowering import lower
    from screwgen.codegen.output.generate import chapter_kernels
    k = next(k for k in chapter_kernels() if k.name == name)
    src = (ROOT / "generated" / "c" / "screwgen.c").read_text()
    assert emitted_ops(src, f"sg_{name}") == lower(k).op_count
    assert emitted_ops(src, f"sg_{name}_f") == lower(k).op_count
    doc = (ROOT / "generated" / "c" / "screwgen.h").read_text() + src
    assert reported_sg(doc, name) == lower(k).op_count  # what the peers' table shows beside it
