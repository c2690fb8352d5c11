"""The reproduction report judges every number of the paper's file: our tables equal to the paper's are
within every tolerance, a count 2 % off or a run that failed where the paper's did not is flagged with a
reason, and the Markdown lists every number."""

import numpy as np
import pandas as pd
import pytest

from robotsp import paper, reproduction


def _ours_equal_to_the_paper() -> reproduction.Ours:
    tsp = paper.tsp_solvers().assign(gap=lambda d: d["optimality_gap"] / 100)
    disc = paper.discretization().assign(
        num_configurations=lambda d: d["num_configurations"] - paper.HOME_NODES
    )
    cmp = paper.comparison()
    cmp["method"] = cmp["method"].map(reproduction.OUR_METHOD)
    return reproduction.Ours(tsp, paper.metrics(), disc, cmp)


def test_the_paper_against_itself_is_within_everywhere():
    """Every judged cell is within when ours are the paper's own numbers; every number appears once."""
    df = reproduction.rows(_ours_equal_to_the_paper())
    judged = df[df["within"] != ""]
    assert len(judged) > 100 and (judged["within"] == "yes").all()
    assert len(df) == 6 * 3 * 3 + 6 * 3 * 2 + 36 * 3 + 6 * 5 * 3
    assert (df["why"] == "").all()


def test_a_count_two_percent_off_is_flagged_with_a_reason():
    """One configuration count 2 % high: that cell alone is outside ±1 %, and says why."""
    ours = _ours_equal_to_the_paper()
    d = ours.discretization.copy()
    k = d.index[(d["n"] == 100) & (d["step_label"] == "π/4")][0]
    d.loc[k, "num_configurations"] = round((d.loc[k, "num_configurations"] + paper.HOME_NODES) * 1.02)
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, ours.metrics, d, ours.comparison))
    bad = df[df["within"] == "no"]
    assert len(bad) == 1
    row = bad.iloc[0]
    assert (row.study, row.quantity, row.variant, row.n) == (
        "discretization",
        "num_configurations",
        "π/4",
        100,
    )
    assert row.difference == pytest.approx(0.02, abs=1e-3) and row.why


def test_failing_where_the_paper_did_not_is_outside():
    """TSP in C-space failing at 245 holes (inf), where the paper's ran, is flagged; at 200, where the paper's
    failed too, it is within."""
    ours = _ours_equal_to_the_paper()
    c = ours.comparison.copy()
    c.loc[(c["method"] == "tsp_cspace") & (c["n"] == 245), "execution_time"] = np.inf
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, ours.metrics, ours.discretization, c))
    ex = df[(df["quantity"] == "execution_time") & (df["variant"] == "tsp_cspace")].set_index("n")["within"]
    assert ex[245] == "no" and ex[200] == "yes"


def test_markdown_has_every_number_and_the_summary():
    """The Markdown has a summary table and one row per number of the paper's file."""
    df = reproduction.rows(_ours_equal_to_the_paper())
    md = reproduction.markdown(df, "Made at commit `x`.")
    assert "## Summary" in md and "Made at commit `x`." in md
    assert md.count("\n| ") >= len(df)
    assert isinstance(reproduction.summary(df), pd.DataFrame)


def test_the_notebook_writes_the_report_from_result_tables(tmp_path):
    """notebooks/07_reproduction (told not to run the paper's Step 3: its committed table is read where there
    is one) reads the studies' tables and writes reproduction.csv (every number), reproduction.md with its
    sidecar, and the overview figure."""
    import shutil

    papermill = pytest.importorskip("papermill")
    from robotsp.paths import project_root

    root = project_root()
    results, figures = tmp_path / "results", tmp_path / "figures"
    results.mkdir()
    for name in ("tsp_solvers", "metrics", "discretization", "comparison", "paper_step3"):
        if name != "paper_step3" or (root / "data" / "results" / f"{name}.csv").is_file():
            shutil.copy(root / "data" / "results" / f"{name}.csv", results)
    papermill.execute_notebook(
        str(root / "notebooks" / "07_reproduction.ipynb"),
        str(tmp_path / "out.ipynb"),
        kernel_name="python3",
        parameters={"results_dir": str(results), "figures_dir": str(figures), "run": False},
        cwd=str(root),
        progress_bar=False,
    )
    table = pd.read_csv(results / "reproduction.csv")
    assert len(table) == len(reproduction.rows(reproduction.load_ours(results)))
    assert len(table) >= len(reproduction.rows(_ours_equal_to_the_paper()))
    md = (figures / "reproduction.md").read_text(encoding="utf-8")
    assert md.startswith("# Reproduction report") and (figures / "reproduction.json").is_file()
    assert (figures / "reproduction.png").stat().st_size > 1000


