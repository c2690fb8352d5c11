"""The paper's own 2-opt: the tours of its raw results file, and the same moves as its loops."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotsp import paper
from robotsp.errors import InputError
from robotsp.tsp import distance_matrix, solve_tsp


def _loops(d) -> list[int]:
    """The paper's scan, written as its nested loops: the first strictly shortening move, then a new scan."""
    n = len(d)
    t = list(range(n))
    moved = True
    while moved:
        moved = False
        for i in range(n - 1):
            for k in range(i + 1, n):
                a, b, c, e = t[i - 1], t[i], t[k], t[(k + 1) % n]
                if a == c or b == e:
                    continue
                if d[a][b] + d[c][e] > d[a][c] + d[b][e]:
                    t[i : k + 1] = reversed(t[i : k + 1])
                    moved = True
                    break
            if moved:
                break
    return t


@pytest.mark.parametrize("n", paper.SIZES)
def test_the_papers_tours_on_the_first_n_holes(n):
    """On the first n holes it ends on the 2-Opt tour the paper's file stores, with the file's cost."""
    tour = solve_tsp(paper.targets()[:n, :3], solver="paper_two_opt")
    theirs = paper.raw()[f"tsp/tour{n:03d}"][1]
    np.testing.assert_array_equal(tour.tour, theirs)
    cost = float(paper.tsp_solvers().query("solver == 'paper_two_opt' and n == @n")["cost"].iloc[0])
    assert tour.cost == pytest.approx(cost, rel=1e-6)


@settings(max_examples=40, deadline=None)
@given(
    n=st.integers(4, 24),
    seed=st.integers(0, 2**31 - 1),
    grid=st.booleans(),
)
def test_the_same_moves_as_the_papers_loops(n, seed, grid):
    """The same tour as the literal loops, on random points and on grid points (whose equal distances make
    ties that strictly-shortening moves must leave alone)."""
    rng = np.random.default_rng(seed)
    p = rng.integers(0, 4, (n, 2)).astype(float) if grid else rng.random((n, 3))
    p = np.unique(p, axis=0) if grid else p
    if len(p) < 4:
        return
    d = distance_matrix(p)
    start = int(rng.integers(len(p)))
    expected = _loops(d)
    expected = np.roll(expected, -expected.index(start))
    np.testing.assert_array_equal(solve_tsp(dist=d, solver="paper_two_opt", start=start).tour, expected)


def test_refuses_points_above_the_dense_threshold():
    """Its time grows with n³: above the dense threshold it says so and names the solver to use."""
    with pytest.raises(InputError, match="paper_two_opt: 30 points, above the 10 it takes .*use two_opt"):
        solve_tsp(np.random.default_rng(0).random((30, 2)), solver="paper_two_opt", dense_max=10)
