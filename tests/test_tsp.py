"""Tests of Step 1 (task-space TSP solvers)."""

import itertools

import numpy as np
import pytest
from scipy.spatial.distance import cdist

from robotsp.errors import InputError
from robotsp.tsp import TSP_SOLVERS, Tour, distance_matrix, solve_tsp, tour_cost
from robotsp.tsp.exact import _violated_sets

SOLVERS = ["exact", "two_opt", "rnn", "lkh", "paper_two_opt"]


def _points(n, seed, dim=2):
    return np.random.default_rng(seed).random((n, dim))


def _brute_force(d):
    """Shortest closed tour by enumerating every permutation of nodes 1..n-1."""
    perms = np.array(list(itertools.permutations(range(1, len(d)))))
    tours = np.hstack([np.zeros((len(perms), 1), int), perms])
    return d[tours, np.roll(tours, -1, axis=1)].sum(axis=1).min()


def test_registry_names():
    """The five solvers are registered under their documented names."""
    assert sorted(TSP_SOLVERS.names()) == sorted(SOLVERS)


def test_distance_matrix_and_tour_cost():
    """distance_matrix is Euclidean and tour_cost sums the closed tour including the return leg."""
    p = _points(7, 0, dim=3)
    d = distance_matrix(p)
    np.testing.assert_allclose(d, cdist(p, p), atol=1e-12)
    t = [3, 1, 0, 6, 2, 5, 4]
    assert tour_cost(d, t) == pytest.approx(sum(d[t[i], t[(i + 1) % 7]] for i in range(7)))


@pytest.mark.parametrize("seed", range(6))
def test_exact_equals_brute_force(seed):
    """The exact solver's cost equals the brute-force optimum on random instances of 4..9 nodes."""
    n = 4 + seed
    d = distance_matrix(_points(n, seed))
    res = solve_tsp(dist=d, solver="exact", start=seed % n)
    assert res.optimal
    assert res.cost == pytest.approx(_brute_force(d), abs=1e-9)


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("n", [1, 2, 3, 5, 40])
def test_solver_returns_permutation_from_start(solver, n):
    """Every solver returns a permutation of 0..n-1 starting at `start`, with cost == tour_cost."""
    start = n // 2
    p = _points(n, n)
    res = solve_tsp(p, solver=solver, start=start)
    assert isinstance(res, Tour) and res.solver == solver
    assert sorted(res.tour.tolist()) == list(range(n))
    assert res.tour[0] == start
    assert res.cost == pytest.approx(tour_cost(distance_matrix(p), res.tour), abs=1e-12)
    assert res.cpu_time >= 0


@pytest.mark.parametrize("seed", range(4))
def test_two_opt_leaves_no_improving_move(seed):
    """two_opt's tour has no 2-opt move that shortens it by more than 1e-12."""
    d = distance_matrix(_points(60, seed))
    t = solve_tsp(dist=d, solver="two_opt").tour
    n = len(t)
    for i in range(n - 1):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            a, b, c, e = t[i], t[i + 1], t[j], t[(j + 1) % n]
            assert d[a, c] + d[b, e] - d[a, b] - d[c, e] >= -1e-12


def test_rnn_beats_every_single_nearest_neighbour_tour():
    """rnn's cost is no worse than the nearest-neighbour tour from any node."""
    d = distance_matrix(_points(30, 7))
    best = np.inf
    for s in range(30):
        tour, left = [s], set(range(30)) - {s}
        while left:
            tour.append(min(left, key=lambda v: (d[tour[-1], v], v)))
            left.remove(tour[-1])
        best = min(best, tour_cost(d, tour))
    assert solve_tsp(dist=d, solver="rnn").cost <= best + 1e-12


def test_exact_reports_optimal_with_bound():
    """exact proves optimality: optimal=True, gap 0, bound ≈ cost, and no heuristic beats it."""
    d = distance_matrix(_points(40, 3))
    res = solve_tsp(dist=d, solver="exact")
    assert res.optimal and res.gap == 0.0
    assert res.bound == pytest.approx(res.cost, rel=1e-6)
    for solver in ["two_opt", "rnn", "lkh"]:
        assert solve_tsp(dist=d, solver=solver).cost >= res.cost - 1e-9


