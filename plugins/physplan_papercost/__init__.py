"""physplan plugin 'papercost' (bundled): the paper's physical costs and α ranking.

Registers the cost model ``paper``:

- push cost ``c_p = Σ_k |F_k|·d_k/Δt_k`` [J/s] per push action, ``F_k`` the
  mean force the robot exerted on the pushed object (contact impulse / Δt_k),
- move cost ``c_m = Σ_i |f_i|·Δt_i·ρ_i`` [N·m·s] per move action,
- task-feasibility ``α_j = μ·C_p^j/max C_p + (1−μ)·C_m^j/max C_m`` over the feasible plans;

and ``paper-control``, the same with ``F_k`` read as the robot's control
force ``f_k`` (the literal reading of the paper's eq. 1), for comparison.

The implementation lives in :mod:`physplan_papercost.cost` and
:mod:`physplan_papercost.ranking`, imported when the component is created.
"""

from __future__ import annotations

from typing import Any

from physplan import Registry, hookimpl

__all__ = ["physplan_register_cost_models"]


def _paper_cost(**options: Any) -> Any:
    from physplan_papercost.cost import PaperCost

    return PaperCost(**options)


def _paper_control_cost(**options: Any) -> Any:
    from physplan_papercost.cost import PaperCost

    return PaperCost(**{"push_force": "control", **options})


@hookimpl
def physplan_register_cost_models(registry: Registry) -> None:
    """Register the ``paper`` and ``paper-control`` cost models."""
    registry.add(
        "paper",
        _paper_cost,
        description="the paper's push cost Σ|F|·d/Δt (F: the force on the pushed object) and move cost "
        "Σ|f|·Δt·ρ, ranked by α (Akbari et al. 2015)",
        capabilities={"move", "push"},
    )
    registry.add(
        "paper-control",
        _paper_control_cost,
        description="'paper' with the push cost's force read as the robot's control force (for comparison)",
        capabilities={"move", "push"},
    )
