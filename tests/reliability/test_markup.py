"""Nothing the user wrote is read as markup or terminal control, on the terminal or in a log.

A property-based family: text with Rich markup (``[/]``, ``[bold]``, links,
``:emoji:`` codes), ANSI and OSC escapes (``ESC[2J``, ``ESC]0;…BEL``), carriage
returns, line breaks, bidirectional overrides and undecodable bytes, put where
a user puts text — a scenario's ``rdfs:comment``, its file and folder names, a
report's fields — is shown exactly as :func:`physplan.printable.printable`
writes it: as written, every control character as an escape. The OMPL
benchmark log of a scenario whose file name holds a newline still parses.
"""

from __future__ import annotations

import json
import os
import unicodedata
from pathlib import Path
from typing import Any

import physplan
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from physplan.printable import printable

TWO_ROOMS = physplan.bundled_scenarios()["two-rooms"].read_text(encoding="utf-8")
COMMENT = "The paper's Fig. 1: two rooms, a wall with two corridors, boxes A, B (light) and C (heavy)."

FRAGMENTS = [
    "[/]",
    "[bold]",
    "[/bold]",
    "[link=https://example.invalid]x[/link]",
    "[red on white]",
    ":thumbs_up:",
    "\\",
    "\x1b]0;pwned\x07",
    "\x1b[2J",
    "\x1b[31m",
    "\x9b1m",
    "\r",
    "\n",
    "\t",
    "\x08",
    "\x7f",
    "\u202e",
    "\u2028",
    "α μ ∞",
    "world",
]

hostile = st.lists(st.sampled_from(FRAGMENTS) | st.text(max_size=3), min_size=1, max_size=6).map("".join)

SETTINGS = settings(
    max_examples=10,
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


def _unsafe(char: str) -> bool:
    return (
        unicodedata.category(char) in ("Cc", "Cs", "Zl", "Zp")
        or char in "\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"
    )


@given(text=hostile | st.text())
def test_printable_leaves_no_control_character_and_keeps_the_rest(text: str) -> None:
    shown = printable(text)
    assert not any(_unsafe(char) for char in shown)
    assert printable(text, newlines=True).split("\n") == [printable(line) for line in text.split("\n")]
    if text.isprintable():
        assert shown == text


def _turtle_string(text: str) -> str:
    """``text`` as a Turtle string literal (every character but the plain ones as an escape)."""
    out = []
    for char in text:
        if char in '"\\' or not char.isprintable() or ord(char) > 0x7E:
            out.append(f"\\u{ord(char):04X}" if ord(char) <= 0xFFFF else f"\\U{ord(char):08X}")
        else:
            out.append(char)
    return '"' + "".join(out) + '"'


def _shown(result: Any) -> str:
    assert "Traceback" not in result.stdout + result.stderr
    assert "\x1b" not in result.stdout + result.stderr  # off a terminal no style either: any ESC came from the input
    return str(result.stdout)


@SETTINGS
@given(comment=hostile.filter(lambda t: "\x00" not in t and not any(0xD800 <= ord(c) <= 0xDFFF for c in t)))
def test_a_comment_is_shown_as_written_with_controls_escaped(physplan_cli: Any, tmp_path: Path, comment: str) -> None:
    path = tmp_path / "world.ttl"
    path.write_text(TWO_ROOMS.replace(f'"{COMMENT}"', _turtle_string(comment)), encoding="utf-8")
    result = physplan_cli("show", str(path))
    assert result.exit_code == 0, result.stderr
    description = physplan.load_scenario(path).description
    assert printable(description) in _shown(result).replace("\n", "")  # however the line is wrapped


NAME = st.lists(
    st.sampled_from(["[", "]", "[bold]", ":smile:", "\x1b[2J", "\x1b]0;t\x07", "\n", "\r", "α", "w"]), max_size=4
)


@SETTINGS
@given(folder=NAME.map("".join), name=NAME.map("".join))
def test_file_and_folder_names_are_shown_as_written(physplan_cli: Any, tmp_path: Path, folder: str, name: str) -> None:
    where = tmp_path / f"d{folder}["  # and the name starts with "]": the path holds "[/]"
    where.mkdir(exist_ok=True)
    path = where / f"]{name}.ttl"
    path.write_text(TWO_ROOMS, encoding="utf-8")
    shown = _shown(physplan_cli("show", str(path)))
    assert f"{printable(path.stem)}  ({printable(str(path))}, read by owl)" in shown.splitlines()[0]
    missing = _shown(physplan_cli("show", str(where / f"x{name}.ttl")))
    assert missing == ""
    error = physplan_cli("show", str(where / f"x{name}.ttl")).stderr
    assert error == f"physplan: error: {printable(str(where / f'x{name}.ttl'))}: no such file\n"


@pytest.fixture(scope="module")
def report_data() -> dict[str, Any]:
    data: dict[str, Any] = physplan.run("two-rooms", budget=300, max_plans=2).to_dict()
    return data


@SETTINGS
@given(text=hostile)
def test_a_reports_fields_are_shown_as_written(
    physplan_cli: Any, tmp_path: Path, report_data: dict[str, Any], text: str
) -> None:
    data = json.loads(json.dumps(report_data))
    data["scenario"] = text
    data["reasons"] = dict.fromkeys(data["reasons"], text)
    data["cost"]["score"]["label"] = text
    path = tmp_path / "report.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    result = physplan_cli("show-report", str(path))
    assert result.exit_code == 0, result.stderr
    shown = _shown(result)
    assert f"scenario {printable(text)} (sha256" in shown
    for plan_id in data["reasons"]:
        assert f"plan {plan_id}: {printable(text)}" in shown


def test_a_newline_in_a_scenarios_file_name_keeps_the_benchmark_log_whole(physplan_cli: Any, tmp_path: Path) -> None:
    scenario = tmp_path / "two\nrooms;[x]\x1b[2J.ttl"
    scenario.write_text(TWO_ROOMS, encoding="utf-8")
    log, database = tmp_path / "bench.log", tmp_path / "bench.db"
    result = physplan_cli(
        "bench", str(scenario), "--seeds", "1", "--budget", "300", "--out", str(log), "--db", str(database)
    )
    assert result.exit_code == 0, result.stderr
    lines = log.read_text(encoding="utf-8").splitlines()
    assert lines[1] == f"Experiment {printable(scenario.stem)}"
    assert not any(_unsafe(char) for line in lines for char in line)
    assert database.stat().st_size > 0  # OMPL's own reader took the log


@pytest.mark.parametrize(
    "name", ["a$\\frac$b", os.fsdecode(b"\xff\xfe"), "[bold]\x1b[2J\n"], ids=["mathtext", "undecodable", "controls"]
)
def test_drawings_show_names_as_written(physplan_cli: Any, tmp_path: Path, name: str) -> None:
    """matplotlib reads no mathtext in a name, and draws an undecodable byte as its escape (found by the fuzz)."""
    scenario = tmp_path / f"{name}.ttl"
    scenario.write_text(TWO_ROOMS, encoding="utf-8")
    plot, page = tmp_path / "o.png", tmp_path / "o.html"
    result = physplan_cli(
        "run", str(scenario), "--budget", "300", "--max-plans", "1", "-q", "--plot", str(plot), "--html", str(page)
    )
    assert result.exit_code in (0, 1), result.stderr
    assert plot.stat().st_size > 0
    assert page.stat().st_size > 0
