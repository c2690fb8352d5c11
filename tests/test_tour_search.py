"""Tests of the neighbour-list tour search (Step 1 at scale), LKH on coordinates, and the synthetic grid."""

import itertools
import math

import numpy as np
import pytest
from scipy.spatial.distance import cdist

from robotsp.errors import InputError
from robotsp.grid import grid_shape, grid_tasks
from robotsp.tasks import airbus_panel
from robotsp.tsp import distance_matrix, neighbour_kernels, solve_tsp
from robotsp.tsp.ahead_of_time import jit_kernels
from robotsp.tsp.lkh import lkh_points_tour as lkh_tour
from robotsp.tsp.neighbour_search import (
    improve_tour,
    nearest_neighbour_tour,
    neighbour_lists,
    repeated_nearest_neighbour,
    solve_tour,
    tour_length,
)

TOL = 1e-9  # a move counts as improving when it shortens the tour by more than this


def _points(n, seed, dim=2):
    return np.random.default_rng(seed).random((n, dim))


def _is_permutation(t, n):
    return sorted(np.asarray(t).tolist()) == list(range(n))


def _length(p, t):
    t = list(t)
    return float(np.linalg.norm(p[t] - p[t[1:] + t[:1]], axis=1).sum())


def _candidate_tours(tour, nbr):
    """Every tour one candidate move away, built by list surgery (independently of the search's move code).

    The moves: for each node a and each neighbour c in its list, the two 2-opt moves adding edge (a, c)
    and, for each segment of 1..3 nodes with a at one end and c outside it, the Or-opt moves that put the
    segment between c and either tour neighbour of c, with a next to c."""
    t = [int(x) for x in tour]
    n = len(t)
    pos = {v: i for i, v in enumerate(t)}
    for a in range(n):
        for c in (int(x) for x in nbr[a]):
            r = t[pos[a] :] + t[: pos[a]]  # a first
            jc = r.index(c)
            if 1 < jc < n - 1:  # 2-opt adding (a, c) and (succ a, succ c): reverse succ a .. c
                yield [a] + r[1 : jc + 1][::-1] + r[jc + 1 :]
            r = r[-1:] + r[:-1]  # pred a first, then a
            jc = r.index(c)
            if 2 < jc:  # 2-opt adding (a, c) and (pred a, pred c): reverse a .. pred c
                yield [r[0]] + r[1:jc][::-1] + r[jc:]
            for length in range(1, 4):
                if n < length + 3:
                    break
                for seg in {
                    tuple(t[(pos[a] + s) % n] for s in range(length)),
                    tuple(t[(pos[a] - s) % n] for s in range(length)),
                }:
                    if c in seg:
                        continue
                    block = list(seg) if seg[0] == a else list(seg)[::-1]  # block[0] == a
                    rest = [v for v in t if v not in seg]
                    rest = rest[rest.index(c) :] + rest[: rest.index(c)]  # c first
                    yield rest[:1] + block + rest[1:]  # a next to c, the other end next to succ c
                    yield rest + block[::-1]  # ... next to pred c (the tour wraps from a to c)


def _improving_moves(p, tour, nbr):
    base = _length(p, tour)
    return [m for m in _candidate_tours(tour, nbr) if _length(p, m) < base - TOL]


def _brute_force(p):
    """Shortest closed tour over all permutations of nodes 1..n-1 (node 0 fixed)."""
    d = cdist(p, p)
    perms = np.array(list(itertools.permutations(range(1, len(p)))))
    tours = np.hstack([np.zeros((len(perms), 1), int), perms])
    return d[tours, np.roll(tours, -1, axis=1)].sum(axis=1).min()


def _dense_nearest_neighbour(p, start):
    d = cdist(p, p)
    tour, seen = [start], {start}
    for _ in range(len(p) - 1):
        row = d[tour[-1]].copy()
        row[list(seen)] = np.inf
        tour.append(int(np.argmin(row)))
        seen.add(tour[-1])
    return tour


# ---------------------------------------------------------------- neighbour lists and tour length
def test_neighbour_lists_match_brute_force():
    """Each row lists the k nearest other points, nearest first, exactly as a full distance sort does."""
    p = _points(300, 1, dim=3)
    nbr = neighbour_lists(p, 7)
    d = cdist(p, p)
    np.fill_diagonal(d, np.inf)
    np.testing.assert_array_equal(nbr, np.argsort(d, axis=1, kind="stable")[:, :7])


