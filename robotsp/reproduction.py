"""The reproduction report: every number of the paper's ``benchmarks.hdf5`` next to ours (from the result
tables of ``make figures``), the difference, whether it is within the tolerance set for it, and for each
that is not, why — a sentence with the evidence from our own results.

Tolerances are stated per quantity (``TOLERANCES``); a quantity without one (CPU times on another machine
and implementation, the baselines' tours) is shown for comparison only. RoboTSP's execution times are judged
with the paper's own Step 3 (``robotsp.paper_step3``: OpenRAVE's BiRRT and parabolic smoothing as the
paper's script ran them), the median over its planner seeds, where that table was written; robotsp's own
Step 3 is shown beside them (``execution_time:our_step3``), compared, not judged. Without that table the
judged time is our own Step 3's: in the comparison the median over the planner seeds of ``planner_seeds``
where it ran several at that size, and the row says so."""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd

from . import paper
from .results import COLUMNS as RESULT_COLUMNS
from .results import load_results
from .shared_draws import SharedDraws

#: relative tolerance per (study, quantity); None: compared, not judged
TOLERANCES: dict[tuple[str, str], float] = {
    ("tsp", "cost:exact"): 1e-6,
    ("tsp", "cost:paper_two_opt"): 1e-6,
    ("discretization", "num_configurations"): 0.01,
    ("discretization", "execution_time"): 0.10,
    ("metric", "execution_time"): 0.10,
    ("comparison", "cspace_cost:robotsp"): 0.05,
    ("comparison", "execution_time:robotsp"): 0.10,
}
#: our method rows that stand for the paper's (the paper's name -> ours)
OUR_METHOD = {"robotsp": "robotsp", "tsp_cspace": "tsp_cspace", "gtsp_glkh100": "gtsp_lkh100",
              "gtsp_glkh500": "gtsp_lkh500", "gtsp_glkh1000": "gtsp_lkh1000"}  # fmt: skip
#: judged by failing where the paper's failed (an infinite value: a leg or the solver failed), not by value
FAILURES_JUDGED = {("comparison", "execution_time", "tsp_cspace")}
#: the tolerance of a failure-judged number
FAILURE = -1.0
#: the report's columns, as its result table declares them (``robotsp.results.COLUMNS``)
COLUMNS = list(RESULT_COLUMNS["reproduction"])


@dataclass(frozen=True)
class Ours:
    """Our result tables (``robotsp.results.load_results``), the ones a full ``make figures`` writes."""

    tsp_solvers: pd.DataFrame
    metrics: pd.DataFrame
    discretization: pd.DataFrame
    comparison: pd.DataFrame
    planner_seeds: pd.DataFrame | None = None  # RoboTSP once per planner seed (``seed_benchmark``)
    paper_step3: pd.DataFrame | None = None  # RoboTSP with the paper's Step 3 (``paper_step3_benchmark``)


def load_ours(results_dir) -> Ours:
    """Our result tables from ``results_dir`` (``robotsp.results.load_results``); the planner seeds' and the
    paper's Step 3 tables where they were written."""
    optional = {name: load_results(name, results_dir) for name in ("planner_seeds", "paper_step3")
                if (Path(results_dir) / f"{name}.csv").is_file()}  # fmt: skip
    return Ours(
        *(load_results(n, results_dir) for n in ("tsp_solvers", "metrics", "discretization", "comparison")),
        **optional,
    )


def _by_key(df: pd.DataFrame | None, key_col: str) -> dict:
    """(key, n) -> the first row of ``df`` with them, as a dict: one pass, so each lookup is no scan."""
    if df is None or not len(df):
        return {}
    first = df.drop_duplicates([key_col, "n"])
    return dict(zip(zip(first[key_col], first["n"]), first.to_dict("records")))


def _lookup(table: dict, key, n: int, col: str) -> float:
    row = table.get((key, n))
    if row is None or col not in row:
        return float("nan")  # not run
    v = float(row[col])
    return float("inf") if np.isnan(v) else v  # a run without a value failed (a leg, or the solver)


