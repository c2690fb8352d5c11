"""One validation layer for numbers, vectors and arrays a user hands in: each check returns the clean
value or raises InputError naming the parameter and what is wrong with it."""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

from .errors import InputError, InputTypeError, shown

#: seeds are handed to OMPL, LKH and PyVRP: all take a non-negative 31-bit integer
MAX_SEED = 2**31 - 1


def number(
    value,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    allow_inf: bool = False,
) -> float:
    """A real number (not bool), finite unless ``allow_inf``, within [low, high] (low excluded if
    ``low_open``)."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise InputError(f"{name} must be a number, got {shown(value)}")
    try:
        v = float(value)
    except OverflowError:
        raise InputError(f"{name} must be a finite number, got {shown(value)}") from None
    if math.isnan(v) or (math.isinf(v) and not allow_inf):
        raise InputError(f"{name} must be a finite number, got {shown(value)}")
    if low is not None and (v < low or (low_open and v == low)):
        raise InputError(f"{name} must be {'>' if low_open else '>='} {low:g}, got {shown(value)}")
    if high is not None and v > high:
        raise InputError(f"{name} must be <= {high:g}, got {shown(value)}")
    return v


def positive(value, name: str, *, allow_inf: bool = False) -> float:
    """A number > 0 (finite unless ``allow_inf``)."""
    return number(value, name, low=0.0, low_open=True, allow_inf=allow_inf)


def optional_positive(value, name: str) -> float | None:
    """None, or a finite number > 0."""
    return None if value is None else positive(value, name)


def integer(value, name: str, *, low: int | None = None, high: int | None = None) -> int:
    """A whole number (an int or an integral numpy scalar, not bool) within [low, high]."""
    if isinstance(value, bool) or not isinstance(value, (Integral, np.integer)):
        raise InputError(f"{name} must be a whole number, got {shown(value)}")
    v = int(value)
    if low is not None and v < low:
        raise InputError(f"{name} must be >= {low}, got {shown(v)}")
    if high is not None and v > high:
        raise InputError(f"{name} must be <= {high}, got {shown(v)}")
    return v


def seed(value, name: str = "seed") -> int:
    """A random seed: a whole number in 0 … 2³¹ − 1 (what every solver underneath accepts)."""
    return integer(value, name, low=0, high=MAX_SEED)


def joint_vector(value, name: str, d: int, *, allow_zero: bool = False) -> np.ndarray:
    """A per-joint (d,) float vector, finite and positive (non-negative if ``allow_zero``)."""
    if value is None:
        raise InputError(f"{name} is required: one value per joint ({d})")
    x = np.asarray(value, dtype=float)
    if x.shape != (d,):
        raise InputError(f"{name} must have one value per joint, shape ({d},), got shape {x.shape}")
    bad = ~np.isfinite(x) | ((x < 0) if allow_zero else (x <= 0))
    if bad.any():
        need = "non-negative" if allow_zero else "positive"
        k = int(np.flatnonzero(bad)[0])
        raise InputError(f"{name} must be finite and {need} for every joint; joint {k + 1} is {x[k]}")
    return x


def configurations(value, name: str, d: int | None = None) -> np.ndarray:
    """A finite float (k, d) array of joint configurations."""
    X = np.asarray(value, dtype=float)
    if X.ndim != 2 or X.shape[1] == 0:
        raise InputError(
            f"{name} must be a 2-D (count, joints >= 1) array of configurations, got shape {X.shape}"
        )
    if d is not None and X.shape[1] != d:
        raise InputError(f"{name} has {X.shape[1]} joints per configuration, expected {d}")
    if not np.isfinite(X).all():
        row = int(np.flatnonzero(~np.isfinite(X).all(axis=1))[0])
        raise InputError(f"{name} contains NaN or infinite values (row {row})")
    return X


def instance(value, kinds, name: str):
    """``value`` if it is an instance of ``kinds`` (a type or tuple of types; None among them allows None),
    else InputTypeError naming the parameter and the types it takes."""
    kinds = kinds if isinstance(kinds, tuple) else (kinds,)
    if value is None and None in kinds:
        return value
    types = tuple(k for k in kinds if k is not None)
    if not isinstance(value, types):
        want = " or ".join(k.__name__ for k in types) + (" or None" if None in kinds else "")
        raise InputTypeError(f"{name} must be a {want}, got {type(value).__name__}")
    return value


def points(value, name: str = "points") -> np.ndarray:
    """A finite, non-empty, C-contiguous float (n, d) array of points (a 1-D array is n points on a line)."""
    p = np.asarray(value, dtype=float)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2 or len(p) < 1 or p.shape[1] < 1:
        raise InputError(f"{name} must be a non-empty (n, d) array, got shape {p.shape}")
    bad = np.flatnonzero(~np.isfinite(p).all(axis=1))
    if bad.size:
        raise InputError(f"{name}: point {bad[0]} has a NaN or infinite coordinate")
    return np.ascontiguousarray(p)


def permutation(value, name: str, n: int, what: str = "node") -> np.ndarray:
    """An int64 array that visits each of 0 … n-1 once (``what`` names an entry in the messages)."""
    t = np.asarray(value)
    if t.shape != (n,) or (n and not np.issubdtype(t.dtype, np.integer)):
        raise InputError(
            f"{name} must be an integer array of length {n} (one entry per {what}), got {t.shape}"
        )
    if n and ((t < 0).any() or (t >= n).any()):
        raise InputError(f"{name} has a {what} outside 0..{n - 1}")
    seen = np.zeros(n, dtype=bool)
    seen[t] = True
    if not seen.all():
        raise InputError(f"{name} is not a permutation: {what} {int(np.flatnonzero(~seen)[0])} is missing")
    return t.astype(np.int64)


def index(value, name: str, n: int) -> int:
    """A whole number in 0 … n-1: one of n things."""
    if isinstance(value, bool) or not isinstance(value, (Integral, np.integer)) or not 0 <= value < n:
        raise InputError(f"{name} {value!r} is out of range 0..{n - 1}")
    return int(value)


def sizes(values, total: int, *, smallest: int = 1) -> tuple[int, ...]:
    """Target counts, at least one, each a whole number in smallest … total."""
    values = tuple(values)
    if not values:
        raise InputError("sizes: no size given")
    for n in values:
        if isinstance(n, bool) or not isinstance(n, Integral) or not smallest <= n <= total:
            raise InputError(f"sizes: {n!r} must be an integer number of holes in {smallest}..{total}")
    return tuple(int(n) for n in values)


def names(values, registry, param: str) -> tuple[str, ...]:
    """One name or several, at least one, each of a member of ``registry`` (its ``kind`` and ``names()``)."""
    values = (values,) if isinstance(values, str) else tuple(values)
    if not values:
        raise InputError(f"{param}: none given")
    for name in values:
        if name not in registry:
            raise InputError(
                f"{param}: unknown {registry.kind} {name!r}; choose from {', '.join(registry.names())}"
            )
    return values


def divisors(values) -> tuple[int, ...]:
    """Free-DoF step divisors (step = π / divisor), at least one, each a positive integer."""
    values = tuple(values)
    if not values:
        raise InputError("divisors: none given")
    for d in values:
        if isinstance(d, bool) or not isinstance(d, Integral) or d < 1:
            raise InputError(f"divisors: {d!r} must be a positive integer (step = π / divisor)")
    return tuple(int(d) for d in values)


def seeds(values) -> tuple[int, ...]:
    """Random seeds, at least one (see ``seed``)."""
    values = tuple(seed(k) for k in values)
    if not values:
        raise InputError("seeds: none given")
    return values


def n_jobs(value) -> None:
    """Worker processes: a non-zero integer (-1: all cores)."""
    if isinstance(value, bool) or not isinstance(value, Integral) or value == 0:
        raise InputError(f"n_jobs must be a non-zero integer (-1 = all cores), got {value!r}")
