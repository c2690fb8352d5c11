"""Rigid collision bodies as data: a box, sphere, cylinder or mesh with a pose, for obstacles and tool
shapes alike, and the coal geometry the collision checks use for each."""

from __future__ import annotations

import hashlib
import importlib.metadata
import io
import zipfile
from dataclasses import dataclass, field
from enum import Enum
from functools import cache
from pathlib import Path

import coal
import numpy as np

from .errors import InputError, shown
from .paths import cache_root, write_atomically


class ShapeKind(Enum):
    """What a shape is; ``SIZE_VALUES`` says how many size numbers each takes."""

    BOX = "box"  # x, y, z edge lengths
    SPHERE = "sphere"  # radius
    CYLINDER = "cylinder"  # radius, length along its z
    MESH = "mesh"  # a mesh file (STL, OBJ, PLY, DAE), scaled


SIZE_VALUES = {ShapeKind.BOX: 3, ShapeKind.SPHERE: 1, ShapeKind.CYLINDER: 2, ShapeKind.MESH: 0}
#: the largest size, coordinate or scale (m) a shape may have: larger ones are typing errors
MAX_MAGNITUDE = 1e6
#: an exact mesh collides as pieces of at most this many triangles: the broad phase culls the pieces far
#: from a body, where a whole mesh's box spans the workspace (the paper's jig, 5,000 triangles in 8 pieces,
#: checks 2.4× faster; the answers are the same, as the triangles are)
MAX_PIECE_TRIANGLES = 1000


@dataclass(frozen=True, eq=False)
class Shape:
    """A rigid body: ``kind`` and ``size`` (see ShapeKind), its 4×4 ``pose`` in the frame it belongs to
    (the world for an obstacle, the flange for a tool shape), and for a mesh its file and per-axis
    ``scale``. A mesh collides as its convex hull unless ``exact`` (then as the triangle mesh itself)."""

    name: str
    kind: ShapeKind
    size: tuple = ()
    pose: np.ndarray = field(default_factory=lambda: np.eye(4))
    mesh: Path | None = None
    scale: tuple = (1.0, 1.0, 1.0)
    exact: bool = False

    def __post_init__(self):
        what = f"shape {shown(self.name)}"
        try:
            kind = ShapeKind(self.kind)
        except ValueError:
            choices = ", ".join(k.value for k in ShapeKind)
            raise InputError(f"{what}: unknown shape {shown(self.kind)}; choose one of {choices}") from None
        need = SIZE_VALUES[kind]
        size = _floats(self.size, f"{what}: a {kind.value} needs {need} positive size value(s) below 1e6")
        if len(size) != need or not all(0 < s < MAX_MAGNITUDE for s in size):
            raise InputError(f"{what}: a {kind.value} needs {need} positive size value(s), got {shown(size)}")
        size = tuple(float(s) for s in size)
        pose = np.array(_floats(self.pose, f"{what}: pose must be a finite 4×4 matrix"))
        if pose.shape != (4, 4) or not (np.abs(pose) < MAX_MAGNITUDE).all():
            raise InputError(f"{what}: pose must be a finite 4×4 matrix, entries below {MAX_MAGNITUDE:g}")
        scale = np.broadcast_to(_floats(self.scale, f"{what}: scale must be 3 positive numbers"), (3,))
        if not ((scale < MAX_MAGNITUDE).all() and (scale > 0).all()):
            raise InputError(f"{what}: scale must be positive and below 1e6, got {shown(self.scale)}")
        mesh = None if self.mesh is None else Path(self.mesh)
        if (kind is ShapeKind.MESH) != (mesh is not None):
            raise InputError(f"{what}: a mesh file is given exactly when the shape is a mesh")
        if mesh is not None and not mesh.is_file():
            raise InputError(f"{what}: mesh file not found: {mesh}")
        for attr, val in (
            ("kind", kind),
            ("size", size),
            ("pose", pose),
            ("mesh", mesh),
            ("scale", tuple(float(s) for s in scale)),
            ("exact", bool(self.exact)),
        ):
            object.__setattr__(self, attr, val)

    def coal_geometry(self):
        """The coal collision geometry of this shape in its own frame (a mesh's hull unless exact)."""
        if self.kind is ShapeKind.BOX:
            return coal.Box(*self.size)
        if self.kind is ShapeKind.SPHERE:
            return coal.Sphere(*self.size)
        if self.kind is ShapeKind.CYLINDER:
            return coal.Cylinder(*self.size)
        bvh = bvh_model(*mesh_arrays(self.mesh, self.scale))
        if self.exact:
            return bvh
        bvh.buildConvexHull(True, "Qt")
        hull = bvh.convex
        hull.computeLocalAABB()
        return hull

    def coal_geometries(self) -> tuple:
        """The coal geometries this shape collides as: an exact mesh's pieces (``mesh_pieces``), else the
        one ``coal_geometry``."""
        if self.kind is not ShapeKind.MESH or not self.exact:
            return (self.coal_geometry(),)
        return _mesh_piece_bvhs(Path(self.mesh).resolve(), tuple(self.scale), MAX_PIECE_TRIANGLES)

    def to_dict(self) -> dict:
        d = {"name": self.name, "kind": self.kind.value, "size": list(self.size), "pose": self.pose.tolist()}
        if self.mesh is not None:
            d.update(mesh=str(self.mesh), scale=list(self.scale), exact=self.exact)
        return d


