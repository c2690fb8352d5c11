"""Experiment sweeps at small sizes: the contract's columns, shared subsets, gaps, parallel and dask runs
giving the same rows as a serial run, CSV round trips, and bad arguments refused before any work."""

import numpy as np
import pandas as pd
import pytest
from notebook_run import tiny

from robotsp import experiments as ex
from robotsp import results
from robotsp.errors import InputError

SIZES = (5, 8)
#: the sweeps here run in the UR5's cell: the same code paths as the paper's cell at a fifth of Step 3's work
#: (the notebooks' tests run the paper's cell)
ROBOT = "ur5"
#: the notebooks' Step 1: the paper's own 2-opt for RoboTSP (02–04), and 01's solvers, on the file's positions
TSP = "paper_two_opt"
TSP_SOLVERS = ("exact", "paper_two_opt", "two_opt", "rnn", "lkh")
#: the columns of every result table (robotsp.results.COLUMNS), plus the note every sweep adds
CONTRACT = {
    "tsp_solvers": ["n", "solver", "cost", "cpu_time", "optimal", "bound", "gap"],
    "metrics": [
        "n",
        "robot",
        "metric",
        "cpu_time",
        "cspace_cost",
        "execution_time",
        "failures",
        "num_configurations",
        "rrt_legs",
        "rrt_time",
    ],
    "discretization": [
        "n",
        "robot",
        "step_label",
        "step",
        "num_configurations",
        "cpu_time",
        "execution_time",
        "rrt_legs",
        "rrt_time",
    ],
    "comparison": [
        "n",
        "robot",
        "method",
        "cpu_time",
        "cspace_cost",
        "execution_time",
        "failures",
        "solved",
        "stopped_by_limit",
        "gap",
        "rrt_legs",
        "rrt_time",
    ],
}
DETERMINISTIC = {
    "tsp_solvers": ["n", "solver", "cost", "optimal"],
    "discretization": ["n", "robot", "step_label", "step", "num_configurations"],
}


def _notebook_table(tiny_notebook, notebook: str, table: str, **same) -> pd.DataFrame:
    """The sweep's table as the notebook's tiny run wrote it (the notebook makes the same call, at these
    SIZES, ROBOT and ``same`` arguments: checked here, so the two cannot drift apart)."""
    params = tiny(notebook)
    assert tuple(params["sizes"]) == SIZES and params.get("robot", ROBOT) == ROBOT, notebook
    assert all(tuple(params[k]) == v for k, v in same.items()), notebook
    return results.load_results(table, tiny_notebook(notebook).results)


# each sweep runs once per test run, however many workers run this module's tests (the first three in the
# notebooks' tiny runs, which test_notebooks checks too)
@pytest.fixture(scope="module")
def tsp(tiny_notebook):
    return _notebook_table(tiny_notebook, "01_tsp_solvers", "tsp_solvers")


@pytest.fixture(scope="module")
def metrics(tiny_notebook):
    return _notebook_table(tiny_notebook, "02_metrics", "metrics")


@pytest.fixture(scope="module")
def discretization(tiny_notebook):
    return _notebook_table(tiny_notebook, "03_discretization", "discretization", divisors=(1, 4))


@pytest.fixture(scope="module")
def comparison(shared):
    return shared(
        "comparison",
        lambda: ex.comparison_benchmark(
            SIZES,
            ("robotsp", "gtsp_lkh", "exact"),
            gtsp_time_limit=None,
            lkh_trials=(20,),
            robot=ROBOT,
            tsp=TSP,
            progress=False,
        ),
    )


def test_columns_follow_the_contract(tsp, metrics, discretization, comparison):
    """Each sweep returns exactly the contract's columns (then note), one row per (size, variant)."""
    frames = {
        "tsp_solvers": (tsp, 5),
        "metrics": (metrics, 3),
        "discretization": (discretization, 2),
        "comparison": (comparison, 3),
    }
    for name, (df, variants) in frames.items():
        assert list(df.columns) == CONTRACT[name] + ["note"], name
        assert len(df) == len(SIZES) * variants, name
        assert list(df.n.unique()) == list(SIZES), name
        # no case failed; a hole the coarsest step cannot reach is left out and said so
        ok = (df.note == "") | df.note.str.fullmatch(r"\d+ hole\(s\) unreachable at this step, left out")
        assert ok.all(), (name, df.note.tolist())


