"""Hostile input files: each ends in one clear line (exit 2), never a traceback, a hang or a log dump.

Covers files that are not files (FIFOs), XML that would expand without bound
or read other files, text where a link belongs, unreadable literals, and a
hypothesis fuzz of the bundled scenario with its numbers and lines mangled.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import physplan
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

TWO_ROOMS = physplan.bundled_scenarios()["two-rooms"].read_text(encoding="utf-8")


def _one_error(result: Any, *fragments: str) -> str:
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert "Traceback" not in result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    return lines[0]


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
@pytest.mark.parametrize("command", ["validate", "show", "run", "plans"])
def test_a_fifo_is_refused_not_read(physplan_cli: Any, tmp_path: Path, command: str) -> None:
    fifo = tmp_path / "world.ttl"
    os.mkfifo(fifo)  # reading it would block forever
    quiet = ["--quiet"] if command == "run" else []
    _one_error(physplan_cli(command, str(fifo), *quiet), f"{fifo}: is not a regular file")


@pytest.mark.parametrize("command", ["show", "plans", "validate"])
def test_a_scenario_file_over_64_mib_is_refused_unread(physplan_cli: Any, tmp_path: Path, command: str) -> None:
    huge = tmp_path / "world.ttl"
    with huge.open("wb") as out:
        out.truncate(64 * 1024 * 1024 + 1)  # sparse: no disk used, but reading it would take 64 MiB
    result = physplan_cli(command, str(huge))
    message = f"{huge}: is 67108865 bytes, more than a scenario file may be (67108864)"
    if command == "validate":  # validate lists the problems on stdout, a summary on stderr
        assert result.exit_code == 2
        assert result.stdout == message + "\n"
    else:
        _one_error(result, message)


def test_a_pddl_file_over_64_mib_is_refused_unread(physplan_cli: Any, tmp_path: Path) -> None:
    domain, problem = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    with domain.open("wb") as out:
        out.truncate(64 * 1024 * 1024 + 1)
    problem.write_text("(define (problem p) (:domain d) (:goal (and)))")
    _one_error(physplan_cli("plans", str(domain), str(problem)), f"{domain}: is 67108865 bytes, more than a PDDL file")


def test_a_fifo_pddl_pair_is_refused(physplan_cli: Any, tmp_path: Path) -> None:
    domain, problem = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    os.mkfifo(domain)
    problem.write_text("(define (problem p) (:domain d) (:goal (and)))")
    _one_error(physplan_cli("plans", str(domain), str(problem)), str(domain))


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE rdf:RDF [
 <!ENTITY lol "lol">
 <!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
 <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
 <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
 <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
 <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
 <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#">
  <rdf:Description rdf:about="urn:physplan:x"><rdfs:label>&lol9;</rdfs:label></rdf:Description>
</rdf:RDF>
"""

EXTERNAL = """<?xml version="1.0"?>
<!DOCTYPE rdf:RDF [ <!ENTITY secret SYSTEM "file:///etc/passwd"> ]>
<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#">
  <rdf:Description rdf:about="urn:physplan:x"><rdfs:label>&secret;</rdfs:label></rdf:Description>
</rdf:RDF>
"""


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (BILLION_LAUGHS, "RDF/XML entity 'lol1' refers to other entities: nested entity expansion is refused"),
        (EXTERNAL, "RDF/XML declares an external entity 'secret', which physplan does not read"),
    ],
    ids=["billion-laughs", "external-entity"],
)
def test_xml_entities_that_expand_or_read_files_are_refused(
    physplan_cli: Any, tmp_path: Path, text: str, message: str
) -> None:
    path = tmp_path / "world.rdf"
    path.write_text(text)
    result = physplan_cli("validate", str(path))
    assert result.exit_code == 2
    assert result.stdout.strip() == f"{path}: {message}"


def test_protege_style_entities_still_read(tmp_path: Path) -> None:
    """Protégé abbreviates namespaces with plain entities: those are not refused."""
    path = tmp_path / "ok.rdf"
    path.write_text(
        """<?xml version="1.0"?>
<!DOCTYPE rdf:RDF [ <!ENTITY rdfs "http://www.w3.org/2000/01/rdf-schema#" > ]>
<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" xmlns:rdfs="&rdfs;">
  <rdf:Description rdf:about="urn:physplan:x"><rdfs:label>x</rdfs:label></rdf:Description>
</rdf:RDF>
"""
    )
    from physplan_owl.vocabulary import parse_file

    assert len(parse_file(path)) == 1


