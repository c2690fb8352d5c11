"""The exact Step 1 solver: SCIP branch-and-cut on degree-2 edge variables, subtours cut lazily."""

from __future__ import annotations

import time

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..errors import InputError
from .base import TourAnswer, TSPInstance, tour_cost
from .lkh import lkh_tour
from .local_search import local_search


def _stoer_wagner_cuts(w: np.ndarray, below: float) -> list[list[int]]:
    """Stoer–Wagner on a dense weight matrix: every cut-of-the-phase lighter than ``below`` (node lists)."""
    w = w.copy()
    k = len(w)
    members = [[i] for i in range(k)]
    alive = np.ones(k, dtype=bool)
    cuts = []
    while alive.sum() > 1:
        first = int(np.flatnonzero(alive)[0])
        added = ~alive
        added[first] = True
        conn = w[first].copy()
        prev = last = first
        for _ in range(int(alive.sum()) - 1):
            cand = np.where(added, -np.inf, conn)
            prev, last = last, int(np.argmax(cand))
            value = cand[last]
            added[last] = True
            conn += w[last]
        if value < below:
            cuts.append(list(members[last]))
        members[prev] += members[last]  # merge the last two nodes of the phase
        w[prev] += w[last]
        w[:, prev] += w[:, last]
        w[prev, prev] = 0.0
        w[last] = w[:, last] = 0.0
        alive[last] = False
    return cuts


