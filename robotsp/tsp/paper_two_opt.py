"""The paper's own Step 1: 2-opt exactly as its published code runs it, for reproducing its numbers.

From the nodes in their given order, scan the moves (i, k), i = 0..n-2, k = i+1..n-1 — reverse
t[i..k], replacing edges (t[i-1], t[i]) and (t[k], t[k+1]) — and make the first one that shortens the
tour, strictly; then scan again from the start, until a whole scan finds none. Each scan is one
vectorised pass over every move. It stops: a strict gain in floating point is a strict gain in the exact
sum of the edges' values (rounding is monotone), so no tour repeats. With the same distances it makes the
same moves as the paper's code and ends on the same tour, ties included (``benchmarks.hdf5`` holds its
six tours)."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import TourAnswer, TSPInstance


def first_improvement_two_opt(d: np.ndarray) -> np.ndarray:
    """The tour the paper's 2-opt ends on from the order 0..n-1 over the symmetric distance matrix ``d``."""
    n = len(d)
    t = np.arange(n)
    if n < 4:
        return t
    i, k = np.triu_indices(n, 1)  # row-major: the order the paper's loops visit the moves
    keep = ~((i == 0) & (k == n - 1))  # that move's two edges share a node: not a move
    i, k = i[keep], k[keep]
    while True:
        a, b, c, e = t[i - 1], t[i], t[k], t[(k + 1) % n]
        gains = d[a, b] + d[c, e] > d[a, c] + d[b, e]
        first = int(np.argmax(gains))
        if not gains[first]:
            return t
        lo, hi = int(i[first]), int(k[first]) + 1
        t[lo:hi] = t[lo:hi][::-1].copy()


class PaperTwoOpt:
    """The paper's 2-opt (first improvement from the given order, the scan restarting after every move):
    the Step 1 of its published results. Cubic in the number of nodes; ``two_opt`` is the faster and better
    one for any other use."""

    name = "paper_two_opt"
    display_name = "2-opt (the paper's)"

    def solve(self, instance: TSPInstance, *, time_limit, seed) -> TourAnswer:
        if not instance.dense:
            raise InputError(
                f"TSP solver paper_two_opt: {instance.n} points, above the {instance.dense_max} it takes "
                "(its time grows with the cube of n); use two_opt"
            )
        return TourAnswer(first_improvement_two_opt(instance.distances))
