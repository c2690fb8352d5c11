"""The paper notebooks: committed clean with a papermill parameters cell, and each runs end to end with tiny
parameters (notebooks/params/tiny/) into a temporary directory, producing its CSV and figure files."""

import hashlib

import nbformat
import pandas as pd
import pytest
import yaml
from notebook_run import NB_DIR, REPO_ROOT, execute, tiny

from robotsp import provenance

papermill = pytest.importorskip("papermill")

# notebook -> (results it writes: name -> columns that must be there, figure stems, table stems)
PAPER_NOTEBOOKS = {
    "01_tsp_solvers": (
        {"tsp_solvers": ["n", "solver", "cost", "cpu_time", "optimal", "gap"]},
        ["tsp_solvers"],
        [],
    ),
    "02_metrics": (
        {
            "metrics": ["n", "metric", "cpu_time", "cspace_cost", "execution_time", "failures"],
            "planner_seeds": ["n", "seed", "cspace_cost", "execution_time", "cpu_time"],
        },
        ["metrics", "planner_seeds"],
        [],
    ),
    "03_discretization": (
        {"discretization": ["n", "step_label", "step", "num_configurations", "cpu_time", "execution_time"]},
        ["discretization"],
        ["discretization_configurations"],
    ),
    "04_comparison": (
        {
            "comparison": ["n", "method", "cpu_time", "cspace_cost", "execution_time", "solved", "gap"],
            "comparison_anytime": ["n", "method", "time", "cost"],
        },
        ["comparison", "comparison_anytime"],
        [],
    ),
    "06_robots": (
        {
            "robots": [
                "n",
                "robot",
                "step_label",
                "num_configurations",
                "cspace_cost",
                "execution_time",
                "cpu_time",
            ]
        },
        ["robots"],
        ["robots"],
    ),
    "05_illustrations": (
        {
            "illustrations": ["visit", "target", "x", "y", "z"],
            "illustrations_graph": ["layer", "target", "node", "chosen"],
        },
        ["illustrations_tour", "illustrations_graph"],
        [],
    ),
}
# columns that must hold at least one real value in every result (the sweep did produce numbers)
FILLED = {
    "tsp_solvers": ["cost", "cpu_time"],
    "metrics": ["cpu_time", "cspace_cost"],
    "discretization": ["num_configurations", "cpu_time"],
    "comparison": ["cpu_time", "cspace_cost"],
    "illustrations": ["y", "z"],
    "robots": ["num_configurations", "cspace_cost"],
    "comparison_anytime": ["time", "cost"],
    "planner_seeds": ["execution_time", "cspace_cost"],
    "illustrations_graph": ["node"],
}


def test_every_notebook_is_committed_clean_with_a_parameters_cell():
    """Every notebook in notebooks/ has one cell tagged `parameters`, no outputs and no execution counts,
    and runs on the python3 kernel."""
    books = sorted(NB_DIR.glob("*.ipynb"))
    assert {p.stem for p in books} >= set(PAPER_NOTEBOOKS)
    for path in books:
        nb = nbformat.read(path, as_version=4)
        nbformat.validate(nb)
        tagged = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
        assert len(tagged) == 1 and tagged[0].cell_type == "code", path.name
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert all(not c.outputs and c.execution_count is None for c in code), f"{path.name} has outputs"
        assert nb.metadata.get("kernelspec", {}).get("name") == "python3", path.name


def test_parameter_files_only_name_parameters_the_notebook_has():
    """Each tiny/quick YAML names a notebook that exists and only parameters of its parameters cell
    (papermill would inject an unknown name silently)."""
    files = sorted((NB_DIR / "params").glob("*/*.yaml"))
    assert {p.stem for p in files if p.parent.name == "tiny"} >= set(PAPER_NOTEBOOKS)
    for path in files:
        nb_path = NB_DIR / f"{path.stem}.ipynb"
        if not nb_path.is_file():
            pytest.fail(f"{path} names no notebook")
        declared = papermill.inspect_notebook(str(nb_path))
        unknown = set(yaml.safe_load(path.read_text()) or {}) - set(declared)
        assert not unknown, f"{path}: not parameters of {nb_path.name}: {sorted(unknown)}"


