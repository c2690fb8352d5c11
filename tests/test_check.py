"""robotsp check: a good trajectory passes; a sample moved into an obstacle, a leg sped up, a skipped target,
a wrong stated time or a joint past its limit are each rejected; its tolerances are what the file's rounding
explains and no more; its fcl model checks every pair the planner checks, finds the same collisions and the
exact worst clearance as brute force; and a solution for another cell is refused in one line."""

import json
from dataclasses import replace

import fcl
import numpy as np
import pytest

from robotsp import solve
from robotsp.cell import default_cell, load_cell
from robotsp.check import FclModel, Samples, ViolationKind, check, read_trajectory
from robotsp.cli import EXIT_BAD_INPUT, EXIT_COMPLETE, EXIT_INCOMPLETE, main
from robotsp.execution import execute
from robotsp.robot_model import body_name
from robotsp.solution import Solution


@pytest.fixture(scope="module")
def cell():
    return default_cell()


@pytest.fixture(scope="module")
def model(cell):
    """The default cell's collision model, built once for the checks below (check builds it when not given,
    as the command-line tests do)."""
    return FclModel(cell.robot, cell.obstacles)


@pytest.fixture(scope="module")
def good(cell, panel):
    """A complete solution of five panel holes in the default cell and its trajectory file."""
    tasks = cell.targets(panel.sample(5, seed=1))
    sol = execute(solve(tasks, cell), cell.robot, seed=0)
    assert sol.complete
    return sol


def samples_of(sol, dt: float = 0.005) -> Samples:
    """The samples of the trajectory file robotsp writes (6 decimals), read back."""
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "t.csv"
        path.write_text(sol.trajectory_csv(dt))
        return read_trajectory(path)


def kinds(report) -> set:
    return {v.kind for v in report.violations}


def test_a_good_trajectory_passes(good, cell, model):
    """The planner's trajectory, as written to its file, passes: no collision, limits kept, every target
    reached in order, the stated time is the trajectory's."""
    s = samples_of(good)
    rep = check(good.to_dict(), s, cell, model=model)
    assert rep.passed, rep.text()
    assert rep.targets_reached == rep.targets == 5
    assert rep.duration == pytest.approx(good.execution_time, abs=1e-6)
    assert 0 < rep.clearance < np.inf and rep.clearance_pair[1].startswith("obstacle:")
    assert s.t_resolution == 5e-7 and (s.q_resolution == 5e-7).all()


def test_unrounded_samples_pass_with_no_allowance(good, cell, model):
    """The trajectory sampled without rounding passes with zero allowance, and no finite difference
    exceeds a limit by more than float round-off: a mean velocity never exceeds the largest velocity over
    its interval, nor a second divided difference the largest acceleration."""
    t, q, seg = good.sample(0.005)
    rep = check(good.to_dict(), Samples(t, q, seg), cell, model=model)
    assert rep.passed
    assert rep.velocity.ratio <= 1 + 1e-9 and rep.acceleration.ratio <= 1 + 1e-9
    assert rep.velocity.ratio > 0.999  # the time-optimal legs reach the limit


def test_a_sample_moved_into_an_obstacle_is_a_collision(good, cell, model):
    """One sample replaced by a configuration whose drill bit is 1 cm inside the panel is a collision with
    the panel at that sample's time."""
    s = samples_of(good)
    robot = cell.robot
    end = int(np.flatnonzero(s.segment == 1)[-1])  # the stop at the first target
    T = robot.tool_pose(s.q[end])
    T[:3, 3] += 0.02 * T[:3, 0]  # along the approach axis: 1 cm past the panel's face
    flange = np.linalg.inv(robot.base_pose) @ T @ np.linalg.inv(robot.tool.tcp)
    Q = robot.ik().solve(flange[None])[0]
    Q = Q[np.isfinite(Q).all(axis=1)]
    inside = Q[np.argmin(np.abs(Q - s.q[end]).max(axis=1))]
    q = s.q.copy()
    q[end - 1] = inside
    rep = check(good.to_dict(), replace(s, q=q), cell, model=model)
    hits = [v for v in rep.violations if v.kind is ViolationKind.COLLISION]
    assert hits and "obstacle:panel" in hits[0].message and hits[0].time == pytest.approx(s.t[end - 1])
    assert rep.clearance == 0


