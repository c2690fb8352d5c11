"""Plots of the paper's figures from result tables shaped like experiments.* returns them."""

import matplotlib
import matplotlib.pyplot
import numpy as np
import pandas as pd
import pytest

matplotlib.use("Agg")

from robotsp import illustrations, paper, plots
from robotsp.errors import InputError

SIZES = (5, 8)
STEPS = (("π", 1), ("π/2", 2), ("π/4", 4))


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    matplotlib.pyplot.close("all")


def _rng():
    return np.random.default_rng(0)


@pytest.fixture
def tsp_df():
    rng = _rng()
    rows = [
        {
            "n": n,
            "solver": s,
            "cost": n * (1 + 0.1 * k) + rng.random(),
            "cpu_time": 10.0 ** (k - 3) * n,
            "optimal": s == "exact",
            "bound": np.nan,
        }
        for n in SIZES
        for k, s in enumerate(("exact", "two_opt", "rnn", "lkh"))
    ]
    df = pd.DataFrame(rows)
    exact = df[df.solver == "exact"].set_index("n")["cost"]
    return df.assign(gap=df["cost"] / df["n"].map(exact) - 1)


@pytest.fixture
def metric_df():
    rng = _rng()
    return pd.DataFrame(
        [
            {
                "n": n,
                "metric": m,
                "cpu_time": 0.01 * (k + 1) * n,
                "cspace_cost": rng.random() * n,
                "execution_time": 2.0 * n + k,
                "failures": 0,
                "num_configurations": 20 * n,
            }
            for n in SIZES
            for k, m in enumerate(("euclidean", "max_joint_diff", "linear"))
        ]
    )


@pytest.fixture
def disc_df():
    return pd.DataFrame(
        [
            {
                "n": n,
                "step_label": lbl,
                "step": np.pi / d,
                "num_configurations": 9 * d * n + 1,
                "cpu_time": 0.1 * d * n,
                "execution_time": 30.0 / d + n,
            }
            for n in SIZES
            for lbl, d in STEPS
        ]
    )


@pytest.fixture
def comp_df():
    rows = []
    for n in SIZES:
        for k, m in enumerate(("robotsp", "tsp_cspace", "gtsp_lkh", "gtsp_pyvrp", "exact")):
            rows.append(
                {
                    "n": n,
                    "method": m,
                    "cpu_time": 0.1 * (k + 1),
                    "cspace_cost": 10.0 + k - (m == "exact") * 5,
                    "execution_time": 20.0 + k,
                    "failures": 0,
                    "solved": True,
                    "stopped_by_limit": False,
                }
            )
    df = pd.DataFrame(rows)
    exact = df[df.method == "exact"].set_index("n")["cspace_cost"]
    return df.assign(gap=df["cspace_cost"] / df["n"].map(exact) - 1)


def _labels(ax):
    return [ln.get_label() for ln in ax.get_lines()]


def _paper_lines(ax):
    return [ln for ln in ax.get_lines() if paper.LABEL in ln.get_label()]


def test_tsp_solvers_draws_ours_and_paper_dashed_on_log_time_axis(tsp_df):
    """Fig. 3 has time (log), cost and gap panels; each solver has a solid line of ours and, where the paper
    gives it, a dashed paper line whose points are the paper's values."""
    fig = plots.tsp_solvers(tsp_df)
    a_t, a_c, a_g = fig.axes[:3]
    assert a_t.get_yscale() == "log"
    for name in ("exact", "2-opt", "RNN", "LKH"):
        assert name in _labels(a_t) and name in _labels(a_c)
    dashed = _paper_lines(a_c)
    assert len(dashed) == 3 and all(ln.get_linestyle() == "--" for ln in dashed)
    ex = next(ln for ln in dashed if ln.get_label().startswith("exact"))
    np.testing.assert_allclose(ex.get_ydata(), paper.tsp_solvers().query("solver == 'exact'")["cost"])
    ours = next(ln for ln in a_c.get_lines() if ln.get_label() == "2-opt")
    np.testing.assert_allclose(ours.get_ydata(), tsp_df.query("solver == 'two_opt'").sort_values("n")["cost"])
    assert "exact" not in _labels(a_g) and "2-opt" in _labels(a_g)  # exact's gap is zero by definition
    assert fig.legends and paper.LABEL in [t.get_text() for t in fig.legends[0].get_texts()]


def test_plots_omit_paper_lines_for_an_empty_reference(tsp_df, metric_df, comp_df):
    """An empty reference table draws only our lines (e.g. for a robot the paper did not use)."""
    for fn, df in ((plots.tsp_solvers, tsp_df), (plots.metrics, metric_df), (plots.comparison, comp_df)):
        fig = fn(df, reference=pd.DataFrame(columns=df.columns))
        assert all(not _paper_lines(ax) for ax in fig.axes)
        assert sum(len(ax.get_lines()) for ax in fig.axes) > 0


