"""Step 1 of RoboTSP: the task-space TSP, i.e. the order in which to visit the targets.

Solvers, chosen by name from ``TSP_SOLVERS``: ``exact`` (SCIP branch-and-cut with lazy subtour
elimination, proves optimality), ``two_opt`` (2-opt + Or-opt from nearest neighbour), ``rnn``
(repeated nearest neighbour), ``lkh`` (LKH-3 through elkai) and ``paper_two_opt`` (the paper's own 2-opt,
to reproduce its results)."""

from __future__ import annotations

import time

import numpy as np

from ..errors import InputError, SolverError
from ..registry import Registry
from ..validate import integer, optional_positive
from ..validate import seed as validate_seed
from .base import (
    DENSE_MAX,
    Tour,
    TourAnswer,
    TSPInstance,
    TSPSolver,
    _check_dist,
    check_points,
    distance_matrix,
    tour_cost,
)
from .exact import Exact
from .lkh import LKH
from .local_search import RepeatedNearestNeighbour, TwoOpt
from .paper_two_opt import PaperTwoOpt

TSP_SOLVERS: Registry[TSPSolver] = Registry(
    "TSP solver", [Exact(), TwoOpt(), RepeatedNearestNeighbour(), LKH(), PaperTwoOpt()]
)

__all__ = [
    "TSP_SOLVERS",
    "TSPInstance",
    "TSPSolver",
    "Tour",
    "TourAnswer",
    "distance_matrix",
    "solve_tsp",
    "tour_cost",
]


def solve_tsp(
    points=None, *, dist=None, solver="two_opt", start=0, time_limit=None, seed=0, dense_max: int = DENSE_MAX
) -> Tour:
    """Solve the closed TSP over ``points`` (or a distance matrix ``dist``) with the named solver.

    Above ``dense_max`` points no n×n matrix is built (memory stays linear in n). ``time_limit`` (s) bounds
    the exact solver (and LKH); the other heuristics finish quickly anyway."""
    fn = TSP_SOLVERS.get(solver)
    if (points is None) == (dist is None):
        raise InputError("give exactly one of points or dist")
    if dist is not None:
        instance = TSPInstance(None, _check_dist(dist), 0, dense_max)
    else:
        instance = TSPInstance(check_points(points), None, 0, dense_max)
    n = instance.n
    start = integer(start, "start node", low=0, high=n - 1)
    instance = TSPInstance(instance.points, instance.matrix, start, dense_max)
    time_limit = optional_positive(time_limit, "time_limit (s)")
    seed = validate_seed(seed)
    t0 = time.process_time()
    if n <= 3:  # every tour of at most 3 nodes has the same length: it is optimal
        tour = np.roll(np.arange(n), -start)
        optimal, bound = True, None
    else:
        answer = fn.solve(instance, time_limit=time_limit, seed=seed)
        tour, optimal, bound = np.asarray(answer.tour, dtype=int), answer.optimal, answer.bound
        if np.sort(tour).tolist() != list(range(n)):
            raise SolverError(
                f"TSP solver {solver} returned a tour that is not a permutation of the {n} nodes"
            )
        tour = np.roll(tour, -int(np.flatnonzero(tour == start)[0]))
    tour.setflags(write=False)
    cost = (
        tour_cost(instance.distances, tour) if instance.dense else _points_tour_length(instance.points, tour)
    )
    bound = cost if n <= 3 else bound
    gap = None
    if bound is not None:
        gap = 0.0 if optimal else max(cost - bound, 0.0) / cost if cost > 0 else 0.0
    return Tour(tour, cost, bool(optimal), bound, gap, solver, time.process_time() - t0)


def _points_tour_length(points: np.ndarray, tour: np.ndarray) -> float:
    return float(np.linalg.norm(points[tour] - points[np.roll(tour, -1)], axis=1).sum())
