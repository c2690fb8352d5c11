"""Tests for robotsp.planning with synthetic joint-space obstacles (no robot model needed)."""

import numpy as np
import pytest

from robotsp.errors import NoPathError, PlanningError
from robotsp.planning import PathKind, densify, interpolation_steps, plan_segment, straight_line_free
from robotsp.timing import time_path

W6 = np.array([0.9, 0.8, 0.4, 0.1, 0.1, 0.1])  # UR5-like reach beyond each joint axis (m)
LO6, HI6 = -np.pi * np.ones(6), np.pi * np.ones(6)
V6 = np.array([3.15, 3.15, 3.15, 3.2, 3.2, 3.2])
A6 = np.full(6, 5.0)


def balls(centres, radii):
    """in_collision_batch for a union of joint-space balls."""
    centres, radii = np.atleast_2d(centres), np.atleast_1d(radii)

    def in_collision(Q):
        Q = np.atleast_2d(Q)
        return np.any(np.linalg.norm(Q[:, None, :] - centres[None], axis=2) < radii[None], axis=1)

    return in_collision


def assert_path_free(P, in_collision, weights, max_displacement=0.01):
    """Every edge of P, densified at the weights-derived step, is collision-free."""
    for p, q in zip(P[:-1], P[1:]):
        Q = densify(p, q, interpolation_steps(p, q, weights, max_displacement))
        assert not np.any(in_collision(Q))


def test_interpolation_steps_bound():
    """interpolation_steps is the least n with sum_k w_k |dq_k| / n <= max_displacement."""
    rng = np.random.default_rng(0)
    for _ in range(50):
        qa, qb = rng.uniform(-3, 3, (2, 6))
        n = interpolation_steps(qa, qb, W6, 0.01)
        bound = np.sum(W6 * np.abs(qb - qa))
        assert bound / n <= 0.01 + 1e-12
        assert n == 1 or bound / (n - 1) > 0.01
    assert interpolation_steps(np.zeros(6), np.zeros(6), W6) == 1


def test_densify_endpoints():
    """densify returns n+1 evenly spaced rows with exact endpoints."""
    qa, qb = np.full(6, 0.1), np.linspace(-1, 1, 6)
    Q = densify(qa, qb, 7)
    assert Q.shape == (8, 6)
    assert np.array_equal(Q[0], qa) and np.array_equal(Q[-1], qb)
    assert np.allclose(np.diff(Q, axis=0), (qb - qa) / 7)


def test_free_straight_line_is_straight_segment():
    """With nothing in the way plan_segment returns the straight line without calling OMPL."""
    coll = balls(np.full(6, 2.5), 0.1)
    qa, qb = np.zeros(6), np.full(6, 0.5)
    seg = plan_segment(qa, qb, in_collision_batch=coll, lower=LO6, upper=HI6, weights=W6)
    assert seg.kind is PathKind.STRAIGHT
    assert np.array_equal(seg.waypoints, np.stack([qa, qb]))


@pytest.mark.parametrize("d", [2, 6])
def test_rrt_connect_around_ball(d):
    """A ball blocking the straight line: plan_segment returns an "rrt_connect" path from qa to qb
    whose every densely checked point is free, and its TOPP-RA timing is free at every 5 ms sample."""
    weights = W6[:d]
    qa, qb = -0.8 * np.ones(d), 0.8 * np.ones(d)
    qa[0], qb[0] = -1.2, 1.2
    coll = balls(np.zeros(d), 0.6)
    assert not straight_line_free(qa, qb, coll, weights)
    seg = plan_segment(qa, qb, in_collision_batch=coll, lower=LO6[:d], upper=HI6[:d], weights=weights, seed=3)
    assert seg.kind is PathKind.RRT_CONNECT
    assert np.array_equal(seg.waypoints[0], qa) and np.array_equal(seg.waypoints[-1], qb)
    assert len(seg.waypoints) >= 3 and seg.planning_time > 0
    assert_path_free(seg.waypoints, coll, weights)
    assert all(straight_line_free(p, q, coll, weights) for p, q in zip(seg.waypoints[:-1], seg.waypoints[1:]))

    traj = time_path(seg.waypoints, V6[:d], A6[:d], is_valid_batch=lambda Q: ~coll(Q), max_step=0.005)
    t, q = traj.sample(0.005)
    assert not np.any(coll(q))
    assert np.array_equal(q[0], qa) and np.array_equal(q[-1], qb)


