"""The torques reported at the worst vertex are canonical (issue 26): the vertex LP has many optimal
solutions (a joint that does not bind may take any torque within ρ), so of them graspopt reports the one
least in Σ_k |τ_k| (Σ_k |τ_k| / τ_max,k under the ratio objective). Checked against HiGHS solving that second
LP independently from the vertex LP's own matrices, and against the definition: max |τ_k| is still ρ."""

from pathlib import Path

import numpy as np
import pytest

import graspopt as go
from highs_reference import solve_lp


def _vertex_lp(scenario, ev):
    """The vertex LP of the grasp's worst vertex, its right-hand side loaded, as graspopt builds it."""
    pose, a, w = (int(x) for x in ev.worst)
    states = [f.poses[pose].state for f in ev.fingers]
    lp = go._core.VertexLp()
    lp.prepare(go.assemble_grasp(scenario.space, states, scenario.object, scenario.poses[pose]), scenario.cones)
    vertex = scenario.sets.wrenches[pose][w]
    r = lp.solve(scenario.sets.accelerations[pose][a], vertex.wrench, vertex.gravity)
    return lp.problem, r


def _least_torque_sum(p, rho):
    """min Σ|τ_k| over the LP's optimal solutions, by HiGHS: variables x and s ≥ |τ_k|, with
    τ_k = A_ub[k, :φ] x − b_ub[k] (row k of A_ub is τ_k − φ ≤ 0) and φ ≤ ρ."""
    A_ub, b_ub = np.asarray(p["A_ub"]), np.asarray(p["b_ub"])
    n, J = A_ub.shape[1], A_ub.shape[0] // 2
    tau_rows = np.hstack([A_ub[:J, :n - 1], np.zeros((J, 1))])
    c = np.concatenate([np.zeros(n), np.ones(J)])
    A_eq = np.hstack([np.asarray(p["A_eq"]), np.zeros((p["A_eq"].shape[0], J))])
    rows = [np.hstack([A_ub, np.zeros((2 * J, J))]),
            np.hstack([tau_rows, -np.eye(J)]), np.hstack([-tau_rows, -np.eye(J)])]
    rhs = np.concatenate([b_ub, b_ub[:J], -b_ub[:J]])
    lower = np.concatenate([np.asarray(p["lower"]), np.zeros(J)])
    upper = np.concatenate([np.asarray(p["upper"]), np.full(J, np.inf)])
    upper[n - 1] = rho * (1 + 1e-9)
    status, value, _ = solve_lp(c, A_eq, np.asarray(p["b_eq"]), np.vstack(rows), rhs, lower, upper)
    assert status == "optimal"
    return value


REPO = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("case", ["case1", "mug"])
def test_the_worst_vertex_torques_are_the_least_in_sum(request, case):
    """Case I's simplex lands on the least sum already; the mug's did not (0.8294 against the least 0.8240)."""
    scenario = request.getfixturevalue(case) if case == "case1" else go.load(REPO / "examples/mug.toml")
    r = go.solve(scenario, threads=1)
    ev = r.optimum
    tau = np.concatenate([np.asarray(t) for t in ev.torques]) if isinstance(ev.torques, list) else np.asarray(ev.torques)
    assert np.max(np.abs(tau)) == pytest.approx(r.rho, rel=1e-9)  # still the optimum's φ
    problem, first = _vertex_lp(scenario, ev)
    assert first.phi == pytest.approx(r.rho, rel=1e-12)
    least = _least_torque_sum(problem, r.rho)
    assert np.abs(tau).sum() == pytest.approx(least, rel=1e-7, abs=1e-9)
    # the simplex's own optimal vertex, before the second LP, may sum to more: never less
    assert np.abs(np.asarray(first.tau)).sum() >= least - 1e-9
    if case == "mug":
        assert np.abs(np.asarray(first.tau)).sum() > least + 1e-3  # where the second LP changed the answer
