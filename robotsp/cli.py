"""Command line: ``robotsp solve`` (the whole pipeline) and ``robotsp tsp`` (Step 1 alone), a short summary on
stdout and the JSON where asked (``--out FILE``, ``--out -``); ``robotsp viz`` (a saved solution as a static
page and a still); ``robotsp check`` (an independent verdict on a solution and its trajectory). The cell is
``--cell`` (a file or a shipped cell), else the default cell with the arm of the robot options.

Exit codes: 0 = a complete answer; 1 = incomplete (legs not planned, a method stopped without an answer,
an output that could not be made, out of memory) unless ``--allow-incomplete``; 2 = bad input; 130 =
interrupted (Ctrl-C). Every failure prints one line on stderr.

Outputs (``--out``, ``--trajectory``, ``--html``, ``--png``) must be non-empty paths, none the same file as
an input or as another output (symlinks followed); an output that is a symlink is written through (the
file it points to is replaced); files get the user's umask."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .errors import InputError, RobotspError, shown

EXIT_COMPLETE, EXIT_INCOMPLETE, EXIT_BAD_INPUT = 0, 1, 2
#: the shell's code for a run stopped by Ctrl-C (128 + SIGINT)
EXIT_INTERRUPTED = 130
#: largest trajectory sampling step (s) and animation frame rate (1/s)
MAX_DT, MAX_FPS = 1.0, 240.0
#: stages of Solution.stage_cpu that are Step 3 (planning and time parametrisation)
STEP3_STAGES = ("plan", "timeparam")
#: smallest trajectory sampling step (s): finer steps only multiply the samples
MIN_DT = 1e-4


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad usage in one line."""

    def error(self, message):
        if len(message) > 200:  # argparse quotes the value it refused: never an unbounded one
            message = f"{message[:120]}…{message[-40:]}"
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return v


def _add_task_options(p):
    p.add_argument("--tasks", metavar="CSV", help="task file (x,y,z,dx,dy,dz); default: the Airbus panel")
    p.add_argument(
        "--panel-offset",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        default=None,
        help="translate every target by this offset (metres, base frame)",
    )
    g = p.add_mutually_exclusive_group()
    g.add_argument("--first", type=_positive_int, metavar="N", help="only the first N targets of the file")
    g.add_argument("--sample", type=_positive_int, metavar="N", help="N targets drawn at random (see --seed)")
    g.add_argument(
        "--paper-subset",
        type=_positive_int,
        metavar="N",
        help="the paper's own random subset of N of the 245 holes (N = 25, 50, 100, 150, 200, 245)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (target sample, solvers, planners)")


def check_options(args) -> None:
    """Every numeric option finite and in its range (InputError naming the option), before any work."""
    from .planning import MAX_ITERATIONS, MAX_PLAN_TIME
    from .validate import integer, number, positive, seed

    if hasattr(args, "seed"):
        seed(args.seed, "--seed")
    if getattr(args, "panel_offset", None) is not None:
        for axis, v in zip("XYZ", args.panel_offset):
            number(v, f"--panel-offset {axis}")
    if getattr(args, "time_limit", None) is not None:
        positive(args.time_limit, "--time-limit (s)")
    if args.command == "solve":
        number(args.step_size, "--step-size (degrees)", low=0.0, low_open=True, high=360.0)
    if args.command == "solve":
        if getattr(args, "rounds", None) is not None:
            integer(args.rounds, "--rounds", low=0)
        if args.plan_time is not None:
            number(args.plan_time, "--plan-time (s per leg)", low=0.0, low_open=True, high=MAX_PLAN_TIME)
        if getattr(args, "plan_iterations", None) is not None:
            integer(args.plan_iterations, "--plan-iterations", low=1, high=MAX_ITERATIONS)
        number(args.dt, "--dt (s)", low=MIN_DT, high=MAX_DT)
    if args.command == "viz":
        number(args.fps, "--fps", low=0.0, low_open=True, high=MAX_FPS)
        number(args.at, "--at (fraction of the animation)", low=0.0, high=1.0)


