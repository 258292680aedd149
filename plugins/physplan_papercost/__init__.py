"""physplan plugin 'papercost' (bundled): the paper's physical costs and α ranking.

Registers the cost model ``paper``, which prices cost terms by their quantity
(it names no kind of action):

- push cost ``C_p`` [J/s]: the terms of quantity ``object_power`` (the ``push``
  kind's ``c_p = Σ_k |F_k|·d_k/Δt_k``, ``F_k`` the mean force the robot exerted
  on the pushed object; a pull's rope power alike),
- move cost ``C_m`` [N·m·s]: the terms of quantity ``drive_effort`` (the ``move``
  kind's ``c_m = Σ_i |f_i|·Δt_i·ρ_i``),
- task-feasibility ``α_j = μ·C_p^j/max C_p + (1−μ)·C_m^j/max C_m`` over the feasible plans.

An arm's pick and place (in a scene in space) measure the same two
quantities: ``lift_power`` = m·g·ΣΔz⁺/T (quantity ``object_power``, the power
delivered to the carried object) and ``drive_effort`` = Σ|τ̄|·Δt·Δq over the
arm's joints and motions; their ``joint_work`` (Σ|τ·q̇|·Δt [J], quantity
``joint_work``) is reported, not priced (docs/paper.md, "Pick and place with
an arm");

and ``paper-control``, the same with ``C_p`` from the quantity ``control_power``
(``F_k`` read as the robot's control force ``f_k``, the literal reading of the
paper's eq. 1), for comparison.

The implementation lives in :mod:`physplan_papercost.cost` and
:mod:`physplan_papercost.ranking`, imported when the component is created.
"""

from __future__ import annotations

from typing import Literal

from physplan import Registry, hookimpl
from physplan.plugin.protocols import CostModel
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["PaperOptions", "physplan_register_cost_models"]


class PaperOptions(BaseModel):
    """The options of the ``paper`` and ``paper-control`` cost models."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    mu: float = Field(0.5, ge=0, le=1, description="weight μ of the push cost in α, in [0, 1] [-]")
    push_force: Literal["contact", "control"] = Field(
        "contact",
        description="the force of eq. 1: 'contact' (the mean force on the pushed object) or 'control' "
        "(the robot's sampled control force)",
    )
    normaliser: Literal["max", "floor"] = Field(
        "max",
        description="what α divides C_p and C_m by: 'max' (the feasible plans' largest costs, the paper's) or "
        "'floor' (the largest of every plan's floor, known before any physics: a ranking the best-first search "
        "can prune exactly by)",
    )


class PaperControlOptions(PaperOptions):
    """``paper-control``: the paper's model with the control-force reading of eq. 1."""

    push_force: Literal["contact", "control"] = Field(
        "control", description="the force of eq. 1 (this model's default: the robot's control force)"
    )


def _paper_cost(
    *, mu: float, push_force: Literal["contact", "control"], normaliser: Literal["max", "floor"] = "max"
) -> CostModel:
    from physplan_papercost.cost import PaperCost

    return PaperCost(mu=mu, push_force=push_force, normaliser=normaliser)


@hookimpl
def physplan_register_cost_models(registry: Registry[CostModel]) -> None:
    """Register the ``paper`` and ``paper-control`` cost models."""
    registry.add(
        "paper",
        _paper_cost,
        description="the paper's push cost Σ|F|·d/Δt (F: the force on the pushed object) and move cost "
        "Σ|f|·Δt·ρ, ranked by α (Akbari et al. 2015)",
        options=PaperOptions,
    )
    registry.add(
        "paper-control",
        _paper_cost,
        description="'paper' with the push cost's force read as the robot's control force (for comparison)",
        options=PaperControlOptions,
    )
