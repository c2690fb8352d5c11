"""Workcells from files: a YAML cell names the robot (registered, or a URDF), where its base stands, the tool
on its flange, the obstacles (boxes, spheres, cylinders, meshes), how far the TCP stops before each target
and whether the rotation about the approach axis is free. Validated on load: every fault is one line that
names the file and the key path (``tool.shapes[1].mesh: file not found: drill.stl``).

Everything is in metres and radians; poses are ``xyz`` plus ``rpy`` (roll, pitch, yaw about the fixed
x, y, z axes, as in URDF) or ``quat`` (w, x, y, z); relative paths are relative to the cell file. The
paper's cells are shipped as ``data/cells/*.yaml`` and ``airbus_vs060`` is the default.

``clearance`` (default 5 mm) grows every obstacle by that distance for planning: the layers and every
collision check of Step 3 then keep the robot and tool that far away. Step 3 checks a motion where no robot
point has moved more than 1 cm since the last check, so a clearance of at least 5 mm also keeps the motion
between checks off the obstacles as they are; with 0 a planned motion may graze them between checks (the
paper's cells use 0, today's set-up)."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path

import numpy as np
import yaml

from .end_effectors import Tool, pistol_drill, side_drill
from .errors import InputError, read_text, shown
from .layers import sweep_frames
from .paths import data_dir
from .robot import CONTACT_MARGIN, Robot, assemble, load_robot
from .robot_registry import DEFAULT_ROBOT, ROBOTS, urdf_description
from .shapes import SIZE_VALUES, Shape, ShapeKind, bvh_model, mesh_arrays
from .tasks import STANDOFF, Tasks
from .validate import number

#: the shipped cell used when none is given (the paper's set-up)
DEFAULT_CELL = "airbus_vs060"
#: the clearance (m) of a cell file that gives none: half of Step 3's 1 cm check resolution, so that motions
#: between collision checks stay off the obstacles as they are
DEFAULT_CLEARANCE = 0.005
#: tools a cell may name instead of describing one (with their default dimensions)
BUILTIN_TOOLS = {"side_drill": side_drill, "pistol_drill": pistol_drill}

_TOP_KEYS = (
    "name",
    "robot",
    "base",
    "tool",
    "obstacles",
    "standoff",
    "free_dof",
    "clearance",
    "contact_margin",
)
_ROBOT_KEYS = (
    "name", "urdf", "flange", "srdf", "package_dirs", "base_frame", "velocity", "acceleration", "home",
    "standing_links", "lower", "upper", "xacro_args", "track_step",
)  # fmt: skip
_URDF_ONLY = ("flange", "srdf", "package_dirs", "base_frame", "xacro_args", "track_step")
_TOOL_KEYS = ("name", "tcp", "shapes", "reference_angle")
_POSE_KEYS = ("xyz", "rpy", "quat")
_KINDS = tuple(k.value for k in ShapeKind)
_SHAPE_KEYS = ("name", *_KINDS, "scale", "exact", *_POSE_KEYS)
_NAME = re.compile(r"[A-Za-z0-9_.\-]+")
#: the largest magnitude of any number in a cell file (m, rad, m/s …): larger ones are typing errors
MAX_MAGNITUDE = 1e6
#: the deepest nesting of a cell file (it needs 4 levels)
MAX_DEPTH = 20


@dataclass(frozen=True, eq=False)
class Cell:
    """A workcell: the robot (its base pose, tool and obstacles are in it), the ``standoff`` (m) the TCP
    keeps before each target along the approach axis, and ``free_dof``: whether the rotation about the
    approach axis is free (drilling) or fixed (one pose per target). ``obstacles`` are the obstacles as
    they are; the robot's are grown by ``clearance`` (m), the distance every configuration robotsp plans
    keeps from them (see ``grown``)."""

    robot: Robot
    standoff: float = STANDOFF
    free_dof: bool = True
    name: str = "cell"
    path: Path | None = field(default=None, compare=False)
    clearance: float = 0.0
    obstacles: tuple[Shape, ...] | None = None

    def __post_init__(self):
        what = f"cell {self.name}"
        if not isinstance(self.robot, Robot):
            raise InputError(f"{what}: robot must be a robotsp Robot, got {type(self.robot).__name__}")
        object.__setattr__(self, "standoff", number(self.standoff, f"{what}: standoff (m)", low=0.0))
        object.__setattr__(self, "clearance", number(self.clearance, f"{what}: clearance (m)", low=0.0))
        if not isinstance(self.free_dof, bool):
            raise InputError(f"{what}: free_dof must be true or false, got {shown(self.free_dof)}")
        obstacles = self.robot.obstacles if self.obstacles is None else tuple(self.obstacles)
        object.__setattr__(self, "obstacles", obstacles)

    def targets(self, tasks: Tasks) -> Tasks:
        """``tasks`` as this cell works them: its standoff, and with ``free_dof: false`` a fixed orientation
        per target (the task file's quaternions, else the tool's reference angle about the direction)."""
        R = tasks.orientations
        if R is not None and self.free_dof:
            raise InputError(
                f"{tasks.name}: the targets give full orientations (qw,qx,qy,qz) but cell {self.name} leaves "
                "the rotation about the approach axis free; set free_dof: false in the cell to keep them"
            )
        if R is None and not self.free_dof:
            R = sweep_frames(self.robot, tasks.tool_positions, tasks.directions, [0.0])[:, 0, :3, :3]
        return replace(tasks, orientations=R, standoff=self.standoff)


def shipped_cells() -> list[str]:
    """Names of the cells shipped with robotsp (``data/cells/<name>.yaml``)."""
    return sorted(p.stem for p in (data_dir() / "cells").glob("*.yaml"))


def cell_path(cell) -> Path:
    """The file of ``cell``: a path to a YAML file, or the name of a shipped cell."""
    p = Path(cell).expanduser()
    if p.exists() or p.suffix in (".yaml", ".yml") or len(p.parts) > 1:
        return p
    shipped = data_dir() / "cells" / f"{cell}.yaml"
    if shipped.is_file():
        return shipped
    raise InputError(
        f"cell {shown(cell)}: no such file, nor a shipped cell (shipped: {', '.join(shipped_cells())})"
    )


def load_cell(path) -> Cell:
    """The cell described by a YAML file (or a shipped cell's name), validated: InputError naming the file
    and key path of the first fault."""
    path = cell_path(path)
    spec = _read(path)
    return _build(spec, path)


def default_cell(robot: str | None = None, **urdf_options) -> Cell:
    """The default cell (``data/cells/airbus_vs060.yaml``); with a registered ``robot`` name, or
    ``urdf=FILE, flange=FRAME`` (+ ``srdf``, ``package_dirs``), another arm with its own default tool in
    the same scene (base, obstacles, standoff, free DoF); the default cell's own robot gives the default cell
    (its limits and home kept)."""
    if not urdf_options and (robot is None or robot == _default().robot.name):
        return _default()
    path = cell_path(DEFAULT_CELL)
    spec = _read(path)
    options = {"name": robot} if not urdf_options else {"name": None, **urdf_options}
    arm = robot or Path(urdf_options.get("urdf", "urdf")).name
    return _build(replace(spec, robot=options, tool=None, name=f"{spec.name} with {arm}"), path)


@cache
def _default() -> Cell:
    return load_cell(cell_path(DEFAULT_CELL))


# --------------------------------------------------------------------------- reading and validating
#: corners of the cube [-1, 1]³: a convex body grown by this cube, scaled by m, contains it grown by a ball m
_CUBE = np.array([(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


@dataclass(frozen=True, eq=False)
class GrownMesh(Shape):
    """A mesh obstacle's convex hull grown by ``margin`` (m) in every direction (the hull of its vertices
    moved to the corners of a cube of half-side ``margin``: it contains every point within ``margin``)."""

    margin: float = 0.0

    def coal_geometry(self):
        from scipy.spatial import ConvexHull

        V, _ = mesh_arrays(self.mesh, self.scale)
        P = (V[:, None, :] + self.margin * _CUBE[None]).reshape(-1, 3)
        hull = ConvexHull(P)
        bvh = bvh_model(P[hull.vertices], np.searchsorted(hull.vertices, hull.simplices))
        bvh.buildConvexHull(True, "Qt")
        convex = bvh.convex
        convex.computeLocalAABB()
        return convex


def grown(shape: Shape, margin: float) -> Shape:
    """``shape`` grown by ``margin`` (m) in every direction, conservatively: a box, sphere or cylinder by
    its sizes, a mesh as its convex hull (an exact mesh cannot be grown: InputError)."""
    if margin == 0:
        return shape
    r = float(margin)
    if shape.kind is ShapeKind.BOX:
        return Shape(shape.name, shape.kind, tuple(v + 2 * r for v in shape.size), shape.pose)
    if shape.kind is ShapeKind.SPHERE:
        return Shape(shape.name, shape.kind, (shape.size[0] + r,), shape.pose)
    if shape.kind is ShapeKind.CYLINDER:
        return Shape(shape.name, shape.kind, (shape.size[0] + r, shape.size[1] + 2 * r), shape.pose)
    if shape.exact:
        raise InputError(
            f"shape {shown(shape.name)}: an exact mesh cannot be grown by a clearance; drop exact"
        )
    return GrownMesh(shape.name, shape.kind, (), shape.pose, shape.mesh, shape.scale, False, r)


@dataclass(frozen=True)
class _Spec:
    """A validated cell file, before the robot is built."""

    name: str
    robot: dict  # keyword arguments of load_robot
    base: np.ndarray
    tool: Tool | None
    obstacles: tuple[Shape, ...]
    standoff: float
    free_dof: bool
    clearance: float
    contact_margin: float = CONTACT_MARGIN


def _build(spec: _Spec, path: Path) -> Cell:
    try:
        planned = tuple(grown(s, spec.clearance) for s in spec.obstacles)
        robot = _arm(dict(spec.robot), planned, spec.tool, spec.base)
        if spec.contact_margin != robot.contact_margin:
            robot = replace(robot, contact_margin=spec.contact_margin)
    except InputError as e:
        raise InputError(f"{path}: {e}") from None
    return Cell(robot, spec.standoff, spec.free_dof, spec.name, path, spec.clearance, spec.obstacles)


def _arm(options: dict, obstacles, tool: Tool | None, base: np.ndarray) -> Robot:
    """The robot of a cell's ``robot`` entry: registered, or a user's URDF whose links fixed to its root
    stand on the floor unless ``standing_links`` says which do."""
    standing = options.pop("standing_links", None)
    if options.get("urdf") is None and standing is None:
        return load_robot(obstacles=obstacles, tool=tool, base=base, **options)
    if options.get("urdf") is None:
        desc = ROBOTS.get(options["name"])
    else:
        desc = urdf_description(
            options["urdf"], options["flange"], srdf=options.get("srdf"),
            package_dirs=options.get("package_dirs", ()), base_frame=options.get("base_frame", ""),
            **{k: options[k] for k in ("xacro_args", "track_step") if k in options},
        )  # fmt: skip
        if standing is None:
            standing = _root_links(desc.urdf_path)
    desc = replace(desc, standing_links=tuple(standing))
    return assemble(
        desc, tool or desc.default_tool, tuple(obstacles), options.get("velocity", desc.velocity),
        options.get("acceleration", desc.acceleration), options.get("home", desc.home), base,
        options.get("limits"),
    )  # fmt: skip


def _root_links(urdf: Path) -> tuple[str, ...]:
    """The URDF's links fixed to its root (they cannot move: a floor under them touches them by design)."""
    import pinocchio as pin

    from .urdf import load_urdf

    model, _ = load_urdf(urdf, geometry=None, name="robot.urdf")
    return tuple(f.name for f in model.frames if f.parentJoint == 0 and f.type == pin.FrameType.BODY)


