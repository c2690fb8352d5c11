"""Tests for robotsp.parabolic: PP/PLP ramps against hand-computed closed forms, a discretised
linear-programming reference (any piecewise-constant-acceleration profile the LP finds is a real trajectory,
so nothing may beat it) and a root finder on the reachable-distance envelope (the exact least acceleration
of any trajectory); and random shortcutting of a DynamicPath."""

from __future__ import annotations

import decimal
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq, linprog

from robotsp.errors import InputError
from robotsp.parabolic import (
    DynamicPath,
    Ramp1D,
    RampND,
    fixed_time_1d,
    min_time_1d,
    min_time_nd,
    straight_nd,
)

SLACK = 1e-9  # relative slack on the velocity and acceleration limits
PROPS = settings(deadline=None, max_examples=40)
N_LP = 200  # intervals of the discretised reference


# --------------------------------------------------------------------------- references
def lp_profile(x0, v0, x1, v1, T, vmax, amax=None, n=N_LP):
    """Piecewise-constant accelerations on n equal intervals of [0, T] joining the two states with
    |v| <= vmax at the nodes (hence everywhere): with amax, whether one with |a| <= amax exists (bool);
    without, the least max |a| of such a profile (None if none)."""
    # every row divided by T (velocities) or T^2 (positions), so the solver's tolerances are in units of
    # acceleration whatever T is
    j = np.arange(n)
    A_eq = np.array([np.full(n, 1.0 / n), (n - j - 0.5) / n**2])
    b_eq = np.array([(v1 - v0) / T, (x1 - x0 - v0 * T) / T**2])
    L = np.tril(np.ones((n - 1, n))) / n  # (velocity at nodes 1..n-1 minus v0) / T
    A_ub = np.vstack([L, -L])
    b_ub = np.concatenate([np.full(n - 1, (vmax - v0) / T), np.full(n - 1, (vmax + v0) / T)])
    if amax is not None:
        res = linprog(np.zeros(n), A_ub, b_ub, A_eq, b_eq, bounds=[(-amax, amax)] * n, method="highs")
        return res.status == 0
    eye, col = np.eye(n), -np.ones((n, 1))  # with alpha as the last variable: +-a_j - alpha <= 0
    A_ub = np.vstack(
        [np.hstack([A_ub, np.zeros((2 * n - 2, 1))]), np.hstack([eye, col]), np.hstack([-eye, col])]
    )
    b_ub = np.concatenate([b_ub, np.zeros(2 * n)])
    A_eq = np.hstack([A_eq, np.zeros((2, 1))])
    c = np.zeros(n + 1)
    c[-1] = 1.0
    res = linprog(c, A_ub, b_ub, A_eq, b_eq, bounds=[(None, None)] * (n + 1), method="highs")
    return float(res.x[-1]) if res.status == 0 else None


def envelope_min_accel(x0, v0, x1, v1, T, vmax):
    """Least max |a| of any trajectory of duration T joining the states under |v| <= vmax, by root finding
    on the reachable distances: with |a| <= a the farthest trajectory has the velocity
    min(vmax, v0 + a t, v1 + a (T - t)) and the nearest max(-vmax, v0 - a t, v1 - a (T - t)); every distance
    in between is reachable. inf if none (the distance needs more than vmax)."""
    D = x1 - x0

    def reach(a, sign):
        lines = [(v0, sign * a), (v1 + sign * a * T, -sign * a)]  # (intercept, slope)
        kinks = [0.0, T, (lines[1][0] - lines[0][0]) / (2 * sign * a) if a > 0 else 0.0]
        kinks += [(sign * vmax - c) / m for c, m in lines if m != 0]
        t = np.unique(np.clip(kinks, 0.0, T))
        f = np.min if sign > 0 else np.max
        v = f([np.full_like(t, sign * vmax)] + [c + m * t for c, m in lines], axis=0)
        return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)))  # exact: linear between kinks

    lo = abs(v1 - v0) / T
    for sign in (1.0, -1.0):
        if sign * (D - reach(lo, sign)) > 0:  # beyond the reach with the least acceleration
            if sign * D >= vmax * T:
                return math.inf
            hi = 2 * lo + 1.0
            while sign * (D - reach(hi, sign)) > 0:
                hi *= 2
            return brentq(
                lambda a, sg: reach(a, sg) - D, lo, hi, args=(sign,), xtol=1e-300, rtol=1e-15, maxiter=500
            )
    return lo


