"""Bad input is exit 2, never 3: one line naming the file and the element, no traceback, the user's files untouched.

Property-based families over real files:

- a report (``show-report FILE --plot``) with a number replaced by one at the
  edges (±1e308, 1e300, 5e-324, a 25- or 5,000-digit integer, NaN, Infinity),
  an element of another type, nesting 100,000 deep, or a verdict that
  contradicts itself (a ``best`` the scores disagree with, a plan id twice,
  reasons for a plan that does not exist): refused in one line, or shown and
  drawn;
- a study's ``runs.jsonl`` record mangled the same ways (no ``rankings``,
  ``rankings: null``, ``report`` a string, NaN, nesting): one line naming the
  line, the file unchanged; an accepted one gives a strict-JSON summary;
- study files with values of every type (``seeds = 1.5``, ``seeds = true``,
  tables, deep arrays) and study options (``--physics ''``, ``--out ''``, an
  unknown ``--executor`` when every run is recorded).
"""

from __future__ import annotations

import copy
import json
import shutil
from pathlib import Path
from typing import Any

import physplan
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from physplan.errors import PhysplanError
from physplan.study.config import read_study_file, study_from

EDGES = ["1e308", "-1e308", "1e300", "-1e300", "5e-324", "0", "-0.0", "1" + "0" * 25, "9" * 5000, "NaN", "Infinity"]
ODD = [None, "x", [], {}, True, -1, 2**70, "[/]\x1b[2J"]
DEEP = "[" * 100_000 + "]" * 100_000
SETTINGS = settings(
    max_examples=20, derandomize=True, database=None, deadline=None, suppress_health_check=list(HealthCheck)
)


