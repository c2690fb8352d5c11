"""Workcells from files: the shipped cells reproduce the built-in set-up, a moved cell gives the same joint
solution, mesh obstacles change the solution where they should, fixed orientations and the standoff, every
cell-file fault in one line, the viewer, and a pipe rack end to end."""

import json
import re
from pathlib import Path

import numpy as np
import pytest
import trimesh
import yaml
from cli_run import at_half_speed, run_cli, run_cli_process, start_cli_process
from scipy.spatial.transform import Rotation

from robotsp import make_problem, solve, viz
from robotsp.bench.cell import pipe_rack
from robotsp.cell import DEFAULT_CELL, cell_path, default_cell, load_cell
from robotsp.check import FclModel, check
from robotsp.cli import EXIT_BAD_INPUT, main
from robotsp.errors import InputError
from robotsp.execution import execute
from robotsp.layers import compute_layers, free_dof_angles, sweep_frames, target_frames
from robotsp.planning import PathKind, densify
from robotsp.robot import load_robot
from robotsp.scene import default_scene
from robotsp.sequence import shortest_layered_path
from robotsp.tasks import Tasks, load_tasks, quaternions_wxyz


def shipped(name: str = DEFAULT_CELL) -> dict:
    """A shipped cell file as a mapping, to vary and write elsewhere (its mesh paths made absolute)."""
    path = cell_path(name)
    spec = yaml.safe_load(path.read_text())
    for s in spec.get("obstacles", []) + (spec.get("tool") or {}).get("shapes", []):
        if "mesh" in s:
            s["mesh"] = str((path.parent / s["mesh"]).resolve())
    return spec


def write(folder: Path, spec: dict, name: str = "cell.yaml") -> Path:
    path = folder / name
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def pose_entry(T: np.ndarray) -> dict:
    """xyz + quat (w, x, y, z) of a 4×4 pose, as a cell file writes it."""
    q = Rotation.from_matrix(T[:3, :3]).as_quat(scalar_first=True)
    return {"xyz": T[:3, 3].tolist(), "quat": q.tolist()}


def entry_pose(e: dict) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = e.get("xyz", [0, 0, 0])
    if "rpy" in e:
        T[:3, :3] = Rotation.from_euler("xyz", e["rpy"]).as_matrix()
    if "quat" in e:
        T[:3, :3] = Rotation.from_quat(e["quat"], scalar_first=True).as_matrix()
    return T


def samples_check(sol, cell, dt: float = 0.005):
    """check() on the solution's own (unrounded) samples."""
    from robotsp.check import Samples

    t, q, seg = sol.sample(dt)
    return check(sol.to_dict(), Samples(t, q, seg), cell)


def solve_and_check(tmp_path, cell_file, tasks_file, *extra) -> tuple[dict, str]:
    """robotsp solve --cell --tasks, then robotsp check on its files: (solution JSON, check's report)."""
    out, traj = tmp_path / "s.json", tmp_path / "trajectory.csv"
    code = main(["solve", "--cell", str(cell_file), "--tasks", str(tasks_file), "--out", str(out),
                 "--trajectory", str(traj), *extra])  # fmt: skip
    assert code == 0
    r = run_cli("check", str(out), str(traj), "--cell", str(cell_file))
    assert r.returncode == 0, r.stdout + r.stderr
    return json.loads(out.read_text()), r.stdout


# --------------------------------------------------------------------------- the paper's cells
@pytest.mark.parametrize("cell, robot", [("airbus_ur5", "ur5")])
def test_shipped_cell_reproduces_the_built_in_set_up(panel, cell, robot):
    """The shipped UR5 cell file gives the layers of the built-in set-up (the arm with default_scene: floor
    and plate fitted behind the holes) on all 245 holes, and the same Steps 1-2 solution (the VS060's cell is
    the paper's own, tested in test_paper_cell)."""
    c = load_cell(cell)
    built_in = load_robot(robot, default_scene(panel))
    a, b = compute_layers(c.targets(panel), c.robot, np.pi / 4), compute_layers(panel, built_in, np.pi / 4)
    assert a.total == b.total and np.array_equal(a.offsets, b.offsets)
    assert np.allclose(a.configs, b.configs, atol=1e-12, rtol=0)
    sa, sb = solve(panel, c), solve(panel, built_in)
    assert np.array_equal(sa.order, sb.order) and np.allclose(
        sa.configurations, sb.configurations, atol=1e-12
    )
    assert sa.cspace_cost == pytest.approx(sb.cspace_cost, rel=1e-12)


