"""Storage order (SymForce's test_matrix_order): distinct numbers in, every entry where it belongs.

Row-major everywhere: H[4*i + j] is row i, column j of H in C; H[..., i, j] in NumPy; H[i, j] of
the CasADi matrix. Distinct entries 1, 2, 3, ... make any transposition or offset visible.
"""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from harness import BY_NAME, as_tuple, call_numpy, casadi_function

R_DISTINCT = np.arange(1.0, 10.0).reshape(3, 3)  # R[i][j] = 3*i + j + 1 (not a rotation: storage only)
P_DISTINCT = np.array([10.0, 11.0, 12.0])


def _c_flat(c_library, name, *inputs):
    """Call sg_<name> with flat row-major buffers; return the flat output buffers."""
    k = BY_NAME[name]
    ins = [np.ascontiguousarray(x, dtype=np.float64).reshape(-1) for x in inputs]
    outs = [np.full(a.shape.size, np.nan) for a in k.outputs]
    c_library.call_raw(k, ins + outs)
    return outs


def _casadi(name, *inputs):
    k = BY_NAME[name]
    res = casadi_function(k)(*[ca.DM(np.asarray(x, dtype=float).reshape(a.shape.rows, a.shape.cols))
                               for a, x in zip(k.inputs, inputs)])
    return [np.array(r) for r in (res if isinstance(res, (tuple, list)) else (res,))]


def test_se3_from_rp_puts_R_ij_at_H_4i_plus_j(c_library, numpy_path):
    (H_c,) = _c_flat(c_library, "se3_from_rp", R_DISTINCT, P_DISTINCT)
    H_np = call_numpy(BY_NAME["se3_from_rp"], R_DISTINCT, P_DISTINCT)
    (H_ca,) = _casadi("se3_from_rp", R_DISTINCT, P_DISTINCT)
    for i in range(3):
        for j in range(3):
            assert H_c[4 * i + j] == R_DISTINCT[i, j] == 3 * i + j + 1
            assert H_np[i, j] == H_np.reshape(-1)[4 * i + j] == R_DISTINCT[i, j]
            assert H_ca[i, j] == R_DISTINCT[i, j]
        assert H_c[4 * i + 3] == H_np[i, 3] == H_ca[i, 3] == P_DISTINCT[i]
    assert list(H_c[12:]) == list(H_np[3]) == list(H_ca[3]) == [0.0, 0.0, 0.0, 1.0]


def test_so3_hat_layout(c_library, numpy_path):
    w = np.array([1.0, 2.0, 3.0])
    expected = np.array([[0.0, -3.0, 2.0], [3.0, 0.0, -1.0], [-2.0, 1.0, 0.0]])
    (W_c,) = _c_flat(c_library, "so3_hat", w)
    assert list(W_c) == list(expected.reshape(-1))
    assert (call_numpy(BY_NAME["so3_hat"], w) == expected).all()
    assert (_casadi("so3_hat", w)[0] == expected).all()


def test_inputs_are_read_row_major(c_library, numpy_path):
    """so3_vee reads W[2][1] from W[7]: ((W21 - W12)/2, (W02 - W20)/2, (W10 - W01)/2) = (1, -2, 1)."""
    expected = [(8 - 6) / 2, (3 - 7) / 2, (4 - 2) / 2]
    (w_c,) = _c_flat(c_library, "so3_vee", R_DISTINCT)
    assert list(w_c) == expected
    assert list(call_numpy(BY_NAME["so3_vee"], R_DISTINCT)) == expected
    assert list(_casadi("so3_vee", R_DISTINCT)[0].reshape(-1)) == expected


def test_se3_vee_reads_translation_from_column_3(c_library, numpy_path):
    M = np.arange(1.0, 17.0).reshape(4, 4)
    M[3] = 0.0
    expected = [(10 - 7) / 2, (3 - 9) / 2, (5 - 2) / 2, 4.0, 8.0, 12.0]
    (T_c,) = _c_flat(c_library, "se3_vee", M)
    assert list(T_c) == expected
    assert list(call_numpy(BY_NAME["se3_vee"], M)) == expected
    assert list(_casadi("se3_vee", M)[0].reshape(-1)) == expected


def test_se3_act_uses_rows_of_H(c_library, numpy_path):
    H = np.eye(4)
    H[:3, :3] = R_DISTINCT
    H[:3, 3] = P_DISTINCT
    p = np.array([1.0, 10.0, 100.0])
    expected = [1 + 20 + 300 + 10, 4 + 50 + 600 + 11, 7 + 80 + 900 + 12]
    (c,) = _c_flat(c_library, "se3_act", H, p)
    assert list(c) == expected
    assert list(call_numpy(BY_NAME["se3_act"], H, p)) == expected
    assert list(_casadi("se3_act", H, p)[0].reshape(-1)) == expected


def test_se3_adjoint_blocks_at_6i_plus_j(c_library, numpy_path):
    H = np.eye(4)
    H[:3, :3] = R_DISTINCT
    H[:3, 3] = P_DISTINCT
    px = np.array([[0, -12, 11], [12, 0, -10], [-11, 10, 0]], dtype=float)
    expected = np.zeros((6, 6))
    expected[:3, :3] = expected[3:, 3:] = R_DISTINCT
    expected[3:, :3] = px @ R_DISTINCT
    (c,) = _c_flat(c_library, "se3_adjoint", H)
    for i in range(6):
        for j in range(6):
            assert c[6 * i + j] == expected[i, j], (i, j)
    assert (call_numpy(BY_NAME["se3_adjoint"], H) == expected).all()
    assert (_casadi("se3_adjoint", H)[0] == expected).all()


def _bump(a, x):
    """x + 100 on the entries that are not fixed (an SE(3) keeps its last row)."""
    y = x + 100.0
    for i, j, v in a.shape.fixed:
        y[i, j] = v
    return y


@pytest.mark.parametrize("name", ["se3_from_rp", "se3_compose", "so3_hat"])
def test_numpy_batch_axes_lead_and_trailing_axes_are_the_matrix(name, numpy_path):
    """Batch element b of the output depends on batch element b of the inputs only."""
    k = BY_NAME[name]
    base = {"se3_from_rp": (R_DISTINCT, P_DISTINCT),
            "se3_compose": (np.eye(4), np.arange(1.0, 17.0).reshape(4, 4) * np.r_[1, 1, 1, 0][:, None]
                            + np.diag([0, 0, 0, 1.0])),
            "so3_hat": (np.array([1.0, 2.0, 3.0]),)}[name]
    batch = [np.stack([x, _bump(a, x)]) for a, x in zip(k.inputs, base)]
    out = as_tuple(call_numpy(k, *batch))[0]
    first = as_tuple(call_numpy(k, *base))[0]
    second = as_tuple(call_numpy(k, *[b[1] for b in batch]))[0]
    assert (out[0] == first).all() and (out[1] == second).all()
    assert not (out[0] == out[1]).all()