def test_dtypes(tsp, metrics, discretization, comparison):
    """Sizes are integers, times and costs floats, counts integers, flags booleans, labels strings."""
    for df in (tsp, metrics, discretization, comparison):
        assert pd.api.types.is_integer_dtype(df.n)
        assert pd.api.types.is_float_dtype(df.cpu_time) and (df.cpu_time >= 0).all()
    assert pd.api.types.is_float_dtype(tsp.cost) and pd.api.types.is_bool_dtype(tsp.optimal)
    for df in (metrics, discretization):
        assert pd.api.types.is_integer_dtype(df.num_configurations)
    for col in ("failures",):
        assert pd.api.types.is_integer_dtype(metrics[col]) and pd.api.types.is_integer_dtype(comparison[col])
    assert pd.api.types.is_bool_dtype(comparison.solved) and pd.api.types.is_bool_dtype(
        comparison.stopped_by_limit
    )
    for df in (metrics, discretization, comparison):  # legs around an obstacle: a part of the execution time
        assert pd.api.types.is_integer_dtype(df.rrt_legs) and pd.api.types.is_float_dtype(df.rrt_time)
        done = df[df.execution_time.notna()]
        assert len(done) and ((done.rrt_time >= 0) & (done.rrt_time <= done.execution_time)).all()
        assert ((done.rrt_legs == 0) == (done.rrt_time == 0)).all()
    assert pd.api.types.is_string_dtype(discretization.step_label)
    assert list(discretization.step_label.unique()) == ["π", "π/4"]
    np.testing.assert_allclose(discretization.step, np.pi / np.tile([1, 4], len(SIZES)))


def test_tsp_gap_is_zero_for_exact_and_never_negative(tsp):
    """gap = cost / exact − 1: exactly 0 for exact (proved optimal), >= 0 for every heuristic."""
    assert (tsp[tsp.solver == "exact"].gap == 0).all()
    assert tsp[tsp.solver == "exact"].optimal.all()
    assert (tsp.gap >= 0).all()
    ref = tsp[tsp.solver == "exact"].set_index("n").cost
    np.testing.assert_allclose(tsp.cost, tsp.n.map(ref) * (1 + tsp.gap))


def test_tsp_uses_the_first_holes_of_the_panel(tsp):
    """The n-hole instance is the panel's first n holes (not a random subset): its exact tour cost matches."""
    from robotsp.tasks import airbus_panel
    from robotsp.tsp import solve_tsp

    cost = solve_tsp(airbus_panel().positions[:8], solver="exact").cost
    assert tsp.set_index(["n", "solver"]).loc[(8, "exact"), "cost"] == pytest.approx(cost)


def test_every_metric_and_method_sees_the_same_subsets(metrics, discretization, comparison):
    """Same seeded subsets everywhere: equal configuration counts across metrics and with the π/4 study, and
    RoboTSP's max_joint_diff cost is the same in the metric and the comparison sweeps."""
    counts = metrics.groupby("n").num_configurations.agg(["min", "max"])
    assert (counts["min"] == counts["max"]).all()
    quarter = discretization[discretization.step_label == "π/4"].set_index("n").num_configurations
    assert (counts["min"] == quarter).all()
    mjd = metrics[metrics.metric == "max_joint_diff"].set_index("n").cspace_cost
    robotsp = comparison[comparison.method == "robotsp"].set_index("n").cspace_cost
    np.testing.assert_allclose(mjd, robotsp)