def straight_closed_form(delta, v, a):
    """Duration of the synchronised rest-to-rest trapezoid (triangle) along delta: path speed bound
    V = min v / |delta|, acceleration bound A = min a / |delta|; triangle 2 / sqrt(A) when V^2 >= A, else
    1 / V + V / A (written with 1 / V and 1 / A, which do not overflow for tiny moves)."""
    iv, ia = np.max(np.abs(delta) / v), np.max(np.abs(delta) / a)
    return 2.0 * math.sqrt(ia) if ia >= iv * iv else iv + ia / iv


def dense(duration, n=4001):
    return np.linspace(0.0, duration, n)


def assert_ramp_ok(r: Ramp1D | RampND, vmax, amax):
    """Limits respected at dense samples, and position/velocity/acceleration consistent (C1, no jumps)."""
    t = dense(r.duration)
    x, v, a = (r.evaluate(t, k) for k in (0, 1, 2))
    assert np.all(np.abs(v) <= vmax * (1 + SLACK) + 1e-12)
    assert np.all(np.abs(a) <= amax * (1 + SLACK) + 1e-12)
    assert_consistent(t, x, v, amax)


def assert_consistent(t, x, v, amax):
    """x is the integral of v and v is amax-Lipschitz between samples (trapezoid rule error <= amax h^2 / 4):
    holds only if position and velocity are continuous and the acceleration bounded."""
    h = np.diff(t)[:, None] if np.ndim(x) == 2 else np.diff(t)
    scale = 1e-9 * (1 + np.max(np.abs(x)))
    assert np.all(np.abs(np.diff(v, axis=0)) <= amax * h * (1 + 1e-6) + 1e-9)
    trap = 0.5 * h * (v[1:] + v[:-1])
    assert np.all(np.abs(np.diff(x, axis=0) - trap) <= 0.25 * amax * h * h * (1 + 1e-6) + scale)


def unit(lo, hi):
    """Floats in [lo, hi], those below 1e-100 in magnitude set to 0 (their squares underflow: outside the
    closed forms' range, as the module says)."""
    return st.floats(lo, hi).map(lambda f: 0.0 if abs(f) < 1e-100 else f)


def states():
    """(x0, v0, x1, v1, vmax, amax) with end speeds within vmax."""

    @st.composite
    def make(draw):
        vmax, amax = draw(st.floats(0.5, 3.0)), draw(st.floats(0.5, 5.0))
        f0, f1 = draw(unit(-1, 1)), draw(unit(-1, 1))
        x0, x1 = draw(unit(-3, 3)), draw(unit(-3, 3))
        return x0, f0 * vmax, x1, f1 * vmax, vmax, amax

    return make()


# --------------------------------------------------------------------------- min_time_1d
@pytest.mark.parametrize(
    "args, expected",
    [
        ((0.0, 0.0, 2.0, 0.0, 10.0, 0.5), 2 * math.sqrt(2.0 / 0.5)),  # rest-to-rest triangle
        ((1.0, 0.0, -9.0, 0.0, 2.0, 1.0), 10.0 / 2.0 + 2.0 / 1.0),  # trapezoid, negative direction
        ((0.0, 1.0, 0.5, 0.0, 5.0, 1.0), 1.0),  # pure braking
        ((0.0, 1.0, 2.0, 0.0, 10.0, 1.0), 2 * math.sqrt(2.0 + 0.5) - 1.0),  # PP with v0 != 0
        ((0.0, 0.5, 5.0, 0.0, 1.0, 1.0), 0.5 + 1.0 + (5.0 - 0.375 - 0.5)),  # PLP with v0 != 0
        ((0.0, 1.0, 0.1, 1.0, 2.0, 1.0), -2.0 + math.sqrt(4.4)),  # brake then speed up again
        ((3.0, -1.0, 3.0, -1.0, 1.0, 1.0), 0.0),  # already there
    ],
)
def test_min_time_1d_closed_forms(args, expected):
    """Hand-computed minimum times; ends exact at the duration, limits respected."""
    r = min_time_1d(*args)
    assert r is not None
    assert r.duration == pytest.approx(expected, rel=1e-12, abs=1e-15)
    x0, v0, x1, v1, vmax, amax = args
    assert r.evaluate(0.0, 0) == x0 and r.evaluate(0.0, 1) == v0
    assert r.evaluate(r.duration, 0) == x1 and r.evaluate(r.duration, 1) == v1
    assert_ramp_ok(r, vmax, amax)


