"""Meshcat view of a robot in its cell with the targets: the arm (its visual meshes), its tool and the
obstacles (drawn from their coal geometries: boxes, spheres, cylinders, capsules, meshes, convex hulls), every
hole coloured by visit order, the task-space tour, the tool tip's path and the motion animated in real time.

Live (a meshcat server, inline in Jupyter or on localhost), or as one self-contained static HTML page that
opens offline (``write_html``; ``robotsp.screenshot`` takes a still of it)."""

from __future__ import annotations

import contextlib
import io
import re
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import coal
import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import umsgpack
from meshcat.animation import Animation, AnimationClip, AnimationTrack

from .errors import InputError, RobotspError
from .meshcat_offline import offline_visualizer
from .planning import polyline_samples
from .robot_model import OBSTACLE_PREFIX, TOOL_PREFIX, body_name
from .shapes import mesh_arrays
from .transforms import translation

ROBOT_COLOR = 0xFF7F0E  # the arm: a saturated orange found nowhere else in the scene (for screenshot tests)
TOOL_COLOR = 0x303030
BIT_COLOR = 0xB0B0B0  # tool shapes named "*_bit"
PANEL_COLOR = 0xA9BCD0
FLOOR_COLOR = 0xD0D0D0
OBSTACLE_COLOR = 0x8899AA  # any other obstacle, drawn translucent
TOUR_COLOR = 0x202020
TRACE_COLOR = 0xD62728
UNVISITED = (0.6, 0.6, 0.6)
BACKGROUND = (1.0, 1.0, 1.0)
MARKER_RADIUS = 0.007
STAND_IN_SPEED = 0.5  # the stand-in motion moves at this fraction of the velocity limits


# --------------------------------------------------------------------------- data for the scene
def check(solution, robot, tasks) -> None:
    """Raise InputError unless ``solution`` solves ``tasks`` for ``robot``: every visited target is one of
    ``tasks``, each task is visited once or skipped, and the configurations have the robot's joints."""
    idx = np.asarray(tasks.indices, int)
    order = np.asarray(solution.order, int)
    foreign = np.setdiff1d(order, idx)
    if len(foreign):
        raise InputError(
            f"solution.order visits targets {foreign[:10].tolist()} that are not in the tasks "
            f"(a solution for other tasks?)"
        )
    if len(np.unique(order)) != len(order):
        raise InputError("solution.order visits a target more than once")
    missing = np.setdiff1d(idx, np.concatenate([order, np.asarray(solution.skipped, int)]))
    if solution.solved and len(missing):
        raise InputError(
            f"solution.order misses targets {missing[:10].tolist()} of the tasks "
            f"(a solution for other tasks?)"
        )
    Q = np.asarray(solution.configurations)
    if Q.shape != (len(order), robot.dof) or np.asarray(solution.home).shape != (robot.dof,):
        raise InputError(
            f"solution.configurations has shape {Q.shape}: expected ({len(order)}, {robot.dof}) "
            f"for robot {robot.name!r}"
        )


def marker_colors(solution, tasks, cmap: str = "viridis") -> np.ndarray:
    """(n, 3) RGB in [0, 1] per target row: the colormap from first to last visited, grey if not visited."""
    import matplotlib

    colors = np.tile(UNVISITED, (len(tasks), 1))
    rows = _rows(solution, tasks)
    if len(rows):
        s = np.arange(len(rows)) / max(len(rows) - 1, 1)
        colors[rows] = matplotlib.colormaps[cmap](s)[:, :3]
    return colors


def tour_points(solution, robot, tasks) -> np.ndarray:
    """(m + 2, 3) the task-space tour: home's tool position, the visited tool positions in order, home."""
    home = robot.tool_pose(solution.home)[:3, 3]
    return np.vstack([home, tasks.tool_positions[_rows(solution, tasks)], home])


def _rows(solution, tasks) -> np.ndarray:
    """Rows of ``tasks`` of the visited targets, in visit order (``order`` holds task-file indices)."""
    row_of = {int(i): r for r, i in enumerate(tasks.indices)}
    return np.array([row_of[int(i)] for i in solution.order], dtype=int)


def motion(solution, robot, dt: float = 1 / 30):
    """(t, Q, leg) of the solution's motion: Step 3's trajectories when complete, else the stand-in."""
    if not dt > 0:
        raise InputError(f"frame step dt must be positive, got {dt}")
    if solution.complete:
        return solution.sample(dt)
    return stand_in_motion(solution, robot, dt)


