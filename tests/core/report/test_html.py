"""The HTML report: self-contained, and shown by a real headless Chromium without a console error.

Chromium is Debian's ``chromium`` package (``.ci/run`` installs it), driven by
Playwright through ``executable_path``. The browser test skips only where no
Chromium exists and the ``CI`` environment variable is unset.
"""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import physplan
import pytest

from .conftest import CliRun

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return "/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None


def test_the_page_is_self_contained(cli_run: CliRun, report: physplan.Report) -> None:
    page = cli_run.html.read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>")
    assert "<script" not in page
    # Nothing is fetched: no external stylesheet, image, font or link target.
    assert not re.search(r"""(?:src|href)\s*=\s*['"](?!data:|#)""", page)
    assert "@import" not in page
    assert "url(http" not in page
    lost = f"plan 1: α {report.ranking.score(1):.5f} &gt; {report.ranking.score(2):.5f}"
    for needed in ("The chosen plan", "Why the others lost", lost, "Trajectories"):
        assert needed in page, needed
    assert 'id="plan-1"' in page
    assert 'id="plan-2"' in page
    assert "<svg" in page
    report = physplan.Report.from_json(cli_run.json)
    for value in (report.scenario_sha256, report.provenance.started, report.provenance.library("ompl")):
        assert value
        assert value in page


def test_chromium_shows_the_report_without_errors(cli_run: CliRun, report: physplan.Report, tmp_path: Path) -> None:
    chromium = _chromium()
    if chromium is None:
        if os.environ.get("CI"):
            pytest.fail("CI is set but no Chromium is installed (.ci/run installs Debian's chromium)")
        pytest.skip("no Chromium here (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    problems: list[str] = []
    shot = tmp_path / "report.png"
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            page.on(
                "console",
                lambda m: problems.append(f"console {m.type}: {m.text}") if m.type in ("error", "warning") else None,
            )
            page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
            page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url}"))
            requests: list[str] = []
            page.on("request", lambda r: requests.append(r.url))
            page.goto(cli_run.html.as_uri(), wait_until="load")
            assert page.title() == "physplan report: two-rooms"
            assert page.locator("table.plan").count() == 2
            chosen = page.locator("#plan-2 caption")
            assert chosen.inner_text() == "plan 2 (chosen)"
            assert page.locator("#plan-2 tbody tr").count() == 5
            assert f"{report.ranking.score(2):.5f}" in page.locator("#plan-2 tfoot").inner_text()
            plot = page.locator("figure.trajectories svg")
            assert plot.count() == 1
            box = plot.bounding_box()
            assert box is not None
            assert box["width"] > 600
            assert box["height"] > 400
            assert page.locator("text=Why the others lost").count() == 1
            assert "pymunk" in page.locator("table", has_text="library").inner_text()
            page.screenshot(path=str(shot), full_page=True)
        finally:
            browser.close()
    assert requests == [cli_run.html.as_uri()]
    assert not problems, problems
    assert shot.stat().st_size > 50_000
