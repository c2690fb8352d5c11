"""The robot: an arm from its description, with its tool and a scene, its limits, home, collision model and
analytic IK. A ``Robot`` is immutable data; a ``RobotWorker`` holds one thread's scratch space."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import pinocchio as pin

from .collision_geometry import meshes_from_files
from .collision_pairs import DisabledPair, PairSettings, Reason
from .end_effectors import Tool
from .errors import InputError
from .kinematics import AnalyticIK, joint_grid
from .robot_model import (
    CONTACT_MARGIN,
    add_tool_and_obstacles,
    arm_models,
    body_name,
    derived_pairs,
    removed_geometry,
)
from .robot_registry import (
    PAPER_ACCELERATION,
    PAPER_VELOCITY,
    ROBOTS,
    TRACK_ACCELERATION,
    RobotDescription,
    urdf_description,
)
from .shapes import Shape
from .urdf import mesh_loader
from .validate import joint_vector, number


@dataclass(frozen=True, eq=False)
class Robot:
    """An arm ready for RoboTSP: Pinocchio model, collision model (arm, tool, scene), the flange and TCP
    frames, joint position/velocity/acceleration limits, home, tool and obstacles, and where its base stands
    in the world (``base``, 4×4). Immutable: collision checks with reusable scratch space go through
    ``worker()``."""

    name: str
    description: RobotDescription
    model: pin.Model
    collision_model: pin.GeometryModel
    flange_frame: int
    tool_frame: int
    base_frame: int
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    home: np.ndarray
    tool: Tool
    obstacles: tuple[Shape, ...] = ()
    base: np.ndarray = field(default_factory=lambda: np.eye(4))
    unchecked: tuple[DisabledPair, ...] = ()
    #: bodies closer than this (m) count as colliding in every check robotsp plans with
    contact_margin: float = CONTACT_MARGIN

    @property
    def dof(self) -> int:
        return self.model.nq

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The names of the joints, in configuration order."""
        return tuple(self.model.names[j] for j in range(1, self.model.njoints))

    @property
    def flange_name(self) -> str:
        return self.model.frames[self.flange_frame].name

    @property
    def base_pose(self) -> np.ndarray:
        """4×4 pose of the arm's base frame in the world."""
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, pin.neutral(self.model))
        return data.oMf[self.base_frame].homogeneous.copy()

    @cached_property
    def visual_model(self) -> pin.GeometryModel:
        """The arm's visual meshes (for the viewer), loaded on first use: parsing them takes a while."""
        desc = self.description
        xml = _urdf_text(desc)
        vmodel = pin.buildGeomFromUrdfString(
            self.model,
            xml,
            pin.GeometryType.VISUAL,
            package_dirs=desc.package_dirs,
            mesh_loader=mesh_loader(),
        )
        for g in [g.name for g in vmodel.geometryObjects if removed_geometry(g.name, desc)]:
            vmodel.removeGeometryObject(g)
        return meshes_from_files(vmodel)

    def ik(self, step: float | None = None) -> AnalyticIK:
        """The analytic IK of the flange; a 7-DoF arm's locked joint takes the values of the grid of
        ``step`` within its limits (the same discretisation as the free DoF), a linear track's the grid of
        the description's ``track_step`` (m)."""
        desc = self.description
        track = prismatic_joints(self.model)
        if desc.locked_joint is None and len(track) == 1 and self.dof == 7:
            return self._track_ik
        if desc.locked_joint is None:
            return self._ik6
        if step is None:
            raise InputError(
                f"robot {self.name}: its IK locks joint {desc.locked_joint + 1}; give a step size"
            )
        return self._locked_ik(desc.locked_joint, step)

    @cached_property
    def _track_ik(self) -> AnalyticIK:
        """The IK of a 6R arm on a linear track: the arm's solutions at each ``track_step`` (m) position."""
        (k,) = prismatic_joints(self.model)
        return self._locked_ik(k, self.description.track_step)

    def _locked_ik(self, k: int, step: float) -> AnalyticIK:
        """The IK of the other joints at each value of joint ``k`` on a grid of ``step`` within its limits."""
        values = joint_grid(self.lower[k], self.upper[k], step)
        return AnalyticIK(
            self.model,
            self.model.frames[self.base_frame].name,
            self.flange_name,
            name=self.name,
            locked_joint=k,
            locked_values=tuple(values),
        )

    @cached_property
    def _ik6(self) -> AnalyticIK:
        return AnalyticIK(
            self.model, self.model.frames[self.base_frame].name, self.flange_name, name=self.name
        )

    def worker(self, num_threads: int = 1, margin: float | None = None) -> RobotWorker:
        """Scratch space for collision checks and kinematics; one per thread (they are not shared). Bodies
        closer than ``margin`` (m) count as colliding; 0 checks contact itself (to verify samples)."""
        return RobotWorker(self, num_threads, self.contact_margin if margin is None else margin)

    def within_limits(self, Q) -> np.ndarray:
        Q = np.atleast_2d(Q)
        return np.all((Q >= self.lower - 1e-9) & (Q <= self.upper + 1e-9), axis=1)

    def tool_pose(self, q) -> np.ndarray:
        """4×4 pose of the TCP frame (x = approach axis) in the world at q."""
        return _tool_pose(self, self.model.createData(), q)

    def tool_positions(self, Q) -> np.ndarray:
        """(N,3) TCP positions for a batch of configurations."""
        data = self.model.createData()
        return np.array([_tool_pose(self, data, q)[:3, 3] for q in np.atleast_2d(Q)]).reshape(-1, 3)

    @cached_property
    def joint_weights(self) -> np.ndarray:
        """Per joint, an upper bound on the distance of any robot point (tool included) from that joint's
        axis: the chain of joint-to-joint distances out to each distal link plus that link's bounding radius.

        A joint step Δq_k moves no point more than weight_k·|Δq_k|; used by the euclidean metric and to
        choose collision-check resolution."""
        m = self.model
        # bounding radius of each joint's rigid body about its joint origin, from the collision geometry
        radius = np.zeros(m.njoints)
        for g in self.collision_model.geometryObjects:
            if g.parentJoint == 0:
                continue
            geom = g.geometry.clone()
            geom.computeLocalAABB()
            r = np.linalg.norm(g.placement.act(np.asarray(geom.aabb_center))) + geom.aabb_radius
            radius[g.parentJoint] = max(radius[g.parentJoint], r)
        link = np.array([np.linalg.norm(m.jointPlacements[j].translation) for j in range(m.njoints)])
        w = np.zeros(self.dof)
        for k in range(1, m.njoints):
            reach, best = 0.0, radius[k]
            for j in range(k + 1, m.njoints):  # a serial chain: joint j's parent is j-1
                reach += link[j]
                best = max(best, reach + radius[j])
            w[m.joints[k].idx_q] = best
        w[prismatic_joints(m)] = 1.0  # a track's step moves every point by exactly that distance
        return w

    def with_obstacles(self, obstacles) -> Robot:
        """This robot, its limits and contact margin as they are, in a scene with the given obstacles
        (replacing any it had)."""
        robot = assemble(
            self.description,
            self.tool,
            tuple(obstacles),
            self.velocity,
            self.acceleration,
            self.home,
            self.base,
            (self.lower, self.upper),
        )
        return replace(robot, contact_margin=self.contact_margin)

    def to_dict(self) -> dict:
        """What a solution file records of the robot, so anyone can check it with their own kinematics."""
        desc = self.description
        return {
            "robot": desc.name if desc.name in ROBOTS else str(desc.urdf_path),
            "flange_frame": self.flange_name,
            "tool_pose": self.tool.tcp.tolist(),
            "base": self.base.tolist(),
            "tool": self.tool.name,
        }