def test_planner_seeds_keep_the_subset_and_seed_0_is_the_metric_sweeps_run(metrics):
    """seed_benchmark varies Step 3's seed alone, on the same subset: seed 0 equals the metric sweep's
    max_joint_diff run, one row per seed."""
    df = ex.seed_benchmark((5,), (0, 1), robot=ROBOT, tsp=TSP, progress=False)
    assert list(df.columns) == list(results.COLUMNS["planner_seeds"]) and df.seed.tolist() == [0, 1]
    mine = metrics[(metrics.metric == "max_joint_diff") & (metrics.n == 5)].iloc[0]
    assert df.execution_time[0] == mine.execution_time and df.cspace_cost[0] == mine.cspace_cost
    assert df.execution_time.notna().all() and (df.failures == 0).all()


def test_comparison_gap_against_exact(comparison):
    """The exact RTSP is optimal: its gap is 0 and no other method beats it; all methods solved and ran."""
    assert (comparison[comparison.method == "exact"].gap == 0).all()
    assert (comparison.gap > -1e-9).all()
    assert comparison.solved.all() and (comparison.failures == 0).all()
    assert comparison.execution_time.notna().all()


def test_exact_runs_only_up_to_its_size_limit():
    """exact_max_targets leaves exact out above it, and then gap is NaN."""
    df = ex.comparison_benchmark(
        (4, 6), ("robotsp", "exact"), exact_max_targets=4, robot=ROBOT, progress=False
    )
    assert list(zip(df.n, df.method)) == [(4, "robotsp"), (4, "exact"), (6, "robotsp")]
    assert df.gap.notna().tolist() == [True, True, False]


def test_each_lkh_effort_is_its_own_row():
    """gtsp_lkh runs once per effort level; non-default levels get their own label, and each answers the
    same instance no better than exact."""
    df = ex.comparison_benchmark(
        (5,),
        ("gtsp_lkh", "exact"),
        lkh_efforts=("low", "medium"),
        gtsp_time_limit=600,
        robot=ROBOT,
        progress=False,
    )
    assert df.method.tolist() == ["gtsp_lkh_low", "gtsp_lkh", "exact"]
    assert df.solved.all() and (df.gap > -1e-9).all()


def test_a_failing_case_becomes_a_row_with_a_note():
    """exact refuses 13 targets: the sweep records NaN results and the reason instead of raising."""
    df = ex.comparison_benchmark(
        (13,), ("exact", "robotsp"), exact_max_targets=13, robot=ROBOT, progress=False
    )
    bad, good = df.iloc[0], df.iloc[1]
    assert bad.method == "exact" and "InputError" in bad.note and "exact" in bad.note
    assert np.isnan(bad.cspace_cost) and pd.isna(bad.solved) and pd.isna(bad.failures)
    assert good.method == "robotsp" and good.note == "" and np.isfinite(good.cspace_cost)
    assert np.isnan(good.gap)


def _half(x):
    if x == 3:
        raise RuntimeError("three is bad")
    return [{"x": x, "y": x / 2}, {"x": x, "y": -x / 2}]


def test_run_cases_keeps_case_order_and_records_errors():
    """Rows come back in case order (lists of rows flattened); a raising case is a row with its note."""
    df = ex.run_cases(_half, [{"x": k} for k in range(5)], progress=False)
    assert df.x.tolist() == [0, 0, 1, 1, 2, 2, 3, 4, 4]
    row = df[df.x == 3].iloc[0]
    assert np.isnan(row.y) and row.note == "RuntimeError: three is bad"


def test_two_jobs_give_the_serial_results(tsp, discretization):
    """Two joblib workers reproduce the serial sweep's deterministic columns, in the same row order."""
    par = {
        "tsp_solvers": ex.tsp_benchmark(SIZES, TSP_SOLVERS, paper_positions=True, n_jobs=2, progress=False),
        "discretization": ex.discretization_benchmark(SIZES, (1, 4), n_jobs=2, robot=ROBOT, progress=False),
    }
    for name, ser in (("tsp_solvers", tsp), ("discretization", discretization)):
        cols = DETERMINISTIC[name]
        pd.testing.assert_frame_equal(par[name][cols], ser[cols])


