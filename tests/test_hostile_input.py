"""Inputs built to crash, hang or flood: each ends in one line naming the key or option and the right exit
code (2 bad input, 1 incomplete, 130 interrupted), never a segmentation fault, a traceback or an error
message that formats an unbounded value. Geometry is validated before coal or Pinocchio sees it."""

import numpy as np
import pytest
from cli_run import run_cli

from robotsp import cli, solve
from robotsp.cli import EXIT_BAD_INPUT, EXIT_INCOMPLETE, EXIT_INTERRUPTED, main
from robotsp.errors import InputError, InputTypeError, shown
from robotsp.problem import make_problem
from robotsp.shapes import mesh_fault
from robotsp.tasks import Tasks
from robotsp.urdf import urdf_fault
from robotsp.validate import number


def one_line(code, err, needle, expected):
    lines = err.strip().splitlines()
    assert code == expected and len(lines) == 1 and needle in lines[0], (code, err)
    assert len(lines[0]) < 400
    return lines[0]


def _cell(tmp_path, body: str):
    f = tmp_path / "c.yaml"
    f.write_text(body)
    return str(f)


#: an alias bomb in an allowed key: nine levels of nine references, 387 million values once expanded
BOMB = (
    "[&a [1,1,1,1,1,1,1,1,1], "
    + ", ".join(f"&{c} [{','.join(['*' + p] * 9)}]" for p, c in zip("abcdefgh", "bcdefghi"))
    + "]"
)


@pytest.mark.parametrize(
    "body, needle",
    [
        ("robot: ur5\nstandoff: " + BOMB + "\n", "aliases"),
        ("name: &n x\nrobot: *n\n", "aliases"),
        ("robot: ur5\nobstacles: " + "[" * 50_000 + "]" * 50_000 + "\n", "nested"),
        ("robot: ur5\nobstacles: " + "[" * 30 + "]" * 30 + "\n", "line 2: nested deeper than 20 levels"),
        ("robot: ur5\nstandoff: 1" + "0" * 25 + "\n", "standoff: 1000000000"),
        ("robot: ur5\nobstacles:\n  - {box: [1, 1, 1], xyz: [1e16, 0, 0]}\n", "obstacles[0].xyz[0]"),
        ("robot: ur5\nobstacles:\n  - {box: [1e7, 1, 1]}\n", "beyond"),
        ("robot: ur5\nclearance: " + "9" * 5000 + "\n", "too many digits"),
        ("robot: ur5\nobstacles:\n  - {box: [" + ",".join(["1"] * 2000) + "]}\n", "expected 3 numbers"),
    ],
)
def test_hostile_cell_files_end_in_one_line(tmp_path, capsys, body, needle):
    """Alias bombs and aliases at all, nesting 30 and 50,000 deep, integers of hundreds of digits,
    coordinates of 1e16 m and sizes of 1e7 m: exit 2 with one short line naming the key."""
    code = main(["tsp", "--cell", _cell(tmp_path, body), "--first", "2"])
    one_line(code, capsys.readouterr().err, needle, EXIT_BAD_INPUT)


def _mesh(tmp_path, vertices):
    import trimesh

    f = tmp_path / "m.stl"
    faces = [[0, 1, 2], [0, 2, 3], [1, 2, 3], [0, 1, 3]]
    trimesh.Trimesh(np.asarray(vertices, float), faces, process=False).export(f)
    return f


@pytest.mark.parametrize(
    "vertices",
    [
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]],  # flat
        [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]],  # collinear
    ],
)
def test_a_flat_or_collinear_mesh_obstacle_is_refused(tmp_path, vertices):
    """These crashed coal (a segmentation fault, no message); they are refused first, naming the key."""
    mesh = _mesh(tmp_path, vertices)
    cell = _cell(tmp_path, f"robot: ur5\nobstacles:\n  - {{mesh: {mesh}}}\n")
    r = run_cli("tsp", "--cell", cell, "--first", "2")
    one_line(r.returncode, r.stderr, "obstacles[0].mesh", EXIT_BAD_INPUT)
    assert "flat or collinear" in r.stderr


def test_mesh_fault_against_hand_made_cases():
    tetra = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    faces = np.array([[0, 1, 2]])
    assert mesh_fault(tetra, faces) is None
    assert "flat" in mesh_fault(tetra[:, [0, 1, 1]] * [1, 1, 0], faces)
    assert "vertex the mesh does not have" in mesh_fault(tetra, np.array([[0, 1, 7]]))
    assert "finite" in mesh_fault(tetra * 1e7, faces)


JOINT = '<joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/><axis xyz="0 0 1"/>'
JOINT += '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'


def _urdf(joints, links="abc", origin=""):
    body = "".join(f'<link name="{x}"/>' for x in links)
    body += "".join(JOINT.format(n=f"j{k}", p=p, c=c) for k, (p, c) in enumerate(joints))
    return f'<robot name="r">{body}{origin}</robot>'


def test_urdf_fault_names_loops_and_absurd_values():
    assert urdf_fault(_urdf([("a", "b"), ("b", "c")])) is None
    assert "kinematic loop" in urdf_fault(_urdf([("a", "b"), ("b", "c"), ("c", "b")]))
    assert "kinematic loop" in urdf_fault(_urdf([("a", "b"), ("b", "c"), ("c", "a")]))
    assert "not two links" in urdf_fault(_urdf([("a", "x")]))
    assert "2 root links" in urdf_fault(_urdf([("a", "b")]))
    far = '<joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="1e16 0 0"/></joint>'
    assert "<origin xyz>" in urdf_fault(_urdf([("a", "b")]).replace("</robot>", far + "</robot>"))
    assert "not XML" in urdf_fault("<robot>")


