"""physplan.run's structure: prefix sharing, skipping after a failure, workers, the report.

These tests run the pipeline over small throw-away components registered in a
plugin sandbox (a fixed-plan task planner and a kinematic motion planner that
drives the robot straight to the target region's centre), so they check the
core alone. The bundled components are exercised end to end in
``test_run_end_to_end.py``.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterator
from types import SimpleNamespace
from typing import Any

import physplan
import pytest
from physplan.errors import ComponentNotFound, PlanningError, ScenarioError
from physplan.models import (
    ActionOutcome,
    ActionSchema,
    ActionStatus,
    Application,
    Atom,
    Bounds,
    Box,
    Disc,
    Domain,
    GroundAction,
    MotionRequest,
    Parameter,
    Path,
    PlanLimits,
    PlanStatus,
    Pose2D,
    Predicate,
    Problem,
    Region,
    RegionKind,
    Robot,
    RoleBinding,
    Scenario,
    StepLog,
    TaskPlan,
    TypedObject,
    World,
)
from physplan.physics.playout import PrefixTree, ProgressEvent, action_seed

PLANS = (
    "(move robot a p1) (move robot goal p2)",
    "(move robot a p1) (move robot b p3) (move robot goal p4)",
    "(move robot blocked p5) (move robot goal p6)",
)

SOLVES: list[tuple[str, int]] = []
"""(action, seed) of every solve in this process, to count simulations."""


def _plan(text: str) -> TaskPlan:
    actions = [GroundAction.parse("(" + part.strip("() ") + ")") for part in text.split(")") if part.strip()]
    return TaskPlan(steps=tuple((a,) for a in actions))


def _scenario(plans: tuple[str, ...] = PLANS) -> Scenario:
    regions = {
        "start": (0.0, 0.0),
        "a": (1.0, 0.0),
        "b": (1.0, 1.0),
        "blocked": (0.0, 2.0),
        "goal": (2.0, 2.0),
        "broken": (2.0, 0.0),
    }
    world = World(
        bounds=Bounds(x_min=-1, x_max=3, y_min=-1, y_max=3),
        robot=Robot(name="robot", shape=Disc(radius=0.1), pose=Pose2D(x=0, y=0), mass=1.0, max_force=10.0),
        regions=tuple(
            Region(name=n, kinds=(RegionKind.GOAL,), shape=Box(size_x=0.4, size_y=0.4), pose=Pose2D(x=x, y=y))
            for n, (x, y) in regions.items()
        ),
        paths=tuple(Path(name=f"p{i}", source="start", target="goal") for i in range(1, 7)),
    )
    move = ActionSchema(
        name="move",
        parameters=(Parameter(name="?r"), Parameter(name="?g"), Parameter(name="?p")),
        add=(Atom(predicate="at", args=("?r", "?g")),),
        kind="move",
        roles=(
            RoleBinding(role="robot", parameter="?r"),
            RoleBinding(role="target", parameter="?g"),
            RoleBinding(role="path", parameter="?p"),
        ),
    )
    names = ["robot", *regions, *(p.name for p in world.paths)]
    return Scenario(
        id="toy",
        source="toy.ttl",
        knowledge="toy",
        world=world,
        domain=Domain(name="toy", predicates=(Predicate(name="at", types=("object", "object")),), actions=(move,)),
        problem=Problem(
            name=_register_plans(plans),
            domain="toy",
            objects=tuple(TypedObject(name=n) for n in names),
            goal=((Atom(predicate="at", args=("robot", "goal")),),),
        ),
    )


class ToySource:
    """Reads ``*.toy`` files: a JSON list of plan texts for the toy world (test only)."""

    def can_load(self, path: Any) -> bool:
        return str(path).endswith(".toy")

    def load(self, path: Any) -> Scenario:
        from pathlib import Path

        plans = tuple(json.loads(Path(path).read_text()))
        return _scenario(plans).model_copy(update={"source": str(path), "id": Path(path).stem})

    def validate(self, path: Any) -> list[str]:
        return []


class FixedPlanner:
    """Returns the plans written in the scenario's description (test only)."""

    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> Any:
        texts = _PLANS_BY_PROBLEM[problem.name]
        plans = sorted((_plan(t) for t in texts), key=TaskPlan.sort_key)
        if limits.max_plans is not None:
            plans = plans[: limits.max_plans]
        return _Stream(plans)


