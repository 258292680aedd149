"""physplan plugin 'papercost' (bundled): the paper's physical costs and α ranking.

Registers the cost model ``paper``:

- push cost ``c_p = Σ_k |f_k|·d_k/Δt_k`` [J/s] per push action,
- move cost ``c_m = Σ_i |f_i|·Δt_i·ρ_i`` [N·m·s] per move action,
- task-feasibility ``α_j = μ·C_p^j/max C_p + (1−μ)·C_m^j/max C_m`` over the feasible plans.

The implementation lives in :mod:`physplan_papercost.cost` and
:mod:`physplan_papercost.ranking`, imported when the component is created.
"""

from __future__ import annotations

from physplan import Registry, hookimpl
from physplan.protocols import CostModel
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["PaperOptions", "physplan_register_cost_models"]


class PaperOptions(BaseModel):
    """The options of the ``paper`` cost model."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    mu: float = Field(0.5, ge=0, le=1, description="weight μ of the push cost in α, in [0, 1] [-]")


def _paper_cost(*, mu: float) -> CostModel:
    from physplan_papercost.cost import PaperCost

    return PaperCost(mu=mu)


@hookimpl
def physplan_register_cost_models(registry: Registry[CostModel]) -> None:
    """Register the ``paper`` cost model."""
    registry.add(
        "paper",
        _paper_cost,
        description="the paper's push cost Σ|f|·d/Δt and move cost Σ|f|·Δt·ρ, ranked by α (Akbari et al. 2015)",
        capabilities={"move", "push"},
        options=PaperOptions,
    )
