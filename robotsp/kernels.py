"""The numba kernels (Step 1's tour search, RoboTSP+'s GTSP search): compiled ahead into numba's on-disk cache
(``python -m robotsp.kernels [tsp|gtsp]``); RoboTSP+'s, the minute-long ones, by one process at a time
(``compiling``, held by its warm-up), so that processes starting at once (test workers, joblib or dask
workers, notebooks) compile them once and the others load them from the cache."""

from __future__ import annotations

import hashlib
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

try:
    import fcntl
except ImportError:  # not POSIX: no lock, each process compiles what its cache lacks
    fcntl = None


def lock_path(family: str) -> Path:
    """The lock file of a kernel family of this copy of robotsp (its sources' folder names it)."""
    tag = hashlib.sha1(str(Path(__file__).resolve().parent).encode()).hexdigest()[:12]
    return Path(tempfile.gettempdir()) / f"robotsp-kernels-{family}-{tag}.lock"


@contextmanager
def compiling(family: str) -> Iterator[None]:
    """Hold the family's lock, across processes, while this one compiles its kernels or loads them from the
    cache; a process that waited finds them cached by the one that held it."""
    if fcntl is None:
        yield
        return
    with open(lock_path(family), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _tsp() -> None:
    from .tsp import solve_tsp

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
