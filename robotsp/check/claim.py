"""The solution file and what it states: read strictly (JSON without NaN, infinities, huge integers or deep
nesting), every number finite and typed, the order a permutation of distinct targets, one configuration
and one target record per visited target."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, read_text, shown

#: the largest magnitude of any number in a solution (m, rad, s)
MAX_MAGNITUDE = 1e6


@dataclass(frozen=True, eq=False)
class Claim:
    """What a solution file states, as checked against the trajectory."""

    order: list
    configurations: np.ndarray
    home: np.ndarray
    positions: np.ndarray
    directions: np.ndarray
    orientations: np.ndarray | None
    standoff: float
    execution_time: float | None
    durations: list


def _constant(name: str):
    raise InputError(f"{name} is not a number JSON allows")


def _int(text: str) -> int:
    if len(text.lstrip("-")) > 15:
        raise InputError(f"the whole number {shown(text)} is beyond ±10¹⁵")
    return int(text)


def _float(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise InputError(f"the number {shown(text)} is not finite")
    return v


def parse_solution(text: str, where: str = "solution file") -> dict:
    """The JSON object of a solution's text; InputError naming the fault."""
    try:
        sol = json.loads(text, parse_constant=_constant, parse_int=_int, parse_float=_float)
    except json.JSONDecodeError as e:
        raise InputError(f"{where} is not JSON: {e.msg} at line {e.lineno}") from None
    except InputError as e:
        raise InputError(f"{where}: {e}") from None
    except RecursionError:
        raise InputError(f"{where}: JSON nested too deeply") from None
    if not isinstance(sol, dict):
        raise InputError(f"{where}: a solution is a JSON object, got {type(sol).__name__}")
    return sol


def read_solution(path) -> dict:
    """The JSON of a solution file (InputError naming the file and line of a fault)."""
    path = Path(path)
    return parse_solution(read_text(path, "solution file"), f"solution file {path}")


def array(value, key: str, shape: tuple) -> np.ndarray:
    """``value`` as a finite float array of ``shape`` (-1: any length), every entry a JSON number (not
    bool, null or text), each below MAX_MAGNITUDE; InputError naming ``key``."""
    try:
        a = np.asarray(value)
    except (ValueError, TypeError, RecursionError):
        a = None
    if a is None or a.dtype.kind not in "iuf":
        raise InputError(f"{key}: expected an array of numbers of shape {shape}, got {shown(value)}")
    want = tuple(len(a) if s == -1 and a.ndim else s for s in shape)
    if a.shape != want:
        raise InputError(f"{key}: expected shape {want}, got {a.shape}")
    a = a.astype(float)
    if not (np.abs(a) < MAX_MAGNITUDE).all():
        raise InputError(f"{key}: every value must be finite and below {MAX_MAGNITUDE:g} in magnitude")
    return a


def scalar(value, key: str, *, optional: bool = False) -> float | None:
    """A finite JSON number below MAX_MAGNITUDE (or None when ``optional``); InputError naming ``key``."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not abs(value) < MAX_MAGNITUDE:
        raise InputError(f"{key}: expected a finite number, got {shown(value)}")
    return float(value)


def _order(sol: dict, skipped) -> list[int]:
    order = sol.get("order")
    if not isinstance(order, list) or not all(type(i) is int for i in order):
        raise InputError(f"order: expected a list of target indices (whole numbers), got {shown(order)}")
    if any(i < 0 for i in order):
        raise InputError(f"order: target indices are >= 0, got {min(order)}")
    if len(set(order)) != len(order):
        twice = next(i for i in order if order.count(i) > 1)
        raise InputError(f"order: target {twice} is visited more than once; the order is a permutation")
    if set(order) & set(skipped):
        raise InputError(f"order: target {min(set(order) & set(skipped))} is listed as skipped too")
    return order


def _segments(sol: dict) -> list:
    segments = sol.get("segments")
    if not isinstance(segments, list) or not all(isinstance(s, dict) for s in segments):
        raise InputError(f"segments: expected a list of legs (objects), got {shown(segments)}")
    return [
        scalar(s.get("duration"), f"segments[{k}].duration", optional=True) for k, s in enumerate(segments)
    ]


def _same_cell(sol: dict, cell) -> None:
    """Refuse a solution for another robot, flange, tool, base or home than the cell's."""
    robot = cell.robot
    mine = robot.to_dict()
    for key in ("robot", "flange_frame"):
        if key not in sol:
            raise InputError(f"no {key!r} recorded")
        if sol[key] != mine[key]:
            raise InputError(f"{key} is {shown(sol[key])} but cell {cell.name} has {mine[key]!r}")
    for key in ("tool_pose", "base", "home"):
        want = np.asarray(robot.home if key == "home" else mine[key], float)
        got = array(sol.get(key), key, want.shape)
        if not np.allclose(got, want, rtol=0, atol=1e-9):
            raise InputError(f"{key} {shown(got.tolist())} differs from cell {cell.name}'s {want.tolist()}")


def claim(sol, cell, name: str) -> Claim:
    """The solution's statements, after refusing a malformed solution or one for another robot, tool,
    base or standoff; InputError naming the solution and key."""
    try:
        return _claim(sol, cell)
    except InputError as e:
        raise InputError(f"{name}: {e}") from None


def _claim(sol, cell) -> Claim:
    if not isinstance(sol, dict):
        raise InputError(f"a solution is a JSON object, got {type(sol).__name__}")
    if sol.get("status") != "complete":
        raise InputError(
            f"the solution is not complete (status {shown(sol.get('status'))}): nothing to check"
        )
    _same_cell(sol, cell)
    targets = sol.get("targets")
    if not isinstance(targets, dict) or not {"positions", "directions", "standoff"} <= set(targets):
        raise InputError("no 'targets' record (positions, directions, standoff) to check against")
    standoff = scalar(targets["standoff"], "targets.standoff")
    if not np.isclose(standoff, cell.standoff, rtol=0, atol=1e-12):
        raise InputError(f"standoff {standoff} but cell {cell.name} has {cell.standoff}")
    skipped = sol.get("skipped", [])
    if not isinstance(skipped, list) or not all(type(i) is int for i in skipped):
        raise InputError(f"skipped: expected a list of target indices, got {shown(skipped)}")
    order = _order(sol, skipped)
    n = len(order)
    P = array(targets["positions"], "targets.positions", (n, 3))
    D = array(targets["directions"], "targets.directions", (n, 3))
    if n and not (np.abs(np.linalg.norm(D, axis=1) - 1) <= 1e-6).all():
        raise InputError("targets.directions: every direction must be a unit vector")
    R = targets.get("orientations")
    R = None if R is None else array(R, "targets.orientations", (n, 3, 3))
    if R is not None and n and not np.allclose(R @ R.transpose(0, 2, 1), np.eye(3), atol=1e-6):
        raise InputError("targets.orientations: every orientation must be a rotation matrix")
    Q = array(sol.get("configurations"), "configurations", (n, cell.robot.dof))
    execution_time = scalar(sol.get("execution_time"), "execution_time", optional=True)
    return Claim(
        order, Q, np.asarray(cell.robot.home, float), P, D, R, standoff, execution_time, _segments(sol)
    )
