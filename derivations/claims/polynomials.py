r"""Exact polynomial matrices for proofs: the polynomial-ring engine beside :mod:`.checker`.

An identity between rational functions of independent symbols is turned into one between exact
polynomials by multiplying both sides by the same power of a common denominator (≠ 0). The
polynomials live in a SymPy polynomial ring over QQ (sparse dicts of monomials to nonzero
rationals: a canonical form), so products are exact sparse arithmetic, with no fraction to cancel
and no SymPy expression to expand, and equality of canonical forms decides the identity
(:func:`.checker.require_equal_polynomials`).

:class:`Polynomials` is one such ring and its common scale: ``matrix`` converts a polynomial SymPy
matrix, ``at`` substitutes coefficient values (rational functions whose denominators the scale
clears) into a matrix of degree ≤ 1 in the coefficients, ``scaled`` multiplies by a power of the
scale, ``hat`` forms ũ of a 3-vector.
"""
from __future__ import annotations

import sympy as sp
from sympy.polys.matrices import DomainMatrix

from . import checker as ck


class Polynomials:
    """The polynomial ring QQ[gens] with a common ``scale`` (a polynomial in the same symbols)."""

    def __init__(self, gens, scale=sp.Integer(1)):
        self.ring = sp.QQ[tuple(gens)]
        self.scale = sp.sympify(scale)

    def matrix(self, M: sp.Matrix, ring=None) -> DomainMatrix:
        """A polynomial SymPy matrix in ``ring`` (exact sparse polynomials; default this ring)."""
        return DomainMatrix.from_list_sympy(*M.shape, M.tolist()).convert_to(ring or self.ring)

    def at(self, M: sp.Matrix, values: dict, scale=None) -> DomainMatrix:
        """``scale`` · M at ``values``, M a polynomial of degree ≤ 1 in the coefficient symbols of
        ``values``: scale · M = Σ_m M_m · (scale · m(values)) over its monomials m (1 and the
        symbols). With scale = the ring's common scale every scale · m(values) is a polynomial, so
        all the arithmetic is exact polynomial arithmetic; an identity between such matrices, both
        sides multiplied by the same power of the scale ≠ 0, is the identity itself."""
        scale = self.scale if scale is None else scale
        syms = list(values)
        polys = [sp.Poly(e, *syms) for e in M]
        monos = sorted(set().union(*(p.monoms() for p in polys)))
        if any(sum(m) > 1 for m in monos):
            raise ValueError("Polynomials.at: not of degree ≤ 1 in the coefficients")
        coeffs = sp.Matrix(len(polys), len(monos), lambda i, j: polys[i].coeff_monomial(monos[j]))
        vals = ck.canon(sp.Matrix([scale * sp.Mul(*(values[x]**k for x, k in zip(syms, m))) for m in monos]))
        flat = (self.matrix(coeffs) * self.matrix(vals)).to_list()
        r, c = M.shape
        return DomainMatrix([[flat[i * c + j][0] for j in range(c)] for i in range(r)], (r, c), self.ring)

    def scaled(self, M: DomainMatrix, k: int = 1) -> DomainMatrix:
        """scale^k · M: both sides of an identity scaled alike."""
        return M * self.ring.from_sympy(sp.expand(self.scale**k))

    def hat(self, u: DomainMatrix) -> DomainMatrix:
        """ũ of a 3-vector of this ring."""
        z, (a, b, c) = self.ring.zero, (u[i, 0].element for i in range(3))
        return DomainMatrix([[z, -c, b], [c, z, -a], [-b, a, z]], (3, 3), self.ring)


__all__ = ["Polynomials"]
