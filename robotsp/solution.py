"""The result every method returns: visiting order, configurations, costs, CPU time per stage, and after
Step 3 one leg (path kind, trajectory or failure) per motion."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from types import MappingProxyType

import numpy as np

from .errors import IncompleteError, InputError
from .planning import PathKind
from .timing import Trajectory


class Status(Enum):
    """Where a solution stands; derived from its contents, so it cannot contradict them."""

    NO_SEQUENCE = "no_sequence"  # the method stopped without an answer (e.g. its time limit)
    SEQUENCED = "sequenced"  # order and configurations; Step 3 not run
    COMPLETE = "complete"  # Step 3 planned and timed every leg
    INCOMPLETE = "incomplete"  # Step 3 ran but some legs could not be planned


Stop = int | str  # a task-file index, or "home"


@dataclass(frozen=True, eq=False)
class Leg:
    """One motion of Step 3 between consecutive stops: its path kind and trajectory, or why it failed."""

    index: int
    start: Stop
    end: Stop
    kind: PathKind | None  # None: the leg could not be planned
    trajectory: Trajectory | None
    reason: str = ""

    def __post_init__(self):
        if (self.kind is None) != (self.trajectory is None) or (self.kind is None) != bool(self.reason):
            raise InputError(
                f"leg {self.index}: a failed leg has no kind and no trajectory but a reason, "
                "a planned leg has both and no reason"
            )

    @property
    def failed(self) -> bool:
        return self.trajectory is None

    def to_dict(self) -> dict:
        return {
            "leg": self.index,
            "from": self.start,
            "to": self.end,
            "kind": "failed" if self.kind is None else self.kind.value,
            "duration": None if self.trajectory is None else self.trajectory.duration,
            **({"reason": self.reason} if self.reason else {}),
        }


@dataclass(frozen=True, eq=False)
class Solution:
    """A solved task sequence. ``order`` indexes the task file; ``configurations[i]`` is the robot
    configuration at target ``order[i]``; the tour starts and ends at ``home``. ``order`` is None when the
    method produced no sequence; ``legs`` is None until Step 3 ran. ``stage_cpu`` holds CPU seconds per
    stage (``cpu_time`` is their total); ``robot`` records the robot (name or URDF, flange frame, TCP pose in
    the flange frame, base pose) and ``targets`` the visited targets in order (positions, directions,
    orientations when fixed, standoff), so that anyone can check the solution with their own kinematics;
    ``step3`` what Step 3's repair and planner-aware sequencing did (``robotsp.step3.plan_motion``)."""

    method: str
    order: np.ndarray | None
    configurations: np.ndarray | None
    home: np.ndarray
    cspace_cost: float
    num_configurations: int
    stage_cpu: Mapping[str, float]
    metric: str
    step_size: float | None = None
    skipped: tuple[int, ...] = ()
    info: dict = field(default_factory=dict)
    legs: tuple[Leg, ...] | None = None
    robot: Mapping = field(default_factory=dict)
    targets: Mapping = field(default_factory=dict)
    step3: Mapping = field(default_factory=dict)  # Step 3's record: legs repaired, rounds, times, dropped

    def __post_init__(self):
        object.__setattr__(
            self, "stage_cpu", MappingProxyType({k: float(v) for k, v in self.stage_cpu.items()})
        )
        if (self.order is None) != (self.configurations is None):
            raise InputError("a solution has both order and configurations, or neither")
        if self.order is None and self.legs is not None:
            raise InputError("a solution without a sequence has no legs")
        if self.legs is not None and self.order is not None and len(self.legs) != len(self.order) + 1:
            raise InputError(
                f"a solution of {len(self.order)} targets has {len(self.order) + 1} legs, "
                f"got {len(self.legs)}"
            )

    @property
    def status(self) -> Status:
        if self.order is None:
            return Status.NO_SEQUENCE
        if self.legs is None:
            return Status.SEQUENCED
        return Status.INCOMPLETE if any(leg.failed for leg in self.legs) else Status.COMPLETE

    @property
    def solved(self) -> bool:
        """The method produced a sequence (order and configurations)."""
        return self.status is not Status.NO_SEQUENCE

    @property
    def complete(self) -> bool:
        """Every leg has a trajectory (False before Step 3 ran, or if a leg failed)."""
        return self.status is Status.COMPLETE

    @property
    def failures(self) -> tuple[Leg, ...]:
        """The legs Step 3 could not plan."""
        return tuple(leg for leg in self.legs or () if leg.failed)

    @property
    def rrt_legs(self) -> tuple[Leg, ...]:
        """The legs whose straight line was blocked, planned around the obstacle by RRT-Connect."""
        return tuple(leg for leg in self.legs or () if leg.kind is PathKind.RRT_CONNECT)

    @property
    def trajectories(self) -> tuple[Trajectory | None, ...]:
        return tuple(leg.trajectory for leg in self.legs or ())

    @property
    def execution_time(self) -> float | None:
        """Total duration of the motion home → targets → home; None unless every leg was planned."""
        if not self.complete:
            return None
        return float(sum(t.duration for t in self._trajectories()))

    @property
    def cpu_time(self) -> float:
        """Total CPU seconds over every stage."""
        return float(sum(self.stage_cpu.values()))

    @property
    def path(self) -> np.ndarray:
        """(n+2, dof) configurations in visiting order, home first and last."""
        if self.configurations is None:
            raise IncompleteError(f"{self.method} found no sequence: there is no path")
        return np.vstack([self.home, self.configurations, self.home])

    def stops(self) -> list[Stop]:
        """home, the visited task-file indices in order, home."""
        return ["home", *(int(i) for i in (() if self.order is None else self.order)), "home"]

    def leg_labels(self) -> list[tuple[Stop, Stop]]:
        """(from, to) of each leg: task file indices, or "home"."""
        s = self.stops()
        return list(zip(s[:-1], s[1:]))

    def sample(self, dt: float = 0.005, *, partial: bool = False):
        """Sampled trajectory: times (N,), positions (N, dof), leg index (N,), legs joined end to end.
        A zero-length leg contributes one sample, so every leg appears in the leg index. ``partial``: an
        incomplete solution's planned legs, end to end (a missing leg is absent from the leg index)."""
        if not (self.complete or (partial and self.legs is not None)):
            raise IncompleteError("the solution has no complete trajectory (Step 3 not run, or a leg failed)")
        legs = self.legs or ()
        planned = [(k, leg.trajectory) for k, leg in enumerate(legs) if leg.trajectory is not None]
        if not planned:
            raise IncompleteError("no leg of the solution was planned: there is no trajectory")
        ts, qs, seg, t0 = [], [], [], 0.0
        for k, traj in planned:
            t, q = traj.sample(dt)
            if ts and len(t) > 1 and not legs[k - 1].failed:  # repeats the previous leg's last sample
                t, q = t[1:], q[1:]
            ts.append(t + t0)
            qs.append(q)
            seg.append(np.full(len(t), k))
            t0 += traj.duration
        return np.concatenate(ts), np.vstack(qs), np.concatenate(seg)

    def _trajectories(self) -> list[Trajectory]:
        """Each leg's trajectory, in order (all of them in a complete solution)."""
        return [leg.trajectory for leg in self.legs or () if leg.trajectory is not None]

    def to_dict(self) -> dict:
        solved = self.solved
        d = {
            "method": self.method,
            **{str(k): _jsonable(v) for k, v in self.robot.items()},
            "status": self.status.value,
            "solved": solved,
            "complete": self.complete,
            "order": [int(i) for i in self.order] if solved and self.order is not None else None,
            "configurations": np.asarray(self.configurations).tolist() if solved else None,
            "home": np.asarray(self.home).tolist(),
            "cspace_cost": float(self.cspace_cost) if np.isfinite(self.cspace_cost) else None,
            "metric": self.metric,
            "num_configurations": int(self.num_configurations),
            "step_size_deg": None if self.step_size is None else float(np.degrees(self.step_size)),
            "cpu_time": self.cpu_time,
            "stage_cpu_time": dict(self.stage_cpu),
            "execution_time": self.execution_time,
            "skipped": [int(i) for i in self.skipped],
            "info": _jsonable(self.info),
        }
        if self.targets:
            d["targets"] = _jsonable(self.targets)
        if self.legs is not None:
            d["segments"] = [leg.to_dict() for leg in self.legs]
            d["failures"] = [leg.to_dict() for leg in self.failures]
        if self.step3:
            d["step3"] = _jsonable(self.step3)
        return d

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1)

    def trajectory_csv(self, dt: float = 0.005, *, partial: bool = False) -> str:
        """Sampled trajectory as CSV text: header ``t,q1..qd,segment``, then one row per sample
        (``partial``: the planned legs of an incomplete solution)."""
        t, q, seg = self.sample(dt, partial=partial)
        header = ",".join(["t"] + [f"q{k + 1}" for k in range(q.shape[1])] + ["segment"])
        rows = [",".join(f"{v:.6f}" for v in r) + f",{int(s)}" for r, s in zip(np.column_stack([t, q]), seg)]
        return "\n".join([header, *rows]) + "\n"


def _jsonable(x):
    if isinstance(x, Enum):
        return x.value
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return _jsonable(x.item())
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x
