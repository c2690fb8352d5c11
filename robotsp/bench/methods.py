"""Every method at π/4: CPU time, C-space cost and task execution time; gap to exact where exact ran."""
from __future__ import annotations

import os

import numpy as np

from robotsp.errors import InputError
from robotsp.execution import execute
from robotsp.methods import make_problem, solve
from robotsp.robot import load_robot
from robotsp.scene import default_scene
from robotsp.tasks import airbus_panel

SIZES = (8, 25, 50, 100, 150, 200, 245)
PAPER = {  # n: (RoboTSP CPU, cost, exec; best GLKH cost, exec; TSP C-space cost, exec)
    25: "RoboTSP 5.35 s 13.7 19.7 s | GLKH 10.75 17.7 s | C-space 37.5 56.7 s",
    50: "RoboTSP 15.1 s 18.9 36.1 s | GLKH 16.42 28.6 s | C-space 45.4 61.4 s",
    100: "RoboTSP 10.8 s 25.4 43.3 s | GLKH 22.12 39.3 s | C-space 59.0 88.5 s",
    150: "RoboTSP 17.6 s 30.2 54.9 s | GLKH 30.32 62.4 s | C-space 67.5 98.0 s",
    200: "RoboTSP 20.2 s 34.2 66.7 s | GLKH failed | C-space 73.6 failed",
    245: "RoboTSP 22.2 s 39.2 78.6 s | GLKH failed | C-space 78.3 135.1 s",
}


def _num(v) -> str:
    return f"{'inf':>8}" if v is None or not np.isfinite(v) else f"{v:8.2f}"


def run() -> list[str]:
    limit = float(os.environ.get("ROBOTSP_BENCH_GTSP_LIMIT", "30"))
    panel = airbus_panel()
    robot = load_robot("ur5", default_scene(panel))
    methods = [("robotsp", {}), ("tsp_cspace", {}), ("gtsp_lkh", {"time_limit": limit}),
               ("gtsp_pyvrp", {"time_limit": limit}), ("exact", {})]
    lines = [f"GTSP time limit {limit:g} s (ROBOTSP_BENCH_GTSP_LIMIT); random subsets, seed 0; "
             "cost = C-space cost (max_joint_diff); exec = task execution time",
             f"{'n':>4} {'method':<11} {'CPU s':>8} {'cost':>8} {'exec s':>8} {'gap':>8}"]
    for n in SIZES:
        tasks = panel if n == len(panel) else panel.sample(n, seed=0)
        problem = make_problem(tasks, robot)
        rows, exact_cost = [], None
        for name, opts in methods:
            try:
                sol = solve(tasks, problem=problem, method=name, **opts)
            except InputError as e:
                rows.append((name, None, None, None, f"not run: {e}"))
                continue
            if sol.solved:
                sol = execute(sol, robot, seed=0)
            if name == "exact":
                exact_cost = sol.cspace_cost
            note = "stopped by limit, no answer" if not sol.solved else (
                "stopped by limit" if sol.info.get("stopped_by_limit") else "")
            rows.append((name, sol.total_cpu_time, sol.cspace_cost if sol.solved else None, sol.execution_time, note))
            if sol.failures:
                rows[-1] = (*rows[-1][:4], f"{len(sol.failures)} leg(s) not plannable (inf)")
        for name, cpu, cost, et, note in rows:
            if cpu is None:
                lines.append(f"{n:>4} {name:<11} {'-':>8} {'-':>8} {'-':>8} {'':>8} {note[:80]}")
                continue
            gap = "" if exact_cost is None or cost is None else f"{100 * (cost / exact_cost - 1):7.2f}%"
            lines.append(f"{n:>4} {name:<11} {_num(cpu)} {_num(cost)} {_num(et)} {gap:>8} {note[:80]}")
        if n in PAPER:
            lines.append(f"     paper (Denso VS060): {PAPER[n]}")
    return lines
