"""Step 2: the layered-graph dynamic programme is an exact shortest path."""

from __future__ import annotations

import itertools
from functools import partial

import numpy as np
import pytest
from scipy.sparse import coo_array
from scipy.sparse.csgraph import dijkstra

from robotsp.errors import InputError
from robotsp.metrics import pairwise_cost, path_cost
from robotsp.robot_registry import PAPER_ACCELERATION, PAPER_VELOCITY
from robotsp.sequence import LayeredPath, shortest_layered_path

LIM = dict(
    velocity=np.array(PAPER_VELOCITY),
    acceleration=np.array(PAPER_ACCELERATION),
    weights=np.ones(6),
)
METRIC_NAMES = ["euclidean", "max_joint_diff", "linear"]


def _instance(rng, n_layers, max_size, d=6):
    layers = [rng.uniform(-np.pi, np.pi, (rng.integers(1, max_size + 1), d)) for _ in range(n_layers)]
    return layers, rng.uniform(-np.pi, np.pi, d)


def _dijkstra(layers, start, end, cost):
    """Shortest start->end distance (end None: to any last-layer node) on the explicitly built layered
    graph."""
    groups = [start[None]] + list(layers) + ([end[None]] if end is not None else [])
    offsets = np.cumsum([0] + [len(g) for g in groups])
    rows, cols, vals = [], [], []
    for i in range(len(groups) - 1):
        C = cost(groups[i], groups[i + 1])
        r, c = np.meshgrid(np.arange(len(groups[i])), np.arange(len(groups[i + 1])), indexing="ij")
        rows.append(r.ravel() + offsets[i])
        cols.append(c.ravel() + offsets[i + 1])
        vals.append(C.ravel())
    G = coo_array(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(offsets[-1],) * 2
    )
    dist = dijkstra(G.tocsr(), directed=True, indices=0)
    return dist[offsets[-1] - 1] if end is not None else dist[offsets[-2] :].min()


def _brute_force(layers, start, end, cost):
    """Minimum total cost over every combination of one configuration per layer."""
    best = np.inf
    for combo in itertools.product(*(range(len(L)) for L in layers)):
        pts = [start[None]] + [L[j : j + 1] for L, j in zip(layers, combo)]
        if end is not None:
            pts.append(end[None])
        best = min(best, sum(cost(a, b)[0, 0] for a, b in zip(pts, pts[1:])))
    return best


@pytest.mark.parametrize("name", METRIC_NAMES)
@pytest.mark.parametrize("closed", [True, False])
def test_matches_dijkstra(name, closed):
    """On random instances with random layer sizes the DP cost equals Dijkstra on the explicit layered
    graph."""
    rng = np.random.default_rng(10 + closed)
    cost = partial(pairwise_cost, name, **LIM)
    for _ in range(15):
        layers, home = _instance(rng, int(rng.integers(1, 12)), 9)
        end = home if closed else None
        res = shortest_layered_path(layers, home, end, cost)
        assert res.cost == pytest.approx(_dijkstra(layers, home, end, cost), rel=1e-12)


@pytest.mark.parametrize("name", METRIC_NAMES)
@pytest.mark.parametrize("closed", [True, False])
def test_matches_brute_force(name, closed):
    """On tiny instances the DP's cost is the minimum over every combination, and its choice attains it."""
    rng = np.random.default_rng(20 + closed)
    cost = partial(pairwise_cost, name, **LIM)
    for _ in range(10):
        layers, home = _instance(rng, int(rng.integers(1, 5)), 4)
        end = home if closed else None
        res = shortest_layered_path(layers, home, end, cost)
        assert res.cost == pytest.approx(_brute_force(layers, home, end, cost), rel=1e-12)
        Q = [home] + [L[j] for L, j in zip(layers, res.choice)] + ([home] if closed else [])
        assert path_cost(name, np.array(Q), **LIM) == pytest.approx(res.cost, rel=1e-12)


