"""A task sequencing instance: targets, robot, every valid configuration per target, and the C-space
metric."""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .cell import Cell, default_cell
from .layers import Layers, compute_layers
from .metrics import METRICS, leg_costs, pairwise_cost
from .robot import Robot
from .solution import Solution
from .tasks import Tasks
from .validate import instance


@dataclass(frozen=True, eq=False)
class Problem:
    """Targets, robot (with its scene), every valid configuration per target (``layers``), and the
    configuration-space metric that costs a move. Methods turn a Problem into a Solution."""

    tasks: Tasks
    robot: Robot
    layers: Layers
    metric: str
    ik_time: float = 0.0

    def __post_init__(self):
        METRICS.get(self.metric)

    def cost(self, A, B) -> np.ndarray:
        """(len(A), len(B)) metric cost between two sets of configurations."""
        r = self.robot
        return pairwise_cost(
            self.metric, A, B, velocity=r.velocity, acceleration=r.acceleration, weights=r.joint_weights
        )

    def path_legs(self, Q) -> np.ndarray:
        """Metric cost of each consecutive move along the configuration sequence Q."""
        r = self.robot
        return leg_costs(
            self.metric, Q, velocity=r.velocity, acceleration=r.acceleration, weights=r.joint_weights
        )

    @property
    def home(self) -> np.ndarray:
        return self.robot.home

    @cached_property
    def home_tool_position(self) -> np.ndarray:
        return self.robot.tool_pose(self.home)[:3, 3]

    def task_points(self) -> np.ndarray:
        """Task-space TSP nodes: the home's tool position, then each kept target's tool position."""
        return np.vstack([self.home_tool_position, self.tasks.tool_positions[self.layers.rows]])

    def configurations(self, rows, choice) -> np.ndarray:
        """The configurations at layer positions ``rows`` with layer-local indices ``choice``."""
        L = self.layers
        rows, choice = np.asarray(rows, int), np.asarray(choice, int)
        return L.configs[L.offsets[rows] + choice] if len(rows) else np.zeros((0, self.robot.dof))

    def solution(self, method: str, rows, choice, stage_cpu: dict, **extra) -> Solution:
        """A Solution visiting the kept targets at layer positions ``rows`` with layer-local ``choice``."""
        rows = np.asarray(rows, int)
        configs = self.configurations(rows, choice)
        cost = float(self.path_legs(np.vstack([self.home, configs, self.home])).sum())
        L = self.layers
        return self._solution(
            method,
            L.targets[rows],
            configs,
            cost,
            stage_cpu,
            targets=self.targets_record(L.rows[rows]),
            **extra,
        )

    def _solution(self, method: str, order, configs, cost: float, stage_cpu: dict, **extra) -> Solution:
        L = self.layers
        return Solution(
            method=method,
            order=order,
            configurations=configs,
            home=self.home.copy(),
            cspace_cost=cost,
            num_configurations=L.total,
            stage_cpu={"ik": self.ik_time, **stage_cpu},
            metric=self.metric,
            step_size=L.step,
            skipped=tuple(int(i) for i in L.skipped),
            robot=self.robot.to_dict(),
            **extra,
        )

    def targets_record(self, rows) -> dict:
        """What a solution file records of the targets at these rows of the tasks, in this order."""
        t = self.tasks
        d = {
            "standoff": t.standoff,
            "positions": t.positions[rows].tolist(),
            "directions": t.directions[rows].tolist(),
        }
        if t.orientations is not None:
            d["orientations"] = t.orientations[rows].tolist()
        return d

    def unsolved(self, method: str, stage_cpu: dict, **extra) -> Solution:
        """A Solution saying the method produced no sequence (e.g. stopped by its time limit)."""
        return self._solution(method, None, None, float("inf"), stage_cpu, **extra)


def make_problem(
    tasks: Tasks,
    robot: Robot | Cell | None = None,
    *,
    step_size: float = np.pi / 4,
    metric: str = "max_joint_diff",
    skip_unreachable: bool = False,
) -> Problem:
    """Compute every valid configuration of every target (timed as the ``ik`` stage). ``robot`` is a Robot
    (the targets as given), or a Cell (its robot; the targets with its standoff and free DoF); the default
    is the default cell (``data/cells/airbus_vs060.yaml``)."""
    METRICS.get(metric)
    instance(tasks, Tasks, "tasks")
    instance(robot, (Robot, Cell, None), "robot")
    if robot is None:
        robot = default_cell()
    if isinstance(robot, Cell):
        tasks, robot = robot.targets(tasks), robot.robot
    t0 = time.process_time()
    layers = compute_layers(tasks, robot, step_size, skip_unreachable=skip_unreachable)
    return Problem(tasks, robot, layers, metric, time.process_time() - t0)
