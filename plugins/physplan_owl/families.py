"""Scenario families written in the physplan ontology: worlds that grow with their parameters.

The family ``corridors`` (:class:`Corridors`) lays R rooms out in series from
west to east, separated by R − 1 walls; each wall has K corridors, each
corridor blocked by boxes. The robot starts in the west room, the goal is in
the east room, and every way through is one task plan, so the number of plans
multiplies wall by wall (K^(R−1) with one box per corridor).

**A corridor with one box** (``boxes = 1``): the box sits in the gap of the
wall; its manipulatable region is west of it, and pushing it east clears the
corridor (the paper's box C). **With two boxes** (``boxes = 2``) a second box
sits in that manipulatable region (the paper's box A in front of box B) and
must be pushed north or south out of it first: from its north side always,
and from its south side too when the corridor is *two-way* (drawn from the
seed), which doubles that corridor's plans. ``mixed = True`` draws each
corridor's number of boxes between 1 and ``boxes``, so plans through one wall
differ in length (what the default horizon must not cut).

**Paths** (task level): from the start to the push regions of every corridor
of the first wall; from every corridor of wall w, through it, to the push
regions of every corridor of wall w + 1; from every corridor of the last wall
to the goal. Pushing a corridor's box opens the paths through it.

**Drawn from the seed**: each box's mass and friction (some boxes are too
heavy for the robot: a push its kind refuses from every state), each
corridor's position along its wall (the routes differ in length), which
corridors are two-way, and which are *blocked*: a pillar stands just past the
corridor's far end, so its box cannot be pushed out and every plan through it
fails in physics, though the task level cannot tell (the motion planner
searches its whole budget before it gives up). Traps stand behind the first
wall unless ``first_wall_traps``: plans reach those from many states, and
each state is a new failure for a search that plays every plan; a trap in the
first wall is met from the initial state only, once in either search mode.
The same parameters and seed give the same file, byte for byte.

Units are SI (m, kg, N, N·s/m); numbers are written as ``xsd:decimal``.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict, Field, model_validator

__all__ = ["Corridors", "CorridorsOptions", "corridors"]

ROOM_WIDTH = 5.0
"""West-to-east extent of a room [m] (walls are this far apart)."""
WALL = 0.3
"""Wall thickness [m]."""
GAP = 1.0
"""Width of a corridor's gap in its wall [m]."""
BOX = 0.5
"""Side of every box [m]."""
ROBOT_MAX_FORCE = 40.0
"""The robot's largest force [N] (two-rooms')."""
G = 9.81


