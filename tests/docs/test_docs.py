"""The docs cannot go stale: hooks documented, examples run, generated regions fresh, build clean.

Conventions (see docs/contributing-docs.md):

- a fenced ``python`` block right after the line ``<!-- test: run -->`` is run as a script
  in a subprocess, in a fresh temporary directory that stands for the repository root (it
  holds copies of ``examples/`` and ``docs/examples/``); it passes when it exits 0;
- a fenced ``bash`` block right after ``<!-- test: shell -->`` is run the same way by
  ``bash -euo pipefail`` with the venv's ``physplan`` first on ``PATH``;
- a block needing a component or a command that is not installed names it:
  ``<!-- test: run needs=knowledge:owl,propagator:pymunk,command:validate -->``; it is
  skipped (with the reason) while one is missing.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

_spec = importlib.util.spec_from_file_location("physplan_docgen", Path(__file__).with_name("docgen.py"))
assert _spec is not None
assert _spec.loader is not None
docgen = importlib.util.module_from_spec(_spec)
sys.modules["physplan_docgen"] = docgen
_spec.loader.exec_module(docgen)

ROOT: Path = docgen.ROOT
DOCS: Path = docgen.DOCS
EXAMPLES = DOCS / "examples"
HOOK_REFERENCE = DOCS / "reference" / "hooks.md"

_MARKED = re.compile(
    r"^<!-- test: (?P<mode>run|shell)(?: needs=(?P<needs>[\w:,\-]+))? -->\n"
    r"(?P<fence>`{3,})(?P<lang>\w+)\n(?P<code>.*?)^(?P=fence)$",
    re.DOTALL | re.MULTILINE,
)


@dataclass(frozen=True)
class Block:
    """One marked code block of a page."""

    page: Path
    line: int
    mode: str
    lang: str
    code: str
    needs: tuple[tuple[str, str], ...]

    @property
    def id(self) -> str:
        return f"{self.page.relative_to(DOCS)}:{self.line}"


def marked_blocks() -> list[Block]:
    """Every ``<!-- test: ... -->`` block of every page, in page order."""
    blocks = []
    for page in docgen.pages():
        text = page.read_text(encoding="utf-8")
        for match in _MARKED.finditer(text):
            needs = tuple(tuple(item.split(":", 1)) for item in (match["needs"] or "").split(",") if item)
            blocks.append(
                Block(
                    page=page,
                    line=text.count("\n", 0, match.start()) + 1,
                    mode=match["mode"],
                    lang=match["lang"],
                    code=match["code"],
                    needs=needs,  # type: ignore[arg-type]
                )
            )
    return blocks


BLOCKS = marked_blocks()


def _missing(needs: tuple[tuple[str, str], ...]) -> list[str]:
    """What a block needs that is not installed: ``command:NAME`` or ``KIND:NAME`` of a component."""
    import click
    import physplan
    from physplan.cli import cli

    commands = set(cli.list_commands(click.Context(cli)))
    missing = []
    for kind, name in needs:
        if kind == "command":
            if name not in commands:
                missing.append(f"command 'physplan {name}'")
        elif name not in physplan.components(kind):  # type: ignore[arg-type]
            missing.append(f"{kind} {name!r}")
    return missing


# --- hooks -----------------------------------------------------------------------------------


def _hook_headings() -> dict[str, str]:
    """Section headings of the hook reference: signature text → anchor id."""
    headings = {}
    for line in HOOK_REFERENCE.read_text(encoding="utf-8").splitlines():
        match = re.match(r"^## `(?P<sig>[^`]+)`\s*\{:?\s*#(?P<anchor>[\w\-]+)\s*\}\s*$", line)
        if match:
            headings[match["sig"]] = match["anchor"]
    return headings


@pytest.mark.parametrize("hook", sorted(docgen.hookspecs()))
def test_every_hook_has_a_section_headed_by_its_exact_signature(hook: str) -> None:
    signature = docgen.hook_signature(docgen.hookspecs()[hook])
    headings = _hook_headings()
    assert signature in headings, (
        f"docs/reference/hooks.md has no section '## `{signature}` {{ #{hook} }}'; headings found: {sorted(headings)}"
    )
    assert headings[signature] == hook
    assert f"<!-- begin: generated hookdoc {hook} -->" in HOOK_REFERENCE.read_text(encoding="utf-8"), (
        f"the section of {hook} should quote its docstring: <!-- begin: generated hookdoc {hook} -->"
    )


def test_the_hook_reference_documents_no_hook_that_does_not_exist() -> None:
    documented = set(_hook_headings())
    declared = {docgen.hook_signature(f) for f in docgen.hookspecs().values()}
    assert documented == declared, f"documented but not declared: {sorted(documented - declared)}"


def test_hookspecs_are_found() -> None:
    # Guards the two tests above: a broken discovery would make them vacuous.
    assert "physplan_register_cost_models" in docgen.hookspecs()
    assert len(docgen.hookspecs()) >= 5


# --- examples --------------------------------------------------------------------------------


def test_the_docs_have_runnable_examples() -> None:
    assert sum(b.mode == "run" for b in BLOCKS) >= 5
    assert all(b.lang in ("python", "bash") for b in BLOCKS), [b.id for b in BLOCKS if b.lang not in ("python", "bash")]
    for block in BLOCKS:
        assert (block.mode == "run") == (block.lang == "python"), f"{block.id}: 'run' is for python, 'shell' for bash"


def _mirror_repository(target: Path) -> None:
    """Give ``target`` the repository's ``examples/`` and ``docs/examples/``, as at the repository root."""
    ignore = shutil.ignore_patterns("build", "*.egg-info", "__pycache__")
    shutil.copytree(ROOT / "examples", target / "examples", ignore=ignore)
    if EXAMPLES.is_dir():
        shutil.copytree(EXAMPLES, target / "docs" / "examples", ignore=ignore)


