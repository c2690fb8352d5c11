"""The paper's Step 3, re-implemented to reproduce its execution times: every leg planned by OpenRAVE's BiRRT
(``robotsp.birrt``) with the paper's 100 iterations, the path timed as OpenRAVE's ParabolicSmoother times it
(rest to rest through the path's corners, then the paper's 30 random parabolic shortcuts,
``robotsp.parabolic``), planned both ways and the faster kept (the authors' ``try_swap``); a leg it cannot
plan makes the execution time infinite, as in the authors' script. OpenRAVE restarts the planner's and the
smoother's random generators from a fixed seed (the planner parameters', 0 unless set) at every planning
call, so one planner seed here fixes the draws of every leg and both its ways, as one run of the authors'
script did. A reproduction tool: robotsp's own Step 3 is ``robotsp.step3``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .birrt import STEP_LENGTH, birrt
from .execution import MAX_DISPLACEMENT
from .parabolic import DynamicPath, RampND
from .planning import any_collision, polyline_samples, straight_line_free
from .robot import Robot, RobotWorker
from .solution import Solution
from .validate import integer
from .validate import seeds as check_seeds

#: BiRRT iterations per leg (the paper's script: max_iters)
ITERATIONS = 100
#: ParabolicSmoother shortcut iterations per leg (the paper's script: max_ppiters)
SMOOTHING = 30
#: The smoother keeps a shortcut only if it saves more than this (s): OpenRAVE's mintimestep, 0.99 step length
MIN_GAIN = 0.99 * STEP_LENGTH
#: Two consecutive path segments are merged where |(a·b)² − |a|²|b|²| is below this (ParabolicSmoother's test,
#: 100 EpsilonX², EpsilonX = 1e-5)
COLLINEAR = 100 * 1e-5**2
#: The generators of one planning call, both seeded by the planner seed: BiRRT's and the smoother's
PLANNER_STREAM, SMOOTHER_STREAM = 0, 1


@dataclass(frozen=True)
class PaperLeg:
    """One leg under the paper's Step 3: its duration (inf if neither direction found a path) and whether
    BiRRT had to go around an obstacle (False where the straight joint line was free)."""

    duration: float
    around: bool
    random: bool = True  # the outcome depends on the seed (False: a straight line, the same for every seed)


@dataclass(frozen=True)
class PaperStep3:
    """A solution's legs under the paper's Step 3 and their total (inf if a leg failed, as in its script)."""

    legs: tuple[PaperLeg, ...]

    @property
    def execution_time(self) -> float:
        return float(sum(leg.duration for leg in self.legs))

    @property
    def around(self) -> int:
        """Legs planned around an obstacle."""
        return sum(leg.around for leg in self.legs)

    @property
    def around_time(self) -> float:
        return float(sum(leg.duration for leg in self.legs if leg.around))

    @property
    def failures(self) -> int:
        return sum(not np.isfinite(leg.duration) for leg in self.legs)


class PaperPlanner:
    """Plans legs for one robot as the paper's Step 3 did; collision checks as robotsp's own planner does them
    (no robot point moves more than MAX_DISPLACEMENT between two checks)."""

    def __init__(self, robot: Robot, worker: RobotWorker | None = None):
        self.robot = robot
        self.worker = robot.worker() if worker is None else worker
        self.weights = np.asarray(robot.joint_weights, dtype=float)

    def segment_free(self, q0, q1) -> bool:
        return straight_line_free(
            q0, q1, self.worker.in_collision_until_first, self.weights, MAX_DISPLACEMENT
        )

    def first_blocked(self, walk: np.ndarray) -> int:
        """Index of the first segment of ``walk`` that collides, or the number of segments if none does."""
        steps = np.abs(np.diff(walk, axis=0)) @ self.weights
        n = np.maximum(1, np.ceil(steps / MAX_DISPLACEMENT - 1e-12).astype(int))
        seg, frac = polyline_samples(n)
        points = walk[seg] + frac[:, None] * (walk[seg + 1] - walk[seg])
        hit = np.asarray(self.worker.in_collision_until_first(points), dtype=bool)
        return int(seg[np.argmax(hit)]) if hit.any() else len(n)

    def ramp_free(self, ramp: RampND) -> bool:
        """The ramp collides nowhere, sampled so that no robot point moves more than MAX_DISPLACEMENT between
        samples: each joint's speed is piecewise linear, so the ramp's fastest moment is one of its joints'
        switch times or an end."""
        times = [ramp.start, ramp.stop] + [t for r in ramp.ramps for t in (r.t1, r.t2)]
        tau = np.array([t for t in times if ramp.start <= t <= ramp.stop]) - ramp.start
        speed = float(np.max(np.abs(ramp.evaluate(tau, 1)) @ self.weights))
        n = max(2, int(np.ceil(speed * ramp.duration / MAX_DISPLACEMENT)) + 1)
        Q = ramp.evaluate(np.linspace(0.0, ramp.duration, n), 0)
        return not any_collision(Q, self.worker.in_collision_until_first)

    def one_way(self, qa, qb, seed: int, iterations: int, smoothing: int) -> tuple[DynamicPath, int] | None:
        """BiRRT's path qa → qb, timed through its corners and smoothed, and the number of those corners (2:
        a straight line); None if BiRRT found none. BiRRT and the smoother each start a generator seeded by
        ``seed``, as OpenRAVE's planners do at every call."""
        r = self.robot
        path = birrt(qa, qb, first_blocked=self.first_blocked, segment_free=self.segment_free, lower=r.lower,
                     upper=r.upper, rng=np.random.default_rng((seed, PLANNER_STREAM)),
                     iterations=iterations)  # fmt: skip
        if path is None:
            return None
        corners = milestones(path)
        timed = DynamicPath.from_milestones(corners, r.velocity, r.acceleration)
        smoother = np.random.default_rng((seed, SMOOTHER_STREAM))
        timed.shortcut(smoothing, smoother, self.ramp_free, lower=r.lower, upper=r.upper, whole_first=True,
                       min_gain=MIN_GAIN)  # fmt: skip
        return timed, len(corners)

    def leg(self, qa, qb, seed: int, iterations: int = ITERATIONS, smoothing: int = SMOOTHING) -> PaperLeg:
        """Both ways (qa → qb, then qb → qa reversed), each a planning call of its own, the faster kept.
        Where the first way is the straight line (BiRRT's first extensions reached the goal along it, and it
        stays one ramp), the other way is its mirror image, of the same duration, and neither depends on the
        seed."""
        qa, qb = np.asarray(qa, dtype=float), np.asarray(qb, dtype=float)
        around = not self.segment_free(qa, qb)
        first = self.one_way(qa, qb, seed, iterations, smoothing)
        if first is not None and first[1] == 2 and len(first[0].ramps) == 1:
            return PaperLeg(first[0].duration, around, random=False)
        ways = (first, self.one_way(qb, qa, seed, iterations, smoothing))
        times = [way[0].duration for way in ways if way is not None]
        return PaperLeg(min(times) if times else float("inf"), around)


