"""Step 3 that does not give up: Step 2 with edge overrides against brute force, repair around pairs the
planner cannot connect (another configuration, another place in the order, a dropped target), planner-aware
sequencing against brute force over every configuration choice, and work-counted planner budgets."""

import itertools
import json

import numpy as np
import pytest

import robotsp.step3 as step3
from robotsp import make_problem, solve
from robotsp.execution import PlannedLeg
from robotsp.planning import PathKind, PlanBudget
from robotsp.sequence import BlockedError, shortest_layered_path
from robotsp.timing import time_straight

SLOW = 5.0  # a fake RRT-Connect leg takes this many times its straight-line duration


def brute_force(layers, start, end, cost, overrides):
    """Min over every choice of one row per layer of the summed costs, overrides applied."""
    stops = [start[None], *layers, end[None]]
    blocks = []
    for i, (A, B) in enumerate(zip(stops[:-1], stops[1:])):
        C = cost(A, B).copy()
        if i in overrides:
            r, c, v = overrides[i]
            C[r, c] = v
        blocks.append(C)
    best, arg = np.inf, None
    for choice in itertools.product(*(range(len(L)) for L in layers)):
        idx = (0, *choice, 0)
        total = sum(blocks[i][idx[i], idx[i + 1]] for i in range(len(blocks)))
        if total < best:
            best, arg = total, choice
    return best, arg


