"""What the subcommands share: exit codes, one-line usage errors, the task and robot options, the cell and
targets they name, the checks of every option and output, and how the outputs are written."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..errors import InputError

EXIT_COMPLETE, EXIT_INCOMPLETE, EXIT_BAD_INPUT = 0, 1, 2
#: the shell's code for a run stopped by Ctrl-C (128 + SIGINT)
EXIT_INTERRUPTED = 130
#: largest trajectory sampling step (s) and animation frame rate (1/s)
MAX_DT, MAX_FPS = 1.0, 240.0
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
    from ..planning import MAX_ITERATIONS, MAX_PLAN_TIME
    from ..validate import integer, number, positive, seed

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


def _add_saved_solution(p, help_text: str = "the arm the solution was made for") -> None:
    """The positional SOLUTION.json a subcommand reads (``robotsp solve --out``) and the arm it is for."""
    p.add_argument("solution", metavar="SOLUTION.json", help="the solution (robotsp solve --out)")
    _add_robot_options(p, help_text)


def _add_robot_options(p, help_text: str = "the arm") -> None:
    from ..cell import DEFAULT_CELL
    from ..robot_registry import DEFAULT_ROBOT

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
    from ..cell import default_cell, load_cell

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
    from ..robot_registry import DEFAULT_ROBOT, ROBOTS

    width = max(len(n) for n in ROBOTS)
    return "".join(
        f"{n:<{width}}  {ROBOTS.get(n).summary}{' (default)' if n == DEFAULT_ROBOT else ''}\n" for n in ROBOTS
    )


def _load(args, cell):
    """The targets the options name, as the cell works them (its standoff and free DoF)."""
    from ..tasks import load_tasks

    tasks = cell.targets(load_tasks(args.tasks))
    if args.panel_offset is not None:
        tasks = tasks.moved(args.panel_offset)
    if args.first:
        tasks = tasks.first(args.first)
    elif args.sample:
        tasks = tasks.sample(args.sample, args.seed)
    elif args.paper_subset:
        from ..paper import SIZES, subset

        if len(tasks) != SIZES[-1]:
            raise InputError(
                f"--paper-subset: the paper's subsets are of its {SIZES[-1]} holes; the task file has "
                f"{len(tasks)} targets"
            )
        tasks = tasks.subset(subset(args.paper_subset))
    return tasks


def _check_outputs(args, options, cell) -> None:
    """The outputs the options name: not empty, not an input (task, cell, URDF, SRDF file), not each other."""
    from ..files import check_outputs

    desc = cell.robot.description
    inputs = [getattr(args, "tasks", None), cell.path, desc.urdf_path, desc.srdf_path]
    given = {f"--{o}": getattr(args, o, None) for o in options}
    check_outputs({o: (None if v == "-" else v) for o, v in given.items()}, inputs)  # "-": stdout


def _inputs(args, outputs: tuple[str, ...]):
    """What ``solve`` and ``tsp`` work on: the cell and the targets the options name, once the outputs (the
    options ``outputs``) are checked against them."""
    cell = _cell(args)
    _check_outputs(args, outputs, cell)
    return cell, _load(args, cell)


def _json(payload: dict) -> str:
    return json.dumps(payload, indent=1) + "\n"


def _emit(outputs: dict, out: str | None, payload: dict) -> list[str]:
    """Write the JSON to ``out`` (``-``: stdout) with the other outputs, all or nothing; the files written."""
    from ..files import write_all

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
