"""Construction and local search for Step 1: nearest neighbour, repeated nearest neighbour, and
best-improvement 2-opt + Or-opt over a dense distance matrix."""

from __future__ import annotations

import numpy as np

from .base import TourAnswer, TSPInstance

_TOL = 1e-12  # a local-search move must gain more than this to count as improving


def nearest_neighbour(d: np.ndarray, starts) -> np.ndarray:
    """Nearest-neighbour tours from each node in ``starts``, built side by side (rows of the result)."""
    starts = np.atleast_1d(np.asarray(starts, dtype=int))
    m, n = len(starts), len(d)
    tours = np.empty((m, n), dtype=int)
    tours[:, 0] = starts
    visited = np.zeros((m, n), dtype=bool)
    rows = np.arange(m)
    visited[rows, starts] = True
    for k in range(1, n):
        nxt = np.where(visited, np.inf, d[tours[:, k - 1]]).argmin(axis=1)
        tours[:, k] = nxt
        visited[rows, nxt] = True
    return tours


def _best_two_opt(d, t):
    """Best 2-opt move of cyclic tour ``t``: (gain delta, i, j) reversing t[i+1..j]."""
    n = len(t)
    a, b = t, np.roll(t, -1)
    ab = d[a, b]
    delta = d[a[:, None], a[None, :]] + d[b[:, None], b[None, :]] - ab[:, None] - ab[None, :]
    delta = np.triu(delta, 2)  # only j >= i + 2; zeros elsewhere never look improving
    delta[0, n - 1] = 0.0  # edges (t0,t1) and (t[n-1],t0) are adjacent: not a move
    i, j = np.unravel_index(int(np.argmin(delta)), delta.shape)
    return delta[i, j], int(i), int(j)


def _best_or_opt(d, t, seg_len):
    """Best Or-opt move: take the ``seg_len`` nodes from position s, reinsert (maybe reversed) after position
    k."""
    n = len(t)
    pos = np.arange(n)
    f, l_ = t, t[(pos + seg_len - 1) % n]
    p, q = t[(pos - 1) % n], t[(pos + seg_len) % n]
    removal_gain = d[p, f] + d[l_, q] - d[p, q]
    u, v = t, np.roll(t, -1)
    fwd = d[u[None, :], f[:, None]] + d[l_[:, None], v[None, :]]
    rev = d[u[None, :], l_[:, None]] + d[f[:, None], v[None, :]]
    delta = np.minimum(fwd, rev) - d[u, v][None, :] - removal_gain[:, None]
    delta[(pos[None, :] - pos[:, None] + 1) % n <= seg_len] = np.inf  # edge touches the segment
    s, k = np.unravel_index(int(np.argmin(delta)), delta.shape)
    return delta[s, k], int(s), int(k), bool(rev[s, k] < fwd[s, k])


def _apply_or_opt(t, seg_len, s, k, reverse):
    """Return the tour with the segment at s moved between positions k and k+1."""
    r = np.roll(t, -s)
    seg, rest = r[:seg_len], r[seg_len:]
    cut = (k - s) % len(t) - seg_len + 1
    return np.concatenate([rest[:cut], seg[::-1] if reverse else seg, rest[cut:]])


def local_search(d, t):
    """Apply the best 2-opt or Or-opt (segments of 1..3) move until none gains more than _TOL."""
    t = np.array(t, dtype=int)
    while True:
        g2, i, j = _best_two_opt(d, t)
        best_or = min(
            (_best_or_opt(d, t, L) + (L,) for L in (1, 2, 3) if L <= len(t) - 3),
            default=(np.inf,),
            key=lambda m: m[0],
        )
        if min(g2, best_or[0]) >= -_TOL:
            return t
        if g2 <= best_or[0]:
            t[i + 1 : j + 1] = t[i + 1 : j + 1][::-1].copy()
        else:
            _, s, k, rev, L = best_or
            t = _apply_or_opt(t, L, s, k, rev)


class TwoOpt:
    """Nearest neighbour from the start, improved by 2-opt and Or-opt until neither gains, then kicked
    (segment swaps kept when they shorten the tour). On points, moves come from neighbour lists — every
    other node up to the dense threshold, the 10 nearest above it (``neighbour_search``); on a matrix, the
    dense best-improvement search."""

    name = "two_opt"
    display_name = "2-opt"

    def solve(self, instance: TSPInstance, *, time_limit, seed) -> TourAnswer:
        if instance.points is None:
            d = instance.distances
            return TourAnswer(local_search(d, nearest_neighbour(d, instance.start)[0]))
        from .neighbour_search import DEFAULT_K, solve_tour

        k = instance.n - 1 if instance.dense else DEFAULT_K
        return TourAnswer(
            solve_tour(instance.points, instance.start, k=k, seed=seed, progress=not instance.dense)
        )


class RepeatedNearestNeighbour:
    """Repeated nearest neighbour: a nearest-neighbour tour from every node (at most 1,000 of them, drawn
    with the seed, on many points), keep the shortest."""

    name = "rnn"
    display_name = "RNN"

    def solve(self, instance: TSPInstance, *, time_limit, seed) -> TourAnswer:
        if instance.points is None:
            d = instance.distances
            tours = nearest_neighbour(d, np.arange(len(d)))
            costs = d[tours, np.roll(tours, -1, axis=1)].sum(axis=1)
            return TourAnswer(tours[int(np.argmin(costs))])
        from .neighbour_search import repeated_nearest_neighbour

        return TourAnswer(
            repeated_nearest_neighbour(
                instance.points, max_starts=1000, seed=seed, progress=not instance.dense
            )
        )
