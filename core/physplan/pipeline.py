"""The main job: scenario → plans → physics → costs → report (``physplan.run``)."""

from __future__ import annotations

from typing import Any

from physplan.errors import NotAvailableError
from physplan.models import Report, Scenario

__all__ = ["run"]


def run(scenario: Scenario | str, **options: Any) -> Report:
    """Evaluate every task plan of ``scenario`` in physics and rank them.

    Not available yet: the pipeline lands with the cost-model work.
    """
    raise NotAvailableError("physplan.run: the physics evaluation pipeline is not available in this version yet")
