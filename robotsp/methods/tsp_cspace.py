"""The paper's "TSP in C-space" baseline: one configuration per target fixed first, then a C-space TSP."""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

from ..problem import Problem
from ..solution import Solution
from ..tsp import TSP_SOLVERS, solve_tsp


def manipulability(robot, Q) -> np.ndarray:
    """Yoshikawa manipulability √det(J Jᵀ) at the drill tip (Pinocchio's 6×dof Jacobian) for each
    configuration."""
    model, data = robot.model, robot.model.createData()
    out = np.empty(len(Q))
    for k, q in enumerate(np.asarray(Q, float)):
        J = pin.computeFrameJacobian(model, data, q, robot.tool_frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)  # pyright: ignore[reportAttributeAccessIssue]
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


class TspCSpace:
    """Fix each target's configuration by best manipulability, then solve a TSP over those configurations
    and home under the configuration-space metric."""

    name = "tsp_cspace"
    display_name = "TSP in C-space"

    def solve(
        self, problem: Problem, *, tsp: str = "two_opt", seed: int = 0, time_limit: float | None = None
    ) -> Solution:
        TSP_SOLVERS.get(tsp)
        t0 = time.process_time()
        choice = best_manipulability_choice(problem)
        L = problem.layers
        nodes = np.vstack([problem.home, L.configs[L.offsets[:-1] + choice]])
        t1 = time.process_time()
        tour = solve_tsp(
            dist=problem.cost(nodes, nodes), solver=tsp, start=0, seed=seed, time_limit=time_limit
        )
        rows = np.asarray(tour.tour[1:], int) - 1
        t2 = time.process_time()
        return problem.solution(
            self.name,
            rows,
            choice[rows],
            {"manipulability": t1 - t0, "tsp": t2 - t1},
            info={"tsp_solver": tsp},
        )