def test_min_time_1d_rejects_fast_ends():
    assert min_time_1d(0.0, 2.5, 1.0, 0.0, 2.0, 1.0) is None
    assert min_time_1d(0.0, 0.0, 1.0, -2.5, 2.0, 1.0) is None


@PROPS
@given(states())
def test_min_time_1d_is_optimal(s):
    """Exact ends, limits at dense samples (so the ramp itself proves its duration achievable), and no profile
    of any shape is faster: the LP is infeasible just below the duration."""
    x0, v0, x1, v1, vmax, amax = s
    r = min_time_1d(*s)
    assert r is not None
    assert r.evaluate(r.duration, 0) == x1 and r.evaluate(r.duration, 1) == v1
    assert_ramp_ok(r, vmax, amax)
    if r.duration > 1e-3:
        assert not lp_profile(x0, v0, x1, v1, r.duration * (1 - 1e-3), vmax, amax)


# --------------------------------------------------------------------------- fixed_time_1d
@PROPS
@given(states(), st.floats(1.0, 4.0))
def test_fixed_time_1d_least_acceleration(s, stretch):
    """Duration exactly T, exact ends, vmax respected, and |a| equal to the least acceleration of any
    trajectory (root-finder reference); never above the LP's; None exactly when that least acceleration
    exceeds amax (and then the LP cannot do it either)."""
    x0, v0, x1, v1, vmax, amax = s
    tmin = min_time_1d(*s).duration
    T = tmin * stretch + 1e-3
    r = fixed_time_1d(x0, v0, x1, v1, T, vmax, amax)
    ref = envelope_min_accel(x0, v0, x1, v1, T, vmax)
    if r is None:
        assert ref >= amax * (1 - 1e-9)
        assert not lp_profile(x0, v0, x1, v1, T, vmax, amax)
        return
    assert ref <= amax * (1 + 1e-9)
    assert r.duration == T
    assert r.evaluate(T, 0) == x1 and r.evaluate(T, 1) == v1
    assert_ramp_ok(r, vmax, amax)
    peak = float(np.max(np.abs(r.evaluate(dense(T), 2))))
    assert peak == pytest.approx(ref, rel=1e-7, abs=1e-12)
    lp = lp_profile(x0, v0, x1, v1, T, vmax)
    assert lp is not None and peak <= lp * (1 + 1e-6) + 1e-7 * amax  # (the LP solver's tolerance)


def test_fixed_time_1d_pp_closed_form():
    """Rest to rest over D in T: the least acceleration is the triangle's 4 D / T^2."""
    r = fixed_time_1d(0.0, 0.0, 1.0, 0.0, 4.0, 10.0, 1.0)
    assert r is not None
    assert np.max(np.abs(r.evaluate(dense(4.0), 2))) == pytest.approx(4 * 1.0 / 16.0, rel=1e-12)


def test_fixed_time_1d_plp_under_velocity_limit():
    """Rest to rest over 3 in 4 s with vmax 1: the triangle would peak at 1.5, so cruise at 1 with
    a = 1 / (4 - 3) (from 3 = 1 * (4 - 1 / a))."""
    r = fixed_time_1d(0.0, 0.0, 3.0, 0.0, 4.0, 1.0, 5.0)
    assert r is not None
    assert np.max(np.abs(r.evaluate(dense(4.0), 1))) == pytest.approx(1.0, rel=1e-12)
    assert np.max(np.abs(r.evaluate(dense(4.0), 2))) == pytest.approx(1.0, rel=1e-12)
    assert fixed_time_1d(0.0, 0.0, 3.0, 0.0, 2.9, 1.0, 5.0) is None  # 3 at <= 1 takes more than 3 s


