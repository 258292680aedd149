"""Which scene body each PDDL object names: ``d1`` ↔ ``disc1``, ``a`` ↔ ``block_a``, ``rs1`` ↔ ``stick_red1``.

The benchmark names things differently in its PDDL and its XML. The rules read
the names, not a table per problem, so every size of a problem maps the same way.
A name is split into words and numbers (at ``_``, ``-``, a change of case
``cubeA`` and a change between letters and digits ``disc1``); then, best rule first:

1. **same name** — equal once lower-cased, ``-`` read as ``_`` (``peg1`` ↔ ``peg1``,
   ``red-tray`` ↔ ``red_tray``);
2. **same words** — the same words and numbers in another order (``blue-tray`` ↔ ``tray_blue``);
3. **abbreviation** — equal numbers, and the PDDL letters are the start of some
   of the body's words, each used once, in any order: ``d1`` ↔ ``disc1``,
   ``a`` ↔ ``block_a``, ``rs1`` ↔ ``stick_red1`` (red stick), ``gt2`` ↔ ``target_green2``.
   Among abbreviations the one covering more of the body's words wins
   (``a`` names ``block_a``, whose word ``a`` it spells whole, before ``arena``).

A body's mesh file name counts as a second name when no other body uses that
mesh (``cubeA.obj`` for ``block_a``). Each body is named by at most one object.
Pegs keep the benchmark's order: the XML calls them ``peg1``..``peg3`` in the
PDDL's order, which the start state confirms (the discs start on ``peg1`` in both).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from enum import StrEnum
from pathlib import PurePath

from physplan.errors import ScenarioError
from physplan.models import FrozenModel
from pydantic import Field

from physplan_tamp.scene import TampScene

__all__ = ["MappedObject", "MatchRule", "ObjectMapping", "map_objects", "name_tokens"]


class MatchRule(StrEnum):
    """How a PDDL object was matched to a body, best first."""

    SAME_NAME = "same name"
    SAME_WORDS = "same words"
    ABBREVIATION = "abbreviation"


class MappedObject(FrozenModel):
    """One PDDL object and the body it names."""

    pddl: str = Field(description="the PDDL object's name")
    body: str = Field(description="the scene body's name")
    rule: MatchRule = Field(description="the rule that matched them")
    via: str = Field(description="the body name or mesh file name the rule matched")


class ObjectMapping(FrozenModel):
    """PDDL objects → scene bodies, and what could not be mapped."""

    scene: str = Field(description="the XML file the bodies come from")
    mapped: tuple[MappedObject, ...] = Field((), description="one entry per mapped PDDL object, in PDDL order")
    unmapped: tuple[str, ...] = Field((), description="PDDL objects with no body")
    reasons: tuple[str, ...] = Field((), description="why each unmapped object has no body, in unmapped order")
    scene_only: tuple[str, ...] = Field((), description="bodies no PDDL object names (obstacles, furniture)")

    @property
    def messages(self) -> tuple[str, ...]:
        """One sentence per unmapped object: ``PDDL object 'x' has no body in hanoi3.xml; bodies: ...``."""
        return tuple(f"PDDL object {n!r} {r}" for n, r in zip(self.unmapped, self.reasons, strict=True))

    def body(self, pddl: str) -> str:
        """The body ``pddl`` names; ``KeyError`` if it has none."""
        for entry in self.mapped:
            if entry.pddl == pddl:
                return entry.body
        raise KeyError(pddl)

    def pddl(self, body: str) -> str | None:
        """The PDDL object naming ``body``, or None."""
        return next((e.pddl for e in self.mapped if e.body == body), None)

    def bodies(self) -> dict[str, str]:
        """PDDL object → body, for every mapped object."""
        return {e.pddl: e.body for e in self.mapped}

    def require_complete(self, source: str | None = None) -> None:
        """:raises ScenarioError: if some PDDL object has no body: one line, the first such object as the element.

        :param source: the file to name (default: the scene).
        """
        if self.unmapped:
            first = self.unmapped[0]
            more = f" (and {len(self.unmapped) - 1} more unmapped: {', '.join(self.unmapped[1:])})"
            suffix = more if len(self.unmapped) > 1 else ""
            raise ScenarioError(
                f"{self.reasons[0]}{suffix}", source=source or self.scene, element=f"PDDL object {first!r}"
            )


_SPLIT = re.compile(r"[A-Z]+(?=[A-Z][a-z])|[A-Z]?[a-z]+|[A-Z]+|\d+")


def name_tokens(name: str) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """The words (lower case) and numbers of a name: ``stick_red1`` → ``(("stick", "red"), (1,))``."""
    words: list[str] = []
    numbers: list[int] = []
    for token in _SPLIT.findall(name):
        if token.isdigit():
            numbers.append(int(token))
        else:
            words.append(token.lower())
    return tuple(words), tuple(numbers)


def _normal(name: str) -> str:
    return name.lower().replace("-", "_")


def _abbreviation(letters: str, words: Sequence[str]) -> float | None:
    """How much of the used words ``letters`` spells, if it is the starts of distinct ``words`` (any order).

    The score is the share of the used words' letters that ``letters`` covers
    (1.0: whole words), best segmentation; None if no segmentation exists.
    """
    best: float | None = None

    def walk(rest: str, free: tuple[int, ...], covered: int, total: int) -> None:
        nonlocal best
        if not rest:
            score = covered / total if total else 0.0
            best = score if best is None else max(best, score)
            return
        for index in free:
            word = words[index]
            for length in range(min(len(word), len(rest)), 0, -1):
                if word.startswith(rest[:length]):
                    others = tuple(i for i in free if i != index)
                    walk(rest[length:], others, covered + length, total + len(word))

    if letters and len(letters) <= 24:
        walk(letters, tuple(range(len(words))), 0, 0)
    return best


def _match(pddl: str, alias: str) -> tuple[MatchRule, float] | None:
    if _normal(pddl) == _normal(alias):
        return MatchRule.SAME_NAME, 1.0
    p_words, p_numbers = name_tokens(pddl)
    b_words, b_numbers = name_tokens(alias)
    if p_numbers != b_numbers or not p_words:
        return None
    if sorted(p_words) == sorted(b_words):
        return MatchRule.SAME_WORDS, 1.0
    score = _abbreviation("".join(p_words), b_words)
    if score is None:
        return None
    return MatchRule.ABBREVIATION, score


_RANK = {MatchRule.SAME_NAME: 0, MatchRule.SAME_WORDS: 1, MatchRule.ABBREVIATION: 2}


def map_objects(objects: Iterable[str], scene: TampScene) -> ObjectMapping:
    """Map each PDDL object name to a body of ``scene`` (rules in the module docstring).

    :param objects: the problem's objects and the domain's constants, by name.
    :returns: the mapping; objects with no body (or with several equally good
        ones) are ``unmapped``, each with a sentence
        ``PDDL object 'x' has no body in hanoi3.xml; bodies: ...``.
    """
    names = list(dict.fromkeys(objects))
    mesh_users: dict[str, list[str]] = {}
    for obj in scene.objects:
        mesh_users.setdefault(PurePath(obj.mesh_name).stem, []).append(obj.name)
    aliases: list[tuple[str, str]] = [(b.name, b.name) for b in scene.objects]
    aliases += [(users[0], mesh) for mesh, users in mesh_users.items() if len(users) == 1]
    candidates: list[tuple[tuple[int, float], str, str, MatchRule, str]] = []
    for pddl in names:
        for body, alias in aliases:
            found = _match(pddl, alias)
            if found is not None:
                rule, score = found
                candidates.append(((_RANK[rule], -score), pddl, body, rule, alias))
    candidates.sort(key=lambda c: c[0])
    taken_bodies: set[str] = set()
    chosen: dict[str, MappedObject] = {}
    ambiguous: dict[str, list[str]] = {}
    for rank, pddl, body, rule, alias in candidates:
        if pddl in chosen or pddl in ambiguous or body in taken_bodies:
            continue
        rivals = sorted(
            {c[2] for c in candidates if c[1] == pddl and c[0] == rank and c[2] not in taken_bodies and c[2] != body}
        )
        if rivals:
            ambiguous[pddl] = [body, *rivals]
            continue
        chosen[pddl] = MappedObject(pddl=pddl, body=body, rule=rule, via=alias)
        taken_bodies.add(body)
    all_bodies = ", ".join(scene.names)
    unmapped = [n for n in names if n not in chosen]
    reasons = [
        f"names several bodies of {scene.file_name} equally well: {', '.join(ambiguous[name])}"
        if name in ambiguous
        else f"has no body in {scene.file_name}; bodies: {all_bodies}"
        for name in unmapped
    ]
    return ObjectMapping(
        scene=scene.source,
        mapped=tuple(chosen[n] for n in names if n in chosen),
        unmapped=tuple(unmapped),
        reasons=tuple(reasons),
        scene_only=tuple(b for b in scene.names if b not in taken_bodies),
    )
