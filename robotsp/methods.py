"""Methods from (tasks, robot) to a Solution, chosen by name; ``solve`` is the one entry point."""
from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .ik import Layers, compute_layers
from .metrics import METRICS, pairwise_cost
from .registry import Registry
from .robot import Robot, load_robot
from .scene import default_scene
from .sequence import shortest_layered_path
from .solution import Solution
from .tasks import Tasks
from .tsp import TSP_SOLVERS, solve_tsp

METHODS: Registry = Registry("method")


@dataclass(frozen=True, eq=False)
class Problem:
    """A task sequencing instance: targets, robot (with its scene), every valid configuration per target,
    and the configuration-space metric that costs a move."""

    tasks: Tasks
    robot: Robot
    layers: Layers
    metric: str
    ik_time: float = 0.0

    def cost(self, A, B) -> np.ndarray:
        """(len(A), len(B)) metric cost between two sets of configurations."""
        r = self.robot
        return pairwise_cost(self.metric, A, B, velocity=r.velocity, acceleration=r.acceleration,
                             weights=r.joint_weights)

    @property
    def home(self) -> np.ndarray:
        return self.robot.home

    @cached_property
    def home_tool_position(self) -> np.ndarray:
        return self.robot.tool_pose(self.home)[:3, 3]

    def task_points(self) -> np.ndarray:
        """Task-space TSP nodes: the home's tool position, then each kept target's tool position."""
        return np.vstack([self.home_tool_position, self.tasks.tool_positions[self.layers.rows]])

    def solution(self, method: str, rows, choice, cpu_time: dict, **extra) -> Solution:
        """A Solution visiting the kept targets at layer positions ``rows`` with layer-local ``choice``."""
        rows, choice = np.asarray(rows, int), np.asarray(choice, int)
        L = self.layers
        configs = L.configs[L.offsets[rows] + choice] if len(rows) else np.zeros((0, self.robot.dof))
        path = np.vstack([self.home, configs, self.home])
        legs = np.array([self.cost(path[k:k + 1], path[k + 1:k + 2])[0, 0] for k in range(len(path) - 1)])
        return Solution(method=method, order=L.targets[rows], configurations=configs, home=self.home.copy(),
                        cspace_cost=float(legs.sum()), num_configurations=L.total, cpu_time={"ik": self.ik_time, **cpu_time},
                        metric=self.metric, step_size=L.step, skipped=tuple(int(i) for i in L.skipped), **extra)


    def unsolved(self, method: str, cpu_time: dict, **extra) -> Solution:
        """A Solution saying the method produced no sequence (e.g. stopped by its time limit)."""
        L = self.layers
        return Solution(method=method, order=np.zeros(0, int), configurations=np.zeros((0, self.robot.dof)),
                        home=self.home.copy(), cspace_cost=float("inf"), num_configurations=L.total,
                        cpu_time={"ik": self.ik_time, **cpu_time}, metric=self.metric, step_size=L.step,
                        skipped=tuple(int(i) for i in L.skipped), solved=False, **extra)


def make_problem(tasks: Tasks, robot: Robot | None = None, *, step_size: float = np.pi / 4,
                 metric: str = "max_joint_diff", skip_unreachable: bool = False) -> Problem:
    """Compute every valid configuration of every target (timed as the ``ik`` stage)."""
    METRICS.get(metric)
    if robot is None:
        robot = load_robot("ur5", default_scene(tasks))
    t0 = time.process_time()
    layers = compute_layers(tasks, robot, step_size, skip_unreachable=skip_unreachable)
    return Problem(tasks, robot, layers, metric, time.process_time() - t0)


def solve(tasks: Tasks, robot: Robot | None = None, *, method: str = "robotsp", step_size: float = np.pi / 4,
          metric: str = "max_joint_diff", skip_unreachable: bool = False, problem: Problem | None = None,
          **options) -> Solution:
    """Solve a task sequencing problem with the named method (default: RoboTSP Steps 1–2).

    Pass ``problem`` to reuse configurations already computed; other keyword options go to the method."""
    fn = METHODS.get(method)
    if problem is None:
        problem = make_problem(tasks, robot, step_size=step_size, metric=metric, skip_unreachable=skip_unreachable)
    return fn(problem, **options)


@METHODS.register("robotsp")
def robotsp(problem: Problem, *, tsp: str = "two_opt", seed: int = 0, time_limit: float | None = None) -> Solution:
    """RoboTSP: Step 1, a TSP over the targets in task space (home included); Step 2, the best
    configuration per target for that order, exactly, by dynamic programming over the layered graph."""
    TSP_SOLVERS.get(tsp)
    t0 = time.process_time()
    tour = solve_tsp(problem.task_points(), solver=tsp, start=0, seed=seed, time_limit=time_limit)
    rows = np.asarray(tour.tour[1:], dtype=int) - 1
    t1 = time.process_time()
    L = problem.layers
    best = shortest_layered_path([L.layer(i) for i in rows], problem.home, problem.home, problem.cost)
    t2 = time.process_time()
    return problem.solution("robotsp", rows, best.choice, {"tsp": t1 - t0, "sequence": t2 - t1},
                            info={"tsp_solver": tsp, "tsp_cost": tour.cost, "tsp_optimal": tour.optimal})


from . import baselines  # noqa: E402,F401  -- registers the paper's competitor methods