class CorridorsOptions(BaseModel):
    """The parameters of the ``corridors`` family (``physplan generate corridors --rooms 3 ...``)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    rooms: int = Field(3, ge=2, le=8, description="rooms in series, R (R − 1 walls) [-]")
    corridors: int = Field(3, ge=1, le=12, description="corridors in each wall, K [-]")
    boxes: int = Field(1, ge=1, le=2, description="boxes blocking each corridor, B (1 or 2) [-]")
    mixed: bool = Field(False, description="draw each corridor's number of boxes between 1 and B")
    heavy: float = Field(0.15, ge=0, le=1, description="probability that a box is too heavy for the robot to push [-]")
    two_way: float = Field(
        0.5, ge=0, le=1, description="probability that a corridor's second box can be pushed both ways [-]"
    )
    blocked: float = Field(
        0.1,
        ge=0,
        le=1,
        description="probability that a pillar past a corridor's far end keeps its box from being pushed out "
        "(a wall always keeps one corridor unblocked) [-]",
    )
    first_wall_traps: bool = Field(
        False,
        description="let corridors of the first wall be blocked too (by default only those behind it are: a "
        "trap in the first wall is met from the initial state alone, once, whatever the search)",
    )

    @model_validator(mode="after")
    def _mixed_needs_boxes(self) -> CorridorsOptions:
        if self.mixed and self.boxes < 2:
            raise ValueError("mixed corridors need boxes = 2 (each corridor draws 1 or 2 boxes)")
        return self


def _d(value: float) -> str:
    """An ``xsd:decimal`` literal (Turtle writes ``1.0`` as a decimal), rounded to the millimetre/gram."""
    text = f"{value:.3f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


@dataclass(frozen=True)
class _Corridor:
    wall: int
    index: int
    y: float
    boxes: int
    two_way: bool
    blocked: bool = False

    @property
    def name(self) -> str:
        return f"w{self.wall}c{self.index}"


class Corridors:
    """The ``corridors`` family (:class:`~physplan.plugin.protocols.ScenarioFamily`): R rooms, K corridors
    per wall, B boxes per corridor; see the module docs.

    :param options: the family's parameters, validated.
    """

    name = "corridors"
    suffix = ".ttl"

    def __init__(self, options: CorridorsOptions | None = None, **fields: object) -> None:
        self.options = options if options is not None else CorridorsOptions.model_validate(fields)

    @property
    def pitch(self) -> float:
        """North-south distance between neighbouring corridors [m] (room for a box pushed aside)."""
        return 1.6 if self.options.boxes == 1 else 3.2

    def generate(self, seed: int) -> str:
        """The scenario file (Turtle) of these parameters and ``seed``: a pure function of both."""
        opts = self.options
        rng = random.Random(f"physplan-corridors:{seed}:{opts.model_dump_json()}")
        rooms, k = opts.rooms, opts.corridors
        pitch = self.pitch
        height = round(k * pitch + 1.0, 2)
        width = rooms * ROOM_WIDTH
        walls = rooms - 1
        corridors: list[list[_Corridor]] = []
        for w in range(1, walls + 1):
            row = []
            for i in range(1, k + 1):
                jitter = rng.uniform(-0.15, 0.15) * pitch
                y = round(0.5 + pitch * (i - 0.5) + jitter, 2)
                boxes = rng.randint(1, opts.boxes) if opts.mixed else opts.boxes
                two_way = boxes == 2 and rng.random() < opts.two_way
                blocked = rng.random() < opts.blocked and (w > 1 or opts.first_wall_traps)
                row.append(_Corridor(w, i, y, boxes, two_way, blocked))
            corridors.append(row)
        # Keep one way through every wall open: a blocked corridor is a trap, not a wall.
        for row in corridors:
            if all(c.blocked for c in row):
                middle = min(row, key=lambda c: abs(c.y - height / 2))
                row[row.index(middle)] = _Corridor(middle.wall, middle.index, middle.y, middle.boxes, middle.two_way)
        iri = f"https://w3id.org/physplan/scenarios/corridors-r{rooms}-k{k}-b{opts.boxes}-s{seed}"
        out: list[str] = [
            f"# Generated by physplan: family 'corridors', seed {seed}, {opts.model_dump_json()}.",
            f"# {rooms} rooms in series, {walls} walls of {k} corridors; boxes per corridor: "
            + ("1 or 2" if opts.mixed else str(opts.boxes))
            + ".",
            "",
            "@prefix pp:   <https://w3id.org/physplan/onto#> .",
            "@prefix owl:  <http://www.w3.org/2002/07/owl#> .",
            "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .",
            f"@prefix :     <{iri}#> .",
            "",
            f"<{iri}> a owl:Ontology ;",
            "    owl:imports <https://w3id.org/physplan/paper-domain> ;",
            f'    rdfs:comment "corridors family: {rooms} rooms, {k} corridors per wall, seed {seed}." .',
            "",
            f":floor a pp:Workspace ; pp:minX 0.0 ; pp:maxX {_d(width)} ; pp:minY 0.0 ; pp:maxY {_d(height)} .",
            f":robot a pp:Robot ; pp:x 1.5 ; pp:y {_d(height / 2)} ; pp:radius 0.2 ;",
            f"    pp:mass 10.0 ; pp:maxForce {_d(ROBOT_MAX_FORCE)} ; pp:drag 5.0 .",
            f":start a pp:InitialRegion ; pp:x 1.5 ; pp:y {_d(height / 2)} ; pp:sizeX 1.0 ; pp:sizeY 1.0 .",
            f":goal a pp:GoalRegion ; pp:x {_d(width - 1.5)} ; pp:y {_d(height / 2)} ; pp:sizeX 1.0 ; pp:sizeY 1.0 .",
            "",
        ]
        for row in corridors:
            out.extend(self._wall(row, height))
        for row in corridors:
            for corridor in row:
                out.extend(self._corridor(corridor, rng))
        out.extend(self._paths(corridors))
        return "\n".join(out) + "\n"

    # -- pieces ---------------------------------------------------------------------------

    def _wall(self, row: list[_Corridor], height: float) -> list[str]:
        """The fixed segments of one wall, leaving a gap at each corridor."""
        x = row[0].wall * ROOM_WIDTH
        edges = [0.0]
        for corridor in row:
            edges.extend((corridor.y - GAP / 2, corridor.y + GAP / 2))
        edges.append(height)
        edges = [round(e, 2) for e in edges]  # centre and size exact in decimals: the segment stays inside
        lines = []
        for j in range(0, len(edges), 2):
            low, high = edges[j], edges[j + 1]
            if high - low > 1e-6:
                lines.append(
                    f":wall{row[0].wall}_{j // 2} a pp:FixedObject ; pp:x {_d(x)} ; pp:y {_d((low + high) / 2)} ; "
                    f"pp:sizeX {_d(WALL)} ; pp:sizeY {_d(high - low)} ."
                )
        return lines

    def _box(self, name: str, x: float, y: float, rng: random.Random) -> str:
        heavy = rng.random() < self.options.heavy
        friction = round(rng.uniform(0.3, 0.6), 2)
        if heavy:
            mass = round(rng.uniform(1.15, 2.0) * ROBOT_MAX_FORCE / (friction * G), 1)
        else:
            mass = round(rng.uniform(0.5, 0.8 * ROBOT_MAX_FORCE / (friction * G)), 1)
            mass = min(mass, 8.0)
        return (
            f":{name} a pp:ManipulatableObject ; pp:x {_d(x)} ; pp:y {_d(y)} ; pp:sizeX {_d(BOX)} ; "
            f"pp:sizeY {_d(BOX)} ; pp:mass {_d(mass)} ; pp:friction {_d(friction)} ."
        )

    def _corridor(self, c: _Corridor, rng: random.Random) -> list[str]:
        x, y, n = c.wall * ROOM_WIDTH, c.y, c.name
        lines = [
            self._box(f"box_{n}", x, y, rng),
            f":corridor_{n} a pp:Corridor ; pp:x {_d(x + 0.125)} ; pp:y {_d(y)} ; pp:sizeX 1.05 ; pp:sizeY 1.0 .",
        ]
        if c.blocked:
            # West face 0.6 m past the wall's centre: the box can move 0.35 m east, it must move 0.9 m.
            lines.append(
                f":pillar_{n} a pp:FixedObject ; pp:x {_d(x + 0.8)} ; pp:y {_d(y)} ; pp:sizeX 0.4 ; pp:sizeY 1.2 ."
            )
        manip = f":m_{n} a pp:ManipulatableRegion"
        if c.boxes == 2:
            manip += ", pp:CriticalRegion"
        lines.append(f"{manip} ; pp:manipulatableRegionOf :box_{n} ; pp:x {_d(x - 0.8)} ; pp:y {_d(y)} ; ")
        lines[-1] += "pp:sizeX 0.8 ; pp:sizeY 1.0 ."
        if c.boxes == 2:
            bx = x - 0.75
            lines.append(self._box(f"box_{n}a", bx, y, rng))
            lines.append(
                f":m_{n}n a pp:ManipulatableRegion ; pp:manipulatableRegionOf :box_{n}a ; "
                f"pp:x {_d(bx)} ; pp:y {_d(y + 1.0)} ; pp:sizeX 0.8 ; pp:sizeY 0.8 ."
            )
            if c.two_way:
                lines.append(
                    f":m_{n}s a pp:ManipulatableRegion ; pp:manipulatableRegionOf :box_{n}a ; "
                    f"pp:x {_d(bx)} ; pp:y {_d(y - 1.0)} ; pp:sizeX 0.8 ; pp:sizeY 0.8 ."
                )
        return lines

    @staticmethod
    def _entries(c: _Corridor) -> list[str]:
        """The regions a path into corridor ``c`` ends in: where the robot pushes from first."""
        if c.boxes == 1:
            return [f"m_{c.name}"]
        return [f"m_{c.name}n", *([f"m_{c.name}s"] if c.two_way else [])]

    def _paths(self, corridors: list[list[_Corridor]]) -> list[str]:
        lines = [""]
        count = 0

        def path(start: str, end: str, via: str | None = None) -> None:
            nonlocal count
            count += 1
            through = f" ; pp:via :{via}" if via else ""
            lines.append(f":p{count} a pp:Path ; pp:fromRegion :{start} ; pp:toRegion :{end}{through} .")

        for c in corridors[0]:
            for entry in self._entries(c):
                path("start", entry)
        for w, row in enumerate(corridors):
            for c in row:
                if c.boxes == 2:
                    for entry in self._entries(c):
                        path(entry, f"m_{c.name}")
                if w + 1 == len(corridors):
                    targets = ["goal"]
                else:
                    targets = [e for n in corridors[w + 1] for e in self._entries(n)]
                for target in targets:
                    path(f"m_{c.name}", target, via=f"corridor_{c.name}")
        return lines


def corridors(**fields: object) -> Corridors:
    """The ``corridors`` family with ``fields`` as its parameters (:class:`CorridorsOptions`)."""
    return Corridors(CorridorsOptions.model_validate(fields))
