"""solve a task sequencing problem and write the solution as JSON

The whole pipeline on the targets and arm the options name: Step 1 (the task-space tour), Step 2 (the best
configuration per target), Step 3 (collision-free, time-optimal legs); a summary on stdout, the JSON and
the trajectory where asked. Exit 0 = complete, 1 = incomplete, 2 = bad input.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ..errors import InputError
from .common import (
    EXIT_COMPLETE,
    EXIT_INCOMPLETE,
    _add_robot_options,
    _add_task_options,
    _emit,
    _files_line,
    _inputs,
    _say,
)

#: stages of Solution.stage_cpu that are Step 3 (planning and time parametrisation)
STEP3_STAGES = ("plan", "timeparam")


def add_arguments(s: argparse.ArgumentParser) -> None:
    """Its options: the targets, the arm, the method, Step 3 and the outputs."""
    _add_task_options(s)
    _add_robot_options(s)
    _add_sequencing_options(s)
    _add_step3_options(s)
    _add_output_options(s)
    _add_method_flags(s)


def _add_sequencing_options(s) -> None:
    """Steps 1-2: the method, its discretisation, solver, limits and metric."""
    from ..methods import METHODS
    from ..metrics import METRICS
    from ..tsp import TSP_SOLVERS

    s.add_argument("--method", default="robotsp", help=f"one of {', '.join(METHODS.names())}")
    s.add_argument(
        "--step-size",
        type=float,
        default=45.0,
        metavar="DEG",
        help="free-DoF discretisation step, in degrees (robotsp.solve's step_size is in radians)",
    )
    s.add_argument(
        "--tsp",
        default=None,
        help=f"Step 1 solver of robotsp and tsp_cspace (default two_opt): {', '.join(TSP_SOLVERS.names())}",
    )
    s.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="S",
        help="the method's time limit: Step 1's solver (robotsp, tsp_cspace; default none), "
        "the GTSP solver's wall clock (gtsp_*, exact; default 60 s), the CPU budget of Steps 1-2 and the "
        "search (robotsp_plus; default 2 s)",
    )
    s.add_argument(
        "--rounds",
        type=int,
        default=None,
        metavar="N",
        help="robotsp_plus: stop after N rounds of the search (deterministic for a seed)",
    )
    s.add_argument("--metric", default="max_joint_diff", help=f"one of {', '.join(METRICS.names())}")
    s.add_argument("--skip-unreachable", action="store_true", help="drop targets with no valid configuration")


def _add_step3_options(s) -> None:
    """Step 3: whether to plan, the planner's budget per leg, the sampled trajectory."""
    from ..planning import RRT_ITERATIONS

    s.add_argument(
        "--no-plan",
        action="store_true",
        help="skip Step 3 (trajectories); --show/--html then animate a stand-in motion",
    )
    s.add_argument(
        "--plan-iterations",
        type=int,
        default=RRT_ITERATIONS,
        metavar="N",
        help=f"RRT-Connect iterations per leg (default {RRT_ITERATIONS}): the same answer on any machine",
    )
    s.add_argument(
        "--plan-time",
        type=float,
        default=None,
        metavar="S",
        help="an extra wall-clock cap per leg (s; default none): when it strikes, the answer depends on the "
        "machine",
    )
    s.add_argument(
        "--trajectory",
        metavar="FILE",
        help="write the sampled trajectory here: .csv (what check reads), .yaml (a ROS 2 "
        "trajectory_msgs/JointTrajectory) or .mcap (that message in an MCAP file)",
    )
    s.add_argument("--dt", type=float, default=0.005, help="trajectory sampling step (s)")


def _add_output_options(s) -> None:
    """What ``solve`` writes and shows, and whether an incomplete answer fails."""
    s.add_argument("--out", metavar="FILE.json", help="write the solution's JSON here (- for stdout)")
    s.add_argument("--quiet", action="store_true", help="print no summary and no progress")
    s.add_argument(
        "--allow-incomplete",
        action="store_true",
        help="exit 0 even when the answer is incomplete (it is still reported on stderr)",
    )
    s.add_argument(
        "--show",
        action="store_true",
        help="serve the animated solution in a meshcat viewer on localhost (print its URL; Ctrl-C stops)",
    )
    s.add_argument("--html", metavar="FILE", help="write the animated solution as a self-contained HTML page")


def solve_summary(sol, files: list[str]) -> list[str]:
    """At most 6 lines: targets, C-space cost, execution time, CPU time (Steps 1-2 and 3), files written."""
    n = 0 if sol.order is None else len(sol.order)
    step = "" if sol.step_size is None else f", step {np.degrees(sol.step_size):g}°"
    lines = [f"{sol.method}: {n} targets visited, {sol.status.value}{step}"]
    if sol.skipped:
        lines[0] += f", {len(sol.skipped)} unreachable skipped"
    cost = "n/a" if not np.isfinite(sol.cspace_cost) else f"{sol.cspace_cost:.4f}"
    lines.append(f"C-space cost    {cost} ({sol.metric})")
    if sol.execution_time is not None:
        lines.append(f"execution time  {sol.execution_time:.2f} s")
    else:
        why = "Step 3 not run (--no-plan)" if sol.legs is None else f"{len(sol.failures)} leg(s) not planned"
        lines.append(f"execution time  n/a: {why}")
    step3 = sum(v for k, v in sol.stage_cpu.items() if k in STEP3_STAGES)
    steps12 = sol.cpu_time - step3
    lines.append(f"CPU             {sol.cpu_time:.2f} s (Steps 1-2 {steps12:.2f} s, Step 3 {step3:.2f} s)")
    lines.append(_files_line(files))
    return lines


