"""The JSON report as a file: its shipped JSON Schema, provenance, round trip, and one-line errors."""

from __future__ import annotations

import copy
import datetime
import functools
import hashlib
import importlib.metadata
import json
import platform
from pathlib import Path
from typing import Any

import jsonschema
import physplan
import pytest
from physplan.models import RunOptions
from physplan.models.report import (
    NOT_REPRODUCIBLE,
    REPORT_SCHEMA_VERSION,
    report_json_schema,
    report_schema_text,
    shipped_report_schema,
)
from physplan.report.html import report_fragment, scenario_fragment

from .conftest import BUDGET, CliRun

SHIPPED = Path(physplan.__file__).parent / "schemas" / "report.schema.json"


@functools.cache
def _validator() -> jsonschema.Draft202012Validator:
    schema = shipped_report_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_the_shipped_schema_is_the_one_the_file_model_generates() -> None:
    assert SHIPPED.read_text(encoding="utf-8") == report_schema_text(), (
        "physplan/schemas/report.schema.json is stale; run: python tests/docs/docgen.py"
    )
    assert shipped_report_schema() == report_json_schema()
    assert shipped_report_schema()["properties"]["schema_version"]["const"] == REPORT_SCHEMA_VERSION


def test_the_schema_follows_run_options() -> None:
    # An option added to RunOptions (an 'overrides' field, say) is in the file's schema with nothing else to change.
    schema = report_json_schema()
    pure = set(schema["properties"]["options"]["properties"])
    execution = set(schema["properties"]["execution"]["properties"])
    assert pure | execution == set(RunOptions.model_fields)
    assert execution == {"workers", "executor", "action_timeout", "time_limit"}


def test_real_reports_validate_against_the_shipped_schema(cli_run: CliRun, report: physplan.Report) -> None:
    validator = _validator()
    with_trajectories = json.loads(cli_run.json.read_text())
    validator.validate(with_trajectories)
    validator.validate(json.loads(report.to_json()))
    assert any(a["trajectory"] for p in with_trajectories["plans"] for a in p["actions"])
    assert all(a["trajectory"] is None for p in json.loads(report.to_json())["plans"] for a in p["actions"])


@pytest.mark.parametrize(
    ("change", "where"),
    [
        (lambda d: d["plans"][0]["actions"][0].update(status="lost"), "status"),
        (lambda d: d["provenance"].pop("libraries"), "libraries"),
        (lambda d: d.update(surprise=1), "surprise"),
        (lambda d: d["options"].update(seed=0), "seed"),
        (lambda d: d.update(schema_version=2), "schema_version"),
    ],
)
def test_the_schema_rejects_what_the_file_never_holds(report: physplan.Report, change: Any, where: str) -> None:
    data = json.loads(report.to_json())
    change(data)
    errors = list(_validator().iter_errors(data))
    assert errors
    assert any(where in f"{list(e.absolute_path)} {e.message}" for e in errors)


def test_provenance_says_how_the_run_was_made(cli_run: CliRun, report: physplan.Report) -> None:
    data = json.loads(cli_run.json.read_text())
    p = data["provenance"]
    assert p["physplan"] == physplan.__version__
    assert p["python"] == f"{platform.python_implementation()} {platform.python_version()}"
    assert p["platform"] == platform.platform()
    for library in ("pymunk", "pybullet", "ompl", "rdflib", "numpy", "pydantic", "pyshacl", "pluggy", "click"):
        assert p["libraries"][library] == importlib.metadata.version(library), library
    started = datetime.datetime.fromisoformat(p["started"])
    assert started.tzinfo is not None
    assert abs((datetime.datetime.now(datetime.UTC) - started).total_seconds()) < 3600
    bundled = physplan.bundled_scenarios()["two-rooms"]
    assert Path(p["source"]) == bundled
    assert data["scenario_sha256"] == hashlib.sha256(bundled.read_bytes()).hexdigest()
    assert data["seed"] == 1
    assert data["budget"] == BUDGET
    assert data["options"]["budget"] == BUDGET
    assert data["horizon"] == 5
    assert data["components"]["cost"]["options"]["mu"] == 0.5  # μ is the cost model's option
    for stage in ("knowledge", "planner", "physics", "motion", "cost"):
        assert data["components"][stage]["distribution"] == "physplan"
        assert data["components"][stage]["version"] == physplan.__version__
    assert report.provenance.library("PyMunk") == importlib.metadata.version("pymunk")
    assert set(NOT_REPRODUCIBLE) == {"execution", "provenance", "timings"}
    assert not set(report.reproducible_dict()) & set(NOT_REPRODUCIBLE)


