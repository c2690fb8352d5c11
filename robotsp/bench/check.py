"""robotsp check against broken files: of 10,000+ generated broken trajectories and solutions, how many pass.

A valid pair of files (a solution of a few panel holes and its trajectory, sampled at several steps, written
with 6-9 decimals, trailing zeros trimmed or not, the motion slowed down) is broken in one of the ways of
BREAKS; every broken pair must be refused (exit 2) or fail (exit 1). The goal: none passes."""

from __future__ import annotations

import copy
import json
import random
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

#: broken cases the benchmark generates, and the sampling steps (s) of its valid trajectories
CASES = 10_000
STEPS = (0.04, 0.05, 0.08)


@dataclass
class Draft:
    """A pair of files before they are written: the solution's JSON object, the samples and how they are
    written (decimals, trailing zeros trimmed)."""

    solution: dict
    t: np.ndarray
    q: np.ndarray
    segment: np.ndarray
    decimals: int = 6
    trim: bool = False
    lines: list[str] = field(default_factory=list)
    bounds: tuple = ((), ())  # the joints' (lower, upper) limits

    def rows(self) -> list[str]:
        """The CSV lines: header, then one per sample."""
        if self.lines:
            return self.lines
        d = self.q.shape[1]
        header = ",".join(["t", *[f"q{k + 1}" for k in range(d)], "segment"])
        fmt = f"{{:.{self.decimals}f}}"

        def cell(v: float) -> str:
            s = fmt.format(v)
            return s.rstrip("0").rstrip(".") if self.trim and "." in s else s

        data = np.column_stack([self.t, self.q])
        return [header, *(",".join(map(cell, r)) + f",{int(s)}" for r, s in zip(data, self.segment))]

    def files(self) -> tuple[str, str]:
        """(solution text, trajectory text)."""
        return json.dumps(self.solution), "\n".join(self.rows()) + "\n"


class Base:
    """A valid solution and its samples in the default cell (with the checker's model, built once), from
    which valid drafts are drawn and broken."""

    def __init__(self, targets: int = 4, seed: int = 1):
        from robotsp import default_cell, solve
        from robotsp.check import FclModel
        from robotsp.execution import execute
        from robotsp.tasks import airbus_panel

        self.cell = default_cell()
        tasks = self.cell.targets(airbus_panel().sample(targets, seed=seed))
        self.solution = execute(solve(tasks, self.cell), self.cell.robot, seed=0)
        assert self.solution.complete
        self.model = FclModel(self.cell.robot, self.cell.obstacles)
        self.samples = {dt: self.solution.sample(dt) for dt in STEPS}

    @cached_property
    def record(self) -> dict:
        return self.solution.to_dict()

    def valid(self, rng: random.Random, *, slow: bool = True) -> Draft:
        """A valid draft: a sampling step, 6-9 decimals, trimmed or not, the motion slowed by up to 50 %."""
        t, q, seg = self.samples[rng.choice(STEPS)]
        s = rng.uniform(1.0, 1.5) if slow else 1.0
        sol = copy.deepcopy(self.record)
        sol["execution_time"] *= s
        for leg in sol["segments"]:
            leg["duration"] *= s
        bounds = (self.model.lower, self.model.upper)
        return Draft(sol, t * s, q.copy(), seg.copy(), rng.randint(6, 9), rng.random() < 0.5, bounds=bounds)

    def verdict(self, solution_text: str, trajectory_text: str) -> int:
        """The exit code ``robotsp check`` gives the two files: 0 pass, 1 a violation, 2 refused."""
        from robotsp.check import check, parse_solution, parse_trajectory
        from robotsp.errors import InputError

        try:
            sol = parse_solution(solution_text)
            samples = parse_trajectory(trajectory_text)
            with np.errstate(all="ignore"):
                report = check(sol, samples, self.cell, model=self.model)
        except InputError:
            return 2
        return 0 if report.passed else 1


# --------------------------------------------------------------------------- ways to break a pair of files
def _inner(d: Draft, rng: random.Random) -> int:
    """A sample index away from both ends."""
    return rng.randrange(1, len(d.t) - 1)


def _field(d: Draft, rng: random.Random, text: str, numeric_only: bool = True) -> Draft:
    """One field of one sample line replaced by ``text``."""
    lines = d.rows()
    n = rng.randrange(1, len(lines))
    fields = lines[n].split(",")
    fields[rng.randrange(len(fields) - (1 if numeric_only else 0))] = text
    lines[n] = ",".join(fields)
    d.lines = lines
    return d


def jump(d: Draft, rng) -> Draft:
    """One joint jumps 0.1-0.5 rad at one sample, the values written with trailing zeros trimmed (so that
    some columns look coarse)."""
    d.q[_inner(d, rng), rng.randrange(d.q.shape[1])] += rng.choice((-1, 1)) * rng.uniform(0.1, 0.5)
    d.trim = True
    return d


def not_finite(d: Draft, rng) -> Draft:
    return _field(d, rng, rng.choice(("nan", "NaN", "inf", "-inf", "Infinity", "+nan")))


