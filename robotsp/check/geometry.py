"""What the checker reads itself: the URDF's collision elements, joints and limits (its XML, apart from
Pinocchio), the SRDF's disabled pairs, and python-fcl geometry from trimesh meshes and primitives."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import fcl
import numpy as np

from ..errors import InputError, shown


@dataclass(frozen=True, eq=False)
class Body:
    """One collision body: its name, its rigid group (link group, "tool", or the obstacle), the frame of
    the afresh Pinocchio model it moves with (-1: the world), its pose in that frame, its fcl object and
    its local axis-aligned bounding box (centre, half extents)."""

    name: str
    group: str
    frame: int
    offset: np.ndarray
    obj: fcl.CollisionObject
    center: np.ndarray
    half: np.ndarray


def tf(T: np.ndarray) -> fcl.Transform:
    return fcl.Transform(np.ascontiguousarray(T[:3, :3]), np.ascontiguousarray(T[:3, 3]))


#: the largest magnitude of a length (m) or angle (rad) in a URDF the checker reads
MAX_MAGNITUDE = 1e6


def _values(elem, attr: str, n: int, where: str, default: str | None = None) -> list[float]:
    """``n`` finite numbers of sane magnitude from an XML attribute; InputError naming it."""
    text = elem.get(attr, default)
    try:
        v = [float(x) for x in (text or "").split()]
    except ValueError:
        v = []
    if len(v) != n or not all(abs(x) < MAX_MAGNITUDE for x in v):
        raise InputError(
            f"{where}: {attr} must be {n} finite number(s) below {MAX_MAGNITUDE:g}; got {shown(text)}"
        )
    return v


def _pose(o, where: str) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    if o is not None:
        T[:3, 3] = _values(o, "xyz", 3, where, "0 0 0")
        T[:3, :3] = Rotation.from_euler("xyz", _values(o, "rpy", 3, where, "0 0 0")).as_matrix()
    return T


def tree_fault(links: list[str], joints: list[tuple[str, str, str]]) -> str | None:
    """Why joints (name, parent, child) over ``links`` do not form one kinematic tree (a loop, a link with
    two parents, an unknown link, several roots), or None."""
    known, parent = set(links), {}
    if len(known) != len(links):
        return "two links share a name"
    for name, p, c in joints:
        if p not in known or c not in known:
            return f"joint {shown(name)} joins an unknown link ({shown(p)} -> {shown(c)})"
        if c in parent:
            return f"link {shown(c)} is the child of two joints (a kinematic loop)"
        parent[c] = p
    roots = known - set(parent)
    if len(roots) != 1:
        return (
            f"{len(roots)} root links, a URDF has one"
            if roots
            else "every link has a parent: a kinematic loop"
        )
    children: dict[str, list[str]] = {}
    for c, p in parent.items():
        children.setdefault(p, []).append(c)
    below, front = set(roots), list(roots)  # every link must hang below the root
    while front:
        front = [c for p in front for c in children.get(p, ()) if c not in below]
        below.update(front)
    cut = [link for link in links if link not in below]
    return f"link {shown(cut[0])} does not hang below the root: a kinematic loop" if cut else None


@cache
def _trimesh(path: Path):
    from trimesh import Trimesh, load

    try:
        mesh = load(str(path), force="mesh")
    except Exception as e:  # trimesh raises many kinds; the file is what is wrong
        raise InputError(f"mesh file {path} cannot be read: {(str(e) or repr(e)).splitlines()[0]}") from None
    if not isinstance(mesh, Trimesh) or len(mesh.faces) == 0:
        raise InputError(f"mesh file {path} holds no triangle mesh")
    V = np.asarray(mesh.vertices, float)
    if not (np.abs(V) < MAX_MAGNITUDE).all():
        raise InputError(f"mesh file {path}: vertices must be finite and below {MAX_MAGNITUDE:g}")
    if np.linalg.matrix_rank(V - V.mean(axis=0), tol=1e-9 * max(np.ptp(V), 1e-300)) < 3:
        raise InputError(f"mesh file {path} is flat or collinear: it encloses no volume")
    return V, np.asarray(mesh.faces, np.int64)


def _mesh_geometry(path: Path, scale, exact: bool = True):
    """(fcl geometry, vertices) of a mesh file: the triangle mesh, or its convex hull."""
    import trimesh

    V, F = _trimesh(Path(path).resolve())
    V = V * np.asarray(scale, float)
    if not exact:
        hull = trimesh.Trimesh(V, F, process=False).convex_hull
        V, F = np.asarray(hull.vertices, float), np.asarray(hull.faces, np.int64)
        faces = np.hstack([np.full((len(F), 1), 3), F]).ravel()
        return fcl.Convex(V, len(F), faces), V
    bvh = fcl.BVHModel()
    bvh.beginModel(len(V), len(F))
    bvh.addSubModel(V, F)
    bvh.endModel()
    return bvh, V


#: triangles per leaf of the boxes that bound an exact mesh obstacle piecewise
LEAF_TRIANGLES = 64
#: the longest triangle edge, as a fraction of the mesh's largest extent, in those boxes
LEAF_EDGE = 1 / 32


def _bisected(T: np.ndarray, longest: float) -> np.ndarray:
    """Triangles (F, 3, 3) halved at the midpoint of their longest edge until no edge exceeds ``longest``:
    the same surface, in pieces small enough to be bounded tightly."""
    done = []
    while len(T):
        edges = np.linalg.norm(T[:, [1, 2, 0]] - T, axis=-1)  # edge k joins corners k and k+1
        long = edges.max(axis=1) > longest
        done.append(T[~long])
        T, k = T[long], edges[long].argmax(axis=1)
        a = T[np.arange(len(T)), k]
        b = T[np.arange(len(T)), (k + 1) % 3]
        c = T[np.arange(len(T)), (k + 2) % 3]
        m = (a + b) / 2
        T = np.concatenate([np.stack([a, m, c], axis=1), np.stack([m, b, c], axis=1)])
    return np.concatenate(done)


def mesh_parts(path: Path, scale, leaf: int = LEAF_TRIANGLES) -> tuple[np.ndarray, np.ndarray]:
    """(centres, half extents), each (K, 3), of boxes in the mesh's frame that together bound every
    triangle of an exact mesh: its triangles bisected to short edges, then split at the median centroid
    along the longest side until a leaf holds at most ``leaf``. A distance to the mesh's triangles is at
    least the distance to the nearest box, a far tighter bound than one box around a large mesh. Computed
    once per mesh (as its file is read once) and scale; the arrays are read-only."""
    return _mesh_parts(Path(path).resolve(), tuple(float(x) for x in np.ravel(scale)), int(leaf))


@cache
def _mesh_parts(path: Path, scale: tuple, leaf: int) -> tuple[np.ndarray, np.ndarray]:
    V, F = _trimesh(path)
    V = V * np.asarray(scale, float)
    T = _bisected(V[F], LEAF_EDGE * float(np.ptp(V, axis=0).max()))
    lo, hi, mid = T.min(axis=1), T.max(axis=1), T.mean(axis=1)
    boxes, todo = [], [np.arange(len(T))]
    while todo:
        idx = todo.pop()
        blo, bhi = lo[idx].min(axis=0), hi[idx].max(axis=0)
        if len(idx) <= leaf:
            boxes.append(((blo + bhi) / 2, (bhi - blo) / 2))
            continue
        axis = int(np.argmax(bhi - blo))
        order = np.argsort(mid[idx, axis], kind="stable")
        half = len(idx) // 2
        todo += [idx[order[:half]], idx[order[half:]]]
    c, h = map(np.array, zip(*boxes))
    c.setflags(write=False), h.setflags(write=False)
    return c, h


def _primitive(kind: str, size) -> tuple:
    """(fcl geometry, local AABB half extents) of a box (edges), sphere (radius) or cylinder (radius,
    length)."""
    if kind == "box":
        return fcl.Box(*size), np.asarray(size, float) / 2
    if kind == "sphere":
        return fcl.Sphere(*size), np.full(3, size[0])
    if kind == "cylinder":
        return fcl.Cylinder(*size), np.array([size[0], size[0], size[1] / 2])
    raise InputError(f"unknown primitive {kind!r}")


def geometry(kind: str, size=(), mesh=None, scale=(1, 1, 1), exact: bool = True):
    """(fcl geometry, AABB centre, AABB half extents) in the body's own frame."""
    if kind == "mesh":
        geom, V = _mesh_geometry(mesh, scale, exact)
        lo, hi = V.min(axis=0), V.max(axis=0)
        return geom, (lo + hi) / 2, (hi - lo) / 2
    geom, half = _primitive(kind, size)
    return geom, np.zeros(3), half


