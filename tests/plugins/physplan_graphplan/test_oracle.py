"""The planner against a brute-force oracle on many small random STRIPS problems.

The oracle knows nothing of planning graphs: it enumerates action sequences
(depth-first, pruned only by the Foata height bound and by actions that change
nothing, which no perfectly justified plan contains), keeps those that reach a
goal alternative and that no proper subsequence does, and canonicalises them to
Foata normal form with the dependence relation of traces.py. The default
horizon is checked against a breadth-first search over GraphPlan's parallel steps.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from random import Random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from physplan.models import ActionSchema, Atom, Domain, PlanLimits, PlanStatus, Predicate, Problem
from physplan_graphplan.planner import GraphplanPlanner


@dataclass(frozen=True)
class Op:
    name: str
    pre: frozenset[int]
    neg: frozenset[int]
    add: frozenset[int]
    delete: frozenset[int]

    def applicable(self, state: frozenset[int]) -> bool:
        return self.pre <= state and not (self.neg & state)

    def apply(self, state: frozenset[int]) -> frozenset[int]:
        return (state - self.delete) | self.add


@dataclass(frozen=True)
class Task:
    facts: int
    ops: tuple[Op, ...]
    init: frozenset[int]
    goals: tuple[frozenset[int], ...]

    def reached(self, state: frozenset[int]) -> bool:
        return any(g <= state for g in self.goals)

    def as_models(self) -> tuple[Domain, Problem]:
        def atoms(ids: frozenset[int]) -> tuple[Atom, ...]:
            return tuple(Atom(predicate=f"f{i}") for i in sorted(ids))

        domain = Domain(
            name="random",
            predicates=tuple(Predicate(name=f"f{i}") for i in range(self.facts)),
            actions=tuple(
                ActionSchema(
                    name=op.name,
                    preconditions=atoms(op.pre),
                    negative_preconditions=atoms(op.neg),
                    add=atoms(op.add),
                    delete=atoms(op.delete),
                )
                for op in self.ops
            ),
        )
        problem = Problem(name="p", domain="random", init=atoms(self.init), goal=tuple(atoms(g) for g in self.goals))
        return domain, problem


def dependent(a: Op, b: Op) -> bool:
    """Dependent: equal; effects touching the other's (positive or negative) preconditions; delete vs add."""
    if a == b:
        return True
    eff_a, eff_b = a.add | a.delete, b.add | b.delete
    return bool(eff_a & (b.pre | b.neg) or eff_b & (a.pre | a.neg) or a.delete & b.add or b.delete & a.add)


def foata(plan: tuple[Op, ...]) -> tuple[tuple[str, ...], ...]:
    level: list[int] = []
    for i, op in enumerate(plan):
        level.append(1 + max((level[j] for j in range(i) if dependent(plan[j], op)), default=0))
    height = max(level, default=0)
    return tuple(
        tuple(sorted(f"({plan[i].name})" for i in range(len(plan)) if level[i] == k)) for k in range(1, height + 1)
    )


def is_plan(task: Task, plan: tuple[Op, ...]) -> bool:
    state = task.init
    for op in plan:
        if not op.applicable(state):
            return False
        state = op.apply(state)
    return task.reached(state)


def perfectly_justified(task: Task, plan: tuple[Op, ...]) -> bool:
    n = len(plan)
    for size in range(n):
        for keep in itertools.combinations(range(n), size):
            if is_plan(task, tuple(plan[i] for i in keep)):
                return False
    return True


def oracle_all(task: Task, horizon: int) -> set[tuple[tuple[str, ...], ...]]:
    """ALL(horizon) by brute force."""
    found: set[tuple[tuple[str, ...], ...]] = set()

    def dfs(state: frozenset[int], plan: tuple[Op, ...], levels: tuple[int, ...]) -> None:
        if task.reached(state):
            if perfectly_justified(task, plan):
                found.add(foata(plan))
            return  # any extension has this plan as a proper subsequence
        for op in task.ops:
            if not op.applicable(state):
                continue
            after = op.apply(state)
            if after == state:
                continue  # a no-change action is always removable
            level = 1 + max((levels[j] for j in range(len(plan)) if dependent(plan[j], op)), default=0)
            if level > horizon:
                continue
            dfs(after, (*plan, op), (*levels, level))

    dfs(task.init, (), ())
    return found


def interfere(a: Op, b: Op) -> bool:
    """GraphPlan's interference / inconsistent effects, negative preconditions compiled to (not f) facts."""
    return bool(a.delete & (b.pre | b.add) or a.add & b.neg or b.delete & (a.pre | a.add) or b.add & a.neg)


