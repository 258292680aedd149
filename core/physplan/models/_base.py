"""The base of every physplan data model: frozen, strict, with units in the docs."""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict


class FrozenModel(BaseModel):
    """Immutable plain data passed between pipeline stages.

    Sequences are tuples, so a frozen model cannot be changed in place either.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", validate_default=True)


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise ValueError(f"must be a finite number, got {value!r}")
    return value


Finite = Annotated[float, AfterValidator(_finite)]
"""A float that is neither NaN nor infinite."""