def test_default_cell_is_the_shipped_file_and_robot_options_swap_the_arm(tmp_path):
    """Without options the CLI solves in data/cells/airbus_vs060.yaml; --robot ur5 is the UR5 in that cell,
    which is what airbus_ur5.yaml describes."""
    runs = {}
    for key, opts in {
        "none": [],
        "file": ["--cell", str(cell_path("airbus_vs060"))],
        "ur5": ["--robot", "ur5"],
        "ur5_file": ["--cell", "airbus_ur5"],
    }.items():
        out = tmp_path / f"{key}.json"
        assert main(["solve", "--first", "12", "--no-plan", "--out", str(out), *opts]) == 0
        runs[key] = json.loads(out.read_text())
    for a, b in (("none", "file"), ("ur5", "ur5_file")):
        assert runs[a]["order"] == runs[b]["order"] and runs[a]["robot"] == runs[b]["robot"]
        assert np.allclose(runs[a]["configurations"], runs[b]["configurations"], atol=1e-12)
    assert runs["none"]["robot"] == "denso_vs060_openrave" and runs["ur5"]["robot"] == "ur5"
    assert default_cell().robot.name == "denso_vs060_openrave"
    assert default_cell("ur5").robot.tool.name == "side_drill"


def test_moved_cell_gives_the_same_joint_solution(tmp_path, panel):
    """The base, the obstacles and the targets all moved by one rigid transform (a turn and tilt, then a
    shift): the same layers; Step 1 the same tour length (a tour and its reverse tie, so float noise may
    pick either); for one order, the same configurations and trajectory, RRT-Connect legs among them; the
    TCP poses move by the transform, and the independent check passes in both cells."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", [0.1, -0.2, 0.7]).as_matrix()
    T[:3, 3] = (1.0, -0.5, 0.3)
    spec = shipped()
    moved = dict(spec, base=pose_entry(T @ entry_pose(spec["base"])))
    moved["obstacles"] = [
        {**{k: v for k, v in ob.items() if k not in ("xyz", "rpy", "quat")}, **pose_entry(T @ entry_pose(ob))}
        for ob in spec["obstacles"]
    ]
    a, b = load_cell(write(tmp_path, spec, "a.yaml")), load_cell(write(tmp_path, moved, "b.yaml"))
    tasks = panel.sample(4, seed=3)
    pa, pb = make_problem(tasks, a), make_problem(tasks.transformed(T), b)
    la, lb = pa.layers, pb.layers
    assert np.array_equal(la.offsets, lb.offsets) and np.allclose(la.configs, lb.configs, atol=1e-9)
    ua, ub = solve(tasks, problem=pa), solve(tasks, problem=pb)
    assert ub.info["tsp_cost"] == pytest.approx(ua.info["tsp_cost"], rel=1e-12)
    rows = np.searchsorted(la.targets, ua.order)
    sols = []
    for p in (pa, pb):
        best = shortest_layered_path([p.layers.layer(i) for i in rows], p.home, p.home, p.cost)
        sols.append(execute(p.solution("robotsp", rows, best.choice, {}), p.robot, seed=0))
    sa, sb = sols
    assert sa.complete and sb.complete
    assert {leg.kind.value for leg in sa.legs} == {"straight", "rrt_connect"}  # the planner too
    assert np.allclose(sa.configurations, sb.configurations, atol=1e-9)
    assert sb.execution_time == pytest.approx(sa.execution_time, rel=1e-9)
    assert np.allclose(sa.sample(0.01)[1], sb.sample(0.01)[1], atol=1e-9)
    q = sb.configurations[0]
    assert np.allclose(b.robot.tool_pose(q), T @ a.robot.tool_pose(q), atol=1e-9)
    assert samples_check(sb, b).passed and samples_check(sa, a).passed


def test_a_users_urdf_in_a_cell(tmp_path, panel):
    """A cell naming an arm by its URDF, SRDF and package folder (the UR5's files, as a user would give
    them) solves, plans and passes check; its links fixed to the URDF's root stand on the floor, and the
    solution records the URDF's path."""
    from robotsp.paths import example_robot_data_share

    share = example_robot_data_share()
    ur = share / "example-robot-data/robots/ur_description"
    spec = dict(shipped("airbus_ur5"), clearance=0.005)
    spec["robot"] = {"urdf": str(ur / "urdf/ur5_joint_limited_robot.urdf"), "flange": "tool0",
                     "srdf": str(ur / "srdf/ur5_joint_limited_robot.srdf"), "package_dirs": [str(share)],
                     "home": [0, -1.9, 1.9, -1.57, -1.57, 0]}  # fmt: skip
    cell = write(tmp_path, spec)
    c = load_cell(cell)
    assert "base_link" in c.robot.description.standing_links
    panel.first(5).to_csv(tmp_path / "t.csv")
    d, report = solve_and_check(tmp_path, cell, tmp_path / "t.csv")
    assert d["robot"] == spec["robot"]["urdf"] and "5 of 5" in report


