"""The result every method returns: visiting order, configurations, costs, CPU time per stage, trajectories."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass(frozen=True, eq=False)
class Solution:
    """A solved task sequence. ``order`` indexes the task file; ``configurations[i]`` is the robot
    configuration at target ``order[i]``; the tour starts and ends at ``home``.

    ``trajectories`` (one per leg home→first, …, last→home; None for a leg that could not be planned) and
    ``execution_time`` exist once Step 3 ran; ``failures`` lists the legs that failed, and then the solution
    is not ``complete``. ``solved`` is False when the method produced no sequence at all (a time limit)."""

    method: str
    order: np.ndarray
    configurations: np.ndarray
    home: np.ndarray
    cspace_cost: float
    num_configurations: int
    cpu_time: dict
    metric: str
    step_size: float | None = None
    skipped: tuple = ()
    info: dict = field(default_factory=dict)
    trajectories: tuple = ()
    segment_kinds: tuple = ()
    failures: tuple = ()
    solved: bool = True

    @property
    def planned(self) -> bool:
        return bool(self.trajectories) or bool(self.failures)

    @property
    def complete(self) -> bool:
        """Every leg has a trajectory (False before Step 3 ran, or if a leg failed)."""
        return bool(self.trajectories) and not self.failures

    @property
    def execution_time(self) -> float | None:
        """Total duration of the motion home → targets → home; None unless every leg was planned."""
        if not self.complete:
            return None
        return float(sum(tr.duration for tr in self.trajectories))

    @property
    def path(self) -> np.ndarray:
        """(n+2, dof) configurations in visiting order, home first and last."""
        return np.vstack([self.home, self.configurations, self.home])

    @property
    def total_cpu_time(self) -> float:
        return float(sum(self.cpu_time.values()))

    def sample(self, dt: float = 0.005):
        """Sampled trajectory: times (N,), positions (N, dof), leg index (N,), legs joined end to end."""
        if not self.complete:
            raise ValueError("the solution has no complete trajectory (Step 3 not run, or a leg failed)")
        ts, qs, seg, t0 = [], [], [], 0.0
        for k, tr in enumerate(self.trajectories):
            t, q = tr.sample(dt)
            if k:  # the first sample of a leg repeats the last of the previous one
                t, q = t[1:], q[1:]
            ts.append(t + t0)
            qs.append(q)
            seg.append(np.full(len(t), k))
            t0 += tr.duration
        return np.concatenate(ts), np.vstack(qs), np.concatenate(seg)

    def to_dict(self) -> dict:
        d = {
            "method": self.method,
            "order": [int(i) for i in self.order],
            "configurations": np.asarray(self.configurations).tolist(),
            "home": np.asarray(self.home).tolist(),
            "solved": self.solved,
            "cspace_cost": float(self.cspace_cost) if np.isfinite(self.cspace_cost) else None,
            "metric": self.metric,
            "num_configurations": int(self.num_configurations),
            "step_size_deg": None if self.step_size is None else float(np.degrees(self.step_size)),
            "cpu_time": {k: float(v) for k, v in self.cpu_time.items()},
            "execution_time": self.execution_time,
            "complete": self.complete,
            "skipped": [int(i) for i in self.skipped],
            "info": _jsonable(self.info),
        }
        if self.planned:
            d["segments"] = [
                {"from": lbl[0], "to": lbl[1], "kind": kind, "duration": None if tr is None else tr.duration}
                for lbl, kind, tr in zip(self.leg_labels(), self.segment_kinds, self.trajectories)
            ]
            d["failures"] = [dict(f) for f in self.failures]
        return d

    def leg_labels(self) -> list[tuple]:
        """(from, to) of each leg: task file indices, or "home"."""
        stops = ["home"] + [int(i) for i in self.order] + ["home"]
        return list(zip(stops[:-1], stops[1:]))

    def to_json(self, path=None) -> str:
        text = json.dumps(self.to_dict(), indent=1)
        if path is not None:
            Path(path).write_text(text + "\n")
        return text

    def write_trajectory_csv(self, path, dt: float = 0.005) -> None:
        """Sampled trajectory as CSV: header ``t,q1..qd,segment``, then one row per sample."""
        t, q, seg = self.sample(dt)
        dof = q.shape[1]
        header = ",".join(["t"] + [f"q{k + 1}" for k in range(dof)] + ["segment"])
        rows = np.column_stack([t, q])
        with open(path, "w") as fh:
            fh.write(header + "\n")
            for r, s in zip(rows, seg):
                fh.write(",".join(f"{v:.6f}" for v in r) + f",{int(s)}\n")


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x
