"""Command line: ``robotsp solve`` (the whole pipeline) and ``robotsp tsp`` (Step 1 alone), JSON out;
``robotsp viz`` (the animated solution as a static page and a still); ``robotsp check`` (an independent
verdict on a solution and its trajectory). The cell is ``--cell`` (a file or a shipped cell), else the
default cell with the arm of the robot options.

Exit codes: 0 = a complete answer; 1 = incomplete (legs not planned, a method stopped without an answer,
an output that could not be made) unless ``--allow-incomplete``; 2 = bad input. Every failure prints one
line on stderr."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .errors import InputError, RobotspError

EXIT_COMPLETE, EXIT_INCOMPLETE, EXIT_BAD_INPUT = 0, 1, 2
#: largest trajectory sampling step (s) and animation frame rate (1/s)
MAX_DT, MAX_FPS = 1.0, 240.0


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad usage in one line."""

    def error(self, message):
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
    p.add_argument("--seed", type=int, default=0, help="random seed (target sample, solvers, planners)")


def check_options(args) -> None:
    """Every numeric option finite and in its range (InputError naming the option), before any work."""
    from .planning import MAX_PLAN_TIME
    from .validate import integer, number, positive, seed

    if hasattr(args, "seed"):
        seed(args.seed, "--seed")
    if getattr(args, "panel_offset", None) is not None:
        for axis, v in zip("XYZ", args.panel_offset):
            number(v, f"--panel-offset {axis}")
    if getattr(args, "time_limit", None) is not None:
        positive(args.time_limit, "--time-limit (s)")
    if args.command in ("solve", "viz"):
        number(args.step_size, "--step-size (degrees)", low=0.0, low_open=True, high=360.0)
    if args.command == "solve":
        if getattr(args, "rounds", None) is not None:
            integer(args.rounds, "--rounds", low=0)
        number(args.plan_time, "--plan-time (s per leg)", low=0.0, low_open=True, high=MAX_PLAN_TIME)
        number(args.dt, "--dt (s)", low=0.0, low_open=True, high=MAX_DT)
    if args.command == "viz":
        number(args.fps, "--fps", low=0.0, low_open=True, high=MAX_FPS)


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
    return tasks


def _json(payload: dict) -> str:
    return json.dumps(payload, indent=1) + "\n"


def _emit(outputs: dict, out: str | None, payload: dict) -> None:
    """Write the JSON to ``out`` (with the other outputs, all or nothing) or print it."""
    from .files import write_all

    if out:
        outputs = {Path(out): _json(payload), **outputs}
    write_all(outputs)
    if not out:
        sys.stdout.write(_json(payload))


