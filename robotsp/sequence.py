"""Step 2 of RoboTSP: with the target order fixed, pick one configuration per target by an exact
shortest path through the layered graph start -> layer 0 -> ... -> layer n-1 -> end."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .errors import InputError

CostFn = Callable[[np.ndarray, np.ndarray], np.ndarray]
#: edge overrides of one block: (rows into the earlier layer, columns into the later one, new costs)
Overrides = tuple[np.ndarray, np.ndarray, np.ndarray]


def closed_path_cost(home: np.ndarray, Q: np.ndarray, cost: CostFn) -> float:
    """The cost of home -> Q[0] -> ... -> Q[-1] -> home, one ``cost`` call per leg."""
    home = np.asarray(home, float).reshape(1, -1)
    P = np.vstack([home, np.asarray(Q, float).reshape(-1, home.shape[1]), home])
    legs = (np.asarray(cost(P[k : k + 1], P[k + 1 : k + 2]), float)[0, 0] for k in range(len(P) - 1))
    return float(sum(legs))


class BlockedError(InputError):
    """No finite-cost path reaches a layer (``layer`` = n for the end): every edge into it is blocked."""

    def __init__(self, message: str, layer: int):
        super().__init__(message)
        self.layer = layer


@dataclass(frozen=True)
class LayeredPath:
    """The optimal choice of one configuration per layer, with its total and per-edge costs."""

    choice: np.ndarray  # (n,) int: index of the chosen configuration in each layer
    cost: float  # total cost start -> ... -> end
    leg_costs: np.ndarray  # (n+1,) start->L0, L0->L1, ..., L_{n-1}->end; (n,) for an open path


def _endpoint(q, name: str, d: int | None) -> np.ndarray:
    """A single configuration (d,) or (1, d) as a finite (1, d) array."""
    q = np.asarray(q, dtype=float)
    if q.ndim == 1:
        q = q[None, :]
    if q.ndim != 2 or q.shape[0] != 1 or (d is not None and q.shape[1] != d):
        want = f"({d},)" if d is not None else "(joints,)"
        raise InputError(f"{name} must be one configuration of shape {want}, got shape {np.shape(q)}")
    if not np.isfinite(q).all():
        raise InputError(f"{name} contains NaN or infinite values")
    return q


def _block(cost: CostFn, A: np.ndarray, B: np.ndarray, what: str, override: Overrides | None) -> np.ndarray:
    """cost(A, B), with ``override``'s entries replaced, checked to be a (len(A), len(B)) array of finite
    or +inf (forbidden edge) values."""
    C = np.asarray(cost(A, B), dtype=float)
    if C.shape != (len(A), len(B)):
        raise InputError(f"cost for {what} returned shape {C.shape}, expected {(len(A), len(B))}")
    if override is not None:
        C = C.copy()
        C[np.asarray(override[0], dtype=np.intp), np.asarray(override[1], dtype=np.intp)] = override[2]
    if np.isnan(C).any() or (C == -np.inf).any():
        raise InputError(f"cost for {what} contains NaN or -inf")
    return C


def check_layers(layers: Sequence[np.ndarray], d: int) -> list[np.ndarray]:
    """The layers as float (m_i, d) arrays; InputError naming the first empty, misshapen or non-finite one."""
    arrays = []
    for i, L in enumerate(layers):
        L = np.asarray(L, dtype=float)
        if L.ndim != 2 or L.shape[1] != d:
            raise InputError(f"layer {i} must be an (m, {d}) array of configurations, got shape {L.shape}")
        if L.shape[0] == 0:
            raise InputError(f"layer {i} is empty: it has no candidate configuration")
        if not np.isfinite(L).all():
            raise InputError(f"layer {i} contains NaN or infinite values")
        arrays.append(L)
    return arrays


#: layers from which the DP shows a progress bar (unless asked not to)
PROGRESS_FROM = 5000


def shortest_layered_path(
    layers: Sequence[np.ndarray],
    start: np.ndarray,
    end: np.ndarray | None,
    cost: CostFn,
    *,
    progress=None,
    overrides: Mapping[int, Overrides] | None = None,
) -> LayeredPath:
    """Exact min-cost path start -> one configuration of each layer in order -> end (None: open path).

    Dynamic programming over consecutive layers: the running best-cost vector is min-plus multiplied
    with each (m_i, m_{i+1}) block from ``cost``, keeping argmin back-pointers; O(sum m_i * m_{i+1}).
    ``overrides[i]`` replaces entries of block i (0: start -> layer 0, n: layer n-1 -> end), e.g. by a
    planned duration or +inf for a pair the planner could not connect. Edges of cost +inf are absent.
    """
    overrides = overrides or {}
    start = _endpoint(start, "start", None)
    d = start.shape[1]
    arrays = check_layers(layers, d)
    end = None if end is None else _endpoint(end, "end", d)

    n = len(arrays)
    best = np.zeros(1)  # best cost to reach each node of the previous layer (start: one node)
    prev = start
    back: list[np.ndarray] = []  # back[i][j]: node of layer i-1 (or start) on the best path to (i, j)
    into: list[np.ndarray] = []  # into[i][j]: cost of that best incoming edge
    from tqdm.auto import tqdm

    show = progress if progress is not None else n >= PROGRESS_FROM
    for i, L in enumerate(tqdm(arrays, desc="Step 2 (DP)", unit="layer", disable=not show, leave=False)):
        what = "start -> layer 0" if i == 0 else f"layer {i - 1} -> layer {i}"
        C = _block(cost, prev, L, what, overrides.get(i))
        total = best[:, None] + C
        bp = np.argmin(total, axis=0)
        cols = np.arange(L.shape[0])
        best = total[bp, cols]
        if not np.isfinite(best).any():
            raise BlockedError(f"no finite-cost path reaches layer {i}: every edge into it is blocked", i)
        back.append(bp)
        into.append(C[bp, cols])
        prev = L

    legs_tail: list[float] = []
    if end is not None:
        what = "start -> end" if n == 0 else f"layer {n - 1} -> end"
        C_end = _block(cost, prev, end, what, overrides.get(n))[:, 0]
        total = best + C_end
        j = int(np.argmin(total))
        if not np.isfinite(total[j]):
            raise BlockedError("no finite-cost path reaches end: every edge into it is blocked", n)
        legs_tail.append(float(C_end[j]))
        path_cost = float(total[j])
    else:
        j = int(np.argmin(best))
        path_cost = float(best[j])

    choice = np.empty(n, dtype=np.intp)
    for i in range(n - 1, -1, -1):
        choice[i] = j
        j = int(back[i][j])
    legs = np.array([into[i][choice[i]] for i in range(n)] + legs_tail, dtype=float)
    return LayeredPath(choice=choice, cost=path_cost, leg_costs=legs)
