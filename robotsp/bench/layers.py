"""Table I: valid configurations by free-DoF step size × number of holes (the paper's Denso VS060 and drill,
ours vs the paper's), with the holes each step leaves unreachable."""

from __future__ import annotations

import numpy as np

from robotsp import paper
from robotsp.cell import default_cell
from robotsp.experiments import subset
from robotsp.layers import compute_layers
from robotsp.paper import DIVISORS, HOME_NODES, SIZES, step_label
from robotsp.results import relative_gap
from robotsp.robot_registry import DEFAULT_ROBOT
from robotsp.tasks import airbus_panel

STEPS = {step_label(d): d for d in DIVISORS}


def configuration_counts(tasks=None, cell=None, sizes=SIZES, steps=STEPS, seed: int = 0) -> dict:
    """{step label: ([count for each size], holes without any configuration)}; the n holes are the paper's
    own subsets (``experiments.subset``), the cell the paper's."""
    tasks = tasks or airbus_panel()
    cell = cell or default_cell()
    targets = cell.targets(tasks)
    out = {}
    for label, div in steps.items():
        L = compute_layers(targets, cell.robot, np.pi / div, skip_unreachable=True)
        counts = [int(L.counts[np.isin(L.targets, subset(tasks, n, seed).indices)].sum()) for n in sizes]
        out[label] = (counts, len(L.skipped))
    return out


def run() -> list[str]:
    counts = configuration_counts()
    ref = paper.configurations().pivot(index="step_label", columns="n", values="num_configurations")
    head = f"{DEFAULT_ROBOT}, the paper's cell: ours + {HOME_NODES} home nodes (paper); the paper's subsets"
    lines = [head,
             "step     " + "".join(f"{n:>14}" for n in SIZES) + "  worst vs paper  unreachable"]  # fmt: skip
    worst_all = 0.0
    for label, (row, unreachable) in counts.items():
        ours = [c + HOME_NODES for c in row]
        theirs = [int(ref.at[label, n]) for n in SIZES]
        cells = "".join(f"{c:>7} ({p:>5})" for c, p in zip(ours, theirs, strict=True))
        worst = max((relative_gap(c, p) for c, p in zip(ours, theirs, strict=True)), key=abs)
        worst_all = max(worst_all, abs(worst))
        lines.append(f"{label:<8} {cells} {100 * worst:+8.2f} % {unreachable:>6}")
    lines.append(f"largest difference over the 36 cells: {100 * worst_all:.2f} % (goal: within ±1 %)")
    return lines