def test_a_cspace_cost_outside_names_how_far_each_is_above_its_best_tour():
    """RoboTSP's C-space cost 20 % above the paper's at 25 holes: the reason states ours against the best tour
    of our table (hand-computed: 1.2 × 13.7087 / 11.0 − 1 = +50 %) and the paper's against its GLKH's
    (13.7087 / 10.7488 − 1 = +28 %); the paper's three metric runs are quoted for an execution time."""
    ours = _ours_equal_to_the_paper()
    cmp = ours.comparison.copy()
    at25 = cmp["n"] == 25
    cmp.loc[at25 & (cmp["method"] == "robotsp"), "cspace_cost"] *= 1.2
    cmp.loc[at25 & (cmp["method"] != "robotsp"), "cspace_cost"] = 11.0
    cmp.loc[at25 & (cmp["method"] == "robotsp"), "execution_time"] *= 1.5
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, ours.metrics, ours.discretization, cmp))
    bad = df[(df["within"] == "no") & (df["study"] == "comparison")].set_index("quantity")["why"]
    assert "+50% above the best tour we found at 25 holes (11.00)" in bad["cspace_cost"]
    assert "the paper's +28% above its best (10.75)" in bad["cspace_cost"]
    assert "euclidean 20.1 s" in bad["execution_time"] and "max_joint_diff 19.7 s" in bad["execution_time"]


def test_robotsps_execution_time_is_the_median_of_its_planner_seeds_and_says_so():
    """With RoboTSP run once per planner seed at 50 holes, the comparison's execution time there is their
    median (hand-computed: the middle of five), judged as such and stated in the row; other sizes keep the
    comparison's own value and say nothing."""
    ours = _ours_equal_to_the_paper()
    theirs = paper.value("comparison", 50, "robotsp", "execution_time")
    c = ours.comparison.copy()
    c.loc[(c["method"] == "robotsp") & (c["n"] == 50), "execution_time"] = theirs * 0.5  # seed 0 alone: out
    times = [theirs * f for f in (0.5, 0.97, 1.02, 1.3, np.nan)]  # a failed seed counts as infinite
    seeds = pd.DataFrame({"n": 50, "seed": range(5), "execution_time": times})
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, ours.metrics, ours.discretization, c, seeds))
    ex = df[(df["quantity"] == "execution_time") & (df["variant"] == "robotsp")].set_index("n")
    assert ex.loc[50, "ours"] == pytest.approx(theirs * 1.02) and ex.loc[50, "within"] == "yes"
    assert ex.loc[50, "why"].startswith("ours: the median of 5 planner seeds")
    assert (ex.drop(index=50)["why"] == "").all() and (ex.drop(index=50)["within"] == "yes").all()
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, ours.metrics, ours.discretization, c))
    assert (
        df[(df["quantity"] == "execution_time") & (df["variant"] == "robotsp") & (df["n"] == 50)].iloc[0][
            "within"
        ]
        == "no"
    )


def test_an_execution_time_outside_cites_the_same_configurations_and_both_metric_spreads():
    """Our max_joint_diff run at 50 holes 30 % slower: its reason gives Step 3 on the same configurations
    (the first size where our C-space cost is the paper's: 25 holes, 13.7087, both 19.7 s) and the three
    metrics' times at 50 holes, the paper's and ours (hand-computed: 36.1 · 1.3 = 47.0 s; 47.0 / 28.4 − 1 =
    65 % apart). With our C-space costs 0.1 % off everywhere, the first clause goes: no configurations are
    the same."""
    ours = _ours_equal_to_the_paper()
    m = ours.metrics.copy()
    m.loc[(m["n"] == 50) & (m["metric"] == "max_joint_diff"), "execution_time"] *= 1.3
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, m, ours.discretization, ours.comparison))
    (why,) = df[df["within"] == "no"]["why"]
    same = "on the same configurations (RoboTSP at 25 holes, C-space cost 13.7087 in both) ours takes 19.7 s"
    assert f"{same}, the paper's 19.7 s (+0.0%)" in why
    theirs = "euclidean 28.4 s, max_joint_diff 36.1 s, linear 36.1 s (27% apart)"
    assert f"{theirs}, ours 28.4, 47.0, 36.1 s (65% apart)" in why
    c = ours.comparison.copy()
    c["cspace_cost"] *= 1.001
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, m, ours.discretization, c))
    (why,) = df[(df["within"] == "no") & (df["study"] == "metric")]["why"]
    assert "same configurations" not in why and "(65% apart)" in why