class _Stream:
    horizon = 3

    def __init__(self, plans: list[TaskPlan]) -> None:
        self._plans = plans
        self.status = PlanStatus.SOLVED if plans else PlanStatus.UNSOLVABLE

    def __iter__(self) -> Iterator[TaskPlan]:
        return iter(self._plans)


_PLANS_BY_PROBLEM: dict[str, tuple[str, ...]] = {}
"""The fixed planner's plans, keyed by the toy problem's name."""


def _register_plans(plans: tuple[str, ...]) -> str:
    name = f"toy-{len(_PLANS_BY_PROBLEM)}"
    _PLANS_BY_PROBLEM[name] = plans
    return name


class PointPropagator:
    """A frictionless point robot under a constant force; no boxes (test only)."""

    def reset(self, world: World) -> None:
        self.world = world
        self.state = list(world.initial_state())

    def get_state(self) -> Any:
        return list(self.state)

    def set_state(self, state: Any) -> None:
        self.state = [float(v) for v in state]

    def step(self, control: Any, duration: float) -> StepLog:
        m = self.world.robot.mass
        x, y, vx, vy = self.state[:4]
        ax, ay = control[0] / m, control[1] / m
        nx, ny = x + vx * duration + 0.5 * ax * duration**2, y + vy * duration + 0.5 * ay * duration**2
        self.state[:4] = [nx, ny, vx + ax * duration, vy + ay * duration]
        return StepLog(robot_distance=math.hypot(nx - x, ny - y), displacements=(), impulses=())

    def sliding_force(self, name: str) -> float:
        return 0.0

    def freeze(self, names: Any) -> None:
        return None


class StraightPlanner:
    """Accelerate toward the target's centre for 1 s, then stop there (test only).

    The force magnitude depends on the request's seed, so costs reveal which
    seed an action was planned with. Targets called ``blocked`` have no path.
    """

    def solve(self, request: MotionRequest, problem: Any, propagator: PointPropagator) -> ActionOutcome:
        SOLVES.append((str(request.action), request.seed))
        target = request.world.region(request.role("target") or "")
        if target.name == "broken":
            raise PlanningError(f"{request.action}: the toy planner cannot take this request")
        if target.name == "blocked":
            return ActionOutcome(
                action=request.action,
                kind=request.kind,
                status=ActionStatus.NO_PATH,
                end_state=request.state,
                message="the corridor is walled off",
            )
        propagator.set_state(request.state)
        x, y = request.state[0], request.state[1]
        dx, dy = target.pose.x - x, target.pose.y - y
        # x = ½·a·t² with t = 1 s: the force that gets there; scaled by a seed-dependent factor for the log.
        scale = 1.0 + (request.seed % 7) / 10.0
        force = (2.0 * dx * scale, 2.0 * dy * scale)
        log = propagator.step(force, 1.0)
        end = list(request.state)
        end[0], end[1], end[2], end[3] = target.pose.x, target.pose.y, 0.0, 0.0
        return ActionOutcome(
            action=request.action,
            kind=request.kind,
            status=ActionStatus.SOLVED,
            applications=(Application(force=force, duration=1.0, robot_distance=log.robot_distance, displacements=()),),
            end_state=tuple(end),
            propagations=1,
        )


