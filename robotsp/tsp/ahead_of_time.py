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
from types import ModuleType, SimpleNamespace

import numpy as np

MODULE = "_neighbour_kernels_aot"
_HERE = Path(__file__).resolve().parent
_SOURCES = ("neighbour_kernels.py", "tour_kernels.py")

_F2, _I2 = ("f8", np.float64, 2), ("i8", np.int64, 2)
_I1, _B1 = ("i8", np.int64, 1), ("b1", np.bool_, 1)
#: entry point -> (return type, argument types): scalars by name, arrays as (name, dtype, ndim), all of them
#: C-contiguous and writable (the points as float64, nodes as int64, flags as bool)
ENTRY_POINTS = {
    "visit": ("void", ("i8", _B1, _I1, "i8", _I1, _I1)),
    "nn_walk": ("i8", (_F2, _I2, _B1, _I1, "i8", _I1, _I1, "i8")),
    "search": ("f8", (_F2, _I2, _I1, _I1, _I1, _B1, _I2, _I1, "i8", "f8", "i8")),
    "kicks": ("f8", (_F2, _I2, _I1, _I1, _I1, _B1, _I2, _I1, "i8", "f8", "i8", "i8", "i8", "i8")),
}


def _signature(result: str, args) -> str:
    def one(a):
        return a if isinstance(a, str) else f"{a[0]}[{', '.join([':'] * (a[2] - 1) + ['::1'])}]"

    return f"{result}({', '.join(one(a) for a in args)})"


#: entry point -> its signature in the compiled module
SIGNATURES = {name: _signature(*spec) for name, spec in ENTRY_POINTS.items()}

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


def compiled() -> SimpleNamespace | None:
    """The compiled module's entry points where it is built and matches the sources (``source_tag``)."""
    if not module_path().is_file():
        return None
    try:
        mod = importlib.import_module(f"{__package__}.{MODULE}")
    except ImportError:
        return None
    return _checked(mod) if mod.source_tag() == source_tag() else None


@cache
def _checked(mod: ModuleType) -> SimpleNamespace:
    """``mod``'s entry points behind a check of their arrays: compiled code trusts its arguments' types, where
    a wrong dtype would read memory out of bounds and a read-only array be written to."""

    def guard(name, fn, args):
        arrays = [(k, np.dtype(a[1]), a[2]) for k, a in enumerate(args) if not isinstance(a, str)]

        def call(*values):
            for k, dtype, ndim in arrays:
                v = values[k]
                ok = isinstance(v, np.ndarray) and v.dtype == dtype and v.ndim == ndim
                if not (ok and (flags := v.flags).c_contiguous and flags.writeable):
                    raise TypeError(
                        f"{name}: argument {k} must be a writable C-contiguous {ndim}-D {dtype} array"
                    )
            return fn(*values)

        return call

    entry = {name: guard(name, getattr(mod, name), args) for name, (_, args) in ENTRY_POINTS.items()}
    return SimpleNamespace(module=mod, **entry)


def kernels() -> ModuleType | SimpleNamespace:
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


def build() -> Path:
    """Compile the kernels into the extension module beside this file; its path.

    Built in a scratch folder and moved into place in one step, so a process importing it meanwhile sees the
    old module or the new one, never part of one."""
    from numba.core.errors import NumbaPendingDeprecationWarning

    from . import neighbour_kernels

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumbaPendingDeprecationWarning)  # pycc's; the JIT is the fallback
        from numba.pycc import CC

        tag = source_tag()
        with tempfile.TemporaryDirectory(dir=_HERE) as scratch:
            cc = CC(MODULE)
            cc.output_dir = scratch
            cc.verbose = False
            for name, signature in SIGNATURES.items():
                cc.export(name, signature)(getattr(neighbour_kernels, name).py_func)
            cc.export("source_tag", "i8()")(lambda: tag)
            cc.compile()
            (built,) = Path(scratch).glob(f"{MODULE}*")
            os.replace(built, module_path())
    return module_path()


if __name__ == "__main__":
    print(f"Step 1's kernels compiled ahead of time: {build()}")
    sys.exit(0 if compiled() is not None else 1)
