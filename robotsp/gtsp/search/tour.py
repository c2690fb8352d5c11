"""The search kernel's state and its tour kernels: the pool's read-only view, a tour (order, configurations
and leg costs), the work queue, the counters the kernels update, and the moves of tour positions.

Ids: 0 is home (a layer of one configuration), target t is id t + 1. Helpers called in the inner loops are
branch-free (selects, discarded writes to a scratch slot): numba keeps the reference counting of array
arguments around calls whose bodies branch, and that costs more than the work. For the same reason no array
is read inside an ``and`` / ``or``."""

from __future__ import annotations

import enum
from typing import NamedTuple

import numba
import numpy as np

from ...tsp.tour_kernels import queue_pop, queue_push, reverse_range

jit = numba.njit(cache=True, nogil=True)
inline = numba.njit(cache=True, nogil=True, inline="always")
# A constant flag (True) is typed as a literal, and the callee compiled once per value: the kernels pass
# np.bool_(True) instead, a run-time bool (tests/test_structure.py holds them to it).


class PoolView(NamedTuple):
    """The pooled edge costs as the kernel reads them. An unordered pair a < b is one (m_a, m_b) row-major
    block of ``pool``; directed pairs are listed in CSR form sorted by neighbour."""

    m: np.ndarray  # layer size per id
    nb_ptr: np.ndarray  # CSR row pointers of the directed pooled pairs
    nb_idx: np.ndarray  # their neighbours
    nb_off: np.ndarray  # offset of each pair's block in pool
    nb_lb: np.ndarray  # each pair's smallest cost
    pool: np.ndarray  # all blocks
    cand_ptr: np.ndarray  # CSR row pointers of each id's candidate neighbours
    cand_idx: np.ndarray  # candidates, smallest lower bound first; a target's list ends with home
    dense: np.ndarray  # id x id -> pair entry, or -1 if not pooled


class TourState(NamedTuple):
    """A tour: ids by position (home at 0), its inverse, configuration per id, and the cost of the leg from
    each position to the next."""

    tour: np.ndarray
    pos: np.ndarray
    cfg: np.ndarray
    leg: np.ndarray


class Queue(NamedTuple):
    """Targets to examine: a circular buffer, in-queue flags and [head, count]."""

    buf: np.ndarray
    inq: np.ndarray
    state: np.ndarray


class Count(enum.IntEnum):
    """Indices into the int64 counter array the kernels update."""

    TWO_OPT = 0
    OR_OPT = 1
    SWAP = 2
    BRIDGE = 3
    MODE = 4
    CLUSTER = 5
    ROUNDS = 6
    WALKED = 7
    IMPROVED = 8
    NOKICK = 9
    EVALS = 10
    DP = 11
    EVENTS = 12
    ERROR = 13


N_COUNTS = len(Count)


def new_tour(ids: np.ndarray, cfg: np.ndarray) -> TourState:
    """A tour visiting ``ids`` (home first) with configurations ``cfg`` per id; leg costs still zero."""
    return TourState(ids.copy(), np.argsort(ids).astype(np.int64), cfg, np.zeros(len(ids)))


def new_queue(n1: int) -> Queue:
    return Queue(np.zeros(n1 + 1, np.int64), np.zeros(n1, np.bool_), np.zeros(2, np.int64))


@inline
def find(P, a, b):
    """Entry of the directed pooled pair a -> b, or -1 if the pair is not pooled."""
    return P.dense[a, b]


@inline
def block_cost(pool, m, off, a, i, b, j):
    """Cost from configuration i of a to configuration j of b, in the block at ``off``."""
    return pool[off + (i * m[b] + j if a < b else j * m[a] + i)]


@inline
def edge(P, a, i, b, j):
    """Cost from configuration i of a to configuration j of b; inf if the pair is not pooled."""
    e = find(P, a, b)
    c = block_cost(P.pool, P.m, P.nb_off[max(e, 0)], a, i, b, j)
    return c if e >= 0 else np.inf


@inline
def nxt(p, n1):
    return p + 1 if p + 1 < n1 else 0


@inline
def prv(p, n1):
    return p - 1 if p > 0 else n1 - 1


