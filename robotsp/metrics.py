"""Configuration-space metrics: edge costs between joint configurations, vectorised over layer pairs.

A metric is a function of the per-joint displacement only, so each one is exactly symmetric and exactly
zero for identical configurations. ``METRICS`` lists them; each is chosen by name."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from .errors import InputError
from .registry import Registry
from .validate import configurations, joint_vector

# Largest m*n*d temporary one pairwise call builds at once (~32 MB of float64); bigger inputs go
# through row chunks of A.
_MAX_BLOCK_ELEMENTS = 1 << 22


class Metric(Protocol):
    """A C-space edge cost as a function of the joint displacement ``delta`` (..., d) → (...), given the
    joint velocity and acceleration limits and the joint weights (each (d,), validated by the caller)."""

    name: str
    display_name: str

    def of_delta(
        self, delta: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray, weights: np.ndarray
    ) -> np.ndarray: ...


class Euclidean:
    """Weighted Euclidean joint distance sqrt(sum_k w_k^2 dq_k^2)."""

    name = "euclidean"
    display_name = "Euclidean"

    def of_delta(self, delta, velocity, acceleration, weights):
        sq = (delta * weights) ** 2
        acc = sq[..., 0].copy()
        for k in range(1, sq.shape[-1]):  # fixed joint order, so f(A,B) == f(B,A).T bit for bit
            acc += sq[..., k]
        return np.sqrt(acc)


class MaxJointDiff:
    """Time of the slowest joint at full speed, max_k |dq_k| / v_k (the paper's metric)."""

    name = "max_joint_diff"
    display_name = "max joint diff."

    def of_delta(self, delta, velocity, acceleration, weights):
        return _max_over_joints(np.abs(delta) / velocity)


class Linear:
    """Exact rest-to-rest duration of the synchronised straight joint-space move under velocity and
    acceleration limits."""

    name = "linear"
    display_name = "linear"

    def of_delta(self, delta, velocity, acceleration, weights):
        return _linear_duration(delta, velocity, acceleration)


METRICS: Registry[Metric] = Registry("metric", [Euclidean(), MaxJointDiff(), Linear()])


def _max_over_joints(x: np.ndarray) -> np.ndarray:
    """``np.max(x, axis=-1)``, joint by joint: the same values (NaN included), about five times faster on an
    arm's few joints, whose short last axis numpy reduces slowly."""
    out = x[..., 0].copy()
    for k in range(1, x.shape[-1]):
        np.maximum(out, x[..., k], out=out)
    return out


def _linear_duration(delta: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    # With path parameter s in [0,1], q = a + s*delta: ds/dt <= V = min v_k/|d_k|, d2s/dt2 <= A = min
    # a_k/|d_k|.
    # tv = 1/V, s2 = 1/A. Triangular (V^2/A >= 1 <=> sqrt(s2) >= tv): T = 2 sqrt(s2); trapezoidal: tv + s2/tv.
    # Both are r + s2/r with r = max(tv, sqrt(s2)); r == 0 only for zero displacement, where T = 0.
    ad = np.abs(delta)
    tv = _max_over_joints(ad / v)
    s2 = _max_over_joints(ad / a)
    r = np.maximum(tv, np.sqrt(s2))
    return r + np.divide(s2, r, out=np.zeros_like(r), where=r > 0)


def linear_move_duration(delta, velocity, acceleration) -> np.ndarray:
    """Time-optimal rest-to-rest duration of the straight joint-space move by ``delta`` (..., d), all joints
    synchronised, with |qdot_k| <= velocity_k and |qddot_k| <= acceleration_k; broadcasts over leading
    axes."""
    delta = np.asarray(delta, dtype=float)
    if delta.ndim == 0:
        raise InputError("delta must have a last axis of joints, got a scalar")
    if not np.isfinite(delta).all():
        raise InputError("delta contains NaN or infinite values")
    d = delta.shape[-1]
    return _linear_duration(
        delta, joint_vector(velocity, "velocity", d), joint_vector(acceleration, "acceleration", d)
    )


def _metric(metric) -> Metric:
    return METRICS.get(metric) if isinstance(metric, str) else metric


def _scales(d: int, velocity, acceleration, weights):
    return (
        joint_vector(velocity, "velocity", d),
        joint_vector(acceleration, "acceleration", d),
        joint_vector(weights, "weights", d, allow_zero=True),
    )


def pairwise_cost(metric, A, B, *, velocity, acceleration, weights) -> np.ndarray:
    """(len(A), len(B)) matrix of ``metric`` (a name or a Metric) between every configuration of A and of
    B."""
    m = _metric(metric)
    A = configurations(A, "A")
    B = configurations(B, "B", A.shape[1])
    v, a, w = _scales(A.shape[1], velocity, acceleration, weights)
    rows_, n, d = A.shape[0], B.shape[0], A.shape[1]
    out = np.empty((rows_, n))
    rows = max(1, _MAX_BLOCK_ELEMENTS // max(1, n * d))
    for i in range(0, rows_, rows):  # one pass unless the block is huge
        out[i : i + rows] = m.of_delta(A[i : i + rows, None, :] - B[None, :, :], v, a, w)
    return out


def leg_costs(metric, Q, *, velocity, acceleration, weights) -> np.ndarray:
    """(k-1,) metric cost of each consecutive edge of the configuration sequence Q (k, d)."""
    m = _metric(metric)
    Q = configurations(Q, "Q")
    v, a, w = _scales(Q.shape[1], velocity, acceleration, weights)
    return np.asarray(m.of_delta(Q[:-1] - Q[1:], v, a, w), dtype=float).reshape(len(Q) - 1)


def path_cost(metric, Q, *, velocity, acceleration, weights) -> float:
    """Total metric cost along the configuration sequence Q (k, d): the sum of its consecutive edge costs."""
    return float(leg_costs(metric, Q, velocity=velocity, acceleration=acceleration, weights=weights).sum())
