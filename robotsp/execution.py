"""Step 3: collision-free, time-parameterised motion through a solution's configurations, and its duration."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
from tqdm.auto import tqdm

from .errors import NoPathError, PlanningError
from .planning import PathKind, PlanBudget, plan_segment, straight_line_free
from .robot import Robot, RobotWorker
from .solution import Leg, Solution
from .timing import Trajectory, time_path, time_straight

MAX_DISPLACEMENT = 0.01  # m: no robot point moves more than this between two collision checks


@dataclass(frozen=True)
class PlannedLeg:
    """One leg's outcome: its path kind and trajectory, or why it could not be planned."""

    kind: PathKind | None
    trajectory: Trajectory | None
    reason: str = ""
    unconnectable: bool = False  # the planner found no path within its budget (not a fault at an end)

    @property
    def failed(self) -> bool:
        return self.trajectory is None

    def leg(self, index: int, start, end) -> Leg:
        return Leg(index, start, end, self.kind, self.trajectory, self.reason)


@dataclass(eq=False)
class LegPlanner:
    """Plans and times legs for one robot under one budget, and counts the CPU seconds of each part."""

    robot: Robot
    budget: PlanBudget = field(default_factory=PlanBudget)
    max_displacement: float = MAX_DISPLACEMENT
    worker: RobotWorker | None = None
    cpu: dict = field(default_factory=lambda: {"plan": 0.0, "timeparam": 0.0})

    def __post_init__(self):
        self.worker = self.robot.worker() if self.worker is None else self.worker

    def straight_free(self, qa, qb) -> bool:
        """True if the straight joint line qa -> qb is collision-free (checked as plan_segment checks it)."""
        t0 = time.process_time()
        free = straight_line_free(qa, qb, self.worker.in_collision_until_first, self.robot.joint_weights,
                                  self.max_displacement)  # fmt: skip
        self.cpu["plan"] += time.process_time() - t0
        return free

    def plan(self, qa, qb, seed: int, budget: PlanBudget | None = None) -> PlannedLeg:
        """The leg qa -> qb: straight joint line where free, else RRT-Connect and shortcutting (seed
        ``seed``, within ``budget``, default the planner's), timed under the robot's limits; a failure is
        recorded, not raised."""
        r, w = self.robot, self.robot.joint_weights
        t0 = time.process_time()
        try:
            seg = plan_segment(qa, qb, in_collision_batch=self.worker.in_collision_until_first, lower=r.lower,
                               upper=r.upper, weights=w, max_displacement=self.max_displacement, seed=seed,
                               **(budget or self.budget).kwargs())  # fmt: skip
        except PlanningError as e:
            self.cpu["plan"] += time.process_time() - t0
            return PlannedLeg(None, None, str(e), unconnectable=isinstance(e, NoPathError))
        t1 = time.process_time()
        self.cpu["plan"] += t1 - t0
        try:
            if seg.kind is PathKind.STRAIGHT:
                traj = time_straight(seg.waypoints[0], seg.waypoints[-1], r.velocity, r.acceleration)
            else:
                max_step = self.max_displacement / np.linalg.norm(w)  # joint L2 step moving no point further
                free = lambda Q: ~self.worker.in_collision(Q)  # noqa: E731
                traj = time_path(
                    seg.waypoints, r.velocity, r.acceleration, is_valid_batch=free, max_step=max_step
                )
        except PlanningError as e:
            return PlannedLeg(None, None, str(e))
        finally:
            self.cpu["timeparam"] += time.process_time() - t1
        return PlannedLeg(seg.kind, traj)


def execute(
    solution: Solution,
    robot: Robot,
    *,
    seed: int = 0,
    budget: PlanBudget | None = None,
    progress: bool = False,
    worker: RobotWorker | None = None,
) -> Solution:
    """Plan every leg home → targets → home once, as the sequence stands (straight joint line where free,
    else RRT-Connect and shortcutting within ``budget``, seed ``seed + leg``), and time it under the robot's
    limits. ``robotsp.step3.plan_motion`` repairs the legs this leaves unplanned.

    A leg that cannot be planned or timed becomes a failed ``Leg`` naming why; the solution is then
    incomplete and has no execution time. A solution without a sequence is returned as it is."""
    if not solution.solved:
        return solution
    planner = LegPlanner(robot, budget or PlanBudget(), worker=worker)
    path, labels = solution.path, solution.leg_labels()
    legs = [
        planner.plan(path[k], path[k + 1], seed + k).leg(k, *labels[k])
        for k in tqdm(range(len(path) - 1), desc="plan", disable=not progress, leave=False)
    ]
    return replace(solution, legs=tuple(legs), stage_cpu={**solution.stage_cpu, **planner.cpu})
