"""Classic GraphPlan solution extraction with learnt nogoods: can goal set G hold at level k?

This is the test behind the paper's horizon rule (the first level at which a
goal can be *extracted*) and the pruning oracle of the all-plans search: a goal
set it proves unreachable at level ``k`` is never searched there again.

The search is GraphPlan's backward search, one level at a time: each goal of
``G`` (fewest achievers first) gets an achiever at level ``k`` — its no-op or an
action that adds it, pairwise non-mutex; a goal some chosen action already adds
is covered — and the preconditions of the chosen nodes form the subgoal set at
level ``k-1``. Two additions make it fast where the plain search is hopeless:

- **Conflict-directed backjumping.** A failure is explained by the goals whose
  choices caused it (a mutex with an earlier choice, or the chosen nodes whose
  preconditions make up the subgoals' own explanation one level down); the
  search jumps back to the latest goal of the explanation instead of trying the
  alternatives of goals that played no part.
- **Minimal nogoods, looked up by subset** (explanation-based learning, Kambhampati
  2000). When ``G`` fails at ``k``, the goals of the explanation form a subset
  ``N ⊆ G`` that fails at ``k`` on its own; it is memoised, and any later goal set
  that contains ``N`` fails at once. A goal set that fails at ``k`` also fails at
  every lower level (the graph only grows), so a nogood of level ``k`` answers
  queries at every level ≤ ``k``.

With a :class:`~physplan_graphplan.symmetry.Symmetry` the goal sets are mapped
into a canonical representative of their orbit under the problem's object
symmetries first, so the search proves one goal set per orbit.

Everything is iterative (an explicit stack of frames), so no horizon reaches
Python's recursion limit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from physplan_graphplan.graph import PlanningGraph
from physplan_graphplan.grounding import bits
from physplan_graphplan.symmetry import Symmetry

__all__ = ["Extractor", "NogoodTable"]


class NogoodTable:
    """Goal sets (fact bitsets) known to fail, each with the highest level it is known to fail at,
    looked up by subset.

    A query (level ``k``, goal set ``G``) asks for a nogood ``N ⊆ G`` of level ≥ ``k``.
    Nogoods are numbered; per fact, a bitset of the nogoods containing it. ``N ⊆ G``
    holds when ``N`` contains none of the facts outside ``G``, so a query clears the
    nogoods of each outside fact from the candidates (the nogoods of level ≥ ``k``,
    also a bitset) and stops as soon as none is left.
    """

    __slots__ = ("_at_least", "_has", "_items", "_levels", "_order", "_ordered", "_ordered_facts", "facts")

    def __init__(self) -> None:
        self._items: list[int] = []
        self._levels: list[int] = []
        self._has: dict[int, int] = {}
        self._at_least: list[int] = []
        self._order: list[int] = []
        self._ordered = 0
        self._ordered_facts = 0
        self.facts = 0
        """Every fact of some nogood."""

    def __len__(self) -> int:
        return len(self._items)

    def add(self, nogood: int, level: int = 0) -> None:
        """File ``nogood`` (a non-empty fact bitset) as failing at ``level`` and below."""
        i = len(self._items)
        bit = 1 << i
        self._items.append(nogood)
        self._levels.append(level)
        has = self._has
        for f in bits(nogood):
            has[f] = has.get(f, 0) | bit
        self.facts |= nogood
        at_least = self._at_least
        while len(at_least) <= level:
            at_least.append(0)
        for j in range(level + 1):
            at_least[j] |= bit

    def find(self, goals: int, level: int = 0) -> int:
        """A filed nogood of level ≥ ``level`` contained in ``goals``, or 0."""
        at_least = self._at_least
        if level >= len(at_least):
            return 0
        candidates = at_least[level]
        if not candidates:
            return 0
        has = self._has
        items = self._items
        outside = self.facts & ~goals
        if self._ordered * 2 < len(items) or self._ordered_facts != self.facts:
            # the facts in most nogoods first, so candidates run out early
            self._order = sorted(has, key=lambda f: -has[f].bit_count())
            self._ordered = len(items)
            self._ordered_facts = self.facts
        tried = 0
        for f in self._order:  # every fact of a nogood: the order is rebuilt when a new one appears
            if not outside >> f & 1:
                continue
            candidates ^= candidates & has[f]  # clears has[f]'s bits; ``&= ~`` takes CPython's slow negative path
            if not candidates:
                return 0
            tried += 1
            if not tried & 3 and candidates.bit_count() <= 8:
                # few left: test them directly instead of clearing the remaining facts
                while candidates:
                    low = candidates & -candidates
                    candidates ^= low
                    nogood = items[low.bit_length() - 1]
                    if not nogood & ~goals:
                        return nogood
                return 0
        return items[(candidates & -candidates).bit_length() - 1]

    def nogoods(self, level: int = 0) -> list[int]:
        """Every filed nogood of level ≥ ``level``."""
        return [n for n, lv in zip(self._items, self._levels, strict=True) if lv >= level]

    def count(self, level: int) -> int:
        """How many nogoods were filed at exactly ``level``."""
        return sum(1 for lv in self._levels if lv == level)


@dataclass
class _LevelData:
    """What the search needs of action level ``k``: candidate achievers and mutexes."""

    below: int
    nodes: int
    mutex: dict[int, int]
    candidates: dict[int, int] = field(default_factory=dict)


class _Frame:
    """The assignment search for one (level, goal set), in the goal set's canonical numbering.

    Variables are the goals in ``order``. For variable ``p``: ``node_of[p]`` is the
    node chosen (-1 unassigned, -2 covered by an earlier choice), ``left[p]`` the
    candidates not tried yet (a node bitset: the no-op first, as it has the lowest
    id), ``conf[p]`` the earlier variables blamed for its failed values and
    ``inv[p]`` every variable involved in those failures (bitsets of positions);
    ``chosen``/``blocked``/``covered``/``need`` hold the state before ``p`` was assigned.
    """

    __slots__ = (
        "blocked",
        "cands",
        "chosen",
        "conf",
        "covered",
        "data",
        "inv",
        "k",
        "key",
        "left",
        "need",
        "node_of",
        "order",
        "perm",
        "sub",
    )

    def __init__(  # noqa: PLR0917  (one frame's whole state)
        self, k: int, key: int, perm: object, data: _LevelData, order: list[int], cands: list[int]
    ) -> None:
        m = len(order)
        self.k = k
        self.key = key
        self.perm = perm
        self.data = data
        self.order = order
        self.cands = cands
        self.left = [0] * m
        self.node_of = [-1] * m
        self.conf = [0] * m
        self.inv = [0] * m
        self.chosen = [0] * (m + 1)
        self.blocked = [0] * (m + 1)
        self.covered = [0] * (m + 1)
        self.need = [0] * (m + 1)
        self.sub = 0
        """The subgoals of the complete assignment (valid after ``_COMPLETE``)."""


_COMPLETE = -1


class Extractor:
    """GraphPlan extraction with backjumping and subset-memoised nogoods, shared by every query.

    :param graph: the planning graph (expanded on demand).
    :param symmetry: object symmetries of the problem (goal sets are canonicalised with them), or None.
    """

    def __init__(self, graph: PlanningGraph, symmetry: Symmetry | None = None) -> None:
        self.graph = graph
        self.symmetry = symmetry if symmetry is not None and symmetry.active else None
        self.nogoods = NogoodTable()
        """Every nogood learnt, with its level (canonical numbering when symmetries are used)."""
        self._solved: list[dict[int, list[int]]] = []
        self._hits: list[dict[int, int]] = []
        """Per level: goal sets found to contain a nogood (a nogood stays one, so hits can be cached)."""
        self._levels: dict[int, _LevelData] = {}
        self._answers: list[dict[int, bool]] = []
        self.frames = 0
        """How many goal sets were searched (not answered from the tables)."""

    # -- tables ------------------------------------------------------------------

    def _solved_at(self, k: int) -> dict[int, list[int]]:
        while len(self._solved) <= k:
            self._solved.append({})
        return self._solved[k]

    def known_nogood(self, k: int, goals: int) -> bool:
        """Whether a memoised nogood (of level ``k`` or higher) proves ``goals`` unreachable at ``k``."""
        key = goals
        if self.symmetry is not None:
            key = self.symmetry.canonical_facts(goals)[0]
        return bool(self._lookup(k, key))

    def _lookup(self, k: int, key: int) -> int:
        hits = self._hits
        while len(hits) <= k:
            hits.append({})
        found = hits[k].get(key)
        if found is not None:
            return found
        found = self.nogoods.find(key, k)
        if found and len(hits[k]) < 2_000_000:
            hits[k][key] = found
        return found

    def _data(self, k: int) -> _LevelData:
        stable = self.graph.stable_level(k)
        data = self._levels.get(stable)
        if data is None:
            level = self.graph.level(stable)
            assert level.node_mutex is not None
            data = _LevelData(below=self.graph.level(stable - 1).facts, nodes=level.nodes, mutex=level.node_mutex)
            self._levels[stable] = data
        return data

    def _candidates(self, data: _LevelData, fact: int) -> int:
        found = data.candidates.get(fact)
        if found is None:
            graph = self.graph
            found = graph.adders[fact] & data.nodes & graph.op_nodes
            if data.below >> fact & 1:
                found |= 1 << fact
            data.candidates[fact] = found
        return found

    # -- queries -------------------------------------------------------------------

    def solvable(self, k: int, goals: int) -> bool:
        """Whether ``goals`` (present and pairwise non-mutex at level ``k``) can be extracted at ``k``.

        Answers are kept per (level, goal set) as asked, so a goal set asked again (the
        all-plans search asks for the same one under many different steps above) is
        answered without mapping it into its orbit's representative again.
        """
        answers = self._answers
        while len(answers) <= k:
            answers.append({})
        found = answers[k].get(goals)
        if found is None:
            found = answers[k][goals] = self._search(k, goals) is not None
        return found

    def solution(self, k: int, goals: int) -> list[int] | None:
        """One extraction of ``goals`` at level ``k``: the chosen node sets of levels 1..k, or None."""
        return self._search(k, goals)

    # -- the search ----------------------------------------------------------------

    def _open(self, k: int, goals: int) -> tuple[_Frame | None, list[int] | None, int]:
        """A frame for (k, goals), or the memoised answer (solution, nogood) in ``goals``' numbering."""
        if k == 0:
            missing = goals & ~self.graph.task.init
            if not missing:
                return None, [], 0
            return None, None, missing & -missing
        key = goals
        perm: object = None
        symmetry = self.symmetry
        if symmetry is not None:
            key, perm = symmetry.canonical_facts(goals)
        solved = self._solved_at(k).get(key)
        if solved is not None:
            if perm is not None:
                assert symmetry is not None
                solved = symmetry.unmap_layout(solved, perm)
            return None, solved, 0
        found = self._lookup(k, key)
        if found:
            if perm is not None:
                assert symmetry is not None
                found = symmetry.unmap_facts(found, perm)
            return None, None, found
        self.frames += 1
        data = self._data(k)
        facts = list(bits(key))
        cands = [self._candidates(data, f) for f in facts]
        index = sorted(range(len(facts)), key=lambda j: (cands[j].bit_count(), facts[j]))
        return _Frame(k, key, perm, data, [facts[j] for j in index], [cands[j] for j in index]), None, 0

    def _close(self, frame: _Frame, solution: list[int] | None, nogood: int) -> tuple[list[int] | None, int]:
        """Memoise the frame's answer; return it in the numbering of the goals it was opened with."""
        symmetry = self.symmetry
        if solution is not None:
            self._solved_at(frame.k)[frame.key] = solution
            if frame.perm is not None:
                assert symmetry is not None
                solution = symmetry.unmap_layout(solution, frame.perm)
            return solution, 0
        self.nogoods.add(nogood, frame.k)
        if frame.perm is not None:
            assert symmetry is not None
            nogood = symmetry.unmap_facts(nogood, frame.perm)
        return None, nogood

    def _search(self, k: int, goals: int) -> list[int] | None:
        frame, solution, nogood = self._open(k, goals)
        if frame is None:
            return solution
        pre = self.graph.pre
        stack = [frame]
        answered = False
        while stack:
            f = stack[-1]
            if answered:
                answered = False
                if solution is not None:
                    m = len(f.order)
                    solution, nogood = self._close(f, [*solution, f.chosen[m]], 0)
                    stack.pop()
                    answered = True
                    continue
                # the subgoals failed: blame the variables whose nodes brought in the explanation
                blame = 0
                node_of = f.node_of
                for p in range(len(node_of)):
                    u = node_of[p]
                    if u >= 0 and pre[u] & nogood:
                        blame |= 1 << p
                h = blame.bit_length() - 1
                f.conf[h] |= blame & ~(1 << h)
                f.inv[h] |= blame
                outcome = self._advance(f, h, resume=True)
            else:
                outcome = self._advance(f, 0, resume=False)
            if outcome == _COMPLETE:
                child, solution, nogood = self._open(f.k - 1, f.sub)
                if child is None:
                    answered = True
                else:
                    stack.append(child)
                continue
            # the frame failed with the nogood ``outcome``
            solution, nogood = self._close(f, None, outcome)
            stack.pop()
            answered = True
        return solution

    def _advance(self, f: _Frame, i: int, *, resume: bool) -> int:
        """Assign the variables from ``i`` on: ``_COMPLETE``, or the frame's nogood when it fails.

        With ``resume`` variable ``i`` (assigned before, and blamed for a failure) tries
        its next value and every later variable is entered afresh.
        """
        add = self.graph.add
        pre = self.graph.pre
        mutex = f.data.mutex
        order, cands, left, node_of, conf, inv = f.order, f.cands, f.left, f.node_of, f.conf, f.inv
        chosen_at, blocked_at, covered_at, need_at = f.chosen, f.blocked, f.covered, f.need
        m = len(order)
        while True:
            if not resume:
                if i == m:
                    f.sub = need_at[m]
                    return _COMPLETE
                # enter variable i afresh
                conf[i] = 0
                inv[i] = 1 << i
                if covered_at[i] >> order[i] & 1:
                    node_of[i] = -2
                    chosen_at[i + 1] = chosen_at[i]
                    blocked_at[i + 1] = blocked_at[i]
                    covered_at[i + 1] = covered_at[i]
                    need_at[i + 1] = need_at[i]
                    i += 1
                    continue
                left[i] = cands[i]
            resume = False
            blocked = blocked_at[i]
            options = left[i]
            available = options ^ (options & blocked)
            skipped = options if not available else options & blocked & ((available & -available) - 1)
            if skipped:
                # mutex with an earlier choice: blame, for each skipped value, the earliest variable
                # whose choice blocks it (the first prefix whose blocked set holds it; mutexes are
                # symmetric), one pass over the prefixes for all of them
                blame = 0
                p = 0
                while skipped:
                    newly = blocked_at[p + 1] & skipped
                    if newly:
                        blame |= 1 << p
                        skipped ^= newly
                    p += 1
                conf[i] |= blame
                inv[i] |= blame
            if available:
                low = available & -available
                left[i] = options ^ (options & ((low << 1) - 1))
                v = low.bit_length() - 1
                node_of[i] = v
                chosen_at[i + 1] = chosen_at[i] | low
                blocked_at[i + 1] = blocked | mutex[v]
                covered_at[i + 1] = covered_at[i] | add[v]
                need_at[i + 1] = need_at[i] | pre[v]
                i += 1
                continue
            # variable i exhausted: jump back to the latest variable blamed
            node_of[i] = -1
            h = conf[i].bit_length() - 1
            if h < 0:
                nogood = 0
                for p in bits(inv[i]):
                    nogood |= 1 << order[p]
                return nogood
            conf[h] |= conf[i] & ~(1 << h)
            inv[h] |= inv[i]
            i = h
            resume = True
