"""Reading a scenario graph into physplan's World and Domain.

The reader never stops at the first problem: every problem becomes an
:class:`~physplan_owl.issues.Issue` in :attr:`GraphReader.issues`, so
``physplan validate`` can list them all. Only the small amount of RDFS
reasoning the loader needs is done, by hand and cheaply: the
``rdfs:subClassOf`` closure of the classes an individual is typed with.
"""

from __future__ import annotations

import difflib
import math
from decimal import Decimal, InvalidOperation

from physplan.models import (
    ActionSchema,
    Atom,
    Bounds,
    Box,
    Disc,
    Domain,
    FixedObstacle,
    KindSpec,
    MovableObject,
    Parameter,
    Path,
    PlanarGripper,
    Pose2D,
    Predicate,
    Region,
    RegionKind,
    Robot,
    RoleBinding,
    TypeDeclaration,
    TypedObject,
    World,
)
from physplan.models.world import GRAVITY
from rdflib import OWL, RDF, RDFS, XSD, Graph, Literal, URIRef
from rdflib.term import Node

from physplan_owl.issues import Issue
from physplan_owl.kinds import NO_MOTION, installed_kinds, role_names
from physplan_owl.vocabulary import PP, local_name, qname

__all__ = ["GraphReader"]

MAX_ARGS = 6
"""Atoms and predicates take at most this many arguments (pp:arg1..pp:arg6)."""

_STANDARD = (str(RDF), str(RDFS), str(OWL), str(XSD), "http://www.w3.org/ns/shacl#", "http://purl.org/dc/")
_KIND_RANK = {
    RegionKind.INITIAL: 0,
    RegionKind.GOAL: 1,
    RegionKind.MANIPULATABLE: 2,
    RegionKind.CRITICAL: 3,
    RegionKind.CORRIDOR: 4,
    RegionKind.PLACEMENT: 5,
}
_DECLARATIONS = (OWL.Class, RDFS.Class)
_PROPERTY_TYPES = (
    OWL.ObjectProperty,
    OWL.DatatypeProperty,
    OWL.AnnotationProperty,
    RDF.Property,
    OWL.FunctionalProperty,
    OWL.TransitiveProperty,
    OWL.SymmetricProperty,
)
_NAME_CHARS = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-")


