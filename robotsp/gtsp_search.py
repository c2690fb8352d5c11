"""RoboTSP+: a local search on the GTSP itself, started from the RoboTSP solution.

Moves (2-opt, Or-opt of 1–3 targets in either direction, swap) come from neighbour lists and are costed in
the problem's C-space metric with the configurations of the targets they touch re-chosen (a small layered
shortest path between fixed neighbours); they alternate with the exact configuration choice for the whole
order (Step 2's dynamic programme, "cluster optimisation", Karapetyan & Gutin 2012). An iterated local search
perturbs the best tour by double bridges and by configuration kicks (a stretch of the tour forced into
another arm configuration, then re-optimised), and now and then re-orders the tour for its configurations
by a C-space TSP (LKH), which lets whole regions of targets change arm configuration together.

The metric is only called on whole layer pairs: the edge costs of the candidate pairs of targets (each
target's nearest neighbours, home with every target, the legs of every tour taken) are computed once into a
pool, and a move may only create legs between pooled pairs. The search itself is a numba kernel.
"""

from __future__ import annotations

import enum
import time
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numba
import numpy as np
from scipy.spatial import cKDTree

from .errors import InputError, SolverError
from .sequence import check_layers, shortest_layered_path
from .tsp import solve_tsp

if TYPE_CHECKING:
    pass

__all__ = ["ALL_MOVES", "Move", "SearchResult", "improve", "tour_cost", "warm_up"]

CostFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


class Move(enum.IntFlag):
    """The local-search move types (flags, so that a search can be restricted to some of them)."""

    TWO_OPT = 1
    OR_OPT = 2
    SWAP = 4


ALL_MOVES = Move.TWO_OPT | Move.OR_OPT | Move.SWAP

#: the pool holds each target's POOL_FACTOR * neighbours nearest targets (and home, and the tours' legs),
#: fewer (down to 4) where that would exceed POOL_ENTRIES edge costs (large layers: fine discretisations)
POOL_FACTOR = 2
POOL_ENTRIES = 8_000_000
#: share of the rounds that start with a configuration kick instead of a double bridge
MODE_KICK_SHARE = 0.2
#: a configuration kick forces a stretch of up to this many targets
MODE_KICK_SPAN = 25
#: a round's tour is walked on from if within this fraction of the best cost, else the best is restored
SLACK = 0.01
#: a C-space TSP (LKH) every max(10, EVENT_RATE * n^2) rounds, for up to EVENT_MAX_TARGETS targets
EVENT_RATE = 0.002
EVENT_MAX_TARGETS = 1000
#: the kernel indexes pairs of targets through a dense (n+1)^2 table of int32
MAX_TARGETS = 4095
# CPU seconds per target^2 of an LKH event, as a first guess (measured: 0.2 s at 245 targets)
_EVENT_GUESS = 4e-6
#: a move must gain more than this fraction of the start cost to be applied
_REL_EPS = 1e-12

# kernel counters (indices into the int64 array the kernel updates)
(
    _C_TWO_OPT,
    _C_OR_OPT,
    _C_SWAP,
    _C_BRIDGE,
    _C_MODE,
    _C_CLUSTER,
    _C_ROUNDS,
    _C_WALKED,
    _C_IMPROVED,
    _C_NOKICK,
    _C_EVALS,
    _C_DP,
    _C_EVENTS,
    _C_ERROR,
) = range(14)
_NCOUNT = 16
_MAXF = 8  # a move frees at most 6 targets; slots 6 and 7 take the helpers' discarded writes
_SCRATCH = 7
_GAIN = 8  # mask bit: the gain criterion on candidate lists


@dataclass(frozen=True)
class SearchResult:
    """A GTSP tour found by ``improve``: targets 0..n-1 in visiting order, the chosen index into each
    target's layer (aligned with ``order``), its closed-tour cost home -> ... -> home, and statistics."""

    order: np.ndarray
    choice: np.ndarray
    cost: float
    start_cost: float
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        order, choice = np.asarray(self.order), np.asarray(self.choice)
        n = len(order)
        if order.ndim != 1 or choice.shape != (n,):
            raise SolverError(f"SearchResult: order/choice shapes {order.shape}/{choice.shape} differ")
        if not np.array_equal(np.sort(order), np.arange(n)):
            raise SolverError("SearchResult: order is not a permutation of the targets")
        if (choice < 0).any():
            raise SolverError("SearchResult: negative configuration index")
        if not (np.isfinite(self.cost) and self.cost >= 0):
            raise SolverError(f"SearchResult: cost {self.cost!r} is not a finite non-negative number")


# ---------------------------------------------------------------------------------------------- kernel
# Ids: 0 is home (a layer of one configuration), target t is id t + 1.
# P (pool, read-only): m (layer size per id), nb_ptr/nb_idx (CSR of directed pooled pairs, sorted by
#   neighbour), nb_off (offset of the pair's block; an unordered pair a < b is one (m_a, m_b) row-major
#   block), nb_lb (the block's smallest cost), pool (all blocks), cand_ptr/cand_idx (each id's candidate
#   neighbours, smallest lower bound first; a target's list ends with home), dense (id x id -> entry or -1).
# S (a tour): tour (ids by position, home at 0), pos (its inverse), cfg (configuration per id), E (cost of
#   the leg from each position to the next). B is the best tour, in the same layout.
# W (one move): Fid/Fp/Fn/Fc (the freed targets, their new neighbours, their new configurations), v, v2,
#   back (layered shortest path), run/runk (one run of consecutive freed targets), wi[0] (how many are
#   freed), mark (F index + 1 per id, 0 if not freed).
# Q (queue of targets to examine): buffer, in-queue flags, [head, tail, length].
# D (whole-tour DP): v, v2, back, new configurations, hold (configuration a kick holds per id, or -1).
# fs = [current cost, best cost]; rs: the random stream; counters.
#
# Helpers called in the inner loops are branch-free (selects, discarded writes to a scratch slot): numba
# keeps the reference counting of array arguments around calls whose bodies branch, and that costs more than
# the work. For the same reason no array is read inside an ``and`` / ``or``.

_jit = numba.njit(cache=True, nogil=True)
_inline = numba.njit(cache=True, nogil=True, inline="always")


