"""One planner seed moves every cell together: OpenRAVE restarts its planner's and smoother's generators from
a fixed seed at every planning call, so one run of the paper's Step 3 draws the same numbers for every leg,
and whether those draws are lucky is shared by every cell the run times. ``shared_draws`` counts, for each
of our planner seeds and for the paper's run, the cells in which it is slower than the median of our seeds:
evidence for the reproduction report on why one run of the paper can lie on one side of our median in most
cells."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import paper
from .errors import InputError

#: a cell of the paper's Step 3 runs (``paper_step3_benchmark``, ``paper.step3_times``): size, metric, step
KEY = ["n", "metric", "step_label"]


@dataclass(frozen=True)
class SharedDraws:
    """Over the cells where the paper's run and our median both finished: how many there are, in how many
    the paper's run is slower than our median, and the same count for each of our planner seeds."""

    cells: int
    paper_slower: int
    seeds_slower: dict[int, int]

    def __post_init__(self):
        counts = [self.paper_slower, *self.seeds_slower.values()]
        if self.cells < 1 or not self.seeds_slower or any(not 0 <= c <= self.cells for c in counts):
            raise InputError(f"shared draws: counts {counts} do not fit {self.cells} cells")

    def _verdict(self, lo: int, hi: int) -> str:
        if lo <= self.paper_slower <= hi:
            return (
                "That lies within our seeds' range: one run slower than our median in most cells is what "
                "one seed of this planner can give, not by itself a sign that its Step 3 differs from ours."
            )
        side = "more" if self.paper_slower > hi else "fewer"
        return f"That is {side} than any of our seeds: beyond what one seed of our re-implementation gives."

    def section(self) -> list[str]:
        """The report's section: the sentence and one row per planner seed."""
        lo, hi = min(self.seeds_slower.values()), max(self.seeds_slower.values())
        lines = [
            "",
            "## One planner seed, every cell",
            "",
            "OpenRAVE restarts its planner's and smoother's random generators from a fixed seed (its planner "
            "parameters', 0 unless set) at every planning call, so one run of the paper's Step 3 draws the "
            "same numbers for every leg, and our runs of it do the same, one per planner seed "
            "(`robotsp.paper_step3`). Whether those draws are lucky is then shared by every cell: over the "
            f"{self.cells} cells where the paper's run and our median both finished, each of our seeds is "
            f"slower than our median in {lo}–{hi} of them, and the paper's run in {self.paper_slower}. "
            f"{self._verdict(lo, hi)}",
            "",
            "| run | cells slower than our median |",
            "|---|---|",
        ]
        lines += [f"| our planner seed {s} | {c} of {self.cells} |" for s, c in self.seeds_slower.items()]
        return lines + [f"| the paper's | {self.paper_slower} of {self.cells} |"]


def shared_draws(runs: pd.DataFrame | None) -> SharedDraws | None:
    """Counts over ``runs`` (the paper's Step 3 per planner seed, ``paper_step3.csv``); None without runs."""
    if runs is None or runs.empty:
        return None
    missing = sorted({*KEY, "seed", "execution_time"} - set(runs))
    if missing:
        raise InputError(f"paper_step3 runs: missing columns {missing}")
    times = runs.pivot_table(index=KEY, columns="seed", values="execution_time", aggfunc="first")
    theirs = paper.step3_times().reindex(times.index)
    median = times.median(axis=1)
    ok = np.isfinite(theirs) & np.isfinite(median)
    if not ok.any():
        return None
    times, theirs, median = times[ok], theirs[ok], median[ok]
    slower = {int(s): int((times[s] > median).sum()) for s in times.columns}
    return SharedDraws(int(ok.sum()), int((theirs > median).sum()), slower)
