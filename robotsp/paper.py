"""The paper's raw results (Suárez-Ruiz, Lembono & Pham, ICRA 2018), read from the authors' own
``benchmarks.hdf5`` (``data/paper_cell/``), as DataFrames with our result columns, and the random target
subsets their benchmark script drew, so every benchmark and figure compares against one copy of the
paper's numbers on the paper's own targets.

Nothing here is typed from the paper's text: the tests check the file against a few printed values."""

from __future__ import annotations

from functools import cache

import numpy as np
import pandas as pd

from .errors import InputError
from .paths import data_dir

LABEL = "paper, Denso VS060"
#: subset sizes of every study (the file's ``number_of_targets``)
SIZES = (25, 50, 100, 150, 200, 245)
#: free-DoF step sizes of the discretisation study: π / divisor
DIVISORS = (1, 2, 3, 4, 6, 12)
#: the seed of the authors' benchmark script: np.random.seed(1), then one legacy draw per size in order
SUBSET_SEED = 1
#: our names of the file's solvers, metrics and methods, in the file's row order
#: (the file's 2-Opt is the paper's own 2-opt, ``paper_two_opt``: it ends on the file's six tours)
TSP_SOLVERS = {b"Exact": "exact", b"2-Opt": "paper_two_opt", b"RNN": "rnn"}
METRICS = {
    b"Euclidean": "euclidean",
    b"Max Joint Difference": "max_joint_diff",
    b"Linear Interpolation": "linear",
}
#: The GLKH rows are labelled GLKH1000, GLKH500, GLKH100, but the script that wrote them ran 100, 500 and
#: 1000 trials in that row order, and the file agrees: the rows' CPU times rise in that order at every size
#: (46, 106, 187 s at 25 holes). Named here by the trials run.
METHODS = {
    b"GLKH1000": "gtsp_glkh100",
    b"GLKH500": "gtsp_glkh500",
    b"GLKH100": "gtsp_glkh1000",
    b"TSP C-Space": "tsp_cspace",
    b"RoboTSP": "robotsp",
}
#: LKH trials of each GLKH row
GLKH_TRIALS = {"gtsp_glkh100": 100, "gtsp_glkh500": 500, "gtsp_glkh1000": 1000}
#: the paper's home (degrees; the authors' script: deg2rad([0, −20, 130, 0, 70, 0]))
HOME_DEG = (0.0, -20.0, 130.0, 0.0, 70.0, 0.0)
#: the paper counts Step 2's graph nodes, which include the home twice (start and end)
HOME_NODES = 2


def results_path():
    return data_dir() / "paper_cell" / "benchmarks.hdf5"


@cache
def raw() -> dict[str, np.ndarray]:
    """Every dataset of ``benchmarks.hdf5``, by its path in the file."""
    import h5py

    out: dict[str, np.ndarray] = {}
    try:
        with h5py.File(results_path(), "r") as f:
            f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if hasattr(obj, "shape") else None)
    except OSError as e:
        raise InputError(f"{results_path()}: cannot read the paper's results: {e}") from None
    sizes = tuple(int(n) for n in out["discretization/number_of_targets"])
    steps = out["discretization/step_sizes"]
    if sizes != SIZES or not np.allclose(steps, np.pi / np.array(DIVISORS)):
        raise InputError(f"{results_path()}: unexpected sizes {sizes} or step sizes {steps.tolist()}")
    return out


def step_label(divisor: int) -> str:
    """The paper's label of the step π / divisor: "π", "π/2", …"""
    return "π" if divisor == 1 else f"π/{divisor}"


def subsets() -> dict[int, np.ndarray]:
    """The paper's target subsets (row indices into the 245 holes) per size: ``np.random.seed(1)``, then
    ``np.random.choice(245, n, replace=False)`` for n = 25, 50, …, 245 in that order (legacy generator)."""
    rng = np.random.RandomState(SUBSET_SEED)
    return {n: rng.choice(SIZES[-1], size=n, replace=False) for n in SIZES}


def subset(n: int) -> np.ndarray:
    """The paper's subset of ``n`` holes (n one of SIZES), in the order it was drawn."""
    if n not in SIZES:
        raise InputError(f"paper subset: n must be one of {', '.join(map(str, SIZES))}, got {n!r}")
    return subsets()[n]


