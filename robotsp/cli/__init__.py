"""Command line: ``robotsp solve`` (the whole pipeline) and ``robotsp tsp`` (Step 1 alone), a short summary on
stdout and the JSON where asked (``--out FILE``, ``--out -``); ``robotsp viz`` (a saved solution as a static
page and a still); ``robotsp check`` (an independent verdict on a solution and its trajectory); ``robotsp
pairs`` (the link pairs left unchecked, as an SRDF). Each subcommand is a module of this package, listed in
``SUBCOMMANDS``: its docstring is its help, ``add_arguments`` its options, ``run`` the command. The cell is
``--cell`` (a file or a shipped cell), else the default cell with the arm of the robot options.

Exit codes: 0 = a complete answer; 1 = incomplete (legs not planned, a method stopped without an answer,
an output that could not be made, out of memory) unless ``--allow-incomplete``; 2 = bad input; 130 =
interrupted (Ctrl-C). Every failure prints one line on stderr.

Outputs (``--out``, ``--trajectory``, ``--html``, ``--png``) must be non-empty paths, none the same file as
an input or as another output (symlinks followed); an output that is a symlink is written through (the
file it points to is replaced); files get the user's umask."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from ..errors import InputError, RobotspError, shown
from . import check, pairs, solve, tsp, viz
from .common import (
    EXIT_BAD_INPUT,
    EXIT_COMPLETE,
    EXIT_INCOMPLETE,
    EXIT_INTERRUPTED,
    MAX_DT,
    MAX_FPS,
    MIN_DT,
    _Parser,
    _robot_list,
    check_options,
)
from .solve import STEP3_STAGES, _method_options, solve_summary

#: the subcommands in the order ``robotsp --help`` lists them, each named after its module
SUBCOMMANDS = (solve, tsp, viz, check, pairs)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The ``robotsp`` parser: a subcommand per module of ``SUBCOMMANDS``, its help the module's docstring
    (the first line, then the description). With ``only``, just that subcommand gets its options (what
    each subcommand's options import is then imported for the command run alone; ``""``: none)."""
    p = _Parser(
        prog="robotsp", description="RoboTSP: robotic task sequencing (order + configurations + motion)."
    )
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for module in SUBCOMMANDS:
        name = module.__name__.rpartition(".")[2]
        help_line, _, description = (module.__doc__ or "").strip().partition("\n\n")
        c = sub.add_parser(name, help=help_line, description=description or None)
        if only is None or only == name:
            module.add_arguments(c)
        c.set_defaults(func=module.run)
    return p


def _command(argv) -> str:
    """The subcommand ``argv`` names (its first word; the top level takes no option but --help), or ""."""
    words = sys.argv[1:] if argv is None else list(argv)
    return str(words[0]) if words and not str(words[0]).startswith("-") else ""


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
    parser = build_parser(_command(argv))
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


__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_COMPLETE",
    "EXIT_INCOMPLETE",
    "EXIT_INTERRUPTED",
    "MAX_DT",
    "MAX_FPS",
    "MIN_DT",
    "STEP3_STAGES",
    "SUBCOMMANDS",
    "_method_options",
    "build_parser",
    "check_options",
    "main",
    "solve_summary",
]
