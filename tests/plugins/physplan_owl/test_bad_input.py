"""Bad scenario files: one clear line naming the file and the element, exit 2, no traceback, nothing written."""

from __future__ import annotations

from pathlib import Path

import physplan
import pytest
from physplan.errors import ScenarioError
from physplan_owl.source import OwlKnowledgeSource

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "owl"

# fixture file -> (element, the message fragment every command must show)
CASES: dict[str, tuple[str, str]] = {
    "syntax-error.ttl": ("line 54", "Turtle syntax error: expected '.'"),
    "syntax-error.rdf": ("line 7", "RDF/XML syntax error: mismatched tag"),
    "misspelt-class.ttl": ("box_c", "unknown class pp:ManipulatableObjct (did you mean pp:ManipulatableObject?)"),
    "misspelt-property.ttl": ("box_c", "unknown property pp:mas (did you mean pp:mass?)"),
    "missing-mass.ttl": ("box_c", "pp:mass is missing: mass [kg], positive"),
    "negative-mass.ttl": ("box_a", "pp:mass must be positive (mass [kg], positive), got -2.0"),
    "negative-size.ttl": ("box_c", "pp:sizeX must be positive (extent along x [m], positive), got -0.6"),
    "friction-not-a-number.ttl": (
        "box_b",
        "pp:friction must be a number (floor friction coefficient μ, 0..10), got 'high'",
    ),
    "wrong-arity.ttl": ("wait-pre1", "atom of action wait: predicate at takes 3 arguments, got 1"),
    "bad-motion-kind.ttl": (
        "hover",
        "pp:motionKind 'fly' is not an installed action kind ('move', 'pick', 'place', 'push', 'transfer', 'none')",
    ),
    "unreachable-goal.ttl": ("goal", "no path reaches the goal region"),
    "overlapping-bodies.ttl": ("box_a", "overlaps box_b by 0.100 m at the start"),
    "box-in-wall.ttl": ("box_c", "overlaps fixed obstacle wall_middle by 0.100 m"),
    "unknown-region.ttl": ("p4", "pp:via refers to unknown region corridor9"),
    "out-of-bounds.ttl": ("goal", "region lies (partly) outside the workspace (x 0.0..10.0 m, y 0.0..8.0 m)"),
    "unknown-import.ttl": (
        "http://example.org/some-other-domain",
        "cannot resolve owl:imports <http://example.org/some-other-domain>",
    ),
    "narrow-region.ttl": ("m_a", "is 0.3 m across, narrower than the robot (0.4 m): the robot cannot enter it"),
    "no-robot.ttl": ("robot", "unknown class pp:Robott (did you mean pp:Robot?)"),
}


def test_every_fixture_has_a_case() -> None:
    assert sorted(p.name for p in FIXTURES.iterdir()) == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_load_raises_one_line_naming_file_and_element(name: str) -> None:
    element, fragment = CASES[name]
    path = FIXTURES / name
    with pytest.raises(ScenarioError) as info:
        OwlKnowledgeSource().load(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: {element}: ")
    assert fragment in message
    assert info.value.source == str(path)
    assert info.value.element == element


@pytest.mark.parametrize("name", sorted(CASES))
def test_cli_show_one_line_exit_2(name: str, physplan_cli) -> None:
    element, fragment = CASES[name]
    path = FIXTURES / name
    before = path.read_bytes()
    result = physplan_cli("show", str(path))
    assert result.exit_code == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"physplan: error: {path}: {element}: ")
    assert fragment in lines[0]
    assert "Traceback" not in result.stderr
    assert path.read_bytes() == before


@pytest.mark.parametrize("name", sorted(CASES))
def test_cli_validate_lists_the_problem(name: str, physplan_cli) -> None:
    element, fragment = CASES[name]
    path = FIXTURES / name
    result = physplan_cli("validate", str(path))
    assert result.exit_code == 2
    lines = result.stdout.strip().splitlines()
    assert any(line.startswith(f"{path}: {element}: ") and fragment in line for line in lines), result.stdout
    assert all(line.startswith(f"{path}: ") for line in lines)
    assert "Traceback" not in result.output


@pytest.mark.parametrize("name", ["missing-mass.ttl", "wrong-arity.ttl", "syntax-error.ttl"])
def test_cli_export_writes_nothing(name: str, physplan_cli, tmp_path: Path) -> None:
    target = tmp_path / "out"
    result = physplan_cli("export-pddl", str(FIXTURES / name), str(target))
    assert result.exit_code == 2
    assert len(result.stderr.strip().splitlines()) == 1
    assert not target.exists()