def test_the_built_in_drills_are_their_written_out_shapes():
    """pistol_drill() equals the tool tests/data/vs060_pistol_plate.yaml spells out shape by shape (its TCP
    and cylinders computed by hand from the drill's dimensions); side_drill's TCP is 0.12 m along x and
    0.05 m up; a section that runs backwards is refused by name."""
    from robotsp.end_effectors import drill, pistol_drill, side_drill

    want = load_cell(Path(__file__).parent / "data" / "vs060_pistol_plate.yaml").robot.tool
    got = pistol_drill()
    np.testing.assert_allclose(got.tcp, want.tcp, atol=1e-12)
    assert got.reference_angle == want.reference_angle
    for a, b in zip(got.shapes, want.shapes, strict=True):
        assert a.name == b.name and a.kind == b.kind
        np.testing.assert_allclose(a.size, b.size, atol=1e-12)
        np.testing.assert_allclose(a.pose, b.pose, atol=1e-12)
    side = side_drill()
    np.testing.assert_array_equal(side.tcp[:3, 3], [0.12, 0, 0.05])
    np.testing.assert_array_equal(side.tcp[:3, :3], np.eye(3))
    with pytest.raises(InputError, match="my_drill: need axis_height > 0"):
        drill("my_drill", 0.05, ("mount", 0.03), (("bit", 0.004, 0.1, 0.05),))


# --------------------------------------------------------------------------- mesh obstacles
def fin_cell(folder: Path, clearance: float, fin: bool = True) -> Path:
    """A VS060 cell of boxes and cylinders (tests/data/vs060_pistol_plate.yaml) with a clearance, plus (if
    ``fin``) a thin fin, an STL mesh, standing out of the plate between two holes."""
    trimesh.creation.box((0.17, 0.01, 0.1)).export(folder / "fin.stl")
    spec = dict(yaml.safe_load((Path(__file__).parent / "data" / "vs060_pistol_plate.yaml").read_text()))
    spec["clearance"] = clearance
    if fin:
        spec["obstacles"] = [*spec["obstacles"], {"name": "fin", "mesh": "fin.stl", "xyz": [0.485, 0, 0.45]}]
    return write(folder, spec, f"{'fin' if fin else 'free'}{clearance}.yaml")


TWO_HOLES = Tasks([[0.57, 0.05, 0.45], [0.57, -0.05, 0.45]], [[1, 0, 0], [1, 0, 0]])


def test_mesh_obstacle_filters_the_configurations_inside_it(tmp_path):
    """A mesh fin between two holes removes from each layer exactly the configurations that the independent
    fcl model finds inside the fin, and no others."""
    free, fin = load_cell(fin_cell(tmp_path, 0.0, fin=False)), load_cell(fin_cell(tmp_path, 0.0))
    lf = compute_layers(free.targets(TWO_HOLES), free.robot, np.pi / 4)
    lm = compute_layers(fin.targets(TWO_HOLES), fin.robot, np.pi / 4)
    model = FclModel(fin.robot, fin.obstacles)
    for i in range(len(TWO_HOLES)):
        inside = np.array([model.in_collision(q) for q in lf.layer(i)])
        assert inside.any() and not inside.all()
        assert np.array_equal(lm.layer(i), lf.layer(i)[~inside])


