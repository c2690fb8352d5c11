"""The vendored Denso VS060 description, convex hulls of its meshes, and the SRDF-filtered collision pairs."""

from dataclasses import replace

import coal
import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial import ConvexHull

from robotsp.collision_geometry import convex_hulls, meshes_from_files
from robotsp.errors import InputError
from robotsp.robot import load_robot
from robotsp.robot_registry import ROBOTS
from robotsp.urdf import load_urdf

DENSO_VS060 = ROBOTS.get("denso_vs060")


def _srdf_pairs(model, geom):
    """Every pair of geometries, minus the link pairs the VS060's SRDF disables."""
    geom.removeAllCollisionPairs()
    geom.addAllCollisionPairs()
    pin.removeCollisionPairs(model, geom, str(DENSO_VS060.srdf_path), False)


@pytest.fixture(scope="module")
def vs060():
    model, geom = DENSO_VS060.load()
    _srdf_pairs(model, geom)
    return model, geom


def test_vs060_loads_with_meshes_from_the_vendored_folder(vs060):
    """The URDF's package:// mesh URIs resolve to data/robots/denso_vs060; joints and limits are the
    URDF's (joint 4 ±270°, joint 6 ±360°)."""
    model, geom = vs060
    assert [model.names[j] for j in range(1, model.njoints)] == [f"joint_{i}" for i in range(1, 7)]
    upper = np.array([2.96706, 2.094395, 2.70526, 4.712389, 2.094395, 6.283185])
    lower = -upper
    lower[2] = -2.181662
    assert np.allclose(model.upperPositionLimit, upper) and np.allclose(model.lowerPositionLimit, lower)
    folder = DENSO_VS060.urdf_path.parent.resolve()
    assert len(geom.geometryObjects) == 7
    for g in geom.geometryObjects:
        assert g.meshPath.startswith(str(folder)) and g.geometry.num_tris > 100


def test_missing_files_are_input_errors(tmp_path):
    """A missing URDF or package folder is named in one InputError."""
    with pytest.raises(InputError, match="URDF file .* does not exist"):
        load_urdf(tmp_path / "none.urdf")
    bad = replace(DENSO_VS060, packages=(("denso_robot_descriptions/vs060_description", "gone"),))
    with pytest.raises(InputError, match="folder .*gone for package://denso_robot_descriptions"):
        bad.load()


def test_hulls_are_the_convex_hulls_of_the_meshes(vs060):
    """Each hull's volume equals scipy's (Qhull) convex hull of the mesh vertices and its points are mesh
    vertices; non-mesh geometries are left alone."""
    _, geom = vs060
    geom = geom.copy()
    geom.addGeometryObject(pin.GeometryObject("box", 0, 0, pin.SE3.Identity(), coal.Box(0.1, 0.2, 0.3)))
    hulls = convex_hulls(geom)
    for g, h in zip(geom.geometryObjects, hulls.geometryObjects):
        assert g.name == h.name and g.parentJoint == h.parentJoint
        if g.name == "box":
            assert isinstance(h.geometry, coal.Box)
            continue
        V = np.asarray(g.geometry.vertices())
        pts = np.asarray(h.geometry.points())
        assert np.isclose(h.geometry.computeVolume(), ConvexHull(V).volume, rtol=1e-6)
        assert np.abs(pts[:, None] - V[None]).max(axis=-1).min(axis=1).max() < 1e-9


def test_hulls_never_miss_a_mesh_collision(vs060):
    """On 600 random configurations, every configuration whose meshes collide also collides with hulls
    (a hull contains its mesh), and the hulls flag some collisions at all."""
    model, geom = vs060
    hulls = convex_hulls(geom)
    _srdf_pairs(model, hulls)
    Q = np.random.default_rng(0).uniform(model.lowerPositionLimit, model.upperPositionLimit, (600, 6))
    data = model.createData()
    res = []
    for gm in (geom, hulls):
        gd = gm.createData()
        res.append(np.array([pin.computeCollisions(model, data, gm, gd, q, True) for q in Q]))
    mesh, hull = res
    assert mesh.any() and not (mesh & ~hull).any()


def test_collision_pairs_follow_the_srdf(vs060):
    """7 bodies on 7 different joints make 21 pairs; the SRDF disables 8 of them, leaving 13, none of
    them disabled; geometries on one joint are never paired."""
    model, geom = vs060
    names = {
        frozenset((geom.geometryObjects[p.first].name[:-2], geom.geometryObjects[p.second].name[:-2]))
        for p in geom.collisionPairs
    }
    assert len(names) == 13
    for pair in [
        ("J6", "J3"),
        ("J6", "J5"),
        ("J1", "J2"),
        ("J1", "base_link"),
        ("J2", "J3"),
        ("J3", "J4"),
        ("J3", "J5"),
        ("J4", "J5"),
    ]:
        assert frozenset(pair) not in names
    robot = load_robot("denso_vs060")  # the drill, on its own frame, is checked against J3 and J5 too
    cm = robot.collision_model
    partners = {
        cm.geometryObjects[p.second if cm.geometryObjects[p.first].name.startswith("tool:") else p.first].name
        for p in cm.collisionPairs
        if "tool:" in cm.geometryObjects[p.first].name + cm.geometryObjects[p.second].name
    }
    assert "J6_0" not in partners and {"J3_0", "J4_0", "J5_0"} <= partners