def test_neighbour_lists_with_duplicates_and_ties():
    """On a lattice with repeated points no row lists its own point, rows are sorted by distance with ties in
    index order, and the listed distances equal the k smallest distances to the other points."""
    g = np.array([(x, y) for x in range(6) for y in range(5)], dtype=float)
    p = np.vstack([g, g[:7]])  # seven points appear twice
    k = 9
    nbr = neighbour_lists(p, k)
    d = cdist(p, p)
    np.fill_diagonal(d, np.inf)
    assert not (nbr == np.arange(len(p))[:, None]).any()
    listed = np.take_along_axis(d, nbr, axis=1)
    assert (np.diff(listed, axis=1) >= 0).all()
    tied = np.diff(listed, axis=1) == 0
    assert tied.any() and (np.diff(nbr, axis=1)[tied] > 0).all()
    np.testing.assert_allclose(listed, np.sort(d, axis=1)[:, :k])
    assert neighbour_lists(p[:4], 10).shape == (4, 3)


def test_tour_length_by_hand():
    """The closed tour of the unit square's corners has length 4; its diagonal-crossing order 2 + 2√2."""
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert tour_length(sq, [0, 1, 2, 3]) == pytest.approx(4.0)
    assert tour_length(sq, [0, 2, 1, 3]) == pytest.approx(2 + 2 * np.sqrt(2))


# ---------------------------------------------------------------- construction
@pytest.mark.parametrize("k", [1, 3, 10])
@pytest.mark.parametrize("scan_below", [0, 100, 10**6])
def test_nearest_neighbour_equals_dense_reference(k, scan_below):
    """The neighbour-list nearest-neighbour tour is the dense argmin one, also when the candidate lists run
    dry (small k) and the step falls back to the k-d tree (scan_below 0), a scan of the unvisited points
    (10**6), or first the tree and then the scan (100)."""
    p = _points(400, k)
    for start in (0, 123):
        t = nearest_neighbour_tour(p, start, k=k, scan_below=scan_below)
        assert t.tolist() == _dense_nearest_neighbour(p, start)


def test_repeated_nearest_neighbour_is_best_over_starts():
    """rnn over every start is as short as the shortest dense nearest-neighbour tour, and never longer than
    the nearest-neighbour tour from any given start."""
    p = _points(60, 5)
    best = min(_length(p, _dense_nearest_neighbour(p, s)) for s in range(60))
    t = repeated_nearest_neighbour(p)
    assert _is_permutation(t, 60)
    assert tour_length(p, t) == pytest.approx(best, abs=1e-12)
    some = repeated_nearest_neighbour(p, starts=[3, 7])
    assert tour_length(p, some) <= min(_length(p, _dense_nearest_neighbour(p, s)) for s in (3, 7)) + 1e-12
    sampled = repeated_nearest_neighbour(p, max_starts=5, seed=2)
    assert _is_permutation(sampled, 60)


# ---------------------------------------------------------------- local search
@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 6, 7, 12, 200])
def test_result_is_a_permutation_from_the_start(n):
    """solve_tour and improve_tour return a permutation of 0..n-1; solve_tour begins at ``start`` and
    improve_tour at the input tour's first node; neither is longer than the nearest-neighbour tour."""
    p = _points(n, n)
    start = n // 2
    t = solve_tour(p, start)
    assert _is_permutation(t, n) and t[0] == start
    nn = nearest_neighbour_tour(p, start)
    assert tour_length(p, t) <= tour_length(p, nn) + 1e-12
    rnd = np.random.default_rng(n).permutation(n)
    u = improve_tour(p, rnd, k=4)
    assert _is_permutation(u, n) and u[0] == rnd[0]
    assert tour_length(p, u) <= tour_length(p, rnd) + 1e-12


def _dist(p, a, b):
    s = 0.0
    for x, y in zip(p[a].tolist(), p[b].tolist(), strict=True):
        s += (x - y) * (x - y)
    return math.sqrt(s)


