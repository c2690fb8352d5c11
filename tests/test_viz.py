"""The meshcat view: marker colours and tour, the offline static page and its animation, headless use, the
live server, the arm drawn from its visual model, tool shapes and obstacles drawn from their coal geometries,
the camera, bad input, ``robotsp viz``, and the page rendered by a real (headless) Chromium."""

import re
import sys
import time
import urllib.request
from dataclasses import replace

import coal
import matplotlib
import matplotlib.image
import numpy as np
import pinocchio as pin
import pytest
import trimesh
from cli_run import run_cli, run_cli_process
from matplotlib.colors import rgb_to_hsv

from robotsp import make_problem, solve, viz
from robotsp.cli import main
from robotsp.end_effectors import Tool
from robotsp.errors import InputError, RobotspError
from robotsp.execution import execute
from robotsp.meshcat_offline import OfflineWindow
from robotsp.paths import example_robot_data_share
from robotsp.robot import load_robot
from robotsp.scene import default_scene, translation
from robotsp.screenshot import screenshot
from robotsp.shapes import Shape, ShapeKind

FIRST = 6


@pytest.fixture(scope="module")
def tasks6(panel):
    return panel.first(FIRST)


@pytest.fixture(scope="module")
def robot6(tasks6):
    return load_robot("ur5", default_scene(tasks6))


@pytest.fixture(scope="module")
def problem6(tasks6, robot6):
    return make_problem(tasks6, robot6, step_size=np.pi / 4)


@pytest.fixture(scope="module")
def unplanned6(tasks6, robot6, problem6):
    return solve(tasks6, robot6, problem=problem6, seed=0)


@pytest.fixture(scope="module")
def solution6(unplanned6, robot6):
    sol = execute(unplanned6, robot6, seed=0)
    assert sol.complete
    return sol


def _animation(html: str) -> dict:
    (anim,) = [c for c in viz.page_commands(html) if c["type"] == "set_animation"]
    return anim


def _duration(anim: dict) -> float:
    """Length (s) of a decoded set_animation command: its last key time over its frame rate."""
    return max(
        tr["keys"][-1]["time"] / a["clip"]["fps"] for a in anim["animations"] for tr in a["clip"]["tracks"]
    )


# --------------------------------------------------------------------------- reading a page's scene back
def _commands(scene: viz.Scene) -> list[dict]:
    return viz.page_commands(scene.static_html())


def _matrix(values) -> np.ndarray:
    return np.array(values, float).reshape(4, 4).T  # meshcat sends 4×4 matrices column-major


def _objects(cmds) -> dict:
    return {c["path"]: c["object"] for c in cmds if c["type"] == "set_object"}


def _base_pose(cmds, path: str) -> np.ndarray:
    """4×4 pose in the robot base frame of node ``path`` (the product of its ancestors' transforms below the
    scene root ``/meshcat``, whose transform is only the camera's shift) times its object's own matrix."""
    T = {c["path"]: _matrix(c["matrix"]) for c in cmds if c["type"] == "set_transform"}
    parts = path.split("/")
    pose = np.eye(4)
    for k in range(3, len(parts) + 1):
        pose = pose @ T.get("/".join(parts[:k]), np.eye(4))
    return pose @ _matrix(_objects(cmds)[path]["object"]["matrix"])


def _vertices(obj: dict) -> np.ndarray:
    """(N, 3) vertices of a decoded BufferGeometry."""
    (geom,) = obj["geometries"]
    return np.frombuffer(geom["data"]["attributes"]["position"]["array"].data, np.float32).reshape(-1, 3)


def _apply(T, V) -> np.ndarray:
    return V @ T[:3, :3].T + T[:3, 3]


# --------------------------------------------------------------------------- colours, tour, animation
def test_marker_colors_follow_visit_order(solution6, tasks6):
    """Visited holes walk the colormap from its start (first visit) to its end (last), in visit order;
    a skipped hole is grey."""
    colors = viz.marker_colors(solution6, tasks6)
    lut = matplotlib.colormaps["viridis"](np.linspace(0, 1, 256))[:, :3]
    rows = [int(np.flatnonzero(tasks6.indices == i)[0]) for i in solution6.order]
    position = [int(np.argmin(np.linalg.norm(lut - colors[r], axis=1))) for r in rows]
    assert position[0] == 0 and position[-1] == 255
    assert np.all(np.diff(position) > 0)

    last = int(solution6.order[-1])
    partial = replace(
        solution6,
        order=solution6.order[:-1],
        configurations=solution6.configurations[:-1],
        skipped=(last,),
        legs=None,
    )
    grey = viz.marker_colors(partial, tasks6)
    assert np.allclose(grey[int(np.flatnonzero(tasks6.indices == last)[0])], viz.UNVISITED)


