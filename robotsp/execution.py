"""Step 3: collision-free, time-parameterised motion through a solution's configurations, and its duration."""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
from tqdm.auto import tqdm

from .errors import NoPathError, PlanningError
from .planning import MAX_PLAN_TIME, PathKind, plan_segment
from .robot import Robot, RobotWorker
from .solution import Leg, Solution
from .timing import time_path, time_straight

MAX_DISPLACEMENT = 0.01  # m: no robot point moves more than this between two collision checks
#: a leg RRT-Connect cannot plan within its budget gets one more try with this many times the budget
RETRY_FACTOR = 5


def execute(
    solution: Solution,
    robot: Robot,
    *,
    seed: int = 0,
    time_limit: float = 2.0,
    max_displacement: float = MAX_DISPLACEMENT,
    progress: bool = False,
    worker: RobotWorker | None = None,
) -> Solution:
    """Plan every leg home → targets → home (straight joint line where free, else RRT-Connect and
    shortcutting, ``time_limit`` seconds per leg, seed ``seed + leg``; a leg RRT-Connect cannot plan in that
    time is tried once more with RETRY_FACTOR times the budget) and time it under the robot's limits.

    A leg that cannot be planned or timed becomes a failed ``Leg`` naming why; the solution is then
    incomplete and has no execution time. A solution without a sequence is returned as it is."""
    if not solution.solved:
        return solution
    worker = robot.worker() if worker is None else worker
    path = solution.path
    labels = solution.leg_labels()
    w = robot.joint_weights
    max_step = max_displacement / np.linalg.norm(w)  # joint-space L2 step that moves no point further

    def free(Q):
        return ~worker.in_collision(Q)

    legs = []
    t_plan = t_time = 0.0
    for k in tqdm(range(len(path) - 1), desc="plan", disable=not progress, leave=False):
        t0 = time.process_time()
        t1 = None
        try:
            seg = _plan(path[k], path[k + 1], worker, robot, w, max_displacement, time_limit, seed + k)
            t1 = time.process_time()
            if seg.kind is PathKind.STRAIGHT:
                traj = time_straight(seg.waypoints[0], seg.waypoints[-1], robot.velocity, robot.acceleration)
            else:
                traj = time_path(
                    seg.waypoints, robot.velocity, robot.acceleration, is_valid_batch=free, max_step=max_step
                )
        except PlanningError as e:
            legs.append(Leg(k, *labels[k], None, None, str(e)))
        else:
            legs.append(Leg(k, *labels[k], seg.kind, traj))
        t2 = time.process_time()
        t_plan += (t1 or t2) - t0
        t_time += t2 - (t1 or t2)
    cpu = {**solution.stage_cpu, "plan": t_plan, "timeparam": t_time}
    return replace(solution, legs=tuple(legs), stage_cpu=cpu)


def _plan(
    qa, qb, worker: RobotWorker, robot: Robot, weights, max_displacement: float, time_limit: float, seed: int
):
    """plan_segment, and once more with RETRY_FACTOR times the budget when RRT-Connect found no path."""
    kw = dict(in_collision_batch=worker.in_collision_until_first, lower=robot.lower, upper=robot.upper,
              weights=weights, max_displacement=max_displacement, seed=seed)  # fmt: skip
    try:
        return plan_segment(qa, qb, time_limit=time_limit, **kw)
    except NoPathError:
        return plan_segment(qa, qb, time_limit=min(RETRY_FACTOR * time_limit, MAX_PLAN_TIME), **kw)
