"""Kinds of action, declared: the roles of their parameters, what they need of a propagator, the motion
problem they pose, and the cost terms they measure.

A kind of action (``move``, ``push``, ``pull``, ``pick`` ...) is a component a
plugin registers (hook ``physplan_register_action_kinds``). What the rest of the
pipeline needs to know about it *before* anything is simulated is this
declaration, :class:`KindSpec`:

- its :class:`Role` s: which parameters of an action schema of this kind are
  the robot, the object, the target region, the critical regions...;
- ``needs``: the propagator capabilities its physics requires (``planar``,
  ``attach``, ``grasp``...);
- ``family``: the family of motion problem it poses, which decides the motion
  planners that can play it out (``control``: a goal over the state of a
  force-driven robot, which any control planner solves);
- its :class:`CostTerm` s: what it measures in the physics log of a played-out
  action, each an instance of a physical *quantity* that cost models price.

Terms are how kinds and cost models meet without naming each other: the
``pull`` kind's term ``rope_power`` measures the quantity ``object_power`` (power
delivered to the object, J/s), as the ``push`` kind's ``contact_power`` does, so
a cost model that prices ``object_power`` prices both.
"""

from __future__ import annotations

import re
from typing import Literal

from pydantic import Field, model_validator

from physplan.models._base import Finite, FrozenModel

__all__ = ["ROLE_ENTITIES", "CostTerm", "KindSpec", "MeasuredTerm", "Role"]

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")

RoleEntity = Literal["robot", "object", "region", "path", "surface", "any"]
ROLE_ENTITIES: tuple[RoleEntity, ...] = ("robot", "object", "region", "path", "surface", "any")
"""What a role's value may be: the robot, a movable object, a region, a path, a placement surface, or anything."""


def _snake(value: str, what: str) -> str:
    if not _NAME.match(value):
        raise ValueError(f"{what} {value!r} must be lower case letters, digits and '_', starting with a letter")
    return value


class Role(FrozenModel):
    """A part an action parameter plays for the physics: ``robot``, ``object``, ``target``, ``critical``..."""

    name: str = Field(description='role name, as scenarios bind it (pp:role "object")')
    entity: RoleEntity = Field("any", description="what its value must be in the world")
    required: bool = Field(True, description="every schema of the kind binds it")
    repeated: bool = Field(False, description="it may be bound to several parameters (several critical regions)")
    description: str = Field("", description="what the role means, one line")
    task_level: bool = Field(
        False,
        description="the physics never reads it (neither the kind nor a motion planner may): two actions "
        "that differ only in task-level roles play out alike from the same state, so their outcome is shared",
    )

    @model_validator(mode="after")
    def _named(self) -> Role:
        _snake(self.name, "role name")
        return self


class CostTerm(FrozenModel):
    """A cost term a kind measures in the physics log of a played-out action.

    ``quantity`` is the physical quantity it is an instance of; cost models
    price quantities, so two kinds that measure the same quantity are priced
    alike by every model that knows it.
    """

    name: str = Field(description="term name in reports, e.g. 'contact_power'")
    quantity: str = Field(description="the physical quantity it measures, e.g. 'object_power'")
    unit: str = Field(description="unit of its values, e.g. 'J/s'")
    description: str = Field("", description="how it is computed, one line")

    @model_validator(mode="after")
    def _named(self) -> CostTerm:
        _snake(self.name, "cost term name")
        _snake(self.quantity, "cost term quantity")
        return self


class KindSpec(FrozenModel):
    """What a kind of action declares: roles, propagator needs, motion-problem family, cost terms."""

    roles: tuple[Role, ...] = Field(description="the roles its schemas bind, in the usual parameter order")
    family: str = Field(description="the family of motion problem it poses, e.g. 'control'")
    needs: tuple[str, ...] = Field((), description="propagator capabilities its physics requires, e.g. ('planar',)")
    terms: tuple[CostTerm, ...] = Field((), description="the cost terms it measures, in report order")
    in_space: KindSpec | None = Field(
        None,
        description="what the kind declares in a scene in space (an arm), when it differs from the plane's "
        "(another problem family, other needs and terms); None: it is played in the plane only",
    )

    @model_validator(mode="after")
    def _unique(self) -> KindSpec:
        for what, names in (("role", [r.name for r in self.roles]), ("cost term", [t.name for t in self.terms])):
            if len(set(names)) != len(names):
                raise ValueError(f"{what} names repeat: {names}")
        _snake(self.family.replace("-", "_"), "motion-problem family")
        return self

    def for_world(self, spatial: bool) -> KindSpec | None:
        """The declaration that applies in a world in space (``spatial``) or in the plane; None if it does not apply."""
        if not spatial:
            return self
        return self.in_space

    def role(self, name: str) -> Role | None:
        """The role called ``name``, or None."""
        return next((role for role in self.roles if role.name == name), None)

    def quantities(self) -> frozenset[str]:
        """The quantities its terms measure."""
        return frozenset(term.quantity for term in self.terms)


class MeasuredTerm(FrozenModel):
    """One cost term of one played-out action, as the kind measured it."""

    name: str = Field(description="term name, e.g. 'contact_power'")
    quantity: str = Field(description="the physical quantity it measures, e.g. 'object_power'")
    unit: str = Field(description="unit of the value, e.g. 'J/s'")
    value: Finite | None = Field(description="the measured value; None when the action was not solved (infinite)")


KindSpec.model_rebuild()
