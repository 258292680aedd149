"""``physplan show``, ``validate`` and ``export-pddl`` on the bundled scenarios."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import physplan
import pytest
from pddl.parser.domain import DomainParser
from pddl.parser.problem import ProblemParser
from pddl.requirements import Requirements
from physplan.knowledge.pddl_export import pddl_names


def test_show_json_lists_the_papers_conditions(physplan_cli) -> None:
    result = physplan_cli("show", "two-rooms", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["scenario"] == "two-rooms"
    assert data["knowledge"] == "owl"
    assert data["goal"] == [["(at robot goal p4)"], ["(at robot goal p5)"]]
    assert data["init"][:5] == [
        "(has-access robot p1)",
        "(has-access robot p3)",
        "(in box_a m_b1)",
        "(in box_b corridor1)",
        "(in box_c corridor2)",
    ]
    assert len(data["init"]) == 21
    assert [o["name"] for o in data["objects"] if o["type"] == "box"] == ["box_a", "box_b", "box_c"]
    assert [r["name"] for r in data["regions"]] == ["start", "goal", "m_a", "m_b1", "m_c", "corridor1", "corridor2"]
    assert {r["name"]: r["owner"] for r in data["regions"]}["m_b1"] == "box_b"
    assert data["paths"][3] == {"name": "p4", "from": "m_b1", "to": "goal", "via": ["corridor1"]}
    actions = {a["name"]: a for a in data["actions"]}
    assert set(actions) == {"move", "push"}
    assert actions["push"]["roles"] == {
        "robot": "?r",
        "object": "?o",
        "from": "?m",
        "critical": "?c",
        "opens": "?pa",
        "path": "?pt",
    }
    assert actions["push"]["delete"] == ["(in ?o ?c)"]
    assert data["world"]["robot"]["max_force"] == 40.0
    box_c = physplan.load_scenario("two-rooms").world.movable[2]  # type: ignore[union-attr]
    assert data["world"]["movable"][2]["sliding_force"] == pytest.approx(box_c.sliding_force)


def test_show_text(physplan_cli) -> None:
    result = physplan_cli("show", "two-rooms")
    assert result.exit_code == 0, result.output
    for expected in (
        "initial facts",
        "(has-access robot p1)",
        "goal alternatives",
        "(at robot goal p4)",
        "(at robot goal p5)",
        "action schemas",
        "(push ?r - robot ?o - box",
        "corridor1",
    ):
        assert expected in result.stdout


def test_show_unknown_scenario(physplan_cli) -> None:
    result = physplan_cli("show", "four-rooms")
    assert result.exit_code == 2
    assert result.stderr.startswith("physplan: error: four-rooms: no such file or installed scenario; installed: ")
    assert "two-rooms" in result.stderr


def _parse(domain: str, problem: str) -> tuple[object, object]:
    limit = getattr(sys, "tracebacklimit", None)
    try:
        parsed_domain = DomainParser()(domain)
        parser = ProblemParser()
        # pddl 0.5.1 checks a problem's `or` against its (empty) domain requirements, ignoring the
        # problem's own (:requirements); give it the ones the problem declares.
        parser._transformer._domain_transformer._extended_requirements = {Requirements.DIS_PRECONDITION}
        return parsed_domain, parser(problem)
    finally:
        sys.tracebacklimit = limit  # the parser leaves it at 0 after a failure


@pytest.mark.parametrize("name", ["two-rooms", "too-heavy", "three-routes"])
def test_export_pddl_parses(name: str, physplan_cli, tmp_path: Path) -> None:
    target = tmp_path / "new" / "dir"
    result = physplan_cli("export-pddl", name, str(target))
    assert result.exit_code == 0, result.output
    domain_file, problem_file = target / "domain.pddl", target / "problem.pddl"
    assert result.stdout.split() == [str(domain_file), str(problem_file)]
    domain, problem = _parse(domain_file.read_text(), problem_file.read_text())
    assert domain.name == "physplan-paper"
    assert {a.name for a in domain.actions} == {"move", "push"}
    assert problem.name == name
    assert {str(o) for o in problem.objects} >= {"robot", "box_a", "goal", "p1"}
    assert len(problem.init) == len(physplan.load_scenario(name).problem.init)
    text = problem_file.read_text()
    assert "(:goal (or" in text


def test_export_refuses_to_overwrite(physplan_cli, tmp_path: Path) -> None:
    (tmp_path / "domain.pddl").write_text("mine")
    result = physplan_cli("export-pddl", "two-rooms", str(tmp_path))
    assert result.exit_code == 2
    assert result.stderr.strip() == (
        f"physplan: error: {tmp_path / 'domain.pddl'}: already exists; use --force to overwrite"
    )
    assert (tmp_path / "domain.pddl").read_text() == "mine"
    assert not (tmp_path / "problem.pddl").exists()
    forced = physplan_cli("export-pddl", "two-rooms", str(tmp_path), "--force")
    assert forced.exit_code == 0, forced.output
    assert (tmp_path / "domain.pddl").read_text().startswith("(define (domain physplan-paper)")


def test_export_to_a_file_path_is_refused(physplan_cli, tmp_path: Path) -> None:
    target = tmp_path / "file"
    target.write_text("x")
    result = physplan_cli("export-pddl", "two-rooms", str(target))
    assert result.exit_code == 2
    assert target.read_text() == "x"


def test_exported_pddl_reads_back_as_the_same_task(physplan_cli, tmp_path: Path) -> None:
    """The PDDL knowledge source reads the export into the same problem and schemas."""
    result = physplan_cli("export-pddl", "two-rooms", str(tmp_path))
    assert result.exit_code == 0, result.output
    original = physplan.load_scenario("two-rooms")
    again = physplan.load_scenario(tmp_path / "problem.pddl")
    assert again.knowledge != "owl"
    assert [str(a) for a in again.problem.init] == [str(a) for a in original.problem.init]
    assert [[str(a) for a in alt] for alt in again.problem.goal] == [["(at robot goal p4)"], ["(at robot goal p5)"]]
    for name in ("move", "push"):
        mine, theirs = original.domain.action(name), again.domain.action(name)
        assert [str(a) for a in theirs.preconditions] == [str(a) for a in mine.preconditions]
        assert [str(a) for a in theirs.add] == [str(a) for a in mine.add]
        assert [str(a) for a in theirs.delete] == [str(a) for a in mine.delete]
        # the type `robot` is exported as `robot-type`: PDDL readers keep one namespace and the object is `robot`
        renamed = pddl_names(original.domain, original.problem)
        assert [(p.name, p.type) for p in theirs.parameters] == [
            (p.name, renamed.type(p.type)) for p in mine.parameters
        ]