def test_the_checkers_own_urdf_reading_finds_the_same_faults():
    """robotsp check reads a URDF's tree itself (no robotsp import but errors): a chain is a tree; a loop
    detached from the root, a link with two parents and two roots are named."""
    from robotsp.check.geometry import tree_fault

    links = ["a", "b", "c", "d"]
    assert tree_fault(links, [("j0", "a", "b"), ("j1", "b", "c"), ("j2", "b", "d")]) is None
    loop = tree_fault(links, [("j0", "a", "b"), ("j1", "c", "d"), ("j2", "d", "c")])
    assert "kinematic loop" in loop and "'c'" in loop
    assert "child of two joints" in tree_fault(links, [("j0", "a", "b"), ("j1", "c", "b"), ("j2", "b", "d")])
    assert "2 root links" in tree_fault(links, [("j0", "a", "b"), ("j1", "c", "d")])


def test_a_urdf_with_a_kinematic_loop_is_refused_saying_why(tmp_path):
    """This crashed Pinocchio (a segmentation fault); the parser's own chatter never comes first."""
    urdf = tmp_path / "loop.urdf"
    urdf.write_text(_urdf([("a", "b"), ("b", "c"), ("c", "b")]))
    r = run_cli("tsp", "--cell", _cell(tmp_path, f"robot: {{urdf: {urdf}, flange: c}}\n"), "--first", "2")
    one_line(r.returncode, r.stderr, "kinematic loop", EXIT_BAD_INPUT)


def test_the_urdf_parsers_chatter_becomes_the_reason(tmp_path, capfd):
    """A URDF the parser rejects (a limit without effort): one line, robotsp's, saying what the parser
    said, and nothing of the parser's own on stderr."""
    urdf = tmp_path / "r.urdf"
    urdf.write_text(_urdf([("a", "b"), ("b", "c")]).replace(' effort="1"', "", 1))
    code = main(["tsp", "--cell", _cell(tmp_path, f"robot: {{urdf: {urdf}, flange: c}}\n"), "--first", "2"])
    line = one_line(code, capfd.readouterr().err, "cannot load", EXIT_BAD_INPUT)
    assert "effort" in line and line.startswith("robotsp: error:")


def test_a_tiny_step_is_refused_before_anything_is_allocated(capsys):
    """--step-size 1e-7 would make 3.6e9 free-DoF angles (26.8 GiB) before the budget was checked."""
    code = main(["solve", "--robot", "ur5", "--first", "2", "--no-plan", "--step-size", "1e-7"])
    one_line(code, capsys.readouterr().err, "candidate configurations per target", EXIT_BAD_INPUT)


@pytest.mark.parametrize("dt", ["1e-300", "5e-324", "0.00001"])
def test_a_tiny_dt_is_refused(capsys, dt):
    code = main(["solve", "--first", "2", "--dt", dt])
    one_line(code, capsys.readouterr().err, "--dt", EXIT_BAD_INPUT)


@pytest.mark.parametrize(
    "error, code, needle",
    [
        (KeyboardInterrupt, EXIT_INTERRUPTED, "interrupted"),
        (RecursionError, EXIT_BAD_INPUT, "nested too deeply"),
        (OverflowError("int too large to convert to float"), EXIT_BAD_INPUT, "too large"),
        (MemoryError, EXIT_INCOMPLETE, "out of memory"),
    ],
)
def test_signals_and_exhaustion_are_one_line(monkeypatch, capsys, error, code, needle):
    """Ctrl-C (a 25-line traceback before), runaway recursion, overflow and exhaustion: one line each."""

    def stop(args):
        raise error

    monkeypatch.setattr(cli.tsp, "run", stop)
    got = main(["tsp", "--first", "2"])
    one_line(got, capsys.readouterr().err, needle, code)


def test_the_python_api_raises_robotsp_errors(panel):
    """Wrong types and empty task sets raise robotsp.errors subclasses (InputTypeError is a TypeError)."""
    for bad in ("panel.csv", None, np.zeros((3, 6))):
        with pytest.raises(InputTypeError, match="tasks must be a Tasks"):
            solve(bad)
    with pytest.raises(InputTypeError, match="robot must be a Robot or Cell or None"):
        make_problem(panel.first(2), "ur5")
    with pytest.raises(TypeError):
        solve(3)
    with pytest.raises(InputError, match="no targets"):
        Tasks(np.zeros((0, 3)), np.zeros((0, 3)))


def test_error_messages_never_format_an_unbounded_value():
    """A value of a million characters or a 5,000-digit integer is shown cut short."""
    for value in ("x" * 10**6, [1.5] * 10**6, {"k": "v" * 10**6}, object()):
        with pytest.raises(InputError) as e:
            number(value, "size")
        assert len(str(e.value)) < 200
    assert len(shown(10**5000)) < 100 and len(shown("y" * 10**6)) < 100


def test_a_huge_option_value_is_shown_cut_short(capsys):
    """argparse quotes the value it refuses: a 5,000-digit --rounds is shown in a short line."""
    with pytest.raises(SystemExit) as e:
        main(["solve", "--first", "2", "--rounds", "9" * 5000])
    one_line(e.value.code, capsys.readouterr().err, "--rounds", EXIT_BAD_INPUT)
