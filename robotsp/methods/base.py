"""The method contract: a route from a Problem to a Solution."""

from __future__ import annotations

import inspect
from typing import Any, Protocol

from ..problem import Problem
from ..solution import Solution


class Method(Protocol):
    """A task sequencing method. ``solve`` takes the problem and the method's own keyword-only options
    (each with a default); it returns a Solution, one without a sequence if it stopped with no answer."""

    name: str
    display_name: str

    # (*args: Any, **options: Any) is how a type checker accepts any set of keyword-only options
    def solve(self, problem: Problem, *args: Any, **options: Any) -> Solution: ...


def option_names(method: Method) -> tuple[str, ...]:
    """The keyword options ``method.solve`` accepts, in declaration order."""
    params = inspect.signature(method.solve).parameters.values()
    return tuple(p.name for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY)
