"""Targets: loading and validating task files, subsets, and the Airbus Shopfloor Challenge panel.

A target is a position and an approach (drilling) direction, or a full TCP orientation (a quaternion) when
the rotation about the approach axis is fixed too (welding, screwing)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import InputError, read_text
from .paths import airbus_panel_csv
from .validate import number

COLUMNS = ("x", "y", "z", "dx", "dy", "dz")
POSE_COLUMNS = ("x", "y", "z", "qw", "qx", "qy", "qz")  # a full TCP orientation (x axis = approach)
STANDOFF = 0.01  # default: the tool tip stops 1 cm before the hole, back along the drilling direction
# a decimal number as people write it (no Python-only forms such as 0.5_7 or 0x1p3); nan/inf are read
# so that the message can say which field is not finite
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|[+-]?(nan|inf|infinity)", re.IGNORECASE)
# targets closer than this (m, and in direction) are the same target
_SAME = 1e-9


def unit_directions(dirs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors of the rows of ``dirs`` and a mask of the all-zero rows; scaled by the largest component
    first, so that huge or tiny finite components neither overflow nor underflow."""
    scale = np.max(np.abs(dirs), axis=1)
    zero = scale == 0
    u = dirs / np.where(zero, 1.0, scale)[:, None]
    return u / np.where(zero, 1.0, np.linalg.norm(u, axis=1))[:, None], zero


def duplicate_pairs(positions: np.ndarray, directions: np.ndarray) -> list[tuple[int, int]]:
    """(first, later) index pairs of targets with the same position and unit direction."""
    key = np.round(np.hstack([positions, directions]) / _SAME)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    later = np.flatnonzero(first[inverse.ravel()] != np.arange(len(key)))
    return [(int(first[inverse.ravel()[k]]), int(k)) for k in later]


