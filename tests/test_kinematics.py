"""Analytic IK by EAIK from Pinocchio models: every solution checked by Pinocchio's forward kinematics, the UR
closed form as a second reference, 2π copies against brute-force enumeration, a 7-DoF arm, clear errors."""

import itertools

import numpy as np
import pinocchio as pin
import pytest
from ur_closed_form import UR_DH, ik_tool0

from robotsp.errors import InputError
from robotsp.kinematics import AnalyticIK, joint_grid
from robotsp.paths import example_robot_data_share
from robotsp.robot_registry import ROBOTS
from robotsp.urdf import load_urdf

TOL = 1e-6
PANDA_LOCKED = 6  # panda_joint7: with it locked EAIK decomposes the remaining 6R (spherical shoulder)


def _erd(path):
    share = example_robot_data_share()
    return load_urdf(share / "example-robot-data/robots" / path, geometry=None, package_dirs=[share])[0]


@pytest.fixture(scope="module")
def arms():
    """name -> (model, base frame, flange frame) of the arms under test."""
    ur = "ur_description/urdf/{}_joint_limited_robot.urdf"
    panda = _erd("panda_description/urdf/panda.urdf")
    fingers = [panda.getJointId(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    return {
        "ur5": (_erd(ur.format("ur5")), "base_link", "tool0"),
        "ur10": (_erd(ur.format("ur10")), "base_link", "tool0"),
        "vs060": (ROBOTS.get("denso_vs060").load()[0], "base_link", "J6"),
        "panda_full": (panda, "panda_link0", "panda_link8"),
        "panda": (pin.buildReducedModel(panda, fingers, pin.neutral(panda)), "panda_link0", "panda_link8"),
    }


def _fk(model, frame, Q, base="universe"):
    """(N,4,4) pose of ``frame`` in ``base`` by Pinocchio, for configurations Q (N,nq)."""
    data = model.createData()
    f, b = model.getFrameId(frame), model.getFrameId(base)
    out = []
    for q in np.atleast_2d(Q):
        pin.framesForwardKinematics(model, data, np.asarray(q, float))
        out.append((data.oMf[b].inverse() * data.oMf[f]).homogeneous)
    return np.array(out)


def _random_q(model, n, seed):
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    return np.random.default_rng(seed).uniform(lo, hi, (n, model.nq))


def _check_solutions(model, base, flange, T, S, Q0=None):
    """Every finite row of S[p] reaches T[p] (Pinocchio FK), lies within the limits, and appears once; the
    configuration Q0[p] that produced T[p] is among them. Returns the number of solutions."""
    n, lo, hi = 0, model.lowerPositionLimit - 1e-9, model.upperPositionLimit + 1e-9
    for p in range(len(T)):
        sols = S[p][np.isfinite(S[p]).all(axis=1)]
        assert np.isnan(S[p][len(sols) :]).all(), "solutions must be packed before the NaN padding"
        if len(sols):
            assert np.abs(_fk(model, flange, sols, base) - T[p]).max() < TOL
            assert ((sols >= lo) & (sols <= hi)).all()
            gaps = np.abs(sols[:, None] - sols[None]).max(axis=-1) + np.eye(len(sols))
            assert gaps.min() > TOL, "a configuration appears twice"
        if Q0 is not None:
            assert np.abs(sols - Q0[p]).max(axis=1).min() < TOL, f"pose {p}: its configuration is missing"
        n += len(sols)
    return n


@pytest.mark.parametrize("name", ["ur5", "ur10", "vs060"])
def test_every_solution_reaches_the_pose(arms, name):
    """For random configurations within the limits, every returned solution of their flange pose reproduces
    it under Pinocchio's FK (< 1e-6), is within the limits, appears once, and the original is among them."""
    model, base, flange = arms[name]
    ik = AnalyticIK(model, base, flange, name=name)
    Q0 = _random_q(model, 300, seed=1)
    T = _fk(model, flange, Q0, base)
    S = ik.solve(T)
    assert S.shape[0] == len(T) and S.shape[2] == 6
    assert _check_solutions(model, base, flange, T, S, Q0) >= 2 * len(T)


def test_extra_frames_and_a_rotated_base(arms):
    """H, P and the end-frame offset come from the model: a tool frame with an arbitrary offset added after
    the flange, and the UR's ``base`` frame (base_link turned by π), give exact solutions too."""
    model, _, _ = arms["ur5"]
    model = pin.Model(model)
    f = model.getFrameId("tool0")
    offset = pin.SE3(pin.rpy.rpyToMatrix(0.3, -0.7, 1.1), np.array([0.02, -0.05, 0.13]))
    model.addFrame(
        pin.Frame(
            "odd_tool",
            model.frames[f].parentJoint,
            f,
            model.frames[f].placement * offset,
            pin.FrameType.OP_FRAME,
        )
    )
    ik = AnalyticIK(model, "base", "odd_tool", name="ur5")
    Q0 = _random_q(model, 100, seed=2)
    T = _fk(model, "odd_tool", Q0, "base")
    _check_solutions(model, "base", "odd_tool", T, ik.solve(T), Q0)


def test_ur5_same_solutions_as_closed_form(arms):
    """On 2,000 random UR5 poses EAIK returns exactly the closed form's solutions: none missing, none extra
    (the joint-limited UR5 spans ±π, so there are no 2π copies to add)."""
    model, base, flange = arms["ur5"]
    ik = AnalyticIK(model, base, flange, name="ur5")
    T = _fk(model, flange, np.random.default_rng(3).uniform(-np.pi, np.pi, (2000, 6)), base)
    E, U = ik.solve(T), ik_tool0(T, UR_DH["ur5"])
    for p in range(len(T)):
        e, u = E[p][np.isfinite(E[p]).all(axis=1)], U[p][np.isfinite(U[p]).all(axis=1)]
        assert len(e) == len(u)
        if len(u):
            d = np.abs((e[:, None] - u[None] + np.pi) % (2 * np.pi) - np.pi).max(axis=-1)
            assert d.min(axis=0).max() < TOL, f"pose {p}: a closed-form solution is missing"
            assert d.min(axis=1).max() < TOL, f"pose {p}: EAIK returns a solution the closed form does not"


def test_vs060_2pi_copies_match_brute_force(arms):
    """VS060 joints 4 (±270°) and 6 (±360°) exceed 2π: per pose, the solutions are exactly every shift by
    multiples of 2π of each distinct IK solution that fits the limits (enumerated by brute force), all
    distinct and within limits."""
    model, base, flange = arms["vs060"]
    ik = AnalyticIK(model, base, flange, name="vs060")
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    T = _fk(model, flange, _random_q(model, 150, seed=4), base)
    S = ik.solve(T)
    shifts = 2 * np.pi * np.array(list(itertools.product(range(-2, 3), repeat=6)))
    copies = 0
    for p in range(len(T)):
        sols = S[p][np.isfinite(S[p]).all(axis=1)]
        classes = []  # one representative in [-π, π)^6 per distinct configuration modulo 2π
        for w in (sols + np.pi) % (2 * np.pi) - np.pi:
            if not any(np.abs((w - c + np.pi) % (2 * np.pi) - np.pi).max() < TOL for c in classes):
                classes.append(w)
        expected = []
        for c in classes:
            cand = c + shifts
            expected.append(cand[((cand >= lo - 1e-9) & (cand <= hi + 1e-9)).all(axis=1)])
        expected = np.concatenate(expected)
        assert len(expected) == len(sols)
        d = np.abs(sols[:, None] - expected[None]).max(axis=-1)
        assert d.min(axis=1).max() < 1e-9 and d.min(axis=0).max() < 1e-9
        copies += len(sols) - len(classes)
    assert copies > len(T), "joints 4 and 6 should give many 2π copies"
    _check_solutions(model, base, flange, T, S)


def test_panda_with_locked_joint_reaches_targets(arms):
    """Franka Panda (fingers reduced away), joint 7 locked on a π/4 grid: every solution reaches its target,
    keeps the locked joint on the grid, and the generating configuration (joint 7 on the grid) is found."""
    model, base, flange = arms["panda"]
    k = PANDA_LOCKED
    grid = joint_grid(model.lowerPositionLimit[k], model.upperPositionLimit[k], np.pi / 4)
    assert np.allclose(grid, np.pi / 4 * np.arange(-3, 4))
    ik = AnalyticIK(model, base, flange, name="panda", locked_joint=k, locked_values=grid)
    rng = np.random.default_rng(5)
    Q0 = _random_q(model, 100, seed=5)
    Q0[:, k] = rng.choice(grid, len(Q0))
    T = _fk(model, flange, Q0, base)
    S = ik.solve(T)
    assert S.shape[2] == 7
    _check_solutions(model, base, flange, T, S, Q0)
    locked = S[..., k][np.isfinite(S[..., k])]
    assert np.abs(locked[:, None] - grid[None]).min(axis=1).max() < 1e-12
    assert len(np.unique(np.round(locked, 9))) > 1


def test_singular_pose_keeps_exact_solutions_eaik_flags_least_squares(arms):
    """At q = 0 (UR5 stretched, wrist singular) EAIK flags every solution least-squares; those that meet the
    pose exactly are still returned, and they reach it."""
    model, base, flange = arms["ur5"]
    ik = AnalyticIK(model, base, flange, name="ur5")
    T = _fk(model, flange, np.zeros((1, 6)), base)
    raw = ik._solvers[0].IK(T[0] @ np.linalg.inv(ik.end_to_flange))
    assert np.all(raw.is_LS)
    S = ik.solve(T)
    assert _check_solutions(model, base, flange, T, S, np.zeros((1, 6))) >= 1


def test_unreachable_pose_has_no_solution(arms):
    """A flange pose 3 m away gets no configuration (EAIK's least-squares answers are dropped)."""
    model, base, flange = arms["vs060"]
    T = np.eye(4)
    T[:3, 3] = (3.0, 0.0, 0.5)
    S = AnalyticIK(model, base, flange, name="vs060").solve(T)
    assert S.shape[0] == 1 and np.isnan(S).all()


def test_non_decomposable_arm_is_a_clear_error():
    """A 6R arm with generic axes (no intersecting or parallel ones) has no known decomposition: InputError
    naming the robot and EAIK's reason."""
    rng = np.random.default_rng(6)
    model = pin.Model()
    parent = 0
    for i in range(6):
        axis = rng.normal(size=3)
        placement = pin.SE3(pin.rpy.rpyToMatrix(*rng.uniform(-1, 1, 3)), rng.uniform(-0.3, 0.3, 3))
        joint = pin.JointModelRevoluteUnaligned(axis / np.linalg.norm(axis))
        parent = model.addJoint(parent, joint, placement, f"j{i + 1}")
    model.addFrame(pin.Frame("base", 0, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    model.addFrame(pin.Frame("flange", parent, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    with pytest.raises(InputError, match=r"robot twisted: EAIK knows no subproblem decomposition"):
        AnalyticIK(model, "base", "flange", name="twisted")


def test_panda_locked_at_a_shoulder_joint_is_a_clear_error(arms):
    """Locking panda_joint1 leaves a 6R EAIK cannot decompose: the error names the joint."""
    model, base, flange = arms["panda"]
    with pytest.raises(InputError, match="'panda_joint1' locked"):
        AnalyticIK(model, base, flange, name="panda", locked_joint=0, locked_values=(0.3,))


@pytest.mark.parametrize(
    "case, pattern",
    [
        ("fingers", r"joints \['panda_finger_joint1', 'panda_finger_joint2'\] are not on the chain"),
        ("no_lock", "7 joints; EAIK solves 6"),
        ("frame", "no flange frame 'nowhere'"),
        ("lock_range", r"within the limits \[-2.897, 2.897\] of 'panda_joint7'"),
    ],
)
def test_bad_arm_descriptions_name_the_problem(arms, case, pattern):
    """Extra joints, a 7-DoF arm without a locked joint, an unknown frame and a locked value outside the
    joint's range each raise InputError saying which."""
    model, base, flange = arms["panda"]
    kwargs = {"name": "panda"}
    if case == "fingers":
        model = arms["panda_full"][0]
    elif case == "frame":
        flange = "nowhere"
    elif case == "lock_range":
        kwargs.update(locked_joint=6, locked_values=(3.5,))
    with pytest.raises(InputError, match=pattern):
        AnalyticIK(model, base, flange, **kwargs)


def test_bad_poses_are_input_errors(arms):
    """Poses must be finite 4×4 matrices."""
    model, base, flange = arms["ur5"]
    ik = AnalyticIK(model, base, flange, name="ur5")
    with pytest.raises(InputError, match="shape"):
        ik.solve(np.eye(3))
    T = np.eye(4)[None].repeat(2, axis=0)
    T[1, 0, 3] = np.nan
    with pytest.raises(InputError, match="pose 1 has non-finite"):
        ik.solve(T)