@pytest.fixture
def toy(plugin_sandbox: Any) -> Any:
    """A sandbox with the toy planner, propagator and motion planner plus the bundled cost model."""
    from physplan import hookimpl
    from physplan_local import physplan_register_executors
    from physplan_papercost import physplan_register_cost_models
    from physplan_pushing import physplan_register_action_kinds

    class Toy:
        @hookimpl
        def physplan_register_knowledge_sources(self, registry: Any) -> None:
            registry.add("toy", ToySource, suffixes={".toy"})

        @hookimpl
        def physplan_register_task_planners(self, registry: Any) -> None:
            registry.add("fixed", FixedPlanner, capabilities={"all-plans", "typing", "disjunctive-goals"})

        @hookimpl
        def physplan_register_propagators(self, registry: Any) -> None:
            registry.add("point", PointPropagator, capabilities={"planar"})

        @hookimpl
        def physplan_register_motion_planners(self, registry: Any) -> None:
            registry.add("straight", StraightPlanner, kinds={"move"})

    sandbox = plugin_sandbox(entry_points=False)
    sandbox.register(Toy(), "toy")
    sandbox.register(SimpleNamespace(physplan_register_cost_models=physplan_register_cost_models), "papercost")
    sandbox.register(SimpleNamespace(physplan_register_action_kinds=physplan_register_action_kinds), "pushing")
    sandbox.register(SimpleNamespace(physplan_register_executors=physplan_register_executors), "local")
    SOLVES.clear()
    return sandbox


def _run(scenario: Scenario | None = None, **options: Any) -> physplan.Report:
    scenario = scenario or _scenario()
    options = {"planner": "fixed", "physics": "point", "motion": "straight", "cost": "paper", **options}
    return physplan.run(scenario, **options)


def test_prefix_tree_shares_prefixes() -> None:
    tree = PrefixTree([_plan(t) for t in PLANS])
    assert len(tree) == 6  # 2 + 3 + 2 actions, one shared
    assert len(tree.roots) == 2
    assert tree.path(tree.leaves[0])[0] == tree.path(tree.leaves[1])[0]
    assert [tree.nodes[i].position for i in tree.path(tree.leaves[1])] == [0, 1, 2]
    assert tree.nodes[tree.roots[0]].height == 3


def test_action_seed_is_a_function_of_seed_and_position() -> None:
    assert action_seed(1, 0) == action_seed(1, 0)
    seeds = {action_seed(s, p) for s in range(1, 6) for p in range(6)}
    assert len(seeds) == 30
    assert all(1 <= s < 2**31 - 1 for s in seeds)


def test_each_distinct_prefix_is_simulated_once(toy: Any) -> None:
    report = _run()
    # 6 distinct prefixes; the blocked move fails, so the action after it is skipped, not solved.
    assert len(SOLVES) == 5
    assert [a for a, _ in SOLVES].count("(move robot a p1)") == 1
    for action, seed in SOLVES:
        position = 0 if action in {"(move robot a p1)", "(move robot blocked p5)"} else None
        if position is not None:
            assert seed == action_seed(1, position)
    assert len(report.evaluations) == 3


def test_failed_action_makes_the_plan_infeasible_and_skips_the_rest(toy: Any) -> None:
    report = _run()
    by_text = {str(ev.plan): ev for ev in report.evaluations}
    blocked = by_text["(move robot blocked p5) (move robot goal p6)"]
    assert not blocked.feasible
    assert [o.status for o in blocked.outcomes] == [ActionStatus.NO_PATH, ActionStatus.SKIPPED]
    assert [c.as_dict() for c in blocked.costs] == [{"move": None}, {"move": None}]
    assert blocked.score is None
    assert report.ranking.score(blocked.plan_id) is None
    assert report.ranking.order[-1] == blocked.plan_id
    why = dict(report.ranking.reasons)[blocked.plan_id]
    assert "no-path" in why
    assert "walled off" in why
    assert "skipped" in why


def test_shared_prefix_gives_both_plans_the_same_outcome(toy: Any) -> None:
    report = _run()
    first, second = (ev for ev in report.evaluations if str(ev.plan.actions[0]) == "(move robot a p1)")
    assert str(first.plan.actions[0]) == str(second.plan.actions[0]) == "(move robot a p1)"
    assert first.outcomes[0] == second.outcomes[0]
    # Its end state is where the next action starts.
    assert second.outcomes[0].end_state[:2] == (1.0, 0.0)


