"""Tests for robotsp.refine (free-DoF refinement) and Layers.including: brute force over the same
candidates, the tool frames the refined angles promise, and RoboTSP+ with Step 3 keeping them."""

from dataclasses import replace
from itertools import pairwise, product

import numpy as np
import pytest

from robotsp import make_problem, solve
from robotsp.layers import candidates, sweep_frames
from robotsp.refine import level_offsets, refine
from robotsp.step3 import plan_motion
from robotsp.tasks import Tasks


@pytest.fixture(scope="module")
def problem15(panel, ur5):
    return make_problem(panel.sample(15, seed=0), ur5)


def test_including_adds_what_a_layer_lacks_and_finds_what_it_holds(layers):
    """Each configuration lands at the end of its row's layer unless the layer holds it (to 1e-9 rad); every
    other layer, and the order of the rows given, is untouched."""
    rows = np.array([5, 2, 9])
    given = np.array([layers.layer(5)[1] + 1e-12, layers.layer(2)[0] + 0.01, layers.layer(9)[-1] - 0.02])
    new, index = layers.including(rows, given, angles=[0.1, 0.2, 0.3])
    assert index.tolist() == [1, len(layers.layer(2)), len(layers.layer(9))]
    for r in range(len(layers)):
        expect = layers.layer(r)
        if r in (2, 9):
            expect = np.vstack([expect, given[list(rows).index(r)]])
        assert np.array_equal(new.layer(r), expect)
    lo = new.offsets[2]
    assert new.angle[lo + index[1]] == 0.2 and new.branch[lo + index[1]] == -1
    assert new.total == layers.total + 2
    same, again = layers.including(rows[:1], given[:1])
    assert same is layers and again.tolist() == [1]


def _brute_force(problem, rows, choice, worker):
    """Every combination of each target's current configuration and, at each of level 0's angles, the IK
    solution within the limits nearest it (those the worker calls colliding left out): the cheapest."""
    L = problem.layers
    robot = problem.robot
    options = []
    for r, c in zip(rows, choice):
        q0, a0 = L.layer(r)[c], L.angle[L.offsets[r] + c]
        mine = [q0]
        for a in a0 + level_offsets(L.step, 0):
            C = candidates(problem.tasks.subset([L.rows[r]]), robot, L.step, np.array([[a]]))[0, 0]
            C = [q for q in C if np.isfinite(q).all() and robot.within_limits(q[None])[0]]
            if C:
                q = min(C, key=lambda q: np.abs(q - q0).max())
                if not worker.in_collision_once_per_pose(q[None])[0]:
                    mine.append(q)
        options.append(mine)

    def total(Q):
        stops = [problem.home, *Q, problem.home]
        return sum(problem.cost(a[None], b[None])[0, 0] for a, b in pairwise(stops))

    return min(total(Q) for Q in product(*options))


class _Striped:
    """A worker that calls half the configurations colliding (by a stripe pattern of the first joint), to
    make Step 2 pick some and drop them."""

    def in_collision_once_per_pose(self, Q):
        return np.sin(40 * np.asarray(Q)[:, 0]) > 0


@pytest.mark.parametrize("stub", [False, True], ids=["scene", "striped"])
def test_one_level_equals_brute_force_over_its_candidates(problem15, stub):
    """One level's choice costs what the cheapest combination of the same candidates costs, with the real
    scene's collisions and with half the candidates called colliding (each picked one checked, then
    avoided)."""
    rows, choice = np.arange(4), np.zeros(4, dtype=int)
    worker = _Striped() if stub else problem15.robot.worker()
    r = refine(problem15, rows, choice, levels=1, worker=worker)
    assert r.cost == pytest.approx(_brute_force(problem15, rows, choice, worker), abs=1e-12)
    assert r.cost < r.start_cost and r.collision_checks > 0