#: libyaml's parser where PyYAML was built with it (several times faster), else PyYAML's own
_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _refuse_aliases_and_depth(text: str) -> None:
    """Raise a ComposerError at the first alias (``*name``: no alias bomb can expand) or node nested deeper
    than MAX_DEPTH, scanning the parser's events before any node is built (the parser keeps its own stack,
    so even 50,000 levels cost no recursion)."""
    depth = 0
    for event in yaml.parse(text, Loader=_SafeLoader):
        if isinstance(event, yaml.AliasEvent):
            raise yaml.composer.ComposerError(
                None, None, "aliases (*name) are not allowed in a cell file", event.start_mark
            )
        if isinstance(event, (yaml.ScalarEvent, yaml.CollectionStartEvent)) and depth + 1 > MAX_DEPTH:
            raise yaml.composer.ComposerError(
                None, None, f"nested deeper than {MAX_DEPTH} levels", event.start_mark
            )
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1


class _Loader(_SafeLoader):
    """YAML that refuses duplicate keys and reads 1e-3 as a number (as YAML 1.2 does); aliases and nesting
    deeper than MAX_DEPTH are refused before it runs (``_refuse_aliases_and_depth``)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {shown(key)}", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep)

    def construct_yaml_int(self, node):
        if len(node.value) > 30:  # Python refuses to convert 4,300 digits; no cell value needs 30
            raise yaml.constructor.ConstructorError(
                None, None, f"the whole number {shown(node.value)} has too many digits", node.start_mark
            )
        return super().construct_yaml_int(node)


_Loader.add_constructor("tag:yaml.org,2002:int", _Loader.construct_yaml_int)
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?([0-9][0-9_]*)(\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _yaml(path: Path) -> dict:
    text = read_text(path, "cell file")
    try:
        _refuse_aliases_and_depth(text)
        data = yaml.load(text, Loader=_Loader)  # a (C)SafeLoader subclass
    except RecursionError:
        raise InputError(f"{path}: not valid YAML: nested too deeply") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        if problem == "exceeded maximum nesting depth":  # libyaml's own limit (1,000) met before ours
            problem = f"nested deeper than {MAX_DEPTH} levels"
        raise InputError(f"{path}: not valid YAML{where}: {problem}") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: a cell is a mapping of keys ({', '.join(_TOP_KEYS)}), got {_kind(data)}")
    return data


def _read(path: Path) -> _Spec:
    data = _yaml(path)
    folder = path.parent
    try:
        _keys(data, "", _TOP_KEYS)
        name = _name(data.get("name", path.stem), "name")
        robot = _robot(data.get("robot", DEFAULT_ROBOT), folder)
        base = _pose(_keys(data.get("base", {}), "base", _POSE_KEYS), "base")
        tool = _tool(data.get("tool"), "tool", folder)
        obstacles = _shapes(data.get("obstacles", []), "obstacles", folder, "obstacle")
        standoff = _number(data.get("standoff", STANDOFF), "standoff", low=0.0)
        free_dof = data.get("free_dof", True)
        if not isinstance(free_dof, bool):
            raise InputError(f"free_dof: expected true or false, got {shown(free_dof)}")
        clearance = _number(data.get("clearance", DEFAULT_CLEARANCE), "clearance", low=0.0)
        for k, s in enumerate(obstacles):
            if clearance and s.exact:
                raise InputError(f"obstacles[{k}].exact: an exact mesh cannot be grown by the clearance")
        margin = _number(data.get("contact_margin", CONTACT_MARGIN), "contact_margin", low=0.0)
    except InputError as e:
        raise InputError(f"{path}: {e}") from None
    return _Spec(name, robot, base, tool, obstacles, standoff, free_dof, clearance, margin)


def _at(where: str, key) -> str:
    return f"{where}[{key}]" if isinstance(key, int) else (f"{where}.{key}" if where else str(key))


def _kind(v) -> str:
    return {dict: "a mapping", list: "a list", str: "text", type(None): "nothing"}.get(type(v), shown(v))


def _keys(m, where: str, allowed, required=()) -> dict:
    if not isinstance(m, dict):
        raise InputError(f"{where}: expected a mapping with keys {', '.join(allowed)}; got {_kind(m)}")
    for k in m:
        if k not in allowed:
            raise InputError(f"{_at(where, k)}: unknown key; expected one of {', '.join(allowed)}")
    for k in required:
        if k not in m:
            raise InputError(f"{_at(where, k)}: missing")
    return m


def _number(v, where: str, *, low: float | None = None, positive: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"{where}: expected a number, got {shown(v)}")
    if not (isinstance(v, float) and not math.isfinite(v)) and not abs(v) < MAX_MAGNITUDE:
        raise InputError(f"{where}: {shown(v)} is beyond ±{MAX_MAGNITUDE:g}")
    v = float(v)
    if not math.isfinite(v):
        raise InputError(f"{where}: not a finite number: {v}")
    if positive and v <= 0:
        raise InputError(f"{where}: must be positive, got {v:g}")
    if low is not None and v < low:
        raise InputError(f"{where}: must be >= {low:g}, got {v:g}")
    return v


def _numbers(v, where: str, n: int | None = None, *, positive: bool = False) -> tuple[float, ...]:
    if not isinstance(v, list) or (n is not None and len(v) != n):
        raise InputError(f"{where}: expected {'a list of' if n is None else n} numbers, got {shown(v)}")
    return tuple(_number(x, _at(where, k), positive=positive) for k, x in enumerate(v))


def _name(v, where: str) -> str:
    if not isinstance(v, str) or not _NAME.fullmatch(v):
        raise InputError(f"{where}: a name is letters, digits, '_', '-' or '.'; got {shown(v)}")
    return v


def _file(v, where: str, folder: Path, *, directory: bool = False) -> Path:
    if not isinstance(v, str) or not v:
        raise InputError(f"{where}: expected a {'folder' if directory else 'file'} name, got {shown(v)}")
    p = Path(v).expanduser()
    p = p if p.is_absolute() else folder / p
    if not (p.is_dir() if directory else p.is_file()):
        raise InputError(f"{where}: {'folder' if directory else 'file'} not found: {v}")
    return p.resolve()


def _pose(m: dict, where: str) -> np.ndarray:
    """The 4×4 pose of a mapping's xyz and rpy or quat (w, x, y, z) keys."""
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, 3] = _numbers(m.get("xyz", [0, 0, 0]), _at(where, "xyz"), 3)
    if "rpy" in m and "quat" in m:
        raise InputError(f"{where}: give rpy or quat, not both")
    if "rpy" in m:
        T[:3, :3] = Rotation.from_euler("xyz", _numbers(m["rpy"], _at(where, "rpy"), 3)).as_matrix()
    if "quat" in m:
        q = np.array(_numbers(m["quat"], _at(where, "quat"), 4))
        if not np.any(q):
            raise InputError(f"{_at(where, 'quat')}: a zero quaternion is no rotation")
        q /= np.max(np.abs(q))
        T[:3, :3] = Rotation.from_quat(q, scalar_first=True).as_matrix()
    return T


