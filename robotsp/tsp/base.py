"""The Step 1 contract: a TSP instance, a solver's answer, the tour robotsp reports, and distances."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np

from ..errors import InputError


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


@dataclass(frozen=True)
class TourAnswer:
    """What a solver returns: a permutation of the nodes, whether it is proven optimal, and a lower bound."""

    tour: np.ndarray
    optimal: bool = False
    bound: float | None = None


#: above this many nodes given as points, no n×n matrix is built: solvers work from the coordinates
DENSE_MAX = 500


@dataclass(frozen=True, eq=False)
class TSPInstance:
    """A symmetric closed TSP from ``start``: node coordinates (Euclidean distances) or an explicit matrix.
    ``dense`` says whether solvers may use the n×n matrix (a matrix was given, or there are few points)."""

    points: np.ndarray | None
    matrix: np.ndarray | None
    start: int = 0
    dense_max: int = DENSE_MAX

    @property
    def n(self) -> int:
        return len(self.points) if self.points is not None else len(self.matrix)

    @property
    def dense(self) -> bool:
        return self.matrix is not None or self.n <= self.dense_max

    @cached_property
    def distances(self) -> np.ndarray:
        """The dense n×n distance matrix (computed once from the points when none was given)."""
        if self.matrix is not None:
            return self.matrix
        if not self.dense:
            raise InputError(f"{self.n} points: above {self.dense_max} no distance matrix is built")
        return distance_matrix(self.points)


class TSPSolver(Protocol):
    """A Step 1 solver: a closed tour over every node of ``instance``, within ``time_limit`` seconds when
    it honours one (None: its own stopping rule), reproducible for a given ``seed``."""

    name: str
    display_name: str

    def solve(self, instance: TSPInstance, *, time_limit: float | None, seed: int) -> TourAnswer: ...


def check_points(points) -> np.ndarray:
    """``points`` as a finite, non-empty float (n, d) array (a 1-D array is n points on a line)."""
    p = np.asarray(points, dtype=float)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2 or len(p) < 1:
        raise InputError(f"points must be a non-empty (n, d) array, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise InputError("points contain NaN or infinite coordinates")
    return p


def distance_matrix(points) -> np.ndarray:
    """Euclidean distance matrix (n×n) of an (n, d) array of points."""
    p = check_points(points)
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