def test_tour_points_start_and_end_at_home(solution6, robot6, tasks6):
    """The tour starts and ends at home's tool position and passes through the tool tip of each chosen
    configuration, in visit order."""
    pts = viz.tour_points(solution6, robot6, tasks6)
    home = robot6.tool_pose(robot6.home)[:3, 3]
    assert pts.shape == (FIRST + 2, 3)
    assert np.allclose(pts[0], home) and np.allclose(pts[-1], home)
    assert np.allclose(pts[1:-1], robot6.tool_positions(solution6.configurations), atol=1e-6)


def test_static_page_is_offline_and_animated(solution6, robot6, tasks6, tmp_path):
    """The static page references nothing remote, carries the viewer's script inline, draws every hole, the
    tour and the tip path, and animates every joint for the solution's execution time."""
    page = viz.write_html(solution6, robot6, tasks6, tmp_path / "tour.html")
    html = page.read_text()
    assert viz.external_references(html) == []
    assert re.search(r"<script[^>]*\bsrc\s*=", html) is None  # no script is loaded from anywhere
    assert "MeshCat.Viewer" in html and len(html) > 1_000_000  # main.min.js is inlined
    paths = {c["path"] for c in viz.page_commands(html) if c["type"] == "set_object"}
    assert sum(p.startswith("/meshcat/holes/") for p in paths) == FIRST
    assert {"/meshcat/tour", "/meshcat/tip_path"} <= paths
    anim = _animation(html)
    joints = [robot6.model.names[j] for j in range(1, robot6.model.njoints)]
    assert sorted(a["path"] for a in anim["animations"]) == sorted(f"/meshcat/robot/{j}" for j in joints)
    assert anim["options"]["play"] is True
    assert _duration(anim) == pytest.approx(solution6.execution_time, abs=1e-3)


def test_animation_length_is_execution_time(solution6, robot6, tasks6):
    """At any frame rate the animation lasts exactly the solution's execution time and ends at home."""
    scene = viz.Scene(robot6, tasks6, viewer=False)
    for fps in (30.0, 12.5):
        t, Q, leg = scene.play(solution6, fps=fps)
        assert t[-1] == pytest.approx(solution6.execution_time, abs=1e-9)
        assert np.all(np.diff(t) <= 1.0 / fps + 1e-9)
        assert np.allclose(Q[0], solution6.home) and np.allclose(Q[-1], solution6.home)
        assert leg.max() == len(solution6.order)
        assert max(
            tr.frames[-1] for clip in scene.animation.clips.values() for tr in clip.tracks.values()
        ) / fps == pytest.approx(t[-1], abs=1e-3)


def test_stand_in_motion_respects_speed_and_visits_every_configuration(unplanned6, robot6):
    """Without Step 3, the stand-in passes through home and every chosen configuration in order, never
    faster than STAND_IN_SPEED × the velocity limits."""
    t, Q, _ = viz.motion(unplanned6, robot6, dt=1 / 30)
    assert not unplanned6.complete and t[0] == 0.0
    speed = np.abs(np.diff(Q, axis=0)) / np.diff(t)[:, None]
    assert np.all(speed <= viz.STAND_IN_SPEED * robot6.velocity * (1 + 1e-6))
    for q in unplanned6.path:
        assert np.min(np.abs(Q - q).max(axis=1)) < 1e-9


