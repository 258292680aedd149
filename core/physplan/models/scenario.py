"""A scenario: what a knowledge source hands to the rest of the pipeline."""

from __future__ import annotations

from pydantic import Field

from physplan.models._base import FrozenModel
from physplan.models.tasks import Domain, Problem
from physplan.models.world import World

__all__ = ["Scenario"]


class Scenario(FrozenModel):
    """World + Domain + Problem, as one knowledge source understood a file."""

    id: str = Field(description="bundled name or file stem")
    source: str = Field(description="where it was read from (path or bundled name)")
    knowledge: str = Field("", description="name of the knowledge source that read it")
    world: World | None = Field(None, description="geometry and physics; None for task-level-only input")
    domain: Domain = Field(description="action schemas")
    problem: Problem = Field(description="objects, initial facts, goal alternatives")
    description: str = Field("", description="one-line human description")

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

    def _repr_html_(self) -> str:
        """Jupyter's rich display: what the scenario holds and a drawing of its world (inline SVG)."""
        from physplan.html import scenario_fragment

        return scenario_fragment(self)