@_inline
def _find(P, a, b):
    """Entry of the directed pooled pair a -> b, or -1 if the pair is not pooled."""
    return P[8][a, b]


@_inline
def _ec(pool, m, off, a, i, b, j):
    """Cost from configuration i of a to configuration j of b, in the block at ``off``."""
    return pool[off + (i * m[b] + j if a < b else j * m[a] + i)]


@_inline
def _edge(P, a, i, b, j):
    """Cost from configuration i of a to configuration j of b; inf if the pair is not pooled."""
    e = _find(P, a, b)
    c = _ec(P[5], P[0], P[3][max(e, 0)], a, i, b, j)
    return c if e >= 0 else np.inf


@_inline
def _nxt(p, n1):
    return p + 1 if p + 1 < n1 else 0


@_inline
def _prv(p, n1):
    return p - 1 if p > 0 else n1 - 1


@_jit
def _tour_cost(P, S):
    """Closed-tour cost of a tour, summed from the pool (inf if a leg is not pooled)."""
    tour, cfg = S[0], S[2]
    n1 = len(tour)
    total = 0.0
    for k in range(n1):
        a, b = tour[k], tour[_nxt(k, n1)]
        total += _edge(P, a, cfg[a], b, cfg[b])
    return total


@_inline
def _refresh(P, S, k):
    """Recompute E[k], the cost of the leg from position k to the next."""
    tour, cfg, E = S[0], S[2], S[3]
    a, b = tour[k], tour[_nxt(k, len(tour))]
    E[k] = _edge(P, a, cfg[a], b, cfg[b])


@_jit
def _refresh_all(P, S):
    for k in range(len(S[0])):
        _refresh(P, S, k)


@_inline
def _f_index(W, x):
    """Index of x in the free set F, or -1."""
    return W[10][x] - 1


@_inline
def _f_reset(W):
    Fid, wi, mark = W[0], W[8], W[10]
    for k in range(wi[0]):
        mark[Fid[k]] = 0
    wi[0] = 0


@_inline
def _f_add(W, S, x):
    """Free target x (its configuration will be re-chosen; home never is); its new neighbours start as
    its current ones."""
    tour, pos = S[0], S[1]
    Fid, Fp, Fn, wi, mark = W[0], W[1], W[2], W[8], W[10]
    n1 = len(tour)
    k = wi[0]
    p = pos[x]
    new = (x != 0) & (mark[x] == 0)
    Fid[k] = x
    Fp[k] = tour[p - 1 if p > 0 else n1 - 1]
    Fn[k] = tour[p + 1 if p + 1 < n1 else 0]
    mark[x] = k + 1 if new else mark[x]
    wi[0] = k + 1 if new else k


@_inline
def _f_link(W, u, v):
    """In the new tour, v follows u."""
    ku, kv = W[10][u] - 1, W[10][v] - 1
    W[2][ku if ku >= 0 else _SCRATCH] = v
    W[1][kv if kv >= 0 else _SCRATCH] = u


@_inline
def _f_set_next(W, u, v):
    k = W[10][u] - 1
    W[2][k if k >= 0 else _SCRATCH] = v


@_inline
def _f_set_prev(W, u, v):
    k = W[10][u] - 1
    W[1][k if k >= 0 else _SCRATCH] = v


@_inline
def _relax(pool, m, off, a, b, v, v2, back, s, h):
    """One layer of a layered shortest path: v (best costs into a's configurations) becomes the best costs
    into b's, their argmins in back[s]; with h >= 0 only b's configuration h stays reachable."""
    for jb in range(m[b]):
        best = np.inf
        arg = 0
        for ja in range(m[a]):
            t = v[ja] + _ec(pool, m, off, a, ja, b, jb)
            if t < best:
                best = t
                arg = ja
        v2[jb] = best if (h < 0) | (h == jb) else np.inf
        back[s, jb] = arg
    for jb in range(m[b]):
        v[jb] = v2[jb]


@_jit
def _chain(P, W, x0, c0, xe, ce, nrun):
    """Best configurations of the freed run W.run[:nrun] between the fixed (x0, c0) and (xe, ce): a
    layered shortest path. Writes them to W.Fc and returns its cost (inf if a leg is not pooled)."""
    m, nb_off, pool = P[0], P[3], P[5]
    Fc, v, v2, back, run, runk = W[3], W[4], W[5], W[6], W[7], W[9]
    r0 = run[0]
    e = _find(P, x0, r0)
    if e < 0:
        return np.inf
    off = nb_off[e]
    for j in range(m[r0]):
        v[j] = _ec(pool, m, off, x0, c0, r0, j)
    for s in range(1, nrun):
        a, b = run[s - 1], run[s]
        e = _find(P, a, b)
        if e < 0:
            return np.inf
        _relax(pool, m, nb_off[e], a, b, v, v2, back, s, -1)
    rl = run[nrun - 1]
    e = _find(P, rl, xe)
    if e < 0:
        return np.inf
    off = nb_off[e]
    best = np.inf
    arg = 0
    for j in range(m[rl]):
        t = v[j] + _ec(pool, m, off, rl, j, xe, ce)
        if t < best:
            best = t
            arg = j
    if not best < np.inf:
        return np.inf
    j = arg
    for s in range(nrun - 1, -1, -1):
        Fc[runk[s]] = j
        if s > 0:
            j = back[s, j]
    return best


