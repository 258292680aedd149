"""One output path for two outputs is refused: one line, exit 2, before any work, nothing written.

A property-based family: any two outputs of ``run`` (``--json``, ``--plot``,
``--html``, ``--animate``), of ``show-report`` or of ``bench`` (``--out``,
``--db``) given one file — by the same path or by two spellings of it
(``./x``, ``sub/../x``, the absolute path) — would overwrite each other.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import physplan
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

# option → the suffixes it takes (None: any)
RUN_OUTPUTS: dict[str, tuple[str, ...] | None] = {
    "--json": None,
    "--plot": (".png", ".svg"),
    "--html": (".html", ".htm"),
    "--animate": (".gif",),
}
WHAT = {"--json": "JSON report", "--plot": "plot", "--html": "HTML report", "--animate": "animation"}
PAIRS = [
    (a, b, suffix)
    for a, b in itertools.permutations(RUN_OUTPUTS, 2)
    for suffix in (RUN_OUTPUTS[a] or RUN_OUTPUTS[b] or (".json",))
    if RUN_OUTPUTS[a] is None or RUN_OUTPUTS[b] is None or suffix in RUN_OUTPUTS[b]
]
SPELLINGS: list[Callable[[Path, str], str]] = [
    lambda folder, name: name,
    lambda folder, name: f"./{name}",
    lambda folder, name: f"sub/../{name}",
    lambda folder, name: str(folder / name),
]


@pytest.fixture(scope="module")
def report_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("report") / "report.json"
    path.write_text(physplan.run("two-rooms", budget=300, max_plans=1).to_json(), encoding="utf-8")
    return path


def _refused(result: Any, path: str, first: str, second: str) -> None:
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("physplan: error: "), lines[0]
    assert f"{Path(path).name}: given for both the " in lines[0], lines[0]
    assert lines[0].endswith("; give each output its own file"), lines[0]
    assert f"the {first}" in lines[0]
    assert f"the {second}" in lines[0]


@settings(max_examples=20, derandomize=True, database=None, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(pair=st.sampled_from(PAIRS), spelling=st.sampled_from(SPELLINGS), show=st.booleans())
def test_two_outputs_of_one_file_are_refused(  # noqa: PLR0917  (fixtures and drawn values)
    physplan_cli: Any,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    report_file: Path,
    pair: tuple[str, str, str],
    spelling: Callable[[Path, str], str],
    show: bool,
) -> None:
    first, second, suffix = pair
    work = tmp_path / "work"
    (work / "sub").mkdir(parents=True, exist_ok=True)
    monkeypatch.chdir(work)
    name = f"same{suffix}"
    if show and "--json" not in (first, second):
        command: tuple[str, ...] = ("show-report", str(report_file))
    else:
        command = ("run", "two-rooms", "--budget", "300", "--max-plans", "1", "-q")
    result = physplan_cli(*command, first, name, second, spelling(work, name))
    _refused(result, spelling(work, name), WHAT[first], WHAT[second])
    assert sorted(p.name for p in work.iterdir()) == ["sub"]


def test_a_hard_link_is_the_same_file(physplan_cli: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("a.html").write_text("old")
    os.link("a.html", "b.html")
    result = physplan_cli(
        "run", "two-rooms", "--budget", "300", "--max-plans", "1", "-q", "--json", "a.html", "--html", "b.html"
    )
    _refused(result, "b.html", "JSON report", "HTML report")
    assert Path("a.html").read_text() == "old"


def test_bench_refuses_one_file_for_the_log_and_the_database(physplan_cli: Any, tmp_path: Path) -> None:
    result = physplan_cli("bench", "two-rooms", "--seeds", "1", "--out", str(tmp_path / "b"), "--db", f"{tmp_path}/./b")
    _refused(result, f"{tmp_path}/b", "benchmark log", "database")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not Path("/dev/null").exists(), reason="no /dev/null here")
def test_a_device_may_take_several_outputs() -> None:
    from physplan.files import check_outputs

    assert check_outputs([("/dev/null", "JSON report"), ("/dev/null", "HTML report")]) == [Path("/dev/null")] * 2
