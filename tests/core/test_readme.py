"""The README's commands are the ones CI runs."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _bash_blocks(text: str) -> list[str]:
    return [block.strip() for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S)]


def test_ci_runs_the_readme_test_command() -> None:
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    blocks = _bash_blocks(readme)
    test_command = next(b for b in blocks if "pytest" in b)
    assert test_command in ci.splitlines()


def test_readme_runs_the_main_job_on_two_rooms() -> None:
    blocks = _bash_blocks((ROOT / "README.md").read_text())
    run_command = next(b for b in blocks if "physplan run" in b)
    assert run_command.startswith("python3.11 -m venv .venv && .venv/bin/pip install . && ")
    assert run_command.endswith("physplan run two-rooms")


def test_readme_example_output_is_what_run_prints(physplan_cli) -> None:
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## What the main job prints", 1)[1]
    example = re.search(r"```\n(.*?)```", section, flags=re.S)
    assert example is not None
    verdict = [line for line in example.group(1).splitlines() if line.startswith(("chosen:", "plan 1:"))]
    assert len(verdict) == 2
    result = physplan_cli("run", "two-rooms")
    assert result.exit_code == 0, result.stderr
    printed = [line.rstrip() for line in result.stdout.splitlines()]
    for line in verdict:
        assert line in printed
