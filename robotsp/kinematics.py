"""Analytic all-solution inverse kinematics of a URDF arm by EAIK's subproblem decomposition.

The kinematic description EAIK needs (joint axes H and axis points P at q = 0) is read from the Pinocchio
model itself, so any revolute 6-DoF chain works, whatever frames its URDF adds. A 7-DoF arm is solved by
locking one joint at each value of a grid and solving the other six."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from eaik.IK_HP import HPRobot

from .errors import InputError

TWO_PI = 2.0 * np.pi
#: two solutions closer than this in every joint (rad, modulo 2π) are one configuration
DUPLICATE_TOL = 1e-6
#: a least-squares solution is still kept when its forward kinematics meets the pose this closely (m, rad)
EXACT_TOL = 1e-9
_LIMIT_TOL = 1e-9
_ONE_TURN_TOL = 1e-6  # a joint range within this of 2π is one turn (±π limits written to 5 digits)
_SNAP = 1e-10  # |components| below this in H and P are rounding noise of the URDF's rpy/xyz


def joint_grid(lower: float, upper: float, step: float) -> np.ndarray:
    """The values k·step (k integer, 0 included when in range) within [lower, upper]: the discretisation of
    a redundant joint with the same step as the free DoF."""
    if not np.isfinite(step) or step <= 0:
        raise InputError(f"joint grid step must be positive and finite, got {step!r}")
    if not (np.isfinite(lower) and np.isfinite(upper)) or lower > upper:
        raise InputError(f"joint grid limits must be finite with lower <= upper, got [{lower}, {upper}]")
    k = np.arange(np.ceil(lower / step - 1e-9), np.floor(upper / step + 1e-9) + 1)
    return k * step


@dataclass(frozen=True, eq=False)
class AnalyticIK:
    """All IK solutions of the flange frame of a serial revolute arm, in its base frame, by EAIK.

    ``model`` is the arm chain alone (every joint between base and flange, nothing else: reduce other joints
    away with ``pin.buildReducedModel``). A 7-DoF arm needs ``locked_joint`` (index into q) and
    ``locked_values``: one EAIK solver per value, each solving the other six joints."""

    model: pin.Model
    base_frame: str
    flange_frame: str
    name: str = "robot"
    locked_joint: int | None = None
    locked_values: tuple = ()
    num_threads: int = 1
    H: np.ndarray = field(init=False, repr=False)
    P: np.ndarray = field(init=False, repr=False)
    end_to_flange: np.ndarray = field(init=False, repr=False)
    track_axis: np.ndarray | None = field(init=False, repr=False)
    family: str = field(init=False)
    _solvers: tuple = field(init=False, repr=False)

    def __post_init__(self):
        m = self.model
        for frame, what in ((self.base_frame, "base"), (self.flange_frame, "flange")):
            if not m.existFrame(frame):
                raise InputError(f"robot {self.name}: no {what} frame {frame!r} in the model")
        base_id, flange_id = m.getFrameId(self.base_frame), m.getFrameId(self.flange_frame)
        if m.frames[base_id].parentJoint != 0:
            raise InputError(
                f"robot {self.name}: base frame {self.base_frame!r} moves with joint "
                f"{m.names[m.frames[base_id].parentJoint]!r}; it must be fixed to the world"
            )
        chain = list(m.supports[m.frames[flange_id].parentJoint])[1:]
        extra = sorted(set(range(1, m.njoints)) - set(chain))
        if extra:
            raise InputError(
                f"robot {self.name}: joints {[m.names[j] for j in extra]} are not on the chain "
                f"{self.base_frame} → {self.flange_frame}; remove them (pin.buildReducedModel)"
            )
        track = self._check_chain(m, chain)
        if not isinstance(self.num_threads, (int, np.integer)) or self.num_threads < 1:
            raise InputError(
                f"robot {self.name}: num_threads must be a positive integer, got {self.num_threads!r}"
            )
        locked = self._locked_values(m, chain)

        arm = chain[1:] if track else chain
        H, P, end_to_flange = _chain_description(m, arm, base_id, flange_id)
        axis = _track_axis(m, chain[0], base_id) if track else None
        for attr, val in (("H", H), ("P", P), ("end_to_flange", end_to_flange), ("track_axis", axis)):
            if val is not None:
                val.setflags(write=False)
            object.__setattr__(self, attr, val)
        fixed = [[(self.locked_joint, float(v))] for v in locked] if self.locked_joint is not None else [[]]
        fixed = [[]] if track else fixed
        solvers = []
        for fx in fixed:
            solver = HPRobot(H, P, fx)
            if not solver.hasKnownDecomposition():
                at = f" with joint {m.names[chain[fx[0][0]]]!r} locked at {fx[0][1]:.4g} rad" if fx else ""
                raise InputError(
                    f"robot {self.name}: EAIK knows no subproblem decomposition of this arm{at} (family "
                    f"{solver.getKinematicFamily()!r}); analytic IK needs e.g. a spherical wrist, three "
                    "parallel axes or intersecting axes"
                )
            solvers.append(solver)
        object.__setattr__(self, "family", solvers[0].getKinematicFamily())
        object.__setattr__(self, "_solvers", tuple(solvers))
        object.__setattr__(self, "locked_values", tuple(float(v) for v in locked))

    def _check_chain(self, m, chain) -> bool:
        """Whether the chain is a linear track (a locked prismatic first joint) before revolute joints;
        InputError for any other joint kind, or joints out of configuration order."""
        track = False
        for j in chain:
            jm = m.joints[j]
            if jm.nq == 1 and jm.shortname().startswith("JointModelP"):
                if j != chain[0] or jm.idx_q != self.locked_joint:
                    raise InputError(
                        f"robot {self.name}: prismatic joint {m.names[j]!r} must be the chain's first joint "
                        "(a linear track under the arm), locked at each track position"
                    )
                track = True
            elif jm.nq != 1 or not jm.shortname().startswith("JointModelR"):
                raise InputError(
                    f"robot {self.name}: joint {m.names[j]!r} is a {jm.shortname()}; "
                    "analytic IK needs revolute joints with one coordinate each (or a linear track first)"
                )
        if not np.all(np.diff([m.joints[j].idx_q for j in chain]) > 0):
            raise InputError(f"robot {self.name}: the chain's joints are not in configuration order")
        return track

    def _locked_values(self, m, chain) -> np.ndarray:
        """The validated values of the locked joint (none for a 6-joint arm)."""
        nq = m.nq
        if self.locked_joint is None:
            if nq != 6:
                raise InputError(
                    f"robot {self.name}: {nq} joints; EAIK solves 6, so lock {nq - 6} joint(s) "
                    "(locked_joint, locked_values)"
                    if nq > 6
                    else f"robot {self.name}: {nq} joints; analytic IK of full poses needs 6"
                )
            if len(self.locked_values):
                raise InputError(f"robot {self.name}: locked_values given without locked_joint")
            return np.zeros(0)
        if nq != 7:
            raise InputError(f"robot {self.name}: locking one joint needs a 7-joint arm, this one has {nq}")
        if not isinstance(self.locked_joint, (int, np.integer)) or not 0 <= self.locked_joint < nq:
            raise InputError(
                f"robot {self.name}: locked_joint {self.locked_joint!r} is not a joint index 0…{nq - 1}"
            )
        vals = np.asarray(self.locked_values, dtype=float).ravel()
        k = self.locked_joint
        lo, hi = m.lowerPositionLimit[k], m.upperPositionLimit[k]
        if vals.size == 0 or not np.isfinite(vals).all():
            raise InputError(f"robot {self.name}: locked_values must be one or more finite angles")
        if ((vals < lo - _LIMIT_TOL) | (vals > hi + _LIMIT_TOL)).any():
            raise InputError(
                f"robot {self.name}: locked_values must lie within the limits [{lo:.4g}, {hi:.4g}] "
                f"of {m.names[chain[k]]!r}"
            )
        return vals

    @property
    def dof(self) -> int:
        return self.model.nq

    @property
    def max_solutions(self) -> int:
        """An upper bound on the configurations of one pose: 8 per locked value, times the 2π copies that
        each joint's range can hold."""
        span = self.model.upperPositionLimit - self.model.lowerPositionLimit
        finite = np.isfinite(span) & ~self.linear
        copies = np.where(finite, np.maximum(np.ceil(np.where(finite, span, 0) / TWO_PI - 1e-9), 1), 1)
        return int(8 * max(1, len(self.locked_values)) * np.prod(copies))

    @property
    def linear(self) -> np.ndarray:
        """Bool (dof,): the track's joint (metres, never wrapped by 2π)."""
        out = np.zeros(self.dof, bool)
        if self.track_axis is not None:
            out[self.locked_joint] = True
        return out

    @property
    def lower(self) -> np.ndarray:
        return self.model.lowerPositionLimit.copy()

    @property
    def upper(self) -> np.ndarray:
        return self.model.upperPositionLimit.copy()

    def solve(self, T) -> np.ndarray:
        """Every configuration within the joint limits that puts the flange at pose T[p] (P,4,4, base
        frame): (P, S, dof), NaN-padded after each pose's solutions. Joints whose range exceeds 2π give every
        2π-shifted copy that fits; each distinct configuration appears once."""
        T = np.asarray(T, dtype=float)
        if T.ndim == 2:
            T = T[None]
        if T.ndim != 3 or T.shape[1:] != (4, 4):
            raise InputError(f"robot {self.name}: poses must be (P,4,4) matrices, got shape {T.shape}")
        bad = np.flatnonzero(~np.isfinite(T).all(axis=(1, 2)))
        if bad.size:
            raise InputError(f"robot {self.name}: pose {bad[0]} has non-finite entries")
        Q = self._raw_solutions(T)
        return _limit_copies(Q, self.model.lowerPositionLimit, self.model.upperPositionLimit, self.linear)

    def _raw_solutions(self, T) -> np.ndarray:
        """(P, R, dof) EAIK's distinct exact solutions, angles in [-π, π), NaN rows where there are fewer."""
        Te = np.ascontiguousarray(T @ np.linalg.inv(self.end_to_flange))
        if self.track_axis is not None:
            return self._track_solutions(Te)
        per_solver = [self._solve_one(solver, Te) for solver in self._solvers]
        return np.concatenate(per_solver, axis=1)

    def _track_solutions(self, Te) -> np.ndarray:
        """(P, K·R, dof) the arm's solutions at each of the K track positions: the arm on the track at v
        reaches T where the arm alone reaches T moved back by v along the track."""
        v = np.asarray(self.locked_values)
        moved = np.repeat(Te[:, None], len(v), axis=1)
        moved[..., :3, 3] -= v[None, :, None] * self.track_axis
        Q = self._solve_one(self._solvers[0], np.ascontiguousarray(moved.reshape(-1, 4, 4)), self.dof - 1)
        n, R = len(Te), Q.shape[1]
        Q = Q.reshape(n, len(v) * R, self.dof - 1)
        track = np.broadcast_to(np.repeat(v, R)[None, :, None], (n, len(v) * R, 1)).copy()
        track[np.isnan(Q[..., :1])] = np.nan
        k = self.locked_joint
        return np.concatenate([Q[..., :k], track, Q[..., k:]], axis=-1)

    def _solve_one(self, solver, Te, dof: int | None = None) -> np.ndarray:
        """(P, R, dof) one EAIK solver's distinct exact solutions, wrapped to [-π, π), NaN rows for none."""
        dof = self.dof if dof is None else dof
        sols = solver.IK_batched(Te, self.num_threads)
        Qs = [np.asarray(s.Q, dtype=float).reshape(-1, dof) for s in sols]
        counts = np.array([len(q) for q in Qs], dtype=int)
        if not counts.any():
            return np.full((len(Te), 0, dof), np.nan)
        Q = np.concatenate(Qs)
        owner = np.repeat(np.arange(len(Te)), counts)
        finite = np.isfinite(Q).all(axis=1)
        ok = finite & ~np.concatenate([np.asarray(s.is_LS, dtype=bool).ravel() for s in sols])
        ls = np.flatnonzero(~ok & finite)
        if ls.size:  # at singular poses EAIK flags exact solutions least-squares too
            ok[ls] = _pose_error(_poe(self.H, self.P, Q[ls]), Te[owner[ls]]) < EXACT_TOL
        return _drop_duplicates(_scatter(_wrap(Q[ok]), owner[ok], len(Te), dof))


