"""benchmarks/costs.py keeps working (a smoke run of its measuring code on one seed, no timing asserted)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import physplan

SCRIPT = Path(__file__).resolve().parents[3] / "benchmarks" / "costs.py"


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("benchmark_costs", SCRIPT)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_the_costs_benchmark_measures_a_tracked_run() -> None:
    costs = _script()
    run = costs.measure(physplan.load_scenario("two-rooms"), "pymunk", "track", 1)
    assert run.best == 2
    assert run.shaped
    assert run.fallbacks == 0
    assert set(run.totals) == {1, 2}
    assert {push.object for push in run.pushes} == {"box_a", "box_b", "box_c"}
    for push in run.pushes:
        assert abs(push.work - push.friction_work) <= 0.06 * push.friction_work
    costs.print_costs([run])
    costs.print_pushes([run])


def test_the_costs_benchmark_measures_pick_or_push() -> None:
    costs = _script()
    light = costs.measure_pick_or_push("pymunk", 1.0, 1)
    assert light.chosen == "pick"
    assert light.fallbacks == 0
    assert set(light.plans) == {"pick", "push"}
    heavy = costs.measure_pick_or_push("pymunk", 8.0, 1)
    assert heavy.chosen == "push"
    assert heavy.plans["pick"][3].startswith("slipped")
    costs.print_pick_or_push([light, heavy])
    able = costs._grasping(["pymunk", "pybullet"])
    assert "pymunk" in able
    assert all("grasp" in physplan.component("propagator", name).capabilities for name in able)
