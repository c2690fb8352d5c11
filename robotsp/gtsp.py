"""GTSP solvers for the robotic task sequencing problem (RTSP as a generalised TSP).

Every configuration of every target is a node; the home configuration is node 0 and its own cluster,
target i is cluster i+1. A tour visits one node per cluster; its cost is the closed tour
home -> ... -> home under the edge-cost function. Solvers (by name, in ``GTSP_SOLVERS``):

- ``lkh``: LKH-3 (through elkai) on the Noon-Bean ATSP, in a child process under a wall-clock limit
  (the GLKH baseline of the RoboTSP paper);
- ``pyvrp``: PyVRP's iterated local search with one mutually exclusive client group per target;
- ``exact``: Held-Karp dynamic programme, optimal, small instances only.
"""
from __future__ import annotations

import math
import multiprocessing as mp
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .errors import InputError, RobotspError
from .registry import Registry
from .sequence import check_layers

try:  # CPU time of reaped child processes (POSIX only)
    import resource
except ImportError:  # pragma: no cover - Windows
    resource = None

__all__ = [
    "GTSPResult", "GTSPAnswerError", "GTSP_SOLVERS", "MAX_EXACT_TARGETS", "MAX_EXACT_WORK",
    "LKH_EFFORT", "PYVRP_EFFORT", "build_gtsp", "noon_bean", "atsp_to_gtsp_tour",
    "gtsp_to_atsp_tour", "gtsp_tour_cost", "solve_gtsp", "check_gtsp_answer",
]

#: name -> f(D, cluster, *, time_limit, seed, effort, progress) -> (nodes | None, optimal, stopped, info)
GTSP_SOLVERS: Registry = Registry("GTSP solver")

#: ``exact`` refuses instances with more targets than this ...
MAX_EXACT_TARGETS = 12
#: ... or whose Held-Karp work 2^n * N^2 (n targets, N nodes incl. home) exceeds this.
MAX_EXACT_WORK = 10**9

#: LKH effort level -> (RUNS, MAX_TRIALS as a function of (N nodes, K clusters)). "high" is LKH's default.
LKH_EFFORT: dict[str, tuple[int, Callable[[int, int], int]]] = {
    "low": (1, lambda N, K: max(10, K)),
    "medium": (1, lambda N, K: N),
    "high": (10, lambda N, K: N),
}
#: PyVRP effort level -> iterations without improvement before stopping (None: run to the time limit).
PYVRP_EFFORT: dict[str, int | None] = {"low": 2_000, "medium": 20_000, "high": None}

# LKH-3 keeps costs in C ints and, for an ATSP, uses INT_MAX/2/PRECISION as its own "infinity"; with
# PRECISION = 1 we scale so the largest Noon-Bean arc (the forbidden value 2M + max D) is <= 2^27,
# leaving ample headroom for the ascent's pi penalties added to every arc.
_LKH_INT_BUDGET = 2**27
# PyVRP sums int64 distances; the largest finite edge is scaled to this many units.
_PYVRP_RESOLUTION = 10**6


class GTSPAnswerError(RobotspError):
    """A solver's answer is not a valid RTSP tour (a target missed, repeated, or a foreign configuration)."""


@dataclass(frozen=True)
class GTSPResult:
    """One GTSP answer: visiting order and configuration choice per target, with its recomputed cost."""

    order: np.ndarray       # (n,) target indices (into layers) in visiting order, home excluded
    choice: np.ndarray      # (n,) configuration index within layers[order[k]], aligned with order
    cost: float             # closed tour cost home -> order -> home, recomputed from the cost function
    optimal: bool           # proven optimal (exact solver only)
    stopped_by_limit: bool  # the time limit ended the run; lkh killed: order empty, cost inf
    solver: str
    cpu_time: float         # seconds: this process + reaped child processes (see info["cpu_time_kind"])
    info: dict = field(default_factory=dict)