def _best_move_by_scan(p, nbr, tour, pos, a, seg_max, tol):
    """The best candidate move of node ``a`` by evaluating every one of them, in the kernel's order and with
    its arithmetic (so with its ties): (delta, kind, c, cn, i, length), as ``_best_move`` returns."""
    n = len(tour)
    pa = pos[a]
    sa, pra = tour[(pa + 1) % n], tour[(pa - 1) % n]
    best, move = -tol, (0, -1, -1, -1, 0)
    for c in nbr[a]:
        sc, prc = tour[(pos[c] + 1) % n], tour[(pos[c] - 1) % n]
        for kind, x, xc, ok in ((1, sa, sc, c != sa and sc != a), (2, pra, prc, c != pra and prc != a)):
            delta = _dist(p, a, c) + _dist(p, x, xc) - _dist(p, a, x) - _dist(p, c, xc)
            if ok and delta < best:
                best, move = delta, (kind, c, xc, -1, 0)
    for length in range(1, min(seg_max, n - 3) + 1):
        for side in range(2 if length > 1 else 1):
            i = pa if side == 0 else (pa - length + 1) % n
            j = (i + length - 1) % n
            y = tour[j] if side == 0 else tour[i]
            prev, nxt = tour[(i - 1) % n], tour[(j + 1) % n]
            removal = _dist(p, prev, tour[i]) + _dist(p, tour[j], nxt) - _dist(p, prev, nxt)
            for c in nbr[a]:
                for cn in (tour[(pos[c] + 1) % n], tour[(pos[c] - 1) % n]):
                    if (pos[c] - i) % n < length or (pos[cn] - i) % n < length:
                        continue
                    delta = _dist(p, a, c) + _dist(p, y, cn) - _dist(p, c, cn) - removal
                    if delta < best:
                        best, move = delta, (3, c, cn, i, length)
    return (best, *move)


@pytest.mark.parametrize("case", ["random", "ties", "dense"])
def test_best_move_is_the_best_of_every_candidate(case):
    """The kernel's best move of each node (which skips the moves a bound proves cannot beat the best so far)
    is the one a scan of every candidate move picks, ties included, on random tours of random points, of
    points on a coarse grid (many equal distances), and with every other point a candidate."""
    rng = np.random.default_rng({"random": 1, "ties": 2, "dense": 3}[case])
    p = (
        rng.random((40, 3))
        if case != "ties"
        else np.round(rng.random((40, 2)) * 4) / 4 + 1e-3 * np.arange(40)[:, None] % 2
    )
    nbr = neighbour_lists(p, 39 if case == "dense" else 8)
    settled = improve_tour(p, nearest_neighbour_tour(p, 0), neighbours=nbr)
    tours = [rng.permutation(len(p)), nearest_neighbour_tour(p, 0)]
    for _ in range(4):  # a local optimum with one segment reversed: small gains, close to each other
        t, i, m = settled.copy(), int(rng.integers(0, len(p) - 5)), int(rng.integers(2, 5))
        t[i : i + m] = t[i : i + m][::-1].copy()
        tours.append(t)
    for tour in tours:
        pos = np.empty_like(tour)
        pos[tour] = np.arange(len(p))
        for a in range(len(p)):
            got = neighbour_kernels._best_move(p, nbr, tour, pos, a, 3, 1e-12)
            assert got == pytest.approx(_best_move_by_scan(p, nbr, tour, pos, a, 3, 1e-12), abs=0), (a, got)


@pytest.mark.parametrize("case", ["random", "grid", "kicks", "duplicates"])
def test_no_improving_candidate_move_is_left(case):
    """After the search no 2-opt or Or-opt move among the candidates (checked by building every candidate
    tour by list surgery) shortens the tour, on random points, a lattice full of ties, after kicks, and
    with repeated points."""
    if case == "grid":
        p = np.array([(x, y) for x in range(12) for y in range(10)], dtype=float) * 0.01
    elif case == "duplicates":
        p = np.vstack([_points(80, 3), _points(80, 3)[:20]])
    else:
        p = _points(150, 4)
    k = 5
    start = np.random.default_rng(0).permutation(len(p))
    t = improve_tour(p, start, k=k, kicks=300 if case == "kicks" else 0, seed=1)
    assert _is_permutation(t, len(p))
    assert _improving_moves(p, t, neighbour_lists(p, k)) == []