def _seed_median(ours: Ours, n: int) -> tuple[float, str] | None:
    """RoboTSP's median execution time over the planner seeds run at n holes, and a note saying so; None
    where fewer than two seeds ran. A seed whose run failed counts as infinite."""
    s = ours.planner_seeds
    t = [] if s is None else s.loc[s["n"] == n, "execution_time"].astype(float).fillna(np.inf).to_numpy()
    if len(t) < 2:
        return None
    return float(np.median(t)), f"ours: the median of {len(t)} planner seeds ({t.min():.1f}–{t.max():.1f} s)"


#: the quantity of robotsp's own Step 3 execution times where the paper's Step 3 is the one judged
OUR_STEP3 = "execution_time:our_step3"
#: (metric, free-DoF step) of the RoboTSP run behind each study's execution times
_RUNS = {"metric": lambda v: (v, "π/4"), "discretization": lambda v: ("max_joint_diff", v),
         "comparison": lambda v: ("max_joint_diff", "π/4")}  # fmt: skip


def _paper_step3_runs(ours: Ours | None, study, variant, n: int, col="execution_time") -> np.ndarray | None:
    """``col`` of our RoboTSP run behind a study's cell under the paper's Step 3, one per planner seed
    (execution times in s, inf where a leg was not found); None where that table or the cell is missing."""
    t = None if ours is None else ours.paper_step3
    if t is None or col not in t or study not in _RUNS or (study == "comparison" and variant != "robotsp"):
        return None
    metric, step = _RUNS[study](variant)
    x = t.loc[(t["metric"] == metric) & (t["step_label"] == step) & (t["n"] == n), col]
    return x.astype(float).fillna(np.inf).to_numpy() if len(x) else None


def _step2_cost(ours: Ours, n: int, after: float) -> tuple[float, str] | None:
    """RoboTSP's Step 2 cost at n holes (the paper's Step 3 table has it), as the paper's; ``after``: ours."""
    cost = _paper_step3_runs(ours, "comparison", "robotsp", n, "cspace_cost")
    note = f"ours: Step 2's cost, as the paper's (after our own Step 3's planner-aware changes: {after:.4g})"
    return None if cost is None else (float(cost[0]), note)


def _paper_step3_note(x: np.ndarray) -> str:
    ok = x[np.isfinite(x)]
    spread = f"{ok.min():.1f}–{ok.max():.1f} s" if len(ok) else "none finished"
    failed = len(x) - len(ok)
    failed = f"; {failed} with a leg BiRRT did not find, counted as infinite" if failed else ""
    return ("ours: RoboTSP with the paper's Step 3 (OpenRAVE's BiRRT and parabolic smoothing, "
            f"robotsp.paper_step3), the median of {len(x)} planner seeds ({spread}{failed})")  # fmt: skip


def _row(study, quantity, variant, n, theirs, ours, why_fn, note: str = "") -> dict:
    theirs = float("inf") if np.isnan(theirs) else theirs  # the paper's file has every number; NaN = inf
    tol = TOLERANCES.get((study, f"{quantity}:{variant}"), TOLERANCES.get((study, quantity)))
    diff = (ours - theirs) / theirs if np.isfinite(theirs) and np.isfinite(ours) and theirs else float("nan")
    if (study, quantity, variant) in FAILURES_JUDGED and not np.isnan(ours):
        tol = FAILURE
    if tol is None:
        within = ""
    elif tol == FAILURE or not (np.isfinite(theirs) and np.isfinite(ours)):
        within = "yes" if np.isfinite(theirs) == np.isfinite(ours) else "no"  # failed where the paper's did
    else:
        within = "yes" if abs(diff) <= tol else "no"
    why = why_fn(study, quantity, variant, n, theirs, ours) if within == "no" else ""
    why = "; ".join(w for w in (note, why) if w)
    values = (study, quantity, variant, n, theirs, ours, diff, tol, within, why)
    return dict(zip(COLUMNS, values, strict=True))


