"""Between physplan's task level and Unified Planning's problems, both ways.

- physplan → UP (:func:`to_up`): the PDDL export (``physplan.knowledge.pddl_export``)
  read by UP's own PDDL reader, so a UP engine sees exactly what any other
  PDDL planner would; plans come back through the export's name map.
- UP → physplan (:func:`from_up`): a classical UP problem (boolean fluents,
  instantaneous actions with conjunctive preconditions over fluents and their
  negations, unconditional boolean effects, a goal made of ``and``/``or`` over
  fluents) becomes a :class:`~physplan.Domain` and :class:`~physplan.Problem`.
  The goal's disjunctive normal form gives physplan's goal alternatives.
  Names that physplan cannot take (its names are letters, digits, ``_`` and
  ``-``, starting with a letter, compared in lower case) are rewritten; the
  returned :class:`UpNames` maps plans back to UP's objects and actions.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

from physplan.knowledge.pddl_export import PddlNames, domain_text, pddl_names, problem_text
from physplan.models import (
    ActionSchema,
    Atom,
    Domain,
    GroundAction,
    Parameter,
    Predicate,
    Problem,
    TypeDeclaration,
    TypedObject,
)
from unified_planning.exceptions import UPUnsupportedProblemTypeError
from unified_planning.io import PDDLReader
from unified_planning.model import FNode, InstantaneousAction
from unified_planning.model import Problem as UpProblem
from unified_planning.plans import ActionInstance, SequentialPlan

__all__ = ["MAX_GOAL_ALTERNATIVES", "UpNames", "from_up", "plan_from_up", "to_up"]

MAX_GOAL_ALTERNATIVES = 256
"""A goal whose disjunctive normal form has more alternatives than this is refused."""

_VALID = re.compile(r"^[a-z][a-z0-9_\-]*$")


# -- physplan → UP ------------------------------------------------------------------


def to_up(domain: Domain, problem: Problem, environment: Any = None) -> tuple[UpProblem, PddlNames]:
    """``domain`` + ``problem`` as a UP problem, read by UP's PDDL reader from physplan's PDDL export.

    :param environment: the UP environment to read into (default: UP's global one).
    :returns: the UP problem and the export's names (to map plans back).
    """
    names = pddl_names(domain, problem)
    reader = PDDLReader(environment)
    up_problem = reader.parse_problem_string(
        domain_text(domain, problem, names=names), problem_text(problem, domain, names=names)
    )
    return up_problem, names


def plan_from_up(plan: Any, names: PddlNames) -> tuple[GroundAction, ...]:
    """A UP sequential plan over a :func:`to_up` problem, in physplan's names."""
    return tuple(
        names.ground_action_from_pddl(instance.action.name, (p.object().name for p in instance.actual_parameters))
        for instance in plan.actions
    )


# -- UP → physplan ------------------------------------------------------------------


@dataclass
class UpNames:
    """physplan name ↔ UP object and action, for one converted problem."""

    environment: Any = None
    objects: dict[str, Any] = field(default_factory=dict)
    actions: dict[str, InstantaneousAction] = field(default_factory=dict)

    def plan(self, actions: Sequence[GroundAction]) -> SequentialPlan:
        """A physplan action sequence as a UP sequential plan."""
        return SequentialPlan([self.instance(a) for a in actions], self.environment)

    def instance(self, action: GroundAction) -> ActionInstance:
        """One physplan ground action as a UP action instance."""
        return ActionInstance(self.actions[action.name], tuple(self.objects[a] for a in action.args))


class _Namer:
    """Gives each UP name a valid, unique physplan name (the same UP name always gets the same one)."""

    def __init__(self) -> None:
        self.used: set[str] = {"object"}
        self.given: dict[tuple[str, str], str] = {}

    def __call__(self, kind: str, name: str) -> str:
        key = (kind, name)
        if key in self.given:
            return self.given[key]
        base = re.sub(r"[^a-z0-9_\-]", "_", name.lower())
        if not _VALID.match(base):
            base = f"{kind[0]}{base}"
        candidate, number = base, 2
        while candidate in self.used:
            candidate = f"{base}_{number}"
            number += 1
        self.used.add(candidate)
        self.given[key] = candidate
        return candidate


def _unsupported(message: str) -> UPUnsupportedProblemTypeError:
    return UPUnsupportedProblemTypeError(f"physplan-graphplan: {message}")


def from_up(problem: UpProblem) -> tuple[Domain, Problem, UpNames]:
    """A classical UP problem as physplan's domain and problem.

    :raises UPUnsupportedProblemTypeError: for anything outside typed STRIPS
        with negative preconditions and a disjunctive goal (numeric fluents,
        conditional effects, disjunctive or quantified preconditions, negative
        goals...), naming the element.
    """
    namer = _Namer()
    names = UpNames(environment=problem.environment)
    type_name = {}
    types = []
    for user_type in problem.user_types:
        type_name[user_type.name] = namer("type", user_type.name)
    for user_type in problem.user_types:
        father = user_type.father
        parent = "object" if father is None else type_name[father.name]
        types.append(TypeDeclaration(name=type_name[user_type.name], parent=parent))

    def typename(kind: Any) -> str:
        if not kind.is_user_type():
            raise _unsupported(f"type {kind} is not a user type")
        return type_name[kind.name]

    predicates = []
    fluent_name: dict[str, str] = {}
    for fluent in problem.fluents:
        if not fluent.type.is_bool_type():
            raise _unsupported(f"fluent {fluent.name} is not boolean ({fluent.type})")
        fluent_name[fluent.name] = namer("predicate", fluent.name)
        predicates.append(
            Predicate(name=fluent_name[fluent.name], types=tuple(typename(p.type) for p in fluent.signature))
        )
    objects = []
    for obj in problem.all_objects:
        name = namer("object", obj.name)
        names.objects[name] = obj
        objects.append(TypedObject(name=name, type=typename(obj.type)))
    object_name = {obj.name: name for name, obj in names.objects.items()}

    def atom(node: FNode, parameters: dict[str, str], where: str) -> Atom:
        if not node.is_fluent_exp():
            raise _unsupported(f"{where}: {node} is not a fluent")
        args = []
        for arg in node.args:
            if arg.is_parameter_exp():
                args.append(parameters[arg.parameter().name])
            elif arg.is_object_exp():
                args.append(object_name[arg.object().name])
            else:
                raise _unsupported(f"{where}: argument {arg} of {node} is neither a parameter nor an object")
        return Atom(predicate=fluent_name[node.fluent().name], args=tuple(args))

    actions = []
    for action in problem.actions:
        if not isinstance(action, InstantaneousAction):
            raise _unsupported(f"action {action.name} is not instantaneous")
        schema = namer("action", action.name)
        names.actions[schema] = action
        local = _Namer()  # parameters live in their own namespace, one per action
        parameters = {p.name: f"?{local('parameter', p.name)}" for p in action.parameters}
        where = f"action {action.name}"
        positive: list[Atom] = []
        negative: list[Atom] = []
        for condition in _conjuncts(action.preconditions, where):
            if condition.is_not():
                negative.append(atom(condition.arg(0), parameters, where))
            else:
                positive.append(atom(condition, parameters, where))
        add: list[Atom] = []
        delete: list[Atom] = []
        for effect in action.effects:
            if effect.is_conditional() or effect.is_forall() or not effect.is_assignment():
                raise _unsupported(f"{where}: effect {effect} is not a plain boolean assignment")
            value = effect.value
            if not (value.is_true() or value.is_false()):
                raise _unsupported(f"{where}: effect {effect} does not assign true or false")
            (add if value.is_true() else delete).append(atom(effect.fluent, parameters, where))
        actions.append(
            ActionSchema(
                name=schema,
                parameters=tuple(Parameter(name=parameters[p.name], type=typename(p.type)) for p in action.parameters),
                preconditions=tuple(dict.fromkeys(positive)),
                negative_preconditions=tuple(dict.fromkeys(negative)),
                add=tuple(dict.fromkeys(add)),
                delete=tuple(dict.fromkeys(delete)),
            )
        )

    init = []
    defaults = problem.fluents_defaults
    # PDDL problems default every fluent to false: the explicit values are the whole state then
    values = (
        problem.explicit_initial_values
        if all(defaults.get(f) is None or defaults[f].is_false() for f in problem.fluents)
        else problem.initial_values
    )
    for fluent_node, value in values.items():
        if value.is_true():
            init.append(atom(fluent_node, {}, "the initial state"))
        elif not value.is_false():
            raise _unsupported(f"the initial state: {fluent_node} := {value} is not boolean")
    goal = _dnf(problem.goals)
    if not goal:
        raise _unsupported("the goal can never hold (it is false)")
    if len(goal) > MAX_GOAL_ALTERNATIVES:
        raise _unsupported(
            f"the goal has {len(goal)} alternatives in disjunctive normal form, more than {MAX_GOAL_ALTERNATIVES}"
        )
    alternatives = tuple(tuple(dict.fromkeys(atom(node, {}, "the goal") for node in conj)) for conj in goal)
    domain = Domain(
        name=namer("domain", problem.name or "up-problem"),
        types=tuple(types),
        predicates=tuple(predicates),
        actions=tuple(actions),
        requirements=(":strips", ":typing") if types else (":strips",),
    )
    converted = Problem(
        name=namer("problem", problem.name or "up-problem"),
        domain=domain.name,
        objects=tuple(objects),
        init=tuple(init),
        goal=alternatives,
    )
    return domain, converted, names


def _conjuncts(conditions: Iterable[FNode], where: str) -> Iterator[FNode]:
    """The literals of a conjunction (``and`` flattened); anything else is refused."""
    for node in conditions:
        if node.is_and():
            yield from _conjuncts(node.args, where)
        elif node.is_true():
            continue
        elif node.is_fluent_exp() or (node.is_not() and node.arg(0).is_fluent_exp()):
            yield node
        else:
            raise _unsupported(f"{where}: precondition {node} is not a conjunction of fluents and negated fluents")


def _dnf(goals: Iterable[FNode]) -> list[tuple[FNode, ...]]:
    """The goal's disjunctive normal form over positive fluents: a list of conjunctions."""

    def walk(node: FNode) -> list[tuple[FNode, ...]]:
        if node.is_fluent_exp():
            return [(node,)]
        if node.is_true():
            return [()]
        if node.is_false():
            return []
        if node.is_and():
            result: list[tuple[FNode, ...]] = [()]
            for child in node.args:
                options = walk(child)
                result = [left + right for left, right in itertools.product(result, options)]
                if len(result) > MAX_GOAL_ALTERNATIVES:
                    break
            return result
        if node.is_or():
            return [conj for child in node.args for conj in walk(child)]
        raise _unsupported(f"the goal: {node} is not built from fluents with 'and' and 'or'")

    result: list[tuple[FNode, ...]] = [()]
    for goal in goals:
        result = [left + right for left, right in itertools.product(result, walk(goal))]
    return list(dict.fromkeys(result))
