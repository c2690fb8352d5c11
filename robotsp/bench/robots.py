"""Every registered arm on the 245 holes at π/4 (IK, collision checks, Steps 1–3); a published URDF."""

from __future__ import annotations

import tempfile
import time
from functools import partial
from pathlib import Path

import numpy as np

from robotsp.bench.published import published_ur5
from robotsp.cell import load_cell
from robotsp.execution import execute
from robotsp.layers import compute_layers
from robotsp.methods import solve
from robotsp.problem import make_problem
from robotsp.robot import load_robot
from robotsp.robot_registry import DEFAULT_ROBOT, ROBOTS
from robotsp.scene import default_scene
from robotsp.tasks import Tasks, airbus_panel

#: one process_time() reading covers at least this long a batch, so per-call times are not clock noise
_MIN_TIMED = 0.2


def _cpu(fn, repeats: int = 3) -> float:
    """Smallest CPU time (s) of ``repeats`` calls of fn, each timed over at least _MIN_TIMED s of calls."""
    best = np.inf
    for _ in range(repeats):
        n, t0 = 0, time.process_time()
        while True:
            fn()
            n += 1
            dt = time.process_time() - t0
            if dt >= _MIN_TIMED:
                break
        best = min(best, dt / n)
    return best


def run() -> list[str]:
    tasks = airbus_panel()
    lines = [f"{'robot':<12} {'configs':>8} {'skipped':>7} {'IK+filter':>10} {'µs/check':>9} "
             f"{'Steps 1-3':>10} {'exec time':>10} {'C-space':>8}"]  # fmt: skip
    for name in ROBOTS:
        robot = load_robot(name, default_scene(tasks))
        t_layers = _cpu(partial(compute_layers, tasks, robot, np.pi / 4, skip_unreachable=True))
        layers = compute_layers(tasks, robot, np.pi / 4, skip_unreachable=True)
        worker = robot.worker()
        Q = layers.configs
        per_check = _cpu(partial(worker.in_collision, Q)) / len(Q)
        t0 = time.process_time()
        problem = make_problem(tasks, robot, skip_unreachable=True)
        sol = execute(solve(tasks, problem=problem), robot, worker=worker)
        total = time.process_time() - t0
        et = "incomplete" if sol.execution_time is None else f"{sol.execution_time:8.1f} s"
        mark = " (default)" if name == DEFAULT_ROBOT else ""
        lines.append(f"{name:<12} {layers.total:>8} {len(layers.skipped):>7} {t_layers:>8.3f} s "
                     f"{1e6 * per_check:>7.1f}  "
                     f"{total:>8.2f} s {et:>10} {sol.cspace_cost:>8.2f}{mark}")  # fmt: skip
    lines.append(
        "goals (denso_vs060): IK + filtering <= 0.3 s, collision <= 50 µs/config, Steps 1-3 <= 2 s CPU"
    )
    return lines + published()


def dense_panel(tasks: Tasks, copies: int = 4, shift: float = 0.006) -> Tasks:
    """The panel's holes and ``copies - 1`` copies of them moved by ``shift`` (m) in the panel's plane:
    ~1,000 targets in the same reach."""
    offsets = [(0.0, 0.0, 0.0), (0.0, shift, 0.0), (0.0, 0.0, shift), (0.0, shift, shift)][:copies]
    moved = [tasks.moved(o) for o in offsets]
    return Tasks(
        np.vstack([t.positions for t in moved]),
        np.vstack([t.directions for t in moved]),
        name=f"{tasks.name}_x{copies}",
    )


def published(repeats: int = 2) -> list[str]:
    """The UR5 as a research cell publishes it (meshes relative to its URDF, no SRDF, a base plate that is
    an ordinary obstacle): Steps 1–2 over ~1,000 targets, pairs derived at load."""
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.process_time()
        cell = load_cell(published_ur5(Path(tmp)))
        load = time.process_time() - t0
        tasks = cell.targets(dense_panel(airbus_panel()))
        best = np.inf
        for _ in range(repeats):
            t0 = time.process_time()
            problem = make_problem(tasks, cell, skip_unreachable=True)
            sol = solve(tasks, problem=problem, tsp="two_opt")
            best = min(best, time.process_time() - t0)
    unchecked = len(cell.robot.unchecked)
    return [
        f"published UR5 (relative meshes, no SRDF, base plate): load + pair derivation {load:.2f} s CPU, "
        f"{unchecked} pairs not checked",
        f"  {len(tasks)} targets ({len(sol.skipped)} unreachable): Steps 1-2 {best:.2f} s CPU (goal <= 5 s), "
        f"C-space cost {sol.cspace_cost:.2f}",
    ]