# ----------------------------------------------------------------------------------------------
# Problem construction and the Noon-Bean transformation
# ----------------------------------------------------------------------------------------------

def build_gtsp(layers: Sequence[np.ndarray], home: np.ndarray, cost: Callable) -> tuple[np.ndarray, np.ndarray]:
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


def _cluster_successor(cluster: np.ndarray) -> np.ndarray:
    """succ[u]: the next node of u's cluster in the cluster's cycle (node order within the cluster)."""
    cluster = np.asarray(cluster)
    order = np.argsort(cluster, kind="stable")
    cs = cluster[order]
    starts = np.r_[True, cs[1:] != cs[:-1]]
    ends = np.r_[cs[1:] != cs[:-1], True]
    succ = np.empty(len(cluster), dtype=np.int64)
    succ[order] = np.roll(order, -1)
    succ[order[ends]] = order[starts]
    return succ


def _members(cluster: np.ndarray) -> list[np.ndarray]:
    """Node indices of each cluster 0..K-1."""
    order = np.argsort(cluster, kind="stable")
    counts = np.bincount(cluster)
    return np.split(order, np.cumsum(counts)[:-1])


def noon_bean(D: np.ndarray, cluster: np.ndarray, big_M=None) -> tuple[np.ndarray, float | int]:
    """Noon-Bean transformation of the GTSP (D, cluster) into an ATSP matrix A, and its big M.

    Each cluster's nodes form a zero-cost cycle u -> succ(u); an arc u -> v between clusters costs
    D[succ(u), v] + M, so entering a cluster at x, walking its cycle and leaving from pred(x) costs
    exactly the GTSP edge out of x. M = sum over clusters of their largest outgoing inter-cluster arc
    + 1 exceeds every GTSP tour cost, so an optimal ATSP tour is cluster-contiguous and costs
    (#clusters * M + GTSP cost). Other arcs (intra-cluster non-successor, diagonal) get 2M + max D.
    Integer D gives an integer A (int64) and M.
    """
    D = np.asarray(D)
    cluster = np.asarray(cluster)
    integer = np.issubdtype(D.dtype, np.integer)
    if not integer and not np.isfinite(D).all():
        raise InputError("noon_bean needs finite costs; replace infinite edges by a large value first")
    D = D.astype(np.int64 if integer else float, copy=False)
    succ = _cluster_successor(cluster)
    members = _members(cluster)
    if big_M is None:
        big_M = 1
        for nodes in members:
            rows = D[nodes].copy()
            rows[:, nodes] = 0
            big_M += rows.max()
        big_M = int(big_M) if integer else float(big_M)
    forbidden = 2 * big_M + D.max()
    A = D[succ] + big_M
    for nodes in members:
        A[np.ix_(nodes, nodes)] = forbidden
    multi = succ != np.arange(len(cluster))
    A[np.flatnonzero(multi), succ[multi]] = 0
    return A, big_M


def gtsp_to_atsp_tour(nodes: Sequence[int], cluster: np.ndarray) -> np.ndarray:
    """The Noon-Bean ATSP tour of a GTSP tour: each chosen node x expands to x, succ(x), ..., pred(x)."""
    succ = _cluster_successor(cluster)
    sizes = np.bincount(cluster)
    out = []
    for x in nodes:
        x = int(x)
        for _ in range(sizes[cluster[x]]):
            out.append(x)
            x = int(succ[x])
    return np.asarray(out, dtype=np.int64)


def atsp_to_gtsp_tour(atsp_tour: Sequence[int], cluster: np.ndarray) -> np.ndarray:
    """GTSP node sequence (one node per cluster, cluster 0 first) of a Noon-Bean ATSP tour.

    Each cluster's node is the first node of its block (where the tour enters it). A tour that is
    not cluster-contiguous still maps to a valid sequence: clusters by first appearance, each with
    the entry node of its first block.
    """
    t = np.asarray(atsp_tour, dtype=np.int64)
    c = np.asarray(cluster)[t]
    change = np.flatnonzero(c != np.roll(c, 1))  # positions where a new block starts
    if len(change) == 0:
        return t[:1].copy()
    starts = t[change]
    seen: dict[int, int] = {}
    for node in starts:
        seen.setdefault(int(cluster[node]), int(node))
    seq = list(seen.values())
    first = min(seen)  # rotate so the lowest cluster id (home, 0) comes first
    k = seq.index(seen[first])
    return np.asarray(seq[k:] + seq[:k], dtype=np.int64)