# --------------------------------------------------------------------------- viewers: none, offline, live
def test_headless_show_starts_no_server(solution6, robot6, tasks6, monkeypatch):
    """show(..., viewer=False) and Scene.step_through never start a meshcat server nor wait; the same call
    with a viewer would start one (so the check is live)."""
    import meshcat.visualizer

    def no_server(*a, **k):
        raise AssertionError("a meshcat server was started")

    monkeypatch.setattr(meshcat.visualizer, "start_zmq_server_as_subprocess", no_server)
    scene = viz.show(solution6, robot6, tasks6, viewer=False)
    assert scene.live is False and scene.url is None and scene.animation is not None
    t0 = time.perf_counter()
    assert scene.step_through(np.tile(robot6.home, (5, 1)), pause=10.0) == 5
    assert time.perf_counter() - t0 < 5.0
    with pytest.raises(AssertionError, match="server was started"):
        viz.show(solution6, robot6, tasks6, viewer=None)


def test_offline_page_is_the_servers_page():
    """The same commands sent to meshcat's own server and to the offline window give the same static page,
    byte for byte (objects, transforms, properties, animation, and a delete)."""
    import meshcat
    import meshcat.geometry as mg
    from meshcat.animation import Animation

    live = meshcat.Visualizer()
    try:
        offline = meshcat.Visualizer(window=OfflineWindow())
        box = mg.Mesh(mg.Box((0.1, 0.2, 0.3)), mg.MeshPhongMaterial(color=0xFF0000))  # one uuid for both
        ball = mg.Mesh(mg.Sphere(0.05))
        anim = Animation()
        with anim.at_frame(live["a/box"], 10) as frame:
            frame.set_transform(translation((0.1, 0.2, 0.3)))
        for vis in (live, offline):
            vis["a/box"].set_object(box)
            vis["a/box"].set_transform(translation((1.0, 2.0, 3.0)))
            vis["a/ball"].set_object(ball)
            vis["a/gone"].set_object(ball)
            vis["a/gone"].delete()
            vis["/Background"].set_property("top_color", [1.0, 1.0, 1.0])
            vis.set_animation(anim, play=False)
        page = offline.static_html()
        assert page == live.static_html()
        assert "/meshcat/a/gone" not in {c["path"] for c in viz.page_commands(page)}
    finally:
        live.window.server_proc.kill()
        live.window.server_proc.wait()


def test_serve_on_localhost(solution6, robot6, tasks6):
    """serve starts a meshcat server on localhost that serves the viewer page, prints its URL, and close
    stops it."""
    import io

    out = io.StringIO()
    scene = viz.serve(solution6, robot6, tasks6, block=False, file=out)
    try:
        assert scene.url.startswith("http://127.0.0.1:") and scene.url in out.getvalue()
        with urllib.request.urlopen(scene.url, timeout=10) as r:
            assert r.status == 200 and b"MeshCat" in r.read()
    finally:
        scene.close()
    assert scene.vis.window.server_proc.poll() is not None


def test_scenes_share_one_live_server(solution6, robot6, tasks6):
    """A second live scene (a notebook cell run again) draws into the server the first started, so no
    server process is left behind; once it is closed, the next scene starts a new one."""
    first = viz.show(solution6, robot6, tasks6, viewer=None)
    try:
        second = viz.show(solution6, robot6, tasks6, viewer=None)
        proc = first.vis.window.server_proc
        assert second.vis.window.server_proc is proc and proc.poll() is None
    finally:
        first.close()
    assert proc.poll() is not None
    third = viz.Scene(robot6, tasks6, viewer=None)
    try:
        assert third.vis.window.server_proc is not proc and third.vis.window.server_proc.poll() is None
    finally:
        third.close()


# --------------------------------------------------------------------------- what is drawn, and where
def test_arm_is_drawn_from_its_visual_model_where_pinocchio_places_it(robot6, tasks6):
    """Every geometry of ``robot.visual_model`` is drawn, in the robot's colour, with its coal mesh's
    vertices; posed at home and at a random configuration, each drawn vertex lies where Pinocchio's
    geometry placement puts the mesh's vertex."""
    data, vdata = robot6.model.createData(), robot6.visual_model.createData()
    rng = np.random.default_rng(3)
    for q in (robot6.home, rng.uniform(-np.pi, np.pi, robot6.dof)):
        scene = viz.Scene(robot6, tasks6, viewer=False)
        scene.display(q)
        cmds = _commands(scene)
        objects = _objects(cmds)
        pin.updateGeometryPlacements(robot6.model, data, robot6.visual_model, vdata, q)
        assert robot6.visual_model.ngeoms == 7
        for k, g in enumerate(robot6.visual_model.geometryObjects):
            joint = "base" if g.parentJoint == 0 else robot6.model.names[g.parentJoint]
            path = f"/meshcat/robot/{joint}/{g.name}"
            assert objects[path]["materials"][0]["color"] == viz.ROBOT_COLOR
            drawn = _apply(_base_pose(cmds, path), _vertices(objects[path]).astype(float))
            expected = _apply(vdata.oMg[k].homogeneous, np.asarray(g.geometry.vertices()))
            assert drawn.shape == expected.shape
            assert np.abs(drawn - expected).max() < 1e-5