def _robot(spec, folder: Path) -> dict:
    """Keyword arguments of load_robot for the ``robot`` entry (a registered name, or a mapping)."""
    if isinstance(spec, str):
        spec = {"name": spec}
    m = _keys(spec, "robot", _ROBOT_KEYS)
    if ("name" in m) == ("urdf" in m):
        raise InputError("robot: give a registered robot's name or urdf: FILE (with flange: FRAME)")
    out: dict = {}
    if "name" in m:
        if not isinstance(m["name"], str):
            raise InputError(f"robot.name: expected a registered robot's name, got {shown(m['name'])}")
        try:
            ROBOTS.get(m["name"])
        except InputError as e:
            raise InputError(f"robot: {e}") from None
        out["name"] = m["name"]
        for k in _URDF_ONLY:
            if k in m:
                raise InputError(f"robot.{k}: goes with robot.urdf (a registered robot brings its own)")
    else:
        out["name"] = None
        out["urdf"] = _file(m["urdf"], "robot.urdf", folder)
        if "flange" not in m:
            raise InputError("robot.flange: missing (the frame the tool is bolted to)")
        out["flange"] = _frame(m["flange"], "robot.flange")
        if "srdf" in m:
            out["srdf"] = _file(m["srdf"], "robot.srdf", folder)
        dirs = m.get("package_dirs", [])
        if not isinstance(dirs, list):
            raise InputError(f"robot.package_dirs: expected a list of folders, got {shown(dirs)}")
        out["package_dirs"] = [
            str(_file(d, f"robot.package_dirs[{k}]", folder, directory=True)) for k, d in enumerate(dirs)
        ]
        if "base_frame" in m:
            out["base_frame"] = _frame(m["base_frame"], "robot.base_frame")
        args = m.get("xacro_args", {})
        if not isinstance(args, dict) or not all(
            isinstance(v, (str, int, float, bool)) for v in args.values()
        ):
            raise InputError(
                f"robot.xacro_args: expected a mapping of argument names to values, got {args!r}"
            )
        if args:
            out["xacro_args"] = {
                str(k): str(v).lower() if isinstance(v, bool) else str(v) for k, v in args.items()
            }
        if "track_step" in m:
            out["track_step"] = _number(m["track_step"], "robot.track_step", positive=True)
    for k in ("velocity", "acceleration", "home"):
        if k in m:
            out[k] = _numbers(m[k], f"robot.{k}", positive=k != "home")
    if ("lower" in m) != ("upper" in m):
        raise InputError("robot.lower, robot.upper: give both joint limits, or neither")
    if "lower" in m:
        out["limits"] = (_numbers(m["lower"], "robot.lower"), _numbers(m["upper"], "robot.upper"))
    if "standing_links" in m:
        links = m["standing_links"]
        if not isinstance(links, list) or not all(isinstance(v, str) and v for v in links):
            raise InputError(f"robot.standing_links: expected a list of link names, got {shown(links)}")
        out["standing_links"] = tuple(links)
    return out