def parallel_depths(task: Task) -> list[int | None]:
    """Per goal alternative: the fewest GraphPlan parallel steps that reach it (None: unreachable)."""
    depth: dict[frozenset[int], int] = {task.init: 0}
    frontier = [task.init]
    while frontier:
        nxt = []
        for state in frontier:
            usable = [op for op in task.ops if op.applicable(state)]
            for size in range(1, len(usable) + 1):
                for group in itertools.combinations(usable, size):
                    if any(interfere(a, b) for a, b in itertools.combinations(group, 2)):
                        continue
                    after = state - frozenset().union(*(o.delete for o in group))
                    after |= frozenset().union(*(o.add for o in group))
                    if after not in depth:
                        depth[after] = depth[state] + 1
                        nxt.append(after)
        frontier = nxt
    result: list[int | None] = []
    for goal in task.goals:
        hits = [d for s, d in depth.items() if goal <= s]
        result.append(min(hits) if hits else None)
    return result


@st.composite
def tasks(draw: st.DrawFn) -> Task:
    n = draw(st.integers(3, 6))
    facts = st.frozensets(st.integers(0, n - 1), max_size=2)
    negative = draw(st.booleans())
    ops = []
    for j in range(draw(st.integers(3, 7))):
        pre = draw(facts)
        neg = draw(facts) - pre if negative else frozenset()
        add = draw(st.frozensets(st.integers(0, n - 1), min_size=1, max_size=2))
        delete = draw(facts) - add
        ops.append(Op(f"a{j}", pre, neg, add, delete))
    init = draw(st.frozensets(st.integers(0, n - 1), max_size=n - 1))
    goals = tuple(draw(st.lists(st.frozensets(st.integers(0, n - 1), min_size=1, max_size=3), min_size=1, max_size=3)))
    if draw(st.integers(0, 9)):  # mostly: no alternative holds initially
        init -= frozenset(min(g) for g in goals)
    return Task(n, tuple(ops), init, goals)


def planner_plans(task: Task, limits: PlanLimits) -> tuple[list[tuple[tuple[str, ...], ...]], object]:
    domain, problem = task.as_models()
    stream = GraphplanPlanner().plans(domain, problem, limits)
    plans = list(stream)
    return [tuple(tuple(str(a) for a in step) for step in p.steps) for p in plans], stream


