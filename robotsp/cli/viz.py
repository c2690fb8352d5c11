"""draw a saved solution as a self-contained page and/or a still (no solving)

Draw a solution saved by `robotsp solve --out` as a self-contained animated page (--html) and a still of it
(--png, headless Chromium: make chromium), without solving again. Without a FILE, each goes next to the
solution (SOLUTION.html, SOLUTION.png).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import InputError
from .common import EXIT_COMPLETE, _add_saved_solution, _cell


def add_arguments(v: argparse.ArgumentParser) -> None:
    """Its options: the saved solution and trajectory, the arm, the page, the still."""
    _add_saved_solution(v)
    v.add_argument("--trajectory", metavar="CSV", help="its trajectory to animate (solve --trajectory)")
    v.add_argument("--html", nargs="?", const="", metavar="FILE", help="write the page (or SOLUTION.html)")
    v.add_argument("--png", nargs="?", const="", metavar="FILE", help="write a still (default SOLUTION.png)")
    v.add_argument("--at", type=float, default=0.5, help="the still's moment, as a fraction of the animation")
    v.add_argument("--fps", type=float, default=30.0, help="animation frame rate")
    v.add_argument("--quiet", action="store_true", help="print nothing but errors")


def run(args) -> int:
    """Draw a saved solution (its trajectory when given, else a stand-in motion): page, still or both."""
    import tempfile

    from .. import viz
    from ..check import read_solution, read_trajectory
    from ..files import check_outputs, write_all
    from ..saved import saved_solution, trajectory_samples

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
            from ..screenshot import screenshot

            screenshot(page_path, png_path, at=args.at)
            lines.append(f"still           {png_path}")
    if not args.quiet:
        sys.stdout.write("".join(f"{ln}\n" for ln in lines))
    return EXIT_COMPLETE