def test_scaled_mesh_is_drawn_at_its_scale_once(robot6, tasks6):
    """A visual mesh loaded at scale 2 is drawn twice the size of the mesh file (read by trimesh), not four
    times: coal's triangles already carry the scale."""
    stl = (
        example_robot_data_share()
        / "example-robot-data/robots/ur_description/meshes/ur5/collision"
        / "wrist3.stl"
    )
    mesh = coal.MeshLoader().load(str(stl), np.full(3, 2.0))
    frame = robot6.model.frames[robot6.tool_frame].parentFrame
    g = pin.GeometryObject("scaled", 6, frame, pin.SE3.Identity(), mesh, str(stl), np.full(3, 2.0))
    vmodel = pin.GeometryModel()
    vmodel.addGeometryObject(g)
    robot = replace(robot6)
    robot.__dict__["visual_model"] = vmodel  # the visual model is a cached property: set it before first use
    scene = viz.Scene(robot, tasks6, viewer=False)
    cmds = _commands(scene)
    path = f"/meshcat/robot/{robot6.model.names[6]}/scaled"
    data, vdata = robot6.model.createData(), vmodel.createData()
    pin.updateGeometryPlacements(robot6.model, data, vmodel, vdata, robot6.home)
    to_mesh = np.linalg.inv(vdata.oMg[0].homogeneous) @ _base_pose(cmds, path)
    drawn = _apply(to_mesh, _vertices(_objects(cmds)[path]).astype(float))  # in the mesh file's frame
    file = trimesh.load(stl, force="mesh")
    assert np.ptp(drawn, axis=0) == pytest.approx(2 * file.extents, rel=1e-4)
    assert drawn.min(axis=0) == pytest.approx(2 * file.bounds[0], abs=1e-5)


def box_ball_tool() -> Tool:
    """A tool of a box on the flange and a ball at the TCP instead of the drill's cylinders."""
    tcp = translation((0.12, 0.0, 0.05))
    return Tool(
        "box_ball",
        tcp,
        (
            Shape("box", ShapeKind.BOX, (0.04, 0.05, 0.06), translation((0.0, 0.0, 0.03))),
            Shape("ball", ShapeKind.SPHERE, (0.02,), tcp),
        ),
    )


def _mesh_obstacles():
    """(name, coal geometry, pose) of a BVH mesh, its convex hull and a capsule."""
    ico = trimesh.creation.icosphere(1, 0.05)
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(ico.faces), len(ico.vertices))
    bvh.addVertices(np.asarray(ico.vertices, float))
    bvh.addTriangles(np.asarray(ico.faces, int))
    bvh.endModel()
    hull = coal.Convex.convexHull([np.asarray(v, float) for v in ico.vertices], True, "Qt")
    R = pin.rpy.rpyToMatrix(0.3, -0.5, 1.1)
    poses = [pin.SE3(R, np.array(p)) for p in ((0.2, 0.6, 0.3), (-0.3, 0.6, 0.3), (0.0, -0.7, 0.4))]
    return [
        ("obstacle:bracket", bvh, poses[0]),
        ("obstacle:hull", hull, poses[1]),
        ("obstacle:post", coal.Capsule(0.03, 0.2), poses[2]),
    ]