@dataclass(frozen=True, eq=False)
class Tasks:
    """Targets: hole positions (n×3, metres, world frame) and unit drilling directions (n×3).

    ``indices`` are the rows of the task file these targets came from, so a subset still reports
    results against the full file. ``orientations`` (n×3×3 rotations, or None) fix the whole TCP frame at
    each target (its x axis is the direction); without them the rotation about the direction is free.
    The TCP stops ``standoff`` metres before each target, back along its direction."""

    positions: np.ndarray
    directions: np.ndarray
    indices: np.ndarray = field(default=None)
    name: str = "tasks"
    orientations: np.ndarray | None = None
    standoff: float = STANDOFF

    def __post_init__(self):
        pos = np.array(self.positions, dtype=float, ndmin=2)
        dirs = np.array(self.directions, dtype=float, ndmin=2)
        if pos.ndim != 2 or pos.shape[1] != 3:
            raise InputError(f"{self.name}: positions must be n×3, got shape {pos.shape}")
        if dirs.shape != pos.shape:
            raise InputError(f"{self.name}: directions must be n×3 like positions, got {dirs.shape}")
        if len(pos) == 0:
            raise InputError(f"{self.name}: no targets")
        for arr, what in ((pos, "position (x,y,z)"), (dirs, "direction (dx,dy,dz)")):
            bad = np.flatnonzero(~np.isfinite(arr).all(axis=1))
            if bad.size:
                raise InputError(f"{self.name}: target {bad[0]} has a non-finite {what}")
        units, zero = unit_directions(dirs)
        if zero.any():
            raise InputError(
                f"{self.name}: target {int(np.flatnonzero(zero)[0])} has a zero-length drilling direction"
            )
        rot = None if self.orientations is None else _rotations(self.orientations, units, self.name)
        dup = duplicate_pairs(pos, units if rot is None else rot.reshape(len(rot), 9))
        if dup:
            same = "direction" if rot is None else "orientation"
            raise InputError(
                f"{self.name}: target {dup[0][1]} repeats target {dup[0][0]} (same position and {same})"
            )
        idx = np.arange(len(pos)) if self.indices is None else np.asarray(self.indices, dtype=int)
        if idx.shape != (len(pos),):
            raise InputError(f"{self.name}: indices must have one entry per target")
        standoff = number(self.standoff, f"{self.name}: standoff (m)", low=0.0)
        for attr, val in (("positions", pos), ("directions", units), ("indices", idx), ("orientations", rot)):
            if val is not None:
                val.setflags(write=False)
            object.__setattr__(self, attr, val)
        object.__setattr__(self, "standoff", standoff)

    @classmethod
    def from_poses(cls, positions, orientations, **kwargs) -> Tasks:
        """Targets with a fixed TCP orientation each (n×3×3 rotations; the direction is their x axis)."""
        R = np.array(orientations, dtype=float, ndmin=3)
        if R.shape[1:] != (3, 3):
            raise InputError(
                f"{kwargs.get('name', 'tasks')}: orientations must be n×3×3, got shape {R.shape}"
            )
        return cls(positions, R[:, :, 0], orientations=R, **kwargs)

    def __len__(self) -> int:
        return len(self.positions)

    @property
    def tool_positions(self) -> np.ndarray:
        """Where the tool tip stands for each target: the hole, backed off along the drilling direction."""
        return self.positions - self.standoff * self.directions

    def _with(self, rows=None, positions=None, directions=None, orientations=None) -> Tasks:
        rows = slice(None) if rows is None else np.asarray(rows, dtype=int)
        R = self.orientations
        return Tasks(
            self.positions[rows] if positions is None else positions,
            self.directions[rows] if directions is None else directions,
            self.indices[rows],
            self.name,
            orientations if orientations is not None else (None if R is None else R[rows]),
            self.standoff,
        )

    def subset(self, rows) -> Tasks:
        """The targets at the given rows of this set (indices keep pointing into the original file)."""
        return self._with(rows)

    def first(self, n: int) -> Tasks:
        """The first n targets, as the paper's TSP benchmark takes them."""
        _check_count(n, len(self), "--first")
        return self.subset(np.arange(n))

    def sample(self, n: int, seed: int = 0) -> Tasks:
        """n targets drawn at random without replacement (seeded), kept in file order."""
        _check_count(n, len(self), "--sample")
        rows = np.sort(np.random.default_rng(seed).choice(len(self), size=n, replace=False))
        return self.subset(rows)

    def moved(self, offset=(0.0, 0.0, 0.0)) -> Tasks:
        """The same targets translated by ``offset`` (metres, world frame)."""
        off = np.asarray(offset, dtype=float)
        if off.shape != (3,) or not np.isfinite(off).all():
            raise InputError(f"offset must be three finite numbers, got {offset!r}")
        return self._with(positions=self.positions + off)

    def transformed(self, T) -> Tasks:
        """The same targets under the rigid transform T (4×4): positions, directions and orientations."""
        T = np.asarray(T, dtype=float)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise InputError("transform must be a finite 4×4 matrix")
        R = T[:3, :3]
        if not np.allclose(R.T @ R, np.eye(3), atol=1e-9) or np.linalg.det(R) < 0:
            raise InputError("transform's rotation is not a rotation matrix")
        return self._with(
            positions=self.positions @ R.T + T[:3, 3],
            directions=self.directions @ R.T,
            orientations=None if self.orientations is None else R @ self.orientations,
        )

    def to_csv(self, path) -> None:
        """Write the task file: a header line, then x,y,z,dx,dy,dz (or x,y,z,qw,qx,qy,qz) per target."""
        if self.orientations is None:
            header, arr = COLUMNS, np.hstack([self.positions, self.directions])
        else:
            header, arr = POSE_COLUMNS, np.hstack([self.positions, quaternions_wxyz(self.orientations)])
        lines = [",".join(header)] + [",".join(_fmt(v) for v in row) for row in arr]
        Path(path).write_text("\n".join(lines) + "\n")


def _rotations(orientations, directions: np.ndarray, name: str) -> np.ndarray:
    """(n, 3, 3) rotations, each with its x axis along the target's direction (InputError naming the
    target otherwise)."""
    R = np.array(orientations, dtype=float, ndmin=3)
    if R.shape != (len(directions), 3, 3):
        raise InputError(f"{name}: orientations must be {len(directions)}×3×3, got shape {R.shape}")
    ortho = np.abs(np.swapaxes(R, 1, 2) @ R - np.eye(3)).max(axis=(1, 2))
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(R).all(axis=(1, 2)) | ~(ortho < 1e-6) | ~(np.linalg.det(R) > 0)
    if bad.any():
        raise InputError(
            f"{name}: target {int(np.flatnonzero(bad)[0])} has an orientation that is not a rotation"
        )
    off = np.flatnonzero(np.abs(R[:, :, 0] - directions).max(axis=1) > 1e-6)
    if off.size:
        raise InputError(f"{name}: target {int(off[0])}: its orientation's x axis is not its direction")
    return R


def quaternions_wxyz(R: np.ndarray) -> np.ndarray:
    """(n, 4) unit quaternions (w, x, y, z) of rotations R (n, 3, 3), w >= 0."""
    from scipy.spatial.transform import Rotation

    q = Rotation.from_matrix(R).as_quat(scalar_first=True)
    return q * np.where(q[:, :1] < 0, -1.0, 1.0)


