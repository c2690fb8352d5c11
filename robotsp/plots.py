"""The paper's figures and Table I redrawn from our result tables (experiments.*), with the paper's
published values (robotsp.paper) dashed beside ours; every plot reads a DataFrame so it can be redone
from the saved CSV without re-solving."""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .errors import InputError
from .methods import METHODS
from .metrics import METRICS
from .registry import display_names
from .results import FIGURES_DIR, gap, resolve_dir
from .tsp import TSP_SOLVERS

STEP_LABELS = ("π", "π/2", "π/3", "π/4", "π/6", "π/12")
# one colour per variant, shared by our line and the paper's (GLKH is the paper's GTSP solver)
COLORS = {
    "exact": "C5",
    "paper_two_opt": "C1",
    "two_opt": "C7",
    "rnn": "C2",
    "lkh": "C3",
    "euclidean": "C0",
    "max_joint_diff": "C1",
    "linear": "C2",
    "robotsp": "C0",
    "robotsp_plus": "C6",
    "tsp_cspace": "C1",
    "gtsp_lkh": "C2",
    "gtsp_glkh": "C2",
    "gtsp_lkh100": "C8",
    "gtsp_glkh100": "C8",
    "gtsp_lkh500": "C9",
    "gtsp_glkh500": "C9",
    "gtsp_lkh1000": "C2",
    "gtsp_glkh1000": "C2",
    "gtsp_pyvrp": "C4",
    "gtsp_lkh_low": "C8",
    "gtsp_lkh_high": "C9",
}
#: display names: the registries' members, and the experiments' solver variants
NAMES = {
    **display_names(TSP_SOLVERS, METRICS, METHODS),
    "gtsp_glkh": "GTSP (GLKH)",
    "gtsp_lkh_low": "GTSP (LKH, time limit, trials = clusters)",
    "gtsp_lkh_high": "GTSP (LKH, time limit, 10 runs)",
}
#: work-limited variants, <prefix><count>: their display name's pattern
BUDGETED = {
    "gtsp_lkh": "GTSP (LKH, {} trials)",
    "gtsp_glkh": "GTSP (GLKH, {} trials)",
    "gtsp_pyvrp": "GTSP (PyVRP, {} iterations)",
}


def display_name(key) -> str:
    """The name a figure shows for a variant: a registry member's, or a work-limited variant's."""
    key = str(key)
    if key in NAMES:
        return NAMES[key]
    m = re.fullmatch(r"([a-z_]+?)(\d+)", key)
    return BUDGETED[m[1]].format(m[2]) if m and m[1] in BUDGETED else key


MARKERS = "os^vDPX*"


def _need(df: pd.DataFrame, columns: Sequence[str], what: str) -> None:
    """InputError naming the first missing column of a results table."""
    if not isinstance(df, pd.DataFrame):
        raise InputError(f"{what}: expected a pandas DataFrame, got {type(df).__name__}")
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise InputError(f"{what}: results table lacks column(s) {missing}; has {list(df.columns)}")


def _reference(reference, loader: str) -> pd.DataFrame:
    """The paper's values: ``reference`` if given (an empty DataFrame draws none), else
    robotsp.paper.<loader>()."""
    if reference is not None:
        return reference
    from . import paper

    return getattr(paper, loader)()


def _paper_label() -> str:
    from .paper import LABEL

    return LABEL


#: the paper's values against the free-DoF step: dashed black, hollow squares
_PAPER_LINE = {"ls": "--", "color": "k", "marker": "s", "mfc": "none", "lw": 1.3}


def _color(key, i: int) -> str:
    """A variant's colour; an unlisted work-limited variant takes its solver's (as gtsp_pyvrp5000)."""
    key = str(key)
    return COLORS.get(key) or COLORS.get(key.rstrip("0123456789"), f"C{5 + i % 5}")


