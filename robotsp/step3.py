"""Step 3 that does not give up on a leg: plan the legs, forbid the configuration pairs the planner could
not connect and re-run Step 2, move a target that cannot be connected from any of its configurations to
another place in the order (and only then, if asked, drop it); and planner-aware sequencing: re-run Step 2
on execution time (straight-line durations, the planned duration of each leg that needed RRT-Connect) until
it stops changing. Every budget counts work (planner iterations, repair and sequencing rounds), never
seconds."""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field, replace
from enum import Enum

import numpy as np

from .execution import LegPlanner, PlannedLeg
from .metrics import pairwise_cost
from .planning import PathKind, PlanBudget
from .problem import Problem
from .robot import RobotWorker
from .sequence import BlockedError, shortest_layered_path
from .solution import Solution
from .timing import time_straight
from .validate import MAX_SEED, integer

HOME = -1  # the layer number of home, which is both the start and the end of the tour
#: Step 2 re-runs with forbidden pairs before Step 3 stops with the legs it could not plan
REPAIRS = 200
#: failed legs between two targets after which no pair of their configurations is tried again
TRIES = 4
#: rounds of planner-aware sequencing: runs of Step 2 with the planned (or guessed) costs
ROUNDS = 40
#: places in the order tried for a target that cannot be connected where it is
PLACES = 12
#: a leg planned only to see whether it is faster gets 1/EXPLORE of the planner's iterations
EXPLORE = 8
#: planned over straight-line duration assumed for a blocked straight line before any leg was planned
GUESS_RATIO = 1.5


@dataclass(frozen=True)
class Step3Options:
    """Work budgets of Step 3: per leg (``budget``), repairs, rounds of planner-aware sequencing, places
    tried for a target that cannot be connected; ``skip_unreachable`` drops such a target as a last resort."""

    budget: PlanBudget = field(default_factory=PlanBudget)
    repairs: int = REPAIRS
    rounds: int = ROUNDS
    places: int = PLACES
    skip_unreachable: bool = False

    def __post_init__(self):
        integer(self.repairs, "Step 3 repairs (Step 2 re-runs)", low=0)
        integer(self.rounds, "Step 3 rounds of planner-aware sequencing", low=0)
        integer(self.places, "Step 3 places tried per unconnectable target", low=1)


class _Edge(Enum):
    """What Step 2 is told of a configuration pair beyond its metric cost."""

    BLOCKED = "blocked"  # the planner could not connect it: +inf
    PLANNED = "planned"  # planned with RRT-Connect: its planned duration
    GUESSED = "guessed"  # straight line blocked, not planned yet: its straight duration times the typical
    # planned-over-straight ratio