@_jit
def _eval(P, S, W, use_lb, eps, counters):
    """Cost change of the move given by the free set F and its new neighbours, with the freed targets'
    configurations re-chosen optimally (left in W.Fc); inf if it needs an unpooled pair or, with
    ``use_lb``, if a lower bound proves that it cannot gain more than eps."""
    m, nb_off, nb_lb, pool = P[0], P[3], P[4], P[5]
    tour, pos, cfg, E = S[0], S[1], S[2], S[3]
    Fid, Fp, Fn, run, wi, runk = W[0], W[1], W[2], W[7], W[8], W[9]
    n1 = len(tour)
    nF = wi[0]
    old = 0.0  # the current legs at the freed targets
    for k in range(nF):
        i = pos[Fid[k]]
        old += E[_prv(i, n1)]
        if _f_index(W, tour[_nxt(i, n1)]) < 0:
            old += E[i]
    if use_lb:
        # block minima of every new leg at the freed targets ...
        lb = 0.0
        for k in range(nF):
            f = Fid[k]
            e = _find(P, Fp[k], f)
            if e < 0:
                return np.inf
            lb += nb_lb[e]
            if _f_index(W, Fn[k]) < 0:
                e = _find(P, f, Fn[k])
                if e < 0:
                    return np.inf
                lb += nb_lb[e]
        if lb >= old - eps:
            return np.inf
        # ... and a leg from a fixed neighbour costs at least the minimum over the freed target's layer
        for k in range(nF):
            f = Fid[k]
            for side in range(2):
                x = Fp[k] if side == 0 else Fn[k]
                if _f_index(W, x) >= 0:
                    continue
                e = _find(P, x, f)
                off = nb_off[e]
                best = np.inf
                for j in range(m[f]):
                    best = min(best, _ec(pool, m, off, x, cfg[x], f, j))
                lb += best - nb_lb[e]
        if lb >= old - eps:
            return np.inf
    counters[_C_DP] += 1
    new = 0.0
    seen = 0
    for k in range(nF):  # each run of consecutive freed targets, between two fixed ones
        x0 = Fp[k]
        if _f_index(W, x0) >= 0:
            continue
        nrun = 0
        kk = k
        while kk >= 0 and nrun < nF:
            run[nrun] = Fid[kk]
            runk[nrun] = kk
            nrun += 1
            kk = _f_index(W, Fn[kk])
        if kk >= 0:  # neighbours that do not form a path: cannot happen for a valid move
            return np.inf
        xe = Fn[runk[nrun - 1]]
        c = _chain(P, W, x0, cfg[x0], xe, cfg[xe], nrun)
        if not c < np.inf:
            return np.inf
        new += c
        seen += nrun
    if seen != nF:
        return np.inf
    return new - old


@_jit
def _reverse(S, lo, hi):
    """Reverse tour[lo..hi] and the leg costs inside it (the legs at its two ends are left stale)."""
    tour, pos, E = S[0], S[1], S[3]
    a, b = lo, hi - 1
    while a < b:
        E[a], E[b] = E[b], E[a]
        a += 1
        b -= 1
    while lo < hi:
        a, b = tour[lo], tour[hi]
        tour[lo], tour[hi] = b, a
        pos[b], pos[a] = lo, hi
        lo += 1
        hi -= 1


@_jit
def _reverse_path(S, u, w):
    """Reverse the cyclic path of positions u .. w (forward) as a cycle, never moving home (position 0):
    a path through home is done by reversing its complement."""
    n1 = len(S[0])
    if u <= w and u >= 1:
        _reverse(S, u, w)
    elif u <= w:
        _reverse(S, w + 1, n1 - 1)
    else:
        _reverse(S, w + 1, u - 1)


@_jit
def _rotate(S, lo, mid, hi):
    """tour[lo..hi] becomes tour[mid..hi] followed by tour[lo..mid-1]."""
    _reverse(S, lo, mid - 1)
    _reverse(S, mid, hi)
    _reverse(S, lo, hi)


@_jit
def _move_segment(S, p, L, x, rev):
    """Move the segment at positions p..p+L-1 (no home) to just after position x (outside it)."""
    e = p + L - 1
    if x > e:
        _rotate(S, p, e + 1, x)
        if rev:
            _reverse(S, x - L + 1, x)
    else:
        _rotate(S, x + 1, p, e)
        if rev:
            _reverse(S, x + 1, x + L)


@_inline
def _push(Q, x):
    qbuf, inq, qi = Q[0], Q[1], Q[2]
    if x == 0:
        return
    if inq[x]:
        return
    inq[x] = True
    qbuf[qi[1]] = x
    qi[1] = (qi[1] + 1) % len(qbuf)
    qi[2] += 1


@_inline
def _pop(Q):
    qbuf, inq, qi = Q[0], Q[1], Q[2]
    x = qbuf[qi[0]]
    qi[0] = (qi[0] + 1) % len(qbuf)
    qi[2] -= 1
    inq[x] = False
    return x


@_jit
def _clear_queue(Q):
    while Q[2][2] > 0:
        _pop(Q)


@_jit
def _push_all(S, Q):
    tour = S[0]
    for k in range(1, len(tour)):
        _push(Q, tour[k])


@_jit
def _verify(P, S, fs, counters, tol):
    """Debug check: tour and pos are inverse permutations with home at 0, configurations are in range, the
    leg costs are current and the running cost equals the cost summed from scratch; else an error."""
    m = P[0]
    tour, pos, cfg, E = S[0], S[1], S[2], S[3]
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
        a, b = tour[k], tour[_nxt(k, n1)]
        if E[k] != _edge(P, a, cfg[a], b, cfg[b]):
            ok = False
    c = _tour_cost(P, S)
    if not abs(c - fs[0]) <= tol * (1.0 + abs(c)):
        ok = False
    if not ok:
        counters[_C_ERROR] += 1


@_jit
def _commit(P, S, W, Q, fs, delta, counters, verify):
    """Adopt W.Fc as the freed targets' configurations (the permutation is already applied), update the
    leg costs at them and queue them and their neighbours."""
    pos, cfg = S[1], S[2]
    n1 = len(pos)
    Fid, Fp, Fn, Fc, wi = W[0], W[1], W[2], W[3], W[8]
    for k in range(wi[0]):
        cfg[Fid[k]] = Fc[k]
    for k in range(wi[0]):
        _refresh(P, S, pos[Fid[k]])
        _refresh(P, S, _prv(pos[Fid[k]], n1))
        _push(Q, Fid[k])
        _push(Q, Fp[k])
        _push(Q, Fn[k])
    fs[0] += delta
    if verify:
        _verify(P, S, fs, counters, 1e-9)


