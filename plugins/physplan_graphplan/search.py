"""Backward search in the planning graph: every way to reach a goal set, memoised.

``solve(k, G)`` answers "how can the facts ``G`` hold at level ``k``?" with
every choice of action set at level ``k`` (each child: the actions and the
subgoals they leave at level ``k-1``) whose subgoals are solvable in turn, or
None when ``G`` is a nogood at ``k``. The answers form a DAG cached per
(level, goal set) — failures are the memoised nogoods, successes the solution
sets — so a goal set reached along many paths is solved once. It does not
depend on the horizon, so searches at growing horizons share it.

Choice of actions at one level: each goal is covered by an action that adds it
or, if no chosen action adds it, by its no-op; the chosen nodes are pairwise
non-mutex; and each action adds a goal that no other chosen action adds and
that no chosen action needs. That last rule only drops action sets that no
perfectly justified plan uses (the action could be removed: the goal is added
by another or already holds) and keeps every solvable goal set solvable
(replace the action by no-ops of those goals), so nogoods and level-off stay exact.
"""

from __future__ import annotations

from collections.abc import Iterator

from physplan_graphplan.graph import PlanningGraph
from physplan_graphplan.grounding import GroundOp, bits

__all__ = ["LEAF", "BackwardSearch"]

Child = tuple[int, int]
"""(action nodes chosen at this level, as a bitset over ground-action node ids; subgoals at the level below)."""

LEAF: tuple[Child, ...] = ()
"""The solution of a goal set at level 0 that holds initially: nothing left to do."""