def _add_robot_options(p, help_text: str = "the arm") -> None:
    from .cell import DEFAULT_CELL
    from .robots import DEFAULT_ROBOT

    p.add_argument(
        "--cell",
        metavar="CELL",
        help=f"the workcell: a YAML cell file, or a shipped cell's name (default {DEFAULT_CELL}); "
        "it names the robot, so it goes without the options below",
    )
    p.add_argument(
        "--robot",
        default=None,
        metavar="NAME",
        help=f"{help_text}, in the default cell: a registered robot (default {DEFAULT_ROBOT}; "
        "--robot help lists them)",
    )
    p.add_argument("--urdf", metavar="FILE", help="an arm that is not registered: its URDF (needs --flange)")
    p.add_argument("--flange", metavar="FRAME", help="with --urdf: the frame the tool is bolted to")
    p.add_argument(
        "--srdf", metavar="FILE", help="with --urdf: the SRDF listing link pairs that never collide"
    )
    p.add_argument(
        "--package-dir",
        metavar="DIR",
        action="append",
        default=[],
        help="with --urdf: a folder package:// URIs resolve against (repeatable)",
    )


_ROBOT_OPTIONS = ("robot", "urdf", "flange", "srdf", "package_dir")


def _cell(args):
    """The cell the options name: --cell (a file or a shipped cell), else the default cell, with the arm of
    --robot NAME or --urdf FILE --flange FRAME ... in it when given."""
    from .cell import default_cell, load_cell

    given = [f"--{o.replace('_', '-')}" for o in _ROBOT_OPTIONS if getattr(args, o, None)]
    if getattr(args, "cell", None) is not None:
        if given:
            raise InputError(f"--cell names its robot: drop {', '.join(given)}")
        return load_cell(args.cell)
    if args.urdf is None:
        for opt in ("flange", "srdf"):
            if getattr(args, opt):
                raise InputError(f"--{opt} goes with --urdf FILE")
        if args.package_dir:
            raise InputError("--package-dir goes with --urdf FILE")
        return default_cell(args.robot)
    if args.robot is not None:
        raise InputError("give either --robot NAME or --urdf FILE, not both")
    if args.flange is None:
        raise InputError("a robot from a URDF needs its flange frame (--flange FRAME)")
    return default_cell(urdf=args.urdf, flange=args.flange, srdf=args.srdf, package_dirs=args.package_dir)


def _robot_list() -> str:
    from .robots import DEFAULT_ROBOT, ROBOTS

    return (
        "\n".join(
            f"{n:<12} {ROBOTS.get(n).summary}{' (default)' if n == DEFAULT_ROBOT else ''}" for n in ROBOTS
        )
        + "\n"
    )


def _load(args, cell):
    """The targets the options name, as the cell works them (its standoff and free DoF)."""
    from .tasks import load_tasks

    tasks = cell.targets(load_tasks(args.tasks))
    if args.panel_offset is not None:
        tasks = tasks.moved(args.panel_offset)
    if args.first:
        tasks = tasks.first(args.first)
    elif args.sample:
        tasks = tasks.sample(args.sample, args.seed)
    elif args.paper_subset:
        from .paper import SIZES, subset

        if len(tasks) != SIZES[-1]:
            raise InputError(
                f"--paper-subset: the paper's subsets are of its {SIZES[-1]} holes; the task file has "
                f"{len(tasks)} targets"
            )
        tasks = tasks.subset(subset(args.paper_subset))
    return tasks


def _check_outputs(args, options, cell) -> None:
    """The outputs the options name: not empty, not an input (task, cell, URDF, SRDF file), not each other."""
    from .files import check_outputs

    desc = cell.robot.description
    inputs = [getattr(args, "tasks", None), cell.path, desc.urdf_path, desc.srdf_path]
    given = {f"--{o}": getattr(args, o, None) for o in options}
    check_outputs({o: (None if v == "-" else v) for o, v in given.items()}, inputs)  # "-": stdout


def _json(payload: dict) -> str:
    return json.dumps(payload, indent=1) + "\n"


