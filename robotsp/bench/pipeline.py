"""RoboTSP Steps 1–2 on 245 holes at π/4 in the paper's cell (IK + filtering, two_opt, DP), one core, CPU."""

from __future__ import annotations

import time

import numpy as np

from robotsp import make_problem, solve
from robotsp.cell import default_cell
from robotsp.tasks import airbus_panel


def steps12(tasks, robot, repeats: int):
    """The best of ``repeats`` CPU times (s) of Steps 1–2 at π/4 (IK + filtering, two_opt, DP), and its
    solution."""
    best = None
    for _ in range(repeats):
        t0 = time.process_time()
        problem = make_problem(tasks, robot, step_size=np.pi / 4)
        sol = solve(tasks, problem=problem, tsp="two_opt")
        total = time.process_time() - t0
        if best is None or total < best[0]:
            best = (total, sol)
    return best


def run(repeats: int = 3) -> list[str]:
    tasks = airbus_panel()
    total, sol = steps12(tasks, default_cell(), repeats)
    ct = sol.stage_cpu
    return [
        f"ik+filter {ct['ik']:.3f} s, tsp (two_opt) {ct['tsp']:.3f} s, sequence (DP) {ct['sequence']:.3f} s",
        f"Steps 1-2 total {total:.3f} s CPU (goal <= 0.5 s; paper, i7 + OpenRAVE: several seconds)",
        f"{sol.num_configurations} configurations, C-space cost (max_joint_diff) {sol.cspace_cost:.2f}",
    ]
