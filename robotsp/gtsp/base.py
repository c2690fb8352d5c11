"""The GTSP contract: every configuration of every target is a node, home is node 0 and its own cluster,
target i is cluster i+1; a tour visits one node per cluster, home → … → home."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Protocol

import numpy as np

from ..errors import InputError, SolverError
from ..sequence import check_layers, shortest_layered_path

CostFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


class GTSPAnswerError(SolverError):
    """A solver's answer is not a valid RTSP tour (a target missed, repeated, or a foreign configuration)."""


@dataclass(frozen=True, eq=False)
class GTSPInstance:
    """The RTSP as a GTSP: per-target layers of configurations, home, the edge-cost function, and the
    full (N, N) cost matrix over home (node 0) and every configuration with each node's cluster id."""

    layers: tuple[np.ndarray, ...]
    home: np.ndarray
    cost: CostFn
    D: np.ndarray
    cluster: np.ndarray

    @cached_property
    def members(self) -> list[np.ndarray]:
        """Node indices of each cluster 0..K-1."""
        return cluster_members(self.cluster)

    @property
    def num_nodes(self) -> int:
        """N: home and every configuration."""
        return len(self.cluster)

    @property
    def num_clusters(self) -> int:
        """K: home's cluster 0 and one per target."""
        return int(self.cluster.max()) + 1

    @property
    def offsets(self) -> np.ndarray:
        """offsets[t]: the first node of target t (cluster t+1)."""
        return np.cumsum(np.bincount(self.cluster))[:-1]


@dataclass(frozen=True)
class GTSPAnswer:
    """What a solver returns: GTSP node sequence (home first) or None, proven optimality, whether the limit
    stopped it, and solver-specific details."""

    nodes: np.ndarray | None
    optimal: bool = False
    stopped_by_limit: bool = False
    info: dict = field(default_factory=dict)


class GTSPSolver(Protocol):
    """A GTSP solver: a tour over ``instance`` within ``time_limit`` wall-clock seconds, at an effort level
    ("low" / "medium" / "high" or an int, solver-specific), reproducible for a given ``seed``."""

    name: str
    display_name: str

    def solve(
        self, instance: GTSPInstance, *, time_limit: float, seed: int, effort, progress: bool
    ) -> GTSPAnswer: ...


@dataclass(frozen=True)
class GTSPResult:
    """One GTSP answer: visiting order and configuration choice per target, with its recomputed cost."""

    order: np.ndarray  # (n,) target indices (into layers) in visiting order, home excluded
    choice: np.ndarray  # (n,) configuration index within layers[order[k]], aligned with order
    cost: float  # closed tour cost home -> order -> home, recomputed from the cost function
    optimal: bool  # proven optimal (exact solver only)
    stopped_by_limit: bool  # the time limit ended the run; lkh killed: order empty, cost inf
    solver: str
    cpu_time: float  # seconds: this process + reaped child processes (see info["cpu_time_kind"])
    info: dict = field(default_factory=dict)


def build_gtsp(
    layers: Sequence[np.ndarray], home: np.ndarray, cost: Callable
) -> tuple[np.ndarray, np.ndarray]:
    """Full (N, N) cost matrix over home (node 0) and every configuration, and each node's cluster id.

    Nodes are home, then layer 0's rows, layer 1's rows, ...; home is cluster 0, target i cluster i+1.
    """
    home = np.asarray(home, dtype=float).reshape(-1)
    d = home.size
    mats = check_layers(layers, d)
    P = np.vstack([home[None, :], *mats])
    N = P.shape[0]
    D = np.asarray(cost(P, P), dtype=float)
    if D.shape != (N, N):
        raise InputError(f"cost function returned shape {D.shape}, expected ({N}, {N})")
    if np.isnan(D).any() or (D < 0).any():
        raise InputError("cost function returned NaN or negative edge costs")
    cluster = np.repeat(np.arange(len(mats) + 1), [1] + [L.shape[0] for L in mats])
    return D, cluster


def cluster_members(cluster: np.ndarray) -> list[np.ndarray]:
    """Node indices of each cluster 0..K-1."""
    order = np.argsort(cluster, kind="stable")
    counts = np.bincount(cluster)
    return np.split(order, np.cumsum(counts)[:-1])


def effort_level(effort, table: dict) -> str | int:
    """A named effort level of ``table`` (default "medium"), or a positive int."""
    if effort is None:
        return "medium"
    if isinstance(effort, str):
        if effort not in table:
            raise InputError(
                f"unknown effort {effort!r}; choose one of: {', '.join(table)} or a positive int"
            )
        return effort
    if isinstance(effort, (int, np.integer)) and not isinstance(effort, bool) and effort > 0:
        return int(effort)
    raise InputError(f"effort must be one of {', '.join(table)} or a positive int, got {effort!r}")


def finite_costs(D: np.ndarray) -> tuple[np.ndarray, int]:
    """D with infinite edges replaced by 10 * (largest finite edge) + 1 (penalised, not forbidden)."""
    inf = ~np.isfinite(D)
    if not inf.any():
        return D, 0
    fin = D[~inf]
    D = D.copy()
    D[inf] = 10.0 * (fin.max() if fin.size else 1.0) + 1.0
    return D, int(inf.sum())


def best_nodes_for_order(instance: GTSPInstance, order) -> np.ndarray:
    """GTSP nodes (home first) of the best configuration per target for a fixed target order: Step 2."""
    order = np.asarray(order, dtype=int)
    best = shortest_layered_path(
        [instance.layers[t] for t in order], instance.home, instance.home, instance.cost
    )
    return np.concatenate([[0], instance.offsets[order] + best.choice]).astype(np.int64)
