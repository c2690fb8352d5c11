"""One function per kind of violation: each takes the samples (and what it needs of the claim and the
model) and returns the violations it finds, with the limit use where there is one.

Every comparison is written so that NaN fails it (``not value <= bound``): a value that cannot be compared
is a violation, never a pass."""

from __future__ import annotations

import numpy as np

from .report import LimitUse, Violation, ViolationKind, limit_use

#: TCP error allowed on top of what the trajectory file's rounding explains: the analytic IK's accuracy
IK_SLACK = 1e-6  # m, rad
#: relative slack on every limit for floating-point round-off in the finite differences
FLOAT_SLACK = 1e-9


def _over(value, bound) -> np.ndarray:
    """True where ``value`` exceeds ``bound`` or either is NaN."""
    return ~(np.asarray(value) <= bound)


def time_order(s) -> list[Violation]:
    """Time runs forward; equal times only repeat a configuration (a zero-length leg)."""
    out = []
    dt = np.diff(s.t)
    back = np.flatnonzero(dt < -2 * s.t_resolution)
    if back.size:
        k = back[0] + 1
        out.append(Violation(ViolationKind.TIMING, f"time runs backwards at sample {k}", float(s.t[k])))
    still = dt <= 2 * s.t_resolution
    jump = still & _over(np.abs(np.diff(s.q, axis=0)), 2 * s.q_resolution + FLOAT_SLACK).any(axis=1)
    if jump.any():
        k = int(np.flatnonzero(jump)[0])
        message = f"the configuration jumps between samples {k} and {k + 1} at one time"
        out.append(Violation(ViolationKind.VELOCITY_LIMIT, message, float(s.t[k])))
    return out


def position_limits(s, lower, upper) -> tuple[list[Violation], LimitUse]:
    """Joint positions within the URDF's limits, each allowed its own column's rounding."""
    Q, eq = s.q, s.q_resolution
    bounded = np.isfinite(lower) & np.isfinite(upper)
    mid = np.where(bounded, (lower + upper) / 2, 0.0)
    half = np.where(bounded, (upper - lower) / 2, np.inf)
    out = _over(lower - eq - FLOAT_SLACK, Q) | _over(Q, upper + eq + FLOAT_SLACK)
    found = []
    for k in np.flatnonzero(out.any(axis=0)):
        n = int(np.flatnonzero(out[:, k])[0])
        message = f"q{k + 1} = {Q[n, k]:.6f} outside [{lower[k]:.6f}, {upper[k]:.6f}]"
        found.append(Violation(ViolationKind.POSITION_LIMIT, message, float(s.t[n])))
    return found, limit_use(np.abs(Q - mid) / half, s.t, np.broadcast_to(eq, Q.shape), half)


def advancing(s) -> np.ndarray:
    """The samples kept for finite differences: the first, and each one later than the one before by more
    than the times' rounding."""
    return np.concatenate([[True], np.diff(s.t) > 2 * s.t_resolution])


def velocities(s):
    """(times, V, eV): finite-difference velocities over the advancing intervals and what rounding in the
    file can have moved each (per column: its own precision)."""
    keep = advancing(s)
    tk, Qk, et = s.t[keep], s.q[keep], s.t_resolution
    h = np.diff(tk)
    V = np.diff(Qk, axis=0) / h[:, None]
    eV = (2 * s.q_resolution + np.abs(V) * 2 * et) / np.maximum(h - 2 * et, 1e-300)[:, None]
    return tk, V, eV


def velocity_limits(s, vmax) -> tuple[list[Violation], LimitUse]:
    """Finite-difference velocities within the limits, allowing what the file's rounding explains."""
    tk, V, eV = velocities(s)
    bad = _over(np.abs(V), vmax * (1 + FLOAT_SLACK) + eV)
    found = []
    for k in np.flatnonzero(bad.any(axis=0)):
        n = int(np.flatnonzero(bad[:, k])[0])
        message = f"q{k + 1} moves at {V[n, k]:.4f} rad/s, limit {vmax[k]:g}"
        found.append(Violation(ViolationKind.VELOCITY_LIMIT, message, float(tk[n])))
    return found, limit_use(np.abs(V) / vmax, tk, eV, vmax)


def acceleration_limits(s, amax) -> tuple[list[Violation], LimitUse]:
    """Second divided differences within the acceleration limits, allowing what rounding explains."""
    tk, V, eV = velocities(s)
    et = s.t_resolution
    h2 = tk[2:] - tk[:-2]
    A = 2 * np.diff(V, axis=0) / h2[:, None]
    eA = (2 * (eV[1:] + eV[:-1]) + np.abs(A) * 2 * et) / np.maximum(h2 - 2 * et, 1e-300)[:, None]
    bad = _over(np.abs(A), amax * (1 + FLOAT_SLACK) + eA)
    found = []
    for k in np.flatnonzero(bad.any(axis=0)):
        n = int(np.flatnonzero(bad[:, k])[0])
        message = f"q{k + 1} accelerates at {A[n, k]:.4f} rad/s², limit {amax[k]:g}"
        found.append(Violation(ViolationKind.ACCELERATION_LIMIT, message, float(tk[n + 1])))
    return found, limit_use(np.abs(A) / amax, tk[1:], eA, amax)


