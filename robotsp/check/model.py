"""The collision model of the checker: python-fcl bodies of the robot's links (from the URDF's own
``<collision>`` elements), its tool and the obstacles, the pairs to check, and forward kinematics of a
Pinocchio model loaded afresh from the URDF."""

from __future__ import annotations

import fcl
import numpy as np
import pinocchio as pin

from ..errors import InputError
from .geometry import Body, Groups, Urdf, geometry, mesh_parts, srdf_pairs, tf

#: samples per block when bounding distances to the pieces of exact mesh obstacles (bounds memory)
BLOCK = 256
#: boxes per exact mesh obstacle in the bound computed for every sample (the finer ones refine it on demand)
COARSE = 64


class FclModel:
    """The robot (from its URDF), its tool and the obstacles (the robot's, or ``obstacles``: Shapes in the
    world) as python-fcl objects, with the pairs to check derived independently of the planner; link poses
    from Pinocchio's forward kinematics of a model loaded afresh, placed at the robot's base."""

    def __init__(self, robot, obstacles=None):
        desc = robot.description
        urdf = Urdf(desc.urdf_path, desc.package_map, desc.package_dirs)  # validated before Pinocchio
        model = pin.buildModelFromUrdf(str(desc.urdf_path))
        if desc.removed_joints:
            ids = [model.getJointId(j) for j in desc.removed_joints]
            model = pin.buildReducedModel(model, ids, pin.neutral(model))
        if list(model.names) != list(robot.model.names):
            raise InputError(
                f"robot {robot.name}: the URDF's joints {list(model.names)[1:]} are not the robot's"
            )
        self.model, self.data = model, model.createData()
        self.base = np.asarray(robot.base, float)
        self.joint_names = [model.names[j] for j in range(1, model.njoints)]
        self.lower = np.array([urdf.joints[n][3] for n in self.joint_names])
        self.upper = np.array([urdf.joints[n][4] for n in self.joint_names])
        groups = Groups(urdf.collisions)
        for name, (jtype, parent, child, _, _) in urdf.joints.items():
            if jtype == "fixed" or name in desc.removed_joints:
                groups.union(parent, child)
        flange_link = (
            desc.flange if desc.flange in urdf.collisions else urdf.joints.get(desc.flange, (0, 0, None))[2]
        )
        if flange_link is None:
            raise InputError(
                f"robot {robot.name}: flange {desc.flange!r} is neither a link nor a joint of the URDF"
            )
        self.flange = model.getFrameId(desc.flange)
        self.tcp = np.asarray(robot.tool.tcp, float)
        self.bodies = self._bodies(robot, urdf, groups, obstacles)
        self.parts = self._parts(robot.obstacles if obstacles is None else obstacles)
        self._center = np.stack([b.center for b in self.bodies])
        self._half = np.stack([b.half for b in self.bodies])
        skip = {frozenset((groups.find(p), groups.find(c))) for t, p, c, _, _ in urdf.joints.values()}
        skip |= {frozenset((groups.find(a), groups.find(b))) for a, b in srdf_pairs(desc.srdf_path)
                 if a in urdf.collisions and b in urdf.collisions}  # fmt: skip
        skip.add(frozenset(("tool", groups.find(flange_link))))
        self._pairs(skip, np.asarray(robot.home, float))

    def _bodies(self, robot, urdf: Urdf, groups: Groups, obstacles) -> list[Body]:
        """Every collision body: the links' collision elements, the tool's shapes, the obstacles."""
        desc, model = robot.description, self.model
        bodies = []
        for link, elements in urdf.collisions.items():
            if any(link.startswith(p) for p in desc.removed_geometries):
                continue
            frame = model.getFrameId(link, pin.FrameType.BODY)
            if frame >= model.nframes:
                raise InputError(f"robot {robot.name}: link {link!r} of the URDF is not in its model")
            for k, (kind, size, mesh, scale, origin) in enumerate(elements):
                geom, c, h = geometry(kind, size, mesh, scale)
                name = link if len(elements) == 1 else f"{link}#{k}"
                bodies.append(Body(name, groups.find(link), frame, origin, fcl.CollisionObject(geom), c, h))
        for s in robot.tool.shapes:
            geom, c, h = geometry(s.kind.value, s.size, s.mesh, s.scale, s.exact)
            bodies.append(
                Body(f"tool:{s.name}", "tool", self.flange, s.pose, fcl.CollisionObject(geom), c, h)
            )
        for s in robot.obstacles if obstacles is None else obstacles:
            geom, c, h = geometry(s.kind.value, s.size, s.mesh, s.scale, s.exact)
            obj = fcl.CollisionObject(geom, tf(s.pose))
            bodies.append(Body(f"obstacle:{s.name}", f"obstacle:{s.name}", -1, s.pose, obj, c, h))
        return bodies

    def _parts(self, obstacles) -> dict[int, tuple]:
        """Body index -> boxes in the mesh's own frame that bound each exact mesh obstacle piecewise: (coarse
        centres, coarse half extents, fine centres, fine half extents); each coarse box bounds consecutive
        fine ones."""
        first = len(self.bodies) - len(obstacles)
        out = {}
        for k, s in enumerate(obstacles):
            if s.kind.value == "mesh" and s.exact:
                c, h = mesh_parts(s.mesh, s.scale)
                starts = np.arange(0, len(c), -(-len(c) // COARSE))
                lo, hi = np.minimum.reduceat(c - h, starts), np.maximum.reduceat(c + h, starts)
                out[first + k] = ((lo + hi) / 2, (hi - lo) / 2, c, h)
        return out

    def _pairs(self, skip: set, home: np.ndarray) -> None:
        """The pairs to check: bodies of different rigid groups, not both fixed in the world, not exempt
        (``skip``: pairs of groups) and not already touching at the home configuration."""
        bodies = self.bodies
        pairs, exempt = [], []
        for i, a in enumerate(bodies):
            for j in range(i + 1, len(bodies)):
                b = bodies[j]
                if a.group == b.group or (a.frame < 0 and b.frame < 0):
                    continue
                (exempt if frozenset((a.group, b.group)) in skip else pairs).append((i, j))
        poses = self.poses(home[None])[0]
        touching = [(i, j) for i, j in pairs if self._collide(poses, i, j)]
        self.touching_at_home = [(bodies[i].name, bodies[j].name) for i, j in touching]
        pairs = [p for p in pairs if p not in set(touching)]
        self.pairs = np.array(pairs, dtype=int).reshape(-1, 2)
        self.exempt = tuple((bodies[i].name, bodies[j].name) for i, j in exempt) + tuple(
            self.touching_at_home
        )
        self.obstacle_pairs = np.array(
            [k for k, (i, j) in enumerate(self.pairs) if bodies[i].frame < 0 or bodies[j].frame < 0],
            dtype=int,
        )

    # ----------------------------------------------------------------------- kinematics
    def frame_poses(self, Q, frames) -> np.ndarray:
        """(N, len(frames), 4, 4) world poses of model frames at configurations Q."""
        m, d = self.model, self.data
        out = np.empty((len(Q), len(frames), 4, 4))
        for n, q in enumerate(np.asarray(Q, float)):
            pin.forwardKinematics(m, d, q)
            for k, f in enumerate(frames):
                out[n, k] = pin.updateFramePlacement(m, d, f).homogeneous
        return self.base @ out

    def poses(self, Q) -> np.ndarray:
        """(N, B, 4, 4) world poses of every body at configurations Q."""
        frames = sorted({b.frame for b in self.bodies if b.frame >= 0})
        F = self.frame_poses(Q, frames)
        index = {f: k for k, f in enumerate(frames)}
        out = np.empty((len(F), len(self.bodies), 4, 4))
        for k, b in enumerate(self.bodies):
            out[:, k] = b.offset if b.frame < 0 else F[:, index[b.frame]] @ b.offset
        return out

    def tcp_poses(self, Q) -> np.ndarray:
        """(N, 4, 4) world poses of the TCP."""
        return self.frame_poses(Q, [self.flange])[:, 0] @ self.tcp

    def joint_origins(self, q) -> np.ndarray:
        """(dof, 3) world positions of the joint frames' origins at q."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, float))
        P = np.array([self.data.oMi[j].translation for j in range(1, self.model.njoints)])
        return P @ self.base[:3, :3].T + self.base[:3, 3]

    # ----------------------------------------------------------------------- collision and distance
    def _place(self, poses: np.ndarray, i: int) -> fcl.CollisionObject:
        b = self.bodies[i]
        if b.frame >= 0:
            b.obj.setTransform(tf(poses[i]))
        return b.obj

    def _collide(self, poses, i, j) -> bool:
        return (
            fcl.collide(
                self._place(poses, i), self._place(poses, j), fcl.CollisionRequest(), fcl.CollisionResult()
            )
            > 0
        )

    def _distance(self, poses, k: int) -> float:
        """Distance of checked pair ``k`` at the body poses ``poses`` (fcl's: negative where they overlap)."""
        i, j = self.pairs[k]
        d = fcl.distance(
            self._place(poses, i), self._place(poses, j), fcl.DistanceRequest(), fcl.DistanceResult()
        )
        return d

    def _box_in(self, Ti: np.ndarray, Tj: np.ndarray, i: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The boxes (centres, half extents) of bodies ``i`` at poses ``Ti``, as boxes aligned with the frames
        at poses ``Tj`` (poses (..., K, 4, 4), ``i`` (K,)): each holds its body, however the two turn."""
        c, h = self._center[i], self._half[i]
        Rj = Tj[..., :3, :3]
        R = np.swapaxes(Rj, -1, -2) @ Ti[..., :3, :3]
        t = np.einsum("...ji,...j->...i", Rj, Ti[..., :3, 3] - Tj[..., :3, 3])
        return np.einsum("...ij,...j->...i", R, c) + t, np.einsum("...ij,...j->...i", np.abs(R), h)

    @staticmethod
    def _gap(c, h, cb, hb):
        """Distance between boxes (c, h) and (cb, hb) of one frame (centres, half extents: (..., 3))."""
        return np.linalg.norm(np.maximum(np.abs(c - cb) - h - hb, 0.0), axis=-1)

    def _pair_gap(self, Pa: np.ndarray, Pb: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """A lower bound on the distance of bodies ``a`` and ``b`` at poses Pa and Pb: the larger of the gaps
        between one's box and the other's box turned into its frame."""
        c, h = self._box_in(Pa, Pb, a)
        g = self._gap(c, h, self._center[b], self._half[b])
        c, h = self._box_in(Pb, Pa, b)
        return np.maximum(g, self._gap(c, h, self._center[a], self._half[a]))

    def _gaps(self, P: np.ndarray, pairs: np.ndarray) -> np.ndarray:
        """(N, len(pairs)) lower bound on each pair's distance at the body poses P (0 where the bound finds
        them overlapping). Two moving bodies: the larger of the gaps between one's box and the other's box
        turned into its frame. A body and an obstacle: the gap between the obstacle's own box, in its frame,
        and the body's world box turned into that frame; an exact mesh obstacle's coarse pieces too."""
        fixed = np.array([b.frame < 0 for b in self.bodies])
        i, j = pairs[:, 0], pairs[:, 1]
        moving = np.flatnonzero(~fixed[i] & ~fixed[j])
        # (obstacle, the pairs' columns with it, the bodies paired with it), grouped once for every block
        groups = [(o, cols, pairs[cols, 1 - side]) for o in np.flatnonzero(fixed) for side in (0, 1)
                  if len(cols := np.flatnonzero(pairs[:, side] == o))]  # fmt: skip
        eye = np.broadcast_to(np.eye(4), (1, len(self.bodies), 4, 4))
        gap = np.empty((len(P), len(pairs)))
        for s in range(0, len(P), BLOCK):
            Pb = P[s : s + BLOCK]
            cw, hw = self._box_in(Pb, eye, np.arange(len(self.bodies)))  # world boxes
            if len(moving):
                a, b = i[moving], j[moving]
                gap[s : s + BLOCK, moving] = self._pair_gap(Pb[:, a], Pb[:, b], a, b)
            for o, cols, m in groups:
                T = self.bodies[o].offset
                R = T[:3, :3]
                c, h = (cw[:, m] - T[:3, 3]) @ R, hw[:, m] @ np.abs(R)
                gap[s : s + BLOCK, cols] = self._gap(c, h, self._center[o], self._half[o])
                if o in self.parts:
                    part = self._gap(c[..., None, :], h[..., None, :], *self.parts[o][:2]).min(axis=-1)
                    gap[s : s + BLOCK, cols] = np.maximum(gap[s : s + BLOCK, cols], part)
        return gap

    def _fine_gaps(self, P: np.ndarray, n: np.ndarray, pairs: np.ndarray) -> np.ndarray:
        """A tighter lower bound than ``_gaps`` for each body pair ``pairs[k]`` at sample ``n[k]``: the larger
        of the gaps between one body's box and the other's box turned into its frame; for an exact mesh
        obstacle, its fine pieces."""
        out = np.empty(len(n))
        for s in range(0, len(n), BLOCK):
            r = slice(s, s + BLOCK)
            a, b = pairs[r, 0], pairs[r, 1]
            out[r] = self._pair_gap(P[n[r], a], P[n[r], b], a, b)
        for o, (_, _, cf, hf) in self.parts.items():
            for side in (0, 1):
                rows = np.flatnonzero(pairs[:, side] == o)
                for s in range(0, len(rows), BLOCK):
                    r = rows[s : s + BLOCK]
                    m = pairs[r, 1 - side]
                    c, h = self._box_in(P[n[r], m], P[n[r], o], m)
                    out[r] = np.maximum(out[r], self._gap(c[:, None], h[:, None], cf, hf).min(axis=-1))
        return out

    def gaps(self, P: np.ndarray) -> np.ndarray:
        """(N, len(pairs)) lower bounds on every checked pair's distance at the body poses P (N, B, 4, 4), for
        ``collisions`` and ``clearance`` to share."""
        return self._gaps(P, self.pairs)

    def collisions(self, P: np.ndarray, gaps: np.ndarray | None = None) -> list[tuple[int, int]]:
        """(sample, pair) of every pair in collision at the body poses P (N, B, 4, 4); ``gaps``: ``gaps(P)``
        if already computed."""
        if not len(self.pairs):
            return []
        n, k = np.nonzero((self.gaps(P) if gaps is None else gaps) <= 1e-9)
        near = self._fine_gaps(P, n, self.pairs[k]) <= 1e-9
        return [(int(a), int(b)) for a, b in zip(n[near], k[near]) if self._collide(P[a], *self.pairs[b])]

    def in_collision(self, q) -> bool:
        """True where configuration q collides (any checked pair)."""
        return bool(self.collisions(self.poses(np.asarray(q, float)[None])))

    def clearance(self, P: np.ndarray, skip=(), gaps: np.ndarray | None = None) -> tuple[float, int, int]:
        """(distance, sample, pair) of the smallest distance between robot or tool and an obstacle over
        the body poses P, (inf, -1, -1) without obstacles. Exact: pairs are measured in increasing order of
        their bounding-box gap, a lower bound, until that bound exceeds the best distance found; colliding
        (sample, pair) in ``skip`` count as 0; ``gaps``: ``gaps(P)`` if already computed."""
        pairs = self.obstacle_pairs
        if not len(pairs):
            return np.inf, -1, -1
        touching = [(n, k) for n, k in skip if k in set(pairs.tolist())]
        if touching:
            return 0.0, *touching[0]
        lb = self._gaps(P, self.pairs[pairs]) if gaps is None else gaps[:, pairs]
        if not lb.size:
            return np.inf, -1, -1
        # the distance at the smallest bound rules out every (sample, pair) whose bound is not below it
        n0, k0 = np.unravel_index(int(np.argmin(lb)), lb.shape)
        best, where = max(self._distance(P[n0], pairs[k0]), 0.0), (int(n0), int(pairs[k0]))
        flat = lb.ravel()
        below = np.flatnonzero(flat < best)
        order = below[np.argsort(flat[below])]
        bounds = flat[order]
        # in increasing order of the coarse bound, a block at a time; within a block, what the fine bound
        # or the coarse bound rules out against the best so far is not measured (the best only decreases)
        for s in range(0, len(order), BLOCK):
            if bounds[s] >= best:
                break
            block = order[s : s + BLOCK][bounds[s : s + BLOCK] < best]
            n, kk = np.unravel_index(block, lb.shape)
            fine = self._fine_gaps(P, n, self.pairs[pairs[kk]])
            for t in np.flatnonzero(fine < best):
                if lb[n[t], kk[t]] >= best:
                    break
                if fine[t] >= best:
                    continue
                dist = self._distance(P[n[t]], pairs[kk[t]])
                if dist < best:
                    best, where = max(dist, 0.0), (int(n[t]), int(pairs[kk[t]]))
        return best, *where

    def pair_names(self, k: int) -> tuple[str, str]:
        i, j = self.pairs[k]
        return self.bodies[i].name, self.bodies[j].name