def resample(t, Q, leg, dt: float):
    """A sampled trajectory (t, Q, leg) at times 0, dt, 2·dt, … up to its end (the end included), each joint
    interpolated linearly: what the animation plays of a trajectory read back from its file."""
    t, Q, leg = np.asarray(t, float), np.asarray(Q, float), np.asarray(leg, int)
    n = int(np.floor(t[-1] / dt + 1e-9))
    ts = np.unique(np.append(dt * np.arange(n + 1), t[-1]))
    Qs = np.column_stack([np.interp(ts, t, Q[:, j]) for j in range(Q.shape[1])])
    return ts, Qs, leg[np.clip(np.searchsorted(t, ts), 0, len(t) - 1)]


def stand_in_motion(solution, robot, dt: float = 1 / 30, speed: float = STAND_IN_SPEED):
    """Linear joint interpolation along ``solution.path``, each leg at ``speed`` × the velocity limits
    (what the viewer animates until Step 3's trajectories exist); same (t, Q, leg) as ``Solution.sample``."""
    P = solution.path
    dq = np.abs(np.diff(P, axis=0))
    durations = np.maximum((dq / (speed * np.asarray(robot.velocity))).max(axis=1), dt)
    starts = np.concatenate([[0.0], np.cumsum(durations)])
    steps = np.ceil(durations / dt - 1e-9).astype(int)  # samples per leg, as Solution.sample: <= dt apart
    segment, fraction = polyline_samples(steps)
    leg = np.concatenate([[0], segment])
    s = np.concatenate([[0.0], fraction])[:, None]  # leg progress in (0, 1], each leg ends exactly
    t = starts[leg] + s[:, 0] * durations[leg]
    return t, P[leg] + s * (P[leg + 1] - P[leg]), leg


# --------------------------------------------------------------------------- camera
@dataclass(frozen=True)
class Camera:
    """Where the view looks from: the camera at ``eye`` looking at ``target`` (both in the world frame of the
    scene, metres), ``fov`` the vertical field of view in degrees."""

    eye: tuple = (-0.5, -1.2, 0.3)
    target: tuple = (0.38, 0.0, 0.42)
    fov: float = 40.0

    def __post_init__(self):
        for name in ("eye", "target"):
            v = np.asarray(getattr(self, name), float)
            if v.shape != (3,) or not np.isfinite(v).all():
                raise InputError(
                    f"camera {name} must be 3 finite numbers (x, y, z), got {getattr(self, name)!r}"
                )
            object.__setattr__(self, name, tuple(float(x) for x in v))
        if np.allclose(self.eye, self.target):
            raise InputError("camera eye and target coincide: the camera must look from somewhere")
        if not 0 < float(self.fov) < 180:
            raise InputError(f"camera fov must be in (0, 180) degrees, got {self.fov!r}")


DEFAULT_CAMERA = Camera()  # a fixed view; the scenes of robotsp fit their own to the cell (fitted_camera)
FIT_MARGIN = 1.1  # the fitted view leaves this much room around the robot and the targets


