"""The paper's own workcell, read from the authors' published OpenRAVE files (``data/paper_cell/``): the
VS060's chain and joint limits from its COLLADA model, the drill, camera and couplings on the flange, the
pedestal, the jig and the panel; ``cell_mapping`` turns them into a robotsp cell file's mapping.

Nothing here is typed from the files: every number is read from them (``tools/convert_paper_cell.py``
writes ``data/cells/airbus_vs060.yaml`` from ``cell_mapping``, and a test checks the two agree)."""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .errors import InputError
from .openrave_scene import environment_bodies, manipulator_tcp, robot_attachments
from .paths import data_dir
from .shapes import Shape, ShapeKind

_NS = {"c": "http://www.collada.org/2008/03/COLLADASchema"}
#: the manipulator of the robot file that holds the drill
MANIPULATOR = "drill"
#: the flange frame of DENSO's URDF that the DAE's ``link6`` equals (checked by forward kinematics)
FLANGE = "J6"
#: DENSO's URDF of the VS060 (vendored in data/robots/denso_vs060), whose chain the DAE's equals
DENSO_URDF = data_dir() / "robots" / "denso_vs060" / "vs060.urdf"
#: the DAE's links and the links of DENSO's URDF they equal (the same frames up to a fixed transform)
URDF_LINKS = {f"link{k}": name for k, name in enumerate(("base_link", "J1", "J2", "J3", "J4", "J5", "J6"))}
#: the paper's home, in degrees (the authors' benchmark script: deg2rad([0, −20, 130, 0, 70, 0]))
HOME_DEG = (0.0, -20.0, 130.0, 0.0, 70.0, 0.0)
#: the authors' benchmark script: standoff (m) before each hole
STANDOFF = 0.01
#: the authors' benchmark script: the VS060's joint velocity (rad/s) and acceleration (rad/s²) limits
VELOCITY = (1.0, 0.7, 0.7, 1.0, 0.7, 1.57)
ACCELERATION = (5.0, 4.25, 4.25, 5.25, 6.0, 8.0)
#: our TCP axes (x = approach, y, z) in OpenRAVE's manipulator frame (z = direction, x, y): a rotation
_OPENRAVE_FROM_OURS = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


def folder() -> Path:
    """The vendored paper cell: ``data/paper_cell``."""
    return data_dir() / "paper_cell"


def _files(root: Path | None):
    root = folder() if root is None else Path(root)
    return (
        root / "robots" / "denso_vs060.dae",
        root / "robots" / "denso_driller.robot.xml",
        root / "worlds" / "airbus_challenge.env.xml",
    )


def _dae(path: Path):
    try:
        return ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise InputError(f"{path}: cannot read the COLLADA model: {e}") from None


def dae_joint_limits(root: Path | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) joint limits in radians of the DAE's kinematics model (degrees in the file)."""
    dae = _dae(_files(root)[0])
    joints = dae.findall(".//c:kinematics_model//c:joint", _NS)
    lo = [float(j.find(".//c:min", _NS).text) for j in joints]
    hi = [float(j.find(".//c:max", _NS).text) for j in joints]
    return np.radians(lo), np.radians(hi)


def _node_transform(node, q: np.ndarray) -> np.ndarray:
    """A COLLADA node's transform (its translate/rotate children composed left to right), the joint's
    rotation (``sid="node_jointK_axis0"``) taking the angle q[K] (radians)."""
    T = np.eye(4)
    for c in node:
        tag = c.tag.split("}")[1]
        v = np.array(c.text.split(), dtype=float) if tag in ("translate", "rotate") else None
        if tag == "translate":
            M = np.eye(4)
            M[:3, 3] = v
        elif tag == "rotate":
            sid = c.get("sid", "")
            angle = q[int(sid[len("node_joint") :].split("_")[0])] if sid.startswith("node_joint") else None
            M = np.eye(4)
            M[:3, :3] = Rotation.from_rotvec(
                (np.radians(v[3]) if angle is None else angle) * v[:3] / np.linalg.norm(v[:3])
            ).as_matrix()
        else:
            continue
        T = T @ M
    return T


