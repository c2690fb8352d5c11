"""Collision-free joint paths between two configurations: the straight joint-space line where it is
free, else OMPL RRT-Connect followed by shortcutting. Robot-agnostic: collisions come in as a
batched callable ``in_collision_batch(Q: (N, d)) -> bool (N,)`` (True = in collision). The planner only asks
whether any row collides, so the callable may stop at the first collision (the rows after it then read
False), as ``RobotWorker.in_collision_until_first`` does."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from enum import Enum
from functools import lru_cache

import numpy as np

from .errors import InputError, NoPathError, PlanningError
from .validate import integer, number

CollisionBatch = Callable[[np.ndarray], np.ndarray]

#: Random shortcut attempts after greedy vertex reduction (iteration-bounded, hence deterministic).
SHORTCUT_ATTEMPTS = 100
#: RRT-Connect iterations per leg: the planner's budget, counted in work so every machine gives one answer.
RRT_ITERATIONS = 2000
#: Most RRT-Connect iterations a leg may be given.
MAX_ITERATIONS = 10**7
#: Largest optional wall-clock cap per leg (s): OMPL's termination condition overflows far above it.
MAX_PLAN_TIME = 3600.0
#: On a straight-line check, first test every COARSE_STRIDE-th point (cheap early exit on collision).
COARSE_STRIDE = 16


@dataclass(frozen=True)
class PlanBudget:
    """The work a leg may take: RRT-Connect iterations and shortcut attempts (machine-independent), and an
    optional wall-clock cap (s) on top that makes the answer depend on the machine when it strikes."""

    iterations: int = RRT_ITERATIONS
    shortcuts: int = SHORTCUT_ATTEMPTS
    time_limit: float | None = None

    def __post_init__(self):
        integer(self.iterations, "RRT-Connect iterations per leg", low=1, high=MAX_ITERATIONS)
        integer(self.shortcuts, "shortcut attempts per leg", low=0, high=MAX_ITERATIONS)
        if self.time_limit is not None:
            number(
                self.time_limit, "planning time limit (s per leg)", low=0.0, low_open=True, high=MAX_PLAN_TIME
            )

    def kwargs(self) -> dict:
        """As plan_segment's keyword arguments."""
        return {"iterations": self.iterations, "shortcuts": self.shortcuts, "time_limit": self.time_limit}


class PathKind(Enum):
    """How a leg's path was found."""

    STRAIGHT = "straight"  # the straight joint-space line was free
    RRT_CONNECT = "rrt_connect"  # OMPL RRT-Connect, then shortcutting


@dataclass(frozen=True, eq=False)
class Segment:
    """A collision-free joint path: every edge between consecutive waypoints is a free straight line."""

    waypoints: np.ndarray  # (k, d), first = start, last = goal
    kind: PathKind
    planning_time: float  # wall-clock seconds spent in plan_segment
    iterations: int = 0  # RRT-Connect iterations used (0 for a straight line)


def interpolation_steps(qa, qb, weights, max_displacement: float = 0.01) -> int:
    """Sub-steps n >= 1 so no robot point moves more than ``max_displacement`` between checks, using
    the bound displacement <= sum_k weights_k |dq_k| (weights_k: reach of the robot beyond joint k's axis)."""
    bound = float(
        np.sum(np.asarray(weights, dtype=float) * np.abs(np.asarray(qb, float) - np.asarray(qa, float)))
    )
    if max_displacement <= 0:
        raise InputError(f"max_displacement must be positive, got {max_displacement}")
    return max(1, int(np.ceil(bound / max_displacement - 1e-12)))


def densify(qa, qb, n: int) -> np.ndarray:
    """(n+1, d) evenly spaced configurations from qa to qb inclusive (both ends exact)."""
    qa, qb = np.asarray(qa, dtype=float), np.asarray(qb, dtype=float)
    f = np.linspace(0.0, 1.0, int(n) + 1)[:, None]
    Q = qa + f * (qb - qa)
    Q[-1] = qb
    return Q


