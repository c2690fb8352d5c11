"""The paper's experiments as sweeps over (size, variant) cases, run in parallel (joblib, or a dask cluster)
and returned as long-format DataFrames, one row per case, with the columns of ``robotsp.results``.

Cases are plain dicts; every worker process builds and caches the panel, robot and Problems it needs
itself, since Pinocchio/coal objects should not travel between processes."""

from __future__ import annotations

import importlib
import itertools
import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import replace
from functools import cache, lru_cache
from numbers import Integral, Real
from typing import TypedDict, Unpack

import joblib
import numpy as np
import pandas as pd
from tqdm.auto import tqdm

from . import paper
from .cell import Cell, default_cell
from .errors import InputError
from .gtsp import LKH_EFFORT
from .methods import METHODS, solve
from .metrics import METRICS
from .paper import DIVISORS, SIZES, step_label
from .paper_step3 import paper_step3
from .planning import PlanBudget
from .problem import Problem, make_problem
from .results import frame, gap
from .robot import Robot
from .robot_registry import DEFAULT_ROBOT, ROBOTS
from .solution import Solution
from .step3 import Step3Options, plan_motion
from .tasks import Tasks, airbus_panel
from .tsp import TSP_SOLVERS, solve_tsp
from .validate import divisors as _check_divisors
from .validate import integer, optional_positive, positive
from .validate import n_jobs as _check_n_jobs
from .validate import names as _check_names
from .validate import seed as validate_seed
from .validate import seeds as check_seeds
from .validate import sizes as check_sizes

__all__ = [
    "DIVISORS", "SIZES", "anytime_benchmark", "comparison_benchmark", "discretization_benchmark",
    "metric_benchmark", "paper_step3_benchmark", "robots_benchmark", "seed_benchmark", "run_cases",
    "Step3Run", "SweepRun", "subset", "tsp_benchmark",
]  # fmt: skip


# -------------------- running cases


def run_cases(
    fn: Callable[..., dict | list[dict]],
    cases: Iterable[dict],
    *,
    n_jobs: int = 1,
    scheduler=None,
    desc: str | None = None,
    progress: bool = True,
) -> pd.DataFrame:
    """``fn(**case)`` for every case, in parallel (the largest first, see ``_size``), rows in case order; a
    case that raises becomes a row of its case's scalar values with the error in ``note``, so one failure
    does not end the sweep.

    ``n_jobs`` joblib workers (processes), or ``scheduler`` (a dask.distributed address, Cluster or Client):
    the same cases on that cluster through joblib's dask backend."""
    if not callable(fn):
        raise InputError(f"fn must be callable, got {fn!r}")
    cases = list(cases)
    if not all(isinstance(c, dict) for c in cases):
        raise InputError("cases must be dicts of keyword arguments")
    _check_n_jobs(n_jobs)
    # largest targets count first, so that no long case starts last and leaves the other workers idle
    dispatch = sorted(range(len(cases)), key=lambda i: -_size(cases[i]))
    jobs = (joblib.delayed(_guarded)(fn, cases[i]) for i in dispatch)
    outs: list = [None] * len(cases)
    results = tqdm(_parallel(jobs, n_jobs, scheduler), total=len(cases), desc=desc, disable=not progress)
    for i, out in zip(dispatch, results):
        outs[i] = [out] if isinstance(out, dict) else out
    return pd.DataFrame([row for out in outs for row in out])


def _size(case: dict) -> float:
    """A cheap guess of a case's cost: its targets (``n``) times its free-DoF divisor (configurations per
    target grow with it); 0 without either."""
    n, divisor = case.get("n", 0), case.get("divisor", 1)
    ok = all(isinstance(v, Real) and not isinstance(v, bool) for v in (n, divisor))
    return float(n) * float(divisor) if ok else 0.0


