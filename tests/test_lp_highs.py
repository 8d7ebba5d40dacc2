"""graspopt's dense simplex against HiGHS on random LPs.

Over 10,000 random LPs of the sizes the grasp search meets (10-25 variables,
5-15 equality rows, 8-20 inequality rows, free / non-negative / boxed /
one-sided / fixed variables) and some of about 60 x 60, including degenerate,
redundant (consistent and inconsistent), infeasible, unbounded and badly
scaled ones.  For each: same status as HiGHS, objectives equal to 1e-7
relative, and our x satisfies the constraints.  Warm-started solves (same
matrix, perturbed right-hand side) agree with cold solves and with HiGHS.
"""

import math

import numpy as np
import pytest
from highs_reference import solve_lp

from graspopt import _core  # noqa: E402

INF = math.inf
OBJ_RTOL = 1e-7
FEAS_TOL = 1e-7


# --------------------------------------------------------------------- HiGHS
def highs_solve(c, A_eq, b_eq, A_ub, b_ub, lower, upper):
    """Status string (ours) and objective from HiGHS."""
    status, objective, _ = solve_lp(c, A_eq, b_eq, A_ub, b_ub, lower, upper)
    return status, objective


# ---------------------------------------------------------------- generators
def _bounds(rng, n, free=0.2, boxed=0.25):
    kinds = rng.choice(
        ["free", "nonneg", "boxed", "upper", "lower", "fixed"],
        size=n,
        p=[free, 1.0 - free - boxed - 0.15, boxed, 0.05, 0.05, 0.05],
    )
    lo = np.zeros(n)
    hi = np.full(n, INF)
    for j, k in enumerate(kinds):
        if k == "free":
            lo[j] = -INF
        elif k == "boxed":
            lo[j] = rng.uniform(-2, 0.5)
            hi[j] = lo[j] + rng.uniform(0.1, 3)
        elif k == "upper":
            lo[j], hi[j] = -INF, rng.uniform(-1, 2)
        elif k == "lower":
            lo[j] = rng.uniform(-2, 2)
        elif k == "fixed":
            lo[j] = hi[j] = rng.uniform(-1, 1)
    return lo, hi


def _point(rng, lo, hi, at_bound=0.5):
    """A point within the bounds, often on a bound (degenerate)."""
    x = np.empty(len(lo))
    for j in range(len(lo)):
        l, u = lo[j], hi[j]
        on = rng.random() < at_bound
        if math.isfinite(l) and math.isfinite(u):
            x[j] = (l if rng.random() < 0.5 else u) if on else rng.uniform(l, u)
        elif math.isfinite(l):
            x[j] = l if on else l + rng.exponential()
        elif math.isfinite(u):
            x[j] = u if on else u - rng.exponential()
        else:
            x[j] = rng.normal()
    return x


def _matrix(rng, rows, n, integer=False, density=0.6):
    if integer:
        A = rng.integers(-2, 3, size=(rows, n)).astype(float)
    else:
        A = rng.normal(size=(rows, n))
    A *= rng.random((rows, n)) < density
    return A


def _dual_feasible_cost(rng, A_eq, A_ub, lo, hi, integer=False):
    """c = A_eq^T y - A_ub^T mu + z with mu >= 0 and z of the bound-compatible
    sign: the LP is bounded (if feasible)."""
    n = len(lo)
    y = rng.integers(-2, 3, size=len(A_eq)) if integer else rng.normal(size=len(A_eq))
    mu = rng.integers(0, 3, size=len(A_ub)) if integer else rng.exponential(size=len(A_ub))
    mu = mu * (rng.random(len(A_ub)) < 0.6)
    z = np.zeros(n)
    for j in range(n):
        if rng.random() < 0.4:
            continue  # z_j = 0: dual degenerate
        mag = float(rng.integers(1, 3)) if integer else rng.exponential()
        fl, fu = math.isfinite(lo[j]), math.isfinite(hi[j])
        if fl and fu:
            z[j] = mag * rng.choice([-1.0, 1.0])
        elif fl:
            z[j] = mag
        elif fu:
            z[j] = -mag
    return A_eq.T @ y - A_ub.T @ mu + z