def _emit(outputs: dict, out: str | None, payload: dict) -> list[str]:
    """Write the JSON to ``out`` (``-``: stdout) with the other outputs, all or nothing; the files written."""
    from .files import write_all

    if out and out != "-":
        outputs = {Path(out): _json(payload), **outputs}
    write_all(outputs)
    if out == "-":
        sys.stdout.write(_json(payload))
    return [str(p) for p in outputs]


def _say(args, lines: list[str]) -> None:
    """The summary for people: on stdout, or on stderr when stdout carries the JSON (``--out -``)."""
    if not args.quiet:
        stream = sys.stderr if args.out == "-" else sys.stdout
        stream.write("".join(f"{ln}\n" for ln in lines))


def _files_line(files: list[str]) -> str:
    return f"files           {', '.join(files) if files else 'none (--out FILE.json writes the JSON)'}"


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


def cmd_tsp(args) -> int:
    from .tsp import TSP_SOLVERS, solve_tsp

    TSP_SOLVERS.get(args.solver)
    cell = _cell(args)
    _check_outputs(args, ("out",), cell)
    robot = cell.robot
    tasks = _load(args, cell)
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


def _method_options(args, method) -> dict:
    """The method options the user gave (None = not given, so the method's own default applies), for
    ``solve`` to refuse by name those ``method`` does not take; the seed (always set) only where taken."""
    from .methods import METHODS, option_names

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

    from .methods import METHODS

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


def cmd_solve(args) -> int:
    from .methods import METHODS, solve
    from .metrics import METRICS

    METRICS.get(args.metric)
    METHODS.get(args.method)
    if args.no_plan and args.trajectory:
        raise InputError("--trajectory needs Step 3: drop --no-plan")
    outputs = {}
    if args.trajectory:
        from .trajectory_files import TrajectoryFormat

        TrajectoryFormat.of(args.trajectory)
    cell = _cell(args)
    _check_outputs(args, ("out", "trajectory", "html"), cell)
    tasks = _load(args, cell)
    robot = cell.robot
    from .problem import make_problem

    problem = make_problem(tasks, robot, step_size=np.radians(args.step_size), metric=args.metric,
                           skip_unreachable=args.skip_unreachable)  # fmt: skip
    sol = solve(tasks, problem=problem, method=args.method, **_method_options(args, METHODS.get(args.method)))
    if not args.no_plan:
        from .planning import PlanBudget
        from .step3 import Step3Options, plan_motion

        budget = PlanBudget(iterations=args.plan_iterations, time_limit=args.plan_time)
        step3 = Step3Options(budget=budget, skip_unreachable=args.skip_unreachable)
        sol = plan_motion(sol, problem, seed=args.seed, options=step3)
        if args.trajectory and (sol.complete or (args.allow_incomplete and sol.solved and sol.trajectories)):
            from .trajectory_files import sample, trajectory_file

            samples = sample(sol, robot.joint_names, args.dt, partial=args.allow_incomplete)
            outputs[Path(args.trajectory)] = trajectory_file(args.trajectory, samples)
    if args.html:
        from . import viz

        outputs[Path(args.html)] = viz.page(sol, robot, tasks)
    files = _emit(outputs, args.out, sol.to_dict())
    _say(args, solve_summary(sol, files))
    code = _report(sol, args, tasks, robot)
    if args.show:
        from . import viz

        viz.serve(sol, robot, tasks, block=True)
    return code


def _progress(args) -> bool:
    """Progress bars (on stderr) for the long stages: on a terminal, unless --quiet."""
    return not args.quiet and sys.stderr.isatty()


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
        from .ik import candidates
        from .reachability import describe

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