@_jit
def _try_target(t, P, S, W, Q, fs, counters, mask, eps, verify):
    """The first improving move that makes target t adjacent to one of its candidates, applied; True if
    there was one."""
    cand_ptr, cand_idx, nb_lb = P[6], P[7], P[4]
    tour, pos, E = S[0], S[1], S[3]
    n1 = len(tour)
    n = n1 - 1
    ci = cand_ptr[t] - 1
    last = cand_ptr[t + 1] - 1
    while ci < last:
        ci += 1
        c = cand_idx[ci]
        i, j = pos[t], pos[c]
        if mask & _GAIN:
            if c != 0:
                if nb_lb[_find(P, t, c)] >= max(E[_prv(i, n1)], E[i]):
                    ci = last - 1 if cand_idx[last] == 0 else last  # candidates are sorted: skip to home
                    continue
        pt, st = tour[_prv(i, n1)], tour[_nxt(i, n1)]
        pc, sc = tour[_prv(j, n1)], tour[_nxt(j, n1)]
        if mask & 1:
            # 2-opt, new legs (t, c), (st, sc): reverse the path st .. c
            if st != c and sc != t:
                _f_reset(W)
                for x in (t, st, c, sc):
                    _f_add(W, S, x)
                _f_set_next(W, c, pc)
                _f_set_prev(W, st, tour[_nxt(pos[st], n1)])
                _f_link(W, t, c)
                _f_link(W, st, sc)
                counters[_C_EVALS] += 1
                d = _eval(P, S, W, True, eps, counters)
                if d < -eps:
                    _reverse_path(S, _nxt(i, n1), j)
                    _commit(P, S, W, Q, fs, d, counters, verify)
                    counters[_C_TWO_OPT] += 1
                    return True
            # 2-opt, new legs (pt, pc), (t, c): reverse the path t .. pc
            if pt != c and pc != t:
                _f_reset(W)
                for x in (t, pt, c, pc):
                    _f_add(W, S, x)
                _f_set_next(W, pc, tour[_prv(pos[pc], n1)])
                _f_set_prev(W, t, st)
                _f_link(W, pt, pc)
                _f_link(W, t, c)
                counters[_C_EVALS] += 1
                d = _eval(P, S, W, True, eps, counters)
                if d < -eps:
                    _reverse_path(S, i, _prv(j, n1))
                    _commit(P, S, W, Q, fs, d, counters, verify)
                    counters[_C_TWO_OPT] += 1
                    return True
        if mask & 2:
            # Or-opt: the segment of L targets starting (side 0) or ending (side 1) at t, moved next to c
            for L in range(1, 4):
                for side in range(2):
                    if side == 1 and L == 1:
                        continue
                    p = i if side == 0 else i - L + 1
                    e = p + L - 1
                    if p < 1 or e > n or (p <= j <= e):
                        continue
                    s1, sL = tour[p], tour[e]
                    Pp, Nn = tour[p - 1], tour[_nxt(e, n1)]
                    for place in range(2):  # c just before t (place 0) or just after it (place 1)
                        rev = (side == 0) == (place == 1)
                        X = c if place == 0 else pc
                        x = pos[X]
                        if (p <= x <= e) or X == Pp:
                            continue
                        Y = tour[_nxt(x, n1)]
                        _f_reset(W)
                        for z in (Pp, Nn, X, Y, s1, sL):
                            _f_add(W, S, z)
                        if rev:
                            if L > 1:
                                _f_set_next(W, sL, tour[e - 1])
                                _f_set_prev(W, s1, tour[p + 1])
                            _f_link(W, Pp, Nn)
                            _f_link(W, X, sL)
                            _f_link(W, s1, Y)
                        else:
                            _f_link(W, Pp, Nn)
                            _f_link(W, X, s1)
                            _f_link(W, sL, Y)
                        counters[_C_EVALS] += 1
                        d = _eval(P, S, W, True, eps, counters)
                        if d < -eps:
                            _move_segment(S, p, L, x, rev)
                            _commit(P, S, W, Q, fs, d, counters, verify)
                            counters[_C_OR_OPT] += 1
                            return True
        if mask & 4:
            for side in range(2):  # swap: t goes right after c (swapped with sc) or right before it (with pc)
                v = sc if side == 0 else pc
                if v == 0 or v == t or v == st or v == pt:
                    continue
                k = pos[v]
                pv, sv = tour[_prv(k, n1)], tour[_nxt(k, n1)]
                _f_reset(W)
                for z in (pt, t, st, pv, v, sv):
                    _f_add(W, S, z)
                _f_link(W, pt, v)
                _f_link(W, v, st)
                _f_link(W, pv, t)
                _f_link(W, t, sv)
                counters[_C_EVALS] += 1
                d = _eval(P, S, W, True, eps, counters)
                if d < -eps:
                    tour[i], tour[k] = v, t
                    pos[v], pos[t] = i, k
                    _commit(P, S, W, Q, fs, d, counters, verify)
                    counters[_C_SWAP] += 1
                    return True
    return False


@_jit
def _cluster_opt(P, S, Q, D, fs, counters, eps, verify, forced):
    """Exact configuration choice for the whole current order (the layered DP home -> ... -> home),
    adopted if it gains more than eps, the changed targets queued; True if adopted. With ``forced``, the
    targets with D.hold >= 0 keep that configuration and the result is adopted whatever its cost."""
    m, nb_off, pool = P[0], P[3], P[5]
    tour, cfg = S[0], S[2]
    v, v2, back, newcfg, hold = D[0], D[1], D[2], D[3], D[4]
    n1 = len(tour)
    v[0] = 0.0
    for s in range(1, n1 + 1):
        a, b = tour[s - 1], tour[s % n1]
        e = _find(P, a, b)
        if e < 0:
            return False
        _relax(pool, m, nb_off[e], a, b, v, v2, back, s, hold[b] if forced else -1)
    total = v[0]
    if not (total < fs[0] - eps or (forced and total < np.inf)):
        return False
    j = 0
    for s in range(n1, 0, -1):
        j = back[s, j]
        newcfg[tour[s - 1]] = j
    for k in range(1, n1):
        x = tour[k]
        if newcfg[x] != cfg[x]:
            cfg[x] = newcfg[x]
            _push(Q, x)
            _push(Q, tour[k - 1])
            _push(Q, tour[_nxt(k, n1)])
    _refresh_all(P, S)
    fs[0] = _tour_cost(P, S)
    if not forced:
        counters[_C_CLUSTER] += 1
    if verify:
        _verify(P, S, fs, counters, 1e-9)
    return True