def not_a_number(d: Draft, rng) -> Draft:
    bad = ("", "abc", "0.000_001", "1e", "--1", "0x1p3", "1.2.3", "١", "1e5000", "1d3", "True", "None", "½")
    return _field(d, rng, rng.choice(bad))


def huge(d: Draft, rng) -> Draft:
    big = (
        f"{rng.uniform(1e6, 1e300):.6e}",
        "-" + "9" * rng.randint(7, 400),
        "1" * rng.randint(7, 400) + ".5",
    )
    return _field(d, rng, rng.choice(big))


def bad_segment(d: Draft, rng) -> Draft:
    lines = d.rows()
    n = rng.randrange(1, len(lines))
    lines[n] = lines[n].rsplit(",", 1)[0] + "," + rng.choice(("-1", "1.5", "x", "99999999", "1e3", ""))
    d.lines = lines
    return d


def comment_line(d: Draft, rng) -> Draft:
    lines = d.rows()
    lines.insert(rng.randrange(1, len(lines) + 1), rng.choice(("# a comment", "#", "// note", "t,q1")))
    d.lines = lines
    return d


def ragged(d: Draft, rng) -> Draft:
    lines = d.rows()
    n = rng.randrange(1, len(lines))
    fields = lines[n].split(",")
    if rng.random() < 0.5:
        del fields[rng.randrange(len(fields))]
    else:
        fields.insert(rng.randrange(len(fields)), "0")
    lines[n] = ",".join(fields)
    d.lines = lines
    return d


def backwards(d: Draft, rng) -> Draft:
    n = _inner(d, rng)
    d.t[[n, n + 1]] = d.t[[n + 1, n]]
    return d


def faster(d: Draft, rng) -> Draft:
    """The whole motion 3-200 % faster, its stated times scaled alike (so only the limits can catch it)."""
    f = rng.uniform(1.03, 3.0)
    d.t /= f
    d.solution["execution_time"] /= f
    for leg in d.solution["segments"]:
        leg["duration"] /= f
    return d


def stated_time(d: Draft, rng) -> Draft:
    d.solution["execution_time"] += rng.choice((-1, 1)) * rng.uniform(1e-3, 10.0)
    return d


def leg_duration(d: Draft, rng) -> Draft:
    leg = rng.choice(d.solution["segments"])
    leg["duration"] += rng.choice((-1, 1)) * rng.uniform(1e-3, 1.0)
    return d


def target_moved(d: Draft, rng) -> Draft:
    k = rng.randrange(len(d.solution["order"]))
    v = np.array([rng.gauss(0, 1) for _ in range(3)])
    p = np.asarray(d.solution["targets"]["positions"][k]) + rng.uniform(1e-3, 0.1) * v / np.linalg.norm(v)
    d.solution["targets"]["positions"][k] = p.tolist()
    return d


def direction_turned(d: Draft, rng) -> Draft:
    k = rng.randrange(len(d.solution["order"]))
    u = np.asarray(d.solution["targets"]["directions"][k])
    w = np.cross(u, [rng.gauss(0, 1) for _ in range(3)])
    a = rng.uniform(0.01, np.pi)
    turned = np.cos(a) * u + np.sin(a) * w / np.linalg.norm(w)
    d.solution["targets"]["directions"][k] = turned.tolist()
    return d


def configuration_changed(d: Draft, rng) -> Draft:
    k = rng.randrange(len(d.solution["order"]))
    d.solution["configurations"][k][rng.randrange(d.q.shape[1])] += rng.choice((-1, 1)) * rng.uniform(0.01, 1)
    return d


def past_limit(d: Draft, rng) -> Draft:
    n, k = _inner(d, rng), rng.randrange(d.q.shape[1])
    lo, hi = d.bounds
    d.q[n, k] = hi[k] + rng.uniform(1e-4, 0.1) if rng.random() < 0.5 else lo[k] - rng.uniform(1e-4, 0.1)
    return d


def away_from_home(d: Draft, rng) -> Draft:
    d.q[rng.choice((0, -1)), rng.randrange(d.q.shape[1])] += rng.choice((-1, 1)) * rng.uniform(1e-3, 0.5)
    return d


def stop_dropped(d: Draft, rng) -> Draft:
    """The last sample of a leg that ends at a target removed."""
    k = rng.randrange(len(d.solution["order"]))
    n = int(np.flatnonzero(d.segment == k)[-1])
    d.t, d.q, d.segment = (np.delete(a, n, axis=0) for a in (d.t, d.q, d.segment))
    return d


def order_repeated(d: Draft, rng) -> Draft:
    order = d.solution["order"]
    i, j = rng.sample(range(len(order)), 2)
    order[i] = order[j]
    return d


def order_typed(d: Draft, rng) -> Draft:
    order = d.solution["order"]
    i = rng.randrange(len(order))
    order[i] = rng.choice((str(order[i]), float(order[i]) + 0.5, True, None, [order[i]], -1 - order[i]))
    return d