def _tool_pose(robot: Robot, data: pin.Data, q) -> np.ndarray:
    pin.framesForwardKinematics(robot.model, data, np.asarray(q, float))
    return data.oMf[robot.tool_frame].homogeneous.copy()


class RobotWorker:
    """One thread's scratch space for a Robot: Pinocchio data and the batched collision pool.

    Create one per thread (``robot.worker()``); a worker is not safe to share between threads."""

    def __init__(self, robot: Robot, num_threads: int = 1, margin: float = CONTACT_MARGIN):
        self.robot = robot
        self.margin = number(margin, "collision margin (m)", low=0.0)
        self.num_threads = int(num_threads)
        self._data = robot.model.createData()
        # the broad phase (AABB tree) culls far pairs; same answers as pair-by-pair checks, ~3× faster
        self._pool = pin.BroadPhaseManagerPool_DynamicAABBTreeCollisionManager(
            robot.model, robot.collision_model, self.num_threads
        )
        for gdata in self._pool.getGeometryDatas():
            _with_margin(gdata, self.margin)

    def in_collision(self, Q) -> np.ndarray:
        """Bool (N,): True where configuration Q[i] collides (self, tool, or scene) or comes within
        the worker's margin of it, batched in C++."""
        return self._check(Q, stop_at_first=False)

    def _check(self, Q, *, stop_at_first: bool) -> np.ndarray:
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        if Q.shape[1] != self.robot.dof:
            raise InputError(f"configurations must have {self.robot.dof} joints, got shape {Q.shape}")
        if len(Q) == 0:
            return np.zeros(0, dtype=bool)
        res = pin.computeCollisionsInParallel(
            self.num_threads, self._pool, np.asfortranarray(Q.T), True, stop_at_first
        )
        return np.asarray(res, dtype=bool)

    def in_collision_once_per_pose(self, Q) -> np.ndarray:
        """As ``in_collision``, checking once the configurations that differ only by whole turns of revolute
        joints (the same pose: IK's 2π copies; a third of the paper cell's candidates)."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        if len(Q) < 2:
            return self.in_collision(Q)
        pose = Q.copy()
        turning = np.ones(Q.shape[1], dtype=bool)
        turning[prismatic_joints(self.robot.model)] = False
        pose[:, turning] = np.mod(Q[:, turning] + np.pi, 2 * np.pi) - np.pi
        first, copy_of = first_of_each(np.round(pose, 9))
        return self.in_collision(Q[first])[copy_of]

    def in_collision_until_first(self, Q) -> np.ndarray:
        """As ``in_collision``, but stopping at the first colliding configuration (the rows after it read
        False): the answer to "does any of these collide?" at a fraction of the cost when one does."""
        return self._check(Q, stop_at_first=True)

    def colliding_pairs(self, q) -> list[tuple[str, str]]:
        """Names of the geometry pairs in collision at q (for messages and debugging)."""
        return colliding_pairs(self.robot, q, self._data, self.margin)

    def tool_pose(self, q) -> np.ndarray:
        return _tool_pose(self.robot, self._data, q)


def first_of_each(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where each distinct row of ``rows`` (N, d) first occurs, and for each row which of those it equals:
    ``np.unique(axis=0)``'s index and inverse (the distinct rows in another order), by a stable sort of the
    columns, several times faster on hundreds of thousands of rows."""
    order = np.lexsort(rows.T[::-1])
    ranked = rows[order]
    starts = np.ones(len(rows), dtype=bool)
    starts[1:] = (ranked[1:] != ranked[:-1]).any(axis=1)
    inverse = np.empty(len(rows), dtype=np.intp)
    inverse[order] = np.cumsum(starts) - 1
    return order[starts], inverse


