"""robotsp check never passes a broken pair of files: property tests generate valid trajectories and
solutions (several sampling steps, 6-9 decimals, trailing zeros trimmed or not, slowed down), check that
they pass, break them in each way of robotsp.bench.check.BREAKS and require the exit code that way must
give (1 a violation, 2 refused); the reader's per-column rounding; and the package imports nothing of
robotsp but its errors."""

import ast
import json
import random
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import robotsp.check
from robotsp.bench.check import BREAKS, Base, broken
from robotsp.check import LimitUse, Samples, check, parse_solution, parse_trajectory
from robotsp.check.report import limit_use
from robotsp.check.trajectory import MAX_RESOLUTION, column_resolution
from robotsp.cli import EXIT_BAD_INPUT, main
from robotsp.errors import InputError, InputTypeError

PACKAGE = Path(robotsp.check.__file__).parent


@pytest.fixture(scope="module")
def base():
    return Base(targets=3, seed=2)


def test_the_check_package_imports_only_robotsp_errors():
    """Every module of robotsp.check imports, of robotsp, only robotsp.errors (and its own modules)."""
    outside = []
    for path in sorted(PACKAGE.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                name = "." * node.level + (node.module or "")
                if node.level == 0 and name.startswith("robotsp") and name not in ("robotsp.errors",):
                    outside.append((path.name, name))
                elif node.level >= 2 and name != "..errors":
                    outside.append((path.name, name))
            elif isinstance(node, ast.Import):
                outside += [(path.name, a.name) for a in node.names if a.name.startswith("robotsp")]
    assert len(list(PACKAGE.glob("*.py"))) >= 5 and not outside, outside


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rng=st.randoms(use_true_random=False))
def test_valid_files_pass(base, rng):
    """Every valid pair the generator makes passes (so a failure of a broken one is the break's doing)."""
    assert base.verdict(*base.valid(rng).files()) == 0


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(sorted(BREAKS)), rng=st.randoms(use_true_random=False))
def test_broken_files_never_pass(base, name, rng):
    """Each way of breaking a pair of files gives its exit code: 1 (a violation) or 2 (refused), never 0."""
    code = base.verdict(*broken(base, name, random.Random(rng.getrandbits(64))))
    assert code == BREAKS[name][1] and code != 0, (name, code)


def test_every_way_of_breaking_is_caught_once(base):
    """Each break, once, with a fixed seed: so a regression names the way it let through."""
    rng = random.Random(7)
    codes = {name: base.verdict(*broken(base, name, rng)) for name in BREAKS}
    assert codes == {name: want for name, (_, want) in BREAKS.items()}


def test_each_column_has_its_own_rounding():
    """A column written coarsely (a constant as ``0``) gets at most MAX_RESOLUTION, and the others keep
    their own precision: the coarsest column's allowance is never applied to another joint."""
    s = parse_trajectory("t,q1,q2,segment\n0.000000,0,0.1000000,0\n0.005000,0,0.1100000,0\n")
    assert s.t_resolution == 5e-7
    assert s.q_resolution.tolist() == [MAX_RESOLUTION, 5e-8]
    assert column_resolution(["1.5e-3"]) == MAX_RESOLUTION and column_resolution(["1.5e-9"]) == 5e-11
    assert column_resolution(["1.234567e-3"]) == pytest.approx(5e-10)
    with pytest.raises(InputError, match="rounding allowances"):
        Samples(np.zeros(1), np.zeros((1, 2)), np.zeros(1, int), 0.0, [0.5, 0.0])


