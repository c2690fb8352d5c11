"""One process at a time compiles a family of numba kernels: processes starting at once (test workers, joblib
or dask workers, notebooks) on a fresh install then compile the minute-long RoboTSP+ kernels once, and the
others, having waited, load them from numba's cache."""

from __future__ import annotations

import hashlib
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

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