def rows(ours: Ours, why_fn=None) -> pd.DataFrame:
    """Every number of the paper's file with ours beside it (see COLUMNS)."""
    why_fn = why_fn or partial(explain, tables=ours)
    tsp_solvers, metrics = _by_key(ours.tsp_solvers, "solver"), _by_key(ours.metrics, "metric")
    discretization = _by_key(ours.discretization, "step_label")
    comparison = _by_key(ours.comparison, "method")
    out = []
    tsp = paper.tsp_solvers()
    for r in tsp.itertuples():
        for q in ("cost", "cpu_time", "optimality_gap"):
            col = "gap" if q == "optimality_gap" else q
            v = _lookup(tsp_solvers, r.solver, r.n, col)
            v = 100 * v if q == "optimality_gap" else v
            out.append(
                _row("tsp", f"{q}:{r.solver}" if q == "cost" else q, r.solver, r.n, getattr(r, q), v, why_fn)
            )
    for r in paper.metrics().itertuples():
        cpu = _lookup(metrics, r.metric, r.n, "cpu_time")
        out.append(_row("metric", "cpu_time", r.metric, r.n, r.cpu_time, cpu, why_fn))
        own = _lookup(metrics, r.metric, r.n, "execution_time")
        out += _execution_rows(ours, "metric", r.metric, r.n, r.execution_time, own, "", why_fn)
    for r in paper.discretization().itertuples():
        for q in ("num_configurations", "cpu_time"):
            v = _lookup(discretization, r.step_label, r.n, q)
            v = v + paper.HOME_NODES if q == "num_configurations" else v
            out.append(_row("discretization", q, r.step_label, r.n, float(getattr(r, q)), v, why_fn))
        own = _lookup(discretization, r.step_label, r.n, "execution_time")
        out += _execution_rows(ours, "discretization", r.step_label, r.n, r.execution_time, own, "", why_fn)
    for r in paper.comparison().itertuples():
        for q in ("cpu_time", "cspace_cost", "execution_time"):
            v = _lookup(comparison, OUR_METHOD[r.method], r.n, q)
            ours_fn = {"execution_time": _seed_median, "cspace_cost": partial(_step2_cost, after=v)}.get(q)
            own = ours_fn(ours, r.n) if ours_fn and r.method == "robotsp" else None
            v, note = own if own else (v, _not_run(ours, r.method, r.n) if np.isnan(v) else "")
            if q == "execution_time":
                out += _execution_rows(ours, "comparison", r.method, r.n, r.execution_time, v, note, why_fn)
            else:
                out.append(_row("comparison", q, r.method, r.n, getattr(r, q), v, why_fn, note))
    df = pd.DataFrame(out, columns=COLUMNS)
    return df


def _execution_rows(ours: Ours, study, variant, n, theirs, own: float, note: str, why_fn) -> list[dict]:
    """A RoboTSP execution time of the paper's: judged against ours with the paper's Step 3 where that was run
    (the median of its planner seeds), our own Step 3's time beside it, compared, not judged; else judged
    against our own Step 3's."""
    runs = _paper_step3_runs(ours, study, variant, n)
    if runs is None:
        return [_row(study, "execution_time", variant, n, theirs, own, why_fn, note)]
    split = _rrt_legs(study, variant, n, float(theirs), ours).removesuffix("; ")
    own_note = "; ".join(w for w in (note, "robotsp's own Step 3", split) if w)
    return [
        _row(study, "execution_time", variant, n, theirs, float(np.median(runs)), why_fn,
             _paper_step3_note(runs)),
        _row(study, OUR_STEP3, variant, n, theirs, own, why_fn, own_note),
    ]  # fmt: skip


def _not_run(ours: Ours, method: str, n: int) -> str:
    """Why a GLKH row has no number of ours at n holes: LKH with the paper's trial count runs only up to a
    size (the comparison's ``lkh_trials_max_targets``); its CPU time at the largest size it ran, and the
    paper's at n."""
    if method not in paper.GLKH_TRIALS or ours.comparison is None or not len(ours.comparison):
        return ""
    c = ours.comparison[ours.comparison["method"] == OUR_METHOD[method]]
    theirs = paper.value("comparison", n, method, "cpu_time")
    if c.empty:
        return f"not run (the comparison's methods leave it out); the paper's took {theirs:,.0f} s"
    c = c.drop_duplicates("n").sort_values("n")
    took = ", ".join(f"{t:.0f} s at {m}" for m, t in zip(c["n"], c["cpu_time"].astype(float), strict=True))
    return (
        f"not run: LKH with {paper.GLKH_TRIALS[method]} trials runs up to {int(c['n'].max())} holes in "
        f"`make figures` (04_comparison's lkh_trials_max_targets), within its 30-minute budget (ours took "
        f"{took}); the paper's took {theirs:,.0f} s at {n} holes"
    )