def random_lp(rng, kind, size="small"):
    if size == "small":
        n = int(rng.integers(10, 26))
        me = int(rng.integers(5, min(15, n - 2) + 1))
        mu = int(rng.integers(8, 21))
    else:
        n = int(rng.integers(55, 66))
        me = int(rng.integers(20, 31))
        mu = int(rng.integers(30, 41))
    integer = kind == "degenerate"
    lo, hi = _bounds(rng, n)
    x0 = _point(rng, lo, hi, at_bound=0.8 if integer else 0.4)
    if integer:
        x0 = np.where(np.isfinite(lo) & (rng.random(n) < 0.7), lo, x0)
    A_eq = _matrix(rng, me, n, integer)
    A_ub = _matrix(rng, mu, n, integer)
    ray = None
    if kind == "unbounded" and rng.random() < 0.7:
        # A feasible ray d: A_eq d = 0, A_ub d <= 0, compatible with the bounds.
        ray = np.zeros(n)
        for j in range(n):
            fl, fu = math.isfinite(lo[j]), math.isfinite(hi[j])
            if not fl and not fu:
                ray[j] = rng.normal()
            elif fl != fu and rng.random() < 0.5:
                ray[j] = rng.exponential() * (1.0 if fl else -1.0)
        if not np.any(ray):
            j = int(rng.integers(n))
            lo[j], hi[j], ray[j] = -INF, INF, 1.0
            x0[j] = rng.normal()
        dd = ray @ ray
        A_eq = A_eq - np.outer(A_eq @ ray, ray) / dd
        t = A_ub @ ray
        A_ub = A_ub - np.outer(np.where(t > 0, t * (1 + rng.random(mu)), 0.0), ray) / dd
    b_eq = A_eq @ x0
    slack = np.where(rng.random(mu) < (0.7 if integer else 0.4), 0.0, rng.exponential(size=mu))
    b_ub = A_ub @ x0 + slack
    if kind == "unbounded":
        c = rng.normal(size=n) * (rng.random(n) < 0.5)
        if ray is not None:
            c = _dual_feasible_cost(rng, A_eq, A_ub, lo, hi)
            c -= (c @ ray + rng.uniform(0.1, 1.0)) / (ray @ ray) * ray
    else:
        c = _dual_feasible_cost(rng, A_eq, A_ub, lo, hi, integer)
    if kind in ("redundant", "redundant_inconsistent"):
        k = int(rng.integers(1, 4))
        W = rng.normal(size=(k, me)) * (rng.random((k, me)) < 0.5)
        W[:, int(rng.integers(me))] = 1.0
        extra = W @ A_eq
        extra_b = W @ b_eq
        if rng.random() < 0.5:  # a plain duplicate, too
            i = int(rng.integers(me))
            extra = np.vstack([extra, A_eq[i]])
            extra_b = np.append(extra_b, b_eq[i])
        if kind == "redundant_inconsistent":
            extra_b[0] += rng.choice([-1.0, 1.0]) * rng.uniform(1e-3, 1.0)
        A_eq = np.vstack([A_eq, extra])
        b_eq = np.concatenate([b_eq, extra_b])
        order = rng.permutation(len(b_eq))
        A_eq, b_eq = A_eq[order], b_eq[order]
    if kind == "infeasible":
        a = rng.normal(size=n)
        beta = a @ x0 + rng.uniform(-0.5, 0.5)
        gap = rng.uniform(0.01, 1.0)
        A_ub = np.vstack([A_ub, a, -a])
        b_ub = np.concatenate([b_ub, [beta, -beta - gap]])
    return c, A_eq, b_eq, A_ub, b_ub, lo, hi


def random_case(rng, kind, size="small"):
    """(lp for us, lp for HiGHS). For "scaled" the rows of a random LP are
    multiplied by 1e-6 ... 1e6: the same LP, which HiGHS gets unscaled (its
    absolute feasibility tolerance would accept 10% violations of a 1e-6 row)."""
    return random_scaled_case(rng, kind, size)[:2]