def dae_forward_kinematics(q, link: str = "link6", root: Path | None = None) -> np.ndarray:
    """The 4×4 pose of a link of the DAE's chain at joint angles ``q`` (radians, the DAE's convention)."""
    q = np.asarray(q, dtype=float)
    dae = _dae(_files(root)[0])
    scene = dae.find(".//c:visual_scene", _NS)

    def walk(node, T):
        T = T @ _node_transform(node, q)
        if node.get("name") == link:
            return T
        for child in node.findall("c:node", _NS):
            found = walk(child, T)
            if found is not None:
                return found
        return None

    for top in scene.findall("c:node", _NS):
        found = walk(top, np.eye(4))
        if found is not None:
            return found
    raise InputError(f"no link {link!r} in the DAE's chain")


def dae_collision_meshes(root: Path | None = None) -> list[tuple]:
    """The DAE's link meshes, the ones OpenRAVE checked in the paper's runs: (URDF link, geometry name,
    vertices (V, 3) and faces (F, 3) as the file gives them, 4×4 pose in that link's frame) for each, the
    links being those of DENSO's URDF the DAE's ``link0`` … ``link6`` equal (``URDF_LINKS``). Read with
    trimesh at the DAE's rest pose, brought into the URDF's frames by its forward kinematics at q = 0."""
    import pinocchio as pin
    import trimesh

    dae = _files(root)[0]
    scene = trimesh.load(str(dae), force="scene", process=False)
    model = pin.buildModelFromUrdf(str(DENSO_URDF))
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.zeros(model.nq))
    out = []
    for node in scene.graph.nodes_geometry:
        world, name = scene.graph[node]
        link = URDF_LINKS.get(name.split("_")[1])  # g1_link4_geom2
        if link is None:
            raise InputError(f"{dae}: geometry {name!r} is on no link of the chain")
        pose = np.linalg.inv(data.oMf[model.getFrameId(link)].homogeneous) @ world
        mesh = scene.geometry[name]
        out.append((link, name, np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int64), pose))
    return out


def openrave_urdf(meshes) -> str:
    """DENSO's URDF with each link's collision geometry replaced by the DAE's meshes of that link:
    ``meshes`` is [(link, mesh file name beside the URDF, 4×4 pose in the link)]."""
    root = ET.parse(DENSO_URDF).getroot()
    links = {link.get("name"): link for link in root.findall("link")}
    for link in links.values():
        for c in link.findall("collision"):
            link.remove(c)
    for name, file, pose in meshes:
        c = ET.Element("collision")
        rpy = Rotation.from_matrix(pose[:3, :3]).as_euler("xyz")
        ET.SubElement(c, "origin", xyz=" ".join(map(repr, map(_num, pose[:3, 3]))),
                      rpy=" ".join(map(repr, map(_num, rpy))))  # fmt: skip
        ET.SubElement(ET.SubElement(c, "geometry"), "mesh", filename=file)
        children = list(links[name])
        after = [k for k, e in enumerate(children) if e.tag in ("visual", "collision")]
        links[name].insert(after[-1] + 1 if after else 0, c)
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def tool_shapes(root: Path | None = None) -> list[Shape]:
    """The bodies the robot file bolts to ``link6`` (couplings, camera, drill), posed in that frame."""
    return [s for b in robot_attachments(_files(root)[1]).values() if b.enabled for s in b.shapes]


def tcp_pose(root: Path | None = None) -> np.ndarray:
    """The 4×4 TCP in the flange frame: the drill manipulator's effector body plus its translation, with
    our convention of axes (x along the manipulator's direction)."""
    robot_file = _files(root)[1]
    effector, t, direction = manipulator_tcp(robot_file, MANIPULATOR)
    E = robot_attachments(robot_file)[effector].pose
    if not np.allclose(direction, [0.0, 0.0, 1.0]):
        raise InputError(f"{robot_file}: manipulator direction {direction.tolist()} is not the effector's z")
    T = np.eye(4)
    T[:3, :3] = E[:3, :3] @ _OPENRAVE_FROM_OURS
    T[:3, 3] = E[:3, :3] @ t + E[:3, 3]
    return T


def reference_angle(direction, tcp: np.ndarray) -> float:
    """The free-DoF angle (about the approach axis, our convention) at which our tool frame for a ray along
    ``direction`` equals OpenRAVE's angle 0: the rotation taking z onto the ray by the shortest arc (how the
    authors' tools turn a ray into a pose), turned by nothing."""
    from .layers import target_frames

    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, d)
    s = np.linalg.norm(axis)
    R0 = Rotation.from_rotvec(np.arctan2(s, z @ d) * axis / s).as_matrix() if s > 1e-12 else np.eye(3)
    theirs = R0 @ _OPENRAVE_FROM_OURS  # OpenRAVE's manipulator frame at angle 0, in our axes
    ours = target_frames(np.zeros((1, 3)), d[None], np.array([0.0]))[0, 0, :3, :3]
    # both have x = d; the angle turning ours' y onto theirs' y about d
    return float(np.arctan2(np.cross(ours[:, 1], theirs[:, 1]) @ d, ours[:, 1] @ theirs[:, 1]))


