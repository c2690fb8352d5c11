"""URDFs as published: meshes relative to the URDF, package folders found above it (by name or package.xml),
.xacro files expanded with the cell's arguments; collision pairs derived without an SRDF: the adjacent pairs
are the URDF's joints, the SRDF robotsp pairs writes gives the same checks when passed back, a base plate is
an ordinary obstacle, and the planned trajectory passes robotsp check's independent model."""

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from cli_run import run_cli, run_cli_process

from robotsp.bench.published import CELL, published_ur5
from robotsp.cell import load_cell
from robotsp.cli import EXIT_BAD_INPUT, EXIT_COMPLETE, main
from robotsp.collision_pairs import Reason, read_srdf_pairs
from robotsp.errors import InputError
from robotsp.robot_model import OBSTACLE_PREFIX
from robotsp.urdf import expand_xacro, load_urdf


@pytest.fixture(scope="module")
def published(tmp_path_factory):
    return published_ur5(tmp_path_factory.mktemp("published"))


def checked(robot) -> set:
    cm = robot.collision_model
    names = [g.name for g in cm.geometryObjects]
    return {frozenset((names[p.first], names[p.second])) for p in cm.collisionPairs}


def test_relative_meshes_and_found_packages_load_the_same_arm(tmp_path, published):
    base, _ = load_urdf(published.parent / "ur5/urdf/ur5.urdf")
    for package in ("ur5", "my_ur5"):  # a folder named like the package; a package.xml naming it
        cell = published_ur5(tmp_path / package, package=package)
        model, geoms = load_urdf(cell.parent / "ur5/urdf/ur5.urdf")
        assert list(model.names) == list(base.names) and geoms.ngeoms == 8
        meshes = sorted(g.meshPath for g in geoms.geometryObjects if g.meshPath.endswith(".stl"))
        assert meshes == sorted(str(p.resolve()) for p in (cell.parent / "ur5/meshes").glob("*.stl"))


def test_missing_package_is_one_line(tmp_path):
    cell = published_ur5(tmp_path, package="ur5_description")
    (cell.parent / "ur5/package.xml").unlink()
    with pytest.raises(InputError, match="package://ur5_description is neither under a --package-dir"):
        load_urdf(cell.parent / "ur5/urdf/ur5.urdf")


def _xacro(cell):
    """The published URDF as a xacro: its mesh folder an argument, the base's mesh through $(find)."""
    urdf = cell.parent / "ur5/urdf/ur5.urdf"
    xml = urdf.read_text().replace("../meshes/", "$(arg meshes)/")
    xml = xml.replace("$(arg meshes)/base.stl", "$(find ur5)/meshes/base.stl")
    head = '<robot name="ur5" xmlns:xacro="http://wiki.ros.org/xacro">'
    assert head in xml
    xml = xml.replace(head, head + '\n  <xacro:arg name="meshes" default="nowhere"/>', 1)
    path = urdf.with_name("ur5.urdf.xacro")
    path.write_text(xml)
    return path


def test_xacro_expanded_with_the_cells_arguments(tmp_path, monkeypatch):
    monkeypatch.setenv("ROBOTSP_CACHE", str(tmp_path / "cache"))
    cell = published_ur5(tmp_path)
    xacro = _xacro(cell)
    out = expand_xacro(xacro, {"meshes": "../meshes"})
    model, geoms = load_urdf(out)
    plain, _ = load_urdf(cell.parent / "ur5/urdf/ur5.urdf")
    assert list(model.names) == list(plain.names) and geoms.ngeoms == 8
    root = ET.parse(out).getroot()
    assert all(m.get("filename").startswith("/") for m in root.iter("mesh"))
    spec = CELL.replace("ur5/urdf/ur5.urdf,", "ur5/urdf/ur5.urdf.xacro, xacro_args: {meshes: ../meshes},")
    (cell.parent / "x.yaml").write_text(spec)
    robot = load_cell(cell.parent / "x.yaml").robot
    assert robot.dof == 6 and robot.joint_names == tuple(plain.names[1:])
    with pytest.raises(InputError, match="robot.xacro_args|xacro"):
        (cell.parent / "bad.yaml").write_text(spec.replace("{meshes: ../meshes}", "[1]"))
        load_cell(cell.parent / "bad.yaml")


