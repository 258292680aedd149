"""``physplan generate FAMILY --PARAMETER VALUE ... --seed S --out FILE``: a scenario of a family, written.

The parameters are the family's own (``physplan scenarios --families`` lists
them with their defaults): ``physplan generate corridors --rooms 3 --corridors 8
--boxes 1 --seed 2 --out world.ttl``. The file is checked with the knowledge
source that reads it before the command succeeds.
"""

from __future__ import annotations

import json
from typing import Any

import click

from physplan.cli import _terminal, cli
from physplan.files import check_output
from physplan.knowledge.families import family_parameters, write_scenario


def _parameters(family: str, words: list[str]) -> dict[str, Any]:
    """``["--rooms", "3", "--mixed"]`` → ``{"rooms": 3, "mixed": True}`` against the family's parameters.

    :raises click.UsageError: for a word that is not a parameter of the family.
    """
    known = family_parameters(family)
    given: dict[str, Any] = {}
    i = 0
    while i < len(words):
        word = words[i]
        if not word.startswith("--"):
            raise click.UsageError(f"unexpected {word!r}: give the family's parameters as --NAME VALUE")
        name, _, inline = word[2:].partition("=")
        key = name.replace("-", "_")
        if key not in known:
            listing = ", ".join("--" + p.replace("_", "-") for p in known) or "none"
            raise click.UsageError(f"family {family!r} has no parameter --{name}; its parameters: {listing}")
        default = known[key][0]
        if inline:
            text = inline
        elif isinstance(default, bool) and (i + 1 == len(words) or words[i + 1].startswith("--")):
            text = "true"  # a flag: --mixed
        else:
            if i + 1 == len(words):
                raise click.UsageError(f"--{name} needs a value")
            i += 1
            text = words[i]
        try:
            value: Any = json.loads(text)
        except ValueError:
            value = text
        given[key] = value
        i += 1
    return given


@cli.command(
    "generate",
    context_settings={"ignore_unknown_options": True, "allow_extra_args": True},
)
@click.argument("family")
@click.option("--seed", type=click.IntRange(min=1), default=1, show_default=True, help="The family's seed.")
@click.option("--out", "out", required=True, metavar="FILE", help="The scenario file to write.")
@click.pass_context
def generate(ctx: click.Context, family: str, seed: int, out: str) -> None:
    """Write a scenario of FAMILY (see 'physplan scenarios --families') with its --PARAMETER VALUE ...

    The file is checked with the knowledge source that reads it; the same
    parameters and seed always give the same bytes.
    """
    parameters = _parameters(family, list(ctx.args))
    target = check_output(out, inputs=[], what="scenario file")
    written = write_scenario(family, target, seed, **parameters)
    _terminal.echo(f"wrote {written} (family {family!r}, seed {seed})")  # after the file (files first)
