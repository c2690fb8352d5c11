"""GTSP by PyVRP: one depot (home), one client per configuration, one required exclusive group per target."""

from __future__ import annotations

import math
import time
from importlib.metadata import version

import numpy as np

from ..errors import InputError
from .base import GTSPAnswer, GTSPInstance, effort_level, finite_costs

#: effort level -> iterations without improvement before stopping (None: run to the time limit); a positive
#: int effort is a work budget instead: exactly that many iterations, the same answer on any machine.
PYVRP_EFFORT: dict[str, int | None] = {"low": 2_000, "medium": 20_000, "high": None}
# PyVRP sums int64 distances; the largest finite edge is scaled to this many units.
_PYVRP_RESOLUTION = 10**6


class PyVRP:
    """PyVRP's iterated local search on the GTSP: mutually exclusive required client groups, one vehicle."""

    name = "pyvrp"
    display_name = "PyVRP"

    def solve(self, instance: GTSPInstance, *, time_limit, seed, effort, progress) -> GTSPAnswer:
        from pyvrp import Client, ClientGroup, Depot, Location, ProblemData, VehicleType, solve
        from pyvrp.stop import MaxIterations, MaxRuntime, MultipleCriteria, NoImprovement

        t0 = time.monotonic()
        D, cluster = instance.D, instance.cluster
        N, K = instance.num_nodes, instance.num_clusters
        level = effort_level(effort, PYVRP_EFFORT)
        iterations = level if isinstance(level, int) else None
        no_improve = None if iterations is not None else PYVRP_EFFORT[str(level)]
        if iterations is None and no_improve is None and not math.isfinite(time_limit):
            raise InputError("pyvrp effort 'high' runs until the time limit, so it needs a finite time_limit")

        # Integer distances: the largest finite edge becomes _PYVRP_RESOLUTION units.
        Df, n_inf = finite_costs(D)
        dmax = float(Df.max())
        scale = _PYVRP_RESOLUTION / dmax if dmax > 0 else 1.0
        Dint = np.rint(Df * scale).astype(np.int64)
        np.fill_diagonal(Dint, 0)

        members = instance.members
        locations = [Location(0.0, 0.0) for _ in range(N)]  # coordinates unused: all costs come from Dint
        clients = [Client(location=j, required=False, group=int(cluster[j]) - 1) for j in range(1, N)]
        groups = [ClientGroup([int(j) - 1 for j in members[c]], required=True) for c in range(1, K)]
        data = ProblemData(
            locations, clients, [Depot(location=0)], [VehicleType(num_available=1)], [Dint], [Dint], groups
        )
        del Dint
        remaining = max(0.01, time_limit - (time.monotonic() - t0))
        criteria = [MaxRuntime(remaining)] if math.isfinite(remaining) else []
        if iterations is not None:
            criteria.append(MaxIterations(iterations))
        if no_improve is not None:
            criteria.append(NoImprovement(no_improve))
        stop = criteria[0] if len(criteria) == 1 else MultipleCriteria(criteria)
        res = solve(data, stop, seed=seed, collect_stats=True, display=progress)
        best = res.best
        info = {
            "effort": level,
            "no_improvement": no_improve,
            "max_iterations": iterations,
            "scale": float(scale),
            "infinite_edges": n_inf,
            "iterations": int(res.num_iterations),
            "objective": int(res.cost()) if best.is_feasible() else None,
            "pyvrp_version": version("pyvrp"),
            "scale_note": "PyVRP distance = round(cost * scale)",
            "anytime": _anytime(res.stats, scale, time.monotonic() - t0 - res.runtime),
        }
        stopped = math.isfinite(remaining) and res.runtime >= 0.99 * remaining
        if not best.is_feasible() or best.num_missing_groups() > 0:
            info["infeasible"] = True
            return GTSPAnswer(None, stopped_by_limit=stopped, info=info)
        visits = [int(a.idx) + 1 for route in best.routes() for a in route if a.is_client()]
        return GTSPAnswer(np.asarray([0, *visits], dtype=np.int64), stopped_by_limit=stopped, info=info)


def _anytime(stats, scale: float, setup: float) -> list:
    """(seconds since the solver began: building the data, then PyVRP's iterations; GTSP cost) at every new
    best feasible solution of PyVRP's statistics."""
    points, t, best = [], setup, float("inf")
    for runtime, datum in zip(stats.runtimes, stats.data):
        t += runtime
        if datum.best_feas and datum.best_cost < best:
            best = datum.best_cost
            points.append((t, best / scale))
    return points
