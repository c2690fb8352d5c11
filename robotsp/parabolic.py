"""Bounded-acceleration parabolic interpolation and random-time shortcutting (Hauser & Ng-Thow-Hing, ICRA
2010), the method behind OpenRAVE's ``ParabolicSmoother``.

* ``min_time_1d``: the time-optimal 1-D trajectory between two states, parabola-parabola (PP) or
  parabola-line-parabola (PLP);
* ``fixed_time_1d``: the least-acceleration PP/PLP trajectory of a given duration;
* ``min_time_nd``: one synchronised multi-joint ramp, every joint re-timed to the slowest joint;
* ``straight_nd``: the synchronised rest-to-rest trapezoid along a straight joint line;
* ``DynamicPath``: a C1 chain of ramps, with Hauser's random shortcutting.

Every ramp evaluates its start state and its end state exactly (the last parabola is anchored at the end
state), and a trimmed ramp keeps the original parabolas plus a time window, so the state where a shortcut
cuts a ramp is the same float on both sides of the cut. Distances and speeds whose squares underflow
(below ~1e-150) are outside the closed forms' range: the ramp found may then be slower than optimal.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .errors import InputError, shown
from .validate import configurations, integer, joint_vector, number, positive

#: Relative slack on the velocity and acceleration limits (rounding in the closed forms).
LIMIT_SLACK = 1e-9
#: Least time (s) a shortcut must save: rounding-level gains would splice ramps without shortening the path.
MIN_GAIN = 1e-9


# --------------------------------------------------------------------------- 1-D
@dataclass(frozen=True, eq=False)
class Ramp1D:
    """x(t) on [0, duration]: acceleration a1 on [0, t1], cruise at velocity v on [t1, t2], a2 on
    [t2, duration]; the last parabola is written from the end state, so both ends are exact."""

    x0: float
    v0: float
    x1: float
    v1: float
    a1: float
    a2: float
    v: float  # cruise velocity on [t1, t2] (the peak velocity of a PP ramp, where t1 == t2)
    t1: float
    t2: float
    duration: float

    def evaluate(self, t, order: int = 0) -> np.ndarray:
        """Position (order 0), velocity (1) or acceleration (2) at times t, clamped to [0, duration]."""
        _order(order)
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        T = self.duration
        first = (t <= 0.0) | ((t < self.t1) & (t < T))
        last = ~first & ((t >= self.t2) | (t >= T))
        tb = t - T
        if order == 0:
            xs = self.x0 + self.v0 * self.t1 + 0.5 * self.a1 * self.t1**2
            front = self.x0 + self.v0 * t + 0.5 * self.a1 * t**2
            back = self.x1 + self.v1 * tb + 0.5 * self.a2 * tb**2
            mid = xs + self.v * (t - self.t1)
        elif order == 1:
            front, back, mid = self.v0 + self.a1 * t, self.v1 + self.a2 * tb, np.full_like(t, self.v)
        else:
            front, back, mid = np.full_like(t, self.a1), np.full_like(t, self.a2), np.zeros_like(t)
        return np.where(first, front, np.where(last, back, mid))

    def bounds(self, ta: float = 0.0, tb: float | None = None) -> tuple[float, float]:
        """Exact (min, max) of the position on [ta, tb]: the extrema are at the window ends, the switch
        times or a parabola's vertex, and every candidate is a point of the ramp."""
        tb = self.duration if tb is None else tb
        cand = [ta, tb, self.t1, self.t2]
        if self.a1 != 0.0:
            cand.append(-self.v0 / self.a1)
        if self.a2 != 0.0:
            cand.append(self.duration - self.v1 / self.a2)
        x = self.evaluate(np.clip(np.array(cand), ta, tb), 0)
        return float(x.min()), float(x.max())


def _order(order: int) -> None:
    if order not in (0, 1, 2):
        raise InputError(f"derivative order must be 0, 1 or 2, got {shown(order)}")


def _checked_1d(x0, v0, x1, v1, vmax, amax) -> tuple[float, float, float, float, float, float]:
    """A 1-D problem's end states as finite floats and its limits as positive ones (an InputError names the
    bad value)."""
    x0, v0, x1, v1 = (number(x, n) for x, n in ((x0, "x0"), (v0, "v0"), (x1, "x1"), (v1, "v1")))
    return x0, v0, x1, v1, positive(vmax, "vmax"), positive(amax, "amax")


def _gap(vp: float, v: float, square_gap: float) -> float:
    """vp - v from vp^2 - v^2 without cancellation when vp and v have the same sign (a tiny distance
    between nearly equal speeds would otherwise round to a zero-duration ramp)."""
    return square_gap / (vp + v) if vp * v > 0.0 else vp - v


