"""RoboTSP+'s GTSP local search, at its former import path: see ``robotsp.gtsp.search``."""

from .gtsp.search import (
    ALL_MOVES,
    MAX_TARGETS,
    Move,
    SearchParams,
    SearchResult,
    SearchStats,
    improve,
    tour_cost,
    warm_up,
)

__all__ = [
    "ALL_MOVES",
    "MAX_TARGETS",
    "Move",
    "SearchParams",
    "SearchResult",
    "SearchStats",
    "improve",
    "tour_cost",
    "warm_up",
]