def obstacles(root: Path | None = None) -> list[Shape]:
    """Every enabled body of the environment's kinbodies (pedestal, jig, panel body, fasteners, boxes),
    in the world frame, named by kinbody and body."""
    out = []
    for kin, bodies in environment_bodies(_files(root)[2]).items():
        for b in bodies.values():
            if b.enabled:
                out += [
                    Shape(f"{kin}.{s.name}", s.kind, s.size, s.pose, s.mesh, s.scale, s.exact)
                    for s in b.shapes
                ]
    return out


def holes(root: Path | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(positions, directions) (n, 3) of the panel's ``hole*`` bodies in the world frame, in file order."""
    panel = environment_bodies(_files(root)[2])["panel"]
    poses = [b.pose for name, b in panel.items() if name.startswith("hole")]
    return np.array([T[:3, 3] for T in poses]), np.array([T[:3, 2] for T in poses])


def _pose_entry(T: np.ndarray) -> dict:
    q = Rotation.from_matrix(T[:3, :3]).as_quat(scalar_first=True)
    entry = {"xyz": [_num(v) for v in T[:3, 3]]}
    if not np.allclose(q, [1, 0, 0, 0], atol=1e-15):
        entry["quat"] = [_num(v) for v in q]
    return entry


def _num(v: float) -> float:
    v = float(v)
    return 0.0 if abs(v) < 1e-15 else v


def _shape_entry(s: Shape, cell_folder: Path) -> dict:
    entry: dict = {"name": s.name}
    if s.kind is ShapeKind.MESH:
        entry["mesh"] = Path(s.mesh).resolve().relative_to(cell_folder.parent.resolve()).as_posix()
        entry["mesh"] = f"../{entry['mesh']}"
        entry["scale"] = _num(s.scale[0])
        entry["exact"] = bool(s.exact)
    else:
        entry[s.kind.value] = [_num(v) for v in s.size]
    entry.update(_pose_entry(np.asarray(s.pose)))
    return entry


def cell_mapping(root: Path | None = None) -> dict:
    """The paper's cell as a cell file's mapping: the VS060 with the DAE's joint limits and the paper's
    home and joint velocity/acceleration limits, the drill's TCP and shapes, the obstacles, the standoff;
    obstacles as they are (clearance 0) and contact only where bodies touch (contact margin 0), as
    OpenRAVE's collision checks counted them."""
    cells = data_dir() / "cells"
    lower, upper = dae_joint_limits(root)
    tcp = tcp_pose(root)
    _, directions = holes(root)
    return {
        "name": "airbus_vs060",
        "robot": {
            "name": "denso_vs060_openrave",
            "home": [_num(v) for v in np.radians(HOME_DEG)],
            "lower": [_num(v) for v in lower],
            "upper": [_num(v) for v in upper],
            "velocity": list(VELOCITY),
            "acceleration": list(ACCELERATION),
        },
        "base": {"xyz": [0.0, 0.0, 0.0]},
        "tool": {
            "name": "makita_drill",
            "tcp": _pose_entry(tcp),
            "reference_angle": _num(reference_angle(directions[0], tcp)),
            "shapes": [_shape_entry(s, cells) for s in tool_shapes(root)],
        },
        "obstacles": [_shape_entry(s, cells) for s in obstacles(root)],
        "standoff": STANDOFF,
        "free_dof": True,
        "clearance": 0.0,
        "contact_margin": 0.0,
    }


@functools.cache
def makita_drill(root: Path | None = None):
    """The paper's tool as a robotsp Tool: the Makita drill, its couplings and the Ensenso camera on the
    flange, the TCP at the drill tip, angle 0 of the free DoF OpenRAVE's for the panel's holes."""
    from .end_effectors import Tool

    tcp = tcp_pose(root)
    _, directions = holes(root)
    return Tool("makita_drill", tcp, tuple(tool_shapes(root)), reference_angle(directions[0], tcp))
