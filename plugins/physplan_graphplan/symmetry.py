"""Object symmetries of a grounded task: interchangeable objects, canonical goal sets, orbit weights.

Two objects are *interchangeable* when swapping them everywhere (a
transposition) maps the initial state onto itself and, for the goal group,
every goal alternative onto itself; they must have the same declared type and
not be domain constants. Interchangeability is an equivalence relation (if
``(a b)`` and ``(b c)`` are symmetries, so is ``(a c) = (a b)(b c)(a b)``), so
its classes — the *cells* — generate the group of all permutations within
cells (a Young subgroup of the task's automorphisms). Gripper's balls and
grippers, miconic's passengers with the same origin and destination, logistics
packages with the same start (and goal) form cells.

Uses:

- **Canonical goal sets.** :meth:`Symmetry.canonical_facts` relabels the cell
  objects of a fact set by colour refinement (an object's colour is refined by
  the facts it occurs in and the colours of the objects it shares them with), then
  by name within a colour, and returns the relabelled set with the permutation.
  Goal sets in one orbit usually get the same representative; when refinement
  leaves a tie that is not a symmetry the representatives may differ, which costs
  sharing, never correctness: the representative is always an image of the set
  under a symmetry, so what holds for one holds for the other.
- **Orbit weights.** :meth:`Symmetry.choice_key` gives a set of ground actions a
  key that is equal only for sets related by a permutation within the given cells;
  counting groups the choices of a search step by key and follows one per group
  with the group's size as weight (see the all-plans search).

Permutations are tuples mapping object index to object index.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

from physplan.models import Domain, Problem

from physplan_graphplan.grounding import GroundTask, bits

__all__ = ["Symmetry"]

Perm = tuple[int, ...]

_WORTHWHILE = 6
"""Below this group order (e.g. one pair of interchangeable objects) canonicalising costs more than it saves."""


def _cells(
    objects: Sequence[str],
    types: dict[str, str],
    fixed: set[str],
    sets: Sequence[frozenset[tuple[str, tuple[str, ...]]]],
) -> list[list[int]]:
    """Classes of objects whose transposition maps every atom set of ``sets`` onto itself."""
    index = {o: i for i, o in enumerate(objects)}
    mentions: dict[str, list[tuple[int, tuple[str, tuple[str, ...]]]]] = {o: [] for o in objects}
    for n, atoms in enumerate(sets):
        for atom in atoms:
            for arg in set(atom[1]):
                if arg in mentions:
                    mentions[arg].append((n, atom))

    def swaps(a: str, b: str) -> bool:
        def image(atom: tuple[str, tuple[str, ...]]) -> tuple[str, tuple[str, ...]]:
            return atom[0], tuple(b if x == a else a if x == b else x for x in atom[1])

        for o in (a, b):
            for n, atom in mentions[o]:
                if image(atom) not in sets[n]:
                    return False
        return True

    cells: list[list[int]] = []
    by_type: dict[str, list[str]] = {}
    for o in objects:
        if o not in fixed:
            by_type.setdefault(types[o], []).append(o)
    for members in by_type.values():
        groups: list[list[str]] = []
        for o in members:
            for group in groups:
                if swaps(group[0], o):
                    group.append(o)
                    break
            else:
                groups.append([o])
        cells.extend(sorted(index[o] for o in g) for g in groups if len(g) > 1)
    return cells


class Symmetry:
    """The interchangeable objects of a grounded task and the permutations they give.

    :param task: the grounded task.
    :param domain: its domain (for types and constants).
    :param problem: its problem (for the initial state and the goal).
    """

    def __init__(self, task: GroundTask, domain: Domain, problem: Problem) -> None:
        declared: dict[str, str] = {}
        for obj in (*domain.constants, *problem.objects):
            declared.setdefault(obj.name, obj.type)
        self.objects = sorted(declared)
        self.index = {o: i for i, o in enumerate(self.objects)}
        constants = {c.name for c in domain.constants}
        init = frozenset((a.predicate, a.args) for a in problem.init)
        goals = [frozenset((a.predicate, a.args) for a in alternative) for alternative in problem.goal]
        self.init_cells = _cells(self.objects, declared, constants, [init])
        self.goal_cells = _cells(self.objects, declared, constants, [init, *goals])
        self.task = task
        n = len(self.objects)
        cell_of = [-1] * n
        # goal sets are canonicalised under the goal group: the init group only adds
        # permutations that the goal sets met in a backward search distinguish anyway
        self.cells = self.goal_cells
        for c, cell in enumerate(self.cells):
            for o in cell:
                cell_of[o] = c
        self.cell_of = cell_of
        # facts and ops as (name, object indices), with lookups back to their ids
        self.fact_args: list[tuple[str, tuple[int, ...]]] = []
        for text in task.facts:
            self.fact_args.append(self._parse(text))
        self.fact_id = {fa: i for i, fa in enumerate(self.fact_args)}
        self.op_args = [(op.action.name, tuple(self.index[a] for a in op.action.args)) for op in task.ops]
        self.op_id = {oa: i for i, oa in enumerate(self.op_args)}
        self.num_facts = len(task.facts)
        # per fact: the positions of cell objects, and a shape id ignoring which cell member they are
        self.fact_cell_args: list[tuple[int, ...]] = []
        shapes: dict[tuple[object, ...], int] = {}
        self.fact_shape: list[int] = []
        for name, args in self.fact_args:
            self.fact_cell_args.append(tuple(a for a in args if cell_of[a] >= 0))
            shape = (name, *(("cell", cell_of[a]) if cell_of[a] >= 0 else a for a in args))
            self.fact_shape.append(shapes.setdefault(shape, len(shapes)))
        self.fact_positions = [tuple(p for p, a in enumerate(args) if cell_of[a] >= 0) for _, args in self.fact_args]
        self.movable = 0
        """Bitset of the facts that mention a cell object (the others map to themselves)."""
        for f, cell_args in enumerate(self.fact_cell_args):
            if cell_args:
                self.movable |= 1 << f
        orbit = 1
        for cell in self.cells:
            orbit *= math.factorial(len(cell))
        self.group_order = orbit
        """The order of the goal group (a product of factorials)."""
        self.active = orbit >= _WORTHWHILE
        """Whether canonicalising goal sets pays: the goal group has at least ``_WORTHWHILE`` elements."""
        self._cache: dict[int, tuple[int, Perm | None]] = {}

    def _parse(self, text: str) -> tuple[str, tuple[int, ...]]:
        negated = text.startswith("(not ")
        inner = text[5:-1] if negated else text
        words = inner[1:-1].split(" ")
        name = ("not " if negated else "") + words[0]
        return name, tuple(self.index[w] for w in words[1:])

    # -- permutations of facts and actions ------------------------------------------

    def map_fact(self, fact: int, perm: Perm) -> int:
        """The fact ``perm`` maps ``fact`` to."""
        name, args = self.fact_args[fact]
        return self.fact_id[name, tuple(perm[a] for a in args)]

    def map_facts(self, facts: int, perm: Perm) -> int:
        """The image of a fact bitset."""
        fixed = facts & ~self.movable
        result = fixed
        for f in bits(facts & self.movable):
            result |= 1 << self.map_fact(f, perm)
        return result

    def map_op(self, op: int, perm: Perm) -> int:
        """The ground action (index) ``perm`` maps ``op`` to."""
        name, args = self.op_args[op]
        return self.op_id[name, tuple(perm[a] for a in args)]

    def map_nodes(self, nodes: int, perm: Perm) -> int:
        """The image of a bitset of planning-graph nodes (no-ops are facts, then the actions)."""
        nf = self.num_facts
        result = self.map_facts(nodes & ((1 << nf) - 1), perm)
        for u in bits(nodes >> nf):
            result |= 1 << (nf + self.map_op(u, perm))
        return result

    @staticmethod
    def inverse(perm: Perm) -> Perm:
        """The inverse permutation."""
        inv = [0] * len(perm)
        for i, j in enumerate(perm):
            inv[j] = i
        return tuple(inv)

    def unmap_facts(self, facts: int, perm: object) -> int:
        """The preimage under ``perm`` (as returned by :meth:`canonical_facts`) of a fact bitset."""
        assert isinstance(perm, tuple)
        return self.map_facts(facts, self.inverse(perm))

    def unmap_layout(self, layout: list[int], perm: object) -> list[int]:
        """The preimage of a layout (node bitsets per level)."""
        assert isinstance(perm, tuple)
        inv = self.inverse(perm)
        return [self.map_nodes(nodes, inv) for nodes in layout]

    # -- canonical forms -----------------------------------------------------------

    def canonical_facts(self, facts: int) -> tuple[int, Perm | None]:
        """A representative of ``facts``' orbit and a permutation taking ``facts`` to it (None: identity)."""
        cached = self._cache.get(facts)
        if cached is not None:
            return cached
        movable = facts & self.movable
        if not movable:
            result: tuple[int, Perm | None] = (facts, None)
        else:
            perm = self._relabel(list(bits(movable)), self.cells)
            result = (self.map_facts(facts, perm), perm)
        if len(self._cache) < 500_000:
            self._cache[facts] = result
        return result

    def _relabel(self, facts: Iterable[int], cells: Sequence[Sequence[int]]) -> Perm:
        """A permutation within ``cells`` sending the objects of ``facts`` to canonical slots."""
        cell_of = self.cell_of
        colour: dict[int, int] = {}
        occurs: dict[int, list[int]] = {}
        fact_list = list(facts)
        for f in fact_list:
            for a in self.fact_cell_args[f]:
                occurs.setdefault(a, []).append(f)
        for a in occurs:
            colour[a] = cell_of[a]
        fact_args = self.fact_args
        positions = self.fact_positions
        shape = self.fact_shape
        distinct = len(set(colour.values()))
        for _ in range(len(occurs)):
            signature: dict[int, tuple[object, ...]] = {}
            for a, fs in occurs.items():
                entries = []
                for f in fs:
                    args = fact_args[f][1]
                    entries.append(
                        (
                            shape[f],
                            tuple(p for p in positions[f] if args[p] == a),
                            tuple(colour[args[p]] for p in positions[f] if args[p] != a),
                        )
                    )
                entries.sort()
                signature[a] = (colour[a], tuple(entries))
            ranks = {s: r for r, s in enumerate(sorted(set(signature.values())))}
            colour = {a: ranks[signature[a]] for a in occurs}
            count = len(ranks)
            if count == distinct:
                break
            distinct = count
        perm = list(range(len(self.objects)))
        for cell in cells:
            present = [o for o in cell if o in occurs]
            if not present:
                continue
            present.sort(key=lambda o: (colour[o], o))
            absent = [o for o in cell if o not in occurs]
            for slot, o in zip(cell, present + absent, strict=True):
                perm[o] = slot
        return tuple(perm)

    # -- orbit weights ---------------------------------------------------------------

    def choice_key(self, ops: Sequence[int], cells: Sequence[frozenset[int]]) -> tuple[object, ...]:
        """A key of the action set ``ops`` equal only for sets related by a permutation within ``cells``.

        Objects of a cell are renamed in order of first occurrence, the actions
        being taken in the order of their shape (name and arguments, cell members blanked).
        """
        cell_index: dict[int, int] = {}
        for number, cell in enumerate(cells):
            for o in cell:
                cell_index[o] = number
        shaped = []
        for u in ops:
            name, args = self.op_args[u]
            shape = tuple((0, cell_index[a]) if a in cell_index else (1, a) for a in args)
            shaped.append(((name, shape), args))
        shaped.sort()
        rename: dict[int, int] = {}
        counters: dict[int, int] = {}
        key = []
        for (name, _), args in shaped:
            renamed = []
            for a in args:
                which = cell_index.get(a)
                if which is None:
                    renamed.append(a)
                    continue
                if a not in rename:
                    rename[a] = counters.get(which, 0)
                    counters[which] = rename[a] + 1
                renamed.append(-1 - 1000 * which - rename[a])
            key.append((name, tuple(renamed)))
        return tuple(key)
