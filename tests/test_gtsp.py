"""Tests for robotsp.gtsp: Noon-Bean transformation and the lkh / pyvrp / exact GTSP solvers."""

import itertools
import math

import numpy as np
import pytest

from robotsp.errors import InputError
from robotsp.gtsp import (
    GTSP_SOLVERS,
    MAX_EXACT_TARGETS,
    GTSPAnswerError,
    GTSPResult,
    atsp_to_gtsp_tour,
    build_gtsp,
    check_gtsp_answer,
    gtsp_to_atsp_tour,
    gtsp_tour_cost,
    noon_bean,
    solve_gtsp,
)

VMAX = np.array([1.0, 1.0, 1.5, 2.0, 2.0, 2.5])


def cost(A, B):
    """Weighted max-norm (time for joints moving at their own top speed), like the package metrics."""
    return (np.abs(A[:, None, :] - B[None, :, :]) / VMAX).max(axis=-1)


def instance(seed, n, m_lo=2, m_hi=4):
    rng = np.random.default_rng(seed)
    layers = [rng.uniform(-3, 3, (int(rng.integers(m_lo, m_hi + 1)), 6)) for _ in range(n)]
    return layers, rng.uniform(-1, 1, 6)


def brute_force(layers, home):
    """Minimum closed tour cost over all orders x configuration choices."""
    D, cluster = build_gtsp(layers, home, cost)
    offs = np.cumsum(np.bincount(cluster))[:-1]
    best = math.inf
    for order in itertools.permutations(range(len(layers))):
        for choice in itertools.product(*[range(len(layers[t])) for t in order]):
            nodes = [0] + [offs[t] + c for t, c in zip(order, choice)]
            best = min(best, gtsp_tour_cost(D, nodes))
    return best


INSTANCES = [(0, 4), (1, 5), (2, 5), (3, 4)]  # (seed, targets)
SMALL = [(10, 5), (11, 6), (12, 7)]


def test_registry_names():
    """The three solvers are registered by name; unknown names raise InputError listing them."""
    assert set(GTSP_SOLVERS.names()) == {"lkh", "pyvrp", "exact"}
    layers, home = instance(0, 3)
    with pytest.raises(InputError, match="lkh"):
        solve_gtsp(layers, home, cost, "glkh")


def test_build_gtsp_layout():
    """build_gtsp puts home at node 0 (cluster 0) and target i's configurations in cluster i+1."""
    layers, home = instance(0, 3)
    D, cluster = build_gtsp(layers, home, cost)
    N = 1 + sum(len(L) for L in layers)
    assert D.shape == (N, N) and cluster.shape == (N,)
    assert cluster[0] == 0 and np.array_equal(np.bincount(cluster)[1:], [len(L) for L in layers])
    assert np.allclose(D[0, 1 : 1 + len(layers[0])], cost(home[None], layers[0])[0])