def _is_proper_noon_bean(atsp_tour: np.ndarray, cluster: np.ndarray) -> bool:
    """True if the ATSP tour is cluster-contiguous and walks each cluster along its zero-cost cycle."""
    t = np.asarray(atsp_tour, dtype=np.int64)
    nxt = np.roll(t, -1)
    same = cluster[t] == cluster[nxt]
    K = len(np.unique(cluster))
    if int((~same).sum()) != K:
        return False
    succ = _cluster_successor(cluster)
    return bool(np.all(succ[t[same]] == nxt[same]))


def gtsp_tour_cost(D: np.ndarray, nodes: Sequence[int]) -> float:
    """Cost of the closed tour nodes[0] -> nodes[1] -> ... -> nodes[0]."""
    nodes = np.asarray(nodes, dtype=np.int64)
    if len(nodes) == 0:
        return 0.0
    return float(D[nodes, np.roll(nodes, -1)].sum())


def _best_choice_for_order(D: np.ndarray, members: list[np.ndarray], clusters: Sequence[int]) -> np.ndarray:
    """Optimal node per cluster for a fixed cluster order after home (node 0): a layered shortest path."""
    val = D[0, members[clusters[0]]]
    back = []
    for a, b in zip(clusters[:-1], clusters[1:]):
        tot = val[:, None] + D[np.ix_(members[a], members[b])]
        arg = np.argmin(tot, axis=0)
        val = tot[arg, np.arange(tot.shape[1])]
        back.append(arg)
    k = int(np.argmin(val + D[members[clusters[-1]], 0]))
    picks = [k]
    for arg in reversed(back):
        k = int(arg[k])
        picks.append(k)
    picks.reverse()
    return np.asarray([0] + [int(members[c][i]) for c, i in zip(clusters, picks)], dtype=np.int64)


# ----------------------------------------------------------------------------------------------
# Public entry point and answer check
# ----------------------------------------------------------------------------------------------

def solve_gtsp(layers: Sequence[np.ndarray], home: np.ndarray, cost: Callable, solver: str = "lkh", *,
               time_limit: float = 60.0, seed: int = 0, effort=None, progress: bool = False) -> GTSPResult:
    """Solve the RTSP as a GTSP with the named solver ("lkh", "pyvrp", "exact").

    ``time_limit`` (wall-clock seconds) covers the solver, not building the cost matrix (its time is
    info["build_time"]). ``effort``: "low" / "medium" (default) / "high" or an int (see LKH_EFFORT,
    PYVRP_EFFORT); ignored by ``exact``. The answer is checked with check_gtsp_answer.
    """
    fn = GTSP_SOLVERS.get(solver)
    if not (isinstance(time_limit, (int, float)) and time_limit > 0):
        raise InputError(f"time_limit must be a positive number of seconds, got {time_limit!r}")
    t_build = time.perf_counter()
    D, cluster = build_gtsp(layers, home, cost)
    build_time = time.perf_counter() - t_build
    n = len(layers)
    sizes = np.bincount(cluster)
    offsets = np.cumsum(sizes)[:-1]  # offsets[t] = first node of target t (cluster t+1)

    wall0, cpu0, child0 = time.perf_counter(), time.process_time(), _children_cpu()
    if n <= 1:  # nothing to sequence: the best single configuration (or the empty tour)
        nodes = np.array([0]) if n == 0 else _best_choice_for_order(D, _members(cluster), [1])
        optimal, stopped, info = True, False, {"trivial": True}
    else:
        nodes, optimal, stopped, info = fn(D, cluster, time_limit=float(time_limit), seed=int(seed),
                                           effort=effort, progress=progress)
    cpu_time = (time.process_time() - cpu0) + (_children_cpu() - child0)
    info = {**info, "build_time": build_time, "wall_time": time.perf_counter() - wall0,
            "num_nodes": int(len(cluster)), "num_targets": n,
            "cpu_time_kind": "CPU (user+sys) of this process plus its reaped child processes"
            if resource is not None else "CPU of this process only (child CPU unavailable)"}

    if nodes is None:
        result = GTSPResult(np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), math.inf,
                            False, stopped, solver, cpu_time, info)
        return result
    nodes = np.asarray(nodes, dtype=np.int64)
    order = cluster[nodes[1:]] - 1
    choice = nodes[1:] - offsets[order]
    result = GTSPResult(order, choice, gtsp_tour_cost(D, nodes), bool(optimal), bool(stopped), solver,
                        cpu_time, info)
    check_gtsp_answer(result, layers)
    return result


