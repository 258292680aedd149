"""The report of one run: every plan, priced in the cost model's components, the verdict, and how it was made.

Two models live here. :class:`Report` is what :func:`physplan.run` returns.
:class:`ReportFile` is the shape of the JSON file ``physplan run --json``
writes (``Report.to_json()``): the JSON Schema shipped in the package
(``physplan/schemas/report.schema.json``) is generated from it, and
:meth:`Report.from_json` reads a file back through it.

Everything in the file but :data:`NOT_REPRODUCIBLE` (``execution``,
``provenance``, ``timings``) is a pure function of the inputs and the seed:
run twice with the same inputs and seed, those parts are byte-identical.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any, Literal

import pydantic
from pydantic import ConfigDict, Field, JsonValue, WithJsonSchema

from physplan.files import load_json
from physplan.models._base import Finite, FrozenModel
from physplan.models.consistency import report_problems
from physplan.models.costs import CostBreakdown, CostSchema, PlanEvaluation, Ranking
from physplan.models.kinds import MeasuredTerm
from physplan.models.options import RunOptions
from physplan.models.outcomes import ActionOutcome, ActionStatus, Application, MotionRequest, Trajectory
from physplan.models.plans import TaskPlan
from physplan.models.scene import AnyWorld
from physplan.models.search import SearchSummary
from physplan.models.tasks import GroundAction

__all__ = [
    "EXECUTION_OPTIONS",
    "NOT_REPRODUCIBLE",
    "REPORT_SCHEMA_VERSION",
    "SCHEMA_RESOURCE",
    "ActionEntry",
    "ComponentEntry",
    "ComponentInfo",
    "PlanEntry",
    "Provenance",
    "ProvenanceEntry",
    "Report",
    "ReportFile",
    "report_json_schema",
    "report_schema_text",
    "shipped_report_schema",
]

REPORT_SCHEMA_VERSION = 5
"""Version of the JSON report's shape (``schema_version``); bumped when a key changes meaning, goes or comes."""

EXECUTION_OPTIONS = ("workers", "executor", "action_timeout", "time_limit")
"""Run options that say where and how a run executed, not what it computed: the JSON report keeps them
under ``execution``, beside ``timings``, outside the part that is a pure function of the inputs and the seed."""

NOT_REPRODUCIBLE = ("execution", "provenance", "timings")
"""Top-level keys of the JSON report that may differ between two runs of the same inputs and seed:
where and how it executed, the machine, the software and the start time, and the wall times."""

STAGES = ("knowledge", "planner", "physics", "motion", "cost")
"""The stages of a run, in the order they happen (the order of :attr:`Report.components`)."""


class ComponentInfo(FrozenModel):
    """Which component did a stage, where it comes from, and what it was built with."""

    name: str = Field(description="component name")
    plugin: str = Field("", description="plugin that registered it")
    distribution: str = Field("", description="the installed distribution that ships the plugin")
    version: str = Field("", description="version of that distribution")
    options: tuple[tuple[str, JsonValue], ...] = Field(
        (), description="(option, value) the component was built with, defaults included"
    )


class Provenance(FrozenModel):
    """Where, when and with which software a run was made: the machine's facts, not the result's.

    Everything here may differ between two runs of the same inputs and seed
    (another machine, a newer library, a later start), so determinism
    comparisons leave it out; it is what to look at when two results differ.
    """

    physplan: str = Field("", description="version of physplan itself")
    python: str = Field("", description="Python implementation and version, e.g. 'CPython 3.11.2'")
    platform: str = Field("", description="operating system and architecture (platform.platform())")
    libraries: tuple[tuple[str, str], ...] = Field(
        (),
        description="(distribution, version) of every library physplan and the run's components require "
        "(pymunk, pybullet, ompl, rdflib, numpy, pydantic, ...), as installed",
    )
    source: str = Field("", description="the scenario file as the run read it (its path on that machine)")
    started: str = Field("", description="when the run started, ISO 8601 with the UTC offset")

    def library(self, name: str) -> str | None:
        """The recorded version of library ``name`` (case-insensitive), or None."""
        wanted = name.lower()
        return next((version for lib, version in self.libraries if lib.lower() == wanted), None)