def _leaves(data: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(data, dict):
        return [p for key, value in data.items() for p in _leaves(value, (*path, key))] or [path]
    if isinstance(data, list):
        return [p for index, value in enumerate(data) for p in _leaves(value, (*path, index))] or [path]
    return [path]


def _set(data: Any, path: tuple[Any, ...], value: Any) -> None:
    for part in path[:-1]:
        data = data[part]
    data[path[-1]] = value


@st.composite
def mangled(draw: st.DrawFn, base: dict[str, Any]) -> str:
    """``base`` as JSON text with one thing wrong (or nothing, now and then)."""
    data = copy.deepcopy(base)
    kind = draw(st.sampled_from(["edge", "odd", "deep", "verdict", "none"]))
    if kind == "verdict":
        ids = [plan["id"] for plan in data.get("plans", [])]
        change = draw(st.sampled_from(["best", "duplicate", "reasons", "order", "scores"]))
        if change == "best" and len(ids) > 1:
            data["best"] = next(i for i in ids if i != data["best"])
            data["order"] = [data["best"], *[i for i in ids if i != data["best"]]]
        elif change == "duplicate" and len(ids) > 1:
            data["plans"][1]["id"] = data["plans"][0]["id"]
        elif change == "reasons":
            data["reasons"]["99"] = "lost"
        elif change == "order":
            data["order"] = list(reversed(data["order"]))
        elif change == "scores" and data["scores"]:
            first = next(iter(data["scores"]))
            data["scores"][first] = 1e300
        return json.dumps(data)
    if kind == "none":
        return json.dumps(data)
    path = draw(st.sampled_from([p for p in _leaves(data) if p]))
    if kind == "odd":
        _set(data, path, draw(st.sampled_from(ODD)))
        return json.dumps(data)
    _set(data, path, "__HERE__")
    return json.dumps(data).replace('"__HERE__"', DEEP if kind == "deep" else draw(st.sampled_from(EDGES)))


@pytest.fixture(scope="module")
def base_report() -> dict[str, Any]:
    """Two-rooms with both plans feasible: a verdict with scores to contradict."""
    data: dict[str, Any] = physplan.run("two-rooms", budget=20000).to_dict()
    assert data["best"] is not None
    return data


def _one_line_or_ok(result: Any, path: Path) -> None:
    assert "Traceback" not in result.stdout + result.stderr
    assert result.exit_code in (0, 2), (result.exit_code, result.stderr)
    if result.exit_code == 2:
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1, result.stderr
        assert lines[0].startswith(f"physplan: error: {path}: "), lines[0]


@SETTINGS
@given(data=st.data())
def test_a_mangled_report_is_refused_in_one_line_or_shown_and_drawn(
    physplan_cli: Any, tmp_path: Path, base_report: dict[str, Any], data: st.DataObject
) -> None:
    path = tmp_path / "report.json"
    path.write_text(data.draw(mangled(base_report)), encoding="utf-8")
    plot = tmp_path / "report.png"
    plot.unlink(missing_ok=True)
    result = physplan_cli("show-report", str(path), "--plot", str(plot))
    _one_line_or_ok(result, path)
    assert plot.exists() == (result.exit_code == 0)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d.update(best=d["order"][1], order=d["order"][::-1]), "ranking: chose plan 1 (score"),
        (lambda d: d["plans"][1].update(id=1), "plans[1].id: plan id 1 appears twice"),
        (lambda d: d["reasons"].update({"7": "gone"}), "ranking: explained plan 7, which was not evaluated"),
        (lambda d: d["world"]["movable"][0]["shape"].update(size_x=1e300), "world: box_a: size 1e+300 m"),
        (lambda d: d["world"]["bounds"].update(x_min=-1e308, x_max=1e308), "world: workspace: is inf m across"),
    ],
    ids=["best-against-scores", "duplicate-id", "reasons-for-no-plan", "size-1e300", "bounds-1e308"],
)
def test_a_report_that_contradicts_itself_is_named(
    physplan_cli: Any, tmp_path: Path, base_report: dict[str, Any], change: Any, message: str
) -> None:
    data = copy.deepcopy(base_report)
    change(data)
    path = tmp_path / "report.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    result = physplan_cli("show-report", str(path), "--plot", str(tmp_path / "r.png"))
    assert result.exit_code == 2
    assert result.stderr.startswith(f"physplan: error: {path}: {message}"), result.stderr
    assert not (tmp_path / "r.png").exists()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (DEEP, "nested deeper than 64 levels"),
        ('{"schema_version": ' + "9" * 5000 + "}", "an integer of 5000 digits (at most 20)"),
        ('{"schema_version": NaN}', "NaN is not a JSON number"),
    ],
    ids=["nested-100000", "5000-digits", "nan"],
)
def test_json_beyond_its_bounds_is_one_line(physplan_cli: Any, tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "report.json"
    path.write_text(text, encoding="utf-8")
    result = physplan_cli("show-report", str(path))
    assert result.exit_code == 2
    assert result.stderr == f"physplan: error: {path}: {message}\n"


# --- study journals ---------------------------------------------------------------------------

STUDY = ("study", "two-rooms", "--seeds", "1", "--budget", "300", "--max-plans", "1", "-q", "--no-plots")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished one-run study folder."""
    from click.testing import CliRunner
    from physplan.cli import cli

    out = tmp_path_factory.mktemp("study") / "s"
    result = CliRunner().invoke(cli, [*STUDY, "--out", str(out)], prog_name="physplan")
    assert result.exit_code in (0, 1), result.stderr
    return out


def _strict(text: str) -> Any:
    def refuse(name: str) -> Any:
        raise AssertionError(f"{name} in strict JSON")

    return json.loads(text, parse_constant=refuse)


@SETTINGS
@given(data=st.data())
def test_a_mangled_run_record_is_one_line_naming_the_line(
    physplan_cli: Any, tmp_path: Path, recorded: Path, data: st.DataObject
) -> None:
    out = tmp_path / "s"
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(recorded, out)
    record = json.loads((out / "runs.jsonl").read_text(encoding="utf-8"))
    choice = data.draw(st.sampled_from(["rankings", "report", "any"]))
    if choice == "rankings":
        line = json.dumps({**record, "rankings": data.draw(st.sampled_from(ODD))})
    elif choice == "report":
        line = json.dumps({**record, "report": data.draw(st.sampled_from(ODD))})
    else:
        line = data.draw(mangled(record))
    (out / "runs.jsonl").write_text(line + "\n", encoding="utf-8")
    result = physplan_cli(*STUDY, "--out", str(out))
    assert "Traceback" not in result.stdout + result.stderr
    if result.exit_code == 2:
        assert result.stderr.startswith(f"physplan: error: {out / 'runs.jsonl'}: line 1 is not a study run record ("), (
            result.stderr
        )
        assert len(result.stderr.strip().splitlines()) == 1
        assert (out / "runs.jsonl").read_text(encoding="utf-8") == line + "\n"
    else:
        assert result.exit_code in (0, 1), result.stderr
        _strict((out / "summary.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda r: r.pop("rankings"), "rankings: Field required"),
        (lambda r: r.update(rankings=None), "rankings: Input should be a valid list"),
        (lambda r: r.update(report="a string"), "report: Input should be a valid dictionary"),
        (lambda r: r.update(report=None, error=None), "no report and no error"),
    ],
    ids=["no-rankings", "rankings-null", "report-a-string", "neither"],
)
def test_run_records_of_the_wrong_shape_are_named(
    physplan_cli: Any, tmp_path: Path, recorded: Path, change: Any, message: str
) -> None:
    out = tmp_path / "s"
    shutil.copytree(recorded, out)
    record = json.loads((out / "runs.jsonl").read_text(encoding="utf-8"))
    change(record)
    text = json.dumps(record) + "\n"
    (out / "runs.jsonl").write_text(text, encoding="utf-8")
    result = physplan_cli(*STUDY, "--out", str(out))
    assert result.exit_code == 2
    assert f"runs.jsonl: line 1 is not a study run record ({message})" in result.stderr
    assert (out / "runs.jsonl").read_text(encoding="utf-8") == text


# --- study files and options -------------------------------------------------------------------

TOML_VALUES = st.sampled_from(
    ["1.5", "true", "-3", "0", "99999999999999999999999", '""', '"1-3"', '"x"', "[1.5]", "[true]", "[[1]]", "{a = 1}",
     "[]", '"1-0"', '"1,1"', "1e400", "nan", "inf", '"mass=200%"', "[" * 300 + "]" * 300, '"[/]\\u001b"']
)  # fmt: skip
KEYS = ["seeds", "physics", "motion", "cost", "mu", "set", "perturb", "samples", "perturb_seed", "budget",
        "horizon", "extra_levels", "max_plans", "options", "workers", "executor", "planner", "address", "out"]  # fmt: skip


@settings(max_examples=60, derandomize=True, database=None, deadline=None)
@given(key=st.sampled_from(KEYS), value=TOML_VALUES)
def test_a_study_file_value_of_any_type_is_a_physplan_error(tmp_path_factory: Any, key: str, value: str) -> None:
    path = tmp_path_factory.mktemp("toml") / "study.toml"
    body = f"{key} = {value}" if key not in ("set", "options") else f'[{key}]\n"box_c.mass" = {value}'
    path.write_text(f'scenarios = ["two-rooms"]\n{body}\n', encoding="utf-8")
    message = ""
    try:
        settings_ = read_study_file(path)
        settings_.pop("out", None)
        study_from(settings_, origin=str(path))
    except PhysplanError as exc:  # anything else fails the test
        message = str(exc)
    assert not message or message.startswith(f"{path}: "), message
    assert "\n" not in message


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("seeds = 1.5", "key 'seeds': expected seeds like 1-20, [1, 2] or 4, got 1.5"),
        ("seeds = true", "key 'seeds': expected seeds like 1-20, [1, 2] or 4, got True"),
        ("seeds = " + "[" * 5000 + "]" * 5000, "not a TOML study file: its tables or arrays nest too deep"),
    ],
    ids=["seeds-1.5", "seeds-true", "nested"],
)
def test_study_file_values_the_issue_names(physplan_cli: Any, tmp_path: Path, body: str, message: str) -> None:
    path = tmp_path / "study.toml"
    path.write_text(f'scenarios = ["two-rooms"]\nout = "s"\n{body}\n', encoding="utf-8")
    result = physplan_cli("study", "-f", str(path), "-q")
    assert result.exit_code == 2
    assert result.stderr.strip() == f"physplan: error: {path}: {message}"


def test_study_options_the_issue_names(
    physplan_cli: Any, tmp_path: Path, recorded: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    for args, message in (
        (("--physics", ""), "Invalid value for '--physics': no names given"),
        (("--out", ""), "the study folder name is empty; give --out DIR"),
    ):
        result = physplan_cli("study", "two-rooms", "--out", "s", *args, "-q")
        assert result.exit_code == 2
        assert message in result.stderr
    assert list(tmp_path.iterdir()) == []  # '--out ""' is not the current folder
    result = physplan_cli(*STUDY, "--out", str(recorded), "--executor", "nope")  # every run recorded already
    assert result.exit_code == 2
    assert "unknown executor 'nope'" in result.stderr
