"""RoboTSP+: a local search on the GTSP itself, started from the RoboTSP solution.

Moves (2-opt, Or-opt of 1–3 targets in either direction, swap) come from neighbour lists and are costed in
the problem's C-space metric with the configurations of the targets they touch re-chosen (a small layered
shortest path between fixed neighbours); they alternate with the exact configuration choice for the whole
order (Step 2's dynamic programme, "cluster optimisation", Karapetyan & Gutin 2012). An iterated local search
perturbs the best tour by double bridges and by configuration kicks (a stretch of the tour forced into
another arm configuration, then re-optimised), and now and then re-orders the tour for its configurations
by a C-space TSP (LKH), which lets whole regions of targets change arm configuration together.

The metric is only called on whole layer pairs: the edge costs of the candidate pairs of targets are computed
once into a pool (``pool``), and a move may only create legs between pooled pairs. The search itself is a
numba kernel: its state (``tour``), the moves (``moves``), the iterated local search (``local_search``); the
Python side is ``driver``."""

from .driver import (
    MAX_TARGETS,
    KickCounts,
    MoveCounts,
    SearchParams,
    SearchResult,
    SearchStats,
    improve,
    tour_cost,
    warm_up,
)
from .moves import ALL_MOVES, Move

__all__ = [
    "ALL_MOVES",
    "MAX_TARGETS",
    "KickCounts",
    "Move",
    "MoveCounts",
    "SearchParams",
    "SearchResult",
    "SearchStats",
    "improve",
    "tour_cost",
    "warm_up",
]
