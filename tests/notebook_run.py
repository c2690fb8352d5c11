"""The project's notebooks run as ``make figures`` runs them (papermill, the python3 kernel, the project root
as working folder), here with their tiny parameters (notebooks/params/tiny/)."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from robotsp.paths import project_root

if TYPE_CHECKING:
    import nbformat

REPO_ROOT = project_root(Path(__file__).parent)
NB_DIR = REPO_ROOT / "notebooks"
TINY = NB_DIR / "params" / "tiny"


def tiny(name: str) -> dict:
    """The notebook's tiny parameters ({} if it has no file)."""
    path = TINY / f"{name}.yaml"
    return yaml.safe_load(path.read_text()) if path.is_file() else {}


def execute(name: str, out: Path, **parameters) -> nbformat.NotebookNode:
    """Run notebook ``name`` with its tiny parameters and ``parameters`` into <out>/<name>.ipynb; the run."""
    import nbformat
    import papermill

    papermill.execute_notebook(
        str(NB_DIR / f"{name}.ipynb"),
        str(out / f"{name}.ipynb"),
        kernel_name="python3",
        parameters={**tiny(name), **parameters},
        cwd=str(REPO_ROOT),
        progress_bar=False,
    )
    return nbformat.read(out / f"{name}.ipynb", as_version=4)


@dataclass(frozen=True)
class TinyRun:
    """A notebook run with its tiny parameters: where its results and figures went, its wall time (s)."""

    results: Path
    figures: Path
    elapsed: float


def tiny_run(name: str, out: Path) -> TinyRun:
    """Run notebook ``name`` with its tiny parameters, its results and figures under ``out``."""
    results, figures = out / "results", out / "figures"
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    execute(name, out, results_dir=str(results), figures_dir=str(figures))
    return TinyRun(results, figures, time.monotonic() - t0)