def check_gtsp_answer(result: GTSPResult, layers: Sequence[np.ndarray]) -> None:
    """Raise GTSPAnswerError unless every target is visited exactly once with one of its own configurations."""
    n = len(layers)
    order = np.asarray(result.order)
    choice = np.asarray(result.choice)
    if n and len(order) == 0:
        raise GTSPAnswerError(f"{result.solver} returned no tour (stopped_by_limit={result.stopped_by_limit})")
    if order.shape != (n,) or choice.shape != (n,):
        raise GTSPAnswerError(f"{result.solver}: order/choice have shapes {order.shape}/{choice.shape}, expected ({n},)")
    if n == 0:
        return
    if not (np.issubdtype(order.dtype, np.integer) and np.issubdtype(choice.dtype, np.integer)):
        raise GTSPAnswerError(f"{result.solver}: order and choice must be integer arrays")
    counts = np.bincount(order[(order >= 0) & (order < n)], minlength=n)
    if np.any(order < 0) or np.any(order >= n) or np.any(counts != 1):
        bad = np.flatnonzero(counts != 1)
        raise GTSPAnswerError(f"{result.solver}: targets not visited exactly once: {bad.tolist()[:10]}")
    m = np.asarray([len(layers[t]) for t in order])
    wrong = np.flatnonzero((choice < 0) | (choice >= m))
    if len(wrong):
        k = int(wrong[0])
        raise GTSPAnswerError(f"{result.solver}: target {int(order[k])} got configuration {int(choice[k])}, "
                              f"but its layer has {int(m[k])}")


def _children_cpu() -> float:
    """User+sys CPU seconds of this process's terminated, waited-for children."""
    if resource is None:
        return 0.0
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _effort_name(effort, table: dict) -> str | int:
    if effort is None:
        return "medium"
    if isinstance(effort, str):
        if effort not in table:
            raise InputError(f"unknown effort {effort!r}; choose one of: {', '.join(table)} or a positive int")
        return effort
    if isinstance(effort, (int, np.integer)) and not isinstance(effort, bool) and effort > 0:
        return int(effort)
    raise InputError(f"effort must be one of {', '.join(table)} or a positive int, got {effort!r}")


def _finite_costs(D: np.ndarray) -> tuple[np.ndarray, int]:
    """D with infinite edges replaced by 10 * (largest finite edge) + 1 (penalised, not forbidden)."""
    inf = ~np.isfinite(D)
    if not inf.any():
        return D, 0
    fin = D[~inf]
    D = D.copy()
    D[inf] = 10.0 * (fin.max() if fin.size else 1.0) + 1.0
    return D, int(inf.sum())


# ----------------------------------------------------------------------------------------------
# lkh: LKH-3 (elkai) on the Noon-Bean ATSP, in a killable child process
# ----------------------------------------------------------------------------------------------

