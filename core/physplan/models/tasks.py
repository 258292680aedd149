"""The task level: typed STRIPS domains, problems with goal alternatives, ground actions."""

from __future__ import annotations

import re
from collections.abc import Iterable

from pydantic import Field, model_validator

from physplan.models._base import FrozenModel

__all__ = [
    "ActionSchema",
    "Atom",
    "Domain",
    "GroundAction",
    "Parameter",
    "Predicate",
    "Problem",
    "RoleBinding",
    "TypeDeclaration",
    "TypedObject",
]

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")


def _check_name(value: str, what: str) -> str:
    if not _NAME.match(value):
        raise ValueError(f"{what} {value!r} is not a valid name (letters, digits, '_' and '-', starting with a letter)")
    return value


class TypeDeclaration(FrozenModel):
    """An object type and its parent type (``object`` at the root)."""

    name: str = Field(description="type name")
    parent: str | None = Field("object", description="parent type; None only for 'object'")


class Predicate(FrozenModel):
    """A predicate symbol with typed arguments."""

    name: str = Field(description="predicate symbol, lower case")
    types: tuple[str, ...] = Field((), description="type of each argument; the arity is their number")

    @property
    def arity(self) -> int:
        """Number of arguments."""
        return len(self.types)


class Parameter(FrozenModel):
    """A typed action parameter, written ``?name``."""

    name: str = Field(description="variable name including the leading '?'")
    type: str = Field("object", description="type of the values it ranges over")

    @model_validator(mode="after")
    def _variable(self) -> Parameter:
        if not self.name.startswith("?") or len(self.name) < 2:
            raise ValueError(f"parameter {self.name!r} must start with '?'")
        return self


class Atom(FrozenModel):
    """A predicate applied to arguments: parameters (``?x``) or object names.

    A ground atom (a fact) has only object names.
    """

    predicate: str = Field(description="predicate symbol")
    args: tuple[str, ...] = Field((), description="parameters or objects")

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"

    @property
    def is_ground(self) -> bool:
        """Whether no argument is a parameter."""
        return not any(a.startswith("?") for a in self.args)


class RoleBinding(FrozenModel):
    """Which parameter of a schema plays which role of its action kind.

    The roles are the kind's own (:attr:`physplan.KindSpec.roles`); for the
    bundled ``push``: ``robot``, ``object``, ``from``, ``critical``, ``opens``, ``path``.
    """

    role: str = Field(description="role name")
    parameter: str = Field(description="parameter (with '?') that plays it")


class ActionSchema(FrozenModel):
    """A typed STRIPS action schema with the kind of action that plays it out in physics."""

    name: str = Field(description="action name, lower case")
    parameters: tuple[Parameter, ...] = Field((), description="typed parameters")
    preconditions: tuple[Atom, ...] = Field((), description="atoms that must hold")
    negative_preconditions: tuple[Atom, ...] = Field((), description="atoms that must not hold")
    add: tuple[Atom, ...] = Field((), description="atoms made true")
    delete: tuple[Atom, ...] = Field((), description="atoms made false")
    kind: str | None = Field(
        None, description="the action kind that plays it out in physics (a registered kind); None: task level only"
    )
    roles: tuple[RoleBinding, ...] = Field((), description="parameters that play the kind's roles")

    @model_validator(mode="after")
    def _parameters_used(self) -> ActionSchema:
        if self.kind is not None:
            _check_name(self.kind, "action kind")
        names = [p.name for p in self.parameters]
        if len(set(names)) != len(names):
            raise ValueError(f"action {self.name!r} declares a parameter twice: {names}")
        declared = set(names)
        for group in (self.preconditions, self.negative_preconditions, self.add, self.delete):
            for atom in group:
                for arg in atom.args:
                    if arg.startswith("?") and arg not in declared:
                        raise ValueError(f"action {self.name!r}: {atom} uses undeclared parameter {arg!r}")
        for binding in self.roles:
            if binding.parameter not in declared:
                raise ValueError(
                    f"action {self.name!r}: role {binding.role!r} bound to undeclared parameter {binding.parameter!r}"
                )
        return self

    def role(self, role: str) -> str | None:
        """The parameter that plays ``role``, or None."""
        for binding in self.roles:
            if binding.role == role:
                return binding.parameter
        return None


