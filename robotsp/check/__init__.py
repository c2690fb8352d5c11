"""An independent verdict on a solution and its sampled trajectory, what to run before a real robot moves.

Every sample is checked: no collision (robot–robot, robot–tool, robot and tool–obstacles), joint positions,
velocities and accelerations within limits, every target reached by the TCP in the solution's order, and
the stated execution time equal to the trajectory's duration.

The collision model is built here, apart from the planner's: python-fcl over meshes read with trimesh from
the URDF's own ``<collision>`` elements and the cell's shapes; only the link poses come from Pinocchio's
forward kinematics (of a model loaded afresh from the URDF). The pairs left unchecked are derived here too:
links joined by one joint or fixed together (from the URDF's parent/child links), the SRDF's disabled pairs
(its XML read here), the tool and the link it is bolted to, and pairs already touching at the home
configuration (the arm's base standing on the floor).

Links collide as their triangle meshes (the planner may use their hulls, which contain them); a cell's mesh
collides as the cell says, its convex hull or (``exact``) its triangles. Triangle meshes are surfaces: a body
wholly inside an exact mesh obstacle, touching none of its triangles, is not seen."""

from __future__ import annotations

import numpy as np

from ..errors import InputError, InputTypeError
from . import violations as v
from .claim import Claim, claim, parse_solution, read_solution
from .model import FclModel
from .report import CheckReport, LimitUse, Violation, ViolationKind
from .trajectory import Samples, parse_trajectory, read_trajectory
from .violations import FLOAT_SLACK, IK_SLACK

__all__ = [
    "FLOAT_SLACK", "IK_SLACK", "CheckReport", "Claim", "FclModel", "LimitUse", "Samples", "Violation",
    "ViolationKind", "check", "check_files", "parse_solution", "parse_trajectory", "read_solution",
    "read_trajectory",
]  # fmt: skip


def check(
    solution, samples: Samples, cell, *, name: str = "solution", model: FclModel | None = None
) -> CheckReport:
    """The independent verdict on a solution (its JSON as a dict) and its sampled trajectory in a cell
    (``model``: the cell's FclModel, built here when not given).

    Tolerances come from the trajectory file alone: a value written with k decimals may be off by
    ε = 0.5·10⁻ᵏ (each column its own ε, at most MAX_RESOLUTION), so a finite difference over an interval
    Δt may be off by (2ε_q + |v|·2ε_t)/Δt and a second difference accordingly; a TCP position by
    Σ_k ε_k·(distance of the TCP from joint k), its axis by Σ_k ε_k; plus IK_SLACK for the IK's accuracy.
    Finite differences need no other allowance: a mean velocity over an interval never exceeds the largest
    velocity in it, nor a second divided difference the largest acceleration (the motion is continuously
    differentiable)."""
    if not isinstance(samples, Samples):
        raise InputTypeError(f"samples must be robotsp.check.Samples, got {type(samples).__name__}")
    if not all(hasattr(cell, k) for k in ("robot", "obstacles", "standoff")):
        raise InputTypeError(f"cell must be a robotsp Cell, got {type(cell).__name__}")
    robot = cell.robot
    stated = claim(solution, cell, name)
    if samples.q.shape[1] != robot.dof:
        raise InputError(
            f"the trajectory has {samples.q.shape[1]} joints; cell {cell.name}'s robot has {robot.dof}"
        )
    model = FclModel(robot, cell.obstacles) if model is None else model
    found = v.time_order(samples)
    pos_found, position = v.position_limits(samples, model.lower, model.upper)
    vel_found, velocity = v.velocity_limits(samples, np.asarray(robot.velocity, float))
    acc_found, acceleration = v.acceleration_limits(samples, np.asarray(robot.acceleration, float))
    target_found, reached = v.targets(samples, stated, model)
    P = model.poses(samples.q)
    gaps = model.gaps(P)  # bounds shared by the collision search and the clearance
    hit_found, hits = v.collisions(samples, model, P, gaps)
    found += pos_found + vel_found + acc_found + v.legs(samples, stated) + target_found
    found += v.stated_times(samples, stated) + hit_found
    dist, n, k = model.clearance(P, hits, gaps)
    return CheckReport(
        samples=len(samples.t),
        duration=float(samples.t[-1] - samples.t[0]),
        execution_time=stated.execution_time,
        clearance=float(dist),
        clearance_pair=None if k < 0 else model.pair_names(k),
        clearance_time=None if n < 0 else float(samples.t[n]),
        position=position,
        velocity=velocity,
        acceleration=acceleration,
        targets_reached=reached,
        targets=len(stated.order),
        checked_pairs=len(model.pairs),
        exempt_pairs=model.exempt,
        violations=tuple(found),
    )


def check_files(solution_path, trajectory_path, cell) -> CheckReport:
    """``check`` on a solution file and its trajectory CSV."""
    return check(
        read_solution(solution_path), read_trajectory(trajectory_path), cell, name=str(solution_path)
    )