def test_mesh_obstacle_forces_planning_and_passes_check(tmp_path):
    """With the fin (and the default 5 mm clearance) the leg between the two holes, straight without the fin,
    is re-planned, since the straight line between the chosen configurations passes through the fin; and
    robotsp check passes on the planned trajectory."""
    TWO_HOLES.to_csv(tmp_path / "two.csv")
    free = load_cell(fin_cell(tmp_path, 0.005, fin=False))
    sf = execute(solve(free.targets(TWO_HOLES), free), free.robot, seed=0)
    assert sf.legs[1].kind is PathKind.STRAIGHT
    cell = fin_cell(tmp_path, 0.005)
    d, report = solve_and_check(tmp_path, cell, tmp_path / "two.csv")
    assert d["segments"][1]["kind"] == "rrt_connect" and "verdict: PASS" in report
    fin = load_cell(cell)
    model = FclModel(fin.robot, fin.obstacles)
    line = densify(*np.array(d["configurations"]), 200)
    hits = model.collisions(model.poses(line))
    assert {model.pair_names(k)[1] for _, k in hits} == {"obstacle:fin"}


def test_a_concave_mesh_collides_as_its_hull_unless_exact(tmp_path, panel):
    """A ring (annulus STL) around the drill bit at a hole: as a hull (the default) it is a solid disc the bit
    passes through, so the configuration collides; with exact: true the bit goes through the ring's hole.
    The planner and the independent fcl model agree both ways."""
    cell = default_cell()
    q = compute_layers(cell.targets(panel.first(1)), cell.robot, np.pi / 2).layer(0)[0]
    T = cell.robot.tool_pose(q)
    axis_pose = T @ np.array(
        [[0, 0, 1, -0.01], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1.0]]
    )  # z along the bit
    trimesh.creation.annulus(r_min=0.012, r_max=0.03, height=0.004).export(tmp_path / "ring.stl")
    for exact in (False, True):
        spec = shipped()
        ring = {"name": "ring", "mesh": "ring.stl", **pose_entry(axis_pose), "exact": exact}
        spec["obstacles"] = [*spec["obstacles"], ring]
        c = load_cell(write(tmp_path, spec))
        assert c.robot.worker().in_collision(q)[0] == (not exact)
        assert FclModel(c.robot, c.obstacles).in_collision(q) == (not exact)


# --------------------------------------------------------------------------- orientations and standoff
def _layer_of(L, target: int) -> np.ndarray:
    """Target ``target``'s configurations in layers L (none if it was skipped)."""
    hit = np.flatnonzero(L.targets == target)
    return L.layer(int(hit[0])) if hit.size else np.zeros((0, L.configs.shape[1]))


def _at_angle(L, target: int, angle: float) -> np.ndarray:
    hit = np.flatnonzero(L.targets == target)
    if not hit.size:
        return np.zeros((0, L.configs.shape[1]))
    i = int(hit[0])
    return L.layer(i)[np.isclose(L.angle[L.offsets[i] : L.offsets[i + 1]], angle)]


def test_fixed_orientations_are_one_pose_per_target(tmp_path, panel):
    """With free_dof: false, a target without orientation keeps the tool at the reference angle (the free
    sweep's angle 0 configurations, exactly), and a task file's quaternions fix the whole TCP frame (the
    free sweep's configurations at that angle, and FK puts the TCP at that rotation)."""
    fixed, free = load_cell(write(tmp_path, dict(shipped(), free_dof=False))), default_cell()
    tasks = panel.sample(8, seed=5)
    step, turn = np.pi / 4, 3  # the quaternions: angle 3·π/4 about each approach axis
    lf = compute_layers(free.targets(tasks), free.robot, step)
    lx = compute_layers(fixed.targets(tasks), fixed.robot, step, skip_unreachable=True)
    frames = sweep_frames(free.robot, tasks.tool_positions, tasks.directions, free_dof_angles(step))
    frames = frames[:, turn, :3, :3]
    Tasks.from_poses(tasks.positions, frames).to_csv(tmp_path / "posed.csv")
    posed = load_tasks(tmp_path / "posed.csv")
    assert np.allclose(posed.orientations, frames, atol=1e-6)
    posed = fixed.targets(Tasks.from_poses(tasks.positions, frames, indices=tasks.indices))
    lq = compute_layers(posed, fixed.robot, step, skip_unreachable=True)
    assert len(lx) and len(lq) and np.all(lx.angle == 0) and np.all(lq.angle == 0)
    for i in tasks.indices:
        for got, want in (
            (_layer_of(lx, i), _at_angle(lf, i, 0.0)),
            (_layer_of(lq, i), _at_angle(lf, i, turn * step)),
        ):
            assert got.shape == want.shape and np.allclose(
                np.sort(got, axis=0), np.sort(want, axis=0), atol=1e-9
            )
    for i, q in zip(np.repeat(lq.rows, lq.counts), lq.configs):
        assert np.allclose(fixed.robot.tool_pose(q)[:3, :3], frames[i], atol=1e-6)
    assert (quaternions_wxyz(frames)[:, 0] >= 0).all()


