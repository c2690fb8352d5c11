"""The robot: files from example-robot-data, the drill, limits, weights and the collision scene."""

import numpy as np
import pinocchio as pin
import pytest
import trimesh

from robotsp.errors import InputError
from robotsp.paths import example_robot_data_share
from robotsp.robot import load_robot
from robotsp.robot_registry import PAPER_ACCELERATION as ACCELERATION_LIMIT
from robotsp.robot_registry import PAPER_VELOCITY as VELOCITY_LIMIT
from robotsp.scene import floor, panel_plate
from robotsp.shapes import Shape


def test_share_folder_is_the_installed_package():
    """The URDFs are found inside the installed example-robot-data distribution, not a machine path."""
    import importlib.metadata

    share = example_robot_data_share()
    root = importlib.metadata.distribution("example-robot-data").locate_file("")
    assert str(share).startswith(str(root))
    assert (share / "example-robot-data/robots/ur_description/urdf/ur5_joint_limited_robot.urdf").is_file()


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_arms_load_with_drill(name):
    """UR3, UR5 and UR10 load the same way, with ±π limits, the paper's velocity/acceleration limits,
    the drill's bodies and no dummy ee_link box."""
    r = load_robot(name, [floor()])
    names = [g.name for g in r.collision_model.geometryObjects]
    assert {"tool:mount", "tool:body", "tool:bit", "obstacle:floor"} <= set(names)
    assert not any(n.startswith("ee_link") for n in names)
    assert np.allclose(r.lower, -np.pi) and np.allclose(r.upper, np.pi)
    assert np.allclose(r.velocity, VELOCITY_LIMIT) and np.allclose(r.acceleration, ACCELERATION_LIMIT)
    assert not r.worker().in_collision(r.home)[0]


def test_drill_is_side_mounted(ur5):
    """The tip is 0.05 m along tool0's z and 0.12 m along its x; the drilling axis is tool0's x-axis."""
    data = ur5.model.createData()
    q = np.random.default_rng(0).uniform(-1, 1, 6)
    pin.framesForwardKinematics(ur5.model, data, q)
    T0 = data.oMf[ur5.model.getFrameId("tool0")].homogeneous
    T = ur5.tool_pose(q)
    assert np.allclose(T[:3, 3], T0[:3, 3] + 0.05 * T0[:3, 2] + 0.12 * T0[:3, 0])
    assert np.allclose(T[:3, 0], T0[:3, 0])


def test_joint_weights_bound_point_motion(ur5):
    """No mesh vertex or drill point moves more than weight_k·|Δq_k| when joint k turns by Δq_k."""
    model, data = ur5.model, ur5.model.createData()
    pts = []
    for g in ur5.collision_model.geometryObjects:
        if g.parentJoint == 0:
            continue
        if g.meshPath and g.meshPath.endswith(".stl"):
            v = trimesh.load(g.meshPath, force="mesh").vertices * g.meshScale
        else:
            v = np.zeros((1, 3))
        pts.append((g.parentJoint, g.placement.homogeneous, v))
    rng = np.random.default_rng(0)
    for _ in range(10):
        q = rng.uniform(-np.pi, np.pi, 6)
        for k in range(6):
            dq = np.zeros(6)
            dq[k] = 1e-3

            def world(qq):
                pin.forwardKinematics(model, data, qq)
                return np.vstack(
                    [(data.oMi[j].homogeneous @ P @ np.c_[v, np.ones(len(v))].T)[:3].T for j, P, v in pts]
                )

            moved = np.linalg.norm(world(q + dq) - world(q), axis=1).max()
            assert moved <= ur5.joint_weights[k] * 1e-3 * (1 + 1e-6)


def test_scene_collisions(ur5):
    """The arm pointing up is free; swung below the base it hits the floor, and not once the floor is
    removed."""
    q = np.array([0.0, -1.57, 0.0, -1.57, 0.0, 0.0])
    q_down = np.array([0.0, 1.2, 0.0, 0.0, 0.0, 0.0])  # upper arm swung below the base
    assert not ur5.worker().in_collision(q)[0]
    assert ur5.worker().in_collision(q_down)[0]
    assert "obstacle:floor" in sum(ur5.worker().colliding_pairs(q_down), ())
    assert not ur5.with_obstacles([]).worker().in_collision(q_down)[0]


