"""Outputs never destroy an input or each other: paths equal to an input (symlinks followed) or to another
output, and empty paths, are refused before any work; a symlinked output is written through; files get
the user's umask; an output that cannot be made is exit 1 naming it."""

import json
import os

import pytest

from robotsp import files
from robotsp.cli import EXIT_BAD_INPUT, EXIT_COMPLETE, EXIT_INCOMPLETE, main
from robotsp.errors import InputError, OutputError


@pytest.fixture
def tasks(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n0.6,0.1,0.5,1,0,0\n0.6,-0.1,0.5,1,0,0\n0.6,0,0.55,1,0,0\n")
    return f


def _one_line(capsys, *needles):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and all(n in err[0] for n in needles), err
    return err[0]


def test_an_output_equal_to_an_input_is_refused(tmp_path, tasks, capsys):
    """--out naming the task file, the task file through a symlink, or the cell file: exit 2, inputs
    unchanged."""
    before = tasks.read_text()
    link = tmp_path / "link.csv"
    link.symlink_to(tasks)
    for out in (tasks, link):
        assert main(["tsp", "--tasks", str(tasks), "--out", str(out)]) == EXIT_BAD_INPUT
        _one_line(capsys, "--out", "is the input")
    assert tasks.read_text() == before and link.is_symlink()
    cell = tmp_path / "c.yaml"
    cell.write_text("robot: ur5\n")
    assert main(["tsp", "--tasks", str(tasks), "--cell", str(cell), "--out", str(cell)]) == EXIT_BAD_INPUT
    _one_line(capsys, "is the input")
    assert cell.read_text() == "robot: ur5\n"


def test_outputs_equal_to_each_other_are_refused(tmp_path, tasks, capsys):
    """--out and --trajectory (or --html) naming one file, also as ./name: exit 2 before any work."""
    out = tmp_path / "s.csv"
    args = ["solve", "--tasks", str(tasks), "--out", str(out)]
    assert main([*args, "--trajectory", str(tmp_path / "." / "s.csv")]) == EXIT_BAD_INPUT
    _one_line(capsys, "--trajectory", "same file as --out")
    assert main([*args, "--no-plan", "--html", str(out)]) == EXIT_BAD_INPUT
    _one_line(capsys, "--html", "same file")
    assert not out.exists()


@pytest.mark.parametrize("path", ["", " "])
def test_an_empty_output_path_is_refused(tasks, capsys, path):
    """--out '' used to print the JSON to stdout silently."""
    assert main(["tsp", "--tasks", str(tasks), "--out", path]) == EXIT_BAD_INPUT
    assert capsys.readouterr().out == ""


def test_a_symlinked_output_is_written_through(tmp_path, tasks, capsys):
    """An output that is a symlink stays one: the file it points to gets the JSON."""
    real, link = tmp_path / "real.json", tmp_path / "link.json"
    real.write_text("old")
    link.symlink_to(real)
    assert main(["tsp", "--tasks", str(tasks), "--out", str(link)]) == EXIT_COMPLETE
    assert link.is_symlink() and json.loads(real.read_text())["tour"]


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_outputs_get_the_users_umask(tmp_path, umask):
    """A written file has mode 0666 less the umask (it was 0600 whatever the umask)."""
    old = os.umask(umask)
    try:
        files.write_all({tmp_path / "a.json": "{}", tmp_path / "b.csv": b"x"})
    finally:
        os.umask(old)
    for name in ("a.json", "b.csv"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~umask


def test_an_output_that_cannot_be_made_is_exit_1_naming_it(tmp_path, tasks, capsys, monkeypatch):
    """A write that fails (the disk refuses) is exit 1, naming the output and not its temporary file;
    nothing is left behind."""

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(files.tempfile, "mkstemp", refuse)
    out = tmp_path / "s.json"
    assert main(["tsp", "--tasks", str(tasks), "--out", str(out)]) == EXIT_INCOMPLETE
    line = _one_line(capsys, f"output {out} could not be written", "Permission denied")
    assert ".tmp" not in line and list(tmp_path.iterdir()) == [tasks]
    with pytest.raises(OutputError):
        files.write_all({out: "{}"})


def test_check_outputs_names_the_option(tmp_path):
    a = tmp_path / "a"
    a.write_text("")
    with pytest.raises(InputError, match="--png .* is the input"):
        files.check_outputs({"--html": tmp_path / "h.html", "--png": a}, [a])
    with pytest.raises(InputError, match="--out: an empty path"):
        files.check_outputs({"--out": ""})
    with pytest.raises(InputError, match="is a directory"):
        files.check_outputs({"--out": tmp_path})
