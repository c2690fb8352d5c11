"""GTSP by LKH-3 (elkai) on the Noon–Bean ATSP with integer costs, in a child process killed at the
wall-clock limit: the GLKH baseline of the RoboTSP paper."""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable

import numpy as np

from ..errors import SolverError
from ..isolated import ChildStatus, run_in_child
from .base import GTSPAnswer, GTSPInstance, best_nodes_for_order, effort_level, finite_costs
from .transform import atsp_to_gtsp_tour, is_proper_noon_bean, noon_bean, noon_bean_bound

#: effort level -> (RUNS, MAX_TRIALS as a function of (N nodes, K clusters)). "high" is LKH's default.
LKH_EFFORT: dict[str, tuple[int, Callable[[int, int], int]]] = {
    "low": (1, lambda N, K: max(10, K)),
    "medium": (1, lambda N, K: N),
    "high": (10, lambda N, K: N),
}
# LKH-3 keeps costs in C ints and, for an ATSP, uses INT_MAX/2/PRECISION as its own "infinity"; with
# PRECISION = 1 we scale so the largest Noon-Bean arc (the forbidden value 2M + max D) is <= 2^27,
# leaving ample headroom for the ascent's pi penalties added to every arc.
_LKH_INT_BUDGET = 2**27


def _lkh_child(A: np.ndarray, params: str, deadline: float | None) -> tuple[list[int], dict]:
    """In the child: write A as an LKH ATSP problem and solve it with elkai.

    LKH's TOTAL_TIME_LIMIT (checked between LK steps, counting its preprocessing) gets 80% of the
    remaining wall clock times this process's CPU share (measured while writing the problem text),
    because LKH measures CPU seconds; so it normally returns its best tour in time. The parent's kill
    covers what LKH cannot interrupt (parsing, the ascent)."""
    from elkai import _elkai  # elkai 2.x: solve_problem(params, problem) runs LKH-3 on TSPLIB text

    t0, c0 = time.monotonic(), time.process_time()
    rows = "\n".join(" ".join(map(str, row.tolist())) for row in A)
    problem = (
        f"TYPE : ATSP\nDIMENSION : {A.shape[0]}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
        f"EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n{rows}\nEOF\n"
    )
    del rows
    t1 = time.monotonic()
    share = (time.process_time() - c0) / (t1 - t0) if t1 - t0 > 0.05 else 1.0
    share = min(1.0, max(0.1, share))
    budget = None
    if deadline is not None:
        budget = max(0.8 * (deadline - t1) * share, 0.001)
        params += f"TOTAL_TIME_LIMIT = {budget:.3f}\n"
    tour = _elkai.solve_problem(params, problem)
    return tour, {
        "write_time": t1 - t0,
        "lkh_time": time.monotonic() - t1,
        "lkh_cpu_budget": budget,
        "cpu_share": share,
    }


_TRIAL = re.compile(r"^\* \d+: Cost = (\d+), Time = ([0-9.]+) sec\.", re.MULTILINE)


def _anytime(trace: str, child_info: dict, preprocessing: float, K: int, big_M: int, scale: float) -> list:
    """(seconds since LKH began: writing, preprocessing and the trial's time; GTSP cost) at every improved
    tour of LKH's trace that is a proper Noon–Bean tour (its ATSP cost under (K + 1)·M)."""
    offset = child_info.get("write_time", 0.0) + preprocessing
    points = []
    for cost, t in _TRIAL.findall(trace):
        rest = int(cost) - K * big_M
        if 0 <= rest < big_M:
            points.append((offset + float(t), rest / scale))
    return points