def _mp_context():
    """'fork' on Linux (no pickling of the big matrix, no re-import of __main__), else 'spawn'."""
    if sys.platform.startswith("linux") and "fork" in mp.get_all_start_methods():
        return mp.get_context("fork")
    return mp.get_context("spawn")


def _lkh_child(conn, A: np.ndarray, params: str, deadline: float | None) -> None:
    """Child process: write A as an LKH ATSP problem, solve it with elkai, send back (status, tour, info).

    LKH's TOTAL_TIME_LIMIT (checked between LK steps, counting its preprocessing) gets 80% of the
    remaining wall clock times this process's CPU share (measured while writing the problem text),
    because LKH measures CPU seconds; so it normally returns its best tour in time. The parent's kill
    covers what LKH cannot interrupt (parsing, the ascent). LKH's trace (fd 1) goes to a temporary
    file, read back to detect "Time limit exceeded" and the preprocessing time.
    """
    try:
        import ctypes
        import os
        import re
        import tempfile

        from elkai import _elkai  # elkai 2.x: solve_problem(params, problem) runs LKH-3 on TSPLIB text

        t0, c0 = time.monotonic(), time.process_time()
        n = A.shape[0]
        rows = "\n".join(" ".join(map(str, row.tolist())) for row in A)
        problem = (f"TYPE : ATSP\nDIMENSION : {n}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
                   f"EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n{rows}\nEOF\n")
        del rows
        t1 = time.monotonic()
        share = (time.process_time() - c0) / (t1 - t0) if t1 - t0 > 0.05 else 1.0
        share = min(1.0, max(0.1, share))
        budget = None
        if deadline is not None:
            budget = max(0.8 * (deadline - t1) * share, 0.001)
            params += f"TOTAL_TIME_LIMIT = {budget:.3f}\n"
        with tempfile.TemporaryFile() as log:
            os.dup2(log.fileno(), 1)
            tour = _elkai.solve_problem(params, problem)
            try:
                ctypes.CDLL(None).fflush(None)
            except Exception:  # noqa: BLE001 - the trace is only informative
                pass
            log.seek(0)
            trace = log.read().decode(errors="replace")
        pre = re.search(r"Preprocessing time = ([0-9.]+)", trace)
        conn.send(("ok", tour, {"write_time": t1 - t0, "lkh_time": time.monotonic() - t1,
                                "lkh_cpu_budget": budget, "cpu_share": share, "lkh_time_limit_hit": "Time limit exceeded" in trace,
                                "lkh_preprocessing_time": float(pre.group(1)) if pre else None}))
    except BaseException as e:  # noqa: BLE001 - report anything to the parent
        conn.send(("error", None, {"error": repr(e)}))
    finally:
        conn.close()