def test_fixed_time_1d_inoperative_interval():
    """v0 = v1 = 1 over 0.1 with amax 1 needs |a| = 4 |0.1 - T| / T^2 <= 1: feasible for T in
    [sqrt(4.4) - 2, 2 - sqrt(3.6)] = [0.0976, 0.1026] and [2 + sqrt(3.6), inf), infeasible between (the LP
    agrees)."""
    args = (0.0, 1.0, 0.1, 1.0)
    lo, hi = 2 - math.sqrt(3.6), 2 + math.sqrt(3.6)
    assert fixed_time_1d(*args, 0.1, 2.0, 1.0) is not None
    for T in (lo * 1.01, 1.0, 3.0, hi * 0.999):
        assert fixed_time_1d(*args, T, 2.0, 1.0) is None
    assert not lp_profile(*args, 1.0, 2.0, 1.0)
    for T in (hi * 1.001, 6.0):
        assert fixed_time_1d(*args, T, 2.0, 1.0) is not None
    assert lp_profile(*args, 4.0, 2.0, 1.0)


@pytest.mark.parametrize("scale", [1e-150, 1e-266, 1e-300])
def test_fixed_time_1d_is_scale_invariant_down_to_tiny_moves(scale):
    """Positions and speeds times a tiny scale give the unit problem's ramp times that scale: the same
    switch times, accelerations and speeds in proportion (where the squares of the distances underflow,
    the least-acceleration root is taken with hypot)."""
    unit = (1.12225570, 4.40888229, 0.98174726, -4.16096533)
    ref = fixed_time_1d(*unit, 1.0326598884469471, 10.0, 10.0)
    r = fixed_time_1d(*(scale * u for u in unit), 1.0326598884469471, 10.0, 10.0)
    assert ref is not None and r is not None
    assert (r.t1, r.t2) == (pytest.approx(ref.t1, rel=1e-9), pytest.approx(ref.t2, rel=1e-9))
    for k in ("a1", "a2", "v"):
        assert getattr(r, k) == pytest.approx(scale * getattr(ref, k), rel=1e-9)


def test_fixed_time_1d_below_minimum_time():
    assert fixed_time_1d(0.0, 0.0, 1.0, 0.0, 1.9, 10.0, 1.0) is None
    assert fixed_time_1d(0.0, 0.0, 1.0, 0.0, 2.0, 10.0, 1.0) is not None


# --------------------------------------------------------------------------- min_time_nd
def nd_states(d=3):
    @st.composite
    def make(draw):
        rows = [draw(states()) for _ in range(d)]
        return tuple(np.array(c) for c in zip(*rows, strict=True))

    return make()


@PROPS
@given(nd_states())
def test_min_time_nd_synchronised(s):
    """Exact end states, every joint ends together, T = the slowest joint's minimum time whenever every joint
    can be re-timed to it, else the first later duration at which all can (by the root-finder reference, on
    a grid of durations in between), and the limits hold."""
    x0, v0, x1, v1, vmax, amax = s
    r = min_time_nd(*s)
    assert r is not None
    T = max(min_time_1d(*(c[j] for c in s)).duration for j in range(3))

    def worst(T):  # the largest least-acceleration / amax over the joints, for duration T
        return max(envelope_min_accel(x0[j], v0[j], x1[j], v1[j], T, vmax[j]) / amax[j] for j in range(3))

    if T == 0.0:  # every joint already there
        assert r.duration == 0.0
    elif worst(T) <= 1 - 1e-9:
        assert r.duration == pytest.approx(T, rel=1e-12)
    elif r.duration > T * (1 + 1e-9):
        assert all(worst(t) > 1 for t in np.linspace(T, r.duration, 60)[1:-1])
    assert r.duration == 0.0 or worst(r.duration) <= 1 + 1e-9
    assert all(q.duration == r.duration for q in r.ramps)
    for got, want in zip((r.x0, r.v0, r.x1, r.v1), (x0, v0, x1, v1), strict=True):
        assert np.array_equal(got, want)
    assert_ramp_ok(r, vmax, amax)
    lo, hi = r.bounds()
    xs = r.evaluate(dense(r.duration, 20001), 0)
    assert np.all(xs.min(axis=0) >= lo - 1e-12) and np.all(xs.max(axis=0) <= hi + 1e-12)
    assert np.allclose(xs.min(axis=0), lo, atol=1e-6) and np.allclose(xs.max(axis=0), hi, atol=1e-6)