def polyline_samples(steps) -> tuple[np.ndarray, np.ndarray]:
    """For consecutive segments cut into ``steps[j]`` equal parts: each sample's segment and its fraction
    along it (1/n_j, 2/n_j, …, 1), in order: every segment's end, none's start."""
    steps = np.asarray(steps, dtype=int)
    segment = np.repeat(np.arange(len(steps)), steps)
    first = np.repeat(np.cumsum(steps) - steps, steps)
    return segment, (np.arange(len(segment)) - first + 1) / steps[segment]


def any_collision(Q: np.ndarray, in_collision_batch: CollisionBatch) -> bool:
    """True if any row of Q collides; coarse subset first so a blocked line is rejected cheaply."""
    if len(Q) > 4 * COARSE_STRIDE:
        coarse = np.zeros(len(Q), dtype=bool)
        coarse[::COARSE_STRIDE] = True
        coarse[-1] = True
        if np.any(np.asarray(in_collision_batch(Q[coarse]), dtype=bool)):
            return True
        Q = Q[~coarse]
    return bool(np.any(np.asarray(in_collision_batch(Q), dtype=bool)))


def straight_line_free(
    qa, qb, in_collision_batch: CollisionBatch, weights, max_displacement: float = 0.01
) -> bool:
    """True if every configuration on the line qa -> qb, checked so that no robot point moves more
    than ``max_displacement`` between checks (endpoints included), is collision-free."""
    n = interpolation_steps(qa, qb, weights, max_displacement)
    return not any_collision(densify(qa, qb, n), in_collision_batch)


# --------------------------------------------------------------------------- shortcutting
def _length(P: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))


def _reduce_vertices(P: np.ndarray, free: Callable[[np.ndarray, np.ndarray], bool]) -> np.ndarray:
    """Greedy: from each kept vertex jump to the farthest later vertex reachable by a free line."""
    out, i = [P[0]], 0
    while i < len(P) - 1:
        j = len(P) - 1
        while j > i + 1 and not free(P[i], P[j]):
            j -= 1
        out.append(P[j])
        i = j
    return np.array(out)


def _shortcut(P: np.ndarray, free, rng: np.random.Generator, attempts: int) -> np.ndarray:
    """Vertex reduction, then random shortcuts between points on two different edges (kept if free
    and shorter), then vertex reduction again."""
    P = _reduce_vertices(P, free)
    for _ in range(attempts):
        if len(P) < 3:
            break
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
        a, b = np.sort(rng.uniform(0.0, cum[-1], 2))
        ia = min(int(np.searchsorted(cum, a, side="right")) - 1, len(P) - 2)
        ib = min(int(np.searchsorted(cum, b, side="right")) - 1, len(P) - 2)
        if ia == ib:
            continue
        pa = P[ia] + (a - cum[ia]) / (cum[ia + 1] - cum[ia]) * (P[ia + 1] - P[ia])
        pb = P[ib] + (b - cum[ib]) / (cum[ib + 1] - cum[ib]) * (P[ib + 1] - P[ib])
        Q = np.concatenate([P[: ia + 1], [pa, pb], P[ib + 1 :]])
        if _length(Q) < _length(P) - 1e-9 and free(pa, pb):
            keep = np.r_[True, np.linalg.norm(np.diff(Q, axis=0), axis=1) > 1e-9]
            keep[-1] = True
            P = Q[keep]
    return _reduce_vertices(P, free)


# --------------------------------------------------------------------------- OMPL
@lru_cache(maxsize=1)
def _batch_motion_validator_class():
    """An OMPL MotionValidator subclass that checks a whole edge with one Python call (one batched
    collision query) instead of one call per interpolated state."""
    from ompl import base as ob

    class BatchMotionValidator(ob.MotionValidator):
        def __init__(self, si, check):
            super().__init__(si)
            self._check = check

        def checkMotion(self, s1, s2, *rest):
            return bool(self._check(s1, s2))

    return BatchMotionValidator