def test_metrics_has_time_log_and_execution_panels(metric_df):
    """Fig. 4: Step-2 CPU time on a log axis and execution time, three metrics each, ours and the paper's."""
    fig = plots.metrics(metric_df)
    a_t, a_e = fig.axes[:2]
    assert a_t.get_yscale() == "log" and a_e.get_yscale() == "linear"
    for ax in (a_t, a_e):
        assert {"Euclidean", "max joint diff.", "linear"} <= set(_labels(ax))
        assert len(_paper_lines(ax)) == 3
    ours = next(ln for ln in a_e.get_lines() if ln.get_label() == "linear")
    np.testing.assert_array_equal(ours.get_xdata(), SIZES)


def test_discretization_orders_steps_from_coarse_to_fine(disc_df):
    """Fig. 5 puts the step labels on the x axis from π to π/12 and draws ours at the largest n plus the
    paper's."""
    fig = plots.discretization(disc_df)
    a_t, a_e = fig.axes[:2]
    assert a_t.get_yscale() == "log"
    ticks = [t.get_text() for t in a_t.get_xticklabels()]
    assert ticks == [s for s in plots.STEP_LABELS]  # ours (π, π/2, π/4) ∪ the paper's six
    ours = [ln for ln in a_e.get_lines() if ln.get_label().startswith(plots.ours_label(disc_df))]
    assert len(ours) == 1 and "8 holes" in ours[0].get_label()
    want = disc_df.query("n == 8").assign(
        x=lambda d: d.step_label.map({s: i for i, s in enumerate(plots.STEP_LABELS)})
    )
    np.testing.assert_allclose(ours[0].get_xdata(), want.sort_values("x")["x"])
    np.testing.assert_allclose(ours[0].get_ydata(), want.sort_values("x")["execution_time"])
    assert len(_paper_lines(a_e)) == 1
    with pytest.raises(InputError, match="n = 99"):
        plots.discretization(disc_df, n=99)


def test_comparison_has_four_panels_and_paper_glkh(comp_df):
    """Fig. 6: CPU time (log), execution time, C-space cost and gap in a 2 × 2 grid; our five methods; the
    paper's five rows (RoboTSP, TSP in C-space, GLKH with 100, 500 and 1000 trials, each with its CPU time);
    exact has no gap line."""
    fig = plots.comparison(comp_df)
    a_t, a_e, a_c, a_g = fig.axes[:4]
    assert a_t.get_yscale() == "log"
    assert {"RoboTSP", "TSP in C-space", "GTSP (LKH)", "GTSP (PyVRP)", "exact"} <= set(_labels(a_c))
    assert len(_paper_lines(a_c)) == 5 and len(_paper_lines(a_t)) == 5
    bars = {c.get_label(): [b.get_height() for b in c] for c in a_g.containers}
    assert "exact" not in bars and a_g.get_yscale() == "symlog"
    ours = comp_df.query("method == 'robotsp' and gap == gap")["gap"]
    np.testing.assert_allclose(bars["RoboTSP"], 100 * ours)
    width, height = fig.get_size_inches()
    assert width < 10 and height > 5  # two rows: readable at the README's width


def test_configuration_table_latex_is_booktabs_with_ours_and_paper():
    """Table I: rows are steps π…, columns sizes; LaTeX uses booktabs rules and shows ours with the paper's in
    parentheses where the paper has that cell."""
    df = pd.DataFrame(
        [
            {"n": n, "step_label": lbl, "step": np.pi / d, "num_configurations": 100 * d + n}
            for n in (25, 7)
            for lbl, d in STEPS
        ]
    )
    pivot, latex = plots.configuration_table(df)
    assert list(pivot.index) == ["π", "π/2", "π/4"] and list(pivot.columns) == [7, 25]
    assert pivot.loc["π/4", 25] == 425
    for rule in (r"\toprule", r"\midrule", r"\bottomrule"):
        assert rule in latex
    # 7 holes: ours only (the paper has no such column); 25 holes: ours (paper)
    assert r"$\pi$ & 107 & 125 (235) \\" in latex
    assert r"$\pi/4$ & 407 & 425 (623) \\" in latex


def test_configuration_table_rejects_missing_column():
    """A table without num_configurations is an InputError naming the column."""
    with pytest.raises(InputError, match="num_configurations"):
        plots.configuration_table(pd.DataFrame({"n": [5], "step_label": ["π"]}))