@pytest.mark.parametrize("name", list(PAPER_NOTEBOOKS))
def test_paper_notebook_runs_and_writes_its_results_and_figures(name, tiny_notebook):
    """With tiny parameters the notebook writes <results_dir>/<name>.csv with the expected columns and
    non-empty data, each with a sidecar naming the notebook, the injected parameters (not the defaults), a
    wall time within the run and the CSV's hash; <figures_dir>/<name>*.pdf and .png (non-empty), and its
    LaTeX tables. (The run is shared with the sweep tests that read its tables: test_experiments.)"""
    run = tiny_notebook(name)
    results, figures, elapsed = run.results, run.figures, run.elapsed
    injected = {**tiny(name), "results_dir": str(results), "figures_dir": str(figures)}
    csvs, stems, tables = PAPER_NOTEBOOKS[name]
    for result, columns in csvs.items():
        df = pd.read_csv(results / f"{result}.csv")
        assert len(df) > 0 and set(columns) <= set(df.columns), result
        side = provenance.read_sidecar(results / f"{result}.json")  # the run as papermill injected it
        assert side.notebook == name and 0 < side.wall_time < elapsed, result
        assert {k: side.parameters[k] for k in injected} == injected, result
        assert side.sha256 == hashlib.sha256((results / f"{result}.csv").read_bytes()).hexdigest(), result
        for col in FILLED[result]:
            assert df[col].notna().any(), f"{result}.{col} is all missing"
    for stem in stems:
        for ext in ("pdf", "png"):
            f = figures / f"{stem}.{ext}"
            assert f.is_file() and f.stat().st_size > 1000, f
    for stem in tables:
        tex = (figures / f"{stem}.tex").read_text()
        assert r"\toprule" in tex and r"\bottomrule" in tex
    if name == "03_discretization":  # Table I holds every (step, size) count of the run
        df = pd.read_csv(results / "discretization.csv")
        for count in df["num_configurations"]:
            assert str(int(count)) in tex


def test_demo_notebook_runs_headless(tmp_path):
    """00_demo (the Meshcat demo) runs with its viewer off on a few holes and writes its static page."""
    page = tmp_path / "demo.html"
    execute("00_demo", tmp_path, viewer=False, html_path=str(page))
    assert page.is_file() and page.stat().st_size > 1000


def test_redraw_from_saved_results_without_solving(tmp_path):
    """run=False skips the sweep: the figures are redrawn from the CSV already in results_dir (the committed
    full run's), left as is."""
    import shutil

    results, figures = tmp_path / "results", tmp_path / "figures"
    results.mkdir()
    for ext in ("csv", "json"):
        shutil.copy(REPO_ROOT / "data" / "results" / f"tsp_solvers.{ext}", results)
    csv = results / "tsp_solvers.csv"
    before = csv.read_bytes()
    nb = execute(
        "01_tsp_solvers", tmp_path, run=False, results_dir=str(results), figures_dir=str(figures), sizes=[3]
    )  # would change the CSV if it solved
    assert csv.read_bytes() == before
    assert (figures / "tsp_solvers.png").stat().st_size > 1000
    assert not any(
        "tsp_solvers.csv" in str(o.get("text", "")) for c in nb.cells for o in c.get("outputs", [])
    )


def test_quick_figures_write_only_under_build_quick():
    """`make -n figures QUICK=1` runs every notebook once with its quick parameter file, its executed copy,
    results and figures under build/quick/, never over the committed data/results or figures/."""
    import shutil
    import subprocess

    if shutil.which("make") is None:
        pytest.skip("make is not installed")
    out = subprocess.run(
        ["make", "-n", "-B", "figures", "QUICK=1"], cwd=REPO_ROOT, capture_output=True, text=True, check=True
    ).stdout
    runs = [ln for ln in out.splitlines() if "-m papermill" in ln]
    names = {p.stem for p in NB_DIR.glob("*.ipynb")}
    assert len(runs) == len(names)
    for name in names:
        (line,) = [ln for ln in runs if f"notebooks/{name}.ipynb" in ln]
        assert f"build/quick/{name}.ipynb" in line and "-k python3" in line and "--execution-timeout" in line
        if (NB_DIR / "params" / "quick" / f"{name}.yaml").is_file():
            assert f"-f notebooks/params/quick/{name}.yaml" in line
        for flag in ("results_dir", "figures_dir", "html_path"):
            if f"-p {flag} " in line:
                assert line.split(f"-p {flag} ")[1].startswith("build/quick/"), (name, flag)
    assert "robotsp.cli solve --first 25 --quiet" in out and "--out build/quick/tour.json" in out
    assert "--html build/quick/figures/tour.html --png build/quick/figures/tour.png" in out