def _series(ax, df, key_col, x, y, *, paper: bool, order: Sequence, scale: float = 1.0) -> None:
    """One line per variant of ``order`` present in ``df``, sorted along x: ours solid with filled markers,
    the paper's dashed with hollow ones (labelled with paper.LABEL)."""
    label_paper = _paper_label()
    for i, key in enumerate(order):  # the index into the full order keeps colour and marker per variant
        d = df[df[key_col] == key].sort_values(x)
        if d.empty:
            continue
        xs, ys = d[x].to_numpy(float), d[y].to_numpy(float) * scale
        name, style = (
            display_name(key),
            dict(color=_color(key, i), marker=MARKERS[i % len(MARKERS)], ms=5),
        )
        if paper:
            ax.plot(xs, ys, ls="--", lw=1.3, mfc="none", alpha=0.8, label=f"{name} ({label_paper})", **style)
        else:
            ax.plot(xs, ys, ls="-", lw=1.8, label=name, **style)


def ours_label(df: pd.DataFrame) -> str:
    """ "ours, <robot>" for a results table with a robot column (the robots' display names), else "ours"."""
    from .robot_registry import ROBOTS

    if "robot" not in df or df["robot"].dropna().empty:
        return "ours"
    names = [
        ROBOTS.get(r).display_name if r in ROBOTS else str(r) for r in dict.fromkeys(df["robot"].dropna())
    ]
    return "ours, " + " / ".join(names)


def _legend(fig: Figure, keys: Sequence, with_paper: bool, extra: Sequence = (), ours: str = "ours") -> None:
    """One legend below the panels: a colour per variant, then line style = ours (solid) vs the paper's
    (dashed)."""
    handles = [
        Line2D([], [], color=_color(k, i), lw=2, marker=MARKERS[i % len(MARKERS)], label=display_name(k))
        for i, k in enumerate(keys)
    ]
    handles.append(Line2D([], [], color="k", ls="-", lw=1.8, label=ours))
    if with_paper:
        handles.append(Line2D([], [], color="k", ls="--", lw=1.3, label=_paper_label()))
    handles.extend(extra)
    fig.legend(
        handles=handles, fontsize=8, loc="outside lower center", ncol=min(len(handles), 6), frameon=False
    )


def _keys(ours: pd.DataFrame, ref: pd.DataFrame, col: str, order: Sequence) -> list:
    present = set(ours[col]) | (set(ref[col]) if col in ref else set())
    return [k for k in order if k in present] + sorted(str(k) for k in present - set(order))


