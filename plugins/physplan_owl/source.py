"""The ``owl`` knowledge source: Turtle, RDF/XML and N-Triples scenarios into a :class:`~physplan.Scenario`."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from physplan.errors import ScenarioError, ScenarioValidationError
from physplan.models import Override, Problem, Scenario
from rdflib import OWL, RDF, RDFS, Literal

from physplan_owl.checks import check_world
from physplan_owl.issues import Issue
from physplan_owl.overrides import annotate, apply_overrides
from physplan_owl.reader import GraphReader
from physplan_owl.reasoning import goal_alternatives, initial_facts
from physplan_owl.vocabulary import PP, LoadedGraph, load_with_imports, local_name

__all__ = ["SUFFIXES", "OwlKnowledgeSource", "Reading", "read_scenario"]

SUFFIXES = frozenset({".ttl", ".owl", ".rdf", ".xml", ".nt"})
"""File suffixes the source reads."""


@dataclass
class Reading:
    """The result of reading one file: the scenario when it is sound, and every problem found."""

    scenario: Scenario | None
    issues: list[Issue] = field(default_factory=list)
    graph: LoadedGraph | None = None
    applied: dict[tuple[str, str], str] = field(default_factory=dict)
    """(individual, ``pp:property``) → the override that set it, as written."""


def _scenario_id(path: Path) -> str:
    return path.name.rsplit(".", 1)[0]


def read_scenario(path: Path, *, source: str | None = None, overrides: Sequence[Override] = ()) -> Reading:
    """Parse ``path``, apply ``overrides`` to it and build the Scenario, collecting every problem.

    :raises ScenarioError: when the file cannot be parsed at all (missing, syntax
        error, bad import) or an override names an unknown individual or property.
    """
    loaded = load_with_imports(path)
    applied = apply_overrides(loaded, overrides, path)
    reading = _read(path, loaded, source)
    if applied:
        reading.issues = annotate(reading.issues, applied)
        reading.applied = applied
    if reading.scenario is not None and overrides:
        reading.scenario = reading.scenario.model_copy(update={"overrides": tuple(overrides)})
    return reading


def _read(path: Path, loaded: LoadedGraph, source: str | None) -> Reading:
    reader = GraphReader(loaded.merged, loaded.user)
    reader.check_terms()
    world = reader.read_world()
    domain = reader.read_domain()
    issues = list(reader.issues)
    if world is not None:
        issues += check_world(world)
    elif reader.partial_world is not None:
        issues += check_world(reader.partial_world, geometry_only=True)
    if world is None or domain is None or issues:
        return Reading(None, issues, loaded)
    declared = {p.name: p.arity for p in domain.predicates}
    init = initial_facts(world, set(declared))
    static = reader.read_static_facts(declared)
    if reader.issues:
        return Reading(None, list(reader.issues), loaded)
    init += [fact for fact in static if fact not in init]
    if "at" not in declared:
        return Reading(
            None,
            [
                Issue(
                    "domain",
                    "the domain declares no predicate 'at': goal alternatives (at robot goal path) cannot be stated",
                )
            ],
            loaded,
        )
    goal = goal_alternatives(world)
    nodes = reader.instances(PP.Robot) + reader.instances(PP.ManipulatableObject)
    nodes += reader.instances(PP.Region)
    objects = reader.object_types(nodes)
    objects += reader.object_types(reader.instances(PP.Path))
    # Regions in the World's order (initial, goal, manipulatable, critical), not alphabetical.
    order = {
        name: i
        for i, name in enumerate(
            [
                world.robot.name,
                *(b.name for b in world.movable),
                *(r.name for r in world.regions),
                *(p.name for p in sorted(world.paths, key=lambda p: p.name)),
            ]
        )
    }
    objects.sort(key=lambda o: order.get(o.name, len(order)))
    known = {o.name for o in objects} | {c.name for c in domain.constants}
    unknown = [
        Issue(
            str(fact),
            f"static fact names {arg!r}, which is not an object of the scenario (robot, box, region or path)",
            "pp:statement",
        )
        for fact in static
        for arg in fact.args
        if arg not in known
    ]
    if unknown:
        return Reading(None, unknown, loaded)
    scenario_id = _scenario_id(path)
    description = ""
    extra_levels = 0
    for onto in loaded.user.subjects(RDF.type, OWL.Ontology):
        comment = loaded.user.value(onto, RDFS.comment)
        if comment is not None and not description:
            description = " ".join(str(comment).split())
        for levels in loaded.user.objects(onto, PP.extraLevels):
            value = levels.toPython() if isinstance(levels, Literal) else None
            if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 1000 or extra_levels:
                issue = Issue(
                    local_name(onto),
                    f"pp:extraLevels must be one integer 0..1000 (planning levels beyond the default horizon), "
                    f"got {str(levels)!r}",
                    prop="pp:extraLevels",
                )
                return Reading(None, [issue], loaded)
            extra_levels = value
    try:
        problem = Problem(
            name=scenario_id, domain=domain.name, objects=tuple(objects), init=tuple(init), goal=tuple(goal) or ((),)
        )
        scenario = Scenario(
            id=scenario_id,
            source=source or str(path),
            knowledge="owl",
            world=world,
            domain=domain,
            problem=problem,
            description=description,
            extra_levels=extra_levels,
        )
    except ValueError as exc:
        return Reading(None, [Issue("problem", str(exc).splitlines()[0])], loaded)
    return Reading(scenario, [], loaded)


class OwlKnowledgeSource:
    """Reads physplan scenarios written in the physplan ontology (Turtle, RDF/XML, N-Triples).

    ``load`` is fast (no SHACL, no OWL reasoner): a bundled scenario loads in a
    few tens of milliseconds. ``validate`` adds the SHACL shapes.
    """

    suffixes = SUFFIXES

    def can_load(self, path: Path) -> bool:
        """Whether ``path`` has an RDF suffix (.ttl .owl .rdf .xml .nt); an ``.xml`` file whose root element
        is the TAMP benchmark's ``<problem>`` is not RDF/XML."""
        path = Path(path)
        if path.suffix.lower() not in SUFFIXES:
            return False
        return path.suffix.lower() != ".xml" or not _benchmark_root(path)

    def load(self, path: Path, overrides: Sequence[Override] = ()) -> Scenario:
        """Read ``path`` into a Scenario, with the what-if ``overrides`` applied to it as written.

        :raises ScenarioError: naming the file and the first offending element (all of them: ``validate``).
        """
        path = Path(path)
        reading = read_scenario(path, overrides=overrides)
        if reading.scenario is None:
            issues = reading.issues or [Issue("scenario", "could not be read")]
            if len(issues) == 1:
                raise ScenarioError(issues[0].message, source=str(path), element=issues[0].element)
            error = ScenarioValidationError([f"{i.element}: {i.message}" for i in issues], source=str(path))
            error.element = issues[0].element
            raise error
        return reading.scenario

    def validate(self, path: Path, overrides: Sequence[Override] = ()) -> list[str]:
        """Every problem of ``path`` with ``overrides`` applied (SHACL shapes and model checks),
        one line each; empty when clean."""
        from physplan_owl.shapes import shacl_issues

        path = Path(path)
        try:
            reading = read_scenario(path, overrides=overrides)
        except ScenarioError as exc:
            return [str(exc)]
        # The reader's messages are the more specific ones; SHACL adds what the reader does not check.
        issues = list(reading.issues)
        seen = {(i.element, i.prop) for i in issues}
        if reading.graph is not None:
            shacl = [i for i in shacl_issues(reading.graph) if (i.element, i.prop) not in seen]
            issues += annotate(shacl, reading.applied)
        return [issue.line(str(path)) for issue in issues]


def _benchmark_root(path: Path) -> bool:
    """Whether the XML file ``path`` has the root element ``<problem>`` (a TAMP benchmark scene, not RDF)."""
    import xml.etree.ElementTree as ET

    try:
        for _, element in ET.iterparse(path, events=("start",)):
            return bool(element.tag == "problem")
    except (ET.ParseError, OSError):
        return False
    return False
