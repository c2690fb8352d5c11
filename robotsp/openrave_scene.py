"""A reader of OpenRAVE's XML scene files (environment, robot and kinbody files): every enabled body's
collision geometry as Shapes posed in the frame asked for, and bodies' frames by name.

OpenRAVE's conventions are applied here once: a box's ``extents`` are half sizes; a cylinder's axis is its
local y before the geometry's own rotation; each ``rotationaxis`` (axis x y z, angle in degrees) turns the
rotation so far (new = R · old) while ``translation`` sets the translation; a body with ``offsetfrom`` is
placed in that body's frame; a kinbody's own transform places all its bodies."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .errors import InputError
from .shapes import Shape, ShapeKind

#: OpenRAVE's cylinder axis (local y) onto ours (local z): Rx(−90°) maps z to y
_CYLINDER_AXIS = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0, 0, 0, 1.0]])


@dataclass(frozen=True)
class Body:
    """One OpenRAVE body: its pose in the scene's frame, whether it collides, and its geometry (each
    posed in the same frame)."""

    name: str
    pose: np.ndarray
    enabled: bool
    shapes: tuple[Shape, ...]


def _floats(elem, n: int, where: str) -> np.ndarray:
    try:
        v = np.array([float(x) for x in (elem.text or "").split()])
    except ValueError:
        raise InputError(f"{where}: <{elem.tag}> must hold {n} numbers, got {elem.text!r}") from None
    if v.shape != (n,) or not np.isfinite(v).all():
        raise InputError(f"{where}: <{elem.tag}> must hold {n} finite numbers, got {elem.text!r}")
    return v


def local_transform(elem, where: str) -> np.ndarray:
    """The 4×4 transform given by an element's ``translation``, ``rotationaxis`` and ``quat`` children,
    in document order (OpenRAVE: each rotation multiplies the rotation so far from the left)."""
    T = np.eye(4)
    for child in elem:
        tag = child.tag.lower()
        if not (child.text or "").strip():  # an empty element (the drill's wire) leaves the transform as is
            continue
        if tag == "translation":
            T[:3, 3] = _floats(child, 3, where)
        elif tag == "rotationaxis":
            v = _floats(child, 4, where)
            axis = v[:3] / np.linalg.norm(v[:3])
            T[:3, :3] = Rotation.from_rotvec(np.radians(v[3]) * axis).as_matrix() @ T[:3, :3]
        elif tag == "quat":
            T[:3, :3] = (
                Rotation.from_quat(_floats(child, 4, where), scalar_first=True).as_matrix() @ T[:3, :3]
            )
    return T


def _child(elem, tag: str):
    for c in elem:
        if c.tag.lower() == tag:
            return c
    return None


def _geometry(geom, name: str, folder: Path, where: str) -> Shape:
    """A ``<geom>`` as a Shape posed in its body's frame."""
    kind = geom.get("type", "").lower()
    T = local_transform(geom, where)
    if kind == "box":
        half = _floats(_child(geom, "extents"), 3, where)
        return Shape(name, ShapeKind.BOX, tuple(2 * half), T)
    if kind == "cylinder":
        radius = _floats(_child(geom, "radius"), 1, where)[0]
        height = _floats(_child(geom, "height"), 1, where)[0]
        return Shape(name, ShapeKind.CYLINDER, (radius, height), T @ _CYLINDER_AXIS)
    if kind == "trimesh":
        data = (_child(geom, "data").text or "").split()
        scale = float(data[1]) if len(data) > 1 else 1.0
        return Shape(name, ShapeKind.MESH, (), T, folder / data[0], (scale,) * 3, True)
    raise InputError(f"{where}: geometry type {kind!r} is not read (box, cylinder, trimesh)")