def cmd_viz(args) -> int:
    """Draw a saved solution (its trajectory when given, else a stand-in motion): page, still or both."""
    import tempfile

    from . import viz
    from .check import read_solution, read_trajectory
    from .files import check_outputs, write_all
    from .saved import saved_solution, trajectory_samples

    if args.html is None and args.png is None:
        raise InputError("robotsp viz: give --html [FILE] and/or --png [FILE] (what to write)")
    stem = Path(args.solution).with_suffix("")
    html_path = None if args.html is None else Path(args.html or f"{stem}.html")
    png_path = None if args.png is None else Path(args.png or f"{stem}.png")
    cell = _cell(args)
    desc = cell.robot.description
    check_outputs({"--html": html_path, "--png": png_path},
                  [args.solution, args.trajectory, cell.path, desc.urdf_path, desc.srdf_path])  # fmt: skip
    sol, tasks = saved_solution(read_solution(args.solution), cell.robot, args.solution)
    samples = None
    if args.trajectory:
        samples = trajectory_samples(read_trajectory(args.trajectory), sol, args.trajectory)
    html = viz.page(sol, cell.robot, tasks, fps=args.fps, samples=samples)
    motion = "its trajectory" if samples is not None else "a stand-in motion (no --trajectory)"
    lines = [f"{sol.method}: {len(sol.order)} targets, {cell.robot.name}, animating {motion}"]
    with tempfile.TemporaryDirectory(prefix="robotsp-viz-") as tmp:
        page_path = html_path or Path(tmp) / "page.html"
        write_all({page_path: html})
        if html_path is not None:
            size = f"{len(html) / 1e6:.1f} MB"
            lines.append(f"page            {html_path} ({size}; opens offline in a browser)")
        if png_path is not None:
            from .screenshot import screenshot

            screenshot(page_path, png_path, at=args.at)
            lines.append(f"still           {png_path}")
    if not args.quiet:
        sys.stdout.write("".join(f"{ln}\n" for ln in lines))
    return EXIT_COMPLETE


def cmd_check(args) -> int:
    from .check import check, read_solution, read_trajectory

    solution = read_solution(args.solution)
    samples = read_trajectory(args.trajectory)
    cell = _cell(args)
    report = check(solution, samples, cell, name=args.solution)
    sys.stdout.write(report.text())
    if report.passed:
        return EXIT_COMPLETE
    v = report.violations[0]
    print(
        f"robotsp: check failed: {len(report.violations)} violation(s); first: {v.kind.value}: {v.message}",
        file=sys.stderr,
    )
    return EXIT_INCOMPLETE


def cmd_pairs(args) -> int:
    from .collision_pairs import PairSettings, srdf_text
    from .robot import rederived

    settings = PairSettings(samples=args.samples, seed=args.seed, skip_never=args.skip_never)
    robot = rederived(_cell(args).robot, settings)
    text = srdf_text(robot.name, robot.unchecked, samples=args.samples, seed=args.seed)
    _emit_text(text, args.out)
    return EXIT_COMPLETE


def _emit_text(text: str, out: str | None) -> None:
    from .files import write_all

    if out:
        write_all({Path(out): text})
    else:
        sys.stdout.write(text)


