"""Grounding by reachability: from a typed STRIPS domain + problem to integer facts and actions.

Only the action instances whose positive preconditions can become true (in
the delete relaxation) are built, by joining each schema's preconditions over
the facts reached so far until nothing new appears — never over every
permutation of the objects.

Actions that change no state they apply in (all their add effects are
preconditions, nothing is deleted — driving from a place to itself) are left
out: no perfectly justified plan contains one, and in the planning graph the
no-ops of their preconditions do everything they do.

Negative preconditions are compiled away for the planning graph: an atom
``f`` that some action requires to be false gets a complementary fact
``(not f)``, added by the actions that delete ``f`` and deleted by those that
add it. The original ground sets are kept next to the compiled ones because
the trace dependence relation (traces.py) is defined on them.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from physplan.errors import DomainError, WorkLimitError
from physplan.models import ActionSchema, Atom, Domain, GroundAction, PlanLimits, Problem

__all__ = ["GroundOp", "GroundTask", "bits", "ground"]

Fact = tuple[str, tuple[str, ...]]


def bits(value: int) -> Iterator[int]:
    """The indices of the set bits of ``value``, lowest first."""
    while value:
        low = value & -value
        yield low.bit_length() - 1
        value ^= low


@dataclass
class GroundOp:
    """One ground action.

    ``pre``/``add``/``delete`` are bitsets over the task's compiled facts (what
    the planning graph uses); ``dep_*`` are bitsets over every atom the action
    mentions (static ones included), for the trace dependence relation.
    """

    action: GroundAction
    text: str
    pre: int
    add: int
    delete: int
    dep_pre: int = 0
    dep_add: int = 0
    dep_del: int = 0


@dataclass
class GroundTask:
    """A grounded problem: compiled facts, actions, the initial state and the goal alternatives.

    ``goals[i]`` is the bitset of alternative *i*, or None when some atom of it
    can never be true (a false static fact or an unreachable atom).
    """

    facts: list[str]
    ops: list[GroundOp]
    init: int
    goals: list[int | None]
    negated: dict[int, int] = field(default_factory=dict)
    """positive fact id → id of its compiled ``(not f)`` fact."""

    def applicable(self, state: int, op: GroundOp) -> bool:
        """Whether ``op`` can be applied in compiled ``state``."""
        return op.pre & ~state == 0

    def apply(self, state: int, op: GroundOp) -> int:
        """The compiled state after ``op`` (delete first, then add)."""
        return (state & ~op.delete) | op.add

    def satisfied(self, state: int) -> int | None:
        """The lowest goal alternative ``state`` satisfies, or None."""
        for index, goal in enumerate(self.goals):
            if goal is not None and goal & ~state == 0:
                return index
        return None


def _objects_by_type(domain: Domain, problem: Problem) -> dict[str, list[str]]:
    """Type → the objects (constants included) that have it, each list sorted."""
    declared: dict[str, str] = {}
    for obj in (*domain.constants, *problem.objects):
        declared.setdefault(obj.name, obj.type)
    supertypes = domain.supertypes(declared.values())
    by_type: dict[str, list[str]] = {"object": []}
    for name, kind in sorted(declared.items()):
        for super_type in supertypes[kind]:
            by_type.setdefault(super_type, []).append(name)
    return by_type


def _bind(atom: Atom, binding: dict[str, str]) -> Fact:
    return atom.predicate, tuple(binding.get(a, a) if a.startswith("?") else a for a in atom.args)


class _Budget:
    """The work a grounding may do: bindings tried and ground actions built (``PlanLimits``)."""

    def __init__(self, limits: PlanLimits | None) -> None:
        self.steps = 0
        self.max_steps = limits.max_grounding_steps if limits is not None else None
        self.max_actions = limits.max_ground_actions if limits is not None else None

    def step(self, schema: ActionSchema) -> None:
        self.steps += 1
        if self.max_steps is not None and self.steps > self.max_steps:
            raise WorkLimitError(
                f"grounding action {schema.name!r}: more than {self.max_steps:,} bindings tried, the limit "
                "(bindings tried while grounding one task); raise it with PHYSPLAN_LIMIT_GROUNDING_STEPS=N"
            )

    def actions(self, count: int, schema: ActionSchema) -> None:
        if self.max_actions is not None and count > self.max_actions:
            raise WorkLimitError(
                f"grounding action {schema.name!r}: more than {self.max_actions:,} ground actions, the limit "
                "(ground actions of one task); raise it with PHYSPLAN_LIMIT_GROUND_ACTIONS=N"
            )


def _groundings(  # noqa: PLR0917  (the grounding's shared tables)
    schema: ActionSchema,
    reached: dict[str, set[tuple[str, ...]]],
    by_type: dict[str, list[str]],
    static_true: set[Fact],
    static_predicates: set[str],
    seed: tuple[int, set[tuple[str, ...]]] | None = None,
    budget: _Budget | None = None,
) -> Iterator[dict[str, str]]:
    """Every binding of ``schema``'s parameters whose positive preconditions are in ``reached``.

    With ``seed`` = (index, facts), only the bindings whose precondition number
    ``index`` is one of ``facts`` (the facts new since the last round: semi-naive
    evaluation, so each round joins only what can give new actions).
    """
    typed = {p.name: set(by_type.get(p.type, ())) for p in schema.parameters}
    # join the most constraining (static, then fewest tuples) preconditions first
    pres = sorted(
        schema.preconditions,
        key=lambda a: (a.predicate not in static_predicates, len(reached.get(a.predicate, ()))),
    )
    tuples: list[set[tuple[str, ...]]] = [reached.get(a.predicate, set()) for a in pres]
    if seed is not None:
        seeded = schema.preconditions[seed[0]]
        pres = [seeded, *(a for i, a in enumerate(schema.preconditions) if i != seed[0])]
        tuples = [seed[1], *(reached.get(a.predicate, set()) for a in pres[1:])]
    free_params = [p.name for p in schema.parameters]
    negatives = schema.negative_preconditions

    def statically_blocked(binding: dict[str, str]) -> bool:
        for atom in negatives:
            fact = _bind(atom, binding)
            if fact[0] in static_predicates and fact in static_true:
                return True
        return False

    # depth-first over the preconditions, then the parameters they leave free; an explicit
    # stack keeps long precondition or parameter lists clear of Python's recursion limit
    stack: list[tuple[int, dict[str, str]]] = [(0, {})]
    while stack:
        index, binding = stack.pop()
        if budget is not None:
            budget.step(schema)
        if index < len(pres):
            atom = pres[index]
            found = []
            for values in tuples[index]:
                new = binding
                ok = True
                for arg, value in zip(atom.args, values, strict=True):
                    if arg.startswith("?"):
                        bound = new.get(arg)
                        if bound is None:
                            if value not in typed[arg]:
                                ok = False
                                break
                            if new is binding:
                                new = dict(binding)
                            new[arg] = value
                        elif bound != value:
                            ok = False
                            break
                    elif arg != value:
                        ok = False
                        break
                if ok:
                    found.append((index + 1, new))
            stack.extend(reversed(found))
            continue
        rest = [p for p in free_params if p not in binding]
        if not rest:
            if not statically_blocked(binding):
                yield binding
            continue
        name = rest[0]
        stack.extend((index, {**binding, name: value}) for value in sorted(typed[name], reverse=True))


def _fact_text(fact: Fact) -> str:
    return "(" + " ".join((fact[0], *fact[1])) + ")"


def ground(domain: Domain, problem: Problem, limits: PlanLimits | None = None) -> GroundTask:
    """Ground ``problem`` of ``domain`` by reachability.

    :param limits: ``max_ground_actions`` and ``max_grounding_steps`` bound the work (None: unbounded).
    :raises DomainError: if the problem names a predicate or object the domain does not know.
    :raises WorkLimitError: past ``limits.max_ground_actions`` or ``limits.max_grounding_steps``.
    """
    budget = _Budget(limits)
    predicates = {p.name: p.arity for p in domain.predicates}
    for given in (*problem.init, *(a for alt in problem.goal for a in alt)):
        if given.predicate not in predicates:
            raise DomainError(f"problem {problem.name!r}: {given} uses unknown predicate {given.predicate!r}")
        if len(given.args) != predicates[given.predicate]:
            raise DomainError(f"problem {problem.name!r}: {given} has the wrong number of arguments")
    fluent_predicates = {a.predicate for s in domain.actions for a in (*s.add, *s.delete)}
    static_predicates = set(predicates) - fluent_predicates
    by_type = _objects_by_type(domain, problem)
    init_facts: set[Fact] = {(a.predicate, a.args) for a in problem.init}
    static_true = {f for f in init_facts if f[0] in static_predicates}

    reached: dict[str, set[tuple[str, ...]]] = {}
    for pred, args in init_facts:
        reached.setdefault(pred, set()).add(args)
    instances: dict[tuple[str, tuple[str, ...]], tuple[ActionSchema, dict[str, str]]] = {}
    delta: dict[str, set[tuple[str, ...]]] | None = None  # None: the first round joins everything
    while delta is None or delta:
        new_facts: list[Fact] = []
        for schema in domain.actions:
            if delta is None:
                bindings = _groundings(schema, reached, by_type, static_true, static_predicates, budget=budget)
                runs = [bindings]
            else:
                runs = [
                    _groundings(
                        schema, reached, by_type, static_true, static_predicates, (i, delta[a.predicate]), budget
                    )
                    for i, a in enumerate(schema.preconditions)
                    if a.predicate in delta
                ]
            for bindings in runs:
                for binding in bindings:
                    key = (schema.name, tuple(binding[p.name] for p in schema.parameters))
                    if key in instances:
                        continue
                    instances[key] = (schema, dict(binding))
                    budget.actions(len(instances), schema)
                    new_facts.extend(_bind(a, binding) for a in schema.add)
        delta = {}
        for pred, args in new_facts:
            bucket = reached.setdefault(pred, set())
            if args not in bucket:
                bucket.add(args)
                delta.setdefault(pred, set()).add(args)

    reachable: set[Fact] = {(p, args) for p, tuples in reached.items() for args in tuples}
    # compiled fact ids: reachable fluent atoms, sorted for determinism
    fluents = sorted(f for f in reachable if f[0] in fluent_predicates)
    fact_id = {f: i for i, f in enumerate(fluents)}
    facts = [_fact_text(f) for f in fluents]

    # atoms required false somewhere (and reachable, else the condition always holds)
    negated_atoms: set[Fact] = set()
    bound_instances = []
    for (name, args), (schema, binding) in sorted(instances.items()):
        negs = [_bind(a, binding) for a in schema.negative_preconditions]
        bound_instances.append((name, args, schema, binding, negs))
        negated_atoms.update(f for f in negs if f in fact_id)
    negated: dict[int, int] = {}
    for fact in sorted(negated_atoms):
        negated[fact_id[fact]] = len(facts)
        facts.append("(not " + _fact_text(fact) + ")")

    # every atom mentioned, for the dependence bitsets
    atom_id: dict[Fact, int] = {}

    def aid(fact: Fact) -> int:
        if fact not in atom_id:
            atom_id[fact] = len(atom_id)
        return 1 << atom_id[fact]

    ops: list[GroundOp] = []
    for name, args, schema, binding, negs in bound_instances:
        pre = 0
        dep_pre = 0
        for atom in schema.preconditions:
            fact = _bind(atom, binding)
            dep_pre |= aid(fact)
            if fact in fact_id:
                pre |= 1 << fact_id[fact]
        for fact in negs:
            dep_pre |= aid(fact)
            if fact in fact_id:
                pre |= 1 << negated[fact_id[fact]]
        add_facts = {_bind(a, binding) for a in schema.add}
        del_facts = {_bind(a, binding) for a in schema.delete}
        dep_add = 0
        dep_del = 0
        for fact in add_facts:
            dep_add |= aid(fact)
        for fact in del_facts:
            dep_del |= aid(fact)
        add = 0
        delete = 0
        for fact in add_facts:
            i = fact_id[fact]
            add |= 1 << i
            if i in negated and fact not in del_facts:
                delete |= 1 << negated[i]
        for fact in del_facts - add_facts:  # PDDL: an atom both added and deleted ends up true
            if fact in fact_id:
                i = fact_id[fact]
                delete |= 1 << i
                if i in negated:
                    add |= 1 << negated[i]
        if not add & ~pre and not delete:
            # it changes no state it applies in (e.g. driving from a place to itself): no plan
            # without detours uses it, and its no-ops do all it does in the planning graph
            continue
        action = GroundAction(name=name, args=args)
        ops.append(GroundOp(action, str(action), pre, add, delete, dep_pre, dep_add, dep_del))
    ops.sort(key=lambda op: op.text)

    init = 0
    for fact in init_facts:
        if fact in fact_id:
            init |= 1 << fact_id[fact]
    for i, neg in negated.items():
        if not init >> i & 1:
            init |= 1 << neg

    goals: list[int | None] = []
    for alternative in problem.goal:
        goal: int | None = 0
        for atom in alternative:
            fact = (atom.predicate, atom.args)
            if fact in fact_id:
                goal = None if goal is None else goal | 1 << fact_id[fact]
            elif not (fact[0] in static_predicates and fact in static_true):
                goal = None
        goals.append(goal)
    return GroundTask(facts=facts, ops=ops, init=init, goals=goals, negated=negated)