def test_fixed_orientations_end_to_end(tmp_path, panel):
    """A quaternion task file in a free_dof: false cell solves, plans and passes check, which verifies the
    whole TCP orientation at each target."""
    cell = write(tmp_path, dict(shipped(), free_dof=False))
    tasks = panel.first(4)
    free = default_cell()
    sol = solve(tasks, free)  # known reachable orientations: those of a free-DoF solution, in file order
    frames = np.array([free.robot.tool_pose(q)[:3, :3] for q in sol.configurations[np.argsort(sol.order)]])
    Tasks.from_poses(tasks.positions, frames).to_csv(tmp_path / "posed.csv")
    d, report = solve_and_check(tmp_path, cell, tmp_path / "posed.csv")
    assert np.allclose(d["targets"]["orientations"], frames, atol=1e-6) and "4 of 4" in report


def test_the_standoff_is_the_cells(tmp_path, panel):
    """standoff: 0.03 puts every configuration's TCP 3 cm before its hole along the drilling axis; the
    solution records it, and checking it in a cell of another standoff is refused in one line."""
    cell_file = write(tmp_path, dict(shipped(), standoff=0.03))
    cell = load_cell(cell_file)
    tasks = cell.targets(panel.first(5))
    L = compute_layers(tasks, cell.robot, np.pi / 2)
    for k, q in enumerate(L.configs):
        i = L.rows[np.searchsorted(L.offsets, k, side="right") - 1]
        assert np.allclose(cell.robot.tool_pose(q)[:3, 3], panel.positions[i] - 0.03 * panel.directions[i])
    panel.first(5).to_csv(tmp_path / "t.csv")
    d, _ = solve_and_check(tmp_path, cell_file, tmp_path / "t.csv")
    assert d["targets"]["standoff"] == 0.03
    r = run_cli("check", str(tmp_path / "s.json"), str(tmp_path / "trajectory.csv"), "--cell", DEFAULT_CELL)
    assert (
        r.returncode == EXIT_BAD_INPUT and len(r.stderr.strip().splitlines()) == 1 and "standoff" in r.stderr
    )


# --------------------------------------------------------------------------- cell-file faults
def _shape_cell(**tool_or_obstacles) -> str:
    return yaml.safe_dump({"robot": "denso_vs060", **tool_or_obstacles})