class LKH:
    """LKH-3 via elkai on the Noon–Bean ATSP with integer costs, killed at the wall-clock limit."""

    name = "lkh"
    display_name = "LKH"

    def solve(self, instance: GTSPInstance, *, time_limit, seed, effort, progress) -> GTSPAnswer:
        t0 = time.monotonic()
        deadline = t0 + time_limit if math.isfinite(time_limit) else None
        D, cluster = instance.D, instance.cluster
        N, K = instance.num_nodes, instance.num_clusters
        level = effort_level(effort, LKH_EFFORT)
        runs, trials = (
            (1, level) if isinstance(level, int) else (LKH_EFFORT[level][0], LKH_EFFORT[level][1](N, K))
        )
        A, big_M, scale, n_inf = _integer_atsp(D, cluster, K)
        params = (
            f"PROBLEM_FILE = :stdin:\nRUNS = {runs}\nMAX_TRIALS = {trials}\nSEED = {seed + 1}\n"
            f"PRECISION = 1\nTRACE_LEVEL = 1\n"
        )  # LKH-3: SEED = 0 would mean "from the clock"
        info = {
            "effort": level,
            "runs": runs,
            "max_trials": trials,
            "scale": float(scale),
            "big_M": int(big_M),
            "atsp_max_arc": int(A.max()),
            "infinite_edges": n_inf,
            "scale_note": "ATSP arc = round(cost * scale); M and forbidden arcs in the same units",
        }
        if deadline is not None and time.monotonic() >= deadline:  # out of time before LKH could start
            info.update(killed=False, not_started=True)
            return GTSPAnswer(None, stopped_by_limit=True, info=info)
        outcome = _run_lkh(A, params, deadline, time_limit, progress)
        del A
        info["killed"] = outcome.status is ChildStatus.KILLED
        if outcome.status is ChildStatus.KILLED:
            return GTSPAnswer(None, stopped_by_limit=True, info=info)
        if outcome.status is ChildStatus.FAILED:
            raise SolverError(f"LKH (elkai) failed: {outcome.error}")
        tour, child_info = outcome.value
        pre = re.search(r"Preprocessing time = ([0-9.]+)", outcome.stdout)
        info["anytime"] = _anytime(
            outcome.stdout, child_info, float(pre.group(1)) if pre else 0.0, K, big_M, scale
        )
        info.update(
            child_info,
            lkh_time_limit_hit="Time limit exceeded" in outcome.stdout,
            lkh_preprocessing_time=float(pre.group(1)) if pre else None,
        )
        return _answer(instance, np.asarray(tour, dtype=np.int64) - 1, info)  # LKH tours are 1-based


def _integer_atsp(D: np.ndarray, cluster: np.ndarray, K: int) -> tuple[np.ndarray, float | int, float, int]:
    """The Noon–Bean ATSP of the GTSP in integers LKH can hold: (arcs, M, the cost scale, the number of
    infinite costs made finite). Scaled so that s * (2M + max D) <= 2^27, M bounded by the sum of the
    per-cluster largest outgoing arcs."""
    Df, n_inf = finite_costs(D)
    denom = 2.0 * noon_bean_bound(Df, cluster) + Df.max()
    scale = (_LKH_INT_BUDGET - 4 * K - 8) / denom if denom > 0 else 1.0
    A, big_M = noon_bean(np.rint(Df * scale).astype(np.int64), cluster)
    if A.max() >= 2**28:
        raise SolverError(f"LKH: the Noon-Bean ATSP's largest arc {A.max()} overflows LKH's integer range")
    return A, big_M, scale, n_inf


def _run_lkh(A: np.ndarray, params: str, deadline: float | None, time_limit: float, progress: bool):
    """LKH in a child process killed at ``deadline``, its trace captured, with a progress bar of the time."""
    from tqdm.auto import tqdm

    with tqdm(
        total=round(time_limit, 1) if deadline else None,
        unit="s",
        desc="lkh",
        disable=not progress,
        leave=False,
    ) as bar:

        def tick(elapsed: float) -> None:
            bar.n = round(elapsed, 1)
            bar.refresh()

        return run_in_child(
            _lkh_child, (A, params, deadline), deadline=deadline, capture_stdout=True, on_tick=tick
        )


def _answer(instance: GTSPInstance, tour: np.ndarray, info: dict) -> GTSPAnswer:
    """The GTSP answer of LKH's (0-based) ATSP tour; an improper Noon–Bean tour keeps its cluster order and
    gets its configurations re-chosen optimally (Step 2's DP)."""
    N, cluster = len(instance.cluster), instance.cluster
    if len(tour) == 0 and info["lkh_time_limit_hit"]:  # its time limit struck before a first tour
        return GTSPAnswer(None, stopped_by_limit=True, info=info)
    if len(tour) != N or np.any(np.sort(tour) != np.arange(N)):
        raise SolverError(f"LKH (elkai) returned an invalid tour of {len(tour)} nodes for {N}")
    proper = is_proper_noon_bean(tour, cluster)
    nodes = atsp_to_gtsp_tour(tour, cluster)
    if not proper:
        nodes = best_nodes_for_order(instance, cluster[nodes[1:]] - 1)
    info["repaired"] = not proper
    return GTSPAnswer(nodes, stopped_by_limit=bool(info["lkh_time_limit_hit"]), info=info)