def _run_block(block: Block, directory: Path) -> subprocess.CompletedProcess[str]:
    """Run one marked block in ``directory`` (made to look like the repository root)."""
    _mirror_repository(directory)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    env.pop("PYTHONPATH", None)
    if block.mode == "run":
        script = directory / "example.py"
        argv = [sys.executable, str(script)]
    else:
        script = directory / "example.sh"
        argv = ["bash", "-euo", "pipefail", str(script)]
    script.write_text(block.code, encoding="utf-8")
    return subprocess.run(argv, cwd=directory, env=env, capture_output=True, text=True, timeout=300, check=False)


@pytest.fixture(scope="module")
def block_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, subprocess.CompletedProcess[str]]:
    """Every runnable block's result. The blocks are independent subprocesses, so they run
    concurrently, once, and each test below reports one of them."""
    runnable = [block for block in BLOCKS if not _missing(block.needs)]
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 1)) as pool:
        futures = {block.id: pool.submit(_run_block, block, tmp_path_factory.mktemp("example")) for block in runnable}
        return {block_id: future.result() for block_id, future in futures.items()}


@pytest.mark.parametrize("block", BLOCKS, ids=[b.id for b in BLOCKS])
def test_marked_example_runs(block: Block, block_runs: dict[str, subprocess.CompletedProcess[str]]) -> None:
    missing = _missing(block.needs)
    if missing:
        pytest.skip(f"{block.id} needs {', '.join(missing)} (not installed yet)")
    proc = block_runs[block.id]
    assert proc.returncode == 0, (
        f"the example at {block.id} failed (exit {proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    )


# --- generated regions and the build ----------------------------------------------------------


def test_generated_regions_match_the_code() -> None:
    stale = [str(p.relative_to(ROOT)) for p in docgen.stale_pages()]
    assert not stale, f"stale generated docs: {stale}; run: python tests/docs/docgen.py"


def test_mkdocs_builds_strictly_without_warnings(tmp_path: Path) -> None:
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "mkdocs",
            "build",
            "--strict",
            "--config-file",
            str(ROOT / "mkdocs.yml"),
            "--site-dir",
            str(tmp_path / "site"),
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "WARNING" not in proc.stderr, proc.stderr
    assert (tmp_path / "site" / "reference" / "hooks" / "index.html").is_file()


# --- references to the repository --------------------------------------------------------------

_REPO_PATH = re.compile(r"`((?:core|plugins|ontologies|scenarios|examples|tests|docs|benchmarks)/[\w./\-]*)`")


def test_every_repository_path_the_docs_name_exists() -> None:
    missing = []
    for page in docgen.pages():
        for match in _REPO_PATH.finditer(page.read_text(encoding="utf-8")):
            if not (ROOT / match[1]).exists():
                missing.append(f"{page.relative_to(DOCS)}: {match[1]}")
    assert not missing, f"the docs name files that do not exist: {missing}"


def test_measured_regions_are_known_to_the_measuring_script() -> None:
    spec = importlib.util.spec_from_file_location("physplan_docs_measure", Path(__file__).with_name("measure.py"))
    assert spec is not None
    assert spec.loader is not None
    measure = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(measure)
    found = []
    for page in docgen.pages():
        text = page.read_text(encoding="utf-8")
        names = re.findall(r"^<!-- begin: measured ([\w\-]+) -->$", text, flags=re.MULTILINE)
        assert len(names) == len(measure._REGION.findall(text)), f"{page}: an unclosed measured region"
        found += names
    assert found, "no measured region found"
    unknown = sorted(set(found) - set(measure.MEASUREMENTS))
    assert not unknown, f"measured regions without a measurement in tests/docs/measure.py: {unknown}"


def test_no_marked_example_is_skipped_in_a_full_install() -> None:
    # `needs=` lets a page be written before a component lands; once physplan ships
    # everything a block names, a missing one is a breakage, not a reason to skip.
    skipped = {block.id: _missing(block.needs) for block in BLOCKS if _missing(block.needs)}
    assert not skipped, f"examples that cannot run here: {skipped}"