def _parallel(jobs, n_jobs: int, scheduler) -> Iterator:
    """Results of the delayed jobs, in order, from joblib's default backend or a dask cluster."""
    if scheduler is None:
        # one case per task: cases run seconds to minutes, and batching short ones would pair them with long
        yield from joblib.Parallel(n_jobs=n_jobs, batch_size=1, return_as="generator")(jobs)
        return
    from distributed import Client

    own = not isinstance(scheduler, Client)
    client = Client(scheduler) if own else scheduler
    try:
        with joblib.parallel_config(backend="dask", client=client):
            yield from joblib.Parallel(n_jobs=-1, return_as="generator")(jobs)
    finally:
        if own:
            client.close()


def _guarded(fn, case: dict):
    """fn(**case), or on any exception a row naming the case and the error."""
    try:
        return fn(**case)
    except Exception as e:
        keep = {k: v for k, v in case.items() if isinstance(v, (str, Integral, Real, bool))}
        return {**keep, "note": f"{type(e).__name__}: {e}"}


class SweepRun(TypedDict, total=False):
    """How a sweep runs (keywords of every ``*_benchmark``): ``n_jobs`` worker processes (default 1; -1: all
    cores), or ``scheduler`` (a dask.distributed address, Cluster or Client, see ``run_cases``);
    ``progress``: a progress bar (default True)."""

    n_jobs: int
    scheduler: object
    progress: bool


class Step3Run(SweepRun, total=False):
    """``SweepRun`` and the Step 3 sweeps' settings: ``robot`` (a ``ROBOTS`` name; default the paper's arm),
    ``plan_time`` (an optional wall-clock cap per leg in seconds on top of the planner's work budget) and
    ``tsp`` (Step 1's solver for RoboTSP and TSP in C-space; default ``two_opt``, ``paper_two_opt`` for the
    paper's own tours)."""

    plan_time: float | None
    robot: str
    tsp: str


def _step3_run(run: Step3Run) -> tuple[dict, SweepRun]:
    """The Step 3 settings of ``run`` checked ({"plan_time", "robot", "tsp"}), and the rest of it."""
    rest: dict = dict(run)
    robot, tsp = rest.pop("robot", DEFAULT_ROBOT), rest.pop("tsp", "two_opt")
    ROBOTS.get(robot)
    TSP_SOLVERS.get(tsp)
    settings = {"plan_time": optional_positive(rest.pop("plan_time", None), "plan_time"), "robot": robot,
                "tsp": tsp}  # fmt: skip
    return settings, SweepRun(**rest)


def _grid(axes: dict[str, Sequence], **fixed) -> list[dict]:
    """One case per combination of the ``axes`` values (the first axis outermost), each with ``fixed``."""
    return [{**dict(zip(axes, values)), **fixed} for values in itertools.product(*axes.values())]


def _sweep(fn, cases: list[dict], name: str, run: SweepRun) -> pd.DataFrame:
    """The cases run as ``run`` says, as result ``name``'s frame; a ``divisor`` column becomes ``step`` and
    ``step_label``."""
    unknown = sorted(set(run) - set(SweepRun.__annotations__))
    if unknown:
        raise InputError(
            f"unknown option {unknown[0]!r}; a sweep takes {', '.join(SweepRun.__annotations__)}"
        )
    _check_n_jobs(run.get("n_jobs", 1))
    df = run_cases(fn, cases, desc=name, **run)
    if "divisor" in df:
        df["step"] = np.pi / df["divisor"]
        df["step_label"] = df["divisor"].map(step_label)
    return frame(df, name)


#: the methods whose Step 1 is the sweep's TSP solver (``Step3Run``'s ``tsp``): the paper's two
TSP_METHODS = ("robotsp", "tsp_cspace")


# -------------------- worker caches


@lru_cache(maxsize=1)
def _panel() -> Tasks:
    return airbus_panel()


@cache
def _cell(name: str) -> Cell:
    """The paper's cell with a registered robot (the paper's own arm and drill for the default robot; another
    arm with its own tool in the same scene), loaded once per process with the solvers' modules and
    compiled kernels, so that no case's CPU time includes loading them."""
    for module in ("elkai", "ompl.base", "ompl.geometric", "pyscipopt", "pyvrp", "toppra"):
        importlib.import_module(module)
    solve_tsp(np.random.default_rng(0).random((20, 3)))  # loads Step 1's compiled kernels
    return default_cell(name)