def explain(study, quantity, variant, n, theirs, ours, tables: Ours | None = None) -> str:
    """Why a number is outside its tolerance: one sentence naming the cause and the evidence (from our
    result ``tables`` and the paper's file where they hold it)."""
    runs = _paper_step3_runs(tables, study, variant, n) if quantity == "execution_time" else None
    if runs is not None and np.isfinite(ours) != np.isfinite(theirs):
        failed = int(np.sum(~np.isfinite(runs)))
        return (
            f"the paper's run {'failed' if np.isfinite(ours) else 'completed'} at {n} holes; under the same "
            f"Step 3 {failed} of our {len(runs)} planner seeds had a leg BiRRT did not find (within its 100 "
            f"iterations, both ways), so the median is {'finite' if np.isfinite(ours) else 'infinite'}: the "
            "paper's number is one run of a random planner"
        )
    if not np.isfinite(ours) and np.isfinite(theirs):
        return f"ours did not run or failed at {n} holes (see the result table's note) where the paper's ran"
    if np.isnan(ours):
        return f"not run at {n} holes (see the notebook's parameters)"
    if np.isfinite(ours) and not np.isfinite(theirs):
        return (
            f"the paper's run failed at {n} holes; ours completed every leg (work-limited RRT-Connect with "
            "repair), so there is a value where the paper has none"
        )
    d = (ours - theirs) / theirs
    if quantity == "num_configurations":
        return (
            f"{ours:.0f} vs {theirs:.0f} ({d:+.1%}): the collision checkers differ (ours: coal on the DAE's "
            "link meshes; the paper's: OpenRAVE's on the same meshes)"
        )
    if runs is not None:
        return (
            f"{ours:.1f} s vs {theirs:.1f} s ({d:+.1%}): {_against_seeds(runs, theirs)}; the paper's number "
            f"is one run of a random planner{_paper_metric_runs(n)}"
        )
    if quantity == "execution_time":
        return (
            f"{ours:.1f} s vs {theirs:.1f} s ({d:+.1%}): "
            f"{_rrt_legs(study, variant, n, theirs, tables)}Step 3 differs (the paper's planned every leg "
            "with OpenRAVE's BiRRT, 100 iterations, both ways and the shorter kept, then 30 rounds of "
            "parabolic smoothing; ours takes the straight "
            f"line where it is free, else RRT-Connect with shortcutting, timed by TOPP-RA)"
            f"{_same_configurations(tables)}{_paper_metric_runs(n)}{_our_metric_runs(n, tables)}"
        )
    if quantity.startswith("cspace_cost"):
        return f"{ours:.2f} vs {theirs:.2f} ({d:+.1%}): {_tour_evidence(n, ours, theirs, tables)}"
    return f"{ours:.4g} vs {theirs:.4g} ({d:+.1%})"


def _against_seeds(runs: np.ndarray, theirs: float) -> str:
    """Where the paper's single run falls among our planner seeds' runs of the same Step 3."""
    ok = runs[np.isfinite(runs)]
    if not len(ok):
        return "none of our planner seeds completed every leg"
    if theirs > ok.max():
        where = f"above all {len(runs)} of our planner seeds ({ok.max():.1f} s the slowest that finished)"
    elif theirs < ok.min():
        where = f"below all {len(runs)} of our planner seeds ({ok.min():.1f} s the fastest)"
    else:
        where = f"within the range of our {len(runs)} planner seeds ({ok.min():.1f}–{ok.max():.1f} s)"
    return f"the paper's run lies {where}"


#: where each study's rows are in our tables: (table, the column naming the paper's variant)
_CASES = {"metric": ("metrics", "metric"), "discretization": ("discretization", "step_label"),
          "comparison": ("comparison", "method")}  # fmt: skip