def random_scaled_case(rng, kind, size="small"):
    """(lp, ref, row scales of A_eq, row scales of A_ub): lp = scaled ref."""
    if kind != "scaled":
        lp = random_lp(rng, kind, size)
        return lp, lp, np.ones(len(lp[2])), np.ones(len(lp[4]))
    ref = random_lp(rng, "feasible", size)
    c, A_eq, b_eq, A_ub, b_ub, lo, hi = ref
    s_eq = 10.0 ** rng.choice([-6, -3, 0, 3, 6], size=len(b_eq))
    s_ub = 10.0 ** rng.choice([-6, -3, 0, 3, 6], size=len(b_ub))
    lp = (c, A_eq * s_eq[:, None], b_eq * s_eq, A_ub * s_ub[:, None], b_ub * s_ub, lo, hi)
    return lp, ref, s_eq, s_ub


# ------------------------------------------------------------------- checks
def check_feasible(x, A_eq, b_eq, A_ub, b_ub, lo, hi):
    xmax = 1.0 + np.max(np.abs(x), initial=0.0)
    for A, b, eq in ((A_eq, b_eq, True), (A_ub, b_ub, False)):
        if len(b) == 0:
            continue
        r = A @ x - b
        scale = np.max(np.abs(A), axis=1) * xmax + np.abs(b)
        scale = np.where(scale > 0, scale, 1.0)
        viol = np.abs(r) if eq else np.maximum(r, 0.0)
        assert np.all(viol <= FEAS_TOL * scale), f"row violation {np.max(viol / scale):.3g}"
    assert np.all(x >= lo - FEAS_TOL * (1 + np.abs(np.nan_to_num(lo, neginf=0.0))))
    assert np.all(x <= hi + FEAS_TOL * (1 + np.abs(np.nan_to_num(hi, posinf=0.0))))


def compare(ours, lp, ref=None):
    """ours: our result on lp; HiGHS solves ref (default lp), the same LP."""
    c, A_eq, b_eq, A_ub, b_ub, lo, hi = lp
    status, objective = highs_solve(*(lp if ref is None else ref))
    assert ours["status"] == status, (ours["status"], status)
    if status == "optimal":
        assert abs(ours["objective"] - objective) <= OBJ_RTOL * max(1.0, abs(objective)), (
            ours["objective"],
            objective,
        )
        x = ours["x"]
        assert x.shape == (len(c),)
        check_feasible(x, A_eq, b_eq, A_ub, b_ub, lo, hi)
        assert abs(c @ x - ours["objective"]) <= 1e-9 * max(1.0, abs(objective))
    return status


KINDS = ["feasible", "degenerate", "redundant", "redundant_inconsistent", "infeasible", "unbounded", "scaled"]
# Number of small LPs per (kind, chunk): 7 kinds x 4 chunks x 360 = 10,080.
PER_CASE = 360
CHUNKS = 4


# The first chunk of each kind in the default run, the other three in the long tier.
@pytest.mark.parametrize("chunk", [0] + [pytest.param(c, marks=pytest.mark.long) for c in range(1, CHUNKS)])
@pytest.mark.parametrize("kind", KINDS)
def test_random_small(kind, chunk):
    rng = np.random.default_rng(1000 * KINDS.index(kind) + chunk)
    seen = {}
    for _ in range(PER_CASE):
        lp, ref = random_case(rng, kind)
        status = compare(_core.lp_solve(*lp), lp, ref)
        seen[status] = seen.get(status, 0) + 1
    # The generators produce what they say.
    if kind in ("feasible", "degenerate", "redundant", "scaled"):
        assert seen.get("optimal", 0) >= 0.95 * PER_CASE, seen
    if kind in ("infeasible", "redundant_inconsistent"):
        assert seen.get("infeasible", 0) == PER_CASE, seen
    if kind == "unbounded":
        assert seen.get("unbounded", 0) >= 0.3 * PER_CASE, seen


@pytest.mark.parametrize("kind", ["feasible", "degenerate", "redundant", "infeasible", "unbounded", "scaled"])
def test_random_large(kind):
    rng = np.random.default_rng(77 + KINDS.index(kind))
    for _ in range(25):
        lp, ref = random_case(rng, kind, size="large")
        compare(_core.lp_solve(*lp), lp, ref)