CELL_FAULTS = [
    ("robott: ur5\n", "robott: unknown key; expected one of"),
    ("tool: {tcp: {xyz: [0, 0, 0.1]}, shapez: []}\n", "tool.shapez: unknown key"),
    ("tool: {tcp: {xyz: [0, 0, 0.1]}, shapes: [{cylinder: [0.03, 0.1]}, {mesh: drill.stl}]}\n",
     "tool.shapes[1].mesh: file not found: drill.stl"),
    ("tool: {tcp: {xyz: [0, 0, 0.1]}, shapes: [{mesh: garbage.stl}]}\n",
     "tool.shapes[0].mesh: mesh file"),
    ("base: {xyz: [0, 0]}\n", "base.xyz: expected 3 numbers, got [0, 0]"),
    ("base: {xyz: '0 0 0'}\n", "base.xyz: expected 3 numbers"),
    ("obstacles: [{box: [1, 2]}]\n", "obstacles[0].box: expected 3 numbers"),
    ("base: {rpy: [0, .nan, 0]}\n", "base.rpy[1]: not a finite number"),
    ("obstacles: [{sphere: 0.1, xyz: [0, .inf, 1]}]\n", "obstacles[0].xyz[1]: not a finite number"),
    ("robot: ur7\n", "robot: unknown robot 'ur7'"),
    ("robot: {urdf: arm.urdf, flange: tool0}\n", "robot.urdf: file not found: arm.urdf"),
    ("robot: {name: ur5, flange: tool0}\n", "robot.flange: goes with robot.urdf"),
    ("robot: {urdf: ring.stl}\n", "robot.flange: missing"),
    ("robot: {name: ur5, standing_links: base_link}\n", "robot.standing_links: expected a list"),
    ("base: {rpy: [0, 0, 1], quat: [1, 0, 0, 0]}\n", "base: give rpy or quat, not both"),
    ("base: {quat: [0, 0, 0, 0]}\n", "base.quat: a zero quaternion is no rotation"),
    ("obstacles: [{box: [1, 1, 1], sphere: 1}]\n", "obstacles[0]: give exactly one of box, sphere, cylinder"),
    ("obstacles: [{sphere: -0.1}]\n", "obstacles[0].sphere[0]: must be positive"),
    ("obstacles: [{name: a, sphere: 0.1, xyz: [2, 0, 1]}, {name: a, sphere: 0.1, xyz: [2, 1, 1]}]\n",
     "obstacles[1].name: 'a' is used twice"),
    ("obstacles: [{name: a/b, sphere: 0.1}]\n", "obstacles[0].name: a name is letters"),
    ("obstacles: [{box: [1, 1, 1], scale: 2}]\n", "obstacles[0].scale: only a mesh takes scale"),
    ("clearance: 0.005\nobstacles: [{mesh: garbage.stl, exact: true}]\n", "obstacles[0].mesh"),
    ("clearance: 0.005\nobstacles: [{mesh: ring.stl, exact: true, xyz: [2, 0, 0]}]\n",
     "obstacles[0].exact: an exact mesh cannot be grown"),
    ("robot: [ur5\n", "not valid YAML at line"),
    ("robot: ur5\nrobot: ur3\n", "duplicate key 'robot'"),
    ("- ur5\n", "a cell is a mapping of keys"),
    ("standoff: -0.01\n", "standoff: must be >= 0"),
    ("free_dof: maybe\n", "free_dof: expected true or false"),
    ("tool: {shapes: []}\n", "tool.tcp: missing"),
    ("tool: hammer\n", "tool: unknown tool 'hammer'"),
    ("obstacles: [{name: block, box: [0.5, 0.5, 0.5], xyz: [0, 0, 0.3]}]\n", "is in collision"),
]  # fmt: skip


