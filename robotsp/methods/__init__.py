"""Methods from a Problem to a Solution, listed in ``METHODS`` and chosen by name; ``solve`` is the entry
point. Adding a method: a module with a class satisfying ``Method``, and one entry in the list below."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..problem import Problem, make_problem
from ..registry import Registry
from ..robot import Robot
from ..solution import Solution
from ..tasks import Tasks
from .base import Method, option_names
from .gtsp import GTSPMethod
from .robotsp import RoboTSP
from .robotsp_plus import RoboTSPPlus
from .tsp_cspace import TspCSpace

METHODS: Registry[Method] = Registry("method", [
    RoboTSP(),
    RoboTSPPlus(),
    TspCSpace(),
    GTSPMethod("gtsp_lkh", "lkh", "GTSP (LKH)"),
    GTSPMethod("gtsp_pyvrp", "pyvrp", "GTSP (PyVRP)"),
    GTSPMethod("exact", "exact", "exact"),
])  # fmt: skip

__all__ = ["METHODS", "Method", "option_names", "solve"]


def solve(
    tasks: Tasks,
    robot: Robot | None = None,
    *,
    method: str = "robotsp",
    step_size: float = np.pi / 4,
    metric: str = "max_joint_diff",
    skip_unreachable: bool = False,
    problem: Problem | None = None,
    **options,
) -> Solution:
    """Solve a task sequencing problem with the named method (default: RoboTSP Steps 1–2).

    Pass ``problem`` to reuse configurations already computed; other keyword options go to the method,
    which must accept each of them (see ``option_names``)."""
    m = METHODS.get(method)
    accepted = option_names(m)
    unknown = [k for k in options if k not in accepted]
    if unknown:
        takes = ", ".join(accepted) or "no options"
        raise InputError(f"method {method} does not take option(s) {', '.join(unknown)} (it takes: {takes})")
    if problem is None:
        problem = make_problem(
            tasks, robot, step_size=step_size, metric=metric, skip_unreachable=skip_unreachable
        )
    return m.solve(problem, **options)