def test_min_time_nd_skips_inoperative_interval():
    """Joint 0 (v = 1 through 0.1) cannot be done in joint 1's 1 s: the next duration is the interval's
    upper end 2 + sqrt(3.6)."""
    r = min_time_nd([0, 0], [1, 0], [0.1, 0.25], [1, 0], [2, 2], [1, 1])
    assert min_time_1d(0, 0, 0.25, 0, 2, 1).duration == pytest.approx(1.0)
    assert r is not None
    assert r.duration == pytest.approx(2 + math.sqrt(3.6), rel=1e-12)
    assert np.array_equal(r.x1, [0.1, 0.25]) and np.array_equal(r.v1, [1, 0])
    assert_ramp_ok(r, np.array([2.0, 2.0]), np.array([1.0, 1.0]))


def test_min_time_nd_bounds():
    """Joint 0 brakes from v = 1 at 0 and comes back, overshooting to 0.5; joint 1 stays at 1: the ramp is
    rejected iff a bound cuts the overshoot or an end."""
    args = ([0.0, 1.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [2.0, 2.0], [1.0, 1.0])
    r = min_time_nd(*args)
    assert r is not None and r.bounds()[1][0] == pytest.approx(0.5, rel=1e-12)
    assert np.max(r.evaluate(dense(r.duration), 0)[:, 0]) == pytest.approx(0.5, rel=1e-6)
    assert min_time_nd(*args, lower=[-1, 0], upper=[0.4, 2]) is None
    assert min_time_nd(*args, lower=[-1, 1.0], upper=[0.5 + 1e-9, 1.0]) is not None
    assert min_time_nd(*args, lower=[0.0, 0.0], upper=[1.0, 2.0]) is not None
    assert min_time_nd(*args, lower=[0.1, 0.0], upper=[1.0, 2.0]) is None  # starts outside
    assert min_time_nd([0.0], [3.0], [1.0], [0.0], [2.0], [1.0]) is None  # start too fast


# --------------------------------------------------------------------------- straight_nd
@PROPS
@given(
    st.lists(st.floats(-3, 3), min_size=8, max_size=8),
    st.lists(st.floats(0.3, 3), min_size=8, max_size=8),
    st.integers(0, 3),
)
def test_straight_nd_on_the_line(vals, lims, still):
    """Every sample is x0 + s (x1 - x0) with s in [0, 1] nondecreasing; rest to rest; exact ends; duration
    equals the synchronised trapezoid's closed form; limits hold."""
    x0, x1 = np.array(vals[:4]), np.array(vals[4:])
    x1[:still] = x0[:still]  # some joints not moving
    vmax, amax = np.array(lims[:4]), np.array(lims[4:])
    r = straight_nd(x0, x1, vmax, amax)
    delta = x1 - x0
    if not delta.any():
        assert r.duration == 0.0
        return
    assert r.duration == pytest.approx(straight_closed_form(delta, vmax, amax), rel=1e-12)
    t = dense(r.duration)
    q = r.evaluate(t, 0)
    k = np.argmax(np.abs(delta))
    s = (q[:, k] - x0[k]) / delta[k]  # (not a projection: delta @ delta underflows for tiny moves)
    assert np.allclose(q, x0 + s[:, None] * delta, atol=1e-12, rtol=0)
    assert np.all(s >= -1e-12) and np.all(s <= 1 + 1e-12) and np.all(np.diff(s) >= -1e-12)
    assert np.array_equal(r.x0, x0) and np.array_equal(r.x1, x1)
    assert not r.v0.any() and not r.v1.any()
    assert_ramp_ok(r, vmax, amax)
    # time optimal: some joint is at its acceleration limit, and at its speed limit unless a triangle
    assert np.isclose(np.max(np.abs(r.evaluate(t, 2)) / amax), 1.0, rtol=1e-9)


def test_straight_nd_subnormal_move():
    """A move of one subnormal step: the duration is 2 sqrt(|dx| / a) (Decimal, no underflow), the ends exact,
    nothing NaN. Its path bounds |dx| / a underflow to 0 in floats."""
    x0, x1 = np.zeros(3), np.array([0.0, 5e-324, 0.0])
    r = straight_nd(x0, x1, VMAX, AMAX)
    want = 2 * (decimal.Decimal(5e-324) / decimal.Decimal(3)).sqrt()
    assert r.duration == pytest.approx(float(want), rel=1e-12)
    for k in (0, 1, 2):
        assert np.all(np.isfinite(r.evaluate(dense(r.duration, 11), k)))
    assert np.array_equal(r.evaluate([r.duration], 0)[0], x1) and not r.evaluate([r.duration], 1).any()


# --------------------------------------------------------------------------- DynamicPath
ZIGZAG = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.5], [2.0, 0.0, 0.0], [3.0, 1.0, -0.5], [4.0, 0.0, 0.0]])
VMAX, AMAX = np.array([1.0, 1.5, 2.0]), np.array([2.0, 3.0, 1.0])


