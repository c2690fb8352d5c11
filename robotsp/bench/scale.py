"""Step 1 at scale: the neighbour-list search and LKH on coordinates, 245 to ~100,000 targets, one core.

Every measurement runs in a fresh process so its peak resident memory (interpreter and imports included)
is its own; times are CPU seconds of that process. Targets are the 245 panel holes and
regular grids over the panel area (``robotsp.grid``), each with the home's tool position as a node."""

from __future__ import annotations

import os
import resource
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context

import numpy as np

HOME = (0.35, 0.0, 0.45)  # the default robot's home TCP position (m); the pipeline computes its own
CASES = {
    "245 holes": None,
    "1,665 (12.5 mm grid)": 0.0125,
    "10,101 (5 mm grid)": 0.005,
    "~100,000 (grid)": "n=100000",
}
PREFIXES = (25, 50, 100, 150, 200, 245)


def _peak_gb() -> float:
    """This process's peak resident memory (GB): Linux's VmHWM, which starts afresh at exec, where
    ``ru_maxrss`` keeps the forking parent's resident size; ``ru_maxrss`` elsewhere."""
    try:
        with open("/proc/self/status") as f:
            kb = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
    except (OSError, StopIteration, ValueError):
        kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # Linux reports kB
    return kb / 1e6


def _tasks(case: str):
    from ..grid import grid_tasks
    from ..tasks import airbus_panel

    spec = CASES[case]
    if spec is None:
        return airbus_panel()
    return grid_tasks(n=int(spec[2:])) if isinstance(spec, str) else grid_tasks(spec)


def _points(case: str) -> np.ndarray:
    return np.vstack([HOME, _tasks(case).tool_positions])


def _lower_bound(case: str) -> float | None:
    """For a grid: every tour has n_grid - 1 edges between grid points (each at least the pitch) and two
    edges to the home (each at least its distance to the nearest grid point)."""
    if CASES[case] is None:
        return None
    g = _tasks(case).tool_positions
    pitch = float(np.diff(np.unique(np.round(g[:, 2], 9))).min())
    return (len(g) - 1) * pitch + 2 * float(np.linalg.norm(g - np.asarray(HOME), axis=1).min())


def _compile() -> float:
    """CPU seconds of the first call on the JIT kernels with the numba cache empty (their compile)."""
    from ..tsp import neighbour_search as ts
    from ..tsp.ahead_of_time import jit_kernels

    t0 = time.process_time()
    with jit_kernels():
        ts.solve_tour(np.random.default_rng(0).random((20, 3)), 0)
    return time.process_time() - t0


def _step1(case: str, solver: str) -> dict:
    """One Step 1 run in this (fresh) process: CPU per phase, tour length, peak memory."""
    from ..tsp import neighbour_search as ts
    from ..tsp.lkh import lkh_points_tour as lkh_tour

    p = _points(case)
    n = len(p)
    t0 = time.process_time()
    ts.solve_tour(p[:20], 0)  # loads the kernels (compiled ahead of time, else numba's, from its cache)
    load = time.process_time() - t0
    base = _peak_gb()
    phases = {}
    t0 = time.process_time()
    if solver == "two_opt":
        nbr = ts.neighbour_lists(p, ts.DEFAULT_K)
        t1 = time.process_time()
        tour = ts.nearest_neighbour_tour(p, 0, neighbours=nbr)
        t2 = time.process_time()
        tour = ts.improve_tour(p, tour, neighbours=nbr)
        t3 = time.process_time()
        tour = ts.improve_tour(p, tour, neighbours=nbr, kicks=n)
        t4 = time.process_time()
        phases = {"kNN": t1 - t0, "NN tour": t2 - t1, "2-opt/Or-opt": t3 - t2, f"{n} kicks": t4 - t3}
    elif solver == "lkh":
        tour = lkh_tour(p)
    elif solver == "lkh_strong":  # 5-opt moves, 20 trials
        tour = lkh_tour(p, move_type=5, trials=20)
    else:
        raise ValueError(solver)
    cpu = time.process_time() - t0
    return {
        "n": n,
        "cpu": cpu,
        "length": ts.tour_length(p, tour),
        "peak": _peak_gb(),
        "base": base,
        "load": load,
        "phases": phases,
    }


