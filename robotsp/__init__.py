"""robotsp: RoboTSP (Suárez-Ruiz, Lembono, Pham, ICRA 2018) on a modern stack.

Step 1 orders the targets by a task-space TSP, Step 2 picks each target's configuration by an exact
shortest path through the layered configuration graph, Step 3 plans and times the motions."""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from ._version import __version__

if TYPE_CHECKING:
    from .cell import Cell, default_cell, load_cell
    from .end_effectors import Tool, pistol_drill, side_drill
    from .errors import InputError, PlanningError, RobotspError, SolverError, UnreachableError
    from .execution import execute
    from .layers import Layers, compute_layers
    from .methods import METHODS, solve
    from .metrics import METRICS, pairwise_cost
    from .problem import Problem, make_problem
    from .robot import Robot, RobotWorker, load_robot
    from .robot_registry import ROBOTS, RobotDescription
    from .scene import default_scene, floor, panel_plate
    from .sequence import shortest_layered_path
    from .shapes import Shape, ShapeKind
    from .solution import Leg, Solution, Status
    from .tasks import Tasks, airbus_panel, load_tasks
    from .tsp import TSP_SOLVERS, Tour, solve_tsp

#: where each public name lives: imported on first use, so that a command loads only what it needs
_WHERE = {
    "Cell": "cell",
    "default_cell": "cell",
    "load_cell": "cell",
    "InputError": "errors",
    "PlanningError": "errors",
    "RobotspError": "errors",
    "SolverError": "errors",
    "UnreachableError": "errors",
    "execute": "execution",
    "Layers": "layers",
    "compute_layers": "layers",
    "METHODS": "methods",
    "solve": "methods",
    "METRICS": "metrics",
    "pairwise_cost": "metrics",
    "Problem": "problem",
    "make_problem": "problem",
    "Robot": "robot",
    "RobotWorker": "robot",
    "load_robot": "robot",
    "ROBOTS": "robot_registry",
    "RobotDescription": "robot_registry",
    "default_scene": "scene",
    "floor": "scene",
    "panel_plate": "scene",
    "shortest_layered_path": "sequence",
    "Shape": "shapes",
    "ShapeKind": "shapes",
    "Leg": "solution",
    "Solution": "solution",
    "Status": "solution",
    "Tasks": "tasks",
    "airbus_panel": "tasks",
    "load_tasks": "tasks",
    "Tool": "end_effectors",
    "pistol_drill": "end_effectors",
    "side_drill": "end_effectors",
    "TSP_SOLVERS": "tsp",
    "Tour": "tsp",
    "solve_tsp": "tsp",
}


def __getattr__(name: str):
    try:
        module = _WHERE[name]
    except KeyError:
        raise AttributeError(f"module 'robotsp' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


__all__ = [
    "METHODS",
    "METRICS",
    "ROBOTS",
    "TSP_SOLVERS",
    "__version__",
    "airbus_panel",
    "Cell",
    "compute_layers",
    "default_cell",
    "default_scene",
    "execute",
    "floor",
    "InputError",
    "Layers",
    "Leg",
    "load_cell",
    "load_robot",
    "load_tasks",
    "make_problem",
    "pairwise_cost",
    "panel_plate",
    "pistol_drill",
    "PlanningError",
    "Problem",
    "Robot",
    "RobotDescription",
    "RobotspError",
    "RobotWorker",
    "Shape",
    "ShapeKind",
    "shortest_layered_path",
    "side_drill",
    "Solution",
    "solve",
    "solve_tsp",
    "SolverError",
    "Status",
    "Tasks",
    "Tool",
    "Tour",
    "UnreachableError",
]
