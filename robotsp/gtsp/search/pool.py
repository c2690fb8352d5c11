"""The pool of edge costs the search may use: the cost blocks of candidate pairs of targets (each target's
nearest neighbours, home with every target, the legs of every tour taken), computed once by whole-layer
metric calls and grown on demand, and the kernel's read-only view of them."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.spatial import cKDTree

from ...errors import InputError
from .tour import PoolView

CostFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


class Pool:
    """Edge-cost blocks of pairs of target ids (0 home, t+1 target t), grown on demand."""

    def __init__(self, nodes: list[np.ndarray], cost: CostFn, neighbours: int):
        self.nodes, self.cost, self.neighbours = nodes, cost, neighbours
        self.n1 = len(nodes)
        self.m = np.array([len(x) for x in nodes], np.int64)
        self.keys = np.zeros(0, np.int64)  # a * n1 + b for a < b, sorted
        self.offs = np.zeros(0, np.int64)
        self.lb = np.zeros(0)
        self.data = np.empty(0)
        self.used = 0

    def add(self, pairs: np.ndarray) -> bool:
        """Pool the (p, 2) id pairs not pooled yet (one metric call per id); True if there were any."""
        n1, m = self.n1, self.m
        lo, hi = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
        key = np.unique(lo[lo != hi] * n1 + hi[lo != hi])
        key = key[~np.isin(key, self.keys)]
        if not len(key):
            return False
        a_ids, b_ids = key // n1, key % n1
        offs = self.used + np.concatenate([[0], np.cumsum(m[a_ids] * m[b_ids])])
        if offs[-1] > len(self.data):
            grown = np.empty(max(int(offs[-1]), 2 * len(self.data)))
            grown[: self.used] = self.data[: self.used]
            self.data = grown
        lb = np.empty(len(key))
        starts = np.searchsorted(a_ids, np.arange(n1 + 1))
        for a in np.unique(a_ids):
            s, e = starts[a], starts[a + 1]
            bs = b_ids[s:e]
            C = np.asarray(self.cost(self.nodes[a], np.vstack([self.nodes[b] for b in bs])), float)
            if C.shape != (m[a], int(m[bs].sum())):
                raise InputError(f"cost returned shape {C.shape}, expected {(int(m[a]), int(m[bs].sum()))}")
            if np.isnan(C).any() or (C < 0).any():
                raise InputError("cost returned NaN or negative edge costs")
            col = np.concatenate([[0], np.cumsum(m[bs])])
            for q in range(e - s):
                block = C[:, col[q] : col[q + 1]]
                self.data[offs[s + q] : offs[s + q + 1]] = block.ravel()
                lb[s + q] = block.min()
        self.used = int(offs[-1])
        o = np.argsort(np.concatenate([self.keys, key]), kind="stable")
        self.keys = np.concatenate([self.keys, key])[o]
        self.offs = np.concatenate([self.offs, offs[:-1]])[o]
        self.lb = np.concatenate([self.lb, lb])[o]
        return True

    def view(self) -> PoolView:
        n1 = self.n1
        a_ids, b_ids = self.keys // n1, self.keys % n1
        src, dst = np.concatenate([a_ids, b_ids]), np.concatenate([b_ids, a_ids])
        eoff, elb = np.concatenate([self.offs, self.offs]), np.concatenate([self.lb, self.lb])
        o = np.lexsort((dst, src))
        src, dst, eoff, elb = src[o], dst[o], eoff[o], elb[o]
        nb_ptr = np.searchsorted(src, np.arange(n1 + 1)).astype(np.int64)
        # candidates: smallest lower bound first; a target's list leaves home out of the ranking and ends
        # with it, so that moving home is a move like any other
        to_home = (dst == 0) & (src > 0)
        o = np.lexsort((dst, np.where(to_home, np.inf, elb), src))
        rank = np.arange(len(o)) - nb_ptr[src[o]]
        sel = o[(rank < self.neighbours) | to_home[o]]
        cand_ptr = np.searchsorted(src[sel], np.arange(n1 + 1)).astype(np.int64)
        dense = np.full((n1, n1), -1, np.int32)
        dense[src, dst] = np.arange(len(src))
        return PoolView(
            m=self.m,
            nb_ptr=nb_ptr,
            nb_idx=dst.astype(np.int64),
            nb_off=eoff.astype(np.int64),
            nb_lb=elb,
            pool=self.data,
            cand_ptr=cand_ptr,
            cand_idx=dst[sel].astype(np.int64),
            dense=dense,
        )


def neighbour_pairs(points: np.ndarray | None, Q: np.ndarray, cost: CostFn, k: int) -> np.ndarray:
    """(p, 2) target pairs: each target with its k nearest others, by task-space distance between
    ``points`` or, without points, by ``cost`` between the start configurations Q (in row chunks)."""
    n = len(Q)
    k = min(k, n - 1)
    if k <= 0:
        return np.zeros((0, 2), np.int64)
    if points is not None:
        _, idx = cKDTree(points).query(points, k=k + 1)
        nbrs = idx[:, 1:]
    else:
        nbrs = np.empty((n, k), np.int64)
        rows = max(1, (1 << 20) // n)
        for s in range(0, n, rows):
            D = np.asarray(cost(Q[s : s + rows], Q), float)
            D[np.arange(len(D)), np.arange(s, s + len(D))] = np.inf
            nbrs[s : s + rows] = np.argpartition(D, k - 1, axis=1)[:, :k]
    return np.column_stack([np.repeat(np.arange(n), k), nbrs.ravel()])


def check_symmetric(cost: CostFn, A: np.ndarray, B: np.ndarray) -> None:
    ab, ba = np.asarray(cost(A, B), float), np.asarray(cost(B, A), float)
    if ab.shape != ba.T.shape or not np.allclose(ab, ba.T, rtol=1e-12, atol=0.0):
        raise InputError("cost must be symmetric, cost(A, B) == cost(B, A).T; the search relies on it")