def _frame(v, where: str) -> str:
    if not isinstance(v, str) or not v:
        raise InputError(f"{where}: expected a frame name, got {shown(v)}")
    return v


def _tool(spec, where: str, folder: Path) -> Tool | None:
    """The ``tool`` entry: None (the robot's own), a built-in tool's name, or tcp + shapes."""
    if spec is None:
        return None
    if isinstance(spec, str):
        if spec not in BUILTIN_TOOLS:
            raise InputError(
                f"{where}: unknown tool {shown(spec)}; describe it (tcp, shapes) or name one of "
                f"{', '.join(BUILTIN_TOOLS)}"
            )
        return BUILTIN_TOOLS[spec]()
    m = _keys(spec, where, _TOOL_KEYS, required=("tcp",))
    tcp = _pose(_keys(m["tcp"], _at(where, "tcp"), _POSE_KEYS), _at(where, "tcp"))
    shapes = _shapes(m.get("shapes", []), _at(where, "shapes"), folder, "shape")
    ref = _number(m.get("reference_angle", 0.0), _at(where, "reference_angle"))
    return Tool(_name(m.get("name", "tool"), _at(where, "name")), tcp, shapes, ref)


def _shapes(spec, where: str, folder: Path, prefix: str) -> tuple[Shape, ...]:
    if not isinstance(spec, list):
        raise InputError(f"{where}: expected a list of shapes, got {_kind(spec)}")
    shapes, names = [], set()
    for k, s in enumerate(spec):
        shape = _shape(s, _at(where, k), folder, f"{prefix}{k}")
        if shape.name in names:
            raise InputError(f"{_at(_at(where, k), 'name')}: {shown(shape.name)} is used twice")
        names.add(shape.name)
        shapes.append(shape)
    return tuple(shapes)