def _min_time(x0: float, v0: float, x1: float, v1: float, vmax: float, amax: float) -> Ramp1D | None:
    D = x1 - x0
    best: Ramp1D | None = None
    scale = abs(v0) + abs(v1) + math.sqrt(amax * abs(D))
    tol_t = 1e-12 * scale / amax  # rounding in the switch times, relative to the problem's time scale
    for s in (1.0, -1.0):
        # PP: accelerate at s*amax to peak vp, then decelerate at -s*amax (vp^2 from the distance)
        vp2 = s * amax * D + 0.5 * (v0 * v0 + v1 * v1)
        if vp2 < -1e-12 * scale * scale:
            continue
        vp = s * math.sqrt(max(vp2, 0.0))
        half = 0.5 * (v1 - v0) * (v1 + v0)
        ta, tb = (
            _gap(vp, v0, s * amax * D + half) / (s * amax),
            _gap(vp, v1, s * amax * D - half) / (s * amax),
        )
        if ta < -tol_t or tb < -tol_t:
            continue
        ta, tb = max(ta, 0.0), max(tb, 0.0)
        if abs(vp) <= vmax:
            ramp = Ramp1D(x0, v0, x1, v1, s * amax, -s * amax, vp, ta, ta, ta + tb)
        else:  # PLP: the same bang-bang capped at the velocity limit
            vc = s * vmax
            ta, tb = abs(vc - v0) / amax, abs(v1 - vc) / amax
            d1, d3 = 0.5 * (v0 + vc) * ta, 0.5 * (vc + v1) * tb
            tc = (D - d1 - d3) / vc
            if tc < -1e-12 * (abs(D) + abs(d1) + abs(d3)) / vmax:
                continue
            tc = max(tc, 0.0)
            a1, a2 = math.copysign(amax, vc - v0), math.copysign(amax, v1 - vc)
            ramp = Ramp1D(x0, v0, x1, v1, a1, a2, vc, ta, ta + tc, ta + tc + tb)
        if ramp.duration == 0.0 and (x0, v0) != (x1, v1):
            continue  # a rounding-level switch time clamped to 0: a distinct state is never 0 s away
        if best is None or ramp.duration < best.duration:
            best = ramp
    return best


def _min_accel(x0: float, v0: float, x1: float, v1: float, T: float, vmax: float) -> Ramp1D | None:
    """The PP/PLP ramp of duration T > 0 with the least acceleration magnitude under |v| <= vmax (no
    acceleration limit); None if the distance cannot be covered within vmax."""
    D, dv = x1 - x0, v1 - v0
    E = D - 0.5 * T * (v0 + v1)  # distance beyond the constant-acceleration one
    if E == 0.0 and dv == 0.0:
        return Ramp1D(x0, v0, x1, v1, 0.0, 0.0, v0, 0.0, T, T)
    # equal-magnitude PP, first acceleration b: b^2 T^2 - 4 E b - dv^2 = 0, the root with both phases >= 0
    b = dv / T if E == 0.0 else (2.0 * E + math.copysign(math.hypot(2.0 * E, T * dv), E)) / T**2
    ts = min(max(0.5 * (T + dv / b), 0.0), T)
    vs = v0 + b * ts
    if abs(vs) <= vmax * (1.0 + LIMIT_SLACK):
        return Ramp1D(x0, v0, x1, v1, b, -b, vs, ts, ts, T)
    # PLP cruising at the limit on the side of the PP's peak: D = vc T - (n0 + n1) / (2 a)
    vc = math.copysign(vmax, vs)
    n = (vc - v0) * abs(vc - v0) + (vc - v1) * abs(vc - v1)
    den = 2.0 * (vc * T - D)
    if n * den <= 0.0:
        return None
    a = n / den
    ta, tb = abs(vc - v0) / a, abs(v1 - vc) / a
    tc = T - ta - tb
    if tc < -1e-9 * T:
        return None
    a1, a2 = math.copysign(a, vc - v0), math.copysign(a, v1 - vc)
    return Ramp1D(x0, v0, x1, v1, a1, a2, vc, ta, max(ta, T - tb), T)


def _peak_accel(r: Ramp1D) -> float:
    return max(abs(r.a1) if r.t1 > 0 else 0.0, abs(r.a2) if r.t2 < r.duration else 0.0)


def _speeds_ok(v0: float, v1: float, vmax: float) -> bool:
    return max(abs(v0), abs(v1)) <= vmax * (1.0 + LIMIT_SLACK)