def _robot(name: str) -> Robot:
    return _cell(name).robot


def subset(tasks: Tasks, n: int, seed: int = 0) -> Tasks:
    """The paper's subset of n holes (the authors' own draw, ``robotsp.paper.subset``) for the panel's
    245 holes and a size of the paper's; otherwise n targets drawn with ``seed``."""
    if n == len(tasks) and n not in paper.SIZES:
        return tasks
    if len(tasks) == paper.SIZES[-1] and n in paper.SIZES:
        return tasks.subset(paper.subset(n))
    return tasks.sample(n, seed=seed)


@lru_cache(maxsize=8)
def _problem(n: int, seed: int, step: float, robot: str) -> Problem:
    """Every valid configuration of the n-hole subset at ``step`` in the robot's cell (its standoff; metric
    max_joint_diff); holes with none at this step are left out and reported (see ``_failure_note``)."""
    return make_problem(subset(_panel(), n, seed), _cell(robot), step_size=step, skip_unreachable=True)


def _setup(
    n: int, seed: int, step: float, robot: str, metric: str = "max_joint_diff"
) -> tuple[Problem, Robot]:
    problem = _problem(n, seed, float(step), robot)
    return (problem if metric == problem.metric else replace(problem, metric=metric)), _robot(robot)


def _time(x) -> float:
    return float("nan") if x is None else float(x)


# -------------------- validation


def _check_sizes(sizes, *, smallest: int = 1) -> tuple[int, ...]:
    return check_sizes(sizes, len(_panel()), smallest=smallest)


# -------------------- Step 1: TSP


@cache
def _warm(solver: str) -> None:
    """One small solve with ``solver`` per process, so no case's CPU time includes loading its code or
    compiled kernels."""
    solve_tsp(np.random.default_rng(0).random((12, 3)), solver=solver)


def _tsp_case(n: int, solver: str, time_limit: float | None, paper_positions: bool = False) -> dict:
    _warm(solver)
    points = paper.targets()[:n, :3] if paper_positions else _panel().first(n).positions
    tour = solve_tsp(points, solver=solver, time_limit=time_limit)
    return {
        "n": n,
        "solver": solver,
        "cost": tour.cost,
        "cpu_time": tour.cpu_time,
        "optimal": tour.optimal,
        "bound": _time(tour.bound),
        "note": "",
    }


def tsp_benchmark(
    sizes: Sequence[int] = SIZES,
    solvers: Sequence[str] = ("exact", "two_opt", "rnn", "lkh"),
    *,
    time_limit: float | None = None,
    paper_positions: bool = False,
    **run: Unpack[SweepRun],
) -> pd.DataFrame:
    """Step 1 TSP solvers on the first n holes of the panel (as in the paper, no home node):
    n, solver, cost (m), cpu_time (s), optimal, bound, gap = cost / exact cost at that n − 1.

    ``paper_positions``: the holes where the paper's results file puts them (``paper.targets``), not the
    panel's: the same points to 1.4e-16 m, but the paper's 2-opt breaks exact ties between equal lengths by
    those last bits, so only these give its tours."""
    sizes, solvers = _check_sizes(sizes), _check_names(solvers, TSP_SOLVERS, "solvers")
    time_limit = optional_positive(time_limit, "time_limit")
    if not isinstance(paper_positions, bool):
        raise InputError(f"paper_positions must be True or False, got {paper_positions!r}")
    cases = _grid({"n": sizes, "solver": solvers}, time_limit=time_limit, paper_positions=paper_positions)
    df = _sweep(_tsp_case, cases, "tsp_solvers", run)
    df["gap"] = gap(df, "solver", "exact", "cost")
    return df


# -------------------- Step 2: metrics


def _metric_case(
    n: int, metric: str, step_size: float, seed: int, plan_time: float, robot: str, tsp: str
) -> dict:
    problem, arm = _setup(n, seed, step_size, robot, metric)
    sol = _step3(solve(problem.tasks, problem=problem, tsp=tsp), problem, seed, plan_time)
    return {**_row(sol, n=n, robot=robot, metric=metric), "cpu_time": sol.stage_cpu["sequence"]}


