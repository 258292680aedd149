"""A study unrolled into runs: one :class:`RunConfiguration` per point of the cross product, one task per seed.

A :class:`StudyTask` is plain, picklable data (the scenario's name or path
and digest, its overrides, the component names and options, the seed); the
worker function :func:`run_task` builds everything from it inside whatever
process or machine runs it, plays the run out with one worker, and ranks the
same evaluations at every μ of the study (:func:`physplan.reprice`), so μ
never costs a second physics run.

Each task is keyed by a hash of its configuration and seed
(:meth:`RunConfiguration.key`): a study resumed in the same folder skips the
keys already in ``runs.jsonl``. Configurations that differ only by their
perturbation sample share a *group*: the summary pools their seeds and samples.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
import json
import math
import time
from dataclasses import dataclass
from typing import Any

from pydantic import Field

from physplan.errors import PhysplanError, ScenarioError
from physplan.models import FrozenModel, OptionValue, Report, RunOptions, planar
from physplan.pipeline.run import check_action_work, reprice, run_with_scenario
from physplan.plugin.lookup import select
from physplan.plugin.protocols import Closeable
from physplan.plugin.registry import ComponentKind
from physplan.study.config import Study, StudyError
from physplan.study.overrides import (
    is_bundled,
    load_with_overrides,
    merge_overrides,
    perturbations,
    scenario_digest,
)
from physplan.work_limits import work_limit

__all__ = ["RunConfiguration", "StudyPlan", "StudyTask", "digest_of", "plan_study", "run_task"]

_UNGROUPED = frozenset({"sample", "overrides"})


def digest_of(data: Any) -> str:
    """A short, stable hash (16 hex digits of SHA-256) of JSON-able ``data``."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(text.encode("ascii")).hexdigest()[:16]


class RunConfiguration(FrozenModel):
    """Everything a study run depends on but its seed: a point of the study's cross product."""

    scenario: str = Field(description="bundled scenario name, or the scenario file's absolute path")
    scenario_sha256: str = Field(description="SHA-256 of the scenario file (hex)")
    grid: tuple[str, ...] = Field((), description="the --set grid point, as ENTITY.PROPERTY=VALUE overrides")
    perturb: tuple[tuple[str, float], ...] = Field((), description="(property, relative spread) of the perturbation")
    perturb_seed: int | None = Field(None, description="seed of the perturbation draws (None without perturbation)")
    sample: int | None = Field(None, ge=1, description="perturbation sample index (None without perturbation)")
    overrides: tuple[str, ...] = Field((), description="every override applied: the grid point's, then the sample's")
    planner: str = Field(description="task planner")
    physics: str = Field(description="propagator")
    motion: str = Field(description="motion planner")
    cost: str = Field(description="cost model")
    mu: tuple[float, ...] = Field((), description="μ values the run is ranked at (empty: the cost model's default)")
    budget: int | None = Field(None, description="propagations per action (None: the motion request's)")
    horizon: int | None = Field(None, description="task-planning horizon T (None: the planner's rule)")
    extra_levels: int = Field(0, description="levels added to the default horizon")
    max_plans: int | None = Field(None, description="evaluate at most this many plans")
    component_options: tuple[tuple[str, str, OptionValue], ...] = Field((), description="(kind, option, value)")

    def key(self, seed: int) -> str:
        """The key of the run of this configuration with ``seed`` (resume skips keys already recorded).

        ``digest_of({"configuration": ..., "seed": seed})``, with the configuration's JSON made once.
        """
        text = f'{{"configuration":{self._canonical_json},"seed":{json.dumps(seed)}}}'
        return hashlib.sha256(text.encode("ascii")).hexdigest()[:16]

    @functools.cached_property
    def _canonical_json(self) -> str:
        return json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"), ensure_ascii=True)

    def group_fields(self) -> dict[str, Any]:
        """The configuration without its perturbation sample: what the summary pools seeds and samples over."""
        return self.model_dump(mode="json", exclude=set(_UNGROUPED))

    @property
    def group(self) -> str:
        """The hash of :meth:`group_fields`."""
        return digest_of(self.group_fields())

    def options(self, seed: int) -> RunOptions:
        """The options of this configuration's run with ``seed`` (one worker: studies parallelise over runs)."""
        return RunOptions(
            planner=self.planner,
            physics=self.physics,
            motion=self.motion,
            cost=self.cost,
            mu=self.mu[0] if self.mu else None,
            seed=seed,
            budget=self.budget,
            horizon=self.horizon,
            extra_levels=self.extra_levels,
            max_plans=self.max_plans,
            component_options=self.component_options,
            workers=1,
        )


@dataclass(frozen=True)
class StudyTask:
    """One run of a study: picklable data only."""

    configuration: RunConfiguration
    seed: int

    @property
    def key(self) -> str:
        """:meth:`RunConfiguration.key` of this seed."""
        return self.configuration.key(self.seed)


@dataclass(frozen=True)
class StudyPlan:
    """A study's runs in their canonical order (scenario, grid point, physics, motion, cost, sample, seed)."""

    study: Study
    configurations: tuple[RunConfiguration, ...]
    tasks: tuple[StudyTask, ...]


def _resolve(kind: ComponentKind, names: tuple[str, ...], **needs: Any) -> list[str]:
    return [select(kind, name, **needs).name for name in (names or (None,))]