#: the columns of ``step3_split``, as its result table declares them
SPLIT_COLUMNS = list(RESULT_COLUMNS["reproduction_step3"])


def _split(study: str, variant: str, n: int, theirs: float, tables: Ours | None) -> dict | None:
    """Our run's execution time split into its straight legs and its legs around an obstacle (RRT-Connect),
    and what the paper's total leaves beyond our straight legs (``beyond``); None without our run."""
    if tables is None or study not in _CASES:
        return None
    table, key = _CASES[study]
    df = getattr(tables, table)
    if df is None or not {"rrt_legs", "rrt_time"} <= set(df):
        return None
    row = df[(df[key] == OUR_METHOD.get(variant, variant)) & (df["n"] == n)]
    if row.empty:
        return None
    total, planned = float(row["execution_time"].iloc[0]), float(row["rrt_time"].iloc[0])
    if not (np.isfinite(total) and np.isfinite(planned)):
        return None
    straight = total - planned
    values = (study, variant, n, theirs, total, straight, int(row["rrt_legs"].iloc[0]), planned,
              theirs - straight)  # fmt: skip
    return dict(zip(SPLIT_COLUMNS, values, strict=True))


def step3_split(ours: Ours) -> pd.DataFrame:
    """Every execution time of the paper's RoboTSP runs (metric, discretisation, comparison) beside our run's
    split (``_split``). Where the straight line is free both Step 3s start from the same move: OpenRAVE's
    BiRRT extends toward the goal first, and its parabolic smoother times the line rest to rest at its
    time-optimal speed (``DynamicPath::SetMilestones``), as ``time_straight`` does; its shortcuts may shave a
    little off. So ``beyond`` is about what the paper's Step 3 spent on the legs it had to plan, against our
    ``rrt_time``, on our configurations."""
    cells = [("metric", r.metric, r.n, r.execution_time) for r in paper.metrics().itertuples()]
    cells += [
        ("discretization", r.step_label, r.n, r.execution_time) for r in paper.discretization().itertuples()
    ]
    cells += [("comparison", r.method, r.n, r.execution_time) for r in paper.comparison().itertuples()
              if r.method == "robotsp"]  # fmt: skip
    split = [_split(study, variant, n, float(t), ours) for study, variant, n, t in cells if np.isfinite(t)]
    return pd.DataFrame([s for s in split if s], columns=SPLIT_COLUMNS)


def _rrt_legs(study: str, variant: str, n: int, theirs: float, tables: Ours | None) -> str:
    """The reason's clause from our run's split (``step3_split``)."""
    s = _split(study, variant, n, theirs, tables)
    if s is None:
        return ""
    legs = f"ours spends {s['straight']:.1f} s on straight legs and {s['rrt_time']:.1f} s on {s['rrt_legs']} "
    legs += "around an obstacle; "
    if s["beyond"] < 0:
        return f"{legs}the paper's total is below our straight legs alone, so its configurations differ; "
    return (
        f"{legs}the paper's total leaves {s['beyond']:.1f} s beyond our straight legs for the legs it had to "
        f"plan ({s['rrt_time']:.1f} s in ours; see the Step 3 split); "
    )


#: the relative difference under which our RoboTSP's C-space cost counts as the paper's own configurations
SAME_COST = 1e-5


def _same_configurations(tables: Ours | None) -> str:
    """Where our RoboTSP visits the paper's own configurations (its C-space cost equals the paper's), the two
    execution times there: Step 3's difference alone, on equal input."""
    if tables is None or tables.comparison is None or not len(tables.comparison):
        return ""
    c = tables.comparison
    for n in paper.SIZES:
        row = c[(c["method"] == "robotsp") & (c["n"] == n)]
        if row.empty or "cspace_cost" not in row:
            continue
        cost, theirs = (
            float(row["cspace_cost"].iloc[0]),
            paper.value("comparison", n, "robotsp", "cspace_cost"),
        )
        if not (np.isfinite(cost) and abs(cost / theirs - 1) <= SAME_COST):
            continue
        median = _seed_median(tables, n)
        ours = median[0] if median else float(row["execution_time"].iloc[0])
        paper_time = paper.value("comparison", n, "robotsp", "execution_time")
        return (
            f"; on the same configurations (RoboTSP at {n} holes, C-space cost {cost:.4f} in both) ours "
            f"takes {ours:.1f} s{' (median of the planner seeds)' if median else ''}, the paper's "
            f"{paper_time:.1f} s ({ours / paper_time - 1:+.1%})"
        )
    return ""


