"""The all-plans backward search: every Foata-shaped layout of a goal set, memoised as a DAG.

Every trace class of ``ALL(T)`` appears in the planning graph laid out as its
own Foata normal form: step *i* at level *i*, levels above the last step empty.
So the search regresses goal sets level by level but only builds layouts with
that shape:

- the actions chosen at one level are pairwise **independent** (the trace
  relation, stronger than GraphPlan's mutex) and non-mutex with each other and
  with the goals carried down by no-ops;
- each action adds a goal that no other action of the level adds and that no
  action of the level needs, and none adds a goal that is carried by its no-op
  (so the actions determine the no-ops, and an unneeded action is never tried);
- each action of the level above **depends** on some action of this level (else
  it would belong lower: the layout would not be a Foata form), so a level with
  actions above it is never empty.

A node of the DAG is (level ``k``, goal set, actions of the level above); its
children are the choices above with a layout below, and the node records the
numbers of actions of the layouts below it (a bitset), so only choices that can
still make a given plan length are followed. Goal sets that
:class:`~physplan_graphplan.extraction.Extractor` knows to be unreachable are
pruned before they are searched. Nodes do not depend on the horizon: searches at
growing horizons share them.

Layouts are then read off the DAG in the order plans are listed — by length,
then by the actions in execution order — with a best-first walk whose keys are
each node's lexicographically smallest completion, so the first plans cost only
what they need. Two redundancy filters prune layouts that cannot be perfectly
justified: no action may be undone by an action of the next level that alone uses
its effects (such actions are left out of a level's choices), and no goal set below
may contain a goal set above it, as everything in between could be removed (checked
against the level just above while the DAG is built, against every level above
during the walk). Perfect justification is checked on each complete layout.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from physplan_graphplan.extraction import Extractor
from physplan_graphplan.graph import PlanningGraph
from physplan_graphplan.grounding import bits

__all__ = ["TOP", "FoataSearch", "Node"]

TOP = -1
"""The ``above`` of a node with no actions above it (the empty top levels of a short plan)."""


@dataclass(eq=False)
class Node:
    """A DAG node: the Foata layouts of ``goals`` at level ``k`` under the actions ``above``.

    ``children`` are (op bitset of the step at level ``k``, the step's ops sorted, the
    child node at ``k-1``); ``lengths`` has bit *n* set when some layout below has
    *n* actions.
    """

    k: int
    goals: int
    above: int
    trail: tuple[int, ...] = ()
    """The goal sets of the levels just above (nearest first, at most ``FoataSearch.window``) when ``above``
    is a step: they decide the local redundancy filters."""
    children: list[tuple[int, tuple[int, ...], Node]] = field(default_factory=list)
    lengths: int = 0
    best: dict[int, tuple[int, ...]] = field(default_factory=dict)
    """Plan length → the lexicographically smallest completion (ops in execution order)."""


_LEAF_LENGTHS = 1

_Key = tuple[int, int, int, tuple[int, ...]]
"""(level, goals, above, goal sets of the levels just above)."""


class FoataSearch:
    """The memoised all-plans search over one planning graph.

    :param graph: the planning graph (expanded on demand).
    :param dependents: op index → bitset of the op indices that depend on it (the trace relation).
    :param extractor: the extraction test whose nogoods prune goal sets.
    """

    def __init__(self, graph: PlanningGraph, dependents: list[int], extractor: Extractor) -> None:
        self.graph = graph
        self.dependents = dependents
        self.extractor = extractor
        nf = graph.num_facts
        self.dep_nodes = [d << nf for d in dependents]
        # an action that deletes a precondition of u can never be in the step just before u
        # (the fact would have to be added back in that same step: a mutex), so only the
        # other dependents can be the action that keeps u from moving down a level
        ops = graph.task.ops
        deleters: dict[int, int] = {}
        for j, op in enumerate(ops):
            for f in bits(op.delete):
                deleters[f] = deleters.get(f, 0) | 1 << j
        self.below_dependents = []
        for j, op in enumerate(ops):
            killers = 0
            for f in bits(op.pre):
                killers |= deleters.get(f, 0)
            self.below_dependents.append(dependents[j] & ~killers)
        self._foata_levels: list[int] = [0]
        self._op_args: list[frozenset[str]] = [frozenset(op.action.args) for op in graph.task.ops]
        self.object_index: dict[str, int] = {}
        """Object name → index, as the symmetry numbers them (set by the solver when symmetries are used)."""
        self.window = 1
        self.prune = 2
        """How many goal sets above a node are part of its key (and checked by its choices)."""
        self.nodes: dict[_Key, Node | None] = {}
        self._leaves: dict[int, Node | None] = {}
        self._undoers: dict[int, int] = {}
        self._undone_memo: dict[tuple[int, int], int] = {}
        self._level_data: dict[int, tuple[int, int, dict[int, int], dict[int, int]]] = {}
        self.choices_tried = 0
        self.walked = 0
        """Entries taken off the walk's heap so far (what reading layouts has cost)."""

    # -- choices at one level -----------------------------------------------------

    def foata_level(self, k: int) -> int:
        """The action nodes that can be in step ``k`` of a Foata layout (a superset, as a node bitset).

        Step 1: the actions applicable initially; step ``k``: the actions of level ``k``
        that depend on one that can be in step ``k-1`` (without deleting one of its
        preconditions, which the step just before cannot do).
        """
        levels = self._foata_levels
        graph = self.graph
        nf = graph.num_facts
        while len(levels) <= k:
            j = len(levels)
            nodes = graph.level(j).nodes & graph.op_nodes
            if j == 1:
                levels.append(nodes)
                continue
            previous = levels[j - 1] >> nf
            found = 0
            for u in bits(nodes):
                if self.below_dependents[u - nf] & previous:
                    found |= 1 << u
            levels.append(found)
            if found == levels[j - 1] and graph.leveled_off is not None and j > graph.leveled_off:
                # stable from here on
                pass
        return levels[k]

    def _achievers(self, k: int) -> tuple[int, int, dict[int, int], dict[int, int]]:
        """(facts below, nodes, node mutexes, fact → its achieving action nodes) of action level ``k``."""
        stable = self.graph.stable_level(k)
        found = self._level_data.get(stable)
        if found is None:
            graph = self.graph
            level = graph.level(stable)
            assert level.node_mutex is not None
            found = (graph.level(stable - 1).facts, level.nodes, level.node_mutex, {})
            self._level_data[stable] = found
        return found

    def choices(self, k: int, goals: int, above: int, trail: tuple[int, ...] = ()) -> Iterator[tuple[int, int]]:
        """Every (ops of the step at level ``k``, subgoals at ``k-1``) of a Foata layout, each once.

        Under a step ``above`` with the goal sets ``trail`` of the levels above it, a
        choice is also dropped when its subgoals contain one of them (every step in
        between could be removed) or when one of its actions is undone by an action
        just above that alone uses its effects (the pair could be removed).
        """
        graph = self.graph
        nf = graph.num_facts
        below, nodes, mutex, achiever_cache = self._achievers(k)
        allowed = self.foata_level(k)
        add = graph.add
        pre = graph.pre
        dep_nodes = self.dep_nodes
        # an action undone by one just above that alone uses its effects is never chosen
        if trail:
            allowed &= ~self._undone_nodes(above, trail[0])
        achievers = {}
        for g in bits(goals):
            found = achiever_cache.get(g)
            if found is None:
                found = achiever_cache[g] = graph.adders[g] & nodes & graph.op_nodes
            achievers[g] = found & allowed
            if not achievers[g] and not below >> g & 1:
                return  # a goal neither an allowed action nor its no-op can give: no choice at all
        # what the actions above demand: each must depend on some action here
        demand = [] if above == TOP else [self.below_dependents[a] << nf for a in bits(above)]
        wanted = 0
        for d in demand:
            wanted |= d
        # goals whose achievers can meet a demand first (a demand that cannot be met is found
        # before anything else is tried), then fewest achievers first: fail early, branch late
        order = sorted(
            achievers, key=lambda g: (not achievers[g] & wanted, achievers[g].bit_count() + (below >> g & 1), g)
        )
        lists = {g: list(bits(achievers[g])) for g in order}
        m = len(order)
        reach = [0] * (m + 1)
        for i in range(m - 1, -1, -1):
            reach[i] = reach[i + 1] | achievers[order[i]]
        seen: set[int] = set()
        stack = [(0, 0, 0, 0, 0)]
        while stack:
            i, chosen, covered, nooped, blocked = stack.pop()
            while i < m and covered >> order[i] & 1:
                i += 1
            if demand:
                hopeless = False
                for d in demand:
                    if not d & chosen:
                        open_ = d & reach[i]
                        if open_ & blocked == open_:
                            hopeless = True
                            break
                if hopeless:
                    continue
            if i == m:
                if chosen in seen:
                    continue
                seen.add(chosen)
                self.choices_tried += 1
                if above != TOP and not chosen:
                    continue
                # each action must add a goal that no other action adds and none needs
                needed = 0
                once = 0
                twice = 0
                members = list(bits(chosen))
                for u in members:
                    needed |= pre[u]
                    twice |= once & add[u]
                    once |= add[u]
                useful = goals & ~needed & ~twice
                if not all(add[u] & useful for u in members):
                    continue
                sub = needed | nooped
                ops = chosen >> nf
                if trail and any(not g & ~sub for g in trail):
                    continue
                yield ops, sub
                continue
            g = order[i]
            bit = 1 << g
            pending = []
            if below & bit and not blocked & bit:
                pending.append((i + 1, chosen, covered, nooped | bit, blocked | mutex[g]))
            for u in lists[g]:
                if blocked >> u & 1 or add[u] & nooped:
                    continue
                pending.append(
                    (i + 1, chosen | 1 << u, covered | add[u], nooped, blocked | mutex[u] | dep_nodes[u - nf])
                )
            stack.extend(reversed(pending))  # no-op first, then the achievers in order

    # -- the DAG --------------------------------------------------------------------

    def _leaf(self, goals: int) -> Node | None:
        if goals in self._leaves:
            return self._leaves[goals]
        found = Node(0, goals, TOP, lengths=_LEAF_LENGTHS) if not goals & ~self.graph.task.init else None
        self._leaves[goals] = found
        return found

    def node(self, k: int, goals: int, above: int = TOP) -> Node | None:
        """The DAG node of (``k``, ``goals``, ``above``) with every layout below it, or None if there is none.

        Nodes under a step are keyed by the goals of the step's level too (see :meth:`choices`).

        ``goals`` must be present and pairwise non-mutex at level ``k``. Built
        depth-first with an explicit stack (no recursion limit).
        """
        if k == 0:
            return self._leaf(goals)
        key: _Key = (k, goals, above, ())
        memo = self.nodes
        if key in memo:
            return memo[key]
        extractor = self.extractor
        # frames: (key, choice iterator, node under construction, pending (ops, child key))
        root = Node(k, goals, above)
        stack: list[tuple[_Key, Iterator[tuple[int, int]], Node, list[tuple[int, _Key]]]]
        stack = [(key, self.choices(k, goals, above), root, [])]
        while stack:
            fkey, iterator, node, pending = stack[-1]
            if pending:
                ops, ckey = pending.pop()
                child = memo[ckey]
                if child is not None:
                    node.children.append((ops, tuple(bits(ops)), child))
            descended = False
            for ops, sub in iterator:
                ck = node.k - 1
                child_above = ops if ops else node.above
                child_trail = (node.goals, *node.trail[: self.window - 1]) if ops else node.trail
                if ck == 0:
                    child = self._leaf(sub)
                    if child is not None:
                        node.children.append((ops, tuple(bits(ops)), child))
                    continue
                ckey = (ck, sub, child_above, child_trail)
                if ckey in memo:
                    child = memo[ckey]
                    if child is not None:
                        node.children.append((ops, tuple(bits(ops)), child))
                    continue
                if (
                    extractor.known_nogood(ck, sub)
                    if self.prune == 1
                    else not extractor.solvable(ck, sub)
                    if self.prune == 2
                    else False
                ):
                    memo[ckey] = None  # not even a GraphPlan solution below: no Foata layout either
                    continue
                pending.append((ops, ckey))
                stack.append(
                    (
                        ckey,
                        self.choices(ck, sub, child_above, child_trail),
                        Node(ck, sub, child_above, child_trail),
                        [],
                    )
                )
                descended = True
                break
            if descended:
                continue
            stack.pop()
            lengths = 0
            for ops, _, child in node.children:
                lengths |= child.lengths << ops.bit_count()
            node.lengths = lengths
            memo[fkey] = node if node.children else None
        return memo[key]

    # -- reading layouts off the DAG ----------------------------------------------------

    def best(self, node: Node, length: int) -> tuple[int, ...]:
        """The lexicographically smallest completion of ``node`` with ``length`` actions (execution order).

        ``length`` must be in ``node.lengths``. Computed once per (node, length), bottom-up with an explicit stack.
        """
        found = node.best.get(length)
        if found is not None:
            return found
        stack = [(node, length)]
        while stack:
            n, r = stack[-1]
            if r in n.best:
                stack.pop()
                continue
            if n.k == 0:
                n.best[r] = ()
                stack.pop()
                continue
            missing = False
            choice: tuple[int, ...] | None = None
            for _, step, child in n.children:
                rest = r - len(step)
                if rest < 0 or not child.lengths >> rest & 1:
                    continue
                below = child.best.get(rest)
                if below is None:
                    stack.append((child, rest))
                    missing = True
                    continue
                if not missing:
                    candidate = below + step
                    if choice is None or candidate < choice:
                        choice = candidate
            if missing:
                continue
            assert choice is not None
            n.best[r] = choice
            stack.pop()
        return node.best[length]

    def _op_objects(self, step: tuple[int, ...]) -> frozenset[int]:
        """The indices of the objects the actions of ``step`` mention."""
        index = self.object_index
        return frozenset(index[a] for u in step for a in self._op_args[u] if a in index)

    def undoers(self, op: int) -> int:
        """Ops ``b`` that ``op`` undoes: ``op`` restores only what ``b`` needed, ``b`` adds only what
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

    def _undone_nodes(self, above: int, above_goals: int) -> int:
        """The action nodes undone by an op of the step ``above`` that alone uses their effects.

        Op ``b`` is undone by ``a`` of ``above`` when ``a`` restores only what ``b``
        needed and nothing that the other ops of ``above`` need, or that the goals
        above ``above_goals`` keep, comes from ``b`` (the pair could be removed).
        Whether ``b`` is undone does not depend on the other ops chosen with it, so
        undone ops are left out of the choices instead of rejecting every choice
        that holds them. Memoised per (``above``, ``above_goals``).
        """
        key = (above, above_goals)
        found = self._undone_memo.get(key)
        if found is not None:
            return found
        ops_list = self.graph.task.ops
        nf = self.graph.num_facts
        members = list(bits(above))
        added = 0
        for c in members:
            added |= ops_list[c].add
        kept = above_goals & ~added
        # the preconditions of the ops after each one, so each op's "others" is one OR
        after = [0] * (len(members) + 1)
        for j in range(len(members) - 1, -1, -1):
            after[j] = after[j + 1] | ops_list[members[j]].pre
        before = 0
        found = 0
        for j, a in enumerate(members):
            candidates = self.undoers(a)
            if candidates:
                demand = before | after[j + 1] | kept
                for b in bits(candidates):
                    if not ops_list[b].add & demand:
                        found |= 1 << (b + nf)
            before |= ops_list[a].pre
        self._undone_memo[key] = found
        return found

    def layouts(self, roots: list[Node], length: int) -> Iterator[tuple[tuple[int, ...], ...]]:
        """The layouts of ``length`` actions below ``roots``, as Foata steps (level 1 first), in order
        of their actions, each once (a layout found under two roots is given once).

        Layouts the whole-layout filter rejects (a goal set contained in one below it)
        are skipped; perfect justification is the caller's. A best-first walk: each
        entry's key is the smallest sequence it can complete to, so entries leave the
        heap in the order of the layouts they lead to.
        """
        heap: list[tuple[tuple[int, ...], int, Node, int, tuple[tuple[int, ...], ...], tuple[int, ...]]] = []
        counter = 0
        for root in roots:
            if root.lengths >> length & 1:
                heap.append((self.best(root, length), counter, root, length, (), ()))
                counter += 1
        heapq.heapify(heap)
        last: tuple[int, ...] | None = None
        while heap:
            key, _, node, rest, steps, trail = heapq.heappop(heap)
            self.walked += 1
            if node.k == 0:
                if rest == 0 and key != last:
                    last = key
                    yield steps
                continue
            suffix = key[rest:]  # the actions placed above (key has ``length`` actions, ``rest`` of them below)
            for ops, step, child in node.children:
                r = rest - len(step)
                if r < 0 or not child.lengths >> r & 1:
                    continue
                child_trail = trail
                if ops:
                    child_trail = (*trail, node.goals)
                    sub = child.goals
                    if any(t & sub == t for t in child_trail):
                        continue  # a goal set above is contained below: everything between is removable
                child_steps = (step, *steps) if ops else steps
                heapq.heappush(heap, (self.best(child, r) + step + suffix, counter, child, r, child_steps, child_trail))
                counter += 1

    def weighted_layouts(
        self,
        roots: list[Node],
        cells: tuple[frozenset[int], ...],
        key: Callable[[tuple[int, ...], tuple[frozenset[int], ...]], object] | None,
    ) -> Iterator[tuple[int, tuple[tuple[int, ...], ...], int]]:
        """(root index, layout, weight): one layout per group of symmetric layouts, with the group's size.

        ``cells`` are sets of objects interchangeable in the whole problem (goal
        included) and ``key(step, cells)`` is equal only for steps related by a
        permutation within ``cells``. At each node the children are grouped by key;
        one per group is followed, its weight multiplied by the group's size, and the
        objects of its step become fixed below (so every layout below it is counted
        once in the weights). Summing the weights of the layouts that pass a test the
        symmetries preserve counts the layouts that pass it. With no cells (or no key)
        every layout is given with weight 1. Depth-first, explicit stack.
        """
        stack: list[tuple[int, Node, tuple[frozenset[int], ...], int, tuple[tuple[int, ...], ...], tuple[int, ...]]]
        stack = [(i, root, cells, 1, (), ()) for i, root in reversed(list(enumerate(roots)))]
        op_objects = self._op_objects
        while stack:
            index, node, node_cells, weight, steps, trail = stack.pop()
            if node.k == 0:
                yield index, steps, weight
                continue
            # group key → [size, ops, step, child, child trail] of the first child with that key
            groups: dict[object, tuple[int, int, tuple[int, ...], Node, tuple[int, ...]]] = {}
            for ops, step, child in node.children:
                child_trail = trail
                if ops:
                    child_trail = (*trail, node.goals)
                    sub = child.goals
                    if any(t & sub == t for t in child_trail):
                        continue
                group_key: object = (ops,) if not node_cells or key is None or not ops else key(step, node_cells)
                found = groups.get(group_key)
                if found is None:
                    groups[group_key] = (1, ops, step, child, child_trail)
                else:
                    groups[group_key] = (found[0] + 1, *found[1:])
            pending = []
            for size, ops, step, child, child_trail in groups.values():
                child_cells = node_cells
                if ops and node_cells:
                    used = op_objects(step)
                    child_cells = tuple(c for c in (cell - used for cell in node_cells) if len(c) > 1)
                child_steps = (step, *steps) if ops else steps
                pending.append((index, child, child_cells, weight * size, child_steps, child_trail))
            stack.extend(reversed(pending))
