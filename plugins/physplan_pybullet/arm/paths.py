"""Collision-free joint-space paths of the arm: OMPL's geometric planners, then a fine re-check and shortcuts.

One query (:func:`plan_path`):

1. The straight line from start to goal, checked at ``fine_resolution``: when
   it is free it is the path (no planner call).
2. Otherwise an OMPL planner (RRTConnect by default, BITstar on request)
   searches with the checker as its validity test, states along its edges
   checked every ``coarse_resolution`` [rad]. OMPL's resolution setting is a
   *fraction of the space's extent* (13.4 rad for the Panda, so its 1 %
   default is 0.134 rad, through which a held object can pass another): the
   fraction is computed from the resolution in radians.
3. Every edge is re-checked every ``fine_resolution`` [rad] (0.01 by default);
   an edge that fails is replaced by a new planner query between its two ends
   planned at the fine resolution.
4. Shortcuts: random pairs of points along the path are joined when the
   segment between them is free at the fine resolution.

Every state of the returned path and every segment between its waypoints is
free at the fine resolution (consecutive checked states at most
``fine_resolution`` apart in the Euclidean norm, so no joint moves more).

Determinism: all randomness comes from the caller's numpy ``Generator``. The
shortcuts draw from it directly; each OMPL query reseeds OMPL's global random
generator with a seed drawn from it and builds its ``SimpleSetup`` and
planner afresh, so their samplers are created after the seed. Measured: the
same query repeats exactly in the same process after other queries with
other seeds, and in a fresh process. Budgets count collision checks, never
seconds.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import numpy.typing as npt
from physplan.errors import PlanningError

from physplan_pybullet.arm.arm import ARM_JOINTS, JointLimits

__all__ = [
    "PLANNERS",
    "PathBudget",
    "PathResult",
    "PathStatus",
    "first_collision",
    "plan_path",
    "segment_states",
]

PLANNERS = {"rrtconnect": "RRTConnect", "bitstar": "BITstar"}
"""physplan_pybullet.arm planner name → OMPL geometric planner class."""

Configuration = tuple[float, ...]
Checker = Callable[[Sequence[float]], bool]


class PathStatus(StrEnum):
    """How a path query ended."""

    SOLVED = "solved"
    START_IN_COLLISION = "start-in-collision"
    GOAL_IN_COLLISION = "goal-in-collision"
    NO_PATH = "no-path"


@dataclass(frozen=True)
class PathBudget:
    """What one path query may spend, in collision checks.

    :ivar planner_checks: checks the OMPL planner queries may make together (repairs included).
    :ivar simplify_checks: checks the shortcut phase may make.
    :ivar shortcut_attempts: most shortcut attempts.
    """

    planner_checks: int = 30_000
    simplify_checks: int = 4_000
    shortcut_attempts: int = 60

    def __post_init__(self) -> None:
        if self.planner_checks < 1 or self.simplify_checks < 0 or self.shortcut_attempts < 0:
            raise PlanningError(f"a path budget needs planner_checks >= 1 and no negative counts, got {self!r}")


@dataclass(frozen=True)
class PathResult:
    """The answer to one path query.

    :ivar status: solved, or why not.
    :ivar waypoints: joint configurations [rad] from start to goal (empty unless solved);
        the arm moves along straight lines between them.
    :ivar message: what happened, for a person.
    :ivar planner_calls: OMPL solve calls (0 when the straight line was free).
    :ivar planner_checks: collision checks made by OMPL.
    :ivar verify_checks: checks made re-checking edges at the fine resolution (straight line included).
    :ivar simplify_checks: checks made by the shortcut phase.
    :ivar planning_time: process CPU time of the straight-line check, the OMPL calls and the re-checks [s]
        (reported, never a limit).
    :ivar simplification_time: process CPU time of the shortcut phase [s].
    """

    status: PathStatus
    waypoints: tuple[Configuration, ...]
    message: str = ""
    planner_calls: int = 0
    planner_checks: int = 0
    verify_checks: int = 0
    simplify_checks: int = 0
    planning_time: float = 0.0
    simplification_time: float = 0.0

    @property
    def length(self) -> float:
        """Joint-space length of the path [rad] (Euclidean)."""
        return float(sum(math.dist(a, b) for a, b in itertools.pairwise(self.waypoints)))


def segment_states(
    a: Sequence[float] | npt.NDArray[np.float64], b: Sequence[float] | npt.NDArray[np.float64], resolution: float
) -> npt.NDArray[np.float64]:
    """States on the segment a→b at most ``resolution`` [rad] apart, end points included, in bisection order.

    Bisection order (the middle first, then the quarters...) finds a
    collision in the middle of a segment after few checks.
    """
    qa, qb = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    pieces = max(1, math.ceil(float(np.linalg.norm(qb - qa)) / resolution))
    order = _bisection_order(pieces)
    fractions = np.array(order, dtype=np.float64) / pieces
    return qa + fractions[:, None] * (qb - qa)


_ORDERS: dict[int, list[int]] = {}


def _bisection_order(pieces: int) -> list[int]:
    """0..pieces, the two ends first, then midpoints of ever smaller intervals (cached)."""
    if pieces not in _ORDERS:
        order = [pieces, 0]
        seen = {0, pieces}
        queue = [(0, pieces)]
        while queue:
            nxt = []
            for lo, hi in queue:
                if hi - lo < 2:
                    continue
                mid = (lo + hi) // 2
                if mid not in seen:
                    seen.add(mid)
                    order.append(mid)
                nxt += [(lo, mid), (mid, hi)]
            queue = nxt
        _ORDERS[pieces] = order
    return _ORDERS[pieces]


def first_collision(checker: Checker, waypoints: Sequence[Sequence[float]], resolution: float) -> int | None:
    """Index ``k`` of the first segment waypoints[k]→waypoints[k+1] with a state in collision, None if all are free."""
    for k in range(len(waypoints) - 1):
        if not _segment_free(checker, waypoints[k], waypoints[k + 1], resolution):
            return k
    if len(waypoints) == 1 and not checker(waypoints[0]):
        return 0
    return None


def _segment_free(
    checker: Checker,
    a: Sequence[float] | npt.NDArray[np.float64],
    b: Sequence[float] | npt.NDArray[np.float64],
    resolution: float,
) -> bool:
    return all(checker(q) for q in segment_states(a, b, resolution).tolist())


class _Counter:
    """Wraps a checker, counting calls (the budget)."""

    def __init__(self, checker: Checker) -> None:
        self.checker = checker
        self.calls = 0

    def __call__(self, q: Sequence[float]) -> bool:
        self.calls += 1
        return bool(self.checker(q))


def plan_path(
    checker: Checker,
    start: Sequence[float],
    goal: Sequence[float],
    limits: JointLimits,
    rng: np.random.Generator,
    *,
    planner: str = "rrtconnect",
    budget: PathBudget | None = None,
    coarse_resolution: float = 0.05,
    fine_resolution: float = 0.01,
) -> PathResult:
    """A collision-free path from ``start`` to ``goal`` (7 joint positions each [rad]) within ``limits``.

    :param checker: ``checker(q)`` is True when configuration ``q`` is free
        (a :class:`~physplan_pybullet.arm.collisions.CollisionChecker`).
    :param rng: the only source of randomness (shortcuts and OMPL's seeds).
    :param planner: a key of :data:`PLANNERS`.
    :raises PlanningError: for an unknown planner, configurations of the wrong
        size or outside the limits, or non-positive resolutions.
    """
    if planner not in PLANNERS:
        raise PlanningError(f"unknown planner {planner!r}; known: {', '.join(PLANNERS)}")
    if not (coarse_resolution > 0 and fine_resolution > 0):
        raise PlanningError(f"resolutions must be > 0 rad, got {coarse_resolution!r} and {fine_resolution!r}")
    budget = budget or PathBudget()
    q0 = tuple(float(v) for v in start)
    q1 = tuple(float(v) for v in goal)
    for label, q in (("start", q0), ("goal", q1)):
        if len(q) != ARM_JOINTS or not limits.contains(q):
            raise PlanningError(f"the {label} configuration {q!r} is not 7 angles within the joint limits [rad]")
    began = time.process_time()
    count = _Counter(checker)
    if not count(q0):
        return PathResult(PathStatus.START_IN_COLLISION, (), "the start configuration is in collision", verify_checks=1)
    if not count(q1):
        return PathResult(PathStatus.GOAL_IN_COLLISION, (), "the goal configuration is in collision", verify_checks=2)
    if _segment_free(count, q0, q1, fine_resolution):
        return PathResult(
            PathStatus.SOLVED,
            (q0, q1),
            "the straight line is free",
            verify_checks=count.calls,
            planning_time=time.process_time() - began,
        )
    search = _Search(count, limits, rng, planner, budget.planner_checks)
    path = search.solve(q0, q1, coarse_resolution)
    # Re-check each edge finely; replace an edge that fails by a fine-resolution query between its ends.
    repairs = 0
    while path is not None:
        bad = first_collision(count, path, fine_resolution)
        if bad is None:
            break
        repairs += 1
        piece = search.solve(path[bad], path[bad + 1], fine_resolution)
        path = None if piece is None else path[:bad] + piece + path[bad + 2 :]
    planning_time = time.process_time() - began
    if path is None:
        return PathResult(
            PathStatus.NO_PATH,
            (),
            f"{PLANNERS[planner]} found no path within {budget.planner_checks} collision checks "
            f"({search.calls} queries, {repairs} edge repairs)",
            planner_calls=search.calls,
            planner_checks=search.planner_checks,
            verify_checks=count.calls - search.planner_checks,
            planning_time=planning_time,
        )
    began = time.process_time()
    before = count.calls
    path = _shortcut(count, path, rng, fine_resolution, budget)
    simplify_checks = count.calls - before
    return PathResult(
        PathStatus.SOLVED,
        tuple(path),
        f"{PLANNERS[planner]}: {search.calls} queries, {repairs} edge repairs",
        planner_calls=search.calls,
        planner_checks=search.planner_checks,
        verify_checks=before - search.planner_checks,
        simplify_checks=simplify_checks,
        planning_time=planning_time,
        simplification_time=time.process_time() - began,
    )


class _Search:
    """OMPL queries sharing one budget of collision checks."""

    def __init__(
        self, count: _Counter, limits: JointLimits, rng: np.random.Generator, planner: str, budget: int
    ) -> None:
        self.count = count
        self.limits = limits
        self.rng = rng
        self.planner = planner
        self.budget = budget
        self.calls = 0
        self.planner_checks = 0

    def solve(self, a: Sequence[float], b: Sequence[float], resolution: float) -> list[Configuration] | None:
        """A path a→b (its ends included) from one OMPL query, or None when the budget ran out first."""
        import ompl.base as ob
        import ompl.geometric as og
        import ompl.util as ou

        # Drawn before anything can fail, so the caller's generator advances the same way every time.
        seed = int(self.rng.integers(1, 2**31 - 1))
        left = self.budget - self.planner_checks
        if left <= 0:
            return None
        self.calls += 1
        level = ou.getLogLevel()
        ou.setLogLevel(ou.LOG_NONE)  # reseeding logs an error that does not apply (see the module docs)
        ou.RNG.setSeed(seed)
        space = ob.RealVectorStateSpace(ARM_JOINTS)
        bounds = ob.RealVectorBounds(ARM_JOINTS)
        for i, (lo, hi) in enumerate(zip(self.limits.lower, self.limits.upper, strict=True)):
            bounds.setLow(i, lo)
            bounds.setHigh(i, hi)
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        count = self.count
        used = 0

        def valid(state: object) -> bool:
            nonlocal used
            used += 1
            return count([state[i] for i in range(ARM_JOINTS)])  # type: ignore[index]

        setup.setStateValidityChecker(valid)
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(resolution / info.getMaximumExtent())
        start, goal = space.allocState(), space.allocState()
        for i in range(ARM_JOINTS):
            start[i] = float(a[i])
            goal[i] = float(b[i])
        setup.setStartAndGoalStates(start, goal)
        algorithm = getattr(og, PLANNERS[self.planner])(info)
        if self.planner == "bitstar":
            # BITstar is anytime: without this it refines its first path until the budget is spent.
            algorithm.setStopOnSolnImprovement(True)
        setup.setPlanner(algorithm)
        done = ob.PlannerTerminationCondition(lambda: used >= left)
        try:
            status = setup.solve(done)
        finally:
            ou.setLogLevel(level)
            self.planner_checks += used
        if status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION or not setup.haveExactSolutionPath():
            return None
        path = setup.getSolutionPath()
        states = [tuple(float(path.getState(k)[i]) for i in range(ARM_JOINTS)) for k in range(path.getStateCount())]
        states[0], states[-1] = tuple(float(v) for v in a), tuple(float(v) for v in b)
        return states


def _shortcut(
    checker: Checker,
    path: list[Configuration],
    rng: np.random.Generator,
    resolution: float,
    budget: PathBudget,
) -> list[Configuration]:
    """Join random pairs of points along ``path`` by straight segments free at ``resolution``, within the budget."""
    counter = checker if isinstance(checker, _Counter) else _Counter(checker)
    start_calls = counter.calls
    points = _pull(counter, [np.array(q) for q in path], resolution, start_calls + budget.simplify_checks // 2)
    for _ in range(budget.shortcut_attempts):
        if counter.calls - start_calls >= budget.simplify_checks or len(points) < 3:
            break
        lengths = np.array([np.linalg.norm(b - a) for a, b in itertools.pairwise(points)])
        total = float(lengths.sum())
        s, t = sorted(rng.uniform(0.0, total, size=2).tolist())
        first, second = _locate(lengths, s), _locate(lengths, t)
        if first[0] == second[0]:
            continue  # both points on one edge: nothing to gain
        qa = points[first[0]] + first[1] * (points[first[0] + 1] - points[first[0]])
        qb = points[second[0]] + second[1] * (points[second[0] + 1] - points[second[0]])
        old = (
            np.linalg.norm(points[first[0] + 1] - qa)
            + lengths[first[0] + 1 : second[0]].sum()
            + np.linalg.norm(qb - points[second[0]])
        )
        if np.linalg.norm(qb - qa) >= old - 1e-9:
            continue
        if _segment_free(counter, qa, qb, resolution):
            points = [*points[: first[0] + 1], qa, qb, *points[second[0] + 1 :]]
    points = _pull(counter, points, resolution, start_calls + budget.simplify_checks)
    cleaned = [points[0]]
    for q in points[1:]:
        if np.linalg.norm(q - cleaned[-1]) > 1e-9:
            cleaned.append(q)
    if len(cleaned) == 1:
        cleaned.append(points[-1])
    return [tuple(float(v) for v in q) for q in cleaned]


def _pull(
    counter: _Counter, points: list[npt.NDArray[np.float64]], resolution: float, limit: int
) -> list[npt.NDArray[np.float64]]:
    """Drop waypoints greedily: from each kept one, jump to the farthest later one it sees (until ``limit`` calls)."""
    kept = [points[0]]
    i = 0
    while i < len(points) - 1:
        j = len(points) - 1
        while j > i + 1 and not (counter.calls < limit and _segment_free(counter, points[i], points[j], resolution)):
            j -= 1
        kept.append(points[j])
        i = j
    return kept


def _locate(lengths: npt.NDArray[np.float64], s: float) -> tuple[int, float]:
    """(edge index, fraction along it) of arc length ``s`` on a path with edge ``lengths``."""
    ends = np.cumsum(lengths)
    k = int(np.searchsorted(ends, s, side="right"))
    k = min(k, len(lengths) - 1)
    begin = ends[k] - lengths[k]
    fraction = 0.0 if lengths[k] <= 0 else (s - begin) / lengths[k]
    return k, min(1.0, max(0.0, float(fraction)))
