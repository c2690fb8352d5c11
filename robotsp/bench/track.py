"""The VS060 on a 2 m track drilling four Airbus panels side by side (980 holes): Steps 1–3 and check."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from robotsp.cell import load_cell
from robotsp.check import check, read_trajectory
from robotsp.execution import execute
from robotsp.paths import data_dir
from robotsp.tasks import load_tasks
from robotsp.trajectory_files import csv_text, sample

from .pipeline import steps12

CELL = "airbus_vs060_track"
TASKS = "airbus_four_panels.csv"


def run(repeats: int = 2) -> list[str]:
    cell = load_cell(CELL)
    tasks = cell.targets(load_tasks(data_dir() / TASKS))
    total, sol = steps12(tasks, cell, repeats)
    ct = sol.stage_cpu
    t0 = time.process_time()
    planned = execute(sol, cell.robot, seed=0)
    plan = time.process_time() - t0
    lines = [
        f"{len(tasks)} holes, track positions every {cell.robot.description.track_step} m: "
        f"{sol.num_configurations} configurations",
        f"ik+filter {ct['ik']:.2f} s, tsp {ct['tsp']:.2f} s, DP {ct['sequence']:.2f} s: "
        f"Steps 1-2 {total:.2f} s CPU (goal <= 10 s)",
    ]
    if not planned.complete:
        return [*lines, f"Step 3: {len(planned.failures)} leg(s) not planned (goal: every leg)"]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "t.csv"
        path.write_text(csv_text(sample(planned, cell.robot.joint_names, 0.005)))
        report = check(planned.to_dict(), read_trajectory(path), cell)
    track = np.asarray(planned.configurations)[:, 0]
    return [
        *lines,
        f"Step 3 {plan:.1f} s CPU, execution time {planned.execution_time:.1f} s, "
        f"track used over [{track.min():.2f}, {track.max():.2f}] m",
        f"robotsp check: {'PASS' if report.passed else 'FAIL'} ({len(report.violations)} violation(s))",
    ]
