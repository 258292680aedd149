"""Trace classes of plans: the dependence relation, Foata normal form, perfect justification.

Definitions are those of docs/plugins/task-planner.md ("Which plans"). Two ground
actions *depend* on each other when they are equal, when the effects (add or
delete) of either touch an atom the other's precondition mentions (positively
or negatively), or when either deletes what the other adds. The Foata normal
form of a plan puts each action one step after the latest earlier action it
depends on; its steps are sorted.
"""

from __future__ import annotations

from collections.abc import Sequence

from physplan_graphplan.grounding import GroundOp, GroundTask, bits

__all__ = ["Traces"]


def depends(a: GroundOp, b: GroundOp) -> bool:
    """The dependence relation between two ground actions."""
    if a is b or a.text == b.text:
        return True
    eff_a = a.dep_add | a.dep_del
    eff_b = b.dep_add | b.dep_del
    return bool(eff_a & b.dep_pre or eff_b & a.dep_pre or a.dep_del & b.dep_add or b.dep_del & a.dep_add)


class Traces:
    """Foata forms and perfect-justification checks over the ops of one task.

    Ops are referred to by their index in ``task.ops`` (sorted by their text,
    so sorting indices sorts actions as the plan order asks).
    """

    def __init__(self, task: GroundTask) -> None:
        self.task = task
        self._dep: dict[int, int] = {}

    def all_dependents(self) -> list[int]:
        """For every op, the bitset of the ops that depend on it (computed once, through per-atom indexes)."""
        if len(self._dep) == len(self.task.ops):
            return [self._dep[i] for i in range(len(self.task.ops))]
        ops = self.task.ops
        pre_users: dict[int, int] = {}
        effect_users: dict[int, int] = {}
        add_users: dict[int, int] = {}
        del_users: dict[int, int] = {}
        for j, op in enumerate(ops):
            bit = 1 << j
            for x in bits(op.dep_pre):
                pre_users[x] = pre_users.get(x, 0) | bit
            for x in bits(op.dep_add):
                add_users[x] = add_users.get(x, 0) | bit
                effect_users[x] = effect_users.get(x, 0) | bit
            for x in bits(op.dep_del):
                del_users[x] = del_users.get(x, 0) | bit
                effect_users[x] = effect_users.get(x, 0) | bit
        result = []
        for j, op in enumerate(ops):
            dep = 1 << j
            for x in bits(op.dep_add | op.dep_del):
                dep |= pre_users.get(x, 0)
            for x in bits(op.dep_pre):
                dep |= effect_users.get(x, 0)
            for x in bits(op.dep_del):
                dep |= add_users.get(x, 0)
            for x in bits(op.dep_add):
                dep |= del_users.get(x, 0)
            self._dep[j] = dep
            result.append(dep)
        return result

    def dependents(self, i: int) -> int:
        """Bitset of the ops that depend on op ``i``."""
        cached = self._dep.get(i)
        if cached is None:
            ops = self.task.ops
            a = ops[i]
            cached = 0
            for j, b in enumerate(ops):
                if depends(a, b):
                    cached |= 1 << j
            self._dep[i] = cached
        return cached

    def foata(self, sequence: Sequence[int]) -> tuple[tuple[int, ...], ...]:
        """The Foata normal form of the plan ``sequence`` (op indices), steps sorted."""
        steps: list[list[int]] = []
        placed: list[tuple[int, int]] = []  # (op, step index)
        for op in sequence:
            dep = self.dependents(op)
            step = 0
            for other, index in placed:
                if dep >> other & 1 and index + 1 > step:
                    step = index + 1
            placed.append((op, step))
            if step == len(steps):
                steps.append([])
            steps[step].append(op)
        return tuple(tuple(sorted(s)) for s in steps)

    def linearisations(self, sequence: Sequence[int]) -> int:
        """How many orders of ``sequence`` keep every pair of dependent actions in its order (one trace class).

        Counts the ways through the down-sets of the dependence order, one size at a
        time (only two sizes are held in memory).
        """
        n = len(sequence)
        before = []
        for j in range(n):
            dep = self.dependents(sequence[j])
            mask = 0
            for i in range(j):
                if dep >> sequence[i] & 1:
                    mask |= 1 << i
            before.append(mask)
        ways = {0: 1}
        for _ in range(n):
            grown: dict[int, int] = {}
            for done, count in ways.items():
                for j in range(n):
                    if not done >> j & 1 and not before[j] & ~done:
                        key = done | 1 << j
                        grown[key] = grown.get(key, 0) + count
            ways = grown
        return ways.get((1 << n) - 1, 0) if n else 1

    def perfectly_justified(self, sequence: Sequence[int]) -> bool:
        """Whether no proper subsequence of the plan ``sequence`` reaches a goal alternative.

        ``sequence`` must be a plan. Depth-first over keep/drop decisions with the
        state simulated (an explicit stack, so plan length is not bounded by Python's
        recursion limit), memoising (position, state, dropped-something) that lead nowhere.
        """
        if not sequence:
            return True
        task = self.task
        chosen = [task.ops[i] for i in sequence]
        pres = [op.pre for op in chosen]
        adds = [op.add for op in chosen]
        dels = [op.delete for op in chosen]
        n = len(chosen)
        goals = [g for g in task.goals if g is not None]
        single = goals[0] if len(goals) == 1 else None
        # what the actions from each position on can add at most (a state that cannot reach a
        # goal even with all of it is hopeless without simulating the relaxation)
        later = [0] * (n + 1)
        for pos in range(n - 1, -1, -1):
            later[pos] = later[pos + 1] | adds[pos]
        dead: set[tuple[int, int, bool]] = set()

        def reaches(state: int) -> bool:
            if single is not None:
                return single & state == single
            return any(g & state == g for g in goals)

        def hopeless(pos: int, state: int) -> bool:
            # delete relaxation of the remaining actions, in order: a cheap upper bound
            if not reaches(state | later[pos]):
                return True
            relaxed = state
            for j in range(pos, n):
                if pres[j] & relaxed == pres[j]:
                    relaxed |= adds[j]
            return not reaches(relaxed)

        # (position, state, dropped something, phase): phase 0 on arrival, 1 once the drop
        # branch failed, 2 once the keep branch failed too
        stack: list[tuple[int, int, bool, int]] = [(0, task.init, False, 0)]
        while stack:
            pos, state, dropped, phase = stack.pop()
            if phase == 0:
                if dropped and reaches(state):
                    return False  # drop everything that is left: a shorter plan
                if pos == n or (pos, state, dropped) in dead:
                    continue
                if dropped and hopeless(pos, state):
                    dead.add((pos, state, dropped))
                    continue
                stack.append((pos, state, dropped, 1))
                stack.append((pos + 1, state, True, 0))
            elif phase == 1:
                stack.append((pos, state, dropped, 2))
                if pres[pos] & state == pres[pos]:
                    stack.append((pos + 1, (state ^ (state & dels[pos])) | adds[pos], dropped, 0))
            else:
                dead.add((pos, state, dropped))
        return True