def _fastest_leg(sol, cell) -> int:
    ratio = [np.max(np.abs(leg.trajectory.velocities(np.linspace(0, leg.trajectory.duration, 50)))
                    / cell.robot.velocity) for leg in sol.legs]  # fmt: skip
    return int(np.argmax(ratio))


def test_a_leg_sped_up_is_rejected(good, cell, model):
    """One leg run twice as fast (its times halved) exceeds the velocity and acceleration limits and no
    longer lasts the stated time; the whole motion run 1 % faster already exceeds the velocity limit (the
    allowance for rounding is far below 1 %)."""
    s = samples_of(good)
    k = _fastest_leg(good, cell)
    t = s.t.copy()
    start = t[s.segment == k].min() if k == 0 else t[s.segment == k - 1].max()
    leg = s.segment == k
    t[leg] = start + (t[leg] - start) / 2
    later = s.segment > k
    t[later] -= good.legs[k].trajectory.duration / 2
    rep = check(good.to_dict(), replace(s, t=t), cell, model=model)
    assert {ViolationKind.VELOCITY_LIMIT, ViolationKind.ACCELERATION_LIMIT, ViolationKind.TIMING} <= kinds(
        rep
    )
    rep = check(good.to_dict(), replace(s, t=s.t / 1.01), cell, model=model)
    assert ViolationKind.VELOCITY_LIMIT in kinds(rep)


def test_a_skipped_target_is_rejected(good, cell, model):
    """A trajectory that leaves out the third target (planned straight from the second to the fourth) fails
    against the solution that lists it: that target is not reached."""
    keep = np.array([0, 1, 3, 4])
    short = Solution("test", good.order[keep], good.configurations[keep], good.home, 0.0, 1, {}, good.metric)
    short = execute(short, cell.robot, seed=0)
    rep = check(good.to_dict(), samples_of(short), cell, model=model)
    assert ViolationKind.TARGET in kinds(rep) and rep.targets_reached < 5
    assert any(f"target {good.order[2]} " in v.message for v in rep.violations)


def test_a_wrong_stated_time_is_rejected(good, cell, model):
    """A stated execution time half a second off, or one leg's stated duration changed, is a timing
    violation."""
    s = samples_of(good)
    d = good.to_dict()
    rep = check({**d, "execution_time": d["execution_time"] + 0.5}, s, cell, model=model)
    assert kinds(rep) == {ViolationKind.TIMING}
    segments = [dict(x) for x in d["segments"]]
    segments[2]["duration"] += 0.01
    assert kinds(check({**d, "segments": segments}, s, cell, model=model)) == {ViolationKind.TIMING}


