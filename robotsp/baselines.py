"""The paper's competitors as methods: "TSP in C-space" (best-manipulability configuration per target, then a
C-space TSP), GTSP over all configurations (LKH via Noon–Bean, PyVRP), and the exact RTSP for small instances."""
from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

from .gtsp import solve_gtsp
from .methods import METHODS, Problem
from .solution import Solution
from .tsp import TSP_SOLVERS, solve_tsp


def manipulability(robot, Q) -> np.ndarray:
    """Yoshikawa manipulability √det(J Jᵀ) at the drill tip (Pinocchio's 6×dof Jacobian) for each configuration."""
    model, data = robot.model, robot.model.createData()
    out = np.empty(len(Q))
    for k, q in enumerate(np.asarray(Q, float)):
        J = pin.computeFrameJacobian(model, data, q, robot.tool_frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        out[k] = np.sqrt(max(np.linalg.det(J @ J.T), 0.0))
    return out


def best_manipulability_choice(problem: Problem) -> np.ndarray:
    """Per target, the layer-local index of its most manipulable configuration."""
    L = problem.layers
    m = manipulability(problem.robot, L.configs)
    tgt = np.repeat(np.arange(len(L)), L.counts)
    # sort by (target, -manipulability): the first entry of each target's run is its best
    best = np.lexsort((-m, tgt))[L.offsets[:-1]]
    return best - L.offsets[:-1]


@METHODS.register("tsp_cspace")
def tsp_cspace(problem: Problem, *, tsp: str = "two_opt", seed: int = 0, time_limit: float | None = None) -> Solution:
    """The paper's "TSP in C-space": fix each target's configuration by best manipulability, then solve a TSP
    over those configurations and home under the configuration-space metric."""
    TSP_SOLVERS.get(tsp)
    t0 = time.process_time()
    choice = best_manipulability_choice(problem)
    L = problem.layers
    nodes = np.vstack([problem.home, L.configs[L.offsets[:-1] + choice]])
    t1 = time.process_time()
    tour = solve_tsp(dist=problem.cost(nodes, nodes), solver=tsp, start=0, seed=seed, time_limit=time_limit)
    rows = np.asarray(tour.tour[1:], int) - 1
    t2 = time.process_time()
    return problem.solution("tsp_cspace", rows, choice[rows], {"manipulability": t1 - t0, "tsp": t2 - t1},
                            info={"tsp_solver": tsp})


def _gtsp_method(solver: str):
    def method(problem: Problem, *, seed: int = 0, time_limit: float = 60.0, effort=None,
               progress: bool = False) -> Solution:
        L = problem.layers
        res = solve_gtsp(L.as_list(), problem.home, problem.cost, solver=solver, time_limit=time_limit,
                         seed=seed, effort=effort, progress=progress)
        info = {"solver": solver, "optimal": res.optimal, "stopped_by_limit": res.stopped_by_limit,
                "time_limit": time_limit, **res.info}
        name = f"gtsp_{solver}" if solver != "exact" else "exact"
        if not len(res.order) and len(L):
            return problem.unsolved(name, {"gtsp": res.cpu_time}, info=info)
        return problem.solution(name, res.order, res.choice, {"gtsp": res.cpu_time}, info=info)

    method.__doc__ = f"The RTSP as a Generalised TSP over every configuration, solved by {solver}."
    return method


METHODS.register("gtsp_lkh")(_gtsp_method("lkh"))
METHODS.register("gtsp_pyvrp")(_gtsp_method("pyvrp"))
METHODS.register("exact")(_gtsp_method("exact"))
