"""A 6R arm on a linear track: its IK at each track position is the arm's own IK with the target moved back
along the track (the registered VS060 as reference), the positions are the track_step grid, the track's
velocity limit is in the metric, and the demo cell (four panels side by side) plans and passes check."""

import json

import numpy as np
import pytest
from cli_run import run_cli

from robotsp.cell import load_cell
from robotsp.metrics import pairwise_cost
from robotsp.paths import data_dir
from robotsp.robot import load_robot
from robotsp.robot_registry import DEFAULT_TRACK_STEP

TRACK_CELL = data_dir() / "cells/airbus_vs060_track.yaml"
CARRIAGE = 0.15  # m: the arm's base above the floor on the carriage


@pytest.fixture(scope="module")
def track():
    return load_cell(TRACK_CELL).robot


def test_track_ik_is_the_arms_ik_moved_along_the_track(track):
    arm = load_robot("denso_vs060")
    ik, ref = track.ik(), arm.ik()
    assert ik.locked_values == pytest.approx(np.arange(-1.0, 1.0 + 1e-9, DEFAULT_TRACK_STEP))
    rng = np.random.default_rng(4)
    data = track.model.createData()
    import pinocchio as pin

    for _ in range(20):
        q = rng.uniform(track.lower, track.upper)
        q[0] = rng.choice(ik.locked_values)
        pin.framesForwardKinematics(track.model, data, q)
        T = data.oMf[track.flange_frame].homogeneous
        Q = ik.solve(T)[0]
        Q = Q[np.isfinite(Q).all(axis=1)]
        assert np.abs(Q - q).max(axis=1).min() < 1e-6  # the configuration that made the pose is found
        for v in ik.locked_values:
            moved = T.copy()
            moved[:3, 3] -= [0.0, v, CARRIAGE]
            R = ref.solve(moved)[0]
            R = R[np.isfinite(R).all(axis=1)]
            mine = Q[np.isclose(Q[:, 0], v)][:, 1:]
            assert len(mine) == len(R)
            if len(R):
                assert np.abs(np.sort(mine, axis=0) - np.sort(R, axis=0)).max() < 1e-9


def test_track_step_is_overridable(tmp_path):
    spec = TRACK_CELL.read_text().replace("  flange: J6\n", "  flange: J6\n  track_step: 0.5\n")
    spec = spec.replace("../robots/", f"{data_dir()}/robots/")
    (tmp_path / "c.yaml").write_text(spec)
    robot = load_cell(tmp_path / "c.yaml").robot
    assert robot.ik().locked_values == pytest.approx([-1.0, -0.5, 0.0, 0.5, 1.0])


def test_track_limits_are_in_the_metric(track):
    assert track.velocity[0] == pytest.approx(1.0) and track.joint_weights[0] == 1.0
    a, b = track.home.copy(), track.home.copy()
    b[0] += 0.8
    cost = pairwise_cost("max_joint_diff", a[None], b[None], velocity=track.velocity,
                         acceleration=track.acceleration, weights=track.joint_weights)  # fmt: skip
    assert cost[0, 0] == pytest.approx(0.8 / 1.0)


def test_track_demo_plans_and_passes_check(tmp_path):
    out, traj = tmp_path / "s.json", tmp_path / "t.csv"
    tasks = data_dir() / "airbus_four_panels.csv"
    r = run_cli("solve", "--cell", TRACK_CELL, "--tasks", tasks, "--sample", "8", "--seed", "1", "--out", out,
                "--trajectory", traj)  # fmt: skip
    assert r.returncode == 0, r.stderr
    sol = json.loads(out.read_text())
    assert sol["complete"] and np.ptp(np.array(sol["configurations"])[:, 0]) >= 1.0  # the track moves
    c = run_cli("check", out, traj, "--cell", TRACK_CELL)
    assert c.returncode == 0 and "verdict: PASS" in c.stdout, c.stdout + c.stderr