class Urdf:
    """What the checker reads from the URDF itself: links' collision elements, joints' parent and child
    links, types and position limits; InputError when it is not one kinematic tree of sane numbers."""

    def __init__(self, path: Path, packages: dict, package_dirs):
        try:
            root = ET.parse(path).getroot()
        except (ET.ParseError, OSError) as e:
            raise InputError(f"URDF {path} cannot be read: {shown(str(e))}") from None
        self.path, self.packages, self.package_dirs = path, packages, [Path(d) for d in package_dirs]
        links = [link.get("name") for link in root.findall("link")]
        self.joints = {}  # name -> (type, parent link, child link, lower, upper)
        for j in root.findall("joint"):
            self.joints[j.get("name")] = self._joint(j)
        fault = tree_fault(links, [(n, j[1], j[2]) for n, j in self.joints.items()])
        if fault:
            raise InputError(f"URDF {path} is not a kinematic tree: {fault}")
        self.collisions = {}  # link -> [(kind, size, mesh, scale, origin)]
        for link in root.findall("link"):
            self.collisions[link.get("name")] = [self._collision(c) for c in link.findall("collision")]

    def _joint(self, j) -> tuple:
        where = f"URDF {self.path}: joint {shown(j.get('name'))}"
        parent, child, lim = j.find("parent"), j.find("child"), j.find("limit")
        if parent is None or child is None:
            raise InputError(f"{where} needs a <parent> and a <child> link")
        lo = _values(lim, "lower", 1, where, "0")[0] if lim is not None else -np.inf
        hi = _values(lim, "upper", 1, where, "0")[0] if lim is not None else np.inf
        if j.get("type") == "continuous":
            lo, hi = -np.inf, np.inf
        return j.get("type"), parent.get("link"), child.get("link"), lo, hi

    def _collision(self, c):
        where = f"URDF {self.path}: <collision>"
        origin = _pose(c.find("origin"), where)
        g = c.find("geometry")
        if g is None or len(g) != 1:
            raise InputError(f"{where} needs one <geometry> with one shape")
        (shape,) = list(g)
        if shape.tag == "mesh":
            scale = _values(shape, "scale", 3, where, "1 1 1")
            return "mesh", (), self.resolve(shape.get("filename") or ""), scale, origin
        sizes = {"box": ("size", 3), "sphere": ("radius", 1), "cylinder": ("radius", 1)}
        if shape.tag not in sizes:
            raise InputError(f"{where}: geometry <{shown(shape.tag)}> is not supported by the checker")
        size = _values(shape, *sizes[shape.tag], where)
        if shape.tag == "cylinder":
            size += _values(shape, "length", 1, where)
        if not all(v > 0 for v in size):
            raise InputError(f"{where}: a {shape.tag} needs positive sizes, got {size}")
        return shape.tag, size, None, None, origin

    def resolve(self, uri: str) -> Path:
        """The file a mesh URI names: ``package://`` through the description's package map and folders,
        ``file://`` or a path relative to the URDF."""
        if uri.startswith("package://"):
            rest = uri[len("package://") :]
            for prefix, folder in self.packages.items():
                p = prefix.strip("/") + "/"
                if rest.startswith(p):
                    return Path(folder) / rest[len(p) :]
            for root in self.package_dirs:
                if (root / rest).is_file():
                    return root / rest
            raise InputError(f"URDF {self.path}: mesh {uri} not found in the package folders")
        uri = uri[len("file://") :] if uri.startswith("file://") else uri
        p = Path(uri)
        return p if p.is_absolute() else self.path.parent / p


class Groups:
    """Union-find of links: links joined by a fixed (or removed) joint move as one rigid body."""

    def __init__(self, links):
        self.parent = {name: name for name in links}

    def find(self, a):
        while self.parent[a] != a:
            self.parent[a] = self.parent[self.parent[a]]
            a = self.parent[a]
        return a

    def union(self, a, b):
        self.parent[self.find(a)] = self.find(b)


def srdf_pairs(path) -> list[tuple[str, str]]:
    """The link pairs an SRDF's ``disable_collisions`` elements name."""
    if path is None:
        return []
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise InputError(f"SRDF {path} cannot be read: {shown(str(e))}") from None
    return [(d.get("link1"), d.get("link2")) for d in root.iter("disable_collisions")]