def test_tool_shapes_and_mesh_obstacles_are_drawn_from_their_coal_geometries(tasks6):
    """A box/sphere tool and mesh, convex-hull and capsule obstacles appear in the page with nothing drawn
    for them specially: each box corner, sphere pole, capsule cap and mesh vertex lies on the coal shape
    where Pinocchio places it (checked in the shape's own frame, so meshcat's axis conventions are tested)."""
    robot = load_robot("ur5", default_scene(tasks6), tool=box_ball_tool())
    cmodel = robot.collision_model.copy()
    for name, geom, pose in _mesh_obstacles():
        cmodel.addGeometryObject(pin.GeometryObject(name, 0, 0, pose, geom))
    robot = replace(robot, collision_model=cmodel)
    cmds = _commands(viz.Scene(robot, tasks6, viewer=False))
    objects = _objects(cmds)
    data, cdata = robot.model.createData(), cmodel.createData()
    pin.updateGeometryPlacements(robot.model, data, cmodel, cdata, robot.home)
    where = {g.name: (g, cdata.oMg[k].homogeneous) for k, g in enumerate(cmodel.geometryObjects)}
    wrist = robot.model.names[robot.model.njoints - 1]

    def local(path, name, points):  # points of the drawn object at ``path``, in geometry ``name``'s frame
        g, oMg = where[name]
        return g, _apply(np.linalg.inv(oMg) @ _base_pose(cmds, path), points)

    box = objects[f"/meshcat/robot/{wrist}/tool:box"]["geometries"][0]
    assert box["type"] == "BoxGeometry"
    half = np.array([box["width"], box["height"], box["depth"]]) / 2
    corners = np.array(np.meshgrid(*[[-1, 1]] * 3)).reshape(3, -1).T * half
    g, P = local(f"/meshcat/robot/{wrist}/tool:box", "tool:box", corners)
    assert np.allclose(np.abs(P), g.geometry.halfSide, atol=1e-9)

    ball = objects[f"/meshcat/robot/{wrist}/tool:ball"]["geometries"][0]
    assert ball["type"] == "SphereGeometry"
    poles = np.vstack([np.eye(3), -np.eye(3)]) * ball["radius"]
    g, P = local(f"/meshcat/robot/{wrist}/tool:ball", "tool:ball", poles)
    assert np.allclose(np.linalg.norm(P, axis=1), g.geometry.radius, atol=1e-9)
    assert np.allclose(where["tool:ball"][1][:3, 3], robot.tool_pose(robot.home)[:3, 3], atol=1e-9)

    for name in ("bracket", "hull", "post"):
        path = f"/meshcat/obstacles/{name}"
        V = _vertices(objects[path]).astype(float)
        g, P = local(path, f"obstacle:{name}", V)
        shape = g.geometry
        if name == "bracket":
            assert np.abs(P - np.asarray(shape.vertices())).max() < 1e-6
        elif name == "hull":
            assert np.abs(P - np.asarray(shape.points())).max() < 1e-6
        else:  # every vertex on the capsule: distance radius from its axis segment, both caps reached
            z = np.clip(P[:, 2], -shape.halfLength, shape.halfLength)
            off_axis = np.linalg.norm(P - np.column_stack([np.zeros_like(z), np.zeros_like(z), z]), axis=1)
            assert np.allclose(off_axis, shape.radius, atol=1e-6)
            assert P[:, 2].max() == pytest.approx(shape.halfLength + shape.radius, abs=1e-6)
            assert P[:, 2].min() == pytest.approx(-shape.halfLength - shape.radius, abs=1e-6)


@pytest.mark.parametrize("name", ["ur5", "panda", "denso_vs060_openrave"])
def test_meshes_drawn_from_their_files_are_pinocchio_s(name):
    """Every mesh of the arm's collision and visual models (and the tool's) is drawn with the vertices and
    triangles Pinocchio's loadMesh reads from its coal BVH, most of them from the mesh's file arrays."""
    from pinocchio.visualize.meshcat_visualizer import loadMesh

    robot = load_robot(name)
    meshes = [
        g
        for model in (robot.collision_model, robot.visual_model)
        for g in model.geometryObjects
        if isinstance(g.geometry, coal.BVHModelBase) and g.geometry.num_vertices > 0
    ]
    from_files = [g for g in meshes if viz._mesh_from_its_file(g) is not None]
    assert len(from_files) >= len(meshes) / 2
    for g in meshes:
        ours, theirs = viz.meshcat_object(g), loadMesh(g.geometry)
        assert ours.vertices.dtype == theirs.vertices.dtype and ours.faces.dtype == theirs.faces.dtype
        assert np.array_equal(ours.vertices, theirs.vertices) and np.array_equal(ours.faces, theirs.faces), (
            g.name
        )