def _with_legs(ours: reproduction.Ours, execution_time: float, rrt_time: float) -> reproduction.Ours:
    """``ours`` with no leg around an obstacle anywhere, but our max_joint_diff run at 50 holes taking
    ``execution_time``, ``rrt_time`` of it on 3 legs around an obstacle."""
    m = ours.metrics.assign(rrt_legs=0, rrt_time=0.0)
    k = (m["n"] == 50) & (m["metric"] == "max_joint_diff")
    m.loc[k, ["execution_time", "rrt_legs", "rrt_time"]] = execution_time, 3, rrt_time
    d, c = (t.assign(rrt_legs=0, rrt_time=0.0) for t in (ours.discretization, ours.comparison))
    return reproduction.Ours(ours.tsp_solvers, m, d, c)


def test_an_execution_time_outside_says_how_much_the_paper_leaves_for_its_planned_legs():
    """Our max_joint_diff run at 50 holes takes 30.0 s, 6.0 s of it on 3 legs around an obstacle: the reason
    splits it (24.0 s straight) and gives what the paper's 36.1 s leaves for its planned legs (hand-computed:
    36.13 − 24.0 = 12.1 s). With our straight legs alone over the paper's total (41.0 − 1.0 = 40.0 > 36.1) it
    says the configurations differ instead."""
    ours = _ours_equal_to_the_paper()

    def why(execution_time, rrt_time):
        df = reproduction.rows(_with_legs(ours, execution_time, rrt_time))
        (reason,) = df[df["within"] == "no"]["why"]
        return reason

    reason = why(30.0, 6.0)
    assert reason.startswith("30.0 s vs 36.1 s (-17.0%): ours spends 24.0 s on straight legs and 6.0 s on 3 ")
    assert (
        "the paper's total leaves 12.1 s beyond our straight legs for the legs it had to plan (6.0 s"
        in reason
    )
    assert "below our straight legs alone" not in reason
    reason = why(41.0, 1.0)
    assert "ours spends 40.0 s on straight legs and 1.0 s on 3 around an obstacle" in reason
    assert "below our straight legs alone, so its configurations differ" in reason and "leaves" not in reason


def test_the_step3_split_has_every_finite_execution_time_and_the_report_its_section():
    """The split has one row per finite execution time of the paper's RoboTSP runs (18 metric, 35
    discretisation, 6 comparison); where ours equal the paper's with every leg straight, beyond is 0; our
    one run outside gets its hand-computed split, and the report's section lists it alone and sums up."""
    ours = _with_legs(_ours_equal_to_the_paper(), 30.0, 6.0)
    split = reproduction.step3_split(ours)
    assert len(split) == 18 + 35 + 6 and list(split.columns) == reproduction.SPLIT_COLUMNS
    k = (split["study"] == "metric") & (split["variant"] == "max_joint_diff") & (split["n"] == 50)
    row = split[k].iloc[0]
    theirs = paper.value("metrics", 50, "max_joint_diff", "execution_time")
    assert (row.straight, row.rrt_legs, row.rrt_time) == (24.0, 3, 6.0) and row.beyond == theirs - 24.0
    assert (split[~k]["beyond"] == 0).all() and (split[~k]["straight"] == split[~k]["paper"]).all()
    md = reproduction.markdown(reproduction.rows(ours), split=split)
    section = md[md.index("## Step 3 split") :]
    assert "| metric | max_joint_diff | 50 | 36.1 | 30.0 | 24.0 | 3 | 6.0 | 12.1 |" in section
    assert section.count("\n| metric |") + section.count("\n| discretization |") == 1
    assert (
        "outside their tolerance, ours is faster in 1: there the paper's total leaves 12.1–12.1 s" in section
    )
    assert "In the 58 within, beyond is 0.0–0.0 s (median 0.0)" in section
    assert "## Step 3 split" not in reproduction.markdown(reproduction.rows(ours))


