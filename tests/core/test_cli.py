"""The CLI frame: version, error reporting, info commands."""

from __future__ import annotations

import json
import subprocess
import sys

import click
import physplan
import pytest
from physplan import ScenarioError
from physplan.cli import cli
from physplan.knowledge.load import installed_scenarios


def test_version(physplan_cli) -> None:
    result = physplan_cli("--version")
    assert result.exit_code == 0
    assert result.stdout.strip() == f"physplan {physplan.__version__}"


@pytest.fixture
def failing_command():
    @cli.command("raise-for-test", hidden=True)
    def raise_for_test() -> None:
        raise ScenarioError("mass must be positive, got -1 kg", source="world.ttl", element="ex:box_a")

    yield
    cli.commands.pop("raise-for-test")


def test_physplan_errors_are_one_line_and_exit_2(physplan_cli, failing_command) -> None:
    result = physplan_cli("raise-for-test")
    assert result.exit_code == 2
    assert result.stdout == ""
    assert result.stderr == "physplan: error: world.ttl: ex:box_a: mass must be positive, got -1 kg\n"


def test_unexpected_usage_is_exit_2(physplan_cli) -> None:
    result = physplan_cli("no-such-command")
    assert result.exit_code == 2
    assert "No such command" in result.stderr


def test_scenarios_json(physplan_cli) -> None:
    result = physplan_cli("scenarios", "--json")
    assert result.exit_code == 0
    listing = json.loads(result.stdout)
    installed = installed_scenarios()  # physplan's own and those plugins ship (tabletop)
    assert {name: entry["file"] for name, entry in listing.items()} == {n: str(p) for n, p in installed.items()}
    assert {"two-rooms", "too-heavy", "three-routes"} <= set(listing)
    assert "Fig. 1" in listing["two-rooms"]["description"]


def test_plugins_table(physplan_cli) -> None:
    result = physplan_cli("plugins")
    assert result.exit_code == 0
    assert "papercost" in result.stdout


def test_console_script_error_has_no_traceback(tmp_path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "physplan", "plugins", "--bogus"], capture_output=True, text=True, cwd=tmp_path
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr


def test_unknown_scenario_is_a_scenario_error() -> None:
    with pytest.raises(ScenarioError, match="no-such-world: no such file or installed scenario; installed:"):
        physplan.load_scenario("no-such-world")
    with pytest.raises(ScenarioError, match="missing.ttl: no such file"):
        physplan.load_scenario("missing.ttl")


def test_click_group_is_extensible() -> None:
    assert isinstance(cli, click.Group)
    assert {"plugins", "scenarios"} <= set(cli.commands)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("plugins", "--bogus"), "physplan plugins: No such option '--bogus'."),
        (("--bogus",), "physplan: No such option '--bogus'."),
        (("nosuch",), "physplan: No such command 'nosuch'."),
    ],
)
def test_usage_errors_are_one_line(physplan_cli, args: tuple[str, ...], message: str) -> None:
    result = physplan_cli(*args)
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(f"physplan: error: {message}")
    assert "--help" in lines[0]


def test_help_still_shows_help(physplan_cli) -> None:
    result = physplan_cli()
    assert "Usage:" in result.output


def test_every_command_is_found_in_the_module_the_lazy_group_imports_for_it() -> None:
    import importlib
    import pkgutil

    import physplan.cli as package
    from physplan.cli import _COMMAND_MODULES

    for info in pkgutil.iter_modules(package.__path__):
        importlib.import_module(f"physplan.cli.{info.name}")  # every module that could attach a command
    defined = {name: command.callback.__module__ for name, command in cli.commands.items() if not command.hidden}
    expected = {name: f"physplan.cli.{module}" for name, module in _COMMAND_MODULES.items()}
    assert defined == expected