def test_refined_angles_reach_their_targets_and_never_cost_more(problem15):
    """From RoboTSP's choice, three levels lower the cost, recompute it along the refined configurations, and
    each refined configuration is within the limits, free of collision and puts the tool on its target's
    frame turned by its recorded angle."""
    sol = solve(None, problem=problem15)
    L = problem15.layers
    index = {int(t): i for i, t in enumerate(L.targets)}
    rows = np.array([index[int(t)] for t in sol.order])
    _, choice = L.including(rows, sol.configurations)
    r = refine(problem15, rows, choice, levels=3)
    assert r.start_cost == pytest.approx(sol.cspace_cost) and r.cost < r.start_cost
    N = r.problem.layers
    at = N.offsets[rows] + r.choice
    Q, angle = N.configs[at], N.angle[at]
    home = problem15.home
    assert r.cost == pytest.approx(float(problem15.path_legs(np.vstack([home, Q, home])).sum()))
    assert (N.branch[at] == -1).sum() > len(rows) // 2  # most targets moved off the step's angles
    robot = problem15.robot
    assert robot.within_limits(Q).all() and not robot.worker().in_collision(Q).any()
    tasks = problem15.tasks.subset(L.rows[rows])
    want = sweep_frames(robot, tasks.tool_positions, tasks.directions, angle[:, None])[:, 0]
    got = np.array([robot.tool_pose(q) for q in Q])
    assert np.abs(got - want).max() < 1e-6


def test_robotsp_plus_refines_and_step3_plans_the_refined_configurations(problem15):
    """robotsp_plus with refine: a shorter straight-line tour than without; Step 3 plans its refined
    configurations (not the step's nearest) and its execution time is below the unrefined one's."""
    kw = dict(method="robotsp_plus", rounds=10, objective="time")
    lin = replace(problem15, metric="linear")
    plain, fine = (solve(None, problem=problem15, refine=k, **kw) for k in (0, 2))
    assert fine.info["refine"]["levels"] == 2 and fine.info["refine"]["after"] < fine.info["refine"]["before"]
    assert lin.path_legs(fine.path).sum() < lin.path_legs(plain.path).sum()
    a, b = (plan_motion(s, problem15, seed=0) for s in (plain, fine))
    assert a.complete and b.complete
    L = problem15.layers
    off_grid = [np.abs(L.layer(L.targets.tolist().index(t)) - q).max(axis=1).min() > 1e-9
                for t, q in zip(b.order, b.configurations)]  # fmt: skip
    assert sum(off_grid) > len(off_grid) // 2
    assert b.execution_time < a.execution_time


def test_fixed_orientations_have_no_free_dof_to_refine(problem15):
    """Targets with fixed orientations keep their configurations: no level runs, nothing is checked."""
    sol = solve(None, problem=problem15)
    robot = problem15.robot
    frames = np.array([robot.tool_pose(q)[:3, :3] for q in sol.configurations])
    tasks = problem15.tasks.subset([int(np.flatnonzero(problem15.tasks.indices == t)[0]) for t in sol.order])
    posed = make_problem(Tasks.from_poses(tasks.positions, frames), robot)
    rows, choice = np.arange(len(posed.layers)), np.zeros(len(posed.layers), dtype=int)
    r = refine(posed, rows, choice, levels=3)
    assert r.levels == 0 and r.collision_checks == 0 and r.problem.layers is posed.layers
    assert np.array_equal(r.choice, choice) and r.cost == r.start_cost


def test_batches_of_targets_give_the_same_refinement(problem15, monkeypatch):
    """Candidates computed for a few targets at a time (as for many targets, to bound the memory): at every
    angle, the IK solution within the limits nearest that target's configuration (brute force, from a random
    branch at each target), and the same refinement as all at once."""
    import robotsp.refine as refine_module

    L, robot = problem15.layers, problem15.robot
    rows, choice = np.arange(len(L)), np.zeros(len(L), dtype=int)
    whole = refine(problem15, rows, choice, levels=2)
    per_batch = 2 * 8 * robot.ik(L.step).max_solutions  # 2 targets at a time at level 0
    monkeypatch.setattr(refine_module, "BATCH_CANDIDATES", per_batch)
    at = L.offsets[:-1] + np.random.default_rng(0).integers(L.counts)  # a random branch at each target
    Q, angle = L.configs[at], L.angle[at]
    A = angle[:, None] + level_offsets(L.step, 0)[None]
    tasks = problem15.tasks.subset(L.rows)
    C, ok = refine_module._nearest_sweep(robot, tasks, L.step, Q, A)
    for i in range(len(L)):
        for j in range(A.shape[1]):
            every = candidates(tasks.subset([i]), robot, L.step, A[i : i + 1, j : j + 1])[0, 0]
            valid = [q for q in every if np.isfinite(q).all() and robot.within_limits(q[None])[0]]
            assert ok[i, j] == bool(valid)
            if valid:
                assert np.array_equal(C[i, j], min(valid, key=lambda q: np.abs(q - Q[i]).max()))
    batched = refine(problem15, rows, choice, levels=2)
    assert batched.cost == whole.cost
    assert np.array_equal(batched.problem.layers.configs, whole.problem.layers.configs)
