"""Table I: valid configurations by free-DoF step size × number of holes (UR5 + drill vs the paper's Denso)."""
from __future__ import annotations

import numpy as np

from robotsp.ik import compute_layers
from robotsp.robot import load_robot
from robotsp.scene import default_scene
from robotsp.tasks import airbus_panel

SIZES = (25, 50, 100, 150, 200, 245)
STEPS = {"pi": 1, "pi/2": 2, "pi/3": 3, "pi/4": 4, "pi/6": 6, "pi/12": 12}
PAPER = {  # the paper's Table I (Denso VS060)
    "pi": (235, 538, 1044, 1548, 2071, 2495), "pi/2": (344, 816, 1598, 2368, 3094, 3779),
    "pi/3": (481, 1170, 2287, 3362, 4424, 5418), "pi/4": (623, 1505, 2939, 4377, 5668, 6990),
    "pi/6": (952, 2236, 4417, 6528, 8471, 10421), "pi/12": (1934, 4428, 8724, 12981, 16811, 20720),
}


def configuration_counts(tasks=None, robot=None, sizes=SIZES, steps=STEPS, seed: int = 0) -> dict:
    """{step label: [count for each size]}; the n holes are a seeded random subset (all for n = len)."""
    tasks = tasks or airbus_panel()
    robot = robot or load_robot("ur5", default_scene(tasks))
    out = {}
    for label, div in steps.items():
        L = compute_layers(tasks, robot, np.pi / div)
        counts = L.counts
        out[label] = [int(counts[np.sort(np.random.default_rng(seed).choice(len(tasks), n, replace=False))].sum())
                      if n < len(tasks) else int(counts.sum()) for n in sizes]
    return out


def run() -> list[str]:
    counts = configuration_counts()
    lines = ["step     " + "".join(f"{n:>14}" for n in SIZES)]
    for label, row in counts.items():
        cells = "".join(f"{c:>7} ({p:>5})" for c, p in zip(row, PAPER[label]))
        lines.append(f"{label:<8} {cells}")
    lines.append("ours (paper, Denso VS060); random subsets, seed 0")
    return lines