def _pair_distances(model, geom, q, pairs) -> np.ndarray:
    """coal distance (signed) of each (geometry index, geometry index) pair at q."""
    data, gdata = model.createData(), geom.createData()
    pin.updateGeometryPlacements(model, data, geom, gdata, np.asarray(q, float))
    out = []
    for i, j in pairs:
        res = coal.DistanceResult()
        gi, gj = geom.geometryObjects[i].geometry, geom.geometryObjects[j].geometry
        out.append(coal.distance(gi, gdata.oMg[i], gj, gdata.oMg[j], coal.DistanceRequest(), res))
    return np.array(out)


def test_forearm_and_flange_meshes_never_meet_though_their_hulls_do(vs060):
    """J4-J6 is exempt from the VS060's checks: their relative pose depends on q5 and q6 only, and over a
    grid of both (q5 over its range, q6 over a turn) the meshes stay more than 5 mm apart, while the hulls
    touch (the fork's hull closes over the flange) — a check of that pair would only reject good
    configurations."""
    model, geom = vs060
    geom = meshes_from_files(geom)
    hulls = convex_hulls(geom)
    names = [g.name for g in geom.geometryObjects]
    pair = [(names.index("J4_0"), names.index("J6_0"))]
    q5 = np.linspace(model.lowerPositionLimit[4], model.upperPositionLimit[4], 61)
    q6 = np.linspace(-np.pi, np.pi, 19)
    mesh, hull = [], []
    for a in q5:
        for b in q6:
            q = np.array([0, 0, 0, 0, a, b])
            mesh.append(_pair_distances(model, geom, q, pair)[0])
            hull.append(_pair_distances(model, hulls, q, pair)[0])
    assert min(mesh) > 5e-3 and min(hull) <= 0.0
    assert ("J4", "J6") in DENSO_VS060.disabled_pairs


def test_collision_means_closer_than_the_contact_margin():
    """A worker reports a collision exactly where some checked pair's coal distance is below its margin (1 mm
    by default, 0 on request), on random VS060 configurations in the paper's scene; configurations within
    0.1 mm of the threshold are left out (GJK's tolerance)."""
    from robotsp import airbus_panel
    from robotsp.robot import CONTACT_MARGIN
    from robotsp.scene import default_scene

    robot = load_robot("denso_vs060", default_scene(airbus_panel()))
    cm = robot.collision_model
    pairs = [(p.first, p.second) for p in cm.collisionPairs]
    rng = np.random.default_rng(3)
    Q = rng.uniform(robot.lower, robot.upper, (300, 6))
    d = np.array([_pair_distances(robot.model, cm, q, pairs).min() for q in Q])
    for margin in (CONTACT_MARGIN, 0.0):
        hit = robot.worker(margin=margin).in_collision(Q)
        clear = np.abs(d - margin) > 1e-4
        assert clear.sum() > 250 and hit.any() and not hit.all()
        assert np.array_equal(hit[clear], d[clear] < margin)


@pytest.mark.parametrize("gap, hit", [(0.5e-3, True), (2e-3, False)])
def test_a_box_half_a_millimetre_from_the_drill_tip_collides(gap, hit):
    """A box ``gap`` in front of the drill tip (home with joint 1 turned by 0.6 rad) collides with the default
    margin (1 mm) exactly when the gap is below it, and never with margin 0."""
    from robotsp.shapes import Shape, ShapeKind

    robot = load_robot("denso_vs060")
    q = robot.home + np.array([0.6, 0, 0, 0, 0, 0])
    # the tool's foremost point along the drilling axis (the bit's end), in the TCP frame
    inv = np.linalg.inv(robot.tool.tcp)
    cylinders = [s for s in robot.tool.shapes if s.kind is ShapeKind.CYLINDER]
    ends = [inv @ s.pose @ [0, 0, z * s.size[1] / 2, 1] for s in cylinders for z in (-1, 1)]
    tip = max(e[0] for e in ends)
    offset = np.eye(4)
    offset[0, 3] = tip + gap + 0.05  # the box's near face ``gap`` ahead of the tip, along the drilling axis
    pose = robot.tool_pose(q) @ offset
    near = robot.with_obstacles([Shape("block", ShapeKind.BOX, (0.1, 0.1, 0.1), pose)])
    assert near.worker().in_collision(q)[0] == hit
    assert not near.worker(margin=0.0).in_collision(q)[0]


