"""Benchmark: Step 1 TSP solvers on the first n Airbus-panel holes (no home node), beside the paper's figures."""
from __future__ import annotations

import numpy as np

from ..tsp import solve_tsp

SIZES = (25, 50, 100, 150, 200, 245)
SOLVERS = ("exact", "two_opt", "rnn", "lkh")
#: Suárez-Ruiz et al. 2018: tour length (m) per n and exact's CPU time (s).
PAPER_COST = {
    "exact": (0.6354, 1.271, 2.5, 3.8, 5.16, 6.231),
    "two_opt": (0.6561, 1.312, 2.604, 3.986, 5.336, 6.429),
    "rnn": (0.7118, 1.393, 2.829, 4.457, 5.868, 7.183),
}
PAPER_EXACT_CPU = (0.0549, 0.611, 14.6, 45.8, 460.0, 1859.0)


def panel_points() -> np.ndarray:
    """The 245 hole positions in the paper's order (from robotsp.tasks when available)."""
    try:
        from ..tasks import airbus_panel
    except ImportError:  # same grid, built here: middle, top and bottom bands of 7 rows, 25 mm pitch
        rows = np.arange(7) * 0.025

        def band(z0, ys, up):
            return [(0.57, y, z) for y in ys for z in (z0 + (rows if up else rows[::-1]))]

        return np.round(np.array(band(0.370, np.linspace(0.225, -0.225, 19), True)
                                 + band(0.570, np.linspace(0.225, 0.050, 8), True)
                                 + band(0.170, np.linspace(-0.050, -0.225, 8), False)), 6)
    return airbus_panel().positions


def run() -> list[str]:
    """Solve every prefix with every solver; return a cost/gap table and a CPU-time table."""
    pts = panel_points()
    res = {(n, s): solve_tsp(pts[:n], solver=s) for n in SIZES for s in SOLVERS}
    cost = ["tour length (m), ours [paper]; gap = cost / exact - 1",
            f"{'n':>4} {'exact':>16} {'proven':>6} {'two_opt':>16} {'gap':>6} {'rnn':>16} {'gap':>6}"
            f" {'lkh':>7} {'gap':>6}"]
    cpu = ["CPU time (s)", f"{'n':>4} {'exact':>8} {'[paper]':>9} {'two_opt':>8} {'rnn':>8} {'lkh':>8}"]
    for k, n in enumerate(SIZES):
        ex = res[n, "exact"].cost

        def col(s):
            r = res[n, s]
            paper = f" [{PAPER_COST[s][k]:.4g}]" if s in PAPER_COST else ""
            return f"{r.cost:.4f}{paper}".rjust(16 if paper else 7)

        def gap(s):
            g = res[n, s].cost / ex - 1
            return f"{0.0 if abs(g) < 1e-9 else 100 * g:5.2f}%"  # ties: equal tours differ by ~1e-16

        cost.append(f"{n:>4} {col('exact')} {'yes' if res[n, 'exact'].optimal else 'NO':>6} "
                    f"{col('two_opt')} {gap('two_opt')} {col('rnn')} {gap('rnn')} {col('lkh')} {gap('lkh')}")
        cpu.append(f"{n:>4} {res[n, 'exact'].cpu_time:8.3f} {PAPER_EXACT_CPU[k]:>9g} "
                   + " ".join(f"{res[n, s].cpu_time:8.3f}" for s in SOLVERS[1:]))
    last = res[SIZES[-1], "exact"]
    summary = (f"exact at {SIZES[-1]} holes: {'proved optimal' if last.optimal else 'NOT proved'} "
               f"({last.cost:.4f} m, bound {last.bound:.4f}) in {last.cpu_time:.2f} s CPU "
               f"(paper: {PAPER_EXACT_CPU[-1]:g} s)")
    return cost + [""] + cpu + ["", summary]