@pytest.mark.parametrize("integer", [False, True])
def test_noon_bean_maps_tours_both_ways(integer):
    """A GTSP tour maps to a Noon-Bean ATSP tour costing (#clusters * M + GTSP cost), and back."""
    layers, home = instance(5, 6, 1, 4)
    D, cluster = build_gtsp(layers, home, cost)
    if integer:
        D = np.rint(D * 1000).astype(np.int64)
    A, M = noon_bean(D, cluster)
    K = int(cluster.max()) + 1
    assert M > gtsp_tour_cost(D, [0] + [int(np.flatnonzero(cluster == c)[-1]) for c in range(1, K)])
    rng = np.random.default_rng(0)
    for _ in range(20):
        order = rng.permutation(np.arange(1, K))
        nodes = np.array([0] + [rng.choice(np.flatnonzero(cluster == c)) for c in order])
        atsp = gtsp_to_atsp_tour(nodes, cluster)
        assert np.array_equal(np.sort(atsp), np.arange(len(cluster)))
        a_cost = A[atsp, np.roll(atsp, -1)].sum()
        assert a_cost - K * M == pytest.approx(gtsp_tour_cost(D, nodes), abs=1e-9)
        for shift in (0, 1, len(atsp) // 2):  # any rotation of the ATSP tour decodes to the same tour
            assert np.array_equal(atsp_to_gtsp_tour(np.roll(atsp, shift), cluster), nodes)


def test_noon_bean_optimal_atsp_tour_is_optimal_gtsp_tour():
    """Brute force over all ATSP tours: the best is cluster-contiguous and equals K*M + GTSP optimum."""
    layers, home = instance(7, 3, 2, 2)  # 7 nodes: 6! = 720 ATSP tours through node 0
    D, cluster = build_gtsp(layers, home, cost)
    A, M = noon_bean(D, cluster)
    best, best_tour = math.inf, None
    for perm in itertools.permutations(range(1, len(cluster))):
        t = np.array((0,) + perm)
        c = A[t, np.roll(t, -1)].sum()
        if c < best:
            best, best_tour = c, t
    K = int(cluster.max()) + 1
    assert best - K * M == pytest.approx(brute_force(layers, home))
    assert gtsp_tour_cost(D, atsp_to_gtsp_tour(best_tour, cluster)) == pytest.approx(best - K * M)


def test_atsp_to_gtsp_tour_repairs_non_contiguous_tours():
    """A scrambled (non-contiguous) ATSP tour still decodes to one node per cluster, home first."""
    layers, home = instance(3, 5)
    _, cluster = build_gtsp(layers, home, cost)
    rng = np.random.default_rng(1)
    for _ in range(10):
        nodes = atsp_to_gtsp_tour(rng.permutation(len(cluster)), cluster)
        assert nodes[0] == 0
        assert np.array_equal(np.sort(cluster[nodes]), np.arange(cluster.max() + 1))


@pytest.mark.parametrize("seed,n", INSTANCES)
def test_exact_equals_brute_force(seed, n):
    """exact (Held-Karp) finds the brute-force optimum over all orders x choices and says so."""
    layers, home = instance(seed, n)
    r = solve_gtsp(layers, home, cost, "exact")
    assert r.optimal and not r.stopped_by_limit
    assert r.cost == pytest.approx(brute_force(layers, home), rel=1e-12)
    check_gtsp_answer(r, layers)


@pytest.mark.parametrize("seed,n", SMALL)
def test_lkh_reaches_exact_optimum(seed, n):
    """lkh at high effort finds the exact optimum on small instances (to the integer scaling)."""
    layers, home = instance(seed, n)
    exact = solve_gtsp(layers, home, cost, "exact")
    r = solve_gtsp(layers, home, cost, "lkh", time_limit=math.inf, effort="high")
    check_gtsp_answer(r, layers)
    assert not r.optimal and not r.stopped_by_limit and not r.info["repaired"]
    assert r.cost == pytest.approx(exact.cost, rel=1e-6)


@pytest.mark.parametrize("seed,n", SMALL)
def test_pyvrp_reaches_exact_optimum(seed, n):
    """pyvrp finds the exact optimum on small instances (including single-configuration targets)."""
    layers, home = instance(seed, n, 1, 4)
    exact = solve_gtsp(layers, home, cost, "exact")
    r = solve_gtsp(layers, home, cost, "pyvrp", time_limit=math.inf, effort=3000, seed=1)
    check_gtsp_answer(r, layers)
    assert r.cost == pytest.approx(exact.cost, rel=1e-5)


@pytest.mark.parametrize("solver", ["lkh", "pyvrp"])
def test_no_solver_beats_exact(solver):
    """At low effort no heuristic is below the exact optimum, and every answer passes the check."""
    for seed in range(20, 24):
        layers, home = instance(seed, 7)
        exact = solve_gtsp(layers, home, cost, "exact")
        r = solve_gtsp(layers, home, cost, solver, time_limit=math.inf, effort="low", seed=seed)
        check_gtsp_answer(r, layers)
        assert r.cost >= exact.cost - 1e-9
        assert r.cpu_time >= 0 and r.solver == solver


def test_check_gtsp_answer_rejects_bad_answers():
    """check_gtsp_answer raises on a missed or repeated target, a foreign configuration, or no tour."""
    layers = [np.zeros((2, 6)), np.zeros((3, 6)), np.zeros((1, 6))]

    def res(order, choice):
        return GTSPResult(
            np.array(order, dtype=int), np.array(choice, dtype=int), 1.0, False, False, "x", 0.0
        )

    check_gtsp_answer(res([2, 0, 1], [0, 1, 2]), layers)
    for order, choice in [
        ([0, 1], [0, 0]),
        ([0, 0, 1], [0, 0, 0]),
        ([0, 1, 3], [0, 0, 0]),
        ([2, 0, 1], [1, 0, 0]),
        ([0, 1, 2], [0, 3, 0]),
        ([], []),
    ]:
        with pytest.raises(GTSPAnswerError):
            check_gtsp_answer(res(order, choice), layers)


def test_trivial_instances():
    """No target gives the empty tour of cost 0; one target gives its best single configuration."""
    home = np.zeros(6)
    for solver in GTSP_SOLVERS.names():
        r0 = solve_gtsp([], home, cost, solver)
        assert r0.cost == 0.0 and len(r0.order) == 0
        L = np.array([[3.0, 0, 0, 0, 0, 0], [1.0, 0, 0, 0, 0, 0]])
        r1 = solve_gtsp([L], home, cost, solver)
        assert list(r1.order) == [0] and list(r1.choice) == [1] and r1.cost == pytest.approx(2.0)


def test_lkh_time_limit_stops_the_run():
    """lkh on ~2,000 configurations: 0.05 s and 1.5 s limits end the run (child killed): no tour, cost inf."""
    layers, home = instance(99, 100, 20, 20)
    for limit in (0.05, 1.5):  # LKH needs far longer than 1.5 s here (text + ascent on 4,002 nodes)
        r = solve_gtsp(layers, home, cost, "lkh", time_limit=limit)
        assert r.stopped_by_limit and len(r.order) == 0 and r.cost == math.inf and not r.optimal
        assert r.info["wall_time"] < limit + 1.0
        with pytest.raises(GTSPAnswerError):
            check_gtsp_answer(r, layers)
    assert r.info["killed"]


def test_exact_refuses_large_instances():
    """exact raises InputError naming its limit beyond MAX_EXACT_TARGETS targets or the work budget."""
    layers, home = instance(0, MAX_EXACT_TARGETS + 1, 1, 1)
    with pytest.raises(InputError, match=f"{MAX_EXACT_TARGETS} targets"):
        solve_gtsp(layers, home, cost, "exact")
    layers, home = instance(0, 10, 200, 200)  # 2^10 * 2001^2 > 1e9
    with pytest.raises(InputError, match="2\\^n"):
        solve_gtsp(layers, home, cost, "exact")


def test_bad_effort_and_time_limit_raise():
    """Unknown effort names and non-positive time limits raise InputError."""
    layers, home = instance(0, 3)
    with pytest.raises(InputError, match="effort"):
        solve_gtsp(layers, home, cost, "lkh", effort="extreme")
    with pytest.raises(InputError, match="time_limit"):
        solve_gtsp(layers, home, cost, "pyvrp", time_limit=0)


def test_lkh_is_deterministic_for_a_seed():
    """lkh with the same seed returns the same tour."""
    layers, home = instance(42, 7)
    a = solve_gtsp(layers, home, cost, "lkh", time_limit=math.inf, effort="low", seed=3)
    b = solve_gtsp(layers, home, cost, "lkh", time_limit=math.inf, effort="low", seed=3)
    assert np.array_equal(a.order, b.order) and np.array_equal(a.choice, b.choice)


# time limits (s): LKH ends its runs by itself (in about 1 s here, its child process's start-up included);
# the others search until the limit, their last improvement coming within 0.05 s on these 12 targets
@pytest.mark.parametrize(
    "method, time_limit", [("gtsp_lkh", 3.0), ("gtsp_pyvrp", 1.0), ("robotsp_plus", 1.0)]
)
def test_anytime_curve_improves_to_the_answer(method, time_limit, panel, ur5):
    """A method's anytime record has increasing times and decreasing costs, and ends at the cost of the
    tour it returns (to the solvers' integer rounding)."""
    from robotsp import make_problem, solve

    tasks = panel.sample(12, seed=1)
    sol = solve(tasks, problem=make_problem(tasks, ur5), method=method, time_limit=time_limit)
    t, c = np.array(sol.info["anytime"]).T
    assert (np.diff(t) >= 0).all() and (np.diff(c) < 0).all()
    assert c[-1] == pytest.approx(sol.cspace_cost, rel=1e-4)


def test_lkh_trace_to_anytime():
    """LKH's trace lines become (time, GTSP cost): ATSP cost minus K·M, over the scale, offset by the writing
    and preprocessing time; a tour costing M or more above K·M (not cluster-contiguous) is left out."""
    from robotsp.gtsp.lkh import _anytime

    trace = (
        "Preprocessing time = 1.00 sec.\n* 1: Cost = 45, Time = 0.10 sec.\n"
        "* 2: Cost = 32, Time = 0.20 sec.\n* 5: Cost = 31, Time = 0.50 sec.\n"
    )
    pts = _anytime(trace, {"write_time": 0.5}, 1.0, K=3, big_M=10, scale=2.0)
    assert pts == [(1.7, 1.0), (2.0, 0.5)]


def test_lkh_time_limit_before_a_first_tour_is_no_answer(monkeypatch):
    """LKH's own time limit striking after its preprocessing leaves no tour: stopped by limit, no answer;
    an empty tour without that message is an error."""
    import robotsp.gtsp.lkh as lkh
    from robotsp.errors import SolverError
    from robotsp.isolated import ChildOutcome, ChildStatus

    layers, home = instance(0, 4)
    trace = "Preprocessing time = 27.37 sec.\n*** Time limit exceeded ***\n"
    out = ChildOutcome(ChildStatus.OK, ([], {"write_time": 1.0}), stdout=trace)
    monkeypatch.setattr(lkh, "run_in_child", lambda *a, **k: out)
    r = solve_gtsp(layers, home, cost, "lkh", time_limit=30.0)
    assert r.stopped_by_limit and len(r.order) == 0 and r.cost == math.inf
    out = ChildOutcome(ChildStatus.OK, ([], {"write_time": 1.0}), stdout="Preprocessing time = 1 sec.\n")
    monkeypatch.setattr(lkh, "run_in_child", lambda *a, **k: out)
    with pytest.raises(SolverError, match="invalid tour of 0 nodes"):
        solve_gtsp(layers, home, cost, "lkh", time_limit=30.0)


def test_pyvrp_integer_effort_is_an_iteration_budget():
    """An int effort runs PyVRP for exactly that many iterations with no time limit: the same tour on
    every run for a seed (a work budget), and more iterations never end on a worse tour."""
    layers, home = instance(14, 9)
    a = solve_gtsp(layers, home, cost, "pyvrp", time_limit=math.inf, effort=60, seed=2)
    b = solve_gtsp(layers, home, cost, "pyvrp", time_limit=math.inf, effort=60, seed=2)
    more = solve_gtsp(layers, home, cost, "pyvrp", time_limit=math.inf, effort=600, seed=2)
    for r in (a, b, more):
        check_gtsp_answer(r, layers)
        assert not r.stopped_by_limit
    assert a.info["iterations"] == 60 and more.info["iterations"] == 600
    assert np.array_equal(a.order, b.order) and np.array_equal(a.choice, b.choice)
    assert more.cost <= a.cost + 1e-12