def test_the_drill_is_drawn_along_its_axis(robot6, tasks6):
    """The drill's cylinders (meshcat cylinders run along y, coal's along z) end up with their rims on the
    coal cylinders: every rim point is a radius off the axis and half a length along it."""
    cmds = _commands(viz.Scene(robot6, tasks6, viewer=False))
    objects = _objects(cmds)
    data, cdata = robot6.model.createData(), robot6.collision_model.createData()
    pin.updateGeometryPlacements(robot6.model, data, robot6.collision_model, cdata, robot6.home)
    wrist = robot6.model.names[robot6.model.njoints - 1]
    names = [g.name for g in robot6.collision_model.geometryObjects]
    for name in ("tool:mount", "tool:body", "tool:bit"):
        path = f"/meshcat/robot/{wrist}/{name}"
        cyl = objects[path]["geometries"][0]
        assert cyl["type"] == "CylinderGeometry"
        a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
        r, h = cyl["radiusTop"], cyl["height"] / 2
        rim = np.vstack(
            [np.column_stack([r * np.cos(a), np.full_like(a, s * h), r * np.sin(a)]) for s in (-1, 1)]
        )
        k = names.index(name)
        P = _apply(np.linalg.inv(cdata.oMg[k].homogeneous) @ _base_pose(cmds, path), rim)
        shape = robot6.collision_model.geometryObjects[k].geometry
        assert np.allclose(np.hypot(P[:, 0], P[:, 1]), shape.radius, atol=1e-9)
        assert np.allclose(np.abs(P[:, 2]), shape.halfLength, atol=1e-9)


def test_an_undrawable_geometry_is_left_out_with_a_warning(robot6, tasks6):
    """A shape meshcat cannot draw (a half-space) is named in a warning and left out; the rest is drawn."""
    cmodel = robot6.collision_model.copy()
    cmodel.addGeometryObject(
        pin.GeometryObject(
            "obstacle:wall", 0, 0, pin.SE3.Identity(), coal.Halfspace(np.array([0.0, 1.0, 0.0]), -1.0)
        )
    )
    with pytest.warns(UserWarning, match="'obstacle:wall' .*Halfspace"):
        scene = viz.Scene(replace(robot6, collision_model=cmodel), tasks6, viewer=False)
    paths = set(_objects(_commands(scene)))
    assert "/meshcat/obstacles/wall" not in paths and "/meshcat/obstacles/panel" in paths


def test_camera_looks_from_eye_at_target(robot6, tasks6, solution6, tmp_path):
    """The page shifts the scene so that the target is meshcat's orbit centre and puts the camera at the eye
    (meshcat's camera node is y-up, turned +90° about x into the z-up world); write_html passes it on."""
    camera = viz.Camera(eye=(0.1, -1.3, 0.8), target=(0.4, 0.05, 0.3), fov=35.0)
    Rx = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    for cmds in (
        _commands(viz.Scene(robot6, tasks6, viewer=False, camera=camera)),
        viz.page_commands(
            viz.write_html(solution6, robot6, tasks6, tmp_path / "c.html", camera=camera).read_text()
        ),
    ):
        shift = [c for c in cmds if c["type"] == "set_transform" and c["path"] == "/meshcat"][-1]
        target = -_matrix(shift["matrix"])[:3, 3]
        props = {
            c["property"]: c["value"]
            for c in cmds
            if c["type"] == "set_property" and c["path"] == "/Cameras/default/rotated/<object>"
        }
        assert np.allclose(target, camera.target)
        assert np.allclose(Rx @ np.asarray(props["position"]) + target, camera.eye)
        assert props["fov"] == 35.0


