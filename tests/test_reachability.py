"""Why targets are unreachable: out of reach, joint limits, collision (with what), the reversed-direction
hint, and targets named by their 1-based task-file line."""

import numpy as np
import pytest

from robotsp.errors import UnreachableError
from robotsp.layers import candidates, compute_layers
from robotsp.reachability import Reason, diagnose, task_lines
from robotsp.robot import Robot, colliding_pairs
from robotsp.tasks import Tasks, load_tasks

STEP = np.pi / 2


def _diagnose(tasks, robot):
    return {d.index: d for d in diagnose(tasks, robot, tasks.indices, lambda t: candidates(t, robot, STEP))}


def test_reasons_and_hint(panel, ur5):
    """A hole 3 m away (the UR5 reaches 0.85 m) is out of reach, with no hint; a panel hole drilled the
    wrong way (-x, out of the part) gets the hint, since the same hole drilled +x is reachable; a hole 5 cm
    behind the front face of the panel is a collision of the tool with the panel, as pinocchio's own pair
    check of one candidate says."""
    hole, d = panel.positions[0], panel.directions[0]
    assert len(compute_layers(panel.subset([0]), ur5, STEP)) == 1  # the hole as given is reachable
    t = Tasks([[3.0, 0.0, 0.4], hole, hole + 0.05 * d], [[1, 0, 0], -d, d], standoff=panel.standoff)
    found = _diagnose(t, ur5)
    assert found[0].reason is Reason.OUT_OF_REACH and not found[0].reversed_reaches
    assert found[1].reversed_reaches and "drilling direction" in found[1].text()
    assert found[2].reason is Reason.COLLISION and not found[2].reversed_reaches
    Q = candidates(t.subset([2]), ur5, STEP)[0].reshape(-1, ur5.dof)
    Q = Q[np.isfinite(Q).all(axis=1)]
    q = Q[ur5.within_limits(Q)][0]
    assert any("obstacle:panel" in " ".join(p) for p in colliding_pairs(ur5, q))
    assert any("obstacle:panel" in p for p in found[2].collisions)


def test_joint_limits(panel, ur5, monkeypatch):
    """Targets whose IK solutions all fall outside the joint limits are said to be so."""
    monkeypatch.setattr(Robot, "within_limits", lambda self, Q: np.zeros(len(Q), bool))
    found = _diagnose(panel.subset([0, 1]), ur5)
    assert {d.reason for d in found.values()} == {Reason.JOINT_LIMITS}


def test_lines_count_blank_lines(tmp_path, ur5):
    """Targets are named by their 1-based file line, blank lines counted (as the file errors count them),
    in the error compute_layers raises."""
    f = tmp_path / "t.csv"
    f.write_text("x,y,z,dx,dy,dz\n\n0.57,0,0.45,1,0,0\n\n\n3,0,0.4,1,0,0\n")
    tasks = load_tasks(f)
    assert task_lines(tasks) == {0: 3, 1: 6}
    with pytest.raises(UnreachableError, match=r"1 target\(s\).*: target 1 \(line 6\) out of reach") as e:
        compute_layers(tasks, ur5, STEP)
    assert e.value.indices == (1,)
    assert task_lines(Tasks([[0, 0, 1]], [[1, 0, 0]])) == {}  # not from a file: no lines
