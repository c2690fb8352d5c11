"""The free-DoF sweep about the approach axis, and the per-target configuration layers: every analytic IK
solution of every swept pose, filtered by joint limits and collisions."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError, UnreachableError

#: Candidate configurations per target (free-DoF angles × IK solutions per pose) above which a step size is
#: refused: Step 2 costs every pair of consecutive layers, so its memory grows with the square of this.
MAX_CANDIDATES_PER_TARGET = 8192


def check_candidate_budget(
    n_angles: int, solutions_per_pose: int, step: float, per: str = "IK solutions"
) -> None:
    """InputError when ``n_angles`` × ``solutions_per_pose`` exceeds MAX_CANDIDATES_PER_TARGET (``per``
    names the second factor: IK solutions, or the values of a redundant joint's grid, checked first)."""
    total = n_angles * solutions_per_pose
    if total > MAX_CANDIDATES_PER_TARGET:
        smallest = 360.0 * solutions_per_pose / MAX_CANDIDATES_PER_TARGET
        hint = f"use a step of at least {smallest:.2f}°" if per == "IK solutions" else "use a larger step"
        raise InputError(
            f"step size {np.degrees(step):g}°: {n_angles} free-DoF angles × {solutions_per_pose} {per} "
            f"= {total:,} candidate configurations per target, above the budget of "
            f"{MAX_CANDIDATES_PER_TARGET:,}; {hint}"
        )


def free_dof_count(step: float) -> int:
    """How many free-DoF angles a step makes (counted, nothing allocated: the budget is checked first)."""
    if not np.isfinite(step) or step <= 0 or step > 2 * np.pi + 1e-12:
        raise InputError(f"step size must be in (0, 360] degrees, got {np.degrees(step):g}")
    return int(np.ceil(2 * np.pi / step - 1e-9))


def free_dof_angles(step: float) -> np.ndarray:
    """Angles 0, step, 2·step, … below 2π of the rotation about the drilling axis."""
    return step * np.arange(free_dof_count(step))


def target_frames(tool_positions, directions, angles) -> np.ndarray:
    """(n, k, 4, 4) tool frames: origin at the tip position, x along the drilling direction, turned by each
    angle (k angles for every target, or (n, k): each target its own)."""
    d = np.asarray(directions, dtype=float)
    helper = np.where((np.abs(d[:, 2]) < 0.9)[:, None], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
    y = np.cross(helper, d)
    y /= np.linalg.norm(y, axis=1, keepdims=True)
    z = np.cross(d, y)
    a = np.asarray(angles, dtype=float)
    a = a[None] if a.ndim == 1 else a
    c, s = np.cos(a)[..., None], np.sin(a)[..., None]
    yk, zk = c * y[:, None] + s * z[:, None], -s * y[:, None] + c * z[:, None]
    T = np.zeros((len(d), a.shape[1], 4, 4))
    T[..., :3, 0] = d[:, None]
    T[..., :3, 1], T[..., :3, 2] = yk, zk
    T[..., :3, 3] = np.asarray(tool_positions)[:, None]
    T[..., 3, 3] = 1.0
    return T


def sweep_frames(robot, tool_positions, directions, angles) -> np.ndarray:
    """(n, k, 4, 4) world tool frames of the free-DoF sweep: ``target_frames`` in the robot's base frame (so
    angle 0 turns with the base), turned by the tool's reference angle plus each angle ((k,) or (n, k))."""
    B = robot.base_pose
    R, t = B[:3, :3], B[:3, 3]
    angles = robot.tool.reference_angle + np.asarray(angles, dtype=float)
    return B @ target_frames((np.asarray(tool_positions) - t) @ R, np.asarray(directions) @ R, angles)


def pose_frames(tool_positions, orientations) -> np.ndarray:
    """(n, 4, 4) tool frames of fixed orientations (n, 3, 3) at the tip positions."""
    T = np.zeros((len(orientations), 4, 4))
    T[:, :3, :3] = orientations
    T[:, :3, 3] = tool_positions
    T[:, 3, 3] = 1.0
    return T


@dataclass(frozen=True, eq=False)
class Layers:
    """Valid configurations of each target, flattened: ``configs[offsets[i]:offsets[i+1]]`` is target i's
    layer.

    ``angle`` and ``branch`` say which free-DoF angle (0 for a fixed orientation) and IK branch produced
    each configuration (branch -1: added by ``including``, e.g. a refined angle between the step's);
    ``targets`` are the task-file indices of the kept targets and ``rows`` their rows in the given Tasks;
    ``skipped`` lists the task-file indices of targets with no valid configuration."""

    configs: np.ndarray
    offsets: np.ndarray
    angle: np.ndarray
    branch: np.ndarray
    targets: np.ndarray
    rows: np.ndarray
    skipped: np.ndarray
    step: float

    def __len__(self) -> int:
        return len(self.targets)

    def layer(self, i: int) -> np.ndarray:
        return self.configs[self.offsets[i] : self.offsets[i + 1]]

    def as_list(self) -> list[np.ndarray]:
        return [self.layer(i) for i in range(len(self))]

    @property
    def counts(self) -> np.ndarray:
        return np.diff(self.offsets)

    @property
    def total(self) -> int:
        return int(self.offsets[-1])

    def including(self, rows, configs, angles=None) -> tuple[Layers, np.ndarray]:
        """These layers with ``configs[j]`` in layer ``rows[j]`` (distinct rows), added at its end where the
        layer does not hold it already (to 1e-9 rad; its angle given or NaN, its branch -1), and each one's
        index in its layer."""
        rows = np.asarray(rows, dtype=int)
        configs = np.asarray(configs, dtype=float).reshape(len(rows), -1)
        index = np.empty(len(rows), dtype=np.intp)
        missing = np.zeros(len(rows), dtype=bool)
        for j, (r, q) in enumerate(zip(rows, configs)):
            gap = np.abs(self.layer(r) - q).max(axis=1, initial=0.0)
            k = int(np.argmin(gap)) if gap.size else -1
            missing[j] = k < 0 or gap[k] > 1e-9
            index[j] = self.counts[r] if missing[j] else k
        if not missing.any():
            return self, index
        at = self.offsets[rows[missing] + 1]
        added = np.zeros(len(self), dtype=int)
        added[rows[missing]] = 1
        angle = np.full(len(rows), np.nan) if angles is None else np.asarray(angles, dtype=float)
        layers = Layers(
            np.insert(self.configs, at, configs[missing], axis=0),
            np.concatenate([[0], np.cumsum(self.counts + added)]).astype(int),
            np.insert(self.angle, at, angle[missing]),
            np.insert(self.branch, at, -1),
            self.targets,
            self.rows,
            self.skipped,
            self.step,
        )
        return layers, index

    def subset(self, rows) -> Layers:
        """The layers of the given rows (positions in ``targets``), in that order."""
        rows = np.asarray(rows, dtype=int)
        pieces = [np.arange(self.offsets[i], self.offsets[i + 1]) for i in rows]
        sel = np.concatenate(pieces) if pieces else np.zeros(0, int)
        offsets = np.concatenate([[0], np.cumsum([len(p) for p in pieces])]).astype(int)
        return Layers(
            self.configs[sel],
            offsets,
            self.angle[sel],
            self.branch[sel],
            self.targets[rows],
            self.rows[rows],
            self.skipped,
            self.step,
        )


#: targets per batch of IK and collision checks, and candidate configurations per batch at most: bound the
#: memory of large task sets and fine steps
CHUNK = 4096
BATCH_CANDIDATES = 1 << 19


def compute_layers(
    tasks, robot, step: float = np.pi / 4, *, skip_unreachable: bool = False, worker=None, progress=None
) -> Layers:
    """Every analytic IK solution (2π copies within the limits included) of every free-DoF angle of every
    target, minus those in collision, computed in batches of up to CHUNK targets and BATCH_CANDIDATES
    candidates (a progress bar for several batches unless ``progress`` is False); targets with fixed
    orientations have one pose each (angle 0). A target left with none is an UnreachableError unless
    ``skip_unreachable``."""
    n_angles = 1 if tasks.orientations is not None else free_dof_count(step)
    locked = robot.description.locked_joint  # its grid (range/step values) is bounded before it is built
    grid = 1 if locked is None else int((robot.upper[locked] - robot.lower[locked]) / step) + 1
    check_candidate_budget(n_angles, grid, step, "values of the redundant joint")
    solutions = robot.ik(step).max_solutions
    check_candidate_budget(n_angles, solutions, step)
    batch = max(1, min(CHUNK, BATCH_CANDIDATES // (n_angles * solutions)))
    if len(tasks) <= batch:
        return _layers(tasks, robot, step, skip_unreachable=skip_unreachable, worker=worker)
    from tqdm.auto import tqdm

    worker = robot.worker() if worker is None else worker
    starts = range(0, len(tasks), batch)
    parts = []
    for s in tqdm(starts, desc="IK + filter", unit="batch", disable=progress is False, leave=False):
        rows = np.arange(s, min(s + batch, len(tasks)))
        try:
            parts.append(
                (rows, _layers(tasks.subset(rows), robot, step, skip_unreachable=True, worker=worker))
            )
        except UnreachableError:  # every target of this batch: none kept
            parts.append((rows, None))
    kept = [(rows, L) for rows, L in parts if L is not None]
    skipped = np.concatenate([L.skipped if L is not None else tasks.indices[rows] for rows, L in parts])
    if skipped.size and not skip_unreachable:
        raise _unreachable(tasks, robot, step, skipped, worker)
    if not kept:
        raise UnreachableError(f"every one of the {len(tasks)} target(s) has no valid configuration", skipped)
    counts = np.concatenate([L.counts for _, L in kept])
    return Layers(
        np.concatenate([L.configs for _, L in kept]),
        np.concatenate([[0], np.cumsum(counts)]).astype(int),
        np.concatenate([L.angle for _, L in kept]),
        np.concatenate([L.branch for _, L in kept]),
        np.concatenate([L.targets for _, L in kept]),
        np.concatenate([rows[L.rows] for rows, L in kept]),
        skipped,
        float(step),
    )


def _unreachable(tasks, robot, step, indices, worker=None) -> UnreachableError:
    from .reachability import unreachable_error

    return unreachable_error(tasks, robot, indices, lambda t: candidates(t, robot, step), worker)


def candidates(tasks, robot, step: float = np.pi / 4, angles=None) -> np.ndarray:
    """(n, k, b, dof) every IK solution (NaN where none) of each of the k swept poses of each target: the
    step's angles, or the given ones ((k,) or (n, k); free-DoF targets only)."""
    if tasks.orientations is None:
        angles = free_dof_angles(step) if angles is None else angles
        tips = sweep_frames(robot, tasks.tool_positions, tasks.directions, angles)
    else:
        tips = pose_frames(tasks.tool_positions, tasks.orientations)[:, None]
    flange = np.linalg.inv(robot.base_pose) @ tips @ np.linalg.inv(robot.tool.tcp)  # (n,k,4,4), base frame
    n, k = tips.shape[:2]
    Q = robot.ik(step).solve(flange.reshape(-1, 4, 4))
    return Q.reshape(n, k, Q.shape[1], robot.dof)


def _layers(tasks, robot, step: float = np.pi / 4, *, skip_unreachable: bool = False, worker=None) -> Layers:
    """Every analytic IK solution (2π copies within the limits included) of every free-DoF angle of every
    target, minus those in collision. A target left with none is an UnreachableError unless
    ``skip_unreachable``."""
    ik = robot.ik(step)
    check_candidate_budget(
        1 if tasks.orientations is not None else free_dof_count(step), ik.max_solutions, step
    )
    angles = free_dof_angles(step)[: 1 if tasks.orientations is not None else None]
    worker = robot.worker() if worker is None else worker
    Q = candidates(tasks, robot, step)
    n = len(Q)
    ok = np.isfinite(Q).all(axis=-1)
    ok[ok] = robot.within_limits(Q[ok])
    ok[ok] = ~worker.in_collision_once_per_pose(Q[ok])
    tgt, ang, br = np.nonzero(ok)  # sorted by target
    counts = np.bincount(tgt, minlength=n)
    empty = np.flatnonzero(counts == 0)
    if empty.size and not skip_unreachable:
        raise _unreachable(tasks, robot, step, tasks.indices[empty], worker)
    keep = counts > 0
    if not keep.any():
        raise UnreachableError(f"every one of the {n} target(s) has no valid configuration", tasks.indices)
    offsets = np.concatenate([[0], np.cumsum(counts[keep])]).astype(int)
    return Layers(
        Q[tgt, ang, br],
        offsets,
        angles[ang],
        br,
        tasks.indices[keep],
        np.flatnonzero(keep),
        tasks.indices[empty],
        float(step),
    )
