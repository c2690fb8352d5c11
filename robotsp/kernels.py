"""The numba kernels (Step 1's tour search, RoboTSP+'s GTSP search) compiled ahead into numba's on-disk cache:
``make test`` runs ``python -m robotsp.kernels`` before the tests, so that no test process spends the minute
of compiling them (several processes starting at once would each compile them)."""

from __future__ import annotations

import time

import numpy as np


def compile_kernels() -> float:
    """Compile (or load from the cache) every numba kernel by a tiny solve of each; the CPU seconds taken."""
    from .gtsp.search.driver import warm_up
    from .tsp import solve_tsp

    t0 = time.process_time()
    solve_tsp(np.random.default_rng(0).random((20, 3)), solver="two_opt")
    warm_up()
    return time.process_time() - t0


if __name__ == "__main__":
    print(f"numba kernels compiled and cached ({compile_kernels():.0f} s CPU)")
