"""Benchmark: CPU time of each metric over every edge of a 245-layer graph, and of Step 2's DP with it,
next to the paper's metric CPU times at 245 holes."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from functools import partial

import numpy as np

from .. import paper
from ..metrics import METRICS, pairwise_cost
from ..robot_registry import PAPER_ACCELERATION, PAPER_VELOCITY
from ..sequence import shortest_layered_path

VELOCITY = np.array(PAPER_VELOCITY)
ACCELERATION = np.array(PAPER_ACCELERATION)
#: Suárez-Ruiz et al. 2018, metric CPU time at 245 holes (s).
PAPER_SECONDS = paper.metrics().query("n == 245").set_index("metric")["cpu_time"].to_dict()


def synthetic_layers(n_layers: int = 245, mean_size: int = 29, d: int = 6, seed: int = 0) -> list[np.ndarray]:
    """Seeded random layers of about ``mean_size`` configurations in [-pi, pi]^d (sizes mean_size +- 5)."""
    rng = np.random.default_rng(seed)
    sizes = rng.integers(mean_size - 5, mean_size + 6, n_layers)
    return [rng.uniform(-np.pi, np.pi, (int(m), d)) for m in sizes]


def panel_layers():
    """The real 245-hole π/4 layers of the default robot in RoboTSP's two_opt visiting order, its home and
    joint weights."""
    from ..problem import make_problem
    from ..tasks import airbus_panel
    from ..tsp import solve_tsp

    problem = make_problem(airbus_panel(), step_size=np.pi / 4)
    rows = np.asarray(solve_tsp(problem.task_points(), solver="two_opt").tour[1:]) - 1
    return [problem.layers.layer(i) for i in rows], problem.home, problem.robot.joint_weights


def _best_cpu(fn: Callable[[], object], repeats: int) -> float:
    """Smallest process_time of ``repeats`` calls."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def run(
    layers: Sequence[np.ndarray] | None = None,
    home: np.ndarray | None = None,
    *,
    velocity=VELOCITY,
    acceleration=ACCELERATION,
    weights=None,
    repeats: int = 5,
) -> list[str]:
    """Time every registered metric over all edges home -> L0 -> ... -> L_{n-1} -> home, and the DP with it.

    ``layers``/``home``/``weights`` default to the real 245-hole π/4 panel graph of the default robot
    (``panel_layers``)."""
    if layers is None:
        layers, home, weights = panel_layers()
    layers = [np.asarray(L, dtype=float) for L in layers]
    d = layers[0].shape[1]
    home = np.zeros(d) if home is None else np.asarray(home, dtype=float)
    weights = np.ones(d) if weights is None else weights
    groups = [home[None]] + list(layers) + [home[None]]
    n_edges = sum(len(a) * len(b) for a, b in zip(groups, groups[1:]))
    n = len(layers)
    lines = [f"layered graph: {n} layers, {sum(map(len, layers))} configurations, {n_edges} edges"]
    for name in METRICS.names():
        cost = partial(pairwise_cost, name, velocity=velocity, acceleration=acceleration, weights=weights)
        t_metric = _best_cpu(partial(lambda c: [c(a, b) for a, b in zip(groups, groups[1:])], cost), repeats)
        t_dp = _best_cpu(partial(shortest_layered_path, layers, home, home, cost), repeats)
        path = shortest_layered_path(layers, home, home, cost)
        paper = f" (paper {PAPER_SECONDS[name]:g} s)" if name in PAPER_SECONDS else ""
        lines.append(f"metric {name}: all {n}-layer edges in {t_metric:.3f} s{paper}")
        lines.append(
            f"step 2 DP with {name} (edge costs included): {t_dp:.3f} s, optimal cost {path.cost:.4f}"
        )
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
