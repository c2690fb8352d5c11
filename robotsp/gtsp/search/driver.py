"""The search's Python side: its parameters and statistics, the kernel's arrays for one search, and
``improve``, which runs the descent and then the iterated local search in batches of rounds (with a C-space
TSP event now and then) until its CPU budget or round count is spent."""

from __future__ import annotations

import time
from collections.abc import Collection, Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from ... import validate
from ...errors import InputError, SolverError
from ...kernel_lock import compiling
from ...sequence import check_layers, closed_path_cost, shortest_layered_path
from .local_search import cluster_opt, descend, local_search, mode_kick, new_dp, rand, rounds, settle
from .moves import ALL_MOVES, GAIN, Move, new_work
from .pool import CostFn, Pool, check_symmetric, neighbour_pairs
from .tour import (
    N_COUNTS,
    Count,
    clear_queue,
    copy_state,
    new_queue,
    new_tour,
    push_all,
    refresh_all,
    set_tour,
)
from .tour import tour_cost as kernel_tour_cost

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


@dataclass(frozen=True)
class SearchParams:
    """How one search runs: its end (CPU seconds from entry and/or rounds), seed, candidate neighbours per
    target, the move types and whether every change is checked against a recomputation (slow; tests)."""

    time_limit: float | None = 2.0
    rounds: int | None = None
    seed: int = 0
    neighbours: int = 8
    moves: Move = ALL_MOVES
    verify: bool = False

    def __post_init__(self):
        if self.time_limit is None and self.rounds is None:
            raise InputError("give a time_limit or a number of rounds: the search has no other end")
        if self.time_limit is not None:
            object.__setattr__(
                self, "time_limit", validate.number(self.time_limit, "time_limit (CPU s)", low=0)
            )
        if self.rounds is not None:
            object.__setattr__(self, "rounds", validate.integer(self.rounds, "rounds", low=0))
        object.__setattr__(self, "seed", validate.seed(self.seed))
        object.__setattr__(self, "neighbours", validate.integer(self.neighbours, "neighbours", low=1))
        object.__setattr__(self, "moves", _move_mask(self.moves))
        object.__setattr__(self, "verify", bool(self.verify))


def _move_mask(moves: Collection[Move] | Move) -> Move:
    items = [moves] if isinstance(moves, Move) else list(moves)
    mask = Move(0)
    for mv in items:
        if not isinstance(mv, Move):
            raise InputError(f"moves must be robotsp.gtsp.search.Move values, got {mv!r}")
        mask |= mv
    if not mask:
        raise InputError("moves is empty: give at least one Move")
    return mask


@dataclass(frozen=True)
class MoveCounts:
    """Improving moves a search applied, by kind."""

    two_opt: int = 0
    or_opt: int = 0
    swap: int = 0


@dataclass(frozen=True)
class KickCounts:
    """Kicks a search applied: double bridges of the tour, and configuration kicks (a target's choice)."""

    double_bridge: int = 0
    configuration: int = 0


@dataclass(frozen=True)
class SearchStats:
    """What a search did: rounds, applied moves and kicks, events, cluster optimisations, the cost after
    each phase and the anytime curve (CPU s from entry, best cost), and where the CPU time went."""

    seed: int
    neighbours: int
    rounds: int = 0
    moves: MoveCounts = MoveCounts()
    kicks: KickCounts = KickCounts()
    events: int = 0
    cluster_opt: int = 0
    improving_rounds: int = 0
    walked_rounds: int = 0
    evaluations: int = 0
    dp_evaluations: int = 0
    pool_pairs: int = 0
    phases: tuple[tuple[str, float], ...] = ()
    anytime: tuple[tuple[float, float], ...] = ()
    start_dp_time: float = 0.0
    compile_time: float = 0.0
    pool_time: float = 0.0
    cpu_time: float = 0.0

    def as_dict(self) -> dict:
        """The statistics as plain JSON-ready values."""
        d = asdict(self)
        d["phases"], d["anytime"] = [tuple(p) for p in self.phases], [tuple(a) for a in self.anytime]
        return d


