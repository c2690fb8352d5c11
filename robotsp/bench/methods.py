"""Every method at π/4: CPU time, C-space cost and task execution time; gap to exact where exact ran."""

from __future__ import annotations

import os

import numpy as np

from robotsp import make_problem, paper, solve
from robotsp.cell import default_cell
from robotsp.errors import InputError
from robotsp.execution import execute
from robotsp.experiments import subset
from robotsp.paper import SIZES as PAPER_SIZES
from robotsp.results import relative_gap
from robotsp.tasks import airbus_panel

SIZES = (8,) + PAPER_SIZES


def _paper_line(n: int) -> str:
    """The paper's RoboTSP CPU, cost, exec; GLKH (1000 trials) cost, exec; TSP C-space cost, exec at n."""
    ref = paper.comparison().set_index(["method", "n"])
    r, g, c = (ref.loc[(m, n)] for m in ("robotsp", "gtsp_glkh1000", "tsp_cspace"))

    def pair(m):
        cost, et = m["cspace_cost"], m["execution_time"]
        return "failed" if np.isnan(cost) else f"{cost:.4g} {'failed' if np.isnan(et) else f'{et:.4g} s'}"

    return (
        f"RoboTSP {r['cpu_time']:.4g} s {r['cspace_cost']:.4g} {r['execution_time']:.4g} s"
        f" | GLKH 1000 trials {pair(g)} | C-space {pair(c)}"
    )


def _num(v) -> str:
    return f"{'inf':>8}" if v is None or not np.isfinite(v) else f"{v:8.2f}"


def run() -> list[str]:
    limit = float(os.environ.get("ROBOTSP_BENCH_GTSP_LIMIT", "30"))
    panel = airbus_panel()
    cell = default_cell()
    robot = cell.robot
    methods = [
        ("robotsp", {}),
        ("tsp_cspace", {}),
        ("gtsp_lkh", {"time_limit": limit}),
        ("gtsp_pyvrp", {"time_limit": limit}),
        ("exact", {}),
    ]
    lines = [
        f"GTSP time limit {limit:g} s (ROBOTSP_BENCH_GTSP_LIMIT); the paper's subsets; "
        "cost = C-space cost (max_joint_diff); exec = task execution time",
        f"{'n':>4} {'method':<11} {'CPU s':>8} {'cost':>8} {'exec s':>8} {'gap':>8}",
    ]
    for n in SIZES:
        tasks = subset(panel, n, seed=0)
        problem = make_problem(tasks, cell)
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
            note = (
                "stopped by limit, no answer"
                if not sol.solved
                else ("stopped by limit" if sol.info.get("stopped_by_limit") else "")
            )
            rows.append(
                (name, sol.cpu_time, sol.cspace_cost if sol.solved else None, sol.execution_time, note)
            )
            if sol.failures:
                rows[-1] = (*rows[-1][:4], f"{len(sol.failures)} leg(s) not plannable (inf)")
        for name, cpu, cost, et, note in rows:
            if cpu is None:
                lines.append(f"{n:>4} {name:<11} {'-':>8} {'-':>8} {'-':>8} {'':>8} {note[:80]}")
                continue
            gap = (
                "" if exact_cost is None or cost is None else f"{100 * relative_gap(cost, exact_cost):7.2f}%"
            )
            lines.append(f"{n:>4} {name:<11} {_num(cpu)} {_num(cost)} {_num(et)} {gap:>8} {note[:80]}")
        if n in PAPER_SIZES:
            lines.append(f"     paper (Denso VS060): {_paper_line(n)}")
    return lines
