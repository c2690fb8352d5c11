"""RoboTSP (the paper's method): Step 1 in task space, then Step 2 exactly for that order."""

from __future__ import annotations

import time

import numpy as np

from ..problem import Problem
from ..sequence import shortest_layered_path
from ..solution import Solution
from ..tsp import TSP_SOLVERS, solve_tsp


def robotsp_sequence(problem: Problem, *, tsp: str, seed: int, time_limit: float | None) -> Solution:
    """Step 1, a TSP over the targets' tool positions (home included); Step 2, the best configuration per
    target for that order, by dynamic programming over the layered graph."""
    TSP_SOLVERS.get(tsp)
    t0 = time.process_time()
    tour = solve_tsp(problem.task_points(), solver=tsp, start=0, seed=seed, time_limit=time_limit)
    rows = np.asarray(tour.tour[1:], dtype=int) - 1
    t1 = time.process_time()
    L = problem.layers
    best = shortest_layered_path([L.layer(i) for i in rows], problem.home, problem.home, problem.cost)
    t2 = time.process_time()
    return problem.solution(
        "robotsp",
        rows,
        best.choice,
        {"tsp": t1 - t0, "sequence": t2 - t1},
        info={"tsp_solver": tsp, "tsp_cost": tour.cost, "tsp_optimal": tour.optimal},
    )


class RoboTSP:
    """RoboTSP: a task-space TSP (Step 1), then the exact best configuration per target (Step 2)."""

    name = "robotsp"
    display_name = "RoboTSP"

    def solve(
        self, problem: Problem, *, tsp: str = "two_opt", seed: int = 0, time_limit: float | None = None
    ) -> Solution:
        return robotsp_sequence(problem, tsp=tsp, seed=seed, time_limit=time_limit)
