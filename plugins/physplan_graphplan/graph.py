"""The planning graph: alternating fact and action levels with the four mutex kinds.

Everything is an integer bitset (Python ints): a set of facts, a set of
action nodes, the mutex partners of one node. Action nodes are numbered
``0 .. F-1`` for the no-op of fact ``f`` (same number as the fact) and
``F + j`` for ground action ``j``.

Mutexes between action nodes of one level:

- *inconsistent effects*: one deletes an add effect of the other;
- *interference*: one deletes a precondition of the other;
- *competing needs*: a precondition of one is mutex with a precondition of the other
  at the previous fact level.

Between facts: *inconsistent support*, every pair of achievers is mutex.
"""

from __future__ import annotations

from dataclasses import dataclass

from physplan_graphplan.grounding import GroundTask, bits

__all__ = ["Level", "PlanningGraph"]


@dataclass
class Level:
    """Fact level *k* and the action level that leads to it (empty for *k* = 0).

    ``nodes`` are the action nodes between fact levels *k-1* and *k*;
    ``node_mutex[u]`` the nodes of that level mutex with *u*;
    ``fact_mutex[f]`` the facts of level *k* mutex with *f*.
    """

    facts: int
    fact_mutex: list[int]
    nodes: int = 0
    node_mutex: dict[int, int] | None = None


class PlanningGraph:
    """The planning graph of a grounded task, expanded on demand.

    :param task: the grounded, negation-compiled task.
    """

    def __init__(self, task: GroundTask) -> None:
        self.task = task
        self.num_facts = nf = len(task.facts)
        n = nf + len(task.ops)
        self.num_nodes = n
        self.pre = [1 << f for f in range(nf)] + [op.pre for op in task.ops]
        self.add = [1 << f for f in range(nf)] + [op.add for op in task.ops]
        self.delete = [0] * nf + [op.delete for op in task.ops]
        self.pre_list = [list(bits(p)) for p in self.pre]
        # per fact: the nodes that need it, add it, delete it
        consumers = [0] * nf
        adders = [0] * nf
        deleters = [0] * nf
        for u in range(n):
            for f in self.pre_list[u]:
                consumers[f] |= 1 << u
            for f in bits(self.add[u]):
                adders[f] |= 1 << u
            for f in bits(self.delete[u]):
                deleters[f] |= 1 << u
        self.consumers = consumers
        self.adders = adders
        # static part of the node mutexes: inconsistent effects and interference
        interference = [0] * n
        for u in range(n):
            mask = 0
            for f in bits(self.delete[u]):
                mask |= consumers[f] | adders[f]
            for f in bits(self.pre[u] | self.add[u]):
                mask |= deleters[f]
            interference[u] = mask & ~(1 << u)  # deleting its own precondition is fine
        self.interference = interference
        self.op_nodes = ((1 << n) - 1) & ~((1 << nf) - 1)
        self.levels: list[Level] = [Level(facts=task.init, fact_mutex=[0] * nf)]
        self.leveled_off: int | None = None
        """The first level *n* with level *n+1* equal to it (facts and mutexes), once known."""

    # -- expansion ------------------------------------------------------------

    def level(self, k: int) -> Level:
        """Fact level ``k`` (expanding the graph as needed; identical beyond level-off)."""
        self.expand(k)
        if k < len(self.levels):
            return self.levels[k]
        return self.levels[-1]

    def expand(self, k: int) -> None:
        """Build the levels up to ``k`` (stops early once the graph has levelled off)."""
        while len(self.levels) <= k and self.leveled_off is None:
            self._next_level()

    def _next_level(self) -> None:
        prev = self.levels[-1]
        nf = self.num_facts
        facts = prev.facts
        fmutex = prev.fact_mutex
        nodes = facts  # every no-op of a present fact
        premutex: dict[int, int] = {}
        for j in range(nf, self.num_nodes):
            pre = self.pre[j]
            if pre & ~facts:
                continue
            pm = 0
            for f in self.pre_list[j]:
                pm |= fmutex[f]
            if pm & pre:
                continue
            nodes |= 1 << j
            premutex[j] = pm
        for f in bits(facts):
            premutex[f] = fmutex[f]
        node_mutex: dict[int, int] = {}
        consumers = self.consumers
        # competing needs: the nodes that consume a fact mutex with one of u's preconditions
        mutex_consumers = {}
        for f in bits(facts):
            competing = 0
            for q in bits(fmutex[f]):
                competing |= consumers[q]
            mutex_consumers[f] = competing
        pre_list = self.pre_list
        for u in premutex:
            competing = 0
            for f in pre_list[u]:
                competing |= mutex_consumers[f]
            node_mutex[u] = (self.interference[u] | competing) & nodes
        new_facts = 0
        achievers = [0] * nf
        for u in bits(nodes):
            new_facts |= self.add[u]
        for f in bits(new_facts):
            achievers[f] = self.adders[f] & nodes
        compatible = [0] * nf
        for f in bits(new_facts):
            comp = 0
            for u in bits(achievers[f]):
                comp |= nodes & ~node_mutex[u]
            compatible[f] = comp
        new_mutex = [0] * nf
        # mutexes only disappear as the graph grows: a pair of old facts can be mutex here
        # only if it was mutex one level down, so only those pairs and pairs with a new fact are tried
        appeared = new_facts & ~facts
        for f in bits(new_facts):
            comp = compatible[f]
            partners = (fmutex[f] | appeared) if facts >> f & 1 else new_facts
            mutex = 0
            for g in bits(partners & new_facts & ~(1 << f)):
                if not comp & achievers[g]:
                    mutex |= 1 << g
            new_mutex[f] = mutex
        level = Level(facts=new_facts, fact_mutex=new_mutex, nodes=nodes, node_mutex=node_mutex)
        if new_facts == facts and new_mutex == fmutex:
            self.leveled_off = len(self.levels) - 1
        self.levels.append(level)

    # -- queries ---------------------------------------------------------------

    def goals_possible(self, k: int, goals: int) -> bool:
        """Whether every fact of ``goals`` is at level ``k`` and no two are mutex."""
        level = self.level(k)
        if goals & ~level.facts:
            return False
        return all(not level.fact_mutex[f] & goals for f in bits(goals))

    def stable_level(self, k: int) -> int:
        """The index of the stored level that plays level ``k``."""
        self.expand(k)
        return min(k, len(self.levels) - 1)
