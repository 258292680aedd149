"""Fixtures of the TAMP benchmark reader's tests: the bundled problems and the upstream tree."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from physplan_tamp import BenchmarkFiles, TampProblem, bundled_problems, load_tamp_problem

DATA = Path(__file__).parent / "data"
UPSTREAM_EXTRA = DATA / "upstream"
SHARED_WITH_NONMONO = ("arena", "stick_blue", "stick_red", "table")


@pytest.fixture(scope="session")
def bundled() -> dict[str, BenchmarkFiles]:
    return bundled_problems()


@pytest.fixture(scope="session")
def bundled_root(bundled: dict[str, BenchmarkFiles]) -> Path:
    """``physplan.scenarios/tamp`` as installed."""
    return Path(bundled["hanoi3"].xml).parents[2]


@pytest.fixture(scope="session")
def load() -> Callable[[BenchmarkFiles], TampProblem]:
    """``load_tamp_problem`` once per XML file for the whole session (the results are frozen)."""
    loaded: dict[str, TampProblem] = {}

    def read(files: BenchmarkFiles) -> TampProblem:
        if files.xml not in loaded:
            loaded[files.xml] = load_tamp_problem(files.xml, files.problem, files.domain)
        return loaded[files.xml]

    return read


@pytest.fixture(scope="session")
def upstream_tree(tmp_path_factory: pytest.TempPathFactory, bundled_root: Path) -> Path:
    """The upstream ``tmp-benchmark-data`` folder, laid out as upstream has it (problem1..problem4)."""
    root = tmp_path_factory.mktemp("tmp-benchmark-data")
    for problem in ("problem1", "problem2", "problem4"):
        shutil.copytree(bundled_root / problem, root / problem)
    for extra in UPSTREAM_EXTRA.rglob("*"):
        if extra.is_file() and extra.parent != UPSTREAM_EXTRA:
            target = root / extra.relative_to(UPSTREAM_EXTRA)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(extra, target)
    for stem in SHARED_WITH_NONMONO:
        for suffix in (".obj", ".mtl"):
            shutil.copyfile(
                root / "problem4" / "nonmono_meshes" / f"{stem}{suffix}",
                root / "problem3" / "clutter_meshes" / f"{stem}{suffix}",
            )
    return root