def test_bad_input_names_the_problem(solution6, robot6, tasks6, panel):
    """A solution for other tasks, of the wrong robot size, or a bad camera is refused with an InputError
    naming the field."""
    other = panel.first(FIRST + 2)
    with pytest.raises(InputError, match="solution.order misses targets"):
        viz.write_html(solution6, robot6, other, "/nonexistent/never.html")
    foreign = replace(solution6, order=solution6.order + 100)
    with pytest.raises(InputError, match="solution.order visits targets"):
        viz.show(foreign, robot6, tasks6, viewer=False)
    short = replace(solution6, configurations=solution6.configurations[:, :5])
    with pytest.raises(InputError, match="solution.configurations"):
        viz.Scene(robot6, tasks6, viewer=False).draw(short)
    with pytest.raises(InputError, match="configuration q"):
        viz.Scene(robot6, tasks6, viewer=False).display(np.zeros(5))
    with pytest.raises(InputError, match="camera eye must be 3 finite"):
        viz.Camera(eye=(0.0, np.nan, 1.0))
    with pytest.raises(InputError, match="camera eye and target coincide"):
        viz.Camera(eye=(0.4, 0.0, 0.4), target=(0.4, 0.0, 0.4))
    with pytest.raises(InputError, match="camera fov"):
        viz.Camera(fov=180)
    with pytest.raises(InputError, match="camera must be a robotsp.viz.Camera"):
        viz.Scene(robot6, tasks6, viewer=False, camera=(0, 0, 1))


# --------------------------------------------------------------------------- screenshot and robotsp viz
def test_screenshot_without_chromium_says_how_to_install(tmp_path, monkeypatch):
    """With no browser on PATH, screenshot raises a RobotspError telling how to install one; a missing page
    is an InputError naming it."""
    page = tmp_path / "p.html"
    page.write_text("<html></html>")
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(RobotspError, match=r"no Chromium found.*make chromium"):
        screenshot(page, tmp_path / "p.png")
    with pytest.raises(InputError, match="html_path .*missing.html"):
        screenshot(tmp_path / "missing.html", tmp_path / "p.png", chromium=sys.executable)