def test_user_fixture_is_an_obstacle(ur5):
    """A user-added box around the tool makes the configuration collide."""
    q = np.array([2.5, -1.0, 1.0, -1.5, -1.5, 0.0])  # tool away from the panel
    T = np.eye(4)
    T[:3, 3] = ur5.tool_pose(q)[:3, 3]
    r = ur5.with_obstacles(list(ur5.obstacles) + [Shape("fixture", "box", (0.1, 0.1, 0.1), T)])
    assert r.worker().in_collision(q)[0] and not ur5.worker().in_collision(q)[0]


def test_panel_plate_lies_behind_holes(panel):
    """The plate starts at the holes' plane x = 0.57 and extends along the drilling direction."""
    ob = panel_plate(panel)
    c, R = ob.pose[:3, 3], ob.pose[:3, :3]
    half = R @ (np.array(ob.size) / 2)
    assert np.isclose(c[0] - abs(half[0]), 0.57) and c[0] > 0.57


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(name="ur7"), "unknown robot 'ur7'"),
        (dict(velocity=(1, 1, 1)), r"velocity must have one value per joint, shape \(6,\)"),
        (
            dict(acceleration=(1, 1, 1, 1, 1, -1)),
            "acceleration must be finite and positive for every joint; joint 6",
        ),
        (dict(home=(0, 1.2, 0, 0, 0, 0), obstacles=[floor()]), "home .* is in collision"),
        (dict(home=(4, 0, 0, 0, 0, 0)), "outside the joint limits"),
    ],
)
def test_bad_robot_options(kwargs, message):
    """Bad robot options are InputErrors naming the field."""
    with pytest.raises(InputError, match=message):
        load_robot(**kwargs)


def test_bad_obstacle():
    """An obstacle with a wrong size or shape is an InputError naming it."""
    with pytest.raises(InputError, match="shape 'b'"):
        Shape("b", "box", (1, 1))
    with pytest.raises(InputError, match="unknown shape"):
        Shape("c", "cone", (1,))


def test_collision_check_until_first_answers_any_and_stops(ur5):
    """in_collision_until_first agrees with in_collision on "does any row collide?" and on every row up to
    the first collision, and skips the rest (a later colliding row reads False)."""
    w = ur5.worker()
    rng = np.random.default_rng(3)
    Q = rng.uniform(ur5.lower, ur5.upper, (400, ur5.dof))
    full = w.in_collision(Q)
    assert 0 < full.sum() < len(Q) - 1
    for lo in range(0, 400, 20):
        B = Q[lo : lo + 20]
        ref, first = full[lo : lo + 20], w.in_collision_until_first(B)
        assert first.any() == ref.any()
        k = int(np.argmax(ref)) if ref.any() else len(B)
        assert np.array_equal(first[: k + 1], ref[: k + 1])
    rows = np.flatnonzero(full)
    B = Q[[rows[0], rows[1]]]  # two colliding rows: the second is not checked
    assert w.in_collision(B).tolist() == [True, True]
    assert w.in_collision_until_first(B).tolist() == [True, False]


def test_first_of_each_row_is_what_numpy_s_unique_finds():
    """The distinct rows' first occurrences and each row's group, as np.unique(axis=0) gives them (the
    distinct rows in another order): rows drawn from a few values, signed zeros among them, and no rows."""
    from robotsp.robot import first_of_each

    rng = np.random.default_rng(8)
    for n, d in ((500, 6), (40, 1), (1, 3), (0, 6)):
        rows = rng.choice([-1.5, -0.0, 0.0, 0.25, 2.0], size=(n, d))
        first, inverse = first_of_each(rows)
        _, ref_first, ref_inverse = np.unique(rows, axis=0, return_index=True, return_inverse=True)
        assert sorted(first.tolist()) == sorted(ref_first.tolist())
        assert first[inverse].tolist() == ref_first[ref_inverse.reshape(-1)].tolist()
