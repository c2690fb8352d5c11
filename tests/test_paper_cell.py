"""The paper's cell converted from the authors' OpenRAVE files: the holes land on the panel's task file,
the DAE's chain equals DENSO's URDF, OpenRAVE's conventions (half extents, cylinders along y, rotations
composed from the left) are applied, and the shipped cell file is a fresh conversion."""

import importlib.util
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import trimesh

from robotsp import paper_cell
from robotsp.cell import load_cell
from robotsp.layers import candidates
from robotsp.paths import data_dir, project_root
from robotsp.robot_registry import ROBOTS
from robotsp.shapes import ShapeKind
from robotsp.tasks import load_tasks


def test_the_panel_holes_land_on_the_task_file():
    """The 245 hole* bodies of panel.kinbody.xml, placed as the environment file places the panel, are the
    rows of data/airbus_panel.csv (positions and drilling directions, ≤ 1e-9)."""
    P, D = paper_cell.holes()
    tasks = load_tasks()
    assert P.shape == (245, 3)
    np.testing.assert_allclose(P, tasks.positions, atol=1e-9)
    np.testing.assert_allclose(D, tasks.directions, atol=1e-9)


def test_dae_chain_equals_the_urdf_at_random_configurations():
    """The flange (J6) of DENSO's URDF and link6 of the authors' DAE agree at 20 random configurations."""
    model, _ = ROBOTS.get("denso_vs060").load()
    data = model.createData()
    flange = model.getFrameId(paper_cell.FLANGE)
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        pin.framesForwardKinematics(model, data, q)
        expect = data.oMf[flange].homogeneous
        np.testing.assert_allclose(paper_cell.dae_forward_kinematics(q), expect, atol=1e-9)


def test_dae_chain_differs_where_a_joint_is_offset():
    """The DAE's FK is not a constant: moving J1 by 90° turns link6 about z (so the test above can fail)."""
    a = paper_cell.dae_forward_kinematics(np.zeros(6))
    b = paper_cell.dae_forward_kinematics([np.pi / 2, 0, 0, 0, 0, 0])
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(b[:3, 3], Rz @ a[:3, 3], atol=1e-12)
    assert not np.allclose(a, b)


def test_joint_limits_are_the_dae_s():
    """J1 ±170°, J2 ±120°, J3 −125…155°, J4 ±270°, J5 ±95°, J6 ±185° (the DAE's degrees)."""
    lo, hi = paper_cell.dae_joint_limits()
    np.testing.assert_allclose(np.degrees(lo), [-170, -120, -125, -270, -95, -185])
    np.testing.assert_allclose(np.degrees(hi), [170, 120, 155, 270, 95, 185])


