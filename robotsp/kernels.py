"""The numba kernels (Step 1's tour search, RoboTSP+'s GTSP search) compiled into numba's on-disk cache:
``python -m robotsp.kernels [tsp|gtsp]``; ``make test`` runs both side by side before the tests."""

from __future__ import annotations

import sys
import time

import numpy as np


def _tsp() -> None:
    from .tsp import solve_tsp
    from .tsp.ahead_of_time import jit_kernels

    with jit_kernels():  # the compiled module, where built, would leave numba's cache as it is
        solve_tsp(np.random.default_rng(0).random((20, 3)), solver="two_opt")


def _gtsp() -> None:
    from .gtsp.search.driver import warm_up

    warm_up()


#: kernel family -> a tiny solve that compiles (or loads from the cache) all of its kernels
FAMILIES = {"tsp": _tsp, "gtsp": _gtsp}


def compile_kernels(families=tuple(FAMILIES)) -> float:
    """Compile (or load from the cache) every kernel of ``families``; the CPU seconds taken."""
    t0 = time.process_time()
    for name in families:
        FAMILIES[name]()
    return time.process_time() - t0


if __name__ == "__main__":
    names = sys.argv[1:] or list(FAMILIES)
    unknown = [n for n in names if n not in FAMILIES]
    if unknown:
        sys.exit(f"robotsp.kernels: unknown kernel family {unknown[0]!r}; choose from {', '.join(FAMILIES)}")
    print(f"numba kernels ({', '.join(names)}) compiled and cached ({compile_kernels(names):.0f} s CPU)")
