"""Why a target has no valid configuration: out of reach, outside the joint limits, or in collision (and with
what), and whether the reversed drilling direction would reach it; each target named by its task-file line."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, replace
from enum import Enum
from pathlib import Path

import numpy as np

from .errors import UnreachableError

#: targets diagnosed per error (the message names the first ones), and configurations whose colliding pairs
#: are listed per target: both bound the work of a diagnosis on a large task set
MAX_DIAGNOSED = 5
MAX_PAIR_CHECKS = 8
DIRECTION_HINT = (
    "dx,dy,dz is the drilling direction, into the part, not the surface normal: the reversed direction "
    "reaches it"
)


class Reason(Enum):
    """Where a target's candidate configurations were all lost."""

    OUT_OF_REACH = "out of reach"  # no IK solution at any free-DoF angle
    JOINT_LIMITS = "outside the joint limits"  # IK solutions, none within the limits
    COLLISION = "in collision"  # within the limits, every one colliding


@dataclass(frozen=True)
class Diagnosis:
    """One unreachable target: its task-file index and line (None for targets not read from a file), the
    reason, the most frequent colliding pairs, and whether the reversed direction would reach it."""

    index: int
    line: int | None
    reason: Reason
    collisions: tuple[str, ...] = ()
    reversed_reaches: bool = False

    def __post_init__(self):
        if not isinstance(self.reason, Reason):
            raise TypeError(f"reason must be a Reason, got {self.reason!r}")

    def text(self) -> str:
        where = f"target {self.index}" + ("" if self.line is None else f" (line {self.line})")
        why = self.reason.value
        if self.collisions:
            why += f" ({', '.join(self.collisions)})"
        return f"{where} {why}" + (f" [{DIRECTION_HINT}]" if self.reversed_reaches else "")


def task_lines(tasks) -> dict[int, int]:
    """Task-file index → 1-based line of the task file ``tasks`` was read from (blank lines skipped, as
    ``load_tasks`` counts them); empty when ``tasks`` did not come from a readable file."""
    path = Path(str(tasks.name))
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError, ValueError):
        return {}
    numbers = [k + 1 for k, ln in enumerate(text.splitlines()) if ln.strip()][1:]
    return {int(i): numbers[int(i)] for i in tasks.indices if 0 <= int(i) < len(numbers)}


def _valid(Q, robot, worker) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Masks (n, k, b) of the candidates: solved, within the joint limits, and free of collision."""
    solved = np.isfinite(Q).all(axis=-1)
    within = solved.copy()
    within[solved] = robot.within_limits(Q[solved])
    free = within.copy()
    free[within] = ~worker.in_collision_once_per_pose(Q[within])
    return solved, within, free


def _pairs(robot, worker, Q) -> tuple[str, ...]:
    """The two geometry pairs colliding most often over the first MAX_PAIR_CHECKS configurations of Q."""
    counts = Counter()
    for q in Q[:MAX_PAIR_CHECKS]:
        counts.update(f"{a} with {b}" for a, b in worker.colliding_pairs(q))
    return tuple(p for p, _ in counts.most_common(2))


def diagnose(tasks, robot, indices, candidates, worker=None) -> tuple[Diagnosis, ...]:
    """The diagnosis of each target of ``tasks`` whose task-file index is in ``indices`` (the first
    MAX_DIAGNOSED of them); ``candidates(tasks)`` gives every IK solution (n, k, b, dof) of each swept pose
    of each target, NaN where there is none (``robotsp.layers.candidates``)."""
    row_of = {int(i): r for r, i in enumerate(tasks.indices)}
    rows = np.array([row_of[int(i)] for i in indices if int(i) in row_of][:MAX_DIAGNOSED], dtype=int)
    if not len(rows):
        return ()
    worker = robot.worker() if worker is None else worker
    sub = tasks.subset(rows)
    Q = candidates(sub)
    solved, within, free = _valid(Q, robot, worker)
    flipped = None
    if sub.orientations is None:
        back = replace(sub, directions=-sub.directions)
        flipped = _valid(candidates(back), robot, worker)[2].any(axis=(1, 2))
    lines = task_lines(tasks)
    out = []
    for j, i in enumerate(sub.indices):
        if not solved[j].any():
            reason, pairs = Reason.OUT_OF_REACH, ()
        elif not within[j].any():
            reason, pairs = Reason.JOINT_LIMITS, ()
        else:
            reason, pairs = Reason.COLLISION, _pairs(robot, worker, Q[j][within[j]])
        hint = bool(flipped is not None and flipped[j] and not free[j].any())
        out.append(Diagnosis(int(i), lines.get(int(i)), reason, pairs, hint))
    return tuple(out)


def describe(tasks, robot, indices, candidates, worker=None) -> str:
    """The first MAX_DIAGNOSED of targets ``indices`` (task-file indices), each with its line, reason and
    direction hint, then how many more, in one line."""
    indices = np.asarray(indices, dtype=int)
    found = diagnose(tasks, robot, indices, candidates, worker)
    more = indices.size - len(found)
    return "; ".join(d.text() for d in found) + (f"; {more} more" if more > 0 else "")


def unreachable_error(tasks, robot, indices, candidates, worker=None) -> UnreachableError:
    """The UnreachableError for targets ``indices`` (task-file indices): how many, then ``describe``."""
    indices = np.asarray(indices, dtype=int)
    return UnreachableError(
        f"{indices.size} target(s) have no valid configuration: "
        f"{describe(tasks, robot, indices, candidates, worker)}; "
        "pass skip_unreachable / --skip-unreachable to drop them",
        indices,
    )
