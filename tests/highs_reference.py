"""HiGHS (PyPI ``highspy``, test-only) as the independent LP solver the tests
check graspopt's numbers against."""

from __future__ import annotations

import math

import highspy
import numpy as np

INF = math.inf


def highs_model(c, A, row_lower, row_upper, col_lower, col_upper, tolerance=None) -> highspy.Highs:
    """A quiet, seeded HiGHS instance holding min cᵀx, row_lower ≤ A x ≤ row_upper,
    col_lower ≤ x ≤ col_upper (A dense, passed column-wise); `tolerance`: its primal and
    dual feasibility tolerances (default HiGHS's, 1e-7)."""
    A = np.asarray(A, dtype=float).reshape(-1, len(c))
    n = A.shape[1]
    lp = highspy.HighsLp()
    lp.num_col_ = n
    lp.num_row_ = A.shape[0]
    lp.col_cost_ = np.asarray(c, dtype=float)
    lp.col_lower_ = np.asarray(col_lower, dtype=float)
    lp.col_upper_ = np.asarray(col_upper, dtype=float)
    lp.row_lower_ = np.asarray(row_lower, dtype=float)
    lp.row_upper_ = np.asarray(row_upper, dtype=float)
    start, index, value = [0], [], []
    for j in range(n):
        nz = np.nonzero(A[:, j])[0]
        index.extend(nz.tolist())
        value.extend(A[nz, j].tolist())
        start.append(len(index))
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = np.array(start, dtype=np.int32)
    lp.a_matrix_.index_ = np.array(index, dtype=np.int32)
    lp.a_matrix_.value_ = np.array(value, dtype=float)
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("random_seed", 0)
    if tolerance is not None:
        h.setOptionValue("primal_feasibility_tolerance", tolerance)
        h.setOptionValue("dual_feasibility_tolerance", tolerance)
    h.passModel(lp)
    return h


def solve_lp(c, A_eq, b_eq, A_ub, b_ub, lower, upper, tolerance=None):
    """min cᵀx s.t. A_eq x = b_eq, A_ub x ≤ b_ub, lower ≤ x ≤ upper, by HiGHS.

    Returns (status, objective, x) with status "optimal", "infeasible" or
    "unbounded" (objective and x None unless optimal)."""
    n = len(c)
    A_eq = np.asarray(A_eq, dtype=float).reshape(-1, n)
    A_ub = np.asarray(A_ub, dtype=float).reshape(-1, n)
    b_eq = np.asarray(b_eq, dtype=float).reshape(-1)
    b_ub = np.asarray(b_ub, dtype=float).reshape(-1)
    h = highs_model(c, np.vstack([A_eq, A_ub]), np.concatenate([b_eq, np.full(len(b_ub), -INF)]),
                    np.concatenate([b_eq, b_ub]), lower, upper, tolerance)
    h.run()
    status = h.getModelStatus()
    S = highspy.HighsModelStatus
    if status == S.kOptimal:
        return "optimal", h.getInfo().objective_function_value, np.array(h.getSolution().col_value)
    if status == S.kInfeasible:
        return "infeasible", None, None
    if status == S.kUnbounded:
        return "unbounded", None, None
    if status == S.kUnboundedOrInfeasible:
        # Decide with a zero objective: feasible means unbounded.
        zero, _, _ = solve_lp(np.zeros(n), A_eq, b_eq, A_ub, b_ub, lower, upper, tolerance)
        return ("unbounded" if zero == "optimal" else "infeasible"), None, None
    raise AssertionError(f"HiGHS status {h.modelStatusToString(status)}")
