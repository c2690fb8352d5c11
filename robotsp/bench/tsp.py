"""Benchmark: Step 1 TSP solvers on the first n Airbus-panel holes (no home node), beside the paper's
figures."""

from __future__ import annotations

from .. import paper
from ..paper import SIZES
from ..results import relative_gap
from ..tasks import airbus_panel
from ..tsp import solve_tsp

SOLVERS = ("exact", "two_opt", "rnn", "lkh")


def run() -> list[str]:
    """Solve every prefix with every solver; return a cost/gap table and a CPU-time table."""
    pts = airbus_panel().positions  # the paper's order: the benchmark takes the first n
    ref = paper.tsp_solvers().set_index(["solver", "n"])
    res = {(n, s): solve_tsp(pts[:n], solver=s) for n in SIZES for s in SOLVERS}
    cost = [
        "tour length (m), ours [paper]; gap = cost / exact - 1",
        f"{'n':>4} {'exact':>16} {'proven':>6} {'two_opt':>16} {'gap':>6} {'rnn':>16} {'gap':>6}"
        f" {'lkh':>7} {'gap':>6}",
    ]
    cpu = ["CPU time (s)", f"{'n':>4} {'exact':>8} {'[paper]':>9} {'two_opt':>8} {'rnn':>8} {'lkh':>8}"]
    for n in SIZES:
        ex = res[n, "exact"].cost

        def col(s, n=n):
            r = res[n, s]
            paper = f" [{ref.at[(s, n), 'cost']:.4g}]" if (s, n) in ref.index else ""
            return f"{r.cost:.4f}{paper}".rjust(16 if paper else 7)

        def gap(s, n=n, ex=ex):
            return f"{100 * relative_gap(res[n, s].cost, ex):5.2f}%"

        cost.append(
            f"{n:>4} {col('exact')} {'yes' if res[n, 'exact'].optimal else 'NO':>6} "
            f"{col('two_opt')} {gap('two_opt')} {col('rnn')} {gap('rnn')} {col('lkh')} {gap('lkh')}"
        )
        cpu.append(
            f"{n:>4} {res[n, 'exact'].cpu_time:8.3f} {ref.at[('exact', n), 'cpu_time']:>9.4g} "
            + " ".join(f"{res[n, s].cpu_time:8.3f}" for s in SOLVERS[1:])
        )
    last = res[SIZES[-1], "exact"]
    summary = (
        f"exact at {SIZES[-1]} holes: {'proved optimal' if last.optimal else 'NOT proved'} "
        f"({last.cost:.4f} m, bound {last.bound:.4f}) in {last.cpu_time:.2f} s CPU "
        f"(paper: {ref.at[('exact', SIZES[-1]), 'cpu_time']:.4g} s)"
    )
    return cost + [""] + cpu + ["", summary]