def assert_path_ok(p: DynamicPath, start, end):
    """Exact start and end state, exact C1 joints between ramps, limits, and continuity across the path."""
    assert np.array_equal(p.evaluate([0.0], 0)[0], start) and np.array_equal(
        p.evaluate([p.duration], 0)[0], end
    )
    assert not p.evaluate([0.0], 1).any() and not p.evaluate([p.duration], 1).any()
    for a, b in zip(p.ramps[:-1], p.ramps[1:], strict=True):
        assert np.array_equal(a.x1, b.x0) and np.array_equal(a.v1, b.v0)
    t = dense(p.duration, 20001)
    x, v, acc = (p.evaluate(t, k) for k in (0, 1, 2))
    assert np.all(np.abs(v) <= p.vmax * (1 + SLACK) + 1e-12)
    assert np.all(np.abs(acc) <= p.amax * (1 + SLACK) + 1e-12)
    assert_consistent(t, x, v, p.amax)


def test_from_milestones_duration():
    p = DynamicPath.from_milestones(ZIGZAG, VMAX, AMAX)
    parts = [straight_nd(a, b, VMAX, AMAX).duration for a, b in zip(ZIGZAG[:-1], ZIGZAG[1:], strict=True)]
    assert len(p.ramps) == 4 and p.duration == pytest.approx(sum(parts), rel=1e-15)
    assert_path_ok(p, ZIGZAG[0], ZIGZAG[-1])
    assert np.allclose(p.evaluate(np.cumsum(parts)[:-1], 0), ZIGZAG[1:-1], atol=1e-12)
    one = DynamicPath.from_milestones(ZIGZAG[:1], VMAX, AMAX)
    assert one.duration == 0.0 and np.array_equal(one.evaluate([0.0, 1.0], 0), ZIGZAG[[0, 0]])


def test_shortcut_always_true_shortens():
    """Every shortcut made is strictly shorter; the zig-zag gets shorter overall and stays valid."""
    p = DynamicPath.from_milestones(ZIGZAG, VMAX, AMAX)
    before = p.duration
    rng = np.random.default_rng(1)
    made, last = 0, before
    for _ in range(100):
        n = p.shortcut(1, rng, lambda r: True)
        assert (p.duration < last) if n else (p.duration == last)
        made, last = made + n, p.duration
    assert made > 0 and p.duration < 0.9 * before
    assert_path_ok(p, ZIGZAG[0], ZIGZAG[-1])