def _paper_metric_runs(n: int) -> str:
    """The paper's own execution times at n holes under its three metrics: one Step 1 tour (task space, the
    same under every metric), so their spread is Step 2's choices and Step 3's."""
    m = paper.metrics()
    m = m[m["n"] == n]
    if m.empty:
        return ""
    runs = ", ".join(f"{r.metric} {r.execution_time:.1f} s" for r in m.itertuples())
    spread = m["execution_time"].max() / m["execution_time"].min() - 1
    return (
        f"; at {n} holes the paper's runs under its three metrics, which share Step 1's tour, took {runs} "
        f"({spread:.0%} apart)"
    )


def _our_metric_runs(n: int, tables: Ours | None) -> str:
    """Our execution times at n holes under the three metrics, beside the paper's."""
    if tables is None or tables.metrics is None or "execution_time" not in tables.metrics:
        return ""
    m = tables.metrics[tables.metrics["n"] == n].drop_duplicates("metric")
    t = m["execution_time"].astype(float)
    if m.empty or not np.isfinite(t).all():
        return ""
    runs = ", ".join(f"{v:.1f}" for v in t)
    return f", ours {runs} s ({t.max() / t.min() - 1:.0%} apart)"


def _tour_evidence(n: int, ours: float, theirs: float, tables: Ours | None) -> str:
    """How far RoboTSP's C-space cost is above the best tour found at n holes, ours and the paper's: a
    task-space tour (Step 1) fixes the order, and near-equal ones differ in C-space."""
    cause = "Step 1's task-space tour fixes the order, and tours of near-equal length differ in C-space"
    theirs_all = paper.comparison()
    theirs_best = float(theirs_all.loc[theirs_all["n"] == n, "cspace_cost"].min())
    if tables is None or tables.comparison is None or "cspace_cost" not in tables.comparison:
        return cause
    ours_best = float(tables.comparison.loc[tables.comparison["n"] == n, "cspace_cost"].min())
    if not (np.isfinite(ours_best) and np.isfinite(theirs_best) and ours_best > 0 and theirs_best > 0):
        return cause
    return (
        f"{cause}: ours is {ours / ours_best - 1:+.0%} above the best tour we found at {n} holes "
        f"({ours_best:.2f}), the paper's {theirs / theirs_best - 1:+.0%} above its best ({theirs_best:.2f})"
    )


def summary(df: pd.DataFrame) -> pd.DataFrame:
    """Per study, quantity and tolerance: the variants judged, cells judged, within, not within."""
    judged = df[df["within"] != ""]
    g = judged.groupby(["study", "quantity", "tolerance"], sort=False)
    return pd.DataFrame({
        "variants": g["variant"].apply(lambda v: ", ".join(dict.fromkeys(v))),
        "cells": g.size(),
        "within": g["within"].apply(lambda w: int((w == "yes").sum())),
    }).assign(outside=lambda t: t["cells"] - t["within"])  # fmt: skip


def _tolerance(tol: float) -> str:
    if tol == FAILURE:
        return "fails where the paper's failed"
    return f"±{tol:.0%}" if tol >= 0.01 else f"equal (±{tol:g})"


def _fmt(v) -> str:
    if isinstance(v, str):
        return v
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "—" if v is None or np.isnan(v) else "inf"
    return f"{v:.4g}"


