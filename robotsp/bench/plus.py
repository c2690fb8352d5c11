"""RoboTSP+ against RoboTSP and the best GTSP baseline: C-space cost, CPU time, execution time after Step 3.

The GTSP baselines (LKH / PyVRP with 60 s, and the exact optimum where it ran) are read from
data/results/comparison.csv, computed on the same instances: the default robot, the paper's subsets (its
authors' draw; 10 holes: seed 0), π/4, the max-joint-diff metric. Run alone with
``python -m robotsp.bench.plus``."""

from __future__ import annotations

import time

import numpy as np

from robotsp.cell import default_cell
from robotsp.experiments import subset
from robotsp.gtsp.search import warm_up
from robotsp.methods import solve
from robotsp.paper import SIZES as PAPER_SIZES
from robotsp.problem import make_problem
from robotsp.results import load_results
from robotsp.robot_registry import DEFAULT_ROBOT
from robotsp.step3 import plan_motion
from robotsp.tasks import airbus_panel

SIZES = (10,) + PAPER_SIZES
#: the robot of the committed comparison results
ROBOT = DEFAULT_ROBOT
ROUNDS = 200  # robotsp_plus's work budget: rounds of its search (the same answer on any machine)
#: robotsp_plus for execution time: fewer rounds of the search on the straight-line durations, then the
#: free-DoF angles refined over three levels (the goal: >= 15 % below RoboTSP in <= 5 s CPU for Steps 1-3)
FINE = {"rounds": 50, "objective": "time", "refine": 3}


def _baselines() -> dict[int, tuple[str, float, float | None]]:
    """n -> (best GTSP method, its C-space cost, the exact optimum or None) from comparison.csv."""
    df = load_results("comparison")
    out = {}
    for n, g in df.groupby("n"):
        gtsp = g[g.method.str.startswith("gtsp_") & g.solved & np.isfinite(g.cspace_cost)]
        exact = g[(g.method == "exact") & g.solved]
        best = gtsp.loc[gtsp.cspace_cost.idxmin()] if len(gtsp) else None
        out[int(n)] = (
            best.method if best is not None else "-",
            float(best.cspace_cost) if best is not None else float("nan"),
            float(exact.cspace_cost.iloc[0]) if len(exact) else None,
        )
    return out


def _method_cpu(sol) -> float:
    """CPU of a method's own stages (the configurations' IK is the problem's, shared by all methods)."""
    return float(sum(v for k, v in sol.stage_cpu.items() if k != "ik"))


def _exec(sol) -> str:
    return "inf" if sol.execution_time is None else f"{sol.execution_time:6.2f}"


def _step3(sol) -> str:
    r = sol.step3
    b, a = r["execution_time_before"], r["execution_time_after"]
    times = "n/a" if b is None or a is None else f"{b:.2f} -> {a:.2f}"
    return f"{r['legs_repaired']} repaired, {r['rounds']} rounds, {times}"


def run() -> list[str]:
    base = _baselines()
    panel = airbus_panel()
    robot = default_cell(ROBOT)  # the paper's cell
    t0 = time.process_time()
    warm = warm_up()
    first = time.process_time() - t0
    solve(None, problem=make_problem(subset(panel, 10, seed=0), robot))  # first calls of Steps 1-2 unmeasured
    header = (
        f"{'n':>4} {'robotsp':>8} {'plus':>8} {'vs rtsp':>8} {'best GTSP':>20} {'plus/GTSP':>9} "
        f"{'exact':>7} {'cpu rtsp':>8} {'cpu plus':>8} {'exec rtsp':>9} {'exec plus':>9} "
        f"{'exec diff':>9} {'exec time':>9} {'time diff':>9} {'exec fine':>9} {'fine diff':>9} "
        f"{'cpu 1-3':>7} {'time 1-3':>8} {'fine 1-3':>8}"
    )
    title = (
        f"{ROBOT}, pi/4, max_joint_diff, the paper's subsets; robotsp_plus {ROUNDS} rounds; "
        "goals: cost <= best GTSP at every n, within 1 % of exact at 10, <= 21.2 at 245"
    )
    compiled = (
        f"kernel's first call in this process: {first:.2f} s CPU (of which {warm:.2f} s compiling or "
        "loading numba's cache), in no figure below"
    )
    legend = (
        "cost = C-space cost; cpu = the method's CPU s without IK; "
        "exec = task execution time after Step 3 (s); exec time = robotsp_plus with objective='time' (its "
        "search on the straight-line durations); exec fine = robotsp_plus with "
        + ", ".join(f"{k}={v!r}" for k, v in FINE.items())
        + " (free-DoF angles refined between the step's); cpu 1-3 = CPU s of Steps 1-3 with IK (plus, plus "
        "time, plus fine); "
        "step 3 = legs repaired, rounds, exec before -> after planner-aware sequencing"
    )
    lines = [title, compiled, legend, header]
    curve = None
    for n in SIZES:
        problem = make_problem(subset(panel, n, seed=0), robot)
        r = solve(None, problem=problem)
        p = solve(None, problem=problem, method="robotsp_plus", seed=0, rounds=ROUNDS)
        q = solve(None, problem=problem, method="robotsp_plus", seed=0, rounds=ROUNDS, objective="time")
        f = solve(None, problem=problem, method="robotsp_plus", seed=0, **FINE)
        cpu_r, cpu_p = _method_cpu(r), _method_cpu(p)
        r, p, q, f = (plan_motion(x, problem, seed=0) for x in (r, p, q, f))
        name, gcost, exact = base.get(n, ("-", float("nan"), None))
        diff, tdiff, fdiff = (
            ""
            if r.execution_time is None or x.execution_time is None
            else f"{100 * (x.execution_time / r.execution_time - 1):+8.1f}%"
            for x in (p, q, f)
        )
        lines.append(
            f"{n:>4} {r.cspace_cost:8.3f} {p.cspace_cost:8.3f} "
            f"{100 * (p.cspace_cost / r.cspace_cost - 1):+7.1f}% {name:>11} {gcost:8.3f} "
            f"{p.cspace_cost / gcost:9.3f} {'-' if exact is None else f'{exact:.3f}':>7} "
            f"{cpu_r:8.3f} {cpu_p:8.3f} {_exec(r):>9} {_exec(p):>9} {diff:>9} {_exec(q):>9} {tdiff:>9} "
            f"{_exec(f):>9} {fdiff:>9} {p.cpu_time:7.2f} {q.cpu_time:8.2f} {f.cpu_time:8.2f}  "
            f"step 3: {_step3(r)} | {_step3(p)}"
        )
        curve = p.info["anytime"]
    lines.append(
        f"anytime, {SIZES[-1]} holes (CPU s since the search began, best cost): "
        + ", ".join(f"({t:.2f}, {c:.2f})" for t, c in curve)
    )
    return lines


if __name__ == "__main__":
    for line in run():
        print(line, flush=True)