def order_short(d: Draft, rng) -> Draft:
    del d.solution["order"][rng.randrange(len(d.solution["order"]))]
    return d


def solution_not_finite(d: Draft, rng) -> Draft:
    key = rng.choice(("configurations", "positions", "directions", "execution_time", "duration", "home"))
    value = rng.choice((float("nan"), float("inf"), -float("inf")))
    s = d.solution
    if key == "execution_time":
        s[key] = value
    elif key == "duration":
        rng.choice(s["segments"])["duration"] = value
    elif key == "home":
        s["home"][rng.randrange(len(s["home"]))] = value
    else:
        rows = s[key] if key == "configurations" else s["targets"][key]
        row = rng.choice(rows)
        row[rng.randrange(len(row))] = value
    return d


def solution_shape(d: Draft, rng) -> Draft:
    s = d.solution
    choice = rng.randrange(6)
    if choice == 0:  # a joint more or less in one configuration
        row = rng.choice(s["configurations"])
        row.append(0.0) if rng.random() < 0.5 else row.pop()
    elif choice == 1:  # null arrays
        s[rng.choice(("configurations", "home", "order"))] = None
    elif choice == 2:  # text where numbers go
        row = rng.choice(s["configurations"])
        row[rng.randrange(len(row))] = rng.choice(("0.5", "x", ""))
    elif choice == 3:  # targets ragged
        rng.choice(s["targets"]["positions"]).pop()
    elif choice == 4:  # a bool for a number
        s["execution_time"] = rng.choice((True, False, "12.5", [1.0]))
    else:  # nested deep
        s["configurations"] = "@DEEP@"
    return d


def solution_text(d: Draft, rng) -> tuple[str, str]:
    sol, traj = d.files()
    depth = rng.choice((40, 5_000, 50_000))
    kind = rng.randrange(5)
    if kind == 0:
        sol = sol[: rng.randrange(len(sol))]
    elif kind == 1:
        sol = rng.choice(("[]", "1", '"x"', "null", ""))
    elif kind == 2:
        sol = sol.replace('"order": [', '"order": [' + "9" * rng.randint(16, 5000) + ", ", 1)
    elif kind == 3:
        sol = sol.replace(
            '"configurations": [', '"configurations": ' + "[" * depth + "]" * depth + ', "x": [', 1
        )
    else:
        sol = sol.replace('"status": "complete"', '"status": ' + rng.choice(('"planned"', "null", "1")), 1)
    return sol, traj


#: the ways to break a valid pair of files, each with the exit code it must give (1 a violation, 2 refused)
BREAKS: dict[str, tuple[Callable, int]] = {
    "jump": (jump, 1),
    "not finite": (not_finite, 2),
    "not a number": (not_a_number, 2),
    "huge": (huge, 2),
    "bad segment": (bad_segment, 2),
    "comment line": (comment_line, 2),
    "ragged": (ragged, 2),
    "backwards": (backwards, 1),
    "faster": (faster, 1),
    "stated time": (stated_time, 1),
    "leg duration": (leg_duration, 1),
    "target moved": (target_moved, 1),
    "direction turned": (direction_turned, 1),
    "configuration changed": (configuration_changed, 1),
    "past limit": (past_limit, 1),
    "away from home": (away_from_home, 1),
    "stop dropped": (stop_dropped, 1),
    "order repeated": (order_repeated, 2),
    "order typed": (order_typed, 2),
    "order short": (order_short, 2),
    "solution not finite": (solution_not_finite, 2),
    "solution shape": (solution_shape, 2),
    "solution text": (solution_text, 2),
}


def broken(base: Base, name: str, rng: random.Random) -> tuple[str, str]:
    """The files of a valid draft broken the way ``name`` says."""
    make, _ = BREAKS[name]
    d = base.valid(rng, slow=name != "faster")
    out = make(d, rng)
    sol, traj = out if isinstance(out, tuple) else out.files()
    if "@DEEP@" in sol:
        depth = rng.choice((40, 5_000, 50_000))
        sol = sol.replace('"@DEEP@"', "[" * depth + "]" * depth)
    return sol, traj


def run() -> list[str]:
    base = Base()
    rng = random.Random(0)
    passed, codes, wrong = Counter(), Counter(), Counter()
    valid = sum(base.verdict(*base.valid(rng).files()) == 0 for _ in range(20))
    names = list(BREAKS)
    for k in range(CASES):
        name = names[k % len(names)]
        code = base.verdict(*broken(base, name, rng))
        codes[code] += 1
        passed[name] += code == 0
        wrong[name] += code != BREAKS[name][1]
    return [
        f"valid pairs passing: {valid} of 20 (the generator makes valid files)",
        f"broken cases: {CASES:,} in {len(names)} ways; exit 2 {codes[2]:,}, exit 1 {codes[1]:,}, "
        f"passed {codes[0]} (goal 0)",
        "other exit code than expected: " + (", ".join(f"{n} {c}" for n, c in wrong.items() if c) or "none"),
    ]
