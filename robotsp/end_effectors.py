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


def drill(
    name: str,
    axis_height: float,
    mount: tuple[str, float],
    sections: tuple[tuple[str, float, float, float], ...],
    *,
    lean: float = 0.0,
    reference_angle: float = 0.0,
) -> Tool:
    """A drill on the flange: a ``mount`` (name, radius) along the flange's z axis up to the drilling axis,
    ``axis_height`` above the flange face; the drilling axis along the flange's x axis, leaning ``lean`` rad
    away from the flange (negative: towards it); ``sections`` (name, radius, start, end) along it, lengths
    from the mount's axis; the TCP at the last section's end. A drill coaxial with the last joint would make
    the free DoF a pure rotation of that joint, hence the offset axis."""
    ends = [(start, end) for _, _, start, end in sections]
    if not (axis_height > 0 and ends and all(a < b for a, b in ends) and ends[-1][1] > 0):
        raise InputError(f"{name}: need axis_height > 0 and sections that each run forward to a tip ahead")
    a = np.array([np.cos(lean), 0.0, np.sin(lean)])
    c = np.array([0.0, 0.0, axis_height])
    y = np.array([0.0, 1.0, 0.0])
    tcp = np.eye(4)
    tcp[:3, :3] = np.column_stack([a, y, np.cross(a, y)])
    tcp[:3, 3] = c + ends[-1][1] * a
    shapes = [cylinder_between(mount[0], np.zeros(3), c, mount[1])]
    shapes += [cylinder_between(n, c + start * a, c + end * a, r) for n, r, start, end in sections]
    return Tool(name, tcp, tuple(shapes), reference_angle)


def side_drill() -> Tool:
    """The UR cells' drill, bolted to the side of the flange: a mount 0.05 m along the flange's z axis, the
    drilling axis along its x axis, the tip 0.12 m along it (a body from 0.06 m behind the mount, a bit)."""
    return drill(
        "side_drill", 0.05, ("mount", 0.035), (("body", 0.03, -0.06, 0.075), ("bit", 0.004, 0.075, 0.12))
    )


def pistol_drill() -> Tool:
    """A pistol-grip hand drill clamped by its grip on the flange: the drilling axis 0.16 m above the flange,
    leaning 15° towards it (a pistol grip is not square to the chuck), the tip 0.18 m along it; angle 0 of
    the free DoF puts the grip horizontal, to the robot's right."""
    sections = (("body", 0.035, -0.12, 0.06), ("chuck", 0.02, 0.06, 0.10), ("bit", 0.004, 0.10, 0.18))
    return drill(
        "pistol_drill", 0.16, ("grip", 0.03), sections, lean=np.radians(-15.0), reference_angle=np.pi / 2
    )
