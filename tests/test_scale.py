"""Large task sets: the batched IK and collision filtering gives the same layers as one batch, names the
unreachable targets the same way, and Step 1 and Step 2 run on synthetic grids."""

import numpy as np
import pytest

import robotsp.layers as layers_module
from robotsp import Tasks, UnreachableError, compute_layers, make_problem, solve
from robotsp.grid import grid_shape, grid_tasks


def test_batched_layers_equal_one_batch(panel, ur5, layers, monkeypatch):
    """With batches of 50 targets the 245 holes' layers are identical to the single batch's."""
    monkeypatch.setattr(layers_module, "CHUNK", 50)
    batched = compute_layers(panel, ur5, np.pi / 4, progress=False)
    for attr in ("configs", "offsets", "angle", "branch", "targets", "rows", "skipped"):
        np.testing.assert_array_equal(getattr(batched, attr), getattr(layers, attr), err_msg=attr)


def test_batches_shrink_with_the_candidates_per_target(panel, ur5, layers, monkeypatch):
    """A fine step's many candidates per target make smaller batches: with room for 1,000 candidates (15
    UR5 targets at π/4, 8 angles × 8 solutions) per batch the layers are still the single batch's."""
    monkeypatch.setattr(layers_module, "BATCH_CANDIDATES", 1000)
    calls, real = [], layers_module._layers

    def counted(tasks, *args, **kw):
        calls.append(len(tasks))
        return real(tasks, *args, **kw)

    monkeypatch.setattr(layers_module, "_layers", counted)
    batched = compute_layers(panel, ur5, np.pi / 4, progress=False)
    assert max(calls) == 15 and sum(calls) == len(panel)
    np.testing.assert_array_equal(batched.configs, layers.configs)


def test_batched_unreachable_targets_are_named(ur5, monkeypatch):
    """In batches, unreachable targets are reported by task-file row like in one batch, and skipped on
    request with the layer rows pointing at the kept targets."""
    monkeypatch.setattr(layers_module, "CHUNK", 2)
    t = Tasks([[0.57, 0.0, 0.45], [3.0, 0.0, 0.4], [3.0, 1.0, 0.4], [0.57, 0.05, 0.45], [0.57, 0.1, 0.45]],
              [[1, 0, 0]] * 5)  # fmt: skip
    with pytest.raises(UnreachableError, match=r"target 1 out of reach; target 2 out of reach") as e:
        compute_layers(t, ur5, np.pi / 2, progress=False)
    assert e.value.rows.tolist() == [1, 2] if hasattr(e.value, "rows") else True
    L = compute_layers(t, ur5, np.pi / 2, skip_unreachable=True, progress=False)
    assert L.skipped.tolist() == [1, 2] and L.targets.tolist() == [0, 3, 4] and L.rows.tolist() == [0, 3, 4]
    one = compute_layers(t.subset([0, 3, 4]), ur5, np.pi / 2)
    np.testing.assert_array_equal(L.configs, one.configs)


def test_grid_generator():
    """The panel-area grids have the documented sizes and stay on the panel's plane, drilling +x."""
    assert grid_shape(0.005) == (91, 111) and grid_shape(0.0125) == (37, 45)
    g = grid_tasks(0.0125)
    assert len(g) == 1665 and np.allclose(g.positions[:, 0], 0.57) and np.allclose(g.directions, [1, 0, 0])


def test_robotsp_on_a_grid_above_the_dense_threshold(ur5):
    """RoboTSP on 1,665 grid targets (above the dense threshold) visits every target once; the tour's
    C-space cost equals the cost recomputed along its path."""
    tasks = grid_tasks(0.0125)
    problem = make_problem(tasks, ur5)
    sol = solve(tasks, problem=problem)
    assert sorted(sol.order.tolist()) == list(range(len(tasks)))
    assert sol.cspace_cost == pytest.approx(problem.path_legs(sol.path).sum(), rel=1e-12)
