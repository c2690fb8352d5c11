"""Step 3: collision-free, time-parameterised motion through a solution's configurations, and its duration."""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
from tqdm.auto import tqdm

from .errors import PlanningError
from .planning import plan_segment
from .solution import Solution
from .timing import time_path, time_straight

MAX_DISPLACEMENT = 0.01  # m: no robot point moves more than this between two collision checks


def execute(solution: Solution, robot, *, seed: int = 0, time_limit: float = 2.0,
            max_displacement: float = MAX_DISPLACEMENT, progress: bool = False) -> Solution:
    """Plan every leg home → targets → home (straight joint line where free, else RRT-Connect and shortcutting,
    ``time_limit`` seconds per leg, seed ``seed + leg``) and time it under the robot's limits.

    A leg that cannot be planned is listed in ``failures`` with its two endpoints; the solution is then
    incomplete and has no execution time."""
    if not solution.solved:
        return solution
    path = solution.path
    labels = solution.leg_labels()
    w = robot.joint_weights
    max_step = max_displacement / np.linalg.norm(w)  # joint-space L2 step that moves no point further

    def free(Q):
        return ~robot.in_collision(Q)

    trajs, kinds, failures = [], [], []
    t_plan = t_time = 0.0
    for k in tqdm(range(len(path) - 1), desc="plan", disable=not progress, leave=False):
        t0 = time.process_time()
        try:
            seg = plan_segment(path[k], path[k + 1], in_collision_batch=robot.in_collision, lower=robot.lower,
                               upper=robot.upper, weights=w, max_displacement=max_displacement,
                               time_limit=time_limit, seed=seed + k)
        except PlanningError as e:
            t_plan += time.process_time() - t0
            failures.append({"leg": k, "from": labels[k][0], "to": labels[k][1], "reason": str(e)})
            trajs.append(None)
            kinds.append("failed")
            continue
        t1 = time.process_time()
        if seg.kind == "straight":
            traj = time_straight(seg.waypoints[0], seg.waypoints[-1], robot.velocity, robot.acceleration)
        else:
            traj = time_path(seg.waypoints, robot.velocity, robot.acceleration, is_valid_batch=free, max_step=max_step)
        t_plan += t1 - t0
        t_time += time.process_time() - t1
        trajs.append(traj)
        kinds.append(seg.kind)
    cpu = {**solution.cpu_time, "plan": t_plan, "timeparam": t_time}
    return replace(solution, trajectories=tuple(trajs), segment_kinds=tuple(kinds), failures=tuple(failures), cpu_time=cpu)