def plan_study(study: Study) -> StudyPlan:
    """Every configuration and task of ``study``, checked before any run.

    Component names and options, scenarios and overrides are all checked here,
    in the calling process, so a typo fails in one line before the first run.

    :raises ComponentNotFound: for an unknown component name.
    :raises ScenarioError: for a scenario that cannot be read or an override that does not apply.
    :raises StudyError: for μ values given to a cost model without a μ.
    :raises WorkLimitError: for more runs than the documented limit (``runs``, :mod:`physplan.work_limits`).
    """
    planner = select("planner", study.planner).name
    select("executor", study.executor)  # even when every run is recorded already: a typo is a typo
    physics = _resolve("propagator", study.physics)
    motion = _resolve("motion", study.motion)
    costs = _resolve("cost", study.cost)
    given = RunOptions(component_options=study.component_options)
    check_action_work(study.budget, given.options_for("propagator"))
    # Build each component once: a bad option fails now, and a forked pool's workers
    # inherit the engines' modules already imported.
    for name in physics:
        probe = select("propagator", name).create(**given.options_for("propagator"))
        if isinstance(probe, Closeable):
            probe.close()
    for name in motion:
        select("motion", name).create(**given.options_for("motion"))
    for name in costs:
        component = select("cost", name)
        if study.mu and "mu" not in {option.name for option in component.options()}:
            raise StudyError(f"{component.label} has no option mu; drop --mu to rank with its own rule")
        component.create(**given.options_for("cost"), **({"mu": study.mu[0]} if study.mu else {}))

    points = math.prod(len(values) for _, values in study.grid)
    samples_per_point = study.samples if study.perturb else 1
    count = len(study.scenarios) * points * samples_per_point * len(physics) * len(motion) * len(costs)
    # Before any configuration is built (each grid point and sample reads the scenario once).
    work_limit("runs").check(
        count * len(study.seeds), f"the study's {count:,} configurations × {len(study.seeds):,} seeds"
    )
    configurations: list[RunConfiguration] = []
    for source in study.scenarios:
        digest = scenario_digest(source)
        where = source if is_bundled(source) else _absolute(source)
        base = load_with_overrides(where)
        if base.world is None:
            raise ScenarioError(
                "has no physical world (task level only); a study needs geometry and masses", source=source
            )
        keys = [key for key, _ in study.grid]
        for values in itertools.product(*(values for _, values in study.grid)):
            point = tuple(f"{key}={value!r}" for key, value in zip(keys, values, strict=True))
            at_point = load_with_overrides(where, point)
            assert at_point.world is not None
            world = planar(at_point.world, f"{where}: perturbed studies") if study.perturb else None
            samples: list[tuple[int | None, tuple[str, ...]]] = [(None, point)]
            if study.perturb:
                samples = []
                for index in range(1, study.samples + 1):
                    assert world is not None
                    drawn = perturbations(world, study.perturb, seed=study.perturb_seed, sample=index)
                    overrides = merge_overrides(point, drawn)
                    load_with_overrides(where, overrides)  # a draw out of a property's range fails now
                    samples.append((index, overrides))
            for physics_name, motion_name, cost_name in itertools.product(physics, motion, costs):
                for sample, overrides in samples:
                    configurations.append(
                        RunConfiguration(
                            scenario=where,
                            scenario_sha256=digest,
                            grid=point,
                            perturb=study.perturb,
                            perturb_seed=study.perturb_seed if study.perturb else None,
                            sample=sample,
                            overrides=overrides,
                            planner=planner,
                            physics=physics_name,
                            motion=motion_name,
                            cost=cost_name,
                            mu=study.mu,
                            budget=study.budget,
                            horizon=study.horizon,
                            extra_levels=study.extra_levels,
                            max_plans=study.max_plans,
                            component_options=study.component_options,
                        )
                    )
    tasks = tuple(StudyTask(configuration, seed) for configuration in configurations for seed in study.seeds)
    return StudyPlan(study=study, configurations=tuple(configurations), tasks=tasks)


def _absolute(source: str) -> str:
    from physplan.knowledge.load import resolve_scenario

    return str(resolve_scenario(source).resolve())


def _ranking(report: Report, mu: float | None) -> dict[str, Any]:
    return {
        "mu": mu,
        "best": report.ranking.best,
        "order": list(report.ranking.order),
        "scores": {str(plan_id): score for plan_id, score in report.ranking.scores},
    }


def run_task(task: StudyTask) -> dict[str, Any]:
    """Play one study run out (in a worker) and rank it at every μ of its configuration.

    :returns: the run's record without its ``execution`` entry: ``key``,
        ``group``, ``configuration``, ``seed``, ``report`` (the report's
        ``to_dict()``), ``rankings`` (one per μ: best, order, scores) and
        ``error`` (``None``, or the one-line message of a
        :class:`~physplan.PhysplanError` the run ended with, its report then
        ``None``), and ``seconds`` (the run's wall time).
    """
    began = time.perf_counter()
    configuration = task.configuration
    record: dict[str, Any] = {
        "key": task.key,
        "group": configuration.group,
        "configuration": configuration.model_dump(mode="json"),
        "seed": task.seed,
        "report": None,
        "rankings": [],
        "error": None,
    }
    try:
        scenario = load_with_overrides(
            configuration.scenario, configuration.overrides, digest=configuration.scenario_sha256
        )
        report = run_with_scenario(scenario, configuration.options(task.seed)).report
        if configuration.mu:
            rankings = [_ranking(reprice(report, mu=mu), mu) for mu in configuration.mu]
        else:
            default = report.cost_option("mu")
            rankings = [_ranking(report, float(default) if isinstance(default, int | float) else None)]
        record["report"] = report.to_dict()
        record["rankings"] = rankings
    except PhysplanError as exc:
        record["error"] = " ".join(str(exc).split())
    record["seconds"] = time.perf_counter() - began
    return record
