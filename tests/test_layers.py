"""Configuration layers from the analytic IK (EAIK) against the UR closed form, the free-DoF sweep, and
configuration filtering; the closed form itself checked against the URDF first."""

import numpy as np
import pinocchio as pin
import pytest
from ur_closed_form import UR_DH, fk_tool0, ik_tool0

from robotsp.check import FclModel
from robotsp.errors import InputError, UnreachableError
from robotsp.layers import compute_layers, free_dof_angles, target_frames
from robotsp.robot import load_robot
from robotsp.tasks import Tasks


def _pin_tool0(robot, q):
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    return data.oMf[robot.model.getFrameId("tool0")].homogeneous


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_ik_round_trip_against_pinocchio(name):
    """Every IK solution of a random reachable pose reproduces it under Pinocchio's FK (< 1e-6), and the
    configuration that produced the pose is among the solutions."""
    robot = load_robot(name)
    Q = np.random.default_rng(1).uniform(-np.pi, np.pi, (100, 6))
    T = np.array([_pin_tool0(robot, q) for q in Q])
    S = ik_tool0(T, UR_DH[name])
    found = 0
    for k in range(len(Q)):
        sols = S[k][np.isfinite(S[k]).all(axis=1)]
        assert len(sols) >= 1
        for q in sols:
            assert np.abs(_pin_tool0(robot, q) - T[k]).max() < 1e-6
        d = np.abs((sols - Q[k] + np.pi) % (2 * np.pi) - np.pi).max(axis=1)
        found += d.min() < 1e-6
    assert found == len(Q)


def test_dh_fk_matches_urdf():
    """The DH chain (base turned by π about z) is the URDF's tool0 kinematics."""
    robot = load_robot("ur5")
    for q in np.random.default_rng(2).uniform(-np.pi, np.pi, (20, 6)):
        assert np.abs(fk_tool0(q, UR_DH["ur5"])[0] - _pin_tool0(robot, q)).max() < 1e-9


def test_up_to_eight_distinct_solutions():
    """A generic pose in the workspace has 8 distinct solutions."""
    robot = load_robot("ur5")
    q = np.array([0.3, -1.2, 1.4, -1.0, 1.2, 0.4])
    S = ik_tool0(_pin_tool0(robot, q)[None], UR_DH["ur5"])[0]
    assert np.isfinite(S).all() and len(np.unique(np.round(S, 6), axis=0)) == 8


def test_unreachable_pose_has_no_solution():
    """A pose 3 m away has no solution (all NaN), not a wrong one."""
    T = np.eye(4)
    T[:3, 3] = (3.0, 0, 0)
    assert np.isnan(ik_tool0(T[None], UR_DH["ur5"])).all()
    assert np.isnan(load_robot("ur5").ik().solve(T[None])).all()


def test_free_dof_angles():
    """Angles cover the circle with the step; invalid steps are refused."""
    assert len(free_dof_angles(np.pi / 4)) == 8 and len(free_dof_angles(np.pi)) == 2
    assert len(free_dof_angles(2 * np.pi)) == 1
    for bad in (0.0, -1.0, 7.0, np.nan):
        with pytest.raises(InputError, match="step size"):
            free_dof_angles(bad)


def test_layers_reach_their_targets(panel, ur5, layers):
    """Every kept configuration puts the drill tip 1 cm before its hole with the drilling axis along the
    hole's direction, at the free-DoF angle it is labelled with; and it is within limits and
    collision-free."""
    L = layers
    tgt = np.repeat(np.arange(len(L)), L.counts)
    frames = target_frames(panel.tool_positions[L.rows], panel.directions[L.rows], free_dof_angles(L.step))
    for k in np.random.default_rng(0).choice(L.total, 300, replace=False):
        T = ur5.tool_pose(L.configs[k])
        i = tgt[k]
        assert np.allclose(T[:3, 3], panel.tool_positions[L.rows[i]], atol=1e-6)
        assert np.allclose(T[:3, 0], panel.directions[L.rows[i]], atol=1e-6)
        a = int(round(L.angle[k] / L.step))
        assert np.allclose(T, frames[i, a], atol=1e-6)
    assert ur5.within_limits(L.configs).all()
    assert not ur5.worker().in_collision(L.configs).any()


def test_eaik_layers_equal_the_closed_form_layers(panel, ur5, layers):
    """On the panel at π/4 the layers from EAIK hold exactly the closed form's solutions that are within
    limits and collision-free (angles compared modulo 2π): nothing missing, nothing extra."""
    angles = free_dof_angles(np.pi / 4)
    frames = target_frames(panel.tool_positions, panel.directions, angles) @ np.linalg.inv(ur5.tool.tcp)
    S = ik_tool0(frames.reshape(-1, 4, 4), UR_DH["ur5"]).reshape(len(panel), -1, 6)
    worker = ur5.worker()
    for i in range(len(panel)):
        ref = S[i][np.isfinite(S[i]).all(axis=1)]
        ref = ref[ur5.within_limits(ref) & ~worker.in_collision(ref)]
        got = layers.layer(i)
        d = np.abs((ref[:, None] - got[None] + np.pi) % (2 * np.pi) - np.pi).max(axis=-1)
        assert len(ref) == len(got) and (d.min(axis=1) < 1e-6).all() and (d.min(axis=0) < 1e-6).all(), i


def test_layer_counts_near_paper(layers):
    """All 245 holes are reachable at π/4 and the configuration count is within 10 % of the paper's 6,990."""
    assert len(layers) == 245 and len(layers.skipped) == 0
    assert abs(layers.total - 6990) / 6990 < 0.10


def test_collision_filter_agrees_with_fcl(ur5, layers, panel):
    """An independent python-fcl check over trimesh meshes agrees: kept configurations are free, and most
    configurations the filter dropped for collision really collide."""
    fc = FclModel(ur5)
    rng = np.random.default_rng(0)
    for q in layers.configs[rng.choice(layers.total, 60, replace=False)]:
        assert not fc.in_collision(q)
    frames = target_frames(panel.tool_positions[:40], panel.directions[:40], free_dof_angles(np.pi / 4))
    S = ur5.ik().solve((frames @ np.linalg.inv(ur5.tool.tcp)).reshape(-1, 4, 4)).reshape(-1, 6)
    S = S[np.isfinite(S).all(axis=1)]
    dropped = S[ur5.worker().in_collision(S)]
    picks = dropped[rng.choice(len(dropped), 40, replace=False)]
    agree = np.mean([fc.in_collision(q) for q in picks])
    assert agree >= 0.95


def test_unreachable_target_is_named(ur5):
    """A target out of reach is an error naming its task-file index, or skipped on request."""
    t = Tasks([[0.57, 0.0, 0.45], [3.0, 0.0, 0.4]], [[1, 0, 0], [1, 0, 0]])
    with pytest.raises(UnreachableError, match=r"target 1 out of reach") as e:
        compute_layers(t, ur5, np.pi / 2)
    assert e.value.indices == (1,)
    L = compute_layers(t, ur5, np.pi / 2, skip_unreachable=True)
    assert L.targets.tolist() == [0] and L.skipped.tolist() == [1]