def _split_section(df: pd.DataFrame, split: pd.DataFrame) -> list[str]:
    """The report's Step 3 section: the execution times outside beside our runs' split (``step3_split``),
    and how ``beyond`` compares with our legs around an obstacle there and where the times agree."""
    own = df[df["quantity"] == OUR_STEP3]
    if len(own):  # the paper's Step 3 is the one judged: our own Step 3's times against the same tolerance
        tol = TOLERANCES[("metric", "execution_time")]
        verdict = [("yes" if abs(d) <= tol else "no") if np.isfinite(d) else "" for d in own["difference"]]
        within = pd.Series(verdict, index=pd.MultiIndex.from_frame(own[["study", "variant", "n"]]))
    else:
        judged = df[(df["quantity"] == "execution_time") & df["within"].isin(["yes", "no"])]
        within = judged.set_index(["study", "variant", "n"])["within"]
    keys = list(zip(split["study"], split["variant"], split["n"]))
    split = split.assign(within=[within.get(k, "") for k in keys])
    out, agree = split[split["within"] == "no"], split[split["within"] == "yes"]

    def spread(v: pd.Series) -> str:
        return f"{v.min():.1f}–{v.max():.1f} s (median {v.median():.1f})" if len(v) else "—"

    faster = out[out["ours"] < out["paper"]]
    lines = [
        "",
        "## Step 3 split",
        "",
        "Our RoboTSP runs split into straight legs and legs around an obstacle (RRT-Connect), every cell in "
        "`data/results/reproduction_step3.csv`. Where the straight line is free both Step 3s start from the "
        "same move: OpenRAVE's BiRRT extends toward the goal first, and its parabolic smoother times the "
        "line rest to rest at its time-optimal speed, as ours does (its shortcuts may shave a little off). "
        "So *beyond*, the paper's total less our straight legs, is about what its Step 3 spent on the legs "
        "it had to plan, on our configurations.",
        "",
        f"Of the {len(out)} execution times of our own Step 3 outside their tolerance, ours is faster in "
        f"{len(faster)}: there "
        f"the paper's total leaves {spread(faster['beyond'])} beyond our straight legs, where our legs "
        f"around an obstacle take {spread(faster['rrt_time'])}. In the {len(agree)} within, beyond is "
        f"{spread(agree['beyond'])} and ours take {spread(agree['rrt_time'])}.",
        "",
        "| study | variant | n | paper (s) | ours (s) | ours: straight legs (s) | ours: legs around an "
        "obstacle | ours: on those (s) | paper: beyond our straight legs (s) |",
        "|---" * 9 + "|",
    ]
    for r in out.itertuples():
        lines.append(
            f"| {r.study} | {r.variant} | {r.n} | {r.paper:.1f} | {r.ours:.1f} | {r.straight:.1f} "
            f"| {r.rrt_legs} | {r.rrt_time:.1f} | {r.beyond:.1f} |"
        )
    return lines


_JUDGED_TIMES = (
    "RoboTSP's execution times are judged with the paper's own Step 3, re-implemented "
    "(`robotsp.paper_step3`: OpenRAVE's BiRRT with the paper's 100 iterations, both ways, the faster kept, "
    "then 30 iterations of its parabolic smoother), on the configurations our Steps 1–2 chose, the median "
    "over its planner seeds (`data/results/paper_step3.csv`), as each row says; robotsp's own Step 3 (the "
    "straight line where it is free, else RRT-Connect, timed by TOPP-RA, and planner-aware sequencing) "
    "follows each as `execution_time:our_step3`, compared, not judged."
)
_OWN_TIMES = (
    "Where RoboTSP ran once per planner seed (`data/results/planner_seeds.csv`), its comparison execution "
    "time is the median, as its row says."
)


