"""No file outside the outputs is ever written: an output that is a symbolic link is refused, never followed.

Every writer of every command is given an output path that is a link — to a
one-line file outside its folder, or dangling — and must end in one line with
exit status 2, before any work, the file the link points to untouched and a
dangling link's target not created. A study's ``runs.jsonl`` is a link in the
folder the study owns: refused the same way. A repair of ``runs.jsonl``
(dropping a line cut short by a crash) never drops a line that ends in a
newline.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import physplan
import pytest
from physplan.files import OutputError, check_output, open_output, write_atomically
from physplan.study.config import StudyError
from physplan.study.journal import Journal, read_records

RUN = ("run", "two-rooms", "--budget", "300", "--max-plans", "1", "--quiet")
STUDY = ("study", "two-rooms", "--seeds", "1", "--budget", "300", "--max-plans", "1", "--no-plots", "-q")
PRECIOUS = "a line the user wrote\n"


@pytest.fixture(scope="module")
def report_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("report") / "report.json"
    path.write_text(physplan.run("two-rooms", budget=300, max_plans=1).to_json(), encoding="utf-8")
    return path


# (the arguments with LINK where the link goes, what the message calls the output)
WRITERS: list[tuple[tuple[str, ...], str]] = [
    ((*RUN, "--json", "LINK"), "JSON report"),
    ((*RUN, "--plot", "LINK.png"), "plot"),
    ((*RUN, "--html", "LINK.html"), "HTML report"),
    ((*RUN, "--animate", "LINK.gif"), "animation"),
    (("show-report", "REPORT", "--plot", "LINK.png"), "plot"),
    (("show-report", "REPORT", "--html", "LINK.html"), "HTML report"),
    (("graph", "two-rooms", "--dot", "LINK"), "DOT graph"),
    (("bench", "two-rooms", "--seeds", "1", "--out", "LINK"), "benchmark log"),
    (("bench", "two-rooms", "--seeds", "1", "--out", "b.log", "--db", "LINK"), "database"),
]


def _one_line(result: Any, *fragments: str) -> None:
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert "Traceback" not in result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


@pytest.mark.parametrize("dangling", [False, True], ids=["to-a-file", "dangling"])
@pytest.mark.parametrize(("args", "what"), WRITERS, ids=[" ".join(a[:1] + a[-2:]) for a, _ in WRITERS])
def test_an_output_that_is_a_link_is_refused_and_its_target_untouched(  # noqa: PLR0917  (fixtures and parameters)
    physplan_cli: Callable[..., Any],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    report_file: Path,
    args: tuple[str, ...],
    what: str,
    dangling: bool,
) -> None:
    outside = tmp_path / "outside"
    outside.mkdir()
    target = outside / "victim.txt"
    if not dangling:
        target.write_text(PRECIOUS)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    name = next(a for a in args if a.startswith("LINK"))
    os.symlink(target, work / name)
    given = [str(report_file) if a == "REPORT" else a for a in args]
    _one_line(physplan_cli(*given), f"{name}: is a symbolic link; physplan does not write the {what} through a link")
    if dangling:
        assert not target.exists()
    else:
        assert target.read_text() == PRECIOUS
    assert sorted(p.name for p in work.iterdir()) == [name]


@pytest.mark.parametrize("name", ["domain.pddl", "problem.pddl"])
def test_export_pddl_refuses_a_link_among_its_files(
    physplan_cli: Callable[..., Any], tmp_path: Path, name: str
) -> None:
    target = tmp_path / "victim.txt"
    target.write_text(PRECIOUS)
    out = tmp_path / "out"
    out.mkdir()
    os.symlink(target, out / name)
    _one_line(physplan_cli("export-pddl", "two-rooms", str(out), "--force"), "is a symbolic link")
    assert target.read_text() == PRECIOUS
    assert sorted(p.name for p in out.iterdir()) == [name]


@pytest.mark.parametrize("name", ["runs.jsonl", "summary.json", "alpha.png"])
@pytest.mark.parametrize("dangling", [False, True], ids=["to-a-file", "dangling"])
def test_a_study_never_writes_through_a_link_in_its_folder(
    physplan_cli: Callable[..., Any], tmp_path: Path, name: str, dangling: bool
) -> None:
    target = tmp_path / "victim.txt"
    if not dangling:
        target.write_text(PRECIOUS)
    out = tmp_path / "s"
    out.mkdir()
    os.symlink(target, out / name)
    _one_line(physplan_cli(*STUDY, "--out", str(out)), f"{out / name}: is a symbolic link", "another --out folder")
    assert target.read_text() == PRECIOUS if not dangling else not target.exists()
    assert sorted(p.name for p in out.iterdir()) == [name]


def test_the_library_refuses_links_too(tmp_path: Path) -> None:
    target = tmp_path / "victim.txt"
    target.write_text(PRECIOUS)
    link = tmp_path / "link"
    os.symlink(target, link)
    for attempt in (
        lambda: check_output(link),
        lambda: write_atomically(link, "new"),
        lambda: open_output(link, append=True),
    ):
        with pytest.raises(OutputError, match="is a symbolic link"):
            attempt()
    os.symlink(target, tmp_path / "runs.jsonl")
    with pytest.raises(StudyError, match="is a symbolic link"):
        Journal(tmp_path)
    with pytest.raises(StudyError, match="is a symbolic link"):
        read_records(tmp_path / "runs.jsonl")
    assert target.read_text() == PRECIOUS


def test_a_repair_never_drops_a_line_that_ends_in_a_newline(tmp_path: Path) -> None:
    path = tmp_path / "runs.jsonl"
    whole = json.dumps({"key": "a", "report": None, "rankings": [], "error": "x"}) + "\n"
    for last in (PRECIOUS, "{not json}\n", '{"key": 3}\n'):
        path.write_text(whole + last)
        with pytest.raises(StudyError, match=r"runs.jsonl: line 2 is not a study run record"):
            Journal(tmp_path)
        assert path.read_text() == whole + last
    path.write_text(whole + '{"key": "b", "rep')  # cut short by a crash: dropped
    with Journal(tmp_path) as journal:
        assert journal.dropped
    assert path.read_text() == whole


def test_an_export_into_a_folder_that_cannot_be_written_is_one_line(physplan_cli: Callable[..., Any]) -> None:
    folder = Path("/proc/sys")  # exists, but no file can be made there, even by root
    if not folder.is_dir():
        pytest.skip("no /proc/sys here")
    _one_line(physplan_cli("export-pddl", "two-rooms", str(folder), "--force"), "/proc/sys/domain.pddl: ")
    from physplan.knowledge.pddl_export import write_pddl

    scenario = physplan.load_scenario("two-rooms")
    with pytest.raises(OutputError, match="/proc/sys/domain.pddl: cannot write"):  # past the checks, as in a race
        write_pddl(scenario.domain, scenario.problem, folder, force=True)