def test_dask_cluster_gives_the_serial_results(tsp):
    """The same cases on a local dask cluster, by Client and by address, give the same rows (the robot's
    sweeps in worker processes are the joblib test's)."""
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        by_client = ex.tsp_benchmark(
            SIZES, TSP_SOLVERS, paper_positions=True, scheduler=client, progress=False
        )
        by_address = ex.tsp_benchmark(
            SIZES, TSP_SOLVERS, paper_positions=True, scheduler=cluster.scheduler_address, progress=False
        )
    cols = DETERMINISTIC["tsp_solvers"]
    pd.testing.assert_frame_equal(by_client[cols], tsp[cols])
    pd.testing.assert_frame_equal(by_address[cols], tsp[cols])


def test_save_load_round_trip(tmp_path, comparison):
    """A saved result reads back equal, dtypes, NaNs and empty notes included."""
    df = comparison.copy()
    df.loc[0, ["cspace_cost", "solved", "failures"]] = [np.nan, pd.NA, pd.NA]
    df.loc[0, "note"] = "something, with a comma"
    path = results.save_results(df, "comparison", tmp_path / "res")
    assert path == tmp_path / "res" / "comparison.csv" and path.is_file()
    pd.testing.assert_frame_equal(results.load_results("comparison", tmp_path / "res"), df)


def test_relative_results_dirs_are_under_the_project_root(tmp_path, monkeypatch, tsp):
    """Relative result folders resolve under the project root found above the working directory (a folder
    with notebooks/ and data/), so a notebook run from notebooks/ writes where one run from the root does;
    None is data/results; outside any project it is an InputError."""
    (tmp_path / "notebooks").mkdir()
    (tmp_path / "data").mkdir()
    monkeypatch.chdir(tmp_path / "notebooks")
    assert results.resolve_dir("out/x") == tmp_path / "out" / "x" and not (tmp_path / "out").exists()
    assert results.save_results(tsp, "tsp_solvers") == tmp_path / "data" / "results" / "tsp_solvers.csv"
    pd.testing.assert_frame_equal(results.load_results("tsp_solvers"), tsp)
    with pytest.raises(InputError, match="no results"):
        results.load_results("missing")
    monkeypatch.chdir(tmp_path.parent)
    with pytest.raises(InputError, match="no robotsp project"):
        results.resolve_dir("out")


@pytest.mark.parametrize(
    "call, param",
    [
        (lambda: ex.tsp_benchmark((5,), ("exact", "nope")), "solvers"),
        (lambda: ex.tsp_benchmark((5, 246)), "sizes"),
        (lambda: ex.tsp_benchmark((0,)), "sizes"),
        (lambda: ex.tsp_benchmark((5,), time_limit=-1), "time_limit"),
        (lambda: ex.metric_benchmark((5,), ("euclidean", "manhattan")), "metrics"),
        (lambda: ex.metric_benchmark((5,), plan_time=0), "plan_time"),
        (lambda: ex.discretization_benchmark((5,), (4, 0)), "divisors"),
        (lambda: ex.discretization_benchmark((5.5,)), "sizes"),
        (lambda: ex.comparison_benchmark((5,), ("robotsp", "glkh")), "methods"),
        (lambda: ex.comparison_benchmark((5,), gtsp_time_limit=0), "gtsp_time_limit"),
        (lambda: ex.comparison_benchmark((5,), exact_max_targets=-1), "exact_max_targets"),
        (lambda: ex.comparison_benchmark((5,), lkh_efforts=("fast",)), "lkh_efforts"),
        (lambda: ex.tsp_benchmark((5,), n_jobs=0), "n_jobs"),
        (lambda: ex.metric_benchmark((5,), n_jobs=1.5), "n_jobs"),
        (lambda: ex.discretization_benchmark((5,), n_jobs=0), "n_jobs"),
        (lambda: ex.comparison_benchmark((5,), n_jobs=0), "n_jobs"),
        (lambda: ex.seed_benchmark((5,), ()), "seeds"),
        (lambda: ex.seed_benchmark((5,), (0, -1)), "seed"),
        (lambda: ex.seed_benchmark((5,), plan_time=-1), "plan_time"),
        (lambda: ex.paper_step3_benchmark((5,), seeds=()), "seeds"),
        (lambda: ex.paper_step3_benchmark((5,), ("linear", "l1")), "metrics"),
        (lambda: ex.paper_step3_benchmark((5,), divisors=(0,)), "divisors"),
        (lambda: ex.paper_step3_benchmark((5,), plan_time=1.0), "plan_time"),
        (lambda: ex.metric_benchmark((5,), robot="r2d2"), "r2d2"),
        (lambda: ex.anytime_benchmark((5,), robot="r2d2"), "r2d2"),
        (lambda: ex.discretization_benchmark((5,), n_job=2), "n_job"),
        (lambda: ex.tsp_benchmark((5,), plan_time=1.0), "plan_time"),
        (lambda: results.save_results(pd.DataFrame(), "../x"), "name"),
    ],
)
def test_bad_arguments_are_refused_before_any_work(monkeypatch, call, param):
    """Unknown names, out-of-range sizes and bad limits raise InputError naming the parameter, without
    running a single case."""

    def no_work(*a, **k):
        raise AssertionError("a case ran before the arguments were checked")

    monkeypatch.setattr(ex, "run_cases", no_work)
    monkeypatch.setattr(ex, "_guarded", no_work)
    with pytest.raises(InputError, match=param):
        call()