def markdown(df: pd.DataFrame, provenance_line: str = "", split: pd.DataFrame | None = None,
             draws: SharedDraws | None = None) -> str:  # fmt: skip
    """The report as Markdown: the summary, then one table per study (every number of the paper's file), with
    ``split`` (``step3_split``) the Step 3 section, with ``draws`` (``shared_draws``) the planner seeds'."""
    lines = [
        "# Reproduction report",
        "",
        "Every number of the paper's raw results (`data/paper_cell/benchmarks.hdf5`, the authors' own "
        "file) next to ours from the committed result tables (`data/results/`), regenerated by `make "
        "figures`. Subsets: the authors' own draws (`robotsp.paper.subsets`); the TSP study uses the first n "
        "holes as the paper did. Configuration counts compare the paper's Step 2 graph nodes, which count "
        "the home twice, with ours plus those two. A blank *within* is a number compared, not judged (CPU "
        "times on another machine and implementation; the baselines). "
        f"{_JUDGED_TIMES if (df['quantity'] == OUR_STEP3).any() else _OWN_TIMES} "
        "Step 1 of RoboTSP and of TSP in C-space is the paper's own 2-opt (`paper_two_opt`), which "
        "ends on the file's six TSP-study tours from the file's own hole positions. It breaks exact ties "
        "between equal lengths (the holes lie on a grid) by the coordinates' last bits, and the paper's "
        "RoboTSP took its Step 1 points from forward kinematics of IK solutions, bits we cannot reproduce: "
        "at 25 holes our RoboTSP visits the paper's own configurations (the same C-space cost), at larger "
        "sizes another of the tours those ties allow. Our own Step 3's times are split into straight legs "
        "and legs around an obstacle: see the Step 3 split at the end.",
        "",
    ]
    if provenance_line:
        lines += [provenance_line, ""]
    s = summary(df).reset_index()
    lines += [
        "## Summary",
        "",
        "| study | quantity | tolerance | cells | within | outside |",
        "|---|---|---|---|---|---|",
    ]
    for r in s.itertuples():
        lines.append(
            f"| {r.study} | {r.quantity} ({r.variants}) | {_tolerance(r.tolerance)} | {r.cells} | {r.within} "
            f"| {r.outside} |"
        )
    for study, part in df.groupby("study", sort=False):
        head = "| quantity | variant | n | paper | ours | difference | within | why |"
        lines += ["", f"## {study}", "", head, "|---" * 8 + "|"]
        for r in part.itertuples():
            diff = "" if not np.isfinite(r.difference) else f"{r.difference:+.1%}"
            lines.append(
                f"| {r.quantity} | {r.variant} | {r.n} | {_fmt(r.paper)} | {_fmt(r.ours)} | {diff} "
                f"| {r.within} | {r.why} |"
            )
    if split is not None and len(split):
        lines += _split_section(df, split)
    return "\n".join(lines + (draws.section() if draws is not None else [])) + "\n"


def figure(df: pd.DataFrame):
    """Ours against the paper, relative difference per cell, one panel per judged quantity, its tolerance
    shaded: where the reproduction stands at a glance."""
    import matplotlib.pyplot as plt

    judged = df[df["within"] != ""]
    groups = list(judged.groupby(["study", "quantity"], sort=False))
    fig, axes = plt.subplots(1, len(groups), figsize=(3.0 * len(groups), 3.2), layout="constrained",
                             squeeze=False)  # fmt: skip
    for ax, ((study, quantity), part) in zip(axes[0], groups, strict=True):
        tols = [t for t in dict.fromkeys(part["tolerance"]) if t != FAILURE]  # failures: judged, not banded
        if tols:
            ax.axhspan(-100 * tols[0], 100 * tols[0], color="C2", alpha=0.15, lw=0, label=_tolerance(tols[0]))
        for k, (variant, v) in enumerate(part.groupby("variant", sort=False)):
            ok = v["within"] == "yes"
            y = 100 * v["difference"].fillna(0.0)
            ax.plot(v["n"][ok], y[ok], "o", color=f"C{k % 10}", ms=4, label=str(variant))
            ax.plot(v["n"][~ok], y[~ok], "x", color=f"C{k % 10}", ms=7, mew=2)
        ax.axhline(0, color="k", lw=0.8)
        ax.set_title(f"{study}: {quantity.split(':')[0]}", fontsize=9)
        ax.set_xlabel("holes")
        ax.set_ylabel("ours vs paper [%]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    return fig


def write_markdown(df: pd.DataFrame, path, split: pd.DataFrame | None = None,
                   draws: SharedDraws | None = None) -> Path:  # fmt: skip
    """Write the report's Markdown (``markdown``) to ``path``, naming the commit it was made at, and its
    provenance sidecar beside it; return the path."""
    from . import provenance

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    state = provenance.git_state()
    line = f"Made at commit `{state.commit or 'unknown'}`{' (uncommitted changes)' if state.dirty else ''}."
    path.write_text(markdown(df, line, split, draws), encoding="utf-8")
    provenance.write_sidecar(path)
    return path