def test_task_space_tour_draws_every_leg_home_to_home():
    """Fig. 2: one coloured segment per leg (n+1 for n holes), coloured by visit order, home starred."""
    pts = np.array([[0, 0, 0], [0, 1, 1], [0, 2, 1], [0, 2, 2], [0, 0, 0]], float)
    tour = pd.DataFrame(
        {"visit": range(5), "target": [-1, 3, 1, 2, -1], "x": pts[:, 0], "y": pts[:, 1], "z": pts[:, 2]}
    )
    fig = illustrations.task_space_tour(tour.iloc[::-1], holes=np.vstack([pts[1:4], [[0, 3, 3]]]))
    ax = fig.axes[0]
    lc = [c for c in ax.collections if c.get_label() == "tour"][0]
    segs = lc.get_segments()
    assert len(segs) == 4
    np.testing.assert_allclose(segs[0], [[0, 0], [1, 1]])  # sorted by visit, y–z plane
    np.testing.assert_allclose(lc.get_array(), np.arange(4))
    assert ax.get_xlabel().startswith("y") and ax.get_ylabel().startswith("z")


def test_configuration_graph_draws_all_edges_and_the_chosen_path():
    """Fig. 7: every edge between consecutive columns (home, layers, home) is drawn faint and the
    highlighted path passes through the chosen node of each layer."""
    sizes = (3, 2, 4)
    graph = pd.concat(
        [
            pd.DataFrame({"layer": k, "target": 10 + k, "node": range(m), "chosen": np.arange(m) == (k % m)})
            for k, m in enumerate(sizes)
        ]
    )
    fig = illustrations.configuration_graph(graph)
    ax = fig.axes[0]
    faint = [c for c in ax.collections if c.get_label() == "edges"][0]
    assert len(faint.get_segments()) == 3 + 3 * 2 + 2 * 4 + 4
    path = [ln for ln in ax.get_lines() if "path" in ln.get_label()][0]
    np.testing.assert_allclose(path.get_xdata(), range(5))
    # node j of a layer of m nodes sits at j − (m − 1)/2
    np.testing.assert_allclose(path.get_ydata(), [0, 0 - 1, 1 - 0.5, 2 - 1.5, 0])
    bad = graph.assign(chosen=False)
    with pytest.raises(InputError, match="exactly one chosen"):
        illustrations.configuration_graph(bad)


def test_tour_and_graph_tables_from_a_real_solution():
    """The tables drawn in Fig. 2 and 7 come from a real solve: the tour starts and ends at home and visits
    each target once; each layer has exactly one chosen node, equal to the solution's configuration."""
    import robotsp

    tasks = robotsp.airbus_panel().first(4)
    problem = robotsp.make_problem(tasks, step_size=np.pi / 2)
    sol = robotsp.solve(tasks, problem=problem)
    tour = illustrations.tour_table(problem, sol)
    assert tour["target"].tolist() == [-1, *sol.order.tolist(), -1]
    np.testing.assert_allclose(tour.iloc[0][["x", "y", "z"]].to_numpy(float), problem.home_tool_position)
    graph = illustrations.graph_table(problem, sol)
    assert graph.groupby("layer")["chosen"].sum().tolist() == [1] * 4
    assert graph.groupby("layer").size().tolist() == [
        len(problem.layers.layer(int(np.flatnonzero(problem.layers.targets == t)[0]))) for t in sol.order
    ]
    q = graph[graph.chosen].sort_values("layer")[[f"q{j}" for j in range(1, 7)]].to_numpy()
    np.testing.assert_allclose(q, sol.configurations)
    assert len(illustrations.configuration_graph(graph).axes) == 1


def test_save_figure_writes_pdf_and_png(tmp_path, tsp_df):
    """save_figure writes name.pdf and name.png, both non-empty, into the given directory (created)."""
    out = tmp_path / "figs"
    paths = plots.save_figure(plots.tsp_solvers(tsp_df), "tsp_solvers", out)
    assert sorted(p.name for p in paths) == ["tsp_solvers.pdf", "tsp_solvers.png"]
    for p in paths:
        assert p.parent == out and p.stat().st_size > 1000
    assert paths[0].read_bytes()[:4] == b"%PDF" and paths[1].read_bytes()[:4] == b"\x89PNG"
    tex = plots.save_table(r"\toprule x \bottomrule", "t", out)
    assert tex.read_text().startswith(r"\toprule")
    with pytest.raises(InputError):
        plots.save_figure(plots.tsp_solvers(tsp_df), "a/b", out)


def _robots_df():
    rows = []
    for k, robot in enumerate(("denso_vs060", "ur5")):
        for d in (1, 2, 4):
            rows.append(
                {
                    "n": 245,
                    "robot": robot,
                    "step_label": paper.step_label(d),
                    "step": np.pi / d,
                    "num_configurations": 1000 * d + k,
                    "reachable": 245,
                    "cspace_cost": 20.0 + d + k,
                    "execution_time": 70.0 - d + k,
                    "cpu_time": 0.5 * d,
                    "failures": 0,
                    "note": "",
                }
            )
    return pd.DataFrame(rows)


