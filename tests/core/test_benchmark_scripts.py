"""The benchmark scripts keep working as the core changes (a smoke run of each script's measuring code).

The scripts in ``benchmarks/`` print figures for the docs and the closing notes and are
not run in CI as a whole; these tests run their measuring functions on the smallest
input, so an API change that breaks a script fails here, not months later.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"


def _script(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"benchmark_{name}", BENCHMARKS / f"{name}.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("physics", ["pymunk", "pybullet"])
def test_the_sensitivity_push_measures_the_friction_work(physics: str) -> None:
    sensitivity = _script("sensitivity")
    samples = sensitivity.measure_push(physics, 4.0, 0.3, [1])
    assert samples.failed == 0
    (work,), (distance,) = samples.work, samples.distance
    friction_work = 0.3 * 4.0 * 9.81 * distance
    assert work == pytest.approx(friction_work, rel=0.15)
    assert samples.contact[0] > 0


def test_the_plans_benchmark_compares_the_same_multisets_as_same() -> None:
    plans = _script("plans")
    ipc = BENCHMARKS / "ipc" / "gripper"
    mine = plans.Run(seconds=1.0, plans=[("(a)", "(b)")], count=1)
    theirs = plans.Run(seconds=1.0, plans=[("(b)", "(a)")], count=1)
    assert plans.compare(ipc / "domain.pddl", ipc / "prob01.pddl", mine, theirs) == "same"


def test_every_instance_the_plans_benchmark_names_is_in_the_repository() -> None:
    plans = _script("plans")
    for domain, (listed, counted) in plans.INSTANCES.items():
        for name in ("domain.pddl", *listed, *counted):
            assert (plans.IPC / domain / name).is_file(), f"{domain}/{name}"


SAS = """begin_variable
var0
-1
3
Atom lift-at(f0)
Atom lift-at(f1)
Atom lift-at(f2)
end_variable
begin_variable
var1
-1
2
Atom boarded(p0)
NegatedAtom boarded(p0)
end_variable
begin_variable
var2
-1
2
Atom served(p0)
NegatedAtom served(p0)
end_variable
1
begin_mutex_group
2
1 0
2 0
end_mutex_group
"""


def test_the_mutex_group_benchmark_reads_variables_and_groups_and_checks_the_graph() -> None:
    mutex_groups = _script("mutex_groups")
    groups = mutex_groups.parse_groups(SAS)
    assert groups == [["(lift-at f0)", "(lift-at f1)", "(lift-at f2)"], ["(boarded p0)", "(served p0)"]]
    miconic = BENCHMARKS / "ipc" / "miconic"
    domain, problem = miconic / "domain.pddl", miconic / "s1-0.pddl"  # floors f0 f1, p0 from f1

    def check(group: list[str]) -> tuple[int, int, int]:
        pairs, known, missing, _ = mutex_groups.missing_mutexes(domain, problem, [group])
        return pairs, known, missing

    assert check(["(lift-at f0)", "(lift-at f1)"]) == (1, 1, 0)  # one floor at a time: the graph knows
    assert check(["(lift-at f0)", "(boarded p0)"]) == (1, 1, 1)  # both hold once p0 rides down: not mutex
    assert check(["(lift-at f0)", "(lift-at f9)"]) == (1, 0, 0)  # f9 is not a fact of this problem


def test_the_tamp_benchmark_finds_every_problem_it_names(tmp_path: Path) -> None:
    tamp = _script("tamp")
    assert set(tamp.SMALL) <= set(tamp.scene_files(tamp.BUNDLED))
    assert set(tamp.LARGE) <= set(tamp.scene_files(tamp.upstream_layout(tmp_path)))


@pytest.mark.slow
def test_the_tamp_benchmark_prints_a_row_per_problem(capsys: pytest.CaptureFixture[str]) -> None:
    from physplan.pipeline.bench import Problem

    tamp = _script("tamp")
    far = ("panda.x=3", "panda.y=3", "panda.z=0", "panda.yaw=0")  # out of reach: the first pick fails at once
    hanoi3 = Problem(tamp.scene_files(tamp.BUNDLED)["hanoi3"], overrides=far)
    table = tamp.bench([hanoi3], (1,), budget=300, max_plans=1)
    head, row = table.splitlines()
    assert head.split()[:3] == ["problem", "config", "solved"]
    assert row.split()[:2] == ["hanoi3", "rrtconnect+pybullet"]
    printed = capsys.readouterr().out
    assert "hanoi3: arm panda, base at (3.000, 3.000, 0.000) m" in printed
    assert "not solved: plan 1: infeasible: action 1 of 7" in printed
    assert "hanoi3 rrtconnect+pybullet seed 1: " in printed