def test_without_a_time_limit_the_gtsp_rows_are_work_limited_only():
    """No gtsp_time_limit: no time-limited GTSP row; PyVRP runs once per iteration budget, labelled with
    it, and answers no better than exact."""
    kw = dict(gtsp_time_limit=None, lkh_trials=(5,), pyvrp_iterations=(40, 80), robot=ROBOT, progress=False)
    df = ex.comparison_benchmark((5,), ("gtsp_lkh", "gtsp_pyvrp", "exact"), **kw)
    assert df.method.tolist() == ["gtsp_lkh5", "gtsp_pyvrp40", "gtsp_pyvrp80", "exact"]
    assert df.solved.all() and (df.gap > -1e-9).all()


_STARTED: list = []


def _record(n, divisor=1):
    _STARTED.append((n, divisor))
    return {"n": n, "divisor": divisor}


def test_run_cases_starts_the_largest_cases_first():
    """Cases start in decreasing n × divisor (the long ones first, so none is left alone at the end); the
    rows still come back in case order."""
    _STARTED.clear()
    cases = [{"n": n, "divisor": d} for n, d in ((5, 1), (50, 1), (5, 12), (20, 2))]
    df = ex.run_cases(_record, cases, progress=False)
    assert _STARTED == [(5, 12), (50, 1), (20, 2), (5, 1)]
    assert list(zip(df.n, df.divisor)) == [(c["n"], c["divisor"]) for c in cases]


def test_the_papers_step3_sweep_follows_its_columns_and_shares_what_no_seed_changes():
    """RoboTSP's Steps 1–2, then the paper's Step 3 per planner seed: the table's columns, one row per seed,
    the same configurations (C-space cost) for every seed, and the same time for every seed wherever no leg
    went around an obstacle (nothing random is left)."""
    df = ex.paper_step3_benchmark((5, 8), ("max_joint_diff",), (4,), seeds=(0, 1), robot=ROBOT, tsp=TSP,
                                  progress=False)  # fmt: skip
    assert list(df.columns) == list(results.COLUMNS["paper_step3"])
    assert df.seed.tolist() == [0, 1, 0, 1] and (df.step_label == "π/4").all() and (df.note == "").all()
    for _, g in df.groupby("n"):
        assert g.cspace_cost.nunique() == 1 and np.isfinite(g.execution_time).all()
        assert ((g.around_time >= 0) & (g.around_time < g.execution_time)).all()
        if (g.around == 0).all():
            assert g.execution_time.nunique() == 1