def _chain_description(m, chain, base_id, flange_id):
    """EAIK's H (n,3) unit axes and P (n+1,3) offsets at q = 0 in the base frame, with P[n] = 0, and the
    flange's fixed pose in EAIK's end frame (placed at the last axis point, oriented as the base at q = 0)."""
    data = m.createData()
    q0 = np.zeros(m.nq)
    pin.computeJointJacobians(m, data, q0)
    pin.updateFramePlacements(m, data)
    base = data.oMf[base_id]
    R0 = base.rotation.T
    axes = np.array([R0 @ data.J[3:, m.joints[j].idx_v] for j in chain])
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    points = np.array([base.actInv(data.oMi[j].translation) for j in chain])
    P = np.vstack([points[0], np.diff(points, axis=0), np.zeros(3)])
    H, P = (np.where(np.abs(a) < _SNAP, 0.0, a) for a in (axes, P))
    H /= np.linalg.norm(H, axis=1, keepdims=True)
    E0 = np.eye(4)
    E0[:3, 3] = P.sum(axis=0)
    flange = (base.inverse() * data.oMf[flange_id]).homogeneous
    return H, P, np.linalg.inv(E0) @ flange


def _track_axis(m, joint: int, base_id: int) -> np.ndarray:
    """The unit direction (base frame) a prismatic joint moves along, at q = 0."""
    data = m.createData()
    pin.computeJointJacobians(m, data, np.zeros(m.nq))
    pin.updateFramePlacements(m, data)
    a = data.oMf[base_id].rotation.T @ data.J[:3, m.joints[joint].idx_v]
    return a / np.linalg.norm(a)