def test_missing_file(physplan_cli, tmp_path: Path) -> None:
    path = tmp_path / "nowhere.ttl"
    with pytest.raises(ScenarioError, match="no such file"):
        physplan.load_scenario(path)
    with pytest.raises(ScenarioError, match=r"nowhere.ttl: no such file$"):
        OwlKnowledgeSource().load(path)
    result = physplan_cli("validate", str(path))
    assert result.exit_code == 2
    assert result.stderr.strip() == f"physplan: error: {path}: no such file"


def test_validate_lists_every_problem(tmp_path: Path) -> None:
    """Several problems in one file: validate lists each, load names the first and counts the rest."""
    text = (FIXTURES / "missing-mass.ttl").read_text()
    text = text.replace("pp:via :corridor1", "pp:via :corridor9").replace(
        ":goal  a pp:GoalRegion    ; pp:x 8.5", ":goal  a pp:GoalRegion    ; pp:x 9.8"
    )
    path = tmp_path / "many.ttl"
    path.write_text(text)
    lines = OwlKnowledgeSource().validate(path)
    assert len(lines) == 3
    assert any("box_c: pp:mass is missing" in line for line in lines)
    assert any("p4: pp:via refers to unknown region corridor9" in line for line in lines)
    assert any("goal: region lies (partly) outside the workspace" in line for line in lines)
    with pytest.raises(ScenarioError, match=r"\(and 2 more problems; run 'physplan validate'\)"):
        OwlKnowledgeSource().load(path)


def test_shacl_reports_what_the_reader_does_not(tmp_path: Path) -> None:
    """Shapes catch what loading tolerates; their messages name the property and the expected value."""
    text = (
        (FIXTURES / "wrong-arity.ttl")
        .read_text()
        .replace(
            ":wait-pre1 a pp:Atom ; pp:predicate pd:at ; pp:arg1 :wait-r .",
            ":wait-pre1 a pp:Atom ; pp:predicate pd:has-access ; pp:arg1 :wait-r ; pp:arg2 :p1 .",
        )
        .replace('pp:varName "?r"', 'pp:varName "?1r"')
    )
    path = tmp_path / "variable.ttl"
    path.write_text(text)
    assert OwlKnowledgeSource().load(path).domain.action("wait").parameters[0].name == "?1r"
    lines = OwlKnowledgeSource().validate(path)
    assert lines == [
        f"{path}: wait-r: pp:varName has invalid value '?1r'; expected exactly one variable name "
        "with its leading '?', e.g. \"?r\""
    ]


def test_negated_must_be_boolean(tmp_path: Path) -> None:
    text = (
        (FIXTURES / "wrong-arity.ttl")
        .read_text()
        .replace(
            ":wait-pre1 a pp:Atom ; pp:predicate pd:at ; pp:arg1 :wait-r .",
            ':wait-pre1 a pp:Atom ; pp:predicate pd:has-access ; pp:arg1 :wait-r ; pp:arg2 :p1 ; pp:negated "yes" .',
        )
    )
    path = tmp_path / "negated.ttl"
    path.write_text(text)
    with pytest.raises(ScenarioError, match="wait-pre1: pp:negated must be true or false"):
        OwlKnowledgeSource().load(path)


def test_duplicate_values_of_a_functional_property(tmp_path: Path) -> None:
    text = (FIXTURES.parent.parent.parent / "scenarios" / "two-rooms.ttl").read_text()
    text = text.replace(":box_a a pp:ManipulatableObject ;", ":box_a a pp:ManipulatableObject ; pp:sizeZ 0.5, 0.6 ;")
    path = tmp_path / "height.ttl"
    path.write_text(text)
    assert OwlKnowledgeSource().validate(path) == [f"{path}: box_a: pp:sizeZ has 2 values (0.5, 0.6); expected one"]


def test_ntriples_syntax_error_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.nt"
    path.write_text("<http://x/a> <http://x/b> <http://x/c> .\n\n<http://x/a> <http://x/b> .\n")
    with pytest.raises(ScenarioError) as info:
        OwlKnowledgeSource().load(path)
    assert str(info.value).startswith(f"{path}: line 3: N-Triples syntax error")