def test_text_where_a_link_belongs_says_so(physplan_cli: Any, tmp_path: Path) -> None:
    path = tmp_path / "world.ttl"
    path.write_text(
        TWO_ROOMS.replace("pp:toRegion :goal ; pp:via :corridor2", 'pp:toRegion "goal" ; pp:via :corridor2')
    )
    result = physplan_cli("validate", str(path))
    assert result.exit_code == 2
    assert result.stdout.strip().splitlines() == [
        f"{path}: p5: pp:toRegion must link to an individual, not the text 'goal': write :goal without quotes"
    ]


def test_an_unreadable_literal_is_one_line_without_rdflibs_log(physplan_cli: Any, tmp_path: Path) -> None:
    path = tmp_path / "world.ttl"
    typed = '"two"^^<http://www.w3.org/2001/XMLSchema#decimal>'
    text, found = re.subn(
        r"(:box_c a pp:ManipulatableObject ;.*?pp:mass )[0-9.]+", rf"\g<1>{typed}", TWO_ROOMS, count=1, flags=re.S
    )
    assert found == 1
    path.write_text(text)
    result = physplan_cli("validate", str(path))
    assert result.exit_code == 2
    assert "Traceback" not in result.stderr
    assert "Failed to convert" not in result.stderr
    assert result.stdout.strip() == f"{path}: box_c: pp:mass must be a number (mass [kg], positive), got 'two'"


# --- a fuzz of the bundled scenario ---------------------------------------------------------

_NUMBER = re.compile(r"(?<=[\s])-?\d+\.\d+(?=\s*[;.])")
_NUMBERS = list(_NUMBER.finditer(TWO_ROOMS))
_LINES = TWO_ROOMS.splitlines(keepends=True)
_JUNK = ["-1.0", "0.0", "0", "1e308", "-1e308", "1e-320", "nan", "INF", '"two"', "9" * 400, "1e400", "true", ":box_a"]


@st.composite
def mangled(draw: st.DrawFn) -> str:
    """Two-rooms with a few numbers replaced by junk, and maybe a line dropped or doubled."""
    text = TWO_ROOMS
    picks = draw(st.lists(st.integers(0, len(_NUMBERS) - 1), min_size=1, max_size=3, unique=True))
    for index in sorted(picks, reverse=True):
        match = _NUMBERS[index]
        text = text[: match.start()] + draw(st.sampled_from(_JUNK)) + text[match.end() :]
    lines = text.splitlines(keepends=True)
    edit = draw(st.sampled_from(["none", "drop", "double"]))
    if edit != "none":
        line = draw(st.integers(0, len(lines) - 1))
        lines = lines[:line] + ([lines[line]] * 2 if edit == "double" else []) + lines[line + 1 :]
    return "".join(lines)


@settings(max_examples=60, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=mangled())
def test_a_mangled_scenario_is_validated_cleanly(physplan_cli: Any, tmp_path: Path, text: str) -> None:
    path = tmp_path / "mangled.ttl"
    path.write_text(text, encoding="utf-8")
    result = physplan_cli("validate", str(path))
    assert result.exit_code in (0, 2), (result.stdout, result.stderr)
    assert "Traceback" not in result.stdout + result.stderr
    if result.exit_code == 2:
        problems = result.stdout.strip().splitlines()
        assert problems, result.stderr
        assert all(line.startswith(f"{path}: ") for line in problems), problems
    message = ""
    try:
        physplan.load_scenario(path)
    except physplan.ScenarioError as exc:
        message = str(exc)
    assert "\n" not in message
    assert not message or message.startswith(str(path))


def test_validate_fails_a_scenario_whose_goal_no_task_plan_reaches(physplan_cli: Any, tmp_path: Path) -> None:
    """Geometry and paths are fine, but every manipulatable region belongs to box_a: nothing opens a corridor."""
    path = tmp_path / "world.ttl"
    path.write_text(
        TWO_ROOMS.replace("pp:manipulatableRegionOf :box_c", "pp:manipulatableRegionOf :box_a").replace(
            "pp:manipulatableRegionOf :box_b", "pp:manipulatableRegionOf :box_a"
        )
    )
    result = physplan_cli("validate", str(path))
    assert result.exit_code == 2
    assert result.stdout.strip() == f"{path}: goal: no task plan reaches any goal alternative (task planner graphplan)"
    assert physplan_cli("validate", "two-rooms").exit_code == 0