def test_start_or_goal_in_collision():
    """A start or goal in collision raises PlanningError naming which one."""
    qa, qb = np.zeros(6), np.ones(6)
    kw = dict(lower=LO6, upper=HI6, weights=W6)
    with pytest.raises(PlanningError, match="goal"):
        plan_segment(qa, qb, in_collision_batch=balls(qb, 0.2), **kw)
    with pytest.raises(PlanningError, match="start"):
        plan_segment(qa, qb, in_collision_batch=balls(qa, 0.2), **kw)


def _shell(qb, calls):
    """A closed ring 0.2 <= |q - qb| <= 0.35 around the goal qb; counts the configurations checked."""

    def shell(Q):
        Q = np.atleast_2d(Q)
        calls.append(len(Q))
        r = np.linalg.norm(Q - qb, axis=1)
        return (r >= 0.2) & (r <= 0.35)

    return shell


def test_enclosed_goal_fails_within_its_iteration_budget():
    """A goal enclosed in a closed shell is unreachable: NoPathError naming the iteration budget, after
    the same work on every run (so on every machine), and more work for a larger budget."""
    qb = np.array([0.5, 0.5])
    kw = dict(lower=[-1, -1], upper=[1, 1], weights=[1.0, 0.5], seed=4)
    work = []
    for iterations in (60, 60, 240):
        calls = []
        with pytest.raises(NoPathError, match=f"within {iterations} iterations"):
            plan_segment(
                np.array([-0.8, -0.8]), qb, in_collision_batch=_shell(qb, calls), iterations=iterations, **kw
            )
        work.append(sum(calls))
    assert work[0] == work[1] < work[2]


def test_iterations_are_counted_by_the_termination_condition(monkeypatch):
    """RRT-Connect asks its termination condition once per iteration: a budget of N stops it after N
    asks (plus the one that says stop), and a found path reports at most N iterations used."""
    import robotsp.planning as pl

    seen = []

    class Spy(pl._WorkBudget):
        def __init__(self, iterations, time_limit):
            super().__init__(iterations, time_limit)
            seen.append(self)

    monkeypatch.setattr(pl, "_WorkBudget", Spy)
    qb = np.array([0.5, 0.5])
    with pytest.raises(NoPathError):
        plan_segment(np.array([-0.8, -0.8]), qb, in_collision_batch=_shell(qb, []), lower=[-1, -1],
                     upper=[1, 1], weights=[1.0, 0.5], iterations=37)  # fmt: skip
    assert seen[-1].used == 38
    qa, qb = -0.8 * np.ones(6), 0.8 * np.ones(6)
    seg = plan_segment(qa, qb, in_collision_batch=balls(np.zeros(6), 0.6), lower=LO6, upper=HI6, weights=W6)
    assert seg.kind is PathKind.RRT_CONNECT and 1 <= seg.iterations <= seen[-1].used


def test_same_seed_same_path():
    """The same seed gives identical waypoints, even after planning with other seeds in between."""
    qa, qb = -0.8 * np.ones(6), 0.8 * np.ones(6)
    coll = balls([np.zeros(6), np.full(6, 0.4)], [0.6, 0.3])
    kw = dict(in_collision_batch=coll, lower=LO6, upper=HI6, weights=W6)
    first = plan_segment(qa, qb, seed=7, **kw).waypoints
    other = plan_segment(qa, qb, seed=8, **kw).waypoints
    again = plan_segment(qa, qb, seed=7, **kw).waypoints
    assert np.array_equal(first, again)
    assert not np.array_equal(first, other)
    raw = plan_segment(qa, qb, seed=7, simplify=False, **kw).waypoints
    assert np.array_equal(raw, plan_segment(qa, qb, seed=7, simplify=False, **kw).waypoints)

    def length(P):
        return np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1))

    assert length(first) <= length(raw) + 1e-9  # shortcutting never lengthens the path


def test_polyline_samples_end_every_segment_and_start_none():
    """Segments cut into 2, 1 and 3 parts (hand-computed): the samples' segments and fractions in order."""
    from robotsp.planning import polyline_samples

    segment, fraction = polyline_samples([2, 1, 3])
    assert segment.tolist() == [0, 0, 1, 2, 2, 2]
    np.testing.assert_allclose(fraction, [0.5, 1.0, 1.0, 1 / 3, 2 / 3, 1.0])
