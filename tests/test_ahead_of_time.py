"""Tests of Step 1's kernels compiled ahead of time: built by `make install`, used only while they match their
sources, the same tours as numba's JIT kernels, and no numba in a process that only runs Step 1."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robotsp.tasks import airbus_panel
from robotsp.tsp import ahead_of_time, neighbour_kernels
from robotsp.tsp.ahead_of_time import compiled, jit_kernels, kernels
from robotsp.tsp.neighbour_search import (
    improve_tour,
    nearest_neighbour_tour,
    neighbour_lists,
    repeated_nearest_neighbour,
    solve_tour,
)


def test_the_compiled_module_is_built_and_matches_its_sources():
    """`make install` built the module beside the kernels' sources, its stamp matches them, and Step 1 runs
    on it."""
    entry = compiled()
    assert entry is not None, f"{ahead_of_time.module_path()} is missing or stale: run `make install`"
    assert entry.module.source_tag() == ahead_of_time.source_tag()
    assert kernels() is entry and Path(entry.module.__file__).resolve() == ahead_of_time.module_path()
    assert set(ahead_of_time.SIGNATURES) <= set(dir(entry.module))
    with jit_kernels():
        assert kernels() is neighbour_kernels


def test_the_compiled_entry_points_refuse_arrays_of_another_type():
    """The compiled code trusts its arguments, so its entry points check every array first: another dtype,
    a read-only, strided or wrongly shaped array is a TypeError naming the argument (unchecked, a wrong dtype
    reads past the array's end), and the right ones run."""
    entry = compiled()
    assert entry is not None
    n = 6

    def args(**change):
        a = {"x": 0, "visited": np.zeros(n, bool), "tour": np.zeros(n, np.int64), "filled": 0,
             "unv": np.arange(n, dtype=np.int64), "where": np.arange(n, dtype=np.int64)}  # fmt: skip
        a.update(change)
        return list(a.values())

    frozen = np.zeros(n, np.int64)
    frozen.setflags(write=False)
    for bad in (np.zeros(n, np.int32), frozen, np.zeros(2 * n, np.int64)[::2], np.zeros((n, 1), np.int64)):
        with pytest.raises(TypeError, match="visit: argument 2 must be a writable C-contiguous 1-D int64"):
            entry.visit(*args(tour=bad))
    with pytest.raises(TypeError, match="argument 1 must be a writable C-contiguous 1-D bool"):
        entry.visit(*args(visited=np.zeros(n, np.uint8)))
    good = args()
    entry.visit(*good)
    assert good[1].tolist() == [True] + [False] * (n - 1) and good[2][0] == 0


def test_a_module_built_from_other_sources_is_not_used(monkeypatch):
    """A module whose stamp does not match the sources (the kernels edited since it was built) is passed
    over for the JIT kernels, as is one that is not there."""
    tag = ahead_of_time.source_tag()
    monkeypatch.setattr(ahead_of_time, "source_tag", lambda: tag + 1)
    assert compiled() is None and kernels() is neighbour_kernels
    monkeypatch.setattr(ahead_of_time, "source_tag", lambda: tag)
    assert compiled() is not None
    monkeypatch.setattr(ahead_of_time, "module_path", lambda: ahead_of_time._HERE / "not_built.so")
    assert compiled() is None and kernels() is neighbour_kernels


def _instances():
    rng = np.random.default_rng(11)
    yield "panel", airbus_panel().positions
    yield "random 2-D", rng.random((300, 2))
    yield "random 3-D", rng.random((150, 3))
    yield "clusters", np.repeat(rng.random((12, 3)), 9, axis=0) + 1e-3 * rng.random((108, 3))
    yield "duplicates", np.repeat(rng.random((20, 2)), 3, axis=0)
    yield "line", np.linspace(0, 1, 40)[:, None]


def _tours(p):
    nbr = neighbour_lists(p, 6)
    start = np.random.default_rng(5).permutation(len(p))
    return {
        "dense, kicks": solve_tour(p, 3, k=len(p) - 1, seed=2),
        "k=10, kicks": solve_tour(p, 0, kicks=3 * len(p), seed=7),
        "improve, k=6": improve_tour(p, start, neighbours=nbr),
        "improve, kicks, short segments": improve_tour(p, start, neighbours=nbr, kicks=200, max_segment=3),
        "nearest neighbour, k-d fallback": nearest_neighbour_tour(p, 1, k=2, scan_below=0),
        "nearest neighbour, scans": nearest_neighbour_tour(p, 1, k=2),
        "rnn": repeated_nearest_neighbour(p, [0, 4, 9], k=4),
    }


@pytest.mark.parametrize("name, points", list(_instances()), ids=[n for n, _ in _instances()])
def test_compiled_and_jit_kernels_give_the_same_tours(name, points):
    """The compiled module and numba's JIT kernels give the same tour, node for node, on every driver (nearest
    neighbour with and without the k-d tree, local search, kicks, repeated nearest neighbour), on points with
    ties, duplicates and clusters."""
    if compiled() is None:
        pytest.fail("the compiled module is missing or stale: run `make install`")
    ours = _tours(points)
    with jit_kernels():
        reference = _tours(points)
    assert {k: t.tolist() for k, t in ours.items()} == {k: t.tolist() for k, t in reference.items()}


def test_step_1_in_a_fresh_process_does_not_start_numba(tmp_path):
    """A fresh process that solves Step 1 (the Python API's two_opt on the panel, and the command line's solve
    without Step 3) never imports numba."""
    probe = (
        "import sys, contextlib, io\n"
        "from robotsp.tasks import airbus_panel\n"
        "from robotsp.tsp import solve_tsp\n"
        "from robotsp.cli import main\n"
        "solve_tsp(airbus_panel().positions)\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    code = main(['solve', '--first', '25', '--no-plan', '--out', sys.argv[1]])\n"
        "print(code, 'numba' in sys.modules)\n"
    )
    out = str(tmp_path / "s.json")
    r = subprocess.run([sys.executable, "-c", probe, out], capture_output=True, text=True, check=True)
    assert r.stdout.split() == ["0", "False"], r.stderr