class BackwardSearch:
    """All-solutions backward search with per-level memo tables.

    :param graph: the planning graph (expanded on demand).
    """

    def __init__(self, graph: PlanningGraph) -> None:
        self.graph = graph
        self.memo: list[dict[int, tuple[Child, ...] | None]] = []
        self._lengths: dict[tuple[int, int], int] = {}
        self._dead: set[tuple[int, int, int, int]] = set()
        self._undoers: dict[int, int] = {}
        self._context_prunes = 0
        self._first_fail: list[set[int]] = []

    def _table(self, k: int) -> dict[int, tuple[Child, ...] | None]:
        while len(self.memo) <= k:
            self.memo.append({})
        return self.memo[k]

    def nogood_count(self, k: int) -> int:
        """How many goal sets are memoised as unsolvable at level ``k``."""
        table = self._table(k)
        return sum(1 for entry in table.values() if entry is None) + len(self._fails(k))

    def _fails(self, k: int) -> set[int]:
        while len(self._first_fail) <= k:
            self._first_fail.append(set())
        return self._first_fail[k]

    # -- choices at one level ---------------------------------------------------

    def choices(self, k: int, goals: int) -> Iterator[tuple[int, int]]:
        """Every (action nodes, subgoals) for ``goals`` at level ``k`` ≥ 1, each action set once, lazily."""
        graph = self.graph
        level = graph.level(k)
        below = graph.level(k - 1).facts
        nodes = level.nodes
        mutex = level.node_mutex
        assert mutex is not None
        add = graph.add
        pre = graph.pre
        # fewest achievers first: fail early, branch late
        order = sorted(bits(goals), key=lambda g: ((graph.adders[g] & nodes).bit_count(), g))
        achievers = {g: list(bits(graph.adders[g] & nodes & graph.op_nodes)) for g in order}
        seen: set[int] = set()
        m = len(order)
        # an explicit stack of (goal index, chosen, covered, no-oped, blocked): a generator
        # that can stop at the first choice (classic search) without deep ``yield from`` chains
        stack = [(0, 0, 0, 0, 0)]
        while stack:
            i, chosen, covered, nooped, blocked = stack.pop()
            while i < m and covered >> order[i] & 1:
                i += 1
            if i == m:
                if chosen in seen:
                    continue
                seen.add(chosen)
                ops = list(bits(chosen))
                needed = 0
                for u in ops:
                    needed |= pre[u]
                justified = True
                for u in ops:
                    others = 0
                    for v in ops:
                        if v != u:
                            others |= add[v]
                    if not add[u] & goals & ~others & ~needed:
                        justified = False
                        break
                if justified:
                    yield chosen, needed | nooped
                continue
            g = order[i]
            bit = 1 << g
            pending = []
            if below & bit and not blocked & bit:
                pending.append((i + 1, chosen, covered, nooped | bit, blocked | mutex[g]))
            for u in achievers[g]:
                if blocked >> u & 1 or add[u] & nooped:
                    continue
                pending.append((i + 1, chosen | 1 << u, covered | add[u], nooped, blocked | mutex[u]))
            stack.extend(reversed(pending))  # no-op first, then the achievers in order

    # -- all solutions ------------------------------------------------------------

    def solve(self, k: int, goals: int) -> tuple[Child, ...] | None:
        """Every way to have ``goals`` at level ``k`` (children of the DAG node), or None (a nogood).

        ``goals`` must be present and pairwise non-mutex at level ``k``
        (true of every subgoal set the search itself produces).
        """
        table = self._table(k)
        if goals in table:
            return table[goals]
        if k == 0:
            result: tuple[Child, ...] | None = LEAF if goals & ~self.graph.task.init == 0 else None
            table[goals] = result
            return result
        children = []
        # an explicit stack would avoid Python's recursion limit only for horizons in the hundreds
        for chosen, sub in self.choices(k, goals):
            if self.solve(k - 1, sub) is not None:
                children.append((chosen, sub))
        result = tuple(children) if children else None
        table[goals] = result
        return result

    def lengths(self, k: int, goals: int) -> int:
        """The numbers of ground actions of the solutions of a solvable (``k``, ``goals``), as a bitset."""
        key = (k, goals)
        found = self._lengths.get(key)
        if found is None:
            if k == 0:
                found = 1
            else:
                children = self.memo[k][goals]
                assert children is not None
                found = 0
                for chosen, sub in children:
                    found |= self.lengths(k - 1, sub) << chosen.bit_count()
            self._lengths[key] = found
        return found

    def min_actions(self, k: int, goals: int) -> int:
        """The fewest ground actions of a solution of a solvable (``k``, ``goals``)."""
        lengths = self.lengths(k, goals)
        return (lengths & -lengths).bit_length() - 1

    def max_actions(self, k: int, goals: int) -> int:
        """The most ground actions of a solution of a solvable (``k``, ``goals``)."""
        return self.lengths(k, goals).bit_length() - 1

    def undoers(self, op: int) -> int:
        """Ops ``b`` (indices) that ``op`` undoes: ``op`` restores only what ``b`` needed, ``b`` adds only what
        ``op`` deletes or what held already (compiled sets)."""
        found = self._undoers.get(op)
        if found is None:
            ops = self.graph.task.ops
            a = ops[op]
            found = 0
            for j, b in enumerate(ops):
                if not a.add & ~b.pre and not b.add & ~a.delete & ~b.pre:
                    found |= 1 << j
            self._undoers[op] = found
        return found

    def layouts(  # noqa: PLR0917  (recursion state)
        self,
        k: int,
        goals: int,
        length: int,
        above: int = 0,
        dependents: list[int] | None = None,
        trail: tuple[int, ...] = (),
        above_goals: int = 0,
    ) -> Iterator[list[int]]:
        """Every solution of (``k``, ``goals``) with exactly ``length`` ground actions.

        A solution is the list of chosen action-node sets for levels 1..k. With
        ``dependents`` (op index → bitset of the op indices it depends on, the
        trace relation) only the layouts a perfectly justified plan can have in
        Foata form are produced:

        - the actions of a level are pairwise independent and each depends on
          some action of the level just below (``above`` is the op set of the
          level above, whose goal set is ``above_goals``; 0 at the top or while
          every level above is empty);
        - no subgoal set contains the goal set of a level above it with actions
          in between (``trail``): those actions could all be removed, since
          regression guarantees the upper levels work from any state with that
          goal set;
        - no action is undone by an action of the level above that alone uses
          its effects (the pair could be removed: the state after it only gains facts).
        """
        if k == 0:
            if length == 0:
                yield []
            return
        children = self.memo[k][goals]
        assert children is not None
        graph = self.graph
        nf = graph.num_facts
        ops_list = graph.task.ops
        for chosen, sub in children:
            rest = length - chosen.bit_count()
            if rest < 0 or not self.lengths(k - 1, sub) >> rest & 1:
                continue
            ops = chosen >> nf
            below_trail = trail
            if dependents is not None:
                if above and (not ops or any(not dependents[u] & ops for u in bits(above))):
                    continue
                if any(dependents[u] & ops & ~(1 << u) for u in bits(ops)):
                    continue
                if ops:
                    below_trail = (*trail, goals)
                    if any(not t & ~sub for t in below_trail):
                        self._context_prunes += 1
                        continue
                if above and self._undone(above, above_goals, ops, ops_list):
                    self._context_prunes += 1  # depends on the level above: not a memoisable dead end
                    continue
            key = (k - 1, sub, rest, ops)
            if key in self._dead:
                continue
            prunes = self._context_prunes
            produced = False
            for lower in self.layouts(k - 1, sub, rest, ops, dependents, below_trail, goals):
                produced = True
                lower.append(chosen)
                yield lower
            if not produced and prunes == self._context_prunes:
                # nothing below, whatever the trail: remember the dead end
                self._dead.add(key)

    def _undone(self, above: int, above_goals: int, ops: int, ops_list: list[GroundOp]) -> bool:
        """Whether some op of ``ops`` is undone by an op of the level above that alone uses its effects."""
        for a in bits(above):
            candidates = self.undoers(a) & ops
            if not candidates:
                continue
            added = 0
            other_pre = 0
            for c in bits(above):
                added |= ops_list[c].add
                if c != a:
                    other_pre |= ops_list[c].pre
            demand = other_pre | (above_goals & ~added)
            for b in bits(candidates):
                if not ops_list[b].add & demand:
                    return True
        return False

    # -- one solution (classic GraphPlan) -------------------------------------------

    def first(self, k: int, goals: int) -> list[int] | None:
        """One solution of (``k``, ``goals``), stopping at the first (failures memoised), or None."""
        if k == 0:
            return [] if goals & ~self.graph.task.init == 0 else None
        table = self._table(k)
        if table.get(goals, ()) is None:
            return None
        fails = self._fails(k)
        if goals in fails:
            return None
        for chosen, sub in self.choices(k, goals):
            lower = self.first(k - 1, sub)
            if lower is not None:
                lower.append(chosen)
                return lower
        fails.add(goals)
        return None
