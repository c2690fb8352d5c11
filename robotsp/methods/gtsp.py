"""The RTSP as one generalised TSP over every configuration: the paper's GLKH baseline, PyVRP, and the
exact optimum (Held–Karp) for small instances."""

from __future__ import annotations

from ..gtsp import GTSP_SOLVERS, solve_gtsp
from ..problem import Problem
from ..solution import Solution


class GTSPMethod:
    """The RTSP solved as a GTSP by the GTSP solver ``solver`` (see ``robotsp.gtsp.GTSP_SOLVERS``)."""

    def __init__(self, name: str, solver: str, display_name: str):
        GTSP_SOLVERS.get(solver)
        self.name, self.solver, self.display_name = name, solver, display_name

    def solve(
        self,
        problem: Problem,
        *,
        seed: int = 0,
        time_limit: float = 60.0,
        effort: str | int | None = None,
        progress: bool = False,
    ) -> Solution:
        L = problem.layers
        res = solve_gtsp(
            L.as_list(),
            problem.home,
            problem.cost,
            solver=self.solver,
            time_limit=time_limit,
            seed=seed,
            effort=effort,
            progress=progress,
        )
        info = {
            "solver": self.solver,
            "optimal": res.optimal,
            "stopped_by_limit": res.stopped_by_limit,
            "time_limit": time_limit,
            **res.info,
        }
        if not len(res.order) and len(L):
            return problem.unsolved(self.name, {"gtsp": res.cpu_time}, info=info)
        return problem.solution(self.name, res.order, res.choice, {"gtsp": res.cpu_time}, info=info)
