"""Tests for robotsp.gtsp.search (RoboTSP+): the GTSP local search, checked against Held-Karp, Step 2's
dynamic programme and costs recomputed from scratch, on synthetic layers and on the UR5 at the panel."""

from dataclasses import replace
from itertools import pairwise

import numpy as np
import pytest

from robotsp import make_problem, solve
from robotsp.errors import InputError
from robotsp.gtsp import solve_gtsp
from robotsp.gtsp.search import (
    ALL_MOVES,
    Move,
    SearchResult,
    improve,
    tour_cost,
)
from robotsp.sequence import shortest_layered_path

VMAX = np.array([1.0, 0.7, 0.7, 1.0, 0.7, 1.57])


def cost(A, B):
    """Max joint difference over per-joint speeds, like the package's max_joint_diff metric."""
    return (np.abs(A[:, None, :] - B[None, :, :]) / VMAX).max(axis=-1)


def instance(seed, n, m_lo=2, m_hi=5):
    """n targets scattered in space; each has a few configurations near a smooth function of its position
    plus a per-target choice of 'arm branch' offsets, so that orders and configuration choices interact."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, 1, (n, 3))
    base = np.column_stack(
        [pts, pts[:, :1] + pts[:, 1:2], pts[:, 2:] - pts[:, :1], pts.sum(1, keepdims=True)]
    )
    branches = rng.uniform(-2, 2, (12, 6))
    layers = []
    for t in range(n):
        m = int(rng.integers(m_lo, m_hi + 1))
        layers.append(base[t] + branches[rng.choice(12, m, replace=False)] + rng.normal(0, 0.05, (m, 6)))
    return layers, rng.uniform(-1, 1, 6), pts


def path_cost(layers, home, order, choice):
    """Closed tour cost, leg by leg, independently of the package."""
    Q = [home] + [layers[t][c] for t, c in zip(order, choice)] + [home]
    return sum(float(cost(a[None], b[None])[0, 0]) for a, b in pairwise(Q))


def check_valid(res, layers):
    n = len(layers)
    assert sorted(res.order.tolist()) == list(range(n))
    assert all(0 <= c < len(layers[t]) for t, c in zip(res.order, res.choice))


@pytest.mark.parametrize("seed", range(6))
def test_never_worse_than_start_and_cost_recomputes(seed):
    """The result is never worse than its start (RoboTSP: the given order with Step 2's choice), and its
    cost equals the cost recomputed leg by leg from the cost function."""
    layers, home, pts = instance(seed, 30)
    order = np.random.default_rng(seed).permutation(30)
    start = shortest_layered_path([layers[t] for t in order], home, home, cost)
    res = improve(layers, home, cost, order, points=pts, time_limit=None, rounds=40, seed=seed)
    check_valid(res, layers)
    assert res.start_cost == pytest.approx(start.cost, rel=1e-12)
    assert res.cost <= res.start_cost + 1e-12
    assert res.cost == pytest.approx(path_cost(layers, home, res.order, res.choice), rel=1e-12)
    assert res.cost == pytest.approx(tour_cost(layers, home, cost, res.order, res.choice), rel=1e-12)


@pytest.mark.parametrize("moves", [Move.TWO_OPT, Move.OR_OPT, Move.SWAP, ALL_MOVES])
def test_every_applied_move_keeps_a_valid_tour_and_its_cost(moves):
    """With verify, after every applied move, kick and configuration change the kernel checks that the tour is
    a permutation with home first, each target has a configuration of its own layer, the stored leg costs
    are current and the running cost equals the sum from scratch (it raises otherwise); each move type is
    used on its own, and is actually applied."""
    layers, home, pts = instance(7, 40)
    order = np.random.default_rng(7).permutation(40)
    descent = improve(
        layers, home, cost, order, points=pts, time_limit=None, rounds=0, moves=moves, verify=True
    )
    name = {Move.TWO_OPT: "two_opt", Move.OR_OPT: "or_opt", Move.SWAP: "swap"}
    used = {k for k, v in descent.info["moves"].items() if v}
    assert used == {name[m] for m in Move if m & moves}
    res = improve(layers, home, cost, order, points=pts, time_limit=None, rounds=60, moves=moves, verify=True)
    check_valid(res, layers)
    assert res.cost == pytest.approx(path_cost(layers, home, res.order, res.choice), rel=1e-12)
    assert res.cost <= descent.cost + 1e-12


@pytest.mark.parametrize("n", [5, 6, 7, 8])
def test_reaches_held_karp_optimum_and_never_goes_below(n):
    """On small instances the search finds the Held-Karp optimum (robotsp.gtsp exact) for most seeds and
    never reports less than it."""
    hits, trials = 0, 6
    for seed in range(trials):
        layers, home, pts = instance(100 * n + seed, n)
        opt = solve_gtsp(layers, home, cost, solver="exact").cost
        order = np.random.default_rng(seed).permutation(n)
        res = improve(layers, home, cost, order, points=pts, time_limit=None, rounds=60, seed=seed)
        assert res.cost >= opt - 1e-9
        hits += res.cost <= opt + 1e-9
    assert hits >= trials - 1


@pytest.mark.parametrize("seed", [0, 6, 7])
def test_reaches_held_karp_optimum_on_the_robot(panel, ur5, seed):
    """Nine panel targets on the UR5 (about 28 configurations each), where RoboTSP and the first descent both
    stop short: robotsp_plus reaches the Held-Karp optimum within 20 rounds of its search (a work budget, the
    same answer on any machine)."""
    problem = make_problem(panel.sample(9, seed=seed), ur5)
    L = problem.layers
    opt = solve_gtsp(L.as_list(), problem.home, problem.cost, solver="exact").cost
    r = solve(None, problem=problem)
    sol = solve(problem.tasks, problem=problem, method="robotsp_plus", rounds=20)
    assert r.cspace_cost > opt * (1 + 1e-6)
    assert sol.info["phases"][1][1] > opt * (1 + 1e-6)  # the first local search alone is not enough
    assert sol.cspace_cost == pytest.approx(opt, rel=1e-9)


def test_final_configurations_are_step2_optimal_for_the_final_order():
    """The configurations returned are the exact optimum for the returned order, as Step 2's dynamic
    programme (robotsp.sequence.shortest_layered_path) computes it: cluster optimisation converged."""
    for seed, rounds in ((3, 0), (4, 0), (3, 30)):
        layers, home, pts = instance(seed, 60)
        res = improve(layers, home, cost, np.arange(60), points=pts, time_limit=None, rounds=rounds)
        dp = shortest_layered_path([layers[t] for t in res.order], home, home, cost)
        assert res.cost == pytest.approx(dp.cost, rel=1e-12)


def test_deterministic_for_seed_and_rounds():
    """Two runs with the same seed and number of rounds give the same tour, bit for bit."""
    layers, home, pts = instance(5, 50)
    order = np.arange(50)
    a = improve(layers, home, cost, order, points=pts, time_limit=None, rounds=80, seed=4)
    b = improve(layers, home, cost, order, points=pts, time_limit=None, rounds=80, seed=4)
    assert np.array_equal(a.order, b.order) and np.array_equal(a.choice, b.choice) and a.cost == b.cost
    assert a.info["rounds"] == b.info["rounds"] == 80


def test_more_rounds_never_worse():
    """For one seed, runs of 0, 5, 10, ... rounds follow the same trajectory, so the best cost can only fall
    as the number of rounds grows."""
    layers, home, pts = instance(12, 45)
    costs = [
        improve(layers, home, cost, np.arange(45), points=pts, time_limit=None, rounds=k, seed=3).cost
        for k in (0, 5, 10, 20, 40, 80)
    ]
    assert all(b <= a for a, b in pairwise(costs))
    assert costs[-1] < costs[0]


def test_stops_within_its_cpu_budget():
    """A time-limited search stops within its CPU budget (+10 %), by the CPU it records, after many rounds;
    its anytime curve is time-ordered and strictly improving, ending at the result."""
    layers, home, pts = instance(9, 150, m_lo=8, m_hi=12)
    res = improve(layers, home, cost, np.arange(150), points=pts, time_limit=0.6)
    assert res.info["cpu_time"] <= 0.66
    assert res.info["rounds"] >= 5
    times, costs = np.array(res.info["anytime"]).T
    assert np.all(np.diff(times) >= 0) and np.all(np.diff(costs) < 0)
    assert costs[-1] == pytest.approx(res.cost, rel=1e-9)


def test_phases_record_the_descent():
    """info['phases'] starts at the start cost, alternates local search and cluster optimisation, and never
    increases; moves per type, kicks and rounds are counted."""
    layers, home, pts = instance(11, 40)
    res = improve(layers, home, cost, np.arange(40), points=pts, time_limit=None, rounds=25)
    names, costs = zip(*res.info["phases"])
    assert names[0] == "start" and names[1] == "local_search" and names[-1] == "iterated"
    assert costs[0] == pytest.approx(res.start_cost) and costs[-1] == pytest.approx(res.cost)
    assert all(b <= a + 1e-12 for a, b in pairwise(costs))
    assert res.info["rounds"] == 25 and sum(res.info["kicks"].values()) > 0
    assert sum(res.info["moves"].values()) > 0


def test_robot_agnostic_without_points():
    """Any joint count and any symmetric cost: three-joint layers under a weighted Euclidean metric, neighbour
    lists from the cost itself (no task-space points)."""
    rng = np.random.default_rng(2)
    layers = [rng.uniform(-3, 3, (int(rng.integers(1, 6)), 3)) for _ in range(25)]
    home = np.zeros(3)
    w = np.array([1.0, 0.5, 2.0])

    def euclid(A, B):
        return np.sqrt((((A[:, None, :] - B[None, :, :]) * w) ** 2).sum(-1))

    res = improve(layers, home, euclid, np.arange(25), time_limit=None, rounds=30)
    check_valid(res, layers)
    Q = [home] + [layers[t][c] for t, c in zip(res.order, res.choice)] + [home]
    assert res.cost == pytest.approx(sum(float(euclid(a[None], b[None])[0, 0]) for a, b in pairwise(Q)))
    assert res.cost <= res.start_cost
    small = layers[:7]  # and the optimum of that metric, not of another one
    res = improve(small, home, euclid, np.arange(7), time_limit=None, rounds=40)
    assert res.cost == pytest.approx(solve_gtsp(small, home, euclid, solver="exact").cost, rel=1e-9)


@pytest.mark.parametrize("n", [0, 1, 2, 3])
def test_tiny_instances(n):
    """0 to 3 targets: a valid tour no worse than the start (the optimum, for so few), no error."""
    layers, home, pts = instance(1, max(n, 1))
    layers, pts = layers[:n], pts[:n]
    res = improve(layers, home, cost, np.arange(n), points=pts, time_limit=None, rounds=20)
    assert isinstance(res, SearchResult)
    check_valid(res, layers)
    if n:
        assert res.cost == pytest.approx(solve_gtsp(layers, home, cost, solver="exact").cost, rel=1e-9)


def test_robotsp_plus_beats_robotsp_on_the_panel(problem50):
    """On the comparison's 50-hole instance, robotsp_plus (100 rounds) is at least 10 % below RoboTSP, below
    the best GTSP baseline of the committed comparison (PyVRP, 60 s: 11.91), and its Solution is
    consistent."""
    r = solve(None, problem=problem50)
    p = solve(None, problem=problem50, method="robotsp_plus", time_limit=None, rounds=100)
    assert p.method == "robotsp_plus" and p.solved
    assert p.cspace_cost <= 0.9 * r.cspace_cost and p.cspace_cost < 11.91
    assert sorted(p.order.tolist()) == sorted(r.order.tolist())
    L = problem50.layers
    for t, q in zip(p.order, p.configurations):  # every configuration is one of its own target's
        row = int(np.flatnonzero(L.targets == t)[0])
        assert np.abs(L.layer(row) - q).max(axis=1).min() == 0
    assert set(p.stage_cpu) >= {"tsp", "sequence", "search"}
    assert p.info["start_cost"] == pytest.approx(r.cspace_cost, rel=1e-12)


def test_robotsp_plus_respects_its_cpu_budget(problem50):
    """robotsp_plus's recorded CPU (Steps 1-2 and the search; IK excluded) stays within its limit +10 %."""
    p = solve(None, problem=problem50, method="robotsp_plus", time_limit=0.5, seed=1)
    assert sum(v for k, v in p.stage_cpu.items() if k != "ik") <= 0.55


def test_robotsp_plus_time_objective_searches_the_straight_line_durations(problem50):
    """objective="time" runs the search of the same problem with the linear metric (the same order and
    configurations) and still reports the problem's own metric along that path; its straight-line duration
    is below the metric objective's. An unknown objective is an InputError naming the choices."""
    kw = dict(method="robotsp_plus", time_limit=None, rounds=30)
    linear = replace(problem50, metric="linear")
    t = solve(None, problem=problem50, objective="time", **kw)
    same = solve(None, problem=linear, **kw)
    assert np.array_equal(t.order, same.order) and np.array_equal(t.configurations, same.configurations)
    assert t.metric == problem50.metric and t.info["objective"] == "time"

    def along(problem, sol):
        return sum(problem.cost(a[None], b[None])[0, 0] for a, b in pairwise(sol.path))

    assert t.cspace_cost == pytest.approx(along(problem50, t))
    m = solve(None, problem=problem50, **kw)
    assert m.info["objective"] == "metric"
    assert same.cspace_cost < along(linear, m)
    with pytest.raises(InputError, match="objective 'fast'; choose one of: metric, time"):
        solve(None, problem=problem50, objective="fast", **kw)


def test_bad_input_raises():
    """Bad input raises InputError naming the problem."""
    layers, home, pts = instance(0, 6)
    order = np.arange(6)
    with pytest.raises(InputError, match="time_limit or a number of rounds"):
        improve(layers, home, cost, order, time_limit=None)
    with pytest.raises(InputError, match="target 5 is missing"):
        improve(layers, home, cost, [0, 1, 2, 3, 4, 4], rounds=1)
    with pytest.raises(InputError, match="choice 9 of target 0"):
        improve(layers, home, cost, order, choice=[9, 0, 0, 0, 0, 0], rounds=1)
    with pytest.raises(InputError, match="points"):
        improve(layers, home, cost, order, points=pts[:, :2], rounds=1)
    with pytest.raises(InputError, match="symmetric"):
        improve(layers, home, lambda A, B: cost(A, B) + (A[:, :1] > B[:, 0]), order, rounds=1)
    with pytest.raises(InputError, match="rounds"):
        improve(layers, home, cost, order, rounds=-1)
    with pytest.raises(InputError, match="moves"):
        improve(layers, home, cost, order, rounds=1, moves=["two_opt"])
    with pytest.raises(InputError, match="layer 2"):
        improve(layers[:2] + [np.zeros((0, 6))] + layers[3:], home, cost, order, rounds=1)


# cost, start cost and sha256 of the printed order and choice lists, recorded from the search before it became
# a package (seed 3, Step 1 by two_opt with seed 0, UR5 at pi/4, max_joint_diff)
RECORDED = {
    50: (200, 11.80670985872082, 13.549338188133675,
         "5db3e1336c58150bc0b7992b6a3f52d3e35da2676feb1cd1b5728fb2a231f4aa"),
    245: (60, 21.658282308833556, 24.058154682874846,
          "6f5400b095cd4926d91d3dfbd8068f8b7561403e1259fe333a35b0af65d0d401"),
}  # fmt: skip


@pytest.mark.parametrize("n", sorted(RECORDED))
def test_same_result_bit_for_bit_as_recorded(n, request):
    """For a fixed seed and round count the search returns exactly the tour, configurations and cost
    recorded from the earlier implementation, at 50 and 245 holes."""
    import hashlib

    from robotsp.tsp import solve_tsp

    rounds, cost_ref, start_ref, digest = RECORDED[n]
    prob = request.getfixturevalue(f"problem{n}")
    rows = np.asarray(solve_tsp(prob.task_points(), solver="two_opt", start=0, seed=0).tour[1:], np.int64) - 1
    res = improve(
        prob.layers.as_list(), prob.home, prob.cost, rows, points=prob.task_points()[1:],
        time_limit=None, rounds=rounds, seed=3,
    )  # fmt: skip
    assert res.start_cost == start_ref
    assert res.cost == cost_ref
    assert hashlib.sha256((str(res.order.tolist()) + str(res.choice.tolist())).encode()).hexdigest() == digest
    assert res.stats.rounds == rounds


def test_search_params_are_validated_and_stats_are_typed():
    """SearchParams refuses bad values by name and is frozen; a result's statistics are a SearchStats record
    whose counts add up (every applied move and kick counted once) and whose dict view groups them."""
    import dataclasses

    from robotsp.gtsp.search import SearchParams, SearchStats

    for kw, match in (({"seed": -1}, "seed"), ({"neighbours": 0}, "neighbours"), ({"rounds": 1.5}, "rounds")):
        with pytest.raises(InputError, match=match):
            SearchParams(**kw)
    params = SearchParams(time_limit=None, rounds=3)
    with pytest.raises(dataclasses.FrozenInstanceError):
        params.seed = 1
    layers, home, pts = instance(2, 25)
    res = improve(layers, home, cost, np.arange(25), points=pts, time_limit=None, rounds=30, seed=2)
    s = res.stats
    assert isinstance(s, SearchStats) and s.rounds == 30 and s.seed == 2
    m = s.moves
    assert res.info["moves"] == {"two_opt": m.two_opt, "or_opt": m.or_opt, "swap": m.swap}
    assert res.info["kicks"] == {
        "double_bridge": s.kicks.double_bridge,
        "configuration": s.kicks.configuration,
    }
    assert m.two_opt + m.or_opt + m.swap > 0 and s.evaluations >= m.two_opt + m.or_opt + m.swap
    assert s.phases[0] == ("start", res.start_cost) and s.phases[-1] == ("iterated", res.cost)
    for move, field in ((Move.TWO_OPT, "two_opt"), (Move.OR_OPT, "or_opt"), (Move.SWAP, "swap")):
        only = improve(layers, home, cost, np.arange(25), points=pts, time_limit=None, rounds=5, moves=move)
        counts = {f: getattr(only.stats.moves, f) for f in ("two_opt", "or_opt", "swap")}
        assert counts[field] > 0 and sum(counts.values()) == counts[field], (move, counts)
