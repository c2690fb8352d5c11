"""OpenRAVE's BiRRT as the paper's Step 3 ran it (``BirrtPlanner`` of OpenRAVE's rplanners): two trees, the
goal as the first sample, then uniform samples within the joint limits and the goal again with probability
``GOAL_BIAS``; each extension walks toward its target in steps of ``STEP_LENGTH``, adding a node at every
step, until it collides, arrives or has taken ``MAX_EXTEND_STEPS``; iterations are counted as OpenRAVE counts
them; the path found is then shortened by ``OPTIMIZE_TRIALS`` random straight shortcuts between its nodes
(``_SimpleOptimizePath``). Reproduces the paper's planner, not ours: robotsp's own Step 3 is
``robotsp.planning``."""

from __future__ import annotations

from collections.abc import Callable
from enum import Enum

import numpy as np

from .validate import integer

#: OpenRAVE's default step of a tree extension (PlannerParameters::_fStepLength), joint-space L2 (rad)
STEP_LENGTH = 0.04
#: BirrtPlanner's _fGoalBiasProb: every iteration draws a uniform number and samples the goal when it falls
#: below this (the first iteration always samples it)
GOAL_BIAS = 0.01
#: Steps an extension takes at most (the loop bound of OpenRAVE's SpatialTree::Extend)
MAX_EXTEND_STEPS = 100
#: Random straight shortcuts BirrtPlanner applies to the path it found (_SimpleOptimizePath(path, 10))
OPTIMIZE_TRIALS = 10
#: The joint resolution (rad) at which OpenRAVE's straight-line check samples a shortcut; its samples become
#: the path's nodes (the DAE's discretization_resolution)
RESOLUTION = 0.02

#: a straight joint segment is free: (q0, q1) -> bool
SegmentFree = Callable[[np.ndarray, np.ndarray], bool]
#: which of a walk's consecutive segments collides first: (points (k+1, d)) -> index of the first blocked
#: segment, or k if all k are free
FirstBlocked = Callable[[np.ndarray], int]


class Extend(Enum):
    """How an extension toward a target ended (OpenRAVE's ExtendType)."""

    FAILED = "failed"  # no node added
    ADVANCED = "advanced"  # some nodes added, target not reached (ET_Sucess)
    CONNECTED = "connected"  # target reached


class _Tree:
    """Nodes and parents of one tree; nearest neighbour by joint-space L2: the DAE's planning weights (1). The
    authors' script then set OpenRAVE's link-statistics weights and resolutions (raveutils' load_link_stats,
    xyzdelta 0.01), which OpenRAVE's revisions compute differently; which one they ran is not recorded."""

    def __init__(self, root: np.ndarray):
        self.q = np.empty((64, len(root)))
        self.parent = np.empty(64, dtype=np.intp)
        self.q[0], self.parent[0], self.n = root, -1, 1

    def add(self, q: np.ndarray, parent: int) -> int:
        if self.n == len(self.q):
            self.q = np.concatenate([self.q, np.empty_like(self.q)])
            self.parent = np.concatenate([self.parent, np.empty_like(self.parent)])
        self.q[self.n], self.parent[self.n] = q, parent
        self.n += 1
        return self.n - 1

    def nearest(self, q: np.ndarray) -> int:
        return int(np.argmin(np.sum((self.q[: self.n] - q) ** 2, axis=1)))

    def chain(self, i: int) -> list[np.ndarray]:
        """Nodes from node i back to the root."""
        out = []
        while i >= 0:
            out.append(self.q[i])
            i = int(self.parent[i])
        return out

    def extend(self, target: np.ndarray, first_blocked: FirstBlocked) -> tuple[Extend, int]:
        """Walk from the nearest node toward ``target`` (OpenRAVE's SpatialTree::Extend): the whole walk is
        laid out at once and checked in one batch, which gives the nodes the step-by-step loop would add."""
        i = self.nearest(target)
        start = self.q[i]
        dist = float(np.linalg.norm(target - start))
        if dist <= 0.01 * STEP_LENGTH:
            return Extend.CONNECTED, i
        # steps until the target is within 1 % of a step, the last one landing on it
        needed = int(np.ceil((dist - 0.01 * STEP_LENGTH) / STEP_LENGTH - 1e-12))
        k = min(needed, MAX_EXTEND_STEPS)
        along = np.minimum(np.arange(1, k + 1) * STEP_LENGTH, dist) / dist
        walk = np.vstack([start, start + along[:, None] * (target - start)])
        free = first_blocked(walk)
        for p in walk[1 : free + 1]:
            i = self.add(p, i)
        if free == 0:
            return Extend.FAILED, i
        if free == k and needed < MAX_EXTEND_STEPS:  # arrived with a step of the loop to spare
            return Extend.CONNECTED, i
        return Extend.ADVANCED, i


def birrt(
    qa,
    qb,
    *,
    first_blocked: FirstBlocked,
    segment_free: SegmentFree,
    lower,
    upper,
    rng: np.random.Generator,
    iterations: int = 100,
) -> np.ndarray | None:
    """A path (k, d) from qa to qb found as OpenRAVE's BiRRT finds one with ``iterations`` (its
    SetMaxIterations), shortened by its _SimpleOptimizePath; None if it found none."""
    integer(iterations, "BiRRT iterations", low=1)
    qa, qb = np.asarray(qa, dtype=float), np.asarray(qb, dtype=float)
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    forward, backward = _Tree(qa), _Tree(qb)
    a, b = forward, backward
    it = 0
    while it < 3 * iterations:
        it += 1
        goal = rng.random() < GOAL_BIAS
        sample = qb if it == 1 or goal else rng.uniform(lower, upper)
        state, ia = a.extend(sample, first_blocked)
        if state is Extend.FAILED:
            continue
        state, ib = b.extend(a.q[ia], first_blocked)
        if state is Extend.CONNECTED:
            i_fwd, i_bwd = (ia, ib) if a is forward else (ib, ia)
            path = forward.chain(i_fwd)[::-1] + backward.chain(i_bwd)
            return simple_optimize(np.array(path), segment_free, rng)
        a, b = b, a
        it += 3
    return None


def simple_optimize(path: np.ndarray, segment_free: SegmentFree, rng: np.random.Generator) -> np.ndarray:
    """OpenRAVE's _SimpleOptimizePath with OPTIMIZE_TRIALS: pick a node and a later one at random; if the
    straight line between them is free, its samples (every RESOLUTION rad) replace the nodes between."""
    nodes = list(path)
    rejected, trials = 0, OPTIMIZE_TRIALS
    while trials > 0 and rejected < len(nodes) + 4 and len(nodes) > 2:
        trials -= 1
        r0, r1 = (int(x) for x in rng.integers(0, 2**32, size=2))
        end = 2 + r0 % (len(nodes) - 2)
        start = r1 % (end - 1)
        rejected += 1
        if not segment_free(nodes[start], nodes[end]):
            rejected += 1
            if rejected - 1 > len(nodes) + 8:
                break
            continue
        nodes[start + 1 : end] = list(_line(nodes[start], nodes[end])[1:-1])
        rejected = 0
    return np.array(nodes)


def _line(q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """The samples OpenRAVE's straight-line check visits from q0 to q1, both ends included."""
    steps = max(1, int(np.ceil(np.max(np.abs(q1 - q0)) / RESOLUTION - 1e-12)))
    return q0 + np.linspace(0.0, 1.0, steps + 1)[:, None] * (q1 - q0)
