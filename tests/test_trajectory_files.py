"""Trajectory files: the ROS 2 JointTrajectory YAML and MCAP read back (with PyYAML and mcap-ros2's reader)
equal the CSV samples (positions to 1e-6 rad, times to 1 ns); velocities agree with the positions' finite
differences; the CSV passes robotsp check; an unknown suffix is refused in one line."""

import numpy as np
import pytest
import yaml

from robotsp import solve
from robotsp.cell import default_cell
from robotsp.check import check, read_trajectory
from robotsp.cli import EXIT_BAD_INPUT, main
from robotsp.execution import execute
from robotsp.trajectory_files import DATATYPE, TOPIC, csv_text, mcap_bytes, sample, yaml_text


@pytest.fixture(scope="module")
def planned(panel):
    cell = default_cell()
    sol = execute(solve(cell.targets(panel.sample(4, seed=2)), cell), cell.robot, seed=0)
    assert sol.complete
    return cell, sol


@pytest.fixture(scope="module")
def files(planned, tmp_path_factory):
    cell, sol = planned
    s = sample(sol, cell.robot.joint_names, 0.01)
    folder = tmp_path_factory.mktemp("traj")
    paths = {k: folder / f"t.{k}" for k in ("csv", "yaml", "mcap")}
    paths["csv"].write_text(csv_text(s))
    paths["yaml"].write_text(yaml_text(s))
    paths["mcap"].write_bytes(mcap_bytes(s))
    return cell, sol, s, paths


def _points(msg_points, get):
    t = np.array([get(p, "time_from_start")["sec"] * 10**9 + get(p, "time_from_start")["nanosec"]
                  for p in msg_points])  # fmt: skip
    q = np.array([get(p, "positions") for p in msg_points])
    v = np.array([get(p, "velocities") for p in msg_points])
    a = np.array([get(p, "accelerations") for p in msg_points])
    return t, q, v, a


def _csv(path):
    c = read_trajectory(path)
    return np.round(np.asarray(c.t) * 1e9).astype(np.int64), np.asarray(c.q)


def _reference(sol):
    """The solution's own samples (seconds, positions), apart from the writers."""
    t, q, _ = sol.sample(0.01)
    return t, q


def test_yaml_equals_csv(files):
    cell, _, s, paths = files
    msg = yaml.safe_load(paths["yaml"].read_text())
    assert msg["joint_names"] == list(cell.robot.model.names[1:])
    t, q, v, a = _points(msg["points"], lambda p, k: p[k])
    t_csv, q_csv = _csv(paths["csv"])
    t_ref, q_ref = _reference(files[1])
    assert len(t) == len(t_csv) == len(t_ref) > 100
    assert np.abs(t - t_csv).max() <= 1 and np.abs(t / 1e9 - t_ref).max() <= 1e-9
    assert np.abs(q - q_csv).max() <= 1e-6 and np.abs(q - q_ref).max() <= 1e-12
    assert v.shape == a.shape == q.shape


def test_mcap_equals_csv(files):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    cell, _, s, paths = files
    with open(paths["mcap"], "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        msgs = list(reader.iter_decoded_messages())
    assert len(msgs) == 1
    schema, channel, _, msg = msgs[0]
    assert channel.topic == TOPIC and schema.name == DATATYPE
    assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
    assert list(msg.joint_names) == list(cell.robot.joint_names)
    t, q, v, a = _points(msg.points, lambda p, k: getattr(p, k) if k != "time_from_start" else
                         {"sec": p.time_from_start.sec, "nanosec": p.time_from_start.nanosec})  # fmt: skip
    t_csv, q_csv = _csv(paths["csv"])
    t_ref, q_ref = _reference(files[1])
    assert np.abs(t - t_csv).max() <= 1 and np.abs(t / 1e9 - t_ref).max() <= 1e-9
    assert np.abs(q - q_csv).max() <= 1e-6 and np.abs(q - q_ref).max() <= 1e-12
    assert np.array_equal(v, s.velocities) and np.array_equal(a, s.accelerations)


def test_velocities_are_the_positions_derivative(planned):
    """Velocities against central differences of the positions, sampled finely within each leg."""
    cell, sol = planned
    s = sample(sol, cell.robot.joint_names, 0.001)
    t = s.time_ns / 1e9
    inner = np.flatnonzero((s.segment[1:-1] == s.segment[:-2]) & (s.segment[1:-1] == s.segment[2:])) + 1
    fd = (s.positions[inner + 1] - s.positions[inner - 1]) / (t[inner + 1] - t[inner - 1])[:, None]
    assert np.median(np.abs(fd - s.velocities[inner])) < 1e-3
    assert np.abs(s.velocities).max() > 0.1


def test_csv_passes_check(files):
    cell, sol, _, paths = files
    rep = check(sol.to_dict(), read_trajectory(paths["csv"]), cell)
    assert rep.passed, rep.text()


def test_unknown_suffix_one_line(tmp_path, capsys):
    code = main(["solve", "--first", "2", "--trajectory", str(tmp_path / "t.txt")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == EXIT_BAD_INPUT and len(err) == 1 and "--trajectory" in err[0] and ".mcap" in err[0]
