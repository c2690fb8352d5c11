"""The paper's baselines as methods on the real robot: same Solution type, valid answers, none beats exact."""

import itertools
import math

import numpy as np
import pytest

from robotsp import METHODS, make_problem, solve
from robotsp.execution import execute
from robotsp.methods.tsp_cspace import best_manipulability_choice, manipulability


@pytest.fixture(scope="module")
def small(panel, ur5):
    """6 random panel targets at π/2, trimmed to 3 configurations each so brute force is quick."""
    tasks = panel.sample(6, seed=11)
    p = make_problem(tasks, ur5, step_size=np.pi / 2)
    keep = np.concatenate(
        [np.arange(p.layers.offsets[i], p.layers.offsets[i] + 3) for i in range(len(p.layers))]
    )
    from dataclasses import replace

    L = p.layers
    layers = replace(
        L,
        configs=L.configs[keep],
        angle=L.angle[keep],
        branch=L.branch[keep],
        offsets=np.arange(0, 3 * len(L) + 1, 3),
    )
    return tasks, replace(p, layers=layers)


def _brute_force(problem):
    """Minimum over every visiting order and every configuration choice (all enumerated, vectorised per
    order)."""
    L = problem.layers
    nodes = np.vstack([problem.home, L.configs])
    D = problem.cost(nodes, nodes)
    members = [1 + np.arange(L.offsets[i], L.offsets[i + 1]) for i in range(len(L))]
    best = np.inf
    for perm in itertools.permutations(range(len(L))):
        grids = np.meshgrid(*[members[i] for i in perm], indexing="ij")
        seq = np.stack([g.ravel() for g in grids], axis=1)  # every choice for this order
        seq = np.hstack([np.zeros((len(seq), 1), int), seq, np.zeros((len(seq), 1), int)])
        best = min(best, D[seq[:, :-1], seq[:, 1:]].sum(axis=1).min())
    return best


def _check_visits(sol, problem):
    """Each target visited once, at one of its own configurations."""
    L = problem.layers
    assert sorted(sol.order.tolist()) == sorted(L.targets.tolist())
    for t, q in zip(sol.order, sol.configurations):
        i = int(np.flatnonzero(L.targets == t)[0])
        assert np.any(np.all(np.isclose(L.layer(i), q), axis=1))


def test_every_method_registered():
    """robotsp, tsp_cspace, gtsp_lkh, gtsp_pyvrp and exact are selectable by name."""
    assert {"robotsp", "tsp_cspace", "gtsp_lkh", "gtsp_pyvrp", "exact"} <= set(METHODS.names())


def test_exact_is_optimal_and_unbeaten(small):
    """exact equals brute force over orders × configurations; no method beats it; GTSP solvers reach it."""
    tasks, problem = small
    opt = _brute_force(problem)
    unlimited = {"time_limit": math.inf}  # the GTSP solvers on their work budgets alone
    sols = {
        m: solve(tasks, problem=problem, method=m, **(unlimited if m.startswith("gtsp") else {}))
        for m in ("exact", "robotsp", "tsp_cspace", "gtsp_lkh", "gtsp_pyvrp")
    }
    assert sols["exact"].cspace_cost == pytest.approx(opt, rel=1e-9)
    for m, s in sols.items():
        _check_visits(s, problem)
        assert s.cspace_cost >= opt - 1e-9, m
    assert sols["gtsp_lkh"].cspace_cost == pytest.approx(opt, rel=1e-6)
    assert sols["gtsp_pyvrp"].cspace_cost == pytest.approx(opt, rel=1e-6)


def test_manipulability_matches_numeric_jacobian(ur5):
    """√det(J Jᵀ) equals |det J| of a finite-difference Jacobian of the tool pose (6×6 for the UR)."""
    q = np.array([0.4, -1.3, 1.6, -1.2, -1.4, 0.3])
    h = 1e-6
    T0 = ur5.tool_pose(q)
    J = np.zeros((6, 6))
    for k in range(6):
        dq = np.zeros(6)
        dq[k] = h
        T = ur5.tool_pose(q + dq)
        J[:3, k] = (T[:3, 3] - T0[:3, 3]) / h
        W = (T[:3, :3] @ T0[:3, :3].T - np.eye(3)) / h
        J[3:, k] = [W[2, 1], W[0, 2], W[1, 0]]
    assert manipulability(ur5, q[None])[0] == pytest.approx(abs(np.linalg.det(J)), rel=1e-4)


def test_tsp_cspace_uses_most_manipulable(panel, ur5):
    """tsp_cspace visits each target at its most manipulable configuration."""
    tasks = panel.sample(8, seed=5)
    p = make_problem(tasks, ur5)
    sol = solve(tasks, problem=p, method="tsp_cspace")
    L = p.layers
    choice = best_manipulability_choice(p)
    for i in range(len(L)):
        m = manipulability(ur5, L.layer(i))
        assert m[choice[i]] == pytest.approx(m.max())
    row = {int(t): r for r, t in enumerate(L.targets)}
    for target, q in zip(sol.order, sol.configurations):  # the configurations the solution uses
        layer = L.layer(row[int(target)])
        assert manipulability(ur5, q[None])[0] == pytest.approx(manipulability(ur5, layer).max())
    _check_visits(sol, p)


def test_exact_refuses_large_instances(panel, ur5):
    """exact refuses an instance beyond its limit, saying the limit."""
    tasks = panel.first(30)
    with pytest.raises(Exception, match="limit|at most"):
        solve(tasks, ur5, method="exact")


def test_methods_share_step3(panel, ur5):
    """A baseline's Solution goes through Step 3 like RoboTSP's: one leg per move, each planned leg's
    trajectory running between the solution's consecutive configurations, each failed one saying why."""
    tasks = panel.sample(6, seed=3)
    sol = execute(solve(tasks, ur5, method="tsp_cspace"), ur5)
    assert sol.legs is not None and len(sol.legs) == len(tasks) + 1
    P = sol.path
    for k, leg in enumerate(sol.legs):
        if leg.failed:
            assert leg.reason
        else:
            ends = leg.trajectory.positions(np.array([0.0, leg.trajectory.duration]))
            assert np.allclose(ends, P[k : k + 2], atol=1e-9)