class Domain(FrozenModel):
    """A typed STRIPS domain."""

    name: str = Field(description="domain name")
    types: tuple[TypeDeclaration, ...] = Field((), description="type hierarchy")
    constants: tuple[TypedObject, ...] = Field((), description="objects every problem of the domain has")
    predicates: tuple[Predicate, ...] = Field((), description="predicate symbols")
    actions: tuple[ActionSchema, ...] = Field((), description="action schemas")
    requirements: tuple[str, ...] = Field((), description="PDDL requirements, e.g. ':typing'")

    @model_validator(mode="after")
    def _consistent(self) -> Domain:
        arity = {p.name: p.arity for p in self.predicates}
        for action in self.actions:
            for group in (action.preconditions, action.negative_preconditions, action.add, action.delete):
                for atom in group:
                    if atom.predicate not in arity:
                        raise ValueError(f"action {action.name!r} uses unknown predicate {atom.predicate!r}")
                    if len(atom.args) != arity[atom.predicate]:
                        raise ValueError(
                            f"action {action.name!r}: {atom} has {len(atom.args)} arguments, "
                            f"predicate {atom.predicate!r} takes {arity[atom.predicate]}"
                        )
        names = [a.name for a in self.actions]
        if len(set(names)) != len(names):
            raise ValueError(f"domain {self.name!r} defines an action twice: {sorted(names)}")
        return self

    def supertypes(self, kinds: Iterable[str] = ()) -> dict[str, frozenset[str]]:
        """Type → itself, every type above it and ``object``: the types an object of that type has.

        Every declared type, ``object`` and each of ``kinds`` is a key; a type that is
        not declared (given in ``kinds``, or named only as a parent) is itself and
        ``object``. A cycle in the declarations ends the walk up.
        """
        parent = {t.name: t.parent or "object" for t in self.types if t.name != "object"}
        result: dict[str, frozenset[str]] = {"object": frozenset({"object"})}
        for name in (*parent, *kinds):
            if name in result:
                continue
            chain = {name, "object"}
            current = name
            while current in parent and parent[current] not in chain:
                current = parent[current]
                chain.add(current)
            result[name] = frozenset(chain)
        return result

    def action(self, name: str) -> ActionSchema:
        """The schema called ``name``; ``KeyError`` if there is none."""
        for action in self.actions:
            if action.name == name:
                return action
        raise KeyError(name)


class TypedObject(FrozenModel):
    """A problem object and its type."""

    name: str = Field(description="object name")
    type: str = Field("object", description="object type")


class Problem(FrozenModel):
    """Objects, initial facts and the goal as alternatives (the paper's possible conditions)."""

    name: str = Field(description="problem name")
    domain: str = Field(description="name of the domain it belongs to")
    objects: tuple[TypedObject, ...] = Field((), description="objects")
    init: tuple[Atom, ...] = Field((), description="ground facts true at the start")
    goal: tuple[tuple[Atom, ...], ...] = Field(
        min_length=1, description="goal alternatives: reaching any one conjunction solves the problem"
    )

    @model_validator(mode="after")
    def _ground(self) -> Problem:
        for fact in self.init:
            if not fact.is_ground:
                raise ValueError(f"initial fact {fact} is not ground")
        for i, alternative in enumerate(self.goal):
            for fact in alternative:
                if not fact.is_ground:
                    raise ValueError(f"goal alternative {i}: {fact} is not ground")
        return self


class GroundAction(FrozenModel):
    """An action schema applied to objects, written PDDL-style: ``(move robot m_a p1)``."""

    name: str = Field(description="schema name")
    args: tuple[str, ...] = Field((), description="objects, in parameter order")

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"

    @classmethod
    def parse(cls, text: str) -> GroundAction:
        """Read ``(name arg ...)`` back."""
        inner = text.strip()
        if not (inner.startswith("(") and inner.endswith(")")):
            raise ValueError(f"not a ground action: {text!r}")
        parts = inner[1:-1].split()
        if not parts:
            raise ValueError(f"not a ground action: {text!r}")
        return cls(name=parts[0].lower(), args=tuple(p.lower() for p in parts[1:]))

    def binding(self, schema: ActionSchema) -> dict[str, str]:
        """Map each parameter of ``schema`` to this action's argument."""
        if len(schema.parameters) != len(self.args):
            raise ValueError(f"{self} has {len(self.args)} arguments, {schema.name!r} takes {len(schema.parameters)}")
        return {p.name: a for p, a in zip(schema.parameters, self.args, strict=True)}


Domain.model_rebuild()