def test_a_mesh_obstacle_measures_its_distance(capfd):
    """An exact mesh is a tree coal measures distances to (the resting depth of collision_pairs needs them)
    without culling every bounding volume and printing "OBB distance not implemented!" for each, as it does
    for OBB trees: a unit cube's mesh is 1 m from a sphere of radius 0.5 centred 2 m away."""
    import trimesh

    from robotsp.shapes import bvh_model

    cube = trimesh.creation.box((1.0, 1.0, 1.0))
    mesh = bvh_model(np.asarray(cube.vertices), np.asarray(cube.faces))
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    far = coal.Transform3s(np.eye(3), np.array([2.0, 0.0, 0.0]))
    d = coal.distance(mesh, coal.Transform3s(), coal.Sphere(0.5), far, req, res)
    assert d == pytest.approx(1.0, abs=1e-9)
    out, err = capfd.readouterr()
    assert "not implemented" not in out + err


def _fresh_mesh_cache(monkeypatch, tmp_path):
    from robotsp import shapes

    monkeypatch.setenv("ROBOTSP_CACHE", str(tmp_path / "cache"))
    shapes._mesh.cache_clear()
    return shapes


def test_mesh_cache_holds_what_trimesh_reads_and_is_rebuilt_when_broken(monkeypatch, tmp_path):
    """A mesh is read with trimesh once per content: the cached arrays equal trimesh's own reading of the
    file; a cache file cut short, of faces naming missing vertices, or of another shape is ignored and
    written again; an edited file gets a cache file of its own."""
    import trimesh

    shapes = _fresh_mesh_cache(monkeypatch, tmp_path)
    src = tmp_path / "box.stl"
    trimesh.creation.box((0.2, 0.3, 0.4)).export(src)
    ref = trimesh.load(str(src), force="mesh")
    v, f = shapes.mesh_arrays(src)
    assert np.array_equal(v, ref.vertices) and np.array_equal(f, ref.faces) and f.dtype == np.int64
    (cached,) = (tmp_path / "cache" / "meshes").glob("*.npz")
    good = cached.read_bytes()
    for broken in (good[: len(good) // 2], b"not a zip file"):
        cached.write_bytes(broken)
        shapes._mesh.cache_clear()
        v, f = shapes.mesh_arrays(src)
        assert np.array_equal(v, ref.vertices) and np.array_equal(f, ref.faces)
        assert cached.read_bytes() == good
    for vertices, faces in ((ref.vertices, ref.faces + 100), (ref.vertices[:, :2], ref.faces)):
        np.savez(cached, vertices=vertices, faces=faces)
        shapes._mesh.cache_clear()
        v, f = shapes.mesh_arrays(src)
        assert np.array_equal(v, ref.vertices) and np.array_equal(f, ref.faces)
    trimesh.creation.box((0.5, 0.3, 0.4)).export(src)
    shapes._mesh.cache_clear()
    v, _ = shapes.mesh_arrays(src)
    assert np.ptp(v[:, 0]) == pytest.approx(0.5)
    assert len(list((tmp_path / "cache" / "meshes").glob("*.npz"))) == 2


def test_a_cell_loads_without_trimesh_once_its_meshes_are_cached(tmp_path):
    """Loading the default cell reads its meshes with trimesh the first time only: a second process loads
    them from the cache without importing trimesh, and builds the same collision model."""
    import json
    import os
    import subprocess
    import sys

    code = (
        "import json, sys\n"
        "from robotsp.cell import default_cell\n"
        "g = default_cell().robot.collision_model\n"
        "print(json.dumps(['trimesh' in sys.modules, sum(o.geometry.num_tris for o in g.geometryObjects"
        " if hasattr(o.geometry, 'num_tris'))]))\n"
    )
    env = {**os.environ, "ROBOTSP_CACHE": str(tmp_path / "cache")}
    runs = [json.loads(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                      check=True).stdout) for _ in range(2)]  # fmt: skip
    assert runs[0][0] and not runs[1][0]
    assert runs[0][1] == runs[1][1] > 10_000


def test_arms_from_the_same_files_share_their_meshes_and_collide_alike():
    """Two loads of the default cell's arm in one process collide the same BVH objects, built once per mesh
    file and scale, and a third arm on other meshes gets its own; the two give the same collisions."""
    from robotsp.cell import default_cell, load_cell

    a = default_cell().robot
    b = load_cell(default_cell().path).robot
    assert a is not b
    c = load_robot("ur5")

    def meshes(robot):
        return {g.meshPath: g.geometry for g in robot.collision_model.geometryObjects if g.meshPath}

    ma, mb = meshes(a), meshes(b)
    assert len(ma) == 10 and ma.keys() == mb.keys() and all(ma[k] is mb[k] for k in ma)
    assert not {id(g) for g in ma.values()} & {id(g) for g in meshes(c).values()}
    Q = np.random.default_rng(3).uniform(a.lower, a.upper, (200, a.dof))
    hits = a.worker().in_collision(Q)
    assert 0 < hits.sum() < len(Q) and np.array_equal(hits, b.worker().in_collision(Q))