@dataclass(frozen=True)
class SearchResult:
    """A GTSP tour found by ``improve``: targets 0..n-1 in visiting order, the chosen index into each
    target's layer (aligned with ``order``), its closed-tour cost home -> ... -> home, and statistics."""

    order: np.ndarray
    choice: np.ndarray
    cost: float
    start_cost: float
    stats: SearchStats = field(default_factory=lambda: SearchStats(seed=0, neighbours=0))

    def __post_init__(self):
        order, choice = np.asarray(self.order), np.asarray(self.choice)
        if order.ndim != 1 or choice.shape != order.shape:
            raise SolverError(f"SearchResult: order/choice shapes {order.shape}/{choice.shape} differ")
        if not np.array_equal(np.sort(order), np.arange(len(order))):
            raise SolverError("SearchResult: order is not a permutation of the targets")
        if (choice < 0).any():
            raise SolverError("SearchResult: negative configuration index")
        if not (np.isfinite(self.cost) and self.cost >= 0):
            raise SolverError(f"SearchResult: cost {self.cost!r} is not a finite non-negative number")

    @property
    def info(self) -> dict:
        """The statistics as a dict (``stats.as_dict()``)."""
        return self.stats.as_dict()


class Search:
    """One search: the pool, the kernel's arrays (current and best tour, scratch space), its settings."""

    def __init__(self, mats, home, cost: CostFn, order, choice, points, params: SearchParams):
        n = len(mats)
        n1 = n + 1
        self.nodes = [home[None, :]] + list(mats)
        self.cost = cost
        Q = np.vstack([mats[t][c] for t, c in zip(order, choice)])[np.argsort(order)]
        check_symmetric(cost, mats[order[0]], mats[order[1]])
        ids = np.concatenate([[0], order + 1]).astype(np.int64)
        self.pool = Pool(self.nodes, cost, params.neighbours)
        sq = float(np.mean(self.pool.m[1:].astype(float) ** 2))
        near = min(POOL_FACTOR * params.neighbours, max(4, int(POOL_ENTRIES / (n * sq))))
        home_pairs = np.column_stack([np.zeros(n, np.int64), np.arange(1, n + 1)])
        tour_pairs = np.column_stack([ids, np.roll(ids, -1)])
        self.pool.add(np.vstack([neighbour_pairs(points, Q, cost, near) + 1, home_pairs, tour_pairs]))
        self.P = self.pool.view()
        cfg = np.zeros(n1, np.int64)
        cfg[order + 1] = choice
        self.S = new_tour(ids, cfg)
        mmax = int(self.pool.m.max())
        self.W, self.Q, self.D = new_work(n1, mmax), new_queue(n1), new_dp(n1, mmax)
        self.fs = np.zeros(2)  # [current cost, best cost]
        self.rs = np.array([np.uint64(0x9E3779B97F4A7C15) ^ np.uint64(2 * params.seed + 1)], np.uint64)
        refresh_all(self.P, self.S)
        self.fs[:] = kernel_tour_cost(self.P, self.S)
        self.B = type(self.S)(*(x.copy() for x in self.S))
        self.counters = np.zeros(N_COUNTS, np.int64)
        self.mask, self.verify = int(params.moves) | GAIN, params.verify
        self.eps = _REL_EPS * max(float(self.fs[0]), 1e-300)

    @property
    def cost_now(self) -> float:
        return float(self.fs[0])

    @property
    def best_cost(self) -> float:
        return float(self.fs[1])

    def kicks(self) -> int:
        return int(self.counters[Count.BRIDGE] + self.counters[Count.MODE])

    def local_search(self, everything: bool) -> None:
        """Local search (every target queued, or those queued already) until no move gains."""
        if everything:
            push_all(self.S, self.Q)
        local_search(self.P, self.S, self.W, self.Q, self.fs, self.counters, self.mask, self.eps, self.verify)
        self._check()

    def cluster_opt(self) -> bool:
        """Exact configuration choice for the current order; True if it gained."""
        gained = cluster_opt(
            self.P, self.S, self.Q, self.D, self.fs, self.counters, self.eps, self.verify, False
        )
        self._check()
        return gained

    def keep_as_best(self) -> None:
        self.fs[0] = kernel_tour_cost(self.P, self.S)
        self.fs[1] = self.fs[0]
        copy_state(self.S, self.B)

    def rounds(self, k: int) -> None:
        rounds(
            self.P, self.S, self.B, self.W, self.Q, self.D, self.fs, self.rs, self.counters, k, self.mask,
            round(1000 * MODE_KICK_SHARE), MODE_KICK_SPAN, SLACK, self.eps, self.verify,
        )  # fmt: skip
        self._check()

    def event(self) -> None:
        """From the best tour: a configuration kick, then LKH's TSP over the configurations as they then are
        (C-space, every pair), then the descent; settled like a round. The new tour's legs join the pool."""
        from ...tsp import solve_tsp

        S, B, fs, rs = self.S, self.B, self.fs, self.rs
        copy_state(B, S)
        fs[0] = fs[1]
        mode_kick(self.P, S, self.Q, self.D, fs, rs, self.counters, MODE_KICK_SPAN, self.verify)
        clear_queue(self.Q)
        ids, cfg = S.tour.copy(), S.cfg
        Qc = np.vstack([self.nodes[x][cfg[x]] for x in ids])
        Dm = np.asarray(self.cost(Qc, Qc), float)
        finite = np.isfinite(Dm)
        Dm = np.where(finite, Dm, 10.0 * len(ids) * float(Dm[finite].max(initial=1.0)))
        tour = solve_tsp(dist=(Dm + Dm.T) / 2, solver="lkh", start=0, seed=int(rand(rs) % (2**31 - 2))).tour
        new = ids[np.asarray(tour)]
        if self.pool.add(np.column_stack([new, np.roll(new, -1)])):
            self.P = self.pool.view()
        P = self.P
        set_tour(P, S, fs, new)
        push_all(S, self.Q)
        descend(P, S, self.W, self.Q, self.D, fs, self.counters, self.mask, self.eps, self.verify)
        settle(P, S, B, fs, self.counters, SLACK)
        clear_queue(self.Q)
        self.counters[Count.EVENTS] += 1
        self._check()

    def best(self) -> tuple[np.ndarray, np.ndarray]:
        tour, cfg = self.B.tour, self.B.cfg
        return tour[1:] - 1, cfg[tour[1:]]

    def _check(self) -> None:
        if self.counters[Count.ERROR]:
            raise SolverError(
                "the GTSP search's running tour cost or permutation diverged from a recomputation"
            )


