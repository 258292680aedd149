"""How much work one request may ask for: documented limits, each raisable, checked before the work starts.

A typo can ask for a lifetime of work — ``--seeds 1-3000000``, ``--horizon
1000000000``, ``-o physics.substep=1e-12`` — or for more memory than the
machine has (an action of six parameters over forty objects has 4·10⁹
groundings). Each limit below is checked where the amount is decided, before
the work starts, and a request beyond it is refused in one line
(:class:`~physplan.errors.WorkLimitError`, exit status 2) naming the request,
the limit and how to raise it: the environment variable
``PHYSPLAN_LIMIT_<NAME>`` (``PHYSPLAN_LIMIT_RUNS=500000``).

The defaults leave a wide margin over everything physplan ships: the bundled
scenarios and the 51 IPC instances of ``benchmarks/`` ground at most 372
actions, search at most 12 levels and run in 50,000 propagations per action.

| limit | default | what it bounds |
|---|---|---|
| ``substeps_per_action`` | 100,000,000 | physics sub-steps of one action: budget × longest control (2 s) / sub-step |
| ``sim_substeps`` | 10,000,000 | physics sub-steps of one ``physplan sim`` (``--seconds`` / ``--substep``) |
| ``propagations`` | 10,000,000 | propagations per action (``--budget``; the default is 50,000) |

The sub-step is the propagator's ``substep`` option when given
(``-o physics.substep=…``, the bundled engines' name), else theirs, 1/60 s:
the default budget takes at most 6,000,000 sub-steps.
| ``graph_levels`` | 1,000 | planning-graph levels (``--horizon``, ``--extra-levels``); 10,000 levels take minutes |
| ``ground_actions`` | 20,000 | ground actions a task planner builds (memory grows with actions × facts) |
| ``grounding_steps`` | 2,000,000 | partial bindings a task planner tries while grounding |
| ``runs`` | 100,000 | runs of one study or benchmark (configurations × seeds); the first is recorded within seconds |
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from physplan.errors import WorkLimitError

__all__ = ["LIMITS", "WorkLimit", "work_limit"]


@dataclass(frozen=True)
class WorkLimit:
    """One documented limit: its name, default, unit and what it bounds."""

    name: str
    default: int
    unit: str
    description: str

    @property
    def variable(self) -> str:
        """The environment variable that raises (or lowers) it: ``PHYSPLAN_LIMIT_RUNS``."""
        return f"PHYSPLAN_LIMIT_{self.name.upper()}"

    @property
    def value(self) -> int:
        """The limit in force: :attr:`variable` if set, else :attr:`default`.

        :raises WorkLimitError: for a variable that is not a positive whole number.
        """
        text = os.environ.get(self.variable, "").strip().replace("_", "")
        if not text:
            return self.default
        if not text.isdigit() or int(text) < 1:
            raise WorkLimitError(
                f"{self.variable}={os.environ[self.variable]!r}: the limit must be a positive whole number"
            )
        return int(text)

    def check(self, amount: float, what: str) -> None:
        """Refuse ``amount`` (in :attr:`unit`) asked for by ``what`` if it is beyond the limit.

        :param what: the request, as the user wrote it (``"--horizon 1000000"``).
        :raises WorkLimitError: naming the request, the amount, the limit and how to raise it.
        """
        limit = self.value
        if amount > limit:
            shown = f"{amount:,.0f}" if amount < 1e18 else f"{amount:.3g}"
            raise WorkLimitError(
                f"{what}: {shown} {self.unit}, more than the limit of {limit:,} ({self.description}); "
                f"raise it with {self.variable}=N if that is meant"
            )


LIMITS: dict[str, WorkLimit] = {
    limit.name: limit
    for limit in (
        WorkLimit("substeps_per_action", 100_000_000, "physics sub-steps", "physics sub-steps one action may take"),
        WorkLimit("sim_substeps", 10_000_000, "physics sub-steps", "physics sub-steps of one physplan sim"),
        WorkLimit("propagations", 10_000_000, "propagations", "propagations per action"),
        WorkLimit("graph_levels", 1_000, "levels", "planning-graph levels"),
        WorkLimit("ground_actions", 20_000, "ground actions", "ground actions of one task"),
        WorkLimit("grounding_steps", 2_000_000, "bindings", "bindings tried while grounding one task"),
        WorkLimit("runs", 100_000, "runs", "runs of one study or benchmark"),
    )
}
"""Every limit, by name (the table of the module docs)."""


def work_limit(name: str) -> WorkLimit:
    """The limit called ``name`` (a key of :data:`LIMITS`); ``KeyError`` for another."""
    return LIMITS[name]