@_jit
def _descend(P, S, W, Q, D, fs, counters, mask, eps, verify):
    """Local search over the queued targets until no move gains, then cluster optimisation, until neither
    gains."""
    while True:
        while Q[2][2] > 0:
            t = _pop(Q)
            if _try_target(t, P, S, W, Q, fs, counters, mask, eps, verify):
                _push(Q, t)
            if counters[_C_ERROR]:
                return
        if not _cluster_opt(P, S, Q, D, fs, counters, eps, verify, False):
            return


@_jit
def _local_search(P, S, W, Q, fs, counters, mask, eps, verify):
    """Local search over the queued targets until no move gains (no cluster optimisation)."""
    while Q[2][2] > 0:
        t = _pop(Q)
        if _try_target(t, P, S, W, Q, fs, counters, mask, eps, verify):
            _push(Q, t)
        if counters[_C_ERROR]:
            return


@_jit
def _rand(rs):
    """xorshift64*: the next pseudo-random 53-bit integer of the stream in rs[0]."""
    x = rs[0]
    x ^= x >> np.uint64(12)
    x ^= x << np.uint64(25)
    x ^= x >> np.uint64(27)
    rs[0] = x
    return np.int64((x * np.uint64(2685821657736338717)) >> np.uint64(11))


@_jit
def _double_bridge(P, S, W, Q, fs, rs, counters, verify):
    """Swap two adjacent segments (a B C d -> a C B d) whose three new legs are all pooled: a random
    target a, one of its candidates as C's first target; configurations of the six ends re-chosen."""
    cand_ptr, cand_idx = P[6], P[7]
    tour, pos = S[0], S[1]
    n1 = len(tour)
    n = n1 - 1
    if n < 3:
        return False
    for _attempt in range(64):
        i = _rand(rs) % (n - 1)
        a = tour[i]
        nc = cand_ptr[a + 1] - cand_ptr[a]
        if nc == 0:
            continue
        c1 = cand_idx[cand_ptr[a] + _rand(rs) % nc]
        j = pos[c1]
        if j < i + 2:
            continue
        b1, bL = tour[i + 1], tour[j - 1]
        found = -1
        count = 0
        for k in range(j, n + 1):  # C's last target: any that closes both other legs, uniformly
            e1 = _find(P, tour[k], b1)
            e2 = _find(P, bL, tour[_nxt(k, n1)])
            if e1 >= 0 and e2 >= 0:
                count += 1
                if _rand(rs) % count == 0:
                    found = k
        if found < 0:
            continue
        k = found
        cL, d = tour[k], tour[_nxt(k, n1)]
        _f_reset(W)
        for z in (a, b1, bL, c1, cL, d):
            _f_add(W, S, z)
        _f_link(W, a, c1)
        _f_link(W, cL, b1)
        _f_link(W, bL, d)
        delta = _eval(P, S, W, False, 0.0, counters)
        if not delta < np.inf:
            continue
        _rotate(S, i + 1, j, k)
        _commit(P, S, W, Q, fs, delta, counters, verify)
        counters[_C_BRIDGE] += 1
        return True
    return False


@_jit
def _mode_kick(P, S, Q, D, fs, rs, counters, span_max, verify):
    """Configuration kick: a random target takes a random configuration and a stretch of the tour around it
    (up to span_max targets) follows, each held at its configuration nearest to its neighbour's; the other
    targets' configurations are then chosen exactly. Moves whole stretches between arm configurations."""
    m = P[0]
    tour, pos = S[0], S[1]
    hold = D[4]
    n1 = len(tour)
    x = 1 + _rand(rs) % (n1 - 1)
    hold[x] = _rand(rs) % m[x]
    span = _rand(rs) % (span_max + 1)
    left = _rand(rs) % (span + 1)
    for direction in range(2):
        prev = x
        q = pos[x]
        for _s in range(left if direction == 0 else span - left):
            q = q - 1 if direction == 0 else q + 1
            if (q < 1) | (q >= n1):
                break
            y = tour[q]
            best = np.inf
            arg = 0
            for j in range(m[y]):
                c = _edge(P, prev, hold[prev], y, j)
                if c < best:
                    best = c
                    arg = j
            hold[y] = arg
            prev = y
    ok = _cluster_opt(P, S, Q, D, fs, counters, 0.0, verify, True)
    for q in range(1, n1):
        hold[tour[q]] = -1
    if ok:
        counters[_C_MODE] += 1
    return ok


@_jit
def _copy_state(src, dst):
    dst[0][:] = src[0]
    dst[1][:] = src[1]
    dst[2][:] = src[2]
    dst[3][:] = src[3]


@_jit
def _settle(P, S, B, fs, counters, slack):
    """End of a round: a new best is kept, a tour within ``slack`` of the best walked on from, else the
    best restored."""
    fs[0] = _tour_cost(P, S)
    if fs[0] < fs[1]:
        counters[_C_IMPROVED] += 1
        fs[1] = fs[0]
        _copy_state(S, B)
    elif fs[0] <= fs[1] * (1.0 + slack):
        counters[_C_WALKED] += 1
    else:
        _copy_state(B, S)
        fs[0] = fs[1]


@_jit
def _rounds(P, S, B, W, Q, D, fs, rs, counters, nrounds, mask, mode_permille, span, slack, eps, verify):
    """``nrounds`` rounds of the iterated local search: a kick (configuration kick or double bridge), the
    descent, then settle against the best."""
    for _r in range(nrounds):
        if counters[_C_ERROR]:
            return
        counters[_C_ROUNDS] += 1
        if _rand(rs) % 1000 < mode_permille:
            kicked = _mode_kick(P, S, Q, D, fs, rs, counters, span, verify)
        else:
            kicked = _double_bridge(P, S, W, Q, fs, rs, counters, verify)
        if not kicked:
            counters[_C_NOKICK] += 1
            continue
        _descend(P, S, W, Q, D, fs, counters, mask, eps, verify)
        _settle(P, S, B, fs, counters, slack)
        _clear_queue(Q)


