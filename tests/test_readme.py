"""The README as a reader uses it: every Python snippet runs, in order, in one fresh Python process; and the
public API's docstrings list what the registries hold."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

import robotsp
from robotsp.cell import DEFAULT_CELL, cell_path

README = Path(__file__).resolve().parents[1] / "README.md"

#: what the run changes in the snippets, each README text → its stand-in: small sizes (4 holes instead of the
#: panel's 245), no meshcat server outside Jupyter, and the files a reader brings (a cell, a task file)
SUBSTITUTIONS = {
    "robotsp.airbus_panel()": "robotsp.airbus_panel().first(4)",
    "viz.show(sol, robot, tasks)": "viz.show(sol, robot, tasks, viewer=False)",
    '"my_cell.yaml"': "CELL",
    '"targets.csv"': "TARGETS",
}


def python_snippets(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_every_python_snippet_runs_in_one_process(tmp_path):
    """The README's Python snippets, joined in order (with SUBSTITUTIONS, each used), run in one fresh
    process without an error, and write the page they promise."""
    code = "\n".join(python_snippets(README.read_text(encoding="utf-8")))
    assert code.count("\n") > 5
    for old, new in SUBSTITUTIONS.items():
        assert old in code, f"the README no longer has {old!r}: update SUBSTITUTIONS"
        code = code.replace(old, new)
    targets = tmp_path / "targets.csv"
    robotsp.airbus_panel().first(4).to_csv(targets)
    prelude = f"CELL = {str(cell_path(DEFAULT_CELL))!r}\nTARGETS = {str(targets)!r}\n"
    r = subprocess.run(
        [sys.executable, "-c", prelude + code], cwd=tmp_path, capture_output=True, text=True, check=False
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert "Status.COMPLETE" in r.stdout
    assert (tmp_path / "tour.html").is_file()


def test_solve_docstring_lists_the_registries():
    """help(robotsp.solve) names every registered method with each of its options and its default, every
    metric and every Step 1 solver, and says step_size is in radians."""
    import inspect

    from robotsp.methods import option_names

    doc = robotsp.solve.__doc__
    for m in robotsp.METHODS.values():
        methods = doc.split("Methods (")[1].split("Metrics (")[0]
        (line,) = [ln for ln in methods.splitlines() if ln.strip().startswith(f"{m.name}:")]
        params = inspect.signature(m.solve).parameters
        for opt in option_names(m):
            assert f"{opt}={params[opt].default!r}" in line, (m.name, opt)
    for registry in (robotsp.METRICS, robotsp.TSP_SOLVERS):
        for name in registry:
            assert re.search(rf"^\s+{name}: \S", doc, flags=re.M), name
    assert "radians" in doc and "degrees" in doc


@pytest.mark.parametrize("command", ["solve"])
def test_cli_help_states_the_step_size_unit(command):
    """The command line's --step-size says it is in degrees, and that Python's step_size is in radians."""
    r = subprocess.run(
        [sys.executable, "-m", "robotsp.cli", command, "--help"], capture_output=True, text=True, check=True
    )
    text = " ".join(r.stdout.split())
    assert "in degrees (robotsp.solve's step_size is in radians)" in text


def test_quick_start_commands_run(tmp_path, chromium):
    """The quick start's robotsp commands, as written but on 3 holes instead of 25 (``--first 25`` →
    ``--first 3``), run one after the other in a fresh folder: each exits 0 and the page and the still it
    promises are there (make install and make chromium are this checkout's set-up, done beforehand)."""
    text = README.read_text(encoding="utf-8")
    block = text.split("## Quick start", 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    commands = [ln.split("#")[0].split() for ln in block.splitlines() if ln.startswith("robotsp ")]
    assert [c[1] for c in commands] == ["solve", "viz"]
    for cmd in commands:
        args = " ".join(cmd[1:]).replace("--first 25", "--first 3").split()
        r = subprocess.run(
            [sys.executable, "-m", "robotsp.cli", *args], cwd=tmp_path, capture_output=True, text=True
        )
        assert r.returncode == 0, r.stderr
    assert (tmp_path / "tour.html").is_file() and (tmp_path / "tour.png").is_file()
