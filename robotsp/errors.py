"""Exceptions robotsp raises for bad input and for work it could not finish."""


class RobotspError(Exception):
    """Base class: every error robotsp raises on purpose; the CLI prints its message as one line."""


class InputError(RobotspError, ValueError):
    """Bad input: the message names the file, target, field or option at fault."""


class UnreachableError(InputError):
    """A target has no valid configuration; ``indices`` lists the targets (indices into the task file)."""

    def __init__(self, message: str, indices=()):
        super().__init__(message)
        self.indices = tuple(int(i) for i in indices)


class PlanningError(RobotspError, RuntimeError):
    """A motion could not be planned (goal in collision, or no path found within the budget)."""