def _rot(h, q):
    """(N,3,3) rotations by angles q (N,) about the unit axis h (3,) (Rodrigues)."""
    K = np.array([[0, -h[2], h[1]], [h[2], 0, -h[0]], [-h[1], h[0], 0]])
    s, c = np.sin(q)[:, None, None], np.cos(q)[:, None, None]
    return np.eye(3) + s * K + (1 - c) * (K @ K)


def _poe(H, P, Q) -> np.ndarray:
    """(N,4,4) EAIK end frame at configurations Q (N,n) by the product of exponentials over H, P."""
    N = len(Q)
    R = np.broadcast_to(np.eye(3), (N, 3, 3)).copy()
    p = np.broadcast_to(P[0], (N, 3)).copy()
    for i in range(len(H)):
        R = R @ _rot(H[i], Q[:, i])
        p = p + R @ P[i + 1]
    T = np.zeros((N, 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, p, 1.0
    return T


def _pose_error(A, B) -> np.ndarray:
    """Max of position error (m) and rotation-matrix entry error between pose batches."""
    return np.maximum(
        np.abs(A[:, :3, 3] - B[:, :3, 3]).max(axis=1), np.abs(A[:, :3, :3] - B[:, :3, :3]).max(axis=(1, 2))
    )


def _wrap(Q):
    """Angles into [-π, π) (floor is several times faster than np.mod on floats)."""
    return Q - TWO_PI * np.floor((Q + np.pi) / TWO_PI)


def _scatter(Q, owner, n, dof) -> np.ndarray:
    """Rows Q (sorted by owner) into (n, S, dof), NaN-padded."""
    counts = np.bincount(owner, minlength=n)
    S = int(counts.max()) if counts.size else 0
    out = np.full((n, S, dof), np.nan)
    slot = np.arange(len(owner)) - np.repeat(np.cumsum(counts) - counts, counts)
    out[owner, slot] = Q
    return out


def _drop_duplicates(Q) -> np.ndarray:
    """Q (P,S,dof), angles in [-π, π), with NaN in place of each row equal (modulo 2π, within
    DUPLICATE_TOL) to an earlier row of the same pose."""
    if Q.shape[1] < 2:
        return Q
    # candidate pairs (i > j) agree on joint 1; only those are compared on every joint
    S = Q.shape[1]
    i, j = np.tril_indices(S, k=-1)
    a = np.abs(Q[:, i, 0] - Q[:, j, 0])
    p, k = np.nonzero(np.minimum(a, TWO_PI - a) < DUPLICATE_TOL)  # NaN compares False
    i, j = i[k], j[k]
    d = np.abs(Q[p, i] - Q[p, j])
    same = (np.minimum(d, TWO_PI - d) < DUPLICATE_TOL).all(axis=1)
    Q = Q.copy()
    Q[p[same], i[same]] = np.nan
    return Q


def _limit_copies(Q, lower, upper, linear=None) -> np.ndarray:
    """Every 2π shift of each solution (P,R,dof; NaN rows ignored) that fits within [lower, upper], packed
    per pose, NaN-padded. Joints without finite limits stay in [-π, π); ``linear`` joints (metres) are
    kept as they are when within their limits."""
    P, _, dof = Q.shape
    linear = np.zeros(dof, bool) if linear is None else np.asarray(linear, bool)
    finite = np.isfinite(lower) & np.isfinite(upper)
    lo, hi = np.where(finite, lower, -np.pi), np.where(finite, upper, np.pi)
    owner, slot = np.nonzero(np.isfinite(Q).all(axis=-1))
    q = Q[owner, slot]
    # the smallest representative of each angle at or above the lower limit, and how many 2π shifts fit
    r = q - lo + _LIMIT_TOL
    first = np.where(linear, q, lo + r - TWO_PI * np.floor(r / TWO_PI) - _LIMIT_TOL)
    n = np.where(finite, np.maximum(np.floor((hi + _LIMIT_TOL - first) / TWO_PI).astype(int) + 1, 0), 1)
    inside = (q >= lo - _LIMIT_TOL) & (q <= hi + _LIMIT_TOL)
    n = np.where(linear, inside.astype(int), n)
    # a range of exactly one turn holds -π and π alike: one joint position, not a second configuration
    n = np.where(hi - lo <= TWO_PI + _ONE_TURN_TOL, np.minimum(n, 1), n)
    total = n.prod(axis=1)
    if total.max(initial=0) <= 1:  # no joint range holds a second copy of any angle
        keep = total == 1
        return _scatter(np.clip(first[keep], lo, hi), owner[keep], P, dof)
    # expand each solution into its `total` copies: copy index l in mixed radix n gives each joint's shift
    src = np.repeat(np.arange(len(q)), total)
    local = np.arange(len(src)) - np.repeat(np.cumsum(total) - total, total)
    stride = np.cumprod(n[:, ::-1], axis=1)[:, ::-1]
    stride = np.concatenate([stride[:, 1:], np.ones((len(q), 1), int)], axis=1)
    digit = (local[:, None] // stride[src]) % n[src]
    out = np.clip(first[src] + TWO_PI * digit, lo, hi)
    return _scatter(out, owner[src], P, dof)