def test_checker_finds_improving_moves():
    """The brute-force move check is not vacuous: it finds improving candidate moves in a random tour and a
    nearest-neighbour tour of the same points."""
    p = _points(100, 8)
    nbr = neighbour_lists(p, 5)
    assert len(_improving_moves(p, np.random.default_rng(1).permutation(100), nbr)) > 100
    assert _improving_moves(p, nearest_neighbour_tour(p, 0), nbr)


def test_kicks_are_reproducible_and_never_lengthen():
    """The iterated search with a seed gives the same tour twice, and more kicks never give a longer tour
    than the plain local optimum they start from."""
    p = _points(500, 9)
    plain = improve_tour(p, nearest_neighbour_tour(p, 0))
    a = improve_tour(p, plain, kicks=2000, seed=4)
    b = improve_tour(p, plain, kicks=2000, seed=4)
    assert a.tolist() == b.tolist()
    assert tour_length(p, a) < tour_length(p, plain) - 1e-6  # 2,000 kicks on 500 random points do help


def test_read_only_points_run_the_kernels_compiled_for_writable_ones():
    """A frozen task set's read-only positions (and read-only candidate lists) give the same tours as writable
    copies, through the same JIT kernels: one signature each, not a second compile per array type."""
    p = _points(60, 3)
    frozen = p.copy()
    frozen.setflags(write=False)
    nbr = neighbour_lists(p, 6)
    frozen_nbr = nbr.copy()
    frozen_nbr.setflags(write=False)
    start, starts = np.arange(60), [0, 5]
    with jit_kernels():
        assert solve_tour(frozen, kicks=20).tolist() == solve_tour(p, kicks=20).tolist()
        assert (
            repeated_nearest_neighbour(frozen, starts).tolist()
            == repeated_nearest_neighbour(p, starts).tolist()
        )
        assert (
            improve_tour(frozen, start, neighbours=frozen_nbr).tolist()
            == improve_tour(p, start, neighbours=nbr).tolist()
        )
    jitted = [neighbour_kernels.nn_walk, neighbour_kernels.search, neighbour_kernels.kicks]
    assert {k.__name__: len(k.signatures) for k in jitted} == {k.__name__: 1 for k in jitted}


def test_tiny_instances_agree_with_brute_force():
    """On random instances of 5..9 points the search (nearest neighbour, 2-opt + Or-opt, kicks) finds the
    brute-force optimum in at least 29 of 30 cases, and is never shorter than it."""
    hits = 0
    for seed in range(30):
        n = 5 + seed % 5
        p = _points(n, 100 + seed)
        opt = _brute_force(p)
        got = tour_length(p, solve_tour(p, 0, k=4))
        assert got >= opt - 1e-9
        hits += got <= opt + 1e-9
    assert hits >= 29


PANEL_SIZES = [25, 50, 100, 150, 200, 245]


@pytest.fixture(scope="module")
def panel_reference():
    """Exact optimum (SCIP) and the dense best-improvement two_opt (on the matrix) on the first n panel
    holes, no home node."""
    pts = airbus_panel().positions
    return {
        n: (solve_tsp(pts[:n], solver="exact"), solve_tsp(dist=distance_matrix(pts[:n]), solver="two_opt"))
        for n in PANEL_SIZES
    }


def test_panel_quality_matches_two_opt(panel_reference):
    """On the first 25…245 panel holes the neighbour-list search is never longer than the dense two_opt
    (whose gaps to the exact optimum are 0, 0, 0, 2.06, 2.24, 1.85 %) and never shorter than the optimum."""
    pts = airbus_panel().positions
    for n in PANEL_SIZES:
        exact, dense = panel_reference[n]
        assert exact.optimal
        got = tour_length(pts[:n], solve_tour(pts[:n], 0))
        assert exact.cost - 1e-9 <= got <= dense.cost + 1e-9, n
        assert got / exact.cost - 1 <= [0, 0, 0, 0.0206, 0.0224, 0.0185][PANEL_SIZES.index(n)] + 1e-4


