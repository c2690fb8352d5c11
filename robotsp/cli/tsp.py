"""solve the task-space TSP alone (Step 1)

The task-space tour from the arm's home through the targets (or over the targets only, --no-home), a
summary on stdout and the tour's JSON where asked (--out).
"""

from __future__ import annotations

import argparse

import numpy as np

from .common import EXIT_COMPLETE, _add_robot_options, _add_task_options, _emit, _files_line, _inputs, _say


def add_arguments(t: argparse.ArgumentParser) -> None:
    """Its options: the targets, the solver, the arm whose home starts the tour, the output."""
    from ..tsp import TSP_SOLVERS

    _add_task_options(t)
    t.add_argument("--solver", default="two_opt", help=f"one of {', '.join(TSP_SOLVERS.names())}")
    _add_robot_options(t, "the arm whose home is the tour's start")
    t.add_argument(
        "--no-home", action="store_true", help="tour over the targets only (as the paper's Fig. 3)"
    )
    t.add_argument("--time-limit", type=float, default=None, help="time limit for the exact solver (s)")
    t.add_argument("--out", metavar="FILE.json", help="write the tour's JSON here (- for stdout)")
    t.add_argument("--quiet", action="store_true", help="print no summary")


def run(args) -> int:
    from ..tsp import TSP_SOLVERS, solve_tsp

    TSP_SOLVERS.get(args.solver)
    cell, tasks = _inputs(args, ("out",))
    robot = cell.robot
    if args.no_home:
        pts = tasks.tool_positions
    else:
        pts = np.vstack([robot.tool_pose(robot.home)[:3, 3], tasks.tool_positions])
    tour = solve_tsp(pts, solver=args.solver, start=0, seed=args.seed, time_limit=args.time_limit)
    nodes = np.asarray(tour.tour, int)
    visit = tasks.indices[nodes] if args.no_home else tasks.indices[nodes[1:] - 1]
    files = _emit(
        {},
        args.out,
        {
            "tour": [int(i) for i in visit],
            "home": not args.no_home,
            "cost": tour.cost,
            "optimal": tour.optimal,
            "bound": tour.bound,
            "gap": tour.gap,
            "solver": tour.solver,
            "cpu_time": tour.cpu_time,
        },
    )
    proof = "optimal" if tour.optimal else "no optimality proof"
    if not tour.optimal and tour.gap is not None and np.isfinite(tour.gap):
        proof = f"within {100 * tour.gap:.2f} % of optimal"
    start = "" if args.no_home else " and home"
    _say(args, [
        f"{tour.solver}: tour of {len(visit)} targets{start}, {tour.cost:.4f} m ({proof})",
        f"CPU             {tour.cpu_time:.2f} s",
        _files_line(files),
    ])  # fmt: skip
    return EXIT_COMPLETE
