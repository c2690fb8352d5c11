"""OpenRAVE's BiRRT as re-implemented for the paper's Step 3: the extension's steps and verdicts as OpenRAVE's
SpatialTree::Extend gives them (hand-computed), paths that are free and end where asked in a toy world with a
wall, OpenRAVE's iteration count, and the path shortening that only ever removes detours."""

import numpy as np
import pytest

from robotsp.birrt import (
    GOAL_BIAS,
    MAX_EXTEND_STEPS,
    STEP_LENGTH,
    Extend,
    _line,
    _Tree,
    birrt,
    simple_optimize,
)

LOWER, UPPER = np.array([-1.0, -1.0]), np.array([1.0, 1.0])


def _blocked(q: np.ndarray) -> np.ndarray:
    """A wall at x = 0 for y < 0.5 (2-D toy world)."""
    q = np.atleast_2d(q)
    return (np.abs(q[:, 0]) < 0.05) & (q[:, 1] < 0.5)


def _dense(p, q, step=1e-3) -> np.ndarray:
    n = max(1, int(np.ceil(np.linalg.norm(q - p) / step)))
    return p + np.linspace(0, 1, n + 1)[:, None] * (q - p)


def segment_free(p, q) -> bool:
    return not _blocked(_dense(np.asarray(p), np.asarray(q))).any()


def first_blocked(walk: np.ndarray) -> int:
    for j in range(len(walk) - 1):
        if not segment_free(walk[j], walk[j + 1]):
            return j
    return len(walk) - 1


def free_space(walk: np.ndarray) -> int:
    return len(walk) - 1


def test_an_extension_steps_toward_its_target_and_lands_on_it():
    tree = _Tree(np.zeros(2))
    state, last = tree.extend(np.array([0.1, 0.0]), free_space)
    assert state is Extend.CONNECTED
    # 0.04, 0.08, then the target itself (the remaining 0.02 is less than a step)
    np.testing.assert_allclose(tree.q[1 : tree.n, 0], [0.04, 0.08, 0.1])
    assert tree.parent[1 : tree.n].tolist() == [0, 1, 2] and last == 3


def test_an_extension_within_one_percent_of_a_step_is_connected_without_a_node():
    tree = _Tree(np.zeros(2))
    state, last = tree.extend(np.array([0.0003, 0.0]), free_space)
    assert (state, last, tree.n) == (Extend.CONNECTED, 0, 1)
    # 3 steps and 0.3 % of a step left: connected at the third node, which is not the target
    state, last = tree.extend(np.array([3.003 * STEP_LENGTH, 0.0]), free_space)
    assert state is Extend.CONNECTED and tree.n == 4
    np.testing.assert_allclose(tree.q[last], [3 * STEP_LENGTH, 0.0])


def test_an_extension_stops_after_its_step_limit_or_before_a_collision():
    tree = _Tree(np.zeros(2))
    far = np.array([MAX_EXTEND_STEPS * STEP_LENGTH * 2, 0.0])
    state, last = tree.extend(far, free_space)
    assert state is Extend.ADVANCED and tree.n == MAX_EXTEND_STEPS + 1
    np.testing.assert_allclose(tree.q[last], [MAX_EXTEND_STEPS * STEP_LENGTH, 0.0])
    # exactly 100 steps away: OpenRAVE's loop ends before it sees it has arrived
    tree = _Tree(np.zeros(2))
    state, _ = tree.extend(np.array([MAX_EXTEND_STEPS * STEP_LENGTH, 0.0]), free_space)
    assert state is Extend.ADVANCED
    tree = _Tree(np.array([-0.2, 0.0]))
    state, last = tree.extend(np.array([0.2, 0.0]), first_blocked)  # the wall spans x in (-0.05, 0.05)
    assert state is Extend.ADVANCED and tree.q[last, 0] < -0.05 and tree.q[last, 0] > -0.05 - STEP_LENGTH
    tree = _Tree(np.array([-0.06, 0.0]))
    assert tree.extend(np.array([0.2, 0.0]), first_blocked)[0] is Extend.FAILED and tree.n == 1


