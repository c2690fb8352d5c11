"""Every input gets a correct answer or one clear line: each defect found by trying bad and edge inputs
through the CLI, and property tests over the task-file reader and the numeric options."""

import json
import math
import re
import string
from types import SimpleNamespace

import numpy as np
import pytest
from cli_run import run_cli, run_cli_process
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotsp.cli import EXIT_BAD_INPUT, EXIT_COMPLETE, EXIT_INCOMPLETE, check_options, main
from robotsp.errors import InputError
from robotsp.tasks import COLUMNS, load_tasks


def one_line(r, code: int, *needles: str) -> None:
    """Exit ``code`` with exactly one line on stderr containing every needle."""
    lines = r.stderr.strip().splitlines()
    assert r.returncode == code, (r.returncode, r.stderr)
    assert len(lines) == 1, r.stderr
    for n in needles:
        assert n in lines[0], (n, lines[0])


@pytest.fixture
def blocked(tmp_path):
    """A task file whose two targets lie on either side of a wall, so a leg needs RRT-Connect."""
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n0.57,0.2,0.45,1,0,0\n0.57,-0.2,0.45,1,0,0\n")
    return f


@pytest.mark.parametrize("value", ["inf", "nan", "1e10", "-1", "0"])
def test_plan_time_out_of_range_is_refused(value):
    """--plan-time must be a positive finite budget (inf, nan, huge, negative and zero are refused)."""
    one_line(run_cli("solve", "--first", "2", "--plan-time", value), EXIT_BAD_INPUT, "--plan-time")


def test_unplannable_leg_exits_1_with_one_line(monkeypatch, tmp_path):
    """A leg that cannot be planned makes the run exit 1 with one line naming it (0 with --allow-incomplete);
    the JSON records the failure either way."""
    import robotsp.planning as planning

    def fail(*a, **k):
        return None

    monkeypatch.setattr(planning, "_rrt_connect", fail)
    monkeypatch.setattr(planning, "straight_line_free", lambda *a, **k: False)
    out = tmp_path / "s.json"
    assert main(["solve", "--first", "2", "--out", str(out)]) == EXIT_INCOMPLETE
    d = json.loads(out.read_text())
    assert d["status"] == "incomplete" and d["failures"] and d["execution_time"] is None
    assert main(["solve", "--first", "2", "--out", str(out), "--allow-incomplete"]) == EXIT_COMPLETE


@pytest.mark.parametrize("value", ["inf", "nan", "0", "-0.1", "2"])
def test_bad_dt_is_refused(value):
    """--dt must be a positive finite step of at most a second."""
    one_line(run_cli("solve", "--first", "2", "--dt", value), EXIT_BAD_INPUT, "--dt")


@pytest.mark.parametrize("args, needle", [
    (["--method", "exact", "--tsp", "magic"], "does not take option(s) tsp"),
    (["--method", "gtsp_pyvrp", "--tsp", "exact"], "does not take option(s) tsp"),
    (["--method", "robotsp", "--objective", "time"], "does not take option(s) objective"),
    (["--method", "robotsp_plus", "--rounds", "1", "--objective", "fast"],
     "unknown robotsp_plus objective 'fast'; choose one of: metric, time"),
    (["--method", "robotsp", "--refine", "2"], "does not take option(s) refine"),
    (["--method", "robotsp_plus", "--rounds", "1", "--refine", "-1"],
     "robotsp_plus refine must be >= 0, got -1"),
])  # fmt: skip
def test_tsp_option_for_a_method_that_does_not_take_it(args, needle):
    """--tsp is refused by name for methods without a Step 1 solver, never silently ignored; so is a
    method option of another method, or an unknown value of one."""
    one_line(run_cli("solve", "--first", "3", "--no-plan", *args), EXIT_BAD_INPUT, needle)