def test_robots_figure_has_one_line_per_robot_plus_the_paper():
    """The robots figure draws each robot's values at its steps on three panels, plus the paper's VS060 line
    dashed on each."""
    df = _robots_df()
    fig = plots.robots(df)
    a_c, a_e, a_t = fig.axes[:3]
    mine = [ln for ln in a_c.get_lines() if ln.get_linestyle() == "-"]
    assert [ln.get_label() for ln in mine] == ["Denso VS060", "UR5"]
    np.testing.assert_allclose(mine[1].get_ydata(), [1001, 2001, 4001])
    assert all(len(_paper_lines(ax)) == 1 for ax in (a_c, a_e, a_t))


def test_robots_table_lists_every_robot_with_its_counts_and_pi_4_results():
    """The robots table has a row per robot: its configuration count at each step and, at π/4, its C-space
    cost, execution time and CPU time; the LaTeX is booktabs."""
    table, latex = plots.robots_table(_robots_df())
    assert list(table.index) == ["Denso VS060", "UR5"]
    assert table.loc["UR5", "π/2"] == 2001 and table.loc["Denso VS060", "execution_time"] == 66.0
    assert r"\toprule" in latex and "4001" in latex and "66.0" in latex


def test_anytime_figure_steps_through_each_methods_improvements():
    """The anytime figure has a panel per size and a step line per method through its (time, cost) points,
    on a log time axis."""
    df = pd.DataFrame([{"n": n, "robot": "ur5", "method": m, "time": t, "cost": c, "note": ""}
                       for n in (50, 245) for m, pts in (("robotsp_plus", [(0.1, 9.0), (1.0, 7.0)]),
                                                          ("gtsp_pyvrp", [(0.5, 12.0), (20.0, 8.0)]))
                       for t, c in pts])  # fmt: skip
    fig = plots.anytime(df)
    assert [ax.get_title() for ax in fig.axes[:2]] == ["50 holes", "245 holes"]
    ax = fig.axes[0]
    assert ax.get_xscale() == "log"
    lines = {ln.get_label(): ln for ln in ax.get_lines() if not ln.get_label().startswith("_")}
    assert set(lines) == {"RoboTSP+", "GTSP (PyVRP)"}
    np.testing.assert_allclose(lines["RoboTSP+"].get_ydata(), [9.0, 7.0])


def test_work_limited_variants_are_named_by_their_budget():
    """A work-limited row's label names its budget and takes its solver's colour; registry members keep
    their display names; an unknown label is shown as it is."""
    assert plots.display_name("gtsp_lkh100") == "GTSP (LKH, 100 trials)"
    assert plots.display_name("gtsp_glkh500") == "GTSP (GLKH, 500 trials)"
    assert plots.display_name("gtsp_pyvrp5000") == "GTSP (PyVRP, 5000 iterations)"
    assert plots.display_name("robotsp") == "RoboTSP"
    assert plots.display_name("robotsp7") == "robotsp7"
    assert plots._color("gtsp_pyvrp5000", 0) == plots.COLORS["gtsp_pyvrp"]


def test_planner_seeds_draws_each_seed_its_median_and_the_papers_runs():
    """One dot per seed and a median bar per size, at that median; the paper's RoboTSP run and its three
    metrics' runs where it has that size (50 holes), none for empty references."""
    times = [29.1, 29.6, 29.3, 40.0, 20.0, 20.4, 21.3, 20.2, 20.5, 20.1]
    df = pd.DataFrame({"n": [50] * 5 + [25] * 5, "seed": list(range(5)) * 2, "execution_time": times})
    (ax,) = plots.planner_seeds(df).axes
    lines = {line.get_label(): line for line in ax.get_lines()}
    medians = [line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == "-"]
    assert medians == [20.4, 29.3]  # hand-computed: the middle of each five, 25 holes first
    assert len(lines["ours, one per seed"].get_ydata()) == 5
    paper_run = paper.value("comparison", 50, "robotsp", "execution_time")
    assert any(
        np.isclose(line.get_ydata(), paper_run).any() for line in ax.get_lines() if line.get_marker() == "s"
    )
    assert sum(len(line.get_ydata()) for line in ax.get_lines() if line.get_marker() == "^") == 6
    (ax,) = plots.planner_seeds(df, pd.DataFrame(), pd.DataFrame()).axes
    assert not sum(len(line.get_ydata()) for line in ax.get_lines() if line.get_marker() in ("s", "^"))
    with pytest.raises(InputError, match="execution_time"):
        plots.planner_seeds(df.drop(columns="execution_time"))
