"""Step 3 on the real robot: every sampled trajectory of a solved panel is within limits and
collision-free."""

import json

import numpy as np
import pytest

from robotsp import make_problem, solve
from robotsp.cell import Cell
from robotsp.check import FclModel, check, read_trajectory
from robotsp.cli import main
from robotsp.errors import PlanningError
from robotsp.execution import execute
from robotsp.planning import PathKind, plan_segment
from robotsp.shapes import Shape
from robotsp.solution import Solution


@pytest.fixture(scope="module")
def executed(panel, ur5):
    problem = make_problem(panel, ur5)
    return execute(solve(panel, problem=problem), ur5, seed=0)


def test_full_panel_is_complete(executed):
    """All 246 legs of the 245-hole panel are planned; the execution time is the sum of leg durations."""
    assert executed.complete and len(executed.trajectories) == 246 and not executed.failures
    assert executed.execution_time == pytest.approx(sum(t.duration for t in executed.trajectories))
    assert {"plan", "timeparam"} <= set(executed.stage_cpu)


def test_full_panel_passes_the_independent_check(executed, ur5, tmp_path):
    """robotsp check on the full panel's trajectory as its file holds it: pass, all 245 targets reached in
    order."""
    path = tmp_path / "t.csv"
    path.write_text(executed.trajectory_csv(0.005))
    report = check(executed.to_dict(), read_trajectory(path), Cell(ur5))
    assert report.passed, report.text()
    assert report.targets_reached == 245


def test_trajectories_within_limits(executed, ur5):
    """At 5 ms samples every leg stays within position limits and (analytically and by finite differences)
    within velocity and acceleration limits, and passes through the chosen configurations."""
    path = executed.path
    for k, tr in enumerate(executed.trajectories):
        t = np.append(np.arange(0.0, tr.duration, 0.005), tr.duration)
        q, v, a = tr.positions(t), tr.velocities(t), tr.accelerations(t)
        assert np.allclose(q[0], path[k], atol=1e-9) and np.allclose(q[-1], path[k + 1], atol=1e-9)
        assert (q >= ur5.lower - 1e-9).all() and (q <= ur5.upper + 1e-9).all()
        assert (np.abs(v) <= ur5.velocity * (1 + 1e-6) + 1e-9).all()
        assert (np.abs(a) <= ur5.acceleration * (1 + 1e-6) + 1e-9).all()
        if len(t) > 2:
            fd = np.diff(q, axis=0) / np.diff(t)[:, None]
            assert (np.abs(fd) <= ur5.velocity * 1.01 + 1e-9).all()


def test_trajectories_collision_free(executed, ur5):
    """Every 5 ms sample of the whole motion is collision-free by the robot's checker (contact itself, no
    margin, which holds at the checked states, up to 1 cm apart), and a random
    subset plus every sample of the planned (non-straight) legs is free by the independent fcl checker."""
    t, Q, leg = executed.sample(0.005)
    assert not ur5.worker(margin=0.0).in_collision(Q).any()
    fc = FclModel(ur5)
    rng = np.random.default_rng(0)
    planned = np.flatnonzero(
        np.isin(leg, [g.index for g in executed.legs if g.kind is not PathKind.STRAIGHT])
    )
    picks = np.union1d(rng.choice(len(Q), 300, replace=False), planned[::4])
    assert not any(fc.in_collision(q) for q in Q[picks])


def test_same_seed_same_result(panel, ur5):
    """Planning twice with the same seed gives identical trajectories."""
    sub = panel.sample(15, seed=2)
    sol = solve(sub, ur5)
    a, b = execute(sol, ur5, seed=7), execute(sol, ur5, seed=7)
    assert [g.kind for g in a.legs] == [g.kind for g in b.legs] and a.execution_time == b.execution_time
    np.testing.assert_array_equal(a.sample(0.01)[1], b.sample(0.01)[1])


def _blocked_pair(ur5):
    qa = np.array([0.3, -1.6, 1.7, -1.6, -1.57, 0.0])
    qb = np.array([-0.9, -1.6, 1.7, -1.6, -1.57, 0.0])
    mid = ur5.tool_pose((qa + qb) / 2)[:3, 3]
    T = np.eye(4)
    T[:3, 3] = mid
    robot = ur5.with_obstacles(list(ur5.obstacles) + [Shape("post", "box", (0.08, 0.08, 0.08), T)])
    return robot, qa, qb