def _step3(sol: Solution, problem: Problem, seed: int, plan_time: float | None) -> Solution:
    """Step 3 under its work budgets (``plan_time``: an optional wall-clock cap per leg on top)."""
    return plan_motion(sol, problem, seed=seed, options=Step3Options(budget=PlanBudget(time_limit=plan_time)))


def _row(sol: Solution, **fields) -> dict:
    """A case's row: its ``fields``, then what the sweeps report of its Solution (each keeps its columns)."""
    return {
        **fields,
        "num_configurations": sol.num_configurations,
        "reachable": 0 if sol.order is None else len(sol.order),
        "cspace_cost": sol.cspace_cost if sol.solved else float("nan"),
        "execution_time": _time(sol.execution_time),
        "cpu_time": sol.cpu_time,
        "failures": len(sol.failures),
        "rrt_legs": len(sol.rrt_legs) if sol.legs is not None else None,
        "rrt_time": _time(sum(leg.trajectory.duration for leg in sol.rrt_legs) if sol.complete else None),
        "solved": sol.solved,
        "stopped_by_limit": bool(sol.info.get("stopped_by_limit", False)),
        "note": _failure_note(sol),
    }


def _failure_note(sol: Solution) -> str:
    if not sol.solved:
        return "stopped by limit, no answer"
    notes = ["stopped by limit"] if sol.info.get("stopped_by_limit") else []
    if sol.skipped:
        notes.append(f"{len(sol.skipped)} hole(s) unreachable at this step, left out")
    if sol.failures:
        notes.append(f"{len(sol.failures)} leg(s) not plannable")
    return "; ".join(notes)


def metric_benchmark(
    sizes: Sequence[int] = SIZES,
    metrics: Sequence[str] = ("euclidean", "max_joint_diff", "linear"),
    *,
    step_size: float = np.pi / 4,
    seed: int = 0,
    **run: Unpack[Step3Run],
) -> pd.DataFrame:
    """RoboTSP with each configuration-space metric on the same subsets (``subset``): n, metric,
    cpu_time (Step 2: edge costs + DP, s), cspace_cost (in that metric), execution_time (Step 3, s; NaN if a
    leg failed), failures, num_configurations, rrt_legs and rrt_time (the legs planned around an obstacle and
    their share of the execution time)."""
    sizes, metrics = _check_sizes(sizes), _check_names(metrics, METRICS, "metrics")
    seed, step_size = validate_seed(seed), positive(step_size, "step_size")
    settings, sweep = _step3_run(run)
    cases = _grid({"n": sizes, "metric": metrics}, step_size=step_size, seed=seed, **settings)
    return _sweep(_metric_case, cases, "metrics", sweep)


# -------------------- Step 3: planner seeds


def _seed_case(n: int, seed: int, step_size: float, plan_time: float, robot: str, tsp: str) -> dict:
    problem, _ = _setup(n, 0, step_size, robot)
    sol = _step3(solve(problem.tasks, problem=problem, tsp=tsp), problem, seed, plan_time)
    return _row(sol, n=n, robot=robot, seed=seed)


def seed_benchmark(
    sizes: Sequence[int] = (25, 50),
    seeds: Sequence[int] = range(5),
    *,
    step_size: float = np.pi / 4,
    **run: Unpack[Step3Run],
) -> pd.DataFrame:
    """RoboTSP (max_joint_diff) once per planner seed on each subset (``subset`` with seed 0, so only Step 3's
    randomness changes): n, robot, seed, cspace_cost, execution_time, cpu_time (total, s), failures. Seed 0
    is the metric and comparison sweeps' own run."""
    sizes = _check_sizes(sizes)
    seeds = check_seeds(seeds)
    step_size = positive(step_size, "step_size")
    settings, sweep = _step3_run(run)
    cases = _grid({"n": sizes, "seed": seeds}, step_size=step_size, **settings)
    return _sweep(_seed_case, cases, "planner_seeds", sweep)