def test_openrave_conventions():
    """Box extents are half sizes; a cylinder's axis (OpenRAVE's local y, turned by its rotationaxis) is
    ours' z; a body offset from another is placed in its frame."""
    obstacles = {s.name: s for s in paper_cell.obstacles()}
    pedestal = obstacles["driller_base.body0"]  # extents .15 .15 .21 at (-.0325, 0, -.210001), body z -.006
    assert pedestal.kind is ShapeKind.BOX
    np.testing.assert_allclose(pedestal.size, [0.30, 0.30, 0.42])
    np.testing.assert_allclose(pedestal.pose[:3, 3], [-0.0325, 0, -0.216001], atol=1e-12)
    tool = {s.name: s for s in paper_cell.tool_shapes()}
    bit = tool["drillbit"]  # radius 0.005, height 0.139, rotationaxis 1 0 0 90 turns y onto z
    assert bit.kind is ShapeKind.CYLINDER and bit.size == (0.005, 0.139)
    np.testing.assert_allclose(bit.pose[:3, 2], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(bit.pose[:3, 3], [0, 0.12, 0.01 + 0.08105], atol=1e-12)
    wire = tool["wire"]  # rotationaxis 0 0 1 90: its axis runs along −x of the drill
    np.testing.assert_allclose(np.abs(wire.pose[:3, 2]), [1, 0, 0], atol=1e-12)
    camera = tool["camera_0"]  # offset (-0.0735, 0, 0.062) from the coupling, turned −90° about z
    np.testing.assert_allclose(camera.pose[:3, 3], [-0.0735, 0, 0.062 - 0.026], atol=1e-12)
    jig = obstacles["jig.jig_base"]
    assert jig.kind is ShapeKind.MESH and jig.exact and jig.scale == (0.001,) * 3


def test_tcp_is_the_drill_tip_along_the_flange_axis():
    """TCP (0, 0.12, 0.16155) m in the J6 frame: the drill coupling's offset plus the drill bit's frame
    plus the manipulator's 0.0705; its x axis (our approach axis) is the flange's z."""
    T = paper_cell.tcp_pose()
    np.testing.assert_allclose(T[:3, 3], [0, 0.12, 0.16155], atol=1e-12)
    np.testing.assert_allclose(T[:3, 0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-12)
    assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)


def test_reference_angle_makes_angle_zero_openrave_s():
    """At the reference angle our tool frame for a ray along +x equals OpenRAVE's angle-0 frame (the
    shortest rotation of z onto the ray), here −π/2; another direction gives another angle."""
    tcp = paper_cell.tcp_pose()
    assert paper_cell.reference_angle([1, 0, 0], tcp) == pytest.approx(-np.pi / 2)
    assert paper_cell.reference_angle([0, 1, 0], tcp) != pytest.approx(-np.pi / 2)


def test_the_shipped_cell_is_a_fresh_conversion():
    """data/cells/airbus_vs060.yaml and the robot folder it names are what tools/convert_paper_cell.py
    writes now, file for file."""
    path = project_root() / "tools" / "convert_paper_cell.py"
    spec = importlib.util.spec_from_file_location("convert", path)
    convert = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(convert)
    files = convert.render()
    assert "cells/airbus_vs060.yaml" in files and sum(n.endswith(".obj") for n in files) == 10
    for name, text in files.items():
        assert (data_dir() / name).read_text(encoding="utf-8") == text, name
    shipped = {p.name for p in (data_dir() / convert.ROBOT_FOLDER).iterdir()} - {"LICENSE", "README.md"}
    assert shipped == {Path(n).name for n in files if n.startswith(convert.ROBOT_FOLDER)}


def test_the_dae_link_meshes_move_with_the_urdf_links_as_with_the_dae_s():
    """Each DAE mesh, posed in its URDF link, lands where the DAE's own chain puts it at 10 random
    configurations (the two chains' links differ by a fixed transform): within 1e-9 m."""
    model, _ = ROBOTS.get("denso_vs060").load()
    data = model.createData()
    meshes = paper_cell.dae_collision_meshes()
    assert sorted({m[0] for m in meshes}) == sorted(paper_cell.URDF_LINKS.values())
    dae_link = {v: k for k, v in paper_cell.URDF_LINKS.items()}
    scene = trimesh.load(str(paper_cell.folder() / "robots" / "denso_vs060.dae"), force="scene")
    # a mesh's pose in the DAE's link frame: where the DAE's scene puts it at rest, by the DAE's own chain
    in_dae = [
        np.linalg.inv(paper_cell.dae_forward_kinematics(np.zeros(6), dae_link[link])) @ scene.graph[name][0]
        for link, name, _, _, _ in meshes
    ]
    for q in np.random.default_rng(4).uniform(-np.pi, np.pi, (10, 6)):
        pin.framesForwardKinematics(model, data, q)
        for (link, _, vertices, _, pose), M in zip(meshes, in_dae):
            ours = data.oMf[model.getFrameId(link)].homogeneous @ pose
            theirs = paper_cell.dae_forward_kinematics(q, dae_link[link]) @ M
            V = vertices[::50]
            np.testing.assert_allclose(
                V @ ours[:3, :3].T + ours[:3, 3], V @ theirs[:3, :3].T + theirs[:3, 3], atol=1e-9
            )


@pytest.mark.parametrize("n, k", [(25, 1), (25, 12), (50, 12), (245, 4)])
def test_configuration_counts_are_the_paper_s_exactly(n, k):
    """With the DAE's link meshes the candidates left after the collision filter are the paper's Step 2
    node counts (less the home, counted twice there), among them the three cells DENSO's hulls missed."""
    from robotsp import paper
    from robotsp.layers import compute_layers

    cell = load_cell("airbus_vs060")
    ref = paper.discretization().set_index(["n", "step_label"])
    label = paper.step_label(k)
    tasks = cell.targets(load_tasks()).subset(paper.subset(n))
    assert compute_layers(tasks, cell.robot, np.pi / k).total + 2 == ref.loc[(n, label), "num_configurations"]


def test_the_cell_loads_with_the_paper_s_limits_home_and_scene():
    """The default cell: the paper's home and narrowed limits, no floor, the jig exact, contact margin 0."""
    cell = load_cell("airbus_vs060")
    r = cell.robot
    np.testing.assert_allclose(np.degrees(r.upper[4:]), [95, 185])
    np.testing.assert_allclose(r.home, np.radians([0, -20, 130, 0, 70, 0]))
    names = [s.name for s in cell.obstacles]
    assert "floor" not in names and "jig.jig_base" in names and "panel.main_body" in names
    assert sum(n.startswith("panel.head") for n in names) == 20
    assert r.contact_margin == 0.0 and cell.standoff == 0.01 and cell.clearance == 0.0
    assert not r.within_limits(np.radians([[0, -20, 130, 0, 100, 0]]))[0]


def test_the_jig_collides_as_pieces_with_the_whole_mesh_s_answers(monkeypatch):
    """The exact jig is checked in pieces: together they hold each of its triangles once, and every IK
    candidate of 40 holes collides with the pieces exactly where it collides with the one whole mesh."""
    from robotsp import shapes

    cell = load_cell("airbus_vs060")
    jig = {s.name: s for s in cell.obstacles}["jig.jig_base"]
    vertices, faces = shapes.mesh_arrays(jig.mesh, jig.scale)
    pieces = shapes.mesh_pieces(vertices, faces, shapes.MAX_PIECE_TRIANGLES)
    assert len(pieces) > 1 and all(len(f) <= shapes.MAX_PIECE_TRIANGLES for _, f in pieces)
    triangles = np.concatenate([v[f] for v, f in pieces]).reshape(-1, 9)
    whole = vertices[faces].reshape(-1, 9)
    assert len(triangles) == len(whole)
    np.testing.assert_array_equal(np.unique(triangles, axis=0), np.unique(whole, axis=0))
    names = [g.name for g in cell.robot.collision_model.geometryObjects]
    assert sum(n.startswith("obstacle:jig.jig_base#") for n in names) == len(pieces)

    Q = candidates(cell.targets(load_tasks()).subset(np.arange(0, 245, 6)), cell.robot, np.pi / 2)
    Q = Q[np.isfinite(Q).all(axis=-1)]
    Q = Q[cell.robot.within_limits(Q)]
    in_pieces = cell.robot.worker().in_collision(Q)
    monkeypatch.setattr(shapes, "MAX_PIECE_TRIANGLES", len(faces))
    one_mesh = cell.robot.with_obstacles(cell.robot.obstacles)
    np.testing.assert_array_equal(one_mesh.upper, cell.robot.upper)  # the paper's J5 and J6 limits kept
    assert one_mesh.contact_margin == cell.robot.contact_margin == 0.0
    assert sum(g.name.startswith("obstacle:jig") for g in one_mesh.collision_model.geometryObjects) == 1
    np.testing.assert_array_equal(in_pieces, one_mesh.worker().in_collision(Q))
    no_jig = cell.robot.with_obstacles([s for s in cell.robot.obstacles if s is not jig])
    assert (in_pieces & ~no_jig.worker().in_collision(Q)).sum() > 10  # the jig decides these


def test_the_candidates_2pi_copies_are_checked_once_with_the_same_answers():
    """J4's ±270° gives IK candidates a 2π copy; checking each pose once answers as checking all."""
    cell = load_cell("airbus_vs060")
    Q = candidates(cell.targets(load_tasks()).subset(np.arange(0, 245, 6)), cell.robot, np.pi / 2)
    Q = Q[np.isfinite(Q).all(axis=-1)]
    Q = Q[cell.robot.within_limits(Q)]
    turned = np.mod(Q + np.pi, 2 * np.pi) - np.pi
    assert len(np.unique(np.round(turned, 9), axis=0)) < 0.8 * len(Q)  # copies there are
    worker = cell.robot.worker()
    np.testing.assert_array_equal(worker.in_collision_once_per_pose(Q), worker.in_collision(Q))
    np.testing.assert_array_equal(worker.in_collision_once_per_pose(Q[::-1]), worker.in_collision(Q[::-1]))