@settings(max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(task=tasks(), horizon=st.integers(1, 4))
def test_explicit_horizon_matches_oracle(task: Task, horizon: int) -> None:
    got, stream = planner_plans(task, PlanLimits(horizon=horizon))
    assert len(got) == len(set(got)), "a class was returned twice"
    assert set(got) == oracle_all(task, horizon)
    keys = [(sum(len(s) for s in p), tuple(a for s in p for a in s)) for p in got]
    assert keys == sorted(keys), "plans are not listed by (length, actions)"
    assert stream.horizon == horizon  # type: ignore[attr-defined]
    assert stream.status == (PlanStatus.SOLVED if got else PlanStatus.UNSOLVABLE)  # type: ignore[attr-defined]


@settings(max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(task=tasks(), extra=st.integers(0, 1))
def test_default_horizon_matches_oracle(task: Task, extra: int) -> None:
    depths = [d for d in parallel_depths(task) if d is not None]
    got, stream = planner_plans(task, PlanLimits(extra_levels=extra))
    if not depths:
        assert got == []
        assert stream.status == PlanStatus.UNSOLVABLE  # type: ignore[attr-defined]
        return
    # the paper's rule; if ALL(T) is empty there, the first level with a plan
    horizon = max(depths)
    while not oracle_all(task, horizon):
        horizon += 1
    # where no action deletes what one adds (finitely many plans), it grows two levels at a time while
    # that brings new plans: no plan is dropped silently
    added = frozenset().union(*(op.add for op in task.ops))
    if all(not op.delete & added for op in task.ops):
        while len(oracle_all(task, horizon + 2)) > len(oracle_all(task, horizon)):
            horizon += 2
    horizon += extra
    assert stream.horizon == horizon  # type: ignore[attr-defined]
    assert set(got) == oracle_all(task, horizon)
    assert got


@settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(task=tasks())
def test_shortest_mode_is_classic_graphplan(task: Task) -> None:
    depths = [d for d in parallel_depths(task) if d is not None]
    got, stream = planner_plans(task, PlanLimits(mode="shortest"))
    if not depths:
        assert got == []
        return
    assert stream.horizon == min(depths)  # type: ignore[attr-defined]
    assert len(got) == 1
    by_name = {f"({op.name})": op for op in task.ops}
    assert is_plan(task, tuple(by_name[a] for step in got[0] for a in step))


# -- the extraction test (nogoods learnt by subset, shared across queries) ----------------


@settings(max_examples=300, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(task=tasks(), order=st.randoms(use_true_random=False))
def test_extraction_answers_every_level_like_a_parallel_search(task: Task, order: Random) -> None:
    """One extractor answers many (level, goal) queries in any order: learnt nogoods stay sound."""
    from physplan_graphplan.extraction import Extractor
    from physplan_graphplan.graph import PlanningGraph
    from physplan_graphplan.grounding import ground

    domain, problem = task.as_models()
    ground_task = ground(domain, problem)
    graph = PlanningGraph(ground_task)
    extractor = Extractor(graph)
    depths = parallel_depths(task)
    queries = [(k, i) for k in range(6) for i in range(len(task.goals))]
    order.shuffle(queries)
    for k, i in queries:
        goals = ground_task.goals[i]
        expected = depths[i] is not None and depths[i] <= k  # type: ignore[operator]
        if goals is None:
            assert not expected
            continue
        got = graph.goals_possible(k, goals) and extractor.solvable(k, goals)
        assert got == expected, (k, i, depths[i])


# -- problems with objects: symmetries, canonical goal sets, weighted counting --------------


@dataclass(frozen=True)
class Lifted:
    """A random lifted problem: unary predicates over interchangeable-looking objects, 0-ary flags."""

    objects: int
    unary: int
    flags: int
    schemas: tuple[tuple[frozenset[tuple[str, int]], ...], ...]
    """Per schema: (pre, neg, add, delete), each a set of ("u", predicate) on ?x or ("z", flag)."""
    init_unary: tuple[frozenset[int], ...]
    init_flags: frozenset[int]
    goals: tuple[frozenset[tuple[str, int, int]], ...]
    """Each alternative: ("u", predicate, object) or ("z", flag, 0)."""

    def fact(self, kind: str, index: int, obj: int) -> int:
        return index * self.objects + obj if kind == "u" else self.unary * self.objects + index

    def task(self) -> Task:
        ops = []
        for s, (pre, neg, add, delete) in enumerate(self.schemas):
            for o in range(self.objects):

                def ids(atoms: frozenset[tuple[str, int]], o: int = o) -> frozenset[int]:
                    return frozenset(self.fact(kind, j, o) for kind, j in atoms)

                ops.append(Op(f"a{s} o{o}", ids(pre), ids(neg), ids(add), ids(delete) - ids(add)))
        init = frozenset(self.fact("u", j, o) for o in range(self.objects) for j in self.init_unary[o])
        init |= frozenset(self.fact("z", j, 0) for j in self.init_flags)
        goals = tuple(frozenset(self.fact(kind, j, o) for kind, j, o in g) for g in self.goals)
        return Task(self.unary * self.objects + self.flags, tuple(ops), init, goals)

    def as_models(self) -> tuple[Domain, Problem]:
        from physplan.models import Parameter, TypedObject
        from physplan.models.tasks import TypeDeclaration

        def atoms(items: frozenset[tuple[str, int]]) -> tuple[Atom, ...]:
            return tuple(
                Atom(predicate=f"p{j}", args=("?x",)) if kind == "u" else Atom(predicate=f"q{j}")
                for kind, j in sorted(items)
            )

        domain = Domain(
            name="lifted",
            types=(TypeDeclaration(name="thing"),),
            predicates=(
                *(Predicate(name=f"p{j}", types=("thing",)) for j in range(self.unary)),
                *(Predicate(name=f"q{j}") for j in range(self.flags)),
            ),
            actions=tuple(
                ActionSchema(
                    name=f"a{s}",
                    parameters=(Parameter(name="?x", type="thing"),),
                    preconditions=atoms(pre),
                    negative_preconditions=atoms(neg),
                    add=atoms(add),
                    delete=atoms(delete - add),
                )
                for s, (pre, neg, add, delete) in enumerate(self.schemas)
            ),
        )

        def ground_atom(kind: str, j: int, o: int) -> Atom:
            return Atom(predicate=f"p{j}", args=(f"o{o}",)) if kind == "u" else Atom(predicate=f"q{j}")

        init = [ground_atom("u", j, o) for o in range(self.objects) for j in sorted(self.init_unary[o])]
        init += [ground_atom("z", j, 0) for j in sorted(self.init_flags)]
        problem = Problem(
            name="p",
            domain="lifted",
            objects=tuple(TypedObject(name=f"o{o}", type="thing") for o in range(self.objects)),
            init=tuple(init),
            goal=tuple(tuple(ground_atom(*a) for a in sorted(g)) for g in self.goals),
        )
        return domain, problem


@contextmanager
def every_symmetry() -> Iterator[None]:
    """Canonicalise under every symmetry group, however small (the planner skips groups below 6 elements)."""
    from physplan_graphplan import symmetry

    saved = symmetry._WORTHWHILE
    symmetry._WORTHWHILE = 2
    try:
        yield
    finally:
        symmetry._WORTHWHILE = saved


@st.composite
def lifted(draw: st.DrawFn) -> Lifted:
    objects = draw(st.integers(2, 3))
    unary = draw(st.integers(1, 3))
    flags = draw(st.integers(0, 2))
    kinds = [("u", j) for j in range(unary)] + [("z", j) for j in range(flags)]
    atom_sets = st.frozensets(st.sampled_from(kinds), max_size=2)
    negative = draw(st.booleans())
    schemas = []
    for _ in range(draw(st.integers(2, 6 // objects + 1))):  # at most 8 ground actions: the oracle is brute force
        pre = draw(atom_sets)
        neg = draw(atom_sets) - pre if negative else frozenset()
        add = draw(st.frozensets(st.sampled_from(kinds), min_size=1, max_size=2))
        schemas.append((pre, neg, add, draw(atom_sets) - add))
    same = draw(st.integers(0, 9)) < 7  # mostly: every object starts alike (a full symmetric group)
    first = draw(st.frozensets(st.integers(0, unary - 1), max_size=unary - 1))
    init_unary = tuple(
        first if same else draw(st.frozensets(st.integers(0, unary - 1), max_size=unary - 1)) for _ in range(objects)
    )
    init_flags = draw(st.frozensets(st.integers(0, max(flags - 1, 0)), max_size=flags)) if flags else frozenset()
    goals = []
    for _ in range(draw(st.integers(1, 2))):
        if draw(st.booleans()):
            # a symmetric goal: some predicate for every object
            j = draw(st.integers(0, unary - 1))
            goals.append(frozenset(("u", j, o) for o in range(objects)))
        else:
            atoms = st.tuples(st.just("u"), st.integers(0, unary - 1), st.integers(0, objects - 1))
            goals.append(draw(st.frozensets(atoms, min_size=1, max_size=3)))
    return Lifted(objects, unary, flags, tuple(schemas), init_unary, init_flags, tuple(goals))


@settings(max_examples=250, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(problem=lifted(), horizon=st.integers(1, 3))
def test_symmetric_problems_match_the_oracle(problem: Lifted, horizon: int) -> None:
    """With symmetry used for every group (even a pair of objects), plans and counts stay exact."""
    task = problem.task()
    domain, model = problem.as_models()
    limits = PlanLimits(horizon=horizon)
    with every_symmetry():
        stream = GraphplanPlanner().plans(domain, model, limits)
        got = [tuple(tuple(str(a) for a in step) for step in p.steps) for p in stream]
        counted = GraphplanPlanner().count(domain, model, limits)
    assert len(got) == len(set(got))
    assert set(got) == oracle_all(task, horizon)
    assert counted.classes == len(got)


@settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(problem=lifted(), extra=st.integers(0, 1))
def test_symmetric_problems_default_horizon(problem: Lifted, extra: int) -> None:
    task = problem.task()
    depths = [d for d in parallel_depths(task) if d is not None]
    domain, model = problem.as_models()
    with every_symmetry():
        stream = GraphplanPlanner().plans(domain, model, PlanLimits(extra_levels=extra))
        got = {tuple(tuple(str(a) for a in step) for step in p.steps) for p in stream}
    if not depths:
        assert got == set()
        return
    horizon = max(depths)
    while not oracle_all(task, horizon):
        horizon += 1
    assert stream.horizon == horizon + extra  # type: ignore[attr-defined]
    assert got == oracle_all(task, horizon + extra)


@settings(max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(task=tasks(), horizon=st.integers(1, 4))
def test_count_matches_the_oracle(task: Task, horizon: int) -> None:
    domain, problem = task.as_models()
    counted = GraphplanPlanner().count(domain, problem, PlanLimits(horizon=horizon))
    classes = oracle_all(task, horizon)
    assert counted.classes == len(classes)