def test_a_glkh_row_not_run_says_up_to_which_size_lkh_ran_and_what_it_took():
    """Without our GLKH rows above 50 holes, each of the paper's numbers there says why ours is missing: the
    largest size LKH ran at, our CPU times up to it (here the paper's own) and the paper's at that size."""
    ours = _ours_equal_to_the_paper()
    c = ours.comparison
    c = c[~(c["method"].str.startswith("gtsp_lkh") & (c["n"] > 50))]
    df = reproduction.rows(reproduction.Ours(ours.tsp_solvers, ours.metrics, ours.discretization, c))
    missing = df[df["variant"].str.startswith("gtsp_glkh") & (df["n"] > 50)]
    assert len(missing) == 3 * 3 * 4 and missing["ours"].isna().all()
    row = missing[(missing["variant"] == "gtsp_glkh100") & (missing["n"] == 100)].iloc[0]
    assert row.why == (
        "not run: LKH with 100 trials runs up to 50 holes in `make figures` (04_comparison's "
        "lkh_trials_max_targets), within its 30-minute budget (ours took 46 s at 25, 175 s at 50); the "
        "paper's took 453 s at 100 holes"
    )
    assert (df[~df.index.isin(missing.index)]["why"] == "").all()


def test_the_figure_bands_each_panel_by_its_numeric_tolerance_and_names_it():
    """One panel per judged quantity; its band and legend give the stated tolerance (a failure-judged
    variant, TSP in C-space's execution time, adds no band of its own)."""
    import matplotlib

    matplotlib.use("Agg")
    fig = reproduction.figure(reproduction.rows(_ours_equal_to_the_paper()))
    legends = {ax.get_title(): [t.get_text() for t in ax.get_legend().get_texts()] for ax in fig.axes}
    assert legends["tsp: cost"][0] == "equal (±1e-06)"
    assert legends["comparison: execution_time"][:3] == ["±10%", "tsp_cspace", "robotsp"]
    bands = {ax.get_title(): [p.get_height() for p in ax.patches] for ax in fig.axes}
    assert bands["comparison: execution_time"] == [pytest.approx(20.0)]
    assert bands["discretization: num_configurations"] == [pytest.approx(2.0)]


def _paper_step3_table(factors=(0.9, 0.97, 1.0, 1.02, 1.2)) -> pd.DataFrame:
    """Five planner seeds of RoboTSP with the paper's Step 3 for every metric at π/4 and every step with
    max_joint_diff, each the paper's own number times a factor (the metric study's where both have one)."""
    m, d = paper.metrics(), paper.discretization()
    cells = [(r.metric, "π/4", r.n, r.execution_time) for r in m.itertuples()]
    cells += [("max_joint_diff", r.step_label, r.n, r.execution_time) for r in d.itertuples()
              if r.step_label != "π/4"]  # fmt: skip
    return pd.DataFrame(
        [
            {"n": n, "metric": metric, "step_label": step, "seed": k, "execution_time": t * f}
            for metric, step, n, t in cells
            for k, f in enumerate(factors)
        ]  # fmt: skip
    )


def test_with_the_papers_step3_run_its_median_is_judged_and_our_own_step3_is_shown_beside_it():
    """With RoboTSP run under the paper's Step 3 (five seeds, the middle one the paper's own number), every
    metric-study execution time is judged on their median (within, stated as such), and our own Step 3's
    time follows as a row compared, not judged; one row more per RoboTSP execution time of the paper's
    (18 metric, 36 discretisation, 6 comparison)."""
    base = _ours_equal_to_the_paper()
    ours = reproduction.Ours(base.tsp_solvers, base.metrics, base.discretization, base.comparison,
                             paper_step3=_paper_step3_table())  # fmt: skip
    df = reproduction.rows(ours)
    assert len(df) == len(reproduction.rows(base)) + 18 + 36 + 6
    judged = df[(df["study"] == "metric") & (df["quantity"] == "execution_time")]
    assert (judged["within"] == "yes").all() and len(judged) == 18
    assert judged["why"].str.startswith("ours: RoboTSP with the paper's Step 3").all()
    assert judged["why"].str.contains("the median of 5 planner seeds").all()
    own = df[df["quantity"] == reproduction.OUR_STEP3]
    assert len(own) == 60 and (own["within"] == "").all() and own["why"].str.contains("own Step 3").all()
    m = base.metrics
    assert own[own["study"] == "metric"]["ours"].tolist() == pytest.approx(m["execution_time"].tolist())