def min_time_1d(x0, v0, x1, v1, vmax, amax) -> Ramp1D | None:
    """The time-optimal PP or PLP trajectory from (x0, v0) to (x1, v1) under |v| <= vmax, |a| <= amax; None
    if an end velocity exceeds vmax."""
    x0, v0, x1, v1, vmax, amax = _checked_1d(x0, v0, x1, v1, vmax, amax)
    if not _speeds_ok(v0, v1, vmax):
        return None
    return _min_time(x0, v0, x1, v1, vmax, amax)


def fixed_time_1d(x0, v0, x1, v1, T, vmax, amax) -> Ramp1D | None:
    """The PP/PLP trajectory of duration exactly T with the least acceleration magnitude under |v| <= vmax
    (Hauser's SolveMinAccel); None if it needs more than amax (T below the minimum time, or inside the
    inoperative interval) or an end velocity exceeds vmax."""
    x0, v0, x1, v1, vmax, amax = _checked_1d(x0, v0, x1, v1, vmax, amax)
    T = number(T, "duration T", low=0.0)
    if not _speeds_ok(v0, v1, vmax):
        return None
    if T == 0.0:
        return Ramp1D(x0, v0, x1, v1, 0.0, 0.0, v0, 0.0, 0.0, 0.0) if (x0, v0) == (x1, v1) else None
    ramp = _min_accel(x0, v0, x1, v1, T, vmax)
    if ramp is None or _peak_accel(ramp) > amax * (1.0 + LIMIT_SLACK):
        return None
    return ramp


def _critical_times(x0: float, v0: float, x1: float, v1: float, vmax: float, amax: float) -> list[float]:
    """The durations at which the joint's least acceleration equals amax: the minimum time and the ends of
    the inoperative interval (PP with |a| = amax, and PLP at +-vmax with |a| = amax)."""
    D, out = x1 - x0, []
    for s in (1.0, -1.0):
        disc = 2.0 * (v0 * v0 + v1 * v1) + 4.0 * s * amax * D
        if disc >= 0.0:
            out += [(-s * (v0 + v1) + r * math.sqrt(disc)) / amax for r in (1.0, -1.0)]
        vc = s * vmax
        n = (vc - v0) * abs(vc - v0) + (vc - v1) * abs(vc - v1)
        out.append((D + n / (2.0 * amax)) / vc)
    return [t for t in out if math.isfinite(t) and t > 0.0]