def test_a_jump_next_to_a_coarse_column_fails(base):
    """The case that passed before: one joint jumps 0.45 rad in one sample while another column writes a
    value as ``0`` instead of ``0.000000``: a velocity (and acceleration) violation."""
    d = base.valid(random.Random(3), slow=False)
    d.q[len(d.q) // 2, 0] += 0.45
    lines = d.rows()
    for n in range(1, len(lines)):  # q2 written coarsely on every line, same values
        f = lines[n].split(",")
        f[2] = f"{float(f[2]):.2f}".rstrip("0").rstrip(".") if n % 2 else f[2]
        lines[n] = ",".join(f)
    sol, _ = d.files()
    assert base.verdict(sol, "\n".join(lines) + "\n") == 1


@pytest.mark.parametrize(
    "text, needle",
    [
        ("t,q1,segment\n0,0.0_1,0\n", "field q1 is not a plain decimal number"),
        ("t,q1,segment\n# note\n0,0,0\n", "line 2 has 1 fields"),
        ("t,q1,segment\n0,nan,0\n", "field q1"),
        ("t,q1,segment\n0,1e400,0\n", "beyond"),
        ("t,q1,segment\n0," + "9" * 500 + ",0\n", "beyond"),
        ("t,q1,segment\n0,0,-1\n", "segment is not a leg index"),
    ],
)
def test_malformed_trajectory_text_is_one_clear_error(text, needle):
    with pytest.raises(InputError, match=needle) as e:
        parse_trajectory(text)
    assert len(str(e.value)) < 200


@pytest.mark.parametrize(
    "text, needle",
    [
        ('{"order": [NaN]}', "not a number JSON allows"),
        ('{"order": [' + "1" * 5000 + "]}", "beyond"),
        ("[" * 50_000 + "]" * 50_000, "nested too deeply"),
        ("[1, 2]", "a solution is a JSON object"),
        ('{"a": 1e999}', "not finite"),
    ],
)
def test_malformed_solution_text_is_one_clear_error(text, needle):
    with pytest.raises(InputError, match=needle) as e:
        parse_solution(text)
    assert len(str(e.value)) < 200


def test_cli_check_refuses_a_solution_with_nan_or_a_repeated_target(tmp_path, base, capsys):
    """Through the command line: NaN in a configuration, and a target visited twice, exit 2 in one line."""
    d = base.valid(random.Random(5))
    traj = tmp_path / "t.csv"
    traj.write_text(d.files()[1])
    for change, needle in (
        (lambda s: s["configurations"][0].__setitem__(0, float("nan")), "not a number JSON allows"),
        (lambda s: s["order"].__setitem__(1, s["order"][0]), "visited more than once"),
    ):
        s = json.loads(json.dumps(d.solution))
        change(s)
        sol = tmp_path / "s.json"
        sol.write_text(json.dumps(s))
        assert main(["check", str(sol), str(traj)]) == EXIT_BAD_INPUT
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and needle in err[0], err


def test_limit_use_says_when_only_rounding_explains_it():
    """A use above 1 that the file's rounding explains is "within limits (rounding)"; beyond it, "over the
    limit"; the worst entry and its allowance are found as by hand (NaN counts as the worst)."""
    ratio = np.array([[0.5, 1.0003], [0.9, 0.2]])
    use = limit_use(ratio, np.array([0.0, 0.1]), np.array([[0.0, 0.002], [0.0, 0.0]]), np.array([1.0, 2.0]))
    assert (use.ratio, use.joint, use.time, use.allowance, use.slack) == (1.0003, 2, 0.0, 0.002, 0.001)
    assert use.status == "within limits (rounding)"
    assert LimitUse(1.0011, 1, 0.0, 0.002, 0.001).status == "over the limit"
    assert LimitUse(0.99, 1, 0.0).status == "within limits"
    assert np.isinf(limit_use(np.array([[0.1, np.nan]]), np.zeros(1), 0.0, 1.0).ratio)


def test_the_report_opens_with_a_one_line_verdict(base):
    """The first line of the report is the verdict: PASS with what was shown, or FAIL with the first
    violation; each limit line says whether it is within limits."""
    sol, traj = base.valid(random.Random(1)).files()
    report = check(parse_solution(sol), parse_trajectory(traj), base.cell, model=base.model)
    lines = report.text().splitlines()
    assert lines[0].startswith("verdict: PASS (3 of 3 targets reached in order, no collision")
    assert sum("within limits" in ln for ln in lines) == 3
    d = base.valid(random.Random(1))
    d.solution["execution_time"] += 1
    sol, traj = d.files()
    report = check(parse_solution(sol), parse_trajectory(traj), base.cell, model=base.model)
    assert report.text().splitlines()[0].startswith("verdict: FAIL (1 violation(s); first: timing: stated")


def test_check_refuses_wrong_types_with_robotsp_errors(base):
    sol, traj = base.valid(random.Random(2)).files()
    with pytest.raises(InputTypeError, match="samples must be"):
        check(parse_solution(sol), traj, base.cell)
    with pytest.raises(InputTypeError, match="cell must be"):
        check(parse_solution(sol), parse_trajectory(traj), "airbus_vs060")
    with pytest.raises(InputError, match="a solution is a JSON object"):
        check([], parse_trajectory(traj), base.cell)