def _panels(n: int, width: float = 4.2, height: float = 3.4, rows: int = 1) -> tuple[Figure, np.ndarray]:
    """n panels in ``rows`` rows, each ``width`` × ``height`` inches."""
    cols = -(-n // rows)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), layout="constrained")
    return fig, np.atleast_1d(axes).ravel()


def _label_axes(axes, *labels: tuple[str, str]) -> None:
    """(y label, title) per panel; the first panel is CPU time, on a log axis."""
    axes[0].set_yscale("log")
    for ax, (ylabel, title) in zip(axes, labels):
        ax.set_ylabel(ylabel)
        ax.set_title(title)


def _size_axis(ax, sizes) -> None:
    """x axis = number of holes, ticked at the sizes measured (dropping ticks that would overlap)."""
    ax.set_xlabel("number of holes")
    ticks = sorted(set(int(s) for s in sizes))
    span = max(ticks[-1] - ticks[0], 1) if ticks else 1
    kept = []
    for t in reversed(ticks):  # from the largest down, so the paper's sizes win over an extra small one
        if not kept or kept[-1] - t >= 0.07 * span:
            kept.append(t)
    ax.set_xticks(kept[::-1])
    ax.grid(True, alpha=0.3)


# ----------------------------------------------------------------------------------------------- Fig. 3
def tsp_solvers(df: pd.DataFrame, reference: pd.DataFrame | None = None) -> Figure:
    """Fig. 3: CPU time (log) and tour cost of each TSP solver against the number of holes, plus the
    optimality gap to the exact tour where it ran."""
    _need(df, ("n", "solver", "cost", "cpu_time"), "tsp_solvers")
    ref = _reference(reference, "tsp_solvers")
    order = ("exact", "paper_two_opt", "two_opt", "rnn", "lkh")
    keys = _keys(df, ref, "solver", order)
    fig, (a_t, a_c, a_g) = _panels(3)
    for data, paper in ((df, False), (ref, True)):
        if len(data):
            _series(a_t, data, "solver", "n", "cpu_time", paper=paper, order=keys)
            _series(a_c, data, "solver", "n", "cost", paper=paper, order=keys)
    gaps = df if "gap" in df else df.assign(gap=np.nan)
    ref_gap = ref.assign(gap=gap(ref, "solver", "exact", "cost")) if len(ref) else ref
    for data, paper in ((gaps, False), (ref_gap, True)):
        if len(data) and "gap" in data:
            _series(
                a_g, data[data["solver"] != "exact"], "solver", "n", "gap", paper=paper, order=keys, scale=100
            )
    _label_axes(
        (a_t, a_c, a_g),
        ("CPU time [s]", "TSP solver CPU time"),
        ("tour cost [m]", "tour length (task space)"),
        ("gap to exact [%]", "optimality gap"),
    )
    for ax in (a_t, a_c, a_g):
        _size_axis(ax, pd.concat([df["n"], ref["n"]]) if len(ref) else df["n"])
    _legend(fig, keys, len(ref) > 0)
    return fig


# ----------------------------------------------------------------------------------------------- Fig. 4
def metrics(df: pd.DataFrame, reference: pd.DataFrame | None = None) -> Figure:
    """Fig. 4: CPU time of Step 2 (log) under each C-space metric, and the resulting task execution time."""
    _need(df, ("n", "metric", "cpu_time", "execution_time"), "metrics")
    ref = _reference(reference, "metrics")
    keys = _keys(df, ref, "metric", ("euclidean", "max_joint_diff", "linear"))
    fig, (a_t, a_e) = _panels(2, width=4.8)
    for data, paper in ((df, False), (ref, True)):
        if len(data):
            _series(a_t, data, "metric", "n", "cpu_time", paper=paper, order=keys)
            _series(a_e, data, "metric", "n", "execution_time", paper=paper, order=keys)
    _label_axes(
        (a_t, a_e),
        ("CPU time [s]", "Step 2 CPU time per metric"),
        ("task execution time [s]", "task execution time"),
    )
    for ax in (a_t, a_e):
        _size_axis(ax, pd.concat([df["n"], ref["n"]]) if len(ref) else df["n"])
    _legend(fig, keys, len(ref) > 0, ours=ours_label(df))
    return fig


def planner_seeds(
    df: pd.DataFrame, reference: pd.DataFrame | None = None, runs: pd.DataFrame | None = None
) -> Figure:
    """RoboTSP's task execution time once per planner seed at each subset size (dots), their median (bar),
    the paper's RoboTSP run and its runs under its three metrics (the same Step 3, its own spread): how much
    of a difference Step 3's randomness can explain. ``reference`` and ``runs``: the paper's comparison and
    metric tables (default: robotsp.paper's; an empty one draws none)."""
    _need(df, ("n", "seed", "execution_time"), "planner_seeds")
    ref = _reference(reference, "comparison")
    ref = ref[ref["method"] == "robotsp"].set_index("n")["execution_time"] if len(ref) else pd.Series()
    runs = _reference(runs, "metrics")
    sizes = sorted(df["n"].unique())
    fig, (ax,) = _panels(1, width=4.8)
    for k, n in enumerate(sizes):
        t = df.loc[df["n"] == n, "execution_time"].to_numpy(float)
        first = k == 0
        ax.plot(np.full(len(t), k), t, "o", color="C1", ms=4, alpha=0.7, label="ours, one per seed" * first)
        ax.plot([k - 0.25, k + 0.25], [np.median(t)] * 2, color="C1", lw=2, label="ours, median" * first)
        if n in ref.index:
            ax.plot(k, ref[n], "s", mfc="none", mec="k", ms=7, label=_paper_label() * first)
        other = runs.loc[runs["n"] == n, "execution_time"] if len(runs) else []
        ax.plot(np.full(len(other), k + 0.12), other, "^", mfc="none", mec="0.5", ms=6,
                label="paper, its three metrics' runs" * first)  # fmt: skip
    ax.set_xticks(range(len(sizes)), [f"{n} holes" for n in sizes])
    ax.set_ylim(bottom=0)
    ax.set_ylabel("task execution time [s]")
    ax.set_title(f"RoboTSP over {df['seed'].nunique()} planner seeds")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    return fig


# ------------------------------------------------------------------------------------ Table I and Fig. 5
def _step_order(labels) -> list[str]:
    known = [s for s in STEP_LABELS if s in set(labels)]
    return known + sorted(set(labels) - set(STEP_LABELS))


def configuration_table(df: pd.DataFrame, reference: pd.DataFrame | None = None) -> tuple[pd.DataFrame, str]:
    """Table I: number of configurations, step size (rows, π … π/12) × number of holes (columns).

    Returns the pivot of our counts (ints) and its LaTeX (booktabs) where each cell reads
    ``ours (paper)`` when the paper gives that cell."""
    _need(df, ("n", "step_label", "num_configurations"), "configuration_table")
    ref = _reference(reference, "configurations")
    rows = _step_order(df["step_label"])
    pivot = (
        df.pivot_table(index="step_label", columns="n", values="num_configurations", aggfunc="first")
        .reindex(rows)
        .astype("Int64")
    )
    pivot.index.name, pivot.columns.name = "step", "holes"
    cells = pivot.astype(object).map(lambda v: "--" if pd.isna(v) else f"{int(v)}")
    if len(ref):
        rp = ref.pivot_table(index="step_label", columns="n", values="num_configurations", aggfunc="first")
        for s in cells.index:
            for n in cells.columns:
                if s in rp.index and n in rp.columns and pd.notna(rp.at[s, n]):
                    cells.at[s, n] = f"{cells.at[s, n]} ({int(rp.at[s, n])})"
    cells.index = [f"${s.replace('π', chr(92) + 'pi')}$" for s in cells.index]
    cells.columns = pd.Index([str(c) for c in cells.columns], name="step / holes")
    caption = "Number of configurations by step size and number of holes"
    if len(ref):
        caption += f" (in parentheses: {_paper_label()})"
    latex = cells.style.to_latex(
        hrules=True,
        column_format="l" + "r" * len(cells.columns),
        caption=caption,
        label="tab:configurations",
        position_float="centering",
    )
    return pivot, latex


def discretization(
    df: pd.DataFrame, reference: pd.DataFrame | None = None, *, n: int | None = None
) -> Figure:
    """Fig. 5: total CPU time (log) and task execution time against the step size, for ``n`` holes
    (default 245 if present, else the largest n measured)."""
    _need(df, ("n", "step_label", "cpu_time", "execution_time"), "discretization")
    ref = _reference(reference, "discretization")
    if n is None:
        n = 245 if (df["n"] == 245).any() else int(df["n"].max())
    if len(ref):  # the paper's line at the same n where it has one, else its largest (labelled with its n)
        ref = ref[ref["n"] == (n if (ref["n"] == n).any() else ref["n"].max())]
    ours = df[df["n"] == n]
    if ours.empty:
        raise InputError(f"discretization: no rows for n = {n}; have n in {sorted(df['n'].unique())}")
    labels = _step_order(
        pd.concat([ours["step_label"], ref["step_label"]]) if len(ref) else ours["step_label"]
    )
    xpos = {s: i for i, s in enumerate(labels)}
    fig, (a_t, a_e) = _panels(2, width=4.8)
    paper_label = _paper_label()
    for data, paper in ((ours, False), (ref, True)):
        if not len(data):
            continue
        for ax, y in ((a_t, "cpu_time"), (a_e, "execution_time")):
            d = data.assign(_x=data["step_label"].map(xpos)).sort_values("_x")
            ns = sorted(d["n"].unique())
            for m in ns:
                dm = d[d["n"] == m]
                style, label = (
                    (_PAPER_LINE, paper_label)
                    if paper
                    else ({"ls": "-", "color": "C0", "marker": "o", "lw": 1.8}, ours_label(data))
                )
                ax.plot(dm["_x"], dm[y], label=f"{label}, {m} holes", **style)
    a_t.set_yscale("log")
    a_t.set_ylabel("CPU time [s]")
    a_t.set_title("CPU time (Steps 1–3)")
    a_e.set_ylabel("task execution time [s]")
    a_e.set_ylim(bottom=0)
    a_e.set_title("task execution time")
    for ax in (a_t, a_e):
        ax.set_xticks(range(len(labels)), labels)
        ax.set_xlabel("step size of the free DoF [rad]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return fig


# ----------------------------------------------------------------------------------------------- Fig. 6
def comparison(df: pd.DataFrame, reference: pd.DataFrame | None = None) -> Figure:
    """Fig. 6: RoboTSP vs TSP in C-space vs GTSP: CPU time (log), task execution time, C-space cost,
    and the gap of the C-space cost to the exact optimum where it ran."""
    _need(df, ("n", "method", "cpu_time", "cspace_cost", "execution_time"), "comparison")
    ref = _reference(reference, "comparison")
    order = (
        "robotsp",
        "robotsp_plus",
        "tsp_cspace",
        "gtsp_lkh100",
        "gtsp_lkh500",
        "gtsp_lkh1000",
        "gtsp_lkh",
        "gtsp_lkh_low",
        "gtsp_lkh_high",
        "gtsp_pyvrp",
        "gtsp_glkh100",
        "gtsp_glkh500",
        "gtsp_glkh1000",
        "exact",
    )
    keys = _keys(df, ref, "method", order)
    fig, axes = _panels(4, width=4.4, height=3.2, rows=2)  # 2 × 2: readable at the README's width
    a_t, a_e, a_c, a_g = axes
    for data, paper in ((df, False), (ref, True)):
        if len(data):
            _series(a_t, data, "method", "n", "cpu_time", paper=paper, order=keys)
            _series(a_e, data, "method", "n", "execution_time", paper=paper, order=keys)
            _series(a_c, data, "method", "n", "cspace_cost", paper=paper, order=keys)
    if "gap" in df and df["gap"].notna().any():
        _gap_bars(a_g, df[(df["method"] != "exact") & df["gap"].notna()], keys)
    else:
        a_g.text(
            0.5, 0.5, "exact did not run", transform=a_g.transAxes, ha="center", va="center", color="0.4"
        )
    _label_axes(
        axes,
        ("CPU time [s]", "CPU time"),
        ("task execution time [s]", "task execution time"),
        ("C-space cost", "C-space tour cost"),
        ("gap to exact [%]", "optimality gap (C-space cost)"),
    )
    for ax in (a_t, a_e, a_c):
        _size_axis(ax, pd.concat([df["n"], ref["n"]]) if len(ref) else df["n"])
    extra: list = []
    _legend(fig, keys, len(ref) > 0, extra, ours=ours_label(df))
    return fig


def _gap_bars(ax, gaps: pd.DataFrame, keys: Sequence) -> None:
    """Grouped bars of the gap to exact (%) per method at each size where exact ran; symlog so a 15 % gap
    stays visible beside a 400 % one."""
    sizes = sorted(gaps["n"].unique())
    present = [k for k in keys if (gaps["method"] == k).any()]
    width = 0.8 / max(len(present), 1)
    for j, key in enumerate(present):
        d = gaps[gaps["method"] == key].set_index("n")["gap"].reindex(sizes)
        bars = ax.bar(
            np.arange(len(sizes)) + (j - (len(present) - 1) / 2) * width,
            100 * d.to_numpy(float),
            width,
            color=_color(key, keys.index(key)),
            label=display_name(key),
        )
        ax.bar_label(bars, fmt="%.0f%%", fontsize=7)
        zero = np.isclose(d.to_numpy(float), 0.0)  # a zero gap has no bar: mark it on the axis instead
        xs = np.arange(len(sizes))[zero] + (j - (len(present) - 1) / 2) * width
        ax.plot(xs, np.zeros(len(xs)), ls="", marker="_", ms=12, mew=3, color=_color(key, keys.index(key)))
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_ylim(0, 4 * max(100 * float(gaps["gap"].max()), 1.0))  # headroom for the largest bar's label
    ax.set_xticks(range(len(sizes)), [str(int(n)) for n in sizes])
    ax.set_xlabel("number of holes (where exact ran)")
    ax.grid(True, axis="y", alpha=0.3)


# ------------------------------------------------------------------------------------------------ files
def save_figure(fig: Figure, name: str, figures_dir=None, *, dpi: int = 150) -> list[Path]:
    """Write ``fig`` as <figures_dir>/<name>.pdf and .png (relative folders are under the project root), the
    commit that drew it in their metadata (robotsp.provenance.figure_metadata)."""
    from .provenance import figure_metadata

    if not name or "/" in name:
        raise InputError(f"figure name must be a plain file stem, got {name!r}")
    out = _figures_dir(figures_dir)
    paths = [out / f"{name}.pdf", out / f"{name}.png"]
    for p in paths:
        fig.savefig(p, dpi=dpi, bbox_inches="tight", metadata=figure_metadata(p.suffix[1:]))
    return paths


def _figures_dir(figures_dir) -> Path:
    out = resolve_dir(figures_dir, FIGURES_DIR)
    out.mkdir(parents=True, exist_ok=True)
    return out


def save_table(latex: str, name: str, figures_dir=None, *, table: pd.DataFrame | None = None) -> Path:
    """Write a LaTeX table as <figures_dir>/<name>.tex (and ``table``, if given, as <name>.csv beside it)."""
    out = _figures_dir(figures_dir)
    path = out / f"{name}.tex"
    path.write_text(latex)
    if table is not None:
        table.to_csv(out / f"{name}.csv")
    return path


# ------------------------------------------------------------------------------- robots side by side
def robots(df: pd.DataFrame, reference: pd.DataFrame | None = None) -> Figure:
    """RoboTSP on every robot: valid configurations (Table I), task execution time and CPU time (Steps 1–3)
    against the free-DoF step, one line per robot; the paper's Denso VS060 values dashed."""
    _need(df, ("robot", "step_label", "num_configurations", "execution_time", "cpu_time"), "robots")
    from . import paper

    labels = _step_order(df["step_label"])
    xpos = {s: i for i, s in enumerate(labels)}
    fig, axes = _panels(3, width=4.2)
    names = list(dict.fromkeys(df["robot"]))
    for i, name in enumerate(names):
        d = df[df["robot"] == name].assign(_x=lambda t: t["step_label"].map(xpos)).sort_values("_x")
        style = dict(color=f"C{i}", marker=MARKERS[i % len(MARKERS)], ms=5, lw=1.8, label=_robot_name(name))
        for ax, y in zip(axes, ("num_configurations", "execution_time", "cpu_time")):
            ax.plot(d["_x"], d[y].astype(float), "-", **style)
    if reference is None:
        ref = paper.discretization().query("n == 245").set_index("step_label")
        tables = [ref[c].to_dict() for c in ("num_configurations", "execution_time", "cpu_time")]
        for ax, table in zip(axes, tables):
            xs = [xpos[s] for s in labels if s in table]
            ax.plot(xs, [table[s] for s in labels if s in table], label=_paper_label(), **_PAPER_LINE)
    axes[0].set_yscale("log")
    axes[2].set_yscale("log")
    titles = (
        ("valid configurations", "configurations (Table I), 245 holes"),
        ("task execution time [s]", "task execution time"),
        ("CPU time [s]", "CPU time (Steps 1–3)"),
    )
    for ax, (ylabel, title) in zip(axes, titles):
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.set_xticks(range(len(labels)), labels)
        ax.set_xlabel("step size of the free DoF [rad]")
        ax.grid(True, alpha=0.3)
    handles, lbls = axes[0].get_legend_handles_labels()
    fig.legend(handles, lbls, fontsize=8, loc="outside lower center", ncol=min(len(lbls), 6), frameon=False)
    return fig


def _robot_name(name: str) -> str:
    from .robot_registry import ROBOTS

    return ROBOTS.get(name).display_name if name in ROBOTS else str(name)


def robots_table(df: pd.DataFrame, step_label: str = "π/4") -> tuple[pd.DataFrame, str]:
    """Per robot: valid configurations at every step (Table I) and, at ``step_label``, the RoboTSP C-space
    cost, execution time and CPU time; returns the table and its LaTeX (booktabs)."""
    _need(df, ("robot", "step_label", "num_configurations", "cspace_cost", "execution_time", "cpu_time"),
          "robots_table")  # fmt: skip
    counts = df.pivot_table(index="robot", columns="step_label", values="num_configurations", aggfunc="first")
    counts = counts.reindex(columns=_step_order(counts.columns)).astype("Int64")
    at = df[df["step_label"] == step_label].set_index("robot")[["cspace_cost", "execution_time", "cpu_time"]]
    table = counts.join(at).reindex(list(dict.fromkeys(df["robot"])))
    table.index = [_robot_name(r) for r in table.index]
    table.index.name = "robot"
    cells = table.astype(object).copy()
    for c in counts.columns:
        cells[c] = table[c].map(lambda v: "--" if pd.isna(v) else f"{int(v)}")
    for c, fmt in (("cspace_cost", "{:.2f}"), ("execution_time", "{:.1f}"), ("cpu_time", "{:.2f}")):
        cells[c] = table[c].map(lambda v, f=fmt: "--" if pd.isna(v) else f.format(v))
    cells.columns = [f"${c.replace('π', chr(92) + 'pi')}$" for c in counts.columns] + [
        f"cost ({step_label})", "exec. [s]", "CPU [s]"]  # fmt: skip
    latex = cells.style.to_latex(hrules=True, column_format="l" + "r" * len(cells.columns),
                                 caption="RoboTSP on every robot, 245 holes: valid configurations per step "
                                 f"and, at {step_label}, C-space cost, execution time and CPU time",
                                 label="tab:robots", position_float="centering")  # fmt: skip
    return table, latex


# ---------------------------------------------------------------------------------------- anytime curves
def anytime(df: pd.DataFrame) -> Figure:
    """Best C-space cost found so far against time, one panel per number of holes, one step line per method
    (log time axis): how fast each method reaches a given quality."""
    _need(df, ("n", "method", "time", "cost"), "anytime")
    sizes = sorted(df["n"].unique())
    order = ("robotsp_plus", "gtsp_lkh", "gtsp_pyvrp")
    keys = [k for k in order if (df["method"] == k).any()] + sorted(set(df["method"]) - set(order))
    fig, axes = _panels(len(sizes), width=4.8)
    for ax, n in zip(axes, sizes):
        d = df[(df["n"] == n) & df["time"].notna()]
        for i, key in enumerate(keys):
            m = d[d["method"] == key].sort_values("time")
            if m.empty:
                continue
            ax.step(m["time"], m["cost"], where="post", color=_color(key, i), lw=1.8, label=display_name(key))
            ax.plot(
                m["time"].iloc[-1:],
                m["cost"].iloc[-1:],
                marker=MARKERS[i % len(MARKERS)],
                color=_color(key, i),
            )
        ax.set_xscale("log")
        ax.set_xlabel("time [s] (robotsp_plus: CPU; GTSP: wall clock, one thread)")
        ax.set_ylabel("best C-space cost so far")
        ax.set_title(f"{n} holes")
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="outside lower center", ncol=len(labels), frameon=False)
    return fig
