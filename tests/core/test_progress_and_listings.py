"""What a long command shows while it runs, and what ``physplan plugins`` lists.

The progress display is fed the events a run sends (``ProgressEvent``), on a
console that is a terminal and on one that is not.
"""

from __future__ import annotations

import io
import json
import re
from typing import Any

import physplan
import pytest
from physplan import hookimpl
from physplan.cli._progress import progress_display
from physplan.models import ActionOutcome, ActionStatus, GroundAction
from physplan.physics.playout import ProgressEvent
from rich.console import Console

MOVE = "(move robot m_a p1)"
PUSH = "(push robot box_a m_a m_b1 p2 p1)"


def _solved(action: str) -> ActionOutcome:
    return ActionOutcome(
        action=GroundAction.parse(action),
        kind="move",
        status=ActionStatus.SOLVED,
        end_state=(0.0,),
        propagations=7,
    )


def _events() -> list[ProgressEvent]:
    return [
        ProgressEvent("setup"),
        ProgressEvent("knowledge"),
        ProgressEvent("task planning"),
        ProgressEvent("motion planning", 0, 3, (MOVE,)),
        ProgressEvent("motion planning", 1, 3, (), finished=_solved(MOVE), position=0),
        ProgressEvent("motion planning", 1, 3, (PUSH,)),
        ProgressEvent("motion planning", 2, 3, (), finished=_solved(PUSH), position=1),
        ProgressEvent("motion planning", 3, 3, (), finished=_solved(MOVE), position=0),
        ProgressEvent("costs"),
    ]


def _screens(raw: str) -> list[str]:
    """Every distinct line the live display drew, escape codes removed."""
    lines = []
    for part in re.split(r"\r|\n|\x1b\[2K|\x1b\[1A", raw):
        text = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", part).strip()
        if text and text not in lines:
            lines.append(text)
    return lines


def test_on_a_terminal_it_names_the_stage_and_the_running_action_with_counts_and_times() -> None:
    out = io.StringIO()
    console = Console(file=out, force_terminal=True, width=140, color_system=None)
    with progress_display(console=console) as progress:
        assert progress is not None
        for event in _events():
            progress(event)
            progress_refresh(console)
    screens = _screens(out.getvalue())
    joined = "\n".join(screens)
    for stage in ("setup: building the components", "reading the scenario", "task planning: every plan"):
        assert stage in joined, stage
    assert any(line.startswith(f"simulating {MOVE}") and "0/3" in line for line in screens), screens
    assert any(line.startswith(f"simulating {PUSH}") and "1/3" in line for line in screens), screens
    # Pricing keeps the actions' count (it used to drop back to 0/3).
    pricing = [line for line in screens if line.startswith("pricing and ranking the plans")]
    assert pricing
    assert all("3/3" in line for line in pricing), pricing
    assert all(re.search(r"\d:\d\d:\d\d", line) for line in screens if "/3" in line)  # elapsed
    assert all(" eta" in line for line in screens if "/3" in line)


def progress_refresh(console: Console) -> None:
    """Draw the live display now (rich otherwise redraws on its own clock)."""
    for display in getattr(console, "_live_stack", []):
        display.refresh()


def test_elsewhere_it_logs_one_line_per_stage_and_settled_action_with_an_eta() -> None:
    out = io.StringIO()
    console = Console(file=out, force_terminal=False, width=200)
    with progress_display(console=console) as progress:
        assert progress is not None
        for event in _events():
            progress(event)
    lines = out.getvalue().splitlines()
    assert lines[0].startswith("physplan: setup: building the components (")
    assert lines[1].startswith("physplan: reading the scenario (")
    assert any(line.startswith(f"physplan: 1/3 {MOVE} solved (7 propagations; ") and ", eta " in line for line in lines)
    assert any(line.startswith("physplan: 3/3 ") and "eta" not in line for line in lines)
    assert lines[-1].startswith("physplan: pricing and ranking the plans (")


def test_quiet_shows_nothing() -> None:
    with progress_display(quiet=True) as progress:
        assert progress is None


def test_plugins_lists_an_unavailable_component_with_its_reason(plugin_sandbox: Any, physplan_cli: Any) -> None:
    sandbox = plugin_sandbox()

    class Engines:
        @hookimpl
        def physplan_register_propagators(self, registry: Any) -> None:
            registry.add("works", object)
            registry.add("needs-gpu", object, unavailable="no CUDA device on this machine")

    sandbox.register(Engines(), "engines")
    table = physplan_cli("plugins")
    assert table.exit_code == 0, table.stderr
    assert "propagator: works (unavailable:" in table.stdout  # the table wraps the cell at 80 columns
    assert "needs-gpu)" in table.stdout
    assert "unavailable: propagator 'needs-gpu' (plugin 'engines'): no CUDA device on this machine" in table.stdout
    listing = json.loads(physplan_cli("plugins", "--json").stdout)
    (engines,) = (p for p in listing if p["name"] == "engines")
    assert engines["unavailable"] == {"propagator": {"needs-gpu": "no CUDA device on this machine"}}
    # Never used by default or by name: the error says why and what works.
    with pytest.raises(
        physplan.NotAvailableError, match="not available here: no CUDA device on this machine; available: works"
    ):
        physplan.select("propagator", "needs-gpu")
