"""Trace classes of plans: the dependence relation, Foata normal form, perfect justification.

Definitions are those of DESIGN.md ("What all plans means"). Two ground
actions *depend* on each other when they are equal, when the effects (add or
delete) of either touch an atom the other's precondition mentions (positively
or negatively), or when either deletes what the other adds. The Foata normal
form of a plan puts each action one step after the latest earlier action it
depends on; its steps are sorted.
"""

from __future__ import annotations

from collections.abc import Sequence

from physplan_graphplan.grounding import GroundOp, GroundTask

__all__ = ["Traces"]


def depends(a: GroundOp, b: GroundOp) -> bool:
    """The dependence relation of DESIGN.md between two ground actions."""
    if a is b or a.text == b.text:
        return True
    eff_a = a.dep_add | a.dep_del
    eff_b = b.dep_add | b.dep_del
    return bool(eff_a & b.dep_pre or eff_b & a.dep_pre or a.dep_del & b.dep_add or b.dep_del & a.dep_add)


class Traces:
    """Foata forms and perfect-justification checks over the ops of one task.

    Ops are referred to by their index in ``task.ops`` (sorted by their text,
    so sorting indices sorts actions as DESIGN.md asks).
    """

    def __init__(self, task: GroundTask) -> None:
        self.task = task
        self._dep: dict[int, int] = {}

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

    def perfectly_justified(self, sequence: Sequence[int]) -> bool:
        """Whether no proper subsequence of the plan ``sequence`` reaches a goal alternative.

        ``sequence`` must be a plan. Depth-first over keep/drop decisions with the
        state simulated, memoising (position, state, dropped-something) that lead nowhere.
        """
        task = self.task
        ops = [task.ops[i] for i in sequence]
        n = len(ops)
        goals = [g for g in task.goals if g is not None]
        dead: set[tuple[int, int, bool]] = set()

        def reaches(state: int) -> bool:
            return any(g & ~state == 0 for g in goals)

        def hopeless(pos: int, state: int) -> bool:
            # delete relaxation of the remaining actions, in order: a cheap upper bound
            relaxed = state
            for op in ops[pos:]:
                if op.pre & ~relaxed == 0:
                    relaxed |= op.add
            return not reaches(relaxed)

        def shorter_plan(pos: int, state: int, dropped: bool) -> bool:
            if dropped and reaches(state):
                return True  # drop everything that is left
            if pos == n:
                return False
            key = (pos, state, dropped)
            if key in dead:
                return False
            if dropped and hopeless(pos, state):
                dead.add(key)
                return False
            op = ops[pos]
            if shorter_plan(pos + 1, state, True):
                return True
            if op.pre & ~state == 0 and shorter_plan(pos + 1, (state & ~op.delete) | op.add, dropped):
                return True
            dead.add(key)
            return False

        if not sequence:
            return True
        return not shorter_plan(0, task.init, False)
