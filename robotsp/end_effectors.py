"""The tool on the flange: where its TCP is (x axis = the approach axis, e.g. the drilling direction), its
collision shapes, and the free-DoF reference angle; the two drills of the paper's set-ups."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError
from .shapes import Shape, ShapeKind


@dataclass(frozen=True, eq=False)
class Tool:
    """A tool bolted to the flange: ``tcp`` is the 4×4 TCP pose in the flange frame (its x axis is the
    approach axis), ``shapes`` its collision bodies (poses in the flange frame), ``reference_angle`` the
    free-DoF rotation about the approach axis that is called angle 0."""

    name: str
    tcp: np.ndarray
    shapes: tuple[Shape, ...] = ()
    reference_angle: float = 0.0

    def __post_init__(self):
        T = np.array(self.tcp, dtype=float)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise InputError(f"tool {self.name!r}: tcp must be a finite 4×4 pose")
        R = T[:3, :3]
        if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
            raise InputError(f"tool {self.name!r}: tcp rotation is not a rotation matrix")
        if not np.allclose(T[3], [0, 0, 0, 1]):
            raise InputError(f"tool {self.name!r}: tcp's last row must be 0 0 0 1")
        names = [s.name for s in self.shapes]
        if len(set(names)) != len(names):
            raise InputError(f"tool {self.name!r}: shape names must be distinct, got {names}")
        if not np.isfinite(self.reference_angle):
            raise InputError(f"tool {self.name!r}: reference_angle must be finite")
        T.setflags(write=False)
        object.__setattr__(self, "tcp", T)
        object.__setattr__(self, "shapes", tuple(self.shapes))
        object.__setattr__(self, "reference_angle", float(self.reference_angle))

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "tcp": self.tcp.tolist(),
            "reference_angle": self.reference_angle,
            "shapes": [s.to_dict() for s in self.shapes],
        }


def cylinder_between(name: str, p0, p1, radius: float) -> Shape:
    """A cylinder of ``radius`` whose axis runs from point p0 to p1."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    z = d / np.linalg.norm(d)
    helper = np.array([0.0, 1.0, 0.0]) if abs(z[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = (p0 + p1) / 2
    return Shape(name, ShapeKind.CYLINDER, (radius, float(np.linalg.norm(d))), T)


def side_drill(
    mount: float = 0.05,
    tip: float = 0.12,
    mount_radius: float = 0.035,
    body_radius: float = 0.03,
    body_back: float = 0.06,
    body_front: float = 0.075,
    bit_radius: float = 0.004,
) -> Tool:
    """A drill bolted to the side of the flange: a mount along the flange's z axis, then the drilling axis
    along the flange's x axis, ``mount`` out, the tip ``tip`` along it. The body runs from ``body_back``
    behind the mount to ``body_front``, a thin bit on to the tip. Side mounting matters: a drill coaxial
    with the last joint would make the free DoF a pure rotation of that joint."""
    if not (0 < body_front < tip and body_back > 0 and mount > 0):
        raise InputError("side drill: need mount > 0, body_back > 0 and 0 < body_front < tip")
    tcp = np.eye(4)
    tcp[:3, 3] = (tip, 0.0, mount)
    return Tool(
        "side_drill",
        tcp,
        (
            cylinder_between("mount", (0, 0, 0), (0, 0, mount), mount_radius),
            cylinder_between("body", (-body_back, 0, mount), (body_front, 0, mount), body_radius),
            cylinder_between("bit", (body_front, 0, mount), (tip, 0, mount), bit_radius),
        ),
    )


def pistol_drill(
    axis_height: float = 0.16,
    grip_angle: float = float(np.radians(-15.0)),
    tip: float = 0.18,
    grip_radius: float = 0.03,
    body_radius: float = 0.035,
    body_back: float = 0.12,
    body_front: float = 0.06,
    chuck_radius: float = 0.02,
    chuck_front: float = 0.10,
    bit_radius: float = 0.004,
    reference_angle: float = np.pi / 2,
) -> Tool:
    """A pistol-grip hand drill clamped by its grip on the flange: the grip runs along the flange axis up to
    the drilling axis, ``axis_height`` above the flange face; the drilling axis points along the flange x
    axis, leaning ``grip_angle`` away from the flange (negative: towards it; a pistol grip is not square to
    the chuck). Lengths along the drilling axis count from the grip axis. Angle 0 of the free DoF is turned
    by ``reference_angle`` (the default puts the grip horizontal, to the robot's right)."""
    if not (0 < body_front < chuck_front < tip and body_back > 0 and axis_height > 0):
        raise InputError(
            "pistol drill: need axis_height > 0, body_back > 0 and 0 < body_front < chuck_front < tip"
        )
    a = np.array([np.cos(grip_angle), 0.0, np.sin(grip_angle)])
    c = np.array([0.0, 0.0, axis_height])
    y = np.array([0.0, 1.0, 0.0])
    tcp = np.eye(4)
    tcp[:3, :3] = np.column_stack([a, y, np.cross(a, y)])
    tcp[:3, 3] = c + tip * a
    return Tool(
        "pistol_drill",
        tcp,
        (
            cylinder_between("grip", np.zeros(3), c, grip_radius),
            cylinder_between("body", c - body_back * a, c + body_front * a, body_radius),
            cylinder_between("chuck", c + body_front * a, c + chuck_front * a, chuck_radius),
            cylinder_between("bit", c + chuck_front * a, c + tip * a, bit_radius),
        ),
        reference_angle,
    )
