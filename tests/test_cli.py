"""The command line: JSON output of solve and tsp, subsets, and one clear line for each bad input."""

import json

import numpy as np
import pytest
from cli_run import run_cli, run_cli_process

from robotsp.cli import main
from robotsp.robot_registry import DEFAULT_ROBOT


def test_solve_writes_json(tmp_path, panel):
    """solve --no-plan writes the documented keys; order indexes the full file; every target is visited
    once."""
    out = tmp_path / "s.json"
    assert main(["solve", "--sample", "12", "--seed", "4", "--no-plan", "--out", str(out)]) == 0
    d = json.loads(out.read_text())
    for key in (
        "order",
        "configurations",
        "home",
        "cspace_cost",
        "num_configurations",
        "cpu_time",
        "execution_time",
    ):
        assert key in d
    assert d["execution_time"] is None
    assert set(d["stage_cpu_time"]) >= {"ik", "tsp", "sequence"}
    assert d["cpu_time"] == pytest.approx(sum(d["stage_cpu_time"].values()))
    assert d["status"] == "sequenced"
    expected = panel.sample(12, seed=4).indices
    assert sorted(d["order"]) == sorted(expected.tolist())
    assert np.array(d["configurations"]).shape == (12, 6)


def test_tsp_no_home_first_25_matches_paper_optimum(capsys):
    """robotsp tsp --first 25 --solver exact --no-home proves the paper's 0.6354 m optimum."""
    assert main(["tsp", "--first", "25", "--solver", "exact", "--no-home", "--out", "-"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["optimal"] is True and abs(d["cost"] - 0.6354) < 5e-4
    assert sorted(d["tour"]) == list(range(25))


def test_tsp_with_home(capsys):
    """With the home, the tour covers the targets (the home is implicit at both ends)."""
    assert main(["tsp", "--first", "10", "--solver", "rnn", "--out", "-"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["home"] is True and sorted(d["tour"]) == list(range(10)) and d["optimal"] is False


@pytest.mark.parametrize("home", [False, True])
def test_tsp_sample_reports_file_indices(capsys, panel, home):
    """With --sample the tour lists task-file indices (not positions in the sample), and its cost is the
    length of the closed tour through those file rows' tool positions in that order."""
    from robotsp import load_robot
    from robotsp.tsp import distance_matrix, tour_cost

    args = ["tsp", "--sample", "12", "--seed", "7", "--solver", "exact", "--out", "-"]
    args += [] if home else ["--no-home"]
    assert main(args) == 0
    d = json.loads(capsys.readouterr().out)
    assert sorted(d["tour"]) == sorted(panel.sample(12, seed=7).indices.tolist())
    pts = panel.tool_positions[d["tour"]]
    if home:
        robot = load_robot(DEFAULT_ROBOT)
        pts = np.vstack([robot.tool_pose(robot.home)[:3, 3], pts])
    assert d["cost"] == pytest.approx(tour_cost(distance_matrix(pts), np.arange(len(pts))), rel=1e-12)


@pytest.mark.parametrize(
    "args, message",
    [
        (["solve", "--tasks", "/nonexistent.csv", "--no-plan"], "does not exist"),
        (["solve", "--step-size", "0", "--no-plan"], "--step-size (degrees) must be > 0"),
        (["solve", "--step-size", "400", "--no-plan"], "--step-size (degrees) must be <= 360"),
        (["solve", "--tsp", "magic", "--no-plan"], "unknown TSP solver 'magic'"),
        (["solve", "--metric", "taxicab", "--no-plan"], "unknown metric 'taxicab'"),
        (["solve", "--robot", "ur7", "--no-plan"], "unknown robot 'ur7'"),
        (["solve", "--method", "magic", "--no-plan"], "unknown method 'magic'"),
        (["tsp", "--solver", "magic"], "unknown TSP solver 'magic'"),
        (["tsp", "--first", "0"], "must be at least 1"),
        (["tsp", "--first", "999"], "--first 999"),
    ],
)
def test_bad_input_one_line(args, message):
    """Each bad input exits non-zero with a single line that names the problem."""
    r = run_cli(*args)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert message in lines[0]


@pytest.mark.parametrize(
    "body, message",
    [
        ("x,y,z,dx,dy,dz\n0.57,0,0.4,0,0,0\n", "target 0 (line 2) has a zero-length drilling direction"),
        ("x,y,z,dx,dy,dz\n0.57,0,nan,1,0,0\n", "target 0 (line 2) has a non-finite position: z = nan"),
        ("a,b,c\n1,2,3\n", "header must be"),
    ],
)
def test_bad_task_file_one_line(tmp_path, body, message):
    """A bad task file (zero direction, NaN, wrong columns) exits non-zero with one line naming it."""
    f = tmp_path / "t.csv"
    f.write_text(body)
    r = run_cli("solve", "--tasks", str(f), "--no-plan")
    assert r.returncode != 0 and len(r.stderr.strip().splitlines()) == 1 and message in r.stderr


def test_unreachable_target_one_line(tmp_path):
    """An unreachable target is named in one line by its 1-based task-file line (blank lines counted, as
    file errors count them) with its reason, by a fresh process; --skip-unreachable solves the rest and
    names it by line too."""
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n0.57,0,0.45,1,0,0\n\n0.57,0.05,0.45,1,0,0\n3,0,0.4,1,0,0\n")
    r = run_cli_process("solve", "--tasks", str(f), "--no-plan")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "target 2 (line 5) out of reach" in r.stderr
    out = tmp_path / "s.json"
    r = run_cli("solve", "--tasks", str(f), "--no-plan", "--skip-unreachable", "--out", str(out))
    assert r.returncode == 0 and "skipped 1 unreachable target(s): target 2 (line 5) out of reach" in r.stderr
    d = json.loads(out.read_text())
    assert d["skipped"] == [2] and sorted(d["order"]) == [0, 1]


def _summary_values(text: str) -> dict:
    """The summary's numbers by label (the first number after each label)."""
    import re

    head, *rest = text.splitlines()
    vals = {"targets": int(re.search(r"(\d+) targets", head).group(1))}
    for ln in rest:
        m = re.match(r"(C-space cost|execution time|CPU)\s+([0-9.]+)", ln)
        if m:
            vals[m.group(1)] = float(m.group(2))
    return vals


def test_solve_prints_a_short_summary_that_matches_the_json(tmp_path):
    """Without --out, solve prints a summary of at most 8 lines and no JSON on stdout; its targets, cost,
    execution time and CPU time are the solution's (the JSON written with --out), the files it names exist."""
    out, page = tmp_path / "s.json", tmp_path / "p.html"
    r = run_cli("solve", "--first", "4", "--out", str(out), "--html", str(page))
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    lines = r.stdout.strip().splitlines()
    assert 1 <= len(lines) <= 8 and not r.stdout.lstrip().startswith("{")
    v = _summary_values(r.stdout)
    assert v["targets"] == len(d["order"]) == 4
    assert v["C-space cost"] == pytest.approx(d["cspace_cost"], abs=5e-5)
    assert v["execution time"] == pytest.approx(d["execution_time"], abs=5e-3)
    assert v["CPU"] == pytest.approx(d["cpu_time"], abs=5e-3)
    assert str(out) in lines[-1] and str(page) in lines[-1]

    r = run_cli("solve", "--first", "4", "--no-plan")
    assert r.returncode == 0 and 1 <= len(r.stdout.strip().splitlines()) <= 8 and "{" not in r.stdout
    assert "n/a" in r.stdout and "none" in r.stdout.splitlines()[-1]


def test_out_dash_is_json_on_stdout_and_quiet_prints_nothing(tmp_path):
    """--out - puts the JSON alone on stdout (the summary goes to stderr); --quiet prints no summary; tsp
    prints its summary unless --out - or --quiet, with the tour length of the JSON."""
    r = run_cli("solve", "--first", "3", "--no-plan", "--out", "-")
    assert r.returncode == 0 and json.loads(r.stdout)["order"] and "C-space cost" in r.stderr
    r = run_cli("solve", "--first", "3", "--no-plan", "--quiet")
    assert r.returncode == 0 and r.stdout == "" and r.stderr == ""
    out = tmp_path / "t.json"
    r = run_cli("tsp", "--first", "10", "--solver", "exact", "--out", str(out))
    d = json.loads(out.read_text())
    assert r.returncode == 0 and len(r.stdout.strip().splitlines()) <= 8 and f"{d['cost']:.4f} m" in r.stdout
    assert "(optimal)" in r.stdout and d["optimal"] is True
    r = run_cli("tsp", "--first", "10", "--quiet")
    assert r.returncode == 0 and r.stdout == ""


def test_panel_offset_moves_targets(capsys, panel):
    """--panel-offset translates every target by (X, Y, Z): the tour from the fixed home costs exactly the
    tour length over the moved tool positions (a swapped axis would give another length); a panel moved
    3 m away is unreachable."""
    from robotsp import load_robot
    from robotsp.tsp import tour_cost

    offset = np.array([0.02, -0.05, 0.11])
    assert main(["tsp", "--sample", "9", "--seed", "2", "--solver", "two_opt", "--panel-offset",
                 *map(str, offset), "--out", "-"]) == 0  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    robot = load_robot(DEFAULT_ROBOT)
    pts = np.vstack([robot.tool_pose(robot.home)[:3, 3], panel.tool_positions[d["tour"]] + offset])
    diff = pts[:, None] - pts[None]
    assert d["cost"] == pytest.approx(tour_cost(np.sqrt((diff**2).sum(-1)), np.arange(10)), rel=1e-12)
    r = run_cli("solve", "--first", "3", "--panel-offset", "3", "0", "0", "--no-plan")
    assert r.returncode != 0 and "no valid configuration" in r.stderr


def _animation_length(html: str) -> float:
    """Length (s) of the animation a static page plays: the last key time over the frame rate."""
    from robotsp.viz import page_commands

    (anim,) = [c for c in page_commands(html) if c["type"] == "set_animation"]
    return max(
        tr["keys"][-1]["time"] / a["clip"]["fps"] for a in anim["animations"] for tr in a["clip"]["tracks"]
    )


def test_solve_html_animates_the_planned_motion(tmp_path):
    """solve --html plans (Step 3) and writes an offline page whose animation lasts the execution time;
    with --no-plan the page animates the stand-in motion instead."""
    from robotsp.viz import external_references

    page, out = tmp_path / "tour.html", tmp_path / "s.json"
    assert main(["solve", "--first", "3", "--html", str(page), "--out", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["complete"] is True and d["execution_time"] > 0
    html = page.read_text()
    assert external_references(html) == []
    assert abs(_animation_length(html) - d["execution_time"]) < 1e-3

    page2 = tmp_path / "stand_in.html"
    assert main(["solve", "--first", "3", "--no-plan", "--html", str(page2), "--out", str(out)]) == 0
    assert json.loads(out.read_text())["execution_time"] is None
    assert _animation_length(page2.read_text()) > 0


def test_solve_show_serves_the_planned_solution(monkeypatch, tmp_path):
    """solve --show hands viz.serve the Step 3 solution and blocks (serves until Ctrl-C); with --no-plan it
    hands over the unplanned solution (the stand-in motion)."""
    import robotsp.viz

    calls = []
    monkeypatch.setattr(robotsp.viz, "serve", lambda sol, robot, tasks, **kw: calls.append((sol, tasks, kw)))
    out = tmp_path / "s.json"
    assert main(["solve", "--first", "3", "--show", "--out", str(out)]) == 0
    assert main(["solve", "--first", "3", "--show", "--no-plan", "--out", str(out)]) == 0
    (planned, tasks, kw), (unplanned, _, kw2) = calls
    assert planned.complete and kw["block"] is True and len(tasks) == 3
    assert unplanned.legs is None and kw2["block"] is True


def test_paper_subset_visits_the_authors_holes(tmp_path):
    """--paper-subset 25 visits exactly the paper's 25-hole subset (the file's rows); a size the paper did not
    use is one line and exit 2."""
    from robotsp import paper

    out = tmp_path / "s.json"
    assert main(["solve", "--paper-subset", "25", "--no-plan", "--out", str(out)]) == 0
    assert sorted(json.loads(out.read_text())["order"]) == sorted(paper.subset(25).tolist())
    r = run_cli("solve", "--paper-subset", "30", "--no-plan")
    assert r.returncode == 2 and "one of 25, 50" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_robot_help_lists_every_registered_robot_once_with_the_default_marked(capsys):
    """`robotsp solve --robot help`: one line per registry entry, name first, the default marked once."""
    from robotsp.robot_registry import ROBOTS

    assert main(["solve", "--robot", "help"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [ln.split()[0] for ln in lines] == list(ROBOTS)
    assert [ln.split()[0] for ln in lines if ln.endswith("(default)")] == [DEFAULT_ROBOT]


def test_the_default_robot_named_is_the_default_cell():
    """--robot with the default cell's own robot keeps the cell's narrowed limits and home."""
    from robotsp.cell import default_cell

    assert default_cell(DEFAULT_ROBOT) is default_cell()
    np.testing.assert_allclose(np.degrees(default_cell(DEFAULT_ROBOT).robot.upper[4:]), [95, 185])


def test_a_command_imports_only_what_its_options_need():
    """`robotsp --help` imports neither numba nor Pinocchio, and a subcommand other than solve does not
    import the methods or RoboTSP+'s kernels (solve's options list them), in a fresh interpreter; the help
    still lists every subcommand and each subcommand's help its options."""
    import subprocess
    import sys

    probe = (
        "import sys, contextlib, io\n"
        "from robotsp.cli import main\n"
        "out = io.StringIO()\n"
        "with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):\n"
        "    main(sys.argv[1:])\n"
        "heavy = ('numba', 'pinocchio', 'robotsp.methods', 'robotsp.gtsp.search')\n"
        "print(sorted(m for m in heavy if m in sys.modules), out.getvalue().count('--'))\n"
    )

    def imported(*args):
        r = subprocess.run([sys.executable, "-c", probe, *args], capture_output=True, text=True, check=True)
        mods, _, options = r.stdout.strip().rpartition(" ")
        return mods, int(options)

    assert imported("--help")[0] == "[]"
    mods, options = imported("check", "--help")
    assert "robotsp.methods" not in mods and "numba" not in mods and options >= 5
    mods, options = imported("solve", "--help")
    assert "robotsp.methods" in mods and options >= 20
    top = run_cli("--help").stdout
    assert all(f"    {name}" in top for name in ("solve", "tsp", "viz", "check", "pairs"))
