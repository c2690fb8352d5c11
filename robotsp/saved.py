"""A solution read back from its JSON file (``robotsp solve --out``), with the targets it records and its
sampled trajectory when given: what ``robotsp viz`` draws without solving again."""

from __future__ import annotations

import numpy as np

from .errors import InputError
from .solution import Solution
from .tasks import Tasks


def saved_solution(d: dict, robot, name: str) -> tuple[Solution, Tasks]:
    """The Solution (order, configurations, home; no legs) and the visited targets of solution JSON ``d``,
    after refusing a solution for another robot or one without a sequence; ``name`` names the file."""
    if not isinstance(d, dict):
        raise InputError(f"{name}: a solution is a JSON object")
    mine = robot.to_dict()
    for key in ("robot", "flange_frame"):
        if d.get(key) != mine[key]:
            raise InputError(f"{name}: {key} is {d.get(key)!r} but the cell's robot has {mine[key]!r}")
    if not d.get("order"):
        raise InputError(f"{name}: no sequence (status {d.get('status')!r}): nothing to draw")
    order = np.asarray(d["order"], int)
    Q = np.asarray(d.get("configurations"), float)
    home = np.asarray(d.get("home"), float)
    if Q.shape != (len(order), robot.dof) or home.shape != (robot.dof,):
        raise InputError(f"{name}: configurations {Q.shape}, home {home.shape}: not {robot.dof} joints")
    rec = d.get("targets")
    if not isinstance(rec, dict) or not {"positions", "directions", "standoff"} <= set(rec):
        raise InputError(f"{name}: no 'targets' record (positions, directions, standoff)")
    orientations = rec.get("orientations")
    tasks = Tasks(rec["positions"], rec["directions"], order, name, orientations, rec["standoff"])
    if len(tasks) != len(order):
        raise InputError(f"{name}: {len(tasks)} targets recorded for an order of {len(order)}")
    cost = d.get("cspace_cost")
    step = d.get("step_size_deg")
    sol = Solution(
        str(d.get("method", "solution")),
        order,
        Q,
        home,
        float("inf") if cost is None else float(cost),
        int(d.get("num_configurations", len(order))),
        dict(d.get("stage_cpu_time", {})),
        str(d.get("metric", "")),
        None if step is None else float(np.radians(step)),
    )
    return sol, tasks


def trajectory_samples(samples, solution: Solution, name: str):
    """(t, Q, leg) of a trajectory read back from its file (``robotsp.check.read_trajectory``), after checking
    it is the solution's: its joints, one segment per leg, and its start and end at the solution's home."""
    t, Q, seg = samples.t, samples.q, samples.segment
    legs = len(solution.order) + 1
    tol = np.maximum(np.asarray(samples.q_resolution, float), 1e-9) * 2  # per joint column
    if Q.shape[1] != len(solution.home):
        raise InputError(f"{name}: {Q.shape[1]} joints, the solution has {len(solution.home)}")
    if seg.max() != legs - 1 or not np.allclose([Q[0], Q[-1]], solution.home, rtol=0, atol=tol):
        raise InputError(
            f"{name}: not this solution's trajectory ({seg.max() + 1} segments for {legs} legs, "
            "or it does not start and end at its home)"
        )
    return t, Q, seg