def targets() -> np.ndarray:
    """(245, 6) x, y, z, dx, dy, dz of the holes, as the authors' script stored them."""
    return raw()["targets"]


def _table(group: str, names: dict, key: str, columns: dict[str, str]) -> pd.DataFrame:
    """Rows (n, key, columns…) from ``group``'s (variant × size) datasets, inf (a failed run) as NaN."""
    r = raw()
    labels = [names[v] for v in r[f"{group}/{_rows(group)}"]]
    rows = []
    for j, n in enumerate(SIZES):
        for i, name in enumerate(labels):
            row = {"n": n, key: name}
            for col, ds in columns.items():
                v = float(r[f"{group}/{ds}"][i, j])
                row[col] = v if np.isfinite(v) else float("nan")
            rows.append(row)
    return pd.DataFrame(rows)


def _rows(group: str) -> str:
    return {"tsp": "solvers", "metric": "metrics", "others": "methods"}[group]


def tsp_solvers() -> pd.DataFrame:
    """Step 1 solvers on the first n holes (no home): columns n, solver, cost (m), cpu_time (s),
    optimality_gap (%)."""
    return _table(
        "tsp",
        TSP_SOLVERS,
        "solver",
        {"cost": "cost", "cpu_time": "cpu_time", "optimality_gap": "optimality_gap"},
    )


def metrics() -> pd.DataFrame:
    """Configuration-space metrics on the paper's subsets: columns n, metric, cpu_time (Step 2, s),
    execution_time (s)."""
    return _table("metric", METRICS, "metric", {"cpu_time": "cpu_time", "execution_time": "execution_time"})


def discretization() -> pd.DataFrame:
    """The discretisation study, all 36 cells: columns n, step_label, step (rad), num_configurations (Step
    2's graph nodes, the home twice included), cpu_time (Steps 1–2 with IK, s), execution_time (s)."""
    r = raw()
    rows = []
    for j, n in enumerate(SIZES):
        for i, d in enumerate(DIVISORS):
            rows.append({
                "n": n, "step_label": step_label(d), "step": np.pi / d,
                "num_configurations": int(r["discretization/number_of_configurations"][i, j]),
                "cpu_time": float(r["discretization/cpu_time"][i, j]),
                "execution_time": float(r["discretization/execution_time"][i, j]),
            })  # fmt: skip
    return pd.DataFrame(rows)


def configurations() -> pd.DataFrame:
    """Table I and its unpublished cells: columns n, step_label, step (rad), num_configurations."""
    return discretization()[["n", "step_label", "step", "num_configurations"]]


def comparison() -> pd.DataFrame:
    """Methods compared on the paper's subsets: columns n, method (gtsp_glkh100/500/1000, tsp_cspace,
    robotsp), cpu_time (s), cspace_cost, execution_time (s); NaN where the paper's run failed."""
    return _table(
        "others", METHODS, "method",
        {"cpu_time": "cpu_time", "cspace_cost": "cspace_cost", "execution_time": "execution_time"},
    )  # fmt: skip


def step3_times() -> pd.Series:
    """The execution times of the paper's RoboTSP runs by (n, metric, step_label): its metric study (at π/4)
    and its discretisation study (with max_joint_diff), which share the cell at π/4 and max_joint_diff."""
    cells = {(r.n, r.metric, "π/4"): r.execution_time for r in metrics().itertuples()}
    cells |= {(r.n, "max_joint_diff", r.step_label): r.execution_time for r in discretization().itertuples()}
    return pd.Series(cells, dtype=float).rename_axis(["n", "metric", "step_label"])


def value(table: str, n: int, key: str, column: str) -> float:
    """One of the paper's numbers: ``value("comparison", 245, "robotsp", "execution_time")``."""
    df = globals()[table]()
    key_col = next(c for c in ("solver", "metric", "step_label", "method") if c in df.columns)
    row = df[(df.n == n) & (df[key_col] == key)]
    if len(row) != 1:
        raise InputError(f"paper {table}: no single row for n={n}, {key_col}={key!r}")
    return float(row[column].iloc[0])