@_jit
def _set_tour(P, S, fs, ids):
    """The current tour visits ``ids`` in this order (home first), configurations kept."""
    tour, pos = S[0], S[1]
    for k in range(len(ids)):
        tour[k] = ids[k]
        pos[ids[k]] = k
    _refresh_all(P, S)
    fs[0] = _tour_cost(P, S)


# ---------------------------------------------------------------------------------------------- Python side


class _Pool:
    """Edge-cost blocks of pairs of target ids (0 home, t+1 target t), grown on demand, and the kernel's
    read-only view P of them (see the kernel's layout notes)."""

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

    def view(self) -> tuple:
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
        return (
            self.m,
            nb_ptr,
            dst.astype(np.int64),
            eoff.astype(np.int64),
            elb,
            self.data,
            cand_ptr,
            dst[sel].astype(np.int64),
            dense,
        )


def _neighbour_pairs(points: np.ndarray | None, Q: np.ndarray, cost: CostFn, k: int) -> np.ndarray:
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


def _check_symmetric(cost: CostFn, A: np.ndarray, B: np.ndarray) -> None:
    ab, ba = np.asarray(cost(A, B), float), np.asarray(cost(B, A), float)
    if ab.shape != ba.T.shape or not np.allclose(ab, ba.T, rtol=1e-12, atol=0.0):
        raise InputError("cost must be symmetric, cost(A, B) == cost(B, A).T; the search relies on it")


class _Search:
    """One search: the pool, the kernel's arrays (current and best tour, scratch space), its settings."""

    def __init__(self, mats, home, cost, order, choice, points, neighbours, seed, mask, verify):
        n = len(mats)
        n1 = n + 1
        self.nodes = [home[None, :]] + list(mats)
        self.cost = cost
        Q = np.vstack([mats[t][c] for t, c in zip(order, choice)])[np.argsort(order)]
        _check_symmetric(cost, mats[order[0]], mats[order[1]])
        ids = np.concatenate([[0], order + 1]).astype(np.int64)
        self.pool = _Pool(self.nodes, cost, neighbours)
        sq = float(np.mean(self.pool.m[1:].astype(float) ** 2))
        near = min(POOL_FACTOR * neighbours, max(4, int(POOL_ENTRIES / (n * sq))))
        self.pool.add(
            np.vstack(
                [
                    _neighbour_pairs(points, Q, cost, near) + 1,
                    np.column_stack([np.zeros(n, np.int64), np.arange(1, n + 1)]),
                    np.column_stack([ids, np.roll(ids, -1)]),
                ]
            )
        )
        P = self.pool.view()
        cfg = np.zeros(n1, np.int64)
        cfg[order + 1] = choice
        S = (ids.copy(), np.argsort(ids).astype(np.int64), cfg, np.zeros(n1))
        mmax = int(self.pool.m.max())
        W = (
            np.zeros(_MAXF, np.int64),
            np.zeros(_MAXF, np.int64),
            np.zeros(_MAXF, np.int64),
            np.zeros(_MAXF, np.int64),
            np.zeros(mmax),
            np.zeros(mmax),
            np.zeros((_MAXF, mmax), np.int64),
            np.zeros(_MAXF, np.int64),
            np.zeros(4, np.int64),
            np.zeros(_MAXF, np.int64),
            np.zeros(n1, np.int64),
        )
        Qu = (np.zeros(n1 + 1, np.int64), np.zeros(n1, np.bool_), np.zeros(3, np.int64))
        D = (
            np.zeros(mmax),
            np.zeros(mmax),
            np.zeros((n1 + 1, mmax), np.int64),
            np.zeros(n1, np.int64),
            np.full(n1, -1, np.int64),
        )
        fs = np.zeros(2)
        rs = np.array([np.uint64(0x9E3779B97F4A7C15) ^ np.uint64(2 * seed + 1)], np.uint64)
        _refresh_all(P, S)
        fs[:] = _tour_cost(P, S)
        B = tuple(x.copy() for x in S)
        self.P, self.S, self.B, self.W, self.Q, self.D, self.fs, self.rs = P, S, B, W, Qu, D, fs, rs
        self.counters = np.zeros(_NCOUNT, np.int64)
        self.mask, self.verify = int(mask) | _GAIN, bool(verify)
        self.eps = _REL_EPS * max(float(fs[0]), 1e-300)

    @property
    def cost_now(self) -> float:
        return float(self.fs[0])

    @property
    def best_cost(self) -> float:
        return float(self.fs[1])

    def local_search(self, everything: bool) -> None:
        """Local search (every target queued, or those queued already) until no move gains."""
        if everything:
            _push_all(self.S, self.Q)
        _local_search(
            self.P, self.S, self.W, self.Q, self.fs, self.counters, self.mask, self.eps, self.verify
        )
        self._check()

    def cluster_opt(self) -> bool:
        """Exact configuration choice for the current order; True if it gained."""
        gained = _cluster_opt(
            self.P, self.S, self.Q, self.D, self.fs, self.counters, self.eps, self.verify, False
        )
        self._check()
        return gained

    def keep_as_best(self) -> None:
        self.fs[0] = _tour_cost(self.P, self.S)
        self.fs[1] = self.fs[0]
        _copy_state(self.S, self.B)

    def rounds(self, k: int) -> None:
        _rounds(
            self.P,
            self.S,
            self.B,
            self.W,
            self.Q,
            self.D,
            self.fs,
            self.rs,
            self.counters,
            k,
            self.mask,
            round(1000 * MODE_KICK_SHARE),
            MODE_KICK_SPAN,
            SLACK,
            self.eps,
            self.verify,
        )
        self._check()

    def event(self) -> None:
        """From the best tour: a configuration kick, then LKH's TSP over the configurations as they then are
        (C-space, every pair), then the descent; settled like a round. The new tour's legs join the pool."""
        P, S, B, fs, rs = self.P, self.S, self.B, self.fs, self.rs
        _copy_state(B, S)
        fs[0] = fs[1]
        _mode_kick(P, S, self.Q, self.D, fs, rs, self.counters, MODE_KICK_SPAN, self.verify)
        _clear_queue(self.Q)
        ids, cfg = S[0].copy(), S[2]
        Qc = np.vstack([self.nodes[x][cfg[x]] for x in ids])
        Dm = np.asarray(self.cost(Qc, Qc), float)
        finite = np.isfinite(Dm)
        Dm = np.where(finite, Dm, 10.0 * len(ids) * float(Dm[finite].max(initial=1.0)))
        tour = solve_tsp(dist=(Dm + Dm.T) / 2, solver="lkh", start=0, seed=int(_rand(rs) % (2**31 - 2))).tour
        new = ids[np.asarray(tour)]
        if self.pool.add(np.column_stack([new, np.roll(new, -1)])):
            self.P = P = self.pool.view()
        _set_tour(P, S, fs, new)
        _push_all(S, self.Q)
        _descend(P, S, self.W, self.Q, self.D, fs, self.counters, self.mask, self.eps, self.verify)
        _settle(P, S, B, fs, self.counters, SLACK)
        _clear_queue(self.Q)
        self.counters[_C_EVENTS] += 1
        self._check()

    def best(self) -> tuple[np.ndarray, np.ndarray]:
        tour, cfg = self.B[0], self.B[2]
        return tour[1:] - 1, cfg[tour[1:]]

    def _check(self) -> None:
        if self.counters[_C_ERROR]:
            raise SolverError(
                "gtsp_search: the running tour cost or the permutation diverged from a recomputation"
            )