@contextmanager
def ompl_settings(seed: int) -> Iterator[None]:
    """OMPL's process-wide seed and log level for the duration of a block, restored afterwards.

    OMPL has no per-planner seed in its Python API: seeding its global seed generator makes every RNG
    created inside the block (state sampler, planner) reproducible; logging is silenced meanwhile."""
    from ompl import util as ou

    level, previous_seed = ou.getLogLevel(), ou.RNG.getSeed()
    ou.setLogLevel(ou.LOG_NONE)  # reseeding after RNGs exist logs an error, though it still reseeds
    try:
        ou.RNG.setSeed(int(seed) % (2**32 - 1) + 1)  # OMPL seeds must be > 0
        yield
    finally:
        ou.RNG.setSeed(previous_seed)
        ou.setLogLevel(level)


class _WorkBudget:
    """OMPL termination callable: true once RRT-Connect has asked more than ``iterations`` times (it asks
    once per iteration), or, with a ``time_limit``, once that many wall-clock seconds have passed."""

    def __init__(self, iterations: int, time_limit: float | None):
        self.iterations, self.used = iterations, 0
        self.deadline = None if time_limit is None else time.perf_counter() + time_limit

    def __call__(self) -> bool:
        self.used += 1
        if self.used > self.iterations:
            return True
        return self.deadline is not None and time.perf_counter() >= self.deadline


def _rrt_connect(qa, qb, in_collision_batch, lower, upper, weights, max_displacement, budget, seed):
    """Raw RRT-Connect path (k, d) from qa to qb, or None if none was found within ``budget``."""
    from ompl import base as ob
    from ompl import geometric as og

    d = len(qa)
    with ompl_settings(seed):
        space = ob.RealVectorStateSpace(d)
        bounds = ob.RealVectorBounds(d)
        for k in range(d):
            bounds.setLow(k, float(lower[k]))
            bounds.setHigh(k, float(upper[k]))
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)

        def to_np(state) -> np.ndarray:
            return np.fromiter((state[k] for k in range(d)), dtype=float, count=d)

        def is_valid(state) -> bool:
            return not bool(np.asarray(in_collision_batch(to_np(state)[None]), dtype=bool)[0])

        def check_motion(s1, s2) -> bool:
            return straight_line_free(to_np(s1), to_np(s2), in_collision_batch, weights, max_displacement)

        si.setStateValidityChecker(is_valid)
        # OMPL's own resolution, for anything that interpolates with it: a joint-space L2 step of
        # max_displacement / ||weights||_2 moves no robot point more than max_displacement
        # (Cauchy-Schwarz on sum_k w_k |dq_k|), as a fraction of the space's maximum extent.
        step = max_displacement / float(np.linalg.norm(weights))
        si.setStateValidityCheckingResolution(min(1.0, step / si.getMaximumExtent()))
        validator = _batch_motion_validator_class()(si, check_motion)
        si.setMotionValidator(validator)
        si.setup()

        start, goal = si.allocState(), si.allocState()
        for k in range(d):
            start[k], goal[k] = float(qa[k]), float(qb[k])
        ss = og.SimpleSetup(si)
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(og.RRTConnect(si))
        ss.solve(ob.PlannerTerminationCondition(budget))
        if not ss.haveExactSolutionPath():
            return None
        path = ss.getSolutionPath()
        return np.array([to_np(s) for s in path.getStates()])