# -------------------- the paper's Step 3


def _paper_step3_case(n: int, metric: str, divisor: int, seeds: tuple, robot: str, tsp: str) -> list[dict]:
    """RoboTSP's Steps 1–2 on the n-hole subset at π / divisor, then the paper's Step 3 per planner seed."""
    problem, arm = _setup(n, 0, np.pi / divisor, robot, metric)
    sol = solve(problem.tasks, problem=problem, tsp=tsp)
    fields = {"n": n, "robot": robot, "metric": metric, "divisor": divisor, "cspace_cost": sol.cspace_cost}
    return [{**fields, "seed": s, "execution_time": r.execution_time, "around": r.around,
             "around_time": r.around_time, "failures": r.failures,
             "note": f"{r.failures} leg(s) not found" if r.failures else ""}
            for s, r in zip(seeds, paper_step3(sol, arm, seeds=seeds))]  # fmt: skip


def paper_step3_benchmark(
    sizes: Sequence[int] = SIZES,
    metrics: Sequence[str] = ("euclidean", "max_joint_diff", "linear"),
    divisors: Sequence[int] = DIVISORS,
    *,
    seeds: Sequence[int] = range(5),
    robot: str = DEFAULT_ROBOT,
    tsp: str = "two_opt",
    **run: Unpack[SweepRun],
) -> pd.DataFrame:
    """RoboTSP with the paper's own Step 3 (``robotsp.paper_step3``: no time limit, it counts iterations) per
    planner seed, on the configurations Step 2 chose: every metric at π/4 and every step π / divisor with
    max_joint_diff. Rows: ``results.COLUMNS["paper_step3"]``; execution_time inf where a leg was not found."""
    sizes, metrics = _check_sizes(sizes), _check_names(metrics, METRICS, "metrics")
    divisors, seeds = _check_divisors(divisors), check_seeds(seeds)
    ROBOTS.get(robot), TSP_SOLVERS.get(tsp)
    pairs = dict.fromkeys([(m, 4) for m in metrics] + [("max_joint_diff", d) for d in divisors])
    cases = [{"n": n, "metric": m, "divisor": d, "seeds": seeds, "robot": robot, "tsp": tsp} for m, d in pairs
             for n in sizes]  # fmt: skip
    return _sweep(_paper_step3_case, cases, "paper_step3", run)


# -------------------- discretisation


def _step_case(n: int, divisor: int, seed: int, plan_time: float, robot: str, tsp: str = "two_opt") -> dict:
    """RoboTSP's Steps 1–3 on the n-hole subset (``subset``) at the free-DoF step π / divisor."""
    problem, arm = _setup(n, seed, np.pi / divisor, robot)
    sol = _step3(solve(problem.tasks, problem=problem, tsp=tsp), problem, seed, plan_time)
    return _row(sol, n=n, robot=robot, divisor=divisor)


def discretization_benchmark(
    sizes: Sequence[int] = SIZES,
    divisors: Sequence[int] = DIVISORS,
    *,
    seed: int = 0,
    **run: Unpack[Step3Run],
) -> pd.DataFrame:
    """RoboTSP at free-DoF steps π / divisor on the same subsets (``subset``): n, step_label, step (rad),
    num_configurations (Table I), cpu_time (Steps 1–3 incl. IK, s), execution_time (s; NaN if a leg
    failed), rrt_legs and rrt_time (the legs planned around an obstacle and their share of it)."""
    sizes, divisors = _check_sizes(sizes), _check_divisors(divisors)
    settings, sweep = _step3_run(run)
    cases = _grid({"n": sizes, "divisor": divisors}, seed=validate_seed(seed), **settings)
    return _sweep(_step_case, cases, "discretization", sweep)


# -------------------- comparison


def _comparison_case(
    n: int, method: str, seed: int, plan_time: float, options: dict, solver: str, robot: str, tsp: str
) -> dict:
    """One row of the comparison: ``solver`` (a METHODS name) with ``options``, reported as ``method``;
    RoboTSP and TSP in C-space with the TSP solver ``tsp``."""
    problem, arm = _setup(n, seed, np.pi / 4, robot)
    options = {**options, "tsp": tsp} if solver in TSP_METHODS else options
    sol = solve(problem.tasks, problem=problem, method=solver, seed=seed, **options)
    return _row(_step3(sol, problem, seed, plan_time), n=n, robot=robot, method=method)


