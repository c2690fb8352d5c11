"""Step 1's kernels (``neighbour_kernels``) compiled ahead of time into an extension module, so that a fresh
process runs Step 1 without starting numba: its import and first dispatch take about half a second, which a
one-shot ``robotsp solve`` would otherwise pay on every call.

``make install`` builds the module (``python -m robotsp.tsp.ahead_of_time``, with numba's ``pycc``) next to
this file. It carries a hash of the kernels' sources, their signatures and the NumPy version it was built
against, and is used only while that hash matches; else the JIT kernels run — the same code, so the same
answers, compiled (or loaded from numba's cache) at first use."""

from __future__ import annotations

import hashlib
import importlib
import os
import sys
import tempfile
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path
from types import ModuleType

import numpy as np

MODULE = "_neighbour_kernels_aot"
_HERE = Path(__file__).resolve().parent
_SOURCES = ("neighbour_kernels.py", "tour_kernels.py")

_P, _NBR, _LOG = "f8[:, ::1]", "i8[:, ::1]", "i8[:, ::1]"
_I, _B = "i8[::1]", "b1[::1]"
#: entry point -> its signature in the compiled module: the arrays as the drivers pass them (C-contiguous
#: float64 points, int64 nodes, bool flags)
SIGNATURES = {
    "visit": f"void(i8, {_B}, {_I}, i8, {_I}, {_I})",
    "nn_walk": f"i8({_P}, {_NBR}, {_B}, {_I}, i8, {_I}, {_I}, i8)",
    "search": f"f8({_P}, {_NBR}, {_I}, {_I}, {_I}, {_B}, {_LOG}, {_I}, i8, f8, i8)",
    "kicks": f"f8({_P}, {_NBR}, {_I}, {_I}, {_I}, {_B}, {_LOG}, {_I}, i8, f8, i8, i8, i8, i8)",
}

_jit_only = False


@cache
def source_tag() -> int:
    """A 62-bit hash of what the compiled module must match: the kernels' sources, the signatures, NumPy's
    version (its C API) and Python's extension suffix (read once per process: every Step 1 call asks)."""
    h = hashlib.sha256()
    for name in _SOURCES:
        h.update((_HERE / name).read_bytes())
    h.update(repr(sorted(SIGNATURES.items())).encode())
    h.update(np.__version__.encode())
    h.update(_suffix().encode())
    return int.from_bytes(h.digest()[:8], "little") >> 2


def _suffix() -> str:
    from importlib.machinery import EXTENSION_SUFFIXES

    return EXTENSION_SUFFIXES[0]


def module_path() -> Path:
    """Where the compiled module lives (built or not)."""
    return _HERE / f"{MODULE}{_suffix()}"


def compiled() -> ModuleType | None:
    """The compiled module if it is built and matches the sources (``source_tag``), else None."""
    if not module_path().is_file():
        return None
    try:
        mod = importlib.import_module(f"{__package__}.{MODULE}")
    except ImportError:
        return None
    return mod if mod.source_tag() == source_tag() else None


def kernels() -> ModuleType:
    """The kernels Step 1 runs: the compiled module where a matching one is built, else the JIT kernels."""
    mod = None if _jit_only else compiled()
    if mod is None:
        from . import neighbour_kernels as mod
    return mod


@contextmanager
def jit_kernels() -> Iterator[None]:
    """Run Step 1 on the JIT kernels in this block (to compile them into numba's cache, or to compare)."""
    global _jit_only
    before, _jit_only = _jit_only, True
    try:
        yield
    finally:
        _jit_only = before


def build(out_dir: Path | None = None) -> Path:
    """Compile the kernels into the extension module (in ``out_dir``, default beside this file); its path.

    Built in a scratch folder and moved into place in one step, so a process importing it meanwhile sees the
    old module or the new one, never part of one."""
    from numba.core.errors import NumbaPendingDeprecationWarning

    from . import neighbour_kernels

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumbaPendingDeprecationWarning)  # pycc's; the JIT is the fallback
        from numba.pycc import CC

        out_dir = _HERE if out_dir is None else Path(out_dir)
        tag = source_tag()
        with tempfile.TemporaryDirectory(dir=out_dir) as scratch:
            cc = CC(MODULE)
            cc.output_dir = scratch
            cc.verbose = False
            for name, signature in SIGNATURES.items():
                cc.export(name, signature)(getattr(neighbour_kernels, name).py_func)
            cc.export("source_tag", "i8()")(lambda: tag)
            cc.compile()
            (built,) = Path(scratch).glob(f"{MODULE}*")
            target = out_dir / f"{MODULE}{_suffix()}"
            os.replace(built, target)
    return target


if __name__ == "__main__":
    print(f"Step 1's kernels compiled ahead of time: {build()}")
    sys.exit(0 if compiled() is not None else 1)