class GraphReader:
    """Turns the merged graph of one scenario into physplan models.

    :param merged: the scenario, its imports and the TBox.
    :param user: the scenario file's own triples (checked for unknown terms).
    """

    def __init__(self, merged: Graph, user: Graph) -> None:
        self.graph = merged
        self.user = user
        self.issues: list[Issue] = []
        self._supers: dict[Node, set[Node]] = {}
        self._names: dict[Node, str] = {}
        self.partial_world: World | None = None
        self.constants: dict[str, str] = {}
        """World individuals that action schemas name directly (name → task type)."""
        self.kinds: dict[str, KindSpec] = installed_kinds()
        """The installed action kinds a schema may name (pp:motionKind)."""

    # -- small helpers -------------------------------------------------------

    def _issue(self, element: str, message: str, prop: str | None = None) -> None:
        self.issues.append(Issue(element, message, prop))

    def superclasses(self, cls: Node) -> set[Node]:
        """``cls`` and every class above it (``rdfs:subClassOf``, transitively)."""
        if cls not in self._supers:
            seen = {cls}
            todo = [cls]
            while todo:
                for parent in self.graph.objects(todo.pop(), RDFS.subClassOf):
                    if parent not in seen:
                        seen.add(parent)
                        todo.append(parent)
            self._supers[cls] = seen
        return self._supers[cls]

    def types(self, node: Node) -> set[Node]:
        """Every class ``node`` is an instance of, with the superclasses."""
        found: set[Node] = set()
        for cls in self.graph.objects(node, RDF.type):
            found |= self.superclasses(cls)
        return found

    def instances(self, cls: URIRef) -> list[URIRef]:
        """Individuals of ``cls`` or a subclass, sorted by name."""
        found = {s for s in self.graph.subjects(RDF.type, None) if isinstance(s, URIRef) and cls in self.types(s)}
        return sorted(found, key=lambda s: (local_name(s), str(s)))

    def name(self, node: Node) -> str:
        """The task-level name of an individual (its local name), checked once."""
        if node not in self._names:
            text = local_name(node)
            if not text or not text[0].isalpha() or not set(text) <= _NAME_CHARS:
                self._issue(
                    text or str(node),
                    "name must start with a letter and use only letters, digits, "
                    "'_' and '-' (it is the IRI's local name)",
                )
            self._names[node] = text
        return self._names[node]

    def _one(self, subject: Node, prop: URIRef) -> Node | None:
        values = sorted(self.graph.objects(subject, prop), key=str)
        if len(values) > 1:
            shown = ", ".join(str(v) for v in values)
            self._issue(
                self.name(subject), f"{qname(prop)} has {len(values)} values ({shown}); expected one", qname(prop)
            )
        return values[0] if values else None

    def number(
        self,
        subject: Node,
        prop: URIRef,
        what: str,
        *,
        required: bool = True,
        positive: bool = False,
        non_negative: bool = False,
        default: float | None = None,
    ) -> float | None:
        """A numeric property value as float, checked; None (with an issue when required) if unusable.

        :param what: "mass [kg]" — how the message names the quantity and its unit.
        """
        node = self._one(subject, prop)
        element = self.name(subject)
        if node is None:
            if required:
                self._issue(element, f"{qname(prop)} is missing: {what}", qname(prop))
            return default
        if not isinstance(node, Literal):
            self._issue(element, f"{qname(prop)} must be a number ({what}), got <{node}>", qname(prop))
            return default
        try:
            value = Decimal(str(node))
        except (InvalidOperation, ValueError):
            self._issue(element, f"{qname(prop)} must be a number ({what}), got {str(node)!r}", qname(prop))
            return default
        if not value.is_finite():
            self._issue(element, f"{qname(prop)} must be a finite number ({what}), got {node}", qname(prop))
            return default
        if positive and value <= 0:
            self._issue(element, f"{qname(prop)} must be positive ({what}), got {node}", qname(prop))
            return default
        if non_negative and value < 0:
            self._issue(element, f"{qname(prop)} must not be negative ({what}), got {node}", qname(prop))
            return default
        number = float(value)
        if not math.isfinite(number) or (positive and number == 0.0):
            shown = str(node) if len(str(node)) <= 24 else f"{str(node)[:12]}…({len(str(node))} characters)"
            self._issue(
                element,
                f"{qname(prop)} is out of the range a computer can hold ({what}), got {shown}",
                qname(prop),
            )
            return default
        return number

    def integer(self, subject: Node, prop: URIRef, what: str) -> int | None:
        """A required positive-or-zero integer property value."""
        value = self.number(subject, prop, what, non_negative=True)
        if value is None:
            return None
        if value != int(value):
            self._issue(self.name(subject), f"{qname(prop)} must be a whole number ({what}), got {value}", qname(prop))
            return None
        return int(value)

    def text(self, subject: Node, prop: URIRef) -> str | None:
        """A string property value."""
        node = self._one(subject, prop)
        return None if node is None else str(node)

    def task_type(self, cls: Node) -> str | None:
        """The pp:taskType of ``cls`` or of its nearest superclass that has one."""
        todo = [cls]
        seen: set[Node] = set()
        while todo:
            current = todo.pop(0)
            if current in seen:
                continue
            seen.add(current)
            value = self.graph.value(current, PP.taskType)
            if value is not None:
                return str(value)
            todo.extend(self.graph.objects(current, RDFS.subClassOf))
        return None

    # -- unknown terms -------------------------------------------------------

    def check_terms(self) -> None:
        """Every class and property the scenario file uses must be declared somewhere (misspellings)."""
        classes = {c for t in _DECLARATIONS for c in self.graph.subjects(RDF.type, t)}
        classes |= set(self.graph.subjects(RDFS.subClassOf, None)) | set(self.graph.objects(None, RDFS.subClassOf))
        properties = {p for t in _PROPERTY_TYPES for p in self.graph.subjects(RDF.type, t)}
        properties |= set(self.graph.subjects(RDFS.subPropertyOf, None))
        links = set(self.graph.subjects(RDF.type, OWL.ObjectProperty))
        reported: set[Node] = set()
        for subject, prop, obj in sorted(self.user, key=lambda t: tuple(str(x) for x in t)):
            if prop == RDF.type:
                unknown = isinstance(obj, URIRef) and obj not in classes and not str(obj).startswith(_STANDARD)
                if unknown and obj not in reported:
                    reported.add(obj)
                    self._issue(self._label(subject), f"unknown class {qname(obj)}{_suggest(obj, classes)}", "rdf:type")
                continue
            if prop not in properties and not str(prop).startswith(_STANDARD) and prop not in reported:
                reported.add(prop)
                self._issue(
                    self._label(subject), f"unknown property {qname(prop)}{_suggest(prop, properties)}", qname(prop)
                )
            elif prop in links and isinstance(obj, Literal):
                self._issue(
                    self._label(subject),
                    f"{qname(prop)} must link to an individual, not the text {str(obj)!r}: write :{obj} without quotes",
                    qname(prop),
                )

    def _label(self, node: Node) -> str:
        return local_name(node) if isinstance(node, URIRef) else "(blank node)"

    # -- world ---------------------------------------------------------------

    def pose(self, node: Node) -> Pose2D | None:
        """pp:x, pp:y [m] and pp:yaw [rad] (default 0)."""
        x = self.number(node, PP.x, "x position of the centre [m]")
        y = self.number(node, PP.y, "y position of the centre [m]")
        yaw = self.number(node, PP.yaw, "heading [rad]", required=False, default=0.0)
        if x is None or y is None:
            return None
        return Pose2D(x=x, y=y, yaw=yaw or 0.0)

    def shape(self, node: Node, *, allow_disc: bool = True) -> Box | Disc | None:
        """A disc (pp:radius) or a box (pp:sizeX, pp:sizeY, optional pp:sizeZ)."""
        has_radius = (node, PP.radius, None) in self.graph
        has_size = (node, PP.sizeX, None) in self.graph or (node, PP.sizeY, None) in self.graph
        height = self.number(node, PP.sizeZ, "height [m]", required=False, positive=True, default=0.5) or 0.5
        element = self.name(node)
        if has_radius and has_size:
            self._issue(
                element, "has both pp:radius and pp:sizeX/pp:sizeY; give a disc or a box, not both", "pp:radius"
            )
            return None
        if has_radius and allow_disc:
            radius = self.number(node, PP.radius, "disc radius [m], positive", positive=True)
            return None if radius is None else Disc(radius=radius, height=height)
        if not has_size and not allow_disc:
            self._issue(element, "pp:sizeX and pp:sizeY are missing: extent of the rectangle [m], positive", "pp:sizeX")
            return None
        if not has_size:
            self._issue(
                element, "has no shape: give pp:radius [m] (a disc) or pp:sizeX and pp:sizeY [m] (a box)", "pp:sizeX"
            )
            return None
        sx = self.number(node, PP.sizeX, "extent along x [m], positive", positive=True)
        sy = self.number(node, PP.sizeY, "extent along y [m], positive", positive=True)
        if sx is None or sy is None:
            return None
        return Box(size_x=sx, size_y=sy, size_z=height)

    def read_world(self) -> World | None:
        """The World, or None when a problem prevents building it (see :attr:`issues`)."""
        ok = True
        workspaces = self.instances(PP.Workspace)
        bounds = None
        gravity = GRAVITY
        if len(workspaces) != 1:
            names = ", ".join(self.name(w) for w in workspaces) or "none"
            self._issue("pp:Workspace", f"expected exactly one pp:Workspace (the floor bounds), found {names}")
            ok = False
        else:
            ws = workspaces[0]
            values = [
                self.number(ws, prop, f"{what} of the floor [m]")
                for prop, what in (
                    (PP.minX, "lower x bound"),
                    (PP.maxX, "upper x bound"),
                    (PP.minY, "lower y bound"),
                    (PP.maxY, "upper y bound"),
                )
            ]
            gravity = (
                self.number(ws, PP.gravity, "gravity [m/s²], positive", required=False, positive=True, default=GRAVITY)
                or GRAVITY
            )
            if None in values:
                ok = False
            else:
                x_min, x_max, y_min, y_max = (float(v) for v in values if v is not None)
                if x_min >= x_max or y_min >= y_max:
                    self._issue(
                        self.name(ws),
                        f"empty workspace: x {x_min}..{x_max} m, y {y_min}..{y_max} m "
                        "(pp:minX must be below pp:maxX, pp:minY below pp:maxY)",
                        "pp:minX",
                    )
                    ok = False
                else:
                    bounds = Bounds(x_min=x_min, x_max=x_max, y_min=y_min, y_max=y_max)

        robots = self.instances(PP.Robot)
        robot = None
        if len(robots) != 1:
            names = ", ".join(self.name(r) for r in robots) or "none"
            self._issue("pp:Robot", f"expected exactly one pp:Robot, found {names}")
            ok = False
        else:
            robot = self._robot(robots[0])
            ok = ok and robot is not None

        fixed = []
        for node in self.instances(PP.FixedObject):
            pose, shape = self.pose(node), self.shape(node)
            if pose is None or shape is None:
                ok = False
                continue
            fixed.append(FixedObstacle(name=self.name(node), shape=shape, pose=pose))

        movable_nodes = self.instances(PP.ManipulatableObject)
        movable = []
        for node in movable_nodes:
            body = self._movable(node)
            if body is None:
                ok = False
            else:
                movable.append(body)

        regions = []
        region_nodes = self.instances(PP.Region)
        for node in region_nodes:
            region = self._region(node, set(movable_nodes))
            if region is None:
                ok = False
            else:
                regions.append(region)
        regions.sort(key=lambda r: (min(_KIND_RANK[k] for k in r.kinds), r.name))

        paths = []
        for node in self.instances(PP.Path):
            path = self._path(node, set(region_nodes))
            if path is None:
                ok = False
            else:
                paths.append(path)

        if bounds is None or robot is None:
            return None
        if not ok:
            # Keep what could be read, so geometry checks still report their problems too.
            movable_names = {b.name for b in movable}
            regions = [
                r if r.owner is None or r.owner in movable_names else r.model_copy(update={"owner": None})
                for r in regions
            ]
            region_names = {r.name for r in regions}
            paths = [p for p in paths if {p.source, p.target, *p.via} <= region_names]
            try:
                self.partial_world = World(
                    bounds=bounds,
                    robot=robot,
                    fixed=tuple(fixed),
                    movable=tuple(movable),
                    regions=tuple(regions),
                    paths=tuple(paths),
                    gravity=gravity,
                )
            except ValueError:
                self.partial_world = None
            return None
        try:
            return World(
                bounds=bounds,
                robot=robot,
                fixed=tuple(fixed),
                movable=tuple(movable),
                regions=tuple(regions),
                paths=tuple(paths),
                gravity=gravity,
            )
        except ValueError as exc:  # pydantic: duplicate names and the like
            self._issue("world", _first_error(exc))
            return None

    def _robot(self, node: URIRef) -> Robot | None:
        pose, shape = self.pose(node), self.shape(node)
        mass = self.number(node, PP.mass, "mass of the robot [kg], positive", positive=True)
        force = self.number(node, PP.maxForce, "largest force the robot applies [N], positive", positive=True)
        drag = self.number(
            node, PP.drag, "floor drag [N·s/m], 0 or more", required=False, non_negative=True, default=0.0
        )
        if shape is not None and not isinstance(shape, Disc):
            self._issue(
                self.name(node),
                "the robot must be a disc: give pp:radius [m] instead of pp:sizeX/pp:sizeY",
                "pp:radius",
            )
            return None
        grip = self.number(node, PP.gripForce, "force the gripper holds [N], positive", required=False, positive=True)
        lift = self.number(node, PP.liftHeight, "lift height [m], positive", required=False, positive=True)
        speed = self.number(node, PP.liftSpeed, "lift speed [m/s], positive", required=False, positive=True)
        if pose is None or shape is None or mass is None or force is None:
            return None
        gripper = None
        if grip is not None:
            gripper = PlanarGripper(grip_force=grip, lift_height=lift or 0.1, lift_speed=speed or 0.1)
        elif lift is not None or speed is not None:
            self._issue(self.name(node), "pp:liftHeight and pp:liftSpeed describe a gripper: give pp:gripForce [N]")
            return None
        return Robot(
            name=self.name(node), shape=shape, pose=pose, mass=mass, max_force=force, drag=drag or 0.0, gripper=gripper
        )

    def _movable(self, node: URIRef) -> MovableObject | None:
        pose, shape = self.pose(node), self.shape(node)
        mass = self.number(node, PP.mass, "mass [kg], positive", positive=True)
        mu = self.number(node, PP.friction, "floor friction coefficient μ, 0..10", non_negative=True)
        if mu is not None and mu > 10:
            self._issue(self.name(node), f"pp:friction must be at most 10 (μ, unitless), got {mu}", "pp:friction")
            mu = None
        push = self.number(
            node, PP.minPushForce, "force to start it sliding [N], 0 or more", required=False, non_negative=True
        )
        if pose is None or shape is None or mass is None or mu is None:
            return None
        return MovableObject(name=self.name(node), shape=shape, pose=pose, mass=mass, friction=mu, min_push_force=push)

    def _region(self, node: URIRef, movables: set[URIRef]) -> Region | None:
        kinds: set[RegionKind] = set()
        for cls in self.types(node):
            kind = self.graph.value(cls, PP.regionKind)
            if kind is not None:
                kinds.add(RegionKind(str(kind)))
        element = self.name(node)
        owner_node = self._one(node, PP.manipulatableRegionOf)
        owner = None
        if owner_node is not None:
            if owner_node not in movables:
                self._issue(
                    element,
                    f"pp:manipulatableRegionOf {qname(owner_node)} is not a pp:ManipulatableObject of this scenario",
                    "pp:manipulatableRegionOf",
                )
                return None
            owner = self.name(owner_node)
            kinds.add(RegionKind.MANIPULATABLE)
        elif RegionKind.MANIPULATABLE in kinds:
            self._issue(
                element,
                "a pp:ManipulatableRegion needs pp:manipulatableRegionOf: the object pushed from it",
                "pp:manipulatableRegionOf",
            )
            return None
        if not kinds:
            self._issue(
                element,
                "a region must have a kind: type it pp:InitialRegion, pp:GoalRegion, "
                "pp:ManipulatableRegion, pp:CriticalRegion or pp:Corridor",
                "rdf:type",
            )
            return None
        pose, shape = self.pose(node), self.shape(node, allow_disc=False)
        if pose is None or shape is None:
            return None
        return Region(
            name=element, kinds=tuple(sorted(kinds, key=_KIND_RANK.__getitem__)), shape=shape, pose=pose, owner=owner
        )

    def _path(self, node: URIRef, regions: set[URIRef]) -> Path | None:
        element = self.name(node)
        ends: list[str] = []
        for prop in (PP.fromRegion, PP.toRegion):
            value = self._one(node, prop)
            if value is None:
                self._issue(
                    element,
                    f"{qname(prop)} is missing: the region the path {'leaves' if prop == PP.fromRegion else 'reaches'}",
                    qname(prop),
                )
            elif isinstance(value, Literal):
                continue  # reported by check_terms: text where a link belongs
            elif value not in regions:
                self._issue(
                    element,
                    f"{qname(prop)} refers to unknown region {qname(value)} (not a pp:Region of this scenario)",
                    qname(prop),
                )
            else:
                ends.append(self.name(value))
        via = []
        for value in sorted(self.graph.objects(node, PP.via), key=str):
            if isinstance(value, Literal):
                continue  # reported by check_terms
            if value not in regions:
                self._issue(
                    element,
                    f"pp:via refers to unknown region {qname(value)} (not a pp:Region of this scenario)",
                    "pp:via",
                )
            else:
                via.append(self.name(value))
        if len(ends) != 2 or len(via) != len(set(self.graph.objects(node, PP.via))):
            return None
        return Path(name=element, source=ends[0], target=ends[1], via=tuple(via))

    # -- domain --------------------------------------------------------------

    def read_domain(self) -> Domain | None:
        """The task domain from every pp:Predicate and pp:ActionSchema individual."""
        ok = True
        predicates: dict[Node, Predicate] = {}
        for node in self.instances(PP.Predicate):
            predicate = self._predicate(node)
            if predicate is None:
                ok = False
            else:
                predicates[node] = predicate
        actions = []
        for node in self.instances(PP.ActionSchema):
            action = self._action(node, predicates)
            if action is None:
                ok = False
            else:
                actions.append(action)
        if not actions and ok:
            self._issue(
                "pp:ActionSchema",
                "the scenario has no action schemas: add owl:imports "
                "<https://w3id.org/physplan/paper-domain> to its owl:Ontology, or define pp:ActionSchema "
                "individuals",
            )
            ok = False
        domains = self.instances(PP.Domain)
        if len(domains) > 1:
            self._issue("pp:Domain", "more than one pp:Domain: " + ", ".join(self.name(d) for d in domains))
            ok = False
        name = self.name(domains[0]) if domains else "physplan"
        types: list[TypeDeclaration] = []
        for cls in sorted(set(self.graph.subjects(PP.taskType, None)), key=str):
            own = str(self.graph.value(cls, PP.taskType))
            parent = "object"
            for sup in self.graph.objects(cls, RDFS.subClassOf):
                found = self.task_type(sup)
                if found is not None and found != own:
                    parent = found
            if own not in {t.name for t in types}:
                types.append(TypeDeclaration(name=own, parent=parent))
        if not ok:
            return None
        try:
            constants = tuple(TypedObject(name=n, type=t) for n, t in sorted(self.constants.items()))
            return Domain(
                name=name,
                types=tuple(sorted(types, key=lambda t: t.name)),
                constants=constants,
                predicates=tuple(sorted(predicates.values(), key=lambda p: p.name)),
                actions=tuple(actions),
                requirements=(":strips", ":typing"),
            )
        except ValueError as exc:
            self._issue("domain", _first_error(exc))
            return None

    def _predicate(self, node: URIRef) -> Predicate | None:
        element = self.name(node)
        arity = self.integer(node, PP.arity, "number of arguments, 0 or more")
        types: dict[int, str] = {}
        for index in range(1, MAX_ARGS + 1):
            cls = self._one(node, PP[f"argType{index}"])
            if cls is None:
                continue
            found = self.task_type(cls)
            if found is None:
                self._issue(
                    element,
                    f"pp:argType{index} {qname(cls)} is not a class with a pp:taskType "
                    "(e.g. pp:Robot, pp:ManipulatableObject, pp:Region, pp:Path)",
                    f"pp:argType{index}",
                )
                return None
            types[index] = found
        if arity is None:
            return None
        if arity > MAX_ARGS:
            self._issue(element, f"pp:arity {arity} is above the supported {MAX_ARGS} arguments", "pp:arity")
            return None
        if types and sorted(types) != list(range(1, arity + 1)):
            self._issue(
                element,
                f"pp:arity is {arity} but argument types are given for positions "
                f"{sorted(types)} (expected pp:argType1..pp:argType{arity})",
                "pp:arity",
            )
            return None
        return Predicate(name=element, types=tuple(types.get(i, "object") for i in range(1, arity + 1)))

    def _action(self, node: URIRef, predicates: dict[Node, Predicate]) -> ActionSchema | None:
        element = self.name(node)
        ok = True
        params: dict[Node, Parameter] = {}
        indexed: dict[int, Node] = {}
        roles: list[RoleBinding] = []
        kind_text = self.text(node, PP.motionKind) or NO_MOTION
        kind: str | None = None if kind_text == NO_MOTION else kind_text
        spec = self.kinds.get(kind_text)
        if kind is not None and spec is None:
            names = ", ".join(repr(name) for name in (*self.kinds, NO_MOTION))
            self._issue(
                element, f"pp:motionKind {kind_text!r} is not an installed action kind ({names})", "pp:motionKind"
            )
            ok = False
        for pnode in sorted(self.graph.objects(node, PP.parameter), key=str):
            pname = self.name(pnode)
            index = self.integer(pnode, PP.paramIndex, "1-based position of the parameter")
            var = self.text(pnode, PP.varName)
            cls = self._one(pnode, PP.paramType)
            if var is None or not var.startswith("?") or len(var) < 2:
                self._issue(
                    pname,
                    f"pp:varName must be the variable with its leading '?', e.g. \"?r\"; got {var!r}",
                    "pp:varName",
                )
                ok = False
                continue
            ptype = "object"
            if cls is not None:
                found = self.task_type(cls)
                if found is None:
                    self._issue(pname, f"pp:paramType {qname(cls)} is not a class with a pp:taskType", "pp:paramType")
                    ok = False
                    continue
                ptype = found
            if index is None:
                ok = False
                continue
            if index in indexed:
                self._issue(
                    element,
                    f"two parameters have pp:paramIndex {index}: {self.name(indexed[index])} and {pname}",
                    "pp:paramIndex",
                )
                ok = False
                continue
            indexed[index] = pnode
            params[pnode] = Parameter(name=var, type=ptype)
            role = self.text(pnode, PP.role)
            if role is not None:
                allowed = [r.name for r in spec.roles] if spec is not None else role_names(self.kinds)
                if role not in allowed:
                    of = f"a role of kind {kind!r}" if spec is not None else "a role of any installed kind"
                    self._issue(pname, f"pp:role {role!r} is not {of} ({', '.join(allowed)})", "pp:role")
                    ok = False
                else:
                    roles.append(RoleBinding(role=role, parameter=var))
        if ok and sorted(indexed) != list(range(1, len(indexed) + 1)):
            self._issue(element, f"parameter indices {sorted(indexed)} must be 1..{len(indexed)}", "pp:paramIndex")
            ok = False
        groups: dict[str, list[Atom]] = {"pre": [], "neg": [], "add": [], "del": []}
        for prop, group in ((PP.precondition, "pre"), (PP.addEffect, "add"), (PP.deleteEffect, "del")):
            for anode in sorted(self.graph.objects(node, prop), key=str):
                atom = self._atom(anode, element, params, predicates)
                if atom is None:
                    ok = False
                    continue
                negated = self._one(anode, PP.negated)
                if negated is not None and not (isinstance(negated, Literal) and isinstance(negated.toPython(), bool)):
                    self._issue(
                        self.name(anode), f"pp:negated must be true or false (xsd:boolean), got {negated}", "pp:negated"
                    )
                    ok = False
                    continue
                if negated is not None and negated.toPython() is True:
                    if group != "pre":
                        self._issue(self.name(anode), "only a precondition may be pp:negated", "pp:negated")
                        ok = False
                        continue
                    groups["neg"].append(atom)
                else:
                    groups[group].append(atom)
        if not ok:
            return None
        ordered = tuple(params[indexed[i]] for i in sorted(indexed))
        rank = {p.name: i for i, p in enumerate(ordered)}
        roles.sort(key=lambda b: rank.get(b.parameter, len(rank)))
        try:
            return ActionSchema(
                name=element,
                parameters=ordered,
                preconditions=tuple(groups["pre"]),
                negative_preconditions=tuple(groups["neg"]),
                add=tuple(groups["add"]),
                delete=tuple(groups["del"]),
                kind=kind,
                roles=tuple(roles),
            )
        except ValueError as exc:
            self._issue(element, _first_error(exc))
            return None

    def _atom(
        self, node: Node, action: str, params: dict[Node, Parameter], predicates: dict[Node, Predicate]
    ) -> Atom | None:
        element = self.name(node) if isinstance(node, URIRef) else f"an atom of action {action}"
        pnode = self._one(node, PP.predicate)
        if pnode is None:
            self._issue(element, f"atom of action {action} has no pp:predicate", "pp:predicate")
            return None
        if pnode not in predicates:
            if PP.Predicate in self.types(pnode):
                return None  # the predicate itself is broken and already reported
            self._issue(
                element,
                f"atom of action {action}: pp:predicate {qname(pnode)} is not a pp:Predicate"
                f"{_suggest(pnode, set(predicates))}",
                "pp:predicate",
            )
            return None
        predicate = predicates[pnode]
        args: dict[int, str] = {}
        for index in range(1, MAX_ARGS + 1):
            value = self._one(node, PP[f"arg{index}"])
            if value is None:
                continue
            if value in params:
                args[index] = params[value].name
            elif PP.Parameter in self.types(value):
                self._issue(
                    element,
                    f"atom of action {action}: pp:arg{index} {qname(value)} is a parameter of another action",
                    f"pp:arg{index}",
                )
                return None
            else:
                args[index] = self.name(value)  # a constant: a world individual
                self.constants[args[index]] = (
                    self.object_types([value])[0].type if isinstance(value, URIRef) else "object"
                )
        if sorted(args) != list(range(1, len(args) + 1)):
            self._issue(
                element,
                f"atom of action {action}: arguments must be pp:arg1..pp:argN without gaps, got "
                f"positions {sorted(args)}",
                "pp:arg1",
            )
            return None
        if len(args) != predicate.arity:
            self._issue(
                element,
                f"atom of action {action}: predicate {predicate.name} takes {predicate.arity} "
                f"argument{'s' if predicate.arity != 1 else ''}, got {len(args)}",
                "pp:arity",
            )
            return None
        return Atom(predicate=predicate.name, args=tuple(args[i] for i in sorted(args)))

    def read_static_facts(self, predicates: dict[str, int]) -> list[Atom]:
        """Ground atoms asserted with pp:StaticFact / pp:statement."""
        facts = []
        for node in self.instances(PP.StaticFact):
            for anode in sorted(self.graph.objects(node, PP.statement), key=str):
                pnode = self._one(anode, PP.predicate)
                element = self.name(node)
                if pnode is None or self.name(pnode) not in predicates:
                    self._issue(element, "pp:statement needs a pp:predicate that is a pp:Predicate", "pp:predicate")
                    continue
                args = [self._one(anode, PP[f"arg{i}"]) for i in range(1, MAX_ARGS + 1)]
                names = [self.name(a) for a in args if a is not None]
                if len(names) != predicates[self.name(pnode)]:
                    self._issue(
                        element,
                        f"predicate {self.name(pnode)} takes {predicates[self.name(pnode)]} "
                        f"arguments, got {len(names)}",
                        "pp:arity",
                    )
                    continue
                facts.append(Atom(predicate=self.name(pnode), args=tuple(names)))
        return facts

    def object_types(self, nodes: list[URIRef]) -> list[TypedObject]:
        """Task objects with the pp:taskType of their classes."""
        out = []
        for node in nodes:
            found = None
            for cls in self.graph.objects(node, RDF.type):
                found = self.task_type(cls)
                if found is not None:
                    break
            out.append(TypedObject(name=self.name(node), type=found or "object"))
        return out


def _suggest(term: Node, known: set[Node]) -> str:
    """`` (did you mean pp:mass?)`` for a misspelt term."""
    text = str(term)
    base = text.rsplit("#", 1)[0] if "#" in text else text.rsplit("/", 1)[0]
    same_ns = {local_name(k): k for k in known if str(k).startswith(base)}
    pool = same_ns or {local_name(k): k for k in known if str(k).startswith(str(PP))}
    match = difflib.get_close_matches(local_name(term), list(pool), n=1, cutoff=0.6)
    if not match:
        match = [n for n in pool if n.lower() == local_name(term).lower()]
    return f" (did you mean {qname(pool[match[0]])}?)" if match else ""


def _first_error(exc: ValueError) -> str:
    errors = getattr(exc, "errors", None)
    if callable(errors):
        first = errors()[0]
        return str(first.get("msg", exc)).removeprefix("Value error, ")
    return str(exc).splitlines()[0]