def cmd_tsp(args) -> int:
    from .tsp import TSP_SOLVERS, solve_tsp

    TSP_SOLVERS.get(args.solver)
    cell = _cell(args)
    robot = cell.robot
    tasks = _load(args, cell)
    if args.no_home:
        pts = tasks.tool_positions
    else:
        pts = np.vstack([robot.tool_pose(robot.home)[:3, 3], tasks.tool_positions])
    tour = solve_tsp(pts, solver=args.solver, start=0, seed=args.seed, time_limit=args.time_limit)
    nodes = np.asarray(tour.tour, int)
    visit = tasks.indices[nodes] if args.no_home else tasks.indices[nodes[1:] - 1]
    _emit(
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
    for opt in ("out", "trajectory", "html"):
        if getattr(args, opt):
            from .files import check_writable

            check_writable(getattr(args, opt))
    cell = _cell(args)
    tasks = _load(args, cell)
    robot = cell.robot
    sol = solve(
        tasks,
        robot,
        method=args.method,
        step_size=np.radians(args.step_size),
        metric=args.metric,
        skip_unreachable=args.skip_unreachable,
        **_method_options(args, METHODS.get(args.method)),
    )
    if not args.no_plan:
        from .execution import execute

        sol = execute(sol, robot, seed=args.seed, time_limit=args.plan_time)
        if args.trajectory and sol.complete:
            outputs[Path(args.trajectory)] = sol.trajectory_csv(args.dt)
    if args.html:
        from . import viz

        outputs[Path(args.html)] = viz.page(sol, robot, tasks)
    _emit(outputs, args.out, sol.to_dict())
    code = _report(sol, args)
    if args.show:
        from . import viz

        viz.serve(sol, robot, tasks, block=True)
    return code


def _report(sol, args) -> int:
    """One line on stderr for an incomplete answer (and a summary when the JSON went to a file); the exit
    code."""
    problems = []
    if not sol.solved:
        problems.append(f"{sol.method} stopped without an answer")
    elif sol.failures:
        problems.append(
            f"{len(sol.failures)} leg(s) could not be planned "
            f"(first: {sol.failures[0].start} -> {sol.failures[0].end})"
        )
    if problems and args.trajectory and not sol.complete:
        problems.append(f"no trajectory written to {args.trajectory}")
    if sol.skipped:
        rows = list(sol.skipped)
        print(
            f"robotsp: warning: skipped {len(rows)} unreachable target(s), task file rows {rows[:10]}"
            f"{' …' if len(rows) > 10 else ''}",
            file=sys.stderr,
        )
    if args.out:
        et = sol.execution_time
        cost = "n/a" if not np.isfinite(sol.cspace_cost) else f"{sol.cspace_cost:.4f}"
        n = 0 if sol.order is None else len(sol.order)
        print(
            f"{sol.method}: {n} targets, C-space cost {cost}, execution time "
            f"{'n/a' if et is None else f'{et:.2f} s'}, CPU {sol.cpu_time:.2f} s -> {args.out}",
            file=sys.stderr,
        )
    if not problems:
        return EXIT_COMPLETE
    print(
        f"robotsp: {'warning' if args.allow_incomplete else 'incomplete'}: {'; '.join(problems)}",
        file=sys.stderr,
    )
    return EXIT_COMPLETE if args.allow_incomplete else EXIT_INCOMPLETE


def cmd_viz(args) -> int:
    from . import viz
    from .execution import execute
    from .files import check_writable, write_all
    from .methods import solve

    for path in (args.html, args.png):
        if path:
            check_writable(path)
    cell = _cell(args)
    tasks = _load(args, cell)
    robot = cell.robot
    sol = execute(
        solve(tasks, robot, step_size=np.radians(args.step_size), seed=args.seed), robot, seed=args.seed
    )
    html = viz.page(sol, robot, tasks, fps=args.fps)
    write_all({Path(args.html): html})
    motion = "trajectories" if sol.complete else "stand-in motion"
    print(f"{args.html} ({len(html) / 1e6:.1f} MB, {len(sol.order)} targets, {motion})", file=sys.stderr)
    if args.png:
        from .screenshot import screenshot

        print(screenshot(args.html, args.png), file=sys.stderr)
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


def build_parser() -> argparse.ArgumentParser:
    from .methods import METHODS
    from .metrics import METRICS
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
        "--step-size", type=float, default=45.0, metavar="DEG", help="free-DoF discretisation step"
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
    s.add_argument("--plan-time", type=float, default=2.0, metavar="S", help="planning budget per leg (s)")
    s.add_argument("--trajectory", metavar="CSV", help="write the sampled trajectory here")
    s.add_argument("--dt", type=float, default=0.005, help="trajectory sampling step (s)")
    s.add_argument("--out", metavar="FILE.json", help="write the JSON here instead of stdout")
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
    t.add_argument("--out", metavar="FILE.json", help="write the JSON here instead of stdout")
    t.set_defaults(func=cmd_tsp)

    v = sub.add_parser(
        "viz", help="solve (Steps 1-3), write the animated solution as a static page and a still"
    )
    _add_task_options(v)
    _add_robot_options(v)
    v.add_argument(
        "--step-size", type=float, default=45.0, metavar="DEG", help="free-DoF discretisation step"
    )
    v.add_argument("--html", required=True, metavar="FILE", help="the self-contained HTML page to write")
    v.add_argument("--png", metavar="FILE", help="a still of the page to write (headless Chromium)")
    v.add_argument("--fps", type=float, default=30.0, help="animation frame rate")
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
    return p


def main(argv=None) -> int:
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
