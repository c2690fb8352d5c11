"""Step 1 at scale: neighbour-list tour construction and 2-opt + Or-opt local search on (n, d) points.

Nothing here holds an n×n matrix: distances are computed on the fly from coordinates, candidate moves
join a node to one of its k nearest neighbours (scipy's ``cKDTree``), and a queue of "dirty" nodes
(don't-look bits) keeps the work near recent changes. The tour is an int array with an inverse
position array; every move is carried out as reversals of cyclic position ranges, so a move can be
undone by replaying its reversals backwards (the iterated search's kicks rely on that).

The inner loops are numba kernels (``cache=True``, so the JIT compile is paid once per installation):
the local search visits each node's candidate list many times over, which costs microseconds in
compiled code and would cost milliseconds per node in Python.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.spatial import cKDTree
from tqdm.auto import tqdm

from .. import validate
from ..errors import InputError, SolverError
from .tour_kernels import queue_push, reverse_range

DEFAULT_K = 10  # candidate neighbours per node; 8 covers a grid's first ring, 10 a little more
OR_OPT_MAX = 3  # Or-opt moves segments of 1..3 nodes
_TOL = 1e-12  # a move must gain more than this (times the points' extent) to count as improving
_LOG_SIZE = 1 << 16  # reversals one kick may log for its undo; more and the kick is kept as it is
_CHUNK = 1 << 16  # queue pops per kernel call, so a progress bar can advance between calls


# ---------------------------------------------------------------- checks and small helpers
def _tolerance(p: np.ndarray) -> float:
    return _TOL * max(1.0, float(np.ptp(p, axis=0).max()) if len(p) > 1 else 1.0)


def _writable(a: np.ndarray) -> np.ndarray:
    """``a``, or a copy where it is read-only: the kernels are compiled for writable arrays, and a read-only
    one (a frozen ``Tasks``' positions) would compile each of them a second time."""
    return a if a.flags.writeable else a.copy()


def _kernel_points(points) -> np.ndarray:
    """``validate.points``, as the kernels take them (``_writable``)."""
    return _writable(validate.points(points))


def tour_length(points, tour) -> float:
    """Length of the closed tour over ``points`` (the last node returns to the first)."""
    p = validate.points(points)
    t = validate.permutation(tour, "tour", len(p))
    return float(np.linalg.norm(p[t] - p[np.roll(t, -1)], axis=1).sum())


def neighbour_lists(points, k: int = DEFAULT_K) -> np.ndarray:
    """The ``k`` nearest other points of each point: (n, min(k, n-1)) ints, nearest first (ties by index)."""
    p = validate.points(points)
    n = len(p)
    k = min(validate.integer(k, "k (candidate neighbours per node)", low=1), n - 1)
    if k == 0:
        return np.zeros((n, 0), dtype=np.int64)
    _, idx = cKDTree(p).query(p, k=k + 1)
    idx = np.asarray(idx, dtype=np.int64).reshape(n, k + 1)
    me = idx == np.arange(n)[:, None]
    me[~me.any(axis=1), -1] = True  # duplicate points can push a point out of its own list: drop the farthest
    first = me.cumsum(axis=1) == 1
    idx = idx[~(me & first)].reshape(n, k)
    dist = np.linalg.norm(p[idx] - p[:, None, :], axis=2)
    order = np.lexsort((idx, dist), axis=-1)
    return np.take_along_axis(idx, order, axis=1)


# ---------------------------------------------------------------- nearest neighbour
@njit(cache=True, inline="always")
def _d(p, a, b):
    s = 0.0
    for k in range(p.shape[1]):
        t = p[a, k] - p[b, k]
        s += t * t
    return np.sqrt(s)


@njit(cache=True)
def _visit(x, visited, tour, filled, unv, where):
    """Append x to the tour and drop it from ``unv``, the compact list of unvisited nodes (swap-remove)."""
    visited[x] = True
    tour[filled] = x
    last = unv[len(unv) - filled - 1]
    unv[where[x]], where[last] = last, where[x]


@njit(cache=True)
def _nn_walk(p, nbr, visited, tour, filled, unv, where, scan_below):
    """Extend the partial tour ``tour[:filled]`` step by step to the nearest unvisited point: the first
    unvisited one in the current node's candidate list, else (fewer than ``scan_below`` left) a scan of the
    unvisited. Returns how far the tour got; it stops early when the caller's k-d tree must answer."""
    n = len(tour)
    while filled < n:
        cur = tour[filled - 1]
        nxt = -1
        for j in range(nbr.shape[1]):
            if not visited[nbr[cur, j]]:
                nxt = nbr[cur, j]
                break
        if nxt < 0:
            left = n - filled
            if left >= scan_below:
                return filled
            best = np.inf
            for u in range(left):
                x = unv[u]
                dx = _d(p, cur, x)
                if dx < best or (dx == best and x < nxt):
                    best, nxt = dx, x
        _visit(nxt, visited, tour, filled, unv, where)
        filled += 1
    return filled


class _Unvisited:
    """Nearest unvisited point by a k-d tree over the points unvisited at its last rebuild (rebuilt when half
    of those have been visited, so queries stay cheap and rebuilds cost O(n log n) in all)."""

    def __init__(self, p: np.ndarray, visited: np.ndarray):
        self.p, self.visited = p, visited
        self._rebuild()

    def _rebuild(self):
        self.idx = np.flatnonzero(~self.visited)
        self.tree = cKDTree(self.p[self.idx])

    def nearest(self, x: np.ndarray, left: int) -> int:
        """The unvisited point nearest to ``x`` (ties: lower index); ``left`` unvisited points remain."""
        if 2 * left < len(self.idx):
            self._rebuild()
        kq = 8
        while True:
            kq = min(kq, len(self.idx))
            dist, ii = self.tree.query(x, k=kq)
            cand = self.idx[np.atleast_1d(ii)]
            free = ~self.visited[cand]
            if free.any():
                dist, cand = np.atleast_1d(dist)[free], cand[free]
                return int(cand[np.lexsort((cand, dist))[0]])
            kq *= 4


_SCAN_BELOW = 16_384  # with fewer unvisited points left, a compiled scan beats a k-d tree query from Python


def _nearest_neighbour(p, nbr, start, scan_below: int = _SCAN_BELOW) -> np.ndarray:
    """The nearest-neighbour tour from ``start``: compiled walk, k-d tree steps when it gets stuck early."""
    n = len(p)
    tour = np.empty(n, dtype=np.int64)
    visited = np.zeros(n, dtype=bool)
    unv, where = np.arange(n), np.arange(n)
    _visit(start, visited, tour, 0, unv, where)
    filled, fallback = 1, None
    while True:
        filled = _nn_walk(p, nbr, visited, tour, filled, unv, where, scan_below)
        if filled == n:
            return tour
        if fallback is None:
            fallback = _Unvisited(p, visited)
        _visit(fallback.nearest(p[tour[filled - 1]], n - filled), visited, tour, filled, unv, where)
        filled += 1


def _neighbours_for(p, k, neighbours):
    if neighbours is None:
        return neighbour_lists(p, k)
    nbr = np.asarray(neighbours)
    if nbr.ndim != 2 or len(nbr) != len(p) or not np.issubdtype(nbr.dtype, np.integer):
        raise InputError(f"neighbours must be an (n, k) integer array with n = {len(p)}, got {nbr.shape}")
    if nbr.size and (nbr.min() < 0 or nbr.max() >= len(p)):
        raise InputError(f"neighbours has a node outside 0..{len(p) - 1}")
    own = np.flatnonzero((nbr == np.arange(len(p))[:, None]).any(axis=1))
    if own.size:
        raise InputError(f"neighbours: row {own[0]} lists point {own[0]} itself")
    return _writable(np.ascontiguousarray(nbr, dtype=np.int64))


def nearest_neighbour_tour(
    points, start: int = 0, *, k: int = DEFAULT_K, neighbours=None, scan_below: int = _SCAN_BELOW
) -> np.ndarray:
    """The nearest-neighbour tour from ``start``: each step goes to the closest unvisited point (ties: lower
    index), found in the candidate lists or, when they are used up, by a scan of the unvisited points (fewer
    than ``scan_below`` left) or a k-d tree over them."""
    p = _kernel_points(points)
    start = validate.index(start, "start node", len(p))
    scan_below = validate.integer(scan_below, "scan_below", low=0)
    if len(p) == 1:
        return np.zeros(1, dtype=np.int64)
    return _nearest_neighbour(p, _neighbours_for(p, k, neighbours), start, scan_below)


def repeated_nearest_neighbour(
    points,
    starts=None,
    *,
    max_starts: int | None = 1000,
    seed: int = 0,
    k: int = DEFAULT_K,
    neighbours=None,
    progress: bool = False,
) -> np.ndarray:
    """The shortest of the nearest-neighbour tours from several start nodes (it begins at its start node).

    ``starts`` defaults to every node when there are at most ``max_starts`` of them, else ``max_starts``
    nodes drawn at random (seeded); ``max_starts=None`` always tries every node."""
    p = _kernel_points(points)
    n = len(p)
    if starts is None:
        if max_starts is not None:
            validate.integer(max_starts, "max_starts", low=1)
        all_nodes = max_starts is None or n <= max_starts
        starts = (
            np.arange(n)
            if all_nodes
            else np.sort(np.random.default_rng(seed).choice(n, size=int(max_starts), replace=False))
        )
    starts = [validate.index(s, "start node", n) for s in np.atleast_1d(np.asarray(starts)).tolist()]
    if not starts:
        raise InputError("starts is empty: give at least one start node")
    if n == 1:
        return np.zeros(1, dtype=np.int64)
    nbr = _neighbours_for(p, k, neighbours)
    best, best_len = None, np.inf
    for s in tqdm(starts, desc="rnn", unit="start", disable=not progress, leave=False):
        t = _nearest_neighbour(p, nbr, s)
        length = float(np.linalg.norm(p[t] - p[np.roll(t, -1)], axis=1).sum())
        if length < best_len - _tolerance(p):
            best, best_len = t, length
    return best


# ---------------------------------------------------------------- local search kernels
@njit(cache=True)
def _reverse(tour, pos, start, length, log, state):
    """Reverse the cyclic position range start..start+length-1, logging it for an undo while logging is on."""
    reverse_range(tour, pos, start, length)
    if state[2] >= 0 and length > 1:  # state[2]: entries logged, -1 when not logging
        if state[2] < len(log):
            log[state[2], 0], log[state[2], 1] = start, length
            state[2] += 1
        else:
            state[3] = 1  # overflow: this change can no longer be undone


@njit(cache=True)
def _reverse_path(tour, pos, u, v, log, state):
    """Reverse the tour path from node u forward to node v, or (the same cycle) its complement if shorter."""
    n = len(tour)
    length = (pos[v] - pos[u]) % n + 1
    if 2 * length <= n:
        _reverse(tour, pos, pos[u], length, log, state)
    elif length < n:
        _reverse(tour, pos, (pos[v] + 1) % n, n - length, log, state)


@njit(cache=True, inline="always")
def _push(x, queue, inq, state):
    """Append node x to the circular work queue unless it is already there (state[0] head, state[1] count)."""
    queue_push(queue, inq, state, x)


@njit(cache=True)
def _best_move(p, nbr, tour, pos, a, seg_max, tol):
    """The best improving candidate move that joins node ``a`` to one of its neighbours c.

    Returns (delta, kind, c, cn, i, length): kind 0 none; 1 2-opt adding (a,c),(succ a, succ c); 2 2-opt
    adding (a,c),(pred a, pred c); 3 Or-opt moving the segment of ``length`` nodes at position i (a at one
    end) between c and its tour neighbour cn, with a next to c."""
    n = len(tour)
    k = nbr.shape[1]
    pa = pos[a]
    sa, pra = tour[(pa + 1) % n], tour[(pa - 1) % n]
    d_sa, d_pra = _d(p, a, sa), _d(p, a, pra)
    best, kind, bc, bcn, bi, bl = -tol, 0, -1, -1, -1, 0
    d_ac = np.empty(k)
    d_csc = np.empty(k)
    d_cprc = np.empty(k)
    for jj in range(k):
        c = nbr[a, jj]
        pc = pos[c]
        sc, prc = tour[(pc + 1) % n], tour[(pc - 1) % n]
        dac = _d(p, a, c)
        d_ac[jj], d_csc[jj], d_cprc[jj] = dac, _d(p, c, sc), _d(p, c, prc)
        if c != sa and sc != a:
            delta = dac + _d(p, sa, sc) - d_sa - d_csc[jj]
            if delta < best:
                best, kind, bc, bcn = delta, 1, c, sc
        if c != pra and prc != a:
            delta = dac + _d(p, pra, prc) - d_pra - d_cprc[jj]
            if delta < best:
                best, kind, bc, bcn = delta, 2, c, prc
    for length in range(1, seg_max + 1):
        if n < length + 3:
            break
        for side in range(2 if length > 1 else 1):
            i = pa if side == 0 else (pa - length + 1) % n  # a first, or a last, in the segment
            j = (i + length - 1) % n
            y = tour[j] if side == 0 else tour[i]
            prev, nxt = tour[(i - 1) % n], tour[(j + 1) % n]
            removal = _d(p, prev, tour[i]) + _d(p, tour[j], nxt) - _d(p, prev, nxt)
            for jj in range(k):
                c = nbr[a, jj]
                pc = pos[c]
                if (pc - i) % n < length:
                    continue  # c inside the segment
                for side_c in range(2):
                    cn = tour[(pc + 1) % n] if side_c == 0 else tour[(pc - 1) % n]
                    if (pos[cn] - i) % n < length:
                        continue
                    d_ccn = d_csc[jj] if side_c == 0 else d_cprc[jj]
                    delta = d_ac[jj] + _d(p, y, cn) - d_ccn - removal
                    if delta < best:
                        best, kind, bc, bcn, bi, bl = delta, 3, c, cn, i, length
    return best, kind, bc, bcn, bi, bl


@njit(cache=True)
def _apply(p, tour, pos, a, kind, c, cn, i, length, queue, inq, log, state):
    """Carry out a move found by ``_best_move`` and queue the ends of every changed edge."""
    n = len(tour)
    if kind == 1:
        sa, sc = tour[(pos[a] + 1) % n], tour[(pos[c] + 1) % n]
        _reverse_path(tour, pos, sa, c, log, state)
        ends = (a, sa, c, sc, a, a)
    elif kind == 2:
        pra, prc = tour[(pos[a] - 1) % n], tour[(pos[c] - 1) % n]
        _reverse_path(tour, pos, a, prc, log, state)
        ends = (a, pra, c, prc, a, a)
    else:
        j = (i + length - 1) % n
        s, e = tour[i], tour[j]
        prev, nxt = tour[(i - 1) % n], tour[(j + 1) % n]
        y = e if s == a else s
        c_first = tour[(pos[c] + 1) % n] == cn  # the insertion edge runs c -> cn along the tour
        q = pos[c] if c_first else pos[cn]
        forward = (a if c_first else y) == s  # the block must start with s (else with e)
        m1, m2 = (q - j) % n, (i - 1 - q) % n
        if m1 <= m2:  # shift the m1 nodes after the segment back, the segment goes behind them
            _reverse(tour, pos, i, length + m1, log, state)
            _reverse(tour, pos, i, m1, log, state)
            if forward:
                _reverse(tour, pos, (i + m1) % n, length, log, state)
        else:  # shift the m2 nodes before the segment on, the segment goes ahead of them
            st = (q + 1) % n
            _reverse(tour, pos, st, m2 + length, log, state)
            _reverse(tour, pos, (st + length) % n, m2, log, state)
            if forward:
                _reverse(tour, pos, st, length, log, state)
        ends = (prev, nxt, s, e, c, cn)
    for x in ends:
        _push(x, queue, inq, state)


@njit(cache=True)
def _search(p, nbr, tour, pos, queue, inq, log, state, seg_max, tol, max_pops):
    """Pop dirty nodes and apply each one's best candidate move until the queue is empty or ``max_pops``
    pops are done; returns the total change of tour length (negative: shorter)."""
    n = len(tour)
    change = 0.0
    pops = 0
    while state[1] > 0 and pops < max_pops:
        a = queue[state[0]]
        state[0] = (state[0] + 1) % n
        state[1] -= 1
        inq[a] = False
        pops += 1
        delta, kind, c, cn, i, length = _best_move(p, nbr, tour, pos, a, seg_max, tol)
        if kind != 0:
            _apply(p, tour, pos, a, kind, c, cn, i, length, queue, inq, log, state)
            change += delta
            state[4] += 1  # moves applied
    state[5] += pops
    return change


@njit(cache=True)
def _kicks(p, nbr, tour, pos, queue, inq, log, state, seg_max, tol, count, max_seg, seed, max_pops):
    """Iterated local search: ``count`` times, swap two adjacent random tour segments of 1..max_seg nodes (a
    double bridge kept local), re-optimise around it, and undo it all unless the tour got shorter.

    Stops early, with the queue left non-empty, if one kick's re-optimisation takes over ``max_pops`` pops."""
    n = len(tour)
    np.random.seed(seed)  # noqa: NPY002 - numba kernels have their own seeded generator
    total = 0.0
    for _ in range(count):
        l1 = np.random.randint(1, max_seg + 1)  # noqa: NPY002
        l2 = np.random.randint(1, max_seg + 1)  # noqa: NPY002
        i = np.random.randint(0, n)  # noqa: NPY002
        b0, b1 = (i + 1) % n, (i + l1) % n
        c0, c1 = (i + l1 + 1) % n, (i + l1 + l2) % n
        a, dn = tour[i], tour[(i + l1 + l2 + 1) % n]
        ta, tb0, tb1, tc0, tc1 = tour[i], tour[b0], tour[b1], tour[c0], tour[c1]
        delta = (
            _d(p, ta, tc0)
            + _d(p, tc1, tb0)
            + _d(p, tb1, dn)
            - _d(p, ta, tb0)
            - _d(p, tb1, tc0)
            - _d(p, tc1, dn)
        )
        state[2], state[3] = 0, 0
        _reverse(tour, pos, b0, l1 + l2, log, state)  # B C -> C' B' -> C B' -> C B
        _reverse(tour, pos, b0, l2, log, state)
        _reverse(tour, pos, (b0 + l2) % n, l1, log, state)
        for x in (a, tb0, tb1, tc0, tc1, dn):
            _push(x, queue, inq, state)
        delta += _search(p, nbr, tour, pos, queue, inq, log, state, seg_max, tol, max_pops)
        if state[1] > 0:
            state[2] = -1
            return total
        logged = state[2]
        state[2] = -1
        if delta < -tol or state[3] == 1:
            total += delta
        else:  # every change was a reversal: replaying them backwards restores the tour exactly
            for k in range(logged - 1, -1, -1):
                _reverse(tour, pos, log[k, 0], log[k, 1], log, state)
    return total


# ---------------------------------------------------------------- drivers
def _stalled() -> SolverError:
    # every applied move shortens the tour, so the search ends; running on means a move is applied wrongly
    return SolverError("2-opt/Or-opt search did not converge: a move did not shorten the tour as computed")


def _run_search(p, nbr, tour, pos, queue, inq, log, state, tol, bar):
    """Run the queue dry in chunks (advancing the progress bar between them)."""
    limit = state[5] + 1000 * len(tour) + 1_000_000
    while state[1] > 0:
        pops = state[5]
        _search(p, nbr, tour, pos, queue, inq, log, state, OR_OPT_MAX, tol, _CHUNK)
        if bar is not None:
            bar.update(int(state[5] - pops))
        if state[5] > limit:
            raise _stalled()


def improve_tour(
    points,
    tour,
    *,
    k: int = DEFAULT_K,
    neighbours=None,
    kicks: int = 0,
    max_segment: int = 50,
    seed: int = 0,
    progress: bool = False,
) -> np.ndarray:
    """``tour`` improved by 2-opt and Or-opt (segments of 1..3 nodes, both orientations) moves among the
    candidates (each joins a node to one of its ``k`` nearest neighbours) until none is left that shortens it.

    ``kicks`` > 0 first runs that many iterated-local-search kicks (a random local double bridge of segments
    of up to ``max_segment`` nodes, kept only if the re-optimised tour is shorter; seeded by ``seed``). The
    result begins with ``tour[0]``."""
    p = _kernel_points(points)
    n = len(p)
    t = validate.permutation(tour, "tour", n)
    kicks = validate.integer(kicks, "kicks", low=0)
    max_segment = validate.integer(max_segment, "max_segment", low=1)
    seed = validate.integer(seed, "seed", low=0)
    if n <= 3:
        return t.copy()
    nbr = _neighbours_for(p, k, neighbours)
    tol = _tolerance(p)
    cur = t.copy()
    pos = np.empty(n, dtype=np.int64)
    pos[cur] = np.arange(n)
    queue, inq = cur.copy(), np.ones(n, dtype=bool)
    log = np.empty((_LOG_SIZE, 2), dtype=np.int64)
    # queue head, queue length, reversals logged (-1: not logging), log overflowed, moves applied, queue pops
    state = np.array([0, n, -1, 0, 0, 0], dtype=np.int64)
    with tqdm(desc="2-opt/Or-opt", unit="node", disable=not progress, leave=False) as bar:
        _run_search(p, nbr, cur, pos, queue, inq, log, state, tol, bar)
    seg = min(int(max_segment), (n - 2) // 2)
    if kicks and seg >= 1:
        chunk = 1000
        with tqdm(total=int(kicks), desc="kicks", unit="kick", disable=not progress, leave=False) as bar:
            for c0 in range(0, int(kicks), chunk):
                m = min(chunk, int(kicks) - c0)
                _kicks(
                    p,
                    nbr,
                    cur,
                    pos,
                    queue,
                    inq,
                    log,
                    state,
                    OR_OPT_MAX,
                    tol,
                    m,
                    seg,
                    (seed * 1_000_003 + c0) % (2**32),
                    1000 * n + 1_000_000,
                )
                if state[1] > 0:
                    raise _stalled()
                bar.update(m)
    while True:  # a node's candidate moves also change when its neighbours' tour edges do: sweep until still
        moves = state[4]
        queue[:], inq[:] = cur, True
        state[0], state[1] = 0, n
        _run_search(p, nbr, cur, pos, queue, inq, log, state, tol, None)
        if state[4] == moves:
            break
    return np.roll(cur, -int(pos[t[0]]))


def solve_tour(
    points,
    start: int = 0,
    *,
    k: int = DEFAULT_K,
    kicks: int | None = None,
    seed: int = 0,
    progress: bool = False,
) -> np.ndarray:
    """A short closed tour from ``start``: the nearest-neighbour tour, then ``improve_tour`` (``kicks``
    defaults to one per point). Memory and time grow about linearly with the number of points."""
    p = _kernel_points(points)
    n = len(p)
    start = validate.index(start, "start node", n)
    if n <= 3:
        return np.roll(np.arange(n, dtype=np.int64), -start)
    nbr = neighbour_lists(p, k)
    t = _nearest_neighbour(p, nbr, start)
    kicks = n if kicks is None else kicks
    return improve_tour(p, t, neighbours=nbr, kicks=kicks, seed=seed, progress=progress)