def _panel_prefixes() -> list[str]:
    """First n panel holes, no home node: the dense best-improvement search on the matrix (the two_opt of
    before), the two_opt solver now (neighbour lists, kicks), the exact optimum."""
    from ..tasks import airbus_panel
    from ..tsp import distance_matrix, solve_tsp

    pts = airbus_panel().positions
    solve_tsp(pts[:20])
    lines = [f"{'n':>4} {'exact m':>8} {'dense (before)':>20} {'two_opt (now)':>20}   (gap to exact, CPU)"]
    for n in PREFIXES:
        ex = solve_tsp(pts[:n], solver="exact").cost
        dense = solve_tsp(dist=distance_matrix(pts[:n]), solver="two_opt")
        now = solve_tsp(pts[:n], solver="two_opt")
        gaps = [max(c / ex - 1, 0.0) * 100 for c in (dense.cost, now.cost)]
        lines.append(
            f"{n:>4} {ex:8.4f} {gaps[0]:9.2f}% {dense.cpu_time:7.3f} s {gaps[1]:9.2f}% {now.cpu_time:7.3f} s"
        )
    return lines


#: the arms of the pipeline runs: the default (the link meshes the paper checked, exact) and DENSO's own URDF
#: with convex hulls of its links (conservative, several times cheaper to check)
PIPELINE_ROBOTS = ("denso_vs060_openrave", "denso_vs060")


def _pipeline(case: str, robot_name: str) -> dict:
    """IK + filtering, Step 1 (two_opt), Step 2 (DP) at π/4 on the named robot, as the CLI runs them."""
    from ..methods import solve
    from ..problem import make_problem
    from ..robot import load_robot
    from ..scene import default_scene

    tasks = _tasks(case)
    robot = load_robot(robot_name, default_scene(tasks))
    solve(tasks.first(20), robot)  # imports, and Step 1's kernels
    base = _peak_gb()
    t0 = time.process_time()
    problem = make_problem(tasks, robot, step_size=np.pi / 4, skip_unreachable=True)
    sol = solve(tasks, problem=problem)
    total = time.process_time() - t0
    c = sol.stage_cpu
    return {
        "n": len(tasks),
        "kept": len(sol.order),
        "configs": sol.num_configurations,
        "ik": c["ik"],
        "step1": c["tsp"],
        "step2": c["sequence"],
        "total": total,
        "length": sol.info["tsp_cost"],
        "cost": sol.cspace_cost,
        "peak": _peak_gb(),
        "base": base,
    }


def _step3(case: str) -> dict:
    """Step 3 (planning and timing of every leg) after RoboTSP on the default robot."""
    from ..execution import execute
    from ..methods import solve
    from ..robot import load_robot
    from ..robot_registry import DEFAULT_ROBOT
    from ..scene import default_scene

    tasks = _tasks(case)
    robot = load_robot(DEFAULT_ROBOT, default_scene(tasks))
    sol = solve(tasks, robot)
    t0 = time.process_time()
    sol = execute(sol, robot, progress=True)
    cpu = time.process_time() - t0
    straight = sum(leg.kind is not None and leg.kind.value == "straight" for leg in sol.legs)
    return {
        "legs": len(sol.legs),
        "straight": straight,
        "failed": len(sol.failures),
        "cpu": cpu,
        "execution_time": sol.execution_time,
    }


def _fresh(fn, *args):
    """Run ``fn(*args)`` in a new process (spawned, so nothing is inherited) and return its result."""
    with ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn")) as pool:
        return pool.submit(fn, *args).result()