@pytest.mark.parametrize("seed", range(5))
def test_a_path_around_the_wall_is_free_and_joins_start_and_goal(seed):
    qa, qb = np.array([-0.5, -0.5]), np.array([0.5, -0.5])
    path = birrt(qa, qb, first_blocked=first_blocked, segment_free=segment_free, lower=LOWER, upper=UPPER,
                 rng=np.random.default_rng(seed), iterations=1000)  # fmt: skip
    assert path is not None
    np.testing.assert_array_equal(path[0], qa)
    np.testing.assert_allclose(path[-1], qb)
    assert all(segment_free(p, q) for p, q in zip(path[:-1], path[1:]))
    assert np.all(path >= LOWER) and np.all(path <= UPPER)
    assert np.max(path[:, 1]) > 0.5  # it went over the wall


def test_a_free_straight_line_comes_back_as_points_on_it():
    qa, qb = np.array([-0.5, 0.6]), np.array([0.5, 0.9])
    path = birrt(qa, qb, first_blocked=first_blocked, segment_free=segment_free, lower=LOWER, upper=UPPER,
                 rng=np.random.default_rng(0))  # fmt: skip
    assert path is not None
    d = (qb - qa) / np.linalg.norm(qb - qa)
    off = (path - qa) - ((path - qa) @ d)[:, None] * d
    np.testing.assert_allclose(off, 0.0, atol=1e-12)


def test_iterations_are_counted_as_openrave_counts_them():
    """Three count units per iteration, four per extension pair that did not connect: one iteration allows
    a single pair, which cannot get around the wall."""
    qa, qb = np.array([-0.5, -0.5]), np.array([0.5, -0.5])
    calls = []

    def counting(walk):
        calls.append(len(walk))
        return first_blocked(walk)

    path = birrt(qa, qb, first_blocked=counting, segment_free=segment_free, lower=LOWER, upper=UPPER,
                 rng=np.random.default_rng(0), iterations=1)  # fmt: skip
    assert path is None and len(calls) == 2


def test_the_goal_is_sampled_first_then_with_openraves_goal_bias():
    """Every extension is blocked, so tree A stays the start's and each iteration extends it once: the walks
    that head for qb are the goal samples, the first and about GOAL_BIAS of the 2,999 after it."""
    qa, qb = np.array([-0.5, -0.5]), np.array([0.5, -0.5])
    heading = []

    def blocked(walk):
        step = walk[1] - walk[0]
        heading.append(bool(np.allclose(step / np.linalg.norm(step), (qb - qa) / np.linalg.norm(qb - qa))))
        return 0

    path = birrt(qa, qb, first_blocked=blocked, segment_free=segment_free, lower=LOWER, upper=UPPER,
                 rng=np.random.default_rng(0), iterations=1000)  # fmt: skip
    assert path is None and len(heading) == 3000 and heading[0]
    expected = GOAL_BIAS * 2999  # binomial: mean about 30, standard deviation about 5.5
    assert abs(sum(heading[1:]) - expected) < 4 * np.sqrt(expected)


def test_path_shortening_keeps_the_ends_and_free_segments_and_never_lengthens():
    rng = np.random.default_rng(3)
    zigzag = np.array([[-0.5, -0.5], [-0.4, 0.7], [-0.2, 0.6], [0.1, 0.9], [0.3, 0.55], [0.5, -0.5]])
    out = simple_optimize(zigzag, segment_free, rng)
    np.testing.assert_array_equal(out[0], zigzag[0])
    np.testing.assert_array_equal(out[-1], zigzag[-1])
    assert all(segment_free(p, q) for p, q in zip(out[:-1], out[1:]))
    length = lambda P: np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1))  # noqa: E731
    assert length(out) <= length(zigzag) + 1e-12
    assert length(out) < length(zigzag) - 0.1  # some shortcut over the peaks was free


def test_a_shortcut_is_sampled_at_the_joint_resolution():
    pts = _line(np.zeros(2), np.array([0.1, 0.03]))
    assert len(pts) == 6  # 0.1 / 0.02 = 5 steps
    np.testing.assert_allclose(np.diff(pts, axis=0), [[0.02, 0.006]] * 5)