@GTSP_SOLVERS.register("lkh")
def _solve_lkh(D, cluster, *, time_limit, seed, effort, progress):
    """LKH-3 via elkai on the Noon-Bean ATSP with integer costs, killed at the wall-clock limit."""
    t0 = time.monotonic()
    from tqdm.auto import tqdm

    deadline = t0 + time_limit if math.isfinite(time_limit) else None
    N, K = len(cluster), int(cluster.max()) + 1
    level = _effort_name(effort, LKH_EFFORT)
    runs, trials = (1, level) if isinstance(level, int) else (LKH_EFFORT[level][0], LKH_EFFORT[level][1](N, K))

    # Scale to integers: s * (2M + max D) <= 2^27, M bounded by sum of per-cluster max outgoing arcs.
    Df, n_inf = _finite_costs(D)
    members = _members(cluster)
    m_bound = 0.0
    for nodes in members:
        rows = Df[nodes].copy()
        rows[:, nodes] = 0.0
        m_bound += rows.max()
    denom = 2.0 * m_bound + Df.max()
    scale = (_LKH_INT_BUDGET - 4 * K - 8) / denom if denom > 0 else 1.0
    A, big_M = noon_bean(np.rint(Df * scale).astype(np.int64), cluster)
    assert A.max() < 2**28

    params = (f"PROBLEM_FILE = :stdin:\nRUNS = {runs}\nMAX_TRIALS = {trials}\nSEED = {seed + 1}\n"
              f"PRECISION = 1\nTRACE_LEVEL = 1\n")  # LKH-3: SEED = 0 would mean "from the clock"
    info = {"effort": level, "runs": runs, "max_trials": trials, "scale": float(scale), "big_M": int(big_M),
            "atsp_max_arc": int(A.max()), "infinite_edges": n_inf,
            "scale_note": "ATSP arc = round(cost * scale); M and forbidden arcs in the same units"}

    if deadline is not None and time.monotonic() >= deadline:  # out of time before LKH could start
        info.update(killed=False, not_started=True)
        return None, False, True, info
    ctx = _mp_context()
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_lkh_child, args=(send, A, params, deadline), daemon=True)
    proc.start()
    send.close()
    del A
    msg, killed = None, False
    with tqdm(total=round(time_limit, 1) if deadline else None, unit="s", desc="lkh", disable=not progress,
              leave=False) as bar:
        while True:
            now = time.monotonic()
            if deadline is not None and now >= deadline:
                break
            wait = 0.1 if deadline is None else min(0.1, deadline - now)
            if recv.poll(wait):
                try:
                    msg = recv.recv()
                except EOFError:  # the child died without an answer
                    msg = ("error", None, {"error": f"LKH child exited with code {proc.exitcode}"})
                break
            bar.n = round(time.monotonic() - t0, 1)
            bar.refresh()
    if msg is None:
        proc.kill()
        killed = True
    proc.join()
    recv.close()
    info["killed"] = killed
    if killed:
        return None, False, True, info
    status, tour, child_info = msg
    info.update(child_info)
    if status != "ok":
        raise RobotspError(f"LKH (elkai) failed: {child_info.get('error')}")
    tour = np.asarray(tour, dtype=np.int64) - 1  # LKH tours are 1-based
    if len(tour) != len(cluster) or np.any(np.sort(tour) != np.arange(len(cluster))):
        raise RobotspError(f"LKH (elkai) returned an invalid tour of {len(tour)} nodes for {len(cluster)}")
    proper = _is_proper_noon_bean(tour, cluster)
    nodes = atsp_to_gtsp_tour(tour, cluster)
    if not proper:  # repair: keep the cluster order, re-choose configurations optimally
        nodes = _best_choice_for_order(D, members, [int(c) for c in cluster[nodes[1:]]])
    info["repaired"] = not proper
    return nodes, False, bool(child_info["lkh_time_limit_hit"]), info


# ----------------------------------------------------------------------------------------------
# pyvrp: one depot (home), one client per configuration, one required exclusive group per target
# ----------------------------------------------------------------------------------------------

