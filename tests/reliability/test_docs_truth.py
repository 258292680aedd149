"""Help and docs tell the truth: every ``physplan COMMAND --option`` they name exists, and exit codes are as said.

The README, every page under ``docs/`` and every command's ``--help`` are
searched for quoted command lines (``physplan plugins --options``); each names
a command and options that the CLI has. The exit codes the top-level help
lists are the ones the README lists; every sentence that gives SIGTERM's exit
status says 143; ``plans`` with no plan exits 1, as the codes say.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import click
import pytest
from physplan.cli import cli
from physplan.knowledge.families import family_parameters

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
QUOTED = re.compile(r"[`'\"]physplan ([a-z][a-z-]*)([^`'\"\n]*)[`'\"]")


def _families() -> list[str]:
    from physplan.plugin.manager import get_plugin_manager

    return [component.name for component in get_plugin_manager().registry("family")]


def _help_texts() -> dict[str, str]:
    texts = {}
    context = click.Context(cli, info_name="physplan")
    texts["physplan --help"] = cli.get_help(context)
    for name in cli.list_commands(context):
        command = cli.get_command(context, name)
        assert command is not None
        texts[f"physplan {name} --help"] = command.get_help(click.Context(command, info_name=name, parent=context))
    return texts


def _references() -> list[tuple[str, str, str]]:
    """(where, command, the rest of the quoted command line) for every quoted physplan command line."""
    found = []
    for page in PAGES:
        for match in QUOTED.finditer(page.read_text(encoding="utf-8")):
            found.append((str(page.relative_to(ROOT)), match.group(1), match.group(2)))
    for where, text in _help_texts().items():
        for match in QUOTED.finditer(text):
            found.append((where, match.group(1), match.group(2)))
    return found


def test_every_quoted_command_line_names_real_commands_and_options() -> None:
    context = click.Context(cli, info_name="physplan")
    commands = set(cli.list_commands(context))
    references = _references()
    assert any(command == "plugins" and "--options" in rest for _, command, rest in references)  # the one fixed
    wrong = []
    for where, command, rest in references:
        if command not in commands and not re.search(r"(?<![\w-])--?[a-zA-Z]", rest):
            continue  # prose, not a command line ("physplan failed to load plugin ...", a schema's title)
        if command not in commands:
            wrong.append(f"{where}: physplan {command}: no such command")
            continue
        known = {opt for param in cli.commands[command].params for opt in (*param.opts, *param.secondary_opts)}
        known |= {"--help", "-h"}
        if command == "generate":  # its options after FAMILY are the family's parameters (--PARAMETER: any)
            known |= {"--PARAMETER"} | {
                "--" + name.replace("_", "-") for family in _families() for name in family_parameters(family)
            }
        for option in re.findall(r"(?<![\w-])(--?[a-zA-Z][\w-]*)", rest):
            if option not in known:
                wrong.append(f"{where}: physplan {command} {option}: no such option")
    assert not wrong, "\n".join(wrong)


def test_the_readme_lists_the_exit_codes_the_cli_has() -> None:
    listed = set(re.findall(r"^\s+(\d+)\s{2,}", _help_texts()["physplan --help"], flags=re.M))
    listed |= set(re.findall(r"; (\d+) terminated", _help_texts()["physplan --help"]))
    assert listed == {"0", "1", "2", "3", "130", "141", "143"}
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme[readme.index("Every command's exit status") :][:600]
    for code in listed:
        assert re.search(rf"\b{code}\b", section), f"README: exit status {code} is not listed"


def test_every_sentence_giving_sigterms_status_says_143() -> None:
    for page in PAGES:
        text = " ".join(page.read_text(encoding="utf-8").split())
        for sentence in re.split(r"(?<=[.;])\s", text):
            if "SIGTERM" in sentence and re.search(r"\b1[34]\d\b", sentence):
                assert "143" in sentence, f"{page.relative_to(ROOT)}: {sentence}"


@pytest.mark.parametrize("extra", [(), ("--json",), ("--count",), ("--count", "--json")])
def test_plans_exits_1_when_there_is_no_plan(physplan_cli: Any, extra: tuple[str, ...]) -> None:
    assert physplan_cli("plans", "two-rooms", "--horizon", "1", *extra).exit_code == 1
    assert physplan_cli("plans", "two-rooms", *extra).exit_code == 0


def test_plugins_options_lists_every_components_options(physplan_cli: Any) -> None:
    import json

    result = physplan_cli("plugins", "--options", "--json")
    assert result.exit_code == 0, result.stderr
    rows = json.loads(result.stdout)
    substep = [row for row in rows if row["option"] == "substep" and row["component"] == "pymunk"]
    assert substep == [
        {
            "component": "pymunk",
            "default": 1 / 60,
            "description": "physics sub-step [s]",
            "kind": "propagator",
            "option": "substep",
            "plugin": "pymunk",
            "set_with": "-o physics.substep=VALUE",
            "type": "float",
        }
    ]
    table = physplan_cli("plugins", "--options")
    assert table.exit_code == 0
    assert "physics.substep" in table.stdout