_WARM = {"done": False}


def warm_up() -> float:
    """Compile the search kernel (or load it from numba's on-disk cache) by a tiny search, one process at a
    time (``robotsp.kernel_lock.compiling``); the CPU seconds that took (0 once warm). ``improve`` calls it
    before starting its clock."""
    if _WARM["done"]:
        return 0.0
    with compiling("gtsp"):
        return _warm_up()


def _warm_up() -> float:
    t0 = time.process_time()
    rng = np.random.default_rng(0)
    layers = [rng.uniform(-1, 1, (3, 2)) for _ in range(6)]

    def cost(A, B):
        return np.abs(A[:, None, :] - B[None, :, :]).max(axis=-1)

    params = SearchParams(time_limit=None, rounds=12, seed=0, neighbours=4, verify=True)
    _improve(layers, np.zeros(2), cost, np.arange(6), None, rng.uniform(-1, 1, (6, 3)), params)
    _WARM["done"] = True
    return time.process_time() - t0


def tour_cost(layers: Sequence[np.ndarray], home: np.ndarray, cost: CostFn, order, choice) -> float:
    """Closed-tour cost home -> layers[order[0]][choice[0]] -> ... -> home, one ``cost`` call per leg."""
    return closed_path_cost(home, [np.asarray(layers[t], float)[c] for t, c in zip(order, choice)], cost)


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
    params = SearchParams(time_limit, rounds, seed, neighbours, moves, verify)
    compile_cpu = warm_up()
    return _improve(layers, home, cost, order, choice, points, params, compile_cpu)


def _start(layers, home, order, choice, points, cost):
    """The checked inputs, the start choice (Step 2's, if not given) and the CPU seconds it took."""
    home = np.asarray(home, float).reshape(-1)
    if home.size == 0 or not np.isfinite(home).all():
        raise InputError("home must be one finite configuration")
    mats = check_layers(layers, home.size)
    n = len(mats)
    if n > MAX_TARGETS:
        raise InputError(f"improve handles up to {MAX_TARGETS} targets, got {n}")
    sizes = np.array([len(L) for L in mats], np.int64)
    order = validate.permutation(order, "order", n, what="target")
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
    return mats, home, order, _check_choice(choice, order, sizes), points, start_dp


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


