"""Result tables: their columns and dtypes, the gap to a reference, and reading/writing them as CSV."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .errors import InputError
from .paths import project_path

#: result name -> its columns and their dtypes (nullable where a failed case leaves a value missing)
COLUMNS: dict[str, dict[str, str]] = {
    "tsp_solvers": {"n": "int64", "solver": "str", "cost": "float64", "cpu_time": "float64",
                    "optimal": "boolean", "bound": "float64", "gap": "float64", "note": "str"},
    "metrics": {"n": "int64", "robot": "str", "metric": "str", "cpu_time": "float64",
                "cspace_cost": "float64", "execution_time": "float64", "failures": "Int64",
                "num_configurations": "Int64", "rrt_legs": "Int64", "rrt_time": "float64", "note": "str"},
    "planner_seeds": {"n": "int64", "robot": "str", "seed": "int64", "cspace_cost": "float64",
                      "execution_time": "float64", "cpu_time": "float64", "failures": "Int64",
                      "rrt_legs": "Int64", "rrt_time": "float64", "note": "str"},
    "discretization": {"n": "int64", "robot": "str", "step_label": "str", "step": "float64",
                       "num_configurations": "Int64", "cpu_time": "float64", "execution_time": "float64",
                       "rrt_legs": "Int64", "rrt_time": "float64", "note": "str"},
    "comparison": {"n": "int64", "robot": "str", "method": "str", "cpu_time": "float64",
                   "cspace_cost": "float64", "execution_time": "float64", "failures": "Int64",
                   "solved": "boolean", "stopped_by_limit": "boolean", "gap": "float64", "rrt_legs": "Int64",
                   "rrt_time": "float64", "note": "str"},
    "anytime": {"n": "int64", "robot": "str", "method": "str", "time": "float64", "cost": "float64",
                "note": "str"},
    "robots": {"n": "int64", "robot": "str", "step_label": "str", "step": "float64",
               "num_configurations": "Int64",
               "reachable": "Int64", "cspace_cost": "float64", "execution_time": "float64",
               "cpu_time": "float64", "failures": "Int64", "note": "str"},
    "paper_step3": {"n": "int64", "robot": "str", "metric": "str", "step_label": "str", "step": "float64",
                    "seed": "int64", "cspace_cost": "float64", "execution_time": "float64", "around": "Int64",
                    "around_time": "float64", "failures": "Int64", "note": "str"},
    "reproduction": {"study": "str", "quantity": "str", "variant": "str", "n": "int64", "paper": "float64",
                     "ours": "float64", "difference": "float64", "tolerance": "float64", "within": "str",
                     "why": "str"},
    "reproduction_step3": {"study": "str", "variant": "str", "n": "int64", "paper": "float64",
                           "ours": "float64", "straight": "float64", "rrt_legs": "int64",
                           "rrt_time": "float64", "beyond": "float64"},
}  # fmt: skip
#: relative: equal tours summed in another order differ by rounding only
GAP_TIE = 1e-12
#: where result tables and figures go, relative to the project root (see ``robotsp.paths.project_root``)
RESULTS_DIR = Path("data/results")
FIGURES_DIR = Path("figures")


def relative_gap(value, reference):
    """value / reference − 1, exactly 0 where the two agree to rounding (scalars or arrays)."""
    g = np.asarray(value, dtype=float) / np.asarray(reference, dtype=float) - 1.0
    g = np.where(np.abs(g) < GAP_TIE, 0.0, g)
    return float(g) if g.ndim == 0 else g


def gap(df: pd.DataFrame, key: str, reference: str, value: str) -> pd.Series:
    """Per row, ``value`` relative to the ``reference`` row (``df[key] == reference``) at the same n;
    NaN where the reference has no value."""
    ref = df[df[key] == reference].groupby("n")[value].first()
    return pd.Series(
        relative_gap(df[value].to_numpy(float), df["n"].map(ref).to_numpy(float)),
        index=df.index,
        dtype="float64",
    )


def frame(df: pd.DataFrame, name: str) -> pd.DataFrame:
    """The result ``name``'s columns, in order and with their dtypes (missing columns filled with NA)."""
    cols = COLUMNS[name]
    df = df.reindex(columns=list(cols))
    if "note" in cols:
        df["note"] = df["note"].astype(object).fillna("")
    return df.astype(cols).reset_index(drop=True)


def resolve_dir(path=None, default: Path = RESULTS_DIR) -> Path:
    """A results or figures folder: absolute as given, relative under the project root (None: ``default``)."""
    return project_path(default if path is None else path)


def _check_name(name) -> str:
    if not isinstance(name, str) or not name or Path(name).name != name or name.startswith("."):
        raise InputError(f"name must be a plain file name without directories, got {name!r}")
    return name


def save_results(df: pd.DataFrame, name: str, results_dir=None) -> Path:
    """Write ``df`` to <results_dir>/<name>.csv (the folder is created), and how it was made to <name>.json
    beside it (robotsp.provenance); return the CSV's path."""
    from . import provenance

    out = resolve_dir(results_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{_check_name(name)}.csv"
    df.to_csv(path, index=False)
    provenance.write_sidecar(path)
    return path


def load_results(name: str, results_dir=None) -> pd.DataFrame:
    """Read <results_dir>/<name>.csv; the known result tables get their column dtypes back."""
    path = resolve_dir(results_dir) / f"{_check_name(name)}.csv"
    if not path.is_file():
        raise InputError(f"no results {name!r}: {path} does not exist")
    df = pd.read_csv(path)
    if name in COLUMNS:
        cols = {c: t for c, t in COLUMNS[name].items() if c in df}
        if "note" in cols:
            df["note"] = df["note"].astype(object).fillna("")
        df = df.astype(cols)
    return df