# --------------------------------------------------------------------------- N-D
@dataclass(frozen=True, eq=False)
class RampND:
    """One synchronised multi-joint ramp: joint j follows ramps[j] over the window [start, stop] of its
    time (a trimmed ramp keeps the original parabolas, so cut states are exact)."""

    ramps: tuple[Ramp1D, ...]
    start: float
    stop: float

    @property
    def duration(self) -> float:
        return self.stop - self.start

    @property
    def dof(self) -> int:
        return len(self.ramps)

    def _tau(self, t) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tau = np.clip(self.start + t, self.start, self.stop)
        tau[t <= 0.0] = self.start
        tau[t >= self.duration] = self.stop
        return tau

    def _at(self, tau: np.ndarray, order: int) -> np.ndarray:
        return np.stack([r.evaluate(tau, order) for r in self.ramps], axis=1)

    def _state(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self._at(tau, 0)[0], self._at(tau, 1)[0]

    def evaluate(self, t, order: int = 0) -> np.ndarray:
        """Joint positions (order 0), velocities (1) or accelerations (2), shape (len(t), d); t clamped to
        [0, duration]."""
        _order(order)
        return self._at(self._tau(t), order)

    @property
    def x0(self) -> np.ndarray:
        return self._at(np.array([self.start]), 0)[0]

    @property
    def x1(self) -> np.ndarray:
        return self._at(np.array([self.stop]), 0)[0]

    @property
    def v0(self) -> np.ndarray:
        return self._at(np.array([self.start]), 1)[0]

    @property
    def v1(self) -> np.ndarray:
        return self._at(np.array([self.stop]), 1)[0]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Exact per-joint (min, max) of the positions over the ramp."""
        b = np.array([r.bounds(self.start, self.stop) for r in self.ramps])
        return b[:, 0], b[:, 1]


def _whole(ramps: list[Ramp1D]) -> RampND:
    return RampND(tuple(ramps), 0.0, ramps[0].duration)


def _vector(value, name: str, d: int | None = None) -> np.ndarray:
    x = np.asarray(value, dtype=float)
    if x.ndim != 1 or x.size == 0 or (d is not None and x.shape != (d,)):
        want = f"({d},)" if d is not None else "(joints,)"
        raise InputError(f"{name} must have shape {want}, got shape {x.shape}")
    if not np.isfinite(x).all():
        raise InputError(f"{name} contains NaN or infinite values")
    return x


def _bounds(lower, upper, d: int) -> tuple[np.ndarray, np.ndarray] | None:
    if lower is None and upper is None:
        return None
    if lower is None or upper is None:
        raise InputError("joint bounds need both lower and upper (or neither)")
    lo, hi = (np.asarray(b, dtype=float) for b in (lower, upper))
    if lo.shape != (d,) or hi.shape != (d,):
        raise InputError(f"joint bounds must have shape ({d},), got {lo.shape} and {hi.shape}")
    if np.isnan(lo).any() or np.isnan(hi).any() or (lo > hi).any():
        raise InputError("joint bounds must be numbers with lower <= upper for every joint")
    return lo, hi


def min_time_nd(x0, v0, x1, v1, vmax, amax, lower=None, upper=None) -> RampND | None:
    """The synchronised ramp from (x0, v0) to (x1, v1): T = the slowest joint's minimum time, every other
    joint re-timed to T with least acceleration. If a joint cannot be done in T (its inoperative interval),
    the larger durations where some joint's least acceleration equals amax are tried in increasing order.
    None if none works, an end velocity exceeds vmax, or (with lower/upper) a joint leaves its bounds."""
    x0 = _vector(x0, "x0")
    d = len(x0)
    v0, x1, v1 = _vector(v0, "v0", d), _vector(x1, "x1", d), _vector(v1, "v1", d)
    vmax, amax = joint_vector(vmax, "vmax", d), joint_vector(amax, "amax", d)
    box = _bounds(lower, upper, d)
    args = [(float(x0[j]), float(v0[j]), float(x1[j]), float(v1[j]), float(vmax[j])) for j in range(d)]
    if not all(_speeds_ok(a[1], a[3], a[4]) for a in args):
        return None
    fastest = [_min_time(*a, float(amax[j])) for j, a in enumerate(args)]
    if any(r is None for r in fastest):
        return None
    T = max(r.duration for r in fastest if r is not None)
    ramps = _synchronise(fastest, args, amax, T)
    if ramps is None:
        later = sorted({c for j, a in enumerate(args) for c in _critical_times(*a, float(amax[j])) if c > T})
        for c in later:
            ramps = _synchronise(None, args, amax, c)
            if ramps is not None:
                break
    if ramps is None:
        return None
    ramp = _whole(ramps)
    if box is not None:
        lo, hi = ramp.bounds()
        if (lo < box[0]).any() or (hi > box[1]).any():
            return None
    return ramp


def _synchronise(fastest, args, amax: np.ndarray, T: float) -> list[Ramp1D] | None:
    """Every joint in exactly T (a joint whose own minimum time is T keeps its min-time ramp)."""
    out = []
    for j, (x0, v0, x1, v1, vm) in enumerate(args):
        if fastest is not None and fastest[j].duration == T:
            out.append(fastest[j])
            continue
        r = fixed_time_1d(x0, v0, x1, v1, T, vm, amax[j])
        if r is None:
            return None
        out.append(r)
    return out


def straight_nd(x0, x1, vmax, amax) -> RampND:
    """The time-optimal rest-to-rest ramp along the straight line x0 -> x1 (Hauser's SolveMinTimeLinear):
    x(t) = x0 + s(t) (x1 - x0) with s a synchronised trapezoid (or triangle) limited by the tightest joint."""
    x0 = _vector(x0, "x0")
    d = len(x0)
    x1 = _vector(x1, "x1", d)
    vmax, amax = joint_vector(vmax, "vmax", d), joint_vector(amax, "amax", d)
    delta = x1 - x0
    if not delta.any():
        return _whole([Ramp1D(a, 0.0, a, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0) for a in x0])
    # the inverse path speed and acceleration bounds (s in [0, 1]) are m * cv and m * ca; m is kept apart so
    # that a subnormal move neither underflows to a zero bound nor overflows its path acceleration
    m = float(np.max(np.abs(delta)))
    u = delta / m
    cv, ca = float(np.max(np.abs(u) / vmax)), float(np.max(np.abs(u) / amax))
    if ca >= m * cv * cv:  # triangle: the speed bound is never reached
        ta = math.sqrt(m) * math.sqrt(ca)
        T = 2.0 * ta
    else:
        ta = ca / cv
        T = m * cv + ta
    ramps = [
        Ramp1D(float(a), 0.0, float(b), 0.0, e / ca, -e / ca, ta * (e / ca), ta, T - ta, T)
        for a, b, e in zip(x0, x1, u, strict=True)
    ]
    return _whole(ramps)


# --------------------------------------------------------------------------- path
class DynamicPath:
    """A C1 chain of RampND (each ramp starts in the state the previous one ends in), under per-joint
    velocity and acceleration limits; mutable, since shortcutting splices ramps in place."""

    def __init__(self, ramps, vmax, amax):
        ramps = list(ramps)
        if not ramps or not all(isinstance(r, RampND) for r in ramps):
            raise InputError("a DynamicPath needs a non-empty sequence of RampND")
        d = ramps[0].dof
        if any(r.dof != d for r in ramps):
            raise InputError("every ramp of a DynamicPath must have the same number of joints")
        self.ramps: list[RampND] = ramps
        self.vmax = joint_vector(vmax, "vmax", d)
        self.amax = joint_vector(amax, "amax", d)

    @classmethod
    def from_milestones(cls, points, vmax, amax) -> DynamicPath:
        """Rest-to-rest straight ramps (straight_nd) between consecutive milestones (k, d)."""
        P = configurations(points, "milestones")
        if len(P) == 1:
            return cls([straight_nd(P[0], P[0], vmax, amax)], vmax, amax)
        return cls([straight_nd(a, b, vmax, amax) for a, b in zip(P[:-1], P[1:], strict=True)], vmax, amax)

    @property
    def dof(self) -> int:
        return self.ramps[0].dof

    def _starts(self) -> tuple[np.ndarray, float]:
        ends = np.cumsum([r.duration for r in self.ramps])
        return np.concatenate([[0.0], ends[:-1]]), float(ends[-1])

    @property
    def duration(self) -> float:
        return self._starts()[1]

    def _locate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        starts, _ = self._starts()
        k = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(self.ramps) - 1)
        return k, t - starts[k]

    def evaluate(self, t, order: int = 0) -> np.ndarray:
        """Joint positions (order 0), velocities (1) or accelerations (2), shape (len(t), d); t clamped to
        [0, duration]."""
        _order(order)
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty((len(t), self.dof))
        k, u = self._locate(t)
        for j in np.unique(k):
            m = k == j
            out[m] = self.ramps[j].evaluate(u[m], order)
        duration = self.duration
        if (t >= duration).any():  # exact end state (u may fall short of the last ramp's end by rounding)
            out[t >= duration] = self.ramps[-1].evaluate([np.inf], order)[0]
        return out

    def shortcut(
        self,
        iterations: int,
        rng: np.random.Generator,
        feasible: Callable[[RampND], bool],
        lower=None,
        upper=None,
        *,
        whole_first: bool = False,
        min_gain: float = MIN_GAIN,
    ) -> int:
        """Hauser's random shortcutting, ``iterations`` tries; each consumes ``rng.random(2)`` (times t1 < t2
        uniform on [0, duration]; with ``whole_first`` the first try spans the whole path instead, as
        OpenRAVE's ParabolicSmoother does) and replaces the path between them with min_time_nd (velocity
        limits raised to the two states' speeds, as OpenRAVE's) when that saves more than ``min_gain`` seconds
        and ``feasible`` accepts it (checked in that order). Returns the number of shortcuts made."""
        iterations = integer(iterations, "iterations", low=0)
        if not isinstance(rng, np.random.Generator):
            raise InputError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        if not callable(feasible):
            raise InputError("feasible must be a callable taking a RampND")
        _bounds(lower, upper, self.dof)
        min_gain = number(min_gain, "min_gain (s)", low=0.0)
        made = 0
        for k in range(iterations):
            t1, t2 = np.sort(rng.random(2) * self.duration)
            if whole_first and k == 0:
                t1, t2 = 0.0, self.duration
            (i1, i2), (u1, u2) = self._locate(np.array([t1, t2]))
            if i1 == i2:
                continue
            a, b = self.ramps[i1], self.ramps[i2]
            tau1, tau2 = a._tau(u1), b._tau(u2)
            (xa, va), (xb, vb) = a._state(tau1), b._state(tau2)
            vmax = np.maximum(self.vmax, np.maximum(np.abs(va), np.abs(vb)))
            new = min_time_nd(xa, va, xb, vb, vmax, self.amax, lower, upper)
            if new is None or not new.duration < t2 - t1 - max(min_gain, MIN_GAIN) or not feasible(new):
                continue
            head, tail = replace(a, stop=float(tau1[0])), replace(b, start=float(tau2[0]))
            middle = [r for r in (head, new, tail) if r.duration > 0.0 or r is new]
            self.ramps[i1 : i2 + 1] = middle
            made += 1
        return made