def test_report_layout(toy: Any) -> None:
    report = _run()
    data = json.loads(report.to_json())
    assert set(data) == {
        "schema_version",
        "scenario",
        "scenario_sha256",
        "seed",
        "budget",
        "world",
        "scores",
        "provenance",
        "options",
        "components",
        "cost",
        "horizon",
        "plans",
        "best",
        "order",
        "reasons",
        "message",
        "execution",
        "timings",
        "search",
    }
    assert set(data["components"]) == {"knowledge", "planner", "physics", "motion", "cost"}
    assert data["components"]["physics"]["name"] == "point"
    assert set(data["components"]["cost"]) == {"name", "plugin", "distribution", "version", "options"}
    assert data["components"]["cost"]["options"] == {"mu": 0.5, "push_force": "contact", "normaliser": "max"}
    assert [c["name"] for c in data["cost"]["components"]] == ["move", "push"]
    assert data["cost"]["score"]["symbol"] == "α"
    plan = data["plans"][0]
    assert set(plan) == {"id", "goal", "steps", "actions", "costs", "feasible", "score", "floor", "pruned"}
    assert set(plan["actions"][0]) >= {"action", "kind", "status", "costs", "applications", "end_state"}
    assert data["best"] == report.ranking.best
    # Plans are listed by (length, actions): the blocked one is plan 2.
    assert data["best"] in {1, 3}
    blocked = next(p for p in data["plans"] if not p["feasible"])
    assert blocked["score"] is None
    assert blocked["costs"]["move"] is None
    assert [a["status"] for a in blocked["actions"]] == ["no-path", "skipped"]
    assert set(data["timings"]) == {
        "setup",
        "knowledge",
        "task planning",
        "motion planning",
        "physics",
        "costs",
        "total",
    }


def test_seed_changes_the_outcome_and_is_reproducible(toy: Any) -> None:
    one = _run(seed=1).reproducible_dict()
    again = _run(seed=1).reproducible_dict()
    other = _run(seed=2).reproducible_dict()
    assert one == again
    assert one["plans"] != other["plans"]


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the sandbox's plugins reach workers by fork only")
def test_two_workers_give_byte_identical_json(toy: Any) -> None:
    def without_timings(report: physplan.Report) -> str:
        assert report.to_dict()["execution"]["workers"] == report.options.workers
        return json.dumps(report.reproducible_dict(), sort_keys=True)

    assert without_timings(_run(workers=1)) == without_timings(_run(workers=2))


def test_progress_reports_every_action(toy: Any) -> None:
    seen: list[ProgressEvent] = []
    _run(progress=seen.append)
    settled = [e for e in seen if e.finished is not None]
    assert [e.done for e in settled] == [1, 2, 3, 4, 5, 6]
    assert {e.total for e in settled} == {6}
    assert [e.stage for e in seen if e.done == 0 and not e.running] == [
        "setup",
        "knowledge",
        "task planning",
        "motion planning",
        "costs",
    ]
    # Before an action is simulated, the display is told which one runs.
    assert any(e.running == ("(move robot a p1)",) and e.finished is None for e in seen)


def test_max_plans_limits_the_evaluation(toy: Any) -> None:
    report = _run(max_plans=1)
    assert len(report.evaluations) == 1
    assert report.ranking.best == 1


@pytest.mark.parametrize("mu", [-0.5, 1.01])
def test_mu_outside_unit_interval(toy: Any, mu: float) -> None:
    with pytest.raises(PlanningError, match="option mu: Input should be"):
        _run(mu=mu)


def test_unknown_component_lists_installed(toy: Any) -> None:
    with pytest.raises(ComponentNotFound, match="unknown propagator 'ode'; installed: point"):
        _run(physics="ode")


def test_no_plan_gives_a_report_without_plans(toy: Any) -> None:
    report = _run(_scenario(plans=()))
    assert report.evaluations == ()
    assert report.ranking.best is None
    assert not report.feasible
    assert report.message == "no task plan reaches the goal within 3 levels"


