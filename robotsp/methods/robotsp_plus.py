"""RoboTSP+: RoboTSP's Steps 1–2, then a local search on the GTSP itself (``robotsp.gtsp.search``): GTSP
quality at RoboTSP speed."""

from __future__ import annotations

import time
from dataclasses import replace
from enum import Enum

import numpy as np

from ..errors import InputError
from ..problem import Problem
from ..solution import Solution
from ..tsp import TSP_SOLVERS, solve_tsp
from ..validate import integer

#: CPU seconds of Steps 1–2 and the search when neither a time limit nor a number of rounds is given
DEFAULT_TIME_LIMIT = 2.0


class Objective(Enum):
    """What the search minimises."""

    METRIC = "metric"  # the problem's configuration-space metric, the cost every method reports
    TIME = "time"  # the legs' straight-line durations (the linear metric): the execution time Step 3 gives


def objective_of(value) -> Objective:
    """``value`` as an Objective; one line naming the choices if it is none."""
    try:
        return Objective(value.value if isinstance(value, Objective) else value)
    except ValueError:
        choices = ", ".join(o.value for o in Objective)
        raise InputError(f"unknown robotsp_plus objective {value!r}; choose one of: {choices}") from None


class RoboTSPPlus:
    """RoboTSP's order and configurations, improved by 2-opt, Or-opt and swap moves with the touched
    targets' configurations re-chosen, alternating with Step 2's exact configuration choice, and kicked
    while the CPU budget (``time_limit`` s, Steps 1–2 included) or ``rounds`` last. ``rounds`` alone is a
    work budget: the same answer on any machine; neither given: DEFAULT_TIME_LIMIT s. ``objective="time"``
    searches on the legs' straight-line durations instead of the problem's metric (the reported C-space cost
    stays the problem's). ``refine=N`` then refines each target's free-DoF angle between the step's, over N
    levels (``robotsp.refine``: a fixed amount of work, after the budget; 0: the step's angles only)."""

    name = "robotsp_plus"
    display_name = "RoboTSP+"

    def solve(
        self,
        problem: Problem,
        *,
        seed: int = 0,
        time_limit: float | None = None,
        rounds: int | None = None,
        tsp: str = "two_opt",
        objective: str = Objective.METRIC.value,
        refine: int = 0,
    ) -> Solution:
        from ..gtsp.search import improve  # numba's kernels: loaded when RoboTSP+ runs, not on import

        TSP_SOLVERS.get(tsp)
        goal = objective_of(objective)
        integer(refine, "robotsp_plus refine", low=0)
        searched = problem if goal is Objective.METRIC else replace(problem, metric="linear")
        if time_limit is None and rounds is None:
            time_limit = DEFAULT_TIME_LIMIT
        t0 = time.process_time()
        tour = solve_tsp(problem.task_points(), solver=tsp, start=0, seed=seed)
        rows = np.asarray(tour.tour[1:], dtype=np.int64) - 1
        t_tsp = time.process_time() - t0
        limit = (
            None if time_limit is None else max(0.0, 0.99 * time_limit - t_tsp)
        )  # 1 %: building the Solution
        res = improve(
            problem.layers.as_list(),
            problem.home,
            searched.cost,
            rows,
            points=problem.task_points()[1:],
            time_limit=limit,
            rounds=rounds,
            seed=seed,
        )
        dp = res.info["start_dp_time"]
        cpu = {"tsp": t_tsp, "sequence": dp, "search": res.info["cpu_time"] - dp}
        info = {"tsp_solver": tsp, "objective": goal.value, "start_cost": res.start_cost, **res.info}
        choice = res.choice
        if refine:
            from ..refine import refine as refine_angles

            r = refine_angles(problem, res.order, res.choice, searched.cost, levels=refine)
            problem, choice, cpu["refine"] = r.problem, r.choice, r.cpu_time
            info["refine"] = {"levels": r.levels, "collision_checks": r.collision_checks,
                              "before": r.start_cost, "after": r.cost}  # fmt: skip
        return problem.solution(self.name, res.order, choice, cpu, info=info)
