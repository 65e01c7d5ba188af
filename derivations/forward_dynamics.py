r"""Forward dynamics q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − τ_g(q)): the mass matrix of :mod:`.crba`, the bias
torque of :mod:`.rnea` at q̈ = 0, and M's factorisation M = Lᵀ D L solved in fixed-size code.

Why this and not the articulated-body algorithm: on the robots measured (BENCHMARKS.md, dynamics)
the composite-rigid-body mass matrix, the Newton–Euler bias and the factorisation together take
fewer operations than the articulated-body recursion unrolled over the same constants; the
articulated inertias are 6×6 products per link that constant folding cannot thin, while M has
n(n+1)/2 entries and its factorisation n³/6 multiplications.

The factorisation runs from the last coordinate to the first (Featherstone's LTDL): for a tree
whose coordinates are numbered parents first, entries that are zero because two joints lie on
different branches stay zero (no fill-in), and the code skips them. No square roots: D holds the
pivots, which are positive for a positive-definite M (every link with mass or inertia on every
joint); a joint that moves no inertia makes its pivot 0 and q̈ non-finite, in every backend.
"""
from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from . import crba, rnea
from .multibody import RigidBodyTree, Step, inline

Matrix = sp.Matrix


def ltdl(M: Matrix, step: Step = inline) -> tuple[Matrix, list]:
    """(L, 1/D) with M = Lᵀ diag(D) L, L unit lower-triangular (its strictly lower part returned,
    the diagonal implied), for a symmetric M (its lower triangle is read); entries below the
    diagonal that are zero in M and stay zero are never touched. The pivots' reciprocals are
    returned: each is one division, every other use a multiplication."""
    n = M.rows
    A = Matrix(M)
    inv: list = [None] * n
    for k in reversed(range(n)):
        inv[k] = step(f"Dinv{k}", Matrix([[1 / A[k, k]]]))[0, 0]
        row = [(i, A[k, i]) for i in range(k) if A[k, i] != 0]
        for i, a_ki in row:
            for j, a_kj in row:
                if j > i:
                    break
                A[i, j] = A[i, j] - a_ki * inv[k] * a_kj
            A[i, :i + 1] = step(f"M{k}_{i}", A[i, :i + 1])
        for i, a_ki in row:
            A[k, i] = a_ki * inv[k]
        A[k, :k] = step(f"L{k}", A[k, :k])
    L = sp.zeros(n, n)
    for i in range(n):
        for j in range(i):
            L[i, j] = A[i, j]
    return L, inv


def solve(M: Matrix, b: Matrix, step: Step = inline) -> Matrix:
    """x with M x = b for a symmetric positive-definite M, by :func:`ltdl`: Lᵀ z = b (last row
    first), z ← D⁻¹ z, L x = z (first row first)."""
    n = M.rows
    L, inv = ltdl(M, step)
    z = list(Matrix(b))
    for k in reversed(range(n)):
        for i in range(k):
            if L[k, i] != 0:
                z[i] = z[i] - L[k, i] * z[k]
        z[:k] = list(step(f"z{k}", Matrix(z[:k]))) if k else z[:k]
    x = [z[i] * inv[i] for i in range(n)]
    for i in range(n):
        for j in range(i):
            if L[i, j] != 0:
                x[i] = x[i] - L[i, j] * x[j]
        x[i] = step(f"x{i}", Matrix([[x[i]]]))[0, 0]
    return Matrix(x)


def system(tree: RigidBodyTree, joints: Sequence, q_dot: Matrix, tau: Matrix, g: Matrix | None,
           step: Step = inline) -> tuple[Matrix, Matrix]:
    """(M, τ − bias): the linear system M q̈ = τ − C q̇ − τ_g, bias = RNEA(q, q̇, 0, g)."""
    M = crba.mass_matrix(tree, joints, step=step)
    bias = rnea.inverse_dynamics(tree, joints, q_dot, None, g, step=step)
    return M, Matrix(tau) - bias


def forward_dynamics(tree: RigidBodyTree, joints: Sequence, q_dot: Matrix, tau: Matrix, g: Matrix | None,
                     step: Step = inline) -> Matrix:
    """q̈ = M⁻¹ (τ − bias) (module docstring): :func:`solve` of :func:`system`."""
    M, rhs = system(tree, joints, q_dot, tau, g, step)
    return solve(M, rhs, step=step)


__all__ = ["ltdl", "solve", "system", "forward_dynamics"]
