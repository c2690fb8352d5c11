"""Properties of the configuration-space metrics and of the linear-move duration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linprog
from scipy.sparse import diags, identity, vstack

from robotsp.errors import InputError
from robotsp.metrics import METRICS, linear_move_duration, pairwise_cost, path_cost
from robotsp.robot_registry import PAPER_ACCELERATION, PAPER_VELOCITY

V = np.array(PAPER_VELOCITY)
ACC = np.array(PAPER_ACCELERATION)
W = np.array([1.0, 0.9, 0.6, 0.3, 0.2, 0.1])
LIM = dict(velocity=V, acceleration=ACC, weights=W)


def _two_joint(name, a, b, v=(1.0, 1.0), acc=(1.0, 1.0), w=(1.0, 1.0)):
    return pairwise_cost(name, [a], [b], velocity=v, acceleration=acc, weights=w)[0, 0]


def test_registry_names():
    """The three paper metrics are registered under their names."""
    assert set(METRICS.names()) >= {"euclidean", "max_joint_diff", "linear"}


def test_euclidean_hand_value():
    """euclidean is the weighted norm sqrt(sum w_k^2 dq_k^2): a 3-4-5 triangle, then with weight 2 on joint
    0."""
    assert _two_joint("euclidean", [0, 0], [3, 4]) == pytest.approx(5.0)
    assert _two_joint("euclidean", [1, 1], [4, -3], w=(2.0, 1.0)) == pytest.approx(math.sqrt(36 + 16))


def test_max_joint_diff_hand_value():
    """max_joint_diff is max_k |dq_k| / v_k."""
    assert _two_joint("max_joint_diff", [0, 0], [1, -2], v=(0.5, 4.0)) == pytest.approx(2.0)
    assert _two_joint("max_joint_diff", [0, 0], [1, -2], v=(2.0, 4.0)) == pytest.approx(0.5)


def test_linear_hand_values():
    """linear: triangular 2*sqrt(d/a), trapezoidal d/v + v/a, and the slowest synchronised joint decides."""
    assert _two_joint("linear", [0, 0], [1, 0]) == pytest.approx(2.0)  # V^2/A = 1: triangle exactly
    assert _two_joint("linear", [0, 0], [0.25, 0]) == pytest.approx(1.0)  # 2*sqrt(0.25)
    assert _two_joint("linear", [0, 0], [2, 0]) == pytest.approx(3.0)  # accel 1 s, cruise 1 s, decel 1 s
    # V = min(1/1, 0.2/0.5) = 0.4, A = min(1/1, 1/0.5) = 1, V^2/A < 1: T = 1/0.4 + 0.4
    assert _two_joint("linear", [0, 0], [1, 0.5], v=(1.0, 0.2)) == pytest.approx(2.9)


@pytest.mark.parametrize("name", ["euclidean", "max_joint_diff", "linear"])
def test_symmetric_zero_diagonal_positive(name):
    """Every metric is exactly symmetric, exactly 0 on identical configurations, and > 0 between distinct
    ones."""
    rng = np.random.default_rng(1)
    A = rng.uniform(-np.pi, np.pi, (23, 6))
    B = rng.uniform(-np.pi, np.pi, (31, 6))
    AB = pairwise_cost(name, A, B, **LIM)
    assert AB.shape == (23, 31)
    assert np.array_equal(AB, pairwise_cost(name, B, A, **LIM).T)
    AA = pairwise_cost(name, A, A, **LIM)
    assert np.array_equal(AA, AA.T)
    assert np.all(np.diag(AA) == 0.0)
    assert np.all(AA[~np.eye(23, dtype=bool)] > 0) and np.all(AB > 0)


@pytest.mark.parametrize("name", ["euclidean", "max_joint_diff", "linear"])
def test_pairwise_matches_single_pairs_and_chunks(name, monkeypatch):
    """The broadcast matrix equals pair-by-pair evaluation, also when the input is split into row chunks."""
    import robotsp.metrics as m

    rng = np.random.default_rng(2)
    A, B = rng.normal(size=(9, 6)), rng.normal(size=(7, 6))
    full = pairwise_cost(name, A, B, **LIM)
    single = np.array([[pairwise_cost(name, a[None], b[None], **LIM)[0, 0] for b in B] for a in A])
    assert np.array_equal(full, single)
    monkeypatch.setattr(m, "_MAX_BLOCK_ELEMENTS", 20)  # forces chunks of 1 row
    assert np.array_equal(pairwise_cost(name, A, B, **LIM), full)


@pytest.mark.parametrize("name", ["euclidean", "max_joint_diff", "linear"])
def test_path_cost_is_sum_of_consecutive_edges(name):
    """path_cost sums the pairwise cost of each consecutive pair; a single configuration costs 0."""
    Q = np.random.default_rng(3).normal(size=(12, 6))
    legs = [pairwise_cost(name, Q[i : i + 1], Q[i + 1 : i + 2], **LIM)[0, 0] for i in range(11)]
    assert path_cost(name, Q, **LIM) == pytest.approx(sum(legs), rel=1e-12)
    assert path_cost(name, Q[:1], **LIM) == 0.0


def test_linear_metric_is_linear_move_duration():
    """The linear metric is linear_move_duration applied to every pair's displacement, which broadcasts."""
    rng = np.random.default_rng(4)
    A, B = rng.normal(size=(5, 6)), rng.normal(size=(4, 6))
    T = linear_move_duration(A[:, None, :] - B[None], V, ACC)
    assert T.shape == (5, 4)
    assert np.allclose(pairwise_cost("linear", A, B, **LIM), T, rtol=0, atol=0)
    assert linear_move_duration(np.zeros(6), V, ACC) == 0.0


