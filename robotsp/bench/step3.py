"""RoboTSP Steps 1–3 (planning + time parameterisation): CPU time and task execution time vs number of
holes."""

from __future__ import annotations

import time
from collections import Counter

import numpy as np

from robotsp import make_problem, solve
from robotsp.execution import execute
from robotsp.experiments import subset
from robotsp.paper import COMPARISON, SIZES
from robotsp.robot import load_robot
from robotsp.robots import DEFAULT_ROBOT
from robotsp.scene import default_scene
from robotsp.tasks import airbus_panel

PAPER_EXECUTION = COMPARISON["robotsp"]["execution_time"]  # s, Denso VS060


def run() -> list[str]:
    panel = airbus_panel()
    robot = load_robot(DEFAULT_ROBOT, default_scene(panel))
    t0 = time.process_time()
    sol = execute(solve(panel, robot, step_size=np.pi / 4), robot, seed=0)
    total = time.process_time() - t0
    kinds = Counter("failed" if leg.kind is None else leg.kind.value for leg in sol.legs)
    ct = sol.stage_cpu
    lines = [
        f"245 holes, pi/4: Steps 1-3 {total:.2f} s CPU incl. IK (goal <= 10 s; paper 22 s, i7 + OpenRAVE)",
        "  stages: " + ", ".join(f"{k} {v:.3f} s" for k, v in ct.items()),
        f"  legs: {kinds.get('straight', 0)} straight, {kinds.get('rrt_connect', 0)} RRT-Connect, "
        f"{len(sol.failures)} failed of {len(sol.legs)} "
        f"({100 * kinds.get('straight', 0) / len(sol.legs):.1f} % straight)",
        f"execution time by number of holes (random subsets, seed 0; ours {DEFAULT_ROBOT}, paper VS060):",
    ]
    for n, paper in zip(SIZES, PAPER_EXECUTION):
        tasks = subset(panel, n, seed=0)
        s = execute(solve(tasks, problem=make_problem(tasks, robot)), robot, seed=0)
        et = "inf (incomplete)" if s.execution_time is None else f"{s.execution_time:6.1f} s"
        lines.append(f"  n={n:3d}: {et}  (paper {paper} s)  CPU {s.cpu_time:.2f} s")
    return lines