def _run_viz(*args):
    return run_cli("viz", *args)


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A 4-hole solution of the default cell saved by robotsp solve: (solution JSON, trajectory CSV)."""
    d = tmp_path_factory.mktemp("saved")
    sol, traj = d / "s.json", d / "s.csv"
    assert main(["solve", "--first", "4", "--out", str(sol), "--trajectory", str(traj), "--quiet"]) == 0
    return sol, traj


@pytest.mark.parametrize(
    "args, message",
    [
        (["--fps", "-1"], "--fps must be > 0"),
        (["--at", "2"], "--at (fraction of the animation) must be <= 1"),
        (["--robot", "ur5"], "robot is 'denso_vs060_openrave' but the cell's robot has 'ur5'"),
        (["--trajectory", "missing.csv"], "missing.csv"),
        (["--robot", "ur7"], "unknown robot 'ur7'"),
    ],
)
def test_cli_viz_bad_input_is_one_line_and_exit_2(saved, tmp_path, args, message):
    """robotsp viz with a bad option or a solution of another robot ends with exit 2 and one line on stderr
    naming it, no traceback, nothing written."""
    r = _run_viz(str(saved[0]), "--html", str(tmp_path / "t.html"), *args)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "t.html").exists()
    r = _run_viz(str(tmp_path / "none.json"), "--html")
    assert r.returncode == 2 and "does not exist" in r.stderr


def test_cli_viz_draws_the_saved_solution_and_its_trajectory(saved, tmp_path):
    """robotsp viz SOLUTION.json --trajectory CSV --html writes, next to the solution unless given a file, a
    titled page with a legend whose animation lasts the saved execution time and whose holes are coloured by
    the saved order (no solving: the page is the one viz.page draws of the solution loaded back)."""
    import json
    import shutil

    sol_file = shutil.copy(saved[0], tmp_path / "mine.json")
    r = _run_viz(str(sol_file), "--trajectory", str(saved[1]), "--html")
    assert r.returncode == 0, r.stderr
    html = (tmp_path / "mine.html").read_text()
    d = json.loads(saved[0].read_text())
    assert abs(_duration(_animation(html)) - d["execution_time"]) < 1e-3
    assert "<title>RoboTSP solution: robotsp, 4 targets, denso_vs060_openrave</title>" in html
    assert 'id="robotsp-legend"' in html and "task-space tour" in html and "planned trajectories" in html
    r = _run_viz(str(sol_file), "--html", str(tmp_path / "stand_in.html"))
    assert r.returncode == 0 and "stand-in motion" in (tmp_path / "stand_in.html").read_text()
    r = _run_viz(str(sol_file))
    assert r.returncode == 2 and "--html" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_cli_viz_without_chromium_writes_the_page_then_fails_in_one_line(saved, tmp_path):
    """robotsp viz --png with no browser on PATH writes the page, then exits 1 (an output could not be made)
    with one line saying how to install Chromium."""
    env = {"PATH": str(tmp_path), "HOME": str(tmp_path)}
    html, png = tmp_path / "t.html", tmp_path / "t.png"
    r = run_cli_process("viz", str(saved[0]), "--html", str(html), "--png", str(png), env=env)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith("robotsp: error: no Chromium found")
    assert "make chromium" in r.stderr and html.is_file() and not png.exists()


def test_resample_interpolates_each_joint(solution6):
    """resample gives samples dt apart to the end, each joint the linear interpolation of the samples (numpy's
    interp as the reference at every sample), and the leg of the sample at or after each time."""
    t, Q, leg = solution6.sample(0.01)
    ts, Qs, legs = viz.resample(t, Q, leg, 1 / 7)
    assert ts[0] == 0 and ts[-1] == t[-1] and np.all(np.diff(ts) <= 1 / 7 + 1e-12)
    k = len(ts) // 2
    j = np.searchsorted(t, ts[k])
    w = (ts[k] - t[j - 1]) / (t[j] - t[j - 1])
    assert np.allclose(Qs[k], (1 - w) * Q[j - 1] + w * Q[j])
    assert legs[k] == leg[j]


@pytest.mark.parametrize("offset", [(0.0, 0.0, 0.0), (0.15, -0.3, 0.2)])
def test_fitted_camera_sees_the_robot_and_every_target(panel, offset):
    """The fitted view holds every target and every joint of the arm at home within its vertical field of view
    (the angle of each point off the view axis, computed here from the eye and target), for a panel moved
    about the cell."""
    tasks = panel.moved(offset)
    robot = load_robot("ur5", default_scene(tasks))
    cam = viz.fitted_camera(robot, tasks)
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, robot.home)
    pts = np.vstack([tasks.positions, [data.oMi[j].translation for j in range(robot.model.njoints)]])
    axis = np.subtract(cam.target, cam.eye)
    rays = pts - cam.eye
    off = np.degrees(np.arccos(rays @ axis / np.linalg.norm(rays, axis=1) / np.linalg.norm(axis)))
    assert off.max() < cam.fov / 2
    assert off.max() > 0.5 * cam.fov / 2  # fitted, not far away


def _hue_pixels(rgb: np.ndarray, color, hue_tol: float = 0.03, min_sat: float = 0.6) -> int:
    """How many pixels share ``color``'s hue (shading changes brightness, not hue) and are saturated."""
    target = rgb_to_hsv(np.asarray(color, float))
    hsv = rgb_to_hsv(rgb)
    dh = np.abs(hsv[..., 0] - target[0])
    dh = np.minimum(dh, 1 - dh)
    return int(np.count_nonzero((dh < hue_tol) & (hsv[..., 1] > min_sat) & (hsv[..., 2] > 0.15)))


def test_page_renders_in_headless_chromium(chromium, saved, tmp_path):
    """``robotsp viz SOLUTION.json --html --png`` writes a page that Chromium (found on PATH) renders offline:
    the still shows the scene (not blank), the robot's orange, the first and last visit colours of the holes,
    and the legend's box (top left, white)."""
    html, png = tmp_path / "tour.html", tmp_path / "tour.png"
    args = ["viz", str(saved[0]), "--trajectory", str(saved[1]), "--html", str(html), "--png", str(png)]
    assert main(args) == 0
    img = matplotlib.image.imread(png)[..., :3]
    assert img.shape[:2] == (800, 1280)
    not_background = np.any(np.abs(img - np.asarray(viz.BACKGROUND)) > 0.05, axis=-1)
    assert not_background.mean() > 0.2
    robot = np.array([(viz.ROBOT_COLOR >> s) & 255 for s in (16, 8, 0)]) / 255
    assert _hue_pixels(img, robot) > 0.01 * not_background.size
    cmap = matplotlib.colormaps["viridis"]
    assert _hue_pixels(img, cmap(1.0)[:3], min_sat=0.7) >= 4
    assert _hue_pixels(img, cmap(0.0)[:3], min_sat=0.7) >= 4
    assert _hue_pixels(img[:200, :500], robot) > 20  # the legend's orange swatch