def _cold_compile() -> float:
    """The compile time in a fresh process whose numba cache directory is empty."""
    with tempfile.TemporaryDirectory() as cache:
        old = os.environ.get("NUMBA_CACHE_DIR")
        os.environ["NUMBA_CACHE_DIR"] = cache  # the spawned process inherits it
        try:
            return _fresh(_compile)
        finally:
            if old is None:
                del os.environ["NUMBA_CACHE_DIR"]
            else:
                os.environ["NUMBA_CACHE_DIR"] = old


def run(
    cases=tuple(CASES), pipelines=("10,101 (5 mm grid)", "~100,000 (grid)"), step3=("1,665 (12.5 mm grid)",)
) -> list[str]:
    """Step 1 per size (two_opt = neighbour lists + NN + 2-opt/Or-opt + one kick per node; LKH-3 on
    coordinates, default and, up to 20,000 targets, 5-opt with 20 trials), the panel prefixes against
    today's dense two_opt, and the pipeline."""
    header = (
        f"{'targets':<22} {'solver':<11} {'CPU s':>7} {'length m':>10} {'gap':>7} {'>bound':>7} "
        f"{'peak GB':>13}"
    )
    lines = [
        f"numba JIT compile of the kernels, empty cache: {_cold_compile():.2f} s CPU (then cached; Step 1"
        " runs the kernels compiled ahead of time at install instead)",
        "Step 1 with the home node; gap = length / best LKH tour - 1; >bound = above the grid's lower",
        "bound; peak = process peak RSS (imports included, [after imports])",
        header,
    ]
    for case in cases:
        solvers = ("two_opt", "lkh") + (("lkh_strong",) if len(_tasks(case)) <= 20_000 else ())
        res = {s: _fresh(_step1, case, s) for s in solvers}
        ref = min(r["length"] for s, r in res.items() if s != "two_opt")
        bound = _lower_bound(case)
        for s, r in res.items():
            above = f"{100 * (r['length'] / bound - 1):6.2f}%" if bound else "     - "
            lines.append(
                f"{case:<22} {s:<11} {r['cpu']:7.2f} {r['length']:10.4f} "
                f"{100 * (r['length'] / ref - 1):6.2f}% {above} {r['peak']:6.2f} [{r['base']:.2f}]"
            )
        phases = ", ".join(f"{k} {v:.3f} s" for k, v in res["two_opt"]["phases"].items())
        lines.append(
            f"{'':<22} two_opt phases: {phases}; loading the kernels "
            f"{res['two_opt']['load']:.2f} s (not counted)"
        )
    lines += ["", "first n panel holes, no home node: the dense search of before vs the two_opt solver now"]
    lines += _fresh(_panel_prefixes)
    for case in pipelines:
        for robot_name in PIPELINE_ROBOTS:
            r = _fresh(_pipeline, case, robot_name)
            kept = f"{r['configs']} configurations, {r['kept']} of {r['n']} kept"
            ik = f"IK + filtering {r['ik']:.2f} s ({kept})"
            steps = (
                f"Step 1 {r['step1']:.2f} s ({r['length']:.4f} m), "
                f"Step 2 {r['step2']:.2f} s (C-space cost {r['cost']:.2f})"
            )
            total = (
                f"total {r['total']:.2f} s CPU, peak {r['peak']:.2f} GB [{r['base']:.2f} with the robot in]"
            )
            lines += [
                "",
                f"pipeline at {case}, π/4, {robot_name} (goals: 10k <= 10 s, 1.5 GB; 100k <= 90 s, 6 GB):",
                f"  {ik}, {steps}",
                f"  {total}",
            ]
    for case in step3:
        r = _fresh(_step3, case)
        lines.append(
            f"Step 3 at {case}: {r['legs']} legs ({r['straight']} straight, {r['failed']} failed), "
            f"{1e3 * r['cpu'] / r['legs']:.2f} ms per leg (goal <= 10 ms), execution time "
            f"{r['execution_time']:.1f} s"
        )
    return lines