def build_parser() -> argparse.ArgumentParser:
    from .methods import METHODS
    from .metrics import METRICS
    from .planning import RRT_ITERATIONS
    from .tsp import TSP_SOLVERS

    p = _Parser(
        prog="robotsp", description="RoboTSP: robotic task sequencing (order + configurations + motion)."
    )
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    s = sub.add_parser("solve", help="solve a task sequencing problem and write the solution as JSON")
    _add_task_options(s)
    _add_robot_options(s)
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
    _add_method_flags(s)
    s.set_defaults(func=cmd_solve)

    t = sub.add_parser("tsp", help="solve the task-space TSP alone (Step 1)")
    _add_task_options(t)
    t.add_argument("--solver", default="two_opt", help=f"one of {', '.join(TSP_SOLVERS.names())}")
    _add_robot_options(t, "the arm whose home is the tour's start")
    t.add_argument(
        "--no-home", action="store_true", help="tour over the targets only (as the paper's Fig. 3)"
    )
    t.add_argument("--time-limit", type=float, default=None, help="time limit for the exact solver (s)")
    t.add_argument("--out", metavar="FILE.json", help="write the tour's JSON here (- for stdout)")
    t.add_argument("--quiet", action="store_true", help="print no summary")
    t.set_defaults(func=cmd_tsp)

    v = sub.add_parser(
        "viz",
        help="draw a saved solution as a self-contained page and/or a still (no solving)",
        description="Draw a solution saved by `robotsp solve --out` as a self-contained animated page "
        "(--html) and a still of it (--png, headless Chromium: make chromium), without solving again. "
        "Without a FILE, each goes next to the solution (SOLUTION.html, SOLUTION.png).",
    )
    v.add_argument("solution", metavar="SOLUTION.json", help="the solution (robotsp solve --out)")
    v.add_argument("--trajectory", metavar="CSV", help="its trajectory to animate (solve --trajectory)")
    _add_robot_options(v, "the arm the solution was made for")
    v.add_argument("--html", nargs="?", const="", metavar="FILE", help="write the page (or SOLUTION.html)")
    v.add_argument("--png", nargs="?", const="", metavar="FILE", help="write a still (default SOLUTION.png)")
    v.add_argument("--at", type=float, default=0.5, help="the still's moment, as a fraction of the animation")
    v.add_argument("--fps", type=float, default=30.0, help="animation frame rate")
    v.add_argument("--quiet", action="store_true", help="print nothing but errors")
    v.set_defaults(func=cmd_viz)

    c = sub.add_parser(
        "check",
        help="an independent verdict on a solution and its trajectory (collisions, limits, targets, time)",
        description="Check every sample of a trajectory with a collision model of its own (python-fcl "
        "over the meshes): no collision, joint positions, velocities and accelerations within limits, every "
        "target reached in order, the stated execution time. Exit 0 = pass, 1 = a violation, 2 = bad input.",
    )
    c.add_argument("solution", metavar="SOLUTION.json", help="the solution (robotsp solve --out)")
    c.add_argument("trajectory", metavar="TRAJECTORY.csv", help="its trajectory (robotsp solve --trajectory)")
    _add_robot_options(c, "the arm the solution was made for")
    c.set_defaults(func=cmd_check)

    r = sub.add_parser(
        "pairs",
        help="derive the link pairs that need no collision check and write them as an SRDF",
        description="Derive, as MoveIt's Setup Assistant does, the link pairs robotsp leaves unchecked "
        "(adjacent, in contact at home, always in collision over a seeded sample; never in collision with "
        "--skip-never) and write them as an SRDF to read, edit and pass back (--srdf, robot.srdf). A given "
        "SRDF is ignored here.",
    )
    _add_robot_options(r, "the arm whose pairs to derive")
    r.add_argument("--samples", type=_positive_int, default=1000, help="configurations sampled")
    r.add_argument("--seed", type=int, default=0, help="seed of the sample")
    r.add_argument("--skip-never", action="store_true", help="also leave out pairs never in collision")
    r.add_argument("--out", metavar="FILE.srdf", help="write the SRDF here instead of stdout")
    r.set_defaults(func=cmd_pairs)
    return p


def main(argv=None) -> int:
    try:
        return _run(argv)
    except KeyboardInterrupt:
        print("robotsp: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_COMPLETE
    except RecursionError:
        print("robotsp: error: an input is nested too deeply to read", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OverflowError as e:
        print(f"robotsp: error: a number of the input is too large: {shown(str(e))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except MemoryError:
        print(
            "robotsp: error: out of memory; try a coarser --step-size, --dt or fewer targets", file=sys.stderr
        )
        return EXIT_INCOMPLETE


def _run(argv) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "robot", None) == "help":
        sys.stdout.write(_robot_list())
        return EXIT_COMPLETE
    try:
        check_options(args)
        with np.errstate(all="ignore"):  # a numeric fault ends in one InputError line, not warnings around it
            return args.func(args)
    except RobotspError as e:
        print(f"robotsp: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT if isinstance(e, InputError) else EXIT_INCOMPLETE
    except BrokenPipeError:
        return EXIT_COMPLETE
    except OSError as e:
        print(f"robotsp: error: {e.strerror or e}: {e.filename or ''}".rstrip(": "), file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
