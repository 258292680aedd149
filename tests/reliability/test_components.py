"""Misbehaving components: each is stopped at the boundary with one line naming it, never believed.

The components here wrap the bundled ones (real pymunk, real KPIECE1, the real
paper cost) and break one thing each: a cost model that raises, returns NaN,
names an undeclared component or ranks a plan that does not exist; a
propagator that raises, returns NaN states, or hangs.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import physplan
import pytest
from physplan import CostSchema, Ranking, hookimpl
from physplan.errors import ComponentError

FAST = {"budget": 400, "max_plans": 1, "seed": 1, "motion": "kpiece1"}  # one short plan, few propagations


class _Paper:
    """The paper's cost model, for the wrappers below to break."""

    def __init__(self) -> None:
        self.inner = physplan.component("cost", "paper").create()
        self.schema: CostSchema = self.inner.schema

    def action_cost(self, outcome: Any) -> dict[str, float]:
        return self.inner.action_cost(outcome)

    def rank(self, evaluations: Sequence[Any]) -> Ranking:
        return self.inner.rank(evaluations)


class RaisingCost(_Paper):
    def action_cost(self, outcome: Any) -> dict[str, float]:
        raise ZeroDivisionError("oops")


class NanCost(_Paper):
    def action_cost(self, outcome: Any) -> dict[str, float]:
        return dict.fromkeys(self.inner.action_cost(outcome), math.nan)


class UndeclaredCost(_Paper):
    def action_cost(self, outcome: Any) -> dict[str, float]:
        return {"fuel": 1.0}


class WrongBest(_Paper):
    def rank(self, evaluations: Sequence[Any]) -> Ranking:
        ranking = self.inner.rank(evaluations)
        return ranking.model_copy(update={"best": 99})


class NotARanking(_Paper):
    def rank(self, evaluations: Sequence[Any]) -> Any:
        return {"best": 1}


class _Pymunk:
    """The pymunk propagator, for the wrappers below to break."""

    def __init__(self) -> None:
        self.inner = physplan.component("propagator", "pymunk").create()
        self.steps = 0

    def reset(self, world: Any) -> None:
        self.inner.reset(world)

    def get_state(self) -> Any:
        return self.inner.get_state()

    def set_state(self, state: Any) -> None:
        self.inner.set_state(state)

    def step(self, control: Any, duration: float) -> Any:
        self.steps += 1
        return self.inner.step(control, duration)

    def sliding_force(self, name: str) -> float:
        return self.inner.sliding_force(name)

    def freeze(self, names: Any) -> None:
        self.inner.freeze(names)


class RaisingPhysics(_Pymunk):
    def step(self, control: Any, duration: float) -> Any:
        if self.steps > 20:
            raise FloatingPointError("the engine blew up")
        return super().step(control, duration)


class NanPhysics(_Pymunk):
    def get_state(self) -> Any:
        state = self.inner.get_state()
        state[0] = math.nan
        return state


class SleepyPhysics(_Pymunk):
    def step(self, control: Any, duration: float) -> Any:
        time.sleep(30)
        return super().step(control, duration)


class Misbehaving:
    @hookimpl
    def physplan_register_cost_models(self, registry: Any) -> None:
        for name, factory in (
            ("raising", RaisingCost),
            ("nan", NanCost),
            ("undeclared", UndeclaredCost),
            ("wrong-best", WrongBest),
            ("not-a-ranking", NotARanking),
        ):
            registry.add(name, factory)

    @hookimpl
    def physplan_register_propagators(self, registry: Any) -> None:
        for name, factory in (("raising", RaisingPhysics), ("nan", NanPhysics), ("sleepy", SleepyPhysics)):
            registry.add(name, factory, capabilities={"planar", "freeze"})


@pytest.fixture
def misbehaving(plugin_sandbox: Any) -> Any:
    sandbox = plugin_sandbox(entry_points=True)
    sandbox.register(Misbehaving(), "misbehaving")
    return sandbox