def comparison_benchmark(
    sizes: Sequence[int] = (10,) + SIZES,
    methods: Sequence[str] = ("robotsp", "tsp_cspace", "gtsp_lkh", "gtsp_pyvrp", "exact"),
    *,
    gtsp_time_limit: float | None = 30.0,
    lkh_efforts: Sequence[str] = ("medium",),
    lkh_trials: Sequence[int] = (),
    lkh_trials_max_targets: int = 50,
    pyvrp_iterations: Sequence[int] = (),
    plus_rounds: int | None = None,
    exact_max_targets: int = 10,
    seed: int = 0,
    **run: Unpack[Step3Run],
) -> pd.DataFrame:
    """Every method at π/4 on the same subsets (``subset``): n, method, cpu_time (total, s), cspace_cost
    (NaN when unsolved), execution_time (s), failures, solved, stopped_by_limit, gap = cspace_cost / exact's
    at that n − 1. ``exact`` runs only where n <= exact_max_targets.

    Work-limited rows (the same answer on any machine): ``gtsp_lkh`` once per trial count of ``lkh_trials``
    (LKH's MAX_TRIALS, one run: the paper's GLKH settings, 100/500/1000), labelled ``gtsp_lkh<trials>``,
    where n <= lkh_trials_max_targets; ``gtsp_pyvrp`` once per count of ``pyvrp_iterations``, labelled
    ``gtsp_pyvrp<iterations>``; ``plus_rounds``: RoboTSP+ stops after that many rounds, not at its CPU
    time limit. Time-limited rows, only where ``gtsp_time_limit`` (wall-clock seconds) is given:
    ``gtsp_lkh`` once per effort level of ``lkh_efforts`` (a level other than "medium" labelled
    ``gtsp_lkh_<level>``) and ``gtsp_pyvrp``."""
    sizes, methods = _check_sizes(sizes), _check_names(methods, METHODS, "methods")
    seed = validate_seed(seed)
    settings, sweep = _step3_run(run)
    gtsp_time_limit = optional_positive(gtsp_time_limit, "gtsp_time_limit")
    if (
        isinstance(exact_max_targets, bool)
        or not isinstance(exact_max_targets, Integral)
        or exact_max_targets < 0
    ):
        raise InputError(f"exact_max_targets must be a non-negative integer, got {exact_max_targets!r}")
    if isinstance(lkh_efforts, str) or any(e not in LKH_EFFORT for e in lkh_efforts):
        raise InputError(f"lkh_efforts must be a list of {', '.join(LKH_EFFORT)}, got {lkh_efforts!r}")
    trials = [integer(t, "lkh_trials", low=1) for t in lkh_trials]
    trials_max = integer(lkh_trials_max_targets, "lkh_trials_max_targets", low=1)
    iterations = [integer(it, "pyvrp_iterations", low=1) for it in pyvrp_iterations]
    if plus_rounds is not None:
        plus_rounds = integer(plus_rounds, "plus_rounds", low=1)
    everywhere = max(sizes)
    variants = _gtsp_variants(gtsp_time_limit, lkh_efforts, trials, iterations, trials_max, everywhere) | {
        "exact": [({}, None, exact_max_targets)],
        "robotsp_plus": [({} if plus_rounds is None else {"rounds": plus_rounds, "time_limit": None}, None,
                          everywhere)],
    }  # fmt: skip
    cases = [
        {"n": n, "method": label or m, "seed": seed, "options": opts, "solver": m, **settings}
        for n in sizes
        for m in methods
        for opts, label, largest in variants.get(m, [({}, None, everywhere)])
        if n <= largest
    ]
    df = _sweep(_comparison_case, cases, "comparison", sweep)
    df["gap"] = gap(df, "method", "exact", "cspace_cost")
    return df


