"""A scenario: what a knowledge source hands to the rest of the pipeline."""

from __future__ import annotations

from pydantic import Field

from physplan.models._base import Finite, FrozenModel
from physplan.models.scene import AnyWorld
from physplan.models.tasks import Domain, Problem

__all__ = ["Override", "Scenario"]


class Override(FrozenModel):
    """A what-if change of one numeric property of one scenario individual (``--set box_c.mass=1.0``).

    Applied by the knowledge source to the scenario as written, before any
    validation, so the value is checked like one written in the file.
    """

    entity: str = Field(min_length=1, description="the individual, by its local name (box_c, robot)")
    prop: str = Field(min_length=1, description="the ontology property, by its local name (mass for pp:mass, maxForce)")
    value: Finite = Field(description="the new value, in the property's unit (pp:mass: kg, pp:maxForce: N)")

    @property
    def key(self) -> str:
        """``entity.property``, e.g. ``box_c.mass``."""
        return f"{self.entity}.{self.prop}"

    def __str__(self) -> str:
        return f"{self.key}={self.value}"


class Scenario(FrozenModel):
    """World + Domain + Problem, as one knowledge source understood a file."""

    id: str = Field(description="bundled name or file stem")
    source: str = Field(description="where it was read from (path or bundled name)")
    knowledge: str = Field("", description="name of the knowledge source that read it")
    world: AnyWorld | None = Field(
        None, description="geometry and physics (planar, or a scene in space); None for task-level-only input"
    )
    domain: Domain = Field(description="action schemas")
    problem: Problem = Field(description="objects, initial facts, goal alternatives")
    description: str = Field("", description="one-line human description")
    extra_levels: int = Field(
        0,
        ge=0,
        le=1000,
        description="task-planning levels the scenario asks beyond the planner's default horizon (its author "
        "knows a longer plan is worth weighing: picking is one action more than pushing); --extra-levels or "
        "--horizon given on a run replaces it",
    )
    overrides: tuple[Override, ...] = Field((), description="the what-if overrides applied when it was read")

    def __repr__(self) -> str:
        parts = []
        if self.world is not None:
            parts.append(f"{len(self.world.movable)} boxes, {len(self.world.regions)} regions")
        else:
            parts.append("task level only")
        goals = len(self.problem.goal)
        parts.append(f"{len(self.domain.actions)} action schemas, {goals} goal alternative{'' if goals == 1 else 's'}")
        return f"<Scenario {self.id!r}: {', '.join(parts)}; read by {self.knowledge or '?'} from {self.source}>"

    def __str__(self) -> str:
        return repr(self)