def _adjacent_reference(urdf) -> set:
    """Link pairs joined by a movable joint, links fixed together merged, links without geometry skipped:
    read from the URDF's XML."""
    root = ET.parse(urdf).getroot()
    geometry = {ln.get("name") for ln in root.findall("link") if ln.find("collision") is not None}
    group = {ln.get("name"): ln.get("name") for ln in root.findall("link")}

    def find(a):
        while group[a] != a:
            a = group[a]
        return a

    joints = [
        (j.get("type"), j.find("parent").get("link"), j.find("child").get("link"))
        for j in root.findall("joint")
    ]
    for kind, parent, child in joints:
        if kind == "fixed":
            group[find(child)] = find(parent)
    pairs = set()
    for kind, parent, child in joints:
        if kind != "fixed":
            a = [ln for ln in geometry if find(ln) == find(parent)]
            b = [ln for ln in geometry if find(ln) == find(child)]
            pairs |= {frozenset((x, y)) for x in a for y in b}
    return pairs


def test_pairs_srdf_round_trip(published, tmp_path):
    srdf = tmp_path / "ur5.srdf"
    assert main(["pairs", "--cell", str(published), "--out", str(srdf)]) == EXIT_COMPLETE
    written = read_srdf_pairs(srdf)
    adjacent = {frozenset((p.first, p.second)) for p in written if p.reason is Reason.ADJACENT}
    assert adjacent == _adjacent_reference(published.parent / "ur5/urdf/ur5.urdf")
    derived = load_cell(published).robot
    resting = [p for p in derived.unchecked if p.reason is Reason.RESTING]
    assert [(p.first, p.second) for p in resting] == [("base_link", f"{OBSTACLE_PREFIX}base_plate")]
    spec = published.read_text().replace("flange: tool0,", f"flange: tool0, srdf: {srdf},")
    (published.parent / "with_srdf.yaml").write_text(spec)
    given = load_cell(published.parent / "with_srdf.yaml").robot
    assert checked(given) == checked(derived) and len(checked(given)) > 20
    assert not any(p.reason is Reason.ADJACENT for p in given.unchecked)  # the SRDF, used as it is


def test_base_plate_is_checked_against_the_moving_links(published):
    robot = load_cell(published).robot
    plate = f"{OBSTACLE_PREFIX}base_plate"
    pairs = checked(robot)
    links = {g.name for g in robot.collision_model.geometryObjects if g.parentJoint >= 3}
    assert all(frozenset((g, plate)) in pairs for g in links)
    assert not any("base_link" in p and plate in p for p in map(set, pairs))


def test_published_arm_solves_and_passes_check(published, tmp_path):
    out, traj = tmp_path / "s.json", tmp_path / "t.csv"
    r = run_cli_process("solve", "--cell", str(published), "--sample", "5", "--seed", "3", "--out", str(out),
                "--trajectory", str(traj))  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "in contact at home: base_link–obstacle:base_plate" in r.stderr
    assert json.loads(out.read_text())["complete"]
    c = run_cli("check", str(out), str(traj), "--cell", str(published))
    assert c.returncode == 0 and "verdict: PASS" in c.stdout, c.stdout + c.stderr


def test_pairs_bad_option_one_line(capsys):
    code = main(["pairs", "--robot", "nonesuch"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == EXIT_BAD_INPUT and len(err) == 1 and "nonesuch" in err[0]


def test_derivation_is_deterministic(published):
    a, b = load_cell(published).robot, load_cell(published).robot
    assert a.unchecked == b.unchecked and checked(a) == checked(b)
    assert np.isfinite(a.joint_weights).all()
