"""derive the link pairs that need no collision check and write them as an SRDF

Derive, as MoveIt's Setup Assistant does, the link pairs robotsp leaves unchecked (adjacent, in contact at
home, always in collision over a seeded sample; never in collision with --skip-never) and write them as an
SRDF to read, edit and pass back (--srdf, robot.srdf). A given SRDF is ignored here.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .common import EXIT_COMPLETE, _add_robot_options, _cell, _positive_int


def add_arguments(r: argparse.ArgumentParser) -> None:
    """Its options: the arm, the sample, the output."""
    _add_robot_options(r, "the arm whose pairs to derive")
    r.add_argument("--samples", type=_positive_int, default=1000, help="configurations sampled")
    r.add_argument("--seed", type=int, default=0, help="seed of the sample")
    r.add_argument("--skip-never", action="store_true", help="also leave out pairs never in collision")
    r.add_argument("--out", metavar="FILE.srdf", help="write the SRDF here instead of stdout")


def run(args) -> int:
    from ..collision_pairs import PairSettings, srdf_text
    from ..robot import rederived

    settings = PairSettings(samples=args.samples, seed=args.seed, skip_never=args.skip_never)
    robot = rederived(_cell(args).robot, settings)
    text = srdf_text(robot.name, robot.unchecked, samples=args.samples, seed=args.seed)
    _emit_text(text, args.out)
    return EXIT_COMPLETE


def _emit_text(text: str, out: str | None) -> None:
    from ..files import write_all

    if out:
        write_all({Path(out): text})
    else:
        sys.stdout.write(text)