def _with_margin(gdata: pin.GeometryData, margin: float = CONTACT_MARGIN) -> pin.GeometryData:
    """``gdata`` with every pair's collision request at ``margin`` (m)."""
    for request in gdata.collisionRequests:
        request.security_margin = margin
    return gdata


def colliding_pairs(
    robot: Robot, q, data: pin.Data | None = None, margin: float = CONTACT_MARGIN
) -> list[tuple[str, str]]:
    """Names of the body pairs of ``robot`` in collision (closer than ``margin``, m) at q, each once (an
    obstacle's pieces by the obstacle's name)."""
    cm = robot.collision_model
    gdata = _with_margin(cm.createData(), margin)
    data = robot.model.createData() if data is None else data
    pin.computeCollisions(robot.model, data, cm, gdata, np.asarray(q, float), False)
    names = [body_name(g.name) for g in cm.geometryObjects]
    pairs = (
        (names[cp.first], names[cp.second])
        for k, cp in enumerate(cm.collisionPairs)
        if gdata.collisionResults[k].isCollision()
    )
    return list(dict.fromkeys(pairs))


def load_robot(
    name: str | None = "ur5",
    obstacles=(),
    *,
    tool: Tool | None = None,
    velocity=None,
    acceleration=None,
    home=None,
    base=None,
    urdf=None,
    flange: str | None = None,
    srdf=None,
    package_dirs=(),
    base_frame: str = "",
    limits=None,
) -> Robot:
    """A registered arm (``name``) or a user's (``urdf`` + ``flange`` [+ ``srdf``, ``package_dirs``,
    ``base_frame``]) with its tool (default: the description's), the obstacles, its limits and home
    (default: the description's), standing at ``base`` (4×4 in the world; default: the origin); ``limits``
    (lower, upper) narrows the URDF's joint position limits."""
    if urdf is not None:
        if flange is None:
            raise InputError("a robot from a URDF needs its flange frame (--flange FRAME)")
        desc = urdf_description(urdf, flange, srdf=srdf, package_dirs=package_dirs, base_frame=base_frame)
    else:
        desc = ROBOTS.get(name)
    return assemble(
        desc,
        tool or desc.default_tool,
        tuple(obstacles),
        desc.velocity if velocity is None else velocity,
        desc.acceleration if acceleration is None else acceleration,
        desc.home if home is None else home,
        np.eye(4) if base is None else base,
        limits,
    )