def _gtsp_variants(time_limit, efforts, trials, iterations, trials_max: int, everywhere: int) -> dict:
    """The GTSP rows of the comparison, method -> [(options, label, largest n it runs at)]: work-limited (LKH
    trials, PyVRP iterations) and, where ``time_limit`` is given, time-limited (LKH per effort, PyVRP)."""
    timed = time_limit is not None
    return {
        "gtsp_lkh": [
            ({"time_limit": time_limit, "effort": e}, "gtsp_lkh" if e == "medium" else f"gtsp_lkh_{e}",
             everywhere)
            for e in (dict.fromkeys(efforts) if timed else ())
        ]
        + [({"time_limit": math.inf, "effort": t}, f"gtsp_lkh{t}", trials_max)
           for t in dict.fromkeys(trials)],
        "gtsp_pyvrp": ([({"time_limit": time_limit}, None, everywhere)] if timed else [])
        + [({"time_limit": math.inf, "effort": it}, f"gtsp_pyvrp{it}", everywhere)
           for it in dict.fromkeys(iterations)],
    }  # fmt: skip


# -------------------- robots side by side


def robots_benchmark(
    robots: Sequence[str] = (DEFAULT_ROBOT, "ur3", "ur5", "ur10", "panda", "kinova"),
    divisors: Sequence[int] = DIVISORS,
    *,
    n: int = 245,
    seed: int = 0,
    plan_time: float | None = None,
    **run: Unpack[SweepRun],
) -> pd.DataFrame:
    """RoboTSP on ``n`` holes (all 245 by default; else the seeded subset) for each robot at each free-DoF
    step π / divisor: n, robot, step_label, step,
    num_configurations (Table I), reachable (holes with a configuration), cspace_cost, execution_time (s;
    NaN if a leg failed), cpu_time (Steps 1–3 incl. IK, s), failures."""
    robots = _check_names(robots, ROBOTS, "robots")
    divisors = _check_divisors(divisors)
    plan_time = optional_positive(plan_time, "plan_time")
    (n,) = _check_sizes((n,))
    cases = _grid({"robot": robots, "divisor": divisors}, n=n, seed=validate_seed(seed), plan_time=plan_time)
    return _sweep(_step_case, cases, "robots", run)


# -------------------- anytime curves


def _anytime_case(n: int, method: str, seed: int, time_limit: float, robot: str) -> list[dict]:
    problem, _ = _setup(n, seed, np.pi / 4, robot)
    sol = solve(problem.tasks, problem=problem, method=method, seed=seed, time_limit=time_limit)
    start = (
        sol.stage_cpu.get("tsp", 0.0) if method == "robotsp_plus" else 0.0
    )  # the search begins after Step 1
    points = sol.info.get("anytime", [])
    rows = [
        {"n": n, "robot": robot, "method": method, "time": start + t, "cost": c, "note": ""}
        for t, c in points
    ]
    return rows or [{"n": n, "robot": robot, "method": method, "note": "no solution within the limit"}]


def anytime_benchmark(
    sizes: Sequence[int] = (50, 245),
    methods: Sequence[str] = ("robotsp_plus", "gtsp_pyvrp", "gtsp_lkh"),
    *,
    time_limit: float = 30.0,
    seed: int = 0,
    robot: str = DEFAULT_ROBOT,
    **run: Unpack[SweepRun],
) -> pd.DataFrame:
    """Best C-space cost found so far against the solver's time, for each method given ``time_limit``
    seconds (robotsp_plus: CPU, Steps 1–2 included; the GTSP solvers: their wall clock, single-threaded),
    at π/4 on the subsets of ``subset``: n, robot, method, time (s), cost — one row per improvement."""
    sizes = _check_sizes(sizes)
    methods = _check_names(methods, METHODS, "methods")
    ROBOTS.get(robot)
    seed, time_limit = validate_seed(seed), positive(time_limit, "time_limit")
    cases = _grid({"n": sizes, "method": methods}, seed=seed, time_limit=time_limit, robot=robot)
    return _sweep(_anytime_case, cases, "anytime", run)