def test_task_level_scenario_is_an_error(toy: Any) -> None:
    with pytest.raises(ScenarioError, match="no physical world"):
        _run(_scenario().model_copy(update={"world": None}))


# --- the CLI over the toy components ------------------------------------------------


@pytest.fixture
def toy_file(toy: Any, tmp_path: Any) -> Any:
    path = tmp_path / "world.toy"
    path.write_text(json.dumps(list(PLANS)))
    return path


def _cli_args(path: Any, *extra: str) -> list[str]:
    return ["run", str(path), "--planner", "fixed", "--physics", "point", "--motion", "straight", *extra]


def test_cli_prints_tables_verdict_and_reasons(physplan_cli: Any, toy_file: Any) -> None:
    result = physplan_cli(*_cli_args(toy_file, "--quiet"))
    assert result.exit_code == 0, result.stderr
    out = result.stdout
    report = _run()
    best = report.ranking.best
    assert f"plan {best} (chosen)" in out
    assert f"chosen: plan {best} (α = {report.ranking.score(best):.5f}, μ = 0.5, seed 1)" in out
    for plan_id, why in report.ranking.reasons:
        assert f"plan {plan_id}: {why}" in out
    assert out.count("task-feasibility α") == 3
    assert "∞" in out  # the blocked plan's costs
    assert "infeasible" in out
    assert result.stderr == ""  # --quiet: no progress at all


def test_cli_logs_progress_lines_off_a_terminal(physplan_cli: Any, toy_file: Any) -> None:
    result = physplan_cli(*_cli_args(toy_file))
    assert result.exit_code == 0, result.stderr
    lines = result.stderr.splitlines()
    assert lines[0].startswith("physplan: setup")
    assert any(line.startswith("physplan: 1/6 (move robot") and "solved" in line for line in lines)
    assert any(line.startswith("physplan: 6/6 ") for line in lines)


def test_cli_json_to_file_and_stdout(physplan_cli: Any, toy_file: Any, tmp_path: Any) -> None:
    target = tmp_path / "report.json"
    assert physplan_cli(*_cli_args(toy_file, "--json", str(target), "--seed", "3")).exit_code == 0
    to_stdout = physplan_cli(*_cli_args(toy_file, "--json", "-", "--seed", "3"))
    assert to_stdout.exit_code == 0
    from_file, printed = json.loads(target.read_text()), json.loads(to_stdout.stdout)
    for data in (from_file, printed):
        for key in physplan.models.report.NOT_REPRODUCIBLE:
            data.pop(key)
    assert from_file == printed
    assert from_file["scenario"] == "world"
    assert from_file["seed"] == 3


def test_cli_plot_svg(physplan_cli: Any, toy_file: Any, tmp_path: Any) -> None:
    target = tmp_path / "runs.svg"
    result = physplan_cli(*_cli_args(toy_file, "--plot", str(target)))
    assert result.exit_code == 0, result.stderr
    assert "<svg" in target.read_text()
    assert f"plot written to {target}" in result.stdout


def test_cli_no_plan_exits_1_and_still_writes_the_report(physplan_cli: Any, toy: Any, tmp_path: Any) -> None:
    path = tmp_path / "empty.toy"
    path.write_text("[]")
    target = tmp_path / "report.json"
    result = physplan_cli(*_cli_args(path, "--quiet", "--json", str(target)))
    assert result.exit_code == 1
    assert result.stderr == ""
    assert "no feasible plan (μ = 0.5, seed 1): no task plan reaches the goal within 3 levels" in result.stdout
    assert json.loads(target.read_text())["plans"] == []


@pytest.mark.parametrize("workers", [1, 2])
def test_a_component_error_in_a_worker_reaches_the_caller(toy: Any, workers: int) -> None:
    plans = ("(move robot a p1) (move robot goal p2)", "(move robot broken p1) (move robot goal p2)")
    with pytest.raises(PlanningError, match=r"\(move robot broken p1\): the toy planner cannot take this request"):
        _run(_scenario(plans), workers=workers)