@pytest.mark.parametrize("kind", ["feasible", "degenerate", "redundant", "scaled"])
def test_warm_equals_cold(kind):
    """Resolve one matrix with perturbed right-hand sides: warm == cold == HiGHS."""
    rng = np.random.default_rng(500 + KINDS.index(kind))
    warm_pivots = cold_pivots = 0
    for _ in range(15):
        lp0, ref, s_eq, s_ub = random_scaled_case(rng, kind)
        c, A_eq, b_eq, A_ub, b_ub, lo, hi = ref
        ws = _core.LpWorkspace()
        for k in range(12):
            e = b_eq + 0.05 * rng.normal(size=b_eq.shape) * (1 + np.abs(b_eq)) * (k > 0)
            if kind == "redundant":  # keep the redundant rows consistent
                e = b_eq
            u = b_ub + 0.05 * rng.normal(size=b_ub.shape) * (1 + np.abs(b_ub)) * (k > 0)
            ref_k = (c, A_eq, e, A_ub, u, lo, hi)
            lp = (c, lp0[1], e * s_eq, lp0[3], u * s_ub, lo, hi)
            warm = ws.solve(*lp)
            cold = _core.lp_solve(*lp)
            assert warm["warm_started"] == (k > 0)
            assert warm["status"] == cold["status"]
            status = compare(warm, lp, ref_k)
            if status == "optimal":
                assert abs(warm["objective"] - cold["objective"]) <= 1e-9 * max(1.0, abs(cold["objective"]))
            if k > 0 and warm["warm_started"]:
                warm_pivots += warm["iterations"]
                cold_pivots += cold["iterations"]
    assert warm_pivots < cold_pivots


def test_warm_start_after_matrix_change():
    """Breaking the contract (matrix changed) still gives the right answer."""
    rng = np.random.default_rng(9)
    ws = _core.LpWorkspace()
    n = 15
    for _ in range(200):
        lp = random_lp(rng, "feasible")
        while len(lp[0]) != n:
            lp = random_lp(rng, "feasible")
        r = ws.solve(*lp)
        compare(r, lp)


def test_cutoff():
    rng = np.random.default_rng(21)
    for _ in range(200):
        lp = random_lp(rng, "feasible")
        exact = _core.lp_solve(*lp)
        if exact["status"] != "optimal":
            continue
        opt = exact["objective"]
        below = opt - 0.1 * max(1.0, abs(opt))
        cut = _core.lp_solve(*lp, cutoff=below)
        assert cut["status"] == "cutoff"
        assert below < cut["objective"] <= opt + 1e-9 * max(1.0, abs(opt))
        above = _core.lp_solve(*lp, cutoff=opt + 1e-7 * max(1.0, abs(opt)))
        assert above["status"] == "optimal"
        assert abs(above["objective"] - opt) <= 1e-9 * max(1.0, abs(opt))


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="b_eq"):
        _core.lp_solve([1.0, 2.0], A_eq=[[1.0, 1.0]], b_eq=[1.0, 2.0])
    with pytest.raises(ValueError, match="A_ub"):
        _core.lp_solve([1.0, 2.0], A_ub=[[1.0, 1.0, 1.0]], b_ub=[1.0])
    with pytest.raises(ValueError, match="lp::Problem.c"):
        _core.lp_solve([1.0, math.nan])
    with pytest.raises(ValueError, match="lower"):
        _core.lp_solve([1.0, 2.0], lower=[0.0, math.nan])
    with pytest.raises(ValueError, match="A_eq"):
        _core.lp_solve([1.0], A_eq=[[math.inf]], b_eq=[1.0])
    r = _core.lp_solve([-1.0, -1.0], A_ub=[[-1.0, -1.0]], b_ub=[-2.0], lower=-INF, upper=INF)
    assert r["status"] == "unbounded"
    r = _core.lp_solve([1.0, 1.0], A_ub=[[1.0, 1.0]], b_ub=[-2.0])
    assert r["status"] == "infeasible" and r["x"].shape == (0,)
