"""LKH-3 (through elkai) as a Step 1 solver: on an integer copy of the distance matrix for small instances,
and from point coordinates (a TSPLIB EUC_2D/EUC_3D problem) above the dense threshold, so that memory stays
linear in the number of points (an explicit matrix of 10,000 points took 6.4 GB)."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import TourAnswer, TSPInstance
from .local_search import nearest_neighbour


def lkh_tour(d: np.ndarray, time_limit: float | None, seed: int) -> np.ndarray:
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
    problem = (
        f"TYPE : TSP\nDIMENSION : {len(d)}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
        "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n"
        + "\n".join(" ".join(map(str, row)) for row in w.tolist())
        + "\n"
    )
    solve = getattr(getattr(elkai, "_elkai", None), "solve_problem", None)
    if solve is None:  # elkai's public API takes no seed; its private entry point (2.x) does
        tour = elkai.DistanceMatrix(w.tolist()).solve_tsp(runs=1)[:-1]
    else:
        tour = [i - 1 for i in solve(params, problem)]  # LKH numbers nodes from 1
    if len(tour) != len(d):  # a time limit too short for LKH's first tour: start from nearest neighbour
        return nearest_neighbour(d, 0)[0]
    return np.asarray(tour, dtype=int)


RESOLUTION = 1e6  # LKH rounds every edge to an integer: coordinates are scaled so the extent is 10^6 units
LARGE = 20_000  # above this many points: 3-opt moves, one trial (at 100,000, one 5-opt trial takes 40 s)


def lkh_points_tour(
    points,
    *,
    start: int = 0,
    seed: int = 0,
    trials: int | None = None,
    move_type: int | None = None,
    candidates: int = 6,
    time_limit: float | None = None,
) -> np.ndarray:
    """A tour of ``points`` (n, d ≤ 3) by LKH-3 from coordinates, beginning at ``start``.

    Sparse settings that keep LKH near linear in n: each node's ``candidates`` nearest neighbours as
    candidate edges (no subgradient ascent, whose alpha-nearness is quadratic), a greedy initial tour,
    one run of ``trials`` trials (default 10, 1 above ``LARGE`` points); ``move_type`` (5 = 5-opt sequential
    moves) defaults to 5 up to ``LARGE`` points, else 3."""
    from elkai import _elkai

    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or len(p) < 1 or not 1 <= p.shape[1] <= 3:
        raise InputError(
            f"lkh_tour: points must be an (n, d) array with d <= 3, got shape {p.shape}; "
            "for other dimensions use the two_opt solver"
        )
    bad = np.flatnonzero(~np.isfinite(p).all(axis=1))
    if bad.size:
        raise InputError(f"lkh_tour: point {bad[0]} has a NaN or infinite coordinate")
    n = len(p)
    if isinstance(start, bool) or not isinstance(start, (int, np.integer)) or not 0 <= start < n:
        raise InputError(f"start node {start!r} is out of range 0..{n - 1}")
    if trials is None:
        trials = 10 if n <= LARGE else 1
    for name, v, lo in (("trials", trials, 1), ("candidates", candidates, 2), ("seed", seed, 0)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise InputError(f"lkh_tour: {name} must be an integer >= {lo}, got {v!r}")
    if move_type is None:
        move_type = 5 if n <= LARGE else 3
    if move_type not in (2, 3, 4, 5):
        raise InputError(f"lkh_tour: move_type must be 2, 3, 4 or 5, got {move_type!r}")
    if time_limit is not None and not time_limit > 0:
        raise InputError(f"time_limit must be positive seconds, got {time_limit!r}")
    if n <= 3:
        return np.roll(np.arange(n, dtype=np.int64), -int(start))
    extent = float(np.ptp(p, axis=0).max())
    q = (p - p.min(axis=0)) * (RESOLUTION / max(extent, 1e-300))
    if q.shape[1] == 1:  # TSPLIB has no 1-D type: put the line in a plane
        q = np.hstack([q, np.zeros((n, 1))])
    kind = "EUC_3D" if q.shape[1] == 3 else "EUC_2D"
    params = (
        f"RUNS = 1\nMAX_TRIALS = {int(trials)}\nSEED = {int(seed) + 1}\nMOVE_TYPE = {int(move_type)}\n"
        f"SUBGRADIENT = NO\nCANDIDATE_SET_TYPE = NEAREST-NEIGHBOR\nMAX_CANDIDATES = {int(candidates)}\n"
        "INITIAL_TOUR_ALGORITHM = GREEDY\nPROBLEM_FILE = :stdin:\n"
    )
    if time_limit is not None:
        params += f"TIME_LIMIT = {float(time_limit)}\n"
    rows = "\n".join(f"{i + 1} " + " ".join(f"{v:.3f}" for v in row) for i, row in enumerate(q.tolist()))
    problem = f"TYPE : TSP\nDIMENSION : {n}\nEDGE_WEIGHT_TYPE : {kind}\nNODE_COORD_SECTION\n{rows}\nEOF\n"
    tour = np.asarray(_elkai.solve_problem(params, problem), dtype=np.int64) - 1  # LKH numbers nodes from 1
    return np.roll(tour, -int(np.flatnonzero(tour == start)[0]))


class LKH:
    """LKH-3: one run of 20 trials on the matrix (seeded); from coordinates above the dense threshold."""

    name = "lkh"
    display_name = "LKH"

    def solve(self, instance: TSPInstance, *, time_limit, seed) -> TourAnswer:
        if instance.dense:
            return TourAnswer(lkh_tour(instance.distances, time_limit, seed))
        return TourAnswer(
            lkh_points_tour(instance.points, start=instance.start, seed=seed, time_limit=time_limit)
        )