_WARM = {"done": False}


def warm_up() -> float:
    """Compile the search kernel (or load it from numba's on-disk cache) by a tiny search; the CPU seconds
    that took (0 once warm). ``improve`` calls it before starting its clock."""
    if _WARM["done"]:
        return 0.0
    t0 = time.process_time()
    rng = np.random.default_rng(0)
    layers = [rng.uniform(-1, 1, (3, 2)) for _ in range(6)]

    def cost(A, B):
        return np.abs(A[:, None, :] - B[None, :, :]).max(axis=-1)

    _improve(
        layers,
        np.zeros(2),
        cost,
        np.arange(6),
        None,
        rng.uniform(-1, 1, (6, 3)),
        None,
        12,
        0,
        4,
        ALL_MOVES,
        True,
    )
    _WARM["done"] = True
    return time.process_time() - t0


def tour_cost(layers: Sequence[np.ndarray], home: np.ndarray, cost: CostFn, order, choice) -> float:
    """Closed-tour cost home -> layers[order[0]][choice[0]] -> ... -> home, one ``cost`` call per leg."""
    home = np.asarray(home, float).reshape(1, -1)
    Q = np.vstack([home] + [np.asarray(layers[t], float)[c][None] for t, c in zip(order, choice)] + [home])
    return float(
        sum(np.asarray(cost(Q[k : k + 1], Q[k + 1 : k + 2]), float)[0, 0] for k in range(len(Q) - 1))
    )


def _check_order(order, n: int) -> np.ndarray:
    order = np.asarray(order)
    if order.shape != (n,) or (n and not np.issubdtype(order.dtype, np.integer)):
        raise InputError(f"order must be an integer array of the {n} target indices, got shape {order.shape}")
    if not np.array_equal(np.sort(order), np.arange(n)):
        missing = np.setdiff1d(np.arange(n), order)
        raise InputError(f"order must visit every target once; target {int(missing[0])} is missing")
    return order.astype(np.int64)


