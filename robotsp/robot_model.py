"""The models of a robot, built from its description: the kinematic model (the URDF's, joints removed,
limits narrowed, standing at its base) and the collision model (meshes or hulls, the tool's shapes on a frame
of their own, the obstacles) with the pairs it checks."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from .collision_geometry import convex_hulls, meshes_from_files
from .collision_pairs import DisabledPair, derive_pairs
from .end_effectors import Tool
from .errors import InputError
from .robot_registry import RobotDescription
from .urdf import load_urdf

#: collision group of the tool's shapes (checked against everything but the link it is bolted to)
TOOL_GROUP = "tool"
TOOL_PREFIX, OBSTACLE_PREFIX = "tool:", "obstacle:"
#: between an obstacle's name and the number of one of its pieces (``Shape.coal_geometries``); names are
#: letters, digits, '_', '-' and '.', so it is no part of one
PIECE_SEPARATOR = "#"
#: m: bodies closer than this count as colliding. Contact itself is not trusted: coal's GJK can miss a
#: sub-millimetre penetration of two hulls, so a configuration at contact could pass one check and fail the
#: next, 1 mrad away (the VS060's flange sits flush against its forearm's hull over whole wrist ranges).
CONTACT_MARGIN = 1e-3


def arm_models(desc: RobotDescription, base, limits, what: str):
    """The arm's kinematic model (reduced, joint limits narrowed to ``limits``, standing at ``base``) and
    collision model (meshes, or hulls if the description asks), checked to be an arm of at least 6 joints with
    its base and flange frames: (model, collision model, base as a 4×4 array, base frame name)."""
    model, cmodel = load_urdf(
        desc.urdf_path, packages=desc.package_map, package_dirs=desc.package_dirs, name=desc.name
    )
    if limits is not None:
        _narrow(model, limits, what)
    if desc.removed_joints:
        missing = [j for j in desc.removed_joints if not model.existJointName(j)]
        if missing:
            raise InputError(f"{what}: no joint(s) {missing} to remove in {desc.urdf_path}")
        ids = [model.getJointId(j) for j in desc.removed_joints]
        model, (cmodel,) = pin.buildReducedModel(model, [cmodel], ids, pin.neutral(model))
    for g in [g.name for g in cmodel.geometryObjects if removed_geometry(g.name, desc)]:
        cmodel.removeGeometryObject(g)
    cmodel = meshes_from_files(cmodel)
    if desc.convex:
        cmodel = convex_hulls(cmodel)
    base = np.array(base, dtype=float)
    if base.shape != (4, 4) or not np.isfinite(base).all():
        raise InputError(f"{what}: base must be a finite 4×4 pose")
    _place(model, cmodel, pin.SE3(base))
    base_name = desc.base_frame or _root_link(model)
    for frame, role in ((base_name, "base"), (desc.flange, "flange")):
        if not model.existFrame(frame):
            raise InputError(f"{what}: no {role} frame {frame!r} in {desc.urdf_path}")
    if model.nq < 6:
        raise InputError(f"{what}: {model.nq} joints in {desc.urdf_path}; an arm needs a chain of at least 6")
    return model, cmodel, base, base_name


def add_tool_and_obstacles(model, cmodel, desc: RobotDescription, tool: Tool, obstacles) -> tuple[int, int]:
    """Bolt ``tool`` to the flange (its shapes and TCP on a frame of their own, so the SRDF's flange-link
    pairs do not exempt it), add the obstacles and the collision pairs: (flange frame, TCP frame)."""
    flange_id = model.getFrameId(desc.flange)
    flange = model.frames[flange_id]
    mount = model.addFrame(
        pin.Frame("tool", flange.parentJoint, flange_id, flange.placement, pin.FrameType.OP_FRAME)
    )
    tcp = model.addFrame(
        pin.Frame(
            "tcp", flange.parentJoint, mount, flange.placement * pin.SE3(tool.tcp), pin.FrameType.OP_FRAME
        )
    )
    for s in tool.shapes:
        cmodel.addGeometryObject(
            pin.GeometryObject(
                f"{TOOL_PREFIX}{s.name}",
                flange.parentJoint,
                mount,
                flange.placement * pin.SE3(s.pose),
                s.coal_geometry(),
            )
        )
    for ob in obstacles:
        pieces = ob.coal_geometries()
        for k, geometry in enumerate(pieces):
            name = f"{OBSTACLE_PREFIX}{ob.name}" + (f"{PIECE_SEPARATOR}{k}" if len(pieces) > 1 else "")
            cmodel.addGeometryObject(pin.GeometryObject(name, 0, 0, pin.SE3(ob.pose), geometry))
    _add_collision_pairs(model, cmodel, desc, _link_of_joint(model, flange.parentJoint))
    return flange_id, tcp


def removed_geometry(name: str, desc: RobotDescription) -> bool:
    """Whether the description removes the geometry ``name`` (by prefix)."""
    return any(name.startswith(p) for p in desc.removed_geometries)


def derived_pairs(model, cmodel, desc: RobotDescription, home, lower, upper) -> tuple[DisabledPair, ...]:
    """Remove from ``cmodel`` the pairs that need no check (link pairs only without an SRDF; obstacles a
    link rests on always)."""
    groups = [_group(model, g) for g in cmodel.geometryObjects]
    pairs = derive_pairs(model, cmodel, groups, home, lower, upper, links=desc.srdf is None,
                         settings=replace(desc.pair_settings, margin=CONTACT_MARGIN))  # fmt: skip
    off = {frozenset((p.first, p.second)) for p in pairs}
    keep = [(cp.first, cp.second) for cp in cmodel.collisionPairs]
    keep = [(i, j) for i, j in keep if frozenset((groups[i], groups[j])) not in off]
    cmodel.removeAllCollisionPairs()
    for i, j in keep:
        cmodel.addCollisionPair(pin.CollisionPair(i, j))
    return pairs


def _narrow(model: pin.Model, limits, what: str) -> None:
    """Narrow the model's joint position limits to ``limits`` = (lower, upper), within the URDF's (a value
    beyond the URDF's limit keeps the URDF's)."""
    lo, hi = (np.asarray(v, dtype=float) for v in limits)
    if (
        lo.shape != (model.nq,)
        or hi.shape != (model.nq,)
        or not (np.isfinite(lo).all() and np.isfinite(hi).all())
    ):
        raise InputError(f"{what}: joint limits need {model.nq} finite lower and upper values")
    if np.any(lo > hi):
        raise InputError(f"{what}: a lower joint limit is above its upper one: {lo.tolist()} > {hi.tolist()}")
    lo, hi = np.maximum(lo, model.lowerPositionLimit), np.minimum(hi, model.upperPositionLimit)
    if np.any(lo > hi):
        raise InputError(f"{what}: joint limits {lo.tolist()}…{hi.tolist()} leave no range within the URDF's")
    model.lowerPositionLimit, model.upperPositionLimit = lo, hi


def _place(model: pin.Model, cmodel: pin.GeometryModel, base: pin.SE3) -> None:
    """Stand the arm at ``base`` in the world: everything fixed to the world moves with it."""
    if base.isIdentity():
        return
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = base * model.jointPlacements[j]
    for f in model.frames:
        if f.parentJoint == 0 and f.name != "universe":
            f.placement = base * f.placement
    for g in cmodel.geometryObjects:
        if g.parentJoint == 0:
            g.placement = base * g.placement


def _root_link(model: pin.Model) -> str:
    """The URDF's root link: the first body frame fixed to the world."""
    for f in model.frames:
        if f.parentJoint == 0 and f.type == pin.FrameType.BODY:
            return f.name
    raise InputError(f"robot {model.name}: the URDF has no root link")


