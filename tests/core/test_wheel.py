"""A plain wheel built from the repo carries the bundled data and works outside the checkout."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir", str(out), str(ROOT)],
        check=True,
        capture_output=True,
    )
    (found,) = out.glob("physplan-*.whl")
    return found


def test_wheel_contains_every_package_and_data_file(wheel: Path) -> None:
    names = set(zipfile.ZipFile(wheel).namelist())
    for pattern, prefix in (
        ("scenarios/*.ttl", "physplan/scenarios/"),
        ("ontologies/*.ttl", "physplan_owl/ontologies/"),
    ):
        for data in ROOT.glob(pattern):
            assert prefix + data.name in names
    for package in (ROOT / "plugins").iterdir():
        if (package / "__init__.py").exists():
            assert f"{package.name}/__init__.py" in names
    assert "physplan/py.typed" in names
    assert "physplan/schemas/report.schema.json" in names  # the report's JSON Schema ships with the package
    entry_points = next(n for n in names if n.endswith(".dist-info/entry_points.txt"))
    text = zipfile.ZipFile(wheel).read(entry_points).decode()
    assert "[physplan]" in text
    assert "physplan = physplan.cli:main" in text


def test_installed_wheel_works_outside_the_checkout(wheel: Path, tmp_path: Path) -> None:
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(target), str(wheel)],
        check=True,
        capture_output=True,
    )
    env = {**os.environ, "PYTHONPATH": str(target)}
    code = (
        "import physplan, json; from physplan.models.report import shipped_report_schema as s; "
        "assert s()['title'] == 'physplan report'; "
        "print(json.dumps([physplan.__file__, {k: str(v) for k, v in physplan.bundled_scenarios().items()}]))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert proc.returncode == 0, proc.stderr
    module, scenarios = json.loads(proc.stdout)
    assert module.startswith(str(target))
    assert all(path.startswith(str(target)) for path in scenarios.values())
    assert sorted(scenarios) == sorted(p.stem for p in (ROOT / "scenarios").glob("*.ttl"))
    proc = subprocess.run(
        [sys.executable, "-m", "physplan", "plugins", "--json"], capture_output=True, text=True, cwd=tmp_path, env=env
    )
    assert proc.returncode == 0, proc.stderr
    plugins = {p["name"]: p for p in json.loads(proc.stdout)}
    assert {"owl", "pddl", "graphplan", "ompl", "pymunk", "pybullet", "papercost"} <= set(plugins)
    assert all(not p["errors"] for p in plugins.values())
