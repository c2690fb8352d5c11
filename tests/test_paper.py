"""The paper's raw results, read from the authors' benchmarks.hdf5: shapes and columns of the contract,
agreement with the values printed in the paper, the GLKH rows named by their trials, and the authors'
random subsets."""

import numpy as np
import pytest

from robotsp import paper

LABELS = ["π", "π/2", "π/3", "π/4", "π/6", "π/12"]


def test_frames_have_the_contract_columns_and_one_row_per_size_and_variant():
    """Each table is long-format with the contract's columns and sizes × variants rows."""
    expect = {
        paper.tsp_solvers: (["n", "solver", "cost", "cpu_time", "optimality_gap"], 6 * 3),
        paper.metrics: (["n", "metric", "cpu_time", "execution_time"], 6 * 3),
        paper.configurations: (["n", "step_label", "step", "num_configurations"], 6 * 6),
        paper.discretization: (
            ["n", "step_label", "step", "num_configurations", "cpu_time", "execution_time"],
            6 * 6,
        ),
        paper.comparison: (["n", "method", "cpu_time", "cspace_cost", "execution_time"], 6 * 5),
    }
    for fn, (cols, rows) in expect.items():
        df = fn()
        assert list(df.columns) == cols, fn.__name__
        assert len(df) == rows, fn.__name__
        key = [c for c in cols if c in ("solver", "metric", "step_label", "method")]
        assert not df.duplicated(["n"] + key).any(), fn.__name__


def test_variant_names_match_ours():
    """Solver, metric and method names are the registry names our benchmarks use."""
    assert set(paper.tsp_solvers().solver) == {"exact", "paper_two_opt", "rnn"}
    assert set(paper.metrics().metric) == {"euclidean", "max_joint_diff", "linear"}
    assert set(paper.comparison().method) == {
        "robotsp", "tsp_cspace", "gtsp_glkh100", "gtsp_glkh500", "gtsp_glkh1000"
    }  # fmt: skip
    assert list(paper.discretization().query("n == 245").step_label) == LABELS
    assert set(paper.configurations().n) == set(paper.SIZES)


def test_step_labels_agree_with_steps_in_radians():
    """step_label "π/k" goes with step = π / k."""
    df = paper.configurations()
    div = df.step_label.map(lambda s: 1 if s == "π" else int(s.split("/")[1]))
    np.testing.assert_allclose(df.step, np.pi / div)


def test_table_one_grows_with_holes_and_with_finer_steps():
    """More holes or a finer free-DoF step give more configurations (Table I rows and columns increase)."""
    t = paper.configurations().pivot(index="step_label", columns="n", values="num_configurations").loc[LABELS]
    assert (np.diff(t.to_numpy(), axis=1) > 0).all()
    assert (np.diff(t.to_numpy(), axis=0) > 0).all()


@pytest.mark.parametrize(
    "table, n, key, column, printed",
    [  # as printed in the paper's text, figures and Table I (rounded there)
        ("tsp_solvers", 245, "exact", "cpu_time", 1859.0),
        ("tsp_solvers", 100, "paper_two_opt", "cost", 2.604),
        ("tsp_solvers", 245, "exact", "cost", 6.231),
        ("metrics", 245, "linear", "cpu_time", 177.0),
        ("metrics", 200, "linear", "execution_time", 82.0),
        ("configurations", 25, "π", "num_configurations", 235),
        ("configurations", 245, "π/12", "num_configurations", 20720),
        ("discretization", 245, "π/12", "cpu_time", 25.0),
        ("discretization", 245, "π", "execution_time", 94.5),
        ("comparison", 150, "gtsp_glkh1000", "cspace_cost", 30.32),
        ("comparison", 245, "tsp_cspace", "execution_time", 135.1),
        ("comparison", 25, "robotsp", "cpu_time", 5.35),
        ("comparison", 245, "robotsp", "execution_time", 78.6),
    ],
)
def test_file_agrees_with_the_printed_values(table, n, key, column, printed):
    """The file's numbers round to the ones printed in the paper (an independent, typed reference)."""
    assert paper.value(table, n, key, column) == pytest.approx(printed, rel=5e-3)


def test_failed_runs_are_nan():
    """GLKH failed at 200 and 245 holes (all three settings) and at 150 with 100 trials; TSP in C-space's
    execution failed at 200; RoboTSP never failed."""
    cmp = paper.comparison().set_index(["n", "method"])
    for m in ("gtsp_glkh100", "gtsp_glkh500", "gtsp_glkh1000"):
        assert cmp.loc[[(200, m), (245, m)], ["cspace_cost", "execution_time"]].isna().all().all()
    assert np.isnan(cmp.loc[(150, "gtsp_glkh100"), "cspace_cost"])
    assert np.isnan(cmp.loc[(200, "tsp_cspace"), "execution_time"])
    assert cmp.xs("robotsp", level="method").notna().all().all()


def test_glkh_rows_are_named_by_the_trials_their_cpu_times_show():
    """The row named for more LKH trials took more CPU at every size (the file's labels are reversed)."""
    cpu = paper.comparison().pivot(index="n", columns="method", values="cpu_time")
    assert (cpu["gtsp_glkh100"] < cpu["gtsp_glkh500"]).all()
    assert (cpu["gtsp_glkh500"] < cpu["gtsp_glkh1000"]).all()


def test_subsets_are_the_authors_draws():
    """seed 1, then one legacy draw per size in order: the 25-hole subset starts 67, 244, 207, 221, 90
    (SOURCE.md); each is n distinct holes; the 245 subset is a permutation of all."""
    subs = paper.subsets()
    assert subs[25][:5].tolist() == [67, 244, 207, 221, 90]
    for n, s in subs.items():
        assert len(s) == n and len(set(s.tolist())) == n and s.max() < 245
    assert sorted(subs[245].tolist()) == list(range(245))
    assert paper.subset(50).tolist() == subs[50].tolist()
    with pytest.raises(Exception, match="one of"):
        paper.subset(30)


def test_targets_are_the_panel_csv():
    """The file's hole positions and directions are data/airbus_panel.csv, in the same order."""
    from robotsp.tasks import airbus_panel, load_tasks

    t = paper.targets()
    tasks = load_tasks()
    np.testing.assert_allclose(t[:, :3], tasks.positions, atol=1e-12)
    np.testing.assert_allclose(t[:, 3:], tasks.directions, atol=1e-12)
    np.testing.assert_allclose(airbus_panel().positions, tasks.positions, atol=1e-12)


def test_the_step3_times_are_the_files_metric_and_discretisation_runs():
    got = paper.step3_times()
    assert got[(25, "max_joint_diff", "π/4")] == pytest.approx(19.700367, abs=1e-5)  # both studies' cell
    assert got[(50, "max_joint_diff", "π/4")] == pytest.approx(36.127689, abs=1e-5)
    assert got[(25, "euclidean", "π/4")] == pytest.approx(20.125383, abs=1e-5)  # the metric study
    assert got[(25, "max_joint_diff", "π")] == pytest.approx(37.46347, abs=1e-4)  # the discretisation study
    assert len(got) == 48  # 3 metrics and 6 steps at 6 sizes, the shared cell once
