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
    """Goal sets (bitsets) known to fail at one level, looked up by subset.

    Each nogood is filed under its lowest fact, so a query scans only the
    buckets of the facts it contains.
    """

    __slots__ = ("_buckets", "_exact", "count")

    def __init__(self) -> None:
        self._buckets: dict[int, list[int]] = {}
        self._exact: dict[int, int] = {}
        self.count = 0

    def add(self, nogood: int) -> None:
        """File ``nogood`` (a non-empty fact bitset)."""
        low = (nogood & -nogood).bit_length() - 1
        bucket = self._buckets.get(low)
        if bucket is None:
            self._buckets[low] = [nogood]
        else:
            bucket.append(nogood)
        self.count += 1

    def find(self, goals: int) -> int:
        """A filed nogood contained in ``goals``, or 0."""
        hit = self._exact.get(goals)
        if hit is not None:
            return hit
        buckets = self._buckets
        rest = goals
        while rest:
            low = rest & -rest
            rest ^= low
            bucket = buckets.get(low.bit_length() - 1)
            if bucket is not None:
                for nogood in bucket:
                    if not nogood & ~goals:
                        if len(self._exact) < 1_000_000:
                            self._exact[goals] = nogood
                        return nogood
        return 0

    def nogoods(self) -> list[int]:
        """Every filed nogood."""
        return [n for bucket in self._buckets.values() for n in bucket]


@dataclass
class _LevelData:
    """What the search needs of action level ``k``: candidate achievers and mutexes."""

    below: int
    nodes: int
    mutex: dict[int, int]
    candidates: dict[int, list[int]] = field(default_factory=dict)


class _Frame:
    """The assignment search for one (level, goal set), in the goal set's canonical numbering.

    Variables are the goals in ``order``; ``node_of[p]`` is the node chosen for
    variable ``p`` (-1 unassigned, -2 covered by an earlier choice); ``conf[p]``
    the earlier variables blamed for the values of ``p`` that failed (a bitset of
    positions) and ``inv[p]`` every variable involved in those failures.
    """

    __slots__ = ("cands", "chosen", "conf", "data", "i", "inv", "k", "key", "node_of", "order", "perm", "snap", "vidx")

    def __init__(
        self, k: int, key: int, perm: object, data: _LevelData, order: list[int], cands: list[list[int]]
    ) -> None:
        m = len(order)
        self.k = k
        self.key = key
        self.perm = perm
        self.data = data
        self.order = order
        self.cands = cands
        self.i = 0
        self.vidx = [0] * m
        self.node_of = [-1] * m
        self.conf = [0] * m
        self.inv = [0] * m
        self.snap: list[tuple[int, int, int]] = [(0, 0, 0)] * m
        self.chosen = 0
        """The nodes chosen so far (a bitset), valid once every variable is assigned."""


_COMPLETE = -1