def test_a_joint_past_its_limit_is_rejected(good, cell, model):
    """A sample with joint 1 just past the URDF's upper limit is a position-limit violation naming q1."""
    s = samples_of(good)
    q = s.q.copy()
    q[len(q) // 2, 0] = 2.96706 + 1e-4
    rep = check(good.to_dict(), replace(s, q=q), cell, model=model)
    assert any(v.kind is ViolationKind.POSITION_LIMIT and v.message.startswith("q1 ") for v in rep.violations)


# --------------------------------------------------------------------------- the collision model
def _brute_force(model: FclModel, P: np.ndarray, distance: bool = True):
    """Every checked pair at every sample, with plain fcl calls: (colliding (sample, pair) set, min distance
    of robot or tool to an obstacle, or NaN without ``distance``)."""
    hits, best = set(), np.inf
    for n in range(len(P)):
        for k, (i, j) in enumerate(model.pairs):
            a, b = model.bodies[i], model.bodies[j]
            for body, pose in ((a, P[n, i]), (b, P[n, j])):
                body.obj.setTransform(fcl.Transform(pose[:3, :3], pose[:3, 3]))
            if fcl.collide(a.obj, b.obj, fcl.CollisionRequest(), fcl.CollisionResult()):
                hits.add((n, k))
            if distance and (a.frame < 0 or b.frame < 0):
                best = min(best, fcl.distance(a.obj, b.obj, fcl.DistanceRequest(), fcl.DistanceResult()))
    return hits, max(best, 0.0) if distance else float("nan")


def test_collisions_and_clearance_equal_brute_force(good, cell, model):
    """The bounding-box pruned collision search and the branch-and-bound worst clearance give exactly what
    checking every pair at every sample gives, on samples with and without collisions."""
    s = samples_of(good)
    Q = s.q[::24]
    P = model.poses(Q)
    hits, best = _brute_force(model, P)
    assert not hits and set(model.collisions(P)) == hits
    assert model.clearance(P)[0] == pytest.approx(best, abs=1e-12)
    rng = np.random.default_rng(0)
    R = rng.uniform(cell.robot.lower, cell.robot.upper, (60, cell.robot.dof))
    P = model.poses(R)
    hits, _ = _brute_force(model, P, distance=False)
    assert hits and set(model.collisions(P)) == hits
    free = R[~cell.robot.worker().in_collision(R)]
    P = model.poses(free)
    hits, best = _brute_force(model, P)
    assert len(free) > 5 and not hits and model.clearance(P)[0] == pytest.approx(best, abs=1e-12)
    for n in range(12):  # one sample at a time: the pair of the smallest bound is often not the nearest
        one = P[n : n + 1]
        assert model.clearance(one)[0] == pytest.approx(_brute_force(model, one)[1], abs=1e-12)


def test_turned_obstacles_give_the_brute_force_answers_too(cell):
    """With every obstacle turned about the robot's base (the bounds then work in the obstacles' own frames,
    where world boxes would be loose), the pruned searches still give what checking every pair gives."""
    import dataclasses

    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("zyx", [0.6, 0.15, -0.1]).as_matrix()
    turned = [dataclasses.replace(o, pose=T @ o.pose) for o in cell.obstacles]
    model = FclModel(cell.robot, turned)
    R = np.random.default_rng(1).uniform(cell.robot.lower, cell.robot.upper, (40, cell.robot.dof))
    P = model.poses(R)
    hits, _ = _brute_force(model, P, distance=False)
    assert hits and set(model.collisions(P)) == hits
    free = [n for n in range(len(P)) if not any(h[0] == n for h in hits)]
    hits, best = _brute_force(model, P[free])
    assert len(free) > 5 and not hits and model.clearance(P[free])[0] == pytest.approx(best, abs=1e-12)


@pytest.mark.parametrize("name", ["airbus_vs060", "airbus_ur5"])
def test_the_checker_checks_every_pair_the_planner_checks(name):
    """Every pair of bodies the planner checks (its collision pairs, by link, tool or obstacle) is checked
    by the fcl model too, whose unchecked pairs come from the URDF's joints, the SRDF and contact at home."""
    c = load_cell(name)
    cm = c.robot.collision_model

    def body(n: str) -> str:
        if n.startswith(("tool:", "obstacle:")):
            return body_name(n)  # an obstacle's pieces are the obstacle
        return cm.geometryObjects[[g.name for g in cm.geometryObjects].index(n)].name.rsplit("_", 1)[0]

    planner = {frozenset((body(cm.geometryObjects[p.first].name), body(cm.geometryObjects[p.second].name)))
               for p in cm.collisionPairs}  # fmt: skip
    model = FclModel(c.robot, c.obstacles)
    checked = {frozenset(model.pair_names(k)) for k in range(len(model.pairs))}
    assert planner <= {frozenset(map(body_name, p)) for p in checked}  # a link's elements are the link
    exempt = {frozenset(p) for p in model.exempt}
    assert not exempt & checked and exempt
    if any(s.name == "floor" for s in c.obstacles):  # the base stands on it (the paper's cell has no floor)
        assert frozenset(("base_link", "obstacle:floor")) in exempt


# --------------------------------------------------------------------------- the command line
def _files(tmp_path, sol, *, d=None, csv=None):
    out, traj = tmp_path / "s.json", tmp_path / "t.csv"
    out.write_text(json.dumps(sol.to_dict() if d is None else d))
    traj.write_text(sol.trajectory_csv(0.005) if csv is None else csv)
    return str(out), str(traj)


def test_cli_check_passes_and_fails(tmp_path, good, capsys):
    """robotsp check prints the report and exits 0 on a good trajectory, 1 with one stderr line on a broken
    one."""
    assert main(["check", *_files(tmp_path, good)]) == EXIT_COMPLETE
    out = capsys.readouterr().out
    assert "verdict: PASS" in out and "targets reached in order: 5 of 5" in out and "clearance" in out
    d = good.to_dict()
    assert main(["check", *_files(tmp_path, good, d={**d, "execution_time": 1.0})]) == EXIT_INCOMPLETE
    cap = capsys.readouterr()
    assert "verdict: FAIL" in cap.out and len(cap.err.strip().splitlines()) == 1 and "timing" in cap.err


def _corrupt(csv: str, line: int) -> str:
    """The trajectory text with line ``line`` (0-based) starting with a word instead of its time."""
    lines = csv.splitlines()
    lines[line] = "oops," + lines[line].split(",", 1)[1]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "change, needle",
    [
        (lambda d, c: ({**d, "robot": "ur5"}, c), "robot is 'ur5' but cell airbus_vs060 has 'denso_vs060_"),
        (lambda d, c: ({**d, "tool_pose": np.eye(4).tolist()}, c), "tool_pose"),
        (lambda d, c: ({**d, "base": (np.eye(4) + np.eye(4, k=3)).tolist()}, c), "base"),
        (lambda d, c: ({**d, "status": "sequenced"}, c), "not complete"),
        (lambda d, c: ({k: v for k, v in d.items() if k != "targets"}, c), "no 'targets' record"),
        (lambda d, c: (d, c.replace("q6,", "q6,q7,")), "trajectory file"),
        (lambda d, c: (d, _corrupt(c, 2)), "line 3: field t is not a plain decimal number: 'oops'"),
        (lambda d, c: (d, "t,q1,segment\n0,0,0\n"), "has 1 joints"),
    ],
)
def test_cli_check_refuses_in_one_line(tmp_path, good, capsys, change, needle):
    """A solution for another robot, tool or base, one without a trajectory or targets, and a malformed
    trajectory file are refused with exit 2 and one line."""
    d, csv = change(good.to_dict(), good.trajectory_csv(0.005))
    assert main(["check", *_files(tmp_path, good, d=d, csv=csv)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err


def test_cli_check_takes_the_solves_robot_options(tmp_path, capsys):
    """A solution made with --robot ur5 checks with the same option (the UR5 in the default cell), and is
    refused in the default cell."""
    out, traj = tmp_path / "s.json", tmp_path / "t.csv"
    assert (
        main(["solve", "--robot", "ur5", "--first", "3", "--out", str(out), "--trajectory", str(traj)]) == 0
    )
    assert main(["check", str(out), str(traj), "--robot", "ur5"]) == EXIT_COMPLETE
    assert main(["check", str(out), str(traj)]) == EXIT_BAD_INPUT
    assert "robot is 'ur5'" in capsys.readouterr().err


def test_the_boxes_of_an_exact_mesh_bound_every_point_of_its_triangles(cell, model):
    """Random points on the jig's triangles (the paper cell's largest exact mesh) each lie in one of its
    fine boxes and in one of its coarse boxes (in the mesh's frame): the clearance search's distance bound is
    a lower bound."""
    import trimesh

    ((b, (cc, ch, fc, fh)),) = [(b, p) for b, p in model.parts.items() if "jig" in model.bodies[b].name]
    jig = next(s for s in cell.obstacles if "jig" in s.name)
    mesh = trimesh.load(str(jig.mesh), force="mesh")
    points, _ = trimesh.sample.sample_surface(mesh, 4000, seed=0)
    points = points * np.asarray(jig.scale)  # the boxes are in the mesh's own frame
    for c, h in ((fc, fh), (cc, ch)):
        inside = (np.abs(points[:, None] - c) <= h + 1e-12).all(axis=-1).any(axis=1)
        assert inside.all()
    assert len(cc) < len(fc)