def rotations_wxyz(q: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations of quaternions (n, 4) given as (w, x, y, z), normalised first."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(q, dtype=float)
    return Rotation.from_quat(q / np.max(np.abs(q), axis=1, keepdims=True), scalar_first=True).as_matrix()


def _fmt(v: float) -> str:
    s = f"{v:.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _check_count(n: int, total: int, what: str) -> None:
    if not 1 <= n <= total:
        raise InputError(f"{what} {n}: must be between 1 and the number of targets ({total})")


def load_tasks(path=None) -> Tasks:
    """Read a task file (header ``x,y,z,dx,dy,dz``, or ``x,y,z,qw,qx,qy,qz`` for fixed TCP orientations);
    the Airbus panel when ``path`` is None.

    Every fault is an InputError naming the file, the target (its row among the targets), its line and
    the field."""
    path = Path(airbus_panel_csv() if path is None else path)
    text = read_text(path, "task file")
    lines = [(k + 1, ln.strip()) for k, ln in enumerate(text.splitlines()) if ln.strip()]
    if not lines:
        raise InputError(f"task file {path} is empty")
    header = tuple(h.strip().lower() for h in lines[0][1].split(","))
    if header not in (COLUMNS, POSE_COLUMNS):
        raise InputError(
            f"task file {path}: header must be {','.join(COLUMNS)} or {','.join(POSE_COLUMNS)}, "
            f"got {lines[0][1]!r}"
        )
    posed = header == POSE_COLUMNS
    rows = []
    for k, (line_no, ln) in enumerate(lines[1:]):
        where = f"task file {path}: target {k} (line {line_no})"
        cells = [c.strip() for c in ln.split(",")]
        if len(cells) != len(header):
            raise InputError(f"{where} has {len(cells)} fields, expected {len(header)}")
        for name, c in zip(header, cells):
            if not _NUMBER.fullmatch(c):
                raise InputError(f"{where} has a non-numeric field {name}: {c!r}")
        row = [float(c) for c in cells]
        for name, v in zip(header, row):
            if not np.isfinite(v):
                what = "position" if name in COLUMNS[:3] else "orientation" if posed else "direction"
                raise InputError(f"{where} has a non-finite {what}: {name} = {v}")
        if not any(row[3:]):
            raise InputError(
                f"{where} has a {'zero quaternion' if posed else 'zero-length drilling direction'}"
            )
        rows.append(row)
    if not rows:
        raise InputError(f"task file {path} has no targets")
    arr = np.array(rows)
    R = rotations_wxyz(arr[:, 3:]) if posed else None
    key = R.reshape(len(R), 9) if posed else unit_directions(arr[:, 3:])[0]
    dup = duplicate_pairs(arr[:, :3], key)
    if dup:
        a, b = dup[0]
        raise InputError(
            f"task file {path}: target {b} (line {lines[b + 1][0]}) repeats target {a} "
            f"(line {lines[a + 1][0]}): same position and {'orientation' if posed else 'direction'}"
        )
    if posed:
        return Tasks.from_poses(arr[:, :3], R, name=str(path))
    return Tasks(arr[:, :3], arr[:, 3:], name=str(path))


def airbus_panel(x: float = 0.57, pitch: float = 0.025) -> Tasks:
    """The 245-hole Airbus Shopfloor Challenge panel in the paper's placement (plane x = 0.57 m, drilling +x).

    Three bands of 7 rows on a 25 mm grid; the order is the paper's (the TSP benchmark takes the first n)."""
    rows = 7

    def band(z0, y_from, y_to, z_ascending):
        ncol = int(round(abs(y_to - y_from) / pitch)) + 1
        ys = np.linspace(y_from, y_to, ncol)
        zs = z0 + pitch * np.arange(rows)
        zs = zs if z_ascending else zs[::-1]
        return np.array([(x, y, z) for y in ys for z in zs])

    pts = np.vstack(
        [
            band(0.370, 0.225, -0.225, True),  # middle: 19 columns, y from +0.225 down
            band(0.570, 0.225, 0.050, True),  # top: 8 columns
            band(0.170, -0.050, -0.225, False),  # bottom: 8 columns, each top to bottom
        ]
    )
    pts = np.round(pts, 6)
    return Tasks(pts, np.tile([1.0, 0.0, 0.0], (len(pts), 1)), name="airbus_panel")