class Report(FrozenModel):
    """Everything one run produced, and how it was made.

    ``to_json()`` is stable; all of it but :data:`NOT_REPRODUCIBLE` is a pure
    function of the inputs and the seed. :meth:`from_json` reads it back.
    """

    scenario: str = Field(description="scenario id (bundled name or file name)")
    scenario_sha256: str = Field("", description="SHA-256 of the scenario file's bytes (hex); '' if not from a file")
    options: RunOptions = Field(RunOptions(), description="the options of the run")
    components: tuple[tuple[str, ComponentInfo], ...] = Field(description="(stage, component)")
    cost: CostSchema = Field(description="what the cost model charges and how it ranks")
    horizon: int | None = Field(None, description="task-planning horizon used")
    world: AnyWorld | None = Field(None, description="the physical world the plans were played out in")
    evaluations: tuple[PlanEvaluation, ...] = Field(description="every plan with its evaluation")
    ranking: Ranking = Field(description="the order of the plans and the chosen one")
    timings: tuple[tuple[str, Finite], ...] = Field(
        (),
        description="(phase, wall time [s]): setup, knowledge, task planning, motion planning, costs, total; "
        "and physics, the part of motion planning spent inside the propagator's calls (summed over workers)",
    )
    message: str = Field("", description="why no plan was evaluated (no task plan reaches the goal), for people")
    provenance: Provenance = Field(Provenance(), description="machine, software and start time of the run")
    search: SearchSummary = Field(
        SearchSummary(), description="how the plans were searched: mode, work spent, pruned plans, proven or not"
    )

    @property
    def feasible(self) -> bool:
        """Whether a plan was chosen (some plan is feasible)."""
        return self.ranking.best is not None

    @property
    def seed(self) -> int:
        """The run's seed."""
        return self.options.seed

    @property
    def budget(self) -> int:
        """Propagations each action could spend: the option given, else the motion request's default."""
        if self.options.budget is not None:
            return self.options.budget
        default: int = MotionRequest.model_fields["budget"].default
        return default

    def component(self, stage: str) -> ComponentInfo:
        """The component that did ``stage`` (``physics``, ``cost``, ...); ``KeyError`` if none."""
        return dict(self.components)[stage]

    def cost_option(self, name: str) -> JsonValue:
        """The value the cost model was built with for option ``name`` (``None`` if it has none)."""
        return dict(self.component("cost").options).get(name)

    @property
    def best(self) -> PlanEvaluation | None:
        """The chosen plan's evaluation, or None."""
        for evaluation in self.evaluations:
            if evaluation.plan_id == self.ranking.best:
                return evaluation
        return None

    def evaluation(self, plan_id: int) -> PlanEvaluation:
        """The evaluation of plan ``plan_id``; ``KeyError`` if there is none."""
        for evaluation in self.evaluations:
            if evaluation.plan_id == plan_id:
                return evaluation
        raise KeyError(plan_id)

    @property
    def has_trajectories(self) -> bool:
        """Whether the solved actions carry their trajectories (a fresh run, or a file written with them)."""
        return any(len(o.trajectory.states) > 1 for ev in self.evaluations for o in ev.outcomes)

    # --- the file -------------------------------------------------------------------------------

    def to_file(self, *, trajectories: bool = False, details: bool = False) -> ReportFile:
        """The report in the file's shape (:class:`ReportFile`).

        :param trajectories: keep every action's trajectory (states, controls,
            durations); without, ``trajectory`` is ``null`` and the file is much smaller.
        :param details: keep every action's per-application log and end state; without (the default),
            only the chosen plan's actions keep them (what drawing the report needs) and the other
            plans' are ``null``, so the file grows with the number of plans, not plans × steps × objects.
            ``trajectories`` implies it.
        """
        stages = dict(self.components)
        details = details or trajectories
        return ReportFile(
            schema_version=REPORT_SCHEMA_VERSION,
            scenario=self.scenario,
            scenario_sha256=self.scenario_sha256,
            seed=self.seed,
            budget=self.budget,
            horizon=self.horizon,
            options=self.options.model_dump(mode="json", exclude=set(EXECUTION_OPTIONS)),
            execution=self.options.model_dump(mode="json", include=set(EXECUTION_OPTIONS)),
            components={
                stage: ComponentEntry(
                    name=c.name,
                    plugin=c.plugin,
                    distribution=c.distribution,
                    version=c.version,
                    options=dict(c.options),
                )
                for stage, c in stages.items()
            },
            cost=self.cost,
            world=self.world,
            plans=tuple(
                _plan_entry(ev, trajectories, details or ev.plan_id == self.ranking.best) for ev in self.evaluations
            ),
            best=self.ranking.best,
            order=self.ranking.order,
            scores={str(plan_id): score for plan_id, score in self.ranking.scores},
            reasons={str(plan_id): why for plan_id, why in self.ranking.reasons},
            message=self.message,
            timings=dict(self.timings),
            provenance=ProvenanceEntry(**{**dict(self.provenance), "libraries": dict(self.provenance.libraries)}),
            search=self.search,
        )

    def to_dict(self, *, trajectories: bool = False, details: bool = False) -> dict[str, Any]:
        """The documented JSON form (``docs/report.md``), valid against :func:`report_json_schema`.

        Costs are keyed by the cost model's component names; infinite costs are
        ``None`` (JSON ``null``) next to a non-"solved" status. Everything but
        :data:`NOT_REPRODUCIBLE` is a pure function of the inputs and the seed.
        """
        return self.to_file(trajectories=trajectories, details=details).model_dump(mode="json")

    def to_json(self, *, trajectories: bool = False, details: bool = False) -> str:
        """Stable JSON text (sorted keys, 2-space indent, trailing newline); see :meth:`to_dict`."""
        data = self.to_dict(trajectories=trajectories, details=details)
        return json.dumps(data, indent=2, sort_keys=True, allow_nan=False) + "\n"

    def reproducible_dict(self) -> dict[str, Any]:
        """:meth:`to_dict` without :data:`NOT_REPRODUCIBLE`: what the same inputs and seed always give."""
        data = self.to_dict()
        for key in NOT_REPRODUCIBLE:
            data.pop(key)
        return data

    @classmethod
    def from_dict(cls, data: object, *, source: str = "report") -> Report:
        """Read a report back from its JSON form (:meth:`to_dict`).

        :param source: how messages name where ``data`` came from (a file name).
        :raises ReportError: for another schema version, an element that does not fit, or a report that
            contradicts itself (:func:`~physplan.models.consistency.report_problems`), naming the element.
        """
        from physplan.errors import ReportError

        if not isinstance(data, dict):
            raise ReportError(f"{source}: not a physplan report (a JSON {type(data).__name__}, not an object)")
        version = data.get("schema_version")
        if version != REPORT_SCHEMA_VERSION:
            if version is None:
                raise ReportError(f"{source}: not a physplan report (no 'schema_version')")
            raise ReportError(
                f"{source}: report schema version {version!r}; this physplan reads version {REPORT_SCHEMA_VERSION}"
            )
        try:
            report = ReportFile.model_validate(data).to_report()
        except pydantic.ValidationError as exc:
            first = exc.errors()[0]
            raise ReportError(f"{source}: {_location(first['loc'])}: {first['msg']}") from None
        except ValueError as exc:
            raise ReportError(f"{source}: {exc}") from None
        scored = report.cost.score is not None
        for problem in report_problems(report.ranking, report.evaluations, report.world, scored=scored):
            raise ReportError(f"{source}: {problem}")
        return report

    @classmethod
    def from_json(cls, path: str | Path) -> Report:
        """Read the report file ``path`` (written by ``physplan run --json`` or :meth:`to_json`).

        ``Report.from_json(path).to_json()`` gives the file's text back
        (with ``trajectories=True`` when the file kept them), and a report
        read back can be shown, drawn and re-priced (:func:`physplan.reprice`)
        like the one the run returned.

        :raises ReportError: for a missing file, text that is not strict JSON within
            :func:`physplan.files.load_json`'s bounds, another schema version or a bad
            element, in one line naming the file.
        """
        from physplan.errors import ReportError

        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise ReportError(f"{path}: no such report file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise ReportError(f"{path}: cannot read the report: {exc}") from None
        try:
            data = load_json(text)
        except ValueError as exc:
            raise ReportError(f"{path}: {exc}") from None
        return cls.from_dict(data, source=str(path))

    # --- notebooks ------------------------------------------------------------------------------

    def __repr__(self) -> str:
        best = self.best
        score = self.cost.score
        if best is None:
            verdict = "no feasible plan"
        elif score is not None and best.score is not None:
            verdict = f"chosen plan {best.plan_id} ({score.symbol} = {best.score:.5f})"
        else:
            verdict = f"chosen plan {best.plan_id}"
        names = "/".join(self.component(stage).name for stage in ("physics", "motion", "cost") if stage in self.stages)
        plural = "" if len(self.evaluations) == 1 else "s"
        return f"<Report {self.scenario!r}: {len(self.evaluations)} plan{plural}, {verdict}, seed {self.seed}, {names}>"

    def __str__(self) -> str:
        return repr(self)

    @property
    def stages(self) -> tuple[str, ...]:
        """The stages recorded in :attr:`components`."""
        return tuple(stage for stage, _ in self.components)


def _location(loc: tuple[int | str, ...]) -> str:
    """``plans[1].actions[0].status`` from a pydantic error location."""
    text = ""
    for part in loc:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "the report"


# --- the file's shape ------------------------------------------------------------------------------


class _FileModel(pydantic.BaseModel):
    """A part of the JSON file: every key written, none unknown."""

    model_config = ConfigDict(frozen=True, extra="forbid")


def _options_schema(*, execution: bool) -> dict[str, Any]:
    """The JSON Schema of the run options kept under ``options`` (or, ``execution``, under ``execution``).

    Built from :class:`RunOptions` itself, so an option added there is in the
    file's schema without anything else to change.
    """
    generated = RunOptions.model_json_schema()
    schema: dict[str, Any] = _inline_refs(generated, generated.pop("$defs", {}))
    keep = [name for name in schema["properties"] if (name in EXECUTION_OPTIONS) == execution]
    schema["properties"] = {name: schema["properties"][name] for name in keep}
    schema["required"] = keep  # the file always writes every option, defaults included
    schema["additionalProperties"] = False
    schema["title"] = "Execution" if execution else "Options"
    schema["description"] = (
        "Where and how the run executed (not part of the reproducible result)"
        if execution
        else "The run's options (RunOptions), null where the default applied; the result is a function of these"
    )
    return schema


def _inline_refs(node: Any, defs: dict[str, Any]) -> Any:
    """``node`` with every ``{"$ref": "#/$defs/NAME"}`` replaced by that definition (it is embedded elsewhere)."""
    if isinstance(node, dict):
        ref = node.get("$ref")
        if isinstance(ref, str) and ref.startswith("#/$defs/"):
            return _inline_refs(defs[ref.removeprefix("#/$defs/")], defs)
        return {key: _inline_refs(value, defs) for key, value in node.items()}
    if isinstance(node, list):
        return [_inline_refs(item, defs) for item in node]
    return node


class ComponentEntry(_FileModel):
    """``components.STAGE``: the component that did a stage."""

    name: str = Field(description="component name")
    plugin: str = Field(description="plugin that registered it")
    distribution: str = Field(description="the installed distribution that ships the plugin")
    version: str = Field(description="version of that distribution")
    options: dict[str, JsonValue] = Field(description="options the component was built with, defaults included")


class ActionEntry(_FileModel):
    """``plans[].actions[]``: one action of a plan as it was played out."""

    action: str = Field(description="the ground action, PDDL style: '(move robot m_a p1)'")
    kind: str | None = Field(description="the action kind that played it out (a registered kind); null: no motion")
    status: ActionStatus = Field(description="how it ended")
    costs: dict[str, Finite | None] = Field(description="its costs by cost component; null where infinite")
    applications: tuple[Application, ...] | None = Field(
        description="physics log per control application; null unless the report kept details "
        "(the chosen plan always keeps them)"
    )
    propagations: int = Field(ge=0, description="propagator calls the motion planner spent")
    end_state: tuple[Finite, ...] | None = Field(
        description="world state after the action, the start of the next; null unless the report kept details "
        "(the chosen plan always keeps it)"
    )
    object: str | None = Field(description="the object the action manipulates (pushed, pulled...); null if none")
    object_index: int | None = Field(description="that object's position in world.movable")
    message: str = Field(description="why it failed, for people; '' when solved")
    trajectory: Trajectory | None = Field(description="the solution path; null unless the report kept trajectories")
    terms: tuple[MeasuredTerm, ...] = Field(
        description="the cost terms its kind measured (name, quantity, unit, value; null value: not solved)"
    )


class PlanEntry(_FileModel):
    """``plans[]``: one task plan, played out and priced."""

    id: int = Field(ge=1, description="the plan's position (from 1) in the task planner's order")
    goal: int = Field(ge=0, description="index (from 0) of the goal alternative the plan reaches")
    steps: tuple[tuple[str, ...], ...] = Field(description="the plan's Foata steps, each a sorted list of actions")
    actions: tuple[ActionEntry, ...] = Field(description="its actions in execution order (the steps concatenated)")
    costs: dict[str, Finite | None] = Field(description="each cost component summed over the plan; null if infinite")
    feasible: bool = Field(description="every action played out and solved")
    score: Finite | None = Field(description="the ranking score (the paper's α); null if infeasible or none")
    floor: dict[str, Finite | None] | None = Field(
        description="each cost component's floor from the initial state (a lower bound known before any "
        "physics); null when the run computed none"
    )
    pruned: str | None = Field(
        description="why the plan was not played to its end (a nogood or a bound); its 'actions' are those "
        "played before; null when it was played out"
    )


class ProvenanceEntry(_FileModel):
    """``provenance``: where, when and with which software the run was made (:class:`Provenance`)."""

    physplan: str = Field(description="version of physplan itself")
    python: str = Field(description="Python implementation and version, e.g. 'CPython 3.11.2'")
    platform: str = Field(description="operating system and architecture")
    libraries: dict[str, str] = Field(
        description="library → installed version, for every library physplan and "
        "the run's components require (pymunk, pybullet, ompl, rdflib, numpy, ...)"
    )
    source: str = Field(description="the scenario file as the run read it (its path on that machine)")
    started: str = Field(description="when the run started, ISO 8601 with the UTC offset")


_OptionsJson = Annotated[dict[str, JsonValue], WithJsonSchema(_options_schema(execution=False))]
_ExecutionJson = Annotated[dict[str, JsonValue], WithJsonSchema(_options_schema(execution=True))]


class ReportFile(_FileModel):
    """The JSON report file, key by key: ``physplan run --json FILE``, ``Report.to_json()``.

    Keys are sorted in the file. ``execution``, ``provenance`` and
    ``timings`` may change between runs of the same inputs and seed; all the
    rest may not.
    """

    model_config = ConfigDict(
        frozen=True,
        extra="forbid",
        title="physplan report",
        json_schema_extra={
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "$id": f"https://physplan.invalid/schemas/report-{REPORT_SCHEMA_VERSION}.schema.json",
        },
    )

    schema_version: Literal[5] = Field(description="version of this file's shape")
    scenario: str = Field(description="scenario id: the bundled name or the file's stem")
    scenario_sha256: str = Field(description="SHA-256 (hex) of the scenario file's bytes; '' when not from a file")
    seed: int = Field(ge=1, description="the run's one seed")
    budget: int = Field(ge=1, description="propagations each action could spend (the option, or its default)")
    horizon: int | None = Field(description="task-planning horizon T used [levels]")
    options: _OptionsJson = Field(description="the run's options; the result is a function of these and the scenario")
    execution: _ExecutionJson = Field(description="where and how it executed: workers, executor, action timeout")
    components: dict[str, ComponentEntry] = Field(
        description="the component of each stage: knowledge, planner, physics, motion, cost"
    )
    cost: CostSchema = Field(description="what the cost model declares: its components with units, its score")
    world: AnyWorld | None = Field(
        description="the physical world the plans were played out in (SI units): planar, or a scene in space"
    )
    plans: tuple[PlanEntry, ...] = Field(description="every task plan, in the task planner's order")
    best: int | None = Field(description="id of the chosen plan; null when none is feasible")
    order: tuple[int, ...] = Field(description="plan ids, best first, infeasible plans last")
    scores: dict[str, Finite | None] = Field(description="plan id → the ranking score; null for an infeasible plan")
    reasons: dict[str, str] = Field(description="plan id → why it lost or failed")
    message: str = Field(description="why no plan was evaluated; '' otherwise")
    timings: dict[str, Finite] = Field(
        description="wall time per phase [s]; 'physics' is the part of 'motion planning' spent simulating"
    )
    provenance: ProvenanceEntry = Field(description="machine, software versions and start time")
    search: SearchSummary = Field(
        description="how the plans were searched: the mode, the actions played and reused, the plans pruned "
        "and why, whether the verdict is proven"
    )

    def to_report(self) -> Report:
        """The :class:`Report` this file describes.

        :raises pydantic.ValidationError: for values the report's models refuse (an option out of range...).
        """
        options = RunOptions.model_validate({**self.options, **self.execution})
        known = [stage for stage in STAGES if stage in self.components]
        others = [stage for stage in self.components if stage not in STAGES]
        components = tuple(
            (
                stage,
                ComponentInfo(
                    name=entry.name,
                    plugin=entry.plugin,
                    distribution=entry.distribution,
                    version=entry.version,
                    options=tuple(sorted(entry.options.items())),
                ),
            )
            for stage, entry in ((s, self.components[s]) for s in (*known, *others))
        )
        names = self.cost.names()
        evaluations = tuple(_evaluation(plan, names) for plan in self.plans)
        by_id = sorted(self.scores.items(), key=lambda item: int(item[0]))
        ranking = Ranking(
            scores=tuple((int(plan_id), score) for plan_id, score in by_id),
            order=self.order,
            best=self.best,
            reasons=tuple(sorted((int(plan_id), why) for plan_id, why in self.reasons.items())),
        )
        return Report(
            scenario=self.scenario,
            scenario_sha256=self.scenario_sha256,
            options=options,
            components=components,
            cost=self.cost,
            horizon=self.horizon,
            world=self.world,
            evaluations=evaluations,
            ranking=ranking,
            timings=tuple(self.timings.items()),
            message=self.message,
            provenance=Provenance(**{**dict(self.provenance), "libraries": tuple(self.provenance.libraries.items())}),
            search=self.search,
        )


def _costs(values: dict[str, float | None], names: tuple[str, ...]) -> CostBreakdown:
    """Costs in the schema's component order (the order pricing gives them)."""
    ordered = [name for name in names if name in values] + [name for name in values if name not in names]
    return CostBreakdown(values=tuple((name, values[name]) for name in ordered))


def _plan_entry(ev: PlanEvaluation, trajectories: bool, details: bool) -> PlanEntry:
    actions = tuple(
        ActionEntry(
            action=str(outcome.action),
            kind=outcome.kind,
            status=outcome.status,
            costs=costs.as_dict(),
            applications=outcome.applications if details else None,
            propagations=outcome.propagations,
            end_state=outcome.end_state if details else None,
            object=outcome.object,
            object_index=outcome.object_index,
            message=outcome.message,
            trajectory=outcome.trajectory if trajectories else None,
            terms=outcome.terms,
        )
        for outcome, costs in zip(ev.outcomes, ev.costs, strict=True)
    )
    return PlanEntry(
        id=ev.plan_id,
        goal=ev.plan.goal,
        steps=tuple(tuple(str(a) for a in step) for step in ev.plan.steps),
        actions=actions,
        costs=ev.totals.as_dict(),
        feasible=ev.feasible,
        score=ev.score,
        floor=None if ev.floor is None else ev.floor.as_dict(),
        pruned=ev.pruned,
    )


def _evaluation(plan: PlanEntry, names: tuple[str, ...]) -> PlanEvaluation:
    task_plan = TaskPlan(
        steps=tuple(tuple(GroundAction.parse(a) for a in step) for step in plan.steps),
        goal=plan.goal,
    )
    outcomes = tuple(
        ActionOutcome(
            action=GroundAction.parse(entry.action),
            kind=entry.kind,
            status=entry.status,
            trajectory=entry.trajectory or Trajectory(),
            applications=entry.applications or (),
            end_state=entry.end_state or (),
            propagations=entry.propagations,
            object=entry.object,
            object_index=entry.object_index,
            message=entry.message,
            terms=entry.terms,
        )
        for entry in plan.actions
    )
    played = tuple(str(o.action) for o in outcomes)
    expected = tuple(str(a) for a in task_plan.actions)
    if played != (expected[: len(played)] if plan.pruned is not None else expected):
        raise ValueError(f"plan {plan.id}: its actions are not its steps concatenated")
    return PlanEvaluation(
        plan_id=plan.id,
        plan=task_plan,
        outcomes=outcomes,
        costs=tuple(_costs(entry.costs, names) for entry in plan.actions),
        totals=_costs(plan.costs, names),
        score=plan.score,
        floor=None if plan.floor is None else _costs(plan.floor, names),
        pruned=plan.pruned,
    )


SCHEMA_RESOURCE = "schemas/report.schema.json"
"""Where the report's JSON Schema is shipped, inside the ``physplan`` package."""


def report_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the report file, generated from :class:`ReportFile`."""
    return ReportFile.model_json_schema()


def report_schema_text() -> str:
    """:func:`report_json_schema` as the shipped file's text (2-space indent, UTF-8, trailing newline)."""
    return json.dumps(report_json_schema(), indent=2, ensure_ascii=False) + "\n"


def shipped_report_schema() -> dict[str, Any]:
    """The JSON Schema shipped in the installed package (``physplan/schemas/report.schema.json``)."""
    import importlib.resources

    text = importlib.resources.files("physplan").joinpath(SCHEMA_RESOURCE).read_text(encoding="utf-8")
    schema: dict[str, Any] = json.loads(text)
    return schema