def fitted_camera(robot, tasks, Q=None, fov: float = 40.0) -> Camera:
    """A view of the robot's joints (at home and at configurations ``Q``) and every target, whole in the
    frame: it looks at their bounding sphere's centre, from the side the tool comes from and off to one
    side of it, far enough for the sphere to fill the vertical field of view ``fov`` (degrees)."""
    Qs = np.vstack([robot.home, *([] if Q is None else [np.atleast_2d(Q)])])
    pts = np.vstack([tasks.tool_positions, tasks.positions, *(_joint_origins(robot, q) for q in Qs)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (lo + hi) / 2
    radius = max(float(np.linalg.norm(pts - centre, axis=1).max()), 0.05)
    d = np.asarray(tasks.directions, float).mean(axis=0)
    d = np.array([d[0], d[1], 0.0])
    d = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-6 else np.array([1.0, 0.0, 0.0])
    side = np.cross([0.0, 0.0, 1.0], d)
    view = 0.6 * d + 0.8 * side  # looking along the drilling direction, from the robot's right
    dist = FIT_MARGIN * radius / np.sin(np.radians(fov) / 2)
    return Camera(eye=tuple(centre - dist * view), target=tuple(centre), fov=fov)


def _joint_origins(robot, q) -> np.ndarray:
    """(njoints, 3) the world position of every joint of ``robot`` at configuration q."""
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, np.asarray(q, float))
    return np.array([data.oMi[j].translation for j in range(robot.model.njoints)])


# --------------------------------------------------------------------------- drawing coal geometries
def meshcat_object(geometry: pin.GeometryObject):
    """The meshcat geometry (or point cloud object) drawing ``geometry``'s coal shape in its own frame, or
    None (with a warning) when meshcat cannot draw it.

    Primitives (box, sphere, cylinder, capsule, cone, convex) and BVH meshes go through Pinocchio's meshcat
    loaders; a mesh is drawn from its coal triangles (already scaled), what the collision checks see."""
    from pinocchio.visualize.meshcat_visualizer import loadMesh, loadPrimitive

    shape = geometry.geometry
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # loadPrimitive's own warning lacks the reason; ours below names it
        if isinstance(shape, coal.ShapeBase):
            obj = loadPrimitive(geometry)
        elif isinstance(shape, coal.BVHModelBase) and shape.num_vertices > 0:
            obj = _mesh_from_its_file(geometry) or loadMesh(shape)
        else:
            obj = None
    if obj is None:
        warnings.warn(
            f"geometry {geometry.name!r} ({type(shape).__name__}) cannot be drawn in meshcat; "
            f"it is left out of the view",
            stacklevel=2,
        )
    return obj


def _mesh_from_its_file(geometry: pin.GeometryObject) -> mg.TriangularMeshGeometry | None:
    """The meshcat mesh of a BVH built from its mesh file (a link's, read by ``shapes.mesh_arrays``), from
    those arrays: what Pinocchio's ``loadMesh`` draws, without its loop over every triangle. None when the
    BVH's vertices are not the file's (a piece of a split mesh, a mesh built otherwise)."""
    shape = geometry.geometry
    if not geometry.meshPath or not Path(geometry.meshPath).is_file():
        return None
    vertices, faces = mesh_arrays(geometry.meshPath, np.asarray(geometry.meshScale))
    if len(faces) != shape.num_tris or len(faces) == 0 or not np.array_equal(vertices, shape.vertices()):
        return None
    return mg.TriangularMeshGeometry(vertices.astype(np.float32), np.asarray(faces, dtype=int))


def _set_object(node, obj, material) -> None:
    if isinstance(obj, mg.Object):  # a mesh without triangles comes as a ready point cloud
        node.set_object(obj)
    else:
        node.set_object(obj, material)


def _phong(color, **kw):
    return mg.MeshPhongMaterial(color=color, **kw)


def _hex(rgb) -> int:
    r, g, b = (round(255 * float(c)) for c in rgb[:3])
    return (r << 16) | (g << 8) | b


def tool_geometries(robot) -> list[pin.GeometryObject]:
    """The tool's collision geometries (it has no visual model: its collision shapes are its drawing)."""
    return [g for g in robot.collision_model.geometryObjects if g.name.startswith(TOOL_PREFIX)]


def obstacle_geometries(robot) -> list[pin.GeometryObject]:
    """The scene's collision geometries: those on the universe joint named ``obstacle:<name>``."""
    return [
        g
        for g in robot.collision_model.geometryObjects
        if g.parentJoint == 0 and g.name.startswith(OBSTACLE_PREFIX)
    ]


# --------------------------------------------------------------------------- the scene
_SERVER: list = []  # the meshcat Visualizer whose server this process started, while it runs


def shared_visualizer() -> meshcat.Visualizer:
    """The meshcat server this process started, while it is running, else a new one: a notebook cell run
    again redraws in the same viewer instead of leaving another server process behind."""
    for vis in _SERVER:
        proc = getattr(vis.window, "server_proc", None)
        if proc is not None and proc.poll() is None:
            return vis
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its URL; callers decide where
        vis = meshcat.Visualizer()
    _SERVER[:] = [vis]
    return vis


class Scene:
    """The meshcat scene of a robot in its workcell with the targets: build it once, then draw a solution,
    pose the robot (``display``), play the motion (``play``) or export it (``static_html``).

    ``viewer``: a ``meshcat.Visualizer`` to draw into, None (or True) to start a meshcat server, or False for
    no viewer (headless: commands are recorded in-process, for the static export only). ``camera``: the view
    (fitted to the robot and the targets when None: ``fitted_camera``).

    Each moving joint is one node (``robot/<joint>``) holding its bodies' geometries at their fixed
    placements, so posing or animating the arm moves one node per joint."""

    def __init__(self, robot, tasks, viewer=None, *, camera: Camera | None = None):
        self.robot, self.tasks = robot, tasks
        self.animation = None  # the last meshcat Animation sent by ``play``
        if viewer is False:
            self.vis = offline_visualizer()
        elif viewer is None or viewer is True:
            self.vis = shared_visualizer()
        else:
            self.vis = viewer
        self.live = viewer is not False
        self._data = robot.model.createData()
        self._joints = [robot.model.names[j] for j in range(1, robot.model.njoints)]
        self._build(fitted_camera(robot, tasks) if camera is None else camera)

    @property
    def url(self) -> str | None:
        """The meshcat server's page (None when headless)."""
        return self.vis.url() if self.live else None

    def _build(self, camera: Camera):
        v = self.vis
        v.delete()
        v["/Grid"].set_property("visible", False)
        v["/Axes"].set_property("visible", False)
        v["/Background"].set_property("top_color", list(BACKGROUND))
        v["/Background"].set_property("bottom_color", list(BACKGROUND))
        self.set_camera(camera)
        named = {"floor": (FLOOR_COLOR, 1.0), "panel": (PANEL_COLOR, 1.0)}
        for g in obstacle_geometries(self.robot):
            name = g.name[len(OBSTACLE_PREFIX) :]
            color, opacity = named.get(body_name(name), (OBSTACLE_COLOR, 0.6))
            self._draw(v["obstacles"][name], g, _phong(color, opacity=opacity))
        for g in self.robot.visual_model.geometryObjects:
            self._draw(v["robot"][self._node(g.parentJoint)][g.name], g, _phong(ROBOT_COLOR, shininess=40))
        for g in tool_geometries(self.robot):
            color = BIT_COLOR if g.name.endswith("_bit") else TOOL_COLOR
            self._draw(v["robot"][self._node(g.parentJoint)][g.name], g, _phong(color))
        for k, p in enumerate(self.tasks.positions):
            v["holes"][f"{k:03d}"].set_object(mg.Sphere(MARKER_RADIUS), _phong(_hex(UNVISITED)))
            v["holes"][f"{k:03d}"].set_transform(translation(p))
        self.display(self.robot.home)

    @staticmethod
    def _draw(node, geometry: pin.GeometryObject, material) -> None:
        obj = meshcat_object(geometry)
        if obj is not None:
            _set_object(node, obj, material)
            node.set_transform(geometry.placement.homogeneous)

    def _node(self, joint: int) -> str:
        return "base" if joint == 0 else self._joints[joint - 1]

    def set_camera(self, camera: Camera = DEFAULT_CAMERA):
        """Look at ``camera.target`` from ``camera.eye``. Meshcat's camera always orbits the world origin, so
        the whole scene is shifted to put the target there."""
        if not isinstance(camera, Camera):
            raise InputError(f"camera must be a robotsp.viz.Camera, got {type(camera).__name__}")
        target = np.asarray(camera.target)
        ox, oy, oz = np.asarray(camera.eye) - target
        self.vis.set_transform(translation(-target))
        cam = self.vis["/Cameras/default/rotated/<object>"]
        cam.set_property("position", [ox, oz, -oy])  # the camera's frame is y-up
        cam.set_property("fov", float(camera.fov))

    def close(self) -> None:
        """Stop this scene's meshcat server, if it started one (it also stops when the process exits)."""
        proc = getattr(self.vis.window, "server_proc", None)
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait()

    def draw(self, solution):
        """Colour the holes by visit order and draw the task-space tour through the tool positions."""
        check(solution, self.robot, self.tasks)
        for k, c in enumerate(marker_colors(solution, self.tasks)):
            self.vis["holes"][f"{k:03d}"].set_object(mg.Sphere(MARKER_RADIUS), _phong(_hex(c)))
        pts = tour_points(solution, self.robot, self.tasks)
        self.vis["tour"].set_object(
            mg.Line(mg.PointsGeometry(pts.T.astype(np.float32)), mg.LineBasicMaterial(color=TOUR_COLOR))
        )

    def _joint_placements(self, Q) -> np.ndarray:
        """(N, njoints-1, 4, 4) world placement of each moving joint for configurations Q."""
        m, d = self.robot.model, self._data
        out = np.empty((len(Q), m.njoints - 1, 4, 4))
        for i, q in enumerate(Q):
            pin.forwardKinematics(m, d, np.asarray(q, float))
            for j in range(1, m.njoints):
                out[i, j - 1] = d.oMi[j].homogeneous
        return out

    def display(self, q):
        """Pose the robot at configuration q (a playing animation overrides this: ``stop`` it first)."""
        q = np.asarray(q, float)
        if q.shape != (self.robot.dof,):
            raise InputError(f"configuration q has shape {q.shape}: expected ({self.robot.dof},)")
        for name, T in zip(self._joints, self._joint_placements([q])[0]):
            self.vis["robot"][name].set_transform(T)

    def step_through(self, Q, pause: float = 0.5) -> int:
        """Pose the robot at each configuration of Q in turn, ``pause`` seconds apart when the viewer is live
        (no waiting headless); returns how many were shown."""
        Q = np.atleast_2d(np.asarray(Q, float))
        for k, q in enumerate(Q):
            self.display(q)
            if self.live and k < len(Q) - 1:
                time.sleep(pause)
        return len(Q)

    def play(self, solution, *, fps: float = 30.0, loop: bool = False, play: bool = True, samples=None):
        """Animate the solution's motion in real time (``samples``: a sampled trajectory (t, Q, leg) to play,
        e.g. read back from its file; else Step 3's trajectories, else the stand-in) and trace the tool tip's
        path; returns the (t, Q, leg) played. The animation lasts ``t[-1]``: the execution time when the
        trajectories are complete."""
        check(solution, self.robot, self.tasks)
        if not fps > 0:
            raise InputError(f"fps must be positive, got {fps}")
        if samples is None:
            t, Q, leg = motion(solution, self.robot, 1.0 / fps)
        else:
            t, Q, leg = resample(*samples, 1.0 / fps)
        tip = self.robot.tool_positions(Q).T.astype(np.float32)
        line = mg.Line(mg.PointsGeometry(tip), mg.LineBasicMaterial(color=TRACE_COLOR))
        self.vis["tip_path"].set_object(line)
        Ts = self._joint_placements(Q)
        frames = list(np.round(t * fps, 4))
        anim = Animation(default_framerate=fps)
        for j, name in enumerate(self._joints):
            pos = Ts[:, j, :3, 3]
            quat = _quaternions(Ts[:, j, :3, :3])
            anim.clips[self.vis["robot"][name].path] = AnimationClip(
                tracks={
                    "position": AnimationTrack("position", "vector3", frames, pos.tolist()),
                    "quaternion": AnimationTrack("quaternion", "quaternion", frames, quat.tolist()),
                },
                fps=fps,
            )
        self.vis.set_animation(anim, play=play, repetitions=10**6 if loop else 1)
        self.animation = anim
        return t, Q, leg

    def view(self, height: int = 480) -> None:
        """Show the live viewer inline here, in Jupyter (the same viewer, e.g. beside the animation it plays);
        nothing headless or outside Jupyter."""
        if self.live and _in_notebook():
            from IPython.display import display

            display(self.jupyter_cell(height))

    def stop(self):
        """Remove the animation so that ``display`` poses the robot again."""
        self.vis.set_animation(Animation(), play=False)
        self.animation = None

    def static_html(self) -> str:
        """The whole scene (animation included) as one self-contained HTML page (meshcat's static export)."""
        return self.vis.static_html()

    def jupyter_cell(self, height: int = 480):
        """An inline Jupyter view: the live viewer's iframe, or (headless) the static page in an iframe."""
        return self.vis.jupyter_cell(height) if self.live else self.vis.render_static(height)


def _quaternions(R: np.ndarray) -> np.ndarray:
    """(N, 4) three.js quaternions (x, y, z, w) of rotations R (N, 3, 3), sign-continuous along N."""
    from scipy.spatial.transform import Rotation

    q = Rotation.from_matrix(R).as_quat()
    flip = np.concatenate([[False], np.einsum("ij,ij->i", q[1:], q[:-1]) < 0])
    sign = np.where(np.logical_xor.accumulate(flip), -1.0, 1.0)
    return q * sign[:, None]


# --------------------------------------------------------------------------- entry points
def _in_notebook() -> bool:
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    ip = get_ipython()
    return ip is not None and hasattr(ip, "kernel")


def show(
    solution,
    robot,
    tasks,
    *,
    open: bool = False,
    viewer=None,
    animate: bool = True,
    height: int = 480,
    camera: Camera | None = None,
) -> Scene:
    """Build the scene of a solution and show it inline when run in Jupyter (never a browser unless ``open``).

    ``viewer``: a meshcat.Visualizer to reuse, None/True to start a server, False to run without any viewer
    (headless, e.g. papermill: nothing is served or displayed). ``animate=False`` leaves the robot at home
    for ``Scene.display``; call ``Scene.play`` later. Returns the Scene."""
    scene = Scene(robot, tasks, viewer=viewer, camera=camera)
    scene.draw(solution)
    if animate:
        scene.play(solution)
    if scene.live:
        if open:
            scene.vis.open()
        if _in_notebook():
            from IPython.display import display

            display(scene.jupyter_cell(height))
    return scene


def serve(
    solution,
    robot,
    tasks,
    *,
    block: bool = False,
    open: bool = False,
    file=sys.stderr,
    camera: Camera | None = None,
) -> Scene:
    """Serve the animated solution (looping) from a meshcat server on localhost and print its URL; with
    ``block`` keep serving until Ctrl-C, then stop the server. Returns the Scene (``url``, ``close``)."""
    check(solution, robot, tasks)
    scene = Scene(robot, tasks, camera=camera)
    scene.draw(solution)
    scene.play(solution, loop=True)
    url = scene.url
    print(f"meshcat viewer: {url}" + (" (Ctrl-C to stop)" if block else ""), file=file, flush=True)
    if open:
        scene.vis.open()
    if block:
        try:
            while True:
                time.sleep(1.0)
        except KeyboardInterrupt:
            print("meshcat viewer stopped", file=file)
        finally:
            scene.close()
    return scene


_EXTERNAL = re.compile(
    r"""(?:src|href)\s*=\s*["']?\s*(?:https?:)?//|@import\s+url\("""
    r"""|url\(\s*["']?https?://""",
    re.IGNORECASE,
)


def external_references(html: str) -> list[str]:
    """Attribute/CSS references to remote resources in a page (what would break it offline)."""
    return [html[max(0, m.start() - 40) : m.end() + 60] for m in _EXTERNAL.finditer(html)]


_COMMAND = re.compile(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)')


def page_commands(html: str) -> list[dict]:
    """The meshcat commands a static page replays on load (decoded), to inspect what it shows."""
    import base64

    return [umsgpack.unpackb(base64.b64decode(m)) for m in _COMMAND.findall(html)]


def page(
    solution,
    robot,
    tasks,
    *,
    fps: float = 30.0,
    loop: bool = True,
    camera: Camera | None = None,
    samples=None,
    title: str | None = None,
) -> str:
    """The animated solution as one self-contained static HTML page (its text) that opens offline: titled
    (``title``, else the method, targets and robot), with a legend of its colours; ``samples``: the sampled
    trajectory (t, Q, leg) to play instead of the solution's own motion."""
    from .legend import decorate

    check(solution, robot, tasks)
    scene = Scene(robot, tasks, viewer=False, camera=camera)
    scene.draw(solution)
    t = scene.play(solution, fps=fps, loop=loop, samples=samples)[0]
    real = samples is not None or solution.complete
    if title is None:
        title = f"RoboTSP solution: {solution.method}, {len(solution.order)} targets, {robot.name}"
    colors = {"robot": ROBOT_COLOR, "tool": TOOL_COLOR, "tour": TOUR_COLOR, "trace": TRACE_COLOR,
              "panel": PANEL_COLOR, "obstacle": OBSTACLE_COLOR}  # fmt: skip
    html = decorate(scene.static_html(), title, colors, duration=float(t[-1]), planned=real)
    bad = external_references(html)
    if bad:
        raise RobotspError(f"the static page would need remote resources: {bad[0]!r}")
    return html


def write_html(
    solution, robot, tasks, path, *, fps: float = 30.0, loop: bool = True, camera: Camera | None = None
) -> Path:
    """Write the animated solution as one self-contained static HTML page that opens offline from a file
    (``page``)."""
    path = Path(path)
    html = page(solution, robot, tasks, fps=fps, loop=loop, camera=camera)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(html, encoding="utf-8")
    return path