def body_name(geometry_name: str) -> str:
    """The body a collision geometry belongs to: an obstacle piece's obstacle (``obstacle:jig#3`` is
    ``obstacle:jig``), else the geometry's own name."""
    return geometry_name.split(PIECE_SEPARATOR, 1)[0]


def _link_of_joint(model: pin.Model, joint: int) -> str:
    """The link (body frame) a joint moves: the one the flange is fixed to."""
    for f in model.frames:
        if f.parentJoint == joint and f.type == pin.FrameType.BODY:
            return f.name
    return model.names[joint]


def _group(model, g) -> str:
    """The collision group of a geometry: its link, the tool, or the obstacle itself."""
    if g.name.startswith(TOOL_PREFIX):
        return TOOL_GROUP
    if g.name.startswith(OBSTACLE_PREFIX):
        return body_name(g.name)
    return model.frames[g.parentFrame].name


def _add_collision_pairs(model, cmodel, desc: RobotDescription, tool_link: str) -> None:
    """All pairs between bodies of different groups, minus the SRDF's and the description's disabled link
    pairs, links on the same joint, obstacle pairs, and the tool against the links fixed to the flange; the
    floor is not checked against the links that stand on it."""
    groups = [_group(model, g) for g in cmodel.geometryObjects]
    joints = [g.parentJoint for g in cmodel.geometryObjects]
    skip = {frozenset(p) for p in desc.disabled_pairs}
    skip.add(frozenset((TOOL_GROUP, tool_link)))
    skip |= {frozenset((f"{OBSTACLE_PREFIX}floor", link)) for link in desc.standing_links}
    for i in range(len(groups)):
        for j in range(i + 1, len(groups)):
            a, b = groups[i], groups[j]
            if a == b or frozenset((a, b)) in skip:
                continue
            if a.startswith(OBSTACLE_PREFIX) and b.startswith(OBSTACLE_PREFIX):
                continue
            obstacle = a.startswith(OBSTACLE_PREFIX) or b.startswith(OBSTACLE_PREFIX)
            if joints[i] == joints[j] and not obstacle:
                continue  # links fixed to each other, or the tool and a link fixed to the flange
            cmodel.addCollisionPair(pin.CollisionPair(i, j))
    if desc.srdf_path is not None:
        if not Path(desc.srdf_path).is_file():
            raise InputError(f"robot {desc.name}: SRDF file {desc.srdf_path} does not exist")
        pin.removeCollisionPairs(model, cmodel, str(desc.srdf_path), False)
