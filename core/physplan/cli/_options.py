"""Options several commands share."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import click

__all__ = ["overrides_option"]

F = TypeVar("F", bound=Callable[..., Any])


def overrides_option(command: F) -> F:
    """``--set ENTITY.PROPERTY=VALUE`` (repeatable), handed to the command as ``overrides``."""
    option = click.option(
        "--set",
        "overrides",
        multiple=True,
        metavar="ENTITY.PROPERTY=VALUE",
        help="What if: give a scenario individual's numeric property another value before the scenario is "
        "checked, e.g. --set box_c.mass=1.0 (repeatable; properties as in the ontology: mass, friction, "
        "maxForce, drag, x, y, ...).",
    )
    return option(command)
