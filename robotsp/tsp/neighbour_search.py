"""Step 1 at scale: neighbour-list tour construction and 2-opt + Or-opt local search on (n, d) points.

Nothing here holds an n×n matrix: distances are computed on the fly from coordinates, candidate moves
join a node to one of its k nearest neighbours (scipy's ``cKDTree``), and a queue of "dirty" nodes
(don't-look bits) keeps the work near recent changes. The tour is an int array with an inverse
position array; every move is carried out as reversals of cyclic position ranges, so a move can be
undone by replaying its reversals backwards (the iterated search's kicks rely on that).

The inner loops are compiled kernels (``neighbour_kernels``; built ahead of time at install, else by numba's
JIT at first use): the local search visits each node's candidate list many times over, which costs
microseconds in compiled code and would cost milliseconds per node in Python.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree
from tqdm.auto import tqdm

from .. import validate
from ..errors import InputError, SolverError
from .ahead_of_time import kernels

DEFAULT_K = 10  # candidate neighbours per node; 8 covers a grid's first ring, 10 a little more
OR_OPT_MAX = 3  # Or-opt moves segments of 1..3 nodes
_TOL = 1e-12  # a move must gain more than this (times the points' extent) to count as improving
_LOG_SIZE = 1 << 16  # reversals one kick may log for its undo; more and the kick is kept as it is
_CHUNK = 1 << 16  # queue pops per kernel call, so a progress bar can advance between calls


# ---------------------------------------------------------------- checks and small helpers
def _tolerance(p: np.ndarray) -> float:
    return _TOL * max(1.0, float(np.ptp(p, axis=0).max()) if len(p) > 1 else 1.0)


def _writable(a: np.ndarray) -> np.ndarray:
    """``a``, or a copy where it is read-only: the kernels take writable arrays (the compiled module refuses a
    read-only one, and the JIT would compile each kernel a second time for it, e.g. a frozen ``Tasks``')."""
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
    k = kernels()
    k.visit(start, visited, tour, 0, unv, where)
    filled, fallback = 1, None
    while True:
        filled = k.nn_walk(p, nbr, visited, tour, filled, unv, where, scan_below)
        if filled == n:
            return tour
        if fallback is None:
            fallback = _Unvisited(p, visited)
        k.visit(fallback.nearest(p[tour[filled - 1]], n - filled), visited, tour, filled, unv, where)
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


# ---------------------------------------------------------------- drivers
def _stalled() -> SolverError:
    # every applied move shortens the tour, so the search ends; running on means a move is applied wrongly
    return SolverError("2-opt/Or-opt search did not converge: a move did not shorten the tour as computed")


def _run_search(p, nbr, tour, pos, queue, inq, log, state, tol, bar):
    """Run the queue dry in chunks (advancing the progress bar between them)."""
    limit = state[5] + 1000 * len(tour) + 1_000_000
    search = kernels().search
    while state[1] > 0:
        pops = state[5]
        search(p, nbr, tour, pos, queue, inq, log, state, OR_OPT_MAX, tol, _CHUNK)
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
        kicks_kernel, chunk = kernels().kicks, 1000
        with tqdm(total=int(kicks), desc="kicks", unit="kick", disable=not progress, leave=False) as bar:
            for c0 in range(0, int(kicks), chunk):
                m = min(chunk, int(kicks) - c0)
                kicks_kernel(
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
