"""How one planner seed moves every cell together: counts checked by hand on three of the paper's cells
(paper.step3_times: 19.70, 36.13 and 20.13 s), the report's verdict on either side of our seeds' range, and
bad input refused."""

import numpy as np
import pandas as pd
import pytest

from robotsp.errors import InputError
from robotsp.shared_draws import SharedDraws, shared_draws


def _runs(times: dict) -> pd.DataFrame:
    """Rows as paper_step3.csv has them: times[cell] lists seed 0, 1, 2's execution times."""
    rows = [{"n": n, "metric": m, "step_label": s, "seed": k, "execution_time": t}
            for (n, m, s), ts in times.items() for k, t in enumerate(ts)]  # fmt: skip
    return pd.DataFrame(rows)


def test_counts_by_hand():
    # medians 19, 31, 22: the paper (19.7, 36.1, 20.1) is slower in the first two; a seed equal to the median
    # is not slower, one that did not finish is
    runs = _runs({(25, "max_joint_diff", "π/4"): [18.0, 19.0, 25.0],
                  (50, "max_joint_diff", "π/4"): [32.0, 29.0, 31.0],
                  (25, "euclidean", "π/4"): [22.0, 21.0, np.inf]})  # fmt: skip
    got = shared_draws(runs)
    assert got == SharedDraws(cells=3, paper_slower=2, seeds_slower={0: 1, 1: 0, 2: 2})


def test_a_cell_whose_median_did_not_finish_is_left_out():
    runs = _runs(
        {
            (25, "max_joint_diff", "π/4"): [np.inf, np.inf, 19.0],
            (50, "max_joint_diff", "π/4"): [30.0, 29.0, 31.0],
        }
    )
    assert shared_draws(runs) == SharedDraws(cells=1, paper_slower=1, seeds_slower={0: 0, 1: 0, 2: 1})


def test_the_verdict_follows_the_counts():
    within = "\n".join(SharedDraws(10, 7, {0: 2, 1: 8}).section())
    assert "2–8 of them, and the paper's run in 7" in within and "within our seeds' range" in within
    assert "| our planner seed 1 | 8 of 10 |" in within and "| the paper's | 7 of 10 |" in within
    beyond = "\n".join(SharedDraws(10, 9, {0: 2, 1: 8}).section())
    assert "more than any of our seeds" in beyond and "within our seeds' range" not in beyond


def test_bad_input_is_refused():
    assert shared_draws(None) is None and shared_draws(pd.DataFrame()) is None
    with pytest.raises(InputError, match="missing columns"):
        shared_draws(pd.DataFrame({"n": [25], "seed": [0]}))
    with pytest.raises(InputError, match="do not fit"):
        SharedDraws(3, 4, {0: 1})
    with pytest.raises(InputError, match="do not fit"):
        SharedDraws(3, 1, {})
