"""The paper's Step 3 as re-implemented for the reproduction: a leg whose straight line is free takes the
closed-form rest-to-rest time (``time_straight``, independently) and the same for every seed; a leg around an
obstacle is free by the independent python-fcl model, within the joint limits, joins its ends and is slower
than the line; the path's corners are read as OpenRAVE's smoother reads them."""

import numpy as np
import pytest

from robotsp import experiments
from robotsp.errors import InputError
from robotsp.methods import solve
from robotsp.paper_step3 import PaperPlanner, milestones, paper_step3
from robotsp.robot_registry import DEFAULT_ROBOT
from robotsp.timing import time_straight


@pytest.fixture(scope="module")
def run():
    """RoboTSP's Steps 1–2 on the paper's 25-hole subset in the paper's cell, the first leg whose straight
    joint line is blocked, and the planner."""
    problem, arm = experiments._setup(25, 0, np.pi / 4, DEFAULT_ROBOT)
    sol = solve(problem.tasks, problem=problem, tsp="paper_two_opt")
    planner = PaperPlanner(arm)
    path = sol.path
    blocked = next(k for k in range(len(path) - 1) if not planner.segment_free(path[k], path[k + 1]))
    return sol, arm, planner, blocked


def test_a_free_straight_leg_takes_the_closed_form_time_for_every_seed(run):
    sol, arm, planner, blocked = run
    qa, qb = sol.path[blocked + 1], sol.path[blocked + 2]
    assert planner.segment_free(qa, qb)
    legs = [planner.leg(qa, qb, seed) for seed in (0, 1)]
    want = time_straight(qa, qb, arm.velocity, arm.acceleration).duration
    assert all(not leg.around and not leg.random for leg in legs)
    assert [leg.duration for leg in legs] == pytest.approx([want, want], rel=1e-9)


def test_a_leg_around_an_obstacle_is_free_by_fcl_within_limits_and_slower_than_the_line(run):
    from robotsp.check import FclModel

    sol, arm, planner, blocked = run
    qa, qb = sol.path[blocked], sol.path[blocked + 1]
    way = planner.one_way(qa, qb, 0, 100, 30)
    assert way is not None and way[1] > 2  # corners: not the straight line
    timed = way[0]
    t = np.linspace(0.0, timed.duration, 400)
    Q, V = timed.evaluate(t, 0), timed.evaluate(t, 1)
    np.testing.assert_allclose(Q[0], qa, atol=1e-12)
    np.testing.assert_allclose(Q[-1], qb, atol=1e-9)
    assert np.all(Q >= arm.lower - 1e-9) and np.all(Q <= arm.upper + 1e-9)
    assert np.all(np.abs(V) <= arm.velocity * (1 + 1e-6))
    model = FclModel(arm)
    assert not any(model.in_collision(q) for q in Q)
    assert timed.duration > time_straight(qa, qb, arm.velocity, arm.acceleration).duration
    leg = planner.leg(qa, qb, 0)
    assert leg.around and leg.random and np.isfinite(leg.duration)
    assert leg.duration <= timed.duration + 1e-9  # the faster of both ways (this one is the first)


def test_runs_share_the_legs_no_seed_changes_and_refuse_no_seeds(run):
    sol, arm, planner, blocked = run
    a, b = paper_step3(sol, arm, seeds=(0, 1), worker=planner.worker)
    assert a.legs[blocked + 1] is b.legs[blocked + 1]  # free straight line: planned once
    assert a.around == b.around >= 1
    assert a.execution_time == pytest.approx(sum(leg.duration for leg in a.legs))
    with pytest.raises(InputError, match="seeds"):
        paper_step3(sol, arm, seeds=())


def test_every_leg_and_both_its_ways_start_from_the_planner_seeds_draws(run):
    """As OpenRAVE restarts its generators at every planning call: a leg's time depends on its ends and the
    planner seed, not on where it lies in the tour, and each way is planned as if it were the only one."""
    sol, arm, planner, blocked = run
    qa, qb = sol.path[blocked], sol.path[blocked + 1]
    ways = [planner.one_way(a, b, 2, 100, 30) for a, b in ((qa, qb), (qb, qa))]
    alone = planner.leg(qa, qb, 2)
    assert alone.duration == min(way[0].duration for way in ways if way is not None)
    (run2,) = paper_step3(sol, arm, seeds=(2,), worker=planner.worker)
    assert run2.legs[blocked].duration == alone.duration


def test_corners_are_read_as_the_smoother_reads_them():
    """Points on the line of the previous two extend it, repeated points are dropped, a turn stays."""
    path = np.array([[0, 0], [1, 0], [2, 0], [2, 0], [2, 1], [2, 3], [3, 3.0]])
    np.testing.assert_array_equal(milestones(path), [[0, 0], [2, 0], [2, 3], [3, 3]])