class Extractor:
    """GraphPlan extraction with backjumping and subset-memoised nogoods, shared by every query.

    :param graph: the planning graph (expanded on demand).
    :param symmetry: object symmetries of the problem (goal sets are canonicalised with them), or None.
    """

    def __init__(self, graph: PlanningGraph, symmetry: Symmetry | None = None) -> None:
        self.graph = graph
        self.symmetry = symmetry if symmetry is not None and symmetry.active else None
        self.tables: list[NogoodTable] = []
        self._solved: list[dict[int, list[int]]] = []
        self._levels: dict[int, _LevelData] = {}
        self.frames = 0
        """How many goal sets were searched (not answered from the tables)."""

    # -- tables ------------------------------------------------------------------

    def table(self, k: int) -> NogoodTable:
        """The nogoods memoised at level ``k`` (canonical numbering when symmetries are used)."""
        while len(self.tables) <= k:
            self.tables.append(NogoodTable())
        return self.tables[k]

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
        tables = self.tables
        for j in range(k, len(tables)):
            found = tables[j].find(key)
            if found:
                return found
        return 0

    def _data(self, k: int) -> _LevelData:
        stable = self.graph.stable_level(k)
        data = self._levels.get(stable)
        if data is None:
            level = self.graph.level(stable)
            assert level.node_mutex is not None
            data = _LevelData(below=self.graph.level(stable - 1).facts, nodes=level.nodes, mutex=level.node_mutex)
            self._levels[stable] = data
        return data

    def _candidates(self, data: _LevelData, fact: int) -> list[int]:
        found = data.candidates.get(fact)
        if found is None:
            graph = self.graph
            found = [fact] if data.below >> fact & 1 else []
            found.extend(bits(graph.adders[fact] & data.nodes & graph.op_nodes))
            data.candidates[fact] = found
        return found

    # -- queries -------------------------------------------------------------------

    def solvable(self, k: int, goals: int) -> bool:
        """Whether ``goals`` (present and pairwise non-mutex at level ``k``) can be extracted at ``k``."""
        return self._search(k, goals) is not None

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
        index = sorted(range(len(facts)), key=lambda j: (len(cands[j]), facts[j]))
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
        self.table(frame.k).add(nogood)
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
                    solution, nogood = self._close(f, [*solution, f.chosen], 0)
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
                outcome = self._backjump(f, blame, blame)
            else:
                outcome = self._advance(f)
            if outcome == _COMPLETE:
                sub = 0
                for u in f.node_of:
                    if u >= 0:
                        sub |= pre[u]
                child, solution, nogood = self._open(f.k - 1, sub)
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

    def _backjump(self, f: _Frame, conflict: int, involved: int) -> int:
        """Resume at the latest variable of ``conflict``; if there is none, the frame's nogood."""
        h = conflict.bit_length() - 1
        if h < 0:
            order = f.order
            nogood = 0
            for p in bits(involved):
                nogood |= 1 << order[p]
            return nogood
        f.conf[h] |= conflict & ~(1 << h)
        f.inv[h] |= involved
        node_of, vidx, conf = f.node_of, f.vidx, f.conf
        for p in range(h + 1, len(node_of)):
            node_of[p] = -1
            vidx[p] = 0
            conf[p] = 0
        f.i = h
        return self._advance(f, resume=True)

    def _advance(self, f: _Frame, *, resume: bool = False) -> int:
        """Assign the variables from ``f.i`` on: ``_COMPLETE``, or the frame's nogood when it fails.

        With ``resume`` the variable ``f.i`` tries its next value (it was assigned before).
        """
        add = self.graph.add
        mutex = f.data.mutex
        order, cands, vidx, node_of, conf, inv, snap = f.order, f.cands, f.vidx, f.node_of, f.conf, f.inv, f.snap
        m = len(order)
        i = f.i
        chosen = blocked = covered = 0
        while True:
            if i == m:
                f.i = i
                f.chosen = chosen
                return _COMPLETE
            if not resume:
                # enter variable i afresh
                snap[i] = (chosen, blocked, covered)
                vidx[i] = 0
                conf[i] = 0
                inv[i] = 1 << i
                if covered >> order[i] & 1:
                    node_of[i] = -2
                    i += 1
                    continue
            else:
                # resumed (only decided variables are ever blamed, so never a covered one)
                resume = False
                chosen, blocked, covered = snap[i]
            options = cands[i]
            j = vidx[i]
            picked = -1
            while j < len(options):
                v = options[j]
                j += 1
                if blocked >> v & 1:
                    # mutex with an earlier choice: blame the earliest variable that made it
                    hits = mutex[v] & chosen
                    for p in range(i):
                        u = node_of[p]
                        if u >= 0 and hits >> u & 1:
                            conf[i] |= 1 << p
                            inv[i] |= 1 << p
                            break
                    continue
                picked = v
                break
            vidx[i] = j
            if picked >= 0:
                node_of[i] = picked
                snap_i = snap[i]
                chosen = snap_i[0] | 1 << picked
                blocked = snap_i[1] | mutex[picked]
                covered = snap_i[2] | add[picked]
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
            for p in range(h + 1, i + 1):
                node_of[p] = -1
                vidx[p] = 0
                conf[p] = 0
            i = h
            resume = True
