"""Mesh collision geometries read right, and their convex hulls.

A hull is a conservative stand-in for a link's mesh (never smaller, so no collision is missed) and GJK on
a few hundred hull points is about two orders of magnitude faster than BVH mesh-mesh tests."""

from __future__ import annotations

import coal
import pinocchio as pin

from .errors import InputError
from .shapes import mesh_bvh


def meshes_from_files(geometry_model: pin.GeometryModel) -> pin.GeometryModel:
    """A copy of ``geometry_model`` whose meshes are read again from their files with trimesh.

    coal's loader (assimp) restarts the triangle indices of every sub-mesh of a multi-mesh COLLADA file
    (the VS060's base and forearm), so its triangles are wrong though its vertices are right."""
    out = geometry_model.copy()
    for g in out.geometryObjects:
        if isinstance(g.geometry, coal.BVHModelBase) and g.meshPath:
            g.geometry = mesh_bvh(g.meshPath, g.meshScale)
    return out


def convex_hulls(geometry_model: pin.GeometryModel) -> pin.GeometryModel:
    """A copy of ``geometry_model`` whose mesh (BVH) geometries are replaced by their convex hulls; other
    shapes (boxes, cylinders, …) are kept as they are."""
    out = geometry_model.copy()
    for g in out.geometryObjects:
        geom = g.geometry
        if not isinstance(geom, coal.BVHModelBase):
            continue
        if geom.num_vertices < 4:
            raise InputError(
                f"collision mesh {g.name!r} ({g.meshPath}) has {geom.num_vertices} vertices; "
                "a convex hull needs at least 4"
            )
        geom.buildConvexHull(True, "Qt")
        hull = geom.convex
        hull.computeLocalAABB()
        g.geometry = hull
    return out
