"""Free-DoF refinement: for a fixed order, each target's rotation about its drilling axis between the step's
angles. Step 2 runs over windows of finer angles around the chosen ones, each level at a quarter of the
last's spacing, so the choice is no longer bound to the discretisation. Collisions are checked lazily: only
the configurations Step 2 picks, which it then does without until it picks none in collision."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from .layers import BATCH_CANDIDATES, candidates
from .problem import Problem
from .sequence import CostFn, closed_path_cost, shortest_layered_path
from .validate import integer

#: the first level spaces its angles a FIRST_SPLIT-th of the step apart, FIRST_SIDE of them either side of
#: the chosen angle (up to half-way to the next angles of the step); each later level a SPLIT-th of the
#: last level's spacing apart, SIDE either side
FIRST_SPLIT, FIRST_SIDE = 8, 4
SPLIT, SIDE = 4, 2


@dataclass(frozen=True, eq=False)
class Refined:
    """The refined choice: ``problem`` (its layers hold the refined configurations), the layer-local
    ``choice`` of each target of the order, its ``cost``, and the work done."""

    problem: Problem
    choice: np.ndarray
    cost: float
    start_cost: float
    levels: int
    collision_checks: int
    cpu_time: float


def level_offsets(step: float, level: int) -> np.ndarray:
    """The angles level ``level`` tries either side of the chosen one (rad; the chosen one itself not)."""
    split = FIRST_SPLIT * SPLIT**level
    side = FIRST_SIDE if level == 0 else SIDE
    k = np.concatenate([np.arange(-side, 0), np.arange(1, side + 1)])
    return k * (step / split)


def refine(
    problem: Problem, rows, choice, cost: CostFn | None = None, *, levels: int = 3, worker=None
) -> Refined:
    """Refine the free-DoF angle of every target visited in the order ``rows`` (layer positions; ``choice``
    their layer-local configurations) over ``levels`` levels, minimising ``cost`` (default the problem's
    metric) from home to home. Never worse than the given choice: it stays a candidate at every level.
    Targets with fixed orientations have no free DoF and are left as they are."""
    integer(levels, "refine levels", low=0)
    t0 = time.process_time()
    cost = problem.cost if cost is None else cost
    rows, choice = np.asarray(rows, dtype=np.intp), np.asarray(choice, dtype=np.intp)
    L = problem.layers
    at = L.offsets[rows] + choice
    Q, angle = L.configs[at], L.angle[at]
    start = closed_path_cost(problem.home, Q, cost)
    best, checks = start, 0
    free = problem.tasks.orientations is None and len(rows) > 0
    if free:
        robot = problem.robot
        worker = robot.worker() if worker is None else worker
        tasks = problem.tasks.subset(L.rows[rows])
        for level in range(levels):
            A = angle[:, None] + level_offsets(L.step, level)[None]
            C, ok = _nearest_sweep(robot, tasks, L.step, Q, A)
            Q, angle, best, n = _level(problem, Q, angle, A, C, ok, cost, worker)
            checks += n
    layers, index = L.including(rows, Q, angle)
    return Refined(
        replace(problem, layers=layers), index, best, start, levels if free else 0, checks,
        time.process_time() - t0,
    )  # fmt: skip


def _nearest_sweep(robot, tasks, step: float, Q: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``_nearest`` of the IK solutions at angles ``A``, for batches of targets of at most BATCH_CANDIDATES
    candidates (the memory of many targets)."""
    n = len(Q)
    per = max(1, BATCH_CANDIDATES // (A.shape[1] * robot.ik(step).max_solutions))
    parts = []
    for s in range(0, n, per):
        batch = slice(s, min(s + per, n))
        sweep = candidates(tasks.subset(np.arange(batch.start, batch.stop)), robot, step, A[batch])
        parts.append(_nearest(robot, Q[batch], sweep))
    return np.concatenate([c for c, _ in parts]), np.concatenate([ok for _, ok in parts])


def _nearest(robot, Q: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Of the IK solutions ``C`` (n, k, b, dof) at each new angle, the one within the limits nearest its
    target's current configuration (the same IK branch, followed between the angles): (n, k, dof) and
    whether there is one."""
    ok = np.isfinite(C).all(axis=-1)
    ok[ok] = robot.within_limits(C[ok])
    gap = np.where(ok, np.abs(C - Q[:, None, None]).max(axis=-1, initial=0.0, where=ok[..., None]), np.inf)
    b = np.argmin(gap, axis=2)
    n, k = b.shape
    i, j = np.arange(n)[:, None], np.arange(k)[None]
    return C[i, j, b], np.isfinite(gap[i, j, b])


def _level(problem, Q, angle, A, C, ok, cost, worker):
    """One level: Step 2 over each target's current configuration (first) and its candidates ``C`` at
    angles ``A`` (where ``ok``), re-run without those it picks in collision until it picks none."""
    n, checks = len(Q), 0
    while True:
        t, a = np.nonzero(ok)  # sorted by target
        sizes = 1 + np.bincount(t, minlength=n)
        offsets = np.concatenate([[0], np.cumsum(sizes)])
        flat = np.empty((offsets[-1], Q.shape[1]))
        flat_angle = np.empty(offsets[-1])
        firsts = offsets[:-1]
        flat[firsts], flat_angle[firsts] = Q, angle
        rest = np.arange(len(t)) + t + 1  # candidate j sits after its target's current one and those before
        flat[rest], flat_angle[rest] = C[t, a], A[t, a]
        path = shortest_layered_path(np.split(flat, offsets[1:-1]), problem.home, problem.home, cost)
        picked = firsts + path.choice
        new = np.flatnonzero(path.choice > 0)
        checks += len(new)
        hit = new[worker.in_collision_once_per_pose(flat[picked[new]])] if len(new) else new
        if not len(hit):
            return flat[picked], flat_angle[picked], path.cost, checks
        j = picked[hit] - hit - 1  # their index among the candidates (t, a): ``rest`` inverted
        ok[t[j], a[j]] = False