def test_step2_overrides_match_brute_force():
    """Step 2 with replaced and forbidden (+inf) edges finds the brute-force optimum; a layer every edge
    into which is forbidden is a BlockedError naming it."""
    rng = np.random.default_rng(4)
    layers = [rng.normal(size=(m, 3)) for m in (3, 4, 2, 3)]
    start, end = np.zeros(3), np.ones(3)

    def cost(A, B):
        return np.linalg.norm(A[:, None] - B[None], axis=2)

    for _ in range(20):
        overrides = {}
        for i, (a, b) in enumerate(zip([1, 3, 4, 2, 3], [3, 4, 2, 3, 1])):
            k = rng.integers(0, a * b + 1)
            cells = rng.choice(a * b, k, replace=False)
            vals = np.where(rng.random(k) < 0.5, np.inf, rng.uniform(0, 3, k))
            overrides[i] = (cells // b, cells % b, vals)
        want, arg = brute_force(layers, start, end, cost, overrides)
        if not np.isfinite(want):
            with pytest.raises(BlockedError):
                shortest_layered_path(layers, start, end, cost, overrides=overrides)
            continue
        got = shortest_layered_path(layers, start, end, cost, overrides=overrides)
        assert got.cost == pytest.approx(want) and np.isfinite(got.leg_costs).all()
    full = {2: (np.repeat(np.arange(4), 2), np.tile(np.arange(2), 4), np.full(8, np.inf))}
    with pytest.raises(BlockedError) as e:
        shortest_layered_path(layers, start, end, cost, overrides=full)
    assert e.value.layer == 2


class FakePlanner:
    """Stands in for LegPlanner: a pair in ``blocked`` cannot be connected; a pair ``slow`` says is slow has
    its straight line blocked and takes SLOW times the straight duration; every other pair is straight."""

    blocked: set = set()
    slow = staticmethod(lambda qa, qb: False)
    calls: list = []

    def __init__(self, robot, budget, worker=None):
        self.robot, self.budget = robot, budget
        self.cpu = {"plan": 0.0, "timeparam": 0.0}

    def straight_free(self, qa, qb):
        return not self.slow(qa, qb) and _pair(qa, qb) not in self.blocked

    def plan(self, qa, qb, seed, budget=None):
        FakePlanner.calls.append(_pair(qa, qb))
        r = self.robot
        if _pair(qa, qb) in self.blocked:
            return PlannedLeg(None, None, "RRT-Connect found no collision-free path (fake)", True)
        straight = time_straight(qa, qb, r.velocity, r.acceleration)
        if not self.slow(qa, qb):
            return PlannedLeg(PathKind.STRAIGHT, straight)
        # the straight move at 1/SLOW of the speed and 1/SLOW^2 of the acceleration: SLOW times as long
        return PlannedLeg(
            PathKind.RRT_CONNECT, time_straight(qa, qb, r.velocity / SLOW, r.acceleration / SLOW**2)
        )


def _pair(qa, qb):
    return (tuple(np.round(qa, 9)), tuple(np.round(qb, 9)))


@pytest.fixture
def fake(monkeypatch):
    monkeypatch.setattr(step3, "LegPlanner", FakePlanner)
    FakePlanner.blocked, FakePlanner.calls = set(), []
    FakePlanner.slow = staticmethod(lambda qa, qb: False)
    return FakePlanner


@pytest.fixture(scope="module")
def small(panel, ur5):
    """Three holes, linear metric (Step 2's cost is the straight-line duration), π/2 free-DoF step."""
    problem = make_problem(panel.sample(3, seed=5), ur5, step_size=np.pi / 2, metric="linear")
    return problem, solve(None, problem=problem)


def test_a_pair_that_cannot_be_connected_is_forbidden_and_step2_rerun(fake, small):
    """The first leg of RoboTSP's answer cannot be planned: Step 3 forbids that pair, Step 2 re-chooses,
    and the answer is complete, avoids the pair, and is the brute-force optimum without it."""
    problem, sol = small
    path = sol.path
    fake.blocked = {_pair(path[0], path[1])}
    done = step3.plan_motion(sol, problem, options=step3.Step3Options(rounds=0))
    assert done.complete and done.step3["legs_repaired"] == 1
    assert not np.allclose(done.path[1], path[1]) and done.legs[0].kind is PathKind.STRAIGHT
    L = [problem.layers.layer(int(np.flatnonzero(problem.layers.targets == t)[0])) for t in done.order]
    b = [j for j, q in enumerate(L[0]) if np.allclose(q, path[1])]
    want, _ = brute_force(
        L, problem.home, problem.home, problem.cost, {0: ([0] * len(b), b, [np.inf] * len(b))}
    )
    assert done.cspace_cost == pytest.approx(want)
    assert done.execution_time == pytest.approx(want)  # linear metric: the cost is the straight duration


def _layer_of(problem, target):
    return problem.layers.layer(int(np.flatnonzero(problem.layers.targets == target)[0]))


def test_a_target_that_cannot_be_reached_from_its_neighbour_is_moved(fake, small):
    """No configuration of the first target connects to any of the second's (either way): Step 3 moves a
    target elsewhere in the order, so the two are no longer neighbours, and every leg is planned."""
    problem, sol = small
    a, b = (_layer_of(problem, t) for t in sol.order[:2])
    fake.blocked = {_pair(p, q) for p in a for q in b} | {_pair(q, p) for p in a for q in b}
    done = step3.plan_motion(sol, problem, options=step3.Step3Options(rounds=0))
    assert done.complete and done.step3["targets_moved"] and not done.step3["targets_dropped"]
    pos = {int(t): k for k, t in enumerate(done.order)}
    assert abs(pos[int(sol.order[0])] - pos[int(sol.order[1])]) != 1
    assert sorted(done.order) == sorted(sol.order)


def test_an_unconnectable_target_is_dropped_only_when_asked(fake, small):
    """A target no leg reaches: without skip_unreachable the answer is incomplete and names the missing
    legs; with it the target is dropped, named, and the rest is complete."""
    problem, sol = small
    lost = int(sol.order[1])
    others = np.vstack([problem.home[None], *(_layer_of(problem, t) for t in sol.order if t != lost)])
    fake.blocked = {x for p in _layer_of(problem, lost) for q in others for x in (_pair(p, q), _pair(q, p))}
    kept = step3.plan_motion(sol, problem, options=step3.Step3Options(rounds=0))
    assert not kept.complete and kept.failures and kept.execution_time is None
    assert lost in kept.order and all(lost in (g.start, g.end) for g in kept.failures)
    t, _, seg = kept.sample(0.05, partial=True)  # the planned legs still have a trajectory
    assert set(seg) == {g.index for g in kept.legs if not g.failed} and len(set(seg)) >= 1
    dropped = step3.plan_motion(sol, problem, options=step3.Step3Options(rounds=0, skip_unreachable=True))
    assert dropped.complete and dropped.step3["targets_dropped"] == [lost]
    assert lost not in dropped.order and lost in dropped.skipped and len(dropped.order) == len(sol.order) - 1


def test_planner_aware_sequencing_reaches_the_brute_force_optimum(fake, small):
    """Half the pairs are slow (straight line blocked, SLOW times the straight duration): planner-aware
    sequencing converges on the configuration choice of least execution time over every choice (brute
    force with the true durations), planning far fewer legs than there are pairs."""
    problem, sol = small

    def slow(qa, qb):
        return int(np.floor(1e3 * abs(qa - qb).sum())) % 2 == 0

    fake.slow = staticmethod(slow)
    path = sol.path
    assert any(slow(p, q) for p, q in zip(path[:-1], path[1:])), "the instance must have a slow leg"
    done = step3.plan_motion(sol, problem, options=step3.Step3Options(rounds=200))
    L = [_layer_of(problem, t) for t in sol.order]
    stops = [problem.home[None], *L, problem.home[None]]
    over = {}
    for i, (A, B) in enumerate(zip(stops[:-1], stops[1:])):
        s = np.array([[slow(p, q) for q in B] for p in A])
        r, c = np.nonzero(s)
        over[i] = (r, c, SLOW * problem.cost(A, B)[r, c])
    want, _ = brute_force(L, problem.home, problem.home, problem.cost, over)
    assert done.complete and done.step3["converged"]
    assert done.execution_time == pytest.approx(want, rel=1e-6)
    assert done.step3["execution_time_before"] >= done.execution_time - 1e-9
    assert done.step3["execution_time_after"] == done.execution_time
    pairs = sum(len(A) * len(B) for A, B in zip(stops[:-1], stops[1:]))
    assert len(set(fake.calls)) < pairs / 2


def test_plan_budget_is_checked():
    """A budget of no iterations, or a negative time cap, is an InputError naming it."""
    from robotsp.errors import InputError

    with pytest.raises(InputError, match="iterations"):
        PlanBudget(iterations=0)
    with pytest.raises(InputError, match="time limit"):
        PlanBudget(time_limit=-1.0)
    with pytest.raises(InputError, match="rounds"):
        step3.Step3Options(rounds=-1)


def test_json_records_step3(fake, small):
    """The solution's JSON has the Step 3 record: legs repaired, rounds, times before and after."""
    problem, sol = small
    d = json.loads(step3.plan_motion(sol, problem).to_json())
    assert {"legs_repaired", "rounds", "execution_time_before", "execution_time_after"} <= set(d["step3"])
    assert d["step3"]["execution_time_after"] == pytest.approx(d["execution_time"])


def test_allow_incomplete_writes_every_planned_leg_and_names_the_missing(fake, tmp_path, capsys, monkeypatch):
    """No leg into or out of hole 1 can be planned: solve exits 1 and writes no trajectory; with
    --allow-incomplete it exits 0, the trajectory file holds exactly the planned legs, and the JSON and
    stderr list the missing ones."""
    from robotsp.cell import default_cell
    from robotsp.cli import main
    from robotsp.tasks import airbus_panel

    cell = default_cell()
    tasks = cell.targets(airbus_panel().first(3))
    robot = cell.robot

    def near_hole_1(q):
        d = np.linalg.norm(tasks.tool_positions - robot.tool_pose(q)[:3, 3], axis=1)
        return d.min() < 1e-6 and int(np.argmin(d)) == 1

    def blocked_pair(qa, qb):
        return near_hole_1(qa) or near_hole_1(qb)

    class Blocking(FakePlanner):
        def straight_free(self, qa, qb):
            return not blocked_pair(qa, qb)

        def plan(self, qa, qb, seed, budget=None):
            if blocked_pair(qa, qb):
                return PlannedLeg(None, None, "RRT-Connect found no collision-free path (test)", True)
            return super().plan(qa, qb, seed, budget)

    monkeypatch.setattr(step3, "LegPlanner", Blocking)
    out, traj = tmp_path / "s.json", tmp_path / "t.csv"
    args = ["solve", "--first", "3", "--out", str(out), "--trajectory", str(traj)]
    assert main(args) == 1 and not traj.exists()
    assert "no trajectory written" in capsys.readouterr().err
    assert main([*args, "--allow-incomplete"]) == 0
    err = capsys.readouterr().err
    d = json.loads(out.read_text())
    missing = [(f["from"], f["to"]) for f in d["failures"]]
    assert d["status"] == "incomplete" and missing and all(1 in m for m in missing)
    assert all(f"{a} -> {b}" in err for a, b in missing) and "the planned legs only" in err
    data = np.loadtxt(traj, delimiter=",", skiprows=1)
    planned = {s["leg"] for s in d["segments"] if s["kind"] != "failed"}
    assert set(data[:, -1].astype(int)) == planned and len(planned) == len(d["segments"]) - len(missing)
    assert data[-1, 0] == pytest.approx(sum(s["duration"] for s in d["segments"] if s["duration"]), abs=1e-5)


@pytest.mark.parametrize("value", ["0", "-3", "100000000"])
def test_plan_iterations_out_of_range_is_one_line(value, capsys):
    """--plan-iterations must be a whole number in range: one line naming it, exit 2."""
    from robotsp.cli import EXIT_BAD_INPUT, main

    assert main(["solve", "--first", "2", "--plan-iterations", value]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--plan-iterations" in err[0]


def test_robotsp_plus_rounds_alone_are_a_work_budget(monkeypatch, small):
    """RoboTSP+ with ``rounds`` and no time limit runs its search with no clock at all; with neither it
    falls back to its default CPU budget."""
    import robotsp.gtsp.search as search
    import robotsp.methods.robotsp_plus as plus

    seen = []
    real = search.improve

    def spy(*a, **kw):
        seen.append((kw["time_limit"], kw["rounds"]))
        return real(*a, **kw)

    monkeypatch.setattr(search, "improve", spy)
    problem, _ = small
    a = solve(None, problem=problem, method="robotsp_plus", rounds=3)
    b = solve(None, problem=problem, method="robotsp_plus", rounds=3)
    assert seen[0] == (None, 3) and np.array_equal(a.order, b.order) and a.cspace_cost == b.cspace_cost
    solve(None, problem=problem, method="robotsp_plus")
    assert seen[-1][1] is None and 0 < seen[-1][0] < plus.DEFAULT_TIME_LIMIT


def test_a_sweep_row_counts_and_times_the_legs_around_an_obstacle(fake, small):
    """With every leg into the first target slow (straight line blocked), a sweep's row has one leg around an
    obstacle and its time is SLOW times that leg's straight duration (time_straight, independently); the
    straight legs make up the rest of the execution time."""
    from robotsp.experiments import _row

    problem, sol = small
    first = _layer_of(problem, sol.order[0])
    fake.slow = staticmethod(lambda qa, qb: any(np.allclose(qb, q) for q in first))
    done = step3.plan_motion(sol, problem, options=step3.Step3Options(rounds=0))
    row = _row(done)
    r, (home, q1) = problem.robot, done.path[:2]
    want = time_straight(home, q1, r.velocity, r.acceleration).duration * SLOW
    assert row["rrt_legs"] == 1 and [leg.index for leg in done.rrt_legs] == [0]
    assert row["rrt_time"] == pytest.approx(want, rel=1e-9)
    rest = sum(
        time_straight(p, q, r.velocity, r.acceleration).duration
        for p, q in zip(done.path[1:-1], done.path[2:])
    )
    assert row["execution_time"] - row["rrt_time"] == pytest.approx(rest, rel=1e-9)