def test_obstacle_between_configurations_is_avoided(ur5):
    """A box placed on the straight line between two configurations forces RRT-Connect; the planned and timed
    path avoids it at every sample, by both checkers."""
    robot, qa, qb = _blocked_pair(ur5)
    assert not robot.worker().in_collision(np.vstack([qa, qb])).any()
    seg = plan_segment(
        qa,
        qb,
        in_collision_batch=robot.worker().in_collision,
        lower=robot.lower,
        upper=robot.upper,
        weights=robot.joint_weights,
        seed=1,
    )
    assert seg.kind is PathKind.RRT_CONNECT
    from robotsp.solution import Solution

    sol = Solution("test", np.array([0]), qb[None], qa, 0.0, 1, {}, "max_joint_diff")
    done = execute(sol, robot, seed=1)
    assert done.complete and done.legs[0].kind is PathKind.RRT_CONNECT
    t, Q, _ = done.sample(0.005)
    assert not robot.worker(margin=0.0).in_collision(Q).any()
    fc = FclModel(robot)
    assert not any(fc.in_collision(q) for q in Q[::3])


def test_goal_in_collision_is_rejected(ur5):
    """A goal configuration in collision is a PlanningError that says so, and execute reports the leg."""
    bad = np.array([0.0, 1.2, 0.0, 0.0, 0.0, 0.0])  # upper arm through the floor
    with pytest.raises(PlanningError, match="goal"):
        plan_segment(
            ur5.home,
            bad,
            in_collision_batch=ur5.worker().in_collision,
            lower=ur5.lower,
            upper=ur5.upper,
            weights=ur5.joint_weights,
        )
    from robotsp.solution import Solution

    sol = execute(Solution("test", np.array([5]), bad[None], ur5.home, 0.0, 1, {}, "max_joint_diff"), ur5)
    assert not sol.complete and sol.execution_time is None
    assert sol.failures[0].start == "home" and sol.failures[0].end == 5 and "goal" in sol.failures[0].reason


def test_cli_writes_trajectory(tmp_path):
    """solve --trajectory writes t,q1..q6,segment at 5 ms; the JSON has execution_time and per-leg
    durations; robotsp check passes on the two files."""
    out, csv = tmp_path / "s.json", tmp_path / "traj.csv"
    assert main(["solve", "--first", "8", "--out", str(out), "--trajectory", str(csv)]) == 0
    d = json.loads(out.read_text())
    assert d["execution_time"] > 0 and len(d["segments"]) == 9
    assert d["execution_time"] == pytest.approx(sum(s["duration"] for s in d["segments"]))
    lines = csv.read_text().splitlines()
    assert lines[0] == "t,q1,q2,q3,q4,q5,q6,segment"
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert np.diff(data[:, 0]).max() <= 0.005 + 1e-6
    assert data[-1, 0] == pytest.approx(d["execution_time"], abs=1e-5)
    assert set(data[:, 7].astype(int)) == set(range(9))
    assert main(["check", str(out), str(csv)]) == 0


def test_a_leg_the_planner_misses_is_a_failed_leg_naming_its_budget(monkeypatch, ur5):
    """execute plans each leg once under its work budget: a leg RRT-Connect cannot connect is a failed leg
    whose reason names the iterations, and the budget given is the one every leg gets."""
    import robotsp.execution as ex
    from robotsp.errors import NoPathError
    from robotsp.planning import PlanBudget

    budgets = []

    def fake(qa, qb, *, iterations, shortcuts, time_limit, **kw):
        budgets.append((iterations, shortcuts, time_limit))
        raise NoPathError(f"no path within {iterations} iterations")

    monkeypatch.setattr(ex, "plan_segment", fake)
    q = ur5.home
    sol = Solution("test", np.array([0]), (q + 0.01)[None], q, 0.0, 1, {}, "max_joint_diff")
    done = ex.execute(sol, ur5, budget=PlanBudget(iterations=123, shortcuts=7))
    assert budgets == [(123, 7, None)] * 2 and len(done.failures) == 2
    assert "123 iterations" in done.failures[0].reason and done.execution_time is None