def plan_segment(
    qa,
    qb,
    *,
    in_collision_batch: CollisionBatch,
    lower,
    upper,
    weights,
    max_displacement: float = 0.01,
    iterations: int = RRT_ITERATIONS,
    shortcuts: int = SHORTCUT_ATTEMPTS,
    time_limit: float | None = None,
    seed: int = 0,
    simplify: bool = True,
) -> Segment:
    """Collision-free path qa -> qb: the straight line if free, else RRT-Connect within ``iterations``
    (and, if given, ``time_limit`` seconds as an extra cap), shortcut by ``shortcuts`` attempts if
    ``simplify``, every edge re-verified. Work-counted budgets: the same seed gives the same path anywhere."""
    t0 = time.perf_counter()
    iterations = integer(iterations, "RRT-Connect iterations per leg", low=1, high=MAX_ITERATIONS)
    shortcuts = integer(shortcuts, "shortcut attempts per leg", low=0, high=MAX_ITERATIONS)
    if time_limit is not None:
        time_limit = number(
            time_limit, "planning time limit (s per leg)", low=0.0, low_open=True, high=MAX_PLAN_TIME
        )
    qa = np.asarray(qa, dtype=float).ravel()
    qb = np.asarray(qb, dtype=float).ravel()
    d = len(qa)
    lower = np.broadcast_to(np.asarray(lower, dtype=float), (d,))
    upper = np.broadcast_to(np.asarray(upper, dtype=float), (d,))
    weights = np.broadcast_to(np.asarray(weights, dtype=float), (d,))
    _check_ends(qa, qb, lower, upper, weights, in_collision_batch)

    def free(p, q) -> bool:
        return straight_line_free(p, q, in_collision_batch, weights, max_displacement)

    if free(qa, qb):
        return Segment(np.stack([qa, qb]), PathKind.STRAIGHT, time.perf_counter() - t0)

    budget = _WorkBudget(iterations, None if time_limit is None else time_limit - (time.perf_counter() - t0))
    raw = _rrt_connect(qa, qb, in_collision_batch, lower, upper, weights, max_displacement, budget, seed)
    if raw is None:
        cap = "" if time_limit is None else f" (or {time_limit:g} s)"
        raise NoPathError(
            f"RRT-Connect found no collision-free path from {np.round(qa, 4).tolist()} to "
            f"{np.round(qb, 4).tolist()} within {iterations} iterations{cap}"
        )
    raw[0], raw[-1] = qa, qb
    candidates = [raw]
    if simplify:
        candidates.insert(0, _shortcut(raw, free, np.random.default_rng(seed), shortcuts))
    used = min(budget.used, iterations)
    for P in candidates:  # final dense re-verification of every edge with our own check
        if all(free(p, q) for p, q in zip(P[:-1], P[1:])):
            return Segment(P, PathKind.RRT_CONNECT, time.perf_counter() - t0, used)
    raise PlanningError(
        "RRT-Connect path failed the dense edge re-check (is in_collision_batch deterministic?)"
    )


def _check_ends(qa, qb, lower, upper, weights, in_collision_batch) -> None:
    """InputError for misshapen ends, weights or bounds; PlanningError for an end in collision."""
    d = len(qa)
    if qb.shape != (d,):
        raise InputError(f"start and goal differ in size: {d} vs {qb.size}")
    if np.any(weights < 0) or not np.any(weights > 0):
        raise InputError("weights must be non-negative and not all zero")
    if np.any(lower >= upper):
        raise InputError("joint bounds need lower < upper for every joint")
    for name, q in (("start", qa), ("goal", qb)):
        if np.any(q < lower - 1e-9) or np.any(q > upper + 1e-9):
            raise InputError(f"{name} configuration {np.round(q, 4).tolist()} is outside the joint bounds")
    hit = [bool(np.asarray(in_collision_batch(q[None]), dtype=bool)[0]) for q in (qa, qb)]
    if all(hit):
        raise PlanningError(
            f"start {np.round(qa, 4).tolist()} and goal {np.round(qb, 4).tolist()} are both in collision"
        )
    if hit[0]:
        raise PlanningError(f"start configuration {np.round(qa, 4).tolist()} is in collision")
    if hit[1]:
        raise PlanningError(f"goal configuration {np.round(qb, 4).tolist()} is in collision")