@pytest.mark.parametrize(
    ("cost", "message"),
    [
        (
            "raising",
            "cost 'raising' (plugin 'misbehaving') raised pricing (move robot m_c p3): ZeroDivisionError: oops",
        ),
        ("nan", "cost 'nan' (plugin 'misbehaving') priced (move robot m_c p3) move as NaN"),
        ("undeclared", "priced (move robot m_c p3) in 'fuel', which it does not declare (move, push)"),
        ("wrong-best", "cost 'wrong-best' (plugin 'misbehaving') chose plan 99, which was not evaluated (plans [1])"),
        ("not-a-ranking", "ranked the plans with a dict, not a Ranking"),
    ],
)
def test_a_cost_model_is_checked_at_the_boundary(misbehaving: Any, physplan_cli: Any, cost: str, message: str) -> None:
    with pytest.raises(ComponentError) as caught:
        physplan.run("two-rooms", cost=cost, **FAST)
    assert message in str(caught.value)
    result = physplan_cli("run", "two-rooms", "--cost", cost, "--budget", "400", "--max-plans", "1", "--quiet")
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines() == [f"physplan: error: {caught.value}"]


def test_an_exception_inside_the_propagator_names_the_propagator(misbehaving: Any) -> None:
    with pytest.raises(ComponentError, match=r"propagator 'raising' \(plugin 'misbehaving'\) raised while 'kpiece1'"):
        physplan.run("two-rooms", physics="raising", **FAST)


def test_non_finite_states_point_at_the_propagator(misbehaving: Any) -> None:
    report = physplan.run("two-rooms", physics="nan", **FAST)
    outcome = report.evaluations[0].outcomes[0]
    assert outcome.status.value == "no-path"
    assert "the propagator returned a non-finite state in 400 of 400 propagations" in outcome.message
    assert "(first: entry 0 (robot 'robot') = nan)" in outcome.message


def test_a_hanging_propagator_is_stopped_by_the_guard_with_workers(misbehaving: Any) -> None:
    began = time.monotonic()
    with pytest.raises(ComponentError, match=r"did not finish within 2 s \(the per-action guard; --action-timeout\)"):
        physplan.run("two-rooms", physics="sleepy", workers=2, action_timeout=2.0, **FAST)
    assert time.monotonic() - began < 20


def test_a_hanging_propagator_is_stopped_by_the_guard_in_process(misbehaving: Any) -> None:
    began = time.monotonic()
    with pytest.raises(ComponentError, match=r"did not finish within 1 s"):
        physplan.run("two-rooms", physics="sleepy", action_timeout=1.0, **FAST)
    assert time.monotonic() - began < 20


class _BrokenSource:
    def can_load(self, path: Any) -> bool:
        return str(path).endswith(".broken")

    def load(self, path: Any, overrides: Any = ()) -> Any:
        raise RuntimeError("the reader has a bug")

    def validate(self, path: Any, overrides: Any = ()) -> list[str]:
        return []


def test_an_unexpected_exception_is_one_line_with_exit_3_and_debug_shows_it(
    plugin_sandbox: Any, physplan_cli: Any, tmp_path: Any
) -> None:
    sandbox = plugin_sandbox(entry_points=True)

    class Plugin:
        @hookimpl
        def physplan_register_knowledge_sources(self, registry: Any) -> None:
            registry.add("broken", _BrokenSource, suffixes={".broken"})

    sandbox.register(Plugin(), "broken")
    world = tmp_path / "world.broken"
    world.write_text("x")
    result = physplan_cli("show", str(world))
    assert result.exit_code == 3
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("physplan: internal error: RuntimeError: the reader has a bug (in ")
    assert "run 'physplan --debug ...' for the traceback" in lines[0]
    debug = physplan_cli("--debug", "show", str(world))
    assert debug.exit_code == 3
    assert "Traceback (most recent call last)" in debug.stderr
    assert "raise RuntimeError" in debug.stderr
