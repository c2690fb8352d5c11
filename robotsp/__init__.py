"""robotsp: RoboTSP (Suárez-Ruiz, Lembono, Pham, ICRA 2018) on a modern stack.

Step 1 orders the targets by a task-space TSP, Step 2 picks each target's configuration by an exact
shortest path through the layered configuration graph, Step 3 plans and times the motions."""
from .errors import InputError, PlanningError, RobotspError, UnreachableError
from .ik import Layers, compute_layers
from .methods import METHODS, Problem, make_problem, solve
from .metrics import METRICS, pairwise_cost
from .robot import ROBOTS, Drill, Robot, load_robot
from .scene import Obstacle, default_scene, floor, panel_plate
from .sequence import shortest_layered_path
from .solution import Solution
from .tasks import Tasks, airbus_panel, load_tasks
from .tsp import TSP_SOLVERS, Tour, solve_tsp

__all__ = [
    "InputError", "PlanningError", "RobotspError", "UnreachableError",
    "Layers", "compute_layers", "METHODS", "Problem", "make_problem", "solve",
    "METRICS", "pairwise_cost", "ROBOTS", "Drill", "Robot", "load_robot",
    "Obstacle", "default_scene", "floor", "panel_plate", "shortest_layered_path", "Solution",
    "Tasks", "airbus_panel", "load_tasks", "TSP_SOLVERS", "Tour", "solve_tsp",
]
__version__ = "0.1.0"