def test_tsp_option_reaches_tsp_cspace(tmp_path):
    """--method tsp_cspace --tsp exact runs the exact C-space TSP (its info says so)."""
    out = tmp_path / "s.json"
    assert (
        main(
            [
                "solve",
                "--sample",
                "6",
                "--method",
                "tsp_cspace",
                "--tsp",
                "exact",
                "--no-plan",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert json.loads(out.read_text())["info"]["tsp_solver"] == "exact"


def test_huge_direction_is_normalised_not_dropped(tmp_path):
    """A direction of huge finite components (1e308, 1e308, 0) is normalised without overflow."""
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n0.57,0,0.45,1e308,1e-300,0\n0.57,0.05,0.45,1e308,1e308,0\n")
    t = load_tasks(f)
    assert np.allclose(t.directions, [[1, 0, 0], [math.sqrt(0.5), math.sqrt(0.5), 0]])


def test_every_target_unreachable_is_an_error_even_when_skipping(tmp_path):
    """--skip-unreachable with no reachable target is one line and exit 2, not an empty 'solution'."""
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n3,0,0.4,1,0,0\n3,1,0.4,1,0,0\n")
    one_line(
        run_cli("solve", "--tasks", str(f), "--no-plan", "--skip-unreachable"),
        EXIT_BAD_INPUT,
        "every one of the 2 target(s)",
    )


def test_gtsp_stopped_without_answer_exits_1(monkeypatch, tmp_path):
    """A GTSP run its limit stopped without an answer exits 1 with one line; with --trajectory the line
    says no trajectory was written (and none is)."""
    from robotsp.gtsp import GTSP_SOLVERS
    from robotsp.gtsp.base import GTSPAnswer

    monkeypatch.setattr(
        type(GTSP_SOLVERS.get("pyvrp")), "solve", lambda self, *a, **k: GTSPAnswer(None, False, True)
    )
    out, traj = tmp_path / "s.json", tmp_path / "t.csv"
    code = main(
        [
            "solve",
            "--first",
            "3",
            "--method",
            "gtsp_pyvrp",
            "--time-limit",
            "1",
            "--out",
            str(out),
            "--trajectory",
            str(traj),
        ]
    )
    assert code == EXIT_INCOMPLETE and not traj.exists()
    assert json.loads(out.read_text())["status"] == "no_sequence"


def test_no_plan_with_trajectory_is_refused():
    """--no-plan --trajectory is a contradiction: one line, exit 2, nothing written."""
    one_line(
        run_cli("solve", "--first", "2", "--no-plan", "--trajectory", "t.csv"), EXIT_BAD_INPUT, "--trajectory"
    )


@pytest.mark.parametrize("seed", ["-1", str(2**31), "1.5"])
def test_seed_out_of_range_is_refused(seed):
    """A seed must be a whole number in 0 … 2³¹ − 1 (LKH would read 0 as 'use the clock')."""
    r = run_cli("solve", "--sample", "3", "--seed", seed, "--no-plan")
    assert r.returncode == EXIT_BAD_INPUT and len(r.stderr.strip().splitlines()) == 1 and "seed" in r.stderr


def test_lkh_tour_is_reproducible():
    """LKH's tour is the same on every run with the same seed, in two processes."""
    a = run_cli_process("tsp", "--first", "60", "--solver", "lkh", "--seed", "3", "--out", "-")
    b = run_cli_process("tsp", "--first", "60", "--solver", "lkh", "--seed", "3", "--out", "-")
    assert a.returncode == 0 and json.loads(a.stdout)["tour"] == json.loads(b.stdout)["tour"]


def test_duplicate_targets_are_refused(tmp_path):
    """A task file repeating a target (same position, same direction) is one line naming both lines."""
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n0.57,0,0.45,1,0,0\n\n0.57,0,0.45,2,0,0\n")
    one_line(
        run_cli("solve", "--tasks", str(f), "--no-plan"),
        EXIT_BAD_INPUT,
        "target 1 (line 4) repeats target 0 (line 2)",
    )


def test_zero_length_leg_appears_in_the_trajectory():
    """Every leg has at least one row in the sampled trajectory, a zero-length one included."""
    from robotsp import Solution, execute, load_robot

    robot = load_robot("ur5")
    q = robot.home.copy()
    sol = execute(
        Solution("test", np.array([0, 1]), np.vstack([q, q]), q, 0.0, 2, {}, "max_joint_diff"), robot
    )
    _, _, seg = sol.sample(0.01)
    assert set(seg.tolist()) == {0, 1, 2}


@pytest.mark.parametrize("body, needle", [
    (b"x,y,z,dx,dy,dz\n0.57,0,0.45,1,0,0\n\xff\xfe\n", "is not UTF-8 text"),
    (b"x,y,z,dx,dy,dz\n\n\n0.57,0,0.45,1,0,0\n0.57,0,x,1,0,0\n", "target 1 (line 5)"),
])  # fmt: skip
def test_task_file_faults_one_line(tmp_path, body, needle):
    """A non-UTF-8 file and a fault after blank lines (the right line number) are one line each."""
    f = tmp_path / "t.csv"
    f.write_bytes(body)
    one_line(run_cli("solve", "--tasks", str(f), "--no-plan"), EXIT_BAD_INPUT, needle)


@pytest.mark.parametrize("path, needle", [(".", "is a directory"), ("/dev/null", "is not a regular file")])
def test_task_path_that_is_not_a_file(path, needle):
    """A directory or a device is named as what it is, not as missing."""
    one_line(run_cli("solve", "--tasks", path, "--no-plan"), EXIT_BAD_INPUT, needle)


def test_negative_seed_with_sample_is_one_line():
    """--sample with a negative seed is one line, not a traceback."""
    one_line(run_cli("solve", "--sample", "3", "--seed", "-5", "--no-plan"), EXIT_BAD_INPUT, "--seed")


@pytest.mark.parametrize("limit", ["inf", "0", "-1"])
def test_tsp_time_limit_out_of_range(limit):
    """robotsp tsp --time-limit must be positive and finite."""
    one_line(
        run_cli("tsp", "--first", "10", "--solver", "exact", "--time-limit", limit),
        EXIT_BAD_INPUT,
        "--time-limit",
    )


def test_tiny_exact_time_limit_still_gives_a_tour():
    """A time limit too short for SCIP (or LKH) still returns a valid tour, not an IndexError."""
    r = run_cli("tsp", "--first", "100", "--solver", "exact", "--time-limit", "1e-5", "--out", "-")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert sorted(d["tour"]) == list(range(100)) and d["optimal"] is False


def test_toppra_failure_is_a_failed_leg(monkeypatch):
    """A TOPP-RA failure inside Step 3 is recorded as a failed leg, not raised."""
    import robotsp.execution as ex
    from robotsp import airbus_panel, default_scene, load_robot, solve
    from robotsp.errors import PlanningError
    from robotsp.planning import PathKind, Segment

    def rrt(qa, qb, **kw):
        return Segment(np.stack([qa, (qa + qb) / 2, qb]), PathKind.RRT_CONNECT, 0.0)

    def broken(*a, **k):
        raise PlanningError("TOPP-RA failed to time the path (test)")

    monkeypatch.setattr(ex, "plan_segment", rrt)
    monkeypatch.setattr(ex, "time_path", broken)
    tasks = airbus_panel().first(2)
    robot = load_robot("ur5", default_scene(tasks))
    sol = ex.execute(solve(tasks, robot), robot)
    assert len(sol.failures) == 3 and "TOPP-RA" in sol.failures[0].reason and not sol.complete


def test_huge_step_budget_is_refused_fast():
    """A step size that would create more candidate configurations than the budget is refused, saying how
    many it would create."""
    one_line(
        run_cli("solve", "--robot", "ur5", "--first", "2", "--step-size", "0.05", "--no-plan"),
        EXIT_BAD_INPUT,
        "57,600 candidate configurations per target",
    )


def test_outputs_are_all_or_nothing(tmp_path):
    """A failing output (--html into a missing folder) leaves no JSON behind; every output path is
    checked before any work."""
    out = tmp_path / "s.json"
    r = run_cli(
        "solve", "--first", "2", "--no-plan", "--out", str(out), "--html", str(tmp_path / "no" / "p.html")
    )
    one_line(r, EXIT_BAD_INPUT, "does not exist")
    assert not out.exists()


def test_tsp_unknown_robot_is_refused():
    """robotsp tsp --robot names an unknown robot even when the tour has no home."""
    one_line(
        run_cli("tsp", "--first", "5", "--robot", "ur7", "--no-home"), EXIT_BAD_INPUT, "unknown robot 'ur7'"
    )


def test_no_runtime_warnings_around_the_error(tmp_path):
    """An overflowing input ends in its one line, with no numpy warnings printed around it."""
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n1e308,1e308,0.4,1,0,0\n")
    r = run_cli("solve", "--tasks", str(f), "--no-plan")
    assert (
        r.returncode == EXIT_BAD_INPUT
        and "Warning" not in r.stderr
        and len(r.stderr.strip().splitlines()) == 1
    )


# ------------------------------------------------------------------------------------ property tests

CELL = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**6), 10**6).map(str),
    st.text(alphabet=string.digits + ".eE+-_x ", max_size=8),
)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(rows=st.lists(st.lists(CELL, min_size=5, max_size=7), min_size=0, max_size=6), blank=st.booleans())
def test_task_reader_parses_or_names_the_fault(tmp_path_factory, rows, blank):
    """Any generated task file either parses to exactly the numbers it holds (directions normalised) or
    raises InputError — never another exception."""
    f = tmp_path_factory.mktemp("h") / "t.csv"
    lines = [",".join(COLUMNS)] + [",".join(r) for r in rows]
    if blank:
        lines.insert(1, "")
    f.write_text("\n".join(lines) + "\n")
    try:
        t = load_tasks(f)
    except InputError:
        return
    plain = re.compile(r"\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*")  # what a person writes as a number
    assert all(plain.fullmatch(c) for r in rows for c in r)
    arr = np.array([[float(c) for c in r] for r in rows])
    assert np.array_equal(t.positions, arr[:, :3])
    assert np.allclose(np.linalg.norm(t.directions, axis=1), 1.0)
    scale = np.max(np.abs(arr[:, 3:]), axis=1, keepdims=True)
    assert np.allclose(
        t.directions * np.linalg.norm(arr[:, 3:] / scale, axis=1, keepdims=True), arr[:, 3:] / scale
    )


NUMBER = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-(10**12), 10**12))


@settings(max_examples=300, deadline=None)
@given(
    step=NUMBER, plan=NUMBER, dt=NUMBER, limit=st.one_of(st.none(), NUMBER), seed=st.integers(-(2**40), 2**40)
)
def test_numeric_options_are_checked_or_named(step, plan, dt, limit, seed):
    """Any combination of numeric option values is either accepted (and then each lies in its documented
    range) or refused with an InputError — never another exception."""
    args = SimpleNamespace(
        command="solve", seed=seed, panel_offset=None, time_limit=limit, step_size=step, plan_time=plan, dt=dt
    )
    try:
        check_options(args)
    except InputError:
        return
    assert 0 <= seed < 2**31 and 0 < step <= 360 and 0 < plan <= 3600 and 0 < dt <= 1
    assert limit is None or (math.isfinite(limit) and limit > 0)