def _floats(value, message: str) -> np.ndarray:
    """``value`` as a float array (1-D at least), or InputError(message) for text, None, ragged or
    overflowing values."""
    try:
        return np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError, OverflowError):
        raise InputError(message) from None


def mesh_fault(vertices: np.ndarray, faces: np.ndarray) -> str | None:
    """Why vertex and face arrays are no mesh coal can take (non-finite or huge coordinates, faces naming
    missing vertices, all vertices on a plane or a line), or None."""
    if not (np.abs(vertices) < MAX_MAGNITUDE).all():
        return f"vertex coordinates must be finite and below {MAX_MAGNITUDE:g}"
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices)):
        return "a face names a vertex the mesh does not have"
    centred = vertices - vertices.mean(axis=0)
    extent = float(np.abs(centred).max()) if centred.size else 0.0
    if extent == 0 or np.linalg.matrix_rank(centred, tol=1e-9 * extent) < 3:
        return "flat or collinear: its vertices enclose no volume"
    return None


@cache
def _mesh(path: Path):
    """A mesh file's arrays: from robotsp's cache when it holds them for these bytes, else read with trimesh
    (imported only then: it takes longer to import than the rest of a cell to load) and cached."""
    try:
        data = path.read_bytes()
    except OSError as e:
        raise InputError(f"mesh file {path} cannot be read: {e.strerror or type(e).__name__}") from None
    cached = _mesh_cache_file(path, data)
    arrays = _cached_mesh(cached)
    if arrays is None:
        arrays = _read_mesh(path)
        try:
            buf = io.BytesIO()
            np.savez(buf, vertices=arrays[0], faces=arrays[1])
            write_atomically(cached, buf.getvalue())
        except OSError:  # a read-only or full cache folder: the mesh is read again next time
            pass
    return arrays


def _mesh_cache_file(path: Path, data: bytes) -> Path:
    """The cache file of a mesh: keyed by its bytes, its format (the suffix) and the trimesh that read it."""
    key = hashlib.sha256(f"{path.suffix.lower()}\0{importlib.metadata.version('trimesh')}\0".encode())
    key.update(data)
    return cache_root() / "meshes" / f"{key.hexdigest()[:32]}.npz"


