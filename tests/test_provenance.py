"""Provenance: the git state (checked against git itself in throw-away repositories), the record's contents
(against independent sources: git, sys, numpy, os), the sidecars of saved results, the commit in saved
figures, a notebook run handing over its injected parameters, and the command line of tools/provenance.py:
the README block and the make guard."""

import hashlib
import importlib.util
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from robotsp import plots, provenance, results
from robotsp.errors import InputError
from robotsp.paths import project_root

REPO_ROOT = project_root(Path(__file__).parent)
RESULTS_DIR = REPO_ROOT / "data" / "results"
_SPEC = importlib.util.spec_from_file_location("provenance_tool", REPO_ROOT / "tools" / "provenance.py")
tool = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(tool)

needs_git = pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")


def _git(root: Path, *args: str) -> str:
    return subprocess.run(
        ["git", "-C", str(root), "-c", "user.name=t", "-c", "user.email=t@example.org", *args],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()


def _in_checkout() -> bool:
    try:
        return Path(_git(REPO_ROOT, "rev-parse", "--show-toplevel")).resolve() == REPO_ROOT.resolve()
    except (subprocess.CalledProcessError, FileNotFoundError):
        return False


@pytest.fixture(autouse=True)
def _no_run():
    """Each test starts outside any notebook run (and leaves none behind)."""
    token = provenance.RUN.set(None)
    yield
    provenance.RUN.reset(token)


@pytest.fixture
def repo(tmp_path):
    """A committed repository with code, generated outputs and a README holding a provenance block."""
    root = tmp_path / "repo"
    for rel, text in {
        "robotsp/x.py": "x = 1\n",
        "data/results/a.csv": "n\n1\n",
        "figures/f.png": "png",
        "README.md": f"# r\n\n{provenance.BEGIN}\nold\n{provenance.END}\n\nmore\n",
    }.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    _git(root.parent, "init", "-q", str(root))
    _git(root, "add", "-A")
    _git(root, "commit", "-qm", "init")
    return root


# ---------------------------------------------------------------------------------------------- git


@needs_git
def test_git_state_names_head_and_ignores_what_make_figures_writes(repo):
    """A clean checkout gives git's own HEAD and dirty False; changes to data/results/, figures/, untracked
    files
    and the README's block leave it clean; a change anywhere else (README prose included, staged or not, a
    rename) makes it dirty and is listed."""
    head = _git(repo, "rev-parse", "HEAD")
    assert provenance.git_state(repo) == provenance.GitState(head, ())
    (repo / "data/results/a.csv").write_text("n\n2\n")
    (repo / "figures/f.png").write_text("other")
    (repo / "scratch.txt").write_text("untracked")
    readme = repo / "README.md"
    readme.write_text(readme.read_text().replace("old", "new block\nrows"))
    state = provenance.git_state(repo)
    assert state.dirty is False and state.changed == ()
    readme.write_text(readme.read_text().replace("more", "prose changed"))
    assert provenance.git_state(repo).changed == ("README.md",)
    _git(repo, "checkout", "-q", "README.md")
    (repo / "robotsp/x.py").write_text("x = 2\n")
    assert provenance.git_state(repo).changed == ("robotsp/x.py",)
    _git(repo, "add", "robotsp/x.py")
    assert provenance.git_state(repo).dirty is True
    _git(repo, "commit", "-qm", "two")
    _git(repo, "mv", "robotsp/x.py", "robotsp/y.py")
    state = provenance.git_state(repo)
    assert state.commit == _git(repo, "rev-parse", "HEAD") and state.changed == ("robotsp/y.py",)


@needs_git
def test_git_state_outside_a_checkout(tmp_path, repo):
    """No commit (and dirty None) for a folder outside git and for a folder inside someone else's
    repository."""
    plain = tmp_path / "plain"
    plain.mkdir()
    assert provenance.git_state(plain) == provenance.GitState(None)
    assert provenance.git_state(plain).dirty is None
    assert provenance.git_state(repo / "robotsp").commit is None


@needs_git
def test_check_clean_exit_codes(repo, tmp_path, capsys):
    """`check-clean` (the make guard) exits 0 on a clean tree and outside git, 1 naming the file when
    dirty."""
    assert tool.main(["check-clean", "--root", str(repo)]) == 0
    (repo / "robotsp/x.py").write_text("x = 3\n")
    assert tool.main(["check-clean", "--root", str(repo)]) == 1
    assert "robotsp/x.py" in capsys.readouterr().err
    assert tool.main(["check-clean", "--root", str(tmp_path)]) == 0


# ---------------------------------------------------------------------------------------------- the record


def test_collect_agrees_with_independent_sources():
    """The record's commit is git's HEAD, Python is sys's, numpy's version is numpy.__version__, cores is
    os.cpu_count(), the date is now (UTC); outside a run there is no notebook, no parameters, no wall time."""
    before = datetime.now(UTC).replace(microsecond=0)
    p = provenance.collect()
    assert before <= datetime.fromisoformat(p.date) <= datetime.now(UTC)
    if _in_checkout():
        assert p.commit == _git(REPO_ROOT, "rev-parse", "HEAD")
        assert isinstance(p.dirty, bool)
    assert p.python == ".".join(map(str, sys.version_info[:3]))
    assert p.packages["numpy"] == np.__version__
    assert set(p.packages) <= set(provenance.KEY_PACKAGES)
    assert p.cores == os.cpu_count() and p.cpu
    assert (p.notebook, dict(p.parameters), p.started, p.wall_time, p.file) == (None, {}, None, None, None)


def _record(**changes) -> dict:
    d = provenance.collect().to_dict()
    d.update(commit="0" * 40, dirty=False)
    d.update(changes)
    return d


def test_record_round_trips_through_json():
    """to_dict → JSON → from_dict gives the same record, parameters and packages included."""
    d = _record(
        notebook="01_tsp_solvers",
        parameters={"sizes": [5, 8], "run": True, "s": None},
        started="2026-01-01T00:00:00Z",
        wall_time=1.5,
        file="t.csv",
        sha256="a" * 64,
    )
    p = provenance.Provenance.from_dict(json.loads(json.dumps(d)))
    assert p.to_dict() == d and p.parameters["sizes"] == [5, 8]


@pytest.mark.parametrize(
    "change, key",
    [
        ({"commit": "abc"}, "commit"),
        ({"dirty": None}, "dirty"),
        ({"date": "yesterday"}, "date"),
        ({"cores": 0}, "cores"),
        ({"wall_time": -1.0, "started": "2026-01-01T00:00:00Z"}, "wall_time"),
        ({"wall_time": 3.0}, "wall_time"),
        ({"sha256": "f" * 64}, "sha256"),
        ({"packages": {"numpy": 2}}, "packages"),
        ({"parameters": {"x": {1, 2}}}, "parameters"),
        ({"schema": 2}, "schema"),
        ({"extra": 1}, "extra"),
    ],
)
def test_bad_records_are_rejected_naming_the_key(change, key):
    """A sidecar with a bad or unknown value raises InputError naming the key."""
    with pytest.raises(InputError, match=key):
        provenance.Provenance.from_dict(_record(**change), where="x.json")


def test_missing_key_is_named():
    """A sidecar without one of the record's keys raises InputError naming it."""
    d = _record()
    del d["cpu"]
    with pytest.raises(InputError, match="missing key 'cpu'"):
        provenance.Provenance.from_dict(d)


# ---------------------------------------------------------------------------------------------- runs and
# files


def _notebook(path: Path, source: str) -> Path:
    cell = {
        "cell_type": "code",
        "metadata": {"tags": ["parameters"]},
        "source": source,
        "outputs": [],
        "execution_count": None,
    }
    path.write_text(
        json.dumps(
            {
                "cells": [{"cell_type": "markdown", "metadata": {}, "source": "# t"}, cell],
                "metadata": {},
                "nbformat": 4,
                "nbformat_minor": 5,
            }
        )
    )
    return path


def test_start_takes_the_parameters_cell_names_with_the_namespace_values(tmp_path):
    """The parameters are exactly the names assigned in the cell tagged `parameters`, valued from the
    namespace
    (as after papermill's injection), made JSON-ready; other globals are left out; a missing one is named."""
    nb = _notebook(
        tmp_path / "demo.ipynb", "a = 1\nb: float = 2.0  # note\npath = None\nnested = {}\nnot_a = a"
    )
    ns = {
        "a": 10,
        "b": float("nan"),
        "path": Path("x/y"),
        "nested": {"t": (1, np.int64(2))},
        "not_a": 10,
        "np": np,
        "In": ["a = 1"],
        "other": 3,
    }
    run = provenance.start(nb, ns)
    assert run.notebook == "demo" and provenance.current() is run
    assert dict(run.parameters) == {"a": 10, "b": "nan", "path": "x/y", "nested": {"t": [1, 2]}, "not_a": 10}
    del ns["b"]
    with pytest.raises(InputError, match="'b'"):
        provenance.start(nb, ns)
    with pytest.raises(InputError, match="does not exist"):
        provenance.start("no_such_notebook", ns)


def test_save_results_writes_a_sidecar_that_describes_the_csv(tmp_path):
    """save_results writes <name>.json beside <name>.csv: its file name, the CSV's SHA-256 (hashlib), and,
    inside
    a run, the run's notebook, parameters and a wall time covering the time since start."""
    nb = _notebook(tmp_path / "nb.ipynb", "sizes = [1]\n")
    provenance.start(nb, {"sizes": [5, 8]})
    t0 = time.monotonic()
    time.sleep(0.2)
    csv = results.save_results(pd.DataFrame({"n": [1, 2], "cost": [0.5, 1.5]}), "demo", tmp_path / "res")
    elapsed = time.monotonic() - t0
    p = provenance.read_sidecar(tmp_path / "res" / "demo.json")
    assert p.file == "demo.csv" and p.sha256 == hashlib.sha256(csv.read_bytes()).hexdigest()
    assert p.notebook == "nb" and p.parameters["sizes"] == [5, 8]
    assert 0.2 <= p.wall_time <= elapsed + 0.5


def test_saved_figures_carry_the_commit_and_redraw_identically(tmp_path):
    """The PNG's text chunks and the PDF's info dict name the commit that drew them (git's HEAD); the PDF has
    no
    creation date, so saving the same figure twice gives the same bytes."""
    from PIL import Image

    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    pdf, png = plots.save_figure(fig, "fig", tmp_path / "a")
    plots.save_figure(fig, "fig", tmp_path / "b")
    plt.close(fig)
    commit = _git(REPO_ROOT, "rev-parse", "HEAD") if _in_checkout() else "unknown"
    with Image.open(png) as im:
        assert im.text["robotsp-commit"] == commit and im.text["robotsp-dirty"] in ("true", "false")
    data = pdf.read_bytes()
    assert re.search(rb"/Subject \(robotsp [^)]*" + commit.encode(), data)
    assert f"robotsp-commit={commit}".encode() in data and b"/CreationDate" not in data
    assert (tmp_path / "b" / "fig.pdf").read_bytes() == data


def test_every_notebooks_parameters_are_the_names_papermill_reads(tmp_path):
    """start records, for every notebook, exactly the parameters papermill's own reader finds in its cell
    tagged ``parameters``, in its order (robotsp reads the cell without importing papermill); a parameters
    cell that is not Python is named. The values papermill injects reach the sidecars: test_notebooks."""
    papermill = pytest.importorskip("papermill")
    books = sorted((REPO_ROOT / "notebooks").glob("*.ipynb"))
    assert len(books) >= 8
    for path in books:
        names = list(papermill.inspect_notebook(str(path)))
        run = provenance.start(path, dict.fromkeys(names, 0))
        assert list(run.parameters) == names, path.name
    with pytest.raises(InputError, match="bad.ipynb: its parameters cell is not Python"):
        provenance.start(_notebook(tmp_path / "bad.ipynb", "sizes = [1,\n"), {})


def test_every_notebook_that_saves_starts_its_own_run():
    """A notebook that saves results or figures calls provenance.start with its own name and globals() in the
    cell right after its parameters cell, before anything is saved."""
    checked = 0
    for path in sorted((REPO_ROOT / "notebooks").glob("*.ipynb")):
        cells = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
        sources = ["".join(c["source"]) for c in cells]
        if not any("save_results(" in s or "save_figure(" in s for s in sources):
            continue
        i = next(k for k, c in enumerate(cells) if "parameters" in c["metadata"].get("tags", []))
        assert f'provenance.start("{path.stem}", globals())' in sources[i + 1], path.name
        checked += 1
    assert checked >= 5


# ---------------------------------------------------------------------------------------------- README block


def _sidecar(results: Path, name: str, **changes) -> None:
    (results / f"{name}.csv").write_text("n\n1\n")
    d = _record(file=f"{name}.csv", sha256=hashlib.sha256(b"n\n1\n").hexdigest(), **changes)
    (results / f"{name}.json").write_text(json.dumps(d))


def test_results_block_lists_every_table_with_its_record(tmp_path):
    """One row per CSV with its notebook, short commit, tree state, date and wall time, or 'no record' when
    the
    sidecar is missing; one machine line when all agree, one per machine (naming its tables) otherwise."""
    _sidecar(
        tmp_path,
        "a",
        notebook="01_x",
        started="2026-01-01T00:00:00Z",
        wall_time=452.4,
        date="2026-01-01T00:07:32Z",
        commit="1234567890ab" + "0" * 28,
        dirty=True,
    )
    (tmp_path / "b.csv").write_text("n\n")
    block = tool.results_block(tmp_path)
    assert block.startswith(provenance.BEGIN) and block.endswith(provenance.END)
    assert "| `a.csv` | 01_x | `1234567890ab` | dirty | 2026-01-01 00:07 | 452 s |" in block
    assert "| `b.csv` | — | no record" in block
    assert sum(line.startswith("- Machine: ") for line in block.splitlines()) == 1
    _sidecar(tmp_path, "c", cpu="Other CPU")
    machines = [line for line in tool.results_block(tmp_path).splitlines() if line.startswith("- Machine")]
    assert len(machines) == 2 and any("(c)" in m and "Other CPU" in m for m in machines)


def test_update_readme_rewrites_only_the_block(tmp_path):
    """update_readme replaces the text between the markers, keeps the rest, and is idempotent; a README
    without
    the markers is an InputError."""
    _sidecar(tmp_path, "a")
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{provenance.BEGIN}\nstale\n{provenance.END}\noutro\n")
    assert tool.update_readme(readme, tmp_path) is True
    assert tool.update_readme(readme, tmp_path) is False
    text = readme.read_text()
    assert text.startswith("intro\n") and text.endswith("\noutro\n") and "stale" not in text
    assert tool.readme_block(readme) == tool.results_block(tmp_path)
    readme.write_text("no block")
    with pytest.raises(InputError, match="no provenance block"):
        tool.readme_block(readme)


def test_readme_block_agrees_with_the_committed_sidecars():
    """The README's provenance block is what the sidecars in data/results/ say (make figures rewrites it)."""
    assert tool.readme_block() == tool.results_block(RESULTS_DIR)


def test_committed_sidecars_describe_their_tables():
    """Each sidecar in data/results/ is a valid record whose hash is that of the CSV beside it (a table
    changed
    without its sidecar fails here)."""
    sidecars = sorted(RESULTS_DIR.glob("*.json"))
    if not sidecars:
        pytest.skip("no sidecar committed yet: the committed results predate provenance")
    for side in sidecars:
        p = provenance.read_sidecar(side)
        csv = side.with_suffix(".csv")
        assert p.file == csv.name and p.sha256 == hashlib.sha256(csv.read_bytes()).hexdigest(), side.name
        assert p.commit is not None and not math.isnan(p.wall_time or 0.0)


# ---------------------------------------------------------------------------------------------- make


@pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")
def test_make_figures_guards_a_full_run_and_refreshes_the_readme():
    """A full `make figures` checks the tree is clean before any notebook or the tour and rewrites the README
    block after them; ALLOW_DIRTY=1 drops the check; QUICK=1 does neither."""

    def dry(*args):
        return subprocess.run(
            ["make", "-n", "-B", "figures", *args], cwd=REPO_ROOT, capture_output=True, text=True, check=True
        ).stdout.splitlines()

    lines = dry()
    guard = [i for i, ln in enumerate(lines) if "tools/provenance.py check-clean" in ln]
    runs = [i for i, ln in enumerate(lines) if "-m papermill" in ln or "robotsp.viz" in ln]
    readme = [i for i, ln in enumerate(lines) if "tools/provenance.py readme" in ln]
    assert len(guard) == 1 and runs and guard[0] < min(runs)
    assert len(readme) == 1 and readme[0] > max(runs)
    assert not any("check-clean" in ln for ln in dry("ALLOW_DIRTY=1"))
    assert not any("tools/provenance.py" in ln for ln in dry("QUICK=1"))
    targets = ["figures/tour.png"] + [
        f"build/{p.stem}.ipynb" for p in (REPO_ROOT / "notebooks").glob("*.ipynb")
    ]
    for target in targets:  # each writer of committed files, when made alone, is guarded too
        out = subprocess.run(
            ["make", "-n", "-B", target], cwd=REPO_ROOT, capture_output=True, text=True, check=True
        )
        assert "tools/provenance.py check-clean" in out.stdout, target
