"""RoboTSP Steps 1–3 (planning, repair, planner-aware sequencing, time parameterisation): CPU time, legs
repaired, rounds of Step 3 and the execution time before and after planner-aware sequencing, on the 245
holes (RoboTSP and RoboTSP+) and the pipe rack; then the execution time against the number of holes."""

from __future__ import annotations

import tempfile
import time
from collections import Counter

import numpy as np

from robotsp import make_problem, paper, solve
from robotsp.bench.cell import pipe_rack
from robotsp.bench.plus import FINE
from robotsp.cell import default_cell, load_cell
from robotsp.experiments import subset
from robotsp.paper import SIZES
from robotsp.robot_registry import DEFAULT_ROBOT
from robotsp.step3 import plan_motion
from robotsp.tasks import airbus_panel, load_tasks

#: RoboTSP+'s work budget here (rounds of its search): the same answer on any machine
PLUS_ROUNDS = 200


def _record(label: str, sol, cpu: float) -> list[str]:
    """Three lines: legs by kind, CPU; what Step 3 did (repairs, rounds, execution time before/after)."""
    kinds = Counter("failed" if leg.kind is None else leg.kind.value for leg in sol.legs)
    r = sol.step3
    before, after = r["execution_time_before"], r["execution_time_after"]
    change = "" if before is None or after is None else f" ({100 * (after / before - 1):+.1f} %)"
    fmt = lambda t: "n/a" if t is None else f"{t:.2f} s"  # noqa: E731
    return [
        f"{label}: {len(sol.order)} targets, Steps 1-3 {cpu:.2f} s CPU incl. IK; legs "
        f"{kinds.get('straight', 0)} straight, {kinds.get('rrt_connect', 0)} RRT-Connect, "
        f"{len(sol.failures)} failed of {len(sol.legs)}",
        f"  step 3: {r['legs_repaired']} legs repaired ({r['step2_reruns']} Step 2 re-runs), targets moved "
        f"{r['targets_moved'] or 'none'}, dropped {r['targets_dropped'] or 'none'}; {r['rounds']} rounds of "
        f"planner-aware Step 2 ({r['planning_rounds']} planning, converged {r['converged']}), "
        f"{r['legs_planned']} legs planned; execution time {fmt(before)} before, {fmt(after)} after{change}",
        "  stages: " + ", ".join(f"{k} {v:.3f} s" for k, v in sol.stage_cpu.items()),
    ]


def _holes() -> tuple[list[str], dict]:
    panel = airbus_panel()
    robot = default_cell()  # the paper's cell
    lines, times = [], {}
    warm = make_problem(panel.first(5), robot)  # loads the kernels and planners' code outside the timings
    plan_motion(solve(None, problem=warm, method="robotsp_plus", rounds=1), warm, seed=0)
    runs = (
        ("robotsp", "robotsp", {}),
        ("robotsp_plus", "robotsp_plus", {"rounds": PLUS_ROUNDS}),
        ("robotsp_plus (time)", "robotsp_plus", {"rounds": PLUS_ROUNDS, "objective": "time"}),
        ("robotsp_plus (time, refined)", "robotsp_plus", FINE),
    )
    for label, method, options in runs:
        t0 = time.process_time()
        problem = make_problem(panel, robot)
        sol = plan_motion(solve(None, problem=problem, method=method, **options), problem, seed=0)
        cpu = time.process_time() - t0
        lines += _record(f"245 holes, pi/4, {method} {options or ''}".rstrip(), sol, cpu)
        times[label] = sol.execution_time
    for label in ("robotsp_plus", "robotsp_plus (time)", "robotsp_plus (time, refined)"):
        if times[label] is not None and times["robotsp"] is not None:
            lines.append(
                f"{label} execution time {100 * (times[label] / times['robotsp'] - 1):+.1f} % against "
                "RoboTSP's (goal <= -15 %)"
            )
    return lines, times


def _pipe_rack() -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        cell_file, tasks_file = pipe_rack(tmp)
        cell, tasks = load_cell(str(cell_file)), load_tasks(str(tasks_file))
        t0 = time.process_time()
        problem = make_problem(tasks, cell, skip_unreachable=True)
        sol = plan_motion(solve(None, problem=problem), problem, seed=0)
        return _record("pipe rack", sol, time.process_time() - t0)


def run() -> list[str]:
    lines, _ = _holes()
    lines += _pipe_rack()
    panel = airbus_panel()
    robot = default_cell()
    ref = paper.comparison().query("method == 'robotsp'").set_index("n")["execution_time"]
    lines.append(f"execution time by number of holes (the paper's subsets and cell; {DEFAULT_ROBOT}):")
    for n in SIZES:
        problem = make_problem(subset(panel, n, seed=0), robot, step_size=np.pi / 4)
        s = plan_motion(solve(None, problem=problem), problem, seed=0)
        et = "inf (incomplete)" if s.execution_time is None else f"{s.execution_time:6.1f} s"
        lines.append(f"  n={n:3d}: {et}  (paper {ref[n]:.1f} s)  CPU {s.cpu_time:.2f} s")
    return lines


if __name__ == "__main__":
    for line in run():
        print(line, flush=True)