def _cached_mesh(cached: Path) -> tuple[np.ndarray, np.ndarray] | None:
    """The arrays a cache file holds, or None when it is missing, unreadable or not a valid mesh."""
    try:
        with np.load(cached, allow_pickle=False) as z:
            vertices, faces = np.asarray(z["vertices"], dtype=float), np.asarray(z["faces"])
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None
    shaped = vertices.ndim == faces.ndim == 2 and vertices.shape[1] == faces.shape[1] == 3
    if not shaped or faces.dtype.kind != "i" or len(faces) == 0 or len(vertices) < 4:
        return None
    if mesh_fault(vertices, faces):
        return None
    return vertices, faces.astype(np.int64)


def _read_mesh(path: Path) -> tuple[np.ndarray, np.ndarray]:
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as e:  # trimesh raises many kinds; the file is what is wrong
        reason = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise InputError(f"mesh file {path} cannot be read: {reason}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0 or len(mesh.vertices) < 4:
        raise InputError(f"mesh file {path} holds no triangle mesh (at least 4 vertices and 1 face)")
    vertices, faces = np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int64)
    fault = mesh_fault(vertices, faces)
    if fault:
        raise InputError(f"mesh file {path}: {fault}")
    return vertices, faces


def mesh_arrays(path, scale=(1.0, 1.0, 1.0)) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (V,3) scaled, faces (F,3)) of a mesh file, read with trimesh once per process and once per
    content (robotsp's cache folder, ``robotsp.paths.cache_root``)."""
    vertices, faces = _mesh(Path(path).resolve())
    return vertices * np.asarray(scale, dtype=float), faces


def mesh_bvh(path, scale=(1.0, 1.0, 1.0)) -> coal.BVHModelOBBRSS:
    """The coal BVH of a mesh file (``mesh_arrays``), built once per process and file and shared by every
    model that collides it: coal's queries only read a BVH, and building one costs milliseconds per link."""
    return _mesh_bvh(Path(path).resolve(), tuple(float(s) for s in np.asarray(scale, dtype=float)))


@cache
def _mesh_bvh(path: Path, scale: tuple[float, ...]) -> coal.BVHModelOBBRSS:
    return bvh_model(*mesh_arrays(path, scale))


@cache
def _mesh_piece_bvhs(path: Path, scale: tuple[float, ...], max_triangles: int) -> tuple:
    return tuple(bvh_model(v, f) for v, f in mesh_pieces(*mesh_arrays(path, scale), max_triangles))


def mesh_pieces(vertices: np.ndarray, faces: np.ndarray, max_triangles: int = MAX_PIECE_TRIANGLES) -> list:
    """The triangles of a mesh split in halves at the median of their centroids along the longest extent,
    until each piece has at most ``max_triangles``: [(vertices, faces)], together the mesh's triangles."""
    if len(faces) <= max_triangles:
        return [(vertices, faces)]
    centroids = vertices[faces].mean(axis=1)
    order = np.argsort(centroids[:, int(np.argmax(np.ptp(centroids, axis=0)))], kind="stable")
    half = len(faces) // 2
    pieces = []
    for part in (faces[order[:half]], faces[order[half:]]):
        used, local = np.unique(part, return_inverse=True)
        pieces += mesh_pieces(vertices[used], local.reshape(part.shape), max_triangles)
    return pieces


def bvh_model(vertices: np.ndarray, faces: np.ndarray) -> coal.BVHModelOBBRSS:
    """A coal triangle mesh (BVH) from vertex and face arrays. OBBRSS, though OBB trees check a third faster
    against convex links: coal's distance to an OBB tree culls nothing and prints a line per volume (the
    resting depth of ``collision_pairs`` measures one), and with the contact margin an OBB tree freed one
    configuration of 21,048 that OBBRSS finds within it (the UR5 in the paper's scene at π/12)."""
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(faces), len(vertices))
    bvh.addVertices(np.ascontiguousarray(vertices, dtype=float))
    bvh.addTriangles(np.ascontiguousarray(faces, dtype=np.int64))
    bvh.endModel()
    bvh.computeLocalAABB()  # the broad phase culls by it: a mesh without one would never collide
    return bvh