def rederived(robot: Robot, settings: PairSettings) -> Robot:
    """``robot`` with its unchecked pairs derived afresh with ``settings`` (any SRDF it had set aside)."""
    desc = replace(robot.description, srdf=None, pair_settings=settings)
    return assemble(
        desc, robot.tool, robot.obstacles, robot.velocity, robot.acceleration, robot.home, robot.base
    )


def _urdf_text(desc: RobotDescription) -> str:
    """The URDF with its mapped ``package://`` prefixes resolved (the file itself is left as it is)."""
    from .urdf import resolve_packages

    return resolve_packages(desc.urdf_path, desc.package_map, desc.name, desc.package_dirs)


def assemble(
    desc: RobotDescription, tool: Tool, obstacles, velocity, acceleration, home, base, limits=None
) -> Robot:
    """Build the Robot of a description: model (reduced, placed at ``base``), collision model (hulls if the
    description asks, tool shapes on their own frame, obstacles) and collision pairs, limits (the URDF's,
    narrowed by ``limits`` = (lower, upper) where given) and home."""
    what = f"robot {desc.name}"
    model, cmodel, base, base_name = arm_models(desc, base, limits, what)
    flange_id, tcp = add_tool_and_obstacles(model, cmodel, desc, tool, obstacles)

    nq = model.nq
    vel = joint_vector(_limits(model, velocity, PAPER_VELOCITY, model.velocityLimit), f"{what}: velocity", nq)
    acc = joint_vector(
        _limits(model, acceleration, PAPER_ACCELERATION, np.full(nq, TRACK_ACCELERATION)),
        f"{what}: acceleration",
        nq,
    )
    lower, upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    home = (lower + upper) / 2 if len(home) == 0 else np.asarray(home, dtype=float)
    if home.shape != (nq,) or not np.isfinite(home).all():
        raise InputError(f"{what}: home must have {nq} finite values, got {home.tolist()}")
    if not (home >= lower - 1e-9).all() or not (home <= upper + 1e-9).all():
        raise InputError(f"{what}: home {home.tolist()} is outside the joint limits")
    unchecked = derived_pairs(model, cmodel, desc, home, lower, upper)
    robot = Robot(
        desc.name,
        desc,
        model,
        cmodel,
        flange_id,
        tcp,
        model.getFrameId(base_name),
        lower,
        upper,
        vel,
        acc,
        home,
        tool,
        tuple(obstacles),
        base,
        unchecked,
    )
    if not robot.within_limits(home)[0]:
        raise InputError(f"{what}: home {home.tolist()} is outside the joint limits")
    if robot.worker().in_collision(home)[0]:
        raise InputError(f"{what}: home {home.tolist()} is in collision: {colliding_pairs(robot, home)}")
    touching = [f"{p.first}–{p.second}" for p in unchecked if p.reason in (Reason.DEFAULT, Reason.RESTING)]
    if touching:
        _note(f"robot {desc.name}: not checked, in contact at home: {', '.join(touching)}")
    return robot


def prismatic_joints(model: pin.Model) -> list[int]:
    """Configuration indices of the model's prismatic joints (a linear track)."""
    return [
        model.joints[j].idx_q for j in range(1, model.njoints) if "JointModelP" in model.joints[j].shortname()
    ]


def _limits(model: pin.Model, given, revolute_default, prismatic_default) -> np.ndarray:
    """Per-joint limits: ``given`` for every joint, or for the revolute ones alone (a track's prismatic joint
    then takes ``prismatic_default``); none given: ``revolute_default`` for a 6R arm (on a track or not),
    else the URDF's (``prismatic_default`` where the URDF gives none)."""
    given = np.asarray(given, float).ravel()
    linear = np.zeros(model.nq, bool)
    linear[prismatic_joints(model)] = True
    if len(given) == model.nq:
        return given
    if len(given) == 0 and (~linear).sum() == len(revolute_default):
        given = np.asarray(revolute_default, float)
    elif len(given) == 0:
        return np.where(prismatic_default > 0, prismatic_default, 1.0)
    if len(given) != (~linear).sum() or not linear.any():
        return given  # joint_vector reports the count
    out = np.asarray(prismatic_default, float).copy()
    out[~linear] = given
    return out


_NOTED: set[str] = set()


def _note(message: str) -> None:
    """One line on stderr, once per process."""
    if message not in _NOTED:
        _NOTED.add(message)
        print(f"robotsp: note: {message}", file=sys.stderr)