def _simulate_time_optimal(delta, v, a, dt=1e-5):
    """Bang-coast-bang simulation of the straight move: at each step take the largest path acceleration
    every joint allows, unless braking at every joint's limit is needed to stop at the goal.
    Returns (duration, peak path speed, path speed cap, joint velocities, joint accelerations)."""
    ad = np.abs(np.asarray(delta, float))
    moving = ad > 0
    sdot_max = min(v[k] / ad[k] for k in range(len(ad)) if moving[k])  # fastest path speed all joints allow
    sddot_max = min(a[k] / ad[k] for k in range(len(ad)) if moving[k])
    s, sd, t, peak = 0.0, 0.0, 0.0, 0.0
    speeds = [0.0]
    while True:
        acc = min(sddot_max, (sdot_max - sd) / dt)  # speed up (or cruise) if it still lets us stop in time
        sd_new = sd + acc * dt
        s_new = s + 0.5 * (sd + sd_new) * dt
        if sd_new * sd_new / (2 * sddot_max) > 1.0 - s_new:
            if s >= 1.0:  # landed exactly on the goal (float rounding)
                break
            acc = -sd * sd / (2 * (1.0 - s))  # brake so as to stop exactly at s = 1; |acc| <= sddot_max
            sd_new = sd + acc * dt
            if sd_new <= 0.0:  # comes to rest within this step
                t += sd / -acc
                speeds.append(0.0)
                break
            s_new = s + 0.5 * (sd + sd_new) * dt
        s, sd, t = s_new, sd_new, t + dt
        peak = max(peak, sd)
        speeds.append(sd)
    sdot = np.array(speeds)
    qdot = np.outer(sdot, delta)
    qddot = np.diff(qdot, axis=0) / dt
    return t, peak, sdot_max, qdot, qddot


LINEAR_CASES = {
    # name: (delta, velocity, acceleration, expected regime)
    "triangular_one_joint": ([0.15, 0, 0, 0, 0, 0], V, ACC, "triangular"),
    "trapezoidal_one_joint": ([2.5, 0, 0, 0, 0, 0], V, ACC, "trapezoidal"),
    "triangular_multi_joint": ([0.05, -0.025, 0.04, 0.015, -0.05, 0.025], V, ACC, "triangular"),
    "trapezoidal_multi_joint": ([1.2, -2.0, 0.9, 2.5, -1.1, 3.0], V, ACC, "trapezoidal"),
    "triangular_mixed_limits": ([0.8, 1.5], np.array([2.0, 3.0]), np.array([0.5, 9.0]), "triangular"),
    "trapezoidal_mixed_limits": ([0.8, 1.5], np.array([2.0, 0.6]), np.array([0.5, 9.0]), "trapezoidal"),
}


@pytest.mark.parametrize("case", list(LINEAR_CASES))
def test_linear_duration_matches_simulation(case):
    """linear_move_duration equals a dt=1e-5 simulation of the time-optimal move, which respects every
    joint's limits."""
    delta, v, a, regime = LINEAR_CASES[case]
    T = float(linear_move_duration(delta, v, a))
    t_sim, peak, sdot_max, qdot, qddot = _simulate_time_optimal(delta, v, a)
    assert t_sim == pytest.approx(T, rel=0, abs=3e-5)  # within 3 time steps
    reaches_speed_cap = peak >= sdot_max * (1 - 1e-9)
    assert reaches_speed_cap == (regime == "trapezoidal")
    assert np.all(np.abs(qdot) <= np.asarray(v) * (1 + 1e-9))
    assert np.all(np.abs(qddot) <= np.asarray(a) * (1 + 1e-6))