def _bodies(kinbody, folder: Path, placement: np.ndarray, found: dict, where: str) -> None:
    """Add the bodies of a ``<kinbody>`` element (and of kinbodies nested in it) to ``found``."""
    for elem in kinbody:
        tag = elem.tag.lower()
        if tag == "kinbody":
            inner = placement @ local_transform(elem, where)
            _bodies(_resolved(elem, folder), _folder(elem, folder), inner, found, where)
        elif tag == "body":
            name = elem.get("name") or f"body{len(found)}"
            offset = _child(elem, "offsetfrom")
            parent = placement if offset is None else found[offset.text.strip()].pose
            pose = parent @ local_transform(elem, f"{where}: body {name}")
            geoms = [g for g in elem if g.tag.lower() == "geom"]
            shapes = tuple(
                replace(s, pose=pose @ s.pose)
                for s in (
                    _geometry(g, name if len(geoms) == 1 else f"{name}_{k}", folder, f"{where}: body {name}")
                    for k, g in enumerate(geoms)
                )
            )
            found[name] = Body(name, pose, elem.get("enable", "true").lower() != "false", shapes)


def _folder(elem, folder: Path) -> Path:
    f = elem.get("file")
    return folder if f is None else (folder / f).parent


def _resolved(elem, folder: Path):
    """The element itself, or, for ``file="…"``, the included file's root with the element's own children
    merged in: a ``<body>`` of the same name as an included one extends it (its offset, placement and
    further geometry), as OpenRAVE reads an include."""
    f = elem.get("file")
    if f is None:
        return elem
    root = _parse(folder / f)
    included = {b.get("name"): b for b in root if b.tag.lower() == "body"}
    for c in elem:
        target = included.get(c.get("name")) if c.tag.lower() == "body" else None
        if target is None:
            root.append(c)
        else:
            target.extend(list(c))
    return root


def _parse(path: Path):
    try:
        return ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise InputError(f"{path}: cannot read the OpenRAVE file: {e}") from None


def kinbody_bodies(path, placement=None) -> dict[str, Body]:
    """The bodies of an OpenRAVE kinbody or robot file (robot chains from COLLADA are not read: only the
    XML bodies), posed by ``placement`` (default: the file's own frame)."""
    path = Path(path)
    found: dict[str, Body] = {}
    root = _parse(path)
    _bodies(root, path.parent, np.eye(4) if placement is None else np.asarray(placement, float), found,
            str(path))  # fmt: skip
    return found


def environment_bodies(path) -> dict[str, dict[str, Body]]:
    """Per kinbody of an OpenRAVE environment file (by its ``name``, else its file's stem), its bodies in
    the world frame. Robots are left out (their chains are COLLADA)."""
    path = Path(path)
    out: dict[str, dict[str, Body]] = {}
    for elem in _parse(path):
        if elem.tag.lower() != "kinbody":
            continue
        f = elem.get("file")
        name = elem.get("name") or (Path(f).stem.split(".")[0] if f else f"kinbody{len(out)}")
        placement = local_transform(elem, f"{path}: kinbody {name}")
        out[name] = kinbody_bodies(path.parent / f, placement) if f else {}
    return out


def robot_attachments(path, links=tuple(f"link{k}" for k in range(7))) -> dict[str, Body]:
    """The bodies an OpenRAVE robot file attaches to its chain (tools, couplings), each posed in the frame
    of the chain link they hang from (``links``, the COLLADA chain's, all taken as that one frame: the
    attachments of the paper's robot hang from one link)."""
    path = Path(path)
    found: dict[str, Body] = {k: Body(k, np.eye(4), True, ()) for k in links}
    for elem in _parse(path):
        if elem.tag.lower() == "kinbody":
            _bodies(_resolved(elem, path.parent), _folder(elem, path.parent), np.eye(4), found, str(path))
    return {k: v for k, v in found.items() if k not in links}


def manipulator_tcp(path, name: str) -> tuple[str, np.ndarray, np.ndarray]:
    """(effector body, TCP translation in the effector's frame, approach direction in it) of a robot file's
    ``<manipulator name=…>``."""
    for m in _parse(Path(path)):
        if m.tag.lower() == "manipulator" and m.get("name") == name:
            eff = _child(m, "effector").text.strip()
            t = _child(m, "translation")
            d = _child(m, "direction")
            return (
                eff,
                np.zeros(3) if t is None else _floats(t, 3, str(path)),
                np.array([0.0, 0.0, 1.0]) if d is None else _floats(d, 3, str(path)),
            )
    raise InputError(f"{path}: no manipulator {name!r}")