def _improve(
    layers, home, cost, order, choice, points, params: SearchParams, compile_cpu=0.0
) -> SearchResult:
    t0 = time.process_time()
    mats, home, order, choice, points, start_dp = _start(layers, home, order, choice, points, cost)
    n = len(mats)
    ts = time.process_time()
    start_cost = tour_cost(mats, home, cost, order, choice)
    recompute = time.process_time() - ts
    base = dict(
        seed=params.seed, neighbours=params.neighbours, start_dp_time=start_dp, compile_time=compile_cpu
    )
    phases: list[tuple[str, float]] = [("start", start_cost)]
    anytime: list[tuple[float, float]] = [(time.process_time() - t0, start_cost)]
    if n <= 1:
        stats = SearchStats(
            **base, phases=tuple(phases), anytime=tuple(anytime), cpu_time=time.process_time() - t0
        )
        return SearchResult(order, choice, start_cost, start_cost, stats)

    tp = time.process_time()
    search = Search(mats, home, cost, order, choice, points, params)
    pool_time = time.process_time() - tp

    # the descent: local search and cluster optimisation in turn, until neither gains
    search.local_search(everything=True)
    phases.append(("local_search", search.cost_now))
    while search.cluster_opt():
        phases.append(("cluster_opt", search.cost_now))
        search.local_search(everything=False)
        phases.append(("local_search", search.cost_now))
    search.keep_as_best()
    anytime.append((time.process_time() - t0, search.best_cost))
    _iterate(search, params, n, t0, 1.5 * recompute + 0.002, anytime)

    out_order, out_choice = search.best()
    final = tour_cost(mats, home, cost, out_order, out_choice)
    if final > start_cost:  # cannot happen but for rounding: keep the start
        out_order, out_choice, final = order, choice, start_cost
    phases.append(("iterated", final))
    c = search.counters
    stats = SearchStats(
        **base,
        rounds=int(c[Count.ROUNDS]),
        moves=MoveCounts(int(c[Count.TWO_OPT]), int(c[Count.OR_OPT]), int(c[Count.SWAP])),
        kicks=KickCounts(int(c[Count.BRIDGE]), int(c[Count.MODE])),
        events=int(c[Count.EVENTS]),
        cluster_opt=int(c[Count.CLUSTER]),
        improving_rounds=int(c[Count.IMPROVED]),
        walked_rounds=int(c[Count.WALKED]),
        evaluations=int(c[Count.EVALS]),
        dp_evaluations=int(c[Count.DP]),
        pool_pairs=len(search.pool.keys),
        phases=tuple(phases),
        anytime=tuple(anytime),
        pool_time=pool_time,
        cpu_time=time.process_time() - t0,
    )
    return SearchResult(out_order.copy(), out_choice.copy(), final, start_cost, stats)


def _iterate(search: Search, params: SearchParams, n: int, t0: float, reserve: float, anytime: list) -> None:
    """The iterated local search in batches of rounds, the CPU clock read between batches (``reserve``
    seconds kept for the final cost from scratch); a C-space TSP event after every ``every`` rounds."""
    time_limit, rounds = params.time_limit, params.rounds
    every = max(10, int(EVENT_RATE * n * n)) if n <= EVENT_MAX_TARGETS else 0
    done, batch, per_round, slowest, event_time, fails = 0, 1, None, 0.0, None, 0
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
        before, kicked = search.best_cost, search.kicks()
        tb = time.process_time()
        search.rounds(batch)
        spent = time.process_time() - tb
        done += batch
        last = spent / batch
        per_round = last if per_round is None else max(last, 0.5 * (per_round + last))
        slowest = max(slowest, last)
        fails = 0 if search.kicks() > kicked else fails + batch
        if every and done % every == 0:
            te = time.process_time()
            # (before the first event, its time is guessed from LKH's growth and the rounds' time)
            guess = event_time if event_time is not None else _EVENT_GUESS * n * n + 20 * per_round
            if time_limit is None or time_limit - (te - t0) - reserve > 1.5 * guess:
                search.event()
                event_time = time.process_time() - te
        if search.best_cost < before:
            anytime.append((time.process_time() - t0, search.best_cost))
        if fails >= 32:  # no kick possible in 32 rounds running: the search cannot move on
            break
        if time_limit is None:
            batch = min(2 * batch, 4096)