def _max_distance(delta, v, a, T, N=4000):
    """Bracket [lo, hi] on the largest path fraction a rest-to-rest straight move can cover in time T.

    LP over path speeds u_i at N+1 grid points with every joint's limits |delta_k| u_i <= v_k and
    |delta_k| |u_{i+1} - u_i| <= a_k dt. The trapezoid sum is achievable (piecewise-linear speed), and
    a slope-bounded speed can exceed each trapezoid by at most A dt^2 / 4, which gives the upper bound."""
    ad = np.abs(np.asarray(delta, float))
    ad = ad[ad > 0]
    v, a = np.asarray(v, float)[np.abs(delta) > 0], np.asarray(a, float)[np.abs(delta) > 0]
    dt = T / N
    D = diags([-np.ones(N), np.ones(N)], [0, 1], shape=(N, N + 1))
    rows = [identity(N + 1) * k for k in ad] + [D * k for k in ad] + [-D * k for k in ad]
    rhs = [np.full(N + 1, vk) for vk in v] + [np.full(N, ak * dt) for ak in a] * 2
    c = -np.full(N + 1, dt)
    c[[0, -1]] = -dt / 2  # maximise the trapezoid sum
    bounds = [(0, 0)] + [(0, None)] * (N - 1) + [(0, 0)]
    res = linprog(c, A_ub=vstack(rows).tocsr(), b_ub=np.concatenate(rhs), bounds=bounds, method="highs")
    assert res.status == 0
    lo = -res.fun
    return lo, lo + N * min(a / ad) * dt**2 / 4


@pytest.mark.parametrize("case", list(LINEAR_CASES))
def test_linear_duration_is_tight(case):
    """In 0.5% less time than linear_move_duration no limit-respecting move covers the path; in 0.5% more,
    one does."""
    delta, v, a, _ = LINEAR_CASES[case]
    T = float(linear_move_duration(delta, v, a))
    _, hi = _max_distance(delta, v, a, T * 0.995)
    lo, _ = _max_distance(delta, v, a, T * 1.005)
    assert hi < 1.0 <= lo


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(velocity=V[:5]), "velocity"),
        (dict(velocity=np.where(np.arange(6) == 2, 0.0, V)), "velocity.*joint 3"),
        (dict(acceleration=-ACC), "acceleration"),
        (dict(weights=np.ones(7)), "weights"),
        (dict(weights=np.full(6, np.nan)), "weights"),
    ],
)
def test_bad_limits_raise(kwargs, match):
    """Wrong-length, zero, negative or NaN limits raise InputError naming the limit."""
    A = np.zeros((2, 6))
    with pytest.raises(InputError, match=match):
        pairwise_cost("linear", A, A, **{**LIM, **kwargs})


def test_bad_configurations_raise():
    """Mismatched joint counts, NaN configurations, non-2-D input and unknown metric names raise
    InputError."""
    A = np.zeros((2, 6))
    with pytest.raises(InputError, match="5 joints"):
        pairwise_cost("euclidean", A, np.zeros((3, 5)), **LIM)
    bad = A.copy()
    bad[1, 3] = np.nan
    with pytest.raises(InputError, match="NaN.*row 1"):
        pairwise_cost("max_joint_diff", bad, A, **LIM)
    with pytest.raises(InputError, match="2-D"):
        pairwise_cost("linear", np.zeros(6), A, **LIM)
    with pytest.raises(InputError, match="unknown metric.*euclidean"):
        pairwise_cost("manhattan", A, A, **LIM)
    with pytest.raises(InputError, match="NaN"):
        linear_move_duration([np.nan] * 6, V, ACC)
    with pytest.raises(TypeError, match="jerk"):
        path_cost("linear", A, **LIM, jerk=V)


def test_bench_run_accepts_layers():
    """bench.metrics.run takes caller-supplied layers and reports one line per metric and per DP."""
    from robotsp.bench.metrics import run

    layers = [np.random.default_rng(5).normal(size=(4, 6)) for _ in range(3)]
    lines = run(layers, repeats=1)
    assert lines[0].startswith("layered graph: 3 layers")
    assert any(line.startswith("metric linear: all 3-layer edges in") for line in lines)
    assert sum("DP" in line for line in lines) == len(METRICS)


def test_the_max_over_joints_equals_numpy_s_max():
    """The joint-by-joint max the metrics take gives np.max(axis=-1) exactly, NaN and infinities included, for
    one joint and for many, over any leading shape."""
    from robotsp.metrics import _max_over_joints

    rng = np.random.default_rng(4)
    for shape in ((7, 1), (5, 6), (3, 4, 7), (2, 3, 4, 2)):
        x = rng.normal(size=shape)
        x[rng.random(shape) < 0.1] = np.inf
        x[rng.random(shape) < 0.1] = -np.inf
        x[rng.random(shape) < 0.05] = np.nan
        assert np.array_equal(_max_over_joints(x), np.max(x, axis=-1), equal_nan=True), shape
