"""The docs page ``docs/notebook.md`` is a notebook: run its cells for real in a Jupyter kernel.

The page's fenced ``python`` blocks become code cells and its prose markdown
cells; nbclient executes the notebook in an ipykernel, in a temporary
directory. A cell that raises fails the test, and the cells that display a
scenario or a report must give the rich HTML a notebook shows (tables and an
inline SVG plot) next to the one-line ``repr``.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import nbformat
import pytest
from nbclient import NotebookClient

PAGE = Path(__file__).resolve().parents[2] / "docs" / "notebook.md"
_BLOCK = re.compile(r"^```python\n(.*?)^```$", re.DOTALL | re.MULTILINE)


def notebook_of(page: Path) -> nbformat.NotebookNode:
    """The page as a notebook: prose → markdown cells, ``python`` blocks → code cells, in order."""
    text = page.read_text(encoding="utf-8")
    cells = []
    position = 0
    for match in _BLOCK.finditer(text):
        prose = text[position : match.start()].strip()
        if prose:
            cells.append(nbformat.v4.new_markdown_cell(prose))
        cells.append(nbformat.v4.new_code_cell(match[1].rstrip("\n")))
        position = match.end()
    if text[position:].strip():
        cells.append(nbformat.v4.new_markdown_cell(text[position:].strip()))
    notebook = nbformat.v4.new_notebook(cells=cells)
    notebook.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    return notebook


@pytest.fixture(scope="module")
def executed(tmp_path_factory: pytest.TempPathFactory) -> nbformat.NotebookNode:
    notebook = notebook_of(PAGE)
    folder = tmp_path_factory.mktemp("notebook")
    NotebookClient(
        notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(folder)}}
    ).execute()
    nbformat.validate(notebook)
    return notebook


def _displays(notebook: nbformat.NotebookNode, last_line: str) -> dict[str, Any]:
    """The rich output of the code cell that ends with ``last_line``."""
    for cell in notebook.cells:
        if cell.cell_type == "code" and cell.source.splitlines()[-1] == last_line:
            results = [o for o in cell.outputs if o.output_type == "execute_result"]
            assert len(results) == 1, cell.source
            return dict(results[0]["data"])
    raise AssertionError(f"no cell ends with {last_line!r}")


def test_the_page_is_a_notebook_that_runs(executed: nbformat.NotebookNode) -> None:
    code = [c for c in executed.cells if c.cell_type == "code"]
    assert len(code) >= 8
    for cell in code:
        errors = [o for o in cell.outputs if o.output_type == "error"]
        assert not errors, f"cell failed:\n{cell.source}\n{errors}"
        assert cell.execution_count is not None


def test_a_scenario_shows_its_contents_and_world(executed: nbformat.NotebookNode) -> None:
    shown = _displays(executed, "scenario")
    assert shown["text/plain"].startswith("<Scenario 'two-rooms': 3 boxes, 7 regions")
    assert "<table>" in shown["text/html"]
    assert "box_c" in shown["text/html"]
    assert "<svg" in shown["text/html"]


def test_a_report_shows_its_tables_and_plot(executed: nbformat.NotebookNode) -> None:
    for last in ("report", "loaded"):
        shown = _displays(executed, last)
        assert re.fullmatch(
            r"<Report 'two-rooms': 2 plans, chosen plan 2 \(α = 0\.\d{5}\), seed 1, pymunk/track/paper>",
            shown["text/plain"],
        ), shown["text/plain"]
        html = shown["text/html"]
        assert html.count('<table class="plan"') == 2
        assert "chosen: plan 2" in html
        assert "<svg" in html
    repriced = _displays(executed, "heavy_pushes")
    assert "chosen: plan 2" in repriced["text/html"]  # cheaper in both costs: chosen at every μ
    assert "μ = 0.9" in repriced["text/html"]