@GTSP_SOLVERS.register("pyvrp")
def _solve_pyvrp(D, cluster, *, time_limit, seed, effort, progress):
    """PyVRP ILS on the GTSP: mutually exclusive required client groups, one vehicle, MaxRuntime."""
    t0 = time.monotonic()
    from importlib.metadata import version

    from pyvrp import Client, ClientGroup, Depot, Location, ProblemData, VehicleType, solve
    from pyvrp.stop import MaxRuntime, MultipleCriteria, NoImprovement

    N, K = len(cluster), int(cluster.max()) + 1
    level = _effort_name(effort, PYVRP_EFFORT)
    no_improve = level if isinstance(level, int) else PYVRP_EFFORT[level]
    if no_improve is None and not math.isfinite(time_limit):
        raise InputError("pyvrp effort 'high' runs until the time limit, so it needs a finite time_limit")

    # Integer distances: the largest finite edge becomes _PYVRP_RESOLUTION units.
    Df, n_inf = _finite_costs(D)
    dmax = float(Df.max())
    scale = _PYVRP_RESOLUTION / dmax if dmax > 0 else 1.0
    Dint = np.rint(Df * scale).astype(np.int64)
    np.fill_diagonal(Dint, 0)

    members = _members(cluster)
    locations = [Location(0.0, 0.0) for _ in range(N)]  # coordinates unused: all costs come from Dint
    clients = [Client(location=j, required=False, group=int(cluster[j]) - 1) for j in range(1, N)]
    groups = [ClientGroup([int(j) - 1 for j in members[c]], required=True) for c in range(1, K)]
    data = ProblemData(locations, clients, [Depot(location=0)], [VehicleType(num_available=1)],
                       [Dint], [Dint], groups)
    del Dint
    remaining = max(0.01, time_limit - (time.monotonic() - t0))
    stop = MaxRuntime(remaining)
    if no_improve is not None:
        stop = MultipleCriteria([stop, NoImprovement(no_improve)])
    res = solve(data, stop, seed=seed, collect_stats=progress, display=progress)
    best = res.best
    info = {"effort": level, "no_improvement": no_improve, "scale": float(scale), "infinite_edges": n_inf,
            "iterations": int(res.num_iterations), "objective": int(res.cost()) if best.is_feasible() else None,
            "pyvrp_version": version("pyvrp"),
            "scale_note": "PyVRP distance = round(cost * scale)"}
    stopped = res.runtime >= 0.99 * remaining
    if not best.is_feasible() or best.num_missing_groups() > 0:
        info["infeasible"] = True
        return None, False, stopped, info
    visits = [int(a.idx) + 1 for route in best.routes() for a in route if a.is_client()]
    return np.asarray([0] + visits, dtype=np.int64), False, stopped, info


# ----------------------------------------------------------------------------------------------
# exact: Held-Karp over (subset of targets, current configuration)
# ----------------------------------------------------------------------------------------------

@GTSP_SOLVERS.register("exact")
def _solve_exact(D, cluster, *, time_limit, seed, effort, progress):
    """Optimal tour by Held-Karp, vectorised over configurations: O(2^n * N^2) time, O(2^n * N) memory."""
    N = len(cluster)
    n = int(cluster.max())
    work = (1 << n) * N * N if n <= 62 else math.inf
    if n > MAX_EXACT_TARGETS or work > MAX_EXACT_WORK:
        raise InputError(f"exact solver is limited to {MAX_EXACT_TARGETS} targets and 2^n * N^2 <= "
                         f"{MAX_EXACT_WORK:.0e} (N configurations incl. home); got n={n}, N={N}")
    t0 = time.monotonic()
    bit = np.zeros(N, dtype=np.int64)
    bit[1:] = 1 << (cluster[1:] - 1)
    full = (1 << n) - 1
    dp = np.full((full + 1, N), np.inf)
    parent = np.full((full + 1, N), -1, dtype=np.int32)
    for v in range(1, N):
        dp[bit[v], v] = D[0, v]
        parent[bit[v], v] = 0
    DT = np.ascontiguousarray(D.T)
    from tqdm.auto import tqdm

    for S in tqdm(range(1, full + 1), desc="exact", disable=not progress, leave=False):
        if S & (S - 1) == 0:
            continue
        if (S & 1023) == 0 and time.monotonic() - t0 > time_limit:
            return None, False, True, {"states": int((full + 1) * N)}
        vs = np.flatnonzero(bit & S)
        cand = dp[S ^ bit[vs]] + DT[vs]  # cand[k, u] = best path to u over S \ {cluster(vs[k])}, then u -> vs[k]
        best = np.argmin(cand, axis=1)
        dp[S, vs] = cand[np.arange(len(vs)), best]
        parent[S, vs] = best
    v = int(np.argmin(dp[full] + D[:, 0]))
    seq, S = [], full
    while v != 0:
        seq.append(v)
        v, S = int(parent[S, v]), S ^ int(bit[v])
    return np.asarray([0] + seq[::-1], dtype=np.int64), True, False, {"states": int((full + 1) * N)}