@jit
def tour_cost(P, S):
    """Closed-tour cost of a tour, summed from the pool (inf if a leg is not pooled)."""
    tour, cfg = S.tour, S.cfg
    n1 = len(tour)
    total = 0.0
    for k in range(n1):
        a, b = tour[k], tour[nxt(k, n1)]
        total += edge(P, a, cfg[a], b, cfg[b])
    return total


@inline
def refresh(P, S, k):
    """Recompute the cost of the leg from position k to the next."""
    tour, cfg, E = S.tour, S.cfg, S.leg
    a, b = tour[k], tour[nxt(k, len(tour))]
    E[k] = edge(P, a, cfg[a], b, cfg[b])


@jit
def refresh_all(P, S):
    for k in range(len(S.tour)):
        refresh(P, S, k)


@jit
def set_tour(P, S, fs, ids):
    """The current tour visits ``ids`` in this order (home first), configurations kept."""
    tour, pos = S.tour, S.pos
    for k in range(len(ids)):
        tour[k] = ids[k]
        pos[ids[k]] = k
    refresh_all(P, S)
    fs[0] = tour_cost(P, S)


@jit
def copy_state(src, dst):
    for i in range(len(src.tour)):  # loops, not slice assignment: numba compiles these in a fraction
        dst.tour[i] = src.tour[i]
        dst.pos[i] = src.pos[i]
        dst.cfg[i] = src.cfg[i]
    for i in range(len(src.leg)):
        dst.leg[i] = src.leg[i]


@jit
def reverse(S, lo, hi):
    """Reverse tour[lo..hi] and the leg costs inside it (the legs at its two ends are left stale)."""
    E = S.leg
    a, b = lo, hi - 1
    while a < b:
        E[a], E[b] = E[b], E[a]
        a += 1
        b -= 1
    reverse_range(S.tour, S.pos, lo, hi - lo + 1)


@jit
def reverse_path(S, u, w):
    """Reverse the cyclic path of positions u .. w (forward) as a cycle, never moving home (position 0):
    a path through home is done by reversing its complement."""
    n1 = len(S.tour)
    if u <= w and u >= 1:
        reverse(S, u, w)
    elif u <= w:
        reverse(S, w + 1, n1 - 1)
    else:
        reverse(S, w + 1, u - 1)


@jit
def rotate(S, lo, mid, hi):
    """tour[lo..hi] becomes tour[mid..hi] followed by tour[lo..mid-1]."""
    reverse(S, lo, mid - 1)
    reverse(S, mid, hi)
    reverse(S, lo, hi)


@jit
def move_segment(S, p, L, x, rev):
    """Move the segment at positions p..p+L-1 (no home) to just after position x (outside it)."""
    e = p + L - 1
    if x > e:
        rotate(S, p, e + 1, x)
        if rev:
            reverse(S, x - L + 1, x)
    else:
        rotate(S, x + 1, p, e)
        if rev:
            reverse(S, x + 1, x + L)


@inline
def push(Q, x):
    """Queue target x (home never is)."""
    if x == 0:
        return
    queue_push(Q.buf, Q.inq, Q.state, x)


@inline
def pop(Q):
    return queue_pop(Q.buf, Q.inq, Q.state)


@jit
def clear_queue(Q):
    while Q.state[1] > 0:
        pop(Q)


@jit
def push_all(S, Q):
    tour = S.tour
    for k in range(1, len(tour)):
        push(Q, tour[k])


@jit
def verify(P, S, fs, counters, tol):
    """Debug check: tour and pos are inverse permutations with home at 0, configurations are in range, the
    leg costs are current and the running cost equals the cost summed from scratch; else an error."""
    m = P.m
    tour, pos, cfg, E = S.tour, S.pos, S.cfg, S.leg
    n1 = len(tour)
    ok = tour[0] == 0
    for k in range(n1):
        x = tour[k]
        if x < 0 or x >= n1:
            ok = False
            continue
        c = cfg[x]
        if pos[x] != k or c < 0 or c >= m[x]:
            ok = False
    for k in range(n1):
        a, b = tour[k], tour[nxt(k, n1)]
        if E[k] != edge(P, a, cfg[a], b, cfg[b]):
            ok = False
    c = tour_cost(P, S)
    if not abs(c - fs[0]) <= tol * (1.0 + abs(c)):
        ok = False
    if not ok:
        counters[Count.ERROR] += 1