@pytest.mark.parametrize("text, needle", CELL_FAULTS)
def test_cell_file_fault_is_one_line(tmp_path, capsys, text, needle):
    """Each fault of a cell file (unknown key, missing or unreadable mesh, wrong number of values, a pose
    that is not finite, a robot not found, …) exits 2 with one line naming the file and the key path."""
    (tmp_path / "garbage.stl").write_bytes(b"not a mesh" * 10)
    trimesh.creation.annulus(r_min=0.01, r_max=0.03, height=0.01).export(tmp_path / "ring.stl")
    f = tmp_path / "c.yaml"
    f.write_text(text)
    assert main(["solve", "--cell", str(f), "--first", "1", "--no-plan"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and str(f) in err[0], err


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--cell", "nope.yaml"], "cell file nope.yaml does not exist"),
        (["--cell", "nope"], "nor a shipped cell (shipped: airbus_ur5, airbus_vs060"),
        (["--cell", "airbus_ur5", "--robot", "ur5"], "--cell names its robot: drop --robot"),
    ],
)
def test_cell_option_faults_are_one_line(capsys, args, needle):
    """A cell that is neither a file nor a shipped cell, or --cell with a robot option, is one line."""
    assert main(["solve", "--first", "1", "--no-plan", *args]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err


def test_orientations_need_a_fixed_cell(tmp_path, panel):
    """A quaternion task file in a cell whose free DoF is free is refused in one line that says what to
    change, from the real command line (no traceback)."""
    tasks = panel.first(2)
    frames = target_frames(tasks.tool_positions, tasks.directions, np.zeros(1))[:, 0, :3, :3]
    Tasks.from_poses(tasks.positions, frames).to_csv(tmp_path / "posed.csv")
    r = run_cli_process("solve", "--tasks", tmp_path / "posed.csv", "--no-plan")
    assert r.returncode == EXIT_BAD_INPUT and len(r.stderr.strip().splitlines()) == 1
    assert "set free_dof: false" in r.stderr and "Traceback" not in r.stderr
    with pytest.raises(InputError, match="quaternion"):
        (tmp_path / "zero.csv").write_text("x,y,z,qw,qx,qy,qz\n0.57,0,0.4,0,0,0,0\n")
        load_tasks(tmp_path / "zero.csv")


# --------------------------------------------------------------------------- the viewer
def _matrix(values) -> np.ndarray:
    return np.array(values, float).reshape(4, 4).T  # meshcat matrices are column-major


def _world(cmds, path: str) -> np.ndarray:
    """World pose of the object at ``path``: its ancestors' transforms below /meshcat (whose own transform
    is the camera's shift), then its object matrix."""
    T = {c["path"]: _matrix(c["matrix"]) for c in cmds if c["type"] == "set_transform"}
    obj = {c["path"]: c["object"] for c in cmds if c["type"] == "set_object"}[path]
    parts, pose = path.split("/"), np.eye(4)
    for k in range(3, len(parts) + 1):
        pose = pose @ T.get("/".join(parts[:k]), np.eye(4))
    return pose @ _matrix(obj["object"]["matrix"]), obj


def _points(obj) -> np.ndarray:
    (geom,) = obj["geometries"]
    return np.frombuffer(geom["data"]["attributes"]["position"]["array"].data, np.float32).reshape(-1, 3)


def test_viewer_shows_the_cell(tmp_path, panel):
    """The static page of a cell with its base moved, a mesh obstacle and a mesh tool shape shows the arm
    where its base puts it (each link drawn at base × its pose in an unmoved cell), the obstacle mesh's
    hull at its pose and the tool mesh on the flange; the page needs nothing from the network."""
    B = np.eye(4)
    B[:3, :3] = Rotation.from_euler("z", 0.4).as_matrix()
    B[:3, 3] = (0.3, -0.2, 0.0)
    trimesh.creation.icosphere(1, 0.08).export(tmp_path / "ball.stl")
    trimesh.creation.box((0.03, 0.03, 0.06)).export(tmp_path / "block.stl")
    spec = shipped()
    spec["base"] = pose_entry(B)
    spec["obstacles"] = [spec["obstacles"][0], {"name": "ball", "mesh": "ball.stl", "xyz": [0.9, 0.6, 0.5],
                                                "rpy": [0.3, 0.2, 0.1]}]  # fmt: skip
    spec["tool"]["shapes"] = [
        *spec["tool"]["shapes"],
        {"name": "block", "mesh": "block.stl", "xyz": [0, 0, 0.03]},
    ]
    moved = load_cell(write(tmp_path, spec, "moved.yaml"))
    still = load_cell(write(tmp_path, dict(spec, base={}), "still.yaml"))
    tasks = panel.first(3).transformed(B)
    sol = solve(tasks, moved)
    cmds = viz.page_commands(viz.page(sol, moved.robot, tasks))
    ref = viz.page_commands(viz.page(solve(panel.first(3), still), still.robot, panel.first(3)))
    links = [c["path"] for c in ref if c["type"] == "set_object" and c["path"].startswith("/meshcat/robot/")]
    assert len(links) > 6
    for path in links:
        assert np.allclose(_world(cmds, path)[0], B @ _world(ref, path)[0], atol=1e-9), path
    T, obj = _world(cmds, "/meshcat/obstacles/ball")
    drawn = _points(obj).astype(float) @ T[:3, :3].T + T[:3, 3]
    hull = (
        trimesh.load(tmp_path / "ball.stl").convex_hull.vertices @ entry_pose(spec["obstacles"][1])[:3, :3].T
    )
    hull += entry_pose(spec["obstacles"][1])[:3, 3]
    assert np.abs(np.sort(drawn, axis=0) - np.sort(hull, axis=0)).max() < 1e-5
    wrist = moved.robot.model.names[moved.robot.model.njoints - 1]
    T, obj = _world(cmds, f"/meshcat/robot/{wrist}/tool:block")
    flange = moved.robot.tool_pose(moved.robot.home) @ np.linalg.inv(moved.robot.tool.tcp)
    want = flange @ entry_pose(spec["tool"]["shapes"][-1])
    corners = trimesh.creation.box((0.03, 0.03, 0.06)).vertices
    drawn = _points(obj).astype(float) @ T[:3, :3].T + T[:3, 3]
    assert (
        np.abs(np.sort(drawn, axis=0) - np.sort(corners @ want[:3, :3].T + want[:3, 3], axis=0)).max() < 1e-5
    )


# --------------------------------------------------------------------------- a pipe rack
def _solve(tmp_path, cell, tasks, *, half_speed: bool = False):
    """robotsp solve started in a fresh process (kept at half speed if asked); ``_solved`` collects it."""
    args = ["solve", "--cell", str(cell), "--tasks", str(tasks), "--skip-unreachable", "--out",
            str(tmp_path / "s.json"), "--trajectory", str(tmp_path / "t.csv")]  # fmt: skip
    process = start_cli_process(*args)
    return process, at_half_speed(process) if half_speed else None, tmp_path


def _solved(started) -> tuple[dict, bytes]:
    """The solve's JSON without the CPU times, and its trajectory file's bytes."""
    process, slowed, tmp_path = started
    _, err = process.communicate()
    if slowed is not None:
        slowed.join()
    assert process.returncode == 0, err
    d = json.loads((tmp_path / "s.json").read_text())
    d.pop("cpu_time"), d.pop("stage_cpu_time")
    return d, (tmp_path / "t.csv").read_bytes()


def test_pipe_rack_end_to_end_and_the_same_at_half_speed(tmp_path):
    """A pipe rack (three long cylinders, a ring of 12 targets on each, approached along the inward normal)
    runs end to end with --skip-unreachable: every reachable target planned and visited, the unreachable
    listed, legs that need RRT-Connect among them, and robotsp check passes (its clearance of 5 mm keeps
    motions off the pipes). Solved at the same time in a second process kept at half speed (stopped every
    other 10 ms, as on a busy machine): byte-identical trajectory file and identical solution JSON but for the
    CPU times (the planner's budget counts iterations, not seconds). The full rack (15 rings, 540 targets) and
    its CPU time are the bench's (python -m robotsp.bench cell)."""
    cell, tasks = pipe_rack(tmp_path, rings=1)
    t = load_tasks(tasks)
    assert len(t) == 3 * 12
    centre = np.array([(x, z) for x, z in [(0.50, 0.28), (0.52, 0.46), (0.50, 0.64)]])
    radial = t.positions[:, [0, 2]] - centre[np.argmin(np.linalg.norm(t.positions[:, None, [0, 2]] - centre,
                                                                      axis=2), axis=1)]  # fmt: skip
    assert np.allclose(-t.directions[:, [0, 2]], radial / np.linalg.norm(radial, axis=1, keepdims=True))
    (tmp_path / "idle").mkdir(), (tmp_path / "slow").mkdir()
    started = _solve(tmp_path / "idle", cell, tasks), _solve(tmp_path / "slow", cell, tasks, half_speed=True)
    idle, slow = map(_solved, started)
    assert idle[0] == slow[0]
    assert idle[1] == slow[1]
    d = idle[0]
    assert d["status"] == "complete" and len(d["order"]) >= 10 and d["skipped"]
    assert sorted(d["order"] + d["skipped"]) == list(range(len(t)))
    assert "rrt_connect" in {s["kind"] for s in d["segments"]}
    r = run_cli(
        "check", str(tmp_path / "idle" / "s.json"), str(tmp_path / "idle" / "t.csv"), "--cell", str(cell)
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "verdict: PASS" in r.stdout and f"{len(d['order'])} of {len(d['order'])}" in r.stdout
    clearance = float(re.search(r"worst clearance to obstacles: ([0-9.]+) mm", r.stdout).group(1))
    assert clearance >= 4.9
