"""Step 1 of RoboTSP: the task-space TSP, i.e. the order in which to visit the targets.

Solvers are chosen by name from ``TSP_SOLVERS``: ``exact`` (SCIP branch-and-cut with lazy subtour
elimination, proves optimality), ``two_opt`` (vectorised 2-opt + Or-opt from nearest neighbour),
``rnn`` (repeated nearest neighbour) and ``lkh`` (LKH-3 through elkai).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .errors import InputError
from .registry import Registry

TSP_SOLVERS: Registry = Registry("TSP solver")
_TOL = 1e-12  # a local-search move must gain more than this to count as improving


@dataclass(frozen=True)
class Tour:
    """A closed tour: ``tour`` is a permutation of 0..n-1 starting at the start node."""

    tour: np.ndarray
    cost: float
    optimal: bool
    bound: float | None
    gap: float | None
    solver: str
    cpu_time: float


def distance_matrix(points) -> np.ndarray:
    """Euclidean distance matrix (n×n) of an (n, d) array of points."""
    p = np.asarray(points, dtype=float)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2 or len(p) < 1:
        raise InputError(f"points must be a non-empty (n, d) array, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise InputError("points contain NaN or infinite coordinates")
    diff = p[:, None, :] - p[None, :, :]
    return np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))


def tour_cost(dist, tour) -> float:
    """Length of the closed tour (the last node returns to the first)."""
    t = np.asarray(tour, dtype=int)
    return float(np.asarray(dist)[t, np.roll(t, -1)].sum())


def _check_dist(dist) -> np.ndarray:
    """Return ``dist`` as a float array after checking it is a usable symmetric distance matrix."""
    d = np.asarray(dist, dtype=float)
    if d.ndim != 2 or d.shape[0] != d.shape[1]:
        raise InputError(f"distance matrix must be square, got shape {d.shape}")
    if d.shape[0] < 1:
        raise InputError("distance matrix is empty: need n >= 1 nodes")
    if not np.isfinite(d).all():
        raise InputError("distance matrix contains NaN or infinite entries")
    if not np.allclose(d, d.T, rtol=1e-9, atol=1e-12):
        raise InputError("distance matrix is asymmetric; only the symmetric TSP is supported")
    if (d < 0).any():
        raise InputError("distance matrix has negative entries")
    return (d + d.T) / 2


def solve_tsp(points=None, *, dist=None, solver="two_opt", start=0, time_limit=None, seed=0) -> Tour:
    """Solve the closed TSP over ``points`` (or a distance matrix ``dist``) with the named solver.

    ``time_limit`` (s) bounds the exact solver (and LKH); the other heuristics finish quickly anyway."""
    fn = TSP_SOLVERS.get(solver)
    if (points is None) == (dist is None):
        raise InputError("give exactly one of points or dist")
    d = _check_dist(distance_matrix(points) if dist is None else dist)
    n = len(d)
    if isinstance(start, bool) or not isinstance(start, (int, np.integer)) or not 0 <= start < n:
        raise InputError(f"start node {start!r} is out of range 0..{n - 1}")
    if time_limit is not None and not time_limit > 0:
        raise InputError(f"time_limit must be positive seconds, got {time_limit!r}")
    t0 = time.process_time()
    if n <= 3:  # every tour of at most 3 nodes has the same length
        tour, bound = np.roll(np.arange(n), -int(start)), None
        optimal = True
        if solver == "exact":
            bound = tour_cost(d, tour)
    else:
        tour, optimal, bound = fn(d, int(start), time_limit, int(seed))
        tour = np.asarray(tour, dtype=int)
        tour = np.roll(tour, -int(np.flatnonzero(tour == start)[0]))
    tour.setflags(write=False)
    cost = tour_cost(d, tour)
    gap = None
    if bound is not None:
        gap = 0.0 if optimal else max(cost - bound, 0.0) / cost if cost > 0 else 0.0
    return Tour(tour, cost, bool(optimal), bound, gap, solver, time.process_time() - t0)


# ---------------------------------------------------------------- construction heuristics
def _nearest_neighbour(d: np.ndarray, starts) -> np.ndarray:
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


def _rnn(d, start, time_limit, seed):
    """Repeated nearest neighbour: one NN tour from every node, keep the shortest."""
    tours = _nearest_neighbour(d, np.arange(len(d)))
    costs = d[tours, np.roll(tours, -1, axis=1)].sum(axis=1)
    return tours[int(np.argmin(costs))], False, None


# ---------------------------------------------------------------- local search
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
    """Best Or-opt move: take the ``seg_len`` nodes from position s, reinsert (maybe reversed) after position k."""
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


def _local_search(d, t):
    """Apply the best 2-opt or Or-opt (segments of 1..3) move until none gains more than _TOL."""
    t = np.array(t, dtype=int)
    while True:
        g2, i, j = _best_two_opt(d, t)
        best_or = min((_best_or_opt(d, t, L) + (L,) for L in (1, 2, 3) if L <= len(t) - 3),
                      default=(np.inf,), key=lambda m: m[0])
        if min(g2, best_or[0]) >= -_TOL:
            return t
        if g2 <= best_or[0]:
            t[i + 1:j + 1] = t[i + 1:j + 1][::-1].copy()
        else:
            _, s, k, rev, L = best_or
            t = _apply_or_opt(t, L, s, k, rev)


def _two_opt(d, start, time_limit, seed):
    """Nearest neighbour from ``start`` improved by 2-opt/Or-opt; ends 2-opt- and Or-opt-optimal."""
    return _local_search(d, _nearest_neighbour(d, start)[0]), False, None


# ---------------------------------------------------------------- LKH-3
def _lkh(d, start, time_limit, seed):
    """LKH-3 through elkai on an integer copy of the matrix."""
    import elkai

    # LKH works on integer costs: scale so the longest edge is 10^6 units (1 µm on a 1 m cell); the
    # resolution is 1e-6 relative and LKH's internal 100× precision factor still fits in int32.
    w = np.rint(d * (1e6 / max(d.max(), 1e-300))).astype(np.int64)
    # LKH's defaults (10 runs × n trials) take ~70 s on the 245-hole grid, whose ties make every trial
    # slow; one run of 20 trials already reaches the optimum on every panel prefix. SEED 0 means "clock".
    params = f"RUNS = 1\nMAX_TRIALS = 20\nSEED = {seed + 1}\nPROBLEM_FILE = :stdin:\n"
    if time_limit is not None:
        params += f"TIME_LIMIT = {float(time_limit)}\n"
    problem = (f"TYPE : TSP\nDIMENSION : {len(d)}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
               "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n"
               + "\n".join(" ".join(map(str, row)) for row in w.tolist()) + "\n")
    solve = getattr(getattr(elkai, "_elkai", None), "solve_problem", None)
    if solve is None:  # elkai's public API takes no seed; its private entry point (2.x) does
        tour = elkai.DistanceMatrix(w.tolist()).solve_tsp(runs=1)[:-1]
    else:
        tour = [i - 1 for i in solve(params, problem)]  # LKH numbers nodes from 1
    return np.asarray(tour, dtype=int), False, None


# ---------------------------------------------------------------- exact: SCIP branch-and-cut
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
    _, lab = connected_components(coo_matrix((np.ones(one.sum()), (ei[one], ej[one])), shape=(n, n)),
                                  directed=False)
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
    from pyscipopt import SCIP_PARAMSETTING, SCIP_RESULT, Conshdlr, Model, quicksum

    t_wall = time.perf_counter()
    n = len(d)
    ei, ej = np.triu_indices(n, 1)
    warm, _, _ = _lkh(d, start, time_limit, seed)
    warm = _local_search(d, warm)  # undo any rounding loss of LKH's integer costs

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
                row = self.model.createEmptyRowUnspec(name="subtour", lhs=None, rhs=len(s) - 1,
                                                      local=False, removable=True)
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
    model.includeConshdlr(hdlr, "subtour", "subtour elimination", sepapriority=1000000,
                          enfopriority=-2000000, chckpriority=-2000000, sepafreq=1)
    model.addPyCons(model.createCons(hdlr, "subtour", propagate=False))

    sol = model.createSol()
    for e in _tour_edges(warm, n):
        model.setSolVal(sol, x[e], 1.0)
    model.addSol(sol)
    if time_limit is not None:
        model.setParam("limits/time", max(time_limit - (time.perf_counter() - t_wall), 1e-3))
    model.optimize()

    best = model.getBestSol()
    xv = np.array([model.getSolVal(best, v) for v in x])
    tour = _tour_from_edges(n, ei, ej, xv > 0.5)
    cost = tour_cost(d, tour)
    optimal = model.getStatus() == "optimal"
    trivial = 0.5 * np.sort(d + np.diag(np.full(n, np.inf)), axis=1)[:, :2].sum()  # two cheapest edges per node
    return tour, optimal, float(min(max(model.getDualbound(), trivial), cost))


def _tour_edges(tour, n):
    """Indices (in ``np.triu_indices(n, 1)`` order) of the edges of a closed tour."""
    a, b = tour, np.roll(tour, -1)
    i, j = np.minimum(a, b), np.maximum(a, b)
    return i * n - i * (i + 1) // 2 + (j - i - 1)


for _name, _fn in (("exact", _exact), ("two_opt", _two_opt), ("rnn", _rnn), ("lkh", _lkh)):
    TSP_SOLVERS.register(_name)(_fn)