def _method_options(args, method) -> dict:
    """The method options the user gave (None = not given, so the method's own default applies), for
    ``solve`` to refuse by name those ``method`` does not take; the seed (always set) only where taken."""
    from ..methods import METHODS, option_names

    names = dict.fromkeys(k for m in METHODS.values() for k in option_names(m))
    given = {k: getattr(args, k) for k in names if getattr(args, k, None) is not None}
    if "seed" not in option_names(method):
        given.pop("seed", None)
    return given


def _auto(text: str):
    """An option value of no declared type: an int, else a float, else the text."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _add_method_flags(s) -> None:
    """A flag for every keyword-only option a registered method declares and no flag above covers."""
    import inspect

    from ..methods import METHODS

    taken = {a.dest for a in s._actions}
    for m in METHODS.values():
        for p in inspect.signature(m.solve).parameters.values():
            if p.kind is not inspect.Parameter.KEYWORD_ONLY or p.name in taken:
                continue
            taken.add(p.name)
            flag, d = "--" + p.name.replace("_", "-"), p.default
            users = [x.name for x in METHODS.values() if p.name in inspect.signature(x.solve).parameters]
            what = f"option {p.name} of {', '.join(users)} (default {d!r})"
            if isinstance(d, bool):
                s.add_argument(flag, action="store_true", default=None, help=what)
            else:
                kind = type(d) if isinstance(d, (int, float, str)) else _auto
                s.add_argument(flag, type=kind, default=None, help=what)


def run(args) -> int:
    from ..methods import METHODS, solve
    from ..metrics import METRICS

    METRICS.get(args.metric)
    METHODS.get(args.method)
    if args.no_plan and args.trajectory:
        raise InputError("--trajectory needs Step 3: drop --no-plan")
    outputs = {}
    if args.trajectory:
        from ..trajectory_files import TrajectoryFormat

        TrajectoryFormat.of(args.trajectory)
    cell, tasks = _inputs(args, ("out", "trajectory", "html"))
    robot = cell.robot
    from ..problem import make_problem

    problem = make_problem(tasks, robot, step_size=np.radians(args.step_size), metric=args.metric,
                           skip_unreachable=args.skip_unreachable)  # fmt: skip
    sol = solve(tasks, problem=problem, method=args.method, **_method_options(args, METHODS.get(args.method)))
    if not args.no_plan:
        from ..planning import PlanBudget
        from ..step3 import Step3Options, plan_motion

        budget = PlanBudget(iterations=args.plan_iterations, time_limit=args.plan_time)
        step3 = Step3Options(budget=budget, skip_unreachable=args.skip_unreachable)
        sol = plan_motion(sol, problem, seed=args.seed, options=step3)
        if args.trajectory and (sol.complete or (args.allow_incomplete and sol.solved and sol.trajectories)):
            from ..trajectory_files import sample, trajectory_file

            samples = sample(sol, robot.joint_names, args.dt, partial=args.allow_incomplete)
            outputs[Path(args.trajectory)] = trajectory_file(args.trajectory, samples)
    if args.html:
        from .. import viz

        outputs[Path(args.html)] = viz.page(sol, robot, tasks)
    files = _emit(outputs, args.out, sol.to_dict())
    _say(args, solve_summary(sol, files))
    code = _report(sol, args, tasks, robot)
    if args.show:
        from .. import viz

        viz.serve(sol, robot, tasks, block=True)
    return code


def _report(sol, args, tasks, robot) -> int:
    """One line on stderr for skipped targets and for an incomplete answer; the exit code."""
    problems = []
    if not sol.solved:
        problems.append(f"{sol.method} stopped without an answer")
    elif sol.failures:
        missing = ", ".join(f"{g.start} -> {g.end}" for g in sol.failures[:10])
        more = " …" if len(sol.failures) > 10 else ""
        problems.append(f"{len(sol.failures)} leg(s) could not be planned: {missing}{more}")
    if problems and args.trajectory and not sol.complete:
        written = args.allow_incomplete and sol.solved and any(t is not None for t in sol.trajectories)
        problems.append(
            f"the planned legs only written to {args.trajectory}"
            if written
            else f"no trajectory written to {args.trajectory}"
        )
    if sol.skipped:
        from ..layers import candidates
        from ..reachability import describe

        step = np.radians(args.step_size)
        why = describe(tasks, robot, sol.skipped, lambda t: candidates(t, robot, step))
        skipped = f"{len(sol.skipped)} unreachable target(s): {why}"
        print(f"robotsp: warning: skipped {skipped}", file=sys.stderr)
    if not problems:
        return EXIT_COMPLETE
    print(
        f"robotsp: {'warning' if args.allow_incomplete else 'incomplete'}: {'; '.join(problems)}",
        file=sys.stderr,
    )
    return EXIT_COMPLETE if args.allow_incomplete else EXIT_INCOMPLETE