class _Legs:
    """Planned legs keyed by (layer, configuration, layer, configuration), each planned once, and what
    Step 2 is told of each pair (blocked, planned, or guessed) beyond its metric cost."""

    def __init__(self, problem: Problem, planner: LegPlanner, seed: int):
        self.problem, self.planner, self.seed = problem, planner, seed
        self.done: dict[tuple[int, int, int, int], PlannedLeg] = {}
        self.edges: dict[tuple[int, int], dict[tuple[int, int], tuple[_Edge, float]]] = {}
        self.ratios: list[float] = []  # planned over straight duration of every RRT-Connect leg
        self.misses: dict[frozenset, int] = {}  # failed legs between two targets (layers)

    def config(self, layer: int, i: int) -> np.ndarray:
        return self.problem.home if layer == HOME else self.problem.layers.layer(layer)[i]

    def _tell(self, key, edge: _Edge, cost: float) -> None:
        self.edges.setdefault(key[::2], {})[key[1::2]] = (edge, cost)

    def duration(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """(len(A), len(B)) straight-line durations: what planner-aware Step 2 minimises, with overrides."""
        r = self.problem.robot
        return pairwise_cost("linear", A, B, velocity=r.velocity, acceleration=r.acceleration,
                             weights=r.joint_weights)  # fmt: skip

    def plan(self, key: tuple[int, int, int, int], budget: PlanBudget | None = None) -> PlannedLeg:
        """The leg ``key``, planned (seeded by the seed and the pair; within ``budget``, default the
        planner's) the first time it is asked for."""
        if key not in self.done:
            la, ia, lb, ib = key
            seed = int(np.random.SeedSequence([self.seed, la + 1, ia, lb + 1, ib]).generate_state(1)[0])
            qa, qb = self.config(la, ia), self.config(lb, ib)
            leg = self.planner.plan(qa, qb, seed % MAX_SEED, budget)
            self.done[key] = leg
            if leg.failed:  # no path in the budget, or no timing: either way, another pair is needed
                self._tell(key, _Edge.BLOCKED, np.inf)
                two = frozenset((la, lb))
                self.misses[two] = self.misses.get(two, 0) + 1
                if self.misses[two] == TRIES and la != lb:
                    self._block_all(la, lb)
            elif leg.kind is PathKind.RRT_CONNECT:
                r = self.problem.robot
                straight = time_straight(qa, qb, r.velocity, r.acceleration).duration
                ratio = leg.trajectory.duration / straight if straight > 0 else 1.0
                self.ratios.append(ratio)
                self._tell(key, _Edge.PLANNED, leg.trajectory.duration)
        return self.done[key]

    def _block_all(self, la: int, lb: int) -> None:
        """Forbid every pair of configurations between two targets, both ways: they cannot be neighbours."""
        for a, b in ((la, lb), (lb, la)):
            m = [1 if x == HOME else len(self.problem.layers.layer(x)) for x in (a, b)]
            told = self.edges.setdefault((a, b), {})
            for ij in itertools.product(range(m[0]), range(m[1])):
                leg = self.done.get((a, ij[0], b, ij[1]))
                if leg is None or leg.failed:  # a pair planned already stays as it is
                    told[ij] = (_Edge.BLOCKED, np.inf)

    def guess(self, key: tuple[int, int, int, int]) -> bool:
        """Whether Step 2 already knew enough of the pair ``key`` to plan it now: True if it was planned or
        guessed before, or its straight line is free (then it is planned, cheaply); else False, and Step 2
        is told its cost times the median scale of the legs planned so far."""
        if key in self.done or key[1::2] in self.edges.get(key[::2], {}):
            return True
        qa, qb = self.config(*key[:2]), self.config(*key[2:])
        if self.planner.straight_free(qa, qb):
            self.plan(key)
            return True
        ratio = float(np.median(self.ratios)) if self.ratios else GUESS_RATIO
        self._tell(key, _Edge.GUESSED, float(self.duration(qa[None], qb[None])[0, 0]) * ratio)
        return False

    def overrides(self, rows: np.ndarray, aware: bool) -> dict:
        """Step 2's edge overrides for the order ``rows``: +inf for a blocked pair; with ``aware``, the
        planned and guessed costs too."""
        stops = [HOME, *(int(r) for r in rows), HOME]
        out = {}
        for i, pair in enumerate(zip(stops[:-1], stops[1:])):
            told = [
                (x, y, c)
                for (x, y), (e, c) in self.edges.get(pair, {}).items()
                if aware or e is _Edge.BLOCKED
            ]
            if told:
                t = np.array(told, dtype=float)
                out[i] = (t[:, 0].astype(np.intp), t[:, 1].astype(np.intp), t[:, 2])
        return out


def _keys(rows: np.ndarray, choice: np.ndarray) -> list[tuple[int, int, int, int]]:
    stops = [(HOME, 0), *zip((int(r) for r in rows), (int(c) for c in choice)), (HOME, 0)]
    return [(*a, *b) for a, b in zip(stops[:-1], stops[1:])]


@dataclass
class _Search:
    """The state of Step 3's search: the order (layer rows), the choice per target, what it did."""

    legs: _Legs
    rows: np.ndarray
    choice: np.ndarray
    options: Step3Options
    repaired: int = 0
    reruns: int = 0
    planning_rounds: int = 0
    relocated: list = field(default_factory=list)
    dropped: list = field(default_factory=list)
    dp_cpu: float = 0.0

    def step2(self, rows: np.ndarray, aware: bool) -> np.ndarray:
        """Step 2 for ``rows`` with the known pairs; BlockedError when no path avoids the blocked ones."""
        t0 = time.process_time()
        p = self.legs.problem
        try:
            best = shortest_layered_path(
                [p.layers.layer(r) for r in rows],
                p.home,
                p.home,
                self.legs.duration if aware else p.cost,
                overrides=self.legs.overrides(rows, aware),
            )
        finally:
            self.dp_cpu += time.process_time() - t0
        return best.choice

    def failures(self) -> list[int]:
        """Plan every leg of the current sequence (each pair once); the legs that could not be connected."""
        keys = _keys(self.rows, self.choice)
        return [k for k, key in enumerate(keys) if self.legs.plan(key).failed]

    def repair(self) -> bool:
        """Plan, forbid what could not be connected, re-run Step 2 (moving or dropping a target it cannot
        reach), until every leg is planned (True) or the repairs run out or nothing avoids a pair (False)."""
        while True:
            failed = self.failures()
            if not failed:
                return True
            if self.reruns >= self.options.repairs:
                return False
            self.repaired += len(failed)
            self.reruns += 1
            try:
                self.choice = self.step2(self.rows, aware=False)
            except BlockedError as e:
                if not self._move_around(e.layer):
                    return False

    def _move_around(self, position: int) -> bool:
        """The target at ``position`` (or before the end) cannot be connected to its neighbours: try it
        at the PLACES cheapest other places of the order (task-space insertion cost); else drop it if
        allowed. True if Step 2 then has a path."""
        n = len(self.rows)
        for k in dict.fromkeys([min(position, n - 1), max(position - 1, 0)]):
            target, rest = self.rows[k], np.delete(self.rows, k)
            for place in self._places(target, rest, k):
                rows = np.insert(rest, place, target)
                try:
                    choice = self.step2(rows, aware=False)
                except BlockedError:
                    continue
                self.rows, self.choice = rows, choice
                self.relocated.append(int(self.legs.problem.layers.targets[target]))
                return True
        if not self.options.skip_unreachable or n <= 1:
            return False
        k = min(position, n - 1)
        saved = self.rows, self.choice, list(self.dropped)
        self.dropped.append(int(self.legs.problem.layers.targets[self.rows[k]]))
        self.rows = np.delete(self.rows, k)
        try:
            self.choice = self.step2(self.rows, aware=False)
        except BlockedError as e:
            if not self._move_around(e.layer):
                self.rows, self.choice, self.dropped = saved
                return False
        return True

    def _places(self, target: int, rest: np.ndarray, was: int) -> np.ndarray:
        """Insertion places for ``target`` into ``rest`` other than where it was, cheapest first."""
        pts = self.legs.problem.task_points()  # row 0: home, row r + 1: layer r
        tour = np.concatenate([[0], rest + 1, [0]])
        a, b, t = pts[tour[:-1]], pts[tour[1:]], pts[target + 1]
        extra = np.linalg.norm(a - t, axis=1) + np.linalg.norm(t - b, axis=1) - np.linalg.norm(a - b, axis=1)
        order = np.argsort(extra, kind="stable")
        return order[order != was][: self.options.places]

    def execution_time(self) -> float:
        return float(sum(self.legs.done[k].trajectory.duration for k in _keys(self.rows, self.choice)))


def plan_motion(
    solution: Solution,
    problem: Problem,
    *,
    seed: int = 0,
    options: Step3Options | None = None,
    worker: RobotWorker | None = None,
) -> Solution:
    """Step 3 for a solution of ``problem``: every leg planned (repairing Step 2 around pairs the planner
    cannot connect), then planner-aware sequencing for the execution time. The solution records in
    ``step3`` the legs repaired, targets moved or dropped, rounds, and the execution time before and after
    planner-aware sequencing. If some leg cannot be planned the result is incomplete, naming them."""
    if not solution.solved:
        return solution
    options = options or Step3Options()
    planner = LegPlanner(problem.robot, options.budget, worker=worker)
    index = {int(t): r for r, t in enumerate(problem.layers.targets)}
    rows = np.array([index[int(t)] for t in solution.order], dtype=np.intp)
    layers, choice = problem.layers.including(rows, solution.configurations)  # e.g. refined angles
    problem = replace(problem, layers=layers)
    legs = _Legs(problem, planner, seed)
    s = _Search(legs, rows, choice, options)
    complete = s.repair()
    before = s.execution_time() if complete else None
    rounds, converged = 0, False
    if complete:
        rounds, converged = _planner_aware(s)
    s.failures()  # every leg of the sequence kept is planned (a no-op when complete)
    return _result(solution, problem, s, before, (rounds, converged), planner.cpu)


def _planner_aware(s: _Search) -> tuple[int, bool]:
    """Re-run Step 2 with the planned legs' costs (a pair whose straight line is blocked and that is not
    planned yet costs its guess), check the straight lines of the pairs it picks and plan those it picks
    with a guess, and repeat until Step 2 keeps its choice or the rounds run out; keep the fastest complete
    sequence. (rounds run, converged)."""
    best = (s.execution_time(), s.choice)
    rounds, converged = 0, False
    b = s.options.budget
    explore = replace(b, iterations=max(1, b.iterations // EXPLORE))
    while rounds < s.options.rounds:
        rounds += 1
        try:
            choice = s.step2(s.rows, aware=True)
        except BlockedError:  # cannot happen: the kept sequence's legs are all planned, so its cost is finite
            break
        if np.array_equal(choice, s.choice):
            converged = True
            break
        keys = _keys(s.rows, choice)
        if not all([s.legs.guess(k) for k in keys]):  # every pair checked (a list, not a short circuit)
            continue  # Step 2 again, with the guesses of the pairs it picked
        s.planning_rounds += 1
        for k in keys:
            s.legs.plan(k, explore)
        if any(s.legs.done[k].failed for k in keys):
            continue
        s.choice = choice
        if s.execution_time() < best[0]:
            best = (s.execution_time(), s.choice)
    s.choice = best[1]
    return rounds, converged


def _result(solution: Solution, problem: Problem, s: _Search, before, rounds, cpu: dict) -> Solution:
    stage = {k: v for k, v in solution.stage_cpu.items() if k != "ik"}
    stage.update({"plan": cpu["plan"], "timeparam": cpu["timeparam"], "repair": s.dp_cpu})
    new = problem.solution(solution.method, s.rows, s.choice, stage, info=dict(solution.info))
    keys, labels = _keys(s.rows, s.choice), new.leg_labels()
    legs = tuple(s.legs.done[key].leg(k, *labels[k]) for k, key in enumerate(keys))
    done = replace(new, legs=legs, skipped=tuple(sorted({*new.skipped, *s.dropped})))
    after = done.execution_time
    record = {
        "legs_repaired": s.repaired,
        "step2_reruns": s.reruns,
        "legs_planned": len(s.legs.done),
        "targets_moved": s.relocated,
        "targets_dropped": s.dropped,
        "rounds": rounds[0],
        "planning_rounds": s.planning_rounds,
        "converged": rounds[1],
        "execution_time_before": before,
        "execution_time_after": after,
        "iterations_per_leg": s.legs.planner.budget.iterations,
    }
    return replace(done, step3=record)
