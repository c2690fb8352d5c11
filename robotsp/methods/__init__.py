"""Methods from a Problem to a Solution, listed in ``METHODS`` and chosen by name; ``solve`` is the entry
point. Adding a method: a module with a class satisfying ``Method``, and one entry in the list below."""

from __future__ import annotations

import inspect
import textwrap

import numpy as np

from ..errors import InputError
from ..metrics import METRICS
from ..problem import Problem, make_problem
from ..registry import Registry
from ..robot import Robot
from ..solution import Solution
from ..tasks import Tasks
from ..tsp import TSP_SOLVERS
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

__all__ = ["METHODS", "Method", "catalogue", "option_names", "solve"]


def _summary(member) -> str:
    """The first sentence of a registered member's class docstring, on one line."""
    doc = " ".join((type(member).__doc__ or "").split("\n\n")[0].split())
    if hasattr(member, "solver"):
        doc = doc.replace("``solver``", f"``{member.solver}``")
    return doc.split(". ")[0].rstrip(".")


def _options(method: Method) -> str:
    params = inspect.signature(method.solve).parameters
    return ", ".join(f"{n}={params[n].default!r}" for n in option_names(method)) or "none"


def catalogue() -> str:
    """The registered methods (with their options and defaults), metrics and Step 1 TSP solvers, as text."""
    lines = ["Methods (``method``) and their options, with defaults (``time_limit`` in seconds):"]
    lines += [f"    {m.name}: {_summary(m)}. Options: {_options(m)}." for m in METHODS.values()]
    lines += ["", "Metrics (``metric``):"]
    lines += [f"    {m.name}: {_summary(m)}." for m in METRICS.values()]
    lines += ["", "Step 1 TSP solvers (option ``tsp`` of robotsp and tsp_cspace):"]
    lines += [f"    {s.name}: {_summary(s)}." for s in TSP_SOLVERS.values()]
    return "\n".join(lines)


def _listing_the_registries(fn):
    """``fn`` with the catalogue appended to its docstring, so that help() lists what is registered now."""
    fn.__doc__ = f"{fn.__doc__}\n\n{textwrap.indent(catalogue(), '    ')}"
    return fn


@_listing_the_registries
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

    ``step_size`` is the free-DoF discretisation step in radians (the command line's ``--step-size`` is in
    degrees); ``metric`` names the C-space edge cost; ``skip_unreachable`` drops targets with no valid
    configuration instead of raising UnreachableError. Pass ``problem`` to reuse configurations already
    computed; other keyword options go to the method, which must accept each of them (``option_names``).
    ``robotsp.execute`` then plans and times the motions (Step 3)."""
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
