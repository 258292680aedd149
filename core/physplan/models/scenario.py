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
