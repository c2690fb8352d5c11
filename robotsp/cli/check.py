"""an independent verdict on a solution and its trajectory (collisions, limits, targets, time)

Check every sample of a trajectory with a collision model of its own (python-fcl over the meshes): no
collision, joint positions, velocities and accelerations within limits, every target reached in order, the
stated execution time. Exit 0 = pass, 1 = a violation, 2 = bad input.
"""

from __future__ import annotations

import argparse
import sys

from .common import EXIT_COMPLETE, EXIT_INCOMPLETE, _add_saved_solution, _cell


def add_arguments(c: argparse.ArgumentParser) -> None:
    """Its options: the saved solution, its trajectory, the arm it was made for."""
    _add_saved_solution(c)
    c.add_argument("trajectory", metavar="TRAJECTORY.csv", help="its trajectory (robotsp solve --trajectory)")


def run(args) -> int:
    from ..check import check, read_solution, read_trajectory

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
