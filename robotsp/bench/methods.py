"""Every method at π/4 under work budgets, Step 3 by ``plan_motion``: CPU time, C-space cost, execution time
and gap to exact where exact ran; the paper's numbers below each size."""

from __future__ import annotations

import numpy as np

from robotsp import paper
from robotsp.experiments import comparison_benchmark
from robotsp.paper import SIZES as PAPER_SIZES

SIZES = (8,) + PAPER_SIZES
#: the comparison notebook's work budgets: LKH trials (up to 50 targets), PyVRP iterations, RoboTSP+ rounds
LKH_TRIALS, LKH_MAX_TARGETS, PYVRP_ITERATIONS, PLUS_ROUNDS = 100, 50, 5000, 200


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
    df = comparison_benchmark(
        SIZES,
        ("robotsp", "robotsp_plus", "tsp_cspace", "gtsp_lkh", "gtsp_pyvrp", "exact"),
        gtsp_time_limit=None,
        lkh_trials=(LKH_TRIALS,),
        lkh_trials_max_targets=LKH_MAX_TARGETS,
        pyvrp_iterations=(PYVRP_ITERATIONS,),
        plus_rounds=PLUS_ROUNDS,
        progress=False,
    )
    lines = [
        f"work budgets: LKH {LKH_TRIALS} trials (n <= {LKH_MAX_TARGETS}), "
        f"PyVRP {PYVRP_ITERATIONS} iterations, RoboTSP+ {PLUS_ROUNDS} rounds; the paper's subsets; "
        "cost = C-space cost (max_joint_diff); exec = task execution time after Step 3",
        f"{'n':>4} {'method':<16} {'CPU s':>8} {'cost':>8} {'exec s':>8} {'gap':>8}",
    ]
    for n, rows in df.groupby("n", sort=True):
        for r in rows.itertuples():
            gap = "" if not np.isfinite(r.gap) else f"{100 * r.gap:7.2f}%"
            note = f"{r.failures} leg(s) not planned" if r.failures else ("" if r.solved else "no answer")
            lines.append(
                f"{n:>4} {r.method:<16} {_num(r.cpu_time)} {_num(r.cspace_cost)} {_num(r.execution_time)}"
                f" {gap:>8} {note}"
            )
        if n in PAPER_SIZES:
            lines.append(f"     paper (Denso VS060): {_paper_line(n)}")
    return lines
