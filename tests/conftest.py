"""Shared fixtures, built once per test process (each pytest-xdist worker builds its own): the Airbus panel,
the UR5 with drill in its scene, its π/4 configuration layers, the 50- and 245-hole problems on it, and a
headless Chromium for the browser tests; ``shared``, for a value computed once per run across workers, and
``tiny_notebook``, a notebook's tiny run shared so."""

import fcntl
import os
import pickle
from pathlib import Path

import pytest
from hypothesis import settings

# The property tests draw the same examples on every machine and in every run, so that a red CI run
# reproduces from its commit alone; HYPOTHESIS_PROFILE=explore draws fresh examples to hunt for new failures
settings.register_profile("reproducible", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "reproducible"))

# robotsp is imported inside the fixtures: pytest-xdist's controller loads this file before it starts the
# workers, and needs none of it


@pytest.fixture(scope="session")
def panel():
    from robotsp.tasks import airbus_panel

    return airbus_panel()


@pytest.fixture(scope="session")
def ur5(panel):
    from robotsp.robot import load_robot
    from robotsp.scene import default_scene

    return load_robot("ur5", default_scene(panel))


@pytest.fixture(scope="session")
def layers(panel, ur5):
    import numpy as np

    from robotsp.layers import compute_layers

    return compute_layers(panel, ur5, np.pi / 4)


@pytest.fixture(scope="session")
def problem50(panel, ur5):
    """A 50-hole instance (a random subset drawn with seed 0) on the UR5 at π/4."""
    from robotsp.problem import make_problem

    return make_problem(panel.sample(50, seed=0), ur5)


@pytest.fixture(scope="session")
def problem245(panel, ur5):
    """Every panel hole on the UR5 at π/4."""
    from robotsp.problem import make_problem

    return make_problem(panel, ur5)


@pytest.fixture(scope="session")
def chromium():
    """A Chromium binary: found, or installed with apt-get when running as root; else the test is skipped."""
    from browser import ensure_chromium

    exe, why = ensure_chromium()
    if exe is None:
        pytest.skip(why)
    return exe


@pytest.fixture(scope="session")
def run_dir(tmp_path_factory) -> Path:
    """The run's temporary folder, the same for every pytest-xdist worker of the run."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@pytest.fixture(scope="session")
def shared(run_dir):
    """``shared(name, fn)``: fn() computed once for the whole run, whichever pytest-xdist worker asks first
    (under a file lock, pickled into the run's temporary folder, which every worker of the run shares); the
    other workers read it back instead of computing it again."""

    def compute(name: str, fn):
        path = run_dir / f"shared-{name}.pkl"
        with open(run_dir / f"shared-{name}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            if not path.exists():
                path.write_bytes(pickle.dumps(fn()))
            return pickle.loads(path.read_bytes())

    return compute


@pytest.fixture(scope="session")
def tiny_notebook(shared, run_dir):
    """``tiny_notebook(name)``: the notebook run once for the whole run with its tiny parameters (a
    ``notebook_run.TinyRun``), its results and figures in the run's temporary folder; the notebook tests
    check the run, the sweep tests read its result tables."""

    from notebook_run import tiny_run

    def run(name: str):
        return shared(f"notebook-{name}", lambda: tiny_run(name, run_dir / f"notebook-{name}"))

    return run