def _shape(spec, where: str, folder: Path, default_name: str) -> Shape:
    """One shape: exactly one of box/sphere/cylinder/mesh, a pose, and for a mesh its scale and exact."""
    m = _keys(spec, where, _SHAPE_KEYS)
    kinds = [k for k in _KINDS if k in m]
    if len(kinds) != 1:
        raise InputError(
            f"{where}: give exactly one of {', '.join(_KINDS)}; got {', '.join(kinds) or 'none'}"
        )
    kind = ShapeKind(kinds[0])
    name = _name(m.get("name", default_name), _at(where, "name"))
    pose = _pose(m, where)
    at = _at(where, kind.value)
    if kind is not ShapeKind.MESH:
        for k in ("scale", "exact"):
            if k in m:
                raise InputError(f"{_at(where, k)}: only a mesh takes {k}")
        value = m[kind.value]
        size = _numbers([value] if kind is ShapeKind.SPHERE and not isinstance(value, list) else value,
                        at, SIZE_VALUES[kind], positive=True)  # fmt: skip
        return Shape(name, kind, size, pose)
    mesh = _file(m["mesh"], at, folder)
    scale = m.get("scale", 1.0)
    scale = (
        (_number(scale, _at(where, "scale"), positive=True),) * 3
        if not isinstance(scale, list)
        else (_numbers(scale, _at(where, "scale"), 3, positive=True))
    )
    exact = m.get("exact", False)
    if not isinstance(exact, bool):
        raise InputError(f"{_at(where, 'exact')}: expected true or false, got {shown(exact)}")
    try:
        mesh_arrays(mesh, scale)
    except InputError as e:
        raise InputError(f"{at}: {e}") from None
    return Shape(name, kind, (), pose, mesh, scale, exact)