def _ranges(values) -> str:
    values = list(values)
    return "none" if not values else f"{values[0]}-{values[-1]} ({len(values)} legs)"


def legs(s, claim) -> list[Violation]:
    """Home at both ends; the legs numbered 0 … len(order) in order."""
    found = []
    for end, at in (("starts", 0), ("ends", -1)):
        if _over(np.abs(s.q[at] - claim.home), s.q_resolution + FLOAT_SLACK).any():
            found.append(Violation(ViolationKind.TARGET, f"the motion {end} away from home", float(s.t[at])))
    n = len(claim.order) + 1
    segments = np.unique(s.segment)
    if not np.array_equal(segments, np.arange(n)) or (np.diff(s.segment) < 0).any():
        message = f"the trajectory's legs are {_ranges(segments)}; the solution's 0-{n - 1} in order"
        found.append(Violation(ViolationKind.TARGET, message))
    return found


def targets(s, claim, model) -> tuple[list[Violation], int]:
    """Each target reached by the TCP at the end of its leg, in the solution's configuration: (violations,
    targets reached). Tolerance: what the joints' rounding moves the TCP (each joint's own allowance times
    the TCP's distance from that joint), plus IK_SLACK."""
    found, reached = [], 0
    for k in range(len(claim.order)):
        label = f"target {claim.order[k]} ({k + 1}. in order)"
        rows = np.flatnonzero(s.segment == k)
        if not len(rows):
            found.append(Violation(ViolationKind.TARGET, f"{label} not reached: its leg is missing"))
            continue
        n = int(rows[-1])
        q, t = s.q[n], float(s.t[n])
        T = model.tcp_poses(q[None])[0]
        arm = np.linalg.norm(model.joint_origins(q) - T[:3, 3], axis=1)
        tol_p, tol_a = float(s.q_resolution @ arm) + IK_SLACK, float(s.q_resolution.sum()) + IK_SLACK
        want = claim.positions[k] - claim.standoff * claim.directions[k]
        err_p = float(np.linalg.norm(T[:3, 3] - want))
        err_a = float(np.arccos(np.clip(T[:3, 0] @ claim.directions[k], -1, 1)))
        if claim.orientations is not None:
            cos = (np.trace(claim.orientations[k].T @ T[:3, :3]) - 1) / 2
            err_a = max(err_a, float(np.arccos(np.clip(cos, -1, 1))))
        if _over(err_p, tol_p) or _over(err_a, tol_a):
            message = f"{label} not reached: TCP {err_p * 1000:.3f} mm and {np.degrees(err_a):.4f}° off"
            found.append(Violation(ViolationKind.TARGET, message, t))
        elif _over(np.abs(q - claim.configurations[k]), s.q_resolution + FLOAT_SLACK).any():
            message = f"{label}: reached, but not in the solution's configuration"
            found.append(Violation(ViolationKind.TARGET, message, t))
        else:
            reached += 1
    return found, reached


def stated_times(s, claim) -> list[Violation]:
    """The stated execution time is the trajectory's duration, and each leg's stated duration its span."""
    t, et = s.t, s.t_resolution
    duration = float(t[-1] - t[0])
    found = []
    stated = claim.execution_time
    if stated is None or _over(abs(stated - duration), 2 * et + FLOAT_SLACK * duration):
        message = f"stated execution time {stated} s, trajectory {duration:.6f} s"
        found.append(Violation(ViolationKind.TIMING, message))
    n = len(claim.order) + 1
    ends = np.array([t[s.segment == k].max() if (s.segment == k).any() else np.nan for k in range(n)])
    spans = np.diff(np.concatenate([[t[0]], ends]))
    if len(claim.durations) != n:
        message = f"the solution lists {len(claim.durations)} leg durations for {n} legs"
        return [*found, Violation(ViolationKind.TIMING, message)]
    for k, (span, c) in enumerate(zip(spans, claim.durations)):
        if c is None or _over(abs(span - c), 2 * et + FLOAT_SLACK * max(c, 1)):
            message = f"leg {k} lasts {span:.6f} s in the trajectory, {c} s in the solution"
            found.append(Violation(ViolationKind.TIMING, message))
            break
    return found


def collisions(s, model, P, gaps=None) -> tuple[list[Violation], list]:
    """Every checked pair in collision at any sample (the first time each pair collides): (violations,
    colliding (sample, pair)); ``gaps``: the model's bounds at P, if already computed."""
    hits = model.collisions(P, gaps)
    first: dict[int, int] = {}
    for n, k in hits:
        first.setdefault(k, n)
    found = []
    for k, n in sorted(first.items(), key=lambda kv: kv[1]):
        a, b = model.pair_names(k)
        found.append(Violation(ViolationKind.COLLISION, f"{a} hits {b}", float(s.t[n])))
    return found, hits
