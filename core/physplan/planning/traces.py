"""What a task plan is, planner-agnostic: applying ground actions, perfect justification, trace classes.

The reference implementation of the task planner's contract ("What all plans
means", ``docs/plugins/task-planner.md``) over the core models, for any planner: a
third-party planner, a Unified Planning engine whose plans come back as
sequences, or a conformance check. It favours clarity over speed (states are
frozen sets of atoms); the bundled GraphPlan keeps its own bitset version and a
test checks that the two agree.

- A **plan** is a sequence of ground actions that, applied from the initial
  state, reaches some goal alternative. An action applies when its positive
  preconditions hold and its negative ones do not; it deletes, then adds (an
  atom both added and deleted ends up true).
- A plan is **perfectly justified** when no proper subsequence of it is also a
  plan.
- Two actions **depend** on each other when they are equal, when the effects
  (add or delete) of either touch an atom the other's precondition mentions
  (positively or negatively), or when either deletes what the other adds.
- The **Foata normal form** of a plan puts each action one step after the
  latest earlier action it depends on; steps are sorted. Two plans are in the
  same **trace class** exactly when their Foata forms are equal.

Usage::

    traces = PlanTraces(scenario.domain, scenario.problem)
    actions = [GroundAction.parse("(move robot m_c p3)"), ...]
    traces.goal_reached(actions)          # index of the goal alternative, or None
    traces.perfectly_justified(actions)
    plan = traces.trace_class(actions)    # a TaskPlan in Foata form
    unique = traces.classes([plan_1, plan_2, ...])
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from physplan.errors import DomainError
from physplan.models import ActionSchema, Atom, Domain, GroundAction, Problem, TaskPlan

__all__ = ["GroundEffects", "PlanTraces"]

Fact = tuple[str, tuple[str, ...]]
"""A ground atom: (predicate, objects)."""

State = frozenset[Fact]


@dataclass(frozen=True)
class GroundEffects:
    """The ground sets of one action: what it needs (true, false), adds and deletes."""

    action: GroundAction
    pre: frozenset[Fact]
    neg: frozenset[Fact]
    add: frozenset[Fact]
    delete: frozenset[Fact]

    def applicable(self, state: State) -> bool:
        """Whether the action can be applied in ``state``."""
        return self.pre <= state and not self.neg & state

    def apply(self, state: State) -> State:
        """The state after the action (delete first, then add)."""
        return (state - self.delete) | self.add

    @property
    def mentioned(self) -> frozenset[Fact]:
        """Every atom its precondition mentions, positively or negatively."""
        return self.pre | self.neg


def _fact(atom: Atom, binding: dict[str, str]) -> Fact:
    return atom.predicate, tuple(binding.get(a, a) if a.startswith("?") else a for a in atom.args)


class PlanTraces:
    """Plans, justification and trace classes over one domain and problem.

    :param domain: the STRIPS domain.
    :param problem: the problem with its goal alternatives.
    :raises DomainError: when the problem's facts use a predicate the domain does not define.
    """

    def __init__(self, domain: Domain, problem: Problem) -> None:
        self.domain = domain
        self.problem = problem
        predicates = {p.name: p.arity for p in domain.predicates}
        for fact in (*problem.init, *(a for alternative in problem.goal for a in alternative)):
            if predicates.get(fact.predicate) != len(fact.args):
                raise DomainError(f"problem {problem.name!r}: {fact} does not match a predicate of the domain")
        self.init: State = frozenset((a.predicate, a.args) for a in problem.init)
        self.goals: tuple[frozenset[Fact], ...] = tuple(
            frozenset((a.predicate, a.args) for a in alternative) for alternative in problem.goal
        )
        self._schemas = {schema.name: schema for schema in domain.actions}
        self._types = _object_types(domain, problem)
        self._supertypes = domain.supertypes(self._types.values())
        self._ground: dict[GroundAction, GroundEffects] = {}

    # -- single actions ------------------------------------------------------

    def ground(self, action: GroundAction) -> GroundEffects:
        """The ground sets of ``action``.

        :raises DomainError: for an unknown schema or object, a wrong number of
            arguments or an argument of the wrong type.
        """
        found = self._ground.get(action)
        if found is None:
            found = self._ground[action] = self._build(action)
        return found

    def _build(self, action: GroundAction) -> GroundEffects:
        schema: ActionSchema | None = self._schemas.get(action.name)
        if schema is None:
            known = ", ".join(sorted(self._schemas)) or "none"
            raise DomainError(
                f"{action}: no action schema {action.name!r} in domain {self.domain.name!r}; schemas: {known}"
            )
        if len(action.args) != len(schema.parameters):
            raise DomainError(f"{action}: {schema.name!r} takes {len(schema.parameters)} arguments")
        for parameter, value in zip(schema.parameters, action.args, strict=True):
            kind = self._types.get(value)
            if kind is None:
                raise DomainError(f"{action}: {value!r} is not an object of problem {self.problem.name!r}")
            if parameter.type not in self._supertypes[kind]:
                raise DomainError(
                    f"{action}: {value!r} is a {kind}, parameter {parameter.name} needs a {parameter.type}"
                )
        binding = action.binding(schema)
        return GroundEffects(
            action=action,
            pre=frozenset(_fact(a, binding) for a in schema.preconditions),
            neg=frozenset(_fact(a, binding) for a in schema.negative_preconditions),
            add=frozenset(_fact(a, binding) for a in schema.add),
            delete=frozenset(_fact(a, binding) for a in schema.delete),
        )

    def depends(self, a: GroundAction, b: GroundAction) -> bool:
        """The dependence relation between two ground actions (symmetric, reflexive)."""
        if a == b:
            return True
        x, y = self.ground(a), self.ground(b)
        effects_x, effects_y = x.add | x.delete, y.add | y.delete
        return bool(effects_x & y.mentioned or effects_y & x.mentioned or x.delete & y.add or y.delete & x.add)

    # -- sequences -----------------------------------------------------------

    def run(self, actions: Sequence[GroundAction]) -> State | None:
        """The state after applying ``actions`` from the initial state; None if one does not apply."""
        state = self.init
        for action in actions:
            effects = self.ground(action)
            if not effects.applicable(state):
                return None
            state = effects.apply(state)
        return state

    def satisfied(self, state: State) -> int | None:
        """The lowest goal alternative ``state`` satisfies, or None."""
        for index, goal in enumerate(self.goals):
            if goal <= state:
                return index
        return None

    def goal_reached(self, actions: Sequence[GroundAction]) -> int | None:
        """The goal alternative the plan ``actions`` reaches (the lowest), or None when it is not a plan."""
        state = self.run(actions)
        return None if state is None else self.satisfied(state)

    def is_plan(self, actions: Sequence[GroundAction]) -> bool:
        """Whether ``actions`` applies from the initial state and reaches a goal alternative."""
        return self.goal_reached(actions) is not None

    def first_failure(self, actions: Sequence[GroundAction]) -> str | None:
        """Why ``actions`` is not a plan, for people (None when it is one)."""
        state = self.init
        for position, action in enumerate(actions, start=1):
            effects = self.ground(action)
            missing = sorted(effects.pre - state)
            present = sorted(effects.neg & state)
            if missing or present:
                why = [f"needs {_text(f)}" for f in missing] + [f"needs not {_text(f)}" for f in present]
                return f"action {position} {action} does not apply: {', '.join(why)}"
            state = effects.apply(state)
        if self.satisfied(state) is None:
            return "the plan ends in a state that satisfies no goal alternative"
        return None

    def shorter_plan(self, actions: Sequence[GroundAction]) -> tuple[GroundAction, ...] | None:
        """A proper subsequence of the plan ``actions`` that is also a plan, or None (it is perfectly justified).

        Depth-first over keep/drop decisions with the state simulated (drop first),
        memoising the (position, state, dropped-something) that lead nowhere and
        pruning with the delete relaxation of the remaining actions.
        """
        ops = [self.ground(a) for a in actions]
        n = len(ops)
        dead: set[tuple[int, State, bool]] = set()

        def reaches(state: State) -> bool:
            return self.satisfied(state) is not None

        def hopeless(position: int, state: State) -> bool:
            relaxed = set(state)
            for op in ops[position:]:
                if op.pre <= relaxed:
                    relaxed |= op.add
            return not any(goal <= relaxed for goal in self.goals)

        def search(position: int, state: State, dropped: bool) -> list[int] | None:
            if dropped and reaches(state):
                return []  # drop everything that is left
            if position == n:
                return None
            key = (position, state, dropped)
            if key in dead:
                return None
            if dropped and hopeless(position, state):
                dead.add(key)
                return None
            found = search(position + 1, state, True)
            if found is not None:
                return found
            op = ops[position]
            if op.applicable(state):
                found = search(position + 1, op.apply(state), dropped)
                if found is not None:
                    return [position, *found]
            dead.add(key)
            return None

        if not n:
            return None
        kept = search(0, self.init, False)
        return None if kept is None else tuple(actions[i] for i in kept)

    def perfectly_justified(self, actions: Sequence[GroundAction]) -> bool:
        """Whether the plan ``actions`` has no proper subsequence that is also a plan.

        :raises ValueError: when ``actions`` is not a plan.
        """
        if not self.is_plan(actions):
            raise ValueError(f"not a plan: {' '.join(str(a) for a in actions) or '(empty)'}")
        return self.shorter_plan(actions) is None

    def justify(self, actions: Sequence[GroundAction]) -> tuple[GroundAction, ...]:
        """A perfectly justified subsequence of the plan ``actions`` (itself when it is one).

        Deterministic: the same plan always gives the same subsequence.

        :raises ValueError: when ``actions`` is not a plan.
        """
        if not self.is_plan(actions):
            raise ValueError(f"not a plan: {' '.join(str(a) for a in actions) or '(empty)'}")
        current = tuple(actions)
        while (shorter := self.shorter_plan(current)) is not None:
            current = shorter
        return current

    def foata(self, actions: Sequence[GroundAction]) -> tuple[tuple[GroundAction, ...], ...]:
        """The Foata normal form of ``actions``: each action one step after the latest earlier one it depends on."""
        steps: list[list[GroundAction]] = []
        placed: list[tuple[GroundAction, int]] = []
        for action in actions:
            step = 0
            for other, index in placed:
                if index + 1 > step and self.depends(action, other):
                    step = index + 1
            placed.append((action, step))
            if step == len(steps):
                steps.append([])
            steps[step].append(action)
        return tuple(tuple(sorted(step, key=str)) for step in steps)

    def trace_class(self, actions: Sequence[GroundAction]) -> TaskPlan:
        """The plan ``actions`` as its trace class: Foata steps and the goal alternative it reaches.

        :raises ValueError: when ``actions`` is not a plan.
        """
        steps = self.foata(actions)
        goal = self.goal_reached([a for step in steps for a in step])
        if goal is None:
            raise ValueError(f"not a plan: {' '.join(str(a) for a in actions) or '(empty)'}")
        return TaskPlan(steps=steps, goal=goal)

    def classes(self, plans: Iterable[Sequence[GroundAction] | TaskPlan], *, justify: bool = False) -> list[TaskPlan]:
        """The distinct trace classes of ``plans``, listed by (length, actions).

        :param justify: replace each plan by :meth:`justify` of it first
            (otherwise plans that are not perfectly justified are dropped).
        :raises ValueError: when one of ``plans`` is not a plan.
        """
        found: dict[tuple[tuple[str, ...], ...], TaskPlan] = {}
        for plan in plans:
            actions = plan.actions if isinstance(plan, TaskPlan) else tuple(plan)
            if justify:
                actions = self.justify(actions)
            elif not self.perfectly_justified(actions):
                continue
            cls = self.trace_class(actions)
            key = tuple(tuple(str(a) for a in step) for step in cls.steps)
            found.setdefault(key, cls)
        return sorted(found.values(), key=TaskPlan.sort_key)


def _text(fact: Fact) -> str:
    return "(" + " ".join((fact[0], *fact[1])) + ")"


def _object_types(domain: Domain, problem: Problem) -> dict[str, str]:
    declared: dict[str, str] = {}
    for obj in (*domain.constants, *problem.objects):
        declared.setdefault(obj.name, obj.type)
    return declared