def test_a_papers_step3_median_outside_says_where_the_papers_run_falls_among_our_seeds():
    """Seeds at 0.5, 0.6, 0.7, 0.8 and a failed one (infinite) times the paper's number: the median is 0.7 of
    it (hand-computed: the middle of five, inf the largest), outside ±10 %, and the paper's run lies above all
    five; the note counts the failed seed."""
    base = _ours_equal_to_the_paper()
    table = _paper_step3_table((0.5, 0.6, 0.7, 0.8, np.inf))
    ours = reproduction.Ours(base.tsp_solvers, base.metrics, base.discretization, base.comparison,
                             paper_step3=table)  # fmt: skip
    df = reproduction.rows(ours)
    row = df[(df["study"] == "metric") & (df["quantity"] == "execution_time") & (df["n"] == 50)
             & (df["variant"] == "euclidean")].iloc[0]  # fmt: skip
    theirs = paper.value("metrics", 50, "euclidean", "execution_time")
    assert row["ours"] == pytest.approx(0.7 * theirs) and row["within"] == "no"
    assert "1 with a leg BiRRT did not find, counted as infinite" in row["why"]
    assert f"the paper's run lies above all 5 of our planner seeds ({0.8 * theirs:.1f} s" in row["why"]


def test_a_failed_paper_run_beside_a_finite_median_counts_our_failed_seeds():
    """The paper's π run at 150 holes failed (inf in its file); with one of our five seeds failing there too,
    the median is finite: outside, and the reason counts the failed seed."""
    base = _ours_equal_to_the_paper()
    table = _paper_step3_table()
    at = (table["step_label"] == "π") & (table["n"] == 150)
    table.loc[at, "execution_time"] = [60.0, 61.0, np.inf, 62.0, 63.0]
    ours = reproduction.Ours(base.tsp_solvers, base.metrics, base.discretization, base.comparison,
                             paper_step3=table)  # fmt: skip
    df = reproduction.rows(ours)
    (row,) = df[(df["quantity"] == "execution_time") & (df["variant"] == "π") & (df["n"] == 150)].itertuples()
    assert not np.isfinite(row.paper) and row.ours == 62.0 and row.within == "no"
    assert "the paper's run failed at 150 holes; under the same Step 3 1 of our 5 planner seeds" in row.why


def test_robotsps_cspace_cost_is_judged_on_step_2s_as_the_papers_is():
    """The paper's C-space cost is its Step 2's; ours in the comparison table comes after our own Step 3,
    which may re-choose configurations. With the paper's Step 3 table holding Step 2's cost (the paper's own
    at 50 holes times 1.02, at its other sizes times 1.2), the judged value is that: within at 50 (+2 %),
    outside elsewhere, and the comparison table's own (the paper's exact number) is named in the note."""
    base = _ours_equal_to_the_paper()
    table = _paper_step3_table()
    cost = {r.n: r.cspace_cost for r in paper.comparison().itertuples() if r.method == "robotsp"}
    table["cspace_cost"] = [cost[n] * (1.02 if n == 50 else 1.2) for n in table["n"]]
    ours = reproduction.Ours(base.tsp_solvers, base.metrics, base.discretization, base.comparison,
                             paper_step3=table)  # fmt: skip
    df = reproduction.rows(ours)
    rows = df[
        (df["study"] == "comparison") & (df["quantity"] == "cspace_cost") & (df["variant"] == "robotsp")
    ]
    assert len(rows) == 6
    at50 = rows[rows["n"] == 50].iloc[0]
    assert at50["ours"] == pytest.approx(1.02 * cost[50]) and at50["within"] == "yes"
    note = (
        f"ours: Step 2's cost, as the paper's (after our own Step 3's planner-aware changes: {cost[50]:.4g})"
    )
    assert at50["why"] == note
    assert (rows[rows["n"] != 50]["within"] == "no").all()
    assert (
        reproduction.rows(base)
        .query("quantity == 'cspace_cost' and variant == 'robotsp'")["within"]
        .eq("yes")
        .all()
    )  # without that table: the comparison table's, here the paper's own