def test_result_fields_are_consistent():
    """choice indexes each layer, leg_costs are the chosen edges' costs (n+1 closed, n open) and sum to
    cost."""
    rng = np.random.default_rng(30)
    cost = partial(pairwise_cost, "linear", **LIM)
    layers, home = _instance(rng, 8, 7)
    end = rng.uniform(-1, 1, 6)
    for stop in (end, None):
        res = shortest_layered_path(layers, home, stop, cost)
        assert isinstance(res, LayeredPath)
        assert res.choice.shape == (8,) and np.issubdtype(res.choice.dtype, np.integer)
        assert all(0 <= j < len(L) for j, L in zip(res.choice, layers))
        pts = [home] + [L[j] for L, j in zip(layers, res.choice)] + ([stop] if stop is not None else [])
        expected = [cost(a[None], b[None])[0, 0] for a, b in zip(pts, pts[1:])]
        assert res.leg_costs.shape == (9 if stop is not None else 8,)
        assert np.allclose(res.leg_costs, expected, rtol=1e-14, atol=0)
        assert res.cost == pytest.approx(res.leg_costs.sum(), rel=1e-12)


def test_known_optimum_and_degenerate_cases():
    """A 1-D instance with an obvious optimum; no layers gives the direct start->end leg; one-node layers are
    forced."""
    cost = lambda A, B: np.abs(A[:, None, 0] - B[None, :, 0])  # noqa: E731
    layers = [np.array([[5.0], [1.0]]), np.array([[-3.0], [2.0], [9.0]])]
    res = shortest_layered_path(layers, np.array([0.0]), np.array([0.0]), cost)
    assert res.choice.tolist() == [1, 1] and res.cost == pytest.approx(1 + 1 + 2)
    assert res.leg_costs.tolist() == [1.0, 1.0, 2.0]
    empty = shortest_layered_path([], np.array([0.0]), np.array([4.0]), cost)
    assert empty.choice.size == 0 and empty.cost == 4.0 and empty.leg_costs.tolist() == [4.0]
    forced = shortest_layered_path([np.array([[3.0]])] * 3, np.array([0.0]), None, cost)
    assert forced.choice.tolist() == [0, 0, 0] and forced.cost == 3.0


def test_infinite_edges_are_avoided():
    """An edge of cost +inf is never used when a finite route exists; if none exists InputError is raised."""
    base = lambda A, B: np.abs(A[:, None, 0] - B[None, :, 0])  # noqa: E731

    def cost(A, B):  # forbid landing on the configuration at 1.0
        C = base(A, B)
        C[:, B[:, 0] == 1.0] = np.inf
        return C

    layers = [np.array([[1.0], [4.0]])]
    res = shortest_layered_path(layers, np.array([0.0]), np.array([0.0]), cost)
    assert res.choice.tolist() == [1] and res.cost == 8.0
    with pytest.raises(InputError, match="layer 1"):
        shortest_layered_path([np.array([[4.0]]), np.array([[1.0]])], np.array([0.0]), None, cost)


def test_bad_input_raises():
    """Empty or ill-shaped layers (named by index), bad endpoints and bad cost blocks raise InputError."""
    cost = partial(pairwise_cost, "euclidean", **LIM)
    home = np.zeros(6)
    ok = np.zeros((3, 6))
    with pytest.raises(InputError, match="layer 2 is empty"):
        shortest_layered_path([ok, ok, np.zeros((0, 6)), ok], home, home, cost)
    with pytest.raises(InputError, match="layer 1"):
        shortest_layered_path([ok, np.zeros((3, 5))], home, home, cost)
    with pytest.raises(InputError, match="layer 0.*NaN"):
        shortest_layered_path([np.full((2, 6), np.nan)], home, home, cost)
    with pytest.raises(InputError, match="end"):
        shortest_layered_path([ok], home, np.zeros(5), cost)
    with pytest.raises(InputError, match="start"):
        shortest_layered_path([ok], np.zeros((2, 6)), None, cost)
    with pytest.raises(InputError, match="shape"):
        shortest_layered_path([ok, ok], home, None, lambda A, B: np.zeros((len(A), len(B) + 1)))
    with pytest.raises(InputError, match="NaN"):
        shortest_layered_path([ok, ok], home, None, lambda A, B: np.full((len(A), len(B)), np.nan))