def test_the_file_round_trips(cli_run: CliRun, report: physplan.Report, tmp_path: Path) -> None:
    text = cli_run.json.read_text()
    assert report.to_json(trajectories=True) == text
    assert report.has_trajectories
    lean = tmp_path / "lean.json"
    lean.write_text(report.to_json())
    again = physplan.Report.from_json(lean)
    assert again.to_json() == lean.read_text()
    assert not again.has_trajectories
    assert again.world == report.world
    assert again.ranking == report.ranking
    assert [ev.plan for ev in again.evaluations] == [ev.plan for ev in report.evaluations]


def test_a_report_read_back_reprices_like_the_run(report: physplan.Report) -> None:
    # The file keeps every application's physics log, so the costs are recomputed from it exactly.
    same = physplan.reprice(report, mu=0.5)
    assert same.evaluations == report.evaluations
    assert same.ranking == report.ranking
    pushes = physplan.reprice(report, mu=1.0)  # α is then C_p / max C_p: only the push costs rank
    largest = max(ev.total("push") or 0.0 for ev in report.evaluations)
    for ev in report.evaluations:
        assert pushes.ranking.score(ev.plan_id) == pytest.approx((ev.total("push") or 0.0) / largest)
    assert pushes.cost_option("mu") == 1.0


def test_repr_is_short_and_notebooks_get_html(report: physplan.Report) -> None:
    text = repr(report)
    alpha = report.ranking.score(2)
    assert text == f"<Report 'two-rooms': 2 plans, chosen plan 2 (α = {alpha:.5f}), seed 1, pymunk/track/paper>"
    scenario = physplan.load_scenario("two-rooms")
    assert len(repr(scenario)) < 200
    assert repr(scenario).startswith("<Scenario 'two-rooms': 3 boxes, 7 regions")
    fragment = report_fragment(report)
    assert fragment.count('<table class="plan"') == 2
    assert "<svg" in fragment
    assert "chosen: plan 2" in fragment
    world = scenario_fragment(scenario)
    assert "<svg" in world
    assert "box_c" in world


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (None, r"no such report file"),
        ("{ not json", r"not JSON: .* at line 1, column 3"),
        ("[1, 2]", r"not a physplan report \(a JSON list, not an object\)"),
        ('{"plans": []}', r"not a physplan report \(no 'schema_version'\)"),
        ('{"schema_version": 2}', r"report schema version 2; this physplan reads version 5"),
    ],
)
def test_a_file_that_is_no_report_is_one_clear_error(tmp_path: Path, content: str | None, message: str) -> None:
    path = tmp_path / "report.json"
    if content is not None:
        path.write_text(content)
    with pytest.raises(physplan.ReportError, match=rf"^{path}: {message}"):
        physplan.Report.from_json(path)


def test_a_bad_element_is_named(report: physplan.Report, tmp_path: Path) -> None:
    data = json.loads(report.to_json())
    broken = copy.deepcopy(data)
    broken["plans"][1]["actions"][3]["status"] = "lost"
    path = tmp_path / "broken.json"
    path.write_text(json.dumps(broken))
    with pytest.raises(physplan.ReportError, match=rf"^{path}: plans\[1\]\.actions\[3\]\.status: Input should be"):
        physplan.Report.from_json(path)
    broken = copy.deepcopy(data)
    broken["plans"][0]["steps"] = [["(move robot m_c p3)"]]
    path.write_text(json.dumps(broken))
    with pytest.raises(physplan.ReportError, match=r"plan 1: its actions are not its steps concatenated"):
        physplan.Report.from_json(path)