def milestones(path: np.ndarray) -> np.ndarray:
    """The path's corners, as ParabolicSmoother reads a planned path: a point on the line of the previous two
    replaces the last one, a point equal to the last is dropped."""
    out = [path[0]]
    for q in path[1:]:
        if len(out) >= 2:
            a, b = out[-2] - q, out[-1] - q
            if abs(float(a @ b) ** 2 - float(a @ a) * float(b @ b)) < COLLINEAR:
                out[-1] = q
                continue
        if float(np.sum(np.abs(q - out[-1]))) <= len(q) * np.finfo(float).eps:
            continue
        out.append(q)
    return np.array(out)


def paper_step3(
    solution: Solution,
    robot: Robot,
    *,
    seeds: Sequence[int] = (0,),
    iterations: int = ITERATIONS,
    smoothing: int = SMOOTHING,
    worker: RobotWorker | None = None,
) -> list[PaperStep3]:
    """Every leg of ``solution`` (home → targets → home, its configurations as chosen) under the paper's
    Step 3, once per planner seed (every leg of seed s starts from the same draws, as in one run of the
    authors' script); a leg that does not depend on the seed is planned once for all of them."""
    integer(iterations, "BiRRT iterations", low=1)
    integer(smoothing, "smoothing iterations", low=0)
    seeds = check_seeds(seeds)
    planner = PaperPlanner(robot, worker)
    path = solution.path
    legs: list[list[PaperLeg]] = [[] for _ in seeds]
    for k in range(len(path) - 1):
        first = planner.leg(path[k], path[k + 1], seeds[0], iterations, smoothing)
        legs[0].append(first)
        for i, s in enumerate(seeds[1:], start=1):
            legs[i].append(planner.leg(path[k], path[k + 1], s, iterations, smoothing) if first.random
                           else first)  # fmt: skip
    return [PaperStep3(tuple(run)) for run in legs]