def _violated_sets(n, ei, ej, x, eps=1e-6) -> list[np.ndarray]:
    """Node sets S with x(δ(S)) < 2 for edge values ``x`` (exact separation of subtour cuts).

    Edges at value 1 are shrunk first (Padberg–Rinaldi: some most-violated cut never separates
    them); then connected components, or a Stoer–Wagner pass when the support is connected."""
    one = x > 1 - eps
    _, lab = connected_components(
        coo_matrix((np.ones(one.sum()), (ei[one], ej[one])), shape=(n, n)), directed=False
    )
    k = lab.max() + 1
    if k == 1:
        return []
    keep = (x > eps) & (lab[ei] != lab[ej])
    w = np.zeros((k, k))
    np.add.at(w, (lab[ei[keep]], lab[ej[keep]]), x[keep])
    w += w.T
    ncomp, comp = connected_components(w > 0, directed=False)
    if ncomp > 1:
        groups = [np.flatnonzero(comp == c) for c in range(ncomp)]
    else:
        groups = [np.asarray(g) for g in _stoer_wagner_cuts(w, 2 - 1e-4)]
    sets = [np.flatnonzero(np.isin(lab, g)) for g in groups]
    return [s if len(s) <= n // 2 else np.setdiff1d(np.arange(n), s) for s in sets]


def _tour_from_edges(n, ei, ej, chosen) -> np.ndarray:
    """Walk the 2-regular edge set ``chosen`` (a Hamiltonian cycle) into a node order."""
    nbr = [[] for _ in range(n)]
    for a, b in zip(ei[chosen], ej[chosen]):
        nbr[a].append(b)
        nbr[b].append(a)
    tour, prev = [0], -1
    while len(tour) < n:
        nxt = next(v for v in nbr[tour[-1]] if v != prev)
        prev = tour[-1]
        tour.append(nxt)
    return np.asarray(tour, dtype=int)


def _exact(d, start, time_limit, seed):
    """Proven-optimal TSP: SCIP on degree-2 edge variables; subtours cut lazily by a constraint handler."""
    from pyscipopt import SCIP_PARAMSETTING, Model, quicksum

    t_wall = time.perf_counter()
    n = len(d)
    ei, ej = np.triu_indices(n, 1)
    warm = local_search(d, lkh_tour(d, time_limit, seed))  # undo any rounding loss of LKH's integer costs

    model = Model("tsp")
    model.hideOutput()
    model.setParam("randomization/randomseedshift", seed)
    model.setHeuristics(SCIP_PARAMSETTING.OFF)  # the warm start is near-optimal; prove, don't search
    x = [model.addVar(vtype="B", obj=float(c)) for c in d[ei, ej]]
    incident = [[] for _ in range(n)]
    for e, (a, b) in enumerate(zip(ei, ej)):
        incident[a].append(e)
        incident[b].append(e)
    for v in range(n):
        model.addCons(quicksum(x[e] for e in incident[v]) == 2)
    _add_subtour_elimination(model, n, ei, ej, x)

    sol = model.createSol()
    for e in _tour_edges(warm, n):
        model.setSolVal(sol, x[e], 1.0)
    model.addSol(sol)
    if time_limit is not None:
        model.setParam("limits/time", max(time_limit - (time.perf_counter() - t_wall), 1e-3))
    model.optimize()

    tour = warm
    if model.getNSols() > 0:  # a limit hit before SCIP took the warm start leaves no solution
        best = model.getBestSol()
        xv = np.array([model.getSolVal(best, v) for v in x])
        tour = _tour_from_edges(n, ei, ej, xv > 0.5)
    cost = tour_cost(d, tour)
    optimal = model.getStatus() == "optimal"
    trivial = (
        0.5 * np.sort(d + np.diag(np.full(n, np.inf)), axis=1)[:, :2].sum()
    )  # two cheapest edges per node
    bound = model.getDualbound() if model.getNSols() > 0 else trivial
    return tour, optimal, float(min(max(bound, trivial), cost))


def _add_subtour_elimination(model, n, ei, ej, x) -> None:
    """Give ``model`` (edge variables ``x`` of the edges ``ei``-``ej`` of ``n`` nodes) a constraint handler
    that separates subtour cuts on LP solutions and refuses any integer solution that is not one tour."""
    from pyscipopt import SCIP_RESULT, Conshdlr

    class Subtour(Conshdlr):
        """Lazy subtour elimination x(E(S)) <= |S| - 1, separated on LP solutions."""

        def values(self, sol=None):
            return np.fromiter((self.model.getSolVal(sol, v) for v in x), float, len(x))

        def add_cuts(self, xv, force):
            """Add a cut per violated set; return a SCIP result code."""
            sets = _violated_sets(n, ei, ej, xv)
            for s in sets:
                inside = np.zeros(n, dtype=bool)
                inside[s] = True
                row = self.model.createEmptyRowUnspec(
                    name="subtour", lhs=None, rhs=len(s) - 1, local=False, removable=True
                )
                self.model.cacheRowExtensions(row)
                for e in np.flatnonzero(inside[ei] & inside[ej]):
                    self.model.addVarToRow(row, x[e], 1.0)
                self.model.flushRowExtensions(row)
                infeasible = self.model.addCut(row, forcecut=force)
                self.model.addPoolCut(row)
                self.model.releaseRow(row)
                if infeasible:
                    return SCIP_RESULT.CUTOFF
            return SCIP_RESULT.SEPARATED if sets else None

        def is_tour(self, xv):
            return not _violated_sets(n, ei, ej, (xv > 0.5).astype(float))

        def conssepalp(self, constraints, nusefulconss):
            return {"result": self.add_cuts(self.values(), False) or SCIP_RESULT.DIDNOTFIND}

        def consenfolp(self, constraints, nusefulconss, solinfeasible):
            return {"result": self.add_cuts(self.values(), True) or SCIP_RESULT.FEASIBLE}

        def consenfops(self, constraints, nusefulconss, solinfeasible, objinfeasible):
            ok = self.is_tour(self.values())
            return {"result": SCIP_RESULT.FEASIBLE if ok else SCIP_RESULT.INFEASIBLE}

        def conscheck(self, constraints, solution, checkintegrality, checklprows, printreason, completely):
            ok = self.is_tour(self.values(solution))
            return {"result": SCIP_RESULT.FEASIBLE if ok else SCIP_RESULT.INFEASIBLE}

        def conslock(self, constraint, locktype, nlockspos, nlocksneg):
            for v in self.model.getVars(transformed=not constraint.isOriginal()):
                self.model.addVarLocksType(v, locktype, nlockspos + nlocksneg, nlockspos + nlocksneg)

    hdlr = Subtour()
    model.includeConshdlr(
        hdlr,
        "subtour",
        "subtour elimination",
        sepapriority=1000000,
        enfopriority=-2000000,
        chckpriority=-2000000,
        sepafreq=1,
    )
    model.addPyCons(model.createCons(hdlr, "subtour", propagate=False))


def _tour_edges(tour, n):
    """Indices (in ``np.triu_indices(n, 1)`` order) of the edges of a closed tour."""
    a, b = tour, np.roll(tour, -1)
    i, j = np.minimum(a, b), np.maximum(a, b)
    return i * n - i * (i + 1) // 2 + (j - i - 1)


#: the exact solver refuses larger instances (400 nodes take about a minute; the model grows as n²)
EXACT_MAX = 400


class Exact:
    """Proven-optimal tours (SCIP with lazy subtour elimination), warm-started from LKH."""

    name = "exact"
    display_name = "exact"

    def solve(self, instance: TSPInstance, *, time_limit, seed) -> TourAnswer:
        if instance.n > EXACT_MAX:
            raise InputError(
                f"the exact TSP is limited to {EXACT_MAX} nodes (got {instance.n}); use two_opt or lkh"
            )
        tour, optimal, bound = _exact(instance.distances, instance.start, time_limit, seed)
        return TourAnswer(tour, optimal, bound)
