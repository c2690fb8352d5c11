"""The Kinova Jaco 2 of example-robot-data: its continuous joints made revolute give the same forward
kinematics as the URDF as shipped (Pinocchio's cos/sin joints), its IK solutions reach their poses, and a
planned solution passes robotsp check (which reads the same revolute copy)."""

import numpy as np
import pinocchio as pin

from robotsp import solve
from robotsp.cell import default_cell
from robotsp.check import check, read_trajectory
from robotsp.execution import execute
from robotsp.robot_registry import ROBOTS
from robotsp.trajectory_files import csv_text, sample


def test_revolute_copy_has_the_shipped_kinematics():
    desc = ROBOTS.get("kinova")
    shipped = pin.buildModelFromUrdf(str(desc.source.root() / desc.urdf))
    copy = pin.buildModelFromUrdf(str(desc.urdf_path))
    assert shipped.nq == 9 and copy.nq == 6 and list(shipped.names) == list(copy.names)
    frame = desc.flange
    rng = np.random.default_rng(0)
    ds, dc = shipped.createData(), copy.createData()
    for _ in range(10):
        q = rng.uniform(-3, 3, 6)
        qs = []
        for j in range(1, shipped.njoints):
            k = j - 1
            qs += [np.cos(q[k]), np.sin(q[k])] if shipped.joints[j].nq == 2 else [q[k]]
        pin.framesForwardKinematics(shipped, ds, np.array(qs))
        pin.framesForwardKinematics(copy, dc, q)
        a, b = ds.oMf[shipped.getFrameId(frame)], dc.oMf[copy.getFrameId(frame)]
        assert np.abs(a.homogeneous - b.homogeneous).max() < 1e-12


def test_kinova_ik_reaches_its_poses():
    cell = default_cell("kinova")
    robot = cell.robot
    ik = robot.ik(np.pi / 4)
    q = np.array([0.3, 2.5, 1.5, -0.4, 1.2, 0.7])
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    T = robot.base_pose.copy()
    T = np.linalg.inv(T) @ data.oMf[robot.flange_frame].homogeneous
    Q = ik.solve(T)[0]
    Q = Q[np.isfinite(Q).all(axis=1)]
    assert np.abs(Q - q).max(axis=1).min() < 1e-6
    for s in Q:
        pin.framesForwardKinematics(robot.model, data, s)
        got = np.linalg.inv(robot.base_pose) @ data.oMf[robot.flange_frame].homogeneous
        assert np.abs(got - T).max() < 1e-6


def test_kinova_plans_and_passes_check(panel, tmp_path):
    cell = default_cell("kinova")
    sol = execute(solve(cell.targets(panel.sample(3, seed=5)), cell), cell.robot, seed=0)
    assert sol.complete
    path = tmp_path / "t.csv"
    path.write_text(csv_text(sample(sol, cell.robot.joint_names, 0.005)))
    rep = check(sol.to_dict(), read_trajectory(path), cell)
    assert rep.passed, rep.text()
