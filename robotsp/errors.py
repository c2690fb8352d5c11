"""The one exception hierarchy: everything a user can cause, and work robotsp could not finish; and
``read_text``, how reading a user's input file fails (the independent checker reads its files with it too)."""

import reprlib
from pathlib import Path


class RobotspError(Exception):
    """Base class of every error robotsp raises on purpose; the CLI prints its message as one line."""


class InputError(RobotspError, ValueError):
    """Bad input: the message names the file, target, field, key or option at fault."""


class InputTypeError(InputError, TypeError):
    """An argument of the Python API of the wrong type (the message names it and the type expected)."""


class UnreachableError(InputError):
    """A target has no valid configuration; ``indices`` lists the targets (indices into the task file)."""

    def __init__(self, message: str, indices=()):
        super().__init__(message)
        self.indices = tuple(int(i) for i in indices)


class PlanningError(RobotspError, RuntimeError):
    """A motion could not be planned or timed (goal in collision, no path within the budget)."""


class NoPathError(PlanningError):
    """The planner found no collision-free path within its budget (a larger budget may find one)."""


class SolverError(RobotspError, RuntimeError):
    """A solver failed or returned an answer that is not a valid tour."""


class IncompleteError(RobotspError):
    """The result asked for does not exist because the solution is incomplete (e.g. no trajectory)."""


class OutputError(RobotspError, OSError):
    """An output file could not be made (the message names the output, not a temporary file)."""


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 2, 6, 6, 4
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 60, 60, 40


def shown(value) -> str:
    """``repr(value)`` cut to a few dozen characters: an error message never formats an unbounded value."""
    try:
        return _REPR.repr(value)
    except Exception:  # a value whose repr fails still gets a message
        return f"<{type(value).__name__}>"


def read_text(path, what: str) -> str:
    """The UTF-8 text of a user's input file; InputError naming ``what`` and the file when it is missing,
    a folder, not a regular file or not UTF-8."""
    p = Path(path)
    if not p.exists():
        raise InputError(f"{what} {p} does not exist")
    if p.is_dir():
        raise InputError(f"{what} {p} is a directory, not a file")
    if not p.is_file():
        raise InputError(f"{what} {p} is not a regular file")
    try:
        return p.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise InputError(f"{what} {p} is not UTF-8 text (byte {e.start})") from None