def _check_choice(choice, order: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    choice = np.asarray(choice)
    n = len(order)
    if choice.shape != (n,) or (n and not np.issubdtype(choice.dtype, np.integer)):
        raise InputError(
            f"choice must be an integer array aligned with order, shape ({n},), got shape {choice.shape}"
        )
    bad = np.flatnonzero((choice < 0) | (choice >= sizes[order]))
    if len(bad):
        k = int(bad[0])
        raise InputError(
            f"choice {int(choice[k])} of target {int(order[k])} is outside its layer of "
            f"{int(sizes[order[k]])} configurations"
        )
    return choice.astype(np.int64)


def _is_int(x) -> bool:
    return isinstance(x, (int, np.integer)) and not isinstance(x, bool)


def improve(
    layers: Sequence[np.ndarray],
    home: np.ndarray,
    cost: CostFn,
    order,
    *,
    choice=None,
    points: np.ndarray | None = None,
    time_limit: float | None = 2.0,
    rounds: int | None = None,
    seed: int = 0,
    neighbours: int = 8,
    moves: Collection[Move] | Move = ALL_MOVES,
    verify: bool = False,
) -> SearchResult:
    """Improve the GTSP tour home -> ``order`` -> home (``order`` indexes ``layers``); never returns worse.

    ``choice`` is the start configuration per visited target (default: Step 2's optimal choice for
    ``order``). ``cost(A (m,d), B (k,d)) -> (m,k)`` must be symmetric. ``points`` (n, 3), the targets'
    task-space positions, give the neighbour lists (default: the cost between start configurations). The
    search stops after ``time_limit`` CPU seconds (counted from entry, compiling excluded; the first descent
    always completes) or ``rounds`` rounds, whichever comes first; for a fixed seed and number of rounds the
    result is deterministic. ``moves`` restricts the local search's move types (the kicks and the C-space
    TSP events between rounds are not moves); ``verify`` checks the tour, its leg costs and the running cost
    against a sum from scratch after every change (slow; for tests)."""
    if time_limit is None and rounds is None:
        raise InputError("give a time_limit or a number of rounds: the search has no other end")
    if time_limit is not None and not (isinstance(time_limit, (int, float)) and time_limit >= 0):
        raise InputError(f"time_limit must be a non-negative number of CPU seconds, got {time_limit!r}")
    if rounds is not None and not (_is_int(rounds) and rounds >= 0):
        raise InputError(f"rounds must be a non-negative integer, got {rounds!r}")
    if not (_is_int(neighbours) and neighbours >= 1):
        raise InputError(f"neighbours must be a positive integer, got {neighbours!r}")
    if not _is_int(seed):
        raise InputError(f"seed must be an integer, got {seed!r}")
    items = [moves] if isinstance(moves, Move) else list(moves)
    for mv in items:
        if not isinstance(mv, Move):
            raise InputError(f"moves must be robotsp.gtsp_search.Move values, got {mv!r}")
    mask = Move(0)
    for mv in items:
        mask |= mv
    if not mask:
        raise InputError("moves is empty: give at least one Move")
    compile_cpu = warm_up()
    return _improve(
        layers,
        home,
        cost,
        order,
        choice,
        points,
        time_limit,
        rounds,
        int(seed),
        int(neighbours),
        mask,
        verify,
        compile_cpu,
    )


def _improve(
    layers,
    home,
    cost,
    order,
    choice,
    points,
    time_limit,
    rounds,
    seed,
    neighbours,
    mask,
    verify,
    compile_cpu=0.0,
) -> SearchResult:
    t0 = time.process_time()
    home = np.asarray(home, float).reshape(-1)
    if home.size == 0 or not np.isfinite(home).all():
        raise InputError("home must be one finite configuration")
    mats = check_layers(layers, home.size)
    n = len(mats)
    if n > MAX_TARGETS:
        raise InputError(f"improve handles up to {MAX_TARGETS} targets, got {n}")
    sizes = np.array([len(L) for L in mats], np.int64)
    order = _check_order(order, n)
    if points is not None:
        points = np.asarray(points, float)
        if points.shape != (n, 3) or not np.isfinite(points).all():
            raise InputError(
                f"points must be a finite (n, 3) array of the {n} targets' positions, "
                f"got shape {points.shape}"
            )
    start_dp = 0.0
    if choice is None:
        ts = time.process_time()
        choice = shortest_layered_path([mats[t] for t in order], home, home, cost).choice if n else order
        start_dp = time.process_time() - ts
    choice = _check_choice(choice, order, sizes)
    ts = time.process_time()
    start_cost = tour_cost(mats, home, cost, order, choice)
    recompute = time.process_time() - ts
    info = {
        "rounds": 0,
        "moves": {"two_opt": 0, "or_opt": 0, "swap": 0},
        "kicks": {"double_bridge": 0, "configuration": 0},
        "events": 0,
        "cluster_opt": 0,
        "improving_rounds": 0,
        "walked_rounds": 0,
        "phases": [("start", start_cost)],
        "anytime": [(time.process_time() - t0, start_cost)],
        "start_dp_time": start_dp,
        "compile_time": compile_cpu,
        "neighbours": neighbours,
        "seed": seed,
    }
    if n <= 1:
        info["cpu_time"] = time.process_time() - t0
        return SearchResult(order, choice, start_cost, start_cost, info)

    tp = time.process_time()
    search = _Search(mats, home, cost, order, choice, points, neighbours, seed, mask, verify)
    info["pool_time"] = time.process_time() - tp

    # the descent: local search and cluster optimisation in turn, until neither gains
    search.local_search(everything=True)
    info["phases"].append(("local_search", search.cost_now))
    while search.cluster_opt():
        info["phases"].append(("cluster_opt", search.cost_now))
        search.local_search(everything=False)
        info["phases"].append(("local_search", search.cost_now))
    search.keep_as_best()
    info["anytime"].append((time.process_time() - t0, search.best_cost))

    # iterated local search in batches of rounds, the CPU clock read between batches; a C-space TSP event
    # after every ``every`` rounds
    every = max(10, int(EVENT_RATE * n * n)) if n <= EVENT_MAX_TARGETS else 0
    done, batch, per_round, slowest, event_time, fails = 0, 1, None, 0.0, None, 0
    reserve = 1.5 * recompute + 0.002  # for the final cost from scratch
    while rounds is None or done < rounds:
        if time_limit is not None:
            left = time_limit - (time.process_time() - t0) - reserve
            if left <= 0 or (per_round is not None and left < max(3 * per_round, 1.2 * slowest)):
                break
            if per_round is not None:  # batches of at most a fifth of what is left, single rounds at the end
                batch = max(1, min(2 * batch, int(0.2 * left / per_round), 4096))
                if left < 20 * per_round:
                    batch = 1
        if rounds is not None:
            batch = min(batch, rounds - done)
        if every:
            batch = min(batch, every - done % every)
        before, kicked = search.best_cost, int(search.counters[[_C_BRIDGE, _C_MODE]].sum())
        tb = time.process_time()
        search.rounds(batch)
        spent = time.process_time() - tb
        done += batch
        last = spent / batch
        per_round = last if per_round is None else max(last, 0.5 * (per_round + last))
        slowest = max(slowest, last)
        fails = 0 if int(search.counters[[_C_BRIDGE, _C_MODE]].sum()) > kicked else fails + batch
        if every and done % every == 0:
            te = time.process_time()
            # (before the first event, its time is guessed from LKH's growth and the rounds' time)
            guess = event_time if event_time is not None else _EVENT_GUESS * n * n + 20 * per_round
            if time_limit is None or time_limit - (te - t0) - reserve > 1.5 * guess:
                search.event()
                event_time = time.process_time() - te
        if search.best_cost < before:
            info["anytime"].append((time.process_time() - t0, search.best_cost))
        if fails >= 32:  # no kick possible in 32 rounds running: the search cannot move on
            break
        if time_limit is None:
            batch = min(2 * batch, 4096)

    out_order, out_choice = search.best()
    final = tour_cost(mats, home, cost, out_order, out_choice)
    if final > start_cost:  # cannot happen but for rounding: keep the start
        out_order, out_choice, final = order, choice, start_cost
    c = search.counters
    info.update(
        rounds=int(c[_C_ROUNDS]),
        events=int(c[_C_EVENTS]),
        cluster_opt=int(c[_C_CLUSTER]),
        improving_rounds=int(c[_C_IMPROVED]),
        walked_rounds=int(c[_C_WALKED]),
        evaluations=int(c[_C_EVALS]),
        dp_evaluations=int(c[_C_DP]),
        pool_pairs=len(search.pool.keys),
    )
    info["moves"] = {"two_opt": int(c[_C_TWO_OPT]), "or_opt": int(c[_C_OR_OPT]), "swap": int(c[_C_SWAP])}
    info["kicks"] = {"double_bridge": int(c[_C_BRIDGE]), "configuration": int(c[_C_MODE])}
    info["phases"].append(("iterated", final))
    info["cpu_time"] = time.process_time() - t0
    return SearchResult(out_order.copy(), out_choice.copy(), final, start_cost, info)
