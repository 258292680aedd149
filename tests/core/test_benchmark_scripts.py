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