def test_shortcut_always_false_changes_nothing():
    """No ramp replaced, and exactly two uniforms drawn per iteration."""
    p = DynamicPath.from_milestones(ZIGZAG, VMAX, AMAX)
    ramps = list(p.ramps)
    seen = []
    rng = np.random.default_rng(5)
    assert p.shortcut(50, rng, lambda r: seen.append(r) or False) == 0
    assert seen and all(isinstance(r, RampND) for r in seen)
    assert len(p.ramps) == len(ramps) and all(a is b for a, b in zip(p.ramps, ramps, strict=True))
    ref = np.random.default_rng(5)
    for _ in range(50):
        ref.random(2)
    assert rng.random() == ref.random()


def test_shortcut_deterministic():
    runs = []
    for _ in range(2):
        p = DynamicPath.from_milestones(ZIGZAG, VMAX, AMAX)
        n = p.shortcut(60, np.random.default_rng(42), lambda r: True)
        runs.append((n, [r.duration for r in p.ramps], p.evaluate(dense(p.duration, 101), 0)))
    assert runs[0][0] == runs[1][0] and runs[0][1] == runs[1][1]
    assert np.array_equal(runs[0][2], runs[1][2])


@settings(deadline=None, max_examples=15)
@given(
    st.lists(st.lists(st.floats(-2, 2), min_size=3, max_size=3), min_size=2, max_size=6),
    st.integers(0, 2**32 - 1),
    st.booleans(),
)
@example(points=[[0.0, 0.0, 0.0], [0.0, 5e-324, 0.0]], seed=0, bounded=False)  # a subnormal move
@example(
    points=[[0.0, 0.0, 0.0], [0.0, 1.0, 2.939254861902012e-266], [0.0, 0.0, 0.0]], seed=15204, bounded=True
)
@example(points=[[0.0, 3.752276743867771e-233, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]], seed=0, bounded=True)
def test_shortcut_properties(points, seed, bounded):
    """Random paths, random seeds, a feasibility test that rejects ramps entering a slab of joint 2: the
    duration never increases, the ends and C1 joints stay exact, the limits and the bounds hold."""
    P = np.array(points)
    p = DynamicPath.from_milestones(P, VMAX, AMAX)
    before = p.duration
    lo, hi = (P.min(axis=0), P.max(axis=0)) if bounded else (None, None)

    def feasible(r: RampND) -> bool:
        a, b = r.bounds()
        return not (a[2] < 2.5 and b[2] > 2.4)  # a slab no milestone lies in

    p.shortcut(40, np.random.default_rng(seed), feasible, lo, hi)
    assert p.duration <= before * (1 + 1e-12)
    assert_path_ok(p, P[0], P[-1])
    if bounded:
        x = p.evaluate(dense(p.duration, 20001), 0)
        assert np.all(x >= lo) and np.all(x <= hi)


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "call",
    [
        lambda: min_time_1d(0, 0, 1, 0, 0.0, 1),
        lambda: min_time_1d(0, 0, 1, 0, 1, -1),
        lambda: min_time_1d(float("nan"), 0, 1, 0, 1, 1),
        lambda: fixed_time_1d(0, 0, 1, 0, -1.0, 1, 1),
        lambda: min_time_nd([0, 0], [0, 0], [1, 1], [0], [1, 1], [1, 1]),
        lambda: min_time_nd([0, 0], [0, 0], [1, 1], [0, 0], [1, 0], [1, 1]),
        lambda: min_time_nd([0, 0], [0, 0], [1, 1], [0, 0], [1, 1], [1, 1], lower=[0, 0]),
        lambda: straight_nd([0, 0], [1, float("nan")], [1, 1], [1, 1]),
        lambda: straight_nd([0, 0], [1, 1], [1, 1, 1], [1, 1]),
        lambda: DynamicPath.from_milestones(np.zeros((3, 2)), [1, 1], [1, 0]),
        lambda: DynamicPath.from_milestones(np.zeros(3), [1, 1], [1, 1]),
        lambda: DynamicPath.from_milestones(ZIGZAG, VMAX, AMAX).shortcut(-1, np.random.default_rng(), bool),
        lambda: DynamicPath.from_milestones(ZIGZAG, VMAX, AMAX).evaluate([0.0], 3),
    ],
)
def test_bad_input(call):
    with pytest.raises(InputError):
        call()