def test_no_dense_matrix_at_scale():
    """solve_tour on 20,000 points allocates under 60 MB at its peak (numpy memory, traced), where a single
    20,000 × 20,000 distance matrix would take 3.2 GB."""
    import tracemalloc

    p = _points(20_000, 11, dim=3)
    solve_tour(p[:50], 0)  # kernels loaded before tracing
    tracemalloc.start()
    try:
        t = solve_tour(p, 0, kicks=1000)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert _is_permutation(t, 20_000)
    assert peak < 60e6, peak


# ---------------------------------------------------------------- LKH on coordinates
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_lkh_on_coordinates(dim):
    """LKH from coordinates returns a permutation beginning at ``start`` whose length is within 1 % of LKH on
    the explicit distance matrix (the existing ``lkh`` solver)."""
    p = _points(300, dim, dim=dim)
    t = lkh_tour(p, start=17, seed=0)
    assert _is_permutation(t, 300) and t[0] == 17
    assert tour_length(p, t) <= 1.01 * solve_tsp(p, solver="lkh").cost


def test_lkh_on_a_plane_in_space():
    """Points on a plane x = const with one point off it (the panel and the home), 3-D: a valid tour that is
    no longer than 1.001 × the neighbour-list search's."""
    g = grid_tasks(0.025).tool_positions
    p = np.vstack([[0.349, -0.011, 0.359], g])
    t = lkh_tour(p)
    assert _is_permutation(t, len(p)) and t[0] == 0
    assert tour_length(p, t) <= 1.001 * tour_length(p, solve_tour(p, 0))


# ---------------------------------------------------------------- synthetic grid
def test_grid_sizes_and_bounds():
    """The 5 mm grid is 91 × 111 = 10,101 targets and 12.5 mm is 37 × 45 = 1,665, spanning the panel area on
    x = 0.57 m with pitch-spaced columns, drilling +x; n=100000 gives the grid closest to 100,000."""
    assert grid_shape(0.005) == (91, 111) and grid_shape(0.0125) == (37, 45)
    t = grid_tasks(0.005)
    assert len(t) == 10_101
    np.testing.assert_allclose(t.positions.min(axis=0), [0.57, -0.225, 0.17])
    np.testing.assert_allclose(t.positions.max(axis=0), [0.57, 0.225, 0.72])
    np.testing.assert_allclose(np.diff(np.unique(t.positions[:, 1])), 0.005, atol=1e-9)
    np.testing.assert_array_equal(t.directions, np.tile([1.0, 0, 0], (len(t), 1)))
    assert len(grid_tasks(0.0125)) == 1_665
    assert abs(len(grid_tasks(n=100_000)) - 100_000) < 500


# ---------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: tour_length([[0, 0], [np.nan, 1]], [0, 1]), "point 1"),
        (lambda: tour_length(np.zeros((3, 2)), [0, 1, 1]), "node 2 is missing"),
        (lambda: tour_length(np.zeros((3, 2)), [0, 1]), "length 3"),
        (lambda: neighbour_lists(np.zeros((3, 2)), 0), "k .candidate neighbours"),
        (lambda: nearest_neighbour_tour(np.zeros((3, 2)), 3), "start node 3"),
        (lambda: improve_tour(np.zeros((3, 2)), [0, 1, 2], kicks=-1), "kicks"),
        (
            lambda: improve_tour(np.zeros((5, 2)), [0, 1, 2, 3, 4], neighbours=np.full((5, 2), 9)),
            "neighbours",
        ),
        (lambda: improve_tour(_points(5, 0), range(5), neighbours=np.full((5, 2), 3)), "row 3 lists point 3"),
        (lambda: repeated_nearest_neighbour(np.zeros((3, 2)), starts=[]), "starts is empty"),
        (lambda: lkh_tour(np.zeros((5, 4))), "d <= 3"),
        (lambda: grid_tasks(-0.01), "pitch"),
        (lambda: grid_tasks(0.01, n=5), "exactly one"),
    ],
)
def test_bad_input_raises_input_error(call, match):
    """Bad points, tours, k, start, kicks, neighbour lists, starts, dimensions and grid arguments raise an
    InputError naming the problem."""
    with pytest.raises(InputError, match=match):
        call()
