"""The scenario family ``corridors``: written by ``physplan generate``, valid, seeded, listed."""

from __future__ import annotations

import json
from pathlib import Path

import physplan
from click.testing import CliRunner
from physplan.cli import cli
from physplan.knowledge.families import generate_scenario
from physplan.planning.plans import count_plans


def test_generate_writes_a_valid_file_that_is_the_same_for_the_same_seed(tmp_path: Path) -> None:
    runner = CliRunner()
    args = ["generate", "corridors", "--rooms", "3", "--corridors", "4", "--boxes", "2", "--seed", "5"]
    first = runner.invoke(cli, [*args, "--out", str(tmp_path / "a.ttl")])
    assert first.exit_code == 0, first.output
    second = runner.invoke(cli, [*args, "--out", str(tmp_path / "b.ttl")])
    assert second.exit_code == 0
    assert (tmp_path / "a.ttl").read_bytes() == (tmp_path / "b.ttl").read_bytes()
    validated = runner.invoke(cli, ["validate", str(tmp_path / "a.ttl")])
    assert validated.exit_code == 0, validated.output


def test_plans_multiply_wall_by_wall() -> None:
    text = generate_scenario("corridors", 1, rooms=3, corridors=4, heavy=0.0, blocked=0.0)
    # Paths: K from the start, K·K from the corridors of the first wall to those of the second, K to the goal.
    assert text.count("a pp:Path") == 4 + 16 + 4


def test_the_number_of_task_plans_is_k_to_the_walls(tmp_path: Path) -> None:
    path = tmp_path / "w.ttl"
    path.write_text(generate_scenario("corridors", 2, rooms=3, corridors=4))
    count, _ = count_plans(physplan.load_scenario(str(path)))
    assert count.classes == 16


def test_a_bad_parameter_is_one_line_and_exit_2(tmp_path: Path) -> None:
    runner = CliRunner()
    unknown = runner.invoke(cli, ["generate", "corridors", "--room", "3", "--out", str(tmp_path / "x.ttl")])
    assert unknown.exit_code == 2
    assert "has no parameter --room" in unknown.output
    out_of_range = runner.invoke(cli, ["generate", "corridors", "--rooms", "1", "--out", str(tmp_path / "x.ttl")])
    assert out_of_range.exit_code == 2
    assert "rooms" in out_of_range.output


def test_the_families_are_listed_with_their_parameters() -> None:
    result = CliRunner().invoke(cli, ["scenarios", "--families", "--json"])
    assert result.exit_code == 0
    listing = json.loads(result.output)
    assert listing["corridors"]["from"] == "plugin owl"
    assert {"rooms", "corridors", "boxes", "mixed", "heavy", "two_way", "blocked"} <= set(
        listing["corridors"]["parameters"]
    )


def test_bad_parameters_name_them_and_leave_an_existing_file_untouched(tmp_path: Path) -> None:
    out = tmp_path / "world.ttl"
    out.write_text("the user's file\n")
    runner = CliRunner()
    for args, named in (
        (["--rooms", "1"], "parameter --rooms"),
        (["--heavy", "2"], "parameter --heavy"),
        (["--mixed"], "--mixed True"),
    ):
        result = runner.invoke(cli, ["generate", "corridors", *args, "--out", str(out)])
        assert result.exit_code == 2, result.output
        assert named in result.output
        assert "Traceback" not in result.output
        assert len(result.output.strip().splitlines()) == 1
    assert out.read_text() == "the user's file\n"