def test_exact_time_limit_returns_gap():
    """With a tiny time limit on a 200-node instance, exact returns a valid tour, optimal=False and a gap."""
    d = distance_matrix(_points(200, 200))
    res = solve_tsp(dist=d, solver="exact", time_limit=0.05)
    assert not res.optimal
    assert sorted(res.tour.tolist()) == list(range(200))
    assert 0 < res.bound < res.cost
    assert res.gap == pytest.approx((res.cost - res.bound) / res.cost)


def test_lkh_is_reproducible_for_a_seed():
    """lkh returns the same tour for the same seed."""
    p = _points(50, 11)
    assert np.array_equal(solve_tsp(p, solver="lkh", seed=3).tour, solve_tsp(p, solver="lkh", seed=3).tour)


def test_separation_finds_fractional_subtour():
    """Subtour separation finds the violated cut of a connected fractional point, and none on a tour."""
    n = 8  # two K4s (edge value 0.6, degree 1.8) joined by a 0.2 matching: x(δ(S)) = 0.8 < 2
    ei, ej = np.triu_indices(n, 1)
    same = (ei < 4) == (ej < 4)
    x = np.where(same, 0.6, 0.0) + np.where(ej == ei + 4, 0.2, 0.0)
    sets = [set(s.tolist()) for s in _violated_sets(n, ei, ej, x)]
    assert {0, 1, 2, 3} in sets or {4, 5, 6, 7} in sets
    cycle = ((ej - ei) == 1) | ((ei == 0) & (ej == n - 1))
    assert _violated_sets(n, ei, ej, cycle.astype(float)) == []


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"dist": np.ones((3, 4))}, "square"),
        ({"dist": np.array([[0, 1, 2], [1, 0, 3], [5, 3, 0.0]])}, "asymmetric"),
        ({"dist": np.array([[0, np.nan], [np.nan, 0]])}, "NaN"),
        ({"dist": np.zeros((0, 0))}, "empty"),
        ({"points": np.zeros((0, 3))}, "non-empty"),
        ({"points": np.zeros((4, 2)), "start": 4}, "start"),
        ({"points": np.zeros((4, 2)), "start": -1}, "start"),
        ({}, "exactly one"),
    ],
)
def test_bad_input_raises(kwargs, match):
    """Bad input raises InputError whose message names the problem."""
    with pytest.raises(InputError, match=match):
        solve_tsp(**kwargs)


def test_unknown_solver_lists_choices():
    """An unknown solver name raises InputError listing the valid names."""
    with pytest.raises(InputError) as err:
        solve_tsp(np.zeros((4, 2)), solver="simulated_annealing")
    for name in SOLVERS:
        assert name in str(err.value)


@pytest.mark.parametrize("n, optimum", [(25, 0.6354), (100, 2.5), (245, 6.2309)])
def test_panel_optima_match_paper(n, optimum):
    """exact reproduces the paper's optima on prefixes of the Airbus panel; two_opt is within 5 %."""
    tasks = pytest.importorskip("robotsp.tasks")
    p = tasks.airbus_panel().positions[:n]
    res = solve_tsp(p, solver="exact")
    assert res.optimal and res.cost == pytest.approx(optimum, abs=5e-5)
    assert solve_tsp(p, solver="two_opt").cost <= 1.05 * res.cost


@pytest.mark.parametrize("solver", ["two_opt", "rnn", "lkh"])
def test_above_the_dense_threshold_no_matrix_is_built(monkeypatch, solver):
    """Above ``dense_max`` points the solvers work from coordinates: building any n×n distance matrix
    fails the test; the tour is still a permutation whose cost is its length."""
    import robotsp.tsp as tsp_pkg
    import robotsp.tsp.base as base

    def no_matrix(points):
        raise AssertionError("a dense distance matrix was built")

    monkeypatch.setattr(base, "distance_matrix", no_matrix)
    monkeypatch.setattr(tsp_pkg, "distance_matrix", no_matrix)
    p = _points(60, 4)
    res = solve_tsp(p, solver=solver, dense_max=10)
    assert sorted(res.tour.tolist()) == list(range(60))
    assert res.cost == pytest.approx(tour_cost(cdist(p, p), res.tour), rel=1e-12)


def test_exact_refuses_above_its_limit(monkeypatch):
    """The exact solver says its own size limit and suggests another solver above it."""
    import robotsp.tsp.exact as exact

    monkeypatch.setattr(exact, "EXACT_MAX", 20)
    with pytest.raises(InputError, match="limited to 20 nodes .got 30.; use two_opt or lkh"):
        solve_tsp(_points(30, 1), solver="exact")
