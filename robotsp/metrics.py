"""Configuration-space metrics: edge costs between joint configurations, vectorised over layer pairs.

Every metric depends on a pair only through |q_a - q_b| per joint, so each one is exactly symmetric
and exactly zero for identical configurations.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .errors import InputError
from .registry import Registry

#: name -> f(A (m,d), B (n,d), *, velocity, acceleration, weights) -> (m,n) cost array
METRICS: Registry = Registry("metric")

# name -> g(delta (...,d), v, a, w) -> (...): the same metric as a function of the joint displacement,
# used by path_cost so a k-step path costs O(k*d), not the O(k^2*d) of a full pairwise matrix.
_DELTA_FORMS: dict[str, Callable] = {}

# Largest m*n*d temporary one pairwise call builds at once (~32 MB of float64); bigger inputs go
# through row chunks of A.
_MAX_BLOCK_ELEMENTS = 1 << 22


def _config_array(X, name: str, d: int | None = None) -> np.ndarray:
    """X as a finite float (k, d) array, or InputError naming ``name`` and the fault."""
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] == 0:
        raise InputError(f"{name} must be a 2-D (count, joints >= 1) array of configurations, got shape {X.shape}")
    if d is not None and X.shape[1] != d:
        raise InputError(f"{name} has {X.shape[1]} joints per configuration, expected {d}")
    if not np.isfinite(X).all():
        row = int(np.flatnonzero(~np.isfinite(X).all(axis=1))[0])
        raise InputError(f"{name} contains NaN or infinite values (row {row})")
    return X


def _limit_vector(x, name: str, d: int, *, allow_zero: bool = False) -> np.ndarray:
    """A per-joint (d,) vector, finite and positive (non-negative if ``allow_zero``), or InputError."""
    if x is None:
        raise InputError(f"{name} is required: one value per joint ({d})")
    x = np.asarray(x, dtype=float)
    if x.shape != (d,):
        raise InputError(f"{name} must have one value per joint, shape ({d},), got shape {x.shape}")
    bad = ~np.isfinite(x) | ((x < 0) if allow_zero else (x <= 0))
    if bad.any():
        need = "non-negative" if allow_zero else "positive"
        raise InputError(f"{name} must be finite and {need} for every joint; joint {int(np.flatnonzero(bad)[0])} is {x[bad][0]}")
    return x


def _limits(d: int, velocity, acceleration, weights):
    return (
        _limit_vector(velocity, "velocity", d),
        _limit_vector(acceleration, "acceleration", d),
        _limit_vector(weights, "weights", d, allow_zero=True),
    )


def _metric(name: str):
    """Register ``g(delta, v, a, w)`` as both a pairwise metric (validated, chunked) and a delta form."""

    def deco(g: Callable) -> Callable:
        def pairwise(A, B, *, velocity, acceleration, weights) -> np.ndarray:
            A = _config_array(A, "A")
            B = _config_array(B, "B", A.shape[1])
            v, a, w = _limits(A.shape[1], velocity, acceleration, weights)
            m, n, d = A.shape[0], B.shape[0], A.shape[1]
            out = np.empty((m, n))
            rows = max(1, _MAX_BLOCK_ELEMENTS // max(1, n * d))
            for i in range(0, m, rows):  # one pass unless the block is huge
                out[i : i + rows] = g(A[i : i + rows, None, :] - B[None, :, :], v, a, w)
            return out

        pairwise.__name__ = f"{name}_metric"
        pairwise.__doc__ = g.__doc__
        _DELTA_FORMS[name] = g
        return METRICS.register(name)(pairwise)

    return deco


@_metric("euclidean")
def _euclidean(delta: np.ndarray, v, a, w) -> np.ndarray:
    """Weighted Euclidean joint distance sqrt(sum_k w_k^2 dq_k^2)."""
    sq = (delta * w) ** 2
    acc = sq[..., 0].copy()
    for k in range(1, sq.shape[-1]):  # fixed joint order, so f(A,B) == f(B,A).T bit for bit
        acc += sq[..., k]
    return np.sqrt(acc)


@_metric("max_joint_diff")
def _max_joint_diff(delta: np.ndarray, v, a, w) -> np.ndarray:
    """Time of the slowest joint at full speed, max_k |dq_k| / v_k (the paper's metric)."""
    return np.max(np.abs(delta) / v, axis=-1)


def _linear_duration(delta: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    # With path parameter s in [0,1], q = a + s*delta: ds/dt <= V = min v_k/|d_k|, d2s/dt2 <= A = min a_k/|d_k|.
    # tv = 1/V, s2 = 1/A. Triangular (V^2/A >= 1 <=> sqrt(s2) >= tv): T = 2 sqrt(s2); trapezoidal: tv + s2/tv.
    # Both are r + s2/r with r = max(tv, sqrt(s2)); r == 0 only for zero displacement, where T = 0.
    ad = np.abs(delta)
    tv = np.max(ad / v, axis=-1)
    s2 = np.max(ad / a, axis=-1)
    r = np.maximum(tv, np.sqrt(s2))
    return r + np.divide(s2, r, out=np.zeros_like(r), where=r > 0)


@_metric("linear")
def _linear(delta: np.ndarray, v, a, w) -> np.ndarray:
    """Exact rest-to-rest duration of the synchronised straight joint-space move under velocity/acceleration limits."""
    return _linear_duration(delta, v, a)


def linear_move_duration(delta, velocity, acceleration) -> np.ndarray:
    """Time-optimal rest-to-rest duration of the straight joint-space move by ``delta`` (..., d), all joints
    synchronised, with |qdot_k| <= velocity_k and |qddot_k| <= acceleration_k; broadcasts over leading axes."""
    delta = np.asarray(delta, dtype=float)
    if delta.ndim == 0:
        raise InputError("delta must have a last axis of joints, got a scalar")
    if not np.isfinite(delta).all():
        raise InputError("delta contains NaN or infinite values")
    d = delta.shape[-1]
    v = _limit_vector(velocity, "velocity", d)
    a = _limit_vector(acceleration, "acceleration", d)
    return _linear_duration(delta, v, a)


def pairwise_cost(name: str, A, B, *, velocity, acceleration, weights) -> np.ndarray:
    """(len(A), len(B)) matrix of metric ``name`` between every configuration of A and every one of B."""
    return METRICS.get(name)(A, B, velocity=velocity, acceleration=acceleration, weights=weights)


def path_cost(name: str, Q, **limits) -> float:
    """Total metric cost along the configuration sequence Q (k, d): sum of the k-1 consecutive edge costs."""
    metric = METRICS.get(name)
    Q = _config_array(Q, "Q")
    g = _DELTA_FORMS.get(name)
    if g is None:  # a metric registered elsewhere: one 1x1 call per step
        return float(sum(metric(Q[i : i + 1], Q[i + 1 : i + 2], **limits)[0, 0] for i in range(Q.shape[0] - 1)))
    unknown = set(limits) - {"velocity", "acceleration", "weights"}
    if unknown:
        raise InputError(f"unexpected limit(s) for path_cost: {', '.join(sorted(unknown))}")
    v, a, w = _limits(Q.shape[1], limits.get("velocity"), limits.get("acceleration"), limits.get("weights"))
    if Q.shape[0] < 2:
        return 0.0
    return float(np.sum(g(Q[:-1] - Q[1:], v, a, w)))
